//! Pre-processing exactly as docs/model-contract.md states it (the trainer does the same):
//! normalisation, the segmentation resize, the crop window, point sampling and `choose`.
//! Pixel u spans [u, u + 1) in the continuous coordinates of the crop rules below.

use crate::runtime::manifest::{Manifest, Normalisation};
use crate::runtime::not_found::NotFound;
use densegrasp_core::RgbdFrame;

/// `(rgb / 255 − mean) / std` per channel.
pub fn normalise(rgb: [u8; 3], n: &Normalisation) -> [f32; 3] {
    std::array::from_fn(|c| (f32::from(rgb[c]) / 255.0 - n.mean[c]) / n.std[c])
}

/// Nearest-neighbour index into a source axis of length `from` for target index `i` of
/// length `to`: `floor((i + 0.5) · from / to)`.
pub(crate) fn nearest(i: usize, from: usize, to: usize) -> usize {
    (((i as f64 + 0.5) * from as f64 / to as f64).floor() as usize).min(from - 1)
}

/// The segmentation input, channels first [3, h, w], resized by nearest neighbour.
pub fn segmentation_input(frame: &RgbdFrame, h: usize, w: usize, n: &Normalisation) -> Vec<f32> {
    let (width, height) = (frame.width() as usize, frame.height() as usize);
    let mut out = vec![0.0; 3 * h * w];
    for j in 0..h {
        let v = nearest(j, height, h);
        for i in 0..w {
            let u = nearest(i, width, w);
            let x = normalise(frame.rgb_at(u as u32, v as u32), n);
            for (c, value) in x.into_iter().enumerate() {
                out[(c * h + j) * w + i] = value;
            }
        }
    }
    out
}

/// Argmax over the class axis of logits [classes, h, w] (first maximum wins).
pub fn argmax_labels(logits: &[f32], classes: usize, h: usize, w: usize) -> Vec<u8> {
    (0..h * w)
        .map(|p| {
            let mut best = 0;
            for c in 1..classes {
                if logits[c * h * w + p] > logits[best * h * w + p] {
                    best = c;
                }
            }
            best as u8
        })
        .collect()
}

/// Full-resolution labels: pixel (u, v) takes the low-resolution label at
/// `(floor((u + 0.5) · w / W), floor((v + 0.5) · h / H))`.
pub fn upsample_labels(low: &[u8], h: usize, w: usize, width: usize, height: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(width * height);
    for v in 0..height {
        let j = nearest(v, h, height);
        for u in 0..width {
            out.push(low[j * w + nearest(u, w, width)]);
        }
    }
    out
}

/// The square crop of one object: origin (x0, y0), side s in source pixels, S crop pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CropWindow {
    pub x0: f64,
    pub y0: f64,
    pub side: f64,
    pub size: usize,
}

impl CropWindow {
    /// From the mask's inclusive bounding box; `None` for an empty mask.
    pub fn from_mask(mask: &[bool], width: usize, margin: f64, size: usize) -> Option<Self> {
        let (mut x_min, mut x_max, mut y_min, mut y_max) = (usize::MAX, 0, usize::MAX, 0);
        for (p, _) in mask.iter().enumerate().filter(|(_, m)| **m) {
            let (u, v) = (p % width, p / width);
            x_min = x_min.min(u);
            x_max = x_max.max(u);
            y_min = y_min.min(v);
            y_max = y_max.max(v);
        }
        if x_min == usize::MAX {
            return None;
        }
        let cx = (x_min + x_max + 1) as f64 / 2.0;
        let cy = (y_min + y_max + 1) as f64 / 2.0;
        let side = margin * (x_max - x_min + 1).max(y_max - y_min + 1) as f64;
        Some(Self {
            x0: cx - side / 2.0,
            y0: cy - side / 2.0,
            side,
            size,
        })
    }

    /// Source pixel sampled by crop pixel (i, j); may lie outside the image.
    pub fn source_pixel(&self, i: usize, j: usize) -> (i64, i64) {
        let scale = self.side / self.size as f64;
        (
            (self.x0 + (i as f64 + 0.5) * scale).floor() as i64,
            (self.y0 + (j as f64 + 0.5) * scale).floor() as i64,
        )
    }

    /// `choose` of source pixel (u, v): `j · S + i`, each clamped to the crop.
    pub fn choose(&self, u: usize, v: usize) -> i64 {
        let s = self.size as f64;
        let axis = |p: usize, origin: f64| {
            (((p as f64 + 0.5 - origin) * s / self.side).floor()).clamp(0.0, s - 1.0) as i64
        };
        axis(v, self.y0) * self.size as i64 + axis(u, self.x0)
    }
}

/// The normalised crop [3, S, S]; outside the image the pixel is black before normalisation.
pub fn crop_image(frame: &RgbdFrame, window: &CropWindow, n: &Normalisation) -> Vec<f32> {
    let s = window.size;
    let (width, height) = (i64::from(frame.width()), i64::from(frame.height()));
    let mut out = vec![0.0; 3 * s * s];
    for j in 0..s {
        for i in 0..s {
            let (u, v) = window.source_pixel(i, j);
            let inside = (0..width).contains(&u) && (0..height).contains(&v);
            let rgb = if inside {
                frame.rgb_at(u as u32, v as u32)
            } else {
                [0, 0, 0]
            };
            let x = normalise(rgb, n);
            for (c, value) in x.into_iter().enumerate() {
                out[(c * s + j) * s + i] = value;
            }
        }
    }
    out
}

/// Deterministic selection of N of n pixels: `floor(k · n / N)` when n ≥ N, else `k mod n`.
pub fn sample_indices(n: usize, count: usize) -> Vec<usize> {
    if n >= count {
        (0..count).map(|k| k * n / count).collect()
    } else {
        (0..count).map(|k| k % n).collect()
    }
}

/// The estimator's inputs for one object.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectInput {
    pub window: CropWindow,
    /// [3, S, S].
    pub crop: Vec<f32>,
    /// N camera-frame points, metres.
    pub points: Vec<[f32; 3]>,
    pub choose: Vec<i64>,
    /// Pixels of mask ∧ depth > 0 before sampling.
    pub valid_pixels: usize,
}

/// Crops and samples one object, or says why it cannot be estimated.
pub(crate) fn prepare_object(
    frame: &RgbdFrame,
    mask: &[bool],
    manifest: &Manifest,
) -> Result<ObjectInput, NotFound> {
    let width = frame.width() as usize;
    let window = CropWindow::from_mask(mask, width, manifest.crop_margin, manifest.crop_size)
        .ok_or(NotFound::EmptyMask)?;
    // Row-major order (v, then u) falls out of the flat index order.
    let pixels: Vec<usize> = (0..mask.len())
        .filter(|&p| mask[p] && frame.depth[p] > 0.0)
        .collect();
    if pixels.is_empty() {
        return Err(NotFound::NoValidDepth);
    }
    let cam = frame.intrinsics;
    let (points, choose) = sample_indices(pixels.len(), manifest.num_points)
        .into_iter()
        .map(|k| {
            let p = pixels[k];
            let (u, v) = (p % width, p / width);
            let q = cam.back_project(u as f64, v as f64, f64::from(frame.depth[p]));
            ([q.x as f32, q.y as f32, q.z as f32], window.choose(u, v))
        })
        .unzip();
    Ok(ObjectInput {
        crop: crop_image(frame, &window, &manifest.image_normalisation),
        window,
        points,
        choose,
        valid_pixels: pixels.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crop_window_follows_the_contract() {
        // Mask box x 10..=29, y 5..=14: centre (20, 10), side 1.5 · 20 = 30, origin (5, −5).
        let (w, h) = (40, 20);
        let mask: Vec<bool> = (0..w * h)
            .map(|p| (10..30).contains(&(p % w)) && (5..15).contains(&(p / w)))
            .collect();
        let win = CropWindow::from_mask(&mask, w, 1.5, 10).unwrap();
        assert_eq!((win.x0, win.y0, win.side), (5.0, -5.0, 30.0));
        // Crop pixel (0, 0) samples floor(5 + 0.5·3) = 6, floor(−5 + 1.5) = −4 (outside).
        assert_eq!(win.source_pixel(0, 0), (6, -4));
        assert_eq!(win.source_pixel(9, 9), (33, 23));
        // Source (20, 10): i = floor(15.5 · 10 / 30) = 5, j = floor(15.5/3) = 5.
        assert_eq!(win.choose(20, 10), 55);
        // Left of the crop, i clamps to 0; j = floor(5.5 / 3) = 1. Right of it, i clamps to 9.
        assert_eq!(win.choose(0, 0), 10);
        assert_eq!(win.choose(39, 19), 8 * 10 + 9);
        assert_eq!(CropWindow::from_mask(&[false; 4], 2, 1.2, 8), None);
    }

    #[test]
    fn sampling_is_even_or_repeats() {
        assert_eq!(sample_indices(10, 4), vec![0, 2, 5, 7]);
        assert_eq!(sample_indices(3, 7), vec![0, 1, 2, 0, 1, 2, 0]);
        assert_eq!(sample_indices(5, 5), vec![0, 1, 2, 3, 4]);
    }

    #[test]
    fn resize_and_upsample_use_pixel_centres() {
        // 6 → 4: (i + 0.5)·1.5 → 0, 2, 3, 5.
        assert_eq!(
            (0..4).map(|i| nearest(i, 6, 4)).collect::<Vec<_>>(),
            vec![0, 2, 3, 5]
        );
        // 2×2 labels to 4×4: each label covers a 2×2 block.
        let up = upsample_labels(&[1, 2, 3, 4], 2, 2, 4, 4);
        assert_eq!(up, vec![1, 1, 2, 2, 1, 1, 2, 2, 3, 3, 4, 4, 3, 3, 4, 4]);
        let logits = [0.0, 5.0, 1.0, 1.0, /* class 1 */ 2.0, 1.0, 1.0, 0.0];
        assert_eq!(argmax_labels(&logits, 2, 2, 2), vec![1, 0, 0, 0]);
    }
}
