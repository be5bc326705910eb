"""Node linear models: ridge least squares with greedy attribute elimination (M5 style)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class LinearFit:
    """A linear model over all features (zeros where unused) and its training error."""

    coef: np.ndarray
    intercept: float
    n_params: int  # used coefficients + intercept
    abs_error: float  # sum of absolute training residuals

    @property
    def used(self) -> np.ndarray:
        return self.coef != 0.0


def adjusted_error(abs_error: np.ndarray | float, n: int, n_params: np.ndarray | int, penalty: float) -> np.ndarray:
    """M5's error estimate (n + penalty*v) / (n - v) * MAE; infinite when n <= v."""
    v = np.asarray(n_params, dtype=np.float64)
    estimate = (n + penalty * v) / np.maximum(n - v, 1e-300) * (np.asarray(abs_error, dtype=np.float64) / max(n, 1))
    return np.where(n > v, estimate, np.inf)


def fit_linear(
    X: np.ndarray,
    y: np.ndarray,
    candidates: np.ndarray,
    *,
    ridge_alpha: float,
    eliminate: bool,
    penalty: float,
) -> LinearFit:
    """Fit y ~ X[:, candidates] on standardised columns with ridge ``alpha * n``.

    With ``eliminate``, drop attributes greedily (one at a time, the one whose removal
    lowers the M5 adjusted error most) while the adjusted error does not increase.
    Columns constant within the node are never used.
    """
    n, p = X.shape
    y_mean = float(y.mean())
    yc = y - y_mean
    cols = np.flatnonzero(candidates)
    if cols.size and n > 1:
        sub = X[:, cols]
        mu, sigma = sub.mean(axis=0), sub.std(axis=0)
        varies = sigma > 1e-12 * np.maximum(np.abs(mu), 1.0)
        cols, mu, sigma = cols[varies], mu[varies], sigma[varies]
        Z = (sub[:, varies] - mu) / sigma
    if not cols.size or n <= 1:
        return LinearFit(np.zeros(p), y_mean, 1, float(np.abs(yc).sum()))

    k = cols.size
    gram = Z.T @ Z + ridge_alpha * n * np.eye(k)
    zty = Z.T @ yc

    def solve(subsets: np.ndarray) -> np.ndarray:
        """Coefficients (len(subsets), k) of the ridge fits on each row's column subset."""
        betas = np.zeros((subsets.shape[0], k))
        if subsets.shape[1]:
            A = gram[subsets[:, :, None], subsets[:, None, :]]
            b = zty[subsets][:, :, None]
            betas[np.arange(subsets.shape[0])[:, None], subsets] = np.linalg.solve(A, b)[:, :, 0]
        return betas

    keep = np.arange(k)
    beta = solve(keep[None, :])[0]
    abs_err = float(np.abs(yc - Z @ beta).sum())
    err = float(adjusted_error(abs_err, n, k + 1, penalty))
    while eliminate and keep.size:
        drops = np.broadcast_to(keep, (keep.size, keep.size))[~np.eye(keep.size, dtype=bool)]
        drops = drops.reshape(keep.size, keep.size - 1)  # row j: keep without its j-th entry
        betas = solve(drops)
        abs_errs = np.abs(yc[:, None] - Z @ betas.T).sum(axis=0)
        errs = adjusted_error(abs_errs, n, keep.size, penalty)
        best = int(np.argmin(errs))
        if not errs[best] <= err:
            break
        keep, beta, abs_err, err = drops[best], betas[best], float(abs_errs[best]), float(errs[best])

    coef = np.zeros(p)
    coef[cols] = beta / sigma
    intercept = y_mean - float(mu @ (beta / sigma))
    return LinearFit(coef, intercept, int(keep.size) + 1, abs_err)
