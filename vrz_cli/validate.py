"""``vrz validate``: USD's own validators, vrz's schema checks and the Khronos glTF-Validator.

Assets and USD files go through the rules of :mod:`vrz_cli.usd.checks` (one
class per check); glTF, GLB and VRM files through the Khronos glTF-Validator.
Every check collects findings; none stops at the first. A finding prints as
``path: severity: message`` where path is a file, ``file#/json/pointer`` or
``file:/Prim/Path``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from vrz_cli.errors import VrzError
from vrz_cli.io.gltf.validator import validate_gltf
from vrz_cli.usd.checks import SEVERITIES, Finding, check_asset
from vrz_cli.usd.stage import Asset

__all__ = ["SEVERITIES", "Finding", "ValidateResult", "validate", "validate_path", "validate_gltf_file", "validate_usd"]

_GLTF_SUFFIXES = {".glb", ".gltf", ".vrm"}
_USD_SUFFIXES = {".usd", ".usda", ".usdc", ".usdz"}


@dataclass(frozen=True)
class ValidateResult:
    """The findings of every path checked, in order; ``paths``: how many paths were checked."""

    findings: list[Finding]
    paths: int

    @property
    def errors(self) -> int:
        return sum(1 for finding in self.findings if finding.severity == "error")

    @property
    def warnings(self) -> int:
        return sum(1 for finding in self.findings if finding.severity == "warning")

    @property
    def failed(self) -> bool:
        return self.errors > 0

    def summary_lines(self) -> list[str]:
        """One line per finding."""
        return [str(finding) for finding in self.findings]

    def totals_line(self) -> str:
        """How many paths were checked and the error and warning counts."""
        return f"{self.paths} checked: {self.errors} errors, {self.warnings} warnings"


def validate(paths) -> ValidateResult:
    """Validate each of ``paths`` (asset folders, USD files, glTF/GLB/VRM files)."""
    paths = list(paths)
    findings: list[Finding] = []
    for path in paths:
        findings.extend(validate_path(path))
    return ValidateResult(findings, len(paths))


def validate_path(path: str | os.PathLike) -> list[Finding]:
    """Validate an asset folder, a USD file or a glTF/GLB/VRM file."""
    path = Path(path)
    suffix = path.suffix.lower()
    if path.is_file() and suffix in _GLTF_SUFFIXES:
        return validate_gltf_file(path)
    if path.is_dir() or suffix in _USD_SUFFIXES:
        return validate_usd(path)
    return [Finding(str(path), "error", f"unsupported file type {suffix!r} (expected an asset, USD or glTF)", "input")]


def validate_gltf_file(path: Path) -> list[Finding]:
    """The Khronos glTF-Validator's messages on a glTF/GLB/VRM file (a missing validator is one error finding)."""
    try:
        report = validate_gltf(path)
    except VrzError as error:
        return [Finding(str(path), "error", str(error), "gltf-validator")]
    findings = []
    for message in report.messages:
        severity = message.severity if message.severity in ("error", "warning") else "info"
        where = f"{path}#{message.pointer}" if message.pointer else str(path)
        findings.append(Finding(where, severity, f"{message.code}: {message.message}", "gltf-validator"))
    return findings


def validate_usd(path: Path) -> list[Finding]:
    """The registered rules of :mod:`vrz_cli.usd.checks` on an asset folder or USD file."""
    try:
        asset = Asset.open(path)
    except VrzError as error:
        return [Finding(str(path), "error", error.message, "open")]
    return check_asset(asset)
