//! Meshes and glTF takes written from the safe API.

mod support;

use mvfit::{write_glb, write_mesh, BodyParams, ErrorCode, GlbOptions, GlbSceneWriter, MeshFormat, Model};
use support::{json, tmp};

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

/// The accessor of a sampler's keys (its input) for the channel of `node` and `path`.
fn key_times(g: &json::Json, node: usize, path: &str) -> Option<(usize, f64, f64)> {
    let anim = &g.get("animations").arr()[0];
    for ch in anim.get("channels").arr() {
        let t = ch.get("target");
        if t.get("node").num() == Some(node as f64) && t.get("path").str() == Some(path) {
            let s = &anim.get("samplers").arr()[ch.get("sampler").num()? as usize];
            let a = &g.get("accessors").arr()[s.get("input").num()? as usize];
            return Some((a.get("count").num()? as usize, a.get("min").arr()[0].num()?, a.get("max").arr()[0].num()?));
        }
    }
    None
}

#[test]
fn glb_scene_holds_every_person() {
    let m = Model::new_default().unwrap();
    let o = GlbOptions::default();
    let path = tmp("scene.glb");
    let mut w = GlbSceneWriter::new(&path, &m, &o).unwrap();
    let mut pose = vec![0.0; 3 * m.num_joints()];
    pose[3 * 18 + 1] = -0.8;
    // Person 0 in scene frames 0..4 (two batches), person 3 in frames 2..6, interleaved.
    w.add(0, 0, &[pose.clone(), pose.clone()], &[[0.0, 0.0, 0.0], [0.1, 0.0, 0.0]]).unwrap();
    w.add(3, 2, &vec![pose.clone(); 4], &[[1.0, 0.0, 0.0]; 4]).unwrap();
    w.add(0, 2, &vec![pose.clone(); 2], &[[0.2, 0.0, 0.0]; 2]).unwrap();
    // Bad batches change nothing: wrong pose length, NaN, a frame not after the person's last, a negative id.
    assert_eq!(w.add(0, 4, &[vec![0.0; 5]], &[[0.0; 3]]).unwrap_err().code(), ErrorCode::Shape);
    let mut nan = pose.clone();
    nan[4] = f64::NAN;
    assert_eq!(w.add(0, 4, &[nan], &[[0.0; 3]]).unwrap_err().code(), ErrorCode::NonFinite);
    assert_eq!(w.add(0, 3, &[pose.clone()], &[[0.0; 3]]).unwrap_err().code(), ErrorCode::InvalidArgument);
    assert_eq!(w.add(-1, 0, &[pose.clone()], &[[0.0; 3]]).unwrap_err().code(), ErrorCode::InvalidArgument);
    assert_eq!(w.set_shape(0, &vec![0.0; m.num_betas() + 1]).unwrap_err().code(), ErrorCode::InvalidArgument);
    w.set_shape(0, &[0.5]).unwrap();
    // A person with frames and no shape: refused, and the writer still takes the shape.
    assert_eq!(w.finish().unwrap_err().code(), ErrorCode::InvalidArgument);
    assert!(!path.exists());
    w.set_shape(3, &[-1.0, 0.3]).unwrap();
    w.finish().unwrap();
    assert_eq!(w.add(0, 9, &[pose.clone()], &[[0.0; 3]]).unwrap_err().code(), ErrorCode::InvalidArgument, "finished");
    drop(w);

    let bytes = std::fs::read(&path).unwrap();
    std::fs::remove_file(&path).ok();
    let glb = json::read_glb(&bytes).unwrap();
    let g = &glb.json;
    assert_eq!(g.get("asset").get("version").str(), Some("2.0"));
    assert_eq!(g.get("buffers").arr()[0].get("byteLength").num(), Some(glb.bin.len() as f64));
    let skins = g.get("skins").arr();
    assert_eq!(skins.len(), 2, "one skin per person");
    assert_eq!(g.get("meshes").arr().len(), 2);
    assert_eq!(g.get("animations").arr().len(), 1);
    let fps = o.fps;
    for (s, (id, first, frames)) in skins.iter().zip([(0, 0usize, 4usize), (3, 2, 4)]) {
        assert_eq!(s.get("name").str(), Some(format!("person_{}", id).as_str()));
        let joints = s.get("joints").arr();
        assert_eq!(joints.len(), m.num_joints(), "the model's joints");
        // The person's mesh node carries its skin.
        let nodes = g.get("nodes").arr();
        let mesh_node = nodes.iter().find(|n| n.get("name").str() == Some(format!("person_{}", id).as_str())).unwrap();
        assert!(mesh_node.get("skin").num().is_some() && mesh_node.get("mesh").num().is_some());
        // Its root joint's translation keys: its own frames only, at frame / fps.
        let root = joints[0].num().unwrap() as usize;
        let (count, t0, t1) = key_times(g, root, "translation").unwrap();
        assert_eq!(count, frames);
        assert!((t0 - first as f64 / fps).abs() < 1e-6 && (t1 - (first + frames - 1) as f64 / fps).abs() < 1e-6, "{} {}", t0, t1);
        // Hidden outside them: a scale track keyed from frame 0.
        let (_, s0, _) = key_times(g, root, "scale").unwrap();
        assert!(s0.abs() < 1e-9);
    }

    // Dropped unfinished: nothing at the path.
    let p2 = tmp("unfinished.glb");
    let mut w = GlbSceneWriter::new(&p2, &m, &o).unwrap();
    w.add(1, 0, &[pose.clone()], &[[0.0; 3]]).unwrap();
    drop(w);
    assert!(!p2.exists());
    assert_eq!(GlbSceneWriter::new(tmp("no/such/dir/x.glb"), &m, &o).err().unwrap().code(), ErrorCode::Io);
}
