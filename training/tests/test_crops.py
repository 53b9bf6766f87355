"""Crop and sampling of the model contract on a hand-made 12 × 10 frame."""

import numpy as np

from densegrasp_train.crops import (
    CropBox,
    back_project,
    choose_indices,
    crop_image,
    fixed_box,
    inference_indices,
    mask_bbox,
    object_pixels,
    prepare_object,
    random_indices,
    reference_box,
    resize_nearest,
)

CAMERA = {"width": 12, "height": 10, "fx": 10.0, "fy": 20.0, "cx": 5.5, "cy": 4.5}


def frame():
    rgb = np.zeros((10, 12, 3), np.uint8)
    rgb[..., 0] = np.arange(12)[None]  # red = column
    rgb[..., 1] = np.arange(10)[:, None]  # green = row
    mask = np.zeros((10, 12), bool)
    mask[3:6, 4:8] = True  # rows 3..5, columns 4..7
    depth = np.where(mask, 0.5, 0.0)
    depth[3, 4] = 0.0  # a hole in the depth inside the mask
    return rgb, depth, mask


def test_bbox_and_fixed_box():
    _, _, mask = frame()
    assert mask_bbox(mask) == (4, 7, 3, 5)
    box = fixed_box((4, 7, 3, 5), 1.5)
    # centre ((4+7+1)/2, (3+5+1)/2) = (6, 4.5); side 1.5 · max(4, 3) = 6
    assert box == CropBox(3.0, 1.5, 6.0, 6.0)
    assert mask_bbox(np.zeros((3, 3), bool)) is None


def test_crop_samples_the_contract_pixels_and_black_outside():
    rgb, _, _ = frame()
    box = CropBox(3.0, 1.5, 6.0, 6.0)
    crop = crop_image(rgb, box, 4)
    # columns ⌊3 + (i + 0.5) · 1.5⌋ = 3, 5, 6, 8; rows ⌊1.5 + (j + 0.5) · 1.5⌋ = 2, 3, 5, 6
    assert crop[:, :, 0].tolist() == [[3, 5, 6, 8]] * 4
    assert crop[:, 0, 1].tolist() == [2, 3, 5, 6]
    outside = crop_image(rgb, CropBox(-4.0, -4.0, 8.0, 8.0), 4)
    assert outside[0, 0].tolist() == [0, 0, 0]  # source (-3, -3)
    assert outside[3, 3].tolist() == [3, 3, 0]  # source (3, 3)


def test_object_pixels_are_mask_and_depth_in_row_major_order():
    _, depth, mask = frame()
    us, vs = object_pixels(mask, depth)
    expected = [(u, v) for v in range(3, 6) for u in range(4, 8) if (u, v) != (4, 3)]
    assert list(zip(us.tolist(), vs.tolist(), strict=True)) == expected


def test_inference_and_random_sampling():
    assert inference_indices(11, 4).tolist() == [0, 2, 5, 8]  # floor(k · 11 / 4)
    assert inference_indices(3, 7).tolist() == [0, 1, 2, 0, 1, 2, 0]  # repeat-padding
    rng = np.random.default_rng(0)
    pick = random_indices(10, 6, rng)
    assert len(set(pick.tolist())) == 6
    padded = random_indices(3, 7, rng)
    assert sorted(set(padded.tolist())) == [0, 1, 2] and len(padded) == 7


def test_choose_and_back_projection():
    box = CropBox(3.0, 1.5, 6.0, 6.0)
    # u = 4: floor((4.5 − 3) · 4 / 6) = 1; v = 5: floor((5.5 − 1.5) · 4 / 6) = 2 → 2·4 + 1
    assert choose_indices(np.array([4, 11]), np.array([5, 0]), box, 4).tolist() == [9, 3]
    p = back_project(np.array([7.5]), np.array([2.5]), np.array([2.0]), CAMERA)
    assert np.allclose(p, [[(7.5 - 5.5) * 2 / 10, (2.5 - 4.5) * 2 / 20, 2.0]])


def test_prepare_object_end_to_end():
    rgb, depth, mask = frame()
    prepared = prepare_object(rgb, depth, mask, CAMERA, size=8, margin=1.0, num_points=4)
    assert prepared.pixel_count == 11
    # the 11 pixels, taken at floor(k · 11 / 4) = 0, 2, 5, 8
    us, vs = object_pixels(mask, depth)
    pick = [0, 2, 5, 8]
    expected = back_project(
        us[pick].astype(float), vs[pick].astype(float), depth[vs[pick], us[pick]], CAMERA
    )
    assert np.allclose(prepared.points, expected)
    assert prepared.box == CropBox(4.0, 2.5, 4.0, 4.0)
    empty = prepare_object(rgb, np.zeros_like(depth), mask, CAMERA, 8, 1.0, 4)
    assert empty is None  # no valid depth: not found


def test_reference_box_grows_to_multiples_of_40_inside_the_image():
    box = reference_box((100, 149, 200, 209), 640, 480)  # 50 × 10 px
    assert (box.sx, box.sy) == (80.0, 40.0)
    assert box.x0 == (100 + 150) // 2 - 40 and box.y0 == (200 + 210) // 2 - 20
    edge = reference_box((0, 9, 470, 479), 640, 480)
    assert edge == CropBox(0.0, 440.0, 40.0, 40.0)  # shifted back inside


def test_resize_nearest_follows_the_contract():
    img = np.arange(12).reshape(3, 4)
    # output (i, j) takes source (⌊(i + .5) · 4 / 2⌋, ⌊(j + .5) · 3 / 2⌋): cols 1, 3; rows 0, 2
    assert resize_nearest(img, 2, 2).tolist() == [[1, 3], [9, 11]]
