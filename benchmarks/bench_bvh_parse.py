#!/usr/bin/env python3
"""Benchmark: vrz's BVH parser against the PyPI BVH parsers on CMU 01_01.

Times (best of N wall-clock runs, ``time.perf_counter``):

* vrz ``read_bvh`` and ``read_bvh`` + ``local_transforms`` (quaternions for
  every joint and frame), and ``format_bvh`` for the way back;
* ``bvh`` (``Bvh(text)``, then every joint's channels for every frame through
  its ``frames_joint_channels`` API, and, as a cheaper equivalent, its
  ``frames`` table converted to floats);
* ``bvhio`` (``readAsBvh`` and ``readAsHierarchy``);
* ``bvhtoolbox`` (``BvhTree(text)`` plus ``get_motion_data``).

Every peer reads the file and produces all channel values of all frames, so
the work is comparable. Runs that take long are repeated less often (see
``--budget``). The scaling mode parses 1×, 10× and 100× the motion of 01_01
(synthesised in a temporary directory) and reports time and peak memory:
the tracemalloc peak of one parse and the maximum RSS of a fresh process.

Usage::

    python benchmarks/bench_bvh_parse.py [--file 01_01.bvh] [--repeat 5] [--scaling] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
import warnings
from pathlib import Path
from typing import Callable
from machine import machine_details  # noqa: E402  (benchmarks/machine.py)

# The shared data sits beside the repository, as in tests/conftest.py.
DEFAULT_FILE = Path(__file__).resolve().parents[2] / "shared" / "data" / "bvh" / "01_01.bvh"


def best_of(function: Callable[[], object], repeat: int, budget_seconds: float) -> dict:
    """Wall times of up to ``repeat`` runs; stops early once ``budget_seconds`` are spent."""
    times = []
    spent = 0.0
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        elapsed = time.perf_counter() - start
        times.append(elapsed)
        spent += elapsed
        if spent > budget_seconds:
            break
    return {"best_s": min(times), "median_s": statistics.median(times), "runs": len(times)}


def vrz_cases(path: Path) -> dict[str, Callable[[], object]]:
    from vrz_cli.io.bvh import format_bvh, local_transforms, read_bvh

    parsed = read_bvh(path)
    translations, rotations = local_transforms(parsed)

    def read_and_transform():
        bvh_file = read_bvh(path)
        return local_transforms(bvh_file)

    def write_text():
        return format_bvh(
            parsed.joint_names, parsed.parents, parsed.offsets, parsed.channels, parsed.end_sites,
            translations, rotations, parsed.frame_time,
        )

    return {
        "vrz read_bvh": lambda: read_bvh(path),
        "vrz read_bvh + local_transforms": read_and_transform,
        "vrz local_transforms (parsed file)": lambda: local_transforms(parsed),
        "vrz format_bvh (write text)": write_text,
    }


def peer_cases(path: Path) -> tuple[dict[str, Callable[[], object]], list[str]]:
    cases: dict[str, Callable[[], object]] = {}
    missing = []
    try:
        import bvh as bvh_package
        import numpy

        def bvh_public_api():
            with open(path) as stream:
                mocap = bvh_package.Bvh(stream.read())
            return [mocap.frames_joint_channels(joint, mocap.joint_channels(joint)) for joint in mocap.get_joints_names()]

        def bvh_frames_table():
            with open(path) as stream:
                mocap = bvh_package.Bvh(stream.read())
            return numpy.array(mocap.frames, dtype=float)

        cases["bvh: Bvh + frames_joint_channels (all joints)"] = bvh_public_api
        cases["bvh: Bvh + frames table as floats"] = bvh_frames_table
    except ImportError:
        missing.append("bvh")
    try:
        import bvhio

        cases["bvhio: readAsBvh"] = lambda: bvhio.readAsBvh(os.fspath(path))
        cases["bvhio: readAsHierarchy"] = lambda: bvhio.readAsHierarchy(os.fspath(path))
    except ImportError:
        missing.append("bvhio")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import bvhtoolbox

        def bvhtoolbox_reader():
            with open(path) as stream:
                tree = bvhtoolbox.BvhTree(stream.read())
            return bvhtoolbox.get_motion_data(tree)

        cases["bvhtoolbox: BvhTree + get_motion_data"] = bvhtoolbox_reader
    except ImportError:
        missing.append("bvhtoolbox")
    return cases, missing


def synthesise(source: Path, factor: int, directory: Path) -> Path:
    """01_01's hierarchy with its motion rows repeated ``factor`` times."""
    raw = source.read_bytes()
    header_end = raw.index(b"\n", raw.index(b"Frame Time")) + 1
    header, rows = raw[:header_end], raw[header_end:]
    if not rows.endswith(b"\n"):
        rows += b"\n"
    from vrz_cli.io.bvh import read_bvh

    frames = read_bvh(source).frame_count
    start = header.index(b"Frames:")
    stop = header.index(b"\n", start)
    header = header[:start] + b"Frames: %d" % (frames * factor) + header[stop:]
    target = directory / f"{source.stem}_x{factor}.bvh"
    with open(target, "wb") as stream:
        stream.write(header)
        for _ in range(factor):
            stream.write(rows)
    return target


def scaling_child(path: str, repeat: int) -> None:
    """Run inside a fresh interpreter: time, tracemalloc peak and max RSS for one file."""
    import resource

    from vrz_cli.io.bvh import read_bvh

    timing = best_of(lambda: read_bvh(path), repeat, budget_seconds=30.0)
    tracemalloc.start()
    parsed = read_bvh(path)
    _, traced_peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    max_rss_kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(json.dumps({
        **timing,
        "frames": parsed.frame_count,
        "channels": parsed.channel_count,
        "motion_bytes": parsed.motion.nbytes,
        "tracemalloc_peak_bytes": traced_peak,
        "max_rss_bytes": max_rss_kib * 1024,
    }))


def run_scaling(source: Path, factors: list[int], repeat: int) -> list[dict]:
    results = []
    with tempfile.TemporaryDirectory(prefix="vrz-bvh-bench-") as directory:
        for factor in factors:
            path = synthesise(source, factor, Path(directory))
            completed = subprocess.run(
                [sys.executable, __file__, "--scaling-child", os.fspath(path), "--repeat", str(repeat if factor < 100 else min(repeat, 3))],
                check=True, capture_output=True, text=True,
            )
            measured = json.loads(completed.stdout.strip().splitlines()[-1])
            measured.update({"factor": factor, "file_bytes": path.stat().st_size})
            results.append(measured)
            path.unlink()
    return results


def markdown_timings(rows: list[dict]) -> str:
    fastest = {row["name"]: row["best_s"] for row in rows}
    reference = fastest.get("vrz read_bvh")
    lines = ["| Case | Best (s) | Median (s) | Runs | × vrz read_bvh |", "|---|---:|---:|---:|---:|"]
    for row in rows:
        ratio = f"{row['best_s'] / reference:.1f}" if reference else "–"
        lines.append(f"| {row['name']} | {row['best_s']:.4f} | {row['median_s']:.4f} | {row['runs']} | {ratio} |")
    return "\n".join(lines)


def markdown_scaling(rows: list[dict]) -> str:
    lines = [
        "| Motion | Frames | File (MB) | Parse best (s) | s per MB | tracemalloc peak (MB) | Peak ÷ file | Max RSS (MB) |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for row in rows:
        megabytes = row["file_bytes"] / 1e6
        lines.append(
            f"| {row['factor']}× | {row['frames']} | {megabytes:.1f} | {row['best_s']:.3f} | {row['best_s'] / megabytes:.4f} |"
            f" {row['tracemalloc_peak_bytes'] / 1e6:.0f} | {row['tracemalloc_peak_bytes'] / row['file_bytes']:.1f} |"
            f" {row['max_rss_bytes'] / 1e6:.0f} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--file", type=Path, default=DEFAULT_FILE, help="BVH file to time (default: CMU 01_01)")
    parser.add_argument("--repeat", type=int, default=5, help="runs per case; the best is reported")
    parser.add_argument("--budget", type=float, default=20.0, help="stop repeating a case after this many seconds")
    parser.add_argument("--no-peers", action="store_true", help="time vrz only")
    parser.add_argument("--scaling", action="store_true", help="also run the 1×/10×/100× scaling mode")
    parser.add_argument("--factors", default="1,10,100", help="comma-separated motion multiples for --scaling")
    parser.add_argument("--json", type=Path, help="write all results to this JSON file")
    parser.add_argument("--scaling-child", help=argparse.SUPPRESS)
    arguments = parser.parse_args(argv)

    if arguments.scaling_child:
        scaling_child(arguments.scaling_child, arguments.repeat)
        return 0
    if not arguments.file.is_file():
        parser.error(f"BVH file not found: {arguments.file}")

    report: dict = {"machine": machine_details("bvh", "bvhio", "bvhtoolbox"), "file": os.fspath(arguments.file),
                    "file_bytes": arguments.file.stat().st_size, "repeat": arguments.repeat}
    cases = vrz_cases(arguments.file)
    missing: list[str] = []
    if not arguments.no_peers:
        peers, missing = peer_cases(arguments.file)
        cases.update(peers)
    rows = []
    for name, function in cases.items():
        print(f"timing {name} …", file=sys.stderr, flush=True)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            rows.append({"name": name, **best_of(function, arguments.repeat, arguments.budget)})
    report["timings"] = rows
    report["missing_peers"] = missing

    machine = report["machine"]
    print(f"## BVH parse benchmark: {arguments.file.name} ({report['file_bytes']:,} bytes)\n")
    print(f"CPU: {machine['cpu_model']} ({machine['logical_cpus']} logical CPUs); Python {machine['python']};"
          f" numpy {machine['numpy']}; {machine['platform']}")
    print("Peers: " + ", ".join(f"{name} {version}" for name, version in machine["packages"].items() if name != "numpy"))
    if missing:
        print(f"Not installed: {', '.join(missing)}")
    print()
    print(markdown_timings(rows))

    if arguments.scaling:
        factors = [int(value) for value in arguments.factors.split(",") if value.strip()]
        print("timing scaling mode …", file=sys.stderr, flush=True)
        report["scaling"] = run_scaling(arguments.file, factors, arguments.repeat)
        print("\n### Scaling (vrz read_bvh, concatenated motion)\n")
        print(markdown_scaling(report["scaling"]))

    if arguments.json:
        arguments.json.write_text(json.dumps(report, indent=2, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
