"""The sky map's sky-view lookup (``atmosphere_map._lookup``, a block of texels at a time) is
the same bits as the bilinear sample written out in one pass over every texel, and is a
bilinear sample: a table linear in its row and column index comes back as that linear
function of the texel's (row, column) coordinates."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seamirror.polar.mapping import POLAR
from seamirror.sky import atmosphere_map as am


def direct_lookup(table, coords, light_az_deg):
    _, _, r0, wr, az = coords
    nc = table.shape[1]
    flat = table.reshape(-1, 3)
    light = np.float32(math.radians(light_az_deg))
    rel = np.abs((az - light + np.float32(np.pi)) % np.float32(2 * np.pi) - np.float32(np.pi))
    col = np.sqrt(rel * np.float32(1 / np.pi)) * np.float32(nc - 1)
    c0 = np.minimum(col.astype(np.intp), nc - 2)
    wc = (col - c0)[:, None]
    base = r0 * nc + c0
    top = np.take(flat, base, axis=0) * (1 - wc) + np.take(flat, base + 1, axis=0) * wc
    bottom = np.take(flat, base + nc, axis=0) * (1 - wc) + np.take(flat, base + nc + 1, axis=0) * wc
    return top * (1 - wr) + bottom * wr, r0 + wr[:, 0], c0 + wc[:, 0]


@pytest.mark.parametrize("n, rows", [(128, 24), (256, 32)])
@pytest.mark.parametrize("light_az", [0.0, 137.5, 301.0])
def test_lookup_is_the_bilinear_sample_bit_for_bit(n, rows, light_az):
    coords = am._texel_coords(n, POLAR.k, rows)
    rng = np.random.default_rng(rows)
    table = rng.random((rows, rows, 3)) * 10.0
    got = am._lookup(table, coords, light_az)
    want, _, _ = direct_lookup(table, coords, light_az)
    assert got.tobytes() == want.tobytes()
    # a table linear in (row, column) gives back the texel's fractional (row, column)
    i, j = np.meshgrid(np.arange(rows, dtype=float), np.arange(rows, dtype=float), indexing="ij")
    linear = np.stack([i, j, 2.0 * i + 3.0 * j], axis=-1)
    got = am._lookup(linear, coords, light_az)
    _, row, col = direct_lookup(linear, coords, light_az)
    np.testing.assert_allclose(got[:, 0], row, atol=1e-5)
    np.testing.assert_allclose(got[:, 1], col, atol=1e-5)
    np.testing.assert_allclose(got[:, 2], 2.0 * got[:, 0] + 3.0 * got[:, 1], atol=1e-9)


def test_kept_column_weights_are_the_ones_computed_afresh():
    """The lookup's weights kept per (texels, light azimuth, columns) give the lookup computed
    with none kept, whatever was looked up before (another light, another table size)."""
    coords = am._texel_coords(128, POLAR.k, 24)
    rng = np.random.default_rng(5)
    tables = {nc: rng.random((24, nc, 3)).astype(np.float32) for nc in (24, 20)}

    def cold(table, az):
        am._LOOKUP_WEIGHTS.clear()
        return am._lookup(table, coords, az).tobytes()

    want = {(nc, az): cold(t, az) for nc, t in tables.items() for az in (12.0, 200.5)}
    am._LOOKUP_WEIGHTS.clear()
    for _ in range(2):
        for (nc, az), bytes_ in want.items():
            assert am._lookup(tables[nc], coords, az).tobytes() == bytes_
    assert len(am._LOOKUP_WEIGHTS) <= am.LOOKUP_WEIGHTS_KEPT
    other = am._texel_coords(64, POLAR.k, 24)  # other texels: their own weights
    got = am._lookup(tables[24], other, 12.0)
    assert got.shape == (len(other[4]), 3)
    assert got.tobytes() == direct_lookup(tables[24], other, 12.0)[0].tobytes()


def test_the_computed_texels_are_filled_as_the_plain_assignment():
    """``_fill`` (a channel at a time from the lookup's planes) writes what
    ``rad[computed] = max(light, 0) / CD_PER_UNIT`` writes, negative light clamped."""
    from seamirror.polar.envmap import CD_PER_UNIT

    n, rows = 128, 24
    coords = am._texel_coords(n, POLAR.k, rows)
    table = (np.random.default_rng(9).random((rows, rows, 3)) * 4000.0 - 500.0).astype(np.float32)
    light = am._lookup(table, coords, 81.0)
    assert (light < 0.0).any() and (light > 0.0).any()
    want = np.zeros((n, n, 3), np.float32)
    want[coords[1]] = np.maximum(light, 0.0) * np.float32(1.0 / CD_PER_UNIT)
    got = np.zeros((n, n, 3), np.float32)
    am._fill(got, am._computed_texels(n, POLAR.k, rows), light)
    assert got.tobytes() == want.tobytes()
