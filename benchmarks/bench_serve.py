"""Benchmark of ``vrz serve``: many clients × one avatar × 120 Hz on loopback, binary deltas vs JSON per frame.

The server runs as its own process (its CPU time and RSS read from /proc);
the clients run in ``--client-processes`` other processes, each a real
``websockets`` client that authenticates, takes the snapshot and then reads
every frame, recording ``time.monotonic()`` at receipt minus the frame's
``server_time`` (one system-wide monotonic clock) and gaps in the sequence
numbers. ``--stalled`` more clients authenticate and then never read. The
same run is repeated with the server sending each frame as JSON text (the
baseline) and the ratios are printed.

    python benchmarks/bench_serve.py --asset out/demo/walk_35_01 --seconds 60
    python benchmarks/bench_serve.py --seconds 10            # makes the demo in a temporary folder
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import re
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from machine import machine_details  # noqa: E402

TOKEN = "bench-token-0123456789abcdef"
_SERVER = """
import sys
from vrz_cli.serve import ServeOptions, serve
serve([sys.argv[1]], ServeOptions(port=0, token_file=sys.argv[2], cache=sys.argv[3], pose_encoding=sys.argv[4],
                                  max_clients=1000), announce=lambda url: print("URL", url, flush=True))
"""


def _proc_cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _proc_rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


async def _clients(origin: str, count: int, stalled: int, seconds: float, encoding: str) -> dict:
    from websockets.asyncio.client import connect
    from websockets.exceptions import ConnectionClosed

    latencies: list[float] = []
    lost = 0
    received = 0
    snapshots = 0
    url = origin.replace("http://", "ws://") + "/ws"
    hello = json.dumps({"type": "hello", "token": TOKEN, "protocol": 1})
    ready = asyncio.Event()
    connected = 0
    start_at = [0.0]

    async def reader() -> None:
        nonlocal lost, received, snapshots, connected
        async with connect(url, origin=origin, compression=None, max_size=1 << 22) as connection:
            await connection.send(hello)
            await connection.recv()
            connected += 1
            if connected == count:
                start_at[0] = time.monotonic()
                ready.set()
            await ready.wait()
            last = None
            # Closed by the timer below: no per-message timeout (asyncio.wait_for costs a task per call).
            asyncio.get_running_loop().call_at(start_at[0] + seconds, lambda: asyncio.ensure_future(connection.close()))
            try:
                async for message in connection:
                    now = time.monotonic()
                    if isinstance(message, bytes):
                        sequence = int.from_bytes(message[8:12], "little")
                        (server_time,) = struct.unpack_from("<d", message, 12)
                    else:
                        decoded = json.loads(message)
                        if decoded.get("type") != "pose":
                            snapshots += 1
                            last = None
                            continue
                        sequence, server_time = decoded["sequence"], decoded["server_time"]
                    if now >= start_at[0] + 1.0:  # the first second warms up
                        latencies.append(now - server_time)
                        received += 1
                        if last is not None and sequence != last + 1:
                            lost += sequence - last - 1
                    last = sequence
            except ConnectionClosed:
                pass

    async def staller() -> None:
        async with connect(url, origin=origin, compression=None, max_queue=1) as connection:
            await connection.send(hello)
            await connection.recv()
            await asyncio.sleep(seconds + 5)

    stallers = [asyncio.create_task(staller()) for _ in range(stalled)]
    start_at[0] = time.monotonic() + 3600
    tasks = [asyncio.create_task(reader()) for _ in range(count)]
    await asyncio.gather(*tasks)
    for task in stallers:
        task.cancel()
    return {"latencies": latencies, "lost": lost, "received": received, "snapshots": snapshots}


def _client_worker(arguments) -> None:
    result = asyncio.run(_clients(arguments.origin, arguments.count, arguments.stalled_here, arguments.seconds,
                                  arguments.encoding))
    Path(arguments.out).write_text(json.dumps(result))


def _percentile(values, fraction: float) -> float:
    ordered = sorted(values)
    return ordered[min(int(fraction * len(ordered)), len(ordered) - 1)] if ordered else float("nan")


def run_once(asset: Path, work: Path, encoding: str, clients: int, stalled: int, processes: int, seconds: float) -> dict:
    token_file = work / "token"
    token_file.write_text(TOKEN)
    server = subprocess.Popen([sys.executable, "-c", _SERVER, str(asset), str(token_file), str(work / "cache"), encoding],
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        line = server.stdout.readline()
        match = re.search(r"URL (http://[^/]+)/", line)
        if not match:
            raise RuntimeError(f"server did not start: {line!r}")
        origin = match.group(1)
        workers = []
        per = [clients // processes + (1 if index < clients % processes else 0) for index in range(processes)]
        stalled_per = [stalled // processes + (1 if index < stalled % processes else 0) for index in range(processes)]
        for index in range(processes):
            out = work / f"client-{encoding}-{index}.json"
            workers.append((out, subprocess.Popen([sys.executable, __file__, "--client-worker", "--origin", origin,
                                                   "--count", str(per[index]), "--stalled-here", str(stalled_per[index]),
                                                   "--seconds", str(seconds), "--encoding", encoding, "--out", str(out)])))
        # Sample the server once the clients are connected (their handshake takes a moment).
        time.sleep(2.0)
        cpu_start, wall_start = _proc_cpu_seconds(server.pid), time.monotonic()
        rss = [_proc_rss_mb(server.pid)]
        while any(process.poll() is None for _, process in workers):
            time.sleep(1.0)
            rss.append(_proc_rss_mb(server.pid))
            if time.monotonic() - wall_start > seconds + 120:
                break
        cpu = (_proc_cpu_seconds(server.pid) - cpu_start) / (time.monotonic() - wall_start)
    finally:
        server.terminate()
        server.wait(timeout=60)
    latencies, lost, received, snapshots = [], 0, 0, 0
    for out, process in workers:
        process.wait(timeout=60)
        result = json.loads(out.read_text())
        latencies += result["latencies"]
        lost += result["lost"]
        received += result["received"]
        snapshots += result["snapshots"]
    return {
        "encoding": encoding, "clients": clients, "stalled": stalled, "seconds": seconds,
        "received": received, "expected_about": int(clients * 120 * (seconds - 1)), "lost": lost,
        "snapshots_after_start": snapshots,
        "latency_ms": {"p50": 1000 * _percentile(latencies, 0.5), "p99": 1000 * _percentile(latencies, 0.99),
                       "max": 1000 * max(latencies, default=float("nan"))},
        "server_cpu_cores": cpu,
        "server_rss_mb": {"first": rss[0], "last": rss[-1], "max": max(rss)},
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--asset", type=Path, help="Asset folder to serve (default: the demo's walk_35_01, made now).")
    parser.add_argument("--clients", type=int, default=100)
    parser.add_argument("--stalled", type=int, default=10)
    parser.add_argument("--client-processes", type=int, default=2)
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--json", type=Path, help="Also write the figures here.")
    parser.add_argument("--client-worker", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--origin", help=argparse.SUPPRESS)
    parser.add_argument("--count", type=int, help=argparse.SUPPRESS)
    parser.add_argument("--stalled-here", type=int, default=0, help=argparse.SUPPRESS)
    parser.add_argument("--encoding", default="binary", help=argparse.SUPPRESS)
    parser.add_argument("--out", help=argparse.SUPPRESS)
    arguments = parser.parse_args()
    if arguments.client_worker:
        _client_worker(arguments)
        return
    details = machine_details("websockets")
    with tempfile.TemporaryDirectory(prefix="vrz-bench-serve-") as folder:
        work = Path(folder)
        asset = arguments.asset
        if asset is None:
            subprocess.run([sys.executable, "-c", "from vrz_cli.cli import main; main()", "demo", "-o",
                            str(work / "demo"), "--no-validate"], check=True, capture_output=True)
            asset = work / "demo" / "walk_35_01"
        results = [run_once(asset, work, encoding, arguments.clients, arguments.stalled, arguments.client_processes,
                            arguments.seconds) for encoding in ("binary", "json")]
    details["load_average_at_end"] = os.getloadavg()
    binary, baseline = results
    report = {"machine": details, "binary": binary, "json_baseline": baseline,
              "ratios_json_over_binary": {
                  "server_cpu": baseline["server_cpu_cores"] / max(binary["server_cpu_cores"], 1e-9),
                  "p99_latency": baseline["latency_ms"]["p99"] / max(binary["latency_ms"]["p99"], 1e-9)}}
    print(json.dumps(report, indent=2))
    if arguments.json:
        arguments.json.write_text(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
