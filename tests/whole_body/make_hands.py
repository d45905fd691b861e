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
With --smplx --face also a face for the face stage: 70 landmark vertices
face_0 .. face_69 in front of the head in iBUG-68 order (jaw line, brows, nose,
eyes, lips; OpenPose's pupils last), the lower lip, chin and jaw line skinned
to the jaw (blended with the head near the mouth corners), and 10 expression
directions as SMPL-X files carry them (shapedirs' columns after the shape ones
with an lmk_faces_idx member, smplx v1.0's 10 + 10 when the shape has 10):
smooth random displacement fields of ~4 mm per unit on the face vertices only.
With --smplx --face --official the face points are in SMPL-X's own form
instead: no face_* landmark names, each of the 68 iBUG points the barycentric
point of a small triangle (the point and two vertices 6 mm beside and above it
that move as it does) in lmk_faces_idx / lmk_bary_coords (points 17-67) and row
0 of a 79-row dynamic_lmk_faces_idx / dynamic_lmk_bary_coords (points 0-16, the
other rows elsewhere), no pupils; OUT.landmarks.txt holds the 68 points at rest
(sum of weights times the triangle's vertices), as smplx's vertices2landmarks.
Usage: make_hands.py DEFAULT.npz OUT.npz [--smplx [--face [--official]]]"""
import sys

import numpy as np

src, out = sys.argv[1], sys.argv[2]
smplx = len(sys.argv) > 3 and sys.argv[3] == "--smplx"
face = smplx and len(sys.argv) > 4 and sys.argv[4] == "--face"
official = face and len(sys.argv) > 5 and sys.argv[5] == "--official"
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

# The face: iBUG-68 points (and OpenPose's two pupils) relative to the head
# joint (x left, y up, z forward), a flat-ish face 8-11 cm in front of it.
face_ids, face_local, face_jaw = [], [], []
if face:
    def arc(a0, a1, cnt, cx, cy, rx, ry):
        t = np.linspace(a0, a1, cnt)
        return [(cx + rx * np.cos(a), cy + ry * np.sin(a)) for a in t]
    pts = arc(np.pi, 2 * np.pi, 17, 0.0, 0.0, 0.068, 0.095)  # 0-16 jaw line, ear to ear through the chin
    pts = [(-x, y) for x, y in pts]  # iBUG starts on the subject's right (x < 0 is right)
    pts += [(-0.055 + 0.011 * i, 0.045 + 0.006 * np.sin(np.pi * i / 4)) for i in range(5)]  # 17-21 right brow
    pts += [(0.011 + 0.011 * i, 0.045 + 0.006 * np.sin(np.pi * i / 4)) for i in range(5)]  # 22-26 left brow
    pts += [(0.0, 0.03 - 0.014 * i) for i in range(4)]  # 27-30 nose bridge
    pts += [(-0.016 + 0.008 * i, -0.022) for i in range(5)]  # 31-35 nose base
    for cx in (-0.032, 0.032):  # 36-41 right eye, 42-47 left eye
        pts += arc(np.pi, -np.pi + 1e-9, 7, cx, 0.028, 0.013, 0.005)[:6]
    pts += arc(np.pi, -np.pi + 1e-9, 13, 0.0, -0.05, 0.026, 0.013)[:12]  # 48-59 outer lips
    pts += arc(np.pi, -np.pi + 1e-9, 9, 0.0, -0.05, 0.018, 0.005)[:8]  # 60-67 inner lips
    pts += [(-0.032, 0.028), (0.032, 0.028)]  # 68, 69 pupils
    assert len(pts) == 70
    for i, (x, y) in enumerate(pts):
        z = 0.085 + 0.025 * np.exp(-(x * x) / 0.0004) * (1.0 if 27 <= i <= 35 else 0.3) - 0.3 * x * x
        face_local.append((x, y - 0.04, z))
        # Below the mouth's centre line the jaw carries the point (fully 1.5 cm below).
        face_jaw.append(float(np.clip((-0.05 - y) / 0.015 + 0.5, 0.0, 1.0)) if y < -0.035 else 0.0)
    for i in range(70):
        face_ids.append(n + len(new_v))
        new_v.append(J[15] + np.array(face_local[i]))
        new_w_joint.append(15)
        new_sd_joint.append(15)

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
for i, vi in enumerate(face_ids):  # jaw: joint 22
    W[vi, 15], W[vi, 22] = 1.0 - face_jaw[i], face_jaw[i]
JR = np.zeros((nj, n + m))
JR[:22, :n] = jr[:22]
for j, vi in new_jr_joint.items():
    JR[j, vi] = 1.0
kt = np.array([parents, list(range(nj))], dtype=np.int64)
kt[0, 0] = -1
names = list(d["landmark_names"]) + list(tips.keys())
verts = list(d["landmark_vertices"]) + list(tips.values())
extra = {}
if face:
    names += ["face_%d" % i for i in range(70)]
    verts += face_ids
    # 10 expression directions: smooth fields (polynomials up to degree 3 of the
    # face coordinates, random 3D coefficients), orthogonalized over the face
    # points as PCA components are, 4 mm rms per unit, on the face only.
    rng = np.random.default_rng(15)
    E = 10
    ED = np.zeros((n + m, 3, E))
    loc = np.array(face_local)
    u, w_ = loc[:, 0] / 0.06, loc[:, 1] / 0.08
    basis = np.stack([u ** a * w_ ** b for a in range(4) for b in range(4) if a + b <= 3], axis=1)
    fields = np.stack([(basis @ rng.normal(0.0, 1.0, (basis.shape[1], 3))).ravel() for _ in range(E)], axis=1)
    q, _ = np.linalg.qr(fields)
    for e in range(E):
        ED[face_ids, :, e] = q[:, e].reshape(70, 3) * 0.004 * np.sqrt(70)
    assert SD.shape[2] == 10, "the default body has 10 shape directions (smplx v1.0's 10 + 10 split)"
    SD = np.concatenate([SD, ED], axis=2)
    extra["lmk_faces_idx"] = np.zeros(51, dtype=np.int64)  # marks an SMPL-X file (its columns split)
F = d["f"]
if official:
    del names[-70:], verts[-70:]
    idx = np.repeat(np.array(face_ids[:68]), 2)
    side = np.tile(np.array([[0.006, 0.0, 0.0], [0.0, 0.006, 0.0]]), (68, 1))
    first = len(V)
    V = np.vstack([V, V[idx] + side])
    SD = np.concatenate([SD, SD[idx]], axis=0)
    W = np.vstack([W, W[idx]])
    JR = np.hstack([JR, np.zeros((nj, len(idx)))])
    tris = np.array([[face_ids[i], first + 2 * i, first + 2 * i + 1] for i in range(68)])
    t0 = len(F)
    F = np.vstack([F, tris]).astype(F.dtype)
    brng = np.random.default_rng(68)
    bary = brng.uniform(0.1, 1.0, (68, 3))
    bary /= bary.sum(axis=1, keepdims=True)
    dyn_f = np.zeros((79, 17), dtype=np.int64)
    dyn_b = np.zeros((79, 17, 3))
    for r in range(79):  # row 0: the frontal contour; other yaws elsewhere on the face
        dyn_f[r] = t0 + (np.arange(17) + 17 * (r > 0) + r) % 68 if r else t0 + np.arange(17)
        dyn_b[r] = bary[:17] if r == 0 else np.full((17, 3), 1.0 / 3.0)
    extra.update(lmk_faces_idx=(t0 + np.arange(17, 68)).astype(np.int64), lmk_bary_coords=bary[17:],
                 dynamic_lmk_faces_idx=dyn_f, dynamic_lmk_bary_coords=dyn_b)
    rest = np.einsum("lk,lkc->lc", bary, V[F[t0:t0 + 68]])
    np.savetxt(out[:-4] + ".landmarks.txt", rest, fmt="%.17g")
np.savez(out, v_template=V, shapedirs=SD, J_regressor=JR, weights=W, kintree_table=kt,
         f=F, landmark_names=np.array(names), landmark_vertices=np.array(verts, dtype=np.int32), **extra)
