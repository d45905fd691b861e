//! Confidence-weighted multi-view triangulation (mvfit/triangulate.h).
//!
//! 2D keypoints are `[[x, y, confidence]]` in pixels, laid out view-major: all
//! keypoints of view 0, then of view 1, ... (view v = camera v of the rig). An
//! observation with confidence <= 0 or non-finite x/y is absent.

use std::ptr::{self, NonNull};

use mvfit_sys as sys;

use crate::camera::Rig;
use crate::error::{check, Error, ErrorCode, Result};

/// Triangulation options. `Default` is the library's default (min 2 views,
/// min confidence 0.05, confidence-weighted, robust mode on, 15 px, 1 degree).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangulateOptions {
    pub min_views: i32,
    pub min_confidence: f64,
    /// Rows weighted by confidence (paper Eq. 1); false: classic DLT.
    pub weighted: bool,
    /// Drop the worst view while its reprojection error exceeds the threshold.
    pub robust: bool,
    pub robust_threshold_px: f64,
    pub min_ray_angle_deg: f64,
}

impl Default for TriangulateOptions {
    fn default() -> Self {
        let mut o = sys::mvfit_triangulate_options::default();
        // SAFETY: valid out struct; the version is the header's own, so this
        // cannot fail (the zeroed fallback would then be rejected by the library).
        unsafe { sys::mvfit_triangulate_options_init(&mut o, sys::MVFIT_TRIANGULATE_OPTIONS_VERSION) };
        TriangulateOptions {
            min_views: o.min_views,
            min_confidence: o.min_confidence,
            weighted: o.weighted != 0,
            robust: o.robust != 0,
            robust_threshold_px: o.robust_threshold_px,
            min_ray_angle_deg: o.min_ray_angle_deg,
        }
    }
}

impl TriangulateOptions {
    pub(crate) fn to_raw(self) -> sys::mvfit_triangulate_options {
        sys::mvfit_triangulate_options {
            version: sys::MVFIT_TRIANGULATE_OPTIONS_VERSION,
            min_views: self.min_views,
            min_confidence: self.min_confidence,
            weighted: self.weighted as i32,
            robust: self.robust as i32,
            robust_threshold_px: self.robust_threshold_px,
            min_ray_angle_deg: self.min_ray_angle_deg,
        }
    }
}

/// Why a keypoint was or was not triangulated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TriStatus {
    Ok,
    /// Fewer than min_views views above min_confidence.
    Missing,
    /// Rays (near) parallel: depth undetermined.
    Degenerate,
    BehindCamera,
    /// Robust mode: no min_views views agree within the threshold.
    Inconsistent,
    Unknown(i32),
}

impl TriStatus {
    fn from_raw(v: i32) -> TriStatus {
        let s = [
            (sys::MVFIT_TRI_OK, TriStatus::Ok),
            (sys::MVFIT_TRI_MISSING, TriStatus::Missing),
            (sys::MVFIT_TRI_DEGENERATE, TriStatus::Degenerate),
            (sys::MVFIT_TRI_BEHIND_CAMERA, TriStatus::BehindCamera),
            (sys::MVFIT_TRI_INCONSISTENT, TriStatus::Inconsistent),
        ];
        s.iter().find(|(c, _)| *c as i32 == v).map_or(TriStatus::Unknown(v), |(_, t)| *t)
    }
}

/// Per-keypoint diagnostics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangulatedInfo {
    /// Mean confidence of the views used; 0 unless Ok.
    pub confidence: f64,
    /// Mean reprojection error (px) over the views used; NaN unless Ok.
    pub reproj_error_px: f64,
    /// Bit v set: view v was used.
    pub view_mask: u64,
    pub views_used: u32,
    pub status: TriStatus,
}

/// A triangulated frame: one point (NaN unless Ok) and info per keypoint.
#[derive(Clone, Debug, Default)]
pub struct Triangulation {
    pub points: Vec<[f64; 3]>,
    raw_info: Vec<sys::mvfit_triangulated_info>,
}

impl Triangulation {
    /// From the library's buffers (one point and one info per keypoint).
    pub(crate) fn from_raw(points: Vec<[f64; 3]>, raw_info: Vec<sys::mvfit_triangulated_info>) -> Triangulation {
        Triangulation { points, raw_info }
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
    pub fn info(&self, keypoint: usize) -> TriangulatedInfo {
        let r = &self.raw_info[keypoint];
        TriangulatedInfo {
            confidence: r.confidence,
            reproj_error_px: r.reproj_error_px,
            view_mask: r.view_mask,
            views_used: r.views_used,
            status: TriStatus::from_raw(r.status),
        }
    }
    pub fn infos(&self) -> impl Iterator<Item = TriangulatedInfo> + '_ {
        (0..self.len()).map(move |k| self.info(k))
    }
    /// The points with their per-point confidence (0 where missing): the input
    /// a 3D fit takes.
    pub fn points_with_confidence(&self) -> Vec<[f64; 4]> {
        self.points
            .iter()
            .zip(&self.raw_info)
            .map(|(p, i)| {
                if i.status == sys::MVFIT_TRI_OK as i32 {
                    [p[0], p[1], p[2], i.confidence]
                } else {
                    [0.0, 0.0, 0.0, 0.0]
                }
            })
            .collect()
    }

    fn resize(&mut self, k: usize) {
        self.points.resize(k, [0.0; 3]);
        self.raw_info.resize(k, sys::mvfit_triangulated_info::default());
    }
}

/// Keypoints per view implied by a view-major buffer.
pub(crate) fn keypoints_per_view(len: usize, num_views: usize) -> Result<usize> {
    if num_views == 0 || len % num_views != 0 {
        return Err(Error::new(
            ErrorCode::Shape,
            format!("{} observations cannot be split into {} views", len, num_views),
        ));
    }
    Ok(len / num_views)
}

/// Triangulates one frame (allocates a workspace per call; use a
/// [`Triangulator`] for sequences). Thread-safe.
pub fn triangulate(
    rig: &Rig,
    keypoints: &[[f64; 3]],
    num_views: usize,
    options: &TriangulateOptions,
) -> Result<Triangulation> {
    let k = keypoints_per_view(keypoints.len(), num_views)?;
    let mut out = Triangulation::default();
    out.resize(k);
    let o = options.to_raw();
    // SAFETY: out buffers hold k entries, input holds num_views * k.
    check(unsafe {
        sys::mvfit_triangulate(
            out.points.as_mut_ptr() as *mut f64,
            out.raw_info.as_mut_ptr(),
            k,
            rig.as_ptr(),
            keypoints.as_ptr() as *const f64,
            num_views,
            k,
            &o,
        )
    })?;
    Ok(out)
}

/// A reusable triangulator (a copy of the rig's cameras and a workspace): runs
/// allocate nothing once the output has its size. One thread at a time (`Send`,
/// not `Sync`).
pub struct Triangulator {
    raw: NonNull<sys::mvfit_triangulator>,
}

// SAFETY: triangulate.h: "One thread at a time per handle"; moving it between
// threads is fine, &mut self methods enforce exclusive use.
unsafe impl Send for Triangulator {}

impl Drop for Triangulator {
    fn drop(&mut self) {
        // SAFETY: owned handle, last use.
        unsafe { sys::mvfit_triangulator_free(self.raw.as_ptr()) }
    }
}

impl Triangulator {
    pub fn new(rig: &Rig, options: &TriangulateOptions) -> Result<Triangulator> {
        let o = options.to_raw();
        let mut raw = ptr::null_mut();
        // SAFETY: valid arguments; the rig is copied.
        check(unsafe { sys::mvfit_triangulator_new(&mut raw, rig.as_ptr(), &o) })?;
        let raw = NonNull::new(raw)
            .ok_or_else(|| Error::new(ErrorCode::Internal, "mvfit returned a NULL triangulator"))?;
        Ok(Triangulator { raw })
    }

    pub fn set_options(&mut self, options: &TriangulateOptions) -> Result<()> {
        let o = options.to_raw();
        // SAFETY: exclusive access to the handle.
        check(unsafe { sys::mvfit_triangulator_set_options(self.raw.as_ptr(), &o) })
    }

    pub fn run(&mut self, keypoints: &[[f64; 3]], num_views: usize) -> Result<Triangulation> {
        let mut out = Triangulation::default();
        self.run_into(keypoints, num_views, &mut out)?;
        Ok(out)
    }

    /// As [`Triangulator::run`], reusing `out`'s buffers.
    pub fn run_into(&mut self, keypoints: &[[f64; 3]], num_views: usize, out: &mut Triangulation) -> Result<()> {
        let k = keypoints_per_view(keypoints.len(), num_views)?;
        out.resize(k);
        // SAFETY: out buffers hold k entries, input num_views * k; exclusive access.
        check(unsafe {
            sys::mvfit_triangulator_run(
                out.points.as_mut_ptr() as *mut f64,
                out.raw_info.as_mut_ptr(),
                k,
                self.raw.as_ptr(),
                keypoints.as_ptr() as *const f64,
                num_views,
                k,
            )
        })
    }
}
