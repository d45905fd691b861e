//! Models of any skeleton and whole-body layouts through the safe API: a
//! 52-joint SMPL-H-shaped model (the default body with finger joints, written by
//! tests/whole_body/make_hands.py in ctest's whole_body_hands fixture, path in
//! MVFIT_TEST_SMPLH), the layouts' parts and MMPose files.

mod support;

use std::ffi::CString;
use std::path::PathBuf;

use mvfit::{
    read_keypoint_file, write_glb, BodyParams, ErrorCode, Fitter, FitterOptions, GlbOptions, KeypointFormat, KeypointPart, KeypointReadOptions,
    KeypointSequence, Layout, Model, ModelParams,
};
use support::{dist, observe, ring_rig, tmp, whole_body_model};

/// The fixture's SMPL-H model; None (the suite reported Skipped) outside ctest.
fn smplh() -> Option<Model> {
    whole_body_model("smplh_hands.npz")
}

/// Body turned, elbows bent and fingers curled (SMPL-H: 22-36 left hand, 37-51 right).
fn truth(j: usize) -> ModelParams {
    let mut pose = vec![[0.0; 3]; j];
    pose[0] = [0.1, 0.5, 0.0];
    pose[16] = [0.0, 0.0, -0.9];
    pose[17] = [0.0, 0.0, 0.9];
    pose[18] = [0.0, -0.7, 0.0];
    pose[19] = [0.0, 0.6, 0.0];
    for f in 22..j {
        pose[f] = [0.0, 0.0, if f < 37 { -0.3 } else { 0.3 }];
    }
    ModelParams { betas: vec![0.5, -0.3], pose, trans: [0.03, 0.01, -0.05] }
}

/// make_hands.py's SMPL-X with a face (ctest's whole_body_face fixture), beside
/// the SMPL-H: 10 expression directions; a fit without face keypoints reports
/// the neutral face (10 zeros).
#[test]
fn an_smplx_face_model_reports_its_expression() {
    let p = match std::env::var_os("MVFIT_TEST_SMPLH").map(PathBuf::from) {
        Some(v) => v,
        None => return,
    };
    let model = Model::load(p.with_file_name("smplx_face.npz")).unwrap();
    assert_eq!(model.num_joints(), 55);
    assert_eq!(model.num_expression(), 10);
    let target = model.joints_any(&truth(55)).unwrap();
    let rig = ring_rig();
    let mut fitter = Fitter::new(&model, &FitterOptions::default()).unwrap();
    let r = fitter.fit_2d(&rig, &observe(&rig, &target, 0.9), rig.num_cameras()).unwrap();
    assert_eq!(r.expression().unwrap(), vec![0.0; 10]);
}

/// make_hands.py's SMPL-X with SMPL-X's own face embedding (--official): the
/// face points are landmarks inside triangles; the default body's are vertices.
#[test]
fn landmarks_report_their_triangles() {
    let p = match std::env::var_os("MVFIT_TEST_SMPLH").map(PathBuf::from) {
        Some(v) => v,
        None => return,
    };
    let model = Model::load(p.with_file_name("smplx_face_official.npz")).unwrap();
    let i = model.find_landmark("face_40").unwrap();
    let (v, w) = model.landmark_triangle(i).unwrap();
    assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12 && w[1] > 0.0 && w[2] > 0.0);
    let heaviest = (0..3).fold(0, |h, c| if w[c] > w[h] { c } else { h });
    assert_eq!(model.landmark_vertex(i).unwrap(), v[heaviest]);
    assert!(model.find_landmark("face_68").is_err(), "the official files have no pupils");
    assert!(model.landmark_triangle(model.num_landmarks()).is_err());
    let body = Model::new_default().unwrap();
    let nose = body.find_landmark("nose").unwrap();
    let n = body.landmark_vertex(nose).unwrap();
    assert_eq!(body.landmark_triangle(nose).unwrap(), ([n, n, n], [1.0, 0.0, 0.0]));
}

#[test]
fn a_52_joint_model_fits_and_reports_every_joint() {
    let model = match smplh() {
        Some(v) => v,
        None => return,
    };
    assert_eq!(model.num_joints(), 52);
    assert_eq!(model.joint_parents().unwrap().len(), 52);
    let t = truth(52);
    let target = model.joints_any(&t).unwrap();
    assert_eq!(target.len(), 52);
    let rig = ring_rig();
    let mut fitter = Fitter::new(&model, &FitterOptions::default()).unwrap();
    assert_eq!(fitter.num_keypoints(), 52, "the model's joints until a layout is set");
    let r = fitter.fit_2d(&rig, &observe(&rig, &target, 0.9), rig.num_cameras()).unwrap();

    let pose = r.pose().unwrap();
    assert_eq!(pose.len(), 52);
    assert_eq!(model.num_expression(), 0);
    assert!(r.expression().unwrap().is_empty(), "SMPL-H has no expression");
    let params = r.model_params().unwrap();
    assert_eq!(params.pose.iter().flatten().count(), 156);
    let joints = r.joints_any().unwrap();
    assert_eq!(joints.len(), 52);
    // The result's joints are the model evaluated at the fitted parameters:
    // the same LBS on the same doubles, so only rounding differs (~1e-15 m).
    let again = model.joints_any(&params).unwrap();
    let worst = joints.iter().zip(&again).map(|(a, b)| dist(*a, *b)).fold(0.0, f64::max);
    assert!(worst < 1e-9, "fit joints vs model at the fitted pose: {:e} m", worst);
    let posed = model.forward_any(&params).unwrap();
    assert_eq!(posed.vertices.len(), model.num_vertices());
    assert!(posed.joints.iter().zip(&joints).all(|(a, b)| dist(*a, *b) < 1e-9));
    // The fit found the synthetic frame (noise-free, 4 views): 0.42 mm achieved
    // (the priors' pull), 2 mm allowed for solver-tolerance drift.
    let err = joints.iter().zip(&target).map(|(a, b)| dist(*a, *b)).sum::<f64>() / 52.0;
    assert!(err < 0.002, "MPJPE {} m", err);
    eprintln!("52 joints: fit vs model {:e} m, MPJPE to the truth {:e} m", worst, err);

    // The 0.x fixed-size calls refuse the 52-joint model with a message.
    for e in [
        r.params().unwrap_err(),
        r.joints().unwrap_err(),
        r.easymocap().unwrap_err(),
        model.parents().unwrap_err(),
        model.joints(&BodyParams::default()).unwrap_err(),
        model.forward(&BodyParams::default()).unwrap_err(),
        Layout::builtin("BODY_25").unwrap().keypoints_on(&model, &BodyParams::default()).unwrap_err(),
    ] {
        assert!(matches!(e.code(), ErrorCode::BufferSize | ErrorCode::Shape), "{:?}", e);
        assert!(!e.message().is_empty(), "{:?}", e);
        eprintln!("refused: {:?}: {}", e.code(), e.message());
    }
    let e = model.forward(&BodyParams::default()).unwrap_err();
    assert!(e.message().contains("52 joints") && e.message().contains("forward_any"), "{}", e.message());
    // A pose of the wrong length is refused before the library reads it.
    let short = ModelParams { pose: vec![[0.0; 3]; 24], ..Default::default() };
    assert_eq!(model.joints_any(&short).unwrap_err().code(), ErrorCode::Shape);
    assert!(model.joints_any(&ModelParams::default()).is_ok(), "no pose rows: the zero pose");
    let (rh, _) = model.to_easymocap_any(&params).unwrap();
    assert_eq!(rh, pose[0]);

    // glTF: one 3J pose per frame; SMPL's 72 refused for this model.
    let glb = tmp("hands.glb");
    let flat: Vec<f64> = params.pose.iter().flatten().copied().collect();
    let opts = GlbOptions::default();
    write_glb(&glb, &model, &params.betas, &[flat.clone(), flat], &[params.trans; 2], &opts).unwrap();
    assert!(std::fs::metadata(&glb).unwrap().len() > 0);
    std::fs::remove_file(&glb).unwrap();
    let e = write_glb(&glb, &model, &[], &[[0.0f64; 72]], &[[0.0; 3]], &opts).unwrap_err();
    assert_eq!(e.code(), ErrorCode::Shape, "{}", e.message());
    assert!(!glb.exists());
}

#[test]
fn the_any_size_calls_match_the_fixed_ones_on_smpl() {
    let model = Model::new_default().unwrap();
    let mut b = BodyParams { betas: vec![0.4], trans: [0.1, 0.0, 0.2], ..Default::default() };
    b.pose[3 * 18 + 1] = -0.8;
    b.pose[0] = 0.3;
    let fixed = model.joints(&b).unwrap();
    let any = model.joints_any(&ModelParams::from(&b)).unwrap();
    assert_eq!(any.len(), 24);
    assert!(fixed.iter().zip(&any).all(|(a, c)| a == c));
    let layout = Layout::builtin("BODY_25").unwrap();
    assert_eq!(layout.keypoints_on(&model, &b).unwrap(), layout.keypoints_on_any(&model, &ModelParams::from(&b)).unwrap());
}

#[test]
fn whole_body_layouts_mark_their_parts() {
    let count = |l: &Layout, p: KeypointPart| l.parts().unwrap().iter().filter(|x| **x == p).count();
    let l = Layout::builtin("BODY_25_HANDS_FACE").unwrap();
    assert_eq!(l.num_keypoints(), 137);
    let parts = l.parts().unwrap();
    // OpenPose's order: the 25 body points, left hand, right hand, face.
    assert!(parts[..25].iter().all(|p| *p == KeypointPart::Body));
    assert!(parts[25..46].iter().all(|p| *p == KeypointPart::LeftHand));
    assert!(parts[46..67].iter().all(|p| *p == KeypointPart::RightHand));
    assert!(parts[67..].iter().all(|p| *p == KeypointPart::Face));
    for name in ["COCO_WHOLEBODY_133", "HALPE_136"] {
        let l = Layout::builtin(name).unwrap();
        assert_eq!((count(&l, KeypointPart::LeftHand), count(&l, KeypointPart::RightHand)), (21, 21), "{}", name);
        assert_eq!(count(&l, KeypointPart::Face), 68, "{}", name);
    }
    assert!(Layout::builtin_names().contains(&"COCO_WHOLEBODY_133"));
    let body = Layout::builtin("BODY_25").unwrap();
    assert_eq!(count(&body, KeypointPart::Body), 25);
}

/// An MMPose prediction file: a list of instances of `k` keypoints each.
fn mmpose_json(people: &[Vec<[f64; 3]>]) -> String {
    let inst: Vec<String> = people
        .iter()
        .map(|p| {
            let xy: Vec<String> = p.iter().map(|q| format!("[{:?},{:?}]", q[0], q[1])).collect();
            let sc: Vec<String> = p.iter().map(|q| format!("{:?}", q[2])).collect();
            format!("{{\"keypoints\":[{}],\"keypoint_scores\":[{}],\"bbox\":[[0,0,10,10]],\"bbox_score\":0.9}}", xy.join(","), sc.join(","))
        })
        .collect();
    format!("[{}]", inst.join(","))
}

#[test]
fn mmpose_files_read_as_through_the_c_api() {
    let people: Vec<Vec<[f64; 3]>> = (0..2)
        .map(|p| (0..26).map(|i| [100.5 + i as f64 + 300.0 * p as f64, 50.25 + 2.0 * i as f64, 0.5 + 0.01 * i as f64]).collect())
        .collect();
    let dir = tmp("mmpose");
    let cam = dir.join("cam0");
    std::fs::create_dir_all(&cam).unwrap();
    let file = cam.join("frame_000007.json");
    std::fs::write(&file, mmpose_json(&people)).unwrap();
    std::fs::write(cam.join("frame_000008.json"), mmpose_json(&people[..1])).unwrap();

    let opts = KeypointReadOptions { format: KeypointFormat::MmPose, ..Default::default() };
    let read = read_keypoint_file(&file, &opts).unwrap();
    assert_eq!(read, people, "the values written");
    assert_eq!(read_keypoint_file(&file, &KeypointReadOptions::default()).unwrap(), people, "detected as MMPose");

    // The C API directly.
    let c = CString::new(file.to_str().unwrap()).unwrap();
    let mut o = mvfit::sys::mvfit_keypoint_read_options::default();
    let mut flat = vec![0.0f64; 2 * 26 * 3];
    let (mut np, mut nk) = (0u32, 0u32);
    unsafe {
        assert_eq!(mvfit::sys::mvfit_keypoint_read_options_init(&mut o, mvfit::sys::MVFIT_KEYPOINT_READ_OPTIONS_VERSION), 0);
        o.format = mvfit::sys::MVFIT_KEYPOINTS_MMPOSE as i32;
        assert_eq!(mvfit::sys::mvfit_keypoints_read_file(flat.as_mut_ptr(), flat.len(), &mut np, &mut nk, c.as_ptr(), &o), 0);
    }
    assert_eq!((np, nk), (2, 26));
    assert_eq!(read.iter().flatten().flatten().copied().collect::<Vec<f64>>(), flat);

    // A folder of MMPose frames, as the other formats.
    let seq = KeypointSequence::read(&[&cam], &opts).unwrap();
    assert_eq!((seq.num_views(), seq.num_frames(), seq.num_keypoints()), (1, 2, 26));
    assert_eq!(seq.frame_number(0).unwrap(), 7);
    assert_eq!(seq.num_people(0, 0).unwrap(), 2);
    assert_eq!(seq.num_people(1, 0).unwrap(), 1);
    assert_eq!(seq.person(0, 0, 1).unwrap(), people[1]);

    // An OpenPose file read as MMPose is an error, not a silent empty frame.
    let op = dir.join("openpose.json");
    std::fs::write(&op, "{\"people\":[{\"pose_keypoints_2d\":[1,2,0.5]}]}").unwrap();
    assert!(read_keypoint_file(&op, &opts).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}
