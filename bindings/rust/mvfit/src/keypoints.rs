//! Reading 2D keypoint detections and choosing the person (mvfit/keypoints.h).
//!
//! Frames come out as `[view][keypoint][x, y, confidence]` (view-major), the
//! layout [`crate::triangulate`] and [`crate::Fitter::fit_2d`] take; a missing
//! observation is `[0, 0, 0]`.

use std::ffi::CString;
use std::os::raw::c_char;
use std::path::Path;
use std::ptr::{self, NonNull};

use mvfit_sys as sys;

use crate::camera::Rig;
use crate::error::{check, Error, ErrorCode, Result};
use crate::layout::Layout;
use crate::triangulate::TriangulateOptions;
use crate::util::{borrowed_str, cpath};

/// The format of keypoint files (mvfit_keypoint_format).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum KeypointFormat {
    /// By content: "people" -> OpenPose, "annots" -> EasyMocap, "instance_info"
    /// or a list of instances -> MMPose.
    #[default]
    Auto,
    /// OpenPose JSON; with a 137-keypoint layout (BODY_25_HANDS_FACE) the
    /// hand_left / hand_right / face arrays follow the body's.
    OpenPose,
    EasyMocap,
    /// MMPose / RTMPose predictions, one frame per file (keypoints [[x, y], ...]
    /// and keypoint_scores), e.g. COCO_WHOLEBODY_133 or HALPE_136.
    MmPose,
}

impl KeypointFormat {
    fn raw(self) -> i32 {
        (match self {
            KeypointFormat::Auto => sys::MVFIT_KEYPOINTS_AUTO,
            KeypointFormat::OpenPose => sys::MVFIT_KEYPOINTS_OPENPOSE,
            KeypointFormat::EasyMocap => sys::MVFIT_KEYPOINTS_EASYMOCAP,
            KeypointFormat::MmPose => sys::MVFIT_KEYPOINTS_MMPOSE,
        }) as i32
    }
}

/// Options for reading keypoint files. `Default`: detect the format, take the
/// keypoint count from the first person.
#[derive(Clone, Default)]
pub struct KeypointReadOptions<'a> {
    /// The files' format (default: detected from the content).
    pub format: KeypointFormat,
    /// Fixes the keypoint count per person (a person with another count is an error).
    pub layout: Option<&'a Layout>,
    /// 0: the layout's count, else the first person's.
    pub num_keypoints: u32,
}

impl KeypointReadOptions<'_> {
    fn to_raw(&self) -> Result<sys::mvfit_keypoint_read_options> {
        let mut o = sys::mvfit_keypoint_read_options::default();
        // SAFETY: valid out struct, the header's version.
        check(unsafe { sys::mvfit_keypoint_read_options_init(&mut o, sys::MVFIT_KEYPOINT_READ_OPTIONS_VERSION) })?;
        o.num_keypoints = self.num_keypoints;
        o.format = self.format.raw();
        o.layout = self.layout.map_or(ptr::null(), |l| l.as_ptr());
        Ok(o)
    }
}

/// Cross-view person selection options. `Default` is the library's default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SelectOptions {
    /// Prefer the person nearest the previous frame (select_all only).
    pub track: bool,
    pub max_error_px: f64,
    pub min_keypoints: i32,
    pub max_seeds: i32,
    pub track_px_per_m: f64,
    pub triangulation: TriangulateOptions,
}

impl Default for SelectOptions {
    fn default() -> Self {
        let mut o = sys::mvfit_select_options::default();
        // SAFETY: valid out struct, the header's version.
        unsafe { sys::mvfit_select_options_init(&mut o, sys::MVFIT_SELECT_OPTIONS_VERSION) };
        let t = &o.triangulation;
        SelectOptions {
            track: o.track != 0,
            max_error_px: o.max_error_px,
            min_keypoints: o.min_keypoints,
            max_seeds: o.max_seeds,
            track_px_per_m: o.track_px_per_m,
            triangulation: TriangulateOptions {
                min_views: t.min_views,
                min_confidence: t.min_confidence,
                weighted: t.weighted != 0,
                robust: t.robust != 0,
                robust_threshold_px: t.robust_threshold_px,
                min_ray_angle_deg: t.min_ray_angle_deg,
            },
        }
    }
}

impl SelectOptions {
    fn to_raw(self) -> sys::mvfit_select_options {
        sys::mvfit_select_options {
            version: sys::MVFIT_SELECT_OPTIONS_VERSION,
            track: self.track as i32,
            max_error_px: self.max_error_px,
            min_keypoints: self.min_keypoints,
            max_seeds: self.max_seeds,
            track_px_per_m: self.track_px_per_m,
            triangulation: self.triangulation.to_raw(),
        }
    }
}

/// The people of one keypoint file: `people[p][k] = [x, y, confidence]`.
pub fn read_keypoint_file<P: AsRef<Path>>(path: P, options: &KeypointReadOptions) -> Result<Vec<Vec<[f64; 3]>>> {
    let c = cpath(path.as_ref())?;
    let o = options.to_raw()?;
    let (mut people, mut k) = (0u32, 0u32);
    // SAFETY: sizing call (NULL buffer, capacity 0); EBUFSIZE carries the counts.
    let rc = unsafe { sys::mvfit_keypoints_read_file(ptr::null_mut(), 0, &mut people, &mut k, c.as_ptr(), &o) };
    if rc != sys::MVFIT_EBUFSIZE {
        check(rc)?;
    }
    let mut flat = vec![[0.0; 3]; people as usize * k as usize];
    // SAFETY: the buffer holds people * k * 3 doubles.
    check(unsafe {
        sys::mvfit_keypoints_read_file(flat.as_mut_ptr() as *mut f64, 3 * flat.len(), &mut people, &mut k, c.as_ptr(), &o)
    })?;
    Ok(flat.chunks(k.max(1) as usize).map(|c| c.to_vec()).collect())
}

/// Every frame of a set of camera folders (view i = folder i). Immutable:
/// `Send + Sync`.
pub struct KeypointSequence {
    raw: NonNull<sys::mvfit_keypoint_sequence>,
}

// SAFETY: keypoints.h: "a sequence is immutable after reading; queries may run
// from any number of threads".
unsafe impl Send for KeypointSequence {}
unsafe impl Sync for KeypointSequence {}

impl Drop for KeypointSequence {
    fn drop(&mut self) {
        // SAFETY: owned handle, last use.
        unsafe { sys::mvfit_keypoint_sequence_free(self.raw.as_ptr()) }
    }
}

impl KeypointSequence {
    fn from_raw(raw: *mut sys::mvfit_keypoint_sequence) -> Result<KeypointSequence> {
        let raw = NonNull::new(raw).ok_or_else(|| Error::new(ErrorCode::Internal, "mvfit returned a NULL sequence"))?;
        Ok(KeypointSequence { raw })
    }

    /// Reads the given camera folders.
    pub fn read<P: AsRef<Path>>(camera_dirs: &[P], options: &KeypointReadOptions) -> Result<KeypointSequence> {
        let dirs: Vec<CString> = camera_dirs.iter().map(|d| cpath(d.as_ref())).collect::<Result<_>>()?;
        let ptrs: Vec<*const c_char> = dirs.iter().map(|d| d.as_ptr()).collect();
        let o = options.to_raw()?;
        let mut raw = ptr::null_mut();
        // SAFETY: `ptrs` holds dirs.len() valid strings.
        check(unsafe { sys::mvfit_keypoint_sequence_read(&mut raw, ptrs.as_ptr(), ptrs.len(), &o) })?;
        KeypointSequence::from_raw(raw)
    }

    /// Reads the sub-folders of `root` that hold .json files, sorted by name.
    pub fn read_root<P: AsRef<Path>>(root: P, options: &KeypointReadOptions) -> Result<KeypointSequence> {
        let c = cpath(root.as_ref())?;
        let o = options.to_raw()?;
        let mut raw = ptr::null_mut();
        // SAFETY: valid arguments.
        check(unsafe { sys::mvfit_keypoint_sequence_read_root(&mut raw, c.as_ptr(), &o) })?;
        KeypointSequence::from_raw(raw)
    }

    fn p(&self) -> *const sys::mvfit_keypoint_sequence {
        self.raw.as_ptr()
    }

    pub fn num_views(&self) -> usize {
        let mut n = 0;
        // SAFETY: valid handle.
        unsafe { sys::mvfit_keypoint_sequence_num_views(&mut n, self.p()) };
        n
    }

    pub fn num_frames(&self) -> usize {
        let mut n = 0;
        // SAFETY: valid handle.
        unsafe { sys::mvfit_keypoint_sequence_num_frames(&mut n, self.p()) };
        n
    }

    pub fn num_keypoints(&self) -> usize {
        let mut n = 0u32;
        // SAFETY: valid handle.
        unsafe { sys::mvfit_keypoint_sequence_num_keypoints(&mut n, self.p()) };
        n as usize
    }

    /// The folder name of view `view`.
    pub fn camera_name(&self, view: usize) -> Result<&str> {
        let mut s = ptr::null();
        // SAFETY: owned by the sequence, which outlives &self.
        unsafe {
            check(sys::mvfit_keypoint_sequence_camera_name(&mut s, self.p(), view))?;
            Ok(borrowed_str(s))
        }
    }

    /// The number in the file names of frame `frame`.
    pub fn frame_number(&self, frame: usize) -> Result<i64> {
        let mut n = 0i64;
        // SAFETY: valid arguments.
        check(unsafe { sys::mvfit_keypoint_sequence_frame_number(&mut n, self.p(), frame) })?;
        Ok(n)
    }

    pub fn num_people(&self, frame: usize, view: usize) -> Result<usize> {
        let mut n = 0u32;
        // SAFETY: valid arguments.
        check(unsafe { sys::mvfit_keypoint_sequence_num_people(&mut n, self.p(), frame, view) })?;
        Ok(n as usize)
    }

    /// Person `person` of (frame, view).
    pub fn person(&self, frame: usize, view: usize, person: usize) -> Result<Vec<[f64; 3]>> {
        let mut out = vec![[0.0; 3]; self.num_keypoints()];
        let p = u32::try_from(person).unwrap_or(u32::MAX);
        // SAFETY: the buffer holds K * 3 doubles.
        check(unsafe {
            sys::mvfit_keypoint_sequence_person(out.as_mut_ptr() as *mut f64, 3 * out.len(), self.p(), frame, view, p)
        })?;
        Ok(out)
    }

    /// Frame `frame` taking `person[v]` in view v (-1: missing); `None` takes
    /// person 0 everywhere (the naive choice).
    pub fn frame(&self, frame: usize, person: Option<&[i32]>) -> Result<Vec<[f64; 3]>> {
        if let Some(p) = person {
            crate::util::check_len(p.len(), self.num_views(), "person indices")?;
        }
        let mut out = vec![[0.0; 3]; self.num_views() * self.num_keypoints()];
        // SAFETY: the buffer holds views * K * 3 doubles; person holds views entries.
        check(unsafe {
            sys::mvfit_keypoint_sequence_frame(
                out.as_mut_ptr() as *mut f64,
                3 * out.len(),
                self.p(),
                frame,
                person.map_or(ptr::null(), |p| p.as_ptr()),
            )
        })?;
        Ok(out)
    }

    /// Chooses the cross-view consistent person of one frame: the frame, the
    /// chosen index per view (-1 where none) and the median reprojection error
    /// (NaN, and an all-missing frame, when nobody is consistent).
    pub fn select_frame(&self, frame: usize, rig: &Rig, options: &SelectOptions) -> Result<(Vec<[f64; 3]>, Vec<i32>, f64)> {
        let mut out = vec![[0.0; 3]; self.num_views() * self.num_keypoints()];
        let mut person = vec![-1i32; self.num_views()];
        let mut err = f64::NAN;
        let o = options.to_raw();
        // SAFETY: buffers sized from the sequence's counts.
        check(unsafe {
            sys::mvfit_keypoint_sequence_select_frame(
                out.as_mut_ptr() as *mut f64,
                3 * out.len(),
                person.as_mut_ptr(),
                &mut err,
                self.p(),
                frame,
                rig.as_ptr(),
                &o,
            )
        })?;
        Ok((out, person, err))
    }

    /// Chooses the person in every frame (tracking when `options.track`):
    /// `[frame][view]` indices and the per-frame median reprojection error.
    pub fn select_all(&self, rig: &Rig, options: &SelectOptions) -> Result<(Vec<Vec<i32>>, Vec<f64>)> {
        let (f, v) = (self.num_frames(), self.num_views());
        let mut person = vec![-1i32; f * v];
        let mut err = vec![f64::NAN; f];
        let o = options.to_raw();
        // SAFETY: person holds frames * views entries, err frames entries.
        check(unsafe {
            sys::mvfit_keypoint_sequence_select_all(person.as_mut_ptr(), person.len(), err.as_mut_ptr(), self.p(), rig.as_ptr(), &o)
        })?;
        Ok((person.chunks(v.max(1)).map(|c| c.to_vec()).collect(), err))
    }
}

impl std::fmt::Debug for KeypointSequence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KeypointSequence")
            .field("num_views", &self.num_views())
            .field("num_frames", &self.num_frames())
            .field("num_keypoints", &self.num_keypoints())
            .finish()
    }
}
