#!/usr/bin/env python3
"""Tests of the mocap tool (CTest: tests/mocap). Run: python3 tools/mocap/test_mocap.py [REPO]"""
import math
import os
import re
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import asfamc  # noqa: E402
import build  # noqa: E402
import bvh  # noqa: E402
import ccrig  # noqa: E402
import emit  # noqa: E402
import prior  # noqa: E402
import retarget  # noqa: E402

REPO = os.path.dirname(os.path.dirname(HERE))

# Two bones: 'a' (2 units along +x, local frame rotated 90 deg about z, dof rx) and its
# child 'b' (1 unit along +y, dof ry rz). Length unit 0.5: 1/0.5 inch = 0.0508 m.
SMALL_ASF = """# hand-written
:version 1.10
:units
  mass 1.0
  length 0.5
  angle deg
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name a
     direction 1 0 0
     length 2
     axis 0 0 90 XYZ
    dof rx
    limits (-180 180)
  end
  begin
     id 2
     name b
     direction 0 2 0
     length 1
     axis 0 0 0 XYZ
    dof ry rz
  end
:hierarchy
  begin
    root a
    a b
  end
"""
SMALL_AMC = """:FULLY-SPECIFIED
:DEGREES
1
root 1 2 3 0 0 0
a 0
b 0 0
2
root 0 0 0 0 90 0
a 90
b 0 90
"""


class Parser(unittest.TestCase):
    def setUp(self):
        self.sk = asfamc.parse_asf(SMALL_ASF, 'small.asf')
        self.m = asfamc.parse_amc(SMALL_AMC, self.sk, 'small.amc')

    def test_units_and_rest(self):
        u = 0.0254 / 0.5
        self.assertAlmostEqual(self.sk.length_to_m, u)
        np.testing.assert_allclose(self.sk.bones['b'].direction, [0, 1, 0])  # normalised
        G, end = asfamc.forward(self.sk, self.m, 0)
        np.testing.assert_allclose(end['root'], np.array([1, 2, 3]) * u)
        np.testing.assert_allclose(end['a'], (np.array([1, 2, 3]) + [2, 0, 0]) * u, atol=1e-12)
        np.testing.assert_allclose(end['b'], (np.array([1, 2, 3]) + [2, 1, 0]) * u, atol=1e-12)

    def test_known_pose(self):
        # Frame 2: root yaw +90 deg about y maps +x to -z. Bone a's rx acts about its local
        # x axis, which C (90 deg about z) puts along world +y: a 90 deg turn about y maps
        # +x to -z, so in the root's frame a points -z, in the world -x. b: rz 90 deg (after
        # ry 0) about world z maps +y to -x; then a's and the root's turns (each 90 deg
        # about y) map -x to +z and then to +x.
        u = 0.0254 / 0.5
        G, end = asfamc.forward(self.sk, self.m, 1)
        np.testing.assert_allclose(end['a'] - end['root'], np.array([-2, 0, 0]) * u, atol=1e-12)
        np.testing.assert_allclose(end['b'] - end['a'], np.array([1, 0, 0]) * u, atol=1e-12)
        np.testing.assert_allclose(G['a'], asfamc.rot_axis('y', math.pi), atol=1e-12)

    def test_euler_order(self):
        # 'XYZ' applies x first: R = Rz Ry Rx.
        R = asfamc.euler('XYZ', [0.1, 0.2, 0.3])
        want = asfamc.rot_axis('z', 0.3) @ asfamc.rot_axis('y', 0.2) @ asfamc.rot_axis('x', 0.1)
        np.testing.assert_allclose(R, want)

    def test_radians_amc(self):
        m = asfamc.parse_amc(':RADIANS\n1\nroot 0 0 0 0 0 0\na 1.5707963267948966\nb 0 0\n', self.sk)
        G, _ = asfamc.forward(self.sk, m, 0)
        np.testing.assert_allclose(G['a'], asfamc.rot_axis('y', math.pi / 2), atol=1e-12)

    def test_malformed(self):
        bad_asf = {
            'no end': SMALL_ASF.replace('    dof ry rz\n  end', '    dof ry rz\n'),
            'unknown bone c': SMALL_ASF.replace('a b\n', 'a c\n'),
            'not a number': SMALL_ASF.replace('length 2', 'length two'),
            'zero bone direction': SMALL_ASF.replace('direction 1 0 0', 'direction 0 0 0'),
            'permutation of XYZ': SMALL_ASF.replace('axis 0 0 90 XYZ', 'axis 0 0 90 XXZ'),
            'two parents': SMALL_ASF.replace('root a\n', 'root a b\n'),
            'not reachable': SMALL_ASF.replace('    a b\n', ''),
            'unsupported dof': SMALL_ASF.replace('dof rx\n', 'dof rq\n'),
            'NaN or Inf': SMALL_ASF.replace('length 2', 'length nan'),
        }
        for why, text in bad_asf.items():
            with self.assertRaisesRegex(asfamc.MocapError, why, msg=why):
                asfamc.parse_asf(text, 'bad.asf')
        bad_amc = {
            'needs 2 values': SMALL_AMC.replace('b 0 90', 'b 0'),
            'unknown bone': SMALL_AMC.replace('a 90', 'q 90'),
            'no frames': ':DEGREES\n',
            'has no values for b': SMALL_AMC.replace('b 0 90\n', ''),
            'follows frame': SMALL_AMC.replace('\n2\n', '\n3\n'),
            'not a number': SMALL_AMC.replace('a 90', 'a x'),
        }
        for why, text in bad_amc.items():
            with self.assertRaisesRegex(asfamc.MocapError, why, msg=why):
                asfamc.parse_amc(text, self.sk, 'bad.amc')
        # A truncated file (cut mid-line) is an error, never a partial result.
        with self.assertRaises(asfamc.MocapError):
            asfamc.parse_amc(SMALL_AMC[:-4], self.sk, 'cut.amc')


# A root with position and rotation channels, a joint 'a' 2 units up its parent's y axis
# with Z then X rotations, an End Site. Frame 1 is the rest; frame 2 moves and turns.
SMALL_BVH = """HIERARCHY
ROOT hip
{
  OFFSET 0 1 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
  JOINT a
  {
    OFFSET 0 2 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 1 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.0166667
0 0 0 0 0 0 0 0 0
1 2 3 90 0 0 0 90 0
"""


class Bvh(unittest.TestCase):
    def test_rest_and_known_pose(self):
        m = bvh.parse_bvh(SMALL_BVH, 'small.bvh')
        self.assertAlmostEqual(m.fps(), 60, places=3)
        self.assertEqual([j.name for j in m.joints], ['hip', 'a'])
        W, P = bvh.forward(m)
        np.testing.assert_allclose(P[:, 0], [[0, 1, 0], [0, 3, 0]], atol=1e-12)
        # Frame 2: the root at offset + (1, 2, 3), turned 90 deg about z (+y -> -x): a sits
        # 2 units along -x from it. a's own Zrotation 0 then Xrotation 90 (intrinsic, L = Rz Rx).
        np.testing.assert_allclose(P[0, 1], [1, 3, 3], atol=1e-12)
        np.testing.assert_allclose(P[1, 1], [1 - 2, 3, 3], atol=1e-12)
        want = asfamc.rot_axis('z', math.pi / 2) @ asfamc.rot_axis('x', math.pi / 2)
        np.testing.assert_allclose(W[1, 1], want, atol=1e-12)
        # Intrinsic order: the listed channels multiply on the right in turn.
        m.values[1, 6:9] = [30, 40, 50]
        W, _ = bvh.forward(m, np.array([1]))
        r = np.radians
        want = asfamc.rot_axis('z', math.pi / 2) @ asfamc.rot_axis('z', r(30)) @ asfamc.rot_axis('x', r(40)) \
            @ asfamc.rot_axis('y', r(50))
        np.testing.assert_allclose(W[1, 0], want, atol=1e-12)

    def test_malformed(self):
        bad = {
            'expected HIERARCHY': SMALL_BVH.replace('HIERARCHY', 'HIER'),
            'unknown channel': SMALL_BVH.replace('Xrotation Yrotation\n', 'Xrotation Wrotation\n'),
            'lists 2 channels': SMALL_BVH.replace('CHANNELS 3 Zrotation Xrotation Yrotation',
                                                  'CHANNELS 3 Zrotation Xrotation'),
            'expected 9 numbers': SMALL_BVH.replace('0 90 0\n', '0 90\n'),
            'NaN or Inf': SMALL_BVH.replace('1 2 3 90', '1 nan 3 90'),
            'not a number': SMALL_BVH.replace('1 2 3 90', '1 x 3 90'),
            'the file has 1 frame lines': SMALL_BVH.replace('0 0 0 0 0 0 0 0 0\n', ''),
            'no MOTION section': SMALL_BVH.split('MOTION')[0],
            'unbalanced': SMALL_BVH.replace('MOTION', '}\nMOTION'),
            'MOTION before the hierarchy is closed': SMALL_BVH.replace('}\nMOTION', 'MOTION'),
            'defined twice': SMALL_BVH.replace('JOINT a', 'JOINT hip'),
            'unknown keyword': SMALL_BVH.replace('OFFSET 0 2 0', 'OFSET 0 2 0'),
            'Frame Time': SMALL_BVH.replace('Frame Time: 0.0166667\n', ''),
        }
        for why, text in bad.items():
            with self.assertRaisesRegex(asfamc.MocapError, why, msg=why):
                bvh.parse_bvh(text, 'bad.bvh')
        with self.assertRaisesRegex(asfamc.MocapError, r'bad\.bvh:20'):  # names file and line
            bvh.parse_bvh(SMALL_BVH.replace('1 2 3 90', '1 x 3 90'), 'bad.bvh')
        with self.assertRaises(asfamc.MocapError):  # cut mid-line
            bvh.parse_bvh(SMALL_BVH[:-4], 'cut.bvh')


def random_rotations(rng, n):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
                     2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                     2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], 1).reshape(n, 3, 3)


class CcRig(unittest.TestCase):
    def test_calibration_recovers_bone_offsets_and_headings(self):
        # G = C W B exactly: two takes of random CMU rotations, each with its own heading.
        rng = np.random.default_rng(5)
        B = {b: random_rotations(rng, 1)[0] for b in ccrig.BONE_OF}
        pairs, Cs = [], []
        for yaw in (0.4, -2.0):
            C = asfamc.rot_axis('y', yaw)
            G = {b: random_rotations(rng, 50) for b in ccrig.BONE_OF}
            W = {b: np.einsum('ba,nbc,dc->nad', C, G[b], B[b]) for b in ccrig.BONE_OF}  # C^T G B^T
            pairs.append((G, W))
            Cs.append(C)
        got = ccrig.calibrate(pairs)
        for b in ccrig.BONE_OF:
            np.testing.assert_allclose(got[b], B[b], atol=1e-9, err_msg=b)
        for (G, W), C in zip(pairs, Cs):
            np.testing.assert_allclose(ccrig.fit_heading(G, W, got), C, atol=1e-9)
            self.assertLess(max(r.max() for r in ccrig.residual_deg(G, W, got, C).values()), 1e-5)

    def test_to_cmu_chains_the_skeleton(self):
        rng = np.random.default_rng(6)
        asf, amc = cmu_like_skeleton(rng)
        sk = asfamc.parse_asf(asf)
        m = asfamc.parse_amc(amc, sk)
        for b in ('lhipjoint', 'rhipjoint'):  # no dof in CMU's skeletons: they turn with the root
            m[b][:] = 0
        # W built from CMU's own frames with identity B: to_cmu must give asfamc.forward's
        # rotations and bone ends back (root moved to where asfamc puts it).
        fw = [asfamc.forward(sk, m, f) for f in range(3)]
        W = {b: np.array([G[b] for G, _ in fw]) for b in ccrig.BONE_OF}
        root = np.array([e['root'] for _, e in fw])
        B = {b: np.eye(3) for b in ccrig.BONE_OF}
        for (G, ends), (G0, ends0) in zip(ccrig.to_cmu(sk, W, root, B), fw):
            for b in ccrig.BONE_OF:
                np.testing.assert_allclose(G[b], G0[b], atol=1e-12)
            for b in sk.order:
                np.testing.assert_allclose(ends[b], ends0[b], atol=1e-12, err_msg=b)

    def test_rig_without_the_joints(self):
        with self.assertRaisesRegex(asfamc.MocapError, 'not a Character Creator rig'):
            ccrig.cc_rotations(bvh.parse_bvh(SMALL_BVH, 'small.bvh'), 'small.bvh')


def cmu_like_skeleton(rng):
    """An ASF with CMU's bone names and hierarchy, random directions, axes and lengths."""
    hier = {'root': ['lhipjoint', 'rhipjoint', 'lowerback'], 'lowerback': ['upperback'],
            'upperback': ['thorax'], 'thorax': ['lowerneck', 'lclavicle', 'rclavicle'],
            'lowerneck': ['upperneck'], 'upperneck': ['head']}
    for s in 'lr':
        hier.update({f'{s}hipjoint': [f'{s}femur'], f'{s}femur': [f'{s}tibia'], f'{s}tibia': [f'{s}foot'],
                     f'{s}foot': [f'{s}toes'], f'{s}clavicle': [f'{s}humerus'], f'{s}humerus': [f'{s}radius'],
                     f'{s}radius': [f'{s}wrist'], f'{s}wrist': [f'{s}hand'], f'{s}hand': [f'{s}fingers']})
    bones = [c for cs in hier.values() for c in cs]
    text = ':units\n length 0.45\n angle deg\n:root\n order TX TY TZ RX RY RZ\n axis XYZ\n' \
           ' position 0 0 0\n orientation 0 0 0\n:bonedata\n'
    for b in bones:
        d = rng.normal(size=3)
        text += (f' begin\n name {b}\n direction {d[0]} {d[1]} {d[2]}\n length {rng.uniform(1, 5)}\n'
                 f' axis {" ".join(str(v) for v in rng.uniform(-90, 90, 3))} XYZ\n dof rx ry rz\n end\n')
    text += ':hierarchy\n begin\n' + ''.join(f' {p} {" ".join(c)}\n' for p, c in hier.items()) + ' end\n'
    amc = ':DEGREES\n'
    for f in range(1, 4):
        amc += f'{f}\nroot {" ".join(str(v) for v in rng.uniform(-50, 50, 6))}\n'
        amc += ''.join(f'{b} {" ".join(str(v) for v in rng.uniform(-60, 60, 3))}\n' for b in bones)
    return text, amc


class Retarget(unittest.TestCase):
    def test_bone_directions(self):
        rng = np.random.default_rng(3)
        asf, amc = cmu_like_skeleton(rng)
        sk = asfamc.parse_asf(asf)
        m = asfamc.parse_amc(amc, sk)
        J = rng.normal(scale=0.3, size=(24, 3))  # any rest skeleton
        rt = retarget.Retargeter(sk, J)
        for f in range(3):
            G, ends = asfamc.forward(sk, m, f)
            pose, root = rt.frame(G, ends)
            _, Gm = retarget.smpl_fk(pose, J)
            for k, (b, first, last) in retarget.MAP.items():
                if first is None:
                    np.testing.assert_allclose(Gm[k], G['root'], atol=1e-9)
                    continue
                want = retarget._segment(sk, ends, first, last)
                np.testing.assert_allclose(Gm[k] @ rt.model_dir(k), want, atol=1e-9, err_msg=retarget.NAMES[k])
            np.testing.assert_allclose(root, ends['root'])

    def test_rest_joints_need_smpl_tree(self):
        import tempfile
        rng = np.random.default_rng(7)
        V = 30
        W = rng.random((26, V))
        W /= W.sum(1, keepdims=True)
        v = rng.normal(size=(V, 3))
        tree = np.array([retarget.PARENTS + [20, 21], list(range(26))], dtype=np.int32)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, 'm.npz')
            np.savez(path, J_regressor=W, v_template=v, kintree_table=tree)
            np.testing.assert_allclose(build.rest_joints(path), (W @ v)[:24])  # extra joints after the body
            tree[0, 13] = 12  # a collar hung on the neck: not SMPL's tree
            np.savez(path, J_regressor=W, v_template=v, kintree_table=tree)
            with self.assertRaisesRegex(ValueError, 'left_collar'):
                build.rest_joints(path)
            np.savez(path, J_regressor=W, v_template=v)
            with self.assertRaisesRegex(ValueError, 'kintree_table'):
                build.rest_joints(path)

    def test_rotvec_roundtrip(self):
        rng = np.random.default_rng(5)
        for v in list(rng.normal(size=(50, 3))) + [np.array([0, 0, math.pi - 1e-6]), np.zeros(3)]:
            if np.linalg.norm(v) > math.pi:
                v = v / np.linalg.norm(v) * (2 * math.pi - np.linalg.norm(v)) * -1
            np.testing.assert_allclose(retarget.rotvec(retarget.rodrigues(v)), v, atol=1e-6)


class Mirror(unittest.TestCase):
    def test_involution(self):
        x = np.random.default_rng(1).normal(size=(10, 69))
        np.testing.assert_allclose(prior.mirror_pose(prior.mirror_pose(x)), x)
        np.testing.assert_allclose(prior.mirror_pose(prior.mirror_pose(x[0])), x[0])

    def test_left_arm_raise_becomes_right(self):
        J = np.zeros((24, 3))
        J[16], J[18] = [0.2, 1.4, 0], [0.45, 1.4, 0]   # left shoulder, elbow
        J[17], J[19] = [-0.2, 1.4, 0], [-0.45, 1.4, 0]
        pose = np.zeros(72)
        pose[3 * 16:3 * 16 + 3] = [0.3, -0.4, 0.9]  # left arm up, forward, twisted
        X, _ = retarget.smpl_fk(pose, J)
        Xm, _ = retarget.smpl_fk(prior.mirror_pose(pose), J)
        flip = np.array([-1, 1, 1])
        np.testing.assert_allclose(Xm[19], X[18] * flip, atol=1e-12)   # the right elbow rises
        np.testing.assert_allclose(Xm[18], J[18], atol=1e-12)          # the left arm stays put
        self.assertGreater(Xm[19][1], 1.5)

    def test_mirrored_world_rotations(self):
        rng = np.random.default_rng(2)
        J = rng.normal(size=(24, 3))
        J[[l for l, _ in prior.LR_PAIRS]] = J[[r for _, r in prior.LR_PAIRS]] * [-1, 1, 1]
        J[[0, 3, 6, 9, 12, 15], 0] = 0
        pose = rng.normal(scale=0.5, size=72)
        X, _ = retarget.smpl_fk(pose, J)
        Xm, _ = retarget.smpl_fk(prior.mirror_pose(pose), J)
        perm = list(range(24))
        for l, r in prior.LR_PAIRS:
            perm[l], perm[r] = r, l
        np.testing.assert_allclose(Xm[perm] * [-1, 1, 1], X, atol=1e-9)


class Gmm(unittest.TestCase):
    def test_em_recovers_two_clusters(self):
        rng = np.random.default_rng(0)
        a = rng.normal(size=(400, 3)) * 0.1 + [1, 0, 0]
        b = rng.normal(size=(200, 3)) * 0.2 - [1, 0, 0]
        g = prior.fit_gmm(np.concatenate([a, b]), 2, np.full(3, 1e-6), seed=1)
        order = np.argsort(-g['weights'])
        np.testing.assert_allclose(g['weights'][order], [2 / 3, 1 / 3], atol=0.01)
        np.testing.assert_allclose(g['means'][order[0]], [1, 0, 0], atol=0.03)
        np.testing.assert_allclose(np.diag(g['covars'][order[1]]), [0.04] * 3, rtol=0.25)


    def test_em_with_missing_axes(self):
        # Axis 3 follows axis 0 (correlation 0.9) and is missing wherever x0 >= 0 (missing at
        # random given the observed axes): the complete rows alone put its mean at
        # 0.9 E[x0 | x0 < 0] = -0.72; EM with the missing values must find 0 and the variance 1.
        rng = np.random.default_rng(2)
        S = np.eye(4)
        S[0, 3] = S[3, 0] = 0.9
        X = rng.multivariate_normal(np.zeros(4), S, size=6000)
        X[X[:, 0] >= 0, 3] = np.nan
        self.assertLess(np.nanmean(X[:, 3]), -0.6)
        g = prior.fit_gmm(X, 1, np.full(4, 1e-6))
        # sampling error of 6000 rows: ~0.013 on the means, ~0.02 on the (co)variances
        np.testing.assert_allclose(g['means'][0], np.zeros(4), atol=0.05)
        np.testing.assert_allclose(g['covars'][0], S, atol=0.08)
        with self.assertRaisesRegex(ValueError, 'same axes'):
            Y = X.copy()
            Y[0, 1] = np.nan
            prior.fit_gmm(Y, 1, np.full(4, 1e-6))

class ShippedData(unittest.TestCase):
    """The committed outputs: limits hold the training data, the prior file is sane."""

    def load(self, name):
        path = os.path.join(REPO, 'data', 'mocap', name)
        if not os.path.exists(path):
            self.skipTest(f'{path} not generated')
        return np.load(path)

    def test_limits_hold_training_data(self):
        rows = re.findall(r'\{(\d+), \{([^}]*)\}, \{([^}]*)\}\}',
                          open(os.path.join(REPO, 'src', 'core', 'fit', 'joint_limits_table.inc')).read())
        self.assertEqual(len(rows), 23)
        lo, hi = np.zeros(69), np.zeros(69)
        for j, a, b in rows:
            j = int(j)
            lo[3 * j - 3:3 * j] = [float(v) for v in a.split(',')]
            hi[3 * j - 3:3 * j] = [float(v) for v in b.split(',')]
        P = self.load('train.npz')['pose'].astype(float)
        P = P[emit.glitch_free(P)]  # a flipped foot is outside by design
        X = np.concatenate([P[:, 3:], prior.mirror_pose(P[:, 3:])])
        outside = (X < lo - 1e-6) | (X > hi + 1e-6)
        # The limits start from the 0.1 / 99.9 % quantiles plus 0.15 rad: when written,
        # 0.03 % of the values and 1.7 % of the frames lay outside.
        print(f'\ntraining values outside: {100 * outside.mean():.3f} %, frames {100 * outside.any(1).mean():.2f} %')
        self.assertLess(outside.mean(), 0.0005)
        self.assertLess(outside.any(1).mean(), 0.025)

    def test_prior_file(self):
        p = self.load('cmu_prior.npz')
        K = len(p['weights'])
        self.assertEqual(p['means'].shape, (K, 69))
        self.assertEqual(p['covars'].shape, (K, 69, 69))
        self.assertAlmostEqual(float(p['weights'].sum()), 1.0, places=9)
        for c in p['covars']:
            np.testing.assert_allclose(c, c.T)
            self.assertGreater(np.linalg.eigvalsh(c).min(), 0.9 * emit.VAR_FLOOR)


if __name__ == '__main__':
    if len(sys.argv) > 1 and os.path.isdir(sys.argv[1]):
        REPO = sys.argv.pop(1)
    unittest.main(verbosity=1)
