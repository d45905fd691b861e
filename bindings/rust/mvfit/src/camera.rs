//! Calibrated cameras and rigs (mvfit/camera.h).

use std::os::raw::c_char;
use std::path::Path;
use std::ptr::{self, NonNull};
use std::sync::Arc;

use mvfit_sys as sys;

use crate::error::{check, Error, ErrorCode, Result};
use crate::util::{cpath, cstring};

/// Lens distortion models; see camera.h for the formulas.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DistortionModel {
    None,
    /// OpenCV's rational model: {k1, k2, p1, p2, k3, k4, k5, k6}.
    OpenCv,
    /// OpenCV's fisheye model: {k1, k2, k3, k4, 0, 0, 0, 0}.
    Fisheye,
}

impl DistortionModel {
    fn raw(self) -> i32 {
        (match self {
            DistortionModel::None => sys::MVFIT_DISTORTION_NONE,
            DistortionModel::OpenCv => sys::MVFIT_DISTORTION_OPENCV,
            DistortionModel::Fisheye => sys::MVFIT_DISTORTION_FISHEYE,
        }) as i32
    }
    fn from_raw(v: i32) -> DistortionModel {
        if v == sys::MVFIT_DISTORTION_OPENCV as i32 {
            DistortionModel::OpenCv
        } else if v == sys::MVFIT_DISTORTION_FISHEYE as i32 {
            DistortionModel::Fisheye
        } else {
            DistortionModel::None
        }
    }
}

/// One camera as plain data. Extrinsics map world to camera:
/// `x_cam = R x_world + t` (metres; OpenCV axes: x right, y down, z forward).
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Unique in a rig, non-empty, at most 63 UTF-8 bytes.
    pub name: String,
    /// Image size in pixels; 0 = unknown.
    pub width: i32,
    pub height: i32,
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
    pub skew: f64,
    pub distortion_model: DistortionModel,
    pub distortion: [f64; 8],
    /// Row-major world-to-camera rotation.
    pub rotation: [f64; 9],
    pub translation: [f64; 3],
}

impl Default for Camera {
    /// Identity pose, no distortion, zero intrinsics (set name, fx, fy, cx, cy).
    fn default() -> Self {
        Camera {
            name: String::new(),
            width: 0,
            height: 0,
            fx: 0.0,
            fy: 0.0,
            cx: 0.0,
            cy: 0.0,
            skew: 0.0,
            distortion_model: DistortionModel::None,
            distortion: [0.0; 8],
            rotation: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            translation: [0.0; 3],
        }
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

impl Camera {
    /// A pinhole camera at `centre` looking at `target`, image `width` x `height`
    /// with focal length `focal_px` and the principal point at the image centre.
    /// `up` is the world's up direction (the model's is +y); the image's y axis
    /// points the opposite way, as in OpenCV. A convenience for synthetic rigs.
    pub fn look_at(
        name: &str,
        centre: [f64; 3],
        target: [f64; 3],
        up: [f64; 3],
        focal_px: f64,
        width: i32,
        height: i32,
    ) -> Camera {
        let z = unit(sub(target, centre));
        let x = unit(cross(z, up));
        let y = cross(z, x);
        let rotation = [x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]];
        let mut translation = [0.0; 3];
        for r in 0..3 {
            translation[r] = -(rotation[3 * r] * centre[0] + rotation[3 * r + 1] * centre[1] + rotation[3 * r + 2] * centre[2]);
        }
        Camera {
            name: name.to_string(),
            width,
            height,
            fx: focal_px,
            fy: focal_px,
            cx: width as f64 / 2.0,
            cy: height as f64 / 2.0,
            rotation,
            translation,
            ..Camera::default()
        }
    }

    fn to_raw(&self) -> Result<sys::mvfit_camera_desc> {
        let mut d = sys::mvfit_camera_desc::default();
        // SAFETY: valid out struct.
        check(unsafe { sys::mvfit_camera_desc_init(&mut d) })?;
        let bytes = self.name.as_bytes();
        if bytes.len() >= d.name.len() || bytes.contains(&0) {
            return Err(Error::new(
                ErrorCode::InvalidArgument,
                format!("camera name '{}' must be under {} bytes without NUL", self.name, d.name.len()),
            ));
        }
        for (dst, &b) in d.name.iter_mut().zip(bytes) {
            *dst = b as c_char;
        }
        d.width = self.width;
        d.height = self.height;
        d.fx = self.fx;
        d.fy = self.fy;
        d.cx = self.cx;
        d.cy = self.cy;
        d.skew = self.skew;
        d.distortion_model = self.distortion_model.raw();
        d.distortion = self.distortion;
        d.rotation = self.rotation;
        d.translation = self.translation;
        Ok(d)
    }

    fn from_raw(d: &sys::mvfit_camera_desc) -> Camera {
        let len = d.name.iter().position(|&c| c == 0).unwrap_or(d.name.len());
        let bytes: Vec<u8> = d.name[..len].iter().map(|&c| c as u8).collect();
        Camera {
            name: String::from_utf8_lossy(&bytes).into_owned(),
            width: d.width,
            height: d.height,
            fx: d.fx,
            fy: d.fy,
            cx: d.cx,
            cy: d.cy,
            skew: d.skew,
            distortion_model: DistortionModel::from_raw(d.distortion_model),
            distortion: d.distortion,
            rotation: d.rotation,
            translation: d.translation,
        }
    }
}

/// Rodrigues vector (axis * angle) to a row-major rotation matrix.
pub fn rotation_to_matrix(rodrigues: &[f64; 3]) -> Result<[f64; 9]> {
    let mut m = [0.0; 9];
    // SAFETY: fixed-size buffers.
    check(unsafe { sys::mvfit_rotation_to_matrix(m.as_mut_ptr(), rodrigues.as_ptr()) })?;
    Ok(m)
}

/// Row-major rotation matrix to a Rodrigues vector; InvalidArgument if not a rotation.
pub fn rotation_from_matrix(matrix: &[f64; 9]) -> Result<[f64; 3]> {
    let mut r = [0.0; 3];
    // SAFETY: fixed-size buffers.
    check(unsafe { sys::mvfit_rotation_from_matrix(r.as_mut_ptr(), matrix.as_ptr()) })?;
    Ok(r)
}

/// Calibration file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CalibFormat {
    /// Reading: detect by content; writing: from the extension.
    Auto,
    Toml,
    Yaml,
    Qualisys,
    Json,
}

impl CalibFormat {
    fn raw(self) -> i32 {
        (match self {
            CalibFormat::Auto => sys::MVFIT_CALIB_AUTO,
            CalibFormat::Toml => sys::MVFIT_CALIB_TOML,
            CalibFormat::Yaml => sys::MVFIT_CALIB_YAML,
            CalibFormat::Qualisys => sys::MVFIT_CALIB_QUALISYS,
            CalibFormat::Json => sys::MVFIT_CALIB_JSON,
        }) as i32
    }
}

/// Options of [`Rig::load_with`]. `Default` is the library's default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigLoadOptions {
    pub format: CalibFormat,
    /// File length unit to metres; 0 = the format's own unit (see camera.h).
    pub units_to_metres: f64,
}

impl Default for RigLoadOptions {
    fn default() -> Self {
        RigLoadOptions { format: CalibFormat::Auto, units_to_metres: 0.0 }
    }
}

impl RigLoadOptions {
    fn to_raw(self) -> Result<sys::mvfit_rig_load_options> {
        let mut o = sys::mvfit_rig_load_options::default();
        // SAFETY: valid out struct, known version.
        check(unsafe { sys::mvfit_rig_load_options_init(&mut o, sys::MVFIT_RIG_LOAD_OPTIONS_VERSION) })?;
        o.format = self.format.raw();
        o.units_to_metres = self.units_to_metres;
        Ok(o)
    }
}

/// Output of [`Rig::undistort`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UndistortOutput {
    /// (X/Z, Y/Z), as cv::undistortPoints without P.
    Normalized,
    /// K (x, y, 1): undistorted pixels.
    Pixels,
}

struct Handle(NonNull<sys::mvfit_rig>);

// SAFETY: camera.h: "A loaded rig is immutable: it may be shared by any number of
// threads".
unsafe impl Send for Handle {}
unsafe impl Sync for Handle {}

impl Drop for Handle {
    fn drop(&mut self) {
        // SAFETY: last use of an owned handle.
        unsafe { sys::mvfit_rig_free(self.0.as_ptr()) }
    }
}

/// An immutable, ordered set of named cameras. Cheap to clone; shareable.
#[derive(Clone)]
pub struct Rig {
    handle: Arc<Handle>,
}

impl Rig {
    fn from_raw(raw: *mut sys::mvfit_rig) -> Result<Rig> {
        let p = NonNull::new(raw)
            .ok_or_else(|| Error::new(ErrorCode::Internal, "mvfit returned a NULL rig without an error"))?;
        Ok(Rig { handle: Arc::new(Handle(p)) })
    }

    /// A rig from camera descriptions (validated: the message names the camera).
    pub fn new(cameras: &[Camera]) -> Result<Rig> {
        let raw: Vec<sys::mvfit_camera_desc> = cameras.iter().map(Camera::to_raw).collect::<Result<_>>()?;
        let mut out = ptr::null_mut();
        // SAFETY: `raw` holds cameras.len() descriptions.
        check(unsafe { sys::mvfit_rig_new(&mut out, raw.as_ptr(), raw.len()) })?;
        Rig::from_raw(out)
    }

    /// Loads a calibration file (TOML, YAML, Qualisys XML or mvfit JSON, detected
    /// by content).
    pub fn load<P: AsRef<Path>>(path: P) -> Result<Rig> {
        Rig::load_with(path, &RigLoadOptions::default())
    }

    pub fn load_with<P: AsRef<Path>>(path: P, options: &RigLoadOptions) -> Result<Rig> {
        let c = cpath(path.as_ref())?;
        let o = options.to_raw()?;
        let mut out = ptr::null_mut();
        // SAFETY: valid path, options and out-pointer.
        check(unsafe { sys::mvfit_rig_load_opts(&mut out, c.as_ptr(), &o) })?;
        Rig::from_raw(out)
    }

    /// Loads an EasyMocap intri.yml + extri.yml pair.
    pub fn load_pair<P: AsRef<Path>, Q: AsRef<Path>>(intri: P, extri: Q, options: &RigLoadOptions) -> Result<Rig> {
        let (i, e) = (cpath(intri.as_ref())?, cpath(extri.as_ref())?);
        let o = options.to_raw()?;
        let mut out = ptr::null_mut();
        // SAFETY: valid arguments.
        check(unsafe { sys::mvfit_rig_load_pair(&mut out, i.as_ptr(), e.as_ptr(), &o) })?;
        Rig::from_raw(out)
    }

    /// Writes the rig (`CalibFormat::Auto`: from the extension).
    pub fn save<P: AsRef<Path>>(&self, path: P, format: CalibFormat) -> Result<()> {
        let c = cpath(path.as_ref())?;
        // SAFETY: valid arguments.
        check(unsafe { sys::mvfit_rig_save(self.as_ptr(), c.as_ptr(), format.raw()) })
    }

    /// Writes an EasyMocap-style intri.yml + extri.yml pair.
    pub fn save_pair<P: AsRef<Path>, Q: AsRef<Path>>(&self, intri: P, extri: Q) -> Result<()> {
        let (i, e) = (cpath(intri.as_ref())?, cpath(extri.as_ref())?);
        // SAFETY: valid arguments.
        check(unsafe { sys::mvfit_rig_save_pair(self.as_ptr(), i.as_ptr(), e.as_ptr()) })
    }

    /// The raw handle, for calls through [`crate::sys`]; valid while `self` lives.
    pub fn as_ptr(&self) -> *const sys::mvfit_rig {
        self.handle.0.as_ptr()
    }

    pub fn num_cameras(&self) -> usize {
        let mut n = 0usize;
        // SAFETY: valid handle.
        unsafe { sys::mvfit_rig_camera_count(&mut n, self.as_ptr()) };
        n
    }

    pub fn camera(&self, index: usize) -> Result<Camera> {
        let mut d = sys::mvfit_camera_desc::default();
        // SAFETY: valid out struct.
        check(unsafe { sys::mvfit_rig_camera(&mut d, self.as_ptr(), index) })?;
        Ok(Camera::from_raw(&d))
    }

    pub fn cameras(&self) -> Result<Vec<Camera>> {
        (0..self.num_cameras()).map(|i| self.camera(i)).collect()
    }

    /// Index of the camera called `name`; ErrorCode::NotFound if none.
    pub fn find_camera(&self, name: &str) -> Result<usize> {
        let c = cstring(name, "camera name")?;
        let mut i = 0usize;
        // SAFETY: valid arguments.
        check(unsafe { sys::mvfit_rig_find_camera(&mut i, self.as_ptr(), c.as_ptr()) })?;
        Ok(i)
    }

    /// Camera centre in world coordinates (metres).
    pub fn camera_centre(&self, index: usize) -> Result<[f64; 3]> {
        let mut c = [0.0; 3];
        // SAFETY: fixed-size buffer.
        check(unsafe { sys::mvfit_rig_camera_centre(c.as_mut_ptr(), self.as_ptr(), index) })?;
        Ok(c)
    }

    /// Projects world points through camera `index` (with distortion). A point
    /// behind the camera gets NaN pixels.
    pub fn project(&self, index: usize, points: &[[f64; 3]]) -> Result<Vec<[f64; 2]>> {
        let mut px = vec![[0.0; 2]; points.len()];
        // SAFETY: both buffers hold points.len() entries.
        check(unsafe {
            sys::mvfit_rig_project(
                px.as_mut_ptr() as *mut f64,
                ptr::null_mut(),
                self.as_ptr(),
                index,
                points.as_ptr() as *const f64,
                points.len(),
            )
        })?;
        Ok(px)
    }

    /// As [`Rig::project`], with d(u, v)/d(x, y, z) per point (row-major 2x3).
    pub fn project_with_jacobians(&self, index: usize, points: &[[f64; 3]]) -> Result<(Vec<[f64; 2]>, Vec<[f64; 6]>)> {
        let mut px = vec![[0.0; 2]; points.len()];
        let mut jac = vec![[0.0; 6]; points.len()];
        // SAFETY: every buffer holds points.len() entries.
        check(unsafe {
            sys::mvfit_rig_project(
                px.as_mut_ptr() as *mut f64,
                jac.as_mut_ptr() as *mut f64,
                self.as_ptr(),
                index,
                points.as_ptr() as *const f64,
                points.len(),
            )
        })?;
        Ok((px, jac))
    }

    /// Removes the lens distortion of camera `index` from pixels.
    pub fn undistort(&self, index: usize, pixels: &[[f64; 2]], output: UndistortOutput) -> Result<Vec<[f64; 2]>> {
        let mut out = vec![[0.0; 2]; pixels.len()];
        let mode = match output {
            UndistortOutput::Normalized => sys::MVFIT_UNDISTORT_NORMALIZED,
            UndistortOutput::Pixels => sys::MVFIT_UNDISTORT_PIXELS,
        } as i32;
        // SAFETY: both buffers hold pixels.len() entries.
        check(unsafe {
            sys::mvfit_rig_undistort(
                out.as_mut_ptr() as *mut f64,
                self.as_ptr(),
                index,
                pixels.as_ptr() as *const f64,
                pixels.len(),
                mode,
            )
        })?;
        Ok(out)
    }
}

impl std::fmt::Debug for Rig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Rig").field("num_cameras", &self.num_cameras()).finish()
    }
}
