"""Fuzz the whole import: any parsable BVH imports or fails with one VrzError, never a crash."""

from __future__ import annotations

import shutil

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vrz_cli.errors import VrzError
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh

numbers = st.one_of(
    st.floats(-1e3, 1e3, allow_nan=False),
    st.sampled_from([0.0, 1e-30, -1e-30, 1e12, -1e12, 1e300, 3.4e38]),
)
channel_orders = st.permutations(["Xrotation", "Yrotation", "Zrotation"])


@st.composite
def bvh_texts(draw):
    joint_count = draw(st.integers(1, 6))
    parents = [-1] + [draw(st.integers(0, index - 1)) for index in range(1, joint_count)]
    channels = []
    for index in range(joint_count):
        rotation = list(draw(channel_orders))
        positions = ["Xposition", "Yposition", "Zposition"] if index == 0 or draw(st.booleans()) else []
        channels.append(positions + rotation[: draw(st.integers(0, 3))])
    children = {index: [child for child in range(joint_count) if parents[child] == index] for index in range(joint_count)}
    lines = ["HIERARCHY"]

    def emit(index, depth):
        pad = "  " * depth
        lines.append(f"{pad}{'ROOT' if index == 0 else 'JOINT'} J{index}")
        lines.append(pad + "{")
        offset = [draw(numbers) for _ in range(3)]
        lines.append(f"{pad}  OFFSET {offset[0]!r} {offset[1]!r} {offset[2]!r}")
        lines.append(f"{pad}  CHANNELS {len(channels[index])} {' '.join(channels[index])}".rstrip())
        for child in children[index]:
            emit(child, depth + 1)
        if not children[index] and draw(st.booleans()):
            lines.append(f"{pad}  End Site")
            lines.append(pad + "  {")
            lines.append(f"{pad}    OFFSET 0 {draw(numbers)!r} 0")
            lines.append(pad + "  }")
        lines.append(pad + "}")

    emit(0, 0)
    frames = draw(st.integers(1, 4))
    total = sum(len(c) for c in channels)
    lines += ["MOTION", f"Frames: {frames}", f"Frame Time: {draw(st.sampled_from(['0.0083333', '.04', '1e-3', '0.5']))}"]
    for _ in range(frames):
        lines.append(" ".join(repr(draw(numbers)) for _ in range(total)) or "")
    return "\n".join(lines) + "\n"


@settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(bvh_texts(), st.sampled_from([None, "rigid", "smooth"]))
def test_import_never_crashes(tmp_path, text, skin):
    source = tmp_path / "fuzz.bvh"
    source.write_text(text)
    out = tmp_path / "out"
    shutil.rmtree(out, ignore_errors=True)
    try:
        result = import_bvh(source, out, ImportBvhOptions(skin=skin))
    except VrzError:
        assert not (out / "fuzz").exists(), "a failed import leaves nothing"
        return
    assert result.asset_path.is_file()
    from pxr import Usd, UsdSkel

    stage = Usd.Stage.Open(str(result.asset_path))
    animation = next(p for p in stage.Traverse() if p.IsA(UsdSkel.Animation))
    rotations = np.array(UsdSkel.Animation(animation).GetRotationsAttr().Get(0))
    assert np.all(np.isfinite(rotations))
    translations = np.array(UsdSkel.Animation(animation).GetTranslationsAttr().Get(0))
    assert np.all(np.isfinite(translations))
