//! Shift vectors through the safe API: a planted offset is learned back, saved,
//! loaded and applied (raw points and a fit result); bad files give their codes.

mod support;

use std::ffi::CString;
use std::os::raw::c_char;
use std::ptr;

use mvfit::{
    rotation_to_matrix, sys, BodyParams, ErrorCode, Fitter, FitterOptions, JointMap, Layout, LearnOptions, MapEntry, Model,
    ModelParams, OffsetFrame, OffsetInfo, Offsets, Truth, TruthFormat, NUM_JOINTS,
};
use support::{shared_data, tmp, whole_body_model};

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

/// Uniform in [-1, 1), reproducible.
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut seed = seed;
    move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// Frames whose "hip" truth is the fitted left hip + R_pelvis d.
fn planted_frames(model: &Model, d: [f64; 3]) -> Vec<OffsetFrame> {
    let mut next = uniform(9);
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

fn mat_mul(a: &[f64; 9], b: &[f64; 9]) -> [f64; 9] {
    let mut m = [0.0; 9];
    for r in 0..3 {
        for c in 0..3 {
            m[3 * r + c] = (0..3).map(|k| a[3 * r + k] * b[3 * k + c]).sum();
        }
    }
    m
}

/// World rotation of joint `j`'s frame: the local rotations chained from the root.
fn world_rotation(parents: &[i32], pose: &[f64], j: usize) -> [f64; 9] {
    let local = rotation_to_matrix(&[pose[3 * j], pose[3 * j + 1], pose[3 * j + 2]]).unwrap();
    match parents[j] {
        p if p < 0 => local,
        p => mat_mul(&world_rotation(parents, pose, p as usize), &local),
    }
}

/// The C API's mvfit_offsets_learn on the same frames (one "lindex3" truth joint).
fn learn_with_c_api(model: &Model, map: &JointMap, frames: &[OffsetFrame<Vec<f64>>]) -> Vec<OffsetInfo> {
    let name = CString::new("lindex3").unwrap();
    let names: [*const c_char; 1] = [name.as_ptr()];
    let poses: Vec<f64> = frames.iter().flat_map(|f| f.pose.iter().copied()).collect();
    let points: Vec<f64> = frames.iter().flat_map(|f| f.points.iter().flatten().copied()).collect();
    let truth: Vec<f64> = frames.iter().flat_map(|f| f.truth.iter().flatten().copied()).collect();
    let mut s = sys::mvfit_offset_samples::default();
    let mut raw = ptr::null_mut();
    // SAFETY: every array holds frames.len() frames of the counts given and outlives the calls.
    let off = unsafe {
        assert_eq!(sys::mvfit_offset_samples_init(&mut s, sys::MVFIT_OFFSET_SAMPLES_VERSION), 0);
        s.num_frames = frames.len();
        s.num_points = frames[0].points.len();
        s.poses = poses.as_ptr();
        s.points = points.as_ptr();
        s.num_truth_joints = 1;
        s.truth_joint_names = names.as_ptr();
        s.truth = truth.as_ptr();
        assert_eq!(sys::mvfit_offsets_learn(&mut raw, model.as_ptr(), ptr::null(), map.as_ptr(), &s, ptr::null()), 0);
        raw
    };
    let mut out = Vec::new();
    let mut n = 0usize;
    // SAFETY: a live handle, freed once below; strings copied before the free.
    unsafe {
        sys::mvfit_offsets_count(&mut n, off);
        for i in 0..n {
            let mut info = sys::mvfit_offset_info { version: sys::MVFIT_OFFSET_INFO_VERSION, ..Default::default() };
            assert_eq!(sys::mvfit_offsets_get(&mut info, off, i), 0);
            out.push(OffsetInfo {
                point: std::ffi::CStr::from_ptr(info.point).to_str().unwrap().to_string(),
                frame_joint: info.frame_joint as usize,
                offset: info.offset,
                samples: info.samples,
                rms_before: info.rms_before,
                rms_after: info.rms_after,
            });
        }
        sys::mvfit_offsets_free(off);
    }
    out
}

/// The 52-joint SMPL-H (ctest's whole_body_hands fixture): an offset planted on
/// a finger joint (left_index3, joint 24) in its frame joint's axes (the left
/// wrist, 20: offsets ride on SMPL's body joints) is learned back with 3J pose
/// values per frame, equal to the C API's result, and applied.
#[test]
fn offsets_are_learned_on_any_skeleton() {
    let model = match whole_body_model("smplh_hands.npz") {
        Some(m) => m,
        None => return,
    };
    let j = model.num_joints();
    assert_eq!(j, 52);
    let parents = model.joint_parents().unwrap();
    let d = [0.005, -0.002, 0.003];
    let mut next = uniform(5);
    let frames: Vec<OffsetFrame<Vec<f64>>> = (0..12)
        .map(|_| {
            let pose: Vec<f64> = (0..3 * j).map(|i| next() * if i < 3 { 1.5 } else { 0.4 }).collect();
            let params = ModelParams { pose: pose.chunks(3).map(|r| [r[0], r[1], r[2]]).collect(), ..Default::default() };
            let joints = model.joints_any(&params).unwrap();
            let r = world_rotation(&parents, &pose, 20);
            let tip = joints[24];
            let truth = [0, 1, 2].map(|c| tip[c] + r[3 * c] * d[0] + r[3 * c + 1] * d[1] + r[3 * c + 2] * d[2]);
            OffsetFrame { pose, points: joints, truth: vec![truth] }
        })
        .collect();
    let map = JointMap::new(None, &[entry("lindex3", "joint:left_index3", None)]).unwrap();
    let off = Offsets::learn(&model, None, &map, &["lindex3"], &frames, &LearnOptions::default()).unwrap();
    let got = off.entries().unwrap();
    assert_eq!(got.len(), 1);
    assert_eq!((got[0].point.as_str(), got[0].frame_joint, got[0].samples), ("joint:left_index3", 20, 12));
    // The planted offset is constant in the wrist's frame: learned back to rounding.
    for c in 0..3 {
        assert!((got[0].offset[c] - d[c]).abs() < 1e-12, "{:?} vs {:?}", got[0].offset, d);
    }
    // The C API on the same frames: the same result (the same doubles in).
    let want = learn_with_c_api(&model, &map, &frames);
    assert_eq!(want.len(), 1);
    assert_eq!((want[0].point.as_str(), want[0].frame_joint, want[0].samples), ("joint:left_index3", 20, 12));
    for c in 0..3 {
        assert!((got[0].offset[c] - want[0].offset[c]).abs() < 1e-12);
    }
    assert!((got[0].rms_before - want[0].rms_before).abs() < 1e-12 && (got[0].rms_after - want[0].rms_after).abs() < 1e-12);
    // Applied: the finger tip lands on its truth, nothing else moves.
    let moved = off.apply(&model, None, &frames[4].pose, &frames[4].points).unwrap();
    assert!((0..3).all(|c| (moved[24][c] - frames[4].truth[0][c]).abs() < 1e-12));
    assert!(moved.iter().zip(&frames[4].points).enumerate().all(|(k, (a, b))| k == 24 || a == b));
    // SMPL's 72 values for this model: refused by the binding, naming the frame.
    let smpl = vec![OffsetFrame { pose: [0.0; 72], points: frames[0].points.clone(), truth: frames[0].truth.clone() }];
    let e = Offsets::learn(&model, None, &map, &["lindex3"], &smpl, &LearnOptions::default()).unwrap_err();
    assert_eq!(e.code(), ErrorCode::Shape);
    assert!(e.message().contains("frame 0: pose") && e.message().contains("expected 156"), "{}", e.message());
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
    let p = match shared_data("shelf/ground_truth.json") {
        Some(v) => v,
        None => return,
    };
    let t = Truth::load(p, TruthFormat::Auto).unwrap();
    assert_eq!(t.joint_names().len(), 15);
    assert_eq!(t.frames(), (0, 301));
    assert_eq!(t.up(), "z");
    let p = t.points(0, "0").unwrap();
    for c in 0..3 {
        assert!((p[14][c] - 0.5 * (p[2][c] + p[3][c])).abs() < 1e-6, "Shelf's pelvis is the hips' midpoint");
    }
}
