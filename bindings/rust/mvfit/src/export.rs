//! Writing meshes and animated glTF takes (mvfit/export.h).

use std::path::Path;
use std::ptr::{self, NonNull};

use mvfit_sys as sys;

use crate::error::{check, Error, ErrorCode, Result};
use crate::model::Model;
use crate::util::{check_len, cpath};

/// Mesh file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront OBJ, ASCII.
    Obj,
    /// PLY 1.0 binary little endian.
    Ply,
}

fn count_u32(n: usize, what: &str) -> Result<u32> {
    u32::try_from(n).map_err(|_| Error::new(ErrorCode::InvalidArgument, format!("too many {}", what)))
}

/// Writes a triangle mesh (atomically: the file is complete or absent).
pub fn write_mesh<P: AsRef<Path>>(path: P, format: MeshFormat, vertices: &[[f64; 3]], faces: &[[i32; 3]]) -> Result<()> {
    let c = cpath(path.as_ref())?;
    let fmt = match format {
        MeshFormat::Obj => sys::MVFIT_MESH_OBJ,
        MeshFormat::Ply => sys::MVFIT_MESH_PLY,
    } as i32;
    // SAFETY: both buffers hold the counts passed with them.
    check(unsafe {
        sys::mvfit_mesh_write(
            c.as_ptr(),
            fmt,
            vertices.as_ptr() as *const f64,
            count_u32(vertices.len(), "vertices")?,
            faces.as_ptr() as *const i32,
            count_u32(faces.len(), "faces")?,
        )
    })
}

/// Options of the glTF writers. `Default` is the library's default (Y-up, 30
/// fps, no expression).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlbOptions {
    /// The poses are in a Z-up world (Pose2Sim, Qualisys): rotate into glTF's Y-up.
    pub z_up: bool,
    pub fps: f64,
    /// Expression coefficients per frame, 0 to the model's
    /// [`Model::num_expression`]: the mesh carries that many of the model's
    /// expression directions as morph targets and the animation a weights track
    /// with each frame's values ([`GlbWriter::add_frames`]). Only [`GlbWriter`]
    /// takes a value above 0; [`write_glb`] and [`GlbSceneWriter`] refuse it
    /// (InvalidArgument).
    pub num_expression: usize,
}

impl Default for GlbOptions {
    fn default() -> Self {
        let mut o = sys::mvfit_glb_options::default();
        // SAFETY: valid out struct, the header's version.
        unsafe { sys::mvfit_glb_options_init(&mut o, sys::MVFIT_GLB_OPTIONS_VERSION) };
        GlbOptions { z_up: o.z_up != 0, fps: o.fps, num_expression: o.num_expression }
    }
}

impl GlbOptions {
    /// The C struct (the header's version).
    fn raw(&self) -> sys::mvfit_glb_options {
        sys::mvfit_glb_options {
            version: sys::MVFIT_GLB_OPTIONS_VERSION,
            z_up: self.z_up as u32,
            fps: self.fps,
            num_expression: self.num_expression,
        }
    }
}

/// `rows` (one per frame, `len` values each) as one C array; a row of another
/// length is a Shape error naming it (`what[i] (unit)`).
fn flatten_rows<Q: AsRef<[f64]>>(rows: &[Q], len: usize, what: &str, unit: &str) -> Result<Vec<f64>> {
    let mut flat = Vec::with_capacity(len * rows.len());
    for (i, r) in rows.iter().enumerate() {
        check_len(r.as_ref().len(), len, &format!("{}[{}] ({})", what, i, unit))?;
        flat.extend_from_slice(r.as_ref());
    }
    Ok(flat)
}

/// `poses` (3J values per frame) flattened, after checking `trans` has one row per pose.
fn flatten_poses<Q: AsRef<[f64]>>(poses: &[Q], trans: &[[f64; 3]], pose_len: usize) -> Result<Vec<f64>> {
    check_len(trans.len(), poses.len(), "trans (one per pose)")?;
    flatten_rows(poses, pose_len, "poses", "3 x the model's joints")
}

/// NULL for an empty buffer (the C API's "nothing"), else its address.
fn ptr_or_null(v: &[f64]) -> *const f64 {
    if v.is_empty() {
        ptr::null()
    } else {
        v.as_ptr()
    }
}

/// As [`ptr_or_null`] for rows of 3 (`[[f64; 3]]` is laid out as 3n doubles).
fn rows_or_null(v: &[[f64; 3]]) -> *const f64 {
    if v.is_empty() {
        ptr::null()
    } else {
        v.as_ptr() as *const f64
    }
}

/// Writes one glTF 2.0 binary of a take: `model` with `betas` baked in, skinned,
/// and one animation of `poses` (per frame: the model's 3J values, e.g. SMPL's
/// `[f64; 72]` or a `Vec<f64>` for any skeleton) and `trans` (per frame), e.g.
/// the params of a fitted sequence. Blender, Unity and Godot import it.
pub fn write_glb<P: AsRef<Path>, Q: AsRef<[f64]>>(
    path: P,
    model: &Model,
    betas: &[f64],
    poses: &[Q],
    trans: &[[f64; 3]],
    options: &GlbOptions,
) -> Result<()> {
    let flat = flatten_poses(poses, trans, 3 * model.num_joints())?;
    let c = cpath(path.as_ref())?;
    let o = options.raw();
    // SAFETY: poses and trans hold num_frames rows; betas its length.
    check(unsafe {
        sys::mvfit_glb_write_model(
            c.as_ptr(),
            model.as_ptr(),
            ptr_or_null(betas),
            betas.len(),
            flat.as_ptr(),
            trans.as_ptr() as *const f64,
            count_u32(poses.len(), "frames")?,
            &o,
        )
    })
}

/// Several people of one take in one glTF 2.0 binary (`mvfit_glb_scene_writer`,
/// mvfit/export.h): one skinned mesh and skeleton per person, each with its own
/// shape, named `person_<id>`, and one animation; a person is hidden (root scale
/// 0) in the scene's frames it has none in. Frames are streamed to a spool file
/// next to `path`, so memory does not grow with the take. The file appears at
/// `path` only when [`finish`](GlbSceneWriter::finish) succeeds; dropping an
/// unfinished writer leaves nothing there.
pub struct GlbSceneWriter {
    raw: NonNull<sys::mvfit_glb_scene_writer>,
    pose_len: usize,
}

// SAFETY: the writer owns its state (a reference to the model it keeps alive,
// its spool file) and is used by one thread at a time (`&mut self`).
unsafe impl Send for GlbSceneWriter {}

impl Drop for GlbSceneWriter {
    fn drop(&mut self) {
        // SAFETY: owned handle, last use.
        unsafe { sys::mvfit_glb_scene_writer_free(self.raw.as_ptr()) }
    }
}

impl GlbSceneWriter {
    /// Starts the scene at `path` for people of `model` (the writer keeps the
    /// model's data alive: `model` may be dropped before the writer).
    pub fn new<P: AsRef<Path>>(path: P, model: &Model, options: &GlbOptions) -> Result<GlbSceneWriter> {
        let c = cpath(path.as_ref())?;
        let o = options.raw();
        let mut raw = ptr::null_mut();
        // SAFETY: valid out pointer, path and model; the options are copied.
        check(unsafe { sys::mvfit_glb_scene_writer_new(&mut raw, c.as_ptr(), model.as_ptr(), &o) })?;
        let raw = NonNull::new(raw).ok_or_else(|| Error::new(ErrorCode::Internal, "mvfit returned a NULL scene writer"))?;
        Ok(GlbSceneWriter { raw, pose_len: 3 * model.num_joints() })
    }

    /// Appends person `person_id`'s frames `first_frame ..` of the scene:
    /// `poses` one per frame (the model's 3J values), `trans` one per frame. A
    /// person's frames come in increasing order (a frame skipped in between is
    /// one it is hidden in); people may be interleaved in any order. On an error
    /// nothing of the batch is added.
    pub fn add<Q: AsRef<[f64]>>(&mut self, person_id: i32, first_frame: usize, poses: &[Q], trans: &[[f64; 3]]) -> Result<()> {
        let flat = flatten_poses(poses, trans, self.pose_len)?;
        // SAFETY: poses and trans hold poses.len() rows each.
        check(unsafe {
            sys::mvfit_glb_scene_writer_add(
                self.raw.as_ptr(),
                person_id,
                first_frame,
                ptr_or_null(&flat),
                rows_or_null(trans),
                poses.len(),
            )
        })
    }

    /// Sets (or replaces) person `person_id`'s shape (at most the model's betas; the rest 0).
    pub fn set_shape(&mut self, person_id: i32, betas: &[f64]) -> Result<()> {
        // SAFETY: betas holds betas.len() values (copied).
        check(unsafe {
            sys::mvfit_glb_scene_writer_set_shape(
                self.raw.as_ptr(),
                person_id,
                ptr_or_null(betas),
                betas.len(),
            )
        })
    }

    /// Writes the file (atomically). Every person with frames needs a shape and
    /// every shape a person with frames. Once it has succeeded every call fails
    /// with InvalidArgument; after an I/O error the writer is spent: drop it.
    pub fn finish(&mut self) -> Result<()> {
        // SAFETY: valid handle.
        check(unsafe { sys::mvfit_glb_scene_writer_finish(self.raw.as_ptr()) })
    }
}

/// The streaming writer of one body's take (`mvfit_glb_writer`, mvfit/export.h):
/// frames come in batches and go to a spool file next to `path`, so memory
/// does not grow with the take; the shape is given at the end. The file is
/// byte for byte what [`write_glb`] writes for the same frames, shape and
/// options, and with [`GlbOptions::num_expression`] E > 0 it also carries the
/// model's first E expression directions as morph targets (`expression_<e>`)
/// and a weights track with each frame's values ([`add_frames`](GlbWriter::add_frames)).
/// The file appears at `path` only when [`finish`](GlbWriter::finish)
/// succeeds; dropping an unfinished writer leaves nothing there.
pub struct GlbWriter {
    raw: NonNull<sys::mvfit_glb_writer>,
    pose_len: usize,
    num_expression: usize,
}

// SAFETY: the writer owns its state (a reference to the model it keeps alive,
// its spool file) and is used by one thread at a time (`&mut self`).
unsafe impl Send for GlbWriter {}

impl Drop for GlbWriter {
    fn drop(&mut self) {
        // SAFETY: owned handle, last use.
        unsafe { sys::mvfit_glb_writer_free(self.raw.as_ptr()) }
    }
}

impl GlbWriter {
    /// Starts the take at `path` of `model` (the writer keeps the model's data
    /// alive). `options.num_expression` above the model's count is InvalidArgument.
    pub fn new<P: AsRef<Path>>(path: P, model: &Model, options: &GlbOptions) -> Result<GlbWriter> {
        let c = cpath(path.as_ref())?;
        let o = options.raw();
        let mut raw = ptr::null_mut();
        // SAFETY: valid out pointer, path and model; the options are copied.
        check(unsafe { sys::mvfit_glb_writer_new(&mut raw, c.as_ptr(), model.as_ptr(), &o) })?;
        let raw = NonNull::new(raw).ok_or_else(|| Error::new(ErrorCode::Internal, "mvfit returned a NULL glb writer"))?;
        Ok(GlbWriter { raw, pose_len: 3 * model.num_joints(), num_expression: options.num_expression })
    }

    /// Appends frames at the neutral face: `poses` one per frame (the model's
    /// 3J values, e.g. `[f64; 72]` or `Vec<f64>`), `trans` one per frame. On an
    /// error nothing of the batch is added.
    pub fn add<Q: AsRef<[f64]>>(&mut self, poses: &[Q], trans: &[[f64; 3]]) -> Result<()> {
        let flat = flatten_poses(poses, trans, self.pose_len)?;
        // SAFETY: poses and trans hold poses.len() rows each.
        check(unsafe { sys::mvfit_glb_writer_add(self.raw.as_ptr(), ptr_or_null(&flat), rows_or_null(trans), poses.len()) })
    }

    /// Appends frames with their expression coefficients: `expressions` one row
    /// of [`GlbOptions::num_expression`] values per frame (e.g. the first E of
    /// [`FitResult::expression`](crate::FitResult::expression)), None for the
    /// neutral face (as [`add`](GlbWriter::add)). Every length is checked before
    /// the library is called (Shape); the library checks the values (NonFinite):
    /// on an error nothing of the batch is added.
    pub fn add_frames<Q: AsRef<[f64]>, X: AsRef<[f64]>>(
        &mut self,
        poses: &[Q],
        trans: &[[f64; 3]],
        expressions: Option<&[X]>,
    ) -> Result<()> {
        let flat = flatten_poses(poses, trans, self.pose_len)?;
        let expr = match expressions {
            Some(rows) => {
                check_len(rows.len(), poses.len(), "expressions (one row per pose)")?;
                Some(flatten_rows(rows, self.num_expression, "expressions", "GlbOptions::num_expression values")?)
            }
            None => None,
        };
        let e = match &expr {
            Some(v) if !poses.is_empty() && self.num_expression > 0 => v.as_ptr(),
            _ => ptr::null(),
        };
        // SAFETY: poses, trans and (when not NULL) expressions hold poses.len() rows each.
        check(unsafe {
            sys::mvfit_glb_writer_add_frames(self.raw.as_ptr(), ptr_or_null(&flat), rows_or_null(trans), e, poses.len())
        })
    }

    /// Writes the file (atomically) with the shape `betas` baked in (at most the
    /// model's betas; the rest 0). Needs at least one frame. Once it has
    /// succeeded every call fails with InvalidArgument; after an I/O error the
    /// writer is spent: drop it.
    pub fn finish(&mut self, betas: &[f64]) -> Result<()> {
        // SAFETY: betas holds betas.len() values (copied).
        check(unsafe { sys::mvfit_glb_writer_finish(self.raw.as_ptr(), ptr_or_null(betas), betas.len()) })
    }
}

impl std::fmt::Debug for GlbWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GlbWriter").field("pose_len", &self.pose_len).field("num_expression", &self.num_expression).finish()
    }
}
