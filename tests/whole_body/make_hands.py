#!/usr/bin/python3
"""Makes a human-shaped SMPL-H model (52 joints, smplx's joint order and tree)
from mvfit's default body as `mvfit model export` writes it: the 22 body joints
kept, the default body's hand joints (22, 23) folded into the wrists, and per
hand 15 finger joints (MANO's order: index, middle, pinky, ring, thumb; three
each) with a fingertip vertex per finger, at typical adult proportions
(knuckles 7.5-9 cm beyond the wrist, phalanges 2-4.5 cm) in the T-pose with
the palm down. Each finger joint is a one-vertex row of J_regressor; a joint's
vertex is skinned to the joint's parent, a tip to the last segment, and the
new vertices move with the wrist under shape. The landmark table gains the
fingertips (left_thumb_tip, ...). No pose correctives (none in the default).
With --smplx: SMPL-X's 55 joints instead (jaw and eyes after the body joints,
under the head and moving with it under shape; the hands from 25).
Usage: make_hands.py DEFAULT.npz OUT.npz [--smplx]"""
import sys

import numpy as np

src, out = sys.argv[1], sys.argv[2]
smplx = len(sys.argv) > 3 and sys.argv[3] == "--smplx"
d = np.load(src)
v = d["v_template"]
jr = d["J_regressor"]
w = d["weights"].copy()
sd = d["shapedirs"]
n = len(v)
J = jr @ v

BODY = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19]
FINGERS = ["index", "middle", "pinky", "ring", "thumb"]
# Left hand, from the wrist (x = outwards along the arm, y = up, z = forward):
# the knuckle, then the three segments to the tip (metres).
GEOM = {
    "index": ((0.085, 0.0, 0.028), [(0.040, 0, 0), (0.025, 0, 0), (0.022, 0, 0)]),
    "middle": ((0.090, 0.0, 0.009), [(0.045, 0, 0), (0.028, 0, 0), (0.023, 0, 0)]),
    "ring": ((0.085, 0.0, -0.010), [(0.040, 0, 0), (0.026, 0, 0), (0.022, 0, 0)]),
    "pinky": ((0.075, 0.0, -0.028), [(0.030, 0, 0), (0.020, 0, 0), (0.019, 0, 0)]),
    "thumb": ((0.025, -0.012, 0.030), [(0.030, 0, 0.020), (0.028, 0, 0.012), (0.025, 0, 0.008)]),
}

parents = list(BODY)
# new vertices, their skinning joint, the joint they move with under shape; joint -> vertex
new_v, new_w_joint, new_sd_joint, new_jr_joint = [], [], [], {}
tips = {}
if smplx:  # jaw, left eye, right eye (smplx's order), under the head
    for off in ((0.0, -0.06, 0.05), (0.032, 0.03, 0.08), (-0.032, 0.03, 0.08)):
        parents.append(15)
        new_jr_joint[len(parents) - 1] = n + len(new_v)
        new_v.append(J[15] + np.array(off))
        new_w_joint.append(15)
        new_sd_joint.append(15)
for side, wrist in (("left", 20), ("right", 21)):
    s = 1.0 if side == "left" else -1.0
    for f in FINGERS:
        base = len(parents)
        knuckle, segs = GEOM[f]
        p = J[wrist] + np.array([s * knuckle[0], knuckle[1], knuckle[2]])
        for k in range(3):
            parents.append(wrist if k == 0 else base + k - 1)
            new_jr_joint[base + k] = n + len(new_v)
            new_v.append(p.copy())
            new_w_joint.append(parents[-1])
            new_sd_joint.append(wrist)
            seg = segs[k]
            p = p + np.array([s * seg[0], seg[1], seg[2]])
        tips[side + "_" + f + "_tip"] = n + len(new_v)
        new_v.append(p.copy())
        new_w_joint.append(base + 2)
        new_sd_joint.append(wrist)

nj = len(parents)
assert nj == (55 if smplx else 52)
m = len(new_v)
V = np.vstack([v, np.array(new_v)])
# Shape: the new vertices translate with their wrist (the face's with the head).
jsd = np.einsum("jn,ncb->jcb", jr, sd)
SD = np.concatenate([sd, np.stack([jsd[new_sd_joint[i]] for i in range(m)])], axis=0)
W = np.zeros((n + m, nj))
W[:n, :22] = w[:, :22]
W[:n, 20] += w[:, 22]
W[:n, 21] += w[:, 23]
for i, j in enumerate(new_w_joint):
    W[n + i, j] = 1.0
JR = np.zeros((nj, n + m))
JR[:22, :n] = jr[:22]
for j, vi in new_jr_joint.items():
    JR[j, vi] = 1.0
kt = np.array([parents, list(range(nj))], dtype=np.int64)
kt[0, 0] = -1
names = list(d["landmark_names"]) + list(tips.keys())
verts = list(d["landmark_vertices"]) + list(tips.values())
np.savez(out, v_template=V, shapedirs=SD, J_regressor=JR, weights=W, kintree_table=kt,
         f=d["f"], landmark_names=np.array(names), landmark_vertices=np.array(verts, dtype=np.int32))
