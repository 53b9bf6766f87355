//! The `randomization:` section of `configs/synth.yaml`. Every effect has an "off" value
//! (zero, or an interval of one value), and a section left out is off.

use std::path::PathBuf;

use densegrasp_core::config::{non_negative, Validate};
use densegrasp_core::{CameraIntrinsics, FieldError};
use serde::{Deserialize, Serialize};

use crate::scene::{interval as scene_interval, Interval};

/// Domain randomization of synthesized frames (see [`super`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RandomizationConfig {
    /// Textures of the table, floor and wall.
    pub surfaces: SurfaceConfig,
    /// How distractors are painted.
    pub distractors: PaintConfig,
    /// Lights added to the scene's white light, and the tint of all of them.
    pub lights: LightsConfig,
    /// The colour camera's exposure, white balance, gamma, saturation, blur and noise.
    pub image: ImageConfig,
    /// Depth holes and colour–depth misregistration.
    pub depth: DepthConfig,
    /// Further cameras (e.g. YCB-Video's `asus-uw`): each view uses the config's `camera` or
    /// one of these, drawn at random.
    pub cameras: Vec<CameraIntrinsics>,
}

/// Textures of the fixtures (table, floor, wall).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SurfaceConfig {
    /// Share of fixtures given a procedural texture (checker, stripes, noise, grain) in random
    /// colours instead of one colour, in [0, 1].
    pub textured: f64,
    /// A folder of photos (PNG, JPEG); relative to the config's folder. `None`: none.
    pub photos: Option<PathBuf>,
    /// Share of the textured fixtures that show a photo instead, in [0, 1].
    pub photo_share: f64,
    /// Size of one texture repeat, metres.
    pub tile: Interval,
}

/// Paint of the distractors.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PaintConfig {
    /// Share of distractors repainted in each scene, in [0, 1] (the rest keep their look).
    pub repainted: f64,
    /// Share of the repainted ones given a procedural texture; the others one random colour.
    pub textured: f64,
    /// Size of one texture repeat on a distractor, metres.
    pub tile: Interval,
}

/// Extra lights and light colours.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LightsConfig {
    /// How many lights to add to the scene's light, `[min, max]`.
    pub extra: [usize; 2],
    /// Lambert weight of an added light.
    pub intensity: Interval,
    /// Elevation of an added light above the horizon, degrees (any azimuth).
    pub elevation_deg: Interval,
    /// Each light's and the ambient light's channels are scaled by 1 ± up to this (colour
    /// temperature, coloured lamps), in [0, 1).
    pub tint: f64,
    /// Highlight strength of every light (see [`crate::render::Light::specular`]).
    pub specular: Interval,
    /// Highlight exponent (see [`crate::render::Light::shininess`]); ≥ 1.
    pub shininess: Interval,
}

/// The colour camera (see [`super::image`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImageConfig {
    /// Exposure gain; 1 keeps the render's brightness.
    pub exposure: Interval,
    /// Each channel's gain is scaled by 1 ± up to this (white balance), in [0, 1).
    pub white_balance: f64,
    /// Exponent applied to the [0, 1] intensities; 1 keeps them.
    pub gamma: Interval,
    /// Saturation factor (0 grey, 1 unchanged).
    pub saturation: Interval,
    /// Gaussian defocus blur σ, pixels.
    pub blur_sigma_px: Interval,
    /// Gaussian noise σ per channel, 0–255 units (on top of the sensor's `colour_sigma`).
    pub noise_sigma: Interval,
}

impl Default for ImageConfig {
    fn default() -> Self {
        Self {
            exposure: [1.0, 1.0],
            white_balance: 0.0,
            gamma: [1.0, 1.0],
            saturation: [1.0, 1.0],
            blur_sigma_px: [0.0, 0.0],
            noise_sigma: [0.0, 0.0],
        }
    }
}

/// Depth artefacts (see [`super::depth`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DepthConfig {
    /// Pixels whose rendered luminance (0–255) is below this may lose their depth.
    pub dark_below: f64,
    /// Chance that such a dark pixel loses its depth, in [0, 1].
    pub dark_dropout: f64,
    /// Pixels brighter than this (highlights, 0–255) may lose their depth.
    pub bright_above: f64,
    /// Chance that such a bright pixel loses its depth, in [0, 1].
    pub bright_dropout: f64,
    /// Depth shifted against colour by up to this many pixels in u and in v.
    pub misregistration_px: f64,
    /// Depth scaled against colour about the principal point by 1 ± up to this, in [0, 0.5).
    pub scale_jitter: f64,
}

impl Default for DepthConfig {
    fn default() -> Self {
        Self {
            dark_below: 0.0,
            dark_dropout: 0.0,
            bright_above: 255.0,
            bright_dropout: 0.0,
            misregistration_px: 0.0,
            scale_jitter: 0.0,
        }
    }
}

/// `[lo, hi]` an interval (the scene config's rule) whose lower end is at least `min`.
fn interval(field: &str, range: Interval, min: f64) -> Result<(), FieldError> {
    scene_interval(field, range)?;
    if range[0] >= min {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("{range:?}: the lower end must be >= {min}"),
        ))
    }
}

/// A share in [0, 1].
fn fraction(field: &str, v: f64) -> Result<(), FieldError> {
    if (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must lie in [0, 1], got {v}"),
        ))
    }
}

/// A value in [0, max).
fn below(field: &str, v: f64, max: f64) -> Result<(), FieldError> {
    if (0.0..max).contains(&v) {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("must lie in [0, {max}), got {v}"),
        ))
    }
}

impl Validate for RandomizationConfig {
    fn validate(&self) -> Result<(), FieldError> {
        let s = &self.surfaces;
        fraction("surfaces.textured", s.textured)?;
        fraction("surfaces.photo_share", s.photo_share)?;
        if s.textured > 0.0 {
            interval("surfaces.tile", s.tile, f64::MIN_POSITIVE)?;
        }
        let p = &self.distractors;
        fraction("distractors.repainted", p.repainted)?;
        fraction("distractors.textured", p.textured)?;
        if p.repainted > 0.0 && p.textured > 0.0 {
            interval("distractors.tile", p.tile, f64::MIN_POSITIVE)?;
        }
        let l = &self.lights;
        if l.extra[0] > l.extra[1] {
            return Err(FieldError::new(
                "lights.extra",
                format!("min {} > max {}", l.extra[0], l.extra[1]),
            ));
        }
        if l.extra[1] > 0 {
            interval("lights.intensity", l.intensity, 0.0)?;
            interval("lights.elevation_deg", l.elevation_deg, -90.0)?;
        }
        below("lights.tint", l.tint, 1.0)?;
        interval("lights.specular", l.specular, 0.0)?;
        if l.specular[1] > 0.0 {
            interval("lights.shininess", l.shininess, 1.0)?;
        }
        let i = &self.image;
        interval("image.exposure", i.exposure, 0.0)?;
        below("image.white_balance", i.white_balance, 1.0)?;
        interval("image.gamma", i.gamma, f64::MIN_POSITIVE)?;
        interval("image.saturation", i.saturation, 0.0)?;
        interval("image.blur_sigma_px", i.blur_sigma_px, 0.0)?;
        interval("image.noise_sigma", i.noise_sigma, 0.0)?;
        let d = &self.depth;
        fraction("depth.dark_dropout", d.dark_dropout)?;
        fraction("depth.bright_dropout", d.bright_dropout)?;
        non_negative("depth.misregistration_px", d.misregistration_px)?;
        below("depth.scale_jitter", d.scale_jitter, 0.5)?;
        for (i, camera) in self.cameras.iter().enumerate() {
            camera
                .validate()
                .map_err(|e| e.within(&format!("cameras[{i}]")))?;
        }
        Ok(())
    }
}
