"""Independent checks of glTF files for tests: the Khronos validator and tinygltf.

``tinygltf_load`` compiles ``tinygltf_load.cpp`` once (cached under
``<repo>/build/tinygltf/<source hash>/``) and runs it on a file.
``assert_valid_glb`` requires zero validator errors and a successful
tinygltf load, and returns both results.

:class:`ToolUnavailable` is raised only when a tool is truly absent (no
compiler, no ``tiny_gltf.h``). ``assert_valid_glb`` asks
:func:`support.tools.require_tool` for both tools first, so every test that
checks a GLB skips (or, in CI, fails) alike when one is missing.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import tempfile
import warnings
from pathlib import Path
from typing import Any

from vrz_cli.errors import ExternalToolError, ValidationError
from vrz_cli.io.gltf.validator import ValidatorReport, validate_gltf

REPO_ROOT = Path(__file__).resolve().parents[2]
LOADER_SOURCE = Path(__file__).resolve().parent / "tinygltf_load.cpp"
BUILD_ROOT = REPO_ROOT / "build" / "tinygltf"
TINYGLTF_HEADER = Path("/usr/include/tiny_gltf.h")
NLOHMANN_HEADER = Path("/usr/include/nlohmann/json.hpp")
STB_INCLUDE_DIR = Path("/usr/include/stb")
COMPILE_TIMEOUT_SECONDS = 300.0
RUN_TIMEOUT_SECONDS = 60.0


class ToolUnavailable(ExternalToolError):
    """A compiler, header or runtime needed by a check is not installed."""


def _compile_flags() -> list[str]:
    flags = ["-O1", "-std=c++17", "-w"]
    if (STB_INCLUDE_DIR / "stb_image.h").is_file() and (STB_INCLUDE_DIR / "stb_image_write.h").is_file():
        flags.append(f"-I{STB_INCLUDE_DIR}")
    else:
        flags.append("-DVRZ_NO_STB")
    return flags


def tinygltf_executable() -> Path:
    """Path of the compiled loader, building it if the cached copy is missing."""
    compiler = os.environ.get("CXX") or shutil.which("g++")
    if not compiler:
        raise ToolUnavailable("no C++ compiler (g++) on PATH; Debian: apt-get install g++")
    for header, package in ((TINYGLTF_HEADER, "libtinygltf-dev"), (NLOHMANN_HEADER, "nlohmann-json3-dev")):
        if not header.is_file():
            raise ToolUnavailable(f"{header} is missing; Debian: apt-get install {package}")
    flags = _compile_flags()
    digest = hashlib.sha256(LOADER_SOURCE.read_bytes() + " ".join(flags).encode()).hexdigest()[:16]
    executable = BUILD_ROOT / digest / "tinygltf_load"
    if executable.is_file():
        return executable
    executable.parent.mkdir(parents=True, exist_ok=True)
    # Compile to a private name and rename, so concurrent test processes
    # never run a half-written binary.
    handle, temporary = tempfile.mkstemp(prefix=".tinygltf_load.", dir=executable.parent)
    os.close(handle)
    try:
        completed = subprocess.run(
            [compiler, *flags, str(LOADER_SOURCE), "-o", temporary],
            capture_output=True,
            timeout=COMPILE_TIMEOUT_SECONDS,
            check=False,
        )
        if completed.returncode != 0:
            raise ExternalToolError(f"compiling {LOADER_SOURCE.name} failed:\n{completed.stderr.decode(errors='replace')[-4000:]}")
        os.chmod(temporary, 0o755)
        os.replace(temporary, executable)
    finally:
        Path(temporary).unlink(missing_ok=True)
    return executable


def tinygltf_load(path: str | os.PathLike) -> dict[str, Any]:
    """Load ``path`` with tinygltf; returns its counts (nodes, meshes, skins, …, warnings).

    Raises :class:`~vrz_cli.errors.ValidationError` with tinygltf's message
    when the file does not load.
    """
    executable = tinygltf_executable()
    completed = subprocess.run([str(executable), os.fspath(path)], capture_output=True, timeout=RUN_TIMEOUT_SECONDS, check=False)
    if completed.returncode != 0:
        message = completed.stderr.decode(errors="replace").strip()
        raise ValidationError(f"tinygltf could not load the file: {message}", where=os.fspath(path))
    return json.loads(completed.stdout)


def assert_valid_glb(path: str | os.PathLike) -> tuple[ValidatorReport, dict[str, Any]]:
    """Require 0 Khronos validator errors and a clean tinygltf load of ``path``.

    Validator warnings are surfaced with :func:`warnings.warn`. Returns the
    validator report and the tinygltf counts. Skips the test (fails it in CI)
    when the validator or tinygltf is missing.
    """
    from support.tools import require_tool

    require_tool("gltf-validator", "tinygltf")
    report = validate_gltf(path)
    if report.errors:
        listed = "\n".join(str(message) for message in report.messages if message.severity == "error")
        raise AssertionError(f"glTF-Validator found {report.errors} errors in {os.fspath(path)}:\n{listed}")
    for message in report.messages:
        if message.severity == "warning":
            warnings.warn(f"glTF-Validator: {message}", stacklevel=2)
    counts = tinygltf_load(path)
    return report, counts
