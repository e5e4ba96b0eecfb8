"""Benchmark of the IK solvers in :mod:`vrz_cli.core.ik`.

For a 7-DOF arm (3-DOF shoulder, 1-DOF elbow, 3-DOF wrist; end effector at
the wrist) and a 20-joint chain (20 ball joints, 60 DOFs) it measures, per
method and goal kind (position, or position + orientation):

* solves per second, batched (all goals in one call) and one call per goal;
* mean and median iterations of the converged goals at tolerance 1e-4
  (position error / reach and orientation error in radians);
* the failure rate: goals not converged within the iteration budget.

Goals are reachable by construction: forward kinematics of joint angles
drawn uniformly within the joint limits (fixed seed). Every solve starts from
the rest pose. Prints a Markdown table; ``--json`` also writes the numbers.

    python benchmarks/bench_ik.py                # 10,000 goals
    python benchmarks/bench_ik.py --goals 500    # a quick run
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from vrz_cli.core import ik
from vrz_cli.core import quat
from machine import machine_details  # noqa: E402  (benchmarks/machine.py)

TOLERANCE = 1e-4
SEED = 20240601
# Iteration budgets: the transpose method and CCD converge linearly and get more.
BUDGETS = {"dls": 200, "pinv": 200, "transpose": 1000, "ccd": 500}
# Goals solved one call each for the analytic limb's one-by-one rate.
LIMB_SINGLE = 2000


def arm_chain() -> ik.Chain:
    """H-Anim-sized arm: upper arm 0.30, forearm 0.25, end effector at the wrist."""
    return ik.limb_chain(0.30, 0.25, 0.0)


def long_chain(joint_count: int = 20) -> ik.Chain:
    """A tail or tentacle: ``joint_count`` ball joints, 1 m long, ±0.6 rad per DOF."""
    segment = 1.0 / joint_count
    limit = np.full(3 * joint_count, 0.6)
    return ik.Chain(
        offsets=np.array([[0.0, 0.0, 0.0]] + [[0.0, -segment, 0.0]] * (joint_count - 1)),
        joint_axes=("XYZ",) * joint_count,
        end_offset=np.array([0.0, -segment, 0.0]),
        lower_limits=-limit,
        upper_limits=limit,
    )


def sample_goals(chain: ik.Chain, count: int, seed: int) -> ik.ChainPose:
    generator = np.random.default_rng(seed)
    angles = generator.uniform(chain.lower_limits, chain.upper_limits, (count, chain.dof_count))
    return ik.forward(chain, angles)


def iterative_solver(method: str, restarts: int):
    budget = BUDGETS[method]

    def run(chain, goal_position, goal_rotation):
        if method == "ccd":
            return ik.solve_ccd(chain, goal_position, goal_rotation, tolerance=TOLERANCE, max_iterations=budget,
                                restarts=restarts)
        return ik.solve_jacobian(chain, goal_position, goal_rotation, method=method, tolerance=TOLERANCE,
                                 max_iterations=budget, restarts=restarts)

    return run


def timed(function, *arguments):
    start = time.perf_counter()
    result = function(*arguments)
    return result, time.perf_counter() - start


def bench_iterative(chain, chain_name, goals, goal_kind, method, restarts, single_count):
    solver = iterative_solver(method, restarts)
    rotations = goals.end_rotation if goal_kind == "pose" else None
    result, seconds = timed(solver, chain, goals.end_position, rotations)
    converged = result.converged
    single_seconds = 0.0
    for index in range(single_count):
        _, elapsed = timed(solver, chain, goals.end_position[index], None if rotations is None else rotations[index])
        single_seconds += elapsed
    iterations = result.iterations[converged]
    label = method if restarts == 0 else f"{method} + {restarts} restarts"
    return {
        "chain": chain_name,
        "goals": goal_kind,
        "method": label,
        "count": int(len(converged)),
        "seconds": seconds,
        "solves_per_second": len(converged) / seconds,
        "single_solves_per_second": single_count / single_seconds if single_count else None,
        "mean_iterations": float(iterations.mean()) if iterations.size else None,
        "median_iterations": float(np.median(iterations)) if iterations.size else None,
        "max_iterations": BUDGETS[method],
        "failure_rate": float(1.0 - converged.mean()),
        "median_position_error": float(np.median(result.position_error) / chain.reach),
    }


def bench_limb(chain, goals, goal_kind, single_count):
    """The analytical limb on the arm: the wrist goal is the end effector's goal."""
    root = chain.base_position
    upper = float(np.linalg.norm(chain.offsets[1]))
    lower = float(np.linalg.norm(chain.offsets[2]))
    rotations = goals.end_rotation if goal_kind == "pose" else None
    pole = np.array([0.0, 0.0, 1.0])

    def solve(goal_position, goal_rotation):
        return ik.solve_limb(root, upper, lower, goal_position, goal_rotation, pole_direction=pole)

    solution, seconds = timed(solve, goals.end_position, rotations)
    single_seconds = 0.0
    for index in range(single_count):
        _, elapsed = timed(solve, goals.end_position[index], None if rotations is None else rotations[index])
        single_seconds += elapsed
    # Check the solution through the rotations, not the returned end position.
    elbow = root + upper * quat.rotate(solution.upper_rotation, [0.0, -1.0, 0.0])
    wrist = elbow + lower * quat.rotate(solution.lower_rotation, [0.0, -1.0, 0.0])
    position_error = np.linalg.norm(wrist - goals.end_position, axis=-1) / chain.reach
    failed = position_error > TOLERANCE
    if rotations is not None:
        failed |= quat.angle_between(solution.end_rotation, rotations) > TOLERANCE
    count = len(position_error)
    return {
        "chain": "7-DOF arm",
        "goals": goal_kind,
        "method": "analytic limb",
        "count": count,
        "seconds": seconds,
        "solves_per_second": count / seconds,
        "single_solves_per_second": single_count / single_seconds if single_count else None,
        "mean_iterations": None,
        "median_iterations": None,
        "max_iterations": None,
        "failure_rate": float(failed.mean()),
        "median_position_error": float(np.median(position_error)),
    }


def format_number(value, digits=1):
    if value is None:
        return "–"
    if isinstance(value, float) and value >= 1000:
        return f"{value:,.0f}"
    return f"{value:.{digits}f}"


def markdown(rows, machine, goal_count, single_count) -> str:
    lines = [
        f"IK benchmark: {goal_count:,} reachable goals per row (FK of random angles within the limits), "
        f"start from the rest pose, tolerance {TOLERANCE:g} (position / reach, orientation in rad).",
        f"Machine: {machine['cpu']}, {machine['usable_cpus']} usable of {machine['logical_cpus']} logical CPUs, "
        f"Python {machine['python']}, numpy {machine['numpy']}, {machine['platform']}.",
        f"One by one: {single_count} goals, one call each ({min(goal_count, LIMB_SINGLE):,} for the analytic limb). "
        "Iterations: converged goals only; failure: not converged within the budget.",
        "",
        "| chain | goals | method | solves/s batched | solves/s one by one | mean it. | median it. "
        "| budget | failure rate | median error/reach |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for row in rows:
        lines.append(
            f"| {row['chain']} | {row['goals']} | {row['method']} | {format_number(row['solves_per_second'], 0)} "
            f"| {format_number(row['single_solves_per_second'], 0)} | {format_number(row['mean_iterations'])} "
            f"| {format_number(row['median_iterations'], 0)} | {row['max_iterations'] or '–'} "
            f"| {100.0 * row['failure_rate']:.2f} % | {row['median_position_error']:.1e} |"
        )
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--goals", type=int, default=10_000, help="random goals per row (default 10,000)")
    parser.add_argument("--single", type=int, default=20,
                        help="goals solved one call each for the iterative one-by-one rate (default 20; the "
                             "analytic limb uses up to 2,000)")
    parser.add_argument("--restarts", type=int, default=8, help="restarts for the extra DLS and CCD rows (0: none)")
    parser.add_argument("--json", type=Path, help="also write the results to this JSON file")
    arguments = parser.parse_args(argv)
    if arguments.goals < 1 or arguments.single < 0 or arguments.restarts < 0:
        parser.error("--goals must be positive, --single and --restarts non-negative")
    single_count = min(arguments.single, arguments.goals)
    machine = machine_details()
    rows = []
    started = time.perf_counter()
    chains = (("7-DOF arm", arm_chain(), ("position", "pose")), ("20-joint chain", long_chain(), ("position", "pose")))
    for chain_index, (chain_name, chain, goal_kinds) in enumerate(chains):
        goals = sample_goals(chain, arguments.goals, SEED + chain_index)
        for goal_kind in goal_kinds:
            if chain_name == "7-DOF arm":
                rows.append(bench_limb(chain, goals, goal_kind, min(arguments.goals, LIMB_SINGLE)))
            variants = [(method, 0) for method in ("transpose", "pinv", "dls", "ccd")]
            if arguments.restarts:
                variants += [("dls", arguments.restarts), ("ccd", arguments.restarts)]
            for method, restarts in variants:
                rows.append(bench_iterative(chain, chain_name, goals, goal_kind, method, restarts, single_count))
                print(f"  {chain_name}, {goal_kind}, {rows[-1]['method']}: {rows[-1]['seconds']:.1f} s",
                      file=sys.stderr, flush=True)
    total = time.perf_counter() - started
    print(markdown(rows, machine, arguments.goals, single_count))
    print(f"\nTotal benchmark time {total:.0f} s.")
    if arguments.json:
        payload = {
            "machine": machine,
            "goals": arguments.goals,
            "single": single_count,
            "tolerance": TOLERANCE,
            "seed": SEED,
            "budgets": BUDGETS,
            "total_seconds": total,
            "rows": rows,
        }
        arguments.json.write_text(json.dumps(payload, indent=2, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
