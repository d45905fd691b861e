#!/usr/bin/python3
"""Writes a small valid SMPL-format model with numpy (as an SMPL user's file
would be: uint32 kintree_table with 2^32-1 at the root, uint32 faces) and one
malformed variant per failure case, plus a numpy LBS reference result for
mvfit_model_forward. Usage: make_models.py OUT_DIR"""
import os
import sys
import zipfile

import numpy as np

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
rng = np.random.default_rng(1234)
N, B, F = 40, 4, 30
PARENTS = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21]


def valid():
    jr = rng.uniform(0.01, 1, (24, N))
    w = rng.uniform(0.01, 1, (N, 24)) ** 4
    kt = np.array([PARENTS, list(range(24))], dtype=np.int64)
    kt[0, 0] = 4294967295
    return {
        "v_template": rng.uniform(-1, 1, (N, 3)),
        "shapedirs": 0.1 * rng.uniform(-1, 1, (N, 3, B)),
        "posedirs": 0.01 * rng.uniform(-1, 1, (N, 3, 207)),
        "J_regressor": jr / jr.sum(axis=1, keepdims=True),
        "weights": w / w.sum(axis=1, keepdims=True),
        "kintree_table": kt.astype(np.uint32),
        "f": rng.integers(0, N, (F, 3)).astype(np.uint32),
    }


base = valid()


def save(name, arrays, compressed=False):
    (np.savez_compressed if compressed else np.savez)(os.path.join(out, name), **arrays)


def variant(name, **changes):
    a = dict(base)
    for k, v in changes.items():
        if v is None:
            del a[k]
        else:
            a[k] = v
    save(name, a)


save("valid.npz", base)
save("valid_compressed.npz", base, compressed=True)
variant("valid_f32.npz", **{k: base[k].astype("<f4") for k in
                            ("v_template", "shapedirs", "posedirs", "J_regressor", "weights")})
variant("valid_fortran_be.npz", **{k: np.asfortranarray(base[k].astype(">f8")) for k in
                                   ("v_template", "shapedirs", "J_regressor", "weights")})
variant("valid_landmarks.npz", landmark_names=np.array(["nose", "left_heel", "right_big_toe"]),
        landmark_vertices=np.array([3, 17, 39], dtype=np.int64))
variant("valid_landmarks_bytes.npz", landmark_names=np.array([b"nose", b"chin"]),
        landmark_vertices=np.array([1, 2], dtype=np.uint16))

for k in list(base):
    variant("missing_%s.npz" % k, **{k: None})
variant("missing_landmark_vertices.npz", landmark_names=np.array(["nose"]))
variant("missing_landmark_names.npz", landmark_vertices=np.array([1]))

variant("shape_v_template.npz", v_template=np.zeros((N, 4)))
variant("shape_shapedirs.npz", shapedirs=np.zeros((N, 2, B)))
variant("shape_shapedirs_n.npz", shapedirs=np.zeros((N - 1, 3, B)))
variant("shape_posedirs.npz", posedirs=np.zeros((N, 3, 200)))
variant("zero_posedirs.npz", posedirs=np.zeros((N, 3, 207), dtype="<f4"))
variant("shape_J_regressor.npz", J_regressor=np.zeros((23, N)))
variant("shape_J_regressor_n.npz", J_regressor=np.full((24, N + 1), 1.0 / (N + 1)))
variant("shape_weights.npz", weights=np.full((N, 23), 1 / 23))
variant("shape_kintree_table.npz", kintree_table=base["kintree_table"][:, :23])
variant("shape_f.npz", f=np.zeros((F, 4), dtype=np.uint32))
variant("shape_landmarks.npz", landmark_names=np.array(["nose", "chin"]),
        landmark_vertices=np.array([1, 2, 3]))
variant("dtype_v_template.npz", v_template=np.array([["a", "b", "c"]] * N))
variant("dtype_weights_complex.npz", weights=base["weights"].astype(np.complex128))
variant("dtype_landmark_names.npz", landmark_names=np.array([1, 2]),
        landmark_vertices=np.array([1, 2]))


def poke(key, index, value):
    a = base[key].copy()
    a[index] = value
    return a


variant("nan_v_template.npz", v_template=poke("v_template", (5, 1), np.nan))
variant("inf_v_template.npz", v_template=poke("v_template", (0, 0), np.inf))
variant("nan_shapedirs.npz", shapedirs=poke("shapedirs", (2, 1, 3), np.nan))
variant("inf_posedirs.npz", posedirs=poke("posedirs", (7, 2, 100), -np.inf))
variant("nan_J_regressor.npz", J_regressor=poke("J_regressor", (3, 9), np.nan))
variant("inf_weights.npz", weights=poke("weights", (4, 4), np.inf))
variant("nan_f32.npz", v_template=poke("v_template", (1, 1), np.nan).astype("<f4"))


def tree(changes):
    kt = base["kintree_table"].astype(np.int64)
    for j, p in changes.items():
        kt[0, j] = p
    return kt


variant("tree_cycle.npz", kintree_table=tree({4: 7}))          # 4 -> 7 -> 4
variant("tree_self.npz", kintree_table=tree({10: 10}))
variant("tree_two_roots.npz", kintree_table=tree({0: -1, 12: -1}))
variant("tree_out_of_range.npz", kintree_table=tree({16: 24}))
variant("tree_negative.npz", kintree_table=tree({16: -5}))
variant("tree_uint32_max.npz", kintree_table=tree({3: 4294967295}).astype(np.uint32))

w = base["weights"].copy()
w[6] *= 1.002
variant("weights_row.npz", weights=w)
w = base["weights"].copy()
w[6] *= 1.0005  # within 1e-3: valid
variant("weights_tolerance.npz", weights=w)
variant("faces_range.npz", f=poke("f", (2, 2), N))
variant("landmark_range.npz", landmark_names=np.array(["nose"]), landmark_vertices=np.array([N]))

with open(os.path.join(out, "text.npz"), "w") as fh:
    fh.write("this is a text file, not a zip archive\n")
with zipfile.ZipFile(os.path.join(out, "zip_without_npy.npz"), "w") as z:
    z.writestr("readme.txt", "no arrays in here")
with zipfile.ZipFile(os.path.join(out, "zip_bad_npy.npz"), "w") as z:
    z.writestr("v_template.npy", b"\x93NUMPY\x01\x00\x10\x00{'descr': 1}   \n")

# ---- numpy LBS reference (smplx lbs.py) for mvfit_model_forward ----


def rodrigues(r):
    angle = np.linalg.norm(r)
    if angle < 1e-12:
        return np.eye(3)
    k = r / angle
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def lbs(a, betas, pose, trans):
    parents = np.array(PARENTS)
    v_shaped = a["v_template"] + a["shapedirs"][:, :, : len(betas)] @ betas
    J = a["J_regressor"] @ v_shaped
    R = np.stack([rodrigues(pose[3 * k: 3 * k + 3]) for k in range(24)])
    feat = (R[1:] - np.eye(3)).reshape(-1)
    v_posed = v_shaped + (a["posedirs"].reshape(-1, 207) @ feat).reshape(-1, 3)
    G = np.zeros((24, 4, 4))
    for k in range(24):
        T = np.eye(4)
        T[:3, :3] = R[k]
        T[:3, 3] = J[k] - (J[parents[k]] if k else 0)
        G[k] = T if k == 0 else G[parents[k]] @ T
    joints = G[:, :3, 3].copy()
    A = G.copy()
    A[:, :3, 3] -= np.einsum("kij,kj->ki", G[:, :3, :3], J)
    T = np.einsum("nk,kij->nij", a["weights"], A)
    vh = np.concatenate([v_posed, np.ones((len(v_posed), 1))], axis=1)
    verts = np.einsum("nij,nj->ni", T, vh)[:, :3]
    return verts + trans, joints + trans


betas = np.array([0.5, -1.0, 0.25])  # 3 of the model's 4
pose = rng.uniform(-0.6, 0.6, 72)
trans = np.array([0.1, -0.2, 1.5])
v0, j0 = lbs(base, betas, np.zeros(72), np.zeros(3))
v1, j1 = lbs(base, betas, pose, trans)
np.concatenate([betas, pose, trans]).astype("<f8").tofile(os.path.join(out, "forward_in.bin"))
np.concatenate([v0.ravel(), j0.ravel(), v1.ravel(), j1.ravel()]).astype("<f8").tofile(
    os.path.join(out, "forward_out.bin"))
print("models written to", out)
