"""Benchmark of LOD generation with attribute transfer, per 100k source triangles.

Run from the repository root::

    python benchmarks/bench_lod.py [--repeat 3] [--hausdorff] [--json out.json]

Measures, best of ``--repeat`` wall-clock runs (``time.perf_counter``):

1. synthetic spheres of 81,920 and 327,680 triangles carrying everything a
   character mesh carries (normals, UVs, 4 joint influences over 20 joints,
   8 dense blend shapes), decimated to 50 %, 25 % and 10 % by
   :func:`vrz_cli.core.lod.build_lod`: the decimation alone
   (``fast_simplification``), the location of the new vertices and the
   transfer of every attribute, and the total, each also per 100k triangles;
2. the real avatar body ``H_DDS_HighRes`` of Asian_F_1_Casual.glb (41,792
   triangles, 65 blend shapes, 10 UV islands): its EXT_meshopt_compression
   decode time first, then the same LOD measurements.

With ``--hausdorff`` the symmetric Hausdorff distance of every LOD to its
source is reported too, relative to the bounding-box diagonal (slower).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
DATA = REPO.parent / "shared" / "data" / "gltf"
sys.path.insert(0, str(REPO))

from vrz_cli.core import lod
from vrz_cli.io.gltf import meshopt
from vrz_cli.core import skinning # noqa: E402
from vrz_cli.io.gltf.read import accessor_array, read_gltf  # noqa: E402
from machine import machine_details  # noqa: E402  (benchmarks/machine.py)

RATIOS = (0.5, 0.25, 0.1)


def machine() -> dict:
    return machine_details("fast-simplification")

def best_of(repeat: int, work) -> tuple[float, object]:
    times, result = [], None
    for _ in range(repeat):
        started = time.perf_counter()
        result = work()
        times.append(time.perf_counter() - started)
    return min(times), result


def synthetic_character(subdivisions: int) -> dict:
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=subdivisions)
    points = np.asarray(sphere.vertices, dtype=np.float64) * [0.3, 0.9, 0.25] + [0.0, 0.9, 0.0]
    rng = np.random.default_rng(subdivisions)
    joints = 20
    centres = rng.normal(size=(joints, 3)) * [0.3, 0.5, 0.2] + [0.0, 0.9, 0.0]
    distance = np.linalg.norm(points[:, None] - centres[None], axis=2)
    nearest = np.argsort(distance, axis=1)[:, :4]
    weights = 1.0 / (np.take_along_axis(distance, nearest, axis=1) + 1e-3)
    uvs = np.stack((0.5 + 0.5 * np.arctan2(points[:, 2], points[:, 0]) / np.pi, (points[:, 1] - points[:, 1].min()) / np.ptp(points[:, 1])), axis=1)
    shapes = np.stack([np.sin((shape + 1) * points) * 0.01 for shape in range(8)])
    normals = np.asarray(sphere.vertex_normals, dtype=np.float64)
    indices, weights = skinning.normalize_influences(nearest, weights, max_influences=4)
    return {
        "name": f"sphere, {len(sphere.faces)} triangles",
        "points": points,
        "triangles": np.asarray(sphere.faces, dtype=np.int64),
        "normals": normals,
        "joint_indices": indices,
        "joint_weights": weights,
        "blend_shape_offsets": shapes,
        "attributes": {"st": uvs},
    }


def avatar_body(repeat: int) -> tuple[dict, float]:
    path = DATA / "valid" / "Asian_F_1_Casual.glb"
    source = read_gltf(path)
    decode_seconds, doc = best_of(repeat, lambda: meshopt.decode_meshopt_document(source))
    primitive = doc.json["meshes"][0]["primitives"][0]
    attributes = primitive["attributes"]
    indices, weights = skinning.normalize_influences(accessor_array(doc, attributes["JOINTS_0"]), accessor_array(doc, attributes["WEIGHTS_0"]))
    mesh = {
        "name": "Asian_F_1_Casual H_DDS_HighRes",
        "points": accessor_array(doc, attributes["POSITION"]).astype(np.float64),
        "triangles": accessor_array(doc, primitive["indices"]).astype(np.int64).reshape(-1, 3),
        "normals": accessor_array(doc, attributes["NORMAL"]).astype(np.float64),
        "joint_indices": indices,
        "joint_weights": weights,
        "blend_shape_offsets": np.stack([accessor_array(doc, target["POSITION"]) for target in primitive["targets"]]).astype(np.float64),
        "attributes": {"st": accessor_array(doc, attributes["TEXCOORD_0"]).astype(np.float64)},
    }
    return mesh, decode_seconds


def measure(mesh: dict, repeat: int, hausdorff: bool) -> list[dict]:
    import fast_simplification

    points, triangles = mesh["points"], mesh["triangles"]
    per_100k = 100_000 / len(triangles)
    rows = []
    for ratio in RATIOS:
        target = int(round(ratio * len(triangles)))
        decimate_seconds, _ = best_of(
            repeat, lambda: fast_simplification.simplify(points, triangles.astype(np.int32), target_count=target, return_collapses=True, preserve_border=True)
        )
        total_seconds, result = best_of(
            repeat,
            lambda: lod.build_lod(
                points,
                triangles,
                ratio,
                normals=mesh["normals"],
                joint_indices=mesh["joint_indices"],
                joint_weights=mesh["joint_weights"],
                blend_shape_offsets=mesh["blend_shape_offsets"],
                attributes=mesh["attributes"],
            ),
        )
        row = {
            "mesh": mesh["name"],
            "source_triangles": len(triangles),
            "ratio": ratio,
            "lod_triangles": result.triangle_count,
            "achieved_ratio": round(result.triangle_count / len(triangles), 4),
            "decimate_s": round(decimate_seconds, 4),
            "total_s": round(total_seconds, 4),
            "transfer_s": round(max(total_seconds - decimate_seconds, 0.0), 4),
            "total_s_per_100k": round(total_seconds * per_100k, 4),
            "decimate_s_per_100k": round(decimate_seconds * per_100k, 4),
        }
        if hausdorff:
            diagonal = float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))
            distance = lod.hausdorff_distance(points, triangles, result.points, result.triangles, samples=5000)
            row["hausdorff_relative"] = round(distance / diagonal, 6)
        rows.append(row)
        print(
            f"{row['mesh']:>34}  ratio {ratio:4.2f} → {row['lod_triangles']:7d} tris  decimate {row['decimate_s']:.3f} s  "
            f"transfer {row['transfer_s']:.3f} s  total {row['total_s']:.3f} s  ({row['total_s_per_100k']:.3f} s / 100k tris)"
            + (f"  Hausdorff {row['hausdorff_relative']:.5f} × diagonal" if hausdorff else ""),
            flush=True,
        )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--hausdorff", action="store_true", help="also report the Hausdorff distance of each LOD")
    parser.add_argument("--json", type=Path)
    arguments = parser.parse_args()
    report: dict = {"machine": machine(), "lods": []}
    body, decode_seconds = avatar_body(arguments.repeat)
    report["avatar_meshopt_decode_s"] = round(decode_seconds, 4)
    print(f"Asian_F_1_Casual.glb: EXT_meshopt_compression decode of all views {decode_seconds:.3f} s", flush=True)
    for mesh in (synthetic_character(6), synthetic_character(7), body):
        report["lods"].extend(measure(mesh, arguments.repeat, arguments.hausdorff))
    if arguments.json:
        arguments.json.write_text(json.dumps(report, indent=2, sort_keys=True))


if __name__ == "__main__":
    main()
