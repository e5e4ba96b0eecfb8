"""Retargeting speed: CMU 01_01 (22.9 s of motion) onto other skeletons, footskate cleanup included.

Run from the repository root::

    python benchmarks/bench_retarget.py [--repeat 3] [--targets ASSET...]

Targets by default: the H-Anim LOA-1 and LOA-2 reference skeletons and the CMU
3dsMax-release skeleton; ``--targets`` adds assets (e.g. imported characters).
Reports the retarget time (core: transfer + cleanup) and the whole step
(reading both assets, solving, writing the output asset), and the ratio to
real time (motion seconds / wall seconds; the goal is ≥ 100×). The slip
figures come from one more run with the report, which costs an extra
forward-kinematics pass and is not timed.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
DATA = REPO.parent / "shared" / "data" / "bvh"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--targets", nargs="*", type=Path, default=[])
    arguments = parser.parse_args()
    import vrz_cli  # noqa: F401
    from vrz_cli.usd.skel import find_skeleton_prim
    from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
    from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton
    from vrz_cli.retarget import RetargetOptions, retarget
    from vrz_cli.usd.stage import Asset

    with tempfile.TemporaryDirectory() as folder:
        scratch = Path(folder)
        source = import_bvh(DATA / "01_01.bvh", scratch, ImportBvhOptions(skin=None)).asset_path.parent
        targets = {
            "H-Anim LOA-1": hanim_skeleton(scratch / "loa1", HanimSkeletonOptions(loa=1, skin=None, time_codes_per_second=120)).asset_path.parent,
            "H-Anim LOA-2": hanim_skeleton(scratch / "loa2", HanimSkeletonOptions(loa=2, skin=None, time_codes_per_second=120)).asset_path.parent,
            "CMU 3dsMax 131_01": import_bvh(DATA / "131_01.bvh", scratch, ImportBvhOptions(skin=None)).asset_path.parent,
        }
        targets.update({path.name: path for path in arguments.targets})
        print("| target | joints | frames | step (s) | core (s) | × real time (step) | slip after (m/s, L/R) |")
        print("|---|---:|---:|---:|---:|---:|---|")
        for name, target in targets.items():
            best_step, best_core, report = float("inf"), float("inf"), None
            for _ in range(arguments.repeat):
                out = scratch / "out"
                shutil.rmtree(out, ignore_errors=True)
                started = time.perf_counter()
                result = retarget(source, target, out, RetargetOptions())
                best_step = min(best_step, time.perf_counter() - started)
                report = result.report["clips"][0]
                best_core = min(best_core, report["solve_seconds"])
            shutil.rmtree(scratch / "out", ignore_errors=True)
            measured = retarget(source, target, scratch / "out", RetargetOptions(report=True)).report["clips"][0]
            slip = measured["foot_slip"]
            slips = "/".join(f"{slip[side]['target_after_mps']:.4f}" for side in ("left", "right") if side in slip)
            target_asset = Asset.open(target)
            joint_count = len(find_skeleton_prim(target_asset).GetAttribute("joints").Get())
            print(f"| {name} | {joint_count} | {report['frames']} | {best_step:.3f} | {best_core:.3f} | "
                  f"{report['seconds_of_motion'] / best_step:.0f}× | {slips} |")


if __name__ == "__main__":
    sys.exit(main())
