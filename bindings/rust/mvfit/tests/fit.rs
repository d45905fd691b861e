//! Fitting through the safe API: synthetic frames from the embedded model.

mod support;

use std::sync::Arc;

use mvfit::{BodyParams, ErrorCode, FitParam, Fitter, FitterOptions, Layout, Model, NUM_JOINTS};
use support::{dist, observe, ring_rig};

/// A plausible, non-trivial pose: arms lowered and bent, one knee bent, turned.
fn truth() -> BodyParams {
    let mut p = BodyParams { betas: vec![0.8, -0.5, 0.3], trans: [0.05, 0.02, -0.1], ..Default::default() };
    let mut set = |j: usize, v: [f64; 3]| p.pose[3 * j..3 * j + 3].copy_from_slice(&v);
    set(0, [0.1, 0.6, 0.0]); // global: turned about y
    set(16, [0.0, 0.0, -0.9]); // left shoulder down
    set(17, [0.0, 0.0, 0.9]); // right shoulder down
    set(18, [0.0, -0.8, 0.0]); // left elbow
    set(19, [0.0, 0.6, 0.0]); // right elbow
    set(4, [0.7, 0.0, 0.0]); // left knee
    set(1, [-0.4, 0.0, 0.05]); // left hip flexed
    p
}

fn mpjpe(a: &[[f64; 3]; NUM_JOINTS], b: &[[f64; 3]; NUM_JOINTS]) -> f64 {
    a.iter().zip(b.iter()).map(|(x, y)| dist(*x, *y)).sum::<f64>() / NUM_JOINTS as f64
}

#[test]
fn options_and_params_have_the_library_defaults() {
    let o = FitterOptions::default();
    assert_eq!(o.num_betas, 10);
    assert!(o.use_boc && o.use_confidence && o.warm_start && o.robust_triangulation);
    let model = Model::new_default().unwrap();
    let mut f = Fitter::new(&model, &o).unwrap();
    assert_eq!(f.num_keypoints(), 24, "the model's joints until a layout is set");
    assert_eq!(f.param(FitParam::Stage1Bone).unwrap(), 100.0);
    assert_eq!(f.param(FitParam::Stage2Shape).unwrap(), 300.0);
    f.set_param(FitParam::Stage2PosePrior, 7.5).unwrap();
    assert_eq!(f.param(FitParam::Stage2PosePrior).unwrap(), 7.5);
    let (lo, hi) = FitParam::UseBoc.bounds().unwrap();
    assert_eq!((lo, hi), (0.0, 1.0));
    assert_eq!(f.set_param(FitParam::UseBoc, 2.0).unwrap_err().code(), ErrorCode::InvalidArgument);
    assert_eq!(f.set_param(FitParam::Tol, f64::NAN).unwrap_err().code(), ErrorCode::InvalidArgument);
    assert_eq!(f.param(FitParam::Raw(555)).unwrap_err().code(), ErrorCode::InvalidArgument);
    f.set_layout(&Layout::builtin("BODY_25").unwrap()).unwrap();
    assert_eq!(f.num_keypoints(), 25);
}

#[test]
fn fit_2d_recovers_a_synthetic_frame() {
    let model = Model::new_default().unwrap();
    let rig = ring_rig();
    let gt = truth();
    let joints = model.joints(&gt).unwrap();
    let obs = observe(&rig, &joints, 0.9);
    let mut fitter = Fitter::new(&model, &FitterOptions::default()).unwrap();
    let result = fitter.fit_2d(&rig, &obs, 4).unwrap();
    let fitted = result.joints().unwrap();
    let err = mpjpe(&fitted, &joints);
    let s = result.summary().unwrap();
    eprintln!("fit_2d: MPJPE to truth {:.2} mm, summary {:.2} mm, stages {:?} / {:?}", err * 1e3, s.mpjpe * 1e3,
        s.stages[0].status_name, s.stages[1].status_name);
    // Noise-free views of the model's own joints: the fit reproduces them to
    // within a centimetre on average (the priors pull slightly away from the data).
    assert!(err < 0.01, "MPJPE {} m", err);
    assert!(s.mpjpe < 0.01 && s.mpjpe >= 0.0);
    assert_eq!(s.keypoints_used, 24);
    // Ipopt's iterations are 0 when the pre-solve's point passed its acceptable test.
    assert!(s.stages[1].ran && s.stages[1].iterations + s.stages[1].presolve_iterations > 0);
    assert!(s.stages[1].status >= 0 || s.stages[1].status == -1, "stage 2: {}", s.stages[1].status_name);
    assert!(!s.warm);

    // Params give back the same joints through the model.
    let p = result.params().unwrap();
    assert_eq!(p.betas.len(), 10);
    let again = model.joints(&p).unwrap();
    assert!(mpjpe(&again, &fitted) < 1e-9);
    // The any-skeleton pose: J rows, the same values as params' 72.
    let pose = result.pose().unwrap();
    assert_eq!(pose.len(), model.num_joints());
    assert!(pose.iter().flatten().zip(p.pose.iter()).all(|(a, b)| a == b));
    // The targets are the triangulated joints.
    let (targets, conf) = result.targets().unwrap();
    assert_eq!(targets.len(), 24);
    assert!(targets.iter().zip(joints.iter()).all(|(t, j)| dist(*t, *j) < 1e-6));
    assert!(conf.iter().all(|&c| c > 0.0));
    assert_eq!(result.keypoints().unwrap().len(), 24);
    assert_eq!(result.vertices().unwrap().len(), model.num_vertices());
    // EasyMocap convention: poses[0..3] = 0, Rh = pose[0..3].
    let (rh, th, poses) = result.easymocap().unwrap();
    assert_eq!(&poses[..3], &[0.0; 3]);
    assert_eq!(&rh[..], &p.pose[..3]);
    let (rh2, th2) = model.to_easymocap(&p).unwrap();
    assert!(dist(rh, rh2) < 1e-12 && dist(th, th2) < 1e-12);

    // The next frame is warm; its borrowed last result matches.
    let second = fitter.fit_2d(&rig, &obs, 4).unwrap();
    assert!(second.summary().unwrap().warm);
    let last = fitter.last_result().unwrap();
    assert_eq!(last.joints().unwrap(), second.joints().unwrap());
}

#[test]
fn fit_3d_with_missing_keypoints() {
    let model = Model::new_default().unwrap();
    let gt = truth();
    let joints = model.joints(&gt).unwrap();
    let mut conf = vec![1.0; 24];
    conf[22] = 0.0; // a hand missing
    let mut fitter = Fitter::new(&model, &FitterOptions::default()).unwrap();
    let r = fitter.fit_3d(&joints, Some(&conf)).unwrap();
    let s = r.summary().unwrap();
    assert_eq!(s.keypoints_used, 23);
    let err = mpjpe(&r.joints().unwrap(), &joints);
    assert!(err < 0.01, "MPJPE {} m", err);
}

#[test]
fn fit_failures_give_codes_not_crashes() {
    let model = Model::new_default().unwrap();
    let rig = ring_rig();
    let mut fitter = Fitter::new(&model, &FitterOptions::default()).unwrap();
    let joints = model.joints(&BodyParams::default()).unwrap();
    // Everything missing.
    let e = fitter.fit_3d(&joints, Some(&[0.0; 24])).unwrap_err();
    assert_eq!(e.code(), ErrorCode::NoData, "{}", e);
    // One view only: nothing can be triangulated.
    let mut obs = observe(&rig, &joints, 0.9);
    for o in obs.iter_mut().skip(24) {
        o[2] = 0.0;
    }
    assert_eq!(fitter.fit_2d(&rig, &obs, 4).unwrap_err().code(), ErrorCode::NoData);
    // A NaN coordinate with a positive confidence is absent, as in triangulation:
    // keypoint 3 keeps its 3 other views.
    let mut obs = observe(&rig, &joints, 0.9);
    obs[3][0] = f64::NAN;
    let r = fitter.fit_2d(&rig, &obs, 4).unwrap();
    assert_eq!(r.summary().unwrap().keypoints_used, 24);
    drop(r);
    fitter.reset().unwrap();
    // Wrong keypoint count for the layout.
    let obs = observe(&rig, &joints[..20], 0.9);
    assert_eq!(fitter.fit_2d(&rig, &obs, 4).unwrap_err().code(), ErrorCode::Shape);
    assert_eq!(fitter.fit_3d(&joints, Some(&[1.0; 3])).unwrap_err().code(), ErrorCode::Shape);
}

#[test]
fn fitters_in_threads_share_one_model() {
    let model = Arc::new(Model::new_default().unwrap());
    let rig = ring_rig();
    let handles: Vec<_> = (0..4)
        .map(|i| {
            let (model, rig) = (model.clone(), rig.clone());
            std::thread::spawn(move || {
                let mut gt = truth();
                gt.pose[3 * 16 + 2] = -0.5 - 0.1 * i as f64;
                let joints = model.joints(&gt).unwrap();
                let mut f = Fitter::new(&model, &FitterOptions::default()).unwrap();
                let r = f.fit_2d(&rig, &observe(&rig, &joints, 0.9), 4).unwrap();
                mpjpe(&r.joints().unwrap(), &joints)
            })
        })
        .collect();
    for h in handles {
        let err = h.join().unwrap();
        assert!(err < 0.01, "MPJPE {} m", err);
    }
}

