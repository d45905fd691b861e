//! Shared by the integration tests: a synthetic 4-camera rig and projections.
#![allow(dead_code)]

pub mod json;

use std::path::PathBuf;

use mvfit::{Camera, Model, Rig};

pub fn tmp(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{}-{}", std::process::id(), name))
}

pub fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Four cameras on a 3.5 m ring at 1.2 m height, looking at (0, 0, 0) (the
/// default body's pelvis region), 1280x720, f = 900 px.
pub fn ring_cameras() -> Vec<Camera> {
    (0..4)
        .map(|i| {
            let a = i as f64 * std::f64::consts::FRAC_PI_2 + 0.3;
            Camera::look_at(
                &format!("cam{:02}", i),
                [3.5 * a.sin(), 1.2, 3.5 * a.cos()],
                [0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                900.0,
                1280,
                720,
            )
        })
        .collect()
}

pub fn ring_rig() -> Rig {
    Rig::new(&ring_cameras()).unwrap()
}

/// Projects points into every view: [view][point][x, y, confidence] with the
/// given confidence.
pub fn observe(rig: &Rig, points: &[[f64; 3]], confidence: f64) -> Vec<[f64; 3]> {
    let mut obs = Vec::new();
    for v in 0..rig.num_cameras() {
        for px in rig.project(v, points).unwrap() {
            obs.push([px[0], px[1], confidence]);
        }
    }
    obs
}

/// Path of the shared real data (MVFIT_SHARED_DATA, else ../shared/data), if it is there. When it is
/// absent the test fails if MVFIT_REQUIRE_SHARED_DATA is set (CI); otherwise the
/// skip is written to MVFIT_SKIP_MARKER, so ctest reports the suite Skipped
/// (tests/common/run_skippable.sh), not Passed.
pub fn shared_data(rel: &str) -> Option<PathBuf> {
    let root = std::env::var_os("MVFIT_SHARED_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../../shared/data"));
    let p = root.join(rel);
    if p.exists() {
        return Some(p);
    }
    let required = std::env::var("MVFIT_REQUIRE_SHARED_DATA").map_or(false, |v| !v.is_empty() && v != "0");
    assert!(!required, "{} is absent and MVFIT_REQUIRE_SHARED_DATA is set", p.display());
    eprintln!("SKIP: {} is absent", p.display());
    if let Ok(marker) = std::env::var("MVFIT_SKIP_MARKER") {
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new().create(true).append(true).open(marker).expect("skip marker");
        writeln!(f, "Rust: {} is absent", p.display()).expect("skip marker");
    }
    None
}

/// A model written by ctest's whole-body fixtures (tests/whole_body/make_hands.py)
/// beside MVFIT_TEST_SMPLH: "smplh_hands.npz" (52 joints), "smplx_face.npz" (55
/// joints, 10 expression directions), ... None outside ctest (the skip is
/// written to MVFIT_SKIP_MARKER, so ctest reports the suite Skipped).
pub fn whole_body_model(file: &str) -> Option<Model> {
    let p = match std::env::var_os("MVFIT_TEST_SMPLH") {
        Some(p) => PathBuf::from(p).with_file_name(file),
        None => {
            eprintln!("SKIP: MVFIT_TEST_SMPLH is not set (ctest sets it)");
            if let Ok(marker) = std::env::var("MVFIT_SKIP_MARKER") {
                use std::io::Write;
                let mut f = std::fs::OpenOptions::new().create(true).append(true).open(marker).expect("skip marker");
                writeln!(f, "Rust: MVFIT_TEST_SMPLH is not set").expect("skip marker");
            }
            return None;
        }
    };
    Some(Model::load(&p).unwrap_or_else(|e| panic!("{}: {}", p.display(), e)))
}
