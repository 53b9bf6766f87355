//! The synthesis config (`configs/synth.yaml`): camera, objects, scenes, sensor, splits.

use densegrasp_core::config::{at_least_one, positive, Validate};
use densegrasp_core::{CameraIntrinsics, FieldError};
use serde::{Deserialize, Serialize};

use crate::catalog::{BuiltinTag, CatalogConfig};
use crate::randomize::RandomizationConfig;
use crate::scene::SceneConfig;
use crate::sensor::XtionConfig;

/// Settings of `densegrasp synth` (`configs/synth.yaml`; unknown fields are refused), copied
/// into the dataset as `synth_config.yaml`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SynthConfig {
    /// The head camera's colour/depth intrinsics (registered: one pixel grid for both); the
    /// dataset's `camera.json`. Every image's own intrinsics are in its `scene_camera.json`
    /// (randomization may add cameras).
    pub camera: CameraIntrinsics,
    /// Millimetres per unit of the depth PNGs (BOP's `depth_scale`).
    pub depth_scale: f64,
    /// Nothing closer to the camera than this is drawn, metres.
    pub near: f64,
    /// The objects of the scenes: `builtin` or a mesh folder (relative to the config's folder).
    pub objects: CatalogConfig,
    /// The clutter: `builtin` (procedural shapes) or a mesh folder whose shapes are used (every
    /// mesh there but the objects when `names` is empty).
    #[serde(default = "builtin")]
    pub distractors: CatalogConfig,
    /// Domain randomization; left out, the frames are rendered as the scene config says.
    #[serde(default)]
    pub randomization: Option<RandomizationConfig>,
    /// Table, camera, lighting and placement ranges of the scenes.
    pub scene: SceneConfig,
    /// The Xtion sensor model applied to each rendered view.
    pub sensor: XtionConfig,
    /// Camera views rendered of each scene.
    pub views_per_scene: usize,
    /// Scenes in all; `test_fraction` of them (at least one) form the test split.
    pub scenes: usize,
    /// Share of `scenes` in the test split, in [0, 1) (rounded, at least one scene).
    pub test_fraction: f64,
    /// Seed of every random choice; the test split draws from a stream of its own.
    pub seed: u64,
    /// Folder name of the training split (e.g. `train`).
    pub train_split: String,
    /// Folder name of the test split (e.g. `test`); differs from `train_split`.
    pub test_split: String,
}

impl SynthConfig {
    /// The cameras a view may use: `camera`, then the randomization's.
    pub fn cameras(&self) -> Vec<CameraIntrinsics> {
        let extra = self
            .randomization
            .iter()
            .flat_map(|r| r.cameras.iter().copied());
        std::iter::once(self.camera).chain(extra).collect()
    }

    /// Scenes of (train, test).
    pub fn split_sizes(&self) -> (usize, usize) {
        let test =
            ((self.scenes as f64 * self.test_fraction).round() as usize).clamp(1, self.scenes);
        (self.scenes - test, test)
    }
}

impl Validate for SynthConfig {
    fn validate(&self) -> Result<(), FieldError> {
        self.camera.validate().map_err(|e| e.within("camera"))?;
        if let Some(r) = &self.randomization {
            r.validate().map_err(|e| e.within("randomization"))?;
        }
        positive("depth_scale", self.depth_scale)?;
        positive("near", self.near)?;
        at_least_one("views_per_scene", self.views_per_scene)?;
        if self.scenes < 2 {
            return Err(FieldError::new(
                "scenes",
                format!(
                    "{} scenes cannot fill a train and a test split",
                    self.scenes
                ),
            ));
        }
        if !(0.0..1.0).contains(&self.test_fraction) {
            return Err(FieldError::new(
                "test_fraction",
                format!("must lie in [0, 1), got {}", self.test_fraction),
            ));
        }
        if self.train_split == self.test_split {
            return Err(FieldError::new(
                "test_split",
                format!("same name as train_split (`{}`)", self.test_split),
            ));
        }
        self.sensor.validate().map_err(|e| e.within("sensor"))?;
        self.scene.validate().map_err(|e| e.within("scene"))
    }
}

fn builtin() -> CatalogConfig {
    CatalogConfig::Builtin(BuiltinTag::Builtin)
}
