"""Blockwise float32 Θ over the analysis grid, the hot loop of the S0 searches, and Θ's settled local minima.

Pure numpy; conventions and the formula as in :mod:`vrz_cli.graph.cost`.
:class:`DistanceBlocks` evaluates the posture distance D on windows of the
grid (one matrix product per weighted joint, one arccos pass) and Θ from its
three shifted views, for a block and its mirror at once; the root term
bounds it from below, so joint terms are skipped where Θ cannot get below θ.
:func:`settled_minima_in` finds the local minima of a Θ block below θ and
settles each on its best clean pair. :func:`transition_cost_matrix` is the
whole matrix, for small libraries.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache

import numpy as np

from vrz_cli.errors import UsageError
from vrz_cli.graph.clip import Clip
from vrz_cli.graph.cost import DEFAULT_BLEND_WINDOW, SAMPLE_WEIGHTS, AnalysisGrid, analysis_grid

__all__ = [
    "DistanceBlocks",
    "block_ranges",
    "fast_arccos",
    "settled_minima_in",
    "transition_cost_matrix",
]


_CHORD_SLACK = 3e-3
"""Added to the limit in the chord bound's test: float32 rounding of x near 1 can overstate each chord by up to
7·10⁻⁴ rad (Σ_k 2 w_k √2 of them at most 2·10⁻³ of Θ), and the bound's and Θ's float32 sums round differently."""

_ACOS_COEFFICIENTS = tuple(np.float32(value) for value in (
    -0.0012624911, 0.0066700901, -0.0170881256, 0.0308918810, -0.0501743046, 0.0889789874, -0.2145988016, 1.5707963050))
"""Abramowitz and Stegun 4.4.46, highest power first: acos(x) = √(1 − x)·Σ a_i x^i on [0, 1], |error| ≤ 2·10⁻⁸."""


def fast_arccos(values: np.ndarray, root: np.ndarray, polynomial: np.ndarray) -> np.ndarray:
    """``acos`` of float32 ``values`` in [0, 1], in place, by a polynomial (within 3·10⁻⁷ rad of np.arccos).

    numpy's float32 arccos is a scalar libm call per element (15–40 ns on
    the development machine); the polynomial is ten vectorised passes.
    ``root`` and ``polynomial`` are scratch arrays of ``values``' shape.
    Returns ``values``. (Both callers clamp at 1 first, so ``1 − values`` is never negative: no clamp here.)
    """
    np.subtract(np.float32(1.0), values, out=root)
    np.sqrt(root, out=root)
    coefficients = _ACOS_COEFFICIENTS
    np.multiply(values, coefficients[0], out=polynomial)
    for coefficient in coefficients[1:-1]:
        polynomial += coefficient
        polynomial *= values
    polynomial += coefficients[-1]
    return np.multiply(polynomial, root, out=values)


class DistanceBlocks:
    """Blockwise float32 posture distances and Θ, the hot loop of the complete search.

    One block of D is ``velocity + Σ_k 2 w_k acos|Q_k Q_kᵀ|`` over a window of
    samples: K small matrix products (one per weighted joint) feeding one
    arccos pass and one weighted sum, all in cache-sized buffers. Because D is
    symmetric, one window serves Θ of block (I, J) and of block (J, I).

    With a ``limit``, the velocity term comes first: it alone is a lower
    bound of D, so Θ from it alone bounds Θ from below, and the joint terms
    are only computed over the part of the window (a bounding box) that
    some Θ below the limit needs. Everything else is +inf. (Clips are laid
    out on the grid by speed, so slow and fast motion fall into different
    blocks and those boxes are small or empty.)

    With the thesis metric each of Θ's three samples has its own root term
    (:attr:`AnalysisGrid.root_tables`): three root windows instead of one,
    whose weighted sum is both the lower bound and Θ's root part.

    ``fast_acos`` replaces np.arccos (most of the engine's time) by
    :func:`fast_arccos`: Θ moves by under 10⁻⁶, so a local minimum can flip
    only where two neighbours tie that closely (the candidate search of
    :mod:`vrz_cli.graph.candidates` uses it; the exact search does not).

    ``chord_bound`` (vrz metric, with a ``limit``; the candidate search)
    prunes per sample pair before any arccos: the chord ``√(2(1 − x))`` of
    each joint's angle is at most the angle ``acos x`` (and within 1 % of it
    below 0.5 rad), so ``velocity + Σ_k 2 w_k √2·√(1 − x_k)`` bounds D from
    below and, through Θ's three shifted views, bounds Θ. Only the D samples
    that some Θ with a bound below the limit reads get their arccos (about a
    quarter of the window in the tiles bandai1's candidate search keeps); the
    rest stay +inf. Every Θ below the limit comes out as without the bound (to
    float32 summation order), so the local minima below the limit are the same.
    """

    def __init__(self, grid: AnalysisGrid, block: int, halo: int = 1, *, fast_acos: bool = False,
                 chord_bound: bool = False):
        self.grid = grid
        self.fast_acos = bool(fast_acos)
        self.chord_bound = bool(chord_bound)
        self.block = int(block)
        self.halo = int(halo)
        self.margin = 2 * grid.half + int(halo)
        self.left, self.right, self.velocities, self.squared, self.weights, self.needs_abs = grid.float32_tables
        self.roots, self.root_squared = grid.root_tables
        self.abs_joints = np.flatnonzero(self.needs_abs)
        window = self.block + 2 * self.margin
        self.product_buffer = np.empty(len(self.weights) * window * window, dtype=np.float32)
        self.sum_buffer = np.empty(window * window, dtype=np.float32)
        self.acos_buffers = tuple(np.empty(window * window, dtype=np.float32) for _ in range(2 if self.fast_acos else 0))
        self.window = np.empty((window, window), dtype=np.float32)
        self.velocity_window = np.empty((window, window), dtype=np.float32)
        self.root_windows = tuple(np.empty((window, window), dtype=np.float32) for _ in range(self.roots.shape[0])) \
            if self.roots.shape[0] > 1 else ()
        # Per-joint chords: the bound's buffer.
        self.chord_buffer = np.empty(len(self.weights) * window * window, dtype=np.float32) \
            if self.chord_bound and not self.root_windows else None
        self.chord_weights = (self.weights * np.float32(math.sqrt(2.0))).astype(np.float32)

    def _velocity(self, r0: int, r1: int, c0: int, c1: int, out: np.ndarray, sample: int = 0) -> None:
        """Root-term distances of rows [r0, r1) against columns [c0, c1) for Θ sample ``sample``, into ``out``."""
        roots, squared = self.roots[sample], self.root_squared[sample]
        velocity = roots[r0:r1] @ roots[c0:c1].T
        velocity *= -2.0
        velocity += squared[r0:r1, None]
        velocity += squared[None, c0:c1]
        np.maximum(velocity, 0.0, out=velocity)
        np.sqrt(velocity, out=out)

    def _joints(self, r0: int, r1: int, c0: int, c1: int) -> np.ndarray:
        rows, columns = r1 - r0, c1 - c0
        joint_count = len(self.weights)
        products = self.product_buffer[:joint_count * rows * columns].reshape(joint_count, rows, columns)
        np.matmul(self.left[:, r0:r1], self.right[:, :, c0:c1], out=products)
        for joint in self.abs_joints:
            np.abs(products[joint], out=products[joint])
        np.minimum(products, 1.0, out=products)
        if self.fast_acos:
            # One joint at a time: its slice stays in cache through the polynomial's passes.
            root, polynomial = (buffer[:rows * columns].reshape(rows, columns) for buffer in self.acos_buffers)
            for joint in range(joint_count):
                fast_arccos(products[joint], root, polynomial)
        else:
            np.arccos(products, out=products)
        summed = self.sum_buffer[:rows * columns]
        # einsum's own loop: a BLAS matrix-vector product here spawns threads
        # that cost more than the sum on a busy machine.
        np.einsum("k,km->m", self.weights, products.reshape(joint_count, -1), out=summed)
        return summed.reshape(rows, columns)

    def _layout(self, i0: int, i1: int, j0: int, j1: int, halo: int) -> tuple[int, ...]:
        """Where block rows [i0, i1) × columns [j0, j1) sit in a D window: its start (grid indices) and shape
        (the block with the engine's margin), the part of it inside the grid ``r0:r1, c0:c1`` (grid indices),
        the Θ rows ``a0:a1`` and columns ``b0:b1`` wanted (window indices, with ``halo``), and whether the
        mirrored block is wanted (not a diagonal block)."""
        margin, size = self.margin, self.grid.size
        row_start, column_start = i0 - margin, j0 - margin
        size_rows, size_columns = i1 - i0 + 2 * margin, j1 - j0 + 2 * margin
        return (row_start, column_start, size_rows, size_columns,
                max(row_start, 0), min(row_start + size_rows, size), max(column_start, 0), min(column_start + size_columns, size),
                i0 - halo - row_start, i1 + halo - row_start, j0 - halo - column_start, j1 + halo - column_start,
                not (i0 == j0 and i1 == j1))

    def theta_pair(self, i0: int, i1: int, j0: int, j1: int, halo: int, limit: float | None = None,
                   reach: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray | None]:
        """Θ over rows [i0−halo, i1+halo) × columns [j0−halo, j1+halo), and the mirrored block (J rows, I columns) unless I == J.

        ``halo`` must not exceed the engine's. With ``limit``, values at or
        above it may come out as +inf (see the class docstring). ``reach``
        (with the chord bound) is a pair of (N,) codes per sample as a row and as a
        column (:meth:`AnalysisGrid.contact_reach`): Θ of a pair whose codes
        share no bit may come out as +inf too.
        """
        if self.root_windows:
            return self._theta_pair_lagged(i0, i1, j0, j1, halo, limit)
        if limit is not None and self.chord_buffer is not None:
            return self._theta_pair_pruned(i0, i1, j0, j1, halo, float(limit), reach)
        half = self.grid.half
        (row_start, column_start, size_rows, size_columns, r0, r1, c0, c1, a0, a1, b0, b1,
         mirrored_wanted) = self._layout(i0, i1, j0, j1, halo)
        window = self.window[:size_rows, :size_columns]
        window.fill(np.inf)
        if r1 > r0 and c1 > c0:
            box = (r0, r1, c0, c1)
            if limit is not None:
                velocity = self.velocity_window[:size_rows, :size_columns]
                velocity.fill(np.inf)
                self._velocity(r0, r1, c0, c1, velocity[r0 - row_start:r1 - row_start, c0 - column_start:c1 - column_start])
                box = self._needed_box(velocity, a0, a1, b0, b1, limit, mirrored_wanted, row_start, column_start)
            if box is not None:
                r0, r1, c0, c1 = box
                target = window[r0 - row_start:r1 - row_start, c0 - column_start:c1 - column_start]
                target[...] = self._joints(r0, r1, c0, c1)
                if limit is not None:
                    target += self.velocity_window[r0 - row_start:r1 - row_start, c0 - column_start:c1 - column_start]
                else:
                    velocity = self.velocity_window[:r1 - r0, :c1 - c0]
                    self._velocity(r0, r1, c0, c1, velocity)
                    target += velocity
        return self._theta_views((window,) * 3, a0, a1, b0, b1, half, mirrored_wanted)

    def _theta_pair_pruned(self, i0: int, i1: int, j0: int, j1: int, halo: int, limit: float, reach=None):
        """:meth:`theta_pair` with a limit and the chord bound (see the class docstring): arccos only where Θ can be below it
        (and, with ``reach``, where the pair's codes share a bit)."""
        half = self.grid.half
        (row_start, column_start, size_rows, size_columns, r0, r1, c0, c1, a0, a1, b0, b1,
         mirrored_wanted) = self._layout(i0, i1, j0, j1, halo)
        # Contiguous windows of this block's shape, so the kept samples are flat indices.
        window = np.full((size_rows, size_columns), np.inf, dtype=np.float32)
        if r1 <= r0 or c1 <= c0:
            return self._theta_views((window,) * 3, a0, a1, b0, b1, half, mirrored_wanted)
        # No box from the root term alone here: on bandai1 it leaves 93 % of the
        # window on average, and finding it cost more than the chords it saves.
        rows, columns = r1 - r0, c1 - c0
        row_offset, column_offset = r0 - row_start, c0 - column_start
        local = (slice(row_offset, row_offset + rows), slice(column_offset, column_offset + columns))
        velocity = self.velocity_window.reshape(-1)[:rows * columns].reshape(rows, columns)  # contiguous: flat indices below
        self._velocity(r0, r1, c0, c1, velocity)
        joint_count = len(self.weights)
        products = self.product_buffer[:joint_count * rows * columns].reshape(joint_count, rows, columns)
        np.matmul(self.left[:, r0:r1], self.right[:, :, c0:c1], out=products)
        for joint in self.abs_joints:
            np.abs(products[joint], out=products[joint])
        chords = self.chord_buffer[:joint_count * rows * columns].reshape(joint_count, rows, columns)
        # √|1 − x|: |·| instead of a clamp (half the cost); where rounding puts
        # x above 1 it overstates the chord by at most √(5·10⁻⁷), in _CHORD_SLACK.
        np.subtract(np.float32(1.0), products, out=chords)
        np.abs(chords, out=chords)
        np.sqrt(chords, out=chords)
        summed = self.sum_buffer[:rows * columns]
        np.einsum("k,km->m", self.chord_weights, chords.reshape(joint_count, -1), out=summed)
        np.add(summed.reshape(rows, columns), velocity, out=window[local])
        needed = np.zeros((size_rows, size_columns), dtype=bool)
        allowed = None if reach is None else self._allowed(reach, i0, i1, j0, j1, halo, mirrored_wanted)
        self._mark_needed(needed, window, a0, a1, b0, b1, half, mirrored_wanted, limit + _CHORD_SLACK, allowed)
        # The bound is +inf outside the box, so every marked sample lies in it.
        kept = np.flatnonzero(needed)
        window.fill(np.inf)
        if kept.size:
            kept_rows, kept_columns = np.divmod(kept, size_columns)
            kept_local = (kept_rows - row_offset) * columns + kept_columns - column_offset
            values = np.take(products.reshape(joint_count, -1), kept_local, axis=1)
            np.minimum(values, np.float32(1.0), out=values)
            if self.fast_acos:
                fast_arccos(values, np.empty_like(values), np.empty_like(values))
            else:
                np.arccos(values, out=values)
            joints = np.einsum("k,km->m", self.weights, values)
            joints += velocity.ravel()[kept_local]
            window.ravel()[kept] = joints
        return self._theta_views((window,) * 3, a0, a1, b0, b1, half, mirrored_wanted)

    def _allowed(self, reach, i0: int, i1: int, j0: int, j1: int, halo: int, mirrored_wanted: bool):
        """Which Θ samples of the block (and of its mirror, in the block's layout) have row and column codes sharing a bit."""
        size = self.grid.size
        rows, columns = np.arange(i0 - halo, i1 + halo), np.arange(j0 - halo, j1 + halo)

        def codes(table: np.ndarray, samples: np.ndarray) -> np.ndarray:
            # Samples off the grid (the halo at its ends) have no code: their Θ is +inf anyway.
            if samples[0] >= 0 and samples[-1] < size:
                return table[samples[0]:samples[-1] + 1]
            return np.where((samples >= 0) & (samples < size), table[np.clip(samples, 0, size - 1)], 0).astype(table.dtype)

        as_row, as_column = reach
        allowed = (codes(as_row, rows)[:, None] & codes(as_column, columns)[None, :]) != 0
        # The mirror's Θ(b, a) has the column sample b as its row: the codes swap roles.
        mirrored = (codes(as_column, rows)[:, None] & codes(as_row, columns)[None, :]) != 0 if mirrored_wanted else None
        return allowed, mirrored

    @staticmethod
    def _mark_needed(needed, bound, a0, a1, b0, b1, half, mirrored_wanted, limit, allowed=None):
        """Mark in ``needed`` every D sample that a Θ of the block (or its mirror) with a ``bound`` below ``limit`` reads.

        ``allowed``: None, or (block, mirror) bool masks of the Θ samples to consider (the mirror's in the block's layout).
        """
        u0, u1, u2 = SAMPLE_WEIGHTS
        low = u0 * bound[a0:a1, b0 - 2 * half:b1 - 2 * half]
        low += u1 * bound[a0 + half:a1 + half, b0 - half:b1 - half]
        low += u2 * bound[a0 + 2 * half:a1 + 2 * half, b0:b1]
        below = low < limit
        if allowed is not None:
            below &= allowed[0]
        for sample in range(3):
            needed[a0 + sample * half:a1 + sample * half, b0 - (2 - sample) * half:b1 - (2 - sample) * half] |= below
        if not mirrored_wanted:
            return
        low = u0 * bound[a0 - 2 * half:a1 - 2 * half, b0:b1]
        low += u1 * bound[a0 - half:a1 - half, b0 + half:b1 + half]
        low += u2 * bound[a0:a1, b0 + 2 * half:b1 + 2 * half]
        below = low < limit
        if allowed is not None:
            below &= allowed[1]
        for sample in range(3):
            needed[a0 - (2 - sample) * half:a1 - (2 - sample) * half, b0 + sample * half:b1 + sample * half] |= below

    def _theta_pair_lagged(self, i0: int, i1: int, j0: int, j1: int, halo: int, limit: float | None):
        """:meth:`theta_pair` for per-sample root terms (thesis metric): Θ = Σ u_s (J + R_s) over shifted views."""
        half = self.grid.half
        (row_start, column_start, size_rows, size_columns, r0, r1, c0, c1, a0, a1, b0, b1,
         mirrored_wanted) = self._layout(i0, i1, j0, j1, halo)
        window = self.window[:size_rows, :size_columns]
        window.fill(np.inf)
        roots = tuple(root_window[:size_rows, :size_columns] for root_window in self.root_windows)
        for root_window in roots:
            root_window.fill(np.inf)
        if r1 > r0 and c1 > c0:
            for sample, root_window in enumerate(roots):
                self._velocity(r0, r1, c0, c1, root_window[r0 - row_start:r1 - row_start, c0 - column_start:c1 - column_start],
                               sample)
        bound_theta, bound_mirrored = self._theta_views(roots, a0, a1, b0, b1, half, mirrored_wanted)
        if r1 > r0 and c1 > c0:
            box = (r0, r1, c0, c1)
            if limit is not None:
                box = self._box_from_bounds(bound_theta, bound_mirrored, a0, b0, limit, row_start, column_start)
            if box is not None:
                r0, r1, c0, c1 = box
                window[r0 - row_start:r1 - row_start, c0 - column_start:c1 - column_start] = self._joints(r0, r1, c0, c1)
        theta, mirrored = self._theta_views((window,) * 3, a0, a1, b0, b1, half, mirrored_wanted)
        theta += bound_theta
        if mirrored is not None:
            mirrored += bound_mirrored
        return theta, mirrored

    @staticmethod
    def _theta_views(windows, a0, a1, b0, b1, half, mirrored_wanted):
        """Θ of the block (and its mirror) from ``windows``, one D window per Θ sample (the same one thrice for vrz)."""
        u0, u1, u2 = SAMPLE_WEIGHTS
        first, middle, last = windows
        theta = u0 * first[a0:a1, b0 - 2 * half:b1 - 2 * half]
        theta += u1 * middle[a0 + half:a1 + half, b0 - half:b1 - half]
        theta += u2 * last[a0 + 2 * half:a1 + 2 * half, b0:b1]
        if not mirrored_wanted:
            return theta, None
        # Θ(b, a) = Σ u_s D(b + s·half, a − (2 − s)·half) = Σ u_s D(a − (2 − s)·half, b + s·half).
        mirrored = u0 * first[a0 - 2 * half:a1 - 2 * half, b0:b1]
        mirrored += u1 * middle[a0 - half:a1 - half, b0 + half:b1 + half]
        mirrored += u2 * last[a0:a1, b0 + 2 * half:b1 + 2 * half]
        return theta, mirrored.T

    def _needed_box(self, velocity, a0, a1, b0, b1, limit, mirrored_wanted, row_start, column_start):
        """Absolute (r0, r1, c0, c1) of the D samples that Θ below ``limit`` can need, or None."""
        bound_theta, bound_mirrored = self._theta_views((velocity,) * 3, a0, a1, b0, b1, self.grid.half, mirrored_wanted)
        return self._box_from_bounds(bound_theta, bound_mirrored, a0, b0, limit, row_start, column_start)

    def _box_from_bounds(self, bound_theta, bound_mirrored, a0, b0, limit, row_start, column_start):
        """The D box that Θ below ``limit`` can need, given lower bounds of Θ for the block and its mirror (or None)."""
        half = self.grid.half
        # A hair of slack: the float32 sums of the bound and of Θ round differently.
        row_low, row_high, column_low, column_high = [], [], [], []
        need = bound_theta < limit + 1e-4
        if need.any():
            rows = np.flatnonzero(need.any(axis=1))
            columns = np.flatnonzero(need.any(axis=0))
            row_low.append(a0 + rows[0])
            row_high.append(a0 + rows[-1] + 2 * half + 1)
            column_low.append(b0 + columns[0] - 2 * half)
            column_high.append(b0 + columns[-1] + 1)
        if bound_mirrored is not None:
            need = bound_mirrored.T < limit + 1e-4
            if need.any():
                rows = np.flatnonzero(need.any(axis=1))
                columns = np.flatnonzero(need.any(axis=0))
                row_low.append(a0 + rows[0] - 2 * half)
                row_high.append(a0 + rows[-1] + 1)
                column_low.append(b0 + columns[0])
                column_high.append(b0 + columns[-1] + 2 * half + 1)
        if not row_low:
            return None
        size = self.grid.size
        r0 = max(min(row_low) + row_start, 0)
        r1 = min(max(row_high) + row_start, size)
        c0 = max(min(column_low) + column_start, 0)
        c1 = min(max(column_high) + column_start, size)
        if r1 <= r0 or c1 <= c0:
            return None
        return r0, r1, c0, c1


def block_ranges(size: int, block: int) -> list[tuple[int, int]]:
    return [(start, min(start + block, size)) for start in range(0, size, block)]


def _nonzero(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``np.nonzero`` of a 2-D mask, by one flat pass (ten times faster than numpy's 2-D nonzero on blocks)."""
    flat = np.flatnonzero(mask)
    return np.divmod(flat, mask.shape[1])


@lru_cache(maxsize=8)
def _steps(epsilon: int) -> tuple[np.ndarray, np.ndarray]:
    """Row and column steps of the (2ε + 1)² settling window, row-major."""
    steps = np.arange(-epsilon, epsilon + 1)
    rows, columns = (values.ravel() for values in np.meshgrid(steps, steps, indexing="ij"))
    rows.flags.writeable = columns.flags.writeable = False
    return rows, columns


_NEIGHBOURS = ((-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1))


def settled_minima_in(grid: AnalysisGrid, theta: np.ndarray, row0: int, column0: int, halo: int, threshold: float,
                       epsilon: int, slide_weight: float):
    """Local minima of a Θ block below ``threshold``, each settled on its best clean pair within ±epsilon.

    ``theta`` covers rows ``row0 − halo …`` and columns ``column0 − halo …``
    (halo ≥ max(1, epsilon)); it is overwritten with +inf where no transition
    is allowed. A sample is a minimum when no valid 8-neighbour is lower
    (plateaus keep their first sample in raster order). Settling is
    :func:`_settle_on_contacts` done on the block's own Θ values.
    """
    below = theta[halo:theta.shape[0] - halo, halo:theta.shape[1] - halo] < threshold
    rows_below, columns_below = np.flatnonzero(below.any(axis=1)), np.flatnonzero(below.any(axis=0))
    if rows_below.size == 0:
        # Nothing below the threshold (blocks the bounds cleared): no minima, no masking needed.
        return None
    # Only the part of the block around samples below the threshold (with its halo) can hold minima.
    top, bottom = int(rows_below[0]), int(rows_below[-1]) + 1
    left, right = int(columns_below[0]), int(columns_below[-1]) + 1
    theta = theta[top:bottom + 2 * halo, left:right + 2 * halo]
    row0, column0 = row0 + top, column0 + left
    rows_all = np.arange(row0 - halo, row0 - halo + theta.shape[0])
    columns_all = np.arange(column0 - halo, column0 - halo + theta.shape[1])
    grid.mask_invalid(theta, rows_all, columns_all)
    height, width = theta.shape[0] - 2 * halo, theta.shape[1] - 2 * halo
    inner = theta[halo:halo + height, halo:halo + width]
    # The left and right neighbours are tested densely first: that thins the
    # sub-threshold samples (valleys run diagonally) before any gather.
    candidates = inner < threshold
    candidates &= inner < theta[halo:halo + height, halo - 1:halo - 1 + width]
    candidates &= inner <= theta[halo:halo + height, halo + 1:halo + 1 + width]
    local_rows, local_columns = _nonzero(candidates)
    if local_rows.size == 0:
        return None
    values = inner[local_rows, local_columns]
    is_minimum = np.ones(local_rows.size, dtype=bool)
    for step_row, step_column in _NEIGHBOURS:
        if step_row == 0:
            continue
        neighbour = theta[local_rows + halo + step_row, local_columns + halo + step_column]
        earlier = step_row < 0 or (step_row == 0 and step_column < 0)
        is_minimum &= (values < neighbour) if earlier else (values <= neighbour)
    local_rows, local_columns = local_rows[is_minimum], local_columns[is_minimum]
    if local_rows.size == 0:
        return None
    step_rows, step_columns = _steps(int(epsilon))
    near_rows = local_rows[:, None] + step_rows[None, :]
    near_columns = local_columns[:, None] + step_columns[None, :]
    near_theta = theta[near_rows + halo, near_columns + halo]
    absolute_rows = np.clip(near_rows + row0, 0, grid.size - 1)
    absolute_columns = np.clip(near_columns + column0, 0, grid.size - 1)
    same_clips = (grid.clip_of[absolute_rows] == grid.clip_of[local_rows + row0][:, None]) & (
        grid.clip_of[absolute_columns] == grid.clip_of[local_columns + column0][:, None])
    clean, _, _, slide = grid.contact_pairs(absolute_rows, absolute_columns)
    score = np.where(clean & same_clips & (near_theta < threshold), near_theta + slide_weight * slide, np.inf)
    best = np.argmin(score, axis=1)
    pick = np.arange(best.size)
    chosen_theta = near_theta[pick, best]
    keep = np.isfinite(score[pick, best]) & (chosen_theta < threshold)
    if not np.any(keep):
        return None
    return absolute_rows[pick, best][keep], absolute_columns[pick, best][keep], chosen_theta[keep].astype(np.float64)


def transition_cost_matrix(
    clips: Sequence[Clip],
    *,
    blend_window: float = DEFAULT_BLEND_WINDOW,
    analysis_rate: float = 30.0,
    joint_weights=None,
    velocity_weight: float | None = None,
    minimum_jump: float = 0.5,
    block: int = 192,
    metric: str = "vrz",
) -> tuple[np.ndarray, AnalysisGrid]:
    """The full Θ matrix over the analysis grid (float32, NaN where no transition), for small libraries.

    Computed by the same blockwise engine as the complete search. Refuses
    grids whose matrix would exceed 1 GB. Returns ``(theta (N, N), grid)``.
    """
    grid = analysis_grid(clips, blend_window=blend_window, analysis_rate=analysis_rate, joint_weights=joint_weights,
                          velocity_weight=velocity_weight, minimum_jump=minimum_jump, metric=metric)
    size = grid.size
    if size * size * 4 > 1 << 30:
        raise UsageError(f"a full Θ matrix of {size!r}² samples would exceed 1 GB; use build_motion_graph")
    matrix = np.full((size, size), np.nan, dtype=np.float32)
    engine = DistanceBlocks(grid, block)
    ranges = block_ranges(size, block)
    for first in range(len(ranges)):
        for second in range(first, len(ranges)):
            i0, i1 = ranges[first]
            j0, j1 = ranges[second]
            theta, mirrored = engine.theta_pair(i0, i1, j0, j1, halo=0)
            matrix[i0:i1, j0:j1] = theta
            if mirrored is not None:
                matrix[j0:j1, i0:i1] = mirrored
    rows, columns = np.meshgrid(np.arange(size), np.arange(size), indexing="ij")
    matrix[~grid.valid_pairs(rows, columns)] = np.nan
    return matrix, grid
