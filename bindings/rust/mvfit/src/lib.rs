//! Safe Rust bindings to mvfit, a library that fits an SMPL-family body model to
//! multi-view 2D keypoints (confidence-weighted triangulation, a bone-orientation
//! pose stage, then shape + pose + translation, solved with Ipopt).
//!
//! Handles own their C objects and free them on drop. Thread-safety follows the C
//! documentation: [`Model`], [`Layout`] and [`Rig`] are immutable and shared
//! freely (`Send + Sync`, reference counted, cheap to clone); a [`Fitter`], a
//! [`Triangulator`], a [`Tracker`] and a [`FitResult`] are `Send` (movable to another thread)
//! but not `Sync`. Errors carry the library's code and message ([`Error`]).
//!
//! ```no_run
//! use mvfit::{Fitter, FitterOptions, Layout, Model, Rig};
//! # fn main() -> mvfit::Result<()> {
//! let model = Model::new_default()?;
//! let rig = Rig::load("Calib.toml")?;
//! let mut fitter = Fitter::new(&model, &FitterOptions::default())?;
//! fitter.set_layout(&Layout::builtin("BODY_25")?)?;
//! # let keypoints = vec![[0.0; 3]; 25 * rig.num_cameras()];
//! // keypoints: [view][keypoint][x, y, confidence], pixels
//! let result = fitter.fit_2d(&rig, &keypoints, rig.num_cameras())?;
//! println!("MPJPE {:.1} mm", 1000.0 * result.summary()?.mpjpe);
//! # Ok(()) }
//! ```

mod camera;
mod common;
mod error;
mod export;
mod fit;
mod keypoints;
mod layout;
mod model;
mod multi;
mod offsets;
mod take;
mod triangulate;
mod util;

pub use camera::{
    rotation_from_matrix, rotation_to_matrix, CalibFormat, Camera, DistortionModel, Rig, RigLoadOptions, UndistortOutput,
};
pub use common::{reset_log_callback, set_log_callback, version, version_string, LogLevel, HEADER_VERSION};
pub use error::{Error, ErrorCode, Result};
pub use export::{write_glb, write_mesh, GlbOptions, GlbSceneWriter, GlbWriter, MeshFormat};
pub use fit::{FitParam, FitResult, FitSummary, Fitter, FitterOptions, LastResult, StageInfo};
pub use keypoints::{read_keypoint_file, KeypointFormat, KeypointReadOptions, KeypointSequence, SelectOptions};
pub use layout::{AttachTarget, AttachTerm, KeypointDesc, KeypointPart, Layout, LayoutDesc};
pub use model::{BodyParams, Model, ModelInfo, ModelParams, Posed, PosedModel, NUM_JOINTS, NUM_POSE_PARAMS};
pub use multi::{FrameSummary, RefineSummary, TrackInfo, Tracker, TrackerOptions};
pub use take::{Take, TakeOptions, TakeParam, TakeSummary};
pub use offsets::{JointMap, LearnOptions, MapEntry, OffsetFrame, OffsetInfo, Offsets, Truth, TruthFormat};
pub use triangulate::{triangulate, TriStatus, TriangulateOptions, TriangulatedInfo, Triangulation, Triangulator};

/// The raw bindings, for what the safe API does not cover.
pub use mvfit_sys as sys;
