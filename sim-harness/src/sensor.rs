//! A model of the HSR head's Asus Xtion, applied to a clean render: depth noise growing with
//! distance, disparity quantisation, missing depth at discontinuities, at grazing angles, out
//! of range and at random, and colour noise. Every effect is optional (zero switches it off);
//! the result is a pure function of the clean frame, the config and the seed.
//!
//! Defaults: axial noise σ(z) = σ₀ + k·z² with k = 1.425·10⁻³ m⁻¹ (Khoshelham & Elberink 2012,
//! Kinect-class structured light, ≈ 1.4 mm at 1 m); disparity steps of 1/8 px with a 7.5 cm
//! baseline and a 570 px IR focal length (≈ 2.9 mm depth steps at 1 m).

use densegrasp_core::config::Validate;
use densegrasp_core::{CameraIntrinsics, DataError, FieldError, Result};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::render::RenderOutput;

/// How measured depth is rounded.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Quantisation {
    /// Depth kept as computed (after the noise), unrounded.
    None,
    /// Round to whole millimetres (what a 1 mm depth PNG stores anyway).
    Millimetre,
    /// Structured light: depth comes from a disparity d = baseline·focal/z rounded to
    /// 1/`subpixel_steps` px, so the depth step grows as z².
    Disparity {
        /// Projector–camera baseline, metres (the Xtion's: 0.075).
        baseline: f64,
        /// Focal length of the IR camera, pixels (the Xtion's: 570).
        focal_px: f64,
        /// Disparity resolution: steps per pixel (8: 1/8 px).
        subpixel_steps: f64,
    },
}

/// Parameters of the Xtion model (metres, radians).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct XtionConfig {
    /// Depth noise σ(z) = `sigma_base` + `sigma_per_z2`·z², metres.
    pub sigma_base: f64,
    /// Growth of the depth noise σ with the square of the depth, per metre (σ in metres).
    pub sigma_per_z2: f64,
    /// How the noisy depth is rounded.
    pub quantisation: Quantisation,
    /// Depth outside [min_range, max_range] is not measured.
    pub min_range: f64,
    /// Farthest measured depth, metres; greater than `min_range` (infinite: no limit).
    pub max_range: f64,
    /// A pixel loses its depth when the depth within `edge_radius` pixels spans more than
    /// `edge_threshold` metres or reaches an empty pixel (the projector's shadow at edges).
    pub edge_threshold: f64,
    /// Radius of the edge test's neighbourhood, pixels (0: edges keep their depth).
    pub edge_radius: u32,
    /// A pixel loses its depth when the surface is seen at more than this angle from its
    /// normal (from the clean depth's local plane).
    pub max_incidence: f64,
    /// Share of the remaining pixels that lose their depth at random.
    pub dropout: f64,
    /// Gaussian colour noise σ per channel, in 0–255 units.
    pub colour_sigma: f64,
}

impl Default for XtionConfig {
    fn default() -> Self {
        Self {
            sigma_base: 0.0,
            sigma_per_z2: 1.425e-3,
            quantisation: Quantisation::Disparity {
                baseline: 0.075,
                focal_px: 570.0,
                subpixel_steps: 8.0,
            },
            min_range: 0.35,
            max_range: 3.5,
            edge_threshold: 0.03,
            edge_radius: 1,
            max_incidence: 80f64.to_radians(),
            dropout: 0.005,
            colour_sigma: 2.0,
        }
    }
}

impl XtionConfig {
    /// A model with every effect off (measured = clean, up to the range limits).
    pub fn ideal() -> Self {
        Self {
            sigma_per_z2: 0.0,
            quantisation: Quantisation::None,
            min_range: 0.0,
            max_range: f64::INFINITY,
            edge_threshold: f64::INFINITY,
            edge_radius: 0,
            max_incidence: std::f64::consts::FRAC_PI_2,
            dropout: 0.0,
            colour_sigma: 0.0,
            ..Self::default()
        }
    }
}

impl Validate for XtionConfig {
    /// Checks every field.
    fn validate(&self) -> Result<(), FieldError> {
        let check = |field: &str, ok: bool, v: f64, rule: &str| {
            if ok {
                Ok(())
            } else {
                Err(FieldError::new(field, format!("{rule}, got {v}")))
            }
        };
        let non_negative = |v: f64| v >= 0.0;
        check(
            "sigma_base",
            non_negative(self.sigma_base) && self.sigma_base.is_finite(),
            self.sigma_base,
            "must be finite and >= 0",
        )?;
        check(
            "sigma_per_z2",
            non_negative(self.sigma_per_z2) && self.sigma_per_z2.is_finite(),
            self.sigma_per_z2,
            "must be finite and >= 0",
        )?;
        check(
            "min_range",
            non_negative(self.min_range),
            self.min_range,
            "must be >= 0",
        )?;
        check(
            "max_range",
            self.max_range > self.min_range,
            self.max_range,
            "must exceed min_range",
        )?;
        check(
            "edge_threshold",
            self.edge_threshold > 0.0,
            self.edge_threshold,
            "must be > 0 (infinite: off)",
        )?;
        check(
            "max_incidence",
            self.max_incidence > 0.0 && self.max_incidence <= std::f64::consts::FRAC_PI_2,
            self.max_incidence,
            "must lie in (0, π/2] rad",
        )?;
        check(
            "dropout",
            (0.0..=1.0).contains(&self.dropout),
            self.dropout,
            "must lie in [0, 1]",
        )?;
        check(
            "colour_sigma",
            non_negative(self.colour_sigma) && self.colour_sigma.is_finite(),
            self.colour_sigma,
            "must be finite and >= 0",
        )?;
        if let Quantisation::Disparity {
            baseline,
            focal_px,
            subpixel_steps,
        } = self.quantisation
        {
            for (field, v) in [
                ("baseline", baseline),
                ("focal_px", focal_px),
                ("subpixel_steps", subpixel_steps),
            ] {
                check(
                    &format!("quantisation.disparity.{field}"),
                    v.is_finite() && v > 0.0,
                    v,
                    "must be finite and > 0",
                )?;
            }
        }
        Ok(())
    }
}

impl XtionConfig {
    /// Depth noise σ at depth `z`.
    pub fn sigma(&self, z: f64) -> f64 {
        self.sigma_base + self.sigma_per_z2 * z * z
    }

    fn quantise(&self, z: f64) -> f64 {
        match self.quantisation {
            Quantisation::None => z,
            Quantisation::Millimetre => (z * 1000.0).round() / 1000.0,
            Quantisation::Disparity {
                baseline,
                focal_px,
                subpixel_steps,
            } => {
                let bf = baseline * focal_px;
                let disparity = (bf / z * subpixel_steps).round() / subpixel_steps;
                if disparity > 0.0 {
                    bf / disparity
                } else {
                    0.0
                }
            }
        }
    }
}

/// What the sensor delivers: RGB (3 bytes per pixel) and depth in metres (0: no measurement).
#[derive(Clone, Debug, PartialEq)]
pub struct SensorImage {
    /// 8-bit RGB, 3 bytes per pixel, row-major, with the colour noise added.
    pub rgb: Vec<u8>,
    /// Measured depth per pixel, row-major, metres; 0 where the sensor gives none.
    pub depth: Vec<f32>,
}

/// The Xtion model for one camera.
#[derive(Clone, Debug)]
pub struct Xtion {
    config: XtionConfig,
    camera: CameraIntrinsics,
}

impl Xtion {
    /// The sensor model for `camera` with `config`'s effects; errors name the invalid
    /// `sensor.` field or camera value.
    pub fn new(config: XtionConfig, camera: CameraIntrinsics) -> Result<Self> {
        config.validate().map_err(|e| e.within("sensor"))?;
        camera.validate()?;
        Ok(Self { config, camera })
    }

    /// The settings the sensor was made with.
    pub fn config(&self) -> &XtionConfig {
        &self.config
    }

    /// Measures a clean render. Each row draws from its own ChaCha stream of `seed`, so the
    /// result does not depend on the thread count.
    pub fn observe(&self, clean: &RenderOutput, seed: u64) -> Result<SensorImage> {
        let (w, h) = (self.camera.width as usize, self.camera.height as usize);
        if clean.width != self.camera.width || clean.height != self.camera.height {
            return Err(DataError::invalid(
                "render.size",
                format!(
                    "render is {}x{} but the sensor is {w}x{h}",
                    clean.width, clean.height
                ),
            ));
        }
        let cfg = &self.config;
        let unit = Normal::new(0.0, 1.0).expect("unit normal distribution is valid");
        let cos_max_incidence = cfg.max_incidence.cos();
        let mut depth = vec![0.0f32; w * h];
        let mut rgb = clean.rgb.clone();
        depth
            .par_chunks_mut(w)
            .zip(rgb.par_chunks_mut(3 * w))
            .enumerate()
            .for_each(|(v, (depth_row, rgb_row))| {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                rng.set_stream(v as u64);
                for u in 0..w {
                    let z = f64::from(clean.depth[v * w + u]);
                    // Draw the same numbers whatever the pixel's fate, so one effect does not
                    // reshuffle the noise of another.
                    let (noise, drop) = (unit.sample(&mut rng), rng.random::<f64>());
                    for c in &mut rgb_row[3 * u..3 * u + 3] {
                        let n: f64 = unit.sample(&mut rng);
                        *c = (f64::from(*c) + cfg.colour_sigma * n)
                            .round()
                            .clamp(0.0, 255.0) as u8;
                    }
                    let missing = z == 0.0
                        || drop < cfg.dropout
                        || self.at_discontinuity(&clean.depth, u, v)
                        || self.incidence_cos(&clean.depth, u, v) < cos_max_incidence;
                    if missing {
                        continue;
                    }
                    let measured = cfg.quantise(z + cfg.sigma(z) * noise);
                    if (cfg.min_range..=cfg.max_range).contains(&measured) {
                        depth_row[u] = measured as f32;
                    }
                }
            });
        Ok(SensorImage { rgb, depth })
    }

    /// Whether the clean depth around (u, v) spans more than the edge threshold or reaches an
    /// empty pixel.
    fn at_discontinuity(&self, depth: &[f32], u: usize, v: usize) -> bool {
        let r = self.config.edge_radius as usize;
        if r == 0 {
            return false;
        }
        let (w, h) = (self.camera.width as usize, self.camera.height as usize);
        let (mut lo, mut hi) = (f32::INFINITY, 0.0f32);
        for y in v.saturating_sub(r)..(v + r + 1).min(h) {
            for &z in &depth[y * w + u.saturating_sub(r)..y * w + (u + r + 1).min(w)] {
                lo = lo.min(z);
                hi = hi.max(z);
            }
        }
        lo == 0.0 || f64::from(hi - lo) > self.config.edge_threshold
    }

    /// |cos| of the angle between the viewing ray at (u, v) and the normal of the surface
    /// through the back-projected neighbours; 1 where no neighbours are available.
    fn incidence_cos(&self, depth: &[f32], u: usize, v: usize) -> f64 {
        let (w, h) = (self.camera.width as usize, self.camera.height as usize);
        let point = |x: usize, y: usize| {
            let z = f64::from(depth[y * w + x]);
            (z > 0.0).then(|| self.camera.back_project(x as f64, y as f64, z).coords)
        };
        // Central differences where possible, one-sided at the image border.
        let (ua, ub) = (u.saturating_sub(1), (u + 1).min(w - 1));
        let (va, vb) = (v.saturating_sub(1), (v + 1).min(h - 1));
        let (Some(c), Some(l), Some(r), Some(t), Some(b)) = (
            point(u, v),
            point(ua, v),
            point(ub, v),
            point(u, va),
            point(u, vb),
        ) else {
            return 1.0;
        };
        let n: Vector3<f64> = (r - l).cross(&(b - t));
        let denominator = n.norm() * c.norm();
        if denominator == 0.0 {
            return 1.0;
        }
        n.dot(&c).abs() / denominator
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disparity_quantisation_steps_grow_with_depth() {
        let cfg = XtionConfig::default();
        let step = |z: f64| {
            // Mean gap between the distinct quantised values of a 5 cm window above z.
            let mut values: Vec<f64> = (0..5000)
                .map(|i| cfg.quantise(z + i as f64 * 1e-5))
                .collect();
            values.dedup();
            (values[values.len() - 1] - values[0]) / (values.len() - 1) as f64
        };
        // Analytic step z² / (b·f·steps): 2.92 mm at 1 m, 11.7 mm at 2 m.
        let expect = |z: f64| z * z / (0.075 * 570.0 * 8.0);
        for z in [1.0, 2.0] {
            assert!(
                (step(z) / expect(z) - 1.0).abs() < 0.06,
                "z {z}: {} vs {}",
                step(z),
                expect(z)
            );
        }
        assert_eq!(
            XtionConfig {
                quantisation: Quantisation::Millimetre,
                ..cfg
            }
            .quantise(0.81234),
            0.812
        );
    }

    #[test]
    fn bad_config_names_the_field() {
        let cfg = XtionConfig {
            dropout: 1.5,
            ..XtionConfig::default()
        };
        let err = cfg
            .validate()
            .map_err(|e| e.within("sensor"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("sensor.dropout"), "{err}");
        let cfg = XtionConfig {
            quantisation: Quantisation::Disparity {
                baseline: 0.0,
                focal_px: 570.0,
                subpixel_steps: 8.0,
            },
            ..XtionConfig::default()
        };
        let err = cfg
            .validate()
            .map_err(|e| e.within("sensor"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("sensor.quantisation.disparity.baseline"),
            "{err}"
        );
    }
}
