//! Several people: association across views, tracking with stable ids, one body
//! per person (mvfit/multi.h, docs/multi.md).
//!
//! A frame is every view's people, view after view, each `num_keypoints` rows
//! of `[x, y, confidence]` (pixels), with the number of people per view; the
//! people of a view come in any order, and fragments, duplicates and false
//! detections are normal input.

use std::ptr::{self, NonNull};

use mvfit_sys as sys;

use crate::camera::Rig;
use crate::error::{check, Error, ErrorCode, Result};
use crate::fit::{FitResult, Fitter};
use crate::take::TakeParam;
use crate::triangulate::{TriangulateOptions, Triangulation};

/// Creation-time options. `Default` is the library's default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackerOptions {
    /// Fit a body per track (needs a fitter); false: associate and track only.
    pub fit: bool,
    /// Frame rate: speeds and the takes' smoothness are per second.
    pub fps: f64,
    /// Keypoints per person; 0: the fitter's layout (required without one).
    pub num_keypoints: u32,
    /// At most this many confirmed tracks at a time (0: no limit).
    pub max_people: u32,
    /// Consecutive frames before a track gets its id...
    pub min_hits: u32,
    /// ... when no frame saw it in three views or more.
    pub min_hits_two_views: u32,
    /// Frames a confirmed track survives unseen.
    pub max_missed: u32,
    /// Triangulated keypoints a person needs.
    pub min_keypoints: u32,
    /// Views a person needs (>= 2).
    pub min_views: u32,
    /// Each track's shape: the mean of its first N fits, then held (0: free).
    pub shape_frames: u32,
    /// Keep each track's frames for [`Tracker::refine`].
    pub take: bool,
    /// Mean epipolar distance (px) at which two detections stop matching.
    pub epipolar_px: f64,
    /// Median reprojection error (px) below which a detection joins a person.
    pub join_px: f64,
    /// Keypoints the association compares.
    pub min_confidence: f64,
    /// A track's keypoints move at most this far from their prediction (m, median).
    pub gate_m: f64,
    /// The same before a track is confirmed.
    pub tentative_gate_m: f64,
    /// The gate widens by this per second unseen (m/s).
    pub max_speed_mps: f64,
    /// Triangulation of each person; None: the fitter's settings (or the defaults).
    pub triangulation: Option<TriangulateOptions>,
}

impl Default for TrackerOptions {
    fn default() -> Self {
        let mut o = raw_default();
        // SAFETY: valid out struct; the header's own version is always known.
        unsafe { sys::mvfit_tracker_options_init(&mut o, sys::MVFIT_TRACKER_OPTIONS_VERSION) };
        TrackerOptions {
            fit: o.fit != 0,
            fps: o.fps,
            num_keypoints: o.num_keypoints,
            max_people: o.max_people,
            min_hits: o.min_hits,
            min_hits_two_views: o.min_hits_two_views,
            max_missed: o.max_missed,
            min_keypoints: o.min_keypoints,
            min_views: o.min_views,
            shape_frames: o.shape_frames,
            take: o.take != 0,
            epipolar_px: o.epipolar_px,
            join_px: o.join_px,
            min_confidence: o.min_confidence,
            gate_m: o.gate_m,
            tentative_gate_m: o.tentative_gate_m,
            max_speed_mps: o.max_speed_mps,
            triangulation: None,
        }
    }
}

fn raw_default() -> sys::mvfit_tracker_options {
    // SAFETY: a plain C struct of numbers and one pointer; all zero is a valid value.
    unsafe { std::mem::zeroed() }
}

/// What one frame did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameSummary {
    pub frame: usize,
    pub detections: usize,
    /// Detections that became part of a person (fragments and duplicates included).
    pub detections_assigned: usize,
    /// People the association found.
    pub people: usize,
    /// Confirmed tracks observed in this frame.
    pub tracks_observed: usize,
    /// Tracks that got their id in this frame.
    pub tracks_confirmed: usize,
    pub tracks_ended: usize,
    /// Per-frame fits run (a newly confirmed track's earlier frames included).
    pub fits: usize,
    pub fits_failed: usize,
    pub association_seconds: f64,
    pub tracking_seconds: f64,
    pub fit_seconds: f64,
}

/// A track.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TrackInfo {
    pub id: i32,
    /// May be observed again (false: unseen for more than max_missed frames).
    pub live: bool,
    pub first_frame: usize,
    pub last_seen: usize,
    pub frames_observed: usize,
    pub frames_fitted: usize,
}

/// What a refinement of a track's take did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RefineSummary {
    pub iterations: i32,
    pub factorizations: i32,
    /// Stopped on the tolerance (false: iteration limit).
    pub converged: bool,
    pub objective_before: f64,
    pub objective_after: f64,
    pub seconds: f64,
}

/// Associates, tracks and fits people frame after frame. Used by one thread at
/// a time (`Send`, not `Sync`; methods that change it take `&mut self`).
pub struct Tracker {
    raw: NonNull<sys::mvfit_tracker>,
    views: usize,
    num_keypoints: usize,
}

// SAFETY: multi.h: "a tracker is used by one thread at a time"; it copied the
// rig and the fitter, so it may move between threads.
unsafe impl Send for Tracker {}

impl Drop for Tracker {
    fn drop(&mut self) {
        // SAFETY: owned handle, last use.
        unsafe { sys::mvfit_tracker_free(self.raw.as_ptr()) }
    }
}

/// Reads an i32 list through the one buffer protocol.
fn ids_from(f: impl Fn(*mut i32, usize, &mut usize) -> i32) -> Result<Vec<i32>> {
    let mut n = 0usize;
    check(f(ptr::null_mut(), 0, &mut n))?;
    let mut v = vec![0i32; n];
    check(f(v.as_mut_ptr(), n, &mut n))?;
    v.truncate(n);
    Ok(v)
}

impl Tracker {
    /// A tracker for the cameras of `rig` (copied). `fitter`: the template of
    /// every track's fitter (its configuration is copied now), or None with
    /// `options.fit` false and `options.num_keypoints` set.
    pub fn new(rig: &Rig, fitter: Option<&Fitter>, options: &TrackerOptions) -> Result<Tracker> {
        let tri = options.triangulation.map(|t| t.to_raw());
        let mut o = raw_default();
        o.version = sys::MVFIT_TRACKER_OPTIONS_VERSION;
        o.fit = options.fit as i32;
        o.fps = options.fps;
        o.num_keypoints = options.num_keypoints;
        o.max_people = options.max_people;
        o.min_hits = options.min_hits;
        o.min_hits_two_views = options.min_hits_two_views;
        o.max_missed = options.max_missed;
        o.min_keypoints = options.min_keypoints;
        o.min_views = options.min_views;
        o.shape_frames = options.shape_frames;
        o.take = options.take as i32;
        o.epipolar_px = options.epipolar_px;
        o.join_px = options.join_px;
        o.min_confidence = options.min_confidence;
        o.gate_m = options.gate_m;
        o.tentative_gate_m = options.tentative_gate_m;
        o.max_speed_mps = options.max_speed_mps;
        o.triangulation = tri.as_ref().map_or(ptr::null(), |t| t as *const _);
        let mut raw = ptr::null_mut();
        // SAFETY: valid handles or NULL; `tri` outlives the call (not retained).
        check(unsafe {
            sys::mvfit_tracker_new(&mut raw, rig.as_ptr(), fitter.map_or(ptr::null(), |f| f.as_ptr()), &o)
        })?;
        let raw = NonNull::new(raw).ok_or_else(|| Error::new(ErrorCode::Internal, "mvfit returned a NULL tracker"))?;
        let num_keypoints = match fitter {
            Some(f) if options.num_keypoints == 0 => f.num_keypoints(),
            _ => options.num_keypoints as usize,
        };
        Ok(Tracker { raw, views: rig.num_cameras(), num_keypoints })
    }

    /// Keypoints per person.
    pub fn num_keypoints(&self) -> usize {
        self.num_keypoints
    }

    /// Adds the next frame: `keypoints` holds every view's people, view after
    /// view, `num_keypoints` rows each; `num_people[v]` people in view v.
    pub fn add_frame(&mut self, keypoints: &[[f64; 3]], num_people: &[usize]) -> Result<FrameSummary> {
        let people: usize = num_people.iter().sum();
        if keypoints.len() != people * self.num_keypoints {
            return Err(Error::new(
                ErrorCode::Shape,
                format!(
                    "{} keypoint rows for {} people of {} keypoints",
                    keypoints.len(),
                    people,
                    self.num_keypoints
                ),
            ));
        }
        let mut s: sys::mvfit_tracker_frame_summary = unsafe { std::mem::zeroed() };
        s.version = sys::MVFIT_TRACKER_FRAME_SUMMARY_VERSION;
        // SAFETY: the buffer holds people * num_keypoints rows, num_people one count per view given.
        check(unsafe {
            sys::mvfit_tracker_add_frame(
                &mut s,
                self.raw.as_ptr(),
                if keypoints.is_empty() { ptr::null() } else { keypoints.as_ptr() as *const f64 },
                num_people.as_ptr(),
                num_people.len(),
                self.num_keypoints,
            )
        })?;
        Ok(FrameSummary {
            frame: s.frame,
            detections: s.detections,
            detections_assigned: s.detections_assigned,
            people: s.people,
            tracks_observed: s.tracks_observed,
            tracks_confirmed: s.tracks_confirmed,
            tracks_ended: s.tracks_ended,
            fits: s.fits,
            fits_failed: s.fits_failed,
            association_seconds: s.association_seconds,
            tracking_seconds: s.tracking_seconds,
            fit_seconds: s.fit_seconds,
        })
    }

    /// Frames added so far.
    pub fn num_frames(&self) -> Result<usize> {
        let mut n = 0usize;
        // SAFETY: valid handle.
        check(unsafe { sys::mvfit_tracker_num_frames(&mut n, self.raw.as_ptr()) })?;
        Ok(n)
    }

    /// Ids of the confirmed tracks observed in the last frame, ascending.
    pub fn observed(&self) -> Result<Vec<i32>> {
        // SAFETY: the buffer protocol with a sized buffer.
        ids_from(|p, c, n| unsafe { sys::mvfit_tracker_observed(p, c, n, self.raw.as_ptr()) })
    }

    /// Ids of every confirmed track held (live or ended), ascending.
    pub fn ids(&self) -> Result<Vec<i32>> {
        // SAFETY: as above.
        ids_from(|p, c, n| unsafe { sys::mvfit_tracker_ids(p, c, n, self.raw.as_ptr()) })
    }

    /// Per detection of the last frame (in the order given), its track's id or -1.
    pub fn assignment(&self) -> Result<Vec<i32>> {
        // SAFETY: as above.
        ids_from(|p, c, n| unsafe { sys::mvfit_tracker_assignment(p, c, n, self.raw.as_ptr()) })
    }

    /// Describes track `id`.
    pub fn track(&self, id: i32) -> Result<TrackInfo> {
        let mut i: sys::mvfit_track_info = unsafe { std::mem::zeroed() };
        i.version = sys::MVFIT_TRACK_INFO_VERSION;
        // SAFETY: valid out struct with its version set.
        check(unsafe { sys::mvfit_tracker_track(&mut i, self.raw.as_ptr(), id) })?;
        Ok(TrackInfo {
            id: i.id,
            live: i.live != 0,
            first_frame: i.first_frame,
            last_seen: i.last_seen,
            frames_observed: i.frames_observed,
            frames_fitted: i.frames_fitted,
        })
    }

    /// Track `id`'s triangulated keypoints in `frame` (NaN where missing).
    pub fn points(&self, id: i32, frame: usize) -> Result<Triangulation> {
        let k = self.num_keypoints;
        let mut points = vec![[0.0; 3]; k];
        let mut info = vec![sys::mvfit_triangulated_info::default(); k];
        let mut n = 0usize;
        // SAFETY: both buffers hold k keypoints.
        check(unsafe {
            sys::mvfit_tracker_track_points(
                points.as_mut_ptr() as *mut f64,
                info.as_mut_ptr(),
                k,
                &mut n,
                self.raw.as_ptr(),
                id,
                frame,
            )
        })?;
        Ok(Triangulation::from_raw(points, info))
    }

    /// Per view, the index (within that view) of the detection track `id` was
    /// made of in `frame`, None where none.
    pub fn detections(&self, id: i32, frame: usize) -> Result<Vec<Option<usize>>> {
        let mut d = vec![0i32; self.views];
        let mut n = 0usize;
        // SAFETY: the buffer holds one entry per view.
        check(unsafe {
            sys::mvfit_tracker_track_detections(d.as_mut_ptr(), d.len(), &mut n, self.raw.as_ptr(), id, frame)
        })?;
        Ok(d.into_iter().map(|i| if i >= 0 { Some(i as usize) } else { None }).collect())
    }

    /// Track `id`'s body in `frame`: refined if [`Tracker::refine`] covered it,
    /// else the per-frame fit.
    pub fn result(&mut self, id: i32, frame: usize) -> Result<FitResult> {
        let mut raw = ptr::null_mut();
        // SAFETY: valid handle; a new result is ours.
        check(unsafe { sys::mvfit_tracker_track_result(&mut raw, self.raw.as_ptr(), id, frame) })?;
        let raw = NonNull::new(raw).ok_or_else(|| Error::new(ErrorCode::Internal, "mvfit returned no result"))?;
        Ok(FitResult::from_raw(raw))
    }

    /// Refines track `id`'s take over frames [first, first + count) (clipped
    /// to the frames it holds).
    pub fn refine(&mut self, id: i32, first: usize, count: usize) -> Result<RefineSummary> {
        let mut s: sys::mvfit_take_summary = unsafe { std::mem::zeroed() };
        s.version = sys::MVFIT_TAKE_SUMMARY_VERSION;
        // SAFETY: valid out struct with its version set.
        check(unsafe { sys::mvfit_tracker_refine(&mut s, self.raw.as_ptr(), id, first, count) })?;
        Ok(RefineSummary {
            iterations: s.iterations,
            factorizations: s.factorizations,
            converged: s.converged != 0,
            objective_before: s.objective_before,
            objective_after: s.objective_after,
            seconds: s.seconds,
        })
    }

    /// Sets a take refinement parameter for every track, now and later.
    pub fn set_take_param(&mut self, param: TakeParam, value: f64) -> Result<()> {
        // SAFETY: valid handle.
        check(unsafe { sys::mvfit_tracker_set_take_param(self.raw.as_ptr(), param.raw(), value) })
    }

    pub fn take_param(&self, param: TakeParam) -> Result<f64> {
        let mut v = 0.0;
        // SAFETY: valid handle, read only.
        check(unsafe { sys::mvfit_tracker_get_take_param(&mut v, self.raw.as_ptr(), param.raw()) })?;
        Ok(v)
    }

    /// Frees what the frames before `before` hold and the tracks that ended before it.
    pub fn release(&mut self, before: usize) -> Result<()> {
        // SAFETY: valid handle.
        check(unsafe { sys::mvfit_tracker_release(self.raw.as_ptr(), before) })
    }
}

impl std::fmt::Debug for Tracker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Tracker").field("views", &self.views).field("num_keypoints", &self.num_keypoints).finish()
    }
}
