"""Sensor streams (CSV, JSON lines), sensor maps and the live protocols' codecs (VMC, DTrack2 ASCII)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import REPO
from vrz_cli.core import quat
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.io.dtrack import format_dtrack, matrix_to_quaternion, parse_dtrack
from vrz_cli.io.sensor_stream import read_sensor_map, read_stream, write_stream
from vrz_cli.io.vmc import VmcSender, parse_vmc

MAP = REPO / "samples" / "tracking" / "sensors.toml"
IDS = ("a", "b")


def random_quaternions(shape, seed=0):
    q = np.random.default_rng(seed).normal(size=(*shape, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


@pytest.mark.parametrize("suffix", [".csv", ".jsonl"])
def test_streams_round_trip_with_w_first(tmp_path, suffix):
    samples = random_quaternions((5, 2))
    valid = np.ones((5, 2), dtype=bool)
    valid[2, 1] = False
    calibration = random_quaternions((2,), seed=1)
    times = np.arange(1, 6) / 60.0
    path = write_stream(tmp_path / f"s{suffix}", times, IDS, samples, valid, calibration, 0.0)
    text = path.read_text()
    if suffix == ".csv":
        assert "time,sensor,qw,qx,qy,qz" in text
        first = [line for line in text.splitlines() if line.startswith("0.0,a,")][0]
        assert float(first.split(",")[2]) == pytest.approx(calibration[0, 3])     # w first
    else:
        record = json.loads(text.splitlines()[0])
        assert record["q_wxyz"][0] == pytest.approx(calibration[0, 3])
    stream = read_stream(path, IDS)
    assert np.allclose(stream.times, times) and stream.calibration_time == 0.0
    assert np.array_equal(stream.valid, valid)
    assert np.allclose(np.abs(np.sum(stream.samples[valid] * samples[valid], axis=-1)), 1.0)
    assert np.allclose(stream.calibration, calibration)


def test_json_lines_take_w_last_when_the_key_says_so(tmp_path):
    q = random_quaternions((1,))[0]
    lines = [{"time": 0, "sensor": "a", "q_xyzw": q.tolist(), "calibration": True},
             {"time": 0, "sensor": "b", "q_wxyz": [q[3], q[0], q[1], q[2]], "calibration": True},
             {"time": 0.1, "sensor": "a", "q_xyzw": q.tolist()},
             {"time": 0.1, "sensor": "b", "q_wxyz": [q[3], q[0], q[1], q[2]], "position": [1, 2, 3]}]
    path = tmp_path / "s.jsonl"
    path.write_text("\n".join(json.dumps(line) for line in lines) + "\n")
    stream = read_stream(path, IDS)
    assert np.allclose(stream.samples[0, 0], q) and np.allclose(stream.samples[0, 1], q)
    assert np.allclose(stream.positions[0, 1], [1, 2, 3]) and np.isnan(stream.positions[0, 0]).all()


def test_without_calibration_rows_the_first_frame_calibrates(tmp_path):
    path = tmp_path / "s.csv"
    path.write_text("time,sensor,qw,qx,qy,qz\n0,a,1,0,0,0\n0,b,1,0,0,0\n0.5,a,0,1,0,0\n0.5,b,2,0,0,0\n")
    stream = read_stream(path, IDS)
    assert stream.calibration_time == 0.0 and len(stream.times) == 1
    assert np.allclose(stream.samples[0, 1], quat.IDENTITY)      # normalised
    assert np.allclose(stream.samples[0, 0], [1, 0, 0, 0])


BAD_STREAMS = [
    ("time,sensor,qw,qx,qy,qz\n0,a,1,0,0,0\n0,b,1,0,0,0\n0.1,zz,1,0,0,0\n", 4, "unknown sensor id 'zz'"),
    ("time,sensor,qw,qx,qy,qz\n0,a,1,0,0,0\n0,b,1,0,0,0\n0.1,a,0,0,0,0\n", 4, "norm 0.0"),
    ("time,sensor,qw,qx,qy,qz\n0,a,1,0,0,0\n0,b,1,0,0,0\n0.1,a,nan,0,0,0\n", 4, "NaN"),
    ("time,sensor,qw,qx,qy,qz\n0,a,1,0,0,0\n0,b,1,0,0,0\n0.2,a,1,0,0,0\n0.1,b,1,0,0,0\n", 5, "goes backwards"),
    ("time,sensor,qw,qx,qy,qz\n0,a,1,0,0,0\n0,b,1,0,0,0\n0.1,a,1,0,0,0\n5,a,1,0,0,0\n", 5, "a gap of 4.9 s"),
    ("time,sensor,qw,qx,qy,qz\n0,a,1,0,0,0\n0,b,1,0,0,0\n0.1,a,1,0,0,0\n0.1,a,1,0,0,0\n", 5, "appears twice"),
    ("time,sensor,qw,qx,qy,qz\n0,a,1,0,0,0\n0.1,a,1,0,0,0\n0.1,b,1,0,0,0\n", 2, "no calibration sample for sensor(s) 'b'"),
    ("time,sensor,qw,qx,qy\n0,a,1,0,0\n", 1, "lacks the column 'qz'"),
    ("time,sensor,qw,qx,qy,qz,colour\n", 1, "unknown column 'colour'"),
    ("time,sensor,qw,qx,qy,qz\n0,a,1,0,0\n", 2, "5 fields"),
    ("time,sensor,qw,qx,qy,qz\nnow,a,1,0,0,0\n", 2, "time is not a number"),
]


@pytest.mark.parametrize("text, line, message", BAD_STREAMS)
def test_bad_recorded_streams_are_one_clear_error_at_a_line(tmp_path, text, line, message):
    path = tmp_path / "s.csv"
    path.write_text(text)
    with pytest.raises(BadDataError) as caught:
        read_stream(path, IDS, max_gap=1.0)
    assert message in str(caught.value)
    assert str(caught.value).endswith(f"s.csv:{line})")


def test_invalid_samples_may_have_no_quaternion(tmp_path):
    path = tmp_path / "s.csv"
    path.write_text("time,sensor,qw,qx,qy,qz,valid\n0,a,1,0,0,0,1\n0,b,1,0,0,0,1\n0.1,a,,,,,0\n0.1,b,0,0,0,0,0\n")
    stream = read_stream(path, IDS)
    assert not stream.valid.any()


def test_json_lines_errors(tmp_path):
    path = tmp_path / "s.jsonl"
    path.write_text('{"time": 0, "sensor": "a", "q_wxyz": [1,0,0,0], "q_xyzw": [0,0,0,1]}\n')
    with pytest.raises(BadDataError, match="exactly one of q_wxyz"):
        read_stream(path, IDS)
    path.write_text('{"time": 0, "sensor": "a"\n')
    with pytest.raises(BadDataError, match="not JSON"):
        read_stream(path, IDS)
    with pytest.raises(UsageError, match="must be .csv"):
        read_stream(tmp_path / "s.txt", IDS)


def test_the_sample_map_is_table_3_3():
    mapping = read_sensor_map(MAP)
    joints = {spec.id: spec.joints[0] for spec in mapping.sensors}
    assert {spec.id: spec.joints[1:] for spec in mapping.sensors if len(spec.joints) > 1} == {
        "pelvis_front": ("humanoid_root",), "pelvis_back": ("humanoid_root",), "back": ("vt6",)}
    assert joints == {"head": "skullbase", "pelvis_front": "sacroiliac", "pelvis_back": "sacroiliac", "back": "vt1",
                      "l_upperarm": "l_shoulder", "r_upperarm": "r_shoulder", "l_forearm": "l_elbow", "r_forearm": "r_elbow"}
    by_id = {spec.id: spec for spec in mapping.sensors}
    assert by_id["pelvis_front"].dropout == 0.157 and by_id["pelvis_back"].dropout == 0.034


def test_a_map_naming_joints_the_skeleton_lacks_lists_them(tmp_path):
    path = tmp_path / "m.toml"
    path.write_text('[sensors.a]\njoint = "vt1"\n[sensors.b]\njoint = ["vt2", "l_radiocarpal"]\n'
                    '[sensors.c]\njoint = "skullbase"\n[sensors.d]\njoint = "r_elbow"\n')
    mapping = read_sensor_map(path)
    with pytest.raises(BadDataError) as caught:
        mapping.resolve(["humanoid_root", "skullbase", "l_radiocarpal"])
    message = str(caught.value)
    assert "a → vt1" in message and "d → r_elbow" in message and "c →" not in message and "b →" not in message


@pytest.mark.parametrize("text, message", [
    ('[sensors.a]\njoint = "elbow_thing"\n', "not an H-Anim joint name"),
    ('[sensors.a]\njoint = "vt1"\ncolour = 3\n', "unknown key 'colour'"),
    ('[sensors.a]\njoint = "vt1"\ndtrack = -1\n', "dtrack must be a body id"),
    ('[sensors.a]\njoint = "vt1"\ndropout = 1.5\n', "dropout must be a fraction"),
    ('[sensors.a]\njoint = "vt1"\nvmc = "X"\n[sensors.b]\njoint = "vt6"\nvmc = "X"\n', "the same VMC name"),
    ("title = 1\n", "unknown key 'title'"),
    ("", "no [sensors.<id>] tables"),
])
def test_bad_sensor_maps(tmp_path, text, message):
    path = tmp_path / "m.toml"
    path.write_text(text)
    with pytest.raises(BadDataError, match=message.replace("[", r"\[").replace("]", r"\]").replace(".", r"\.")):
        read_sensor_map(path)


# -- VMC ------------------------------------------------------------------------------------------------------
def vmc_bundle(poses, frame_time=None, address="/VMC/Ext/Tra/Pos"):
    from pythonosc.osc_bundle_builder import IMMEDIATELY, OscBundleBuilder
    from pythonosc.osc_message_builder import OscMessageBuilder

    bundle = OscBundleBuilder(IMMEDIATELY)
    for name, position, rotation in poses:
        message = OscMessageBuilder(address=address)
        message.add_arg(name)
        for value in (*position, *rotation):
            message.add_arg(float(value), "f")
        bundle.add_content(message.build())
    if frame_time is not None:
        stamp = OscMessageBuilder(address="/VMC/Ext/T")
        stamp.add_arg(float(frame_time), "f")
        bundle.add_content(stamp.build())
    return bundle.build().dgram


def test_vmc_poses_are_mirrored_into_the_right_handed_frame():
    samples, malformed = parse_vmc(vmc_bundle([("Head", (1.0, 2.0, 3.0), (0.0, 0.0, 0.0, 2.0)),
                                               ("tracker1", (0, 0, 0), (0.5, 0.5, 0.5, 0.5))], frame_time=1.5))
    assert malformed == 0 and [s.name for s in samples] == ["Head", "tracker1"]
    assert samples[0].position == (1.0, 2.0, -3.0) and samples[0].rotation == (0.0, 0.0, 0.0, 1.0)
    assert samples[1].rotation == pytest.approx((-0.5, -0.5, 0.5, 0.5)) and samples[1].time == 1.5


def test_malformed_vmc_is_counted():
    from pythonosc.osc_message_builder import OscMessageBuilder

    assert parse_vmc(b"not osc at all")[1] == 1
    assert parse_vmc(b"")[1] == 1
    short = OscMessageBuilder(address="/VMC/Ext/Bone/Pos")
    short.add_arg("Head")
    short.add_arg(1.0)
    samples, malformed = parse_vmc(short.build().dgram)
    assert samples == [] and malformed == 1
    samples, malformed = parse_vmc(vmc_bundle([("Head", (0, 0, 0), (0, 0, 0, 0))]))
    assert malformed == 0 and samples[0].rotation is None        # a zero quaternion: no usable rotation


def test_the_vmc_sender_writes_what_the_parser_reads():
    rotations = random_quaternions((3,))
    translations = np.array([[0, 1, 0], [0, 0.1, 0], [0, 0.2, 0.05]])
    sender = VmcSender("127.0.0.1", 9, ["humanoid_root", "vl5", "skullbase"], root=0)
    samples, malformed = parse_vmc(sender.datagram(rotations, translations, 2.0))
    sender.close()
    assert malformed == 0
    by_name = {sample.name: sample for sample in samples}
    assert set(by_name) == {"root", "Hips", "Spine", "Head"}
    for index, name in ((0, "Hips"), (1, "Spine"), (2, "Head")):
        assert abs(np.dot(by_name[name].rotation, rotations[index])) == pytest.approx(1.0, abs=1e-6)
        assert by_name[name].position == pytest.approx(tuple(translations[index]), abs=1e-6)
    assert by_name["Head"].time == 2.0


# -- DTrack ---------------------------------------------------------------------------------------------------
def test_dtrack_6d_records_round_trip():
    rotations = random_quaternions((3,), seed=4)
    bodies = [(index, 1.0 if index != 1 else -1.0, (100.0 * index, 20.0, -5.0), quat.to_matrix(rotations[index]))
              for index in range(3)]
    frame, malformed = parse_dtrack(format_dtrack(7, 3600.25, bodies))
    assert malformed == 0 and frame.frame == 7 and frame.timestamp == pytest.approx(3600.25)
    assert [body.id for body in frame.bodies] == [0, 1, 2]
    assert [body.valid for body in frame.bodies] == [True, False, True]       # qu < 0: not tracked
    for body, q in zip(frame.bodies, rotations):
        assert abs(np.dot(body.rotation, q)) == pytest.approx(1.0, abs=1e-5)
    assert frame.bodies[2].position == pytest.approx((0.2, 0.02, -0.005))


def test_dtrack_6di_records_and_their_state():
    matrix = " ".join(str(v) for v in (1, 0, 0, 0, 1, 0, 0, 0, 1))
    text = f"fr 3\r\n6di 2 [0 2 0.5][10 20 30][{matrix}][4 0 0.1][0 0 0][{matrix}]\r\n3d 1 [1 1.0][1 2 3]\r\n"
    frame, malformed = parse_dtrack(text.encode())
    assert malformed == 0 and [(b.id, b.valid, b.kind) for b in frame.bodies] == [(0, True, "6di"), (4, False, "6di")]
    assert frame.bodies[0].position == pytest.approx((0.01, 0.02, 0.03))


@pytest.mark.parametrize("datagram", [
    b"\xff\xfe binary", b"", b"hello world", b"fr x\r\n", b"6d 2 [0 1.0][1 2 3 0 0 0][1 0 0 0 1 0 0 0 1]\r\n",
    b"6d 1 [0 1.0][1 2 3 0 0 0][1 0 0 0 2 0 0 0 1]\r\n", b"6d 1 [0 1.0][1 2 3 0 0 0][1 0 0 0 1 0 0 0 nan]\r\n",
    b"6d 1 [0.5 1.0][1 2 3 0 0 0][1 0 0 0 1 0 0 0 1]\r\n",
])
def test_malformed_dtrack_is_counted(datagram):
    frame, malformed = parse_dtrack(datagram)
    assert malformed >= 1
    assert frame is None or frame.bodies == ()


def test_matrix_conversion_matches_the_quaternion_module():
    for q in random_quaternions((50,), seed=9):
        m = quat.to_matrix(q)
        converted = matrix_to_quaternion([m[row][column] for column in range(3) for row in range(3)])
        assert abs(float(np.dot(converted, q))) == pytest.approx(1.0, abs=1e-9)
    assert matrix_to_quaternion([1, 0, 0, 0, 1, 0, 0, 0, -1]) is None      # a reflection
    assert math.isclose(sum(c * c for c in matrix_to_quaternion([1, 0, 0, 0, 1, 0, 0, 0, 1])), 1.0)
