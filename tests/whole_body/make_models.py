#!/usr/bin/python3
"""Writes small synthetic models with the structure of the official SMPL-H and
SMPL-X .npz files as smplx reads them (kintree_table (2, J) with 2^32-1 at the
root, posedirs (N, 3, 9(J-1)), SMPL-X shapedirs with 300 shape then 100
expression columns, hand PCA members, landmark embeddings, an object member
and a string member the loader must skip), malformed trees of 52 joints, and
the posed joints numpy's LBS gives (smplx lbs() re-implemented below) for a
random pose, for the loader to match. Usage: make_models.py OUT_DIR"""
import os
import sys

import numpy as np

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
rng = np.random.default_rng(15)

# smplx's SMPL-H / SMPL-X trees: 22 body joints, (jaw, eyes,) 15 per hand.
BODY = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19]


def hand(wrist, first):
    p = []
    for f in range(5):  # index, middle, pinky, ring, thumb: 3 joints each
        base = first + 3 * f
        p += [wrist, base, base + 1]
    return p


def smplh_parents():
    return BODY + hand(20, 22) + hand(21, 37)


def smplx_parents():
    return BODY + [15, 15, 15] + hand(20, 25) + hand(21, 40)


def rodrigues(r):
    a = np.linalg.norm(r)
    if a < 1e-12:
        return np.eye(3)
    k = r / a
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K


def lbs_joints(m, betas, pose, nb):
    """smplx lbs(): posed joints (J, 3) for the first nb shape columns."""
    v = m["v_template"] + m["shapedirs"][:, :, :nb] @ betas
    J = m["J_regressor"] @ v
    parents = m["kintree_table"][0].astype(np.int64)
    parents[0] = -1
    nj = len(parents)
    G = [None] * nj
    order = [0]
    for j in order:
        order += [k for k in range(1, nj) if parents[k] == j]
    for k in order:
        T = np.eye(4)
        T[:3, :3] = rodrigues(pose[3 * k:3 * k + 3])
        T[:3, 3] = J[k] - (J[parents[k]] if k else 0)
        G[k] = T if k == 0 else G[parents[k]] @ T
    return np.array([g[:3, 3] for g in G])


def model(parents, n, b, extra):
    nj = len(parents)
    jr = rng.uniform(0.01, 1, (nj, n)) ** 6
    w = rng.uniform(0.01, 1, (n, nj)) ** 6
    kt = np.array([parents, list(range(nj))], dtype=np.int64)
    kt[0, 0] = 4294967295
    m = {
        "v_template": rng.uniform(-0.8, 0.8, (n, 3)),
        "shapedirs": 0.01 * rng.uniform(-1, 1, (n, 3, b)),
        "posedirs": 0.001 * rng.uniform(-1, 1, (n, 3, 9 * (nj - 1))),
        "J_regressor": jr / jr.sum(axis=1, keepdims=True),
        "weights": w / w.sum(axis=1, keepdims=True),
        "kintree_table": kt.astype(np.uint32),
        "f": rng.integers(0, n, (2 * n, 3)).astype(np.uint32),
    }
    m.update(extra)
    return m


def hands_pca(n_comp=45):
    return {
        "hands_componentsl": rng.normal(size=(n_comp, 45)),
        "hands_componentsr": rng.normal(size=(n_comp, 45)),
        "hands_meanl": 0.1 * rng.normal(size=45),
        "hands_meanr": 0.1 * rng.normal(size=45),
    }


def save(name, m):
    np.savez(os.path.join(out, name), **m)


def reference(name, m, nb):
    pose = 0.3 * rng.uniform(-1, 1, 3 * len(m["weights"][0]))
    betas = rng.uniform(-2, 2, nb)
    j = lbs_joints(m, betas, pose, nb)
    np.savetxt(os.path.join(out, name + ".pose.txt"), pose, fmt="%.17g")
    np.savetxt(os.path.join(out, name + ".betas.txt"), betas, fmt="%.17g")
    np.savetxt(os.path.join(out, name + ".joints.txt"), j.reshape(-1), fmt="%.17g")


# SMPL-H as AMASS / smplx distribute it: 16 shape directions, hand PCA, string members.
h = model(smplh_parents(), 300, 16, dict(hands_pca(), bs_style=np.array("lbs"), bs_type=np.array("lrotmin")))
save("smplh.npz", h)
reference("smplh", h, 16)

# SMPL-X: 300 shape + 100 expression columns, landmark embeddings, an object member.
x = model(smplx_parents(), 400, 400, dict(hands_pca(12),
          lmk_faces_idx=rng.integers(0, 800, 51).astype(np.int64),
          lmk_bary_coords=(lambda b: b / b.sum(axis=1, keepdims=True))(rng.uniform(0, 1, (51, 3))),
          joint2num=np.array({"pelvis": 0}, dtype=object),
          allow_pickle=np.array(True)))
save("smplx.npz", x)
reference("smplx", x, 300)

# SMPL-X v1.0's 10 shape + 10 expression columns.
x10 = dict(x)
x10["shapedirs"] = x["shapedirs"][:, :, :20]
save("smplx10.npz", x10)

# Malformed trees of 52 joints, each a clear error.
def tree(name, edit):
    m = dict(h)
    kt = m["kintree_table"].astype(np.int64)
    edit(kt)
    kt[0, 0] = 4294967295 if kt[0, 0] == -1 else kt[0, 0]
    m["kintree_table"] = kt
    save(name, m)

tree("tree_second_root.npz", lambda kt: kt.__setitem__((0, 30), -1))
tree("tree_cycle.npz", lambda kt: (kt.__setitem__((0, 23), 24), kt.__setitem__((0, 22), 23)))
tree("tree_self.npz", lambda kt: kt.__setitem__((0, 40), 40))
tree("tree_range.npz", lambda kt: kt.__setitem__((0, 51), 52))
short = dict(h)
short["kintree_table"] = h["kintree_table"][:, :51]
save("tree_short.npz", short)
