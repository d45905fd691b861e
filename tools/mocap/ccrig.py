"""CMU takes retargeted onto Reallusion's Character Creator rig (BVH), mapped back onto CMU.

github.com/DragonForgedTheArtist/IClone-CMU-Mocap carries CMU subjects 01-03 and 05-07 as
BVH of iClone's "Motion Dummy" (CC_Base_* joints, 60 frames/s): CMU's AMC converted, then
retargeted by HumanIK and each take turned to a heading of its own. There is no rest pose
in those files, so the relation to CMU's bones is measured on the subjects both sources
carry. Per CMU bone b with CC joint j (BONE_OF), over every frame of a take:

  G_b(t) = C W_j(t) B_b

G_b CMU's world rotation (asfamc.forward), W_j the CC joint's (bvh.forward), B_b a constant
per bone (the two rigs' bone frames), C a constant per take (its heading). CC frame i is
CMU frame 2 i + 1 (60 vs 120 frames/s; the offset of 1 fits every take, checked on the
knee and elbow angles). B and C are fitted by alternating rotation averages (SVD). On the
trunk, thighs, shins, upper arms and the elbows' flexion the relation holds to 1-5 degrees
(90th percentile of the bones' world frames) on subjects the calibration never saw, on the
feet to 4-14 (kept); on the forearm's twist and the hands it does not (5-80 degrees: HumanIK
spreads the twist over its own twist bones and poses the hand by its own rules). UNFAITHFUL
lists the SMPL joints whose rotations are therefore not taken from these files.
"""
import numpy as np

import asfamc
import bvh
import retarget

_TRUNK = {'root': 'Hip', 'lowerback': 'Waist', 'upperback': 'Spine01', 'thorax': 'Spine02',
          'lowerneck': 'NeckTwist01', 'upperneck': 'NeckTwist02', 'head': 'Head'}
_LIMB = {'femur': 'Thigh', 'tibia': 'Calf', 'foot': 'Foot', 'toes': 'ToeBase', 'clavicle': 'Clavicle',
         'humerus': 'Upperarm', 'radius': 'Forearm', 'wrist': 'ForearmTwist02', 'hand': 'Hand',
         'fingers': 'Mid1'}
BONE_OF = {b: 'CC_Base_' + j for b, j in _TRUNK.items()}
BONE_OF.update({s + b: f'CC_Base_{S}_{j}' for s, S in (('l', 'L'), ('r', 'R')) for b, j in _LIMB.items()})
# SMPL joints whose rotation these files do not reproduce (elbow: its frame is CMU's
# forearm twist; wrists, hands): missing data for the prior and the limits.
UNFAITHFUL = (18, 19, 20, 21, 22, 23)
BODY_BONES = ('root', 'lowerback', 'upperback', 'thorax', 'lfemur', 'rfemur', 'ltibia', 'rtibia',
              'lhumerus', 'rhumerus')  # the heading C is fitted on these


def rotation_mean(R):
    """The rotation nearest (Frobenius) to the sum of the rotations R (..., 3, 3)."""
    U, _, Vt = np.linalg.svd(R.reshape(-1, 3, 3).sum(0))
    return U @ np.diag([1, 1, np.linalg.det(U @ Vt)]) @ Vt


def angle_deg(R):
    return np.degrees(np.arccos(np.clip((np.trace(R, axis1=-2, axis2=-1) - 1) / 2, -1, 1)))


def cc_rotations(m, name='<bvh>'):
    """({CMU bone: W_j (N, 3, 3)}, the hip joint's positions (N, 3) in metres) of a parsed
    CC BVH (bvh.Motion; the rig's unit is the centimetre)."""
    missing = [j for j in BONE_OF.values() if j not in m.index]
    if missing:
        raise asfamc.MocapError(f'{name}: no joint {missing[0]} (not a Character Creator rig)')
    W, P = bvh.forward(m)
    return {b: W[m.index[j]] for b, j in BONE_OF.items()}, P[m.index[BONE_OF['root']]] * 0.01


def cmu_rotations(sk, motion, frames):
    """{CMU bone: G_b (N, 3, 3)} at the given AMC frames."""
    out = {b: np.empty((len(frames), 3, 3)) for b in BONE_OF}
    for i, f in enumerate(frames):
        G, _ = asfamc.forward(sk, motion, f)
        for b in BONE_OF:
            out[b][i] = G[b]
    return out


def paired(sk, motion, m):
    """(CMU G, CC W) on the frames both have (CC frame i = AMC frame 2 i + 1)."""
    n_amc = len(motion['root'])
    W, _ = cc_rotations(m)
    i = np.arange(len(m.values))
    i = i[2 * i + 1 < n_amc]
    if len(i) == 0:
        raise asfamc.MocapError('the BVH and the AMC share no frame')
    return cmu_rotations(sk, motion, 2 * i + 1), {b: w[i] for b, w in W.items()}


def fit_heading(G, W, B):
    """C of one take given B (rotation mean of G B^T W^T over the body bones)."""
    return rotation_mean(np.concatenate([np.einsum('nab,cb,ndc->nad', G[b], B[b], W[b]) for b in BODY_BONES]))


def initial_heading(G, W, lag=8, step=4):
    """C of one take without B: the relative motion from frame s to t = s + lag obeys
    G_t G_s^T = C (W_t W_s^T) C^T, so C takes the axis-angle vectors of W's relative
    rotations onto G's (a Kabsch fit over the body bones)."""
    n = len(G['root'])
    lag = min(lag, n - 1)
    a, w = [], []
    for b in BODY_BONES:
        for t in range(0, n - lag, step):
            a.append(retarget.rotvec(G[b][t + lag] @ G[b][t].T))
            w.append(retarget.rotvec(W[b][t + lag] @ W[b][t].T))
    U, _, Vt = np.linalg.svd(np.array(a).T @ np.array(w))
    return U @ np.diag([1, 1, np.linalg.det(U @ Vt)]) @ Vt


def calibrate(pairs, rounds=20):
    """B per bone from [(G, W)] pairs of takes: each take's C first from its relative
    motions (initial_heading), then B and C alternately by rotation means."""
    C = [initial_heading(G, W) for G, W in pairs]
    for _ in range(rounds):
        B = {b: rotation_mean(np.concatenate([np.einsum('nba,cb,ncd->nad', W[b], c, G[b])
                                              for (G, W), c in zip(pairs, C)])) for b in BONE_OF}
        C = [fit_heading(G, W, B) for G, W in pairs]
    return B


def residual_deg(G, W, B, C):
    """{bone: angle (deg) between C W B and CMU's G per frame}."""
    return {b: angle_deg(np.einsum('ab,nbc,cd,ned->nae', C, W[b], B[b], G[b])) for b in BONE_OF}


def to_cmu(sk, W, root, B, C=np.eye(3)):
    """Per frame, (G, ends) as asfamc.forward gives them: G_b = C W_j B_b for the mapped bones
    (a bone without a CC joint, e.g. lhipjoint, turns with its parent), the root at C root
    (the CC hip; its height is constant in these files) and the bone ends chained along the
    skeleton sk's rest directions and lengths (metres)."""
    n = len(W['root'])
    Gs = {b: np.einsum('ab,nbc,cd->nad', C, W[b], B[b]) for b in BONE_OF}
    out = []
    for t in range(n):
        G, ends = {}, {}
        for b in sk.order:
            bone = sk.bones[b]
            G[b] = Gs[b][t] if b in Gs else G[bone.parent]
            if b == 'root':
                ends[b] = C @ root[t]
            else:
                ends[b] = ends[bone.parent] + G[b] @ bone.direction * (bone.length * sk.length_to_m)
        out.append((G, ends))
    return out
