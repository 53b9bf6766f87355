import numpy as np

from densegrasp_train.masks import largest_component, object_masks


def test_largest_component_is_four_connected_and_first_among_equals():
    mask = np.zeros((6, 8), bool)
    mask[0:2, 0:2] = True  # 4 px
    mask[2, 2] = True  # touches the first block only at a corner: its own component
    mask[3:5, 4:6] = True  # 4 px, later in row-major order
    kept, size = largest_component(mask)
    expected = np.zeros_like(mask)
    expected[0:2, 0:2] = True
    assert np.array_equal(kept, expected) and size == 4
    mask[5, 4] = True  # now the second block is the largest
    kept, size = largest_component(mask)
    assert kept.sum() == size == 5 and kept[5, 4]
    assert largest_component(np.zeros((3, 3), bool)) is None


def test_object_masks_drop_small_segments_and_keep_one_blob_per_class():
    labels = np.zeros((20, 20), np.uint8)
    labels[0:10, 0:10] = 1  # class 0: a 100 px blob ...
    labels[15:17, 15:17] = 1  # ... and a stray 4 px one
    labels[12:14, 0:5] = 2  # class 1: 10 px, under the minimum
    masks = object_masks(labels, num_objects=3, min_pixels=50)
    assert list(masks) == [0]
    assert masks[0].sum() == 100 and not masks[0][15, 15]
