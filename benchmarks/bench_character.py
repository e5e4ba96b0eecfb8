"""Benchmark of ``import-character``: time and memory per character against trimesh, and LOD cost.

Run from the repository root::

    python benchmarks/bench_character.py [--repeat 3] [--json out.json]

Measures, per file in ``../shared/data/gltf``:

1. the full in-process import (read, decode, layers and textures written to
   disk; pxr already imported) and, beside it, ``trimesh.load`` of the same
   file (a plain scene load: meshes and textures, no skin, no animation);
   best wall time of ``--repeat`` runs;
2. peak memory of one import: the peak of Python/numpy allocations
   (tracemalloc) and the growth of the process's peak RSS over the state
   after the libraries were imported. Each measurement runs in a fresh
   child process, since peak RSS never goes down;
3. LOD generation (decimation plus the transfer of skin weights, UVs,
   normals and blend shapes) for ratios 0.5 and 0.2 on the characters'
   meshes, and separately the Hausdorff distance measurement, both in
   seconds per 100,000 source triangles.
"""

from __future__ import annotations

import argparse
import json
import resource
import shutil
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
DATA = REPO.parent / "shared" / "data" / "gltf"
sys.path.insert(0, str(REPO / "benchmarks"))
from machine import machine_details  # noqa: E402  (benchmarks/machine.py)

LOD_RATIOS = (0.5, 0.2)


def character_files() -> list[Path]:
    return sorted(path for path in DATA.rglob("*") if path.suffix in (".glb", ".gltf", ".vrm"))


def best_of(function, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        function()
        times.append(time.perf_counter() - started)
    return min(times)


def _loader(kind: str, source: Path, scratch: Path):
    if kind == "vrz":
        import logging

        import vrz_cli  # noqa: F401
        from pxr import Usd  # noqa: F401
        from vrz_cli.import_character import import_character

        logging.getLogger("vrz_cli").setLevel(logging.ERROR)

        def run():
            target = scratch / "asset"
            shutil.rmtree(target, ignore_errors=True)
            import_character(source, target)
        return run
    import trimesh

    # trimesh picks its loader by extension; a VRM is a GLB.
    file_type = "glb" if source.suffix == ".vrm" else None

    def run():
        trimesh.load(str(source), file_type=file_type)
    return run


def child(kind: str, source: Path, repeat: int) -> dict:
    """One loader on one file in this (fresh) process: best time, tracemalloc peak, RSS growth."""
    scratch = Path(tempfile.mkdtemp(prefix="vrz-bench-character-"))
    try:
        run = _loader(kind, source, scratch)
        rss_before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        tracemalloc.start()
        started = time.perf_counter()
        run()
        first = time.perf_counter() - started
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        rss_after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        best = min(first, best_of(run, max(repeat - 1, 0))) if repeat > 1 else first
        return {"seconds": best, "first_seconds": first, "tracemalloc_peak_mb": peak / 2**20,
                "rss_growth_mb": (rss_after - rss_before) / 1024.0}
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def run_child(kind: str, source: Path, repeat: int) -> dict:
    completed = subprocess.run([sys.executable, __file__, "--child", kind, str(source), "--repeat", str(repeat)],
                               capture_output=True, text=True, check=False)
    if completed.returncode != 0:
        return {"error": completed.stderr.strip().splitlines()[-1] if completed.stderr.strip() else "failed"}
    return json.loads(completed.stdout.strip().splitlines()[-1])


def bench_imports(repeat: int) -> list[dict]:
    rows = []
    for path in character_files():
        vrz = run_child("vrz", path, repeat)
        peer = run_child("trimesh", path, repeat)
        rows.append({"file": path.name, "bytes": path.stat().st_size, "vrz": vrz, "trimesh": peer})
        vrz_text = f"{vrz['seconds']:.3f} s, {vrz['tracemalloc_peak_mb']:.1f} MB traced, {vrz['rss_growth_mb']:.1f} MB RSS" if "seconds" in vrz else vrz["error"]
        peer_text = f"{peer['seconds']:.3f} s, {peer['tracemalloc_peak_mb']:.1f} MB traced, {peer['rss_growth_mb']:.1f} MB RSS" if "seconds" in peer else peer["error"]
        print(f"{path.name:48s} vrz {vrz_text:44s} trimesh {peer_text}", flush=True)
    return rows


def bench_lods(repeat: int) -> list[dict]:
    import logging

    import vrz_cli  # noqa: F401
    from vrz_cli.core.mesh import decimated
    from vrz_cli.io.gltf.character import read_character
    from vrz_cli.core.lod import hausdorff_distance

    logging.getLogger("vrz_cli").setLevel(logging.ERROR)
    rows = []
    for name in ("valid/Asian_F_1_Casual.glb", "khronos/CesiumMan.glb", "khronos/Fox.glb"):
        character = read_character(DATA / name)
        meshes = [mesh for mesh in character.meshes if len(mesh.triangles) >= 16]
        triangles = sum(len(mesh.triangles) for mesh in meshes)
        for ratio in LOD_RATIOS:
            kept = []

            def build():
                kept.clear()
                kept.extend(decimated(mesh, ratio, 8, measure=False)[0] for mesh in meshes)

            def measure():
                return max(hausdorff_distance(mesh.points, mesh.triangles, reduced.points, reduced.triangles, samples=10_000)
                           for mesh, reduced in zip(meshes, kept))

            seconds = best_of(build, repeat)
            started = time.perf_counter()
            hausdorff = measure()
            hausdorff_seconds = time.perf_counter() - started
            reduced = sum(len(mesh.triangles) for mesh in kept)
            row = {"file": Path(name).name, "ratio": ratio, "source_triangles": triangles, "triangles": reduced,
                   "seconds": seconds, "seconds_per_100k_triangles": seconds * 100_000 / triangles, "hausdorff_m": hausdorff,
                   "hausdorff_seconds_per_100k_triangles": hausdorff_seconds * 100_000 / triangles}
            rows.append(row)
            print(f"LOD {row['file']:24s} ratio {ratio:<4g} {triangles:6d} → {reduced:6d} triangles  build {seconds:.2f} s "
                  f"({row['seconds_per_100k_triangles']:.2f} s / 100k triangles)  Hausdorff {hausdorff:.4g} m "
                  f"({row['hausdorff_seconds_per_100k_triangles']:.2f} s / 100k triangles)", flush=True)
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--json", type=Path, help="write the figures here")
    parser.add_argument("--child", nargs=2, metavar=("KIND", "FILE"), help=argparse.SUPPRESS)
    arguments = parser.parse_args()
    if arguments.child:
        print(json.dumps(child(arguments.child[0], Path(arguments.child[1]), arguments.repeat)))
        return
    report = {"machine": machine_details("usd-core", "trimesh", "fast-simplification", "OpenImageIO"),
              "imports": bench_imports(arguments.repeat), "lods": bench_lods(arguments.repeat)}
    if arguments.json:
        arguments.json.write_text(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
