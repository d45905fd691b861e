#!/usr/bin/python3
"""Independent numpy implementation of smplx's LBS (smplx/lbs.py), used to check
mvfit's forward() and Kinematics.

Usage: lbs_reference.py <dir> <name> [<name> ...]
Reads <dir>/<name>.npz (an SMPL-format model) and <dir>/<name>_results.npz
(betas, pose, trans and the library's vertices / joints / Kinematics outputs),
recomputes everything the way smplx does (including batch_rodrigues' 1e-8) and
fails if any vertex or joint differs by more than 1e-5 m. Imports no project code.
"""
import sys

import numpy as np

TOL = 1e-5
# Without smplx's epsilon (exact Rodrigues, as mvfit computes it) the two must
# agree to rounding; this tighter check shows the 1e-5 margin hides no error.
TOL_EXACT = 1e-9


def batch_rodrigues(rot_vecs, epsilon=1e-8):
    # smplx: angle = |r + 1e-8|, rot_dir = r / angle, R = I + sin K + (1 - cos) K^2
    angle = np.linalg.norm(rot_vecs + epsilon, axis=1, keepdims=True)
    if epsilon == 0.0:  # exact map; a zero vector is the identity
        angle = np.where(angle == 0.0, 1.0, angle)
    rot_dir = rot_vecs / angle
    cos = np.cos(angle)[:, :, None]
    sin = np.sin(angle)[:, :, None]
    rx, ry, rz = rot_dir[:, 0], rot_dir[:, 1], rot_dir[:, 2]
    zeros = np.zeros_like(rx)
    K = np.stack([zeros, -rz, ry, rz, zeros, -rx, -ry, rx, zeros], axis=1).reshape(-1, 3, 3)
    ident = np.eye(3)[None]
    return ident + sin * K + (1 - cos) * np.matmul(K, K)


def transform_mat(R, t):
    T = np.zeros((R.shape[0], 4, 4))
    T[:, :3, :3] = R
    T[:, :3, 3] = t[:, :, 0]
    T[:, 3, 3] = 1.0
    return T


def batch_rigid_transform(rot_mats, joints, parents):
    joints = joints[:, :, None]  # J x 3 x 1 (one body)
    rel_joints = joints.copy()
    rel_joints[1:] -= joints[parents[1:]]
    transforms_mat = transform_mat(rot_mats, rel_joints)
    chain = [transforms_mat[0]]
    for i in range(1, parents.shape[0]):
        chain.append(chain[parents[i]] @ transforms_mat[i])
    transforms = np.stack(chain, axis=0)
    posed_joints = transforms[:, :3, 3]
    joints_homogen = np.concatenate([joints, np.zeros((joints.shape[0], 1, 1))], axis=1)
    tj = transforms @ joints_homogen  # J x 4 x 1
    rel_transforms = transforms.copy()
    rel_transforms[:, :, 3] -= tj[:, :, 0]
    return posed_joints, rel_transforms


def lbs(betas, pose, model, epsilon=1e-8):
    v_template, shapedirs, posedirs, J_regressor, parents, weights = model
    v_shaped = v_template + np.einsum('l,mkl->mk', betas, shapedirs)
    J = J_regressor @ v_shaped
    rot_mats = batch_rodrigues(pose.reshape(-1, 3), epsilon)
    pose_feature = (rot_mats[1:] - np.eye(3)).reshape(-1)
    v_posed = v_shaped + (pose_feature @ posedirs).reshape(-1, 3)
    J_transformed, A = batch_rigid_transform(rot_mats, J, parents)
    T = (weights @ A.reshape(A.shape[0], 16)).reshape(-1, 4, 4)
    v_homo = np.concatenate([v_posed, np.ones((v_posed.shape[0], 1))], axis=1)
    verts = np.einsum('vij,vj->vi', T, v_homo)[:, :3]
    return verts, J_transformed


def load_model(path):
    d = np.load(path)
    v_template = d['v_template'].astype(np.float64)
    shapedirs = d['shapedirs'].astype(np.float64)
    num_pose_basis = d['posedirs'].shape[-1]
    posedirs = np.reshape(d['posedirs'].astype(np.float64), [-1, num_pose_basis]).T
    J_regressor = d['J_regressor'].astype(np.float64)
    parents = d['kintree_table'][0].astype(np.int64)
    parents[0] = -1
    weights = d['weights'].astype(np.float64)
    for i in range(1, parents.shape[0]):
        assert parents[i] < i, 'smplx needs parents[i] < i'
    return v_template, shapedirs, posedirs, J_regressor, parents, weights


def check(directory, name):
    model = load_model(f'{directory}/{name}.npz')
    res = np.load(f'{directory}/{name}_results.npz')
    trans = res['trans']
    worst = {'vertices': 0.0, 'joints': 0.0, 'kin_joints': 0.0, 'kin_points': 0.0}
    worst_exact = 0.0
    ids = res['kin_ids'].astype(np.int64)
    for s in range(res['betas'].shape[0]):
        verts, joints = lbs(res['betas'][s], res['pose'][s], model)
        verts = verts + trans[s]
        joints = joints + trans[s]
        worst['vertices'] = max(worst['vertices'], np.abs(verts - res['vertices'][s]).max())
        worst['joints'] = max(worst['joints'], np.abs(joints - res['joints'][s]).max())
        worst['kin_joints'] = max(worst['kin_joints'], np.abs(joints - res['kin_joints'][s]).max())
        worst['kin_points'] = max(worst['kin_points'],
                                  np.abs(verts[ids] - res['kin_points'][s]).max())
        ve, je = lbs(res['betas'][s], res['pose'][s], model, 0.0)
        worst_exact = max(worst_exact, np.abs(ve + trans[s] - res['vertices'][s]).max(),
                          np.abs(je + trans[s] - res['joints'][s]).max())
    ok = all(np.isfinite(v) and v <= TOL for v in worst.values())
    ok = ok and np.isfinite(worst_exact) and worst_exact <= TOL_EXACT
    summary = ', '.join(f'{k} {v:.2e} m' for k, v in worst.items())
    print(f'{name}: {model[0].shape[0]} vertices, max |mvfit - numpy|: {summary}; '
          f'without smplx\'s 1e-8: {worst_exact:.2e} m '
          f'-> {"OK" if ok else "FAIL"} (tolerances {TOL:g} m, {TOL_EXACT:g} m)')
    return ok


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    results = [check(argv[1], name) for name in argv[2:]]
    return 0 if all(results) else 1


if __name__ == '__main__':
    sys.exit(main(sys.argv))
