"""Registration of vrz's codeless USD schema plugin (filled in by the schema module)."""

from __future__ import annotations


def register_schemas() -> None:
    return None
