"""A remote controller of a running ``vrz serve``: the client side of protocol version 1 (docs/design.md, "Live runtime").

:class:`MotionController` connects with the ``websockets`` (synchronous) client, says ``hello`` with the token
(Origin header = the served origin, as the server requires), picks an avatar from the snapshot, acquires its
``motion`` entity and sends one binary pose frame per :meth:`MotionController.send`. The poses are given in the
caller's joint order and reordered into the server's (both skeletons come from the same asset, so the names
match). :meth:`MotionController.close` releases the entity and closes the connection.
"""

from __future__ import annotations

import json
import time
from urllib.parse import urlsplit

import numpy as np

from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.server import protocol

__all__ = ["MotionController", "parse_serve_url"]


def parse_serve_url(url: str, token: str | None = None) -> tuple[str, str, str]:
    """``(origin, websocket URL, token)`` from the URL ``vrz serve`` prints (``http://HOST:PORT/#token=T``).

    ``token`` (e.g. read from a token file) replaces the URL's fragment; one of them must give it.
    """
    parts = urlsplit(url.strip())
    if parts.scheme not in ("http", "https") or not parts.netloc:
        raise UsageError(f"serve must be the URL vrz serve prints (http://HOST:PORT/#token=…), got {url!r}",
                         parameters=("serve",))
    if token is None and parts.fragment.startswith("token="):
        token = parts.fragment[len("token="):]
    if not token:
        raise UsageError("the serve URL has no #token=… (give serve_token_file)", parameters=("serve", "serve_token_file"))
    origin = f"{parts.scheme}://{parts.netloc}"
    socket_url = f"{'wss' if parts.scheme == 'https' else 'ws'}://{parts.netloc}/ws"
    return origin, socket_url, token


class MotionController:
    """The motion controller of one avatar of a running server.

    ``joint_names`` is the caller's joint order; ``avatar_name`` picks the avatar by name, else the first
    named ``asset_name``, else avatar 0. Raises :class:`BadDataError` when the server refuses (token, origin,
    controller held by someone else) or the skeletons differ; :class:`UsageError` when it cannot be reached.
    """

    def __init__(self, url: str, joint_names, *, token: str | None = None, avatar_name: str | None = None,
                 asset_name: str | None = None, timeout: float = 10.0) -> None:
        from websockets.exceptions import ConnectionClosed, InvalidHandshake, InvalidURI
        from websockets.sync.client import connect

        self.origin, socket_url, token = parse_serve_url(url, token)
        self.timeout = timeout
        self.sent = 0
        self._sequence = 0
        self._released = False
        try:
            # Entered as a context manager (websockets ≥ 17.1 asks for that); close() exits it.
            self.connection = connect(socket_url, origin=self.origin, open_timeout=timeout, close_timeout=2.0,
                                      max_size=1 << 24, compression=None).__enter__()
        except (OSError, InvalidHandshake, InvalidURI, TimeoutError) as error:
            raise UsageError(f"cannot connect to {socket_url}: {error}", parameters=("serve",)) from None
        try:
            self.connection.send(protocol.dumps({"type": "hello", "protocol": protocol.PROTOCOL, "token": token}))
            snapshot = self._next_json(("snapshot",))
            avatar = self._choose(snapshot["avatars"], avatar_name, asset_name)
            self.avatar = int(avatar["id"])
            self.avatar_name = avatar["name"]
            self._order = self._joint_order(avatar["joints"], list(joint_names))
            self.connection.send(protocol.dumps({"type": "controller", "avatar": self.avatar, "entity": "motion",
                                                 "action": "acquire"}))
            while True:
                reply = self._next_json(("controller",))
                if reply.get("avatar") == self.avatar and reply.get("entity") == "motion":
                    break
            if not reply.get("granted"):
                raise BadDataError(f"the server refused the motion controller of avatar {self.avatar} "
                                   f"({self.avatar_name!r}): {reply.get('reason', 'no reason given')}")
        except ConnectionClosed as closed:
            self.connection.close()
            reason = closed.rcvd.reason if closed.rcvd is not None else "the connection closed"
            raise BadDataError(f"the server at {self.origin} closed the connection: {reason}") from None
        except BaseException:
            self.connection.close()
            raise

    def _next_json(self, kinds) -> dict:
        """The next JSON message of one of ``kinds``; an error frame from the server raises."""
        deadline = time.monotonic() + self.timeout
        while True:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise BadDataError(f"no {' or '.join(kinds)} message from the server at {self.origin} within "
                                   f"{self.timeout:g} s")
            try:
                message = self.connection.recv(timeout=remaining)
            except TimeoutError:
                continue
            if isinstance(message, bytes):
                continue    # pose broadcasts of the avatars
            decoded = json.loads(message)
            if decoded.get("type") == "error":
                raise BadDataError(f"the server at {self.origin} refused: {decoded.get('message')} "
                                   f"({decoded.get('code')})")
            if decoded.get("type") in kinds:
                return decoded

    @staticmethod
    def _choose(avatars: list, avatar_name: str | None, asset_name: str | None) -> dict:
        if not avatars:
            raise BadDataError("the server shows no avatars")
        if avatar_name is not None:
            for avatar in avatars:
                if avatar["name"] == avatar_name:
                    return avatar
            raise BadDataError(f"the server has no avatar {avatar_name!r} (it has "
                               f"{', '.join(repr(a['name']) for a in avatars)})")
        return next((avatar for avatar in avatars if asset_name is not None and avatar["name"] == asset_name), avatars[0])

    def _joint_order(self, server_joints: list, joint_names: list) -> np.ndarray:
        lookup = {name: index for index, name in enumerate(joint_names)}
        missing = [name for name in server_joints if name not in lookup]
        if missing:
            raise BadDataError(f"avatar {self.avatar} ({self.avatar_name!r}) has joints the tracked skeleton lacks: "
                               f"{', '.join(map(repr, missing[:8]))}{' …' if len(missing) > 8 else ''}")
        return np.array([lookup[name] for name in server_joints], dtype=np.int64)

    def send(self, rotations: np.ndarray, translations: np.ndarray, clip_time: float) -> None:
        """One pose: joint-local rotations (J, 4, x y z w) and translations (J, 3, metres) in the caller's order."""
        from websockets.exceptions import ConnectionClosed

        self._drain()
        self._sequence = (self._sequence + 1) & 0xFFFFFFFF
        frame = protocol.pack_pose(self.avatar, self._sequence, time.monotonic(), clip_time,
                                   np.asarray(rotations)[self._order], np.asarray(translations)[self._order],
                                   np.zeros(0, dtype=np.float32))
        try:
            self.connection.send(frame)
        except ConnectionClosed as closed:
            reason = closed.rcvd.reason if closed.rcvd is not None else "the connection closed"
            raise BadDataError(f"the server at {self.origin} closed the connection: {reason}") from None
        self.sent += 1

    def _drain(self) -> None:
        # The server broadcasts every avatar's pose to every client: read them so nothing queues up, and stop on
        # an error frame (e.g. the controller was taken away).
        from websockets.exceptions import ConnectionClosed

        while True:
            try:
                message = self.connection.recv(timeout=0)
            except TimeoutError:
                return
            except ConnectionClosed as closed:
                reason = closed.rcvd.reason if closed.rcvd is not None else "the connection closed"
                raise BadDataError(f"the server at {self.origin} closed the connection: {reason}") from None
            if isinstance(message, str):
                decoded = json.loads(message)
                if decoded.get("type") == "error":
                    raise BadDataError(f"the server at {self.origin} refused a pose: {decoded.get('message')} "
                                       f"({decoded.get('code')})")

    def close(self) -> None:
        """Release the motion entity (best effort) and close the connection."""
        from websockets.exceptions import ConnectionClosed

        if not self._released:
            self._released = True
            try:
                self.connection.send(protocol.dumps({"type": "controller", "avatar": self.avatar, "entity": "motion",
                                                     "action": "release"}))
            except ConnectionClosed:
                pass
        self.connection.close()
