//! 2D keypoint layouts: built-in and custom (mvfit/layout.h).

use std::ffi::CString;
use std::os::raw::c_char;
use std::ptr::{self, NonNull};
use std::sync::Arc;

use mvfit_sys as sys;

use crate::error::{check, Error, ErrorCode, Result};
use crate::util::{borrowed_str, cstring};

struct Handle(NonNull<sys::mvfit_layout>);

// SAFETY: layout.h: "a layout is immutable after creation; it may be shared by
// any number of threads".
unsafe impl Send for Handle {}
unsafe impl Sync for Handle {}

impl Drop for Handle {
    fn drop(&mut self) {
        // SAFETY: last use of an owned handle.
        unsafe { sys::mvfit_layout_free(self.0.as_ptr()) }
    }
}

/// An immutable keypoint layout (names, skeleton edges, weights, where each
/// keypoint sits on the body). Cheap to clone; shareable across threads.
#[derive(Clone)]
pub struct Layout {
    handle: Arc<Handle>,
}

/// Where (part of) a keypoint sits on the body model.
#[derive(Clone, Debug, PartialEq)]
pub enum AttachTarget {
    /// An SMPL joint, 0..23.
    Joint(usize),
    /// A named landmark vertex of the model ("nose", "left_heel"...).
    Landmark(String),
}

/// One term of a keypoint's attachment: `coef * target`; a keypoint's
/// coefficients sum to 1. A joint term may carry an `offset` (metres, along the
/// rest axes of joint `frame`'s frame, `None` = the term's own joint): the point
/// `joint + Q_frame * offset` then moves and turns with that bone.
#[derive(Clone, Debug, PartialEq)]
pub struct AttachTerm {
    pub target: AttachTarget,
    pub coef: f64,
    pub offset: [f64; 3],
    pub frame: Option<usize>,
}

impl AttachTerm {
    pub fn joint(joint: usize) -> AttachTerm {
        AttachTerm { target: AttachTarget::Joint(joint), coef: 1.0, offset: [0.0; 3], frame: None }
    }
    pub fn landmark(name: &str) -> AttachTerm {
        AttachTerm { target: AttachTarget::Landmark(name.to_string()), coef: 1.0, offset: [0.0; 3], frame: None }
    }
    /// Joint `joint` plus `offset` in the frame of joint `frame` (None: its own).
    pub fn joint_offset(joint: usize, offset: [f64; 3], frame: Option<usize>) -> AttachTerm {
        AttachTerm { target: AttachTarget::Joint(joint), coef: 1.0, offset, frame }
    }
    /// The same term with blend coefficient `coef`.
    pub fn with_coef(mut self, coef: f64) -> AttachTerm {
        self.coef = coef;
        self
    }
}

/// One keypoint of a custom layout.
#[derive(Clone, Debug, PartialEq)]
pub struct KeypointDesc {
    pub name: String,
    /// Fitting weight, >= 0.
    pub weight: f64,
    /// At least one term.
    pub attach: Vec<AttachTerm>,
}

/// A custom layout; `edges` are (parent, child) keypoint indices forming a forest.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LayoutDesc {
    pub name: Option<String>,
    pub keypoints: Vec<KeypointDesc>,
    pub edges: Vec<(usize, usize)>,
}

fn to_u32(v: usize, what: &str) -> Result<u32> {
    u32::try_from(v).map_err(|_| Error::new(ErrorCode::InvalidArgument, format!("{} too large", what)))
}

fn to_i32(v: usize, what: &str) -> Result<i32> {
    i32::try_from(v).map_err(|_| Error::new(ErrorCode::InvalidArgument, format!("{} out of range", what)))
}

impl Layout {
    fn from_raw(raw: *mut sys::mvfit_layout) -> Result<Layout> {
        let p = NonNull::new(raw)
            .ok_or_else(|| Error::new(ErrorCode::Internal, "mvfit returned a NULL layout without an error"))?;
        Ok(Layout { handle: Arc::new(Handle(p)) })
    }

    /// A built-in layout by name, case-insensitive ("BODY_25", "BODY_25B",
    /// "COCO_17", "HALPE_26"); ErrorCode::NotFound otherwise.
    pub fn builtin(name: &str) -> Result<Layout> {
        let c = cstring(name, "layout name")?;
        let mut raw = ptr::null_mut();
        // SAFETY: valid out-pointer and string.
        check(unsafe { sys::mvfit_layout_builtin(&mut raw, c.as_ptr()) })?;
        Layout::from_raw(raw)
    }

    /// Names of the built-in layouts.
    pub fn builtin_names() -> Vec<&'static str> {
        let mut names = Vec::new();
        for i in 0u32.. {
            // SAFETY: static storage, NULL past the last.
            let p = unsafe { sys::mvfit_layout_builtin_name(i) };
            if p.is_null() {
                break;
            }
            names.push(unsafe { borrowed_str(p) });
        }
        names
    }

    /// Creates a layout from a description (validated by the library; the message
    /// names the keypoint, edge or term at fault).
    pub fn custom(desc: &LayoutDesc) -> Result<Layout> {
        let k = desc.keypoints.len();
        let name = desc.name.as_deref().map(|n| cstring(n, "layout name")).transpose()?;
        let names: Vec<CString> =
            desc.keypoints.iter().map(|kp| cstring(&kp.name, "keypoint name")).collect::<Result<_>>()?;
        let name_ptrs: Vec<*const c_char> = names.iter().map(|c| c.as_ptr()).collect();
        let weights: Vec<f64> = desc.keypoints.iter().map(|kp| kp.weight).collect();
        let mut counts = Vec::with_capacity(k);
        let mut landmark_names: Vec<CString> = Vec::new();
        let mut terms: Vec<sys::mvfit_attach_term> = Vec::new();
        let mut offsets: Vec<sys::mvfit_attach_offset> = Vec::new();
        // First pass: own every landmark string (pointers taken once the Vec is final).
        for kp in &desc.keypoints {
            counts.push(to_u32(kp.attach.len(), "term count")?);
            for t in &kp.attach {
                if let AttachTarget::Landmark(l) = &t.target {
                    landmark_names.push(cstring(l, "landmark name")?);
                }
            }
        }
        let mut li = 0;
        for kp in &desc.keypoints {
            for t in &kp.attach {
                let (joint, landmark) = match &t.target {
                    AttachTarget::Joint(j) => (to_i32(*j, "joint index")?, ptr::null()),
                    AttachTarget::Landmark(_) => {
                        li += 1;
                        (-1, landmark_names[li - 1].as_ptr())
                    }
                };
                terms.push(sys::mvfit_attach_term { joint, reserved_: 0, landmark, coef: t.coef });
                let frame_joint = match t.frame {
                    Some(f) => to_i32(f, "offset frame joint")?,
                    None => -1,
                };
                offsets.push(sys::mvfit_attach_offset { frame_joint, reserved_: 0, offset: t.offset });
            }
        }
        let mut edges = Vec::with_capacity(2 * desc.edges.len());
        for &(p, c) in &desc.edges {
            edges.push(to_i32(p, "edge parent")?);
            edges.push(to_i32(c, "edge child")?);
        }
        let mut d = sys::mvfit_layout_desc::default();
        // SAFETY: fills the defaults for the header's version.
        check(unsafe { sys::mvfit_layout_desc_init(&mut d, sys::MVFIT_LAYOUT_DESC_VERSION) })?;
        d.term_offsets = if offsets.is_empty() { ptr::null() } else { offsets.as_ptr() };
        d.num_keypoints = to_u32(k, "keypoint count")?;
        d.name = name.as_ref().map_or(ptr::null(), |c| c.as_ptr());
        d.keypoint_names = if k == 0 { ptr::null() } else { name_ptrs.as_ptr() };
        d.weights = if k == 0 { ptr::null() } else { weights.as_ptr() };
        d.term_counts = if k == 0 { ptr::null() } else { counts.as_ptr() };
        d.terms = if terms.is_empty() { ptr::null() } else { terms.as_ptr() };
        d.num_edges = to_u32(desc.edges.len(), "edge count")?;
        d.edges = if edges.is_empty() { ptr::null() } else { edges.as_ptr() };
        let mut raw = ptr::null_mut();
        // SAFETY: every array lives until after the call (the library copies them).
        check(unsafe { sys::mvfit_layout_new_custom(&mut raw, &d) })?;
        Layout::from_raw(raw)
    }

    /// The raw handle, for calls through [`crate::sys`]; valid while `self` lives.
    pub fn as_ptr(&self) -> *const sys::mvfit_layout {
        self.handle.0.as_ptr()
    }

    pub fn name(&self) -> &str {
        // SAFETY: owned by the layout, which outlives &self.
        unsafe { borrowed_str(sys::mvfit_layout_name(self.as_ptr())) }
    }

    pub fn num_keypoints(&self) -> usize {
        let mut n = 0u32;
        // SAFETY: valid handle.
        unsafe { sys::mvfit_layout_num_keypoints(&mut n, self.as_ptr()) };
        n as usize
    }

    pub fn keypoint_name(&self, index: usize) -> Result<&str> {
        let mut p = ptr::null();
        let i = u32::try_from(index).unwrap_or(u32::MAX);
        // SAFETY: owned by the layout.
        unsafe {
            check(sys::mvfit_layout_keypoint_name(&mut p, self.as_ptr(), i))?;
            Ok(borrowed_str(p))
        }
    }

    /// All keypoint names, in order.
    pub fn keypoint_names(&self) -> Vec<&str> {
        (0..self.num_keypoints()).filter_map(|i| self.keypoint_name(i).ok()).collect()
    }

    pub fn find_keypoint(&self, name: &str) -> Result<usize> {
        let c = cstring(name, "keypoint name")?;
        let mut i = 0u32;
        // SAFETY: valid arguments.
        check(unsafe { sys::mvfit_layout_find_keypoint(&mut i, self.as_ptr(), c.as_ptr()) })?;
        Ok(i as usize)
    }

    pub fn weight(&self, index: usize) -> Result<f64> {
        let mut w = 0.0;
        let i = u32::try_from(index).unwrap_or(u32::MAX);
        // SAFETY: valid arguments.
        check(unsafe { sys::mvfit_layout_weight(&mut w, self.as_ptr(), i) })?;
        Ok(w)
    }

    /// Skeleton edges as (parent, child) keypoint indices.
    pub fn edges(&self) -> Result<Vec<(usize, usize)>> {
        let mut n = 0u32;
        // SAFETY: valid handle.
        check(unsafe { sys::mvfit_layout_num_edges(&mut n, self.as_ptr()) })?;
        let mut raw = vec![0i32; 2 * n as usize];
        // SAFETY: the buffer holds n edges.
        check(unsafe { sys::mvfit_layout_edges(raw.as_mut_ptr(), n, &mut n, self.as_ptr()) })?;
        Ok(raw.chunks(2).map(|e| (e[0] as usize, e[1] as usize)).collect())
    }

    /// Where keypoint `index` sits on the body.
    pub fn attachment(&self, index: usize) -> Result<Vec<AttachTerm>> {
        let i = u32::try_from(index).unwrap_or(u32::MAX);
        let mut n = 0u32;
        // SAFETY: count query: capacity 0 gives MVFIT_EBUFSIZE with the count set
        // (unless there are no terms at all).
        let rc = unsafe { sys::mvfit_layout_attachment(ptr::null_mut(), 0, &mut n, self.as_ptr(), i) };
        if rc != sys::MVFIT_EBUFSIZE {
            check(rc)?;
        }
        let mut raw = vec![sys::mvfit_attach_term::default(); n as usize];
        // SAFETY: the buffer holds n terms; landmark strings are owned by the layout.
        check(unsafe { sys::mvfit_layout_attachment(raw.as_mut_ptr(), n, &mut n, self.as_ptr(), i) })?;
        let mut off = vec![sys::mvfit_attach_offset::default(); n as usize];
        let mut count = 0usize;
        // SAFETY: the buffer holds n offsets, one per term.
        check(unsafe {
            sys::mvfit_layout_attachment_offsets(off.as_mut_ptr(), off.len(), &mut count, self.as_ptr(), index)
        })?;
        Ok(raw
            .iter()
            .zip(off.iter())
            .map(|(t, o)| AttachTerm {
                target: if t.joint >= 0 {
                    AttachTarget::Joint(t.joint as usize)
                } else {
                    AttachTarget::Landmark(unsafe { borrowed_str(t.landmark) }.to_string())
                },
                coef: t.coef,
                offset: o.offset,
                frame: if o.frame_joint >= 0 { Some(o.frame_joint as usize) } else { None },
            })
            .collect())
    }

    /// This layout's keypoints on `model` for `params`, as the fit evaluates
    /// them (offsets included); `None` where the model cannot attach a keypoint.
    /// SMPL's 24 joints only (an error for other skeletons): see
    /// [`Layout::keypoints_on_any`].
    pub fn keypoints_on(&self, model: &crate::Model, params: &crate::BodyParams) -> Result<Vec<Option<[f64; 3]>>> {
        model.require_smpl_joints("Layout::keypoints_on (BodyParams)", "keypoints_on_any with ModelParams")?;
        self.keypoints_raw(model, &params.betas, params.pose.as_ptr(), &params.trans)
    }

    /// [`Layout::keypoints_on`] for a model of any skeleton.
    pub fn keypoints_on_any(&self, model: &crate::Model, params: &crate::ModelParams) -> Result<Vec<Option<[f64; 3]>>> {
        let pose = model.pose_ptr(&params.pose)?;
        self.keypoints_raw(model, &params.betas, pose, &params.trans)
    }

    fn keypoints_raw(&self, model: &crate::Model, betas: &[f64], pose: *const f64, trans: &[f64; 3]) -> Result<Vec<Option<[f64; 3]>>> {
        let k = self.num_keypoints();
        let mut out = vec![0.0f64; 3 * k];
        let mut n = 0usize;
        let bp = if betas.is_empty() { ptr::null() } else { betas.as_ptr() };
        // SAFETY: the buffer holds k rows; pose is NULL or the model's 3J values.
        check(unsafe {
            sys::mvfit_layout_keypoints(out.as_mut_ptr(), k, &mut n, self.as_ptr(), model.as_ptr(), bp, betas.len(), pose, trans.as_ptr())
        })?;
        Ok(out
            .chunks(3)
            .map(|p| if p[0].is_nan() { None } else { Some([p[0], p[1], p[2]]) })
            .collect())
    }

    /// The body part of every keypoint: the whole-body built-ins
    /// (BODY_25_HANDS_FACE, COCO_WHOLEBODY_133, HALPE_136) mark hands and face,
    /// every other layout is all [`KeypointPart::Body`].
    pub fn parts(&self) -> Result<Vec<KeypointPart>> {
        let mut n = 0usize;
        // SAFETY: count query, then a buffer of n values.
        check(unsafe { sys::mvfit_layout_parts(ptr::null_mut(), 0, &mut n, self.as_ptr()) })?;
        let mut raw = vec![0i32; n];
        check(unsafe { sys::mvfit_layout_parts(raw.as_mut_ptr(), n, &mut n, self.as_ptr()) })?;
        raw.into_iter().map(KeypointPart::from_raw).collect()
    }
}

/// Which part of the body a keypoint belongs to (mvfit_keypoint_part): the fit
/// solves hand keypoints in a stage of their own, after the body.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum KeypointPart {
    Body,
    LeftHand,
    RightHand,
    Face,
}

impl KeypointPart {
    fn from_raw(v: i32) -> Result<KeypointPart> {
        // bindgen's constant type (c_uint or c_int) varies: compare as i64.
        let is = |c: i64| v as i64 == c;
        match v {
            _ if is(sys::MVFIT_PART_BODY as i64) => Ok(KeypointPart::Body),
            _ if is(sys::MVFIT_PART_LEFT_HAND as i64) => Ok(KeypointPart::LeftHand),
            _ if is(sys::MVFIT_PART_RIGHT_HAND as i64) => Ok(KeypointPart::RightHand),
            _ if is(sys::MVFIT_PART_FACE as i64) => Ok(KeypointPart::Face),
            _ => Err(Error::new(ErrorCode::Internal, format!("unknown keypoint part {}", v))),
        }
    }
}

impl std::fmt::Debug for Layout {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Layout").field("name", &self.name()).field("num_keypoints", &self.num_keypoints()).finish()
    }
}
