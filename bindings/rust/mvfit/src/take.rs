//! Whole-take refinement after the per-frame fits (mvfit/take.h): one shape
//! for the take, smooth motion, robust 3D and 2D data, gaps filled.

use std::ptr::{self, NonNull};

use mvfit_sys as sys;

use crate::camera::Rig;
use crate::error::{check, Error, ErrorCode, Result};
use crate::fit::{FitResult, Fitter};
use crate::triangulate::keypoints_per_view;

/// Creation-time options. `Default` is the library's default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TakeOptions {
    /// One shape estimated over the take (else the per-frame fits' mean shape is kept).
    pub refine_shape: bool,
    /// The take's frame rate (the smoothness terms are in physical units).
    pub fps: f64,
    /// Worker threads for the frames (0: the hardware's, at most 8).
    pub threads: u32,
}

impl Default for TakeOptions {
    fn default() -> Self {
        let mut o = sys::mvfit_take_options::default();
        // SAFETY: valid out struct; the header's own version is always known.
        unsafe { sys::mvfit_take_options_init(&mut o, sys::MVFIT_TAKE_OPTIONS_VERSION) };
        TakeOptions { refine_shape: o.refine_shape != 0, fps: o.fps, threads: o.threads }
    }
}

impl TakeOptions {
    fn to_raw(self) -> sys::mvfit_take_options {
        let mut o = sys::mvfit_take_options::default();
        // SAFETY: as in Default.
        unsafe { sys::mvfit_take_options_init(&mut o, sys::MVFIT_TAKE_OPTIONS_VERSION) };
        o.refine_shape = self.refine_shape as i32;
        o.fps = self.fps;
        o.threads = self.threads;
        o
    }
}

/// The refinement's weights and limits (mvfit_take_param, pinned numbers).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TakeParam {
    PosePrior,
    Shape,
    Keypoints,
    KeypointSigmaMm,
    Reprojection,
    ReprojectionSigmaPx,
    PoseVelocity,
    PoseAcceleration,
    TransVelocity,
    TransAcceleration,
    ShapeBound,
    MaxIter,
    Tol,
    IrlsRounds,
    LearnOffsets,
    OffsetSigmaMm,
    OffsetBoundMm,
    /// m/s: a faster root move from the previous fitted frame is a cut (no smoothing across it; 0: never).
    CutSpeed,
    /// rad/s: likewise for the root's turn.
    CutTurn,
    /// The 3D term's factor, in [0, 1], for a keypoint seen in two or more views of the 2D term.
    KeypointsWith2d,
    Raw(i32),
}

impl TakeParam {
    pub fn raw(self) -> i32 {
        use TakeParam::*;
        (match self {
            PosePrior => sys::MVFIT_TAKE_PARAM_POSE_PRIOR,
            Shape => sys::MVFIT_TAKE_PARAM_SHAPE,
            Keypoints => sys::MVFIT_TAKE_PARAM_KEYPOINTS,
            KeypointSigmaMm => sys::MVFIT_TAKE_PARAM_KEYPOINT_SIGMA_MM,
            Reprojection => sys::MVFIT_TAKE_PARAM_REPROJECTION,
            ReprojectionSigmaPx => sys::MVFIT_TAKE_PARAM_REPROJECTION_SIGMA_PX,
            PoseVelocity => sys::MVFIT_TAKE_PARAM_POSE_VELOCITY,
            PoseAcceleration => sys::MVFIT_TAKE_PARAM_POSE_ACCELERATION,
            TransVelocity => sys::MVFIT_TAKE_PARAM_TRANS_VELOCITY,
            TransAcceleration => sys::MVFIT_TAKE_PARAM_TRANS_ACCELERATION,
            ShapeBound => sys::MVFIT_TAKE_PARAM_SHAPE_BOUND,
            MaxIter => sys::MVFIT_TAKE_PARAM_MAX_ITER,
            Tol => sys::MVFIT_TAKE_PARAM_TOL,
            IrlsRounds => sys::MVFIT_TAKE_PARAM_IRLS_ROUNDS,
            LearnOffsets => sys::MVFIT_TAKE_PARAM_LEARN_OFFSETS,
            OffsetSigmaMm => sys::MVFIT_TAKE_PARAM_OFFSET_SIGMA_MM,
            OffsetBoundMm => sys::MVFIT_TAKE_PARAM_OFFSET_BOUND_MM,
            CutSpeed => sys::MVFIT_TAKE_PARAM_CUT_SPEED,
            CutTurn => sys::MVFIT_TAKE_PARAM_CUT_TURN,
            KeypointsWith2d => sys::MVFIT_TAKE_PARAM_KEYPOINTS_WITH_2D,
            Raw(v) => return v,
        }) as i32
    }

    /// The accepted range, inclusive.
    pub fn bounds(self) -> Result<(f64, f64)> {
        let (mut lo, mut hi) = (0.0, 0.0);
        // SAFETY: plain out-parameters.
        check(unsafe { sys::mvfit_take_param_bounds(&mut lo, &mut hi, self.raw()) })?;
        Ok((lo, hi))
    }
}

/// What a refinement did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TakeSummary {
    pub iterations: i32,
    pub factorizations: i32,
    /// Stopped on the tolerance (or at a minimum), not at the iteration limit.
    pub converged: bool,
    pub objective_before: f64,
    pub objective_after: f64,
    pub seconds: f64,
    pub factor_seconds: f64,
    pub eval_seconds: f64,
}

/// One person's frames, refined together. Used by one thread at a time
/// (take.h); may move between threads.
pub struct Take {
    raw: NonNull<sys::mvfit_take>,
}

// SAFETY: take.h: "a take is used by one thread at a time"; nothing in it is
// bound to the creating thread.
unsafe impl Send for Take {}

impl Drop for Take {
    fn drop(&mut self) {
        // SAFETY: owned handle, last use.
        unsafe { sys::mvfit_take_free(self.raw.as_ptr()) }
    }
}

impl Take {
    /// A take for the fitter's model, layout, prior and shape size (copied);
    /// `rig`: the cameras of the 2D keypoints given to [`Take::add_frame`], or
    /// `None` for 3D data only.
    pub fn new(fitter: &Fitter, rig: Option<&Rig>, options: &TakeOptions) -> Result<Take> {
        let o = options.to_raw();
        let mut raw = ptr::null_mut();
        // SAFETY: valid handles (or NULL rig); the take copies what it needs.
        check(unsafe { sys::mvfit_take_new(&mut raw, fitter.as_ptr(), rig.map_or(ptr::null(), |r| r.as_ptr()), &o) })?;
        let raw = NonNull::new(raw).ok_or_else(|| Error::new(ErrorCode::Internal, "mvfit returned a NULL take"))?;
        Ok(Take { raw })
    }

    /// Appends the next frame: its per-frame result (`None`: a frame that could
    /// not be fitted, a gap) and its 2D detections `[view][keypoint][x, y, c]`.
    pub fn add_frame(&mut self, fit: Option<&FitResult>, keypoints: Option<(&[[f64; 3]], usize)>) -> Result<()> {
        let (kp, views, k) = match keypoints {
            Some((kp, views)) => (kp.as_ptr() as *const f64, views, keypoints_per_view(kp.len(), views)?),
            None => (ptr::null(), 0, 0),
        };
        // SAFETY: the buffer holds views * k observations; the result handle is valid.
        check(unsafe { sys::mvfit_take_add_frame(self.raw.as_ptr(), fit.map_or(ptr::null(), |r| r.as_ptr()), kp, views, k) })
    }

    /// The frames held: `first..end` (numbered from 0 in the order added).
    pub fn frames(&self) -> std::ops::Range<usize> {
        let (mut first, mut end) = (0usize, 0usize);
        // SAFETY: valid handle.
        unsafe { sys::mvfit_take_frames(&mut first, &mut end, self.raw.as_ptr()) };
        first..end
    }

    /// Refines `range` together (the frames around it are fixed context).
    pub fn refine(&mut self, range: std::ops::Range<usize>) -> Result<TakeSummary> {
        let mut s = sys::mvfit_take_summary { version: sys::MVFIT_TAKE_SUMMARY_VERSION, ..Default::default() };
        let count = range.end.saturating_sub(range.start);
        // SAFETY: valid handle and summary.
        check(unsafe { sys::mvfit_take_refine(&mut s, self.raw.as_ptr(), range.start, count) })?;
        Ok(TakeSummary {
            iterations: s.iterations,
            factorizations: s.factorizations,
            converged: s.converged != 0,
            objective_before: s.objective_before,
            objective_after: s.objective_after,
            seconds: s.seconds,
            factor_seconds: s.factor_seconds,
            eval_seconds: s.eval_seconds,
        })
    }

    /// From now on the shape stays as it is.
    pub fn hold_shape(&mut self) -> Result<()> {
        // SAFETY: valid handle.
        check(unsafe { sys::mvfit_take_hold_shape(self.raw.as_ptr()) })
    }

    /// The take's one shape.
    pub fn betas(&self) -> Result<Vec<f64>> {
        let mut n = 0usize;
        // SAFETY: count query, then a sized buffer.
        check(unsafe { sys::mvfit_take_betas(ptr::null_mut(), 0, &mut n, self.raw.as_ptr()) })?;
        let mut b = vec![0.0; n];
        check(unsafe { sys::mvfit_take_betas(b.as_mut_ptr(), n, &mut n, self.raw.as_ptr()) })?;
        Ok(b)
    }

    /// Each layout keypoint's offset in use (metres, in its frame joint's axes;
    /// NaN for a keypoint without one): the layout's, or the learned one with
    /// `TakeParam::LearnOffsets` after a refinement.
    pub fn keypoint_offsets(&self) -> Result<Vec<[f64; 3]>> {
        let mut n = 0usize;
        // SAFETY: count query, then a buffer of n rows.
        check(unsafe { sys::mvfit_take_keypoint_offsets(ptr::null_mut(), 0, &mut n, self.raw.as_ptr()) })?;
        let mut rows = vec![[0.0f64; 3]; n];
        check(unsafe {
            sys::mvfit_take_keypoint_offsets(rows.as_mut_ptr() as *mut f64, n, &mut n, self.raw.as_ptr())
        })?;
        Ok(rows)
    }

    /// Frame `frame`'s current estimate as an ordinary fit result.
    pub fn result(&mut self, frame: usize) -> Result<FitResult> {
        let mut raw = ptr::null_mut();
        // SAFETY: valid handle; a new result is ours.
        check(unsafe { sys::mvfit_take_result(&mut raw, self.raw.as_ptr(), frame) })?;
        let raw = NonNull::new(raw).ok_or_else(|| Error::new(ErrorCode::Internal, "mvfit returned no result"))?;
        Ok(FitResult::from_raw(raw))
    }

    /// Drops the frames before `before` (but two kept as context).
    pub fn release(&mut self, before: usize) -> Result<()> {
        // SAFETY: valid handle.
        check(unsafe { sys::mvfit_take_release(self.raw.as_ptr(), before) })
    }

    pub fn set_param(&mut self, param: TakeParam, value: f64) -> Result<()> {
        // SAFETY: valid handle.
        check(unsafe { sys::mvfit_take_set_param(self.raw.as_ptr(), param.raw(), value) })
    }

    pub fn param(&self, param: TakeParam) -> Result<f64> {
        let mut v = 0.0;
        // SAFETY: valid handle, read only.
        check(unsafe { sys::mvfit_take_get_param(&mut v, self.raw.as_ptr(), param.raw()) })?;
        Ok(v)
    }
}

impl std::fmt::Debug for Take {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Take").field("frames", &self.frames()).finish()
    }
}
