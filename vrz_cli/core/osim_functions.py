"""The scalar functions of OpenSim models, evaluated with numpy over arrays of coordinate values.

OpenSim drives joint axes (``TransformAxis``) and moving path points with
functions of one generalised coordinate. :class:`Function` holds one of the
kinds below and :func:`evaluate` computes it elementwise; the results match
OpenSim 4's ``calcValue`` to rounding (tests/core/test_osim_functions.py):

* ``constant``: ``value``;
* ``linear``: ``coefficients = (slope, intercept)``, ``slope * x + intercept``;
* ``polynomial``: ``coefficients`` highest power first (OpenSim's order);
* ``spline``: OpenSim's ``SimmSpline``, the Forsythe–Malcolm–Moler natural
  cubic spline with third-derivative end conditions from divided differences,
  linear beyond the ends (slope of the end knot);
* ``piecewise_linear``: linear between knots, extended by the end segments;
* ``multiplier``: ``scale * inner(x)`` (``MultiplierFunction``).

Units are those of the axis the function drives: radians for rotations,
metres for translations and path point coordinates; x is the coordinate value
(radians or metres).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

FUNCTION_KINDS = ("constant", "linear", "polynomial", "spline", "piecewise_linear", "multiplier")

# OpenSim's SimmSpline guards knot spacing with this value (its TINY_NUMBER).
_TINY = 1e-7


@dataclass(frozen=True)
class Function:
    """One OpenSim function of a single coordinate (see the module docstring for the kinds)."""

    kind: str
    value: float = 0.0
    coefficients: tuple[float, ...] = ()
    x: tuple[float, ...] = ()
    y: tuple[float, ...] = ()
    scale: float = 1.0
    inner: "Function | None" = None
    # Spline coefficients (b, c, d per knot), computed once from x and y.
    _spline: tuple | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        if self.kind not in FUNCTION_KINDS:
            raise ValueError(f"unknown function kind {self.kind!r}; known: {', '.join(FUNCTION_KINDS)}")
        if self.kind in ("spline", "piecewise_linear"):
            if len(self.x) != len(self.y) or len(self.x) < 2:
                raise ValueError(f"a {self.kind} needs at least two (x, y) knots of equal count, "
                                 f"got {len(self.x)} x and {len(self.y)} y")
            if np.any(np.diff(np.asarray(self.x, float)) < 0):
                raise ValueError(f"{self.kind} knots must be in increasing x, got {self.x!r}")
        if self.kind == "linear" and len(self.coefficients) != 2:
            raise ValueError(f"a linear function needs 2 coefficients (slope, intercept), got {self.coefficients!r}")
        if self.kind == "multiplier" and self.inner is None:
            raise ValueError("a multiplier function needs an inner function")
        if self.kind == "spline" and self._spline is None:
            object.__setattr__(self, "_spline", _simm_coefficients(np.asarray(self.x, float), np.asarray(self.y, float)))

    @property
    def is_constant(self) -> bool:
        """Whether the value does not depend on x."""
        if self.kind == "multiplier":
            return self.scale == 0.0 or self.inner.is_constant
        return self.kind == "constant"


def constant(value: float) -> Function:
    return Function("constant", value=float(value))


def evaluate(function: Function, x) -> np.ndarray:
    """``function`` at coordinate values ``x`` (any shape), float64 of the same shape."""
    x = np.asarray(x, dtype=np.float64)
    kind = function.kind
    if kind == "constant":
        return np.full(x.shape, function.value)
    if kind == "linear":
        slope, intercept = function.coefficients
        return slope * x + intercept
    if kind == "polynomial":
        result = np.zeros(x.shape)
        for coefficient in function.coefficients:
            result = result * x + coefficient
        return result
    if kind == "multiplier":
        return function.scale * evaluate(function.inner, x)
    knots = np.asarray(function.x, float)
    values = np.asarray(function.y, float)
    if kind == "piecewise_linear":
        return _piecewise_linear(knots, values, x)
    return _simm_evaluate(knots, values, function._spline, x)


def _piecewise_linear(knots: np.ndarray, values: np.ndarray, x: np.ndarray) -> np.ndarray:
    slopes = np.diff(values) / np.maximum(np.diff(knots), _TINY)
    segment = np.clip(np.searchsorted(knots, x, side="right") - 1, 0, len(knots) - 2)
    return values[segment] + slopes[segment] * (x - knots[segment])


def _simm_coefficients(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """b, c, d of OpenSim's ``SimmSpline::calcCoefficients`` (same operations, same order)."""
    n = len(x)
    b = np.zeros(n)
    c = np.zeros(n)
    d = np.zeros(n)
    if n == 2:
        t = max(_TINY, x[1] - x[0])
        b[:] = (y[1] - y[0]) / t
        return b, c, d
    nm1, nm2 = n - 1, n - 2
    d[0] = max(_TINY, x[1] - x[0])
    c[1] = (y[1] - y[0]) / d[0]
    for i in range(1, nm1):
        d[i] = max(_TINY, x[i + 1] - x[i])
        b[i] = 2.0 * (d[i - 1] + d[i])
        c[i + 1] = (y[i + 1] - y[i]) / d[i]
        c[i] = c[i + 1] - c[i]
    b[0] = -d[0]
    b[nm1] = -d[nm2]
    c[0] = 0.0
    c[nm1] = 0.0
    if n > 3:
        d31 = max(_TINY, x[3] - x[1])
        d20 = max(_TINY, x[2] - x[0])
        d1 = max(_TINY, x[nm1] - x[n - 3])
        d2 = max(_TINY, x[nm2] - x[n - 4])
        d30 = max(_TINY, x[3] - x[0])
        d3 = max(_TINY, x[nm1] - x[n - 4])
        c[0] = c[2] / d31 - c[1] / d20
        c[nm1] = c[nm2] / d1 - c[n - 3] / d2
        c[0] = c[0] * d[0] * d[0] / d30
        c[nm1] = -c[nm1] * d[nm2] * d[nm2] / d3
    for i in range(1, n):
        t = d[i - 1] / b[i - 1]
        b[i] -= t * d[i - 1]
        c[i] -= t * c[i - 1]
    c[nm1] /= b[nm1]
    for j in range(nm1):
        i = nm2 - j
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i]
    b[nm1] = (y[nm1] - y[nm2]) / d[nm2] + d[nm2] * (c[nm2] + 2.0 * c[nm1])
    for i in range(nm1):
        b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i])
        d[i] = (c[i + 1] - c[i]) / d[i]
        c[i] *= 3.0
    c[nm1] *= 3.0
    d[nm1] = d[nm2]
    return b, c, d


def _simm_evaluate(x: np.ndarray, y: np.ndarray, coefficients, at: np.ndarray) -> np.ndarray:
    b, c, d = coefficients
    n = len(x)
    k = np.clip(np.searchsorted(x, at, side="right") - 1, 0, n - 1)
    dx = at - x[k]
    inside = y[k] + dx * (b[k] + dx * (c[k] + dx * d[k]))
    below = y[0] + (at - x[0]) * b[0]
    above = y[n - 1] + (at - x[n - 1]) * b[n - 1]
    return np.where(at < x[0], below, np.where(at > x[n - 1], above, inside))


def to_dict(function: Function) -> dict:
    """A JSON-ready description of ``function`` (inverse of :func:`from_dict`)."""
    data: dict = {"kind": function.kind}
    if function.kind == "constant":
        data["value"] = function.value
    elif function.kind in ("linear", "polynomial"):
        data["coefficients"] = list(function.coefficients)
    elif function.kind in ("spline", "piecewise_linear"):
        data["x"], data["y"] = list(function.x), list(function.y)
    else:
        data["scale"], data["inner"] = function.scale, to_dict(function.inner)
    return data


def from_dict(data, depth: int = 0) -> Function:
    """The :class:`Function` described by ``data``; ValueError for anything malformed."""
    if not isinstance(data, dict) or depth > 8:
        raise ValueError(f"a function must be an object with a 'kind', got {str(data)[:60]!r}")
    kind = data.get("kind")

    def numbers(key):
        values = data.get(key, [])
        if not isinstance(values, list) or not all(isinstance(v, (int, float)) for v in values):
            raise ValueError(f"{kind} function: {key!r} must be a list of numbers")
        return tuple(float(v) for v in values)

    if kind == "constant":
        return Function("constant", value=float(data.get("value", 0.0)))
    if kind in ("linear", "polynomial"):
        return Function(kind, coefficients=numbers("coefficients"))
    if kind in ("spline", "piecewise_linear"):
        return Function(kind, x=numbers("x"), y=numbers("y"))
    if kind == "multiplier":
        return Function("multiplier", scale=float(data.get("scale", 1.0)), inner=from_dict(data.get("inner"), depth + 1))
    raise ValueError(f"unknown function kind {kind!r}")
