//! Keypoint layouts: built-ins match design.md section 3, custom layouts validate.

use mvfit::{AttachTarget, AttachTerm, BodyParams, ErrorCode, KeypointDesc, Layout, LayoutDesc, Model};

#[test]
fn builtins_are_listed_and_body25_maps_to_smpl() {
    let names = Layout::builtin_names();
    for n in ["BODY_25", "BODY_25B", "COCO_17", "HALPE_26"] {
        assert!(names.contains(&n), "{:?} lacks {}", names, n);
    }
    let b25 = Layout::builtin("body_25").unwrap(); // case-insensitive
    assert_eq!(b25.name(), "BODY_25");
    assert_eq!(b25.num_keypoints(), 25);
    assert_eq!(Layout::builtin("COCO_17").unwrap().num_keypoints(), 17);
    assert_eq!(Layout::builtin("HALPE_26").unwrap().num_keypoints(), 26);

    // design.md: BODY_25 keypoint 0 is the nose landmark, 4 (right wrist) is SMPL joint 21.
    let nose = b25.attachment(0).unwrap();
    assert_eq!(nose.len(), 1);
    assert_eq!(nose[0].target, AttachTarget::Landmark("nose".to_string()));
    let rwrist = b25.find_keypoint(b25.keypoint_name(4).unwrap()).unwrap();
    assert_eq!(rwrist, 4);
    assert_eq!(b25.attachment(4).unwrap()[0].target, AttachTarget::Joint(21));
    for k in 0..25 {
        let sum: f64 = b25.attachment(k).unwrap().iter().map(|t| t.coef).sum();
        assert!((sum - 1.0).abs() < 1e-9, "keypoint {} coefficients sum to {}", k, sum);
        assert!(b25.weight(k).unwrap() >= 0.0);
    }
    let edges = b25.edges().unwrap();
    assert!(edges.len() >= 20);
    assert!(edges.iter().all(|&(p, c)| p < 25 && c < 25 && p != c));

    let e = Layout::builtin("BODY_99").unwrap_err();
    assert_eq!(e.code(), ErrorCode::NotFound);
    assert!(e.message().contains("BODY_25"), "lists the valid names: {}", e.message());
}

fn kp(name: &str, attach: Vec<AttachTerm>) -> KeypointDesc {
    KeypointDesc { name: name.to_string(), weight: 1.0, attach }
}

#[test]
fn custom_layout_round_trips_and_is_validated() {
    let mid = vec![
        AttachTerm::joint(16).with_coef(0.5),
        AttachTerm { target: AttachTarget::Joint(17), coef: 0.5, offset: [0.0; 3], frame: None },
    ];
    let desc = LayoutDesc {
        name: Some("mine".to_string()),
        keypoints: vec![
            kp("pelvis", vec![AttachTerm::joint(0)]),
            kp("nose", vec![AttachTerm::landmark("nose")]),
            kp("mid_shoulder", mid.clone()),
        ],
        edges: vec![(0, 2), (2, 1)],
    };
    let l = Layout::custom(&desc).unwrap();
    assert_eq!(l.name(), "mine");
    assert_eq!(l.keypoint_names(), vec!["pelvis", "nose", "mid_shoulder"]);
    assert_eq!(l.edges().unwrap(), vec![(0, 2), (2, 1)]);
    assert_eq!(l.attachment(2).unwrap(), mid);
    assert_eq!(l.attachment(1).unwrap(), vec![AttachTerm::landmark("nose")]);

    // A cycle is not a forest.
    let mut bad = desc.clone();
    bad.edges.push((1, 0));
    assert_eq!(Layout::custom(&bad).unwrap_err().code(), ErrorCode::Tree);
    // Coefficients must sum to 1.
    let mut bad = desc.clone();
    bad.keypoints[2].attach[1].coef = 0.7;
    assert_eq!(Layout::custom(&bad).unwrap_err().code(), ErrorCode::InvalidArgument);
    // Duplicate names.
    let mut bad = desc.clone();
    bad.keypoints[1].name = "pelvis".to_string();
    let e = Layout::custom(&bad).unwrap_err();
    assert_eq!(e.code(), ErrorCode::InvalidArgument);
    assert!(e.message().contains("pelvis"), "{}", e.message());
    // No keypoints at all.
    assert_eq!(Layout::custom(&LayoutDesc::default()).unwrap_err().code(), ErrorCode::InvalidArgument);
}

#[test]
fn offsets_round_trip_and_turn_with_their_frame() {
    // A knee 4 cm in front of its joint, carried by the left hip's frame (joint 1).
    let desc = LayoutDesc {
        name: None,
        keypoints: vec![
            kp("pelvis", vec![AttachTerm::joint(0)]),
            kp("knee_front", vec![AttachTerm::joint_offset(4, [0.0, 0.0, 0.04], Some(1))]),
        ],
        edges: vec![(0, 1)],
    };
    let l = Layout::custom(&desc).unwrap();
    assert_eq!(l.attachment(1).unwrap(), desc.keypoints[1].attach);
    assert_eq!(l.attachment(0).unwrap()[0].frame, None);

    let m = Model::new_default().unwrap();
    let mut p = BodyParams::default();
    p.pose[3] = std::f64::consts::FRAC_PI_2; // left hip flexed 90 degrees: +z turns to -y
    p.trans = [0.1, 0.2, 0.3];
    let kps = l.keypoints_on(&m, &p).unwrap();
    let posed = m.forward(&p).unwrap();
    let knee = posed.joints[4];
    let got = kps[1].unwrap();
    assert!((got[0] - knee[0]).abs() < 1e-12 && (got[1] - (knee[1] - 0.04)).abs() < 1e-12 && (got[2] - knee[2]).abs() < 1e-12);
    assert!((kps[0].unwrap()[1] - posed.joints[0][1]).abs() < 1e-12);

    let mut bad = desc.clone();
    bad.keypoints[1].attach[0].offset[0] = f64::NAN;
    assert_eq!(Layout::custom(&bad).unwrap_err().code(), ErrorCode::InvalidArgument);
    let mut bad = desc.clone();
    bad.keypoints[1].attach[0].frame = Some(1024);
    assert_eq!(Layout::custom(&bad).unwrap_err().code(), ErrorCode::InvalidArgument);
    // A frame the layout may name but this 24-joint model lacks: an error on use.
    let mut other = desc.clone();
    other.keypoints[1].attach[0].frame = Some(24);
    let l = Layout::custom(&other).unwrap();
    assert_eq!(l.keypoints_on(&m, &p).unwrap_err().code(), ErrorCode::InvalidArgument);
}
