"""Linear blend skinning and blend shapes, pure numpy.

Conventions (as everywhere in vrz): matrices act on **column vectors**,
``p' = M p``, and are numpy arrays ``(…, 4, 4)`` indexed ``[row, column]``
(UsdSkel's ``Gf.Matrix4d`` uses row vectors: pass ``M.T`` at the USD edge).
Positions are in the asset's units.

Spaces:

* ``joint_world`` are joint transforms in **skel space** (UsdSkel "skel
  space", glTF "global joint transform" relative to the skeleton root);
* ``inverse_bind`` are the inverses of the joints' skel-space transforms at
  bind time (glTF ``inverseBindMatrices``; the inverse of UsdSkel
  ``bindTransforms``);
* the *skinning matrix* of a joint is ``joint_world · inverse_bind``; it maps
  bind-pose geometry (in skel space after ``geom_bind``) to posed skel space;
* ``geom_bind`` is UsdSkel's ``primvars:skel:geomBindTransform``: mesh-local
  points to skel space at bind time, applied before the joints.

Time is a leading *frames* axis ``F`` (frame numbers, not seconds); every
function broadcasts over leading axes, and the work is vectorised over
frames and vertices, never a loop per frame. Quaternions do not appear here:
build matrices with :func:`vrz_cli.core.skeleton.trs_matrices` (x, y, z, w).
"""

from __future__ import annotations

import logging
from collections.abc import Sequence

import numpy as np

from vrz_cli.errors import BadDataError

logger = logging.getLogger(__name__)

__all__ = [
    "apply_blend_shapes",
    "dense_blend_shape_offsets",
    "normalize_influences",
    "skin_normals",
    "skin_points",
    "skinning_matrices",
]

# Vertices × frames processed at once by the skinning kernels; keeps the
# per-influence temporaries around 100 MB whatever the clip length.
_BATCH_ELEMENTS = 1 << 20
WEIGHT_SUM_TOLERANCE = 1e-3


def skinning_matrices(joint_world: np.ndarray, inverse_bind: np.ndarray) -> np.ndarray:
    """Skinning matrices ``joint_world · inverse_bind``, shape ``(…, J, 4, 4)``.

    ``joint_world`` (…, J, 4, 4) are skel-space joint transforms (any leading
    axes, typically frames); ``inverse_bind`` (J, 4, 4) their inverse bind
    matrices. At the bind pose every skinning matrix is the identity.
    """
    joint_world = np.asarray(joint_world, dtype=np.float64)
    inverse_bind = np.asarray(inverse_bind, dtype=np.float64)
    if joint_world.shape[-2:] != (4, 4) or inverse_bind.shape[-2:] != (4, 4) or inverse_bind.ndim != 3:
        raise BadDataError(f"skinning needs (…, J, 4, 4) and (J, 4, 4) matrices, got {joint_world.shape!r} and {inverse_bind.shape!r}")
    if joint_world.shape[-3] != inverse_bind.shape[0]:
        raise BadDataError(f"{joint_world.shape[-3]} joint transforms but {inverse_bind.shape[0]} inverse bind matrices")
    return joint_world @ inverse_bind


def _check_influences(joint_indices: np.ndarray, joint_weights: np.ndarray, vertex_count: int, joint_count: int) -> tuple[np.ndarray, np.ndarray]:
    joint_indices = np.asarray(joint_indices)
    joint_weights = np.asarray(joint_weights, dtype=np.float64)
    if joint_indices.ndim == 1:
        joint_indices = joint_indices[:, None]
    if joint_weights.ndim == 1:
        joint_weights = joint_weights[:, None]
    if joint_indices.shape != joint_weights.shape or joint_indices.shape[0] != vertex_count:
        raise BadDataError(
            f"joint indices {joint_indices.shape!r} and weights {joint_weights.shape!r} must both be (V={vertex_count}, K)"
        )
    if joint_indices.dtype.kind not in "iu":
        raise BadDataError(f"joint indices must be integers, got {joint_indices.dtype!r}")
    used = joint_weights != 0.0
    if np.any(used & ((joint_indices < 0) | (joint_indices >= joint_count))):
        bad = joint_indices[used & ((joint_indices < 0) | (joint_indices >= joint_count))]
        raise BadDataError(f"joint index {int(bad[0])!r} is out of range for {joint_count} joints")
    # Unused slots may hold any index; point them at joint 0 so gathers stay in range.
    return np.where(used, joint_indices, 0).astype(np.int64), joint_weights


def _blended_affine(matrices: np.ndarray, joint_indices: np.ndarray, joint_weights: np.ndarray) -> np.ndarray:
    """Σ_k w_k · A[j_k] for every vertex: (F, V, 3, 4) from (F, J, 3, 4)."""
    blended = joint_weights[None, :, 0, None, None] * matrices[:, joint_indices[:, 0]]
    for slot in range(1, joint_indices.shape[1]):
        blended += joint_weights[None, :, slot, None, None] * matrices[:, joint_indices[:, slot]]
    return blended


def _frames_and_vertices(skinning: np.ndarray, vertex_count: int) -> tuple[np.ndarray, tuple[int, ...], int]:
    skinning = np.asarray(skinning, dtype=np.float64)
    if skinning.ndim < 3 or skinning.shape[-2:] != (4, 4):
        raise BadDataError(f"skinning matrices must be (…, J, 4, 4), got shape {skinning.shape!r}")
    leading = skinning.shape[:-3]
    flat = skinning.reshape(-1, *skinning.shape[-3:])
    frames_per_batch = max(1, _BATCH_ELEMENTS // max(vertex_count, 1))
    return flat, leading, frames_per_batch


def _geom_bind(geom_bind: np.ndarray | None) -> np.ndarray | None:
    if geom_bind is None:
        return None
    geom_bind = np.asarray(geom_bind, dtype=np.float64)
    if geom_bind.shape != (4, 4):
        raise BadDataError(f"geom_bind must be one 4×4 matrix, got shape {geom_bind.shape!r}")
    return geom_bind


def _skin_inputs(name, vectors, joint_indices, joint_weights, skinning_matrices, geom_bind):
    """Checked inputs of :func:`skin_points`/:func:`skin_normals`: vectors (V, 3), the flattened
    (B, J, 4, 4) matrices, their leading shape, the frames per batch, influences and geom bind."""
    vectors = np.asarray(vectors, dtype=np.float64)
    if vectors.ndim != 2 or vectors.shape[1] != 3:
        raise BadDataError(f"{name} must be (V, 3), got shape {vectors.shape!r}")
    flat, leading, frames_per_batch = _frames_and_vertices(skinning_matrices, len(vectors))
    joint_indices, joint_weights = _check_influences(joint_indices, joint_weights, len(vectors), flat.shape[1])
    return vectors, flat, leading, frames_per_batch, joint_indices, joint_weights, _geom_bind(geom_bind)


def skin_points(
    points: np.ndarray,
    joint_indices: np.ndarray,
    joint_weights: np.ndarray,
    skinning_matrices: np.ndarray,
    geom_bind: np.ndarray | None = None,
) -> np.ndarray:
    """Linear blend skinning of ``points`` (V, 3): ``p' = Σ_k w_k · M[j_k] · G · p``.

    ``joint_indices`` / ``joint_weights`` (V, K) are per-vertex influences
    (weights are used as given; see :func:`normalize_influences`; slots with
    weight 0 may hold any index). ``skinning_matrices`` is ``(F, J, 4, 4)``
    (result ``(F, V, 3)``) or ``(J, 4, 4)`` (result ``(V, 3)``); any leading
    axes broadcast the same way. ``geom_bind`` (4, 4) maps mesh-local points
    into skel space first (identity when None). The result is in skel space.
    """
    points, flat, leading, frames_per_batch, joint_indices, joint_weights, geom_bind = _skin_inputs(
        "points", points, joint_indices, joint_weights, skinning_matrices, geom_bind
    )
    if geom_bind is not None:
        points = points @ geom_bind[:3, :3].T + geom_bind[:3, 3]
    affine = flat[:, :, :3, :]
    result = np.empty((len(flat), len(points), 3))
    for first in range(0, len(flat), frames_per_batch):
        blended = _blended_affine(affine[first : first + frames_per_batch], joint_indices, joint_weights)
        result[first : first + frames_per_batch] = np.einsum("fvij,vj->fvi", blended[..., :3], points) + blended[..., 3]
    return result.reshape(*leading, len(points), 3)


def skin_normals(
    normals: np.ndarray,
    joint_indices: np.ndarray,
    joint_weights: np.ndarray,
    skinning_matrices: np.ndarray,
    geom_bind: np.ndarray | None = None,
) -> np.ndarray:
    """Skin unit normals (V, 3) the way UsdSkel does: blend the joints' normal matrices, then normalise.

    The normal matrix of a skinning matrix is the inverse transpose of its
    3×3 part (exact for non-uniform scale); the blended normal is
    ``normalize(Σ_k w_k · N[j_k] · N_G · n)`` with ``N_G`` from ``geom_bind``.
    Shapes as in :func:`skin_points`. Zero normals stay zero.
    """
    normals, flat, leading, frames_per_batch, joint_indices, joint_weights, geom_bind = _skin_inputs(
        "normals", normals, joint_indices, joint_weights, skinning_matrices, geom_bind
    )
    if geom_bind is not None:
        normals = normals @ _normal_matrices(geom_bind[None, :3, :3])[0].T
    normal_matrices = _normal_matrices(flat[:, :, :3, :3])
    # Pad to the (3, 4) layout of the point kernel with a zero translation.
    padded = np.concatenate((normal_matrices, np.zeros((*normal_matrices.shape[:-1], 1))), axis=-1)
    result = np.empty((len(flat), len(normals), 3))
    for first in range(0, len(flat), frames_per_batch):
        blended = _blended_affine(padded[first : first + frames_per_batch], joint_indices, joint_weights)
        result[first : first + frames_per_batch] = np.einsum("fvij,vj->fvi", blended[..., :3], normals)
    length = np.linalg.norm(result, axis=-1, keepdims=True)
    result = np.where(length > 0.0, result / np.where(length > 0.0, length, 1.0), 0.0)
    return result.reshape(*leading, len(normals), 3)


def _normal_matrices(linear: np.ndarray) -> np.ndarray:
    """Inverse transposes of (…, 3, 3) matrices; singular ones fall back to the matrix itself."""
    determinant = np.linalg.det(linear)
    singular = np.abs(determinant) < 1e-300
    safe = np.where(singular[..., None, None], np.eye(3), linear)
    inverse_transpose = np.swapaxes(np.linalg.inv(safe), -1, -2)
    return np.where(singular[..., None, None], linear, inverse_transpose)


def dense_blend_shape_offsets(
    offsets: np.ndarray | Sequence[tuple[np.ndarray | None, np.ndarray]],
    vertex_count: int,
) -> np.ndarray:
    """Blend-shape offsets as one dense ``(S, V, 3)`` float64 array.

    ``offsets`` is either already dense (S, V, 3) or, like UsdSkel's
    ``BlendShape`` (``offsets`` + ``pointIndices``), a sequence of
    ``(point_indices (n,) or None, offsets (n, 3))`` pairs, one per shape;
    ``None`` indices mean "all points in order".
    """
    if isinstance(offsets, np.ndarray):
        dense = np.asarray(offsets, dtype=np.float64)
        if dense.ndim != 3 or dense.shape[1:] != (vertex_count, 3):
            raise BadDataError(f"dense blend-shape offsets must be (S, {vertex_count}, 3), got {dense.shape!r}")
        return dense
    dense = np.zeros((len(offsets), vertex_count, 3))
    for shape_index, (point_indices, shape_offsets) in enumerate(offsets):
        shape_offsets = np.asarray(shape_offsets, dtype=np.float64)
        if point_indices is None:
            if shape_offsets.shape != (vertex_count, 3):
                raise BadDataError(f"blend shape {shape_index} has offsets {shape_offsets.shape!r} but no point indices; expected ({vertex_count}, 3)")
            dense[shape_index] = shape_offsets
            continue
        point_indices = np.asarray(point_indices)
        if point_indices.ndim != 1 or shape_offsets.shape != (len(point_indices), 3):
            raise BadDataError(f"blend shape {shape_index}: {point_indices.shape!r} point indices for offsets {shape_offsets.shape!r}")
        if point_indices.dtype.kind not in "iu" or (len(point_indices) and (point_indices.min() < 0 or point_indices.max() >= vertex_count)):
            raise BadDataError(f"blend shape {shape_index} has point indices outside [0, {vertex_count})")
        # Repeated indices add up, as a sparse sum should.
        np.add.at(dense[shape_index], point_indices.astype(np.int64), shape_offsets)
    return dense


def apply_blend_shapes(
    points: np.ndarray,
    offsets: np.ndarray | Sequence[tuple[np.ndarray | None, np.ndarray]],
    weights: np.ndarray,
) -> np.ndarray:
    """Blend-shaped points ``G = base + Σ_i w_i · Δ_i`` for every frame.

    ``points`` (V, 3) is the base; ``offsets`` dense (S, V, 3) or sparse (see
    :func:`dense_blend_shape_offsets`); ``weights`` (F, S) per frame, or (S,)
    for one pose (result (V, 3)). Weights are not clamped: negative and > 1
    values extrapolate, as in UsdSkel and glTF. Apply before skinning; the
    same call on normals gives blended (unnormalised) normals.
    """
    points = np.asarray(points, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3:
        raise BadDataError(f"points must be (V, 3), got shape {points.shape!r}")
    dense = dense_blend_shape_offsets(offsets, len(points))
    weights = np.asarray(weights, dtype=np.float64)
    single = weights.ndim == 1
    weights = weights[None] if single else weights
    if weights.ndim != 2 or weights.shape[1] != len(dense):
        raise BadDataError(f"blend-shape weights must be (F, {len(dense)}), got {weights.shape!r}")
    if not np.all(np.isfinite(weights)):
        raise BadDataError("blend-shape weights contain NaN or infinite values")
    result = points[None] + (weights @ dense.reshape(len(dense), -1)).reshape(len(weights), len(points), 3)
    return result[0] if single else result


def normalize_influences(
    indices: np.ndarray | Sequence[np.ndarray],
    weights: np.ndarray | Sequence[np.ndarray],
    max_influences: int = 8,
) -> tuple[np.ndarray, np.ndarray]:
    """Clean per-vertex joint influences for UsdSkel / glTF.

    ``indices`` and ``weights`` are (V, K) arrays, or sequences of them (glTF
    ``JOINTS_0``, ``JOINTS_1`` … with ``WEIGHTS_0``, ``WEIGHTS_1`` …) that are
    merged side by side. Per vertex: repeated joints are summed, zero
    weights dropped, influences sorted by weight (descending; ties by joint
    index), cut to ``max_influences`` and renormalised to sum 1. A warning is
    logged when input rows did not sum to 1 (±1e-3) or had no weight at all
    (such rows stay all zero).

    Returns ``(indices int32 (V, K'), weights float32 (V, K'))`` where K' is
    the largest number of influences any vertex keeps (at least 1, at most
    ``max_influences``); unused slots hold joint 0 with weight 0.
    """
    if isinstance(max_influences, bool) or not isinstance(max_influences, int) or max_influences < 1:
        raise BadDataError(f"max_influences must be a positive integer, got {max_influences!r}")
    index_sets = [indices] if isinstance(indices, np.ndarray) else list(indices)
    weight_sets = [weights] if isinstance(weights, np.ndarray) else list(weights)
    if len(index_sets) != len(weight_sets) or not index_sets:
        raise BadDataError(f"{len(index_sets)} joint-index sets but {len(weight_sets)} weight sets")
    index_sets = [np.asarray(item)[:, None] if np.asarray(item).ndim == 1 else np.asarray(item) for item in index_sets]
    weight_sets = [np.asarray(item, dtype=np.float64) for item in weight_sets]
    weight_sets = [item[:, None] if item.ndim == 1 else item for item in weight_sets]
    joint_indices = np.concatenate(index_sets, axis=1)
    joint_weights = np.concatenate(weight_sets, axis=1)
    if joint_indices.shape != joint_weights.shape or joint_indices.ndim != 2:
        raise BadDataError(f"joint indices {joint_indices.shape!r} and weights {joint_weights.shape!r} must be the same (V, K) shape")
    if joint_indices.dtype.kind not in "iu":
        raise BadDataError(f"joint indices must be integers, got {joint_indices.dtype!r}")
    if not np.all(np.isfinite(joint_weights)):
        raise BadDataError("joint weights contain NaN or infinite values")
    if np.any(joint_weights < 0.0):
        raise BadDataError(f"joint weights must not be negative, got {float(joint_weights.min())!r}")
    vertex_count, slots = joint_indices.shape
    joint_indices = joint_indices.astype(np.int64)
    if np.any((joint_weights > 0.0) & (joint_indices < 0)):
        raise BadDataError(f"joint index {int(joint_indices[(joint_weights > 0.0) & (joint_indices < 0)][0])!r} is negative")

    sums = joint_weights.sum(axis=1)
    off = np.abs(sums - 1.0) > WEIGHT_SUM_TOLERANCE
    empty = sums == 0.0
    if np.any(off & ~empty):
        logger.warning("%d of %d vertices have joint weights that do not sum to 1 (worst sum %r); renormalised",
                       int(np.count_nonzero(off & ~empty)), vertex_count, float(sums[off & ~empty][np.argmax(np.abs(sums[off & ~empty] - 1.0))]))
    if np.any(empty):
        logger.warning("%d of %d vertices have no joint weight at all; left unbound (all weights 0)", int(np.count_nonzero(empty)), vertex_count)

    # Sum repeated joints: sort each row by joint, then add runs of equal joints.
    rows = np.arange(vertex_count)[:, None]
    by_joint = np.argsort(np.where(joint_weights > 0.0, joint_indices, np.iinfo(np.int64).max), axis=1, kind="stable")
    sorted_indices = joint_indices[rows, by_joint]
    sorted_weights = np.where(joint_weights > 0.0, joint_weights, 0.0)[rows, by_joint]
    new_run = np.ones((vertex_count, slots), dtype=bool)
    new_run[:, 1:] = sorted_indices[:, 1:] != sorted_indices[:, :-1]
    run = np.cumsum(new_run, axis=1) - 1
    merged_weights = np.zeros((vertex_count, slots))
    np.add.at(merged_weights, (np.broadcast_to(rows, run.shape), run), sorted_weights)
    merged_indices = np.zeros((vertex_count, slots), dtype=np.int64)
    merged_indices[np.broadcast_to(rows, run.shape)[new_run], run[new_run]] = sorted_indices[new_run]

    # Strongest first; ties broken by the joint index for deterministic output.
    order = np.lexsort((merged_indices, -merged_weights), axis=1)
    ranked_weights = merged_weights[rows, order]
    ranked_indices = merged_indices[rows, order]
    kept = min(max_influences, max(1, int(np.count_nonzero(ranked_weights > 0.0, axis=1).max(initial=0))))
    ranked_weights = ranked_weights[:, :kept]
    ranked_indices = np.where(ranked_weights > 0.0, ranked_indices[:, :kept], 0)
    totals = ranked_weights.sum(axis=1, keepdims=True)
    normalised = np.where(totals > 0.0, ranked_weights / np.where(totals > 0.0, totals, 1.0), 0.0)
    return ranked_indices.astype(np.int32), normalised.astype(np.float32)
