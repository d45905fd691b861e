//! Shift vectors through the safe API: a planted offset is learned back, saved,
//! loaded and applied (raw points and a fit result); bad files give their codes.

mod support;

use mvfit::{
    rotation_to_matrix, BodyParams, ErrorCode, Fitter, FitterOptions, JointMap, Layout, LearnOptions, MapEntry, Model,
    OffsetFrame, Offsets, Truth, TruthFormat, NUM_JOINTS,
};
use support::{shared_data, tmp};

fn rotate(r: &[f64; 9], v: [f64; 3]) -> [f64; 3] {
    [
        r[0] * v[0] + r[1] * v[1] + r[2] * v[2],
        r[3] * v[0] + r[4] * v[1] + r[5] * v[2],
        r[6] * v[0] + r[7] * v[1] + r[8] * v[2],
    ]
}

fn entry(truth: &str, point: &str, mid: Option<&str>) -> MapEntry {
    MapEntry { truth: truth.to_string(), point: point.to_string(), midpoint_with: mid.map(str::to_string) }
}

/// Frames whose "hip" truth is the fitted left hip + R_pelvis d.
fn planted_frames(model: &Model, d: [f64; 3]) -> Vec<OffsetFrame> {
    let mut seed = 9u64;
    let mut next = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    (0..15)
        .map(|_| {
            let mut p = BodyParams::default();
            for (i, v) in p.pose.iter_mut().enumerate() {
                *v = next() * if i < 3 { 1.5 } else { 0.4 };
            }
            let joints = model.forward(&p).unwrap().joints;
            let w = rotate(&rotation_to_matrix(&[p.pose[0], p.pose[1], p.pose[2]]).unwrap(), d);
            let hip = joints[1];
            OffsetFrame {
                pose: p.pose,
                points: joints.to_vec(),
                truth: vec![[hip[0] + w[0], hip[1] + w[1], hip[2] + w[2]], [f64::NAN; 3]],
            }
        })
        .collect()
}

#[test]
fn planted_offset_is_learned_saved_and_applied() {
    let model = Model::new_default().unwrap();
    let d = [0.03, -0.06, 0.01];
    let frames = planted_frames(&model, d);
    let map = JointMap::new(
        Some("test"),
        &[entry("hip", "joint:left_hip", None), entry("mid", "joint:left_hip", Some("joint:right_hip"))],
    )
    .unwrap();
    assert_eq!(map.truth_names(), vec!["hip", "mid"]);
    let opts = LearnOptions { note: Some("planted".to_string()), ..Default::default() };
    let off = Offsets::learn(&model, None, &map, &["hip", "mid"], &frames, &opts).unwrap();
    assert_eq!(off.len(), 1, "midpoint entries learn nothing");
    assert_eq!(off.layout_name(), "");
    let e = off.get(0).unwrap();
    assert_eq!(e.point, "joint:left_hip");
    assert_eq!(e.frame_joint, 0);
    assert_eq!(e.samples, 15);
    for c in 0..3 {
        assert!((e.offset[c] - d[c]).abs() < 1e-12, "{:?} vs {:?}", e.offset, d);
    }
    assert!(e.rms_after < 1e-12);

    let path = tmp("offsets.json");
    off.save(&path).unwrap();
    let back = Offsets::load(&path).unwrap();
    assert_eq!(back.entries().unwrap(), off.entries().unwrap());
    std::fs::remove_file(&path).ok();

    // Applied, the hip lands on the truth and nothing else moves.
    let moved = back.apply(&model, None, &frames[3].pose, &frames[3].points).unwrap();
    for c in 0..3 {
        assert!((moved[1][c] - frames[3].truth[0][c]).abs() < 1e-12);
    }
    assert_eq!(moved[2], frames[3].points[2]);
    let mid = map.points(None, &moved).unwrap();
    assert!((mid[1][0] - 0.5 * (moved[1][0] + moved[2][0])).abs() < 1e-15);

    // On a fit result: the same as applying to its own pose and joints.
    let mut fitter = Fitter::new(&model, &FitterOptions::default()).unwrap();
    let r = fitter.fit_3d(&frames[0].points, None).unwrap();
    let got = r.points_with_offsets(&back, None).unwrap();
    assert_eq!(got.len(), NUM_JOINTS);
    let want = back.apply(&model, None, &r.params().unwrap().pose, &r.joints().unwrap()).unwrap();
    for (a, b) in got.iter().zip(want.iter()) {
        for c in 0..3 {
            assert!((a[c] - b[c]).abs() < 1e-12);
        }
    }
}

#[test]
fn bad_inputs_give_their_codes() {
    let dir = tmp("offsets-bad");
    std::fs::create_dir_all(&dir).unwrap();
    let e = Truth::load(dir.join("absent.json"), TruthFormat::Auto).unwrap_err();
    assert_eq!(e.code(), ErrorCode::Io);
    std::fs::write(dir.join("cut.json"), r#"{"joints": ["a"], "units": "m", "frames": [{"0": [[1,"#).unwrap();
    assert_eq!(Truth::load(dir.join("cut.json"), TruthFormat::Auto).unwrap_err().code(), ErrorCode::Truncated);
    std::fs::write(dir.join("nan.txt"), "frame,joint,x,y,z\n0,a,nan,0,0\n").unwrap();
    assert_eq!(Truth::load(dir.join("nan.txt"), TruthFormat::Csv).unwrap_err().code(), ErrorCode::NonFinite);
    std::fs::write(dir.join("shape.json"), r#"{"joints": ["a", "b"], "units": "m", "frames": [{"0": [[1, 2, 3]]}]}"#)
        .unwrap();
    assert_eq!(Truth::load(dir.join("shape.json"), TruthFormat::Auto).unwrap_err().code(), ErrorCode::Shape);
    std::fs::write(dir.join("ok.csv"), "frame,person,joint,x,y,z\n4,p,a,1,2,3\n").unwrap();
    let t = Truth::load(dir.join("ok.csv"), TruthFormat::Auto).unwrap();
    assert_eq!(t.joint_names(), vec!["a"]);
    assert_eq!(t.person_ids(), vec!["p"]);
    assert_eq!(t.frames(), (4, 5));
    assert_eq!(t.points(4, "p").unwrap(), vec![[1.0, 2.0, 3.0]]);
    assert!(t.points(5, "p").unwrap()[0][0].is_nan());
    assert_eq!(t.points(4, "q").unwrap_err().code(), ErrorCode::NotFound);
    std::fs::remove_dir_all(&dir).ok();

    assert_eq!(JointMap::builtin("nope").unwrap_err().code(), ErrorCode::NotFound);
    assert!(JointMap::builtin_names().contains(&"shelf"));
    let m = JointMap::builtin("shelf_body25").unwrap();
    let b25b = Layout::builtin("BODY_25B").unwrap();
    let e = m.points(Some(&b25b), &vec![[0.0; 3]; 49]).unwrap_err();
    assert_eq!(e.code(), ErrorCode::NotFound);
    assert!(e.message().contains("Neck"), "{}", e.message());
    assert_eq!(JointMap::new(None, &[entry("a", "bone:x", None)]).unwrap_err().code(), ErrorCode::InvalidArgument);

    let model = Model::new_default().unwrap();
    let frames = vec![OffsetFrame { pose: [0.0; 72], points: vec![[0.0; 3]; 24], truth: vec![[f64::NAN; 3]] }];
    let map = JointMap::new(None, &[entry("a", "joint:neck", None)]).unwrap();
    let e = Offsets::learn(&model, None, &map, &["a"], &frames, &LearnOptions::default()).unwrap_err();
    assert_eq!(e.code(), ErrorCode::NoData);
    let e = Offsets::learn(&model, None, &map, &["b"], &frames, &LearnOptions::default()).unwrap_err();
    assert_eq!(e.code(), ErrorCode::NotFound, "the map's 'a' is not a truth joint: {}", e.message());
    let e = Offsets::learn(&model, None, &map, &["a", "b"], &frames, &LearnOptions::default()).unwrap_err();
    assert_eq!(e.code(), ErrorCode::Shape, "one truth row for two names");
}

#[test]
fn shelf_ground_truth_loads() {
    let Some(p) = shared_data("shelf/ground_truth.json") else { return };
    let t = Truth::load(p, TruthFormat::Auto).unwrap();
    assert_eq!(t.joint_names().len(), 15);
    assert_eq!(t.frames(), (0, 301));
    assert_eq!(t.up(), "z");
    let p = t.points(0, "0").unwrap();
    for c in 0..3 {
        assert!((p[14][c] - 0.5 * (p[2][c] + p[3][c])).abs() < 1e-6, "Shelf's pelvis is the hips' midpoint");
    }
}
