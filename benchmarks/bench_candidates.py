"""Benchmark of S0's candidate search (coarse pass + chord-bounded tiles) against the exact search, on real libraries.

Run from the repository root::

    python benchmarks/bench_candidates.py --library GRAPH_ASSET [--minutes 5 20 60] [--exact-up-to 20]
        [--command BATCH_FOLDER] [--json out.json]

``--library`` is a graph asset whose clips are the library (e.g. the output
of ``vrz build-graph /tmp/b1/in --strategy SR -o …`` over the Bandai Namco
import, or ``scripts/build_motion_library.py``'s 37.5 min library); each
length of ``--minutes`` takes a prefix of its clips, topped up with retimed
copies past its length (:func:`bench_motion_graph.library_of`, as the
motion-graph benchmark). Every measurement runs in a fresh process, so its
peak RSS is its own: the grid, the candidate search (default settings, 2
workers, forked processes) and, up to ``--exact-up-to`` minutes, the exact search on the same
grid; recall is the share of the exact transitions the candidate search
finds. ``--command`` also times the whole ``vrz build-graph BATCH --strategy
S0 --cycle`` as a user runs it (wall, CPU, peak RSS of the child). The load
average is printed beside every number: the machine may be shared.
"""

from __future__ import annotations

import argparse
import json
import os
import pickle
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))


def _measure(library: Path, minutes: float, exact: bool, reference: Path | None) -> dict:
    """One search in this process: seconds, CPU seconds, transitions, peak RSS; saves or compares the exact result."""
    from bench_motion_graph import graph_asset_library, library_of

    from vrz_cli.graph.candidates import candidate_search, transition_recall
    from vrz_cli.graph.cost import DEFAULT_THRESHOLD, analysis_grid
    from vrz_cli.graph.strategies import complete_search

    clips, weights = graph_asset_library(library)
    clips = library_of(minutes, clips)
    started = time.perf_counter()
    grid = analysis_grid(clips, blend_window=0.3, analysis_rate=30.0, joint_weights=weights, velocity_weight=None,
                         minimum_jump=0.5)
    grid.float32_tables, grid.sample_contacts, grid.root_tables  # noqa: B018  (built before the clock starts)
    row = {"minutes": minutes, "clips": len(clips), "samples": grid.size, "grid_s": time.perf_counter() - started,
           "search": "exact" if exact else "candidates"}
    epsilon = round(0.075 * grid.rate)
    wall, cpu = time.perf_counter(), time.process_time()
    # The search's forked workers are children: their CPU counts once they have been joined.
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    if exact:
        found = complete_search(grid, DEFAULT_THRESHOLD, epsilon=epsilon, slide_weight=1.0, workers=2)
    else:
        *found, stats = candidate_search(grid, DEFAULT_THRESHOLD, epsilon=epsilon, slide_weight=1.0, workers=2)
        row["tile_pairs"], row["all_tile_pairs"] = stats.tile_pairs, stats.tiles * (stats.tiles + 1) // 2
        row["searched_tile_pairs"] = stats.searched_pairs
    row["search_s"] = time.perf_counter() - wall
    row["search_cpu_s"] = time.process_time() - cpu
    joined = resource.getrusage(resource.RUSAGE_CHILDREN)
    row["workers_cpu_s"] = (joined.ru_utime + joined.ru_stime) - (children.ru_utime + children.ru_stime)
    row["workers_peak_rss_mb"] = joined.ru_maxrss / 1024.0
    row["transitions"] = found[0].size
    row["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    row["load_average"] = os.getloadavg()[0]
    if reference is not None and exact:
        reference.write_bytes(pickle.dumps((found[0], found[1])))
    elif reference is not None and reference.exists():
        exact_rows, exact_columns = pickle.loads(reference.read_bytes())
        row["recall"] = transition_recall((exact_rows, exact_columns), found[:2])
        row["precision"] = transition_recall(found[:2], (exact_rows, exact_columns))
    return row


def _child(arguments: list[str]) -> dict:
    result = subprocess.run([sys.executable, __file__, "--one", *arguments], check=True, capture_output=True, text=True)
    return json.loads(result.stdout.strip().splitlines()[-1])


def whole_command(batch: Path) -> dict:
    """``vrz build-graph BATCH --strategy S0 --cycle`` as a user runs it: wall, CPU and peak RSS of the child."""
    with tempfile.TemporaryDirectory(prefix="bench-candidates-") as folder:
        command = ["vrz", "build-graph", str(batch), "--strategy", "S0", "--cycle", "--labels-from-name",
                   "{set}_{content}_{style}_{take}", "-o", str(Path(folder) / "library_graph")]
        load = os.getloadavg()[0]
        started = time.perf_counter()
        child = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        _, status, usage = os.wait4(child.pid, 0)
        wall = time.perf_counter() - started
    return {"command": " ".join(command[:6]) + " …", "exit": os.waitstatus_to_exitcode(status), "wall_s": wall,
            "cpu_s": usage.ru_utime + usage.ru_stime, "peak_rss_mb": usage.ru_maxrss / 1024.0,
            "load_average_before": load, "load_average_after": os.getloadavg()[0]}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--library", type=Path)
    parser.add_argument("--minutes", type=float, nargs="+", default=[5.0, 20.0, 60.0])
    parser.add_argument("--exact-up-to", type=float, default=20.0)
    parser.add_argument("--command", type=Path, help="A batch folder: time the whole vrz build-graph S0+SC on it.")
    parser.add_argument("--json", type=Path)
    parser.add_argument("--one", nargs=4, metavar=("LIBRARY", "MINUTES", "SEARCH", "REFERENCE"), help=argparse.SUPPRESS)
    arguments = parser.parse_args(argv)
    if arguments.one:
        library, minutes, search, reference = arguments.one
        print(json.dumps(_measure(Path(library), float(minutes), search == "exact", Path(reference))))
        return 0
    results: dict = {"rows": []}
    if arguments.command:
        results["command"] = whole_command(arguments.command)
        print(f"whole command: {json.dumps(results['command'])}", flush=True)
    if arguments.library:
        with tempfile.TemporaryDirectory(prefix="bench-candidates-") as folder:
            for minutes in arguments.minutes:
                reference = Path(folder) / f"exact_{minutes:g}.pickle"
                searches = ["exact", "candidates"] if minutes <= arguments.exact_up_to else ["candidates"]
                for search in searches:
                    row = _child([str(arguments.library), str(minutes), search, str(reference)])
                    results["rows"].append(row)
                    print(json.dumps(row), flush=True)
    if arguments.json:
        arguments.json.write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
