"""`vrz demo --pictures`: every GLB the demo writes, drawn by three.js in headless Chromium, and looked at.

The pictures are real renders (scripts/setup.sh installs Debian's chromium and
the npm packages three and puppeteer-core); the checks read their pixels.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from support.cli_tools import run, single_error_line
from vrz_cli.errors import UsageError
from vrz_cli.io.gltf.pictures import PictureJob, demo_picture_jobs, render_pictures, speaking_face

BACKGROUND = np.array([0x9A, 0xA3, 0xAD])


def pixels(path: Path) -> np.ndarray:
    from PIL import Image

    with Image.open(path) as image:
        return np.asarray(image.convert("RGB")).astype(np.int64)


def panels(image: np.ndarray, columns: int, rows: int = 2) -> list[list[np.ndarray]]:
    """The panels of a picture, row by row, without the label strip at the top of each."""
    height, width = image.shape[0] // rows, image.shape[1] // columns
    return [[image[row * height + 24:(row + 1) * height, column * width:(column + 1) * width] for column in range(columns)]
            for row in range(rows)]


def opened(rest: np.ndarray, panel: np.ndarray) -> tuple[int, int, int]:
    """Pixels that changed from ``rest``, and of those the ones that turned dark (a mouth) or bright (teeth)."""
    changed = np.abs(panel - rest).sum(axis=2) > 60
    dark = changed & (panel.mean(axis=2) < 90) & (rest.mean(axis=2) >= 90)
    bright = changed & (panel.min(axis=2) > 200) & (rest.min(axis=2) <= 200)
    return int(changed.sum()), int(dark.sum()), int(bright.sum())


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    base = tmp_path_factory.mktemp("demo_pictures")
    result = run("demo", "-o", base / "demo", "--pictures", base / "pictures")
    assert result.exit_code == 0, result.stderr
    return base / "demo", base / "pictures", result.stdout


def test_every_demo_glb_has_a_picture_of_its_figure(demo):
    output, pictures, stdout = demo
    # Levels of detail (CesiumMan_lod1.glb) are files beside a GLB, not outputs of their own.
    glbs = sorted(path for path in output.glob("*.glb") if "_lod" not in path.stem)
    assert {path.stem for path in glbs} >= {"walk_35_01", "CesiumMan", "walk_35_01_speaking", "valid_speaking", "walk_to_goal"}
    for glb in glbs:
        picture = pictures / f"{glb.stem}.png"
        assert f"pictured {glb.name}: {picture}" in stdout
        image = pixels(picture)
        assert image.shape == (2 * 330, 3 * 260, 3)
        for row in panels(image, 3):
            for panel in row:
                figure = np.abs(panel - BACKGROUND).sum(axis=2) > 40
                assert figure.mean() > 0.02, glb.name
    # The walks move: their three moments differ.
    walk = panels(pixels(pictures / "walk_35_01.png"), 3)[1]
    assert opened(walk[0], walk[1])[0] > 500


def test_both_speaking_faces_open_their_mouths_in_the_close_ups(demo):
    _, pictures, _ = demo
    for name, teeth in (("walk_35_01_speaking", True), ("valid_speaking", False)):
        front = panels(pixels(pictures / f"{name}_face.png"), 4)[0]
        for panel in front[1:]:
            changed, dark, bright = opened(front[0], panel)
            assert changed > 500 and dark > 150, (name, changed, dark)
            if teeth:
                assert bright > 50, (name, bright)


def test_generated_head_close_up_shows_the_mouth_and_teeth_only_when_open(tmp_path):
    person = tmp_path / "person"
    assert run("hanim", "skeleton", "--loa", "1", "--skin", "none", "-o", person).exit_code == 0
    said = tmp_path / "said"
    result = run("speech-sync", person, "--text", "Papa, are you far?", "--add-face", "-o", said)
    assert result.exit_code == 0, result.stderr
    glb = tmp_path / "said.glb"
    assert run("export-gltf", said, "-o", glb).exit_code == 0
    node, times = speaking_face(glb)
    assert node == "SpeechFace" and len(times) == 4 and all(0.0 <= t <= 1.0 for t in times)
    picture = tmp_path / "said_face.png"
    report = render_pictures([PictureJob(glb, picture, times=times, framing="face", focus=node)])
    assert len(report[0]["frames"]) == 4
    front = panels(pixels(picture), 4)[0]
    # Only the face is there (no body): every change is the face, and the open mouth shows dark inside and teeth.
    results = [opened(front[0], panel) for panel in front[1:]]
    assert max(dark for _, dark, _ in results) > 150 and max(bright for _, _, bright in results) > 30, results


def test_demo_picture_jobs_name_their_files(demo, tmp_path):
    output, _, _ = demo
    jobs = demo_picture_jobs([output / "walk_35_01.glb", output / "walk_35_01_speaking.glb"], tmp_path)
    assert [job.output.name for job in jobs] == ["walk_35_01.png", "walk_35_01_speaking.png", "walk_35_01_speaking_face.png"]
    assert [job.framing for job in jobs] == ["figure", "figure", "face"] and jobs[2].focus == "SpeechFace"
    assert len(jobs[0].times) == 3 and len(jobs[2].times) == 4
    with pytest.raises(UsageError, match="framing"):
        PictureJob(Path("a.glb"), Path("a.png"), framing="portrait")
    with pytest.raises(UsageError, match="fractions"):
        PictureJob(Path("a.glb"), Path("a.png"), times=(1.5,))


def test_a_missing_browser_is_one_error_line_before_any_work(tmp_path, monkeypatch):
    monkeypatch.setenv("VRZ_CHROMIUM", str(tmp_path / "no-chromium"))
    result = run("demo", "-o", tmp_path / "demo", "--pictures", tmp_path / "pictures")
    assert result.exit_code == 1
    line = single_error_line(result, "demo")
    assert "VRZ_CHROMIUM=" in line and "not an executable file" in line
    assert not (tmp_path / "demo").exists() and not (tmp_path / "pictures").exists()
