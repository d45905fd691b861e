"""Pose statistics from retargeted mocap: the left/right mirror, a Gaussian mixture fitted
by EM (SMPLify's file form: means K x 69, covars K x 69 x 69, weights K) and box limits."""
import numpy as np

LR_PAIRS = [(1, 2), (4, 5), (7, 8), (10, 11), (13, 14), (16, 17), (18, 19), (20, 21), (22, 23)]


def mirror_pose(pose):
    """Mirror SMPL axis-angle poses (..., 72) or body poses (..., 69) through the x = 0 plane.

    Reflecting x -> -x maps a rotation with axis-angle (a, b, c) to (a, -b, -c), and the
    left joint's rotation becomes the right joint's."""
    pose = np.asarray(pose, dtype=float)
    body = pose.shape[-1] == 69
    full = np.concatenate([np.zeros(pose.shape[:-1] + (3,)), pose], -1) if body else pose.copy()
    out = full.reshape(full.shape[:-1] + (24, 3)).copy()
    for l, r in LR_PAIRS:
        out[..., [l, r], :] = out[..., [r, l], :]
    out[..., 1:] *= -1
    out = out.reshape(full.shape)
    return out[..., 3:] if body else out


def _logpdf_all(X, means, covars):
    """log N(x | mean_k, cov_k) for every row and component: (n, K)."""
    n, d = X.shape
    out = np.empty((n, len(means)))
    for k, (m, c) in enumerate(zip(means, covars)):
        L = np.linalg.cholesky(c)
        z = np.linalg.solve(L, (X - m).T)
        out[:, k] = -0.5 * np.sum(z * z, 0) - np.sum(np.log(np.diag(L))) - 0.5 * d * np.log(2 * np.pi)
    return out


def mixture_loglik(X, gmm):
    """Mean per-frame log-likelihood: (full mixture, max-mixture as the fitter uses it)."""
    lp = _logpdf_all(X, gmm['means'], gmm['covars']) + np.log(gmm['weights'])
    mx = lp.max(1)
    full = mx + np.log(np.exp(lp - mx[:, None]).sum(1))
    return float(full.mean()), float(mx.mean())


def _marginal_logpdf(X, means, covars, obs):
    """log N(x_obs | mean_obs, cov_obs) per row and component (the missing axes integrated out)."""
    return _logpdf_all(X[:, obs], means[:, obs], covars[:, obs][:, :, obs])


def fit_gmm(X, K, var_floor, iters=200, seed=0, tol=1e-6):
    """EM for a full-covariance mixture. var_floor (d,) is added to every covariance's
    diagonal (a prior on the per-axis spread: no axis gets stiffer than that).

    Rows may have NaN on one common set of axes (a source that does not reproduce some
    joints): EM with missing values, i.e. for those rows the E-step also takes the missing
    axes' conditional mean and covariance given the observed ones under each component.
    EM then converges slowly in the missing axes (and the floor makes the likelihood not
    quite monotone), so it stops when no mean or covariance entry moves by more than tol
    (at most 10 iters iterations) instead of on the likelihood's relative change."""
    rng = np.random.default_rng(seed)
    X = np.asarray(X, dtype=float)
    n, d = X.shape
    nan = np.isnan(X)
    part = nan.any(1)
    miss = nan[part].any(0) if part.any() else np.zeros(d, bool)
    if part.any() and not (nan[part] == miss).all():
        raise ValueError('fit_gmm: the rows with NaN must miss the same axes')
    obs = ~miss
    full, P = X[~part], X[part]
    # k-means++ style seeding on the complete rows, then EM.
    means = [full[rng.integers(len(full))]]
    for _ in range(1, K):
        d2 = np.min([np.sum((full - m) ** 2, 1) for m in means], 0)
        means.append(full[rng.choice(len(full), p=d2 / d2.sum())])
    means = np.array(means)
    covars = np.array([np.cov(full.T) + np.diag(var_floor)] * K)
    weights = np.full(K, 1.0 / K)
    prev = -np.inf
    for it in range(iters if not len(P) else 10 * iters):
        lp = np.empty((n, K))
        lp[~part] = _logpdf_all(full, means, covars)
        if len(P):
            lp[part] = _marginal_logpdf(P, means, covars, obs)
        lp += np.log(weights)
        mx = lp.max(1, keepdims=True)
        ll = float((mx[:, 0] + np.log(np.exp(lp - mx).sum(1))).mean())
        resp = np.exp(lp - mx)
        resp /= resp.sum(1, keepdims=True)
        nk = resp.sum(0) + 1e-10
        weights = nk / n
        new_means, new_covars = np.empty_like(means), np.empty_like(covars)
        for k in range(K):
            Xk, extra = X.copy(), np.zeros((d, d))
            if len(P):
                # conditional mean of the missing axes, and their conditional covariance
                S = covars[k]
                gain = np.linalg.solve(S[np.ix_(obs, obs)], S[np.ix_(obs, miss)]).T
                Xk[np.ix_(part, miss)] = means[k][miss] + (P[:, obs] - means[k][obs]) @ gain.T
                cond = S[np.ix_(miss, miss)] - gain @ S[np.ix_(obs, miss)]
                extra[np.ix_(miss, miss)] = resp[part, k].sum() * cond
            new_means[k] = resp[:, k] @ Xk / nk[k]
            D = Xk - new_means[k]
            c = ((resp[:, k, None] * D).T @ D + extra) / nk[k] + np.diag(var_floor)
            new_covars[k] = 0.5 * (c + c.T)
        moved = max(np.abs(new_means - means).max(), np.abs(new_covars - covars).max())
        means, covars = new_means, new_covars
        if (ll - prev < tol * abs(ll)) if not len(P) else moved < tol:
            break
        prev = ll
    return {'means': means, 'covars': covars, 'weights': weights, 'iterations': it + 1}


def derive_limits(X, q, margin_rel, margin_abs, hinge_one_way):
    """Per-component box from the data's q to 1 - q quantile range (q > 0 leaves out capture
    glitches: CMU takes have frames with flipped feet or swapped markers) widened by
    max(margin_abs, margin_rel * range).

    hinge_one_way: {index: (lo, hi)} bounds that anatomy fixes on one side (a knee does not
    bend forward): a given number replaces the data-derived side, None keeps it."""
    lo, hi = np.nanquantile(X, q, axis=0), np.nanquantile(X, 1 - q, axis=0)  # NaN: not observed
    m = np.maximum(margin_abs, margin_rel * (hi - lo))
    lo, hi = lo - m, hi + m
    for i, (a, b) in hinge_one_way.items():
        if a is not None:
            lo[i] = a
        if b is not None:
            hi[i] = b
    return lo, hi
