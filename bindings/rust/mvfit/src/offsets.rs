//! Shift vectors (mvfit/offsets.h): ground truth, joint maps and per-point
//! offsets learned from them.
//!
//! A fit reports its points as one list: the J joints, then the layout's K
//! keypoints. An offset per point, in the frame of the joint the point rides on,
//! moves the reported points to where a dataset annotates them; it never changes
//! the fit. See docs/offsets.md.

use std::ffi::CString;
use std::os::raw::c_char;
use std::path::Path;
use std::ptr::{self, NonNull};
use std::sync::Arc;

use mvfit_sys as sys;

use crate::error::{check, Error, ErrorCode, Result};
use crate::layout::Layout;
use crate::model::{Model, NUM_POSE_PARAMS};
use crate::util::{borrowed_str, check_len, cpath, cstring};

macro_rules! shared_handle {
    ($name:ident, $raw:ty, $free:path, $doc:literal) => {
        struct $name(NonNull<$raw>);
        // SAFETY: offsets.h: truth, joint-map and offsets handles are immutable once
        // created and may be shared by any number of threads.
        unsafe impl Send for $name {}
        unsafe impl Sync for $name {}
        impl Drop for $name {
            fn drop(&mut self) {
                // SAFETY: last use of an owned handle.
                unsafe { $free(self.0.as_ptr()) }
            }
        }
        impl $name {
            fn wrap(raw: *mut $raw) -> Result<Arc<$name>> {
                NonNull::new(raw)
                    .map(|p| Arc::new($name(p)))
                    .ok_or_else(|| Error::new(ErrorCode::Internal, concat!("mvfit returned a NULL ", $doc)))
            }
        }
    };
}

shared_handle!(TruthHandle, sys::mvfit_truth, sys::mvfit_truth_free, "ground truth");
shared_handle!(MapHandle, sys::mvfit_joint_map, sys::mvfit_joint_map_free, "joint map");
shared_handle!(OffsetsHandle, sys::mvfit_offsets, sys::mvfit_offsets_free, "offsets");

fn flat(points: &[[f64; 3]]) -> *const f64 {
    points.as_ptr() as *const f64
}

/// How a ground-truth file is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TruthFormat {
    /// By the file name: `.json` or `.csv`.
    Auto,
    Json,
    Csv,
}

/// 3D ground truth of a take: named joints, people by id, metres.
#[derive(Clone)]
pub struct Truth {
    handle: Arc<TruthHandle>,
}

impl Truth {
    /// Reads a JSON or CSV ground-truth file (docs/offsets.md).
    pub fn load(path: impl AsRef<Path>, format: TruthFormat) -> Result<Truth> {
        let c = cpath(path.as_ref())?;
        let mut o = sys::mvfit_truth_load_options::default();
        // SAFETY: valid out struct.
        check(unsafe { sys::mvfit_truth_load_options_init(&mut o, sys::MVFIT_TRUTH_LOAD_OPTIONS_VERSION) })?;
        o.format = match format {
            TruthFormat::Auto => sys::MVFIT_TRUTH_AUTO,
            TruthFormat::Json => sys::MVFIT_TRUTH_JSON,
            TruthFormat::Csv => sys::MVFIT_TRUTH_CSV,
        } as i32;
        let mut raw = ptr::null_mut();
        // SAFETY: valid arguments.
        check(unsafe { sys::mvfit_truth_load(&mut raw, c.as_ptr(), &o) })?;
        Ok(Truth { handle: TruthHandle::wrap(raw)? })
    }

    fn raw(&self) -> *const sys::mvfit_truth {
        self.handle.0.as_ptr()
    }

    fn names(&self, count: unsafe extern "C" fn(*mut usize, *const sys::mvfit_truth) -> i32,
             get: unsafe extern "C" fn(*mut *const c_char, *const sys::mvfit_truth, usize) -> i32) -> Vec<&str> {
        let mut n = 0usize;
        // SAFETY: valid handle; strings owned by it.
        unsafe {
            count(&mut n, self.raw());
            (0..n)
                .map(|i| {
                    let mut p = ptr::null();
                    get(&mut p, self.raw(), i);
                    borrowed_str(p)
                })
                .collect()
        }
    }

    /// The annotated joints' names, in file order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.names(sys::mvfit_truth_num_joints, sys::mvfit_truth_joint_name)
    }

    /// The people's ids, in order of first appearance.
    pub fn person_ids(&self) -> Vec<&str> {
        self.names(sys::mvfit_truth_num_people, sys::mvfit_truth_person_id)
    }

    /// Frame numbers covered: first..end (end exclusive).
    pub fn frames(&self) -> (i64, i64) {
        let (mut a, mut b) = (0i64, 0i64);
        // SAFETY: valid handle.
        unsafe { sys::mvfit_truth_frames(&mut a, &mut b, ptr::null_mut(), self.raw()) };
        (a, b)
    }

    /// The file's up axis ("z", "-y", ...), "" if it gives none.
    pub fn up(&self) -> &str {
        let mut p = ptr::null();
        // SAFETY: owned by the handle.
        unsafe {
            sys::mvfit_truth_frames(ptr::null_mut(), ptr::null_mut(), &mut p, self.raw());
            borrowed_str(p)
        }
    }

    /// Person `person`'s joints in frame number `frame`; NaN rows where not
    /// annotated, absent or outside the take. ErrorCode::NotFound for an unknown id.
    pub fn points(&self, frame: i64, person: &str) -> Result<Vec<[f64; 3]>> {
        let c = cstring(person, "person id")?;
        let mut n = 0usize;
        // SAFETY: count query, then a sized buffer.
        check(unsafe { sys::mvfit_truth_points(ptr::null_mut(), 0, &mut n, self.raw(), frame, c.as_ptr()) })?;
        let mut out = vec![[0.0; 3]; n];
        check(unsafe {
            sys::mvfit_truth_points(out.as_mut_ptr() as *mut f64, n, &mut n, self.raw(), frame, c.as_ptr())
        })?;
        Ok(out)
    }
}

/// One entry of a joint map: the ground-truth joint `truth` stands for `point`
/// ("joint:<SMPL name>" or "keypoint:<layout name>"), or for the midpoint of
/// `point` and `midpoint_with`.
#[derive(Clone, Debug, PartialEq)]
pub struct MapEntry {
    pub truth: String,
    pub point: String,
    pub midpoint_with: Option<String>,
}

/// Which fitted point stands for each ground-truth joint.
#[derive(Clone)]
pub struct JointMap {
    handle: Arc<MapHandle>,
}

impl JointMap {
    /// A built-in map ("shelf", "shelf_pelvis_joint", "shelf_body25"), case-insensitive.
    pub fn builtin(name: &str) -> Result<JointMap> {
        let c = cstring(name, "map name")?;
        let mut raw = ptr::null_mut();
        // SAFETY: valid arguments.
        check(unsafe { sys::mvfit_joint_map_builtin(&mut raw, c.as_ptr()) })?;
        Ok(JointMap { handle: MapHandle::wrap(raw)? })
    }

    /// Names of the built-in maps.
    pub fn builtin_names() -> Vec<&'static str> {
        let mut v = Vec::new();
        for i in 0usize.. {
            // SAFETY: static storage, NULL past the last.
            let p = unsafe { sys::mvfit_joint_map_builtin_name(i) };
            if p.is_null() {
                break;
            }
            v.push(unsafe { borrowed_str(p) });
        }
        v
    }

    /// Reads a joint-map file ("mvfit-joint-map-1").
    pub fn load(path: impl AsRef<Path>) -> Result<JointMap> {
        let c = cpath(path.as_ref())?;
        let mut raw = ptr::null_mut();
        // SAFETY: valid arguments.
        check(unsafe { sys::mvfit_joint_map_load(&mut raw, c.as_ptr()) })?;
        Ok(JointMap { handle: MapHandle::wrap(raw)? })
    }

    /// A map from entries (validated by the library).
    pub fn new(name: Option<&str>, entries: &[MapEntry]) -> Result<JointMap> {
        let name = name.map(|n| cstring(n, "map name")).transpose()?;
        let truth: Vec<CString> = entries.iter().map(|e| cstring(&e.truth, "truth name")).collect::<Result<_>>()?;
        let a: Vec<CString> = entries.iter().map(|e| cstring(&e.point, "point")).collect::<Result<_>>()?;
        let b: Vec<Option<CString>> =
            entries.iter().map(|e| e.midpoint_with.as_deref().map(|p| cstring(p, "point")).transpose()).collect::<Result<_>>()?;
        let tp: Vec<*const c_char> = truth.iter().map(|c| c.as_ptr()).collect();
        let ap: Vec<*const c_char> = a.iter().map(|c| c.as_ptr()).collect();
        let bp: Vec<*const c_char> = b.iter().map(|c| c.as_ref().map_or(ptr::null(), |c| c.as_ptr())).collect();
        let mut raw = ptr::null_mut();
        // SAFETY: every array has entries.len() valid entries and outlives the call.
        check(unsafe {
            sys::mvfit_joint_map_new(
                &mut raw,
                name.as_ref().map_or(ptr::null(), |c| c.as_ptr()),
                tp.as_ptr(),
                ap.as_ptr(),
                bp.as_ptr(),
                entries.len(),
            )
        })?;
        Ok(JointMap { handle: MapHandle::wrap(raw)? })
    }

    fn raw(&self) -> *const sys::mvfit_joint_map {
        self.handle.0.as_ptr()
    }

    /// The raw handle, for calls through [`crate::sys`]; valid while `self` lives.
    pub fn as_ptr(&self) -> *const sys::mvfit_joint_map {
        self.raw()
    }

    /// The ground-truth joint of each entry, in map order.
    pub fn truth_names(&self) -> Vec<&str> {
        let mut n = 0usize;
        // SAFETY: valid handle; strings owned by it.
        unsafe {
            sys::mvfit_joint_map_num_entries(&mut n, self.raw());
            (0..n)
                .map(|i| {
                    let mut p = ptr::null();
                    sys::mvfit_joint_map_truth_name(&mut p, self.raw(), i);
                    borrowed_str(p)
                })
                .collect()
        }
    }

    /// The mapped points, one per entry, from reported points (J joints then
    /// the layout's keypoints; `layout` None when the map names no keypoint).
    pub fn points(&self, layout: Option<&Layout>, points: &[[f64; 3]]) -> Result<Vec<[f64; 3]>> {
        let l = layout.map_or(ptr::null(), |l| l.as_ptr());
        let mut n = 0usize;
        // SAFETY: count query, then a sized buffer; points holds points.len() rows.
        check(unsafe { sys::mvfit_joint_map_points(ptr::null_mut(), 0, &mut n, self.raw(), l, flat(points), points.len()) })?;
        let mut out = vec![[0.0; 3]; n];
        check(unsafe {
            sys::mvfit_joint_map_points(out.as_mut_ptr() as *mut f64, n, &mut n, self.raw(), l, flat(points), points.len())
        })?;
        Ok(out)
    }
}

/// One fitted frame paired with its ground truth, for [`Offsets::learn`].
/// `P` holds the fit's pose, the model's 3J values: SMPL's `[f64; 72]` (the
/// default, as in 0.x) or a `Vec<f64>` (or any `AsRef<[f64]>`) for any skeleton.
#[derive(Clone, Debug)]
pub struct OffsetFrame<P = [f64; NUM_POSE_PARAMS]> {
    /// The fit's pose values (3 x the model's joints).
    pub pose: P,
    /// Reported points: the J joints then the layout's keypoints (NaN = missing).
    pub points: Vec<[f64; 3]>,
    /// Ground truth, one row per truth joint (NaN = not annotated).
    pub truth: Vec<[f64; 3]>,
}

/// Options of [`Offsets::learn`].
#[derive(Clone, Debug)]
pub struct LearnOptions {
    /// Component-wise median instead of the mean.
    pub median: bool,
    /// Fewer paired frames: the point's offset stays zero.
    pub min_samples: usize,
    /// Provenance kept in the offsets file.
    pub note: Option<String>,
}

impl Default for LearnOptions {
    fn default() -> LearnOptions {
        LearnOptions { median: false, min_samples: 1, note: None }
    }
}

/// One learned offset.
#[derive(Clone, Debug, PartialEq)]
pub struct OffsetInfo {
    /// "joint:left_hip" / "keypoint:LHip".
    pub point: String,
    /// The SMPL joint whose frame `offset` is expressed in.
    pub frame_joint: usize,
    /// Metres, along that joint's local axes.
    pub offset: [f64; 3],
    pub samples: usize,
    pub rms_before: f64,
    pub rms_after: f64,
}

/// Per-point offsets, learned or loaded; immutable, shareable across threads.
#[derive(Clone)]
pub struct Offsets {
    handle: Arc<OffsetsHandle>,
}

impl Offsets {
    /// Learns one offset per single-point entry of `map` from fits of `model`
    /// (any skeleton: each frame's pose holds its 3J values) with `layout`
    /// (None when the map names no keypoint).
    pub fn learn<P: AsRef<[f64]>>(
        model: &Model,
        layout: Option<&Layout>,
        map: &JointMap,
        truth_joint_names: &[&str],
        frames: &[OffsetFrame<P>],
        options: &LearnOptions,
    ) -> Result<Offsets> {
        let names: Vec<CString> = truth_joint_names.iter().map(|n| cstring(n, "truth joint name")).collect::<Result<_>>()?;
        let name_ptrs: Vec<*const c_char> = names.iter().map(|c| c.as_ptr()).collect();
        let pose_len = 3 * model.num_joints();
        let num_points = frames.first().map_or(model.num_joints(), |f| f.points.len());
        let (mut poses, mut points, mut truth) = (Vec::new(), Vec::new(), Vec::new());
        for (i, f) in frames.iter().enumerate() {
            check_len(f.pose.as_ref().len(), pose_len, &format!("frame {}: pose (3 x the model's joints)", i))?;
            if f.points.len() != num_points || f.truth.len() != names.len() {
                return Err(Error::new(
                    ErrorCode::Shape,
                    format!(
                        "frame {}: {} points and {} truth rows, expected {} and {}",
                        i,
                        f.points.len(),
                        f.truth.len(),
                        num_points,
                        names.len()
                    ),
                ));
            }
            poses.extend_from_slice(f.pose.as_ref());
            points.extend(f.points.iter().flatten());
            truth.extend(f.truth.iter().flatten());
        }
        let note = options.note.as_deref().map(|n| cstring(n, "note")).transpose()?;
        let mut s = sys::mvfit_offset_samples::default();
        let mut o = sys::mvfit_offsets_learn_options::default();
        // SAFETY: valid out structs.
        unsafe {
            check(sys::mvfit_offset_samples_init(&mut s, sys::MVFIT_OFFSET_SAMPLES_VERSION))?;
            check(sys::mvfit_offsets_learn_options_init(&mut o, sys::MVFIT_OFFSETS_LEARN_OPTIONS_VERSION))?;
        }
        s.num_frames = frames.len();
        s.num_points = num_points;
        s.poses = poses.as_ptr();
        s.points = points.as_ptr();
        s.num_truth_joints = names.len();
        s.truth_joint_names = name_ptrs.as_ptr();
        s.truth = truth.as_ptr();
        o.median = options.median as i32;
        o.min_samples = options.min_samples;
        o.note = note.as_ref().map_or(ptr::null(), |c| c.as_ptr());
        let mut raw = ptr::null_mut();
        // SAFETY: every array outlives the call; the library copies what it keeps.
        check(unsafe {
            sys::mvfit_offsets_learn(&mut raw, model.as_ptr(), layout.map_or(ptr::null(), |l| l.as_ptr()), map.raw(), &s, &o)
        })?;
        Ok(Offsets { handle: OffsetsHandle::wrap(raw)? })
    }

    /// Reads an offsets file ("mvfit-offsets-1").
    pub fn load(path: impl AsRef<Path>) -> Result<Offsets> {
        let c = cpath(path.as_ref())?;
        let mut raw = ptr::null_mut();
        // SAFETY: valid arguments.
        check(unsafe { sys::mvfit_offsets_load(&mut raw, c.as_ptr()) })?;
        Ok(Offsets { handle: OffsetsHandle::wrap(raw)? })
    }

    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        let c = cpath(path.as_ref())?;
        // SAFETY: valid arguments.
        check(unsafe { sys::mvfit_offsets_save(self.as_ptr(), c.as_ptr()) })
    }

    /// The raw handle, for calls through [`crate::sys`]; valid while `self` lives.
    pub fn as_ptr(&self) -> *const sys::mvfit_offsets {
        self.handle.0.as_ptr()
    }

    pub fn len(&self) -> usize {
        let mut n = 0usize;
        // SAFETY: valid handle.
        unsafe { sys::mvfit_offsets_count(&mut n, self.as_ptr()) };
        n
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The layout the keypoint offsets belong to ("" if none).
    pub fn layout_name(&self) -> &str {
        let mut p = ptr::null();
        // SAFETY: owned by the handle.
        unsafe {
            sys::mvfit_offsets_layout_name(&mut p, self.as_ptr());
            borrowed_str(p)
        }
    }

    pub fn get(&self, index: usize) -> Result<OffsetInfo> {
        let mut i = sys::mvfit_offset_info { version: sys::MVFIT_OFFSET_INFO_VERSION, ..Default::default() };
        // SAFETY: valid out struct; the point string is owned by the handle.
        check(unsafe { sys::mvfit_offsets_get(&mut i, self.as_ptr(), index) })?;
        Ok(OffsetInfo {
            point: unsafe { borrowed_str(i.point) }.to_string(),
            frame_joint: i.frame_joint.max(0) as usize,
            offset: i.offset,
            samples: i.samples,
            rms_before: i.rms_before,
            rms_after: i.rms_after,
        })
    }

    /// Every offset, in order.
    pub fn entries(&self) -> Result<Vec<OffsetInfo>> {
        (0..self.len()).map(|i| self.get(i)).collect()
    }

    /// The reported points (J joints then the layout's keypoints) of a fit with
    /// pose `pose` (the model's 3J values: 72 for SMPL), moved by the offsets.
    pub fn apply(
        &self,
        model: &Model,
        layout: Option<&Layout>,
        pose: &[f64],
        points: &[[f64; 3]],
    ) -> Result<Vec<[f64; 3]>> {
        check_len(pose.len(), 3 * model.num_joints(), "pose (3 x the model's joints)")?;
        let mut out = vec![[0.0; 3]; points.len()];
        // SAFETY: out and points hold points.len() rows.
        check(unsafe {
            sys::mvfit_offsets_apply(
                out.as_mut_ptr() as *mut f64,
                out.len(),
                ptr::null_mut(),
                self.as_ptr(),
                model.as_ptr(),
                layout.map_or(ptr::null(), |l| l.as_ptr()),
                pose.as_ptr(),
                flat(points),
                points.len(),
            )
        })?;
        Ok(out)
    }

    /// A fit result's joints and keypoints (rows as in [`Offsets::apply`]) with
    /// the offsets applied; `layout` is the fitter's (None: the J joints only).
    pub(crate) fn apply_result_raw(&self, result: *const sys::mvfit_fit_result, layout: Option<&Layout>) -> Result<Vec<[f64; 3]>> {
        let l = layout.map_or(ptr::null(), |l| l.as_ptr());
        let mut n = 0usize;
        // SAFETY: count query, then a sized buffer; result is a live handle.
        check(unsafe { sys::mvfit_offsets_apply_result(ptr::null_mut(), 0, &mut n, self.as_ptr(), result, l) })?;
        let mut out = vec![[0.0; 3]; n];
        check(unsafe { sys::mvfit_offsets_apply_result(out.as_mut_ptr() as *mut f64, n, &mut n, self.as_ptr(), result, l) })?;
        Ok(out)
    }
}

impl std::fmt::Debug for Offsets {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Offsets").field("layout", &self.layout_name()).field("len", &self.len()).finish()
    }
}

impl std::fmt::Debug for Truth {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Truth").field("joints", &self.joint_names().len()).field("frames", &self.frames()).finish()
    }
}

impl std::fmt::Debug for JointMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("JointMap").field("truth_names", &self.truth_names()).finish()
    }
}
