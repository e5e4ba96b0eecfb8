"""Resource bounds: text length, frame rates and joint samples are refused before anything is allocated."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from support.cli_tools import RIGGED_GLB, RUN_BVH, run, single_error_line
from vrz_cli.core.limits import MAX_FRAMES_PER_SECOND, MAX_JOINT_SAMPLES, check_frame_rate, check_joint_samples
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton
from vrz_cli.speech_sync import DEFAULT_MAX_CHARACTERS, SpeechSyncOptions, read_text_file



@pytest.fixture(scope="module")
def person(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("person") / "person"
    hanim_skeleton(folder, HanimSkeletonOptions(skin=None))
    return folder


# ----------------------------------------------------------------------------- the checks themselves


def test_frame_rate_bounds():
    assert check_frame_rate(MAX_FRAMES_PER_SECOND) == MAX_FRAMES_PER_SECOND
    for value in (MAX_FRAMES_PER_SECOND * 1.0001, 1e7, float("inf"), float("nan"), 0, -5, True, "60"):
        with pytest.raises(UsageError) as raised:
            check_frame_rate(value)
        assert raised.value.parameters == ("frames_per_second",)
    with pytest.raises(BadDataError, match="the file's rate must be at most 1000"):
        check_frame_rate(5000.0, what="the file's rate", error=BadDataError)


def test_joint_sample_budget():
    check_joint_samples(MAX_JOINT_SAMPLES // 50, 50)
    with pytest.raises(UsageError, match="at most 20,000,000"):
        check_joint_samples(MAX_JOINT_SAMPLES // 50 + 1, 50)


# ----------------------------------------------------------------------------- speech-sync text


def test_long_text_is_refused_before_synthesis(person, tmp_path):
    text = "Hello there. " * 1600  # 20,800 characters
    started = time.perf_counter()
    result = run("speech-sync", person, "--text", text, "--add-face", "-o", tmp_path / "out")
    assert time.perf_counter() - started < 5.0
    assert result.exit_code == 2
    line = single_error_line(result, "speech-sync")
    assert "20,800 characters" in line and "--max-characters" in line
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_megabyte_text_file_is_refused_at_once(person, tmp_path):
    big = tmp_path / "book.txt"
    big.write_text("Call me Ishmael. " * 62_000)  # ~1 MB
    started = time.perf_counter()
    result = run("speech-sync", person, "--text-file", big, "--add-face", "-o", tmp_path / "out")
    elapsed = time.perf_counter() - started
    assert result.exit_code == 2
    assert "more than 20,000 characters" in single_error_line(result, "speech-sync")
    assert elapsed < 5.0, elapsed
    assert sorted(p.name for p in tmp_path.iterdir()) == ["book.txt"]


def test_max_characters_is_an_option(person, tmp_path):
    result = run("speech-sync", person, "--text", "Hello there.", "--max-characters", "5", "--add-face",
                 "-o", tmp_path / "out")
    assert result.exit_code == 2 and "at most 5 (--max-characters" in single_error_line(result, "speech-sync")
    with pytest.raises(UsageError, match="max_characters"):
        SpeechSyncOptions(text="x" * (DEFAULT_MAX_CHARACTERS + 1))
    with pytest.raises(UsageError, match="max_characters must be a positive integer"):
        SpeechSyncOptions(text="Hello.", max_characters=0)
    assert SpeechSyncOptions(text="x" * DEFAULT_MAX_CHARACTERS).max_characters == DEFAULT_MAX_CHARACTERS


def test_text_file_must_be_a_regular_file(person, tmp_path):
    result = run("speech-sync", person, "--text-file", "/dev/zero", "--add-face", "-o", tmp_path / "out")
    assert result.exit_code == 2 and "regular file" in single_error_line(result, "speech-sync")
    with pytest.raises(UsageError, match="more than 3 characters"):
        (tmp_path / "t.txt").write_text("four!" * 10)
        read_text_file(tmp_path / "t.txt", max_characters=3)


# ----------------------------------------------------------------------------- frame rates


def test_speech_fps_is_bounded(person, tmp_path):
    result = run("speech-sync", person, "--text", "Hello.", "--add-face", "--fps", "1e7", "-o", tmp_path / "out")
    assert result.exit_code == 2
    assert "--fps must be at most 1000 frames per second" in single_error_line(result, "speech-sync")
    assert not (tmp_path / "out").exists()


def test_import_character_fps_is_bounded(tmp_path):
    started = time.perf_counter()
    result = run("import-character", RIGGED_GLB, "-o", tmp_path / "out", "--fps", "1e7")
    assert time.perf_counter() - started < 10.0
    assert result.exit_code == 2
    assert "--fps must be at most 1000 frames per second" in single_error_line(result, "import-character")
    assert not (tmp_path / "out").exists()


def test_bvh_frame_time_is_bounded(tmp_path):
    text = RUN_BVH.read_text()
    fast = tmp_path / "fast.bvh"
    start = text.index("Frame Time:")
    end = text.index("\n", start)
    fast.write_text(text[:start] + "Frame Time: 0.0000001" + text[end:])
    result = run("import-bvh", fast, "-o", tmp_path / "out", "--skin", "none")
    assert result.exit_code == 1
    assert "frame rate (1 / Frame Time) must be at most 1000" in result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "out" / "fast").exists()


def test_retarget_refuses_a_huge_target_rate(tmp_path):
    assert run("import-bvh", RUN_BVH, "-o", tmp_path, "--skin", "none").exit_code == 0
    hanim_skeleton(tmp_path / "fast", HanimSkeletonOptions(skin=None, time_codes_per_second=1e7))
    started = time.perf_counter()
    result = run("retarget", tmp_path / "run", "--to", tmp_path / "fast", "-o", tmp_path / "out")
    assert time.perf_counter() - started < 30.0
    assert result.exit_code == 1
    assert "the target's timeCodesPerSecond must be at most 1000" in single_error_line(result, "retarget")
    assert not (tmp_path / "out").exists()
