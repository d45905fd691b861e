//! The streaming one-body glTF writer (GlbWriter) from the safe API: SMPL-X
//! expressions as morph targets and a weights track (make_hands.py's
//! smplx_face.npz, ctest's whole_body_face fixture), read back with the tests'
//! JSON reader and compared byte for byte with the C API's writer; the body
//! take without expressions equals write_glb's; every refusal.

mod support;

use std::ffi::CString;
use std::path::Path;
use std::ptr;

use mvfit::{sys, write_glb, ErrorCode, GlbOptions, GlbSceneWriter, GlbWriter, Model};
use support::{json, tmp, whole_body_model};

const E: usize = 10;
const F: usize = 6;
const BETAS: [f64; 2] = [0.7, -0.4];

/// F frames of a 55-joint model: the root turning, the jaw opening, an arm
/// raised; every frame its own expression (magnitudes up to 1.5).
fn take(joints: usize) -> (Vec<Vec<f64>>, Vec<[f64; 3]>, Vec<[f64; E]>) {
    let mut poses = vec![vec![0.0; 3 * joints]; F];
    let mut trans = vec![[0.0; 3]; F];
    let mut expr = vec![[0.0; E]; F];
    for f in 0..F {
        poses[f][1] = 0.3 * f as f64;
        poses[f][3 * 16 + 2] = -0.9;
        poses[f][3 * 22] = 0.05 * f as f64;
        trans[f] = [0.1 * f as f64, 0.9, -0.05 * f as f64];
        for e in 0..E {
            expr[f][e] = 1.5 * (0.7 * f as f64 + 1.1 * e as f64).sin();
        }
    }
    (poses, trans, expr)
}

fn opts() -> GlbOptions {
    GlbOptions { num_expression: E, ..Default::default() }
}

/// The same take through the C API's writer directly, in one batch.
fn write_with_c_api(path: &Path, model: &Model, poses: &[Vec<f64>], trans: &[[f64; 3]], expr: &[[f64; E]]) {
    let c = CString::new(path.to_str().unwrap()).unwrap();
    let mut o = sys::mvfit_glb_options::default();
    let flat_p: Vec<f64> = poses.iter().flatten().copied().collect();
    let flat_t: Vec<f64> = trans.iter().flatten().copied().collect();
    let flat_e: Vec<f64> = expr.iter().flatten().copied().collect();
    // SAFETY: valid out structs and pointers; every array holds F rows.
    unsafe {
        assert_eq!(sys::mvfit_glb_options_init(&mut o, sys::MVFIT_GLB_OPTIONS_VERSION), 0);
        o.num_expression = E;
        let mut w = ptr::null_mut();
        assert_eq!(sys::mvfit_glb_writer_new(&mut w, c.as_ptr(), model.as_ptr(), &o), 0);
        assert_eq!(sys::mvfit_glb_writer_add_frames(w, flat_p.as_ptr(), flat_t.as_ptr(), flat_e.as_ptr(), F), 0);
        assert_eq!(sys::mvfit_glb_writer_finish(w, BETAS.as_ptr(), BETAS.len()), 0);
        sys::mvfit_glb_writer_free(w);
    }
}

fn index(j: &json::Json) -> usize {
    j.num().expect("an index") as usize
}

/// The float32 values of accessor `a` (tightly packed, as mvfit writes them).
fn floats(g: &json::Json, bin: &[u8], a: usize) -> Vec<f32> {
    let acc = &g.get("accessors").arr()[a];
    assert_eq!(acc.get("componentType").num(), Some(5126.0), "FLOAT");
    let width = match acc.get("type").str() {
        Some("SCALAR") => 1,
        Some("VEC3") => 3,
        Some("VEC4") => 4,
        t => panic!("accessor type {:?}", t),
    };
    let view = &g.get("bufferViews").arr()[index(acc.get("bufferView"))];
    let start = view.get("byteOffset").num().unwrap_or(0.0) as usize + acc.get("byteOffset").num().unwrap_or(0.0) as usize;
    let n = width * index(acc.get("count"));
    (0..n).map(|i| f32::from_le_bytes(bin[start + 4 * i..start + 4 * i + 4].try_into().unwrap())).collect()
}

#[test]
fn expressions_become_morph_targets_and_a_weights_track() {
    let model = match whole_body_model("smplx_face.npz") {
        Some(m) => m,
        None => return,
    };
    assert_eq!((model.num_joints(), model.num_expression()), (55, E));
    let (poses, trans, mut expr) = take(55);
    let path = tmp("expr.glb");
    let mut w = GlbWriter::new(&path, &model, &opts()).unwrap();
    w.add_frames(&poses[..2], &trans[..2], Some(&expr[..2])).unwrap();
    // Lengths are checked by the binding (Shape) before the library is called.
    let short: Vec<Vec<f64>> = expr[2..4].iter().map(|r| r[..E - 1].to_vec()).collect();
    let e = w.add_frames(&poses[2..4], &trans[2..4], Some(&short)).unwrap_err();
    assert_eq!(e.code(), ErrorCode::Shape);
    assert!(e.message().contains("expressions[0] (GlbOptions::num_expression values) has 9 elements, expected 10"), "{}", e.message());
    let e = w.add_frames(&poses[2..4], &trans[2..4], Some(&expr[2..3])).unwrap_err();
    assert!(e.code() == ErrorCode::Shape && e.message().contains("one row per pose"), "{}", e.message());
    assert_eq!(w.add_frames(&[[0.0; 72]], &trans[2..3], Some(&expr[2..3])).unwrap_err().code(), ErrorCode::Shape);
    // A NaN in the second frame of a batch: the library refuses it whole.
    let keep = expr[3][4];
    expr[3][4] = f64::NAN;
    let e = w.add_frames(&poses[2..], &trans[2..], Some(&expr[2..])).unwrap_err();
    assert_eq!(e.code(), ErrorCode::NonFinite);
    assert!(e.message().contains("expressions"), "{}", e.message());
    expr[3][4] = keep;
    w.add_frames(&poses[2..], &trans[2..], Some(&expr[2..])).unwrap();
    assert!(!path.exists(), "nothing before finish");
    w.finish(&BETAS).unwrap();
    assert_eq!(w.add(&poses[..1], &trans[..1]).unwrap_err().code(), ErrorCode::InvalidArgument, "finished");
    drop(w);
    let bytes = std::fs::read(&path).unwrap();
    std::fs::remove_file(&path).ok();

    // The C API's writer, given the same frames in one batch, writes the same
    // bytes: the refused batches added nothing.
    let c_path = tmp("expr_c.glb");
    write_with_c_api(&c_path, &model, &poses, &trans, &expr);
    let c_bytes = std::fs::read(&c_path).unwrap();
    std::fs::remove_file(&c_path).ok();
    assert!(bytes == c_bytes, "binding {} bytes, C API {} bytes", bytes.len(), c_bytes.len());

    let glb = json::read_glb(&bytes).unwrap();
    let g = &glb.json;
    let meshes = g.get("meshes").arr();
    assert_eq!(meshes.len(), 1);
    let targets = meshes[0].get("primitives").arr()[0].get("targets").arr();
    assert_eq!(targets.len(), E, "one morph target per expression direction");
    let names: Vec<&str> = meshes[0].get("extras").get("targetNames").arr().iter().map(|n| n.str().unwrap()).collect();
    let want: Vec<String> = (0..E).map(|e| format!("expression_{}", e)).collect();
    assert_eq!(names, want);
    // The targets move the face: each is a non-zero displacement field.
    let vertices = model.num_vertices();
    for t in targets {
        let d = floats(g, &glb.bin, index(t.get("POSITION")));
        assert_eq!(d.len(), 3 * vertices);
        assert!(d.iter().any(|x| x.abs() > 1e-4), "an all-zero target");
    }
    // The weights track: on the mesh node, one key per frame at f / fps, the
    // given values as float32 (frame after frame, E each).
    let nodes = g.get("nodes").arr();
    let mesh_node = nodes.iter().position(|n| n.get("mesh").num().is_some()).unwrap();
    let anim = &g.get("animations").arr()[0];
    let ch = anim
        .get("channels")
        .arr()
        .iter()
        .find(|c| c.get("target").get("path").str() == Some("weights"))
        .expect("a weights channel");
    assert_eq!(index(ch.get("target").get("node")), mesh_node);
    let s = &anim.get("samplers").arr()[index(ch.get("sampler"))];
    let times = floats(g, &glb.bin, index(s.get("input")));
    assert_eq!(times.len(), F);
    for (f, t) in times.iter().enumerate() {
        assert_eq!(*t, (f as f64 / 30.0) as f32);
    }
    let weights = floats(g, &glb.bin, index(s.get("output")));
    let given: Vec<f32> = expr.iter().flatten().map(|v| *v as f32).collect();
    assert_eq!(weights, given);
}

#[test]
fn expression_counts_the_writers_cannot_take_are_refused() {
    let model = match whole_body_model("smplx_face.npz") {
        Some(m) => m,
        None => return,
    };
    let path = tmp("refused.glb");
    // More than the model's directions.
    let e = GlbWriter::new(&path, &model, &GlbOptions { num_expression: E + 1, ..Default::default() }).unwrap_err();
    assert_eq!(e.code(), ErrorCode::InvalidArgument);
    assert!(e.message().contains("exceeds the model's 10 expression directions"), "{}", e.message());
    // The one-shot writer and the scene carry no expression.
    let (poses, trans, _) = take(55);
    let e = write_glb(&path, &model, &BETAS, &poses, &trans, &opts()).unwrap_err();
    assert_eq!(e.code(), ErrorCode::InvalidArgument);
    assert!(e.message().contains("mvfit_glb_writer_add_frames"), "{}", e.message());
    assert_eq!(GlbSceneWriter::new(&path, &model, &opts()).err().unwrap().code(), ErrorCode::InvalidArgument);
    // Any expression on a model without directions.
    let body = Model::new_default().unwrap();
    let one = GlbOptions { num_expression: 1, ..Default::default() };
    assert_eq!(GlbWriter::new(&path, &body, &one).unwrap_err().code(), ErrorCode::InvalidArgument);
    assert!(!path.exists());
    // E = 0 on the face model: rows of 0 values are consistent, others are not.
    let mut w = GlbWriter::new(&path, &model, &GlbOptions::default()).unwrap();
    assert_eq!(w.add_frames(&poses[..1], &trans[..1], Some(&[[0.5; 3]][..])).unwrap_err().code(), ErrorCode::Shape);
    w.add_frames(&poses[..1], &trans[..1], Some(&[[0.0f64; 0]][..])).unwrap();
    w.add_frames(&poses[1..2], &trans[1..2], None::<&[Vec<f64>]>).unwrap();
    w.finish(&[]).unwrap();
    let glb = json::read_glb(&std::fs::read(&path).unwrap()).unwrap();
    std::fs::remove_file(&path).ok();
    assert!(glb.json.get("meshes").arr()[0].get("primitives").arr()[0].get("targets").arr().is_empty());
}

#[test]
fn a_body_take_streams_to_write_glbs_file() {
    let model = Model::new_default().unwrap();
    assert_eq!(GlbOptions::default().num_expression, 0);
    let (poses, trans, _) = take(24);
    let o = GlbOptions { z_up: true, fps: 60.0, num_expression: 0 };
    let one_shot = tmp("oneshot.glb");
    write_glb(&one_shot, &model, &[0.5], &poses, &trans, &o).unwrap();
    // Batches from another thread: the writer is Send.
    let path = tmp("streamed.glb");
    let mut w = GlbWriter::new(&path, &model, &o).unwrap();
    assert_eq!(w.finish(&[0.5]).unwrap_err().code(), ErrorCode::InvalidArgument, "no frame yet");
    let (p2, t2) = (poses.clone(), trans.clone());
    let mut w = std::thread::spawn(move || {
        w.add(&p2[..4], &t2[..4]).unwrap();
        w
    })
    .join()
    .unwrap();
    w.add(&poses[4..], &trans[4..]).unwrap();
    assert_eq!(w.finish(&vec![0.0; model.num_betas() + 1]).unwrap_err().code(), ErrorCode::InvalidArgument);
    let mut nan = poses[0].clone();
    nan[5] = f64::NAN;
    assert_eq!(w.add(&[nan], &trans[..1]).unwrap_err().code(), ErrorCode::NonFinite);
    assert_eq!(w.add(&poses[..2], &trans[..1]).unwrap_err().code(), ErrorCode::Shape);
    w.finish(&[0.5]).unwrap();
    drop(w);
    let (a, b) = (std::fs::read(&one_shot).unwrap(), std::fs::read(&path).unwrap());
    std::fs::remove_file(&one_shot).ok();
    std::fs::remove_file(&path).ok();
    assert!(a == b, "write_glb {} bytes, GlbWriter {} bytes", a.len(), b.len());

    // Dropped unfinished: nothing at the path; a missing folder is an I/O error.
    let p = tmp("unfinished1.glb");
    let mut w = GlbWriter::new(&p, &model, &o).unwrap();
    w.add(&poses, &trans).unwrap();
    drop(w);
    assert!(!p.exists());
    assert_eq!(GlbWriter::new(tmp("no/such/dir/x.glb"), &model, &o).unwrap_err().code(), ErrorCode::Io);
}
