//! Depth artefacts of a structured-light camera beyond the noise model of
//! [`crate::sensor`]: holes on dark and on glossy (highlighted) surfaces, where the projected
//! pattern is lost, and the colour–depth misregistration of an imperfect calibration (a shift
//! of a few pixels and a small scale about the principal point).

use densegrasp_core::CameraIntrinsics;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::config::DepthConfig;
use super::draw;

/// Applies `config`'s artefacts to the measured `depth` (metres, 0 = none) of the frame whose
/// rendered colour is `clean_rgb`.
pub fn apply(
    config: &DepthConfig,
    camera: &CameraIntrinsics,
    clean_rgb: &[u8],
    depth: &mut Vec<f32>,
    rng: &mut ChaCha8Rng,
) {
    for (z, px) in depth.iter_mut().zip(clean_rgb.chunks_exact(3)) {
        let luminance =
            0.299 * f64::from(px[0]) + 0.587 * f64::from(px[1]) + 0.114 * f64::from(px[2]);
        let lost = (luminance < config.dark_below && rng.random_bool(config.dark_dropout))
            || (luminance > config.bright_above && rng.random_bool(config.bright_dropout));
        if lost {
            *z = 0.0;
        }
    }
    let m = config.misregistration_px;
    let shift = [m, m].map(|m| {
        if m > 0.0 {
            rng.random_range(-m..=m)
        } else {
            0.0
        }
    });
    let scale = 1.0 + draw(rng, [-config.scale_jitter, config.scale_jitter]);
    if shift == [0.0, 0.0] && scale == 1.0 {
        return;
    }
    let (w, h) = (camera.width as usize, camera.height as usize);
    let source = std::mem::take(depth);
    *depth = (0..w * h)
        .map(|i| {
            let (u, v) = ((i % w) as f64, (i / w) as f64);
            // The colour pixel (u, v) sees the depth pixel it maps back to.
            let su = camera.cx + (u - shift[0] - camera.cx) / scale;
            let sv = camera.cy + (v - shift[1] - camera.cy) / scale;
            let (su, sv) = (su.round(), sv.round());
            if su < 0.0 || sv < 0.0 || su >= w as f64 || sv >= h as f64 {
                0.0
            } else {
                source[sv as usize * w + su as usize]
            }
        })
        .collect();
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;

    fn camera() -> CameraIntrinsics {
        CameraIntrinsics {
            width: 8,
            height: 6,
            fx: 10.0,
            fy: 10.0,
            cx: 3.5,
            cy: 2.5,
        }
    }

    #[test]
    fn dark_and_bright_surfaces_lose_their_depth() {
        let config = DepthConfig {
            dark_below: 20.0,
            dark_dropout: 1.0,
            bright_above: 250.0,
            bright_dropout: 1.0,
            ..DepthConfig::default()
        };
        let cam = camera();
        let rgb: Vec<u8> = (0..48)
            .flat_map(|i| [[5u8; 3], [128; 3], [255; 3]][i % 3])
            .collect();
        let mut depth = vec![1.0f32; 48];
        apply(
            &config,
            &cam,
            &rgb,
            &mut depth,
            &mut ChaCha8Rng::seed_from_u64(1),
        );
        for (i, z) in depth.iter().enumerate() {
            assert_eq!(*z, if i % 3 == 1 { 1.0 } else { 0.0 }, "pixel {i}");
        }
    }

    #[test]
    fn misregistration_shifts_depth_against_colour() {
        // The shift is drawn (and rounded per pixel): one whole translation within ±2 px.
        let config = DepthConfig {
            misregistration_px: 2.0,
            ..DepthConfig::default()
        };
        let cam = camera();
        let source: Vec<f32> = (0..48).map(|i| 1.0 + i as f32).collect();
        let mut depth = source.clone();
        apply(
            &config,
            &cam,
            &[128; 144],
            &mut depth,
            &mut ChaCha8Rng::seed_from_u64(7),
        );
        // Every moved pixel is a source pixel shifted by one common (du, dv).
        let shifts: std::collections::BTreeSet<(i64, i64)> = depth
            .iter()
            .enumerate()
            .filter(|(_, z)| **z > 0.0)
            .map(|(i, z)| {
                let j = (*z - 1.0) as i64;
                ((i as i64 % 8) - j % 8, (i as i64 / 8) - j / 8)
            })
            .collect();
        assert_eq!(shifts.len(), 1, "{shifts:?}");
        let (du, dv) = *shifts.iter().next().unwrap();
        assert!(du.abs() <= 2 && dv.abs() <= 2);
        // Pixels whose source lies outside the image have no depth.
        let lost = depth.iter().filter(|z| **z == 0.0).count();
        assert_eq!(lost as i64, 48 - (8 - du.abs()) * (6 - dv.abs()));
    }
}
