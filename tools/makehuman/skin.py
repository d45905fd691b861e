"""Skinning weights on SMPL's 24 joints from the rig's painted weights.

Each rig bone's weights go to the SMPL joint skeleton.BONE_TO_JOINT names; the
shoulder girdle is smoothed (see GIRDLE); the result is made left/right symmetric with the base mesh's mirror table and
pruned to the 4 strongest influences per vertex (glTF's JOINTS_0 / WEIGHTS_0
hold 4), so the library's skinning and an exported .glb agree exactly.
"""
import numpy as np

import skeleton

MAX_INFLUENCES = 4
MIN_WEIGHT = 1e-3  # influences below this are dropped before renormalizing


def mirror_joint(j):
    name = skeleton.SMPL_JOINTS[j]
    for a, b in (("left_", "right_"), ("right_", "left_")):
        if name.startswith(a):
            return skeleton.J[b + name[len(a):]]
    return j


def merge(rig, skin):
    """(N, 24) weights for the skin vertices."""
    w = np.zeros((len(skin), 24))
    rw = rig.weights[skin]
    for b, name in enumerate(rig.names):
        w[:, skeleton.J[skeleton.BONE_TO_JOINT[name]]] += rw[:, b]
    return w


# Smoothing of the shoulder girdle: the rig's weights were painted around
# MakeHuman's A-pose (arms 48 degrees down); from the T-pose an arm travels up to
# 90 degrees further, and the sharp seams between the chest, clavicle and upper-arm
# weights fold the skin in front of the shoulder (hands on hips, behind the back).
# A few steps of neighbour averaging over that region (and two rings around it)
# soften the seams; elsewhere the artist's weights are kept as painted.
GIRDLE = ("spine2", "spine3", "neck", "left_collar", "right_collar", "left_shoulder",
          "right_shoulder")
SMOOTH_STEPS, SMOOTH_RATE, SMOOTH_RINGS = 10, 0.5, 2


def vertex_neighbours(faces, n):
    """Directed edges (i, j) of the mesh, both ways, and each vertex's degree."""
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    e = np.unique(np.concatenate([e, e[:, ::-1]]), axis=0)
    return e, np.bincount(e[:, 0], minlength=n)


def smooth_girdle(w, faces):
    n = len(w)
    edges, degree = vertex_neighbours(faces, n)
    region = w[:, [skeleton.J[j] for j in GIRDLE]].sum(1) > 0.02
    for _ in range(SMOOTH_RINGS):
        touched = np.zeros(n)
        np.add.at(touched, edges[:, 0], region[edges[:, 1]])
        region |= touched > 0
    for _ in range(SMOOTH_STEPS):
        acc = np.zeros_like(w)
        np.add.at(acc, edges[:, 0], w[edges[:, 1]])
        w = np.where(region[:, None], (1 - SMOOTH_RATE) * w + SMOOTH_RATE * acc / degree[:, None], w)
    return w


def symmetrize(w, mirror):
    """Average each vertex's weights with its mirror vertex's, sides swapped."""
    perm = [mirror_joint(j) for j in range(24)]
    return 0.5 * (w + w[mirror][:, perm])


def prune(w, k=MAX_INFLUENCES):
    w = np.where(w < MIN_WEIGHT, 0.0, w)
    order = np.argsort(-w, axis=1)
    keep = np.zeros_like(w, dtype=bool)
    np.put_along_axis(keep, order[:, :k], True, axis=1)
    w = np.where(keep, w, 0.0)
    return w / w.sum(1, keepdims=True)
