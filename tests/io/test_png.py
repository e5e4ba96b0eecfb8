"""PNG writing by numpy and zlib: lossless, deterministic, readable by OpenImageIO."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from support.png_tools import png_pixels
from vrz_cli.graph_eval import heat_map
from vrz_cli.io.png import png_bytes, write_png


@settings(max_examples=30, deadline=None)
@given(image=arrays(np.uint8, st.tuples(st.integers(1, 12), st.integers(1, 12), st.just(3))))
def test_png_round_trips_and_is_deterministic(image, tmp_path_factory):
    path = tmp_path_factory.mktemp("png") / "image.png"
    write_png(path, image)
    assert np.array_equal(png_pixels(path), image)
    assert png_bytes(image) == path.read_bytes()


def test_png_decodes_with_openimageio(tmp_path):
    import OpenImageIO as oiio  # a dependency of vrz, never a reason to skip

    image = heat_map(np.array([[0.0, 0.5], [1.0, 3.0]]), 1.0, cell_pixels=4)
    write_png(tmp_path / "map.png", image)
    decoded = oiio.ImageBuf(str(tmp_path / "map.png")).get_pixels(oiio.UINT8)
    assert np.array_equal(decoded, image)
