#!/usr/bin/env python3
"""Converts the CMU ASF/AMC takes listed in sources.txt into the project's mocap data, pose
prior and joint limits (tools/mocap/README.md). One command:

  python3 tools/mocap/build.py --src SUBJECTS_DIR --model MODEL.npz [--src-bvh BVH_DIR]

SUBJECTS_DIR holds NN/NN.asf and NN/NN_MM.amc (checked against sources.txt); MODEL.npz is the
embedded model as `mvfit model export MODEL.npz` writes it (its rest joints define the bones).
BVH_DIR holds NNN/NNN_MM.bvh, the Character Creator conversion (sources_bvh.txt, ccrig.py):
its subjects 05-07 join the training data, without the joints it does not reproduce.
Writes data/mocap/{train,heldout}.npz, data/mocap/cmu_prior.npz,
src/core/fit/learned_prior_data.cpp and src/core/fit/joint_limits_table.inc, and prints the
checks (retargeting residuals, held-out likelihoods, shares outside the limits).
"""
import argparse
import hashlib
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import asfamc  # noqa: E402
import bvh  # noqa: E402
import ccrig  # noqa: E402
import emit  # noqa: E402
import prior  # noqa: E402
import retarget  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(HERE))
TRAIN_FPS, HELDOUT_FPS = 15, 30


def read_sources(path):
    rows = []
    for line in open(path):
        line = line.strip()
        if line and not line.startswith('#'):
            sha, rel, split, fps = line.split()
            rows.append((sha, rel, split, int(fps)))
    return rows


def read_checked(src, sha, rel):
    path = os.path.join(src, rel)
    data = open(path, 'rb').read()
    if hashlib.sha256(data).hexdigest() != sha:
        sys.exit(f'build.py: {path}: sha256 differs from the sources list')
    return data.decode('latin-1')


def cc_takes(src, amc, skeletons, J, errs):
    """The BVH takes of sources_bvh.txt: the rig's offsets calibrated on subject 02's takes
    (paired with their AMC), the fidelity checked on subjects 01 and 03 (printed), subjects
    05-07 converted through subject 02's skeleton. Returns {name: (poses, trans, fps)}, the
    joints in ccrig.UNFAITHFUL NaN."""
    rows, pairs, checks, out = read_sources(os.path.join(HERE, 'sources_bvh.txt')), [], [], {}
    for sha, rel, split, fps in rows:
        m = bvh.parse_bvh(read_checked(src, sha, rel), rel)
        name = os.path.basename(rel)[1:-4]  # 005_01.bvh -> 05_01
        if split in ('calibrate', 'check'):
            sk, motion = amc[name]
            (pairs if split == 'calibrate' else checks).append((name, sk, motion, m))
        else:
            out[name] = m
    B = ccrig.calibrate([ccrig.paired(sk, motion, m) for _, sk, motion, m in pairs])
    sk02 = skeletons['02']
    rt02 = retarget.Retargeter(sk02, J)
    step = int(round(60 / TRAIN_FPS))
    diff = []  # per checked frame and joint: angle (deg) between the two sources' local rotations
    for name, sk, motion, m in checks:
        G, W = ccrig.paired(sk, motion, m)
        C = ccrig.fit_heading(G, W, B)
        Wf, root = ccrig.cc_rotations(m, name)
        rt = retarget.Retargeter(sk, J)
        n = len(G['root'])
        for i, (g, e) in zip(range(0, n, step), ccrig.to_cmu(sk02, {b: w[:n:step] for b, w in Wf.items()},
                                                             root[:n:step], B, C)):
            p_cc = rt02.frame(g, e)[0]
            p_amc = rt.frame(*asfamc.forward(sk, motion, 2 * i + 1))[0]
            diff.append([np.degrees(np.linalg.norm(retarget.rotvec(
                retarget.rodrigues(p_amc[3 * k:3 * k + 3]).T @ retarget.rodrigues(p_cc[3 * k:3 * k + 3]))))
                for k in range(24)])
    diff = np.array(diff)
    print(f'BVH vs ASF/AMC on {len(checks)} takes of subjects 01, 03 ({len(diff)} frames), local rotation '
          'difference, deg (median / 90th pct):\n  ' + ', '.join(
              f'{retarget.NAMES[k]} {np.median(diff[:, k]):.1f} / {np.percentile(diff[:, k], 90):.1f}'
              + (' (not used)' if k in ccrig.UNFAITHFUL else '') for k in range(24)))
    takes = {}
    for name, m in out.items():
        Wf, root = ccrig.cc_rotations(m, name)
        step = int(round(m.fps() / TRAIN_FPS))
        poses, roots = [], []
        for g, e in ccrig.to_cmu(sk02, {b: w[::step] for b, w in Wf.items()}, root[::step], B):
            pose, r = rt02.frame(g, e)
            poses.append(pose)
            roots.append(r)
            errs.append([bone_direction_errors(rt02, pose, g, e)])
        poses = np.array(poses)
        trans = place(poses, np.array(roots), J)
        for k in ccrig.UNFAITHFUL:
            poses[:, 3 * k:3 * k + 3] = np.nan
        takes[name] = (poses, trans, TRAIN_FPS)
        print(f'{name}: {len(poses)} frames at {TRAIN_FPS} fps (train, BVH)', flush=True)
    return takes


def rest_joints(model_npz):
    """The body's rest joints J_regressor · v_template, its first 24 (SMPL's body tree; an
    SMPL-H/X-like model's hand and face joints follow them). Retargeting assumes that tree, so
    a model whose first 24 parents differ is refused (ValueError naming the joint)."""
    m = np.load(model_npz)
    for key in ('J_regressor', 'v_template', 'kintree_table'):
        if key not in m.files:
            raise ValueError(f'{model_npz}: no {key} (write it with `mvfit model export`)')
    parents = m['kintree_table'][0].astype(np.int64)
    J = m['J_regressor'].astype(float) @ m['v_template'].astype(float)
    if len(parents) < 24 or J.shape != (len(parents), 3):
        raise ValueError(f'{model_npz}: {len(parents)} joints in the tree, {J.shape[0]} regressed; need SMPL\'s 24')
    for k in range(1, 24):
        if parents[k] != retarget.PARENTS[k]:
            raise ValueError(f'{model_npz}: joint {k} ({retarget.NAMES[k]}) has parent {parents[k]}, '
                             f'SMPL\'s tree has {retarget.PARENTS[k]}')
    return J[:24]


def convert_take(sk, motion, rt, step):
    poses, roots, dir_err = [], [], []
    n = len(next(v for k, v in motion.items() if k != '__deg__'))
    for f in range(0, n, step):
        G, ends = asfamc.forward(sk, motion, f)
        pose, root = rt.frame(G, ends)
        poses.append(pose)
        roots.append(root)
        dir_err.append(bone_direction_errors(rt, pose, G, ends))
    return np.array(poses), np.array(roots), np.array(dir_err)


def bone_direction_errors(rt, pose, G, ends):
    """Angle (deg) between each mapped model bone, re-chained from the local rotations, and
    CMU's posed segment: the retargeting's residual (0 up to rounding by construction)."""
    _, Gm = retarget.smpl_fk(pose, rt.J)
    out = []
    for k, (b, first, last) in sorted(retarget.MAP.items()):
        if first is None:
            continue
        want = retarget._segment(rt.sk, ends, first, last)
        got = Gm[k] @ rt.model_dir(k)
        out.append(np.degrees(np.arccos(np.clip(np.dot(want, got), -1, 1))))
    return out


def place(poses, roots, J):
    """SMPL translations: the pelvis on CMU's root, each take centred on the floor plan and
    lifted so its lowest ankle/foot joint sits 8 cm above y = 0 at the 5th percentile."""
    trans = roots - J[0]
    trans[:, [0, 2]] -= trans[:, [0, 2]].mean(0)
    low = np.array([retarget.smpl_fk(p, J, t)[0][[7, 8, 10, 11], 1].min() for p, t in zip(poses, trans)])
    trans[:, 1] += 0.08 - np.percentile(low, 5)
    return trans


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--src', required=True)
    ap.add_argument('--model', required=True)
    ap.add_argument('--ks', default='1,2,4,8', help='mixture sizes to compare')
    ap.add_argument('--k', type=int, default=0, help='mixture size to ship (0: best held-out)')
    ap.add_argument('--src-bvh', help='the BVH conversion\'s subjects folder (sources_bvh.txt)')
    ap.add_argument('--out', default=ROOT)
    a = ap.parse_args()
    try:
        J = rest_joints(a.model)
    except (OSError, ValueError) as e:
        sys.exit(f'build.py: {e}')
    train, held, errs = {}, {}, []
    skeletons, amc = {}, {}
    for sha, rel, split, fps in read_sources(os.path.join(HERE, 'sources.txt')):
        text = read_checked(a.src, sha, rel)
        if split == 'skeleton':
            skeletons[rel.split('/')[0]] = asfamc.parse_asf(text, rel)
            continue
        sk = skeletons[rel.split('/')[0]]
        motion = asfamc.parse_amc(text, sk, rel)
        amc[os.path.basename(rel)[:-4]] = (sk, motion)
        target = TRAIN_FPS if split == 'train' else HELDOUT_FPS
        rt = retarget.Retargeter(sk, J)
        poses, roots, de = convert_take(sk, motion, rt, fps // target)
        errs.append(de)
        name = os.path.basename(rel)[:-4]
        (train if split == 'train' else held)[name] = (poses, place(poses, roots, J), target)
        print(f'{name}: {len(poses)} frames at {target} fps ({split})', flush=True)
    if a.src_bvh:
        train.update(cc_takes(a.src_bvh, amc, skeletons, J, errs))
    errs = np.concatenate(errs)
    print('retargeting: posed bone direction error, deg: median %.2e, 99th pct %.2e, max %.2e'
          % (np.median(errs), np.percentile(errs, 99), errs.max()))
    out_data = os.path.join(a.out, 'data', 'mocap')
    os.makedirs(out_data, exist_ok=True)
    for fname, takes in (('train.npz', train), ('heldout.npz', held)):
        emit.write_takes(os.path.join(out_data, fname), takes)

    P = np.concatenate([t[0] for t in train.values()])
    ok = emit.glitch_free(P)
    print(f'training frames without a flipped foot: {ok.sum()} of {len(ok)}')
    X = P[ok, 3:]
    Xall = np.concatenate([X, prior.mirror_pose(X)])
    H = np.concatenate([t[0][:, 3:] for t in held.values()])
    lo, hi = emit.limits(Xall)
    out_src = os.path.join(a.out, 'src', 'core', 'fit')
    os.makedirs(out_src, exist_ok=True)  # --out may be a scratch folder (to compare runs)
    emit.write_limits_table(os.path.join(out_src, 'joint_limits_table.inc'), lo, hi)
    emit.report_limits(H, lo, hi)
    print('docs/fitting.md limit table:\n' + emit.limits_markdown(Xall))
    inside = (np.isnan(Xall) | ((Xall >= lo) & (Xall <= hi))).all(1)  # NaN: not observed
    Xm = Xall[inside]  # the prior is fitted to the poses inside the limits (no glitches)
    print(f'training frames (mirrored) inside the limits: {inside.sum()} of {len(inside)}')
    floor, locked = emit.variance_floor(Xm)
    print('axes with the hand-tuned spread (no information in the data): '
          + ', '.join(f'{retarget.NAMES[i // 3 + 1]} {"xyz"[i % 3]}' for i in np.flatnonzero(locked)))
    best, report = None, []
    for K in [int(k) for k in a.ks.split(',')]:
        g = prior.fit_gmm(Xm, K, floor, seed=K)
        ll_full, ll_max = prior.mixture_loglik(H, g)
        tr_full, _ = prior.mixture_loglik(Xm[~np.isnan(Xm).any(1)], g)  # the complete rows
        report.append((K, tr_full, ll_full, ll_max, g['iterations']))
        # the data are mirror-symmetric, so a converged single Gaussian's mean is too
        sym = f', mean vs its mirror image {np.abs(g["means"][0] - prior.mirror_pose(g["means"][0])).max():.1e}'
        print(f'K={K}: train {tr_full:.2f}, held-out {ll_full:.2f} (max-mixture {ll_max:.2f}) nats/frame, '
              f'{g["iterations"]} EM iterations' + (sym if K == 1 else ''), flush=True)
        if (a.k == 0 and (best is None or ll_max > best[1])) or a.k == K:
            best = (g, ll_max, K)
    g, _, K = best
    print(f'shipping K={K}')
    np.savez(os.path.join(out_data, 'cmu_prior.npz'), means=g['means'], covars=g['covars'],
             weights=g['weights'])
    emit.write_prior_source(os.path.join(out_src, 'learned_prior_data.cpp'), g)



if __name__ == '__main__':
    main()
