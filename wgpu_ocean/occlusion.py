"""Which tiles of a heightfield the heightfield itself hides from the eye, conservatively.

lavapipe transforms and sets up every triangle it is given on one thread, hidden or not; in the
default view the mountain hides the back half of the island's tiles. The argument, for a
heightfield drawn as one continuous surface facing up (meshes.py: its tiles meet without cracks):

- Below a block of the field, under the lowest of its vertices, every point is below the surface
  (the triangles interpolate the vertices). A segment from the eye that enters the field's
  footprint above the surface and is below that height over a block has crossed the surface
  downwards on the way, through an upward (front) face, which the depth test keeps.
- Seen from the eye, a block covers a wedge of azimuths, from its nearest to its farthest point.
  A ray in the wedge whose slope (rise over horizontal run) is at most the block's *blocking
  slope* is below the block's lowest height across all of the block on its way: (lowest - eye
  height) over the block's nearest distance, or over its farthest where the block rises above the
  eye.
- A tile is hidden when, over every azimuth it spans (in buckets of BUCKET_RADIANS), some block that
  ends before the tile starts blocks a slope at least that of the tile's top towards the eye.
  Only the segments to the tile's top face need to be blocked: those to any point under it pass
  lower over the same blocks.

The segments enter the footprint above the surface where the eye and the tile's top both stand
above the field's border (its rim): the rim is all a segment can pass under. From inside the
footprint (over the field) nothing is culled.
"""

from __future__ import annotations

import math

import numpy as np

# Azimuth buckets: a block serves the buckets wholly inside its wedge, a tile needs every bucket
# its wedge touches.
BUCKET_RADIANS = math.radians(0.2)


def hidden_tiles(tiles: np.ndarray, blocks: np.ndarray, rim: float, eye: np.ndarray, near: float) -> np.ndarray:
    """Per tile, True where the field hides it from ``eye``: ``tiles`` and ``blocks`` (n, 2, 3)
    world boxes (lowest, highest corner; a block's lowest y its lowest vertex), ``rim`` the
    highest point of the field's border, all in the eye's frame; ``near`` the camera's near plane."""
    hidden = np.zeros(len(tiles), dtype=bool)
    lo = np.min(blocks[:, 0, [0, 2]], axis=0)
    hi = np.max(blocks[:, 1, [0, 2]], axis=0)
    outside = np.maximum(np.maximum(lo - eye[[0, 2]], eye[[0, 2]] - hi), 0.0)
    if np.linalg.norm(outside) < max(near, 1e-6) or eye[1] < rim:
        return hidden
    centre = 0.5 * (lo + hi) - eye[[0, 2]]
    facing = math.atan2(centre[1], centre[0])

    def wedge(boxes):
        """Azimuth range (relative to the footprint's centre), nearest and farthest distance."""
        x = np.stack([boxes[:, 0, 0], boxes[:, 1, 0], boxes[:, 0, 0], boxes[:, 1, 0]], axis=1) - eye[0]
        z = np.stack([boxes[:, 0, 2], boxes[:, 0, 2], boxes[:, 1, 2], boxes[:, 1, 2]], axis=1) - eye[2]
        azimuth = np.angle(np.exp(1j * (np.arctan2(z, x) - facing)))
        gap = np.maximum(np.maximum(boxes[:, 0, [0, 2]] - eye[[0, 2]], eye[[0, 2]] - boxes[:, 1, [0, 2]]), 0.0)
        return azimuth.min(axis=1), azimuth.max(axis=1), np.linalg.norm(gap, axis=1), np.hypot(x, z).max(axis=1)

    b0, b1, b_near, b_far = wedge(blocks)
    t0, t1, t_near, t_far = wedge(tiles)
    rise = blocks[:, 0, 1] - eye[1]
    blocking = np.where(rise < 0.0, rise / np.maximum(b_near, 1e-9), rise / np.maximum(b_far, 1e-9))
    top = tiles[:, 1, 1] - eye[1]
    slope = np.where(top > 0.0, top / np.maximum(t_near, 1e-9), top / np.maximum(t_far, 1e-9))
    # Buckets over the half-turn facing the footprint (from outside it spans less than that).
    count = int(math.ceil(math.pi / BUCKET_RADIANS))
    first_served = np.ceil((b0 + math.pi / 2) / BUCKET_RADIANS).astype(int)
    end_served = np.floor((b1 + math.pi / 2) / BUCKET_RADIANS).astype(int)
    horizon = np.full(count, -np.inf)
    order = np.argsort(b_far)
    added = 0
    for tile in np.argsort(t_near):
        while added < len(order) and b_far[order[added]] <= t_near[tile]:
            block = order[added]
            lo_k, hi_k = max(first_served[block], 0), min(end_served[block], count)
            if hi_k > lo_k:
                np.maximum(horizon[lo_k:hi_k], blocking[block], out=horizon[lo_k:hi_k])
            added += 1
        k0 = int(math.floor((t0[tile] + math.pi / 2) / BUCKET_RADIANS))
        k1 = int(math.floor((t1[tile] + math.pi / 2) / BUCKET_RADIANS)) + 1
        if 0 <= k0 and k1 <= count and tiles[tile, 1, 1] >= rim:
            hidden[tile] = bool(np.all(horizon[k0:k1] >= slope[tile]))
    return hidden
