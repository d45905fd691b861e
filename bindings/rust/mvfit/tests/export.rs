//! Meshes and glTF takes written from the safe API.

mod support;

use mvfit::{write_glb, write_mesh, BodyParams, ErrorCode, GlbOptions, MeshFormat, Model};
use support::tmp;

#[test]
fn obj_holds_the_posed_mesh() {
    let m = Model::new_default().unwrap();
    let posed = m.forward(&BodyParams::default()).unwrap();
    let faces = m.faces().unwrap();
    let path = tmp("body.obj");
    write_mesh(&path, MeshFormat::Obj, &posed.vertices, &faces).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::remove_file(&path).ok();
    assert_eq!(text.lines().filter(|l| l.starts_with("v ")).count(), m.num_vertices());
    assert_eq!(text.lines().filter(|l| l.starts_with("f ")).count(), m.num_faces());
    // First vertex as written equals the first posed vertex.
    let v: Vec<f64> = text.lines().find(|l| l.starts_with("v ")).unwrap()[2..]
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    for k in 0..3 {
        assert!((v[k] - posed.vertices[0][k]).abs() < 1e-5);
    }
    let bad = [[0, 1, m.num_vertices() as i32]];
    assert_eq!(write_mesh(tmp("bad.obj"), MeshFormat::Obj, &posed.vertices, &bad).unwrap_err().code(), ErrorCode::InvalidArgument);
    assert!(!tmp("bad.obj").exists(), "a failed write leaves no file");
}

#[test]
fn glb_take_is_written() {
    let m = Model::new_default().unwrap();
    let mut poses = vec![[0.0; 72]; 3];
    poses[1][3 * 18 + 1] = -0.8;
    poses[2][3 * 18 + 1] = -1.4;
    let trans = vec![[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.2, 0.0, 0.0]];
    let path = tmp("take.glb");
    write_glb(&path, &m, &[0.5], &poses, &trans, &GlbOptions::default()).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    std::fs::remove_file(&path).ok();
    assert_eq!(&bytes[..4], b"glTF");
    assert_eq!(u32::from_le_bytes([bytes[4], bytes[5], bytes[6], bytes[7]]), 2, "glTF version 2");
    assert_eq!(u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize, bytes.len());

    poses[1][0] = f64::NAN;
    assert_eq!(write_glb(tmp("nan.glb"), &m, &[], &poses, &trans, &GlbOptions::default()).unwrap_err().code(), ErrorCode::NonFinite);
    assert_eq!(write_glb(tmp("x.glb"), &m, &[], &poses, &trans[..2], &GlbOptions::default()).unwrap_err().code(), ErrorCode::Shape);
}
