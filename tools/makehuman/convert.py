#!/usr/bin/env python3
"""Converts the MakeHuman / MPFB2 assets (CC0) into mvfit's default body model.

    tools/makehuman/fetch_assets.sh ASSETS            # the inputs, checksummed
    /usr/bin/python3 tools/makehuman/convert.py --assets ASSETS \\
        --out data/model/makehuman.npz --report data/model/makehuman-report.md

Output: an SMPL-format .npz (README "Body models") with mvfit's landmark keys,
float32, without posedirs (the model has no pose correctives; mvfit reads a
missing posedirs as none). Deterministic: the same inputs, options and numpy
give the same bytes. See tools/makehuman/README.md for every step and choice.
"""
import argparse
import hashlib
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import assets      # noqa: E402
import landmarks   # noqa: E402
import macro       # noqa: E402
import npzout      # noqa: E402
import population  # noqa: E402
import regressor   # noqa: E402
import report      # noqa: E402
import shape       # noqa: E402
import skeleton    # noqa: E402
import skin        # noqa: E402

SLAB, RING_RADIUS = 0.025, 0.25  # the regressor's ring of vertices around each joint
PELVIS_REST = np.array([0.0, -0.225, 0.0])  # SMPL's pelvis offset from the model origin
BODY_GROUP = "body"
RIG, WEIGHTS = "rigs/standard/rig.game_engine.json", "rigs/standard/weights.game_engine.json"
MIRROR = "mesh_metadata/hm08.mirror"
# Two MakeHuman height targets move only a few hundred vertices (an upstream defect:
# their siblings move all 19 150); they are rebuilt from their muscle/weight
# neighbours (the bilinear extrapolation T(max, max) = T(max, avg) + T(avg, max) - T(avg, avg)).
DEFECTIVE = tuple(f"height/{g}-old-maxmuscle-maxweight-minheight.target.gz" for g in ("female", "male"))


def input_files(ages, segments):
    return (["3dobjs/base.obj", RIG, WEIGHTS, MIRROR, "LICENSE.md"]
            + ["targets/macrodetails/" + t for t in macro.all_targets(ages)]
            + (population.segment_files() if segments else []))


def verify_inputs(root, files):
    """Checks every input against inputs.sha256 (the versions the model was made from)."""
    want = {}
    with open(os.path.join(HERE, "inputs.sha256"), encoding="utf-8") as fh:
        for line in fh:
            digest, rel = line.split()
            want[rel] = digest
    for rel in files:
        with open(assets.asset_path(root, rel), "rb") as fh:
            got = hashlib.sha256(fh.read()).hexdigest()
        if want.get(rel) != got:
            raise SystemExit(f"convert: {rel}: sha256 {got} is not the recorded {want.get(rel)}")


def load_targets(root, ages, num_vertices, segments):
    deltas, counts = {}, {}
    for rel in population.segment_files() if segments else []:
        # keyed relative to targets/macrodetails, as Targets.body looks them up
        deltas["../" + rel[len("targets/"):]] = assets.read_target(assets.asset_path(root, rel), num_vertices)[0]
    for t in macro.all_targets(ages):
        deltas[t], counts[t] = assets.read_target(
            assets.asset_path(root, "targets/macrodetails/" + t), num_vertices)
    for bad in DEFECTIVE:
        if bad in deltas:
            if counts[bad] > num_vertices // 10:
                raise SystemExit(f"convert: {bad} is no longer defective; drop the repair")
            f = lambda m, w: deltas[bad.replace("maxmuscle-maxweight", f"{m}muscle-{w}weight")]
            deltas[bad] = f("max", "average") + f("average", "max") - f("average", "average")
    return deltas


def read_mirror(root, num_vertices):
    m = np.loadtxt(assets.asset_path(root, MIRROR), dtype=np.int64, usecols=(0, 1))
    mirror = np.empty(num_vertices, dtype=np.int64)
    mirror[m[:, 0]] = m[:, 1]
    if not np.array_equal(mirror[mirror], np.arange(num_vertices)):
        raise SystemExit("convert: the mirror table is not an involution")
    return mirror


def mirror_points(p, perm):
    """Mirror (.., 3) points and swap sides with the index permutation perm."""
    q = p[..., perm, :].copy()
    q[..., 0] *= -1
    return q


def sample_bodies(mesh, rig, weights, targets, mirror, args, tris, log):
    skin_ids = mesh.group_vertices(BODY_GROUP)
    cube_ids = {k: mesh.group_vertices(c) for k, c in landmarks.CUBES.items()}
    extra = np.unique(np.concatenate(list(cube_ids.values())))
    rng = np.random.default_rng(args.seed)
    params = population.sample_parameters(rng, args.samples, args.children, args.segments)
    n = len(skin_ids)
    X = np.zeros((args.samples, n, 3))
    joints = np.zeros((args.samples, 24, 3))
    refs = {k: np.zeros(3) for k in cube_ids}
    jperm = [skin.mirror_joint(j) for j in range(24)]
    pos_in_extra = {v: i for i, v in enumerate(extra)}
    t0 = time.time()
    for s, p in enumerate(params):
        v = population.make_body(targets, p, rng, skin_ids, tris)
        heads, body, posed_extra = skeleton.tpose(rig, v, skin_ids, weights, extra)
        j = skeleton.smpl_joints(rig, heads)
        off = PELVIS_REST - j[0]
        body = body + off
        # Left/right symmetric: average with the mirror body (MakeHuman's macro
        # targets are meant to be symmetric; this removes their small asymmetries).
        X[s] = 0.5 * (body + mirror_points(body, mirror[skin_ids]))
        joints[s] = 0.5 * ((j + off) + mirror_points(j + off, jperm))
        for k, ids in cube_ids.items():
            refs[k] += posed_extra[[pos_in_extra[i] for i in ids]].mean(0) + off
        if s % 100 == 0 or s == args.samples - 1:
            log(f"  body {s + 1}/{args.samples} ({time.time() - t0:.0f} s)")
    return params, X, joints, {k: r / args.samples for k, r in refs.items()}


def triangulate(quads, v):
    """Quads -> triangles along each quad's shorter diagonal (on the mean body)."""
    q = np.asarray(quads)
    d02 = np.linalg.norm(v[q[:, 0]] - v[q[:, 2]], axis=1)
    d13 = np.linalg.norm(v[q[:, 1]] - v[q[:, 3]], axis=1)
    a = np.where((d02 <= d13)[:, None], q[:, [0, 1, 2]], q[:, [1, 2, 3]])
    b = np.where((d02 <= d13)[:, None], q[:, [0, 2, 3]], q[:, [1, 3, 0]])
    return np.concatenate([a, b])


def regressor_matrix(vbar, weights, jbar, mirror):
    """(24, N): each joint's row from a ring of vertices around it (regressor.py).

    The ring is a slab across the joint's bone (the segment to its child, or from
    its parent for an end joint), +-SLAB metres thick and within RING_RADIUS,
    of the vertices skinned by the joint or its tree neighbours, on the joint's
    side of the body: the joint is then inside the ring, so a convex combination
    reaches it."""
    parents = skeleton.SMPL_PARENTS
    child = {j: next((c for c in range(24) if parents[c] == j), None) for j in range(24)}
    child[skeleton.J["pelvis"]] = skeleton.J["spine2"]  # spine1 sits on the pelvis
    child[skeleton.J["spine3"]] = skeleton.J["neck"]
    J = np.zeros((24, len(vbar)))
    for j, name in enumerate(skeleton.SMPL_JOINTS):
        if name.startswith("right_"):
            continue  # the mirror of the left row, below
        near = [k for k in range(24) if k == j or k == parents[j] or parents[k] == j]
        part = weights[:, near].sum(1) > 0.05
        if name.startswith("left_"):
            part &= vbar[:, 0] > -0.01
        a, b = (j, child[j]) if child[j] is not None else (parents[j], j)
        axis = (jbar[b] - jbar[a]) / np.linalg.norm(jbar[b] - jbar[a])
        rel = vbar - jbar[j]
        ring = part & (np.abs(rel @ axis) < SLAB) & (np.linalg.norm(rel, axis=1) < RING_RADIUS)
        cand = np.nonzero(ring)[0]
        sigma = np.median(np.linalg.norm(rel[cand], axis=1))
        r = regressor.solve_row(vbar, jbar[j], cand, sigma)
        J[j, cand] = r
        m = skin.mirror_joint(j)
        if m != j:
            J[m, mirror[cand]] = r
        else:
            J[j] = 0.5 * (J[j] + J[j][mirror])
    return J


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--assets", required=True, help="MPFB2 data root (fetch_assets.sh)")
    ap.add_argument("--out", required=True, help="output .npz")
    ap.add_argument("--report", help="write the conversion report (markdown) here")
    ap.add_argument("--samples", type=int, default=300, help="bodies the PCA is learned from")
    ap.add_argument("--betas", type=int, default=10, help="shape components kept (>= 10)")
    ap.add_argument("--children", type=float, default=0.0,
                    help="fraction of sampled bodies aged 6-18 (default 0: adults 20-70)")
    ap.add_argument("--segments", type=float, default=0.3,
                    help="SD of the segment-length targets' weights per body (0: macro sliders only)")
    ap.add_argument("--seed", type=int, default=12)
    ap.add_argument("--no-verify", action="store_true", help="skip the input checksums")
    ap.add_argument("--cache", help="keep the sampled bodies in this .npz and reuse them "
                    "(for developing the later steps; delete it when an input or option changes)")
    args = ap.parse_args()
    if args.betas < 10 or args.samples < 4 * args.betas or not 0 <= args.children <= 1:
        ap.error("need --betas >= 10, --samples >= 4 x betas and 0 <= --children <= 1")
    log = lambda m: print(m, file=sys.stderr, flush=True)
    t0 = time.time()
    ages = macro.AGES if args.children > 0 else ("child", "young", "old")
    if not args.no_verify:
        verify_inputs(args.assets, input_files(ages, args.segments > 0))
    mesh = assets.read_obj(assets.asset_path(args.assets, "3dobjs/base.obj"))
    rig = assets.Rig(assets.read_json(assets.asset_path(args.assets, RIG)),
                     assets.read_json(assets.asset_path(args.assets, WEIGHTS)), mesh)
    nv = len(mesh.vertices)
    mirror = read_mirror(args.assets, nv)
    skin_ids = mesh.group_vertices(BODY_GROUP)
    if not np.array_equal(skin_ids, np.arange(len(skin_ids))) or np.any(mirror[skin_ids] >= len(skin_ids)):
        raise SystemExit("convert: the body group is expected to be vertices 0..N-1, closed under mirroring")
    quads = mesh.group_faces[BODY_GROUP]
    tris_base = triangulate(quads, mesh.vertices)
    # Weights first: the skin is unposed into the T-pose with them. Quads as two
    # triangles for the mesh's topology (the split is chosen on the mean body later).
    quad_tris = triangulate(mesh.group_faces[BODY_GROUP], mesh.vertices)
    w = skin.merge(rig, skin_ids)
    w = skin.prune(skin.symmetrize(skin.smooth_girdle(w, quad_tris), mirror[skin_ids]))
    if args.cache and os.path.exists(args.cache):
        log(f"reusing the sampled bodies in {args.cache}")
        z = np.load(args.cache, allow_pickle=True)
        params, X, joints, refs = list(z["params"]), z["X"], z["joints"], z["refs"].item()
    else:
        log("loading targets")
        targets = population.Targets(mesh.vertices, load_targets(args.assets, ages, nv, args.segments > 0))
        log(f"sampling {args.samples} bodies")
        params, X, joints, refs = sample_bodies(mesh, rig, w, targets, mirror, args, tris_base, log)
        if args.cache:
            np.savez(args.cache, params=np.array(params, dtype=object), X=X, joints=joints,
                     refs=np.array(refs, dtype=object))

    log("shape space")
    n = len(skin_ids)
    mean, dirs, coef, lam = shape.pca(X.reshape(len(X), -1), args.betas)
    statures = np.array([population.stature(x) for x in X])
    dirs, coef = shape.orient(dirs, coef, statures)
    vbar = mean.reshape(n, 3)
    S = dirs.reshape(n, 3, args.betas)

    jbar, jdirs, jrms = regressor.joint_shape_model(joints, coef)
    log("joint regressor")
    J = regressor_matrix(vbar, w, jbar, mirror[skin_ids])
    faces = triangulate(quads, vbar)
    lm = landmarks.choose(vbar, refs, w, skeleton.J, mirror[skin_ids])

    kintree = np.array([skeleton.SMPL_PARENTS, list(range(24))], dtype=np.int32)
    kintree[0, 0] = -1
    arrays = {
        "v_template": vbar.astype(np.float32),
        "shapedirs": S.astype(np.float32),
        "J_regressor": J.astype(np.float32),
        "weights": w.astype(np.float32),
        "kintree_table": kintree,
        "f": faces.astype(np.int32),
        "landmark_names": np.array(landmarks.NAMES),
        "landmark_vertices": np.array(lm, dtype=np.int32),
    }
    # Stored, not deflated: the library embeds the file and loads it at start-up,
    # and inflating its 4.7 MB would be most of that time (git compresses it anyway).
    npzout.write(args.out, arrays, compress=False)
    log(f"wrote {args.out} ({os.path.getsize(args.out) / 1e6:.2f} MB) in {time.time() - t0:.0f} s")
    if args.report:
        report.write(args.report, args, params, X, joints, arrays, lam, coef, statures, jrms, refs,
                     tris_base)
        log(f"wrote {args.report}")


if __name__ == "__main__":
    main()
