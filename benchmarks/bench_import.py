"""Benchmark of the full BVH → USD import, its cost curve, and batch parallelism.

Run from the repository root::

    python benchmarks/bench_import.py [--repeat 5] [--json out.json]

Measures, in one run:

1. the full in-process import of CMU 01_01 (parse, convert, layers written to
   disk; pxr already imported), with and without the generated mannequin,
   beside the PyPI parsers' parse alone (``bvh``, ``bvhio``, ``bvhtoolbox``,
   from ``bench_bvh_parse.py``);
2. the growth with 1×, 10× and 100× concatenated copies of the clip: import
   time and peak memory (tracemalloc for Python/numpy allocations, plus the
   process's peak RSS growth);
3. ``jobs=2`` against ``jobs=1`` on a 20-file library (wall time).
"""

from __future__ import annotations

import argparse
import json
import resource
import shutil
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path
from machine import machine_details  # noqa: E402  (benchmarks/machine.py)

REPO = Path(__file__).resolve().parent.parent
DATA = REPO.parent / "shared" / "data" / "bvh"
sys.path.insert(0, str(REPO / "benchmarks"))


def machine() -> dict:
    return machine_details()

def best_of(function, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        function()
        times.append(time.perf_counter() - started)
    return min(times)


def concatenated(source: Path, copies: int, folder: Path) -> Path:
    """A BVH whose motion is ``copies`` back-to-back copies of the source's frames."""
    text = source.read_text()
    header, motion = text.split("MOTION", 1)
    lines = motion.strip().splitlines()
    frames = [line for line in lines[2:] if line.strip()]
    target = folder / f"{source.stem}_x{copies}.bvh"
    with open(target, "w") as handle:
        handle.write(header)
        handle.write(f"MOTION\nFrames: {len(frames) * copies}\n{lines[1]}\n")
        for _ in range(copies):
            handle.write("\n".join(frames))
            handle.write("\n")
    return target


def bench_full_import(repeat: int, scratch: Path) -> dict:
    import vrz_cli  # noqa: F401
    from pxr import Usd  # noqa: F401
    from vrz_cli.import_bvh import ImportBvhOptions, import_bvh

    source = DATA / "01_01.bvh"
    results = {}
    for label, skin in (("vrz full import (no mesh)", None), ("vrz full import + mannequin", "smooth")):
        def run():
            target = scratch / "full"
            shutil.rmtree(target, ignore_errors=True)
            import_bvh(source, target, ImportBvhOptions(skin=skin))
        run()  # warm caches (plugin registry, first-use costs)
        results[label] = best_of(run, repeat)
    import bench_bvh_parse

    cases, missing = bench_bvh_parse.peer_cases(source)
    cases["vrz read_bvh (parse only)"] = bench_bvh_parse.vrz_cases(source)["vrz read_bvh"]
    for name, function in cases.items():
        results[f"parse only: {name}"] = bench_bvh_parse.best_of(function, repeat, budget_seconds=30.0)["best_s"]
    for name in missing:
        results[f"parse only: {name}"] = "not installed"
    return results


def bench_scaling(scratch: Path) -> list[dict]:
    import vrz_cli  # noqa: F401
    from vrz_cli.import_bvh import ImportBvhOptions, import_bvh

    rows = []
    for copies in (1, 10, 100):
        source = concatenated(DATA / "01_01.bvh", copies, scratch)
        target = scratch / f"scale_{copies}"
        rss_before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        tracemalloc.start()
        started = time.perf_counter()
        result = import_bvh(source, target, ImportBvhOptions(skin=None))
        seconds = time.perf_counter() - started
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        rss_after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        motion_file = next(result.asset_path.parent.glob("motion.*"))
        rows.append({
            "copies": copies,
            "frames": result.frames,
            "seconds": seconds,
            "seconds_per_1000_frames": 1000 * seconds / result.frames,
            "tracemalloc_peak_mb": peak / 2**20,
            "rss_growth_mb": max(0, rss_after - rss_before) / 1024,
            "motion_layer_mb": motion_file.stat().st_size / 2**20,
        })
        shutil.rmtree(target, ignore_errors=True)
        source.unlink()
    return rows


def bench_jobs(scratch: Path) -> dict:
    import vrz_cli  # noqa: F401
    from vrz_cli.batch import BatchOptions, run_batch
    from vrz_cli.import_bvh import ImportBvhOptions

    library = scratch / "library"
    library.mkdir()
    sources = sorted(DATA.rglob("*.bvh"))
    for index in range(20):
        source = sources[index % len(sources)]
        shutil.copy(source, library / f"{index:02d}_{source.name}")
    results = {}
    for jobs in (1, 2):
        out = scratch / f"jobs{jobs}"
        started = time.perf_counter()
        summary = run_batch([library], out, BatchOptions(import_options=ImportBvhOptions(skin="smooth"), jobs=jobs, glb=True))
        results[f"jobs={jobs}"] = time.perf_counter() - started
        failed = summary.failed
        if failed:
            raise RuntimeError(f"batch failures: {failed}")
        shutil.rmtree(out)
    results["speedup"] = results["jobs=1"] / results["jobs=2"]
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--json", type=Path)
    parser.add_argument("--skip-jobs", action="store_true")
    arguments = parser.parse_args()
    report = {"machine": machine()}
    with tempfile.TemporaryDirectory() as folder:
        scratch = Path(folder)
        report["full_import"] = bench_full_import(arguments.repeat, scratch)
        report["scaling"] = bench_scaling(scratch)
        if not arguments.skip_jobs:
            report["jobs"] = bench_jobs(scratch)
    print(f"machine: {report['machine']}")
    print("\n| CMU 01_01 (2,752 frames, 31 joints) | best of runs (s) |\n|---|---|")
    for name, seconds in report["full_import"].items():
        print(f"| {name} | {seconds:.4f} |" if isinstance(seconds, float) else f"| {name} | {seconds} |")
    print("\n| copies | frames | import (s) | s / 1000 frames | tracemalloc peak (MB) | RSS growth (MB) | motion layer (MB) |")
    print("|---|---|---|---|---|---|---|")
    for row in report["scaling"]:
        print(f"| {row['copies']}× | {row['frames']} | {row['seconds']:.3f} | {row['seconds_per_1000_frames']:.4f} | "
              f"{row['tracemalloc_peak_mb']:.1f} | {row['rss_growth_mb']:.1f} | {row['motion_layer_mb']:.1f} |")
    if "jobs" in report:
        jobs = report["jobs"]
        print(f"\n20 files with mannequin + GLB: jobs=1 {jobs['jobs=1']:.2f} s, jobs=2 {jobs['jobs=2']:.2f} s, "
              f"speed-up {jobs['speedup']:.2f}×")
    if arguments.json:
        arguments.json.write_text(json.dumps(report, indent=2, sort_keys=True))


if __name__ == "__main__":
    main()
