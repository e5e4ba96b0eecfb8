"""UV set names: one spelling for USD primvars, texture readers and mesh attributes."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from vrz_cli.core.mesh import uv_name, uv_set_of


@given(st.integers(0, 10_000))
def test_uv_set_names_round_trip(texcoord):
    assert uv_set_of(uv_name(texcoord)) == texcoord


def test_uv_set_names():
    assert [uv_name(index) for index in range(3)] == ["st", "st1", "st2"]
    # Anything that is not one of them reads as the first set, as a texture reader without a varname does.
    assert [uv_set_of(name) for name in ("st", "uv", "st_x", "", "map1")] == [0, 0, 0, 0, 0]
