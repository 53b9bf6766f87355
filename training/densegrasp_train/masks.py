"""Object masks from a label image, as the Rust runtime makes them (perception's
runtime/masks.rs): per class the largest 4-connected component, none below a pixel count."""

from __future__ import annotations

import numpy as np

# The Rust runtime's default `min_mask_pixels`.
MIN_MASK_PIXELS = 50


def largest_component(mask: np.ndarray) -> tuple[np.ndarray, int] | None:
    """The largest 4-connected component of a bool [H, W] mask (the first in row-major order
    among equals) and its pixel count; None when the mask is empty."""
    height, width = mask.shape
    inside = mask.ravel().tolist()
    component = [-1] * len(inside)
    best_id, best_size, next_id = -1, 0, 0
    for start in np.flatnonzero(mask.ravel()).tolist():
        if component[start] >= 0:
            continue
        component[start], stack, size = next_id, [start], 0
        while stack:
            p = stack.pop()
            size += 1
            u, v = p % width, p // width
            for q, ok in (
                (p - 1, u > 0),
                (p + 1, u + 1 < width),
                (p - width, v > 0),
                (p + width, v + 1 < height),
            ):
                if ok and inside[q] and component[q] < 0:
                    component[q] = next_id
                    stack.append(q)
        if size > best_size:
            best_id, best_size = next_id, size
        next_id += 1
    if best_id < 0:
        return None
    return (np.asarray(component) == best_id).reshape(height, width), best_size


def object_masks(labels: np.ndarray, num_objects: int, min_pixels: int = MIN_MASK_PIXELS):
    """Class index c (label c + 1) → its mask, for the classes whose largest component has at
    least `min_pixels` pixels."""
    masks = {}
    for c in range(num_objects):
        found = largest_component(labels == c + 1)
        if found is not None and found[1] >= min_pixels:
            masks[c] = found[0]
    return masks
