//! Writing meshes and animated glTF takes (mvfit/export.h).

use std::path::Path;
use std::ptr;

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

/// Options of [`write_glb`]. `Default` is the library's default (Y-up, 30 fps).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlbOptions {
    /// The poses are in a Z-up world (Pose2Sim, Qualisys): rotate into glTF's Y-up.
    pub z_up: bool,
    pub fps: f64,
}

impl Default for GlbOptions {
    fn default() -> Self {
        let mut o = sys::mvfit_glb_options::default();
        // SAFETY: valid out struct, the header's version.
        unsafe { sys::mvfit_glb_options_init(&mut o, sys::MVFIT_GLB_OPTIONS_VERSION) };
        GlbOptions { z_up: o.z_up != 0, fps: o.fps }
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
    check_len(trans.len(), poses.len(), "trans (one per pose)")?;
    let per_frame = 3 * model.num_joints();
    let mut flat = Vec::with_capacity(per_frame * poses.len());
    for (i, p) in poses.iter().enumerate() {
        check_len(p.as_ref().len(), per_frame, &format!("poses[{}] (3 x the model's joints)", i))?;
        flat.extend_from_slice(p.as_ref());
    }
    let c = cpath(path.as_ref())?;
    let o = sys::mvfit_glb_options {
        version: sys::MVFIT_GLB_OPTIONS_VERSION,
        z_up: options.z_up as u32,
        fps: options.fps,
    };
    // SAFETY: poses and trans hold num_frames rows; betas its length.
    check(unsafe {
        sys::mvfit_glb_write_model(
            c.as_ptr(),
            model.as_ptr(),
            if betas.is_empty() { ptr::null() } else { betas.as_ptr() },
            betas.len(),
            flat.as_ptr(),
            trans.as_ptr() as *const f64,
            count_u32(poses.len(), "frames")?,
            &o,
        )
    })
}
