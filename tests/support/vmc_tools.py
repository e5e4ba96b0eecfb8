"""A VMC performer for tests: sensor samples as one OSC bundle, as a VMC tracker sends them."""

from __future__ import annotations


def vmc_frame(mapping, samples, valid, frame_time) -> bytes:
    """One bundle: a ``/VMC/Ext/Tra/Pos`` per valid sensor of ``mapping`` (quaternions x, y, z, w, vrz's frame), then ``/VMC/Ext/T``."""
    from pythonosc.osc_bundle_builder import IMMEDIATELY, OscBundleBuilder
    from pythonosc.osc_message_builder import OscMessageBuilder

    bundle = OscBundleBuilder(IMMEDIATELY)
    for spec, sample, ok in zip(mapping.sensors, samples, valid):
        if not ok:
            continue
        message = OscMessageBuilder(address="/VMC/Ext/Tra/Pos")
        message.add_arg(spec.vmc)
        x, y, z, w = (float(c) for c in sample)
        for value in (0.0, 1.0, 0.0, -x, -y, z, w):     # right-handed → Unity, as a VMC sender would
            message.add_arg(value, "f")
        bundle.add_content(message.build())
    stamp = OscMessageBuilder(address="/VMC/Ext/T")
    stamp.add_arg(float(frame_time), "f")
    bundle.add_content(stamp.build())
    return bundle.build()
