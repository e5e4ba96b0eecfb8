"""Structural H-Anim recognition speed: a 100-joint humanoid in ≤ 5 ms (it runs on every import).

Run from the repository root::

    python benchmarks/bench_recognise.py [--repeat 200]

Skeletons: the H-Anim LOA-2 reference (71 joints) with 29 twist and helper
leaves added (100 joints), the same with six motion frames to try, the
VALID/Rocketbox-Mixamo character (114 joints, with its skin weights) and a
Bandai Namco take (22 joints, folded rest pose, so the motion decides).
Timed: :func:`vrz_cli.hanim.recognise.recognise` alone, inputs prepared
beforehand (forward kinematics is the importer's). Prints a Markdown table
and the machine.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
SHARED = REPO.parent / "shared" / "data"
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "benchmarks"))


def hundred_joints():
    """LOA-2 reference plus 29 helper leaves: twists on the long bones, a prop, end markers."""
    from vrz_cli import hanim

    reference = hanim.reference_skeleton(2)
    names = list(reference.joint_names)
    parents = [int(p) for p in reference.parents]
    positions = [row for row in reference.rest_positions]
    hosts = [name for name in names if name.endswith(("_hip", "_knee", "_shoulder", "_elbow", "talocrural"))]
    hosts += [name for name in names if name.startswith(("l_carpal_distal", "r_carpal_distal"))]
    hosts += ["skullbase", "vt6", "vl1", "humanoid_root"]
    index = 0
    while len(names) < 100:
        host = names.index(hosts[index % len(hosts)])
        names.append(f"helper{index}")
        parents.append(host)
        positions.append(reference.rest_positions[host] + np.array([0.0, -0.01, 0.005]))
        index += 1
    return names, np.array(parents), np.array(positions)


def time_call(function, repeat: int) -> tuple[list[float], list[float]]:
    """Wall-clock and CPU (this process) milliseconds per call; on a shared machine the CPU time is the cost."""
    function()
    wall, cpu = [], []
    for _ in range(repeat):
        started, started_cpu = time.perf_counter(), time.process_time()
        function()
        cpu.append((time.process_time() - started_cpu) * 1000)
        wall.append((time.perf_counter() - started) * 1000)
    return sorted(wall), sorted(cpu)


def main() -> None:
    from machine import machine_details
    from vrz_cli.core.skeleton import forward_kinematics
    from vrz_cli.hanim.recognise import recognise

    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=200)
    args = parser.parse_args()
    cases = []
    names, parents, positions = hundred_joints()
    cases.append(("LOA-2 reference + 29 helpers (100 joints), rest pose", names, parents, positions, {}))
    wobble = np.random.default_rng(0).normal(scale=0.003, size=(6, *positions.shape))
    cases.append(("the same, 6 motion frames given", names, parents, positions, {"motion": positions + wobble}))
    valid = SHARED / "gltf" / "valid" / "Asian_F_1_Casual.glb"
    if valid.is_file():
        from vrz_cli.io.gltf.character import ReadOptions, read_character

        character = read_character(valid, ReadOptions())
        skeleton = character.skeleton.skeleton
        weighted = np.zeros(skeleton.joint_count, dtype=bool)
        for mesh in character.meshes:
            weighted[np.asarray(mesh.joint_indices)[np.asarray(mesh.joint_weights) > 0.0]] = True
        _, rest = forward_kinematics(skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None])
        cases.append((f"VALID Asian_F ({skeleton.joint_count} joints, weights)", skeleton.source_names,
                      skeleton.parents, rest[0], {"weighted": weighted}))
    bandai = SHARED / "bvh" / "bandai1" / "dataset-1_walk_normal_001.bvh"
    if bandai.is_file():
        from vrz_cli.import_bvh import ImportBvhOptions, convert_bvh
        from vrz_cli.io import bvh as bvh_codec

        motion = convert_bvh(bvh_codec.read_bvh(bandai), ImportBvhOptions())
        skeleton = motion.skeleton
        _, rest = forward_kinematics(skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None])
        picks = np.linspace(0, len(motion.local_rotations) - 1, 6).round().astype(int)
        _, frames = forward_kinematics(skeleton.parents, motion.local_rotations[picks], motion.local_translations[picks])
        tips = np.zeros(skeleton.joint_count)
        for joint, offset in motion.tips:
            tips[joint] = np.linalg.norm(offset)
        cases.append((f"Bandai walk ({skeleton.joint_count} joints, folded rest, 6 frames)", skeleton.source_names,
                      skeleton.parents, rest[0], {"motion": frames, "tip_lengths": tips}))
    print("| skeleton | CPU median ms | wall median ms | wall min ms | wall p95 ms | result |")
    print("|---|---:|---:|---:|---:|---|")
    for label, names, parents, positions, extra in cases:
        result = recognise(names, parents, positions, **extra)
        wall, cpu = time_call(lambda: recognise(names, parents, positions, **extra), args.repeat)
        p95 = wall[min(len(wall) - 1, int(0.95 * len(wall)))]
        named = sum(1 for name in result.hanim_joints if name)
        print(f"| {label} | {statistics.median(cpu):.2f} | {statistics.median(wall):.2f} | {wall[0]:.2f} | "
              f"{p95:.2f} | {named} named, {result.pose} |")
    print()
    details = machine_details()
    print(f"Machine: {details['cpu']}, {details['usable_cpus']} usable CPUs, load {details['load_average_at_start']}, "
          f"Python {details['python']}, numpy {np.__version__}, {details['platform']}")


if __name__ == "__main__":
    main()
