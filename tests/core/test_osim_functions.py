"""OpenSim functions: values against OpenSim's own implementation, and the edge cases by hand."""

from __future__ import annotations

import numpy as np
import pytest

from support.tools import require_tool
from vrz_cli.core.osim_functions import Function, evaluate, from_dict, to_dict

GAIT_KNEE_X = ((-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344, 0.337395,
                0.490178, 1.52146, 2.0944),
               (-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.005227, -0.005435, -0.005574,
                -0.005435, -0.00525))


@pytest.mark.parametrize("knots", [GAIT_KNEE_X, ((0.0, 1.0), (2.0, 5.0)), ((0.0, 1.0, 3.0), (0.0, 2.0, -1.0)),
                                   ((0.0, 0.5, 0.6, 2.0, 4.0), (1.0, 0.0, 3.0, 2.0, 2.5))],
                         ids=["gait2392-knee", "two-knots", "three-knots", "five-knots"])
def test_simm_spline_equals_opensim(knots):
    require_tool("opensim")
    import opensim

    x, y = knots
    reference = opensim.SimmSpline()
    for a, b in zip(x, y):
        reference.addPoint(a, b)
    ours = Function("spline", x=x, y=y)
    # inside, on the knots and beyond both ends (linear extrapolation)
    samples = np.concatenate([np.linspace(x[0] - 1.0, x[-1] + 1.0, 501), np.asarray(x)])
    expected = np.array([reference.calcValue(opensim.Vector(1, float(v))) for v in samples])
    np.testing.assert_allclose(evaluate(ours, samples), expected, rtol=0, atol=1e-14)


def test_linear_constant_polynomial_multiplier_piecewise():
    x = np.array([-1.0, 0.0, 0.5, 2.0])
    np.testing.assert_array_equal(evaluate(Function("constant", value=0.25), x), [0.25] * 4)
    np.testing.assert_allclose(evaluate(Function("linear", coefficients=(2.0, -1.0)), x), 2 * x - 1)
    np.testing.assert_allclose(evaluate(Function("polynomial", coefficients=(3.0, 0.0, 1.0)), x), 3 * x * x + 1)
    inner = Function("linear", coefficients=(1.0, 1.0))
    np.testing.assert_allclose(evaluate(Function("multiplier", scale=-2.0, inner=inner), x), -2 * (x + 1))
    piecewise = Function("piecewise_linear", x=(0.0, 1.0, 2.0), y=(0.0, 1.0, 3.0))
    np.testing.assert_allclose(evaluate(piecewise, x), [-1.0, 0.0, 0.5, 3.0])


def test_round_trip_through_dict():
    spline = Function("spline", x=GAIT_KNEE_X[0], y=GAIT_KNEE_X[1])
    wrapped = Function("multiplier", scale=0.5, inner=spline)
    again = from_dict(to_dict(wrapped))
    samples = np.linspace(-3, 3, 50)
    np.testing.assert_array_equal(evaluate(again, samples), evaluate(wrapped, samples))


@pytest.mark.parametrize("bad", [{"kind": "gcv"}, {"kind": "spline", "x": [1, 0], "y": [0, 1]},
                                 {"kind": "spline", "x": [0], "y": [0]}, {"kind": "linear", "coefficients": [1]},
                                 {"kind": "spline", "x": "ab", "y": [0, 1]}, [], None])
def test_malformed_descriptions_are_value_errors(bad):
    with pytest.raises(ValueError):
        from_dict(bad)
