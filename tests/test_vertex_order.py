"""The cache-friendly grid order covers every cell once and keeps a strip's two rows apart in the cache."""

import numpy as np
import pytest

from wgpu_ocean.vertex_order import CACHE_SLOTS, STRIP_COLUMNS, grid_cells, grid_stride


@pytest.mark.parametrize("n", [2, 3, 65, 129, 257, 513, 700, 1025])
def test_every_cell_once_and_no_padding_drawn(n):
    stride = grid_stride(n)
    cells = grid_cells(n, stride)
    assert cells.shape == ((n - 1) ** 2, 4)
    rows, columns = cells[:, 0] // stride, cells[:, 0] % stride
    assert len(set(zip(rows.tolist(), columns.tolist()))) == (n - 1) ** 2
    assert rows.max() == n - 2 and columns.max() == n - 2
    assert np.all(cells[:, 1] == cells[:, 0] + 1) and np.all(cells[:, 2] == cells[:, 0] + stride)
    assert np.all(cells[:, 3] % stride < n), "no vertex of the row padding is referenced"


@pytest.mark.parametrize("n", [257, 513, 769, 1025, 2049])
def test_two_rows_of_a_strip_use_disjoint_cache_slots(n):
    stride = grid_stride(n)
    strip = np.arange(STRIP_COLUMNS + 1)
    upper, lower = set((strip % CACHE_SLOTS).tolist()), set(((stride + strip) % CACHE_SLOTS).tolist())
    assert not upper & lower
