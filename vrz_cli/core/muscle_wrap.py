"""Muscle paths wrapping over cylinders, ellipsoids and spheres, vectorised over frames.

The path logic follows OpenSim's ``GeometryPath::applyWrapObjects``, so that
lengths agree with OpenSim for the same poses:

* each of a muscle's :class:`~vrz_cli.core.muscle_path.PathWrap` entries, in
  order, is tried on every segment of the current path within its point range
  (segments between the two tangent points of one object excepted); a segment
  whose straight line passes through the object ("mandatory" wrap) is taken at
  once, otherwise the wrap that lengthens the path least;
* the object's two tangent points are inserted into the path, and the
  segment between them is measured along the surface;
* with two or more wrap objects the pass is repeated (at most 8 times) until
  the length changes by less than 0.5 mm.

Surfaces (points in the object's own frame, metres):

* **cylinder** (axis z, centred, ``length`` long): OpenSim's closed-form
  tangent points (preliminary tangents in the plane normal to the axis, slid
  along the axis onto the plane through the two path points and the apex) and
  its helix length ``sqrt((r θ)² + Δz²)``; the quadrant rules decide whether a
  segment wraps and on which side. For paths with several wrap objects,
  OpenSim's tangency refinement too (the helix ends slide along the axis until
  the straight segments meet the helix within 0.1°, at most 100 steps).
* **ellipsoid** and **sphere**: only a segment whose straight line enters the
  surface wraps (as in OpenSim). The wrap lies in the plane through the two
  path points and a surface point c1 chosen as OpenSim does for the path's
  method (``hybrid``: Frans' principal-plane point blended with the fan
  average; ``axial``; ``midpoint``), moved to the allowed side for a
  quadrant; in that plane the section is an ellipse, so the tangent points and
  the arc between them are exact (Gauss–Legendre arc length), the arc being
  OpenSim's near side, or its far side where a one-sided object would turn the
  path back at a tangent point. For a sphere this is the great-circle geodesic.
* **torus**: not wrapped (the segment stays straight); callers may warn.
"""

from __future__ import annotations

import numpy as np

from vrz_cli.core.osim_kinematics import euler_xyz_matrix

NO_WRAP, INSIDE, WRAPPED, MANDATORY = 0, 1, 2, 3
_AXES = {"x": 0, "y": 1, "z": 2}
_MU_BLEND_MIN, _MU_BLEND_MAX = 0.7073, 0.9
_MAX_TANGENCY_ITERATIONS = 100
_TANGENCY_THRESHOLD = np.radians(0.1)
_FAN_SAMPLES = 300
_SV_BOUNDARY_BLEND = 0.3
_GAUSS_NODES, _GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(48)


def _normalize(v: np.ndarray) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    norm = np.sqrt(np.einsum("...i,...i->...", v, v))[..., None]
    return np.divide(v, norm, out=np.zeros_like(v), where=norm > 0)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross products over the last axis (np.cross without its axis bookkeeping, which dominates small calls)."""
    a, b = np.broadcast_arrays(np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64))
    result = np.empty(a.shape)
    result[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    result[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    result[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return result


def _dsign(x: np.ndarray) -> np.ndarray:
    return np.where(x >= 0.0, 1, -1)


def _dot(a, b) -> np.ndarray:
    return np.einsum("...i,...i->...", a, b)


def _closest_on_line(point, line_point, direction):
    """OpenSim's GetClosestPointOnLineToPoint: the point of line (line_point, direction) nearest ``point``."""
    unit = _normalize(np.broadcast_to(direction, np.shape(point)).astype(np.float64))
    t = _dot(point - line_point, unit)
    return line_point + t[..., None] * unit


def _quadrant(wrap) -> tuple[int, int]:
    if wrap.quadrant == "all":
        return 0, 0
    return _AXES[wrap.quadrant[1]], (1 if wrap.quadrant[0] == "+" else -1)


# --------------------------------------------------------------------------- cylinder


def cylinder_wrap(p1: np.ndarray, p2: np.ndarray, radius: float, length: float, quadrant=(0, 0), refine=False):
    """Wrap segments p1→p2 (F, 3), object frame, over a z-axis cylinder.

    Returns ``(status (F,), r1 (F, 3), r2 (F, 3), surface length (F,))``;
    status is :data:`NO_WRAP`, :data:`INSIDE`, :data:`WRAPPED` or
    :data:`MANDATORY` (the straight segment passes through the cylinder).
    ``refine``: OpenSim's tangency refinement, which it applies when the path
    has more than one wrap object.
    """
    axis, sign = quadrant
    constrained = sign != 0
    frames = p1.shape[0]
    r_squared = radius * radius
    dn = np.array([0.0, 0.0, 1.0])
    inside = (p1[:, 0] ** 2 + p1[:, 1] ** 2 < r_squared) | (p2[:, 0] ** 2 + p2[:, 1] ** 2 < r_squared)
    # closest points between the muscle line and the cylinder's axis segment (OpenSim's IntersectLines)
    vec1 = p2 - p1
    mag1 = np.linalg.norm(vec1, axis=-1)
    vec1 = _normalize(vec1)
    start = np.array([0.0, 0.0, -0.5 * length])
    cross = _cross(vec1, dn if length > 0 else np.zeros(3))
    denom = _dot(cross, cross)
    with np.errstate(divide="ignore", invalid="ignore"):
        rows = np.stack([start - p1, np.broadcast_to(dn, p1.shape), cross], axis=1)
        s = np.linalg.det(rows) / denom
        near12 = p1 + s[:, None] * vec1
        rows_t = np.stack([start - p1, vec1, cross], axis=1)
        t = np.linalg.det(rows_t) / denom
        near00 = start + t[:, None] * dn
        s = s / mag1
    hit = (np.sum((near12 - near00) ** 2, axis=-1) < r_squared) & (s > 0.0) & (s < 1.0)
    status = np.full(frames, WRAPPED)
    if not constrained:
        status = np.where(hit, MANDATORY, NO_WRAP)
    p11 = _closest_on_line(p1, np.array([0.0, 0.0, -1.0]), dn)
    p22 = _closest_on_line(p2, np.array([0.0, 0.0, -1.0]), dn)

    def tangents(point, foot):
        vv = point - foot
        distance = np.linalg.norm(vv, axis=-1)
        vv = _normalize(vv)
        with np.errstate(divide="ignore", invalid="ignore"):
            sin_theta = radius / distance
            along = radius * sin_theta
            pp = foot + along[:, None] * vv
            across = np.sqrt(np.maximum(r_squared - along * along, 0.0))
        uu = _cross(dn, vv)
        return pp + across[:, None] * uu, pp - across[:, None] * uu, distance

    r1a, r1b, p11_dist = tangents(p1, p11)
    r2a, r2b, p22_dist = tangents(p2, p22)
    far_side = np.zeros(frames, dtype=bool)
    long_wrap = np.zeros(frames, dtype=bool)
    if constrained:
        on_side = (_dsign(p1[:, axis]) == sign) | (_dsign(p2[:, axis]) == sign)
        crossing = (_dsign(p1[:, axis]) != _dsign(p2[:, axis])) & (_dsign(near12[:, axis]) != sign)
        status = np.where(on_side, np.where(hit, MANDATORY, np.where(crossing, WRAPPED, NO_WRAP)), WRAPPED)
        r1am, r1bm, r2am, r2bm = r1a - p11, r1b - p11, r2a - p22, r2b - p22
        with np.errstate(divide="ignore", invalid="ignore"):
            alpha = np.arccos(np.clip(_dot(r1am, r2bm) / (np.linalg.norm(r1am, axis=-1) * np.linalg.norm(r2bm, axis=-1)), -1, 1))
            beta = np.arccos(np.clip(_dot(r1bm, r2am) / (np.linalg.norm(r1bm, axis=-1) * np.linalg.norm(r2am, axis=-1)), -1, 1))
        a_on, b_on = _dsign(r1a[:, axis]) == sign, _dsign(r1b[:, axis]) == sign
        c_on, d_on = _dsign(r2a[:, axis]) == sign, _dsign(r2b[:, axis]) == sign
        larger = alpha > beta
        # True: (r1a, r2b); False: (r1b, r2a) -- OpenSim's choice among the four tangent points
        choose_ab = np.where(a_on & b_on, ~c_on, np.where(a_on, True, np.where(b_on, False,
                             np.where(c_on, False, np.where(d_on, True, larger)))))
        none_on = ~a_on & ~b_on & ~c_on & ~d_on
        far_side = np.where(none_on, True, np.where(choose_ab, larger, ~larger))
        r1 = np.where(choose_ab[:, None], r1a, r1b)
        r2 = np.where(choose_ab[:, None], r2b, r2a)
        sum_musc = (r1 - p1) + (r2 - p2)
        sum_r = (r1 - p11) + (r2 - p22)
        long_wrap = _dot(sum_r, sum_musc) < 0.0
    else:
        r1am, r1bm, r2am, r2bm = (_normalize(v) for v in (r1a - p11, r1b - p11, r2a - p22, r2b - p22))
        dot1, dot2, dot3, dot4 = _dot(r1am, r2am), _dot(r1am, r2bm), _dot(r1bm, r2am), _dot(r1bm, r2bm)
        pick1 = (dot1 > dot2) & (dot1 > dot3) & (dot1 > dot4)
        pick2 = ~pick1 & (dot2 > dot3) & (dot2 > dot4)
        pick3 = ~pick1 & ~pick2 & (dot3 > dot4)
        r1 = np.where((pick1 | pick2)[:, None], r1a, r1b)
        r2 = np.where((pick1 | pick3)[:, None], r2a, r2b)
    # the apex: the cylinder edge nearest (or, for a far-side wrap, farthest from) the muscle line
    with np.errstate(divide="ignore", invalid="ignore"):
        t = p11_dist / (p11_dist + p22_dist)
    mpt = p1 + t[:, None] * (p2 - p1)
    axispt = _closest_on_line(mpt, np.array([0.0, 0.0, -1.0]), dn)
    normal = _normalize(_cross(_normalize(p1 - axispt), _normalize(p2 - axispt)))
    apex1 = axispt + radius * _normalize(_cross(dn, normal))
    apex2 = axispt + radius * _normalize(_cross(normal, dn))
    nearer1 = np.sum((mpt - apex1) ** 2, axis=-1) < np.sum((mpt - apex2) ** 2, axis=-1)
    apex = np.where((nearer1 != far_side)[:, None], apex1, apex2)
    # slide the tangent points along the axis onto the plane through p1, p2 and the apex
    plane = _normalize(_cross(_normalize(p1 - apex), _normalize(p2 - apex)))
    d = -_dot(p1, plane)
    r1 = _slide(r1, plane, d, dn, p11, p22, p22)
    r2 = _slide(r2, plane, d, dn, p22, p11, p11)
    half = length / 2.0
    beyond = ((r1[:, 2] < -half) | (r1[:, 2] > half)) & ((r2[:, 2] < -half) | (r2[:, 2] > half))
    status = np.where(inside, INSIDE, np.where(beyond & (status >= WRAPPED), NO_WRAP, status))
    surface, _ = _helix(r1, r2, radius, long_wrap)
    if refine:
        # with several wrap objects on the path, OpenSim slides the helix ends along the axis until the
        # straight segments meet the helix tangentially (within 0.1°), at most 100 times
        r1, r2 = r1.copy(), r2.copy()
        todo = np.flatnonzero((status >= WRAPPED) & (np.floor(surface / 0.002) >= 2))
        for _ in range(_MAX_TANGENCY_ITERATIONS):
            if todo.size == 0:
                break
            length, spiral = _helix(r1[todo], r2[todo], radius, long_wrap[todo])
            segments = np.floor(length / 0.002)
            step = 1.0 / np.maximum(segments, 1.0)
            moved1, new1 = _adjust_tangent(p1[todo], r1[todo], spiral(step))
            moved2, new2 = _adjust_tangent(p2[todo], r2[todo], spiral(1.0 - step))
            moved = (moved1 | moved2) & (segments >= 2)
            r1[todo] = np.where((moved & moved1)[:, None], new1, r1[todo])
            r2[todo] = np.where((moved & moved2)[:, None], new2, r2[todo])
            todo = todo[moved]
        surface, _ = _helix(r1, r2, radius, long_wrap)
    return status, r1, r2, surface


def _helix(r1, r2, radius, long_wrap):
    """Length (F,) of the helix from r1 to r2 round a z-axis cylinder, and its point at parameter t (F,)."""
    dn = np.array([0.0, 0.0, 1.0])
    r1_axis = _closest_on_line(r1, np.array([0.0, 0.0, -1.0]), dn)
    r2_axis = _closest_on_line(r2, np.array([0.0, 0.0, -1.0]), dn)
    axial_vec = r2_axis - r1_axis
    uu, vv = (r1 - r1_axis) / radius, (r2 - r2_axis) / radius
    with np.errstate(divide="ignore", invalid="ignore"):
        theta = np.arccos(np.clip(_dot(uu, vv) / (np.linalg.norm(uu, axis=-1) * np.linalg.norm(vv, axis=-1)), -1, 1))
    theta = np.where(long_wrap, 2.0 * np.pi - theta, theta)
    length = np.sqrt((radius * theta) ** 2 + _dot(axial_vec, axial_vec))
    axis = _normalize(_cross(uu, vv))
    sense = np.where(long_wrap, -1.0, 1.0)

    def point(t):
        angle = sense * t * theta
        c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
        # uu turned by angle about axis (Rodrigues), then out to the radius and along the axis
        turned = uu * c + _cross(axis, uu) * s + axis * _dot(axis, uu)[:, None] * (1.0 - c)
        return r1_axis + radius * turned + t[:, None] * axial_vec

    return length, point


def _adjust_tangent(point, r, wrap_point):
    """OpenSim's tangency step: whether r must slide along the axis, and where to."""
    dn = np.array([0.0, 0.0, 1.0])
    alpha = np.arccos(np.clip(_normalize(r - point) @ dn, -1.0, 1.0))
    omega = np.arccos(np.clip(_normalize(wrap_point - r) @ dn, -1.0, 1.0))
    moved = np.abs(alpha - omega) > _TANGENCY_THRESHOLD
    # where the line point→wrap_point crosses the axis-parallel line through r, seen from that line
    foot_point = r + ((point - r) @ dn)[:, None] * dn
    foot_wrap = r + ((wrap_point - r) @ dn)[:, None] * dn
    crossing = _line_line_second(point, wrap_point, foot_point, foot_wrap)
    new = r + 1.5 * (crossing - r)
    ok = np.all(np.isfinite(new), axis=-1)
    return moved & ok, np.where(ok[:, None], new, r)


def _line_line_second(p1, p2, p3, p4):
    """The point of line p3→p4 nearest line p1→p2 (OpenSim's IntersectLines, second result)."""
    vec1 = _normalize(p2 - p1)
    vec2 = p4 - p3
    mag2 = np.linalg.norm(vec2, axis=-1)
    vec2 = _normalize(vec2)
    cross = _cross(vec1, vec2)
    denominator = _dot(cross, cross)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = _dot(p3 - p1, _cross(vec1, cross)) / denominator  # det of the rows (p3 - p1, vec1, cross)
    result = p3 + t[:, None] * vec2
    return np.where((denominator > 1e-20)[:, None] & (mag2 > 0)[:, None], result, np.nan)


def _slide(r, plane, d, dn, own_foot, other_foot, direction):
    """Move tangent point ``r`` along the axis direction onto the plane (OpenSim's IntersectLineSegPlane step)."""
    low, high = r - 10.0 * dn, r + 10.0 * dn
    vec = high - low
    dotprod = _dot(vec, plane)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (-d - _dot(plane, low)) / dotprod
    intersects = (np.abs(dotprod) >= 1e-5) & (t >= -1e-5) & (t <= 1.0 + 1e-5)
    point = low + t[:, None] * vec
    # OpenSim passes the other foot point as the line direction here; reproduced for equal results
    foot = _closest_on_line(point, own_foot, direction)
    accept = intersects & (np.sum((foot - other_foot) ** 2, axis=-1) < np.sum((own_foot - other_foot) ** 2, axis=-1))
    return np.where(accept[:, None], point, r)


# --------------------------------------------------------------------------- ellipsoid and sphere


def _closest_surface_point(q: np.ndarray, a: np.ndarray, drop: int | None = None) -> np.ndarray:
    """The point of ellipsoid sum((x/a)²) = 1 nearest each point q (…, 3).

    With ``drop``, the nearest point of the section where coordinate ``drop`` is q's (OpenSim's
    special-case axis: a 2-D point-to-ellipse problem). Solved for the Lagrange multiplier λ,
    x_i = q_i a_i² / (a_i² + λ), by safeguarded Newton on the convex decreasing
    g(λ) = Σ (q_i a_i / (a_i² + λ))² − 1, component arrays throughout (this runs on every fan sample).
    """
    q = np.asarray(q, dtype=np.float64)
    shape = q.shape[:-1]
    axes = [i for i in range(3) if i != drop]
    scale = 1.0
    if drop is not None:
        # the section through q's coordinate ``drop`` has its semi-axes shrunk by sqrt(1 - (q_d / a_d)²)
        scale = np.sqrt(np.maximum(1.0 - (q[..., drop] / a[drop]) ** 2, 1e-300))
    semi = [a[i] * scale for i in axes]
    a2 = [s_ * s_ for s_ in semi]
    components = [q[..., i] for i in axes]
    qa2 = [(c * s_) ** 2 for c, s_ in zip(components, semi)]
    inside = sum((c / s_) ** 2 for c, s_ in zip(components, semi)) <= 1.0
    smallest = np.minimum.reduce([np.broadcast_to(v, shape) for v in a2])
    largest = np.maximum.reduce([np.broadcast_to(v, shape) for v in a2])
    low = np.where(inside, -smallest * (1.0 - 1e-15), 0.0)
    high = np.where(inside, 0.0, np.sqrt(sum(qa2)) + largest)
    lam = np.where(inside, 0.0, 0.5 * high)
    for _ in range(20):
        g = -1.0
        slope = 0.0
        for term, square in zip(qa2, a2):
            inverse = 1.0 / (square + lam)
            value = term * inverse * inverse
            g = g + value
            slope = slope - 2.0 * value * inverse
        if np.all(np.abs(g) < 1e-12):
            break
        positive = g > 0.0
        low = np.where(positive, lam, low)
        high = np.where(positive, high, lam)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = lam - g / slope
        lam = np.where((step > low) & (step < high), step, 0.5 * (low + high))
    result = q.copy()
    norm = 0.0
    for index, (i, c, square, s_) in enumerate(zip(axes, components, a2, semi)):
        result[..., i] = c * square / (square + lam)
        norm = norm + (result[..., i] / s_) ** 2
    norm = np.sqrt(norm)
    for i in axes:
        result[..., i] = result[..., i] / norm
    return result


def _hybrid_c1(r1, r1r2, a, method: str):
    """OpenSim's choice of the surface point c1 that, with the two path points, sets the wrapping plane.

    ``hybrid`` blends Frans' technique (the chord's crossing of the principal plane most
    perpendicular to it, nearest section point) with the fan technique (the mean direction from
    chord points to their nearest surface points); ``axial`` is Frans' only; ``midpoint`` the
    surface point nearest the chord's middle. Returns c1 (F, 3) and the fan weight (F,), -inf
    when the fan was not used. Coordinates are OpenSim's normalised ones (ellipsoid size ~1).
    """
    frames = r1.shape[0]
    if method == "midpoint":
        return _closest_surface_point(r1 + 0.5 * r1r2, a), np.full(frames, -np.inf)
    mu = np.abs(_normalize(-r1r2))
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -r1 / r1r2  # where the chord crosses each principal plane
    best = np.argmax(mu, axis=1)
    rows = np.arange(frames)
    t_best = t[rows, best]
    sv = r1 + np.nan_to_num(t_best)[:, None] * r1r2
    frans = np.empty((frames, 3))
    for axis in range(3):
        chosen = best == axis
        if chosen.any():
            frans[chosen] = _closest_surface_point(sv[chosen], a, drop=axis)
    mu_best = mu[rows, best]
    if method == "hybrid":
        blend = np.where((t_best < 0.0) | (t_best > 1.0), 0.0,
                         np.where(t_best < _SV_BOUNDARY_BLEND, t_best / _SV_BOUNDARY_BLEND,
                                  np.where(t_best > 1.0 - _SV_BOUNDARY_BLEND, (1.0 - t_best) / _SV_BOUNDARY_BLEND, 1.0)))
        adjust = (mu_best > _MU_BLEND_MIN) & (blend < 1.0)
        mu_best = np.where(adjust, _MU_BLEND_MIN + blend * (mu_best - _MU_BLEND_MIN), mu_best)
    c1 = frans.copy()
    fan_weight = np.full(frames, -np.inf)
    if method != "hybrid":
        return c1, fan_weight
    fan = mu_best < _MU_BLEND_MAX
    if fan.any():
        samples = np.arange(1, _FAN_SAMPLES - 1) / _FAN_SAMPLES
        chord = r1[fan, None, :] + samples[None, :, None] * r1r2[fan, None, :]
        blades = _normalize(_closest_surface_point(chord, a) - chord).sum(axis=1)
        middle = r1[fan] + 0.5 * r1r2[fan]
        fan_point = _closest_surface_point(middle + _normalize(blades), a)
        tt = (mu_best[fan] - _MU_BLEND_MIN) / (_MU_BLEND_MAX - _MU_BLEND_MIN)
        pure = mu_best[fan] <= _MU_BLEND_MIN
        blended = _closest_surface_point(tt[:, None] * frans[fan] + (1.0 - tt[:, None]) * fan_point, a)
        c1[fan] = np.where(pure[:, None], fan_point, blended)
        fan_weight[fan] = np.where(pure, 1.0, 1.0 - tt)
    # OpenSim uses mu (after the boundary blend) again for the quadrant flip
    return c1, np.where(np.isinf(fan_weight), 1.0 - (mu_best - _MU_BLEND_MIN) / (_MU_BLEND_MAX - _MU_BLEND_MIN),
                        fan_weight)


def ellipsoid_wrap(p1: np.ndarray, p2: np.ndarray, semi_axes, quadrant=(0, 0), method: str = "hybrid"):
    """Wrap segments p1→p2 (F, 3), object frame, over an origin-centred ellipsoid; returns as :func:`cylinder_wrap`."""
    a_metres = np.asarray(semi_axes, dtype=np.float64)
    # OpenSim's normalisation (the ellipsoid's mean semi-axis becomes 1); lengths are scaled back at the end
    factor = 3.0 / a_metres.sum()
    a = a_metres * factor
    p1, p2 = p1 * factor, p2 * factor
    axis, sign = quadrant
    frames = p1.shape[0]
    p1e = np.sum((p1 / a) ** 2, axis=-1) - 1.0
    p2e = np.sum((p2 / a) ** 2, axis=-1) - 1.0
    inside = (p1e < -1e-4) | (p2e < -1e-4)
    collinear = np.abs(_dot(_normalize(p1), _normalize(p2)) - 1.0) < 1e-4
    p1p2 = p1 - p2
    f1, f2 = p1p2 / a, p2 / a
    aa, bb, cc = _dot(f1, f1), 2.0 * _dot(f1, f2), _dot(f2, f2) - 1.0
    disc = bb * bb - 4.0 * aa * cc
    root = np.sqrt(np.maximum(disc, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        l1, l2 = (-bb + root) / (2.0 * aa), (-bb - root) / (2.0 * aa)
    crosses = (disc >= 0.0) & (l1 > 0.0) & (l1 < 1.0) & (l2 > 0.0) & (l2 < 1.0)
    status = np.where(inside, INSIDE, np.where(~collinear & crosses, MANDATORY, NO_WRAP))
    r1, r2, surface = p1.copy(), p2.copy(), np.zeros(frames)
    wrapping = np.flatnonzero(status == MANDATORY)
    if wrapping.size:
        w1, w2 = p1[wrapping], p2[wrapping]
        chord_start = w2 + l1[wrapping, None] * p1p2[wrapping]
        chord_end = w2 + l2[wrapping, None] * p1p2[wrapping]
        c1, fan_weight = _hybrid_c1(chord_start, chord_end - chord_start, a, method)
        if sign != 0:
            # c1 on the forbidden side: mirrored, and pulled towards the boundary plane by the fan weight
            wrong = _dsign(c1[:, axis]) != sign
            weight = np.minimum(fan_weight, 1.0)
            flipped = c1.copy()
            flipped[:, axis] = -flipped[:, axis]
            pulled = flipped.copy()
            pulled[:, axis] = pulled[:, axis] * (1.0 - weight)
            flipped = np.where((weight > 0.0)[:, None], _closest_surface_point(pulled, a), flipped)
            c1 = np.where(wrong[:, None], flipped, c1)
        r1[wrapping], r2[wrapping], surface[wrapping] = _planar_wrap(w1, w2, c1, a, sign != 0, factor)
    return status, r1 / factor, r2 / factor, surface / factor


def _planar_wrap(p1, p2, c1, a, constrained, factor):
    """Tangent points and arc length of the wrap in the plane through p1, p2, c1 (F, 3), ellipsoid semi-axes a.

    The arc is OpenSim's near side (the one turning less than half a turn about the point where the
    plane meets the ellipsoid axis most normal to it), or for a one-sided object the far side when the
    near one would leave a tangent point back towards its path point.
    """
    normal = _normalize(_cross(p1 - p2, p1 - c1))
    e1 = _normalize(p2 - p1)
    e2 = _cross(normal, e1)
    basis = np.stack([e1, e2], axis=-1)  # (F, 3, 2)
    inverse_a2 = 1.0 / (a * a)
    # section conic in plane coordinates w about origin p1: w^T Q w + 2 b·w + c = 0
    q = np.einsum("fia,i,fib->fab", basis, inverse_a2, basis)
    b = np.einsum("fia,i,fi->fa", basis, inverse_a2, p1)
    c = np.sum(p1 * p1 * inverse_a2, axis=-1) - 1.0
    q_inverse = np.linalg.inv(q)
    centre = -np.einsum("fab,fb->fa", q_inverse, b)
    k = np.einsum("fa,fab,fb->f", b, q_inverse, b) - c
    conic = q / np.maximum(k, 1e-300)[:, None, None]  # ellipse (w - centre)^T conic (w - centre) = 1
    values, vectors = np.linalg.eigh(conic)
    semi = 1.0 / np.sqrt(np.maximum(values, 1e-300))  # (F, 2) semi-axes of the section

    def to_circle(point3):
        w = np.einsum("fia,fi->fa", basis, point3 - p1) - centre
        return np.einsum("fab,fa->fb", vectors, w) / semi

    def from_circle(theta):
        u = np.stack([np.cos(theta), np.sin(theta)], axis=-1) * semi
        w = np.einsum("fab,fb->fa", vectors, u) + centre
        return p1 + np.einsum("fia,fa->fi", basis, w)

    u1, u2, uc = to_circle(p1), to_circle(p2), to_circle(c1)
    side = np.sign(_cross2(u2 - u1, uc - u1))

    def tangent_angle(u):
        distance = np.linalg.norm(u, axis=-1)
        delta = np.arccos(np.clip(1.0 / np.maximum(distance, 1.0), -1.0, 1.0))
        phi = np.arctan2(u[:, 1], u[:, 0])
        plus, minus = phi + delta, phi - delta
        plus_point = np.stack([np.cos(plus), np.sin(plus)], axis=-1)
        choose_plus = np.sign(_cross2(u2 - u1, plus_point - u1)) == side
        return np.where(choose_plus, plus, minus)

    theta1, theta2 = tangent_angle(u1), tangent_angle(u2)
    r1, r2 = from_circle(theta1), from_circle(theta2)
    # the plane's crossing of the coordinate axis most normal to it: arcs are turned about this point
    imax = np.argmax(np.abs(normal), axis=1)
    rows = np.arange(p1.shape[0])
    pivot = np.zeros_like(p1)
    pivot[rows, imax] = _dot(normal, c1) / normal[rows, imax]
    ua = to_circle(pivot)
    turn = np.sign(_cross2(np.stack([np.cos(theta1), np.sin(theta1)], -1) - ua,
                           np.stack([np.cos(theta2), np.sin(theta2)], -1) - ua))
    turn = np.where(turn == 0, 1.0, turn)
    sweep = turn * np.mod(turn * (theta2 - theta1), 2.0 * np.pi)
    chord = np.linalg.norm(r2 - r1, axis=-1) / factor
    if constrained:
        step = sweep * np.minimum(1.0, 0.001 / np.maximum(chord, 1e-12))  # OpenSim's first ~1 mm surface step
        w1, w2 = from_circle(theta1 + step), from_circle(theta2 - step)
        wrong = ((_dot(_normalize(p1 - r1), _normalize(w1 - r1)) > 0.0)
                 | (_dot(_normalize(p2 - r2), _normalize(w2 - r2)) > 0.0)) & (chord >= 0.002)
        sweep = np.where(wrong, sweep - np.sign(sweep) * 2.0 * np.pi, sweep)
    nodes = theta1[:, None] + 0.5 * (_GAUSS_NODES + 1.0)[None, :] * sweep[:, None]
    speed = np.sqrt((semi[:, :1] * np.sin(nodes)) ** 2 + (semi[:, 1:] * np.cos(nodes)) ** 2)
    surface = 0.5 * np.abs(sweep) * (speed @ _GAUSS_WEIGHTS)
    # OpenSim takes the chord for tangent points under 1 mm apart
    surface = np.where(chord < 0.001, chord * factor, surface)
    return r1, r2, surface


def _cross2(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


# --------------------------------------------------------------------------- paths


def wrap_object_frames(wrap, joint_world: np.ndarray, joint_index: int) -> tuple[np.ndarray, np.ndarray]:
    """World rotation (F, 3, 3) and origin (F, 3) of a wrap object's own frame."""
    rotation = euler_xyz_matrix(wrap.rotation)
    world_rotation = joint_world[:, joint_index, :3, :3] @ rotation
    origin = joint_world[:, joint_index, :3, :3] @ np.asarray(wrap.translation, float) + joint_world[:, joint_index, :3, 3]
    return world_rotation, origin


def wrap_segment(wrap, rotation, origin, p1, p2, method: str = "hybrid", refine: bool = False):
    """Wrap world segments p1→p2 (F, 3) over ``wrap`` placed at (rotation, origin); tangent points in world space."""
    local1 = np.einsum("fji,fj->fi", rotation, p1 - origin)
    local2 = np.einsum("fji,fj->fi", rotation, p2 - origin)
    quadrant = _quadrant(wrap)
    if wrap.kind == "cylinder":
        status, r1, r2, surface = cylinder_wrap(local1, local2, wrap.radius, wrap.length, quadrant, refine)
    elif wrap.kind in ("ellipsoid", "sphere"):
        axes = wrap.dimensions if wrap.kind == "ellipsoid" else (wrap.radius,) * 3
        status, r1, r2, surface = ellipsoid_wrap(local1, local2, axes, quadrant, method)
    else:
        frames = p1.shape[0]
        return np.full(frames, NO_WRAP), p1, p2, np.zeros(frames)
    if not wrap.active:
        status = np.full_like(status, NO_WRAP)
    to_world = lambda r: np.einsum("fij,fj->fi", rotation, r) + origin  # noqa: E731
    return status, to_world(r1), to_world(r2), surface


def wrapped_lengths(musculature, joint_world: np.ndarray, filled: np.ndarray, active: np.ndarray,
                    lengths: np.ndarray, slices) -> np.ndarray:
    """``lengths`` (F, M) with each wrapping muscle's column replaced by its wrapped path length.

    ``slices[m]`` is muscle ``m``'s range on the point axis of ``filled``/``active``
    (``muscle_path.muscle_point_slices``).
    """
    lengths = lengths.copy()
    frames_by_wrap = {}
    for index, line in enumerate(musculature.action_lines):
        if not line.wraps:
            continue
        wraps = []
        for path_wrap in line.wraps:
            wrap = musculature.wrap_object(path_wrap.wrap_object)
            if wrap.name not in frames_by_wrap:
                frames_by_wrap[wrap.name] = wrap_object_frames(wrap, joint_world, musculature.joint_index(wrap.segment))
            wraps.append((path_wrap, wrap, *frames_by_wrap[wrap.name]))
        lengths[:, index] = _muscle_length(filled[:, slices[index]], active[:, slices[index]], wraps)
    return lengths


def _muscle_length(points: np.ndarray, active: np.ndarray, wraps) -> np.ndarray:
    """Wrapped length (F,) of one muscle: points (F, n, 3) world, active (F, n), wraps [(PathWrap, WrapObject, R, o)]."""
    frames, count, _ = points.shape
    capacity = count + 2 * len(wraps)
    # the current path per frame: active points first (order kept), then room for tangent points
    order = np.argsort(~active, axis=1, kind="stable")
    nodes = np.zeros((frames, capacity, 3))
    nodes[:, :count] = np.take_along_axis(points, order[..., None], axis=1)
    source = np.full((frames, capacity), -1)
    source[:, :count] = np.where(np.take_along_axis(active, order, axis=1), order, -1)
    owner = np.full((frames, capacity), -1)  # wrap index of a tangent point, -1 for path points
    arc = np.zeros((frames, capacity))  # surface length ending at a wrap's second tangent point
    size = active.sum(axis=1)
    rows = np.arange(frames)
    state = [nodes, source, owner, arc, size]

    def apply(w, mask):
        """Wrap ``w`` on the frames of ``mask``; returns the status of the last segment each frame tried."""
        path_wrap, wrap, rotation, origin = wraps[w]
        nodes, source, owner, arc, size = _remove(*state, w, mask)
        first, last_point = path_wrap.range
        first = 0 if first < 1 else first - 1
        last_point = count - 1 if last_point < 1 else last_point - 1
        in_range = (source >= first) & (source <= last_point)
        start = np.where(in_range.any(axis=1), np.argmax(in_range, axis=1), -1)
        end = np.where(in_range.any(axis=1), capacity - 1 - np.argmax(in_range[:, ::-1], axis=1), -1)
        best_k = np.full(frames, -1)
        best = [np.zeros((frames, 3)), np.zeros((frames, 3)), np.zeros(frames)]
        minimum = np.full(frames, np.inf)
        result = np.full(frames, NO_WRAP)
        done = ~mask | (start < 0)
        for k in range(capacity - 1):
            candidate = ~done & (k >= start) & (k < end) & (k + 1 < size)
            candidate &= ~((owner[:, k] >= 0) & (owner[:, k] == owner[:, k + 1]))
            if not candidate.any():
                continue
            rows_k = np.flatnonzero(candidate)  # only the frames that try this segment
            p1, p2 = nodes[rows_k, k], nodes[rows_k, k + 1]
            status, r1, r2, surface = wrap_segment(wrap, rotation[rows_k], origin[rows_k], p1, p2,
                                                   path_wrap.method, len(wraps) > 1)
            result[rows_k] = status
            change = (np.linalg.norm(r1 - p1, axis=-1) + surface + np.linalg.norm(p2 - r2, axis=-1)
                      - np.linalg.norm(p2 - p1, axis=-1))
            take = (status == MANDATORY) | ((status == WRAPPED) & (change < minimum[rows_k]))
            chosen = rows_k[take]
            minimum[chosen] = np.where(status[take] == WRAPPED, change[take], minimum[chosen])
            best_k[chosen] = k
            best[0][chosen], best[1][chosen], best[2][chosen] = r1[take], r2[take], surface[take]
            done[rows_k[status == MANDATORY]] = True
        insert = best_k >= 0
        if insert.any():
            nodes, source, owner, arc, size = _insert(nodes, source, owner, arc, size, best_k + 1, insert, w,
                                                      best, rows)
        state[:] = [nodes, source, owner, arc, size]
        return result

    iterations = 1 if len(wraps) < 2 else 8
    running = np.ones(frames, dtype=bool)
    swapped = np.zeros(frames, dtype=bool)  # OpenSim's per-path swap of the first two wrap objects
    last = np.full(frames, np.inf)
    for iteration in range(iterations):
        results = []
        for position in range(len(wraps)):
            result = np.full(frames, NO_WRAP)
            for w in {position, 1 - position} if position < 2 and swapped.any() else {position}:
                at_position = np.where(swapped, 1 - position, position) if position < 2 else position
                mask = running & (at_position == w)
                if mask.any():
                    outcome = apply(w, mask)
                    result = np.where(mask, outcome, result)
            results.append(result)
        length = _node_length(state[0], state[2], state[3], state[4])
        converged = np.abs(length - last) < 0.0005
        last = np.where(running, length, last)
        running &= ~converged
        if iteration == 0 and len(wraps) > 1:
            # a first object that missed and a second whose segment started inside it: OpenSim tries them
            # the other way round, taking the first object's tangent points out of the path
            swap = running & (results[0] == NO_WRAP) & (results[1] == INSIDE)
            if swap.any():
                swapped |= swap
                state[:] = list(_remove(*state, 0, swap))
        if not running.any():
            break
    return last


def _remove(nodes, source, owner, arc, size, w, mask):
    hit = (owner == w) & mask[:, None]
    if not hit.any():
        return nodes, source, owner, arc, size
    keep = ~hit
    order = np.argsort(~keep, axis=1, kind="stable")
    take = lambda a: np.take_along_axis(a, order if a.ndim == 2 else order[..., None], axis=1)  # noqa: E731
    nodes, source, owner, arc = take(nodes), take(source), take(owner), take(arc)
    size = size - hit.sum(axis=1)
    tail = np.arange(nodes.shape[1])[None, :] >= size[:, None]
    source = np.where(tail, -1, source)
    owner = np.where(tail, -1, owner)
    arc = np.where(tail, 0.0, arc)
    return nodes, source, owner, arc, size


def _insert(nodes, source, owner, arc, size, at, mask, w, best, rows):
    capacity = nodes.shape[1]
    position = np.arange(capacity)[None, :]
    at = np.where(mask, at, capacity)[:, None]
    shifted = np.clip(np.where(position >= at + 2, position - 2, position), 0, capacity - 1)
    take = lambda a: np.take_along_axis(a, shifted if a.ndim == 2 else shifted[..., None], axis=1)  # noqa: E731
    nodes, source, owner, arc = take(nodes), take(source), take(owner), take(arc)
    first, second = (position == at), (position == at + 1)
    nodes = np.where(first[..., None], best[0][:, None], np.where(second[..., None], best[1][:, None], nodes))
    source = np.where(first | second, -1, source)
    owner = np.where(first | second, w, owner)
    arc = np.where(first, 0.0, np.where(second, best[2][:, None], arc))
    return nodes, source, owner, arc, size + 2 * mask


def _node_length(nodes, owner, arc, size):
    capacity = nodes.shape[1]
    step = np.linalg.norm(np.diff(nodes, axis=1), axis=-1)
    surface = (owner[:, 1:] >= 0) & (owner[:, 1:] == owner[:, :-1])
    step = np.where(surface, arc[:, 1:], step)
    valid = np.arange(1, capacity)[None, :] < size[:, None]
    return np.sum(np.where(valid, step, 0.0), axis=1)
