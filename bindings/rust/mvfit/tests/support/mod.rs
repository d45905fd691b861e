//! Shared by the integration tests: a synthetic 4-camera rig and projections.
#![allow(dead_code)]

use std::path::PathBuf;

use mvfit::{Camera, Rig};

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

/// Path of the shared real data, if it is there.
pub fn shared_data(rel: &str) -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../../shared/data").join(rel);
    if p.exists() {
        Some(p)
    } else {
        eprintln!("SKIP: {} is absent", p.display());
        None
    }
}
