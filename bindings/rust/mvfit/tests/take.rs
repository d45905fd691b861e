//! Whole-take refinement through the safe API: a short noisy synthetic take of
//! the embedded model, refined, read back; a gap; parameters; errors.

mod support;

use mvfit::{BodyParams, ErrorCode, Fitter, FitterOptions, Layout, Model, Take, TakeOptions, TakeParam};
use support::{dist, observe, ring_rig};

/// Frame f of a swaying, stepping body.
fn truth(f: usize) -> BodyParams {
    let s = (0.25 * f as f64).sin();
    let mut p = BodyParams { betas: vec![0.5, -0.3, 0.2], trans: [0.1 * (0.05 * f as f64).sin(), 0.0, 0.01 * f as f64], ..Default::default() };
    let mut set = |j: usize, v: [f64; 3]| p.pose[3 * j..3 * j + 3].copy_from_slice(&v);
    set(0, [0.0, 0.5, 0.0]);
    set(1, [-0.4 * s, 0.0, 0.0]);
    set(2, [0.4 * s, 0.0, 0.0]);
    set(4, [0.3 + 0.3 * s, 0.0, 0.0]);
    set(16, [0.0, 0.3 * s, -1.1]);
    set(17, [0.0, 0.3 * s, 1.1]);
    p
}

/// Deterministic noise in [-a, a].
fn noise(seed: &mut u64, a: f64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    a * (2.0 * ((*seed >> 11) as f64 / (1u64 << 53) as f64) - 1.0)
}

#[test]
fn a_refined_take_is_closer_to_the_truth_than_its_per_frame_fits() {
    let model = Model::new_default().unwrap();
    let layout = Layout::builtin("BODY_25").unwrap();
    let rig = ring_rig();
    let mut fitter = Fitter::new(&model, &FitterOptions::default()).unwrap();
    fitter.set_layout(&layout).unwrap();
    let o = TakeOptions { fps: 30.0, ..Default::default() };
    assert!(o.refine_shape);
    let mut take = Take::new(&fitter, Some(&rig), &o).unwrap();
    let (mut seed, mut before, mut truths) = (7u64, 0.0, Vec::new());
    let frames = 30;
    for f in 0..frames {
        let t = truth(f);
        let kp: Vec<[f64; 3]> = layout.keypoints_on(&model, &t).unwrap().into_iter().map(|p| p.unwrap()).collect();
        let mut obs = observe(&rig, &kp, 0.9);
        for o in obs.iter_mut() {
            o[0] += noise(&mut seed, 3.0);
            o[1] += noise(&mut seed, 3.0);
        }
        if f == 12 {
            take.add_frame(None, None).unwrap(); // a lost frame
        } else {
            let r = fitter.fit_2d(&rig, &obs, rig.num_cameras()).unwrap();
            before += r.keypoints().unwrap().iter().zip(kp.iter()).map(|(a, b)| dist(*a, *b)).sum::<f64>() / kp.len() as f64;
            take.add_frame(Some(&r), Some((&obs, rig.num_cameras()))).unwrap();
        }
        truths.push(kp);
    }
    assert_eq!(take.frames(), 0..frames);
    let s = take.refine(0..frames).unwrap();
    assert!(s.iterations > 0 && s.objective_after < s.objective_before, "{:?}", s);
    let mut after = 0.0;
    for f in 0..frames {
        if f == 12 {
            let gap = take.result(f).unwrap();
            assert_eq!(gap.summary().unwrap().keypoints_used, 0);
            continue;
        }
        let r = take.result(f).unwrap();
        after += r.keypoints().unwrap().iter().zip(truths[f].iter()).map(|(a, b)| dist(*a, *b)).sum::<f64>() / truths[f].len() as f64;
    }
    before /= (frames - 1) as f64;
    after /= (frames - 1) as f64;
    eprintln!("take: keypoints {:.2} -> {:.2} mm", 1e3 * before, 1e3 * after);
    assert!(after < 0.95 * before, "{} vs {}", after, before);
    let betas = take.betas().unwrap();
    assert_eq!(betas.len(), 10);
    assert_eq!(take.result(3).unwrap().params().unwrap().betas, betas, "one shape for the take");
    let offsets = take.keypoint_offsets().unwrap();
    assert_eq!(offsets.len(), 25);
    assert!(offsets[0][1].is_nan(), "the nose has no offset");
    assert!((offsets[12][1] - 0.05).abs() < 1e-12, "LHip 5 cm up: {:?}", offsets[12]);
    take.release(20).unwrap();
    assert_eq!(take.frames(), 18..frames);
    assert_eq!(take.result(5).unwrap_err().code(), ErrorCode::InvalidArgument);
}

#[test]
fn parameters_and_errors() {
    let model = Model::new_default().unwrap();
    let fitter = Fitter::new(&model, &FitterOptions::default()).unwrap();
    let mut take = Take::new(&fitter, None, &TakeOptions::default()).unwrap();
    assert_eq!(take.param(TakeParam::PoseAcceleration).unwrap(), 1e-2);
    take.set_param(TakeParam::MaxIter, 5.0).unwrap();
    assert_eq!(take.param(TakeParam::MaxIter).unwrap(), 5.0);
    take.set_param(TakeParam::LearnOffsets, 1.0).unwrap();
    assert_eq!(take.param(TakeParam::LearnOffsets).unwrap(), 1.0);
    assert_eq!(take.param(TakeParam::CutSpeed).unwrap(), 12.0);
    assert_eq!(take.param(TakeParam::CutTurn).unwrap(), 25.0);
    assert!(take.set_param(TakeParam::CutTurn, -1.0).is_err());
    assert_eq!(take.set_param(TakeParam::MaxIter, 2.5).unwrap_err().code(), ErrorCode::InvalidArgument);
    assert_eq!(TakeParam::ShapeBound.bounds().unwrap(), (0.0, 10.0));
    assert_eq!(TakeParam::Raw(99).bounds().unwrap_err().code(), ErrorCode::InvalidArgument);
    // 2D keypoints without a rig, an empty range, gaps only.
    let obs = vec![[0.0; 3]; 4 * 24];
    assert_eq!(take.add_frame(None, Some((&obs, 4))).unwrap_err().code(), ErrorCode::InvalidArgument);
    assert_eq!(take.refine(0..1).unwrap_err().code(), ErrorCode::InvalidArgument);
    take.add_frame(None, None).unwrap();
    assert_eq!(take.refine(0..1).unwrap_err().code(), ErrorCode::NoData);
    let bad = TakeOptions { fps: 0.0, ..Default::default() };
    assert_eq!(Take::new(&fitter, None, &bad).unwrap_err().code(), ErrorCode::InvalidArgument);
}
