//! Safe Rust bindings to mvfit, a library that fits an SMPL-family body model to
//! multi-view 2D keypoints (confidence-weighted triangulation, a bone-orientation
//! pose stage, then shape + pose + translation, solved with Ipopt).
//!
//! Handles own their C objects and free them on drop. Thread-safety follows the C
//! documentation: a [`Model`] is immutable and shared freely (`Send + Sync`, cheap
//! to clone); the other handles are `Send` (movable to another thread) but not
//! `Sync`. Errors carry the library's code and message.

mod camera;
mod common;
mod error;
mod layout;
mod model;
mod triangulate;
mod util;

pub use camera::{
    rotation_from_matrix, rotation_to_matrix, CalibFormat, Camera, DistortionModel, Rig, RigLoadOptions, UndistortOutput,
};
pub use common::{reset_log_callback, set_log_callback, version, version_string, LogLevel, HEADER_VERSION};
pub use error::{Error, ErrorCode, Result};
pub use layout::{AttachTarget, AttachTerm, KeypointDesc, Layout, LayoutDesc};
pub use model::{BodyParams, Model, ModelInfo, Posed, NUM_JOINTS, NUM_POSE_PARAMS};
pub use triangulate::{triangulate, TriStatus, TriangulateOptions, TriangulatedInfo, Triangulation, Triangulator};

/// The raw bindings, for what the safe API does not cover.
pub use mvfit_sys as sys;
