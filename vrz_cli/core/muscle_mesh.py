"""Closed muscle meshes in the muscle frame, pure numpy.

A mesh spans local Z from −L/2 (origin) to +L/2 (insertion), L the rest
distance between the attachments in metres; local X is the belly's width and
local Y its height (see :mod:`vrz_cli.core.muscle_deform`). Every mesh is a
closed, consistently wound (outward, counter-clockwise seen from outside)
triangle surface: rings of an elliptic cross-section along Z, each end closed
by a fan to one apex point, so :func:`vrz_cli.core.muscle_deform.mesh_volume`
gives its volume.

* ``fusiform``: a spindle, thin tendons at both ends, the belly in between.
* ``fan``: wide and flat at the origin, converging onto a thin tendon at the
  insertion (gluteus medius, pectoralis).
* ``ellipsoid``: Scheepers' belly, an ellipsoid with semi-axes (W/2, H/2, L/2).

The belly's cross-section area at its widest is π r², r the ``radius``;
``width_height_ratio`` r_wh splits it into the semi-axes ``r·√r_wh`` (X) and
``r/√r_wh`` (Y).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vrz_cli.core.triangles import vertex_normals

MESH_SHAPES = ("fusiform", "fan", "ellipsoid")

SPECIFIC_TENSION = 60e4
"""Pa (60 N/cm²): maximum isometric force per physiological cross-section area, to size a belly from its force."""

TENDON_RADIUS_FRACTION = 0.12
"""Tendon radius as a fraction of the belly radius."""


@dataclass(frozen=True, eq=False)
class MuscleMesh:
    """``points`` (P, 3) m in the muscle frame, ``triangles`` (T, 3) outward-wound, ``normals`` (P, 3) unit."""

    points: np.ndarray
    triangles: np.ndarray
    normals: np.ndarray

    def extents(self) -> np.ndarray:
        """(3,) bounding-box size (width, height, length) in the muscle frame, m."""
        return self.points.max(axis=0) - self.points.min(axis=0)


def belly_radius(max_isometric_force: float, length: float, *, specific_tension: float = SPECIFIC_TENSION,
                 minimum: float = 0.004, maximum_fraction: float = 0.18) -> float:
    """Belly radius in metres from F_max (N): √(F_max / (σ π)), within [``minimum``, ``maximum_fraction`` · length]."""
    radius = float(np.sqrt(max(float(max_isometric_force), 0.0) / (specific_tension * np.pi)))
    return float(np.clip(radius, minimum, max(minimum, maximum_fraction * float(length))))


def _tube(z: np.ndarray, half_width: np.ndarray, half_height: np.ndarray, segments: int) -> MuscleMesh:
    """A closed tube of R = len(z) elliptic rings (semi-axes per ring) plus one apex at each end."""
    rings = len(z)
    angles = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    cos, sin = np.cos(angles), np.sin(angles)
    ring_points = np.empty((rings, segments, 3))
    ring_points[..., 0] = half_width[:, None] * cos
    ring_points[..., 1] = half_height[:, None] * sin
    ring_points[..., 2] = z[:, None]
    step = (z[-1] - z[0]) / max(rings - 1, 1)
    apexes = np.array([[0.0, 0.0, z[0] - 0.5 * step], [0.0, 0.0, z[-1] + 0.5 * step]])
    points = np.concatenate((ring_points.reshape(-1, 3), apexes))
    start, end = rings * segments, rings * segments + 1
    ring = np.arange(rings - 1)[:, None] * segments
    column = np.arange(segments)[None, :]
    a = ring + column
    b = ring + (column + 1) % segments
    c = a + segments
    d = b + segments
    # Rings go counter-clockwise about +Z: (a, b, d) and (a, d, c) face outward.
    sides = np.concatenate((np.stack((a, b, d), -1).reshape(-1, 3), np.stack((a, d, c), -1).reshape(-1, 3)))
    first = np.arange(segments)
    last = (rings - 1) * segments + first
    bottom = np.stack((np.full(segments, start), (first + 1) % segments, first), -1)
    top = np.stack((np.full(segments, end), last, (rings - 1) * segments + (first + 1) % segments), -1)
    triangles = np.concatenate((sides, bottom, top)).astype(np.int64)
    return MuscleMesh(points, triangles, vertex_normals(points, triangles))


def muscle_mesh(shape: str, length: float, radius: float, *, width_height_ratio: float = 1.0,
                belly_fraction: float = 0.7, rings: int = 17, segments: int = 16) -> MuscleMesh:
    """A closed mesh of ``shape`` (:data:`MESH_SHAPES`) spanning ``length`` m along Z with belly ``radius`` m.

    ``belly_fraction`` (0–1] of the length is belly, the rest tendon split
    evenly between the ends (fusiform); ``rings`` cross-sections and
    ``segments`` points per ring set the resolution.
    """
    if shape not in MESH_SHAPES:
        raise ValueError(f"shape must be one of {MESH_SHAPES}, got {shape!r}")
    if not (length > 0 and radius > 0 and width_height_ratio > 0):
        raise ValueError(f"length, radius and width_height_ratio must be > 0, got {length!r}, {radius!r}, {width_height_ratio!r}")
    half = 0.5 * float(length)
    across = np.sqrt(float(width_height_ratio))
    tendon = TENDON_RADIUS_FRACTION * radius
    u = np.linspace(0.0, 1.0, rings)
    # The end rings sit just inside the ends; the apexes close the tube at ±L/2.
    inset = 0.5 / (rings - 1 + 1.0)
    z = -half + float(length) * (inset + (1.0 - 2.0 * inset) * u)
    if shape == "ellipsoid":
        polar = np.linspace(0.0, np.pi, rings + 2)[1:-1]
        z = -half * np.cos(polar)
        profile = np.sin(polar)
        mesh = _tube(z, radius * across * profile, radius / across * profile, segments)
        apexes = mesh.points.copy()
        apexes[-2:, 2] = (-half, half)
        return MuscleMesh(apexes, mesh.triangles, vertex_normals(apexes, mesh.triangles))
    fraction = float(np.clip(belly_fraction, 0.05, 1.0))
    if shape == "fusiform":
        start = 0.5 * (1.0 - fraction)
        inside = np.clip((u - start) / fraction, 0.0, 1.0)
        profile = np.maximum(np.sin(np.pi * inside) ** 0.75, TENDON_RADIUS_FRACTION)
        width = radius * across * profile
        height = radius / across * profile
        width = np.maximum(width, tendon * across)
        height = np.maximum(height, tendon / across)
    else:
        # Fan: the belly covers the origin side and spreads there to twice its
        # width while flattening; it narrows onto the insertion's tendon.
        inside = np.clip(u / fraction, 0.0, 1.0)
        spread = 1.0 + (1.0 - inside)
        thickness = np.maximum(np.sin(np.pi * (0.15 + 0.85 * inside)) ** 0.6, TENDON_RADIUS_FRACTION)
        taper = np.where(u <= fraction, 1.0, np.maximum(1.0 - (u - fraction) / max(1.0 - fraction, 1e-9), TENDON_RADIUS_FRACTION))
        width = np.maximum(radius * across * spread * taper, tendon * across)
        height = np.maximum(radius / across * thickness * taper / spread, tendon / across)
    mesh = _tube(z, width, height, segments)
    points = mesh.points.copy()
    points[-2:, 2] = (-half, half)
    return MuscleMesh(points, mesh.triangles, vertex_normals(points, mesh.triangles))


def boundary_edges(triangles: np.ndarray) -> int:
    """How many edges of a triangle mesh are not shared by exactly two triangles with opposite directions (0: closed)."""
    triangles = np.asarray(triangles, dtype=np.int64)
    directed = np.concatenate((triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]))
    keys = {tuple(edge) for edge in directed.tolist()}
    unmatched = sum(1 for a, b in keys if (b, a) not in keys)
    return unmatched + (len(directed) - len(keys))
