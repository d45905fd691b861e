"""From the MPFB2 game-engine rig to SMPL's 24-joint body: the bone -> joint map,
where each SMPL joint sits, and the T-pose the model rests in.

SMPL's rest pose is a T-pose with every joint frame aligned with the model axes
(x = the person's left, y = up, z = forward), so a pose parameter means the same
rotation on this body as on SMPL. MakeHuman's base mesh stands in an A-pose with
the forearms bent forward; tpose() turns the limbs into SMPL's rest directions
and unposes the skin with the model's own weights (inverse skinning).
"""
import numpy as np

SMPL_JOINTS = (
    "pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2",
    "left_ankle", "right_ankle", "spine3", "left_foot", "right_foot", "neck",
    "left_collar", "right_collar", "head", "left_shoulder", "right_shoulder",
    "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hand", "right_hand")
SMPL_PARENTS = (-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21)
J = {n: i for i, n in enumerate(SMPL_JOINTS)}

FINGERS = ("thumb", "index", "middle", "ring", "pinky")

# Skinning: each rig bone's weights go to one SMPL joint, the rig's own tree kept:
# its three spine bones are SMPL's spine1-3 (the chest bone, spine_03, carries the
# neck and clavicles as SMPL's spine3 does). Bones outside SMPL's tree merge into
# the joint whose rotation should carry them: the rig's root into the pelvis; the
# thumb into the wrist (it is part of the palm when SMPL's hand joint, at the
# knuckles, curls the fingers); the other fingers into the hand joint.
# FINGER_JOINTS keeps the names a model with finger joints would use.
BONE_TO_JOINT = {
    "Root": "pelvis", "pelvis": "pelvis", "spine_01": "spine1", "spine_02": "spine2",
    "spine_03": "spine3", "neck_01": "neck", "head": "head",
}
FINGER_JOINTS = {}
for side, s in (("l", "left"), ("r", "right")):
    BONE_TO_JOINT.update({
        f"thigh_{side}": f"{s}_hip", f"calf_{side}": f"{s}_knee",
        f"foot_{side}": f"{s}_ankle", f"ball_{side}": f"{s}_foot",
        f"clavicle_{side}": f"{s}_collar", f"upperarm_{side}": f"{s}_shoulder",
        f"lowerarm_{side}": f"{s}_elbow", f"hand_{side}": f"{s}_wrist"})
    for f in FINGERS:
        for k in (1, 2, 3):
            bone = f"{f}_0{k}_{side}"
            BONE_TO_JOINT[bone] = f"{s}_wrist" if f == "thumb" else f"{s}_hand"
            FINGER_JOINTS[bone] = f"{s}_{f}{k}"  # SMPL-H / MANO naming

# Where each SMPL joint sits, from the rig's bone heads (the rig places a head at
# the centroid of a joint cube of the base mesh, which moves with every target):
# ("head", bone) or ("mean", bones...). Each joint is the pivot the rig's weights
# were painted for, except the pelvis: it is the root, whose position never changes
# the skinning, and sits where SMPL's does, several centimetres above the hip
# joints - at the rig's lower-back joint, which is also spine1's.
JOINT_DEFS = {
    "pelvis": ("head", "spine_01"), "spine1": ("head", "spine_01"),
    "spine2": ("head", "spine_02"), "spine3": ("head", "spine_03"),
    "neck": ("head", "neck_01"), "head": ("head", "head"),
}
for side, s in (("l", "left"), ("r", "right")):
    JOINT_DEFS.update({
        f"{s}_hip": ("head", f"thigh_{side}"), f"{s}_knee": ("head", f"calf_{side}"),
        f"{s}_ankle": ("head", f"foot_{side}"), f"{s}_foot": ("head", f"ball_{side}"),
        f"{s}_collar": ("head", f"clavicle_{side}"),
        f"{s}_shoulder": ("head", f"upperarm_{side}"),
        f"{s}_elbow": ("head", f"lowerarm_{side}"), f"{s}_wrist": ("head", f"hand_{side}"),
        # SMPL's hand joint is at the knuckles: the middle of the four finger bases.
        f"{s}_hand": ("mean",) + tuple(f"{f}_01_{side}" for f in FINGERS[1:]),
    })

# T-pose: bone -> (aim point, SMPL rest direction of that segment). The aim point is
# the head of another bone (or the mean of several); the directions are those of
# SMPL's rest skeleton (docs/model.md's joint table: upper arm, forearm and hand
# horizontal along the arm, legs nearly vertical), mirrored for the right side.
# Feet are turned back to their original orientation so the soles stay flat.
_ARM = {"upperarm": ("lowerarm", (0.260, -0.010, -0.013)),
        "lowerarm": ("hand", (0.250, 0.003, 0.0)),
        "hand": ("knuckles", (0.087, -0.003, -0.005))}
_LEG = {"thigh": ("calf", (0.026, -0.375, 0.006)),
        "calf": ("foot", (-0.008, -0.398, -0.046))}
TPOSE_AIM = {}
for side, sign in (("l", 1.0), ("r", -1.0)):
    for bone, (aim, d) in list(_ARM.items()) + list(_LEG.items()):
        TPOSE_AIM[f"{bone}_{side}"] = (
            aim if aim == "knuckles" else f"{aim}_{side}",
            np.array([sign * d[0], d[1], d[2]]) / np.linalg.norm(d))
TPOSE_UNROTATE = ("foot_l", "foot_r")


def rotation_between(a, b):
    """The smallest rotation taking direction a to direction b (both unit)."""
    v = np.cross(a, b)
    c = float(np.dot(a, b))
    s = np.linalg.norm(v)
    if s < 1e-12:
        if c > 0:
            return np.eye(3)
        raise ValueError("rotation_between: opposite directions")
    k = v / s
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    ang = np.arctan2(s, c)
    return np.eye(3) + np.sin(ang) * K + (1 - np.cos(ang)) * (K @ K)


def _aim_point(rig, heads, aim, side):
    if aim == "knuckles":
        return np.mean([heads[rig.index[f"{f}_01_{side}"]] for f in FINGERS[1:]], axis=0)
    return heads[rig.index[aim]]


def tpose_transforms(rig, vertices):
    """The rig's bones turned into the T-pose for one body: (rest heads, posed
    heads, world rotations), bones in the rig's order. A bone's rigid motion maps
    x to R (x - head) + posed head."""
    heads = rig.heads(vertices)
    nb = len(rig.names)
    R = np.zeros((nb, 3, 3))
    p = np.zeros((nb, 3))
    for b in range(nb):  # parent-first order
        a = rig.parent[b]
        if a < 0:
            R[b], p[b] = np.eye(3), heads[b]
            continue
        p[b] = p[a] + R[a] @ (heads[b] - heads[a])
        name = rig.names[b]
        if name in TPOSE_AIM:
            aim, target = TPOSE_AIM[name]
            d = R[a] @ (_aim_point(rig, heads, aim, name[-1]) - heads[b])
            R[b] = rotation_between(d / np.linalg.norm(d), target) @ R[a]
        elif name in TPOSE_UNROTATE:
            R[b] = np.eye(3)
        else:
            R[b] = R[a]
    return heads, p, R


def joint_transforms(rig, heads, p, R):
    """The T-pose motion per SMPL joint (rotation (24, 3, 3), translation (24, 3)):
    every rig bone merged into a joint moves as the joint does (fingers with the
    hand, the rig's root and pelvis together), which is checked."""
    Rj, tj, seen = np.zeros((24, 3, 3)), np.zeros((24, 3)), [False] * 24
    for b, name in enumerate(rig.names):
        j = J[BONE_TO_JOINT[name]]
        t = p[b] - R[b] @ heads[b]
        if seen[j]:
            if not (np.allclose(Rj[j], R[b], atol=1e-12) and np.allclose(tj[j], t, atol=1e-9)):
                raise ValueError(f"tpose: bone {name} does not move with joint {SMPL_JOINTS[j]}")
        Rj[j], tj[j], seen[j] = R[b], t, True
    return Rj, tj


def tpose(rig, vertices, skin_vertices, weights, extra_vertices):
    """Poses one body into the T-pose.

    vertices: (V, 3) every base-mesh vertex of this body (rig joints are means of
    some of them). The skin (skin_vertices, with the model's (N, 24) weights) is
    unposed by inverse linear blend skinning: the T-pose vertex x solves
    sum_j w_j G_j x = v, G_j the joint's motion from the T-pose back to the rig's
    pose, so the model posed back into MakeHuman's A-pose gives MakeHuman's mesh
    exactly (forward skinning into the T-pose would not: two blends do not cancel).
    extra_vertices (reference points) are posed forward with the rig's weights.
    Returns (posed heads (bones, 3), T-pose skin, posed extra vertices)."""
    heads, p, R = tpose_transforms(rig, vertices)
    Rj, tj = joint_transforms(rig, heads, p, R)
    # G_j = inverse of (Rj, tj): x -> Rj^T (x - tj).
    v = vertices[skin_vertices]
    A = np.einsum("nj,jba->nab", weights, Rj)                 # sum_j w_j Rj^T
    c = np.einsum("nj,jba,jb->na", weights, Rj, tj)           # sum_j w_j Rj^T tj
    skin = np.linalg.solve(A, (v + c)[:, :, None])[:, :, 0]
    ve = vertices[extra_vertices]
    W = rig.weights[extra_vertices]
    extra = np.zeros_like(ve)
    for b in np.nonzero(W.any(0))[0]:
        extra += W[:, b:b + 1] * ((ve - heads[b]) @ R[b].T + p[b])
    return p, skin, extra


def smpl_joints(rig, posed_heads):
    """(24, 3) SMPL joint positions from the rig's (posed) bone heads."""
    out = np.zeros((24, 3))
    for name, spec in JOINT_DEFS.items():
        out[J[name]] = np.mean([posed_heads[rig.index[b]] for b in spec[1:]], axis=0)
    return out
