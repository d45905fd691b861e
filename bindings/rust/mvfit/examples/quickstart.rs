//! Quickstart: the embedded model, a synthetic 4-camera rig, triangulation and a
//! two-stage fit of the synthetic frame.
//!
//!     cargo run -p mvfit --example quickstart
//!
//! (with MVFIT_LIB_DIR / LD_LIBRARY_PATH pointing at libmvfit, see docs/bindings.md)

use mvfit::{triangulate, BodyParams, Camera, Fitter, FitterOptions, Layout, Model, Rig, TriStatus, TriangulateOptions};

fn main() -> Result<(), mvfit::Error> {
    println!("mvfit {}", mvfit::version_string());

    // The embedded body model; a clone is a cheap shared handle.
    let model = Model::new_default()?;
    let info = model.info()?;
    println!(
        "model '{}': {} vertices, {} faces, {} betas, {} landmarks, {:.3} m tall",
        model.name(),
        info.num_vertices,
        info.num_faces,
        info.num_betas,
        info.num_landmarks,
        info.rest_height
    );

    // A pose: raise the left shoulder, bend the right elbow; a taller shape.
    let mut params = BodyParams { betas: vec![1.5], ..Default::default() };
    params.pose[16 * 3 + 2] = -0.8; // left_shoulder about z
    params.pose[19 * 3 + 1] = 1.2; // right_elbow about y
    let joints = model.joints(&params)?;

    // Four cameras around the person, built from plain structs.
    let cameras: Vec<Camera> = (0..4)
        .map(|i| {
            let a = i as f64 * std::f64::consts::FRAC_PI_2;
            Camera::look_at(&format!("cam{}", i), [3.0 * a.sin(), 1.0, 3.0 * a.cos()], [0.0; 3], [0.0, 1.0, 0.0], 1000.0, 1920, 1080)
        })
        .collect();
    let rig = Rig::new(&cameras)?;

    // Observe the joints in every view ([view][keypoint][x, y, confidence]), then
    // triangulate them back.
    let mut obs = Vec::new();
    for v in 0..rig.num_cameras() {
        for px in rig.project(v, &joints)? {
            obs.push([px[0], px[1], 0.9]);
        }
    }
    let tri = triangulate(&rig, &obs, rig.num_cameras(), &TriangulateOptions::default())?;
    let mut worst: f64 = 0.0;
    for (k, p) in tri.points.iter().enumerate() {
        assert_eq!(tri.info(k).status, TriStatus::Ok);
        let d = (0..3).map(|c| (p[c] - joints[k][c]).powi(2)).sum::<f64>().sqrt();
        worst = worst.max(d);
    }
    println!("triangulated {} joints from {} views, worst error {:.2e} m", tri.len(), rig.num_cameras(), worst);

    let layout = Layout::builtin("BODY_25")?;
    println!("layout {}: {} keypoints, {} edges", layout.name(), layout.num_keypoints(), layout.edges()?.len());

    // Fit the frame: triangulation, stage 1 (bone orientations), stage 2 (shape,
    // pose, translation). The fitter's keypoints are the model's 24 joints until a
    // layout is set with fitter.set_layout().
    let mut fitter = Fitter::new(&model, &FitterOptions::default())?;
    let result = fitter.fit_2d(&rig, &obs, rig.num_cameras())?;
    let fitted = result.joints()?;
    let err: f64 = fitted.iter().zip(joints.iter()).map(|(a, b)| (0..3).map(|c| (a[c] - b[c]).powi(2)).sum::<f64>().sqrt()).sum::<f64>() / 24.0;
    let s = result.summary()?;
    println!(
        "fit: MPJPE to truth {:.2} mm; stage 1 {} ({} it), stage 2 {} ({} it); {:.1} ms",
        err * 1e3,
        s.stages[0].status_name,
        s.stages[0].iterations,
        s.stages[1].status_name,
        s.stages[1].iterations,
        s.total_seconds * 1e3
    );
    let fitted_params = result.params()?;
    println!("fitted beta[0] = {:.2} (truth 1.50)", fitted_params.betas[0]);
    assert!(err < 0.02, "the fit should recover the synthetic joints");

    // Errors carry the library's code and message.
    match Model::load("/no/such/model.npz") {
        Err(e) => println!("expected error: {}", e),
        Ok(_) => unreachable!(),
    }
    Ok(())
}
