"""Vertex ids and cell order for regular grids (the water's projected grid, the terrain).

lavapipe (Mesa's draw module) keeps transformed vertices in a direct-mapped table of 256 slots,
indexed by vertex id. Row-major cells with the original's 513 vertices a row put a cell's two rows
in the same slots (513 = 2 x 256 + 1, as 257 for the terrain), so nearly every corner was shaded
anew: the main pass took 150 ms at 513 against 100 ms at 577. So cells are drawn in column strips
narrow enough that two rows of a strip fit the table, and vertex ids use a row stride whose offset
modulo 256 keeps those two rows in disjoint slots. Ids with a column past the grid are never drawn.
GPUs with larger post-transform caches lose nothing by it.
"""

from __future__ import annotations

import numpy as np

CACHE_SLOTS = 256
STRIP_COLUMNS = 64
_MARGIN = 16


def grid_stride(n: int) -> int:
    """Vertex ids per grid row (>= n) for an n-column grid."""
    stride = n
    while not STRIP_COLUMNS + _MARGIN <= stride % CACHE_SLOTS <= CACHE_SLOTS - STRIP_COLUMNS - _MARGIN:
        stride += 1
    return stride


def grid_cells(n: int, stride: int) -> np.ndarray:
    """(cells, 4) uint32 corner ids (row r, column c), (r, c+1), (r+1, c), (r+1, c+1), strip by strip."""
    rows = np.arange(n - 1, dtype=np.uint32)
    strips = []
    for first in range(0, n - 1, STRIP_COLUMNS):
        columns = np.arange(first, min(first + STRIP_COLUMNS, n - 1), dtype=np.uint32)
        a = (rows[:, None] * stride + columns[None, :]).ravel()
        strips.append(np.stack([a, a + 1, a + stride, a + stride + 1], axis=1))
    return np.concatenate(strips)
