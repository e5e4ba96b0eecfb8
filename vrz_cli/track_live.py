"""``vrz track live``: drive an avatar from live sensors (VMC over OSC/UDP, or ART DTrack2 ASCII over UDP).

The receiver binds to 127.0.0.1 by default. The poses go to a file, out over
VMC (:class:`vrz_cli.io.vmc.VmcSender`) and, with ``serve`` (the URL ``vrz
serve`` prints), into a running server as the remote controller of an
avatar's motion entity (:class:`vrz_cli.server.client.MotionController`).

Calibration: the user stands in the avatar's dresspose when the session
starts; each sensor's first valid sample is its calibration (every sensor
must report within ``calibration_time`` seconds). Then, at ``rate`` frames per
second, the latest sample of each sensor since the previous frame is fed to
:class:`vrz_cli.core.tracking.LiveTracker` (a sensor without one is invalid
for that frame), the legs are filled, the pose is appended to the output and
sent over VMC.

The output is JSON lines: a header ``{"format": "vrz-pose-stream", "joints":
[...], "hanim_joints": [...], "quaternion": "wxyz", "rate": …}``, then one
object per frame: ``time`` (s since calibration), ``rotations`` (joint-local,
w first), ``root_translation`` (m), ``states`` (per sensor). It is written
beside the output and renamed into place when the session ends (also on
Ctrl-C), so a reader never sees a file being written. ``record`` also keeps
the incoming samples as a sensor stream (JSON lines) for ``vrz track``.

Bad input never stops a session: datagrams that do not parse, sensor names
or ids the map does not know, unusable quaternions and samples whose frame
time goes backwards are counted and skipped.
"""

from __future__ import annotations

import json
import logging
import math
import select
import socket
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vrz_cli.core import tracking as engine
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.track import TrackOptions

logger = logging.getLogger(__name__)

__all__ = ["LiveOptions", "LiveResult", "LiveSession", "track_live"]

_RESTART = 30   # datagrams in a row behind the newest one: the sender restarted


@dataclass(frozen=True)
class LiveOptions:
    """Options of ``vrz track live``: the input (``vmc_port`` or ``dtrack_port``, bound to ``bind``), ``send``
    (HOST:PORT for the VMC output, "" for none), ``rate`` (Hz), ``duration`` (s, None: until stopped),
    ``calibration_time`` (s), ``record`` (a stream file for the raw samples), ``serve`` (the URL ``vrz serve``
    prints, to drive the motion of its avatar named ``avatar``, default the first showing this asset, else avatar
    0; ``serve_token`` replaces the URL's token), and the tracker's options as in
    :class:`vrz_cli.track.TrackOptions` (degrees, seconds)."""

    vmc_port: int | None = None
    dtrack_port: int | None = None
    bind: str = "127.0.0.1"
    send: str = "127.0.0.1:39539"
    rate: float = 60.0
    duration: float | None = None
    calibration_time: float = 10.0
    record: str | None = None
    serve: str | None = None
    serve_token: str | None = None
    avatar: str | None = None
    # The tracker's options: the defaults are TrackOptions' (one place sets each).
    recovery: str = TrackOptions.recovery
    tau0: float = TrackOptions.tau0
    tau_rate: float = TrackOptions.tau_rate
    rho: float = TrackOptions.rho
    recovery_time: float = TrackOptions.recovery_time
    reacquire_frames: int = TrackOptions.reacquire_frames
    raw: bool = TrackOptions.raw
    offset_side: str = TrackOptions.offset_side
    root_follows: bool = TrackOptions.root_follows
    fill_legs: bool = TrackOptions.fill_legs
    pelvis_height: float = TrackOptions.pelvis_height
    force: bool = False


@dataclass(frozen=True)
class LiveResult:
    """Counts of a live session and the per-frame cost of the tracker (ms)."""

    output: Path
    protocol: str
    frames: int
    seconds: float
    datagrams: int
    malformed: int
    unknown: int
    backwards: int
    invalid_samples: int
    gaps: int
    sent: int
    step_ms_mean: float
    step_ms_max: float
    record: Path | None
    served: int = 0
    serve_avatar: str | None = None

    def summary_lines(self) -> list[str]:
        return [
            f"{self.output}: {self.frames} frames ({self.seconds:.1f} s) from {self.protocol}; {self.datagrams} datagrams, "
            f"{self.malformed} malformed, {self.unknown} unknown sensors, {self.backwards} out of order, "
            f"{self.invalid_samples} unusable samples, {self.gaps} frames without any sample; "
            f"{self.sent} VMC bundles sent",
            f"  tracker step {self.step_ms_mean:.4f} ms per frame on average, {self.step_ms_max:.3f} ms at most",
        ] + ([f"  raw samples recorded in {self.record}"] if self.record else []) + (
            [f"  {self.served} poses sent to vrz serve as the motion controller of {self.serve_avatar!r}"]
            if self.serve_avatar is not None else [])


class _Receiver:
    """A bound UDP socket and the parser of its protocol, mapping names/ids to sensor slots."""

    def __init__(self, protocol: str, bind: str, port: int, sensor_map) -> None:
        self.protocol = protocol
        family = socket.AF_INET6 if ":" in bind else socket.AF_INET
        self.socket = socket.socket(family, socket.SOCK_DGRAM)
        try:
            self.socket.bind((bind, port))
        except OSError as error:
            self.socket.close()
            raise UsageError(f"cannot listen on {bind}:{port}: {error.strerror or error}") from None
        self.socket.setblocking(False)
        self.address = self.socket.getsockname()
        if protocol == "vmc":
            self.slots = {(spec.vmc or spec.id): slot for slot, spec in enumerate(sensor_map.sensors)}
        else:
            self.slots = {(spec.dtrack if spec.dtrack is not None else slot): slot
                          for slot, spec in enumerate(sensor_map.sensors)}
        self.datagrams = self.malformed = self.unknown = self.backwards = self.invalid = 0
        self._last_time = None
        self._behind = 0

    def drain(self, latest: dict) -> None:
        """Read every waiting datagram; put the newest valid sample per slot into ``latest``."""
        from vrz_cli.io.dtrack import parse_dtrack
        from vrz_cli.io.vmc import parse_vmc

        while True:
            try:
                datagram = self.socket.recv(65536)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:
                return
            self.datagrams += 1
            if self.protocol == "vmc":
                samples, bad = parse_vmc(datagram)
                self.malformed += bad
                frame_times = {sample.time for sample in samples if sample.time is not None}
                if frame_times and not self._in_order(max(frame_times)):
                    continue
                for sample in samples:
                    self._take(latest, sample.name, sample.rotation, sample.position)
            else:
                frame, bad = parse_dtrack(datagram)
                self.malformed += bad
                if frame is None:
                    continue
                if frame.frame is not None and not self._in_order(frame.frame):
                    continue
                for body in frame.bodies:
                    self._take(latest, body.id, body.rotation if body.valid else None, body.position)

    def _in_order(self, stamp) -> bool:
        # A datagram older than the newest seen is skipped; a sender that restarted (its clock or frame
        # counter from 0 again) is followed once _RESTART datagrams in a row say so.
        if self._last_time is not None and stamp < self._last_time:
            self.backwards += 1
            self._behind += 1
            if self._behind < _RESTART:
                return False
        self._behind = 0
        self._last_time = stamp
        return True

    def _take(self, latest: dict, key, rotation, position) -> None:
        slot = self.slots.get(key)
        if slot is None:
            if key != "root":
                self.unknown += 1
            return
        if rotation is None:
            self.invalid += 1
            latest.pop(slot, None)
            return
        latest[slot] = (rotation, position)

    def close(self) -> None:
        self.socket.close()


class LiveSession:
    """A live session, for running in a thread: :meth:`run` until :meth:`stop` (or the duration) ends it.

    ``address`` is the bound (host, port) once constructed (port 0 binds a free port).
    """

    def __init__(self, asset, sensor_map, output, options: LiveOptions = LiveOptions()) -> None:
        from vrz_cli.io.atomic import check_output_file
        from vrz_cli.io.sensor_stream import read_sensor_map
        from vrz_cli.io.vmc import VmcSender, parse_address
        from vrz_cli.track import leg_chains, load_target, make_rig, tracker_options

        if (options.vmc_port is None) == (options.dtrack_port is None):
            raise UsageError("give exactly one of vmc_port and dtrack_port", parameters=("vmc_port", "dtrack_port"))
        for name in ("rate", "calibration_time"):
            value = getattr(options, name)
            if not (math.isfinite(value) and value > 0.0):
                raise UsageError(f"{name} must be positive, got {value!r}", parameters=(name,))
        self.output = Path(output)
        self.record = Path(options.record) if options.record else None
        for path in (self.output, self.record):
            if path is None:
                continue
            if (path.exists() or path.is_symlink()) and not options.force:
                raise UsageError("output exists (use force=True to replace it)", where=path, parameters=("force",))
            check_output_file(path)
        self.options = options
        self.settings = tracker_options(options)
        self.map = read_sensor_map(sensor_map)
        self.target = load_target(asset)
        self.rig = make_rig(self.target, self.map, self.settings)
        skeleton = self.target.skeleton
        self.legs = leg_chains(self.target.hanim, skeleton.parents, sorted(set(self.rig.order))) if options.fill_legs else []
        self.root = int(np.flatnonzero(skeleton.parents < 0)[0])
        host_port = parse_address(options.send) if options.send else None
        protocol = "vmc" if options.vmc_port is not None else "dtrack"
        port = options.vmc_port if protocol == "vmc" else options.dtrack_port
        self.receiver = _Receiver(protocol, options.bind, int(port), self.map)
        self.address = self.receiver.address
        self.sender = VmcSender(*host_port, self.target.hanim, self.root) if host_port else None
        self.controller = None
        if options.serve:
            from vrz_cli.server.client import MotionController

            asset_path = Path(asset)
            try:
                self.controller = MotionController(
                    options.serve, skeleton.joint_names, token=options.serve_token, avatar_name=options.avatar,
                    asset_name=asset_path.name if asset_path.is_dir() else asset_path.parent.name)
            except BaseException:
                self.receiver.close()
                if self.sender is not None:
                    self.sender.close()
                raise
        self._stop = threading.Event()
        self.calibrated = threading.Event()

    def stop(self) -> None:
        self._stop.set()

    def _calibrate(self, latest: dict, clock) -> tuple:
        deadline = clock() + self.options.calibration_time
        while len(latest) < self.rig.sensor_count:
            if self._stop.is_set():
                raise UsageError("stopped before every sensor reported")
            if clock() > deadline:
                missing = [self.map.ids[slot] for slot in range(self.rig.sensor_count) if slot not in latest]
                raise BadDataError(f"no samples from sensor(s) {', '.join(map(repr, missing))} within "
                                   f"{self.options.calibration_time:g} s (calibration_time)")
            select.select([self.receiver.socket], [], [], 0.05)
            self.receiver.drain(latest)
        samples = np.array([latest[slot][0] for slot in range(self.rig.sensor_count)])
        return samples

    def run(self) -> LiveResult:
        from vrz_cli.core.tracking_fill import fill_legs
        from vrz_cli.io.atomic import atomic_output

        options = self.options
        clock = time.monotonic
        skeleton = self.target.skeleton
        latest: dict = {}
        frames = gaps = 0
        step_total = step_max = 0.0
        elapsed = 0.0
        record_rows = []
        try:
            with atomic_output(self.output) as temporary, open(temporary, "w", encoding="utf-8") as stream:
                calibration_samples = self._calibrate(latest, clock)
                calibration = engine.calibrate(self.rig, calibration_samples, 0.0, self.settings.offset_side)
                tracker = engine.LiveTracker(self.rig, calibration, self.settings)
                self.calibrated.set()
                if self.record is not None:
                    record_rows.extend(("calibration", 0.0, slot, tuple(calibration_samples[slot]))
                                       for slot in range(self.rig.sensor_count))
                stream.write(json.dumps({"format": "vrz-pose-stream", "joints": list(skeleton.joint_names),
                                         "hanim_joints": list(self.target.hanim), "quaternion": "wxyz",
                                         "rate": options.rate, "sensors": list(self.map.ids),
                                         "protocol": self.receiver.protocol}) + "\n")
                latest.clear()
                origin = clock()
                period = 1.0 / options.rate
                next_tick = origin + period
                try:
                    while not self._stop.is_set():
                        now = clock()
                        if options.duration is not None and now - origin >= options.duration:
                            break
                        wait = next_tick - now
                        if wait > 0:
                            select.select([self.receiver.socket], [], [], wait)
                            self.receiver.drain(latest)
                            if clock() < next_tick:
                                continue
                        next_tick += period
                        if next_tick < clock():        # fell behind: skip ahead instead of bursting
                            next_tick = clock() + period
                        self.receiver.drain(latest)
                        frame_time = clock() - origin
                        samples = [latest[slot][0] if slot in latest else None for slot in range(self.rig.sensor_count)]
                        if not latest:
                            gaps += 1      # nothing arrived for a whole frame: every sensor is invalid, the pose held
                        if self.record is not None:
                            record_rows.extend(("motion", frame_time, slot, samples[slot])
                                               for slot in range(self.rig.sensor_count))
                        latest.clear()
                        tick = time.perf_counter()
                        tracker.step(frame_time, samples)
                        cost = time.perf_counter() - tick
                        step_total += cost
                        step_max = max(step_max, cost)
                        local = tracker.local_rotations()[None]
                        if self.legs:
                            local, translations = fill_legs(skeleton.parents, skeleton.rest_translations,
                                                            skeleton.rest_rotations, local, self.legs, self.root,
                                                            pelvis_height=options.pelvis_height)
                        else:
                            translations = skeleton.rest_translations[None]
                        rotations = local[0]
                        stream.write(json.dumps({
                            "time": round(frame_time, 6),
                            "rotations": [[float(q[3]), float(q[0]), float(q[1]), float(q[2])] for q in rotations],
                            "root_translation": [float(c) for c in translations[0, self.root]],
                            "states": [engine.STATE_NAMES[code] for code in tracker.states],
                        }, separators=(",", ":")) + "\n")
                        stream.flush()
                        if self.sender is not None:
                            self.sender.send(rotations, translations[0], frame_time)
                        if self.controller is not None:
                            self.controller.send(rotations, translations[0], frame_time)
                        frames += 1
                except KeyboardInterrupt:
                    pass   # Ctrl-C ends the session; what was tracked is kept
                elapsed = clock() - origin
        finally:
            self.receiver.close()
            if self.sender is not None:
                self.sender.close()
            if self.controller is not None:
                self.controller.close()
        if self.record is not None and record_rows:
            self._write_record(record_rows)
        return LiveResult(
            output=self.output, protocol=self.receiver.protocol, frames=frames, seconds=elapsed,
            datagrams=self.receiver.datagrams, malformed=self.receiver.malformed, unknown=self.receiver.unknown,
            backwards=self.receiver.backwards, invalid_samples=self.receiver.invalid, gaps=gaps,
            sent=self.sender.sent if self.sender is not None else 0,
            step_ms_mean=1000.0 * step_total / max(frames, 1), step_ms_max=1000.0 * step_max, record=self.record,
            served=self.controller.sent if self.controller is not None else 0,
            serve_avatar=self.controller.avatar_name if self.controller is not None else None)

    def _write_record(self, rows) -> None:
        from vrz_cli.io.atomic import atomic_output

        with atomic_output(self.record) as temporary, open(temporary, "w", encoding="utf-8") as stream:
            for phase, frame_time, slot, sample in rows:
                record = {"time": round(float(frame_time), 6), "sensor": self.map.ids[slot]}
                if sample is None:
                    record.update(q_wxyz=None, valid=False)
                else:
                    record.update(q_wxyz=[float(sample[3]), float(sample[0]), float(sample[1]), float(sample[2])],
                                  valid=True)
                if phase == "calibration":
                    record["calibration"] = True
                stream.write(json.dumps(record, separators=(",", ":")) + "\n")


def track_live(asset, sensor_map, output, options: LiveOptions = LiveOptions()) -> LiveResult:
    """Run a live session until the duration ends or Ctrl-C; returns its counts."""
    session = LiveSession(asset, sensor_map, output, options)
    logger.info("listening for %s on %s:%d", session.receiver.protocol, *session.address[:2])
    return session.run()
