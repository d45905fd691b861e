"""Retargeting CMU ASF/AMC frames onto the model's 24-joint SMPL tree.

Both worlds are y up, x the actor's left, z forward in the rest pose. For SMPL joint k a
CMU "frame bone" gives the world rotation (twist included) and a CMU "segment" (the chain
from the start of one bone to the end of another) gives the direction that joint k's bone
(joint k to its child) must point along:

  G_k = S_k G_b A_k

A_k takes the model's rest bone direction onto the segment's rest direction (the smallest
rotation), so the model's posed bone lies along G_b times CMU's rest segment direction; S_k
(the smallest rotation from that to the posed segment direction) is the identity when the
segment is the frame bone itself and corrects the rest when it spans two bones (neck,
forearm). The local rotation is R_k = G_parent^T G_k.
"""
import numpy as np

PARENTS = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21]
NAMES = ['pelvis', 'left_hip', 'right_hip', 'spine1', 'left_knee', 'right_knee', 'spine2',
         'left_ankle', 'right_ankle', 'spine3', 'left_foot', 'right_foot', 'neck', 'left_collar',
         'right_collar', 'head', 'left_shoulder', 'right_shoulder', 'left_elbow', 'right_elbow',
         'left_wrist', 'right_wrist', 'left_hand', 'right_hand']
# The child whose direction defines joint k's bone (None: a leaf, or the pelvis whose
# frame is the CMU root's; leaves use NOMINAL below).
CHILD = {1: 4, 2: 5, 3: 6, 4: 7, 5: 8, 6: 9, 7: 10, 8: 11, 9: 12, 12: 15, 13: 16, 14: 17,
         16: 18, 17: 19, 18: 20, 19: 21, 20: 22, 21: 23}
NOMINAL = {10: (0, 0, 1), 11: (0, 0, 1), 15: (0, 1, 0), 22: (1, 0, 0), 23: (-1, 0, 0)}


def _side(m, s):
    return {k: tuple(v.replace('@', s) for v in vals) for k, vals in m.items()}


# joint: (frame bone, first bone of the segment, last bone of the segment).
# The forearm's pronation is CMU's '?wrist' (a twist bone forming the distal forearm), so
# the SMPL elbow takes that frame and the SMPL wrist the hand's ('?hand').
_LEFT = {1: ('@femur',) * 3, 4: ('@tibia',) * 3, 7: ('@foot',) * 3, 10: ('@toes',) * 3,
         13: ('@clavicle',) * 3, 16: ('@humerus',) * 3,
         18: ('@wrist', '@radius', '@wrist'), 20: ('@hand',) * 3, 22: ('@fingers',) * 3}
MAP = {0: ('root', None, None), 3: ('lowerback',) * 3, 6: ('upperback',) * 3,
       9: ('thorax',) * 3, 12: ('upperneck', 'lowerneck', 'upperneck'), 15: ('head',) * 3}
MAP.update(_side(_LEFT, 'l'))
MAP.update({k + 1: v for k, v in _side(_LEFT, 'r').items()})  # right joint = left + 1


def smallest_rotation(a, b):
    """The rotation of least angle taking unit vector a onto unit vector b."""
    a = a / np.linalg.norm(a)
    b = b / np.linalg.norm(b)
    v = np.cross(a, b)
    c = float(np.dot(a, b))
    if c < -1 + 1e-12:  # opposite: any perpendicular axis
        p = np.cross(a, [1, 0, 0]) if abs(a[0]) < 0.9 else np.cross(a, [0, 1, 0])
        p /= np.linalg.norm(p)
        return 2 * np.outer(p, p) - np.eye(3)
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + vx + vx @ vx / (1 + c)


def rotvec(R):
    """Axis-angle vector of a rotation matrix (robust near 0 and pi)."""
    c = np.clip((np.trace(R) - 1) / 2, -1, 1)
    ang = np.arccos(c)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if ang < 1e-6:
        return 0.5 * w
    if np.pi - ang < 1e-4:
        B = (R + np.eye(3)) / 2
        i = int(np.argmax(np.diag(B)))
        axis = B[:, i] / np.sqrt(B[i, i])
        if np.dot(axis, w) < 0:
            axis = -axis
        return axis * ang
    return w * (ang / (2 * np.sin(ang)))


def rodrigues(v):
    ang = np.linalg.norm(v)
    if ang < 1e-12:
        return np.eye(3)
    k = v / ang
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(ang) * kx + (1 - np.cos(ang)) * kx @ kx


def _segment(sk, ends, first, last, G=None):
    """Direction from the start of `first` to the end of `last` (posed if ends given)."""
    if ends is None:  # rest: sum of the chain's rest vectors
        v, b = np.zeros(3), last
        while True:
            bone = sk.bones[b]
            v += bone.direction * bone.length
            if b == first:
                return v / np.linalg.norm(v)
            b = bone.parent
    start = ends[sk.bones[first].parent]
    v = ends[last] - start
    return v / np.linalg.norm(v)


class Retargeter:
    """Per-skeleton constants (A_k) and the per-frame retargeting."""

    def __init__(self, sk, rest_joints):
        self.sk = sk
        self.J = np.asarray(rest_joints, dtype=float)
        for k, (b, first, last) in MAP.items():
            for n in (b, first, last):
                if n is not None and n not in sk.bones:
                    raise ValueError(f'skeleton has no bone {n} (needed for {NAMES[k]})')
        self.A, self.seg_rest = {}, {}
        for k, (b, first, last) in MAP.items():
            if first is None:
                self.A[k] = np.eye(3)
                continue
            self.seg_rest[k] = _segment(sk, None, first, last)
            self.A[k] = smallest_rotation(self.model_dir(k), self.seg_rest[k])

    def model_dir(self, k):
        if k in CHILD:
            d = self.J[CHILD[k]] - self.J[k]
            return d / np.linalg.norm(d)
        return np.array(NOMINAL[k], dtype=float)

    def frame(self, G, ends):
        """(pose 72, pelvis position 3) from one frame's CMU world rotations and bone ends."""
        Gk = [None] * 24
        for k, (b, first, last) in MAP.items():
            g = G[b]
            if first is not None and first != last:
                posed = _segment(self.sk, ends, first, last)
                g = smallest_rotation(g @ self.seg_rest[k], posed) @ g
            Gk[k] = g @ self.A[k]
        pose = np.zeros(72)
        for k in range(24):
            p = PARENTS[k]
            R = Gk[k] if p < 0 else Gk[p].T @ Gk[k]
            pose[3 * k:3 * k + 3] = rotvec(R)
        return pose, ends['root']


def smpl_fk(pose, J_rest, trans=np.zeros(3)):
    """World joint positions and rotations of the SMPL tree (pelvis at J_rest[0] + trans)."""
    G = [None] * 24
    X = np.zeros((24, 3))
    for k in range(24):
        R = rodrigues(pose[3 * k:3 * k + 3])
        p = PARENTS[k]
        if p < 0:
            G[k] = R
            X[k] = J_rest[0] + trans
        else:
            G[k] = G[p] @ R
            X[k] = X[p] + G[p] @ (J_rest[k] - J_rest[p])
    return X, G
