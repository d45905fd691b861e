//! Rigs from structs and files, projection, triangulation.

mod support;

use mvfit::{
    rotation_from_matrix, rotation_to_matrix, triangulate, BodyParams, CalibFormat, Camera, ErrorCode, Model, Rig,
    TriStatus, TriangulateOptions, Triangulator,
};
use support::{dist, observe, ring_cameras, ring_rig, shared_data, tmp};

#[test]
fn rig_from_structs_round_trips() {
    let cams = ring_cameras();
    let rig = Rig::new(&cams).unwrap();
    assert_eq!(rig.num_cameras(), 4);
    assert_eq!(rig.cameras().unwrap(), cams);
    assert_eq!(rig.find_camera("cam02").unwrap(), 2);
    assert_eq!(rig.find_camera("cam9").unwrap_err().code(), ErrorCode::NotFound);
    let a = 2.0 * std::f64::consts::FRAC_PI_2 + 0.3;
    let c = rig.camera_centre(2).unwrap();
    assert!(dist(c, [3.5 * a.sin(), 1.2, 3.5 * a.cos()]) < 1e-12);
    // The target projects to the principal point; a point behind is NaN, not an error.
    let px = rig.project(1, &[[0.0, 0.0, 0.0], [c[0] * 3.0, c[1] * 3.0, c[2] * 3.0]]).unwrap();
    let px2 = rig.project(2, &[[0.0, 0.0, 0.0], [c[0] * 3.0, c[1] * 3.0, c[2] * 3.0]]).unwrap();
    assert!((px[0][0] - 640.0).abs() < 1e-9 && (px[0][1] - 360.0).abs() < 1e-9);
    assert!(px2[1][0].is_nan() && px2[1][1].is_nan());
}

#[test]
fn projection_jacobian_matches_finite_differences() {
    let rig = ring_rig();
    let p = [0.2, 0.4, -0.1];
    let (_, jac) = rig.project_with_jacobians(0, &[p]).unwrap();
    let h = 1e-6;
    for k in 0..3 {
        let (mut a, mut b) = (p, p);
        a[k] += h;
        b[k] -= h;
        let pa = rig.project(0, &[a]).unwrap()[0];
        let pb = rig.project(0, &[b]).unwrap()[0];
        for r in 0..2 {
            let fd = (pa[r] - pb[r]) / (2.0 * h);
            assert!((fd - jac[0][3 * r + k]).abs() < 1e-4 * (1.0 + fd.abs()), "d{}/d{}: {} vs {}", r, k, fd, jac[0][3 * r + k]);
        }
    }
}

#[test]
fn rotations_convert_both_ways() {
    let r = [0.3, -0.2, 1.1];
    let m = rotation_to_matrix(&r).unwrap();
    let back = rotation_from_matrix(&m).unwrap();
    assert!(dist(r, back) < 1e-12);
    let e = rotation_from_matrix(&[2.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]).unwrap_err();
    assert_eq!(e.code(), ErrorCode::InvalidArgument);
}

#[test]
fn invalid_cameras_are_rejected_with_the_camera_named() {
    let mut cams = ring_cameras();
    cams[3].name = "cam01".to_string();
    let e = Rig::new(&cams).unwrap_err();
    assert_eq!(e.code(), ErrorCode::InvalidArgument);
    assert!(e.message().contains("cam01"), "{}", e.message());

    let mut cams = ring_cameras();
    cams[1].fx = 0.0;
    assert_eq!(Rig::new(&cams).unwrap_err().code(), ErrorCode::InvalidArgument);
    let mut cams = ring_cameras();
    cams[0].translation[1] = f64::NAN;
    assert_eq!(Rig::new(&cams).unwrap_err().code(), ErrorCode::NonFinite);
    let long = Camera { name: "x".repeat(80), ..ring_cameras()[0].clone() };
    assert_eq!(Rig::new(&[long]).unwrap_err().code(), ErrorCode::InvalidArgument);

    assert_eq!(Rig::load("/no/such/calib.toml").unwrap_err().code(), ErrorCode::Io);
}

#[test]
fn rig_files_round_trip() {
    let rig = ring_rig();
    for (ext, fmt) in [("toml", CalibFormat::Toml), ("json", CalibFormat::Json), ("yml", CalibFormat::Auto)] {
        let path = tmp(&format!("rig.{}", ext));
        rig.save(&path, fmt).unwrap();
        let back = Rig::load(&path).unwrap();
        std::fs::remove_file(&path).ok();
        let (a, b) = (rig.cameras().unwrap(), back.cameras().unwrap());
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.name, y.name, "{}", ext);
            assert!((x.fx - y.fx).abs() < 1e-9 && (x.cy - y.cy).abs() < 1e-9, "{}", ext);
            for k in 0..9 {
                assert!((x.rotation[k] - y.rotation[k]).abs() < 1e-9, "{}", ext);
            }
            assert!(dist(x.translation, y.translation) < 1e-9, "{}", ext);
        }
    }
}

#[test]
fn triangulation_recovers_noise_free_joints() {
    let rig = ring_rig();
    let model = Model::new_default().unwrap();
    let joints = model.joints(&BodyParams::default()).unwrap();
    let mut obs = observe(&rig, &joints, 0.9);
    // Keypoint 5 seen by one view only: missing, not a zero point.
    for v in 1..4 {
        obs[v * 24 + 5][2] = 0.0;
    }
    let t = triangulate(&rig, &obs, 4, &TriangulateOptions::default()).unwrap();
    assert_eq!(t.len(), 24);
    for (k, j) in joints.iter().enumerate() {
        let info = t.info(k);
        if k == 5 {
            assert_eq!(info.status, TriStatus::Missing);
            assert!(t.points[k][0].is_nan());
            assert_eq!(info.confidence, 0.0);
            continue;
        }
        assert_eq!(info.status, TriStatus::Ok, "keypoint {}", k);
        assert!(dist(t.points[k], *j) < 1e-6, "keypoint {}: {:?} vs {:?}", k, t.points[k], j);
        assert_eq!(info.views_used, 4);
        assert_eq!(info.view_mask, 0b1111);
        assert!(info.reproj_error_px < 1e-4);
        assert!((info.confidence - 0.9).abs() < 1e-12);
    }
    assert_eq!(t.points_with_confidence()[5], [0.0; 4]);

    // The reusable triangulator gives the same answer, twice (no state leaks).
    let mut tri = Triangulator::new(&rig, &TriangulateOptions::default()).unwrap();
    let mut out = tri.run(&obs, 4).unwrap();
    tri.run_into(&obs, 4, &mut out).unwrap();
    for k in 0..24 {
        if k != 5 {
            assert!(dist(out.points[k], t.points[k]) < 1e-12);
        }
    }
    // Wrong shapes are refused before C, the wrong view count by C.
    assert_eq!(triangulate(&rig, &obs[..95], 4, &TriangulateOptions::default()).unwrap_err().code(), ErrorCode::Shape);
    let e = triangulate(&rig, &obs, 3, &TriangulateOptions::default()).unwrap_err();
    assert_eq!(e.code(), ErrorCode::Shape, "{}", e);
    assert!(e.message().contains("num_views"), "{}", e);
    let bad = TriangulateOptions { min_views: 1, ..Default::default() };
    assert!(Triangulator::new(&rig, &bad).is_err());
}

#[test]
fn robust_mode_rejects_a_confident_outlier() {
    let rig = ring_rig();
    let p = [0.1, 0.3, 0.05];
    let mut obs = observe(&rig, &[p], 0.9);
    obs[2][0] += 80.0; // view 2 is 80 px off
    let plain_opts = TriangulateOptions { robust: false, ..Default::default() };
    let plain = triangulate(&rig, &obs, 4, &plain_opts).unwrap();
    // Robust is the default.
    let r = triangulate(&rig, &obs, 4, &TriangulateOptions::default()).unwrap();
    assert_eq!(r.info(0).status, TriStatus::Ok);
    assert_eq!(r.info(0).views_used, 3);
    assert_eq!(r.info(0).view_mask & 0b100, 0, "view 2 dropped");
    assert!(dist(r.points[0], p) < 1e-6);
    assert!(dist(plain.points[0], p) > 10.0 * dist(r.points[0], p));
}

#[test]
fn pose2sim_calibration_loads() {
    let path = match shared_data("pose2sim-demo/calibration/Calib_qualisys.toml") {
        Some(p) => p,
        None => return,
    };
    let rig = Rig::load(&path).unwrap();
    assert_eq!(rig.num_cameras(), 4);
    for c in rig.cameras().unwrap() {
        assert!(c.fx > 100.0 && c.width > 0, "{:?}", c);
    }
}
