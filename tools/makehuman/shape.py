"""Linear shape space: principal components of the sampled bodies.

shapedirs[:, :, k] = sqrt(lambda_k) e_k, so beta_k ~ N(0, 1) reproduces the
population's spread along e_k and one unit of beta_k is one standard deviation.
"""
import numpy as np


def pca(X, k):
    """X: (S, D) samples. Returns (mean (D,), dirs (D, k) scaled by the standard
    deviation, coefficients (S, k) in standard deviations, variances (all))."""
    mean = X.mean(0)
    Xc = X - mean
    s = len(X)
    gram = Xc @ Xc.T / (s - 1)               # (S, S): cheaper than the D x D covariance
    lam, U = np.linalg.eigh(gram)
    order = np.argsort(lam)[::-1]
    lam, U = np.clip(lam[order], 0.0, None), U[:, order]
    sd = np.sqrt(lam[:k])
    E = (Xc.T @ U[:, :k]) / (np.sqrt(s - 1) * sd)   # unit principal directions (D, k)
    coef = Xc @ E / sd
    return mean, E * sd, coef, lam


def orient(dirs, coef, score):
    """Flips each component so that score (S,) grows with its coefficient: the
    signs are then fixed by meaning (e.g. + = taller), not by the eigen solver."""
    for k in range(dirs.shape[1]):
        if np.dot(coef[:, k] - coef[:, k].mean(), score - score.mean()) < 0:
            dirs[:, k] *= -1
            coef[:, k] *= -1
    return dirs, coef
