"""The VMC protocol (Virtual Motion Capture, OSC over UDP): parsing received datagrams, sending poses.

VMC messages (all positions in metres, quaternions x, y, z, w, in Unity's
left-handed, Y-up frame):

* ``/VMC/Ext/Bone/Pos`` (s name, f px, py, pz, f qx, qy, qz, qw): a humanoid
  bone's pose (Unity ``HumanBodyBones`` names: ``Hips``, ``LeftUpperArm`` …);
* ``/VMC/Ext/Root/Pos`` (s name, 7 f, optionally 6 more): the model root;
* ``/VMC/Ext/Tra/Pos``, ``/VMC/Ext/Hmd/Pos``, ``/VMC/Ext/Con/Pos`` (s serial,
  7 f): tracked devices' global poses;
* ``/VMC/Ext/OK`` (i loaded, …) and ``/VMC/Ext/T`` (f seconds): frame status
  and time; senders wrap a frame in an OSC bundle.

Received bone and device poses become sensor samples keyed by their name or
serial; the sensor map's ``vmc`` entry says which sensor each is. Positions
and rotations are converted to vrz's right-handed frame by mirroring Z:
p = (x, y, −z), q = (−qx, −qy, qz, qw) (the same mapping converts back).
A datagram that is not OSC, or a VMC message with arguments of the wrong
number or type, is malformed: counted, never fatal.

:class:`VmcSender` sends a skeleton pose the other way: ``/VMC/Ext/Root/Pos``,
one ``/VMC/Ext/Bone/Pos`` per humanoid bone (local rotations, bone names
from the VRM mapping of the H-Anim joints), ``/VMC/Ext/OK`` and
``/VMC/Ext/T``, in one bundle per frame. Usable by any command that drives a
VMC receiver (VTuber tools, a viewer).
"""

from __future__ import annotations

import math
import socket
from dataclasses import dataclass

from vrz_cli.errors import UsageError

__all__ = ["VMC_DEFAULT_PORT", "VmcSample", "parse_vmc", "unity_bone_names", "VmcSender", "parse_address"]

VMC_DEFAULT_PORT = 39539
"""The port VMC performers send to (the marionette's)."""
_POSE_ADDRESSES = {"/VMC/Ext/Bone/Pos", "/VMC/Ext/Tra/Pos", "/VMC/Ext/Hmd/Pos", "/VMC/Ext/Con/Pos", "/VMC/Ext/Root/Pos"}


@dataclass(frozen=True)
class VmcSample:
    """One pose received: ``name`` (bone name or serial), ``rotation`` (x, y, z, w, right-handed, unit or None when
    not usable), ``position`` metres (right-handed), the frame ``time`` (``/VMC/Ext/T``) or None."""

    name: str
    rotation: tuple | None
    position: tuple
    time: float | None


def _messages(packet):
    from pythonosc.osc_bundle import OscBundle

    for content in packet:
        if isinstance(content, OscBundle):
            yield from _messages(content)
        else:
            yield content


def parse_vmc(datagram: bytes) -> tuple[list[VmcSample], int]:
    """The pose samples of one datagram and the number of malformed messages in it (1 for a non-OSC datagram)."""
    from pythonosc.osc_bundle import OscBundle
    from pythonosc.osc_message import OscMessage, ParseError

    try:
        if OscBundle.dgram_is_bundle(datagram):
            messages = list(_messages(OscBundle(datagram)))
        else:
            messages = [OscMessage(datagram)]
    except (ParseError, ValueError, IndexError, TypeError, UnicodeDecodeError, OverflowError):
        return [], 1
    except Exception:  # python-osc raises assorted errors on hostile bytes; a datagram is never fatal
        return [], 1
    frame_time = None
    poses = []
    malformed = 0
    for message in messages:
        address = message.address
        arguments = message.params
        if address == "/VMC/Ext/T":
            if len(arguments) >= 1 and isinstance(arguments[0], (int, float)) and math.isfinite(arguments[0]):
                frame_time = float(arguments[0])
            else:
                malformed += 1
        elif address in _POSE_ADDRESSES:
            if (len(arguments) < 8 or not isinstance(arguments[0], str)
                    or not all(isinstance(value, (int, float)) and not isinstance(value, bool) for value in arguments[1:8])):
                malformed += 1
                continue
            poses.append((address, arguments))
    samples = []
    for address, arguments in poses:
        px, py, pz, qx, qy, qz, qw = (float(value) for value in arguments[1:8])
        norm = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
        rotation = None
        if math.isfinite(norm) and norm > 1e-9:
            rotation = (-qx / norm, -qy / norm, qz / norm, qw / norm)
        name = arguments[0] if address != "/VMC/Ext/Root/Pos" else "root"
        samples.append(VmcSample(name, rotation, (px, py, -pz), frame_time))
    return samples, malformed


def unity_bone_names(hanim_joints) -> dict[int, str]:
    """Joint index → Unity ``HumanBodyBones`` name, for the joints whose H-Anim name has a VRM humanoid bone."""
    from vrz_cli import hanim

    by_hanim = {target: bone for bone, target in hanim.preset("vrm").joints.items()}
    names = {}
    for index, name in enumerate(hanim_joints):
        bone = by_hanim.get(name)
        if bone:
            names[index] = bone[0].upper() + bone[1:]
    return names


def parse_address(text: str) -> tuple[str, int]:
    """``HOST:PORT`` → (host, port); UsageError otherwise."""
    host, separator, port_text = str(text).rpartition(":")
    if not separator or not host:
        raise UsageError(f"send must be HOST:PORT, got {text!r}", parameters=("send",))
    try:
        port = int(port_text)
    except ValueError:
        raise UsageError(f"send must be HOST:PORT, got {text!r}", parameters=("send",)) from None
    if not 1 <= port <= 65535:
        raise UsageError(f"the port of send must be 1…65535, got {port!r}", parameters=("send",))
    return host, port


class VmcSender:
    """Sends skeleton poses as VMC bundles over UDP to ``(host, port)``.

    :meth:`send` takes joint-local rotations (J, 4, x y z w, right-handed),
    joint-local translations (J, 3, metres) and the frame time (s); the bones
    are those of :func:`unity_bone_names`. Sending never raises for an
    unreachable receiver (UDP); :attr:`sent` and :attr:`errors` count.
    """

    def __init__(self, host: str, port: int, hanim_joints, root: int) -> None:
        self.address = (host, int(port))
        self.bones = sorted(unity_bone_names(hanim_joints).items())
        self.root = int(root)
        self.sent = 0
        self.errors = 0
        family = socket.AF_INET6 if ":" in host else socket.AF_INET
        self._socket = socket.socket(family, socket.SOCK_DGRAM)

    def datagram(self, rotations, translations, time: float) -> bytes:
        """The bundle of one frame."""
        from pythonosc.osc_bundle_builder import IMMEDIATELY, OscBundleBuilder
        from pythonosc.osc_message_builder import OscMessageBuilder

        def pose_message(address, name, position, rotation):
            builder = OscMessageBuilder(address=address)
            builder.add_arg(name)
            x, y, z = (float(c) for c in position)
            qx, qy, qz, qw = (float(c) for c in rotation)
            # right-handed → Unity: mirror Z
            for value in (x, y, -z, -qx, -qy, qz, qw):
                builder.add_arg(value, "f")
            return builder.build()

        bundle = OscBundleBuilder(IMMEDIATELY)
        bundle.add_content(pose_message("/VMC/Ext/Root/Pos", "root", translations[self.root], rotations[self.root]))
        for joint, bone in self.bones:
            bundle.add_content(pose_message("/VMC/Ext/Bone/Pos", bone, translations[joint], rotations[joint]))
        ok = OscMessageBuilder(address="/VMC/Ext/OK")
        ok.add_arg(1, "i")
        bundle.add_content(ok.build())
        stamp = OscMessageBuilder(address="/VMC/Ext/T")
        stamp.add_arg(float(time), "f")
        bundle.add_content(stamp.build())
        return bundle.build().dgram

    def send(self, rotations, translations, time: float) -> None:
        try:
            self._socket.sendto(self.datagram(rotations, translations, time), self.address)
            self.sent += 1
        except OSError:
            self.errors += 1

    def close(self) -> None:
        self._socket.close()
