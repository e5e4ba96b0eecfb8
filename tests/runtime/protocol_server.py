"""A minimal server of the vrz live protocol (version 1) for page tests that ``vrz serve`` cannot set up.

``vrz serve`` serves only its own exports; this one serves any GLB (a VRM
as it comes, say) with poses from a function of time, and can send frames
a server never sends (garbage, truncated) to see the page shrug them off.
Real HTTP and WebSocket (``websockets``) on 127.0.0.1, in a thread.
"""

from __future__ import annotations

import asyncio
import hmac
import json
import secrets
import struct
import threading
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from websockets.asyncio.server import serve
from websockets.datastructures import Headers
from websockets.http11 import Response

HEADER = struct.Struct("<4sBBHIdfHH")
TYPES = {".html": "text/html; charset=utf-8", ".js": "text/javascript", ".css": "text/css"}
#: pose(t) -> ((J, 4) x y z w rotations, (J, 3) translations in metres) at clip time t (s).
PoseFunction = Callable[[float], tuple[np.ndarray, np.ndarray]]


class ProtocolServer:
    """One avatar ``glb`` with ``joints``, posed by ``pose`` at ``fps``; ``extra_frames`` are sent once, right
    after the snapshot. ``sent`` maps each sequence to the clip time it was posed at."""

    def __init__(self, runtime: Path, glb: Path, joints: list[str], pose: PoseFunction, *, fps: float = 30.0,
                 extra_frames: tuple[bytes, ...] = ()):
        self.runtime, self.glb, self.joints, self.pose, self.fps = runtime, glb, joints, pose, fps
        self.extra_frames = extra_frames
        self.token = secrets.token_urlsafe(16)
        self.sent: dict[int, float] = {}
        self.received: list[dict] = []
        self.playing = True
        self.clip_time = 0.0
        self._loop = asyncio.new_event_loop()
        self._ready = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._stop: asyncio.Future | None = None
        self.port = 0

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}/#token={self.token}"

    def __enter__(self) -> "ProtocolServer":
        self._thread.start()
        if not self._ready.wait(30):
            raise RuntimeError("the protocol test server did not start")
        return self

    def __exit__(self, *exc) -> None:
        self._loop.call_soon_threadsafe(self._stop.set_result, None)
        self._thread.join(10)

    def _run(self) -> None:
        asyncio.set_event_loop(self._loop)
        self._loop.run_until_complete(self._main())

    async def _main(self) -> None:
        self._stop = self._loop.create_future()
        async with serve(self._client, "127.0.0.1", 0, process_request=self._http, max_size=1 << 16) as server:
            self.port = server.sockets[0].getsockname()[1]
            self._ready.set()
            await self._stop

    def _http(self, connection, request):
        path = request.path.split("?", 1)[0]
        if path == "/ws":
            return None
        files = {"/": self.runtime / "index.html", f"/assets/0/{self.glb.name}": self.glb}
        files.update({f"/runtime/{file.name}": file for file in self.runtime.iterdir()})
        file = files.get(path)
        if file is None:
            return connection.respond(404, "not found\n")
        body = file.read_bytes()
        return Response(200, "OK", Headers({"Content-Type": TYPES.get(file.suffix, "application/octet-stream"),
                                            "Content-Length": str(len(body))}), body)

    def _frame(self, sequence: int) -> bytes:
        rotations, translations = self.pose(self.clip_time)
        self.sent[sequence] = self.clip_time
        return (HEADER.pack(b"VRZP", 1, 1, 0, sequence, time.monotonic(), self.clip_time, len(self.joints), 0)
                + np.asarray(rotations, "<f4").tobytes() + np.asarray(translations, "<f4").tobytes())

    async def _client(self, websocket) -> None:
        hello = json.loads(await asyncio.wait_for(websocket.recv(), 10))
        if not hmac.compare_digest(str(hello.get("token", "")), self.token):
            await websocket.close(1008, "bad_token")
            return
        await websocket.send(json.dumps({"type": "snapshot", "protocol": 1, "server_time": time.monotonic(), "avatars": [{
            "id": 0, "name": self.glb.stem, "glb": f"/assets/0/{self.glb.name}", "frames_per_second": self.fps,
            "clips": [{"name": "wave", "frame_count": 1000, "frames_per_second": self.fps}], "clip": "wave",
            "playing": True, "speed": 1.0, "time": 0.0, "joints": self.joints, "blend_shapes": []}]}))
        for frame in self.extra_frames:
            await websocket.send(frame)
        stream = asyncio.create_task(self._stream(websocket))
        try:
            async for text in websocket:
                message = json.loads(text)
                self.received.append(message)
                if message.get("type") == "pause":
                    self.playing = False
        finally:
            stream.cancel()

    async def _stream(self, websocket) -> None:
        sequence, last = 0, time.monotonic()
        while True:
            await asyncio.sleep(1.0 / self.fps)
            now = time.monotonic()
            if self.playing:
                self.clip_time += now - last
            last = now
            sequence += 1
            await websocket.send(self._frame(sequence))
