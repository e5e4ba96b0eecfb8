"""Run the Khronos glTF-Validator (npm package ``gltf-validator``) from Python.

The validator is the reference implementation of the glTF 2.0 rules, so vrz
checks its own output with it rather than with a rewrite of those rules. It
runs in Node through ``vrz_cli/js/validate.mjs``, which prints the validator's
JSON report; :func:`validate_gltf` turns that into a :class:`ValidatorReport`.

The npm package is found through, in order: the ``VRZ_NODE_MODULES``
environment variable (a ``node_modules`` folder), a ``node_modules`` folder in
the current directory or one of its parents, and one beside the vrz package
or its parents (the repository's ``npm install``). Node is ``VRZ_NODE`` or
``node`` on ``PATH``.

Writers that check their own GLBs ask :func:`should_validate`: a missing
validator is then one warning per process unless the caller demands the
check (``validate=True``), which makes it an error raised before anything is
written.
"""

from __future__ import annotations

import json
import logging
import os
import shutil
import subprocess
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from vrz_cli.errors import ExternalToolError, ValidationError
from vrz_cli.io.inputs import read_regular_file

logger = logging.getLogger(__name__)

__all__ = [
    "ValidatorMessage",
    "ValidatorReport",
    "ValidatorUnavailableError",
    "find_validator_package",
    "should_validate",
    "validate_gltf",
    "validator_unavailable",
]

PACKAGE_NAME = "gltf-validator"
DEFAULT_TIMEOUT_SECONDS = 120.0
SCRIPT_PATH = Path(__file__).resolve().parent / "js" / "validate.mjs"
INSTALL_HINT = "run `npm install` in the vrz repository (or `npm install gltf-validator` and set VRZ_NODE_MODULES to that node_modules folder)"

SEVERITY_NAMES = {0: "error", 1: "warning", 2: "info", 3: "hint"}


class ValidatorUnavailableError(ExternalToolError):
    """Node or the ``gltf-validator`` npm package is not installed."""


@dataclass(frozen=True)
class ValidatorMessage:
    """One issue: its code (``ACCESSOR_MIN_MISMATCH`` …), text, severity name and JSON pointer."""

    code: str
    message: str
    severity: str
    pointer: str | None = None

    def __str__(self) -> str:
        location = f" at {self.pointer}" if self.pointer else ""
        return f"{self.severity} {self.code}{location}: {self.message}"


@dataclass(frozen=True)
class ValidatorReport:
    """Counts and messages of one validation run; ``raw`` is the validator's own JSON report."""

    name: str
    errors: int
    warnings: int
    infos: int
    hints: int
    messages: tuple[ValidatorMessage, ...] = ()
    raw: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def ok(self) -> bool:
        """True when the validator found no errors."""
        return self.errors == 0

    def codes(self, severity: str | None = None) -> list[str]:
        """Issue codes, optionally only those of one severity (``"error"``, ``"warning"`` …)."""
        return [message.code for message in self.messages if severity is None or message.severity == severity]

    def summary(self) -> str:
        return f"{self.name}: {self.errors} errors, {self.warnings} warnings, {self.infos} infos, {self.hints} hints"

    @classmethod
    def from_raw(cls, raw: dict[str, Any], *, name: str) -> ValidatorReport:
        issues = raw.get("issues", {})
        messages = tuple(
            ValidatorMessage(
                code=str(item.get("code", "")),
                message=str(item.get("message", "")),
                severity=SEVERITY_NAMES.get(item.get("severity"), str(item.get("severity"))),
                pointer=item.get("pointer"),
            )
            for item in issues.get("messages", ())
        )
        return cls(
            name=name,
            errors=int(issues.get("numErrors", 0)),
            warnings=int(issues.get("numWarnings", 0)),
            infos=int(issues.get("numInfos", 0)),
            hints=int(issues.get("numHints", 0)),
            messages=messages,
            raw=raw,
        )


def _search_upwards(start: Path) -> Path | None:
    for folder in (start, *start.parents):
        candidate = folder / "node_modules" / PACKAGE_NAME
        if (candidate / "package.json").is_file():
            return candidate
    return None


def find_validator_package() -> Path:
    """The folder of the installed ``gltf-validator`` npm package.

    Raises :class:`ValidatorUnavailableError` naming the install command when
    it cannot be found.
    """
    configured = os.environ.get("VRZ_NODE_MODULES")
    if configured:
        candidate = Path(configured) / PACKAGE_NAME
        if (candidate / "package.json").is_file():
            return candidate
        raise ValidatorUnavailableError(f"VRZ_NODE_MODULES={configured!r} has no {PACKAGE_NAME} package; {INSTALL_HINT}")
    for start in (Path.cwd(), Path(__file__).resolve().parent):
        found = _search_upwards(start)
        if found is not None:
            return found
    raise ValidatorUnavailableError(f"the npm package {PACKAGE_NAME!r} is not installed; {INSTALL_HINT}")


def _node_executable() -> str:
    configured = os.environ.get("VRZ_NODE")
    if configured:
        if not (os.path.isfile(configured) and os.access(configured, os.X_OK)):
            raise ValidatorUnavailableError(f"VRZ_NODE={configured!r} is not an executable file; point it at Node 18 or newer")
        return configured
    node = shutil.which("node")
    if not node:
        raise ValidatorUnavailableError("Node.js (`node`) is not on PATH; install Node 18 or newer (Debian: apt-get install nodejs)")
    return node


def validator_unavailable() -> ValidatorUnavailableError | None:
    """Why the validator cannot run here (the npm package or Node is missing), or None when it can."""
    try:
        find_validator_package()
        _node_executable()
    except ValidatorUnavailableError as error:
        return error
    return None


_warned_unavailable = False


def should_validate(validate: bool | None) -> bool:
    """Whether a writer runs the validator on its output, for its ``validate`` option.

    ``False``: never. ``True``: always; raises :class:`ValidatorUnavailableError`
    when Node or the npm package is missing, so the caller can refuse before
    writing. ``None``: when installed; otherwise False, with one warning per
    process (a batch or the demo writing many files warns once).
    """
    global _warned_unavailable
    if validate is False:
        return False
    problem = validator_unavailable()
    if problem is None:
        return True
    if validate:
        raise problem
    if not _warned_unavailable:
        _warned_unavailable = True
        logger.warning("GLB files are written without the Khronos glTF-Validator check: %s", problem.message)
    return False


def validate_gltf(
    path_or_bytes: str | os.PathLike | bytes,
    *,
    name: str | None = None,
    base_dir: str | os.PathLike | None = None,
    timeout_seconds: float = DEFAULT_TIMEOUT_SECONDS,
    allow_outside: Iterable[str | os.PathLike] = (),
) -> ValidatorReport:
    """Validate a ``.glb``/``.gltf`` file or GLB/glTF bytes with the Khronos glTF-Validator.

    External resources (buffers, images) are read relative to the file, or
    to ``base_dir`` for bytes, by the same rule as the reader
    (:func:`vrz_cli.io.inputs.contained_path`): only regular files whose real
    path lies inside that folder or one of the ``allow_outside`` folders; any
    other URI is an ``IO_ERROR`` in the report. The file itself must be a
    regular file (a FIFO or device is refused without blocking). All issues
    are reported (no ``maxIssues`` limit). ``name`` is the asset name in the
    report (the file name by default).

    Raises :class:`ValidatorUnavailableError` when Node or the npm package is
    missing, :class:`~vrz_cli.errors.ExternalToolError` when the validator
    fails or times out, and :class:`~vrz_cli.errors.ValidationError` when it
    rejects the input as neither glTF nor GLB.
    """
    package = find_validator_package()
    node = _node_executable()
    command = [node, str(SCRIPT_PATH), "--package", str(package)]
    stdin_bytes: bytes | None = None
    if isinstance(path_or_bytes, (bytes, bytearray, memoryview)):
        stdin_bytes = bytes(path_or_bytes)
        report_name = name or "<bytes>"
        resource_dir = Path(base_dir) if base_dir is not None else None
        command += ["--uri", report_name]
        if resource_dir is not None:
            command += ["--base-dir", str(resource_dir)]
        command.append("-")
    else:
        path = Path(path_or_bytes)
        from vrz_cli.io.gltf.read import MAX_GLTF_BYTES

        # Read here and handed over on stdin: a FIFO or device is refused at
        # once instead of blocking Node's readFile.
        stdin_bytes = read_regular_file(path, what="glTF file", max_bytes=MAX_GLTF_BYTES, error=ValidationError,
                                        missing_error=ValidationError)
        report_name = name or path.name
        resource_dir = Path(base_dir) if base_dir is not None else path.resolve().parent
        command += ["--uri", report_name, "--base-dir", str(resource_dir), "-"]
    for folder in allow_outside:
        command += ["--allow-outside", str(Path(folder).resolve())]
    logger.debug("running %s", command)
    try:
        completed = subprocess.run(command, input=stdin_bytes, capture_output=True, timeout=timeout_seconds, check=False)
    except subprocess.TimeoutExpired:
        raise ExternalToolError(f"glTF-Validator took longer than {timeout_seconds} s", where=report_name) from None
    except OSError as error:
        raise ValidatorUnavailableError(f"cannot run {node!r}: {error.strerror}") from None
    stdout = completed.stdout.decode("utf-8", errors="replace").strip()
    stderr = completed.stderr.decode("utf-8", errors="replace").strip()
    try:
        raw = json.loads(stdout) if stdout else None
    except json.JSONDecodeError:
        raw = None
    if completed.returncode == 3 and isinstance(raw, dict) and "rejected" in raw:
        raise ValidationError(f"glTF-Validator rejected the input: {raw['rejected']}", where=report_name)
    if completed.returncode != 0 or not isinstance(raw, dict):
        detail = stderr.splitlines()[-1] if stderr else stdout[:200]
        raise ExternalToolError(f"glTF-Validator failed (exit {completed.returncode}): {detail}", where=report_name)
    report = ValidatorReport.from_raw(raw, name=report_name)
    logger.debug("%s", report.summary())
    return report

