//! The synthesis config (`configs/synth.yaml`): camera, objects, scenes, sensor, splits.

use std::path::{Path, PathBuf};

use perception::CameraIntrinsics;
use serde::{Deserialize, Serialize};

use super::SynthError;
use crate::catalog::CatalogConfig;
use crate::scene::SceneConfig;
use crate::sensor::XtionConfig;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SynthConfig {
    /// The head camera's colour/depth intrinsics (registered: one pixel grid for both).
    pub camera: CameraIntrinsics,
    /// Millimetres per unit of the depth PNGs (BOP's `depth_scale`).
    pub depth_scale: f64,
    /// Nothing closer to the camera than this is drawn, metres.
    pub near: f64,
    pub objects: CatalogConfig,
    pub scene: SceneConfig,
    pub sensor: XtionConfig,
    /// Camera views rendered of each scene.
    pub views_per_scene: usize,
    /// Scenes in all; `test_fraction` of them (at least one) form the test split.
    pub scenes: usize,
    pub test_fraction: f64,
    /// Seed of every random choice; the test split draws from a stream of its own.
    pub seed: u64,
    pub train_split: String,
    pub test_split: String,
}

impl SynthConfig {
    /// Reads and checks a config file; errors name the file and the field.
    pub fn load(path: &Path) -> Result<Self, SynthError> {
        let text = std::fs::read_to_string(path).map_err(|source| SynthError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let config: Self = serde_saphyr::from_str(&text).map_err(|e| SynthError::Config {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        config.validate().map_err(|e| e.in_file(path))?;
        Ok(config)
    }

    pub fn to_yaml(&self) -> Result<String, SynthError> {
        serde_saphyr::to_string(self).map_err(|e| SynthError::Config {
            path: PathBuf::from("synth_config.yaml"),
            message: e.to_string(),
        })
    }

    /// Scenes of (train, test).
    pub fn split_sizes(&self) -> (usize, usize) {
        let test =
            ((self.scenes as f64 * self.test_fraction).round() as usize).clamp(1, self.scenes);
        (self.scenes - test, test)
    }

    pub fn validate(&self) -> Result<(), SynthError> {
        let invalid = |field: &str, message: String| SynthError::Field {
            field: field.to_string(),
            message,
        };
        self.camera.validate()?;
        if !(self.depth_scale.is_finite() && self.depth_scale > 0.0) {
            return Err(invalid(
                "depth_scale",
                format!("must be > 0 mm, got {}", self.depth_scale),
            ));
        }
        if !(self.near.is_finite() && self.near > 0.0) {
            return Err(invalid("near", format!("must be > 0 m, got {}", self.near)));
        }
        if self.views_per_scene == 0 {
            return Err(invalid("views_per_scene", "must be at least 1".into()));
        }
        if self.scenes < 2 {
            return Err(invalid(
                "scenes",
                format!(
                    "{} scenes cannot fill a train and a test split",
                    self.scenes
                ),
            ));
        }
        if !(0.0..1.0).contains(&self.test_fraction) {
            return Err(invalid(
                "test_fraction",
                format!("must lie in [0, 1), got {}", self.test_fraction),
            ));
        }
        if self.train_split == self.test_split {
            return Err(invalid(
                "test_split",
                format!("same name as train_split (`{}`)", self.test_split),
            ));
        }
        self.sensor.validate("sensor")?;
        self.scene.validate()?;
        Ok(())
    }
}
