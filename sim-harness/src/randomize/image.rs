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
    let noise = (d.noise_sigma > 0.0)
        .then(|| Normal::new(0.0f32, d.noise_sigma / 255.0).ok())
        .flatten();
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

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;

    fn ramp() -> Vec<u8> {
        (0..48).map(|i| (i * 5) as u8).collect()
    }

    #[test]
    fn the_default_settings_leave_the_image_as_it_is() {
        let mut rgb = ramp();
        apply(
            &ImageConfig::default(),
            &mut rgb,
            4,
            &mut ChaCha8Rng::seed_from_u64(1),
        );
        assert_eq!(rgb, ramp());
    }

    #[test]
    fn exposure_gamma_and_saturation_follow_their_formulas() {
        // Exposure 2 and gamma 0.5: out = 255 · min(1, 2 c / 255)^0.5 on a grey pixel.
        let config = ImageConfig {
            exposure: [2.0, 2.0],
            gamma: [0.5, 0.5],
            ..ImageConfig::default()
        };
        let mut rgb = vec![40u8, 40, 40, 200, 200, 200];
        apply(&config, &mut rgb, 2, &mut ChaCha8Rng::seed_from_u64(1));
        let want = (255.0 * (80.0f64 / 255.0).sqrt()).round() as u8;
        assert_eq!(rgb, vec![want, want, want, 255, 255, 255]);
        // Saturation 0: every pixel becomes its luminance.
        let config = ImageConfig {
            saturation: [0.0, 0.0],
            ..ImageConfig::default()
        };
        let mut rgb = vec![255u8, 0, 0];
        apply(&config, &mut rgb, 1, &mut ChaCha8Rng::seed_from_u64(1));
        let grey = (0.299f64 * 255.0).round() as u8;
        assert_eq!(rgb, vec![grey, grey, grey]);
    }

    #[test]
    fn blur_keeps_a_flat_image_and_spreads_an_edge() {
        let config = ImageConfig {
            blur_sigma_px: [1.0, 1.0],
            ..ImageConfig::default()
        };
        let mut flat = vec![90u8; 3 * 16];
        apply(&config, &mut flat, 4, &mut ChaCha8Rng::seed_from_u64(1));
        assert!(flat.iter().all(|&c| c == 90));
        // A vertical edge 0 | 255 between columns 3 and 4 of an 8-wide row.
        let mut edge: Vec<u8> = (0..8)
            .flat_map(|x| [if x < 4 { 0 } else { 255 }; 3])
            .collect();
        apply(&config, &mut edge, 8, &mut ChaCha8Rng::seed_from_u64(1));
        assert!(edge[3 * 3] > 0 && edge[3 * 4] < 255 && edge[0] < 5 && edge[3 * 7] > 250);
    }
}
