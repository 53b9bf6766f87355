//! The colour camera's variation between units and settings: exposure, white balance, gamma,
//! saturation, defocus blur and sensor noise, applied to a rendered 8-bit RGB image.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::config::ImageConfig;
use super::draw;

/// The settings drawn for one image.
struct Draw {
    gain: [f32; 3],
    gamma: f32,
    saturation: f32,
    blur_sigma: f32,
    noise_sigma: f32,
}

/// Applies `config`'s effects, drawn from `rng`, to `rgb` (`width` pixels a row) in place.
pub fn apply(config: &ImageConfig, rgb: &mut [u8], width: usize, rng: &mut ChaCha8Rng) {
    let exposure = draw(rng, config.exposure) as f32;
    let wb = config.white_balance as f32;
    let d = Draw {
        gain: std::array::from_fn(|_| {
            exposure
                * if wb > 0.0 {
                    1.0 + rng.random_range(-wb..=wb)
                } else {
                    1.0
                }
        }),
        gamma: draw(rng, config.gamma) as f32,
        saturation: draw(rng, config.saturation) as f32,
        blur_sigma: draw(rng, config.blur_sigma_px) as f32,
        noise_sigma: draw(rng, config.noise_sigma) as f32,
    };
    let mut image: Vec<f32> = rgb.iter().map(|&c| f32::from(c) / 255.0).collect();
    if d.blur_sigma > 0.05 {
        gaussian_blur(&mut image, width, d.blur_sigma);
    }
    let noise = Normal::new(0.0f32, d.noise_sigma / 255.0).ok();
    for (px, out) in image.chunks_exact(3).zip(rgb.chunks_exact_mut(3)) {
        let c: [f32; 3] =
            std::array::from_fn(|k| (px[k] * d.gain[k]).clamp(0.0, 1.0).powf(d.gamma));
        let grey = 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
        for k in 0..3 {
            let mut v = grey + d.saturation * (c[k] - grey);
            if let Some(n) = &noise {
                v += n.sample(rng);
            }
            out[k] = (v * 255.0).round().clamp(0.0, 255.0) as u8;
        }
    }
}

/// Separable Gaussian blur of an RGB float image, edges clamped.
fn gaussian_blur(image: &mut [f32], width: usize, sigma: f32) {
    let radius = (3.0 * sigma).ceil() as isize;
    let kernel: Vec<f32> = (-radius..=radius)
        .map(|i| (-(i * i) as f32 / (2.0 * sigma * sigma)).exp())
        .collect();
    let total: f32 = kernel.iter().sum();
    let kernel: Vec<f32> = kernel.iter().map(|k| k / total).collect();
    let height = image.len() / (3 * width);
    let pass = |src: &[f32], dst: &mut [f32], horizontal: bool| {
        for y in 0..height {
            for x in 0..width {
                for k in 0..3 {
                    let mut acc = 0.0;
                    for (i, w) in kernel.iter().enumerate() {
                        let o = i as isize - radius;
                        let (sx, sy) = if horizontal {
                            ((x as isize + o).clamp(0, width as isize - 1) as usize, y)
                        } else {
                            (x, (y as isize + o).clamp(0, height as isize - 1) as usize)
                        };
                        acc += w * src[3 * (sy * width + sx) + k];
                    }
                    dst[3 * (y * width + x) + k] = acc;
                }
            }
        }
    };
    let mut tmp = vec![0.0; image.len()];
    pass(image, &mut tmp, true);
    pass(&tmp, image, false);
}
