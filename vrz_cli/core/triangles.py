"""Quantities of triangle meshes: triangle areas, area-weighted vertex normals, enclosed volume.

Pure numpy. ``points`` (V, 3) in any length unit, ``triangles`` (T, 3)
vertex indices wound counter-clockwise seen from outside; areas and volumes
are in that unit squared and cubed.
"""

from __future__ import annotations

import numpy as np

from vrz_cli.core.vectors import cross, dot

__all__ = ["signed_volume", "triangle_areas", "vertex_normals"]


def _face_normals(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(T, 3) cross products of each triangle's edges: along its normal, twice its area long."""
    corners = points[triangles]
    return np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])


def triangle_areas(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(T,) area of each triangle."""
    return 0.5 * np.linalg.norm(_face_normals(points, triangles), axis=1)


def vertex_normals(points: np.ndarray, triangles: np.ndarray, fallback: np.ndarray | None = None) -> np.ndarray:
    """(V, 3) unit area-weighted vertex normals.

    A vertex whose triangles' normals cancel (or that no triangle uses) gets
    the normalised ``fallback`` (V, 3) when given; without it, the zero vector.
    """
    flat = triangles.reshape(-1)
    repeated = np.repeat(_face_normals(points, triangles), 3, axis=0)
    summed = np.stack([np.bincount(flat, weights=repeated[:, axis], minlength=len(points)) for axis in range(3)], axis=1)
    lengths = np.linalg.norm(summed, axis=1, keepdims=True)
    normals = summed / np.where(lengths > 0.0, lengths, 1.0)
    if fallback is None:
        return normals
    fallback = fallback / np.linalg.norm(fallback, axis=1, keepdims=True)
    tiny = lengths[:, 0] <= 1e-12 * max(float(lengths.max(initial=0.0)), 1e-300)
    return np.where(tiny[:, None], fallback, normals)


def signed_volume(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Signed volume enclosed by closed triangle meshes, by the divergence theorem: Σ p0 · (p1 × p2) / 6.

    ``points`` (…, V, 3) over any leading axes (frames, muscles); the result
    has the leading shape (a numpy scalar for one mesh). Positive when the
    triangles wind outwards; a closed mesh's volume does not depend on the origin.
    """
    points = np.asarray(points, dtype=np.float64)
    triangles = np.asarray(triangles, dtype=np.int64)
    p0 = points[..., triangles[:, 0], :]
    p1 = points[..., triangles[:, 1], :]
    p2 = points[..., triangles[:, 2], :]
    return np.sum(dot(p0, cross(p1, p2)), axis=-1) / 6.0
