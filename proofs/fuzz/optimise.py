"""A cross-entropy optimiser over world parameters: robustness-guided falsification.

Falsifiers of cyber-physical systems (S-TaLiRo, VerifAI) treat a scenario as a point in a box of
parameters and minimise the robustness of the run over that box: a failure is a point of
robustness at most 0. The cross-entropy method keeps a Gaussian over the box, draws a population,
refits the Gaussian to its best (elite) fraction and repeats, so the draws concentrate where the
robustness is low. numpy only; the first population is uniform over the box, so the method never
does worse than uniform random search until its first refit.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from nav_impl.geometry import Array


@dataclass(frozen=True)
class Box:
    """The parameter space: named parameters, each in [low, high]."""

    names: tuple[str, ...]
    low: tuple[float, ...]
    high: tuple[float, ...]

    def __post_init__(self) -> None:
        assert len(self.names) == len(self.low) == len(self.high), self
        assert all(lo < hi for lo, hi in zip(self.low, self.high)), self

    def uniform(self, rng: np.random.Generator, n: int) -> Array:
        """``n`` points drawn uniformly from the box."""
        return rng.uniform(self.low, self.high, (n, len(self.names)))


@dataclass(frozen=True)
class Search:
    """How a search went: evaluations until the first failure (None: none within the budget), the
    least robustness seen and where."""

    first_failure: int | None
    evaluations: int
    best_robustness: float
    best_point: tuple[float, ...]


def uniform_search(robustness: Callable[[Array], float], box: Box, rng: np.random.Generator, budget: int) -> Search:
    """Uniform random search: ``budget`` independent points, stopping at the first failure."""
    best, where = np.inf, box.uniform(rng, 1)[0]
    for k, x in enumerate(box.uniform(rng, budget), start=1):
        r = robustness(x)
        if r < best:
            best, where = r, x
        if r <= 0.0:
            return Search(k, k, r, tuple(map(float, x)))
    return Search(None, budget, float(best), tuple(map(float, where)))


def cross_entropy(
    robustness: Callable[[Array], float],
    box: Box,
    rng: np.random.Generator,
    budget: int,
    *,
    population: int = 6,
    elite: float = 0.34,
    smoothing: float = 0.7,
    min_std: float = 0.02,
    patience: int = 4,
) -> Search:
    """Minimise ``robustness`` over ``box`` with the cross-entropy method, stopping at the first
    point of robustness <= 0 or after ``budget`` evaluations. ``smoothing`` blends each refit
    with the previous Gaussian; ``min_std`` (a fraction of each side) keeps it from collapsing.
    The elite is drawn from the current population and the best points of the current start, so
    a good point is never forgotten. After ``patience`` generations without a better point the
    Gaussian has settled in a basin without a failure, and the search restarts from a uniform
    population (as restarted CMA-ES does), keeping nothing of the old basin."""
    low, high = np.array(box.low), np.array(box.high)
    span = high - low
    n_elite = max(2, int(round(elite * population)))
    best, where, k = np.inf, (low + high) / 2, 0
    fresh = True
    while k < budget:
        if fresh:
            mean, std = (low + high) / 2, span / 2
            kept_x, kept_r = np.empty((0, len(span))), np.empty(0)
            start_best, stale = np.inf, 0
        n = min(population, budget - k)
        xs = box.uniform(rng, n) if fresh else np.clip(rng.normal(mean, std, (n, len(span))), low, high)
        fresh = False
        scores = np.empty(n)
        for i, x in enumerate(xs):
            k += 1
            scores[i] = robustness(x)
            if scores[i] < best:
                best, where = float(scores[i]), x
            if scores[i] <= 0.0:
                return Search(k, k, float(scores[i]), tuple(map(float, x)))
        pool_x, pool_r = np.vstack([kept_x, xs]), np.concatenate([kept_r, scores])
        order = np.argsort(pool_r, kind="stable")[:n_elite]
        kept_x, kept_r = pool_x[order], pool_r[order]
        mean = smoothing * kept_x.mean(axis=0) + (1 - smoothing) * mean
        std = np.maximum(smoothing * kept_x.std(axis=0) + (1 - smoothing) * std, min_std * span)
        if kept_r[0] < start_best:
            start_best, stale = float(kept_r[0]), 0
        else:
            stale += 1
            fresh = stale >= patience
    return Search(None, k, float(best), tuple(map(float, where)))


def cma_es(
    robustness: Callable[[Array], float],
    box: Box,
    rng: np.random.Generator,
    budget: int,
    *,
    population: int = 0,
    sigma: float = 0.2,
    patience: int = 6,
    min_sigma: float = 1e-3,
) -> Search:
    """Minimise ``robustness`` over ``box`` with CMA-ES (covariance matrix adaptation), stopping at
    the first point of robustness <= 0 or after ``budget`` evaluations. The box is scaled to the
    unit cube; each start draws its first population uniformly, puts the mean at the best of it and
    adapts a full covariance from there (so a correlation between parameters, such as an obstacle's
    offset and the route's heading, is learnt), with cumulative step-size control. Draws outside
    the cube are reflected into it. After ``patience`` generations without a better point, or once
    the step has shrunk below ``min_sigma``, the search restarts uniformly (restarted CMA-ES)."""
    low, high = np.array(box.low), np.array(box.high)
    span = high - low
    n = len(span)
    lam = population or 4 + int(3 * np.log(n))
    mu = lam // 2
    w = np.log(mu + 0.5) - np.log(np.arange(1, mu + 1))
    w /= w.sum()
    mu_eff = 1.0 / float(np.sum(w**2))
    c_sigma = (mu_eff + 2) / (n + mu_eff + 5)
    d_sigma = 1 + 2 * max(0.0, np.sqrt((mu_eff - 1) / (n + 1)) - 1) + c_sigma
    c_c = (4 + mu_eff / n) / (n + 4 + 2 * mu_eff / n)
    c_1 = 2 / ((n + 1.3) ** 2 + mu_eff)
    c_mu = min(1 - c_1, 2 * (mu_eff - 2 + 1 / mu_eff) / ((n + 2) ** 2 + mu_eff))
    chi_n = np.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n))
    best, where, k = np.inf, (low + high) / 2, 0

    def evaluate(zs: Array) -> Array | Search:
        nonlocal best, where, k
        scores = np.empty(len(zs))
        for i, z in enumerate(zs):
            x = low + z * span
            k += 1
            scores[i] = robustness(x)
            if scores[i] < best:
                best, where = float(scores[i]), x
            if scores[i] <= 0.0:
                return Search(k, k, float(scores[i]), tuple(map(float, x)))
        return scores

    while k < budget:
        zs = rng.uniform(0.0, 1.0, (min(lam, budget - k), n))
        scores = evaluate(zs)
        if isinstance(scores, Search):
            return scores
        mean = zs[int(np.argmin(scores))].copy()
        step, cov = sigma, np.eye(n)
        p_sigma, p_c = np.zeros(n), np.zeros(n)
        start_best, stale, gen = float(np.min(scores)), 0, 0
        while k < budget and stale < patience and step >= min_sigma:
            gen += 1
            vals, vecs = np.linalg.eigh(cov)
            scale = np.sqrt(np.maximum(vals, 1e-20))
            ys = (rng.standard_normal((min(lam, budget - k), n)) * scale) @ vecs.T
            zs = mean + step * ys
            zs = np.abs(zs)  # reflect at 0 and 1 (once: a step is far below the cube's side)
            zs = np.where(zs > 1.0, 2.0 - zs, zs).clip(0.0, 1.0)
            scores = evaluate(zs)
            if isinstance(scores, Search):
                return scores
            order = np.argsort(scores, kind="stable")[:mu]
            ys = (zs[order] - mean) / step
            y_w = w[: len(order)] @ ys / w[: len(order)].sum()
            mean = mean + step * y_w
            inv_sqrt = vecs @ np.diag(1.0 / scale) @ vecs.T
            p_sigma = (1 - c_sigma) * p_sigma + np.sqrt(c_sigma * (2 - c_sigma) * mu_eff) * inv_sqrt @ y_w
            step *= float(np.exp((c_sigma / d_sigma) * (np.linalg.norm(p_sigma) / chi_n - 1)))
            h_sigma = float(np.linalg.norm(p_sigma) / np.sqrt(1 - (1 - c_sigma) ** (2 * gen)) < (1.4 + 2 / (n + 1)) * chi_n)
            p_c = (1 - c_c) * p_c + h_sigma * np.sqrt(c_c * (2 - c_c) * mu_eff) * y_w
            rank_mu = (ys.T * w[: len(order)]) @ ys
            cov = (1 - c_1 - c_mu) * cov + c_1 * (np.outer(p_c, p_c) + (1 - h_sigma) * c_c * (2 - c_c) * cov) + c_mu * rank_mu
            cov = (cov + cov.T) / 2
            if float(np.min(scores)) < start_best:
                start_best, stale = float(np.min(scores)), 0
            else:
                stale += 1
    return Search(None, k, float(best), tuple(map(float, where)))


__all__ = ["Box", "Search", "cma_es", "cross_entropy", "uniform_search"]
