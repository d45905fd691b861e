//! Fitting the body model to multi-view keypoints (mvfit/fit.h).

use std::marker::PhantomData;
use std::path::Path;
use std::ptr::{self, NonNull};

use mvfit_sys as sys;

use crate::camera::Rig;
use crate::error::{check, Error, ErrorCode, Result};
use crate::layout::Layout;
use crate::model::{BodyParams, Model, ModelParams, NUM_JOINTS, NUM_POSE_PARAMS};
use crate::triangulate::keypoints_per_view;
use crate::util::{borrowed_str, check_len, cpath};

/// Creation-time options. `Default` is the library's default.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FitterOptions {
    /// Shape coefficients fitted (clipped to the model's; 0 = mean shape).
    pub num_betas: i32,
    /// Run stage 1 (bone orientations).
    pub use_boc: bool,
    /// Weight triangulation and terms by confidence.
    pub use_confidence: bool,
    pub robust_triangulation: bool,
    /// Start each frame from the previous result.
    pub warm_start: bool,
    /// > 0: average beta over the first N frames, then hold it.
    pub shape_frames: i32,
    /// Ipopt L-BFGS instead of Gauss-Newton Hessians.
    pub limited_memory: bool,
    /// Ipopt print level (0 = silent).
    pub print_level: i32,
}

impl Default for FitterOptions {
    fn default() -> Self {
        let mut o = sys::mvfit_fitter_options::default();
        // SAFETY: valid out struct; the header's own version is always known.
        unsafe { sys::mvfit_fitter_options_init(&mut o, sys::MVFIT_FITTER_OPTIONS_VERSION) };
        FitterOptions {
            num_betas: o.num_betas,
            use_boc: o.use_boc != 0,
            use_confidence: o.use_confidence != 0,
            robust_triangulation: o.robust_triangulation != 0,
            warm_start: o.warm_start != 0,
            shape_frames: o.shape_frames,
            limited_memory: o.limited_memory != 0,
            print_level: o.print_level,
        }
    }
}

impl FitterOptions {
    fn to_raw(self) -> sys::mvfit_fitter_options {
        sys::mvfit_fitter_options {
            version: sys::MVFIT_FITTER_OPTIONS_VERSION,
            num_betas: self.num_betas,
            use_boc: self.use_boc as i32,
            use_confidence: self.use_confidence as i32,
            robust_triangulation: self.robust_triangulation as i32,
            warm_start: self.warm_start as i32,
            shape_frames: self.shape_frames,
            limited_memory: self.limited_memory as i32,
            print_level: self.print_level,
        }
    }
}

/// Fitter parameters (weights, tolerances, switches), by the pinned C numbers;
/// see fit.h and docs/fitting.md. `Raw` reaches any other number, e.g. the
/// experimental range from 1000.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FitParam {
    Stage1PosePrior,
    Stage1Bone,
    Stage2PosePrior,
    Stage2Shape,
    Stage2Keypoints,
    TemporalPose,
    TemporalTrans,
    ShapeBound,
    Tol,
    AcceptableTol,
    AcceptableIter,
    MaxIterStage1,
    MaxIterStage2,
    MaxCpuTime,
    MinConfidence,
    RobustThresholdPx,
    UseBoc,
    UseConfidence,
    RobustTriangulation,
    WarmStart,
    BocWhenWarm,
    ShapeFrames,
    LimitedMemory,
    PrintLevel,
    AcceptableObjChange,
    WarmMultipliers,
    WarmMuInit,
    PresolveIter,
    PresolveTol,
    Stage2Reprojection,
    ReprojectionSigmaPx,
    /// The face stage (jaw and expression) on SMPL-X-like models, 0/1.
    Face,
    FaceExpressions,
    FaceExpressionPrior,
    FaceEyes,
    Raw(i32),
}

impl FitParam {
    pub fn raw(self) -> i32 {
        use FitParam::*;
        (match self {
            Stage1PosePrior => sys::MVFIT_PARAM_STAGE1_POSE_PRIOR,
            Stage1Bone => sys::MVFIT_PARAM_STAGE1_BONE,
            Stage2PosePrior => sys::MVFIT_PARAM_STAGE2_POSE_PRIOR,
            Stage2Shape => sys::MVFIT_PARAM_STAGE2_SHAPE,
            Stage2Keypoints => sys::MVFIT_PARAM_STAGE2_KEYPOINTS,
            TemporalPose => sys::MVFIT_PARAM_TEMPORAL_POSE,
            TemporalTrans => sys::MVFIT_PARAM_TEMPORAL_TRANS,
            ShapeBound => sys::MVFIT_PARAM_SHAPE_BOUND,
            Tol => sys::MVFIT_PARAM_TOL,
            AcceptableTol => sys::MVFIT_PARAM_ACCEPTABLE_TOL,
            AcceptableIter => sys::MVFIT_PARAM_ACCEPTABLE_ITER,
            MaxIterStage1 => sys::MVFIT_PARAM_MAX_ITER_STAGE1,
            MaxIterStage2 => sys::MVFIT_PARAM_MAX_ITER_STAGE2,
            MaxCpuTime => sys::MVFIT_PARAM_MAX_CPU_TIME,
            MinConfidence => sys::MVFIT_PARAM_MIN_CONFIDENCE,
            RobustThresholdPx => sys::MVFIT_PARAM_ROBUST_THRESHOLD_PX,
            UseBoc => sys::MVFIT_PARAM_USE_BOC,
            UseConfidence => sys::MVFIT_PARAM_USE_CONFIDENCE,
            RobustTriangulation => sys::MVFIT_PARAM_ROBUST_TRIANGULATION,
            WarmStart => sys::MVFIT_PARAM_WARM_START,
            BocWhenWarm => sys::MVFIT_PARAM_BOC_WHEN_WARM,
            ShapeFrames => sys::MVFIT_PARAM_SHAPE_FRAMES,
            LimitedMemory => sys::MVFIT_PARAM_LIMITED_MEMORY,
            PrintLevel => sys::MVFIT_PARAM_PRINT_LEVEL,
            AcceptableObjChange => sys::MVFIT_PARAM_ACCEPTABLE_OBJ_CHANGE,
            WarmMultipliers => sys::MVFIT_PARAM_WARM_MULTIPLIERS,
            WarmMuInit => sys::MVFIT_PARAM_WARM_MU_INIT,
            PresolveIter => sys::MVFIT_PARAM_PRESOLVE_ITER,
            PresolveTol => sys::MVFIT_PARAM_PRESOLVE_TOL,
            Stage2Reprojection => sys::MVFIT_PARAM_STAGE2_REPROJECTION,
            ReprojectionSigmaPx => sys::MVFIT_PARAM_REPROJECTION_SIGMA_PX,
            Face => sys::MVFIT_PARAM_FACE,
            FaceExpressions => sys::MVFIT_PARAM_FACE_EXPRESSIONS,
            FaceExpressionPrior => sys::MVFIT_PARAM_FACE_EXPRESSION_PRIOR,
            FaceEyes => sys::MVFIT_PARAM_FACE_EYES,
            Raw(v) => return v,
        }) as i32
    }

    /// The accepted range, inclusive.
    pub fn bounds(self) -> Result<(f64, f64)> {
        let (mut lo, mut hi) = (0.0, 0.0);
        // SAFETY: plain out-parameters.
        check(unsafe { sys::mvfit_fitter_param_bounds(&mut lo, &mut hi, self.raw()) })?;
        Ok((lo, hi))
    }
}

/// A fitter: one model, one layout, the state of a sequence. Used by one thread
/// at a time (`Send`, not `Sync`; methods take `&mut self`).
pub struct Fitter {
    raw: NonNull<sys::mvfit_fitter>,
    num_keypoints: usize,
    _model: Model,
}

// SAFETY: fit.h: "a fitter ... is used by one thread at a time"; &mut self on
// every call that touches it enforces that, and it may move between threads.
unsafe impl Send for Fitter {}

impl Drop for Fitter {
    fn drop(&mut self) {
        // SAFETY: owned handle, last use (this also frees its last result).
        unsafe { sys::mvfit_fitter_free(self.raw.as_ptr()) }
    }
}

impl Fitter {
    /// A fitter for `model` whose keypoints are the model's 24 joints until
    /// [`Fitter::set_layout`].
    pub fn new(model: &Model, options: &FitterOptions) -> Result<Fitter> {
        let o = options.to_raw();
        let mut raw = ptr::null_mut();
        // SAFETY: valid arguments; the fitter keeps the model alive itself.
        check(unsafe { sys::mvfit_fitter_new(&mut raw, model.as_ptr(), &o) })?;
        let raw = NonNull::new(raw).ok_or_else(|| Error::new(ErrorCode::Internal, "mvfit returned a NULL fitter"))?;
        let mut f = Fitter { raw, num_keypoints: 0, _model: model.clone() };
        f.refresh_num_keypoints()?;
        Ok(f)
    }

    fn refresh_num_keypoints(&mut self) -> Result<()> {
        let mut n = 0usize;
        // SAFETY: valid handle.
        check(unsafe { sys::mvfit_fitter_num_keypoints(&mut n, self.raw.as_ptr()) })?;
        self.num_keypoints = n;
        Ok(())
    }

    /// Binds a keypoint layout (copied); resets the sequence.
    pub fn set_layout(&mut self, layout: &Layout) -> Result<()> {
        // SAFETY: valid handles.
        check(unsafe { sys::mvfit_fitter_set_layout(self.raw.as_ptr(), layout.as_ptr()) })?;
        self.refresh_num_keypoints()
    }

    /// The raw handle, for calls through [`crate::sys`]; valid while `self` lives.
    pub fn as_ptr(&self) -> *const sys::mvfit_fitter {
        self.raw.as_ptr()
    }

    /// Keypoints per view (or per 3D frame) the fitter expects.
    pub fn num_keypoints(&self) -> usize {
        self.num_keypoints
    }

    pub fn set_param(&mut self, param: FitParam, value: f64) -> Result<()> {
        // SAFETY: valid handle.
        check(unsafe { sys::mvfit_fitter_set_param(self.raw.as_ptr(), param.raw(), value) })
    }

    pub fn param(&self, param: FitParam) -> Result<f64> {
        let mut v = 0.0;
        // SAFETY: valid handle, read only.
        check(unsafe { sys::mvfit_fitter_get_param(&mut v, self.raw.as_ptr(), param.raw()) })?;
        Ok(v)
    }

    /// Loads an SMPLify-style GMM pose prior (`.npz` with means, covars,
    /// weights); `None` restores the default prior (learned from CMU motion capture).
    pub fn load_pose_prior(&mut self, path: Option<&Path>) -> Result<()> {
        let c = path.map(cpath).transpose()?;
        // SAFETY: NULL or a valid path.
        check(unsafe { sys::mvfit_fitter_load_pose_prior(self.raw.as_ptr(), c.as_ref().map_or(ptr::null(), |c| c.as_ptr())) })
    }

    /// Forgets the sequence (next frame is cold, shape free).
    pub fn reset(&mut self) -> Result<()> {
        // SAFETY: valid handle.
        check(unsafe { sys::mvfit_fitter_reset(self.raw.as_ptr()) })
    }

    /// Turns a fit's return code and result into a Result. On MVFIT_ESOLVER the
    /// owned copy is dropped and the error returned; the diagnostics stay
    /// available from [`Fitter::last_result`].
    fn finish(rc: i32, raw: *mut sys::mvfit_fit_result) -> Result<FitResult> {
        if rc != 0 {
            let e = Error::from_last(rc);
            // SAFETY: a result produced alongside an error is still ours to free.
            unsafe { sys::mvfit_fit_result_free(raw) };
            return Err(e);
        }
        let raw = NonNull::new(raw).ok_or_else(|| Error::new(ErrorCode::Internal, "mvfit returned no result"))?;
        Ok(FitResult { raw })
    }

    /// Fits one frame of 2D keypoints, `[view][keypoint][x, y, confidence]` in
    /// pixels, view v = camera v of `rig`.
    pub fn fit_2d(&mut self, rig: &Rig, keypoints: &[[f64; 3]], num_views: usize) -> Result<FitResult> {
        let k = keypoints_per_view(keypoints.len(), num_views)?;
        let mut raw = ptr::null_mut();
        // SAFETY: the buffer holds num_views * k observations.
        let rc = unsafe {
            sys::mvfit_fitter_fit_2d(&mut raw, self.raw.as_ptr(), rig.as_ptr(), keypoints.as_ptr() as *const f64, num_views, k)
        };
        Fitter::finish(rc, raw)
    }

    /// Fits one frame of 3D keypoints (metres); `confidences` (<= 0: missing)
    /// default to 1.
    pub fn fit_3d(&mut self, keypoints: &[[f64; 3]], confidences: Option<&[f64]>) -> Result<FitResult> {
        if let Some(c) = confidences {
            check_len(c.len(), keypoints.len(), "confidences")?;
        }
        let mut raw = ptr::null_mut();
        // SAFETY: both buffers hold keypoints.len() entries.
        let rc = unsafe {
            sys::mvfit_fitter_fit_3d(
                &mut raw,
                self.raw.as_ptr(),
                keypoints.as_ptr() as *const f64,
                confidences.map_or(ptr::null(), |c| c.as_ptr()),
                keypoints.len(),
            )
        };
        Fitter::finish(rc, raw)
    }

    /// The fitter's last result (also after a failed stage), borrowed until the
    /// next call that takes `&mut self`.
    pub fn last_result(&self) -> Result<LastResult<'_>> {
        let mut p = ptr::null();
        // SAFETY: valid handle.
        check(unsafe { sys::mvfit_fitter_last_result(&mut p, self.raw.as_ptr()) })?;
        let raw = NonNull::new(p as *mut _).ok_or_else(|| Error::new(ErrorCode::Internal, "NULL last result"))?;
        Ok(LastResult { raw, _fitter: PhantomData })
    }
}

/// Ipopt's final status of a stage.
#[derive(Clone, Debug, PartialEq)]
pub struct StageInfo {
    /// False: the stage was skipped (BOC off, warm frame, no bones).
    pub ran: bool,
    /// Ipopt's ApplicationReturnStatus number (0 succeeded, 1 acceptable, -1 max iter...).
    pub status: i32,
    /// "Solve_Succeeded", ...
    pub status_name: String,
    /// Ipopt's iterations.
    pub iterations: i32,
    /// Iterations of the LM pre-solve before Ipopt (0: none).
    pub presolve_iterations: i32,
    pub seconds: f64,
    pub objective: f64,
    pub pose_prior: f64,
    pub bone: f64,
    pub shape: f64,
    pub keypoints: f64,
    pub temporal: f64,
}

/// Diagnostics of a fit.
#[derive(Clone, Debug, PartialEq)]
pub struct FitSummary {
    /// Metres: mean |fitted - target| over the keypoints used.
    pub mpjpe: f64,
    pub keypoints_used: usize,
    pub num_betas: usize,
    pub warm: bool,
    pub shape_held: bool,
    pub triangulation_seconds: f64,
    pub total_seconds: f64,
    pub stages: [StageInfo; 2],
}

/// Read access shared by owned ([`FitResult`]) and borrowed ([`LastResult`]) results.
macro_rules! result_methods {
    () => {
        /// Shape, pose (72, SMPL layout) and translation. SMPL's 24 joints only
        /// (the library's BufferSize error otherwise): see `model_params()`.
        pub fn params(&self) -> Result<BodyParams> {
            let mut n = 0usize;
            let mut p = BodyParams::default();
            // SAFETY: count query with betas NULL, then a sized buffer.
            check(unsafe {
                sys::mvfit_fit_result_params(self.raw.as_ptr(), ptr::null_mut(), 0, &mut n, ptr::null_mut(), ptr::null_mut())
            })?;
            p.betas = vec![0.0; n];
            check(unsafe {
                sys::mvfit_fit_result_params(
                    self.raw.as_ptr(),
                    p.betas.as_mut_ptr(),
                    n,
                    &mut n,
                    p.pose.as_mut_ptr(),
                    p.trans.as_mut_ptr(),
                )
            })?;
            Ok(p)
        }

        /// The fitted pose of a model of any skeleton: J joints x (x, y, z)
        /// axis-angle in the model's joint order (`params()` holds SMPL's 24 only).
        pub fn pose(&self) -> Result<Vec<[f64; 3]>> {
            let mut n = 0usize;
            // SAFETY: count query, then a buffer of n joints.
            check(unsafe { sys::mvfit_fit_result_pose(ptr::null_mut(), 0, &mut n, self.raw.as_ptr()) })?;
            let mut p = vec![[0.0f64; 3]; n];
            check(unsafe { sys::mvfit_fit_result_pose(p.as_mut_ptr() as *mut f64, n, &mut n, self.raw.as_ptr()) })?;
            Ok(p)
        }

        /// The fitted expression coefficients (SMPL-X's psi): the fitter's
        /// `FaceExpressions` values capped at the model's count, zeros when the
        /// face stage did not run; empty for a model without expressions.
        pub fn expression(&self) -> Result<Vec<f64>> {
            let mut n = 0usize;
            // SAFETY: count query, then a buffer of n values.
            check(unsafe { sys::mvfit_fit_result_expression(ptr::null_mut(), 0, &mut n, self.raw.as_ptr()) })?;
            let mut e = vec![0.0f64; n];
            check(unsafe { sys::mvfit_fit_result_expression(e.as_mut_ptr(), n, &mut n, self.raw.as_ptr()) })?;
            Ok(e)
        }

        /// Shape, pose (J rows) and translation of a model of any skeleton, as
        /// [`Model::forward_any`] takes them.
        pub fn model_params(&self) -> Result<ModelParams> {
            let mut n = 0usize;
            // SAFETY: count query with betas NULL, then a sized buffer; pose NULL.
            check(unsafe {
                sys::mvfit_fit_result_params(self.raw.as_ptr(), ptr::null_mut(), 0, &mut n, ptr::null_mut(), ptr::null_mut())
            })?;
            let mut p = ModelParams { betas: vec![0.0; n], pose: self.pose()?, trans: [0.0; 3] };
            check(unsafe {
                sys::mvfit_fit_result_params(
                    self.raw.as_ptr(),
                    p.betas.as_mut_ptr(),
                    n,
                    &mut n,
                    ptr::null_mut(),
                    p.trans.as_mut_ptr(),
                )
            })?;
            Ok(p)
        }

        /// EasyMocap's (Rh, Th, poses with [0..2] = 0). SMPL's 24 joints only
        /// (the library's BufferSize error otherwise): for other skeletons take
        /// `pose()` with its first row zeroed and Rh, Th from `to_easymocap_any`.
        pub fn easymocap(&self) -> Result<([f64; 3], [f64; 3], [f64; NUM_POSE_PARAMS])> {
            let (mut rh, mut th, mut poses) = ([0.0; 3], [0.0; 3], [0.0; NUM_POSE_PARAMS]);
            // SAFETY: fixed-size buffers.
            check(unsafe {
                sys::mvfit_fit_result_easymocap(self.raw.as_ptr(), rh.as_mut_ptr(), th.as_mut_ptr(), poses.as_mut_ptr())
            })?;
            Ok((rh, th, poses))
        }

        pub fn summary(&self) -> Result<FitSummary> {
            let mut s = sys::mvfit_fit_summary::default();
            // SAFETY: valid out struct; status names are owned by the result.
            check(unsafe { sys::mvfit_fit_result_summary(&mut s, self.raw.as_ptr()) })?;
            let stage = |i: &sys::mvfit_fit_stage_info| StageInfo {
                ran: i.ran != 0,
                status: i.status,
                status_name: unsafe { borrowed_str(i.status_name) }.to_string(),
                iterations: i.iterations,
                presolve_iterations: i.presolve_iterations,
                seconds: i.seconds,
                objective: i.objective,
                pose_prior: i.terms.pose_prior,
                bone: i.terms.bone,
                shape: i.terms.shape,
                keypoints: i.terms.keypoints,
                temporal: i.terms.temporal,
            };
            Ok(FitSummary {
                mpjpe: s.mpjpe,
                keypoints_used: s.keypoints_used.max(0) as usize,
                num_betas: s.num_betas.max(0) as usize,
                warm: s.warm != 0,
                shape_held: s.shape_held != 0,
                triangulation_seconds: s.triangulation_seconds,
                total_seconds: s.total_seconds,
                stages: [stage(&s.stage[0]), stage(&s.stage[1])],
            })
        }

        /// Fitted layout keypoints (NaN rows for unattached keypoints).
        pub fn keypoints(&self) -> Result<Vec<[f64; 3]>> {
            let mut n = 0usize;
            let rc = unsafe { sys::mvfit_fit_result_keypoints(self.raw.as_ptr(), ptr::null_mut(), 0, &mut n) };
            if rc != sys::MVFIT_EBUFSIZE {
                check(rc)?;
            }
            let mut out = vec![[0.0; 3]; n];
            // SAFETY: the buffer holds 3 * n doubles.
            check(unsafe { sys::mvfit_fit_result_keypoints(self.raw.as_ptr(), out.as_mut_ptr() as *mut f64, 3 * n, &mut n) })?;
            Ok(out)
        }

        /// The 3D targets the fit used (NaN where missing) and their confidences.
        pub fn targets(&self) -> Result<(Vec<[f64; 3]>, Vec<f64>)> {
            let mut n = 0usize;
            let rc = unsafe {
                sys::mvfit_fit_result_targets(self.raw.as_ptr(), ptr::null_mut(), ptr::null_mut(), 0, &mut n)
            };
            if rc != sys::MVFIT_EBUFSIZE {
                check(rc)?;
            }
            let (mut p, mut c) = (vec![[0.0; 3]; n], vec![0.0; n]);
            // SAFETY: buffers hold n keypoints.
            check(unsafe {
                sys::mvfit_fit_result_targets(self.raw.as_ptr(), p.as_mut_ptr() as *mut f64, c.as_mut_ptr(), n, &mut n)
            })?;
            Ok((p, c))
        }

        /// The J posed joints of a model of any skeleton.
        pub fn joints_any(&self) -> Result<Vec<[f64; 3]>> {
            let mut n = 0usize;
            // SAFETY: the pose's count query gives J; the buffer holds 3J doubles.
            check(unsafe { sys::mvfit_fit_result_pose(ptr::null_mut(), 0, &mut n, self.raw.as_ptr()) })?;
            let mut j = vec![[0.0f64; 3]; n];
            check(unsafe { sys::mvfit_fit_result_joints(self.raw.as_ptr(), j.as_mut_ptr() as *mut f64, 3 * n) })?;
            Ok(j)
        }

        /// The 24 posed joints. SMPL's 24 joints only (the library's BufferSize
        /// error otherwise): see `joints_any()`.
        pub fn joints(&self) -> Result<[[f64; 3]; NUM_JOINTS]> {
            let mut j = [[0.0; 3]; NUM_JOINTS];
            // SAFETY: 72 doubles.
            check(unsafe { sys::mvfit_fit_result_joints(self.raw.as_ptr(), j.as_mut_ptr() as *mut f64, 3 * NUM_JOINTS) })?;
            Ok(j)
        }

        /// The 24 joints then the layout's keypoints with `offsets` applied
        /// ([`crate::Offsets::apply`]); `layout` is the fitter's, None for the joints only.
        pub fn points_with_offsets(
            &self,
            offsets: &crate::Offsets,
            layout: Option<&crate::Layout>,
        ) -> Result<Vec<[f64; 3]>> {
            offsets.apply_result_raw(self.raw.as_ptr(), layout)
        }

        /// The posed mesh (computed on request).
        pub fn vertices(&self) -> Result<Vec<[f64; 3]>> {
            let mut n = 0usize;
            // SAFETY: count query (out NULL).
            check(unsafe { sys::mvfit_fit_result_vertices(self.raw.as_ptr(), ptr::null_mut(), 0, &mut n) })?;
            let mut v = vec![[0.0; 3]; n];
            // SAFETY: 3 * n doubles.
            check(unsafe { sys::mvfit_fit_result_vertices(self.raw.as_ptr(), v.as_mut_ptr() as *mut f64, 3 * n, &mut n) })?;
            Ok(v)
        }
    };
}

/// A fit's result, owned: independent of the fitter, may move between threads.
pub struct FitResult {
    raw: NonNull<sys::mvfit_fit_result>,
}

// SAFETY: fit.h: "result handles returned to the caller are independent and may
// move between threads". Not Sync: vertices are computed on request.
unsafe impl Send for FitResult {}

impl Drop for FitResult {
    fn drop(&mut self) {
        // SAFETY: owned handle, last use.
        unsafe { sys::mvfit_fit_result_free(self.raw.as_ptr()) }
    }
}

impl FitResult {
    result_methods!();

    /// Takes ownership of a result handle the library made.
    pub(crate) fn from_raw(raw: NonNull<sys::mvfit_fit_result>) -> FitResult {
        FitResult { raw }
    }

    /// The raw handle, for calls through [`crate::sys`]; valid while `self` lives.
    pub fn as_ptr(&self) -> *const sys::mvfit_fit_result {
        self.raw.as_ptr()
    }
}

/// The fitter's own last result, borrowed from it.
pub struct LastResult<'a> {
    raw: NonNull<sys::mvfit_fit_result>,
    _fitter: PhantomData<&'a Fitter>,
}

impl LastResult<'_> {
    result_methods!();
}

impl Model {
    /// EasyMocap's (Rh, Th) for any parameters of this model (see fit.h).
    pub fn to_easymocap(&self, params: &BodyParams) -> Result<([f64; 3], [f64; 3])> {
        // Only the global orientation (the first 3 values) is read: safe for any skeleton.
        self.easymocap_raw(&params.betas, params.pose.as_ptr(), &params.trans)
    }

    /// [`Model::to_easymocap`] for parameters of a model of any skeleton.
    pub fn to_easymocap_any(&self, params: &ModelParams) -> Result<([f64; 3], [f64; 3])> {
        let pose = self.pose_ptr(&params.pose)?;
        self.easymocap_raw(&params.betas, pose, &params.trans)
    }

    fn easymocap_raw(&self, betas: &[f64], pose: *const f64, trans: &[f64; 3]) -> Result<([f64; 3], [f64; 3])> {
        let (mut rh, mut th) = ([0.0; 3], [0.0; 3]);
        let bp = if betas.is_empty() { ptr::null() } else { betas.as_ptr() };
        // SAFETY: buffers sized as documented; pose NULL or at least 3 values.
        check(unsafe {
            sys::mvfit_params_to_easymocap(rh.as_mut_ptr(), th.as_mut_ptr(), self.as_ptr(), bp, betas.len(), pose, trans.as_ptr())
        })?;
        Ok((rh, th))
    }
}

impl std::fmt::Debug for FitResult {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FitResult").field("summary", &self.summary().ok()).finish()
    }
}

impl std::fmt::Debug for Fitter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fitter").field("num_keypoints", &self.num_keypoints).finish()
    }
}
