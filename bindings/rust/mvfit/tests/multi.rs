//! Several people through the safe API: two bodies of the embedded model
//! walking past each other before four cameras, with a false detection per
//! view, tracked with stable ids and fitted one body each.

mod support;

use mvfit::{BodyParams, ErrorCode, Fitter, FitterOptions, Layout, Model, TakeParam, Tracker, TrackerOptions};
use support::{dist, ring_rig};

/// Person p in frame f: walking along x (the two towards each other, 0.5 m apart), limbs swinging.
fn truth(p: usize, f: usize) -> BodyParams {
    let s = (0.3 * f as f64 + p as f64).sin();
    let mut b = BodyParams { betas: vec![if p == 0 { 0.8 } else { -0.8 }, 0.2], ..Default::default() };
    let mut set = |j: usize, v: [f64; 3]| b.pose[3 * j..3 * j + 3].copy_from_slice(&v);
    set(0, [0.0, if p == 0 { 1.57 } else { -1.57 }, 0.0]);
    set(1, [-0.4 * s, 0.0, 0.0]);
    set(2, [0.4 * s, 0.0, 0.0]);
    set(16, [0.0, 0.0, -1.1]);
    set(17, [0.0, 0.0, 1.1]);
    let x = if p == 0 { -0.8 + 0.05 * f as f64 } else { 0.8 - 0.05 * f as f64 };
    b.trans = [x, 0.0, if p == 0 { 0.25 } else { -0.25 }];
    b
}

const K: usize = 25;
const FRAMES: usize = 16;

#[test]
fn two_people_tracked_and_fitted() {
    let model = Model::new_default().unwrap();
    let layout = Layout::builtin("BODY_25").unwrap();
    let rig = ring_rig();
    let mut fitter = Fitter::new(&model, &FitterOptions::default()).unwrap();
    fitter.set_layout(&layout).unwrap();
    let mut tracker = Tracker::new(&rig, Some(&fitter), &TrackerOptions { fps: 30.0, ..Default::default() }).unwrap();
    assert_eq!(tracker.num_keypoints(), K);
    let mut truths = Vec::new();
    let mut id_of = [None, None];
    for f in 0..FRAMES {
        let kp: Vec<Vec<[f64; 3]>> = (0..2)
            .map(|p| layout.keypoints_on(&model, &truth(p, f)).unwrap().into_iter().map(|x| x.unwrap()).collect())
            .collect();
        // Per view: person (f + v) % 2 first, then the other, then a false detection.
        let (mut rows, mut counts, mut who) = (Vec::new(), Vec::new(), Vec::new());
        for v in 0..rig.num_cameras() {
            for i in 0..2 {
                let p = (f + v + i) % 2;
                rows.extend(rig.project(v, &kp[p]).unwrap().into_iter().map(|px| [px[0], px[1], 0.9]));
                who.push(Some(p));
            }
            rows.extend((0..K).map(|k| [100.0 + 37.0 * k as f64, 80.0 + 13.0 * ((k * 7) % 11) as f64, 0.5]));
            who.push(None);
            counts.push(3);
        }
        let s = tracker.add_frame(&rows, &counts).unwrap();
        assert_eq!(s.frame, f);
        assert_eq!(s.people, 2);
        assert_eq!(s.tracks_observed, if f < 2 { 0 } else { 2 });
        let assign = tracker.assignment().unwrap();
        assert_eq!(assign.len(), 3 * rig.num_cameras());
        for (a, w) in assign.iter().zip(who.iter()) {
            match (f >= 2, w) {
                (true, Some(p)) => {
                    let id = *id_of[*p].get_or_insert(*a);
                    assert_eq!(*a, id, "frame {}: a detection of person {} went to id {}", f, p, a);
                }
                _ => assert_eq!(*a, -1),
            }
        }
        truths.push(kp);
    }
    let ids = tracker.ids().unwrap();
    assert_eq!(ids, vec![0, 1]);
    assert_eq!(tracker.observed().unwrap(), ids);
    for p in 0..2 {
        let id = id_of[p].unwrap();
        let info = tracker.track(id).unwrap();
        assert!(info.live);
        assert_eq!((info.first_frame, info.last_seen, info.frames_observed), (0, FRAMES - 1, FRAMES));
        let tri = tracker.points(id, 8).unwrap();
        assert_eq!(tri.len(), K);
        assert!(tri.points.iter().zip(truths[8][p].iter()).all(|(a, b)| dist(*a, *b) < 0.02));
        let det = tracker.detections(id, 5).unwrap();
        for (v, d) in det.iter().enumerate() {
            assert_eq!(*d, Some(if (5 + v) % 2 == p { 0 } else { 1 }));
        }
        let err = |tracker: &mut Tracker| -> f64 {
            (0..FRAMES)
                .map(|f| {
                    let r = tracker.result(id, f).unwrap();
                    let kp = r.keypoints().unwrap();
                    kp.iter().zip(truths[f][p].iter()).map(|(a, b)| dist(*a, *b)).sum::<f64>() / K as f64
                })
                .sum::<f64>()
                / FRAMES as f64
        };
        let per_frame = err(&mut tracker);
        let s = tracker.refine(id, 0, FRAMES).unwrap();
        assert!(s.objective_after < s.objective_before);
        let refined = err(&mut tracker);
        println!("person {} (id {}): {:.1} mm per frame, {:.1} mm refined", p, id, 1e3 * per_frame, 1e3 * refined);
        // Noise-free detections: 1.2 mm measured (the model reproduces its own keypoints).
        assert!(per_frame < 0.003, "{:.1} mm", 1e3 * per_frame);
        assert!(refined < 0.003);
    }
}

#[test]
fn bad_calls_and_empty_frames() {
    let model = Model::new_default().unwrap();
    let rig = ring_rig();
    let mut fitter = Fitter::new(&model, &FitterOptions::default()).unwrap();
    fitter.set_layout(&Layout::builtin("BODY_25").unwrap()).unwrap();
    let o = TrackerOptions::default();
    assert!(o.fit && o.take && o.min_hits == 3 && o.min_views == 2 && o.join_px == 50.0);
    // Fitting needs a fitter; without one, num_keypoints.
    assert_eq!(Tracker::new(&rig, None, &o).unwrap_err().code(), ErrorCode::InvalidArgument);
    let mut bare = Tracker::new(&rig, None, &TrackerOptions { fit: false, num_keypoints: 25, ..o }).unwrap();
    assert_eq!(Tracker::new(&rig, Some(&fitter), &TrackerOptions { num_keypoints: 17, ..o }).unwrap_err().code(),
               ErrorCode::InvalidArgument);
    assert_eq!(Tracker::new(&rig, Some(&fitter), &TrackerOptions { min_views: 1, ..o }).unwrap_err().code(),
               ErrorCode::InvalidArgument);
    let mut t = Tracker::new(&rig, Some(&fitter), &o).unwrap();
    // Nobody: a result, empty.
    let s = t.add_frame(&[], &[0, 0, 0, 0]).unwrap();
    assert_eq!((s.detections, s.people), (0, 0));
    assert!(t.observed().unwrap().is_empty() && t.assignment().unwrap().is_empty());
    // Rows that do not match the counts; the wrong number of views.
    assert_eq!(t.add_frame(&[[0.0; 3]; 24], &[1, 0, 0, 0]).unwrap_err().code(), ErrorCode::Shape);
    assert_eq!(t.add_frame(&[], &[0, 0, 0]).unwrap_err().code(), ErrorCode::InvalidArgument);
    assert_eq!(t.num_frames().unwrap(), 1);
    assert_eq!(t.track(3).unwrap_err().code(), ErrorCode::NotFound);
    assert_eq!(t.result(0, 0).unwrap_err().code(), ErrorCode::NotFound);
    assert_eq!(t.set_take_param(TakeParam::PoseAcceleration, -1.0).unwrap_err().code(), ErrorCode::InvalidArgument);
    t.set_take_param(TakeParam::PoseAcceleration, 0.02).unwrap();
    assert_eq!(t.take_param(TakeParam::PoseAcceleration).unwrap(), 0.02);
    assert_eq!(t.take_param(TakeParam::Raw(999)).unwrap_err().code(), ErrorCode::InvalidArgument);
    t.release(1).unwrap();
    // A tracker that does not fit has no bodies.
    bare.add_frame(&[], &[0, 0, 0, 0]).unwrap();
    assert_eq!(bare.refine(0, 0, 1).unwrap_err().code(), ErrorCode::NotFound);
}
