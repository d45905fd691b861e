//! The body model through the safe API: counts, forward properties, errors,
//! save/load round trip, sharing across threads.

use std::path::PathBuf;

use mvfit::{BodyParams, ErrorCode, Model, NUM_JOINTS};

fn tmp(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{}-{}", std::process::id(), name))
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// A deterministic, moderately large pose (radians) for joint `seed`.
fn some_pose(seed: u64) -> [f64; 72] {
    let mut p = [0.0; 72];
    let mut s = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    for v in p.iter_mut() {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        *v = ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 1.2;
    }
    p
}

#[test]
fn default_model_counts() {
    let m = Model::new_default().unwrap();
    assert_eq!(m.name(), "makehuman");
    assert_eq!(m.num_joints(), 24);
    assert_eq!(m.num_betas(), 10);
    assert!(m.num_vertices() > 1000, "a few thousand vertices, got {}", m.num_vertices());
    assert!(m.num_landmarks() >= 11, "nose, eyes, ears, toes, heels; got {}", m.num_landmarks());
    let info = m.info().unwrap();
    assert_eq!(info.num_vertices, m.num_vertices());
    assert_eq!(info.num_faces, m.num_faces());
    assert_eq!(info.num_pose_params, 72);
    assert!(!info.has_pose_correctives, "the default body has no pose correctives");
    assert!(info.rest_height > 1.6 && info.rest_height < 1.8, "height {}", info.rest_height);

    let faces = m.faces().unwrap();
    assert_eq!(faces.len(), m.num_faces());
    let n = m.num_vertices() as i32;
    assert!(faces.iter().flatten().all(|&v| v >= 0 && v < n));

    let parents = m.parents().unwrap();
    assert_eq!(m.joint_parents().unwrap(), parents.to_vec(), "the any-skeleton query agrees");
    assert_eq!(parents[0], -1);
    for (j, &p) in parents.iter().enumerate().skip(1) {
        assert!(p >= 0 && (p as usize) < j, "SMPL order: parent of {} is {}", j, p);
    }
    assert_eq!(m.joint_name(0).unwrap(), "pelvis");
    assert_eq!(m.find_joint("left_hip").unwrap(), 1);

    let nose = m.find_landmark("nose").unwrap();
    assert_eq!(m.landmark_name(nose).unwrap(), "nose");
    assert!(m.landmark_vertex(nose).unwrap() < m.num_vertices());
}

#[test]
fn zero_pose_is_the_rest_pose() {
    let m = Model::new_default().unwrap();
    let info = m.info().unwrap();
    let posed = m.forward(&BodyParams::default()).unwrap();
    // The zero pose leaves the template mesh where it is: same bounds as the rest mesh.
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for v in &posed.vertices {
        for k in 0..3 {
            lo[k] = lo[k].min(v[k]);
            hi[k] = hi[k].max(v[k]);
        }
    }
    for k in 0..3 {
        assert!((lo[k] - info.rest_min[k]).abs() < 1e-9, "min[{}] {} vs {}", k, lo[k], info.rest_min[k]);
        assert!((hi[k] - info.rest_max[k]).abs() < 1e-9, "max[{}] {} vs {}", k, hi[k], info.rest_max[k]);
    }
    // Rest joints sit inside the body; joints() agrees with forward().
    // (joints() skips the mesh: another code path, same numbers to rounding.)
    let joints = m.joints(&BodyParams::default()).unwrap();
    for j in 0..NUM_JOINTS {
        assert!(dist(joints[j], posed.joints[j]) < 1e-12);
    }
    for j in &joints {
        for k in 0..3 {
            assert!(j[k] > info.rest_min[k] && j[k] < info.rest_max[k]);
        }
    }
}

#[test]
fn pose_keeps_bone_lengths_and_translation_shifts_everything() {
    let m = Model::new_default().unwrap();
    let parents = m.parents().unwrap();
    let rest = m.joints(&BodyParams::default()).unwrap();
    let p = BodyParams { pose: some_pose(7), ..Default::default() };
    let posed = m.joints(&p).unwrap();
    for j in 1..NUM_JOINTS {
        let pj = parents[j] as usize;
        let (a, b) = (dist(rest[j], rest[pj]), dist(posed[j], posed[pj]));
        assert!((a - b).abs() < 1e-9, "bone {}-{}: {} vs {}", pj, j, a, b);
    }
    assert!(dist(rest[20], posed[20]) > 0.05, "the pose must move the wrist");

    let t = [0.3, -1.25, 2.0];
    let moved = m.forward(&BodyParams { trans: t, ..p.clone() }).unwrap();
    let still = m.forward(&p).unwrap();
    for (a, b) in moved.vertices.iter().zip(&still.vertices) {
        for k in 0..3 {
            assert!((a[k] - b[k] - t[k]).abs() < 1e-12);
        }
    }
    // A taller shape: the first shape direction changes the skeleton.
    let tall = m.joints(&BodyParams { betas: vec![2.0], ..Default::default() }).unwrap();
    assert!(dist(tall[15], rest[15]) > 1e-3);
}

#[test]
fn bad_inputs_give_the_right_code_and_message() {
    let e = Model::load("/nonexistent/dir/model.npz").unwrap_err();
    assert_eq!(e.code(), ErrorCode::Io);
    assert!(e.message().contains("/nonexistent/dir/model.npz"), "{}", e.message());

    let junk = tmp("junk.npz");
    std::fs::write(&junk, b"this is not a zip archive at all, just text").unwrap();
    let e = Model::load(&junk).unwrap_err();
    assert_eq!(e.code(), ErrorCode::Format, "{}", e);
    std::fs::remove_file(&junk).ok();

    let m = Model::new_default().unwrap();
    let e = m.forward(&BodyParams { betas: vec![0.0; 11], ..Default::default() }).unwrap_err();
    assert_eq!(e.code(), ErrorCode::InvalidArgument, "{}", e);
    let mut p = BodyParams::default();
    p.pose[5] = f64::NAN;
    assert_eq!(m.joints(&p).unwrap_err().code(), ErrorCode::NonFinite);
    assert_eq!(m.find_landmark("tail").unwrap_err().code(), ErrorCode::NotFound);
    assert_eq!(m.joint_name(24).unwrap_err().code(), ErrorCode::InvalidArgument);
    // A path with an interior NUL never reaches C.
    assert_eq!(Model::load("a\0b").unwrap_err().code(), ErrorCode::InvalidArgument);
}

#[test]
fn save_and_reload_gives_the_same_body() {
    let m = Model::new_default().unwrap();
    let path = tmp("makehuman.npz");
    m.save_npz(&path).unwrap();
    let back = Model::load(&path).unwrap();
    std::fs::remove_file(&path).ok();
    assert_eq!(back.num_vertices(), m.num_vertices());
    assert_eq!(back.num_faces(), m.num_faces());
    assert_eq!(back.num_betas(), m.num_betas());
    assert_eq!(back.num_landmarks(), m.num_landmarks());
    let p = BodyParams { betas: vec![1.0, -0.5], pose: some_pose(3), trans: [0.1, 0.2, 0.3] };
    let (a, b) = (m.forward(&p).unwrap(), back.forward(&p).unwrap());
    for j in 0..NUM_JOINTS {
        assert!(dist(a.joints[j], b.joints[j]) < 1e-12);
    }
    for (x, y) in a.vertices.iter().zip(&b.vertices) {
        assert!(dist(*x, *y) < 1e-12);
    }
}

#[test]
fn model_is_shared_across_threads() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<Model>();

    let m = Model::new_default().unwrap();
    let expected: Vec<_> = (0..4).map(|i| m.joints(&BodyParams { pose: some_pose(i), ..Default::default() }).unwrap()).collect();
    let handles: Vec<_> = (0..4u64)
        .map(|i| {
            let m = m.clone();
            std::thread::spawn(move || {
                let p = BodyParams { pose: some_pose(i), ..Default::default() };
                (0..20).map(|_| m.joints(&p).unwrap()).last().unwrap()
            })
        })
        .collect();
    drop(m); // the threads' clones keep the model alive
    for (i, h) in handles.into_iter().enumerate() {
        assert_eq!(h.join().unwrap(), expected[i]);
    }
}
