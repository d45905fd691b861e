//! The body model: loading, queries, LBS forward, saving (mvfit/model.h).

use std::path::Path;
use std::ptr::{self, NonNull};
use std::sync::Arc;

use mvfit_sys as sys;

use crate::error::{check, Error, ErrorCode, Result};
use crate::util::{borrowed_str, check_len, cpath, cstring};

/// SMPL's joint count.
pub const NUM_JOINTS: usize = sys::MVFIT_MODEL_NUM_JOINTS as usize;
/// Pose vector length: 24 joints x axis-angle.
pub const NUM_POSE_PARAMS: usize = sys::MVFIT_MODEL_NUM_POSE_PARAMS as usize;

/// Owns the C handle; shared by every clone of a [`Model`].
struct Handle(NonNull<sys::mvfit_model>);

// SAFETY: model.h: "an mvfit_model is immutable after creation. Any number of
// threads may use the same model at the same time", and it may be freed from any
// thread after its last use (which Arc guarantees).
unsafe impl Send for Handle {}
unsafe impl Sync for Handle {}

impl Drop for Handle {
    fn drop(&mut self) {
        // SAFETY: we own the handle and this is its last use.
        unsafe { sys::mvfit_model_free(self.0.as_ptr()) }
    }
}

/// An immutable SMPL-family body model. Cloning is cheap (reference counted) and
/// clones may be used from any number of threads at once.
#[derive(Clone)]
pub struct Model {
    handle: Arc<Handle>,
}

/// Counts and rest-pose extent of a model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelInfo {
    pub num_vertices: usize,
    pub num_faces: usize,
    pub num_joints: usize,
    pub num_betas: usize,
    pub num_landmarks: usize,
    pub num_pose_params: usize,
    /// The model has pose-corrective blend shapes (non-zero posedirs).
    pub has_pose_correctives: bool,
    /// Metres, extent along y of the template mesh.
    pub rest_height: f64,
    pub rest_min: [f64; 3],
    pub rest_max: [f64; 3],
}

/// Body parameters: shape `betas` (any count up to the model's), `pose` (72
/// axis-angle values, SMPL joint order, joint 0 = global orientation) and
/// translation `trans` in metres. `Default` is the mean shape in the zero pose.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyParams {
    pub betas: Vec<f64>,
    pub pose: [f64; NUM_POSE_PARAMS],
    pub trans: [f64; 3],
}

impl Default for BodyParams {
    fn default() -> Self {
        BodyParams { betas: Vec::new(), pose: [0.0; NUM_POSE_PARAMS], trans: [0.0; 3] }
    }
}

/// Parameters of a model of any skeleton: shape `betas` (any count up to the
/// model's), `pose` (one axis-angle row per joint, the model's joint order,
/// joint 0 = global orientation; exactly J rows, or none for the zero pose) and
/// translation `trans` in metres. `Default` is the mean shape in the zero pose.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelParams {
    pub betas: Vec<f64>,
    pub pose: Vec<[f64; 3]>,
    pub trans: [f64; 3],
}

impl From<&BodyParams> for ModelParams {
    fn from(p: &BodyParams) -> ModelParams {
        ModelParams {
            betas: p.betas.clone(),
            pose: p.pose.chunks(3).map(|r| [r[0], r[1], r[2]]).collect(),
            trans: p.trans,
        }
    }
}

/// Output of [`Model::forward_any`]: posed mesh vertices and the J posed joints.
#[derive(Clone, Debug)]
pub struct PosedModel {
    pub vertices: Vec<[f64; 3]>,
    pub joints: Vec<[f64; 3]>,
}

/// Output of [`Model::forward`]: posed mesh vertices and the 24 posed joints.
#[derive(Clone, Debug)]
pub struct Posed {
    pub vertices: Vec<[f64; 3]>,
    pub joints: [[f64; 3]; NUM_JOINTS],
}

impl Model {
    fn from_raw(raw: *mut sys::mvfit_model) -> Result<Model> {
        let p = NonNull::new(raw)
            .ok_or_else(|| Error::new(ErrorCode::Internal, "mvfit returned a NULL model without an error"))?;
        Ok(Model { handle: Arc::new(Handle(p)) })
    }

    /// Loads an SMPL-format `.npz` or an official SMPL / SMPL-H / SMPL-X `.pkl` (see model.h for the keys and every error code).
    pub fn load<P: AsRef<Path>>(path: P) -> Result<Model> {
        let c = cpath(path.as_ref())?;
        let mut raw = ptr::null_mut();
        // SAFETY: valid out-pointer and NUL-terminated path.
        check(unsafe { sys::mvfit_model_load(&mut raw, c.as_ptr()) })?;
        Model::from_raw(raw)
    }

    /// The embedded default body ("makehuman": MakeHuman's CC0 body, 10 shape directions, landmarks).
    pub fn new_default() -> Result<Model> {
        let mut raw = ptr::null_mut();
        // SAFETY: valid out-pointer.
        check(unsafe { sys::mvfit_model_new_default(&mut raw) })?;
        Model::from_raw(raw)
    }

    /// The raw handle, for calls through [`crate::sys`]; valid while `self` lives.
    pub fn as_ptr(&self) -> *const sys::mvfit_model {
        self.handle.0.as_ptr()
    }

    fn count(&self, f: unsafe extern "C" fn(*const sys::mvfit_model) -> i32) -> usize {
        // SAFETY: the handle is valid; counts cannot fail for a valid handle.
        let n = unsafe { f(self.as_ptr()) };
        if n < 0 {
            0
        } else {
            n as usize
        }
    }

    pub fn num_vertices(&self) -> usize {
        self.count(sys::mvfit_model_num_vertices)
    }
    pub fn num_faces(&self) -> usize {
        self.count(sys::mvfit_model_num_faces)
    }
    pub fn num_joints(&self) -> usize {
        self.count(sys::mvfit_model_num_joints)
    }
    pub fn num_betas(&self) -> usize {
        self.count(sys::mvfit_model_num_betas)
    }
    /// Expression directions (SMPL-X: 10 or 100; 0 for models without).
    pub fn num_expression(&self) -> usize {
        let mut n = 0usize;
        // SAFETY: a valid model and out pointer; the call fails only on NULL.
        let rc = unsafe { sys::mvfit_model_num_expression(&mut n, self.as_ptr()) };
        if rc == 0 { n } else { 0 }
    }
    pub fn num_landmarks(&self) -> usize {
        self.count(sys::mvfit_model_num_landmarks)
    }

    pub fn info(&self) -> Result<ModelInfo> {
        let mut i = sys::mvfit_model_info { version: sys::MVFIT_MODEL_INFO_VERSION, ..Default::default() };
        // SAFETY: valid handle and out struct with its version set.
        check(unsafe { sys::mvfit_model_get_info(self.as_ptr(), &mut i) })?;
        Ok(ModelInfo {
            num_vertices: i.num_vertices as usize,
            num_faces: i.num_faces as usize,
            num_joints: i.num_joints as usize,
            num_betas: i.num_betas as usize,
            num_landmarks: i.num_landmarks as usize,
            num_pose_params: i.num_pose_params as usize,
            has_pose_correctives: i.has_pose_correctives != 0,
            rest_height: i.rest_height,
            rest_min: i.rest_min,
            rest_max: i.rest_max,
        })
    }

    /// "makehuman" for the default model, the file stem for a loaded one.
    pub fn name(&self) -> &str {
        let mut p = ptr::null();
        // SAFETY: the string lives as long as the model, hence as long as &self.
        unsafe {
            if sys::mvfit_model_name(self.as_ptr(), &mut p) != 0 {
                return "";
            }
            borrowed_str(p)
        }
    }

    /// Triangles as vertex indices, counter-clockwise seen from outside.
    pub fn faces(&self) -> Result<Vec<[i32; 3]>> {
        let mut n = 0usize;
        // SAFETY: count query with a NULL buffer and capacity 0 is documented.
        check(unsafe { sys::mvfit_model_faces(self.as_ptr(), ptr::null_mut(), 0, &mut n) })?;
        let mut faces = vec![[0i32; 3]; n];
        // SAFETY: the buffer holds 3 * n int32 values.
        check(unsafe {
            sys::mvfit_model_faces(self.as_ptr(), faces.as_mut_ptr() as *mut i32, 3 * n, &mut n)
        })?;
        Ok(faces)
    }

    /// Parent of each joint; `parents()[0] == -1`. SMPL's 24 joints only (an
    /// error for other skeletons): see [`Model::joint_parents`].
    pub fn parents(&self) -> Result<[i32; NUM_JOINTS]> {
        let mut p = [0i32; NUM_JOINTS];
        // SAFETY: the buffer holds 24 values.
        check(unsafe { sys::mvfit_model_parents(self.as_ptr(), p.as_mut_ptr(), NUM_JOINTS) })?;
        Ok(p)
    }

    /// Parent of each of the model's J joints, any skeleton (-1 for the root).
    pub fn joint_parents(&self) -> Result<Vec<i32>> {
        let mut n = 0usize;
        // SAFETY: count query, then a buffer of n values.
        check(unsafe { sys::mvfit_model_joint_parents(ptr::null_mut(), 0, &mut n, self.as_ptr()) })?;
        let mut p = vec![0i32; n];
        check(unsafe { sys::mvfit_model_joint_parents(p.as_mut_ptr(), n, &mut n, self.as_ptr()) })?;
        Ok(p)
    }

    /// SMPL's name of joint `joint` ("pelvis", "left_hip", ...).
    pub fn joint_name(&self, joint: usize) -> Result<&'static str> {
        let mut p = ptr::null();
        let j = i32::try_from(joint).unwrap_or(i32::MAX);
        // SAFETY: static storage per model.h.
        unsafe {
            check(sys::mvfit_model_joint_name(self.as_ptr(), j, &mut p))?;
            Ok(borrowed_str(p))
        }
    }

    /// Index of the joint called `name`; ErrorCode::NotFound if none.
    pub fn find_joint(&self, name: &str) -> Result<usize> {
        let c = cstring(name, "joint name")?;
        let mut i = 0i32;
        // SAFETY: valid handle, string and out-pointer.
        check(unsafe { sys::mvfit_model_joint_find(self.as_ptr(), c.as_ptr(), &mut i) })?;
        Ok(i as usize)
    }

    /// Index of the landmark called `name` ("nose", "left_heel"...).
    pub fn find_landmark(&self, name: &str) -> Result<usize> {
        let c = cstring(name, "landmark name")?;
        let mut i = 0i32;
        // SAFETY: valid handle, string and out-pointer.
        check(unsafe { sys::mvfit_model_landmark_find(self.as_ptr(), c.as_ptr(), &mut i) })?;
        Ok(i as usize)
    }

    /// Name of landmark `index`.
    pub fn landmark_name(&self, index: usize) -> Result<&str> {
        let mut p = ptr::null();
        let i = i32::try_from(index).unwrap_or(i32::MAX);
        // SAFETY: the string lives as long as the model.
        unsafe {
            check(sys::mvfit_model_landmark_name(self.as_ptr(), i, &mut p))?;
            Ok(borrowed_str(p))
        }
    }

    /// Mesh vertex of landmark `index`.
    pub fn landmark_vertex(&self, index: usize) -> Result<usize> {
        let mut v = 0i32;
        let i = i32::try_from(index).unwrap_or(i32::MAX);
        // SAFETY: valid handle and out-pointer.
        check(unsafe { sys::mvfit_model_landmark_vertex(self.as_ptr(), i, &mut v) })?;
        Ok(v as usize)
    }

    /// The triangle landmark `index` lies in: its three mesh vertices and their
    /// barycentric weights (sum 1), the landmark being the weighted sum of the
    /// posed vertices (SMPL-X's face embedding). A vertex landmark gives
    /// `([v, v, v], [1, 0, 0])`.
    pub fn landmark_triangle(&self, index: usize) -> Result<([usize; 3], [f64; 3])> {
        let mut v = [0i32; 3];
        let mut w = [0f64; 3];
        // SAFETY: valid handle; both outputs hold 3 values.
        check(unsafe { sys::mvfit_model_landmark_triangle(v.as_mut_ptr(), w.as_mut_ptr(), self.as_ptr(), index) })?;
        Ok((v.map(|x| x as usize), w))
    }

    /// Err(Shape) unless the model has SMPL's 24 joints: the fixed-size (0.x)
    /// calls pass 72 pose values, which another skeleton would read past.
    pub(crate) fn require_smpl_joints(&self, call: &str, instead: &str) -> Result<()> {
        let j = self.num_joints();
        if j == NUM_JOINTS {
            return Ok(());
        }
        Err(Error::new(
            ErrorCode::Shape,
            format!(
                "{} takes SMPL's {} joints ({} pose values) but this model has {} joints ({} pose values): use {}",
                call, NUM_JOINTS, NUM_POSE_PARAMS, j, 3 * j, instead
            ),
        ))
    }

    /// The pose as the C API takes it: NULL for none (the zero pose), else
    /// exactly J rows.
    pub(crate) fn pose_ptr(&self, pose: &[[f64; 3]]) -> Result<*const f64> {
        if pose.is_empty() {
            return Ok(ptr::null());
        }
        check_len(pose.len(), self.num_joints(), "pose (rows, one per joint)")?;
        Ok(pose.as_ptr() as *const f64)
    }

    /// LBS forward for a model of any skeleton: the posed mesh and the J joints.
    pub fn forward_any(&self, params: &ModelParams) -> Result<PosedModel> {
        let mut posed = PosedModel { vertices: vec![[0.0; 3]; self.num_vertices()], joints: vec![[0.0; 3]; self.num_joints()] };
        let pose = self.pose_ptr(&params.pose)?;
        self.forward_raw(&params.betas, pose, &params.trans, &mut posed.vertices, &mut posed.joints)?;
        Ok(posed)
    }

    /// The J posed joints of a model of any skeleton (no pass over the mesh).
    pub fn joints_any(&self, params: &ModelParams) -> Result<Vec<[f64; 3]>> {
        let mut joints = vec![[0.0; 3]; self.num_joints()];
        let pose = self.pose_ptr(&params.pose)?;
        self.forward_raw(&params.betas, pose, &params.trans, &mut [], &mut joints)?;
        Ok(joints)
    }

    /// mvfit_model_forward; an empty output slice skips that output. `pose`
    /// is NULL or 3J values (checked by the callers).
    fn forward_raw(
        &self,
        betas: &[f64],
        pose: *const f64,
        trans: &[f64; 3],
        vertices: &mut [[f64; 3]],
        joints: &mut [[f64; 3]],
    ) -> Result<()> {
        fn out(b: &mut [[f64; 3]]) -> (*mut f64, usize) {
            if b.is_empty() {
                (ptr::null_mut(), 0)
            } else {
                (b.as_mut_ptr() as *mut f64, 3 * b.len())
            }
        }
        let ((vp, vcap), (jp, jcap)) = (out(vertices), out(joints));
        let bp = if betas.is_empty() { ptr::null() } else { betas.as_ptr() };
        // SAFETY: every pointer is valid for the length passed with it; pose
        // is NULL or 3J values.
        check(unsafe {
            sys::mvfit_model_forward(self.as_ptr(), bp, betas.len(), pose, trans.as_ptr(), vp, vcap, jp, jcap)
        })
    }

    /// LBS forward (as smplx's lbs()): the posed mesh and joints, translated.
    /// SMPL's 24 joints only (an error for other skeletons): see [`Model::forward_any`].
    pub fn forward(&self, params: &BodyParams) -> Result<Posed> {
        let mut posed = Posed { vertices: vec![[0.0; 3]; self.num_vertices()], joints: [[0.0; 3]; NUM_JOINTS] };
        self.forward_into(params, Some(&mut posed.vertices), Some(&mut posed.joints))?;
        Ok(posed)
    }

    /// The 24 posed joints only (no pass over the mesh); SMPL's 24 joints only
    /// (see [`Model::joints_any`]).
    pub fn joints(&self, params: &BodyParams) -> Result<[[f64; 3]; NUM_JOINTS]> {
        let mut j = [[0.0; 3]; NUM_JOINTS];
        self.forward_into(params, None, Some(&mut j))?;
        Ok(j)
    }

    /// LBS forward into caller buffers (either may be None to skip it); `vertices`
    /// must have exactly num_vertices() entries.
    pub fn forward_into(
        &self,
        params: &BodyParams,
        vertices: Option<&mut [[f64; 3]]>,
        joints: Option<&mut [[f64; 3]; NUM_JOINTS]>,
    ) -> Result<()> {
        self.require_smpl_joints("Model::forward / joints (BodyParams)", "forward_any with ModelParams")?;
        let vertices = match vertices {
            Some(v) => {
                check_len(v.len(), self.num_vertices(), "vertices buffer")?;
                v
            }
            None => &mut [],
        };
        let joints: &mut [[f64; 3]] = match joints {
            Some(j) => &mut j[..],
            None => &mut [],
        };
        self.forward_raw(&params.betas, params.pose.as_ptr(), &params.trans, vertices, joints)
    }

    /// Writes the model as an SMPL-format `.npz` (atomically: temp file + rename).
    pub fn save_npz<P: AsRef<Path>>(&self, path: P) -> Result<()> {
        let c = cpath(path.as_ref())?;
        // SAFETY: valid handle and path.
        check(unsafe { sys::mvfit_model_save_npz(self.as_ptr(), c.as_ptr()) })
    }
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model")
            .field("name", &self.name())
            .field("num_vertices", &self.num_vertices())
            .field("num_betas", &self.num_betas())
            .finish()
    }
}
