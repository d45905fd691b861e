"""Joint regressor: each joint as a convex combination of a ring of vertices
around it, reproducing the rig's joint on the mean body exactly.

Why not follow the rig's joints through the whole shape space: the rig places a
joint at the centroid of a joint cube that the macro targets move, and the
height targets move some cubes inconsistently with the skin (the knee cube sits
36 % of the way from hip to ankle at the height slider's minimum and 57 % at its
maximum, the skin's knee at 49-50 % throughout; see tools/makehuman/README.md).
A ring regressor, like SMPL's, keeps each joint where it is relative to the
surrounding skin for every shape. Among the convex combinations that hit the
mean body's joint it takes the one closest to smooth Gaussian weights on the
distance to the joint.
"""
import numpy as np


def joint_shape_model(joints, coef):
    """joints (S, 24, 3), coef (S, K) -> mean (24, 3), dirs (24, 3, K), rms residual (24,):
    the rig's joints as a linear function of the shape coefficients (a diagnostic)."""
    s = len(coef)
    A = np.hstack([np.ones((s, 1)), coef])
    Y = joints.reshape(s, -1)
    sol, *_ = np.linalg.lstsq(A, Y, rcond=None)
    res = Y - A @ sol
    rms = np.sqrt((res.reshape(s, 24, 3) ** 2).sum(2).mean(0))
    return sol[0].reshape(24, 3), sol[1:].T.reshape(24, 3, -1), rms


def solve_row(vbar, joint, candidates, sigma):
    """vbar (N, 3) mean body, joint (3,), candidates: vertex ids around it.
    Returns the weights over the candidates (non-negative, sum 1, reproducing the
    joint exactly): the closest to Gaussian weights r0 under the constraints
    [V^T; 1^T] r = [joint; 1]; weights that come out negative are fixed at zero
    and the rest solved again until none is negative."""
    V = vbar[candidates]
    r0 = np.exp(-0.5 * (np.linalg.norm(V - joint, axis=1) / sigma) ** 2)
    r0 /= r0.sum()
    A = np.vstack([V.T, np.ones((1, len(candidates)))])
    b = np.concatenate([joint, [1.0]])
    free = np.ones(len(candidates), dtype=bool)
    while True:
        Af = A[:, free]
        r = np.zeros_like(r0)
        r[free] = r0[free] + Af.T @ np.linalg.solve(Af @ Af.T, b - Af @ r0[free])
        if r.min() >= 0:
            return r
        free &= r > 0
        if free.sum() < 4:
            raise ValueError("regressor: the joint is outside its ring of vertices")
