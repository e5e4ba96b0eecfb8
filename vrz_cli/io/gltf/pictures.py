"""Pictures of GLBs as a viewer shows them: three.js in headless Chromium, written as PNG.

:func:`render_pictures` serves the GLBs and a page (``js/picture.html``) from
a temporary folder on a loopback port and drives Chromium through
``puppeteer-core`` (``js/picture.mjs``). Everything runs locally: three.js
and puppeteer-core come from a ``node_modules`` folder (``VRZ_NODE_MODULES``,
else one in the current directory or above it, else one beside the vrz
package or above it: the repository's ``npm ci``), the browser is
``VRZ_CHROMIUM`` or Debian's ``chromium`` (software WebGL, no GPU needed).
Nothing is fetched from a network.

Each picture is a grid: one column per time (fractions of the shown clip's
duration), two rows of views. ``framing="figure"`` frames the whole figure
from the front and the side on a floor grid of 0.5 m cells;
``framing="face"`` frames the head from the front and at three-quarters: the
mesh named ``focus``, else the mesh with the most morph targets, else the top
of the figure.
"""

from __future__ import annotations

import functools
import json
import logging
import os
import shutil
import subprocess
import tempfile
import threading
from dataclasses import dataclass
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

from vrz_cli.errors import BadDataError, ExternalToolError, UsageError

logger = logging.getLogger(__name__)

_JS = Path(__file__).resolve().parent / "js"
PACKAGES = ("three", "puppeteer-core")
FRAMINGS = ("figure", "face")
DEFAULT_TIMEOUT_SECONDS = 300.0
INSTALL_HINT = ("run scripts/setup.sh in the vrz repository (Debian's chromium and `npm ci` for three and"
                " puppeteer-core), or set VRZ_NODE_MODULES and VRZ_CHROMIUM")


class PicturesUnavailableError(ExternalToolError):
    """Node, Chromium or the three / puppeteer-core npm packages are not installed."""


@dataclass(frozen=True)
class PictureJob:
    """One picture: ``glb`` rendered at ``times`` (fractions 0–1 of ``clip``'s duration; None: the first clip).

    ``output`` is the PNG written; ``width``/``height`` the pixels of one
    panel (a picture is ``len(times) × width`` by ``2 × height``); ``title``
    is printed on every panel.
    """

    glb: Path
    output: Path
    times: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75)
    clip: str | None = None
    framing: str = "figure"
    focus: str | None = None
    title: str = ""
    width: int = 320
    height: int = 400

    def __post_init__(self) -> None:
        if self.framing not in FRAMINGS:
            raise UsageError(f"framing must be one of {', '.join(FRAMINGS)}, got {self.framing!r}")
        if not self.times or not all(isinstance(t, (int, float)) and 0.0 <= t <= 1.0 for t in self.times):
            raise UsageError(f"times must be fractions in [0, 1], got {self.times!r}")
        if not (16 <= self.width <= 2048 and 16 <= self.height <= 2048):
            raise UsageError(f"panel size must be 16–2048 pixels, got {self.width!r} × {self.height!r}")


def _node_modules() -> Path:
    configured = os.environ.get("VRZ_NODE_MODULES")
    candidates = [Path(configured)] if configured else []
    if not configured:
        for start in (Path.cwd(), Path(__file__).resolve().parent):
            candidates.extend(folder / "node_modules" for folder in (start, *start.parents))
    for folder in candidates:
        if all((folder / package / "package.json").is_file() for package in PACKAGES):
            return folder
    where = f"VRZ_NODE_MODULES={configured!r} has" if configured else "no node_modules folder has"
    raise PicturesUnavailableError(f"{where} both {' and '.join(PACKAGES)}; {INSTALL_HINT}")


def _executable(variable: str, names: tuple[str, ...], what: str) -> str:
    configured = os.environ.get(variable)
    if configured:
        if not (os.path.isfile(configured) and os.access(configured, os.X_OK)):
            raise PicturesUnavailableError(f"{variable}={configured!r} is not an executable file")
        return configured
    for name in names:
        found = shutil.which(name)
        if found:
            return found
    raise PicturesUnavailableError(f"{what} is not on PATH; {INSTALL_HINT}")


def pictures_unavailable() -> PicturesUnavailableError | None:
    """Why pictures cannot be rendered here, or None when they can."""
    try:
        _node_modules()
        _executable("VRZ_NODE", ("node",), "Node.js (`node`)")
        _executable("VRZ_CHROMIUM", ("chromium", "chromium-browser"), "Chromium (`chromium`)")
    except PicturesUnavailableError as error:
        return error
    return None


class _QuietHandler(SimpleHTTPRequestHandler):
    def log_message(self, format, *args):  # noqa: A002 - the base class's signature
        logger.debug("picture server: " + format, *args)


def render_pictures(jobs: list[PictureJob], *, timeout_seconds: float = DEFAULT_TIMEOUT_SECONDS) -> list[dict]:
    """Render every job (one browser for all); returns per job the clips and, per time, the lowest and highest point.

    Raises :class:`PicturesUnavailableError` when the renderer is not
    installed, :class:`BadDataError` for a GLB that is missing or fails to
    load, :class:`ExternalToolError` when the browser fails or times out.
    """
    if not jobs:
        return []
    modules = _node_modules()
    node = _executable("VRZ_NODE", ("node",), "Node.js (`node`)")
    chromium = _executable("VRZ_CHROMIUM", ("chromium", "chromium-browser"), "Chromium (`chromium`)")
    for job in jobs:
        if not Path(job.glb).is_file():
            raise BadDataError("GLB to picture not found", where=job.glb)
    with tempfile.TemporaryDirectory(prefix="vrz-pictures-") as folder:
        site = Path(folder)
        shutil.copyfile(_JS / "picture.html", site / "picture.html")
        (site / "nm").symlink_to(modules, target_is_directory=True)
        served = []
        for number, job in enumerate(jobs):
            name = f"model{number}.glb"
            shutil.copyfile(job.glb, site / name)
            Path(job.output).parent.mkdir(parents=True, exist_ok=True)
            served.append({"url": f"/{name}", "out": str(Path(job.output).resolve()), "times": list(job.times),
                           "clip": job.clip, "framing": job.framing, "focus": job.focus, "title": job.title,
                           "width": job.width, "height": job.height})
        (site / "jobs.json").write_text(json.dumps(served), encoding="utf-8")
        server = ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(_QuietHandler, directory=str(site)))
        thread = threading.Thread(target=server.serve_forever, daemon=True)
        thread.start()
        try:
            page = f"http://127.0.0.1:{server.server_address[1]}/picture.html"
            command = [node, str(_JS / "picture.mjs"), str(modules / "puppeteer-core"), chromium, page, str(site / "jobs.json")]
            try:
                completed = subprocess.run(command, capture_output=True, text=True, timeout=timeout_seconds, check=False)
            except subprocess.TimeoutExpired:
                raise ExternalToolError(f"rendering {len(jobs)} pictures took longer than {timeout_seconds:g} s") from None
        finally:
            server.shutdown()
            server.server_close()
    if completed.returncode != 0:
        detail = "; ".join(completed.stderr.strip().splitlines()[-3:]) or "no message"
        raise ExternalToolError(f"the picture renderer failed: {detail}")
    return json.loads(completed.stdout.strip().splitlines()[-1])


# --------------------------------------------------------------------------- what to show of a GLB

# Seconds between two close-ups of a speaking face.
_CLOSE_UP_SPACING = 0.2


def speaking_face(glb: str | os.PathLike, count: int = 4) -> tuple[str, tuple[float, ...]] | None:
    """The speaking mesh of ``glb`` and ``count`` moments to show it: None when no morph weights are animated.

    Returns ``(node name, times)``: the node whose weights channel drives the
    most morph targets in the first animation, and as fractions of that
    animation's duration the calmest frame (the face at rest) followed by the
    frames where the weights add up most, at least 0.2 s apart.
    """
    import numpy as np

    from vrz_cli.io.gltf.read import accessor_array, read_gltf

    document = read_gltf(glb)
    animations = document.json.get("animations") or []
    if not animations:
        return None
    animation = animations[0]
    samplers = animation.get("samplers") or []
    duration = max((float(np.max(accessor_array(document, sampler["input"]))) for sampler in samplers), default=0.0)
    best = None
    for channel in animation.get("channels") or []:
        target = channel.get("target") or {}
        if target.get("path") != "weights" or "node" not in target:
            continue
        sampler = samplers[channel["sampler"]]
        times = accessor_array(document, sampler["input"]).astype(float)
        values = accessor_array(document, sampler["output"]).astype(float).reshape(len(times), -1)
        if best is None or values.shape[1] > best[2].shape[1]:
            best = (int(target["node"]), times, values)
    if best is None or duration <= 0.0:
        return None
    node, times, values = best
    # How far each target moves the face (its POSITION bounds), so the chosen frames are the most open ones.
    reach = np.ones(values.shape[1])
    nodes = document.json.get("nodes") or []
    mesh = (document.json.get("meshes") or [])[nodes[node]["mesh"]] if "mesh" in nodes[node] else {}
    targets = ((mesh.get("primitives") or [{}])[0].get("targets") or [])
    accessors = document.json.get("accessors") or []
    for index, target in enumerate(targets[: len(reach)]):
        bounds = accessors[target["POSITION"]] if "POSITION" in target else {}
        if "min" in bounds and "max" in bounds:
            reach[index] = max(float(np.linalg.norm(bounds["min"])), float(np.linalg.norm(bounds["max"])))
    score = np.abs(values) @ reach
    chosen = [int(np.argmin(score))]
    for frame in np.argsort(-score, kind="stable"):
        if len(chosen) >= count:
            break
        if all(abs(times[frame] - times[other]) >= _CLOSE_UP_SPACING for other in chosen):
            chosen.append(int(frame))
    name = str((document.json.get("nodes") or [])[node].get("name") or "")
    return name, tuple([round(float(times[chosen[0]]) / duration, 4)] + sorted(round(float(times[frame]) / duration, 4)
                                                                             for frame in chosen[1:]))


def demo_picture_jobs(glbs, folder: str | os.PathLike) -> list[PictureJob]:
    """Pictures of each GLB in ``folder``: the figure at three times, and a speaking face close up.

    ``<stem>.png`` frames the whole figure from the front and the side at
    the start, a third and two thirds of its first animation;
    ``<stem>_face.png`` shows the speaking face (see :func:`speaking_face`)
    at rest and at its most open moments, from the front and at three-quarters.
    """
    folder = Path(folder)
    jobs = []
    for glb in glbs:
        glb = Path(glb)
        jobs.append(PictureJob(glb, folder / f"{glb.stem}.png", times=(0.0, 1 / 3, 2 / 3), title=glb.stem,
                               width=260, height=330))
        speaking = speaking_face(glb)
        if speaking is not None:
            node, times = speaking
            jobs.append(PictureJob(glb, folder / f"{glb.stem}_face.png", times=times, framing="face", focus=node or None,
                                   title=glb.stem, width=260, height=300))
    return jobs
