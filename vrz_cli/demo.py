"""``vrz demo``: the main job on the bundled sample.

It imports the bundled CMU walk as a layered asset with the generated
mannequin, exports it as a GLB (checked by the Khronos glTF-Validator),
round-trips it back to BVH, writes an H-Anim LOA-1 reference skeleton, and
validates every asset. Each step reports what it wrote.
"""

from __future__ import annotations

import logging
import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from .errors import VrzError

logger = logging.getLogger(__name__)


def samples_dir() -> Path:
    """The bundled samples: ``<repo>/samples`` (source checkouts and editable installs)."""
    override = os.environ.get("VRZ_SAMPLES")
    if override:
        return Path(override)
    return Path(__file__).resolve().parent.parent / "samples"


@dataclass
class DemoReport:
    lines: list[str] = field(default_factory=list)
    outputs: list[Path] = field(default_factory=list)
    failed: bool = False


def run_demo(output_dir: str | os.PathLike = "out/demo", *, validate: bool = True) -> DemoReport:
    from .export_bvh import ExportBvhOptions, export_bvh
    from .export_gltf import ExportGltfOptions, export_gltf
    from .import_bvh import ImportBvhOptions, import_bvh
    from .reference import ReferenceOptions, write_reference_skeleton
    from .validate import validate_path

    output_dir = Path(output_dir)
    sample = samples_dir() / "bvh" / "walk_35_01.bvh"
    if not sample.is_file():
        raise VrzError("bundled sample is missing", where=sample)
    if output_dir.exists():
        shutil.rmtree(output_dir)
    output_dir.mkdir(parents=True)
    report = DemoReport()

    imported = import_bvh(sample, output_dir, ImportBvhOptions(skin="smooth"))
    report.outputs.append(imported.asset_path)
    report.lines.append(
        f"imported {sample.name}: {imported.asset_path} ({imported.frames} frames at {imported.frames_per_second:g} fps, "
        f"{imported.seconds:.2f} s; unit {imported.unit}; naming {imported.convention or 'none'})"
    )
    glb_path = output_dir / f"{imported.asset_path.stem}.glb"
    exported = export_gltf(imported.asset_path, glb_path, ExportGltfOptions(validate=validate))
    report.outputs.append(glb_path)
    validator = f"; glTF-Validator: {exported.validator_errors} errors, {exported.validator_warnings} warnings" if validate else ""
    report.lines.append(
        f"exported {glb_path} ({exported.joints} joints, mannequin of {exported.vertices} vertices, "
        f"{exported.animations} animation{validator})"
    )
    bvh_path = output_dir / f"{imported.asset_path.stem}_roundtrip.bvh"
    round_trip = export_bvh(imported.asset_path, bvh_path, ExportBvhOptions())
    report.outputs.append(bvh_path)
    report.lines.append(f"exported {bvh_path} ({round_trip.frames} frames, {round_trip.joints} joints)")
    reference = write_reference_skeleton(output_dir / "hanim_loa1", ReferenceOptions(loa=1))
    report.outputs.append(reference.asset_path)
    report.lines.append(f"wrote H-Anim LOA-1 reference skeleton {reference.asset_path} ({reference.joints} joints, {reference.sites} sites)")
    if validate:
        for path in (imported.asset_path, reference.asset_path):
            findings = validate_path(path)
            errors = [finding for finding in findings if finding.severity == "error"]
            warnings = [finding for finding in findings if finding.severity == "warning"]
            report.lines.append(f"validated {path}: {len(errors)} errors, {len(warnings)} warnings")
            for finding in errors:
                report.lines.append(f"  {finding}")
            report.failed = report.failed or bool(errors)
    return report
