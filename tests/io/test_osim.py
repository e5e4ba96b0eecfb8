"""The .osim reader: the two shared models, and every kind of bad input as one ParseError with file and line."""

from __future__ import annotations

import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import SHARED_DATA
from support.tools import require_data
from vrz_cli.errors import ParseError
from vrz_cli.io.osim import MAX_DEPTH, parse_osim, read_osim

OPENSIM = SHARED_DATA / "opensim"
GAIT = OPENSIM / "gait2392_thelen2003muscle.osim"
ARM = OPENSIM / "arm26.osim"


def _arm_text() -> str:
    return require_data(ARM).read_text()


def test_gait2392_contents():
    model = read_osim(require_data(GAIT))
    assert model.version == 40000
    assert len(model.kinematics.bodies) == 12 and len(model.kinematics.coordinates) == 23
    assert len(model.muscles) == 92 and model.wrap_objects == () and model.skipped == ()
    kinds = [point.kind for line in model.muscles for point in line.points]
    assert kinds.count("conditional") == 26 and kinds.count("moving") == 8 and len(kinds) == 322
    soleus = next(line for line in model.muscles if line.name == "soleus_r")
    assert soleus.max_isometric_force == pytest.approx(3549.0)
    assert soleus.optimal_fiber_length == pytest.approx(0.05) and soleus.tendon_slack_length == pytest.approx(0.25)
    assert soleus.muscle_type == "Thelen2003Muscle"
    knee = next(joint for joint in model.kinematics.joints if joint.name == "knee_r")
    assert [axis.function.kind for axis in knee.axes if axis.kind == "translation"][:2] == ["spline", "spline"]


def test_arm26_wrap_objects_and_skipped_markers():
    model = read_osim(require_data(ARM))
    assert {(w.name, w.kind, w.quadrant) for w in model.wrap_objects} == {
        ("TRIlongglen", "cylinder", "+x"), ("TRIlonghh", "ellipsoid", "+z"), ("BIClonghh", "ellipsoid", "-y"),
        ("TRI", "cylinder", "all")}
    trilong = next(line for line in model.muscles if line.name == "TRIlong")
    assert [w.wrap_object for w in trilong.wraps] == ["TRI", "TRIlonghh", "TRIlongglen"]
    assert model.skipped == ("MarkerSet (3 Marker)",)


def _bad(text: str | bytes, match: str):
    with pytest.raises(ParseError, match=match) as caught:
        parse_osim(text.encode() if isinstance(text, str) else text, "model.osim")
    return caught.value


def test_not_xml_is_one_error_with_the_line():
    error = _bad("<OpenSimDocument Version='40000'>\n<Model>\n</Mod", "not an XML file")
    assert error.where == "model.osim:3"
    _bad(b"\x89PNG\r\n\x1a\n" + bytes(range(256)), "not an XML file")
    _bad("", "not an XML file")


def test_not_an_opensim_document():
    _bad("<html><body/></html>", "not an OpenSim model: the root element is <html>")


@pytest.mark.parametrize("version", ["20302", "50000", "abc"])
def test_unknown_version(version):
    _bad(_arm_text().replace('Version="40000"', f'Version="{version}"', 1), "(?i)version")


def test_entities_are_refused():
    bomb = '<?xml version="1.0"?>\n<!DOCTYPE x [<!ENTITY a "aaaaaaaaaa">]>\n<OpenSimDocument Version="40000"/>'
    _bad(bomb, "DOCTYPE and entity declarations are not allowed")


def test_deep_nesting_is_refused():
    _bad("<a>" * (MAX_DEPTH + 5) + "</a>" * (MAX_DEPTH + 5), "nested deeper")


def test_muscle_on_a_missing_body_names_muscle_and_body():
    text = _arm_text().replace("<socket_parent_frame>/bodyset/r_ulna_radius_hand</socket_parent_frame>",
                               "<socket_parent_frame>/bodyset/r_radius</socket_parent_frame>", 1)
    error = _bad(text, r"muscle 'TRIlong': path point 'TRIlong-P5' is attached to 'r_radius', which is not a body")
    assert error.where.startswith("model.osim:")


def test_unsupported_joint_and_function_are_errors():
    _bad(_arm_text().replace("<WeldJoint", "<EllipsoidJoint").replace("</WeldJoint>", "</EllipsoidJoint>"),
         "unsupported joint type 'EllipsoidJoint'")
    gait = require_data(GAIT).read_text()
    text = gait.replace('<SimmSpline name="function">', '<GCVSpline name="function">', 1).replace(
        "</SimmSpline>", "</GCVSpline>", 1)
    _bad(text, "unsupported function 'GCVSpline'")


def test_unknown_elements_are_listed_not_dropped_silently():
    extra = ("<ContactGeometrySet><objects><ContactSphere name='heel'/></objects></ContactGeometrySet>")
    text = _arm_text().replace("<ForceSet", extra + "<ForceSet", 1)
    text = text.replace("<objects>\n\t\t\t\t<Thelen2003Muscle", "<objects>\n<CoordinateLimitForce name='lim'/>"
                        "\n\t\t\t\t<Thelen2003Muscle", 1)
    model = parse_osim(text.encode(), "model.osim")
    assert "ContactGeometrySet (1 ContactSphere)" in model.skipped
    assert "MarkerSet (3 Marker)" in model.skipped
    assert len(model.muscles) == 6


def test_bad_numbers_name_the_element():
    text = _arm_text().replace("<max_isometric_force>798.51999999999998</max_isometric_force>",
                               "<max_isometric_force>lots</max_isometric_force>", 1)
    _bad(text, "max_isometric_force")
    _bad(_arm_text().replace("<radius>0.016</radius>", "<radius>nan</radius>", 1), "not finite")


FUZZ = settings(max_examples=80, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


@FUZZ
@given(st.data())
def test_fuzzed_models_parse_or_fail_cleanly_and_quickly(data):
    text = _arm_text().encode()
    # cut, splice or overwrite a span: the reader either parses the result or raises ParseError
    start = data.draw(st.integers(0, len(text) - 1))
    end = data.draw(st.integers(start, min(len(text), start + 400)))
    patch = data.draw(st.binary(max_size=40) | st.sampled_from([b"<", b"</objects>", b"<PathPoint>", b"1e999",
                                                                b"-1 -1", b"", b"<Body name='x'/>"]))
    mutated = text[:start] + patch + text[end:]
    began = time.perf_counter()
    try:
        parse_osim(mutated, "fuzz.osim")
    except ParseError:
        pass
    assert time.perf_counter() - began < 2.0
