"""``vrz validate``: USD's own validators, vrz's schema checks and the Khronos glTF-Validator.

Assets and USD files go through the rules of :mod:`vrz_cli.usd.checks` (one
class per check), and with ``motion`` every clip through the pose-plausibility
rules of :mod:`vrz_cli.usd.motion_checks`; glTF, GLB and VRM files through the
Khronos glTF-Validator.
Every check collects findings; none stops at the first. A finding prints as
``path: severity: message`` where path is a file, ``file#/json/pointer`` or
``file:/Prim/Path``.

A path that cannot be checked at all (a truncated or garbage layer, a folder
that is no asset, a path USD cannot represent) is one ``open`` error finding,
and the other paths are still checked; the CLI prints such findings as
``vrz validate: error: <message> (<path>)`` lines on stderr.

Exit policy: errors fail the validation (exit 1); warnings, such as a broken
motion limit, do not, unless ``strict``. Motion checks warn rather than
fail because they measure plausibility, not validity: a stylised or
hand-keyed clip may break a limit on purpose.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from pxr import Tf

from vrz_cli.errors import VrzError
from vrz_cli.io.gltf.read import MAX_GLTF_BYTES
from vrz_cli.io.gltf.validator import validate_gltf
from vrz_cli.io.inputs import read_regular_file
from vrz_cli.usd.asset_info import open_asset, printable_path, quiet_usd, tf_message
from vrz_cli.usd.checks import RULES, SEVERITIES, Finding, check_asset

__all__ = ["SEVERITIES", "Finding", "ValidateResult", "validate", "validate_path", "validate_gltf_file", "validate_usd"]

_GLTF_SUFFIXES = {".glb", ".gltf", ".vrm"}
_USD_SUFFIXES = {".usd", ".usda", ".usdc", ".usdz"}

# The ``check`` of a finding that says a path could not be opened at all.
OPEN_CHECK = "open"


@dataclass(frozen=True)
class ValidateResult:
    """The findings of every path checked, in order; ``paths``: how many paths were checked;
    ``strict``: warnings fail the validation too."""

    findings: list[Finding]
    paths: int
    strict: bool = False

    @property
    def errors(self) -> int:
        return sum(1 for finding in self.findings if finding.severity == "error")

    @property
    def warnings(self) -> int:
        return sum(1 for finding in self.findings if finding.severity == "warning")

    @property
    def failed(self) -> bool:
        return self.errors > 0 or (self.strict and self.warnings > 0)

    @property
    def unopened(self) -> list[Finding]:
        """The findings of paths that could not be opened (one each)."""
        return [finding for finding in self.findings if finding.check == OPEN_CHECK]

    def summary_lines(self) -> list[str]:
        """One line per finding of the paths that could be opened."""
        return [str(finding) for finding in self.findings if finding.check != OPEN_CHECK]

    def error_lines(self) -> list[str]:
        """One ``<message> (<path>)`` line per path that could not be opened."""
        return [f"{finding.message} ({finding.path})" for finding in self.unopened]

    def totals_line(self) -> str:
        """How many paths were checked and the error and warning counts."""
        return f"{self.paths} checked: {self.errors} errors, {self.warnings} warnings"


def validate(paths, *, allow_outside: Iterable[str | os.PathLike] = (), motion: bool = False,
             strict: bool = False) -> ValidateResult:
    """Validate each of ``paths`` (asset folders, USD files, glTF/GLB/VRM files).

    ``allow_outside``: folders besides a glTF file's own that its buffer and
    image URIs may point into (see :func:`vrz_cli.io.inputs.contained_path`).
    ``motion``: also run the pose-plausibility rules on every clip of an
    asset or USD file. ``strict``: warnings fail the validation too.
    """
    paths = list(paths)
    allow_outside = tuple(allow_outside)
    findings: list[Finding] = []
    for path in paths:
        findings.extend(validate_path(path, allow_outside=allow_outside, motion=motion))
    return ValidateResult(findings, len(paths), strict=strict)


def validate_path(path: str | os.PathLike, *, allow_outside: Iterable[str | os.PathLike] = (),
                  motion: bool = False) -> list[Finding]:
    """Validate an asset folder, a USD file or a glTF/GLB/VRM file (``motion``: the clips' plausibility too)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix in _GLTF_SUFFIXES and not path.is_dir():
        findings = validate_gltf_file(path, allow_outside=allow_outside)
        if motion:
            findings.append(Finding(printable_path(path), "info", "motion checks run on assets; import the file to check its clips",
                                    "motion"))
        return findings
    if path.is_dir() or suffix in _USD_SUFFIXES:
        return validate_usd(path, motion=motion)
    return [Finding(printable_path(path), "error", f"unsupported file type {suffix!r} (expected an asset, USD or glTF)", "input")]


def validate_gltf_file(path: Path, *, allow_outside: Iterable[str | os.PathLike] = ()) -> list[Finding]:
    """The Khronos glTF-Validator's messages on a glTF/GLB/VRM file (a missing validator is one error finding).

    A path that is not a regular file (a FIFO, a device) is one ``open``
    finding, found without reading it.
    """
    try:
        data = read_regular_file(path, what="glTF file", max_bytes=MAX_GLTF_BYTES)
    except VrzError as error:
        return [Finding(printable_path(path), "error", error.message, OPEN_CHECK)]
    try:
        report = validate_gltf(data, name=path.name, base_dir=path.resolve().parent, allow_outside=allow_outside)
    except VrzError as error:
        return [Finding(printable_path(path), "error", str(error), "gltf-validator")]
    findings = []
    shown = printable_path(path)
    for message in report.messages:
        severity = message.severity if message.severity in ("error", "warning") else "info"
        where = f"{shown}#{message.pointer}" if message.pointer else shown
        findings.append(Finding(where, severity, f"{message.code}: {message.message}", "gltf-validator"))
    return findings


def validate_usd(path: Path, *, motion: bool = False) -> list[Finding]:
    """The registered rules of :mod:`vrz_cli.usd.checks` on an asset folder or USD file, with ``motion``
    also the rules of :mod:`vrz_cli.usd.motion_checks`.

    An asset that cannot be opened, or that USD fails on while it is checked,
    is one error finding (check ``open``) naming the layer at fault.
    """
    try:
        asset = open_asset(path)
    except VrzError as error:
        return [Finding(error.where or printable_path(path), "error", error.message, OPEN_CHECK)]
    try:
        rules = None
        if motion:
            from vrz_cli.usd.motion_checks import motion_rules

            rules = [*RULES, *motion_rules()]
        with quiet_usd():
            return check_asset(asset, rules)
    except Tf.ErrorException as error:
        return [Finding(printable_path(asset.root_path), "error", f"cannot read the asset: {tf_message(error)}", OPEN_CHECK)]
