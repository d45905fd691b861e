//! End to end on the Pose2Sim demo (skipped when ../shared/data is absent):
//! calibration + OpenPose folders -> person selection -> fit.

mod support;

use mvfit::{read_keypoint_file, ErrorCode, Fitter, FitterOptions, KeypointReadOptions, KeypointSequence, Layout, Model, Rig, SelectOptions};
use support::{shared_data, tmp};

#[test]
fn pose2sim_demo_end_to_end() {
    let (calib, pose) = match (
        shared_data("pose2sim-demo/calibration/Calib_qualisys.toml"),
        shared_data("pose2sim-demo/S00_P00_T01_BalancingTrial/pose"),
    ) {
        (Some(c), Some(p)) => (c, p),
        _ => return,
    };
    let rig = Rig::load(&calib).unwrap();
    let layout = Layout::builtin("BODY_25B").unwrap();
    let seq = KeypointSequence::read_root(&pose, &KeypointReadOptions { layout: Some(&layout), num_keypoints: 0, ..Default::default() }).unwrap();
    assert_eq!(seq.num_views(), 4);
    assert_eq!(seq.num_frames(), 100);
    assert_eq!(seq.num_keypoints(), layout.num_keypoints());
    assert_eq!(seq.camera_name(0).unwrap(), "cam01_json");

    let model = Model::new_default().unwrap();
    let mut fitter = Fitter::new(&model, &FitterOptions::default()).unwrap();
    fitter.set_layout(&layout).unwrap();
    let (persons, errs) = seq.select_all(&rig, &SelectOptions::default()).unwrap();
    assert_eq!(persons.len(), 100);
    let mut heights = Vec::new();
    for frame in [0usize, 50, 99] {
        assert!(errs[frame] < 20.0, "frame {}: median reprojection {} px", frame, errs[frame]);
        let obs = seq.frame(frame, Some(&persons[frame])).unwrap();
        let r = fitter.fit_2d(&rig, &obs, 4).unwrap();
        let s = r.summary().unwrap();
        eprintln!("frame {}: reprojection {:.1} px, fit MPJPE {:.1} mm, {} keypoints", frame, errs[frame], s.mpjpe * 1e3, s.keypoints_used);
        assert!(s.mpjpe < 0.06, "frame {}: MPJPE {} m", frame, s.mpjpe);
        assert!(s.keypoints_used >= 15);
        let v = r.vertices().unwrap();
        let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[2]), hi.max(p[2])));
        heights.push(hi - lo);
    }
    // The demo's world is z-up: the fitted person is of human height.
    for h in heights {
        assert!(h > 1.4 && h < 2.1, "height {} m", h);
    }
}

#[test]
fn keypoint_file_errors() {
    let bad = tmp("bad_keypoints.json");
    std::fs::write(&bad, b"{\"people\": [{\"pose_keypoints_2d\": [1, 2").unwrap();
    let e = read_keypoint_file(&bad, &KeypointReadOptions::default()).unwrap_err();
    assert!(matches!(e.code(), ErrorCode::Truncated | ErrorCode::Format), "{}", e);
    assert!(e.message().contains("bad_keypoints.json"), "{}", e.message());
    std::fs::write(&bad, b"{\"people\": [{\"pose_keypoints_2d\": [1, 2, 0.5, 3, 4, 0.9]}, {\"pose_keypoints_2d\": [5, 6, 0.1, 7, 8, 0.2]}]}").unwrap();
    let people = read_keypoint_file(&bad, &KeypointReadOptions::default()).unwrap();
    std::fs::remove_file(&bad).ok();
    assert_eq!(people, vec![vec![[1.0, 2.0, 0.5], [3.0, 4.0, 0.9]], vec![[5.0, 6.0, 0.1], [7.0, 8.0, 0.2]]]);
    assert_eq!(read_keypoint_file("/no/such.json", &KeypointReadOptions::default()).unwrap_err().code(), ErrorCode::Io);
}
