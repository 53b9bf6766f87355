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
