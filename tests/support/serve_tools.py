"""Running a real ``vrz serve`` server for tests: in-process (same event loop) or as a subprocess, and a client."""

from __future__ import annotations

import asyncio
import contextlib
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

from websockets.asyncio.client import connect

from vrz_cli.server.app import Limits, Server

TOKEN = "test-token-0123456789abcdef"
URL_LINE = re.compile(r"vrz serve: (http://[^ ]+)/#token=(\S+)")


@contextlib.asynccontextmanager
async def running_server(folders, tmp_path: Path, **options):
    """An in-process server on 127.0.0.1 and a free port; stopped (recordings written) on exit."""
    limits = options.pop("limits", Limits())
    runtime = options.pop("runtime", None)
    server = Server(folders, token=TOKEN, host="127.0.0.1", port=0, runtime=runtime, cache=tmp_path / "cache",
                    limits=limits, **options)
    await server.start()
    try:
        yield server
    finally:
        await server.stop()


def ws_url(origin: str) -> str:
    return origin.replace("http://", "ws://") + "/ws"


@contextlib.asynccontextmanager
async def client(origin: str, *, token: str | None = TOKEN, send_origin: str | None = "same", hello: bool = True,
                 max_size: int = 1 << 22):
    """A websockets client, after hello; yields (connection, snapshot) or (connection, None) without hello."""
    header_origin = origin if send_origin == "same" else send_origin
    # No receive limit: a test client that stops reading would otherwise pause the socket, and its closing
    # handshake would wait behind unread frames for the close timeout.
    async with connect(ws_url(origin), origin=header_origin, max_size=max_size, compression=None,
                       max_queue=None) as connection:
        snapshot = None
        if hello:
            message = {"type": "hello", "protocol": 1}
            if token is not None:
                message["token"] = token
            await connection.send(json.dumps(message))
            snapshot = json.loads(await asyncio.wait_for(connection.recv(), 10))
        yield connection, snapshot


async def next_json(connection, kind: str, timeout: float = 5.0) -> dict:
    """The next JSON message of type ``kind`` (binary frames and other types skipped)."""
    deadline = time.monotonic() + timeout
    while True:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            raise TimeoutError(f"no {kind!r} message within {timeout} s")
        message = await asyncio.wait_for(connection.recv(), remaining)
        if isinstance(message, str):
            decoded = json.loads(message)
            if decoded.get("type") == kind:
                return decoded


async def next_binary(connection, timeout: float = 5.0) -> bytes:
    deadline = time.monotonic() + timeout
    while True:
        message = await asyncio.wait_for(connection.recv(), max(deadline - time.monotonic(), 0.001))
        if isinstance(message, bytes):
            return message


class ServeProcess:
    """``vrz serve`` as a subprocess (``python -m vrz_cli.cli`` equivalent); :attr:`origin` once it printed its URL."""

    def __init__(self, folders, tmp_path: Path, *extra: str) -> None:
        token_file = tmp_path / "token"
        token_file.write_text(TOKEN + "\n")
        command = [sys.executable, "-c", "from vrz_cli.cli import main; main()", "serve",
                   *map(str, folders), "--port", "0", "--token-file", str(token_file),
                   "--cache", str(tmp_path / "cache"), *extra]
        self.process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                        env={**os.environ, "PYTHONUNBUFFERED": "1"})
        self.origin = None
        deadline = time.monotonic() + 60
        lines = []
        while time.monotonic() < deadline:
            line = self.process.stdout.readline()
            if not line:
                break
            lines.append(line)
            match = URL_LINE.search(line)
            if match:
                self.origin = match.group(1)
                break
        if self.origin is None:
            self.process.kill()
            raise RuntimeError(f"vrz serve did not start: {''.join(lines)}{self.process.stderr.read()}")
        self.lines = lines

    def stop(self, sig=signal.SIGTERM, timeout: float = 60) -> tuple[int, str, str]:
        """Send ``sig``; (exit code, rest of stdout, stderr)."""
        self.process.send_signal(sig)
        out, err = self.process.communicate(timeout=timeout)
        return self.process.returncode, "".join(self.lines) + out, err
