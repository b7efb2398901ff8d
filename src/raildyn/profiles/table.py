"""Fast evaluation of a profile function from a table of its exact values and derivatives.

The contact search evaluates r(y_w) and b(y_r) millions of times. :class:`HermiteTable` stores the
exact (f, f', f'') of a function at nodes about ``step`` apart and joins them by quintic Hermite
polynomials (C2 inside a section; error of order step^6 f^(6)); :meth:`HermiteTable.slope` gives
f' alone, for the inner loop of DIFF, which needs nothing else.

The nodes are laid out section by section: no cell straddles a join of the profile's sections,
and the node on a join takes the one-sided values of the section it closes or opens, so jumps of
f' or f'' at joins are kept exactly as the sections have them. These values are taken 10 nm inside
the section and carried to the join by a second-order Taylor step (error 5e-17 m^2 f'''): the
profiles' sections do not meet exactly (UIC60's arcs leave 84 nm steps in w), so an exact
function that inverts a coordinate change (the rail's b(y_r)) is meaningless within a few nm
of a join. Runs of cells whose polynomial misses f' (below) are laid out again as sections of
cells 8 times narrower (the rail's gauge corner, where |b'| rises to 40, and its field-side
end). Cells where a polynomial still misses the exact function at the cell's quarter points by
more than 1e-12 m in f, 1e-9 (1 + |f'|) in f' or 1e-4 (1 + |f''|) in f'' -- where the profile
turns steeply, e.g. into a flank or to a vertical flange back -- are evaluated by the exact
function instead, so speed is not bought with accuracy.
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

#: [m] how far inside a section the values of its end nodes are evaluated (then Taylor-carried to
#: the join), so that they are that section's one-sided values even where the caller's change of
#: coordinates is ill-defined next to the join
_ONE_SIDED = 1e-8
#: how many times smaller the cells of a steep turn are
_REFINE = 8
_EXPONENTS = np.arange(6)
#: [m] the accuracy of :meth:`HermiteTable.value`
_VALUE_TOLERANCE = 1e-9

ExactFunction = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]


class HermiteTable:
    """(f, f', f'') of ``exact`` on [joins[0], joins[-1]] [m], cells of width <= ``step`` [m]
    that never straddle one of the inner ``joins``."""

    def __init__(self, exact: ExactFunction, joins: Sequence[float], step: float = 5.0e-6):
        joins = np.asarray(joins, dtype=float)
        self.exact = exact
        self.lo, self.hi = joins[0], joins[-1]
        self._build(joins, np.full(joins.size - 1, step), np.ones(joins.size, dtype=bool))
        # runs of cells whose f' misses (steep turns) become sections of cells _REFINE times smaller
        edges, steps, true_join = [joins[0]], [], [True]
        for k in range(joins.size - 1):
            first = self._section_offset[k]
            missed = self._exact_slope_cells[first:first + self._section_cells[k]]
            runs = [0, *np.nonzero(missed[1:] != missed[:-1])[0] + 1, missed.size]
            for i0, i1 in zip(runs[:-1], runs[1:]):
                edges.append(joins[k + 1] if i1 == missed.size else joins[k] + i1 * self._section_step[k])
                steps.append(step / _REFINE if missed[i0] else step)
                true_join.append(i1 == missed.size)
        if len(edges) > joins.size:
            self._build(np.asarray(edges), np.asarray(steps), np.asarray(true_join))

    def _build(self, joins: np.ndarray, steps: np.ndarray, true_join: np.ndarray) -> None:
        """Lay out sections [joins[k], joins[k+1]] of cells at most steps[k] [m] wide; nodes on a
        ``true_join`` take the one-sided values of their own section."""
        exact = self.exact
        self._inner_joins = joins[1:-1]
        counts = np.maximum(np.ceil(np.diff(joins) / steps * (1 - 1e-12)).astype(int), 1)
        self._section_start = joins[:-1]
        self._section_step = np.diff(joins) / counts
        self._section_cells = counts
        self._section_offset = np.concatenate([[0], np.cumsum(counts)[:-1]])
        starts, ends, h = [], [], []
        for k, n in enumerate(counts):
            nodes = joins[k] + self._section_step[k] * np.arange(n + 1)
            starts.append(nodes[:-1])
            ends.append(nodes[1:])
            h.append(np.full(n, self._section_step[k]))
        a, b, h = np.concatenate(starts), np.concatenate(ends), np.concatenate(h)
        first = np.zeros(a.shape, dtype=bool)
        first[self._section_offset[true_join[:-1]]] = True
        last = np.zeros(a.shape, dtype=bool)
        last[(self._section_offset + counts - 1)[true_join[1:]]] = True
        p, m, c = _one_sided(exact, a, np.where(first, _ONE_SIDED, 0.0))
        p1, m1, c1 = _one_sided(exact, b, np.where(last, -_ONE_SIDED, 0.0))
        c0_, c1_, c2_ = p, h * m, 0.5 * h**2 * c
        P = p1 - (c0_ + c1_ + c2_)
        M = h * m1 - (c1_ + 2 * c2_)
        C = h**2 * c1 - 2 * c2_
        # f(s) = sum_k c_k s^k on s in [0, 1] matching (f, h f', h^2 f'') at both ends
        c = (c0_, c1_, c2_, 10 * P - 4 * M + 0.5 * C, -15 * P + 7 * M - C, 6 * P - 3 * M + 0.5 * C)
        # one column per cell: the coefficients of f, of f' (d/dx = d/ds / h) and of f'' in s
        slope = [k * c[k] / h for k in range(1, 6)]
        self._slope_columns = np.array(slope)
        curvature = [(k * (k - 1)) * c[k] / h**2 for k in range(2, 6)]
        zero = np.zeros_like(h)
        # [quantity, power of s, cell]: f = sum_k [0, k] s^k, f' = sum_k [1, k] s^k, f'' = sum_k [2, k] s^k
        self._powers = np.array([c, [*slope, zero], [*curvature, zero, zero]])
        self._section_last = counts - 1
        self._exact_cells = ~np.isfinite(self._powers.sum(axis=(0, 1)))
        self._exact_slope_cells = self._exact_cells.copy()
        self._exact_value_cells = self._exact_cells.copy()
        for fraction in (0.25, 0.5, 0.75):
            inner = a + fraction * h
            (f, df, ddf), truth = self(inner), exact(inner)
            slope_missed = np.abs(df - truth[1]) > 1e-9 * (1 + np.abs(truth[1]))
            self._exact_slope_cells |= slope_missed
            self._exact_value_cells |= ~(np.abs(f - truth[0]) <= _VALUE_TOLERANCE)
            self._exact_cells |= (np.abs(f - truth[0]) > 1e-12) | slope_missed | (
                np.abs(ddf - truth[2]) > 1e-4 * (1 + np.abs(truth[2])))

    @property
    def exact_share(self) -> float:
        """Fraction of cells evaluated by the exact function."""
        return float(np.mean(self._exact_cells))

    def _locate(self, x, flags):
        """Cell index, local coordinate s in [0, 1] (NaN outside) and the 'use exact' mask of ``flags``."""
        inside = (x >= self.lo) & (x <= self.hi)
        section = self._inner_joins.searchsorted(x, side="right")
        t = np.where(inside, x - self._section_start[section], np.nan) / self._section_step[section]
        local = np.minimum(np.where(inside, t, 0.0).astype(np.intp), self._section_last[section])
        cell = self._section_offset[section] + local
        return cell, t - local, flags[cell] & inside

    def slope(self, x) -> np.ndarray:
        """f'(x) alone, cheaper than the full evaluation (exact fallback only where f' itself
        would miss); NaN outside the table."""
        x = np.asarray(x, dtype=float)
        if x.ndim == 0:
            return self.slope(x[None])[0]
        cell, s, exact = self._locate(x, self._exact_slope_cells)
        d1, d2, d3, d4, d5 = self._slope_columns[:, cell]
        df = d1 + s * (d2 + s * (d3 + s * (d4 + s * d5)))
        if exact.any():
            df[exact] = self.exact(x[exact])[1]
        return df

    def value(self, x) -> np.ndarray:
        """f(x) alone to within _VALUE_TOLERANCE, for callers that sample f on a lattice: exact
        only where the polynomial misses even that (the steep turns' cells that miss 1e-12 m
        mostly miss by 0.1 nm); NaN outside the table."""
        x = np.asarray(x, dtype=float)
        cell, s, exact = self._locate(x, self._exact_value_cells)
        c0, c1, c2, c3, c4, c5 = self._powers[0][:, cell]
        f = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
        if exact.any():
            f[exact] = self.exact(x[exact])[0]
        return f

    def __call__(self, x) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(f, f', f'') at x [m]; NaN outside the table."""
        x = np.asarray(x, dtype=float)
        if x.ndim == 0:
            return tuple(value[0] for value in self(x[None]))
        cell, s, exact = self._locate(x, self._exact_cells)
        # the three polynomials at once (3 numpy calls, not 24: the online search evaluates few points)
        f, df, ddf = np.add.reduce(self._powers[:, :, cell] * s ** _EXPONENTS.reshape((6,) + (1,) * s.ndim), axis=1)
        if exact.any():
            for value, truth in zip((f, df, ddf), self.exact(x[exact])):
                value[exact] = truth
        return f, df, ddf

def _one_sided(exact: ExactFunction, x: np.ndarray, inside: np.ndarray):
    """(f, f', f'') at x from the exact values ``inside`` [m] away (second-order Taylor step back)."""
    f, df, ddf = exact(x + inside)
    return f - inside * (df - 0.5 * inside * ddf), df - inside * ddf, ddf
