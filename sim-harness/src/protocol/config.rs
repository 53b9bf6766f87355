//! The protocol's configuration (`configs/protocol.yaml`): camera, objects, table, sensor,
//! robot posture, pose source, planner and judge.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use grasp::PlannerConfig;
use perception::runtime::DepthFitConfig;
use perception::CameraIntrinsics;
use serde::{Deserialize, Serialize};

use super::judge::JudgeConfig;
use crate::catalog::CatalogConfig;
use crate::scene::SceneConfig;
use crate::sensor::XtionConfig;

/// Where the poses the planner sees come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PoseSourceKind {
    /// DenseFusion on the rendered head-camera frame (the model folder `models`).
    Densefusion,
    /// The true poses.
    Oracle,
    /// The true poses with random error of the configured size.
    Noisy,
}

impl PoseSourceKind {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Densefusion => "densefusion",
            Self::Oracle => "oracle",
            Self::Noisy => "noisy",
        }
    }
}

/// Error of the `noisy` source: each translation component and the rotation angle (about a
/// random axis) are normal with these standard deviations.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseNoise {
    pub translation_sigma: f64,
    pub rotation_sigma_deg: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProtocolConfig {
    /// Random table locations of every object (4 in the paper).
    pub locations: usize,
    /// Random orientations of every object at each location (3 in the paper). Each of the
    /// `locations × orientations` table configurations is cleared object by object.
    pub orientations: usize,
    /// Every random choice derives from it.
    pub seed: u64,
    pub poses: PoseSourceKind,
    pub noise: PoseNoise,
    /// DenseFusion model folder (relative paths: from the working directory).
    pub models: PathBuf,
    /// A failed attempt whose estimate is further off than this ADD-S (metres) counts as
    /// `pose_too_far_off`.
    pub pose_error_limit: f64,
    /// The head camera (registered colour and depth).
    pub camera: CameraIntrinsics,
    /// Nothing nearer the camera than this is drawn, metres.
    pub near: f64,
    pub objects: CatalogConfig,
    pub scene: SceneConfig,
    pub sensor: XtionConfig,
    /// Robot joints while it looks at the table (the head camera's pose comes from FK).
    pub observe_joints: BTreeMap<String, f64>,
    /// Every n-th depth pixel (in both directions) goes into the planner's point cloud.
    pub cloud_stride: usize,
    /// Write one picture per attempt.
    pub images: bool,
    pub judge: JudgeConfig,
    #[serde(default)]
    pub planner: PlannerConfig,
    /// DenseFusion's poses verified and refined against the observed depth before planning
    /// (perception's depth fit); absent: the networks' poses go to the planner.
    #[serde(default)]
    pub depth_fit: Option<DepthFitConfig>,
}

#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Parse { path: PathBuf, message: String },
    #[error("{path}: field `{field}`: {message}")]
    Field {
        path: PathBuf,
        field: String,
        message: String,
    },
}

impl ProtocolConfig {
    /// Reads and validates a YAML file; errors name the file and the field.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            path: path.to_owned(),
            source,
        })?;
        let config: Self = serde_saphyr::from_str(&text).map_err(|e| ConfigError::Parse {
            path: path.to_owned(),
            message: e.to_string(),
        })?;
        config
            .validate()
            .map_err(|(field, message)| ConfigError::Field {
                path: path.to_owned(),
                field,
                message,
            })?;
        Ok(config)
    }

    /// Table configurations: every location in every orientation.
    pub fn configurations(&self) -> usize {
        self.locations * self.orientations
    }

    pub fn to_yaml(&self) -> String {
        serde_saphyr::to_string(self).unwrap_or_default()
    }

    /// Checks the fields the runner relies on: `Err((field, message))`.
    pub fn validate(&self) -> Result<(), (String, String)> {
        let field = |f: &str, m: String| Err((f.to_string(), m));
        for (name, n) in [
            ("locations", self.locations),
            ("orientations", self.orientations),
        ] {
            if n == 0 {
                return field(name, "must be at least 1".into());
            }
        }
        if self.cloud_stride == 0 {
            return field("cloud_stride", "must be at least 1".into());
        }
        for (name, v) in [
            ("noise.translation_sigma", self.noise.translation_sigma),
            ("noise.rotation_sigma_deg", self.noise.rotation_sigma_deg),
            ("pose_error_limit", self.pose_error_limit),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return field(name, format!("must be finite and ≥ 0, got {v}"));
            }
        }
        if let Some((j, v)) = self.observe_joints.iter().find(|(_, v)| !v.is_finite()) {
            return field(&format!("observe_joints.{j}"), format!("{v} is not finite"));
        }
        if let Err(e) = self.camera.validate() {
            return field("camera", e.to_string());
        }
        if let Err(e) = self.scene.validate() {
            return field("scene", e.to_string());
        }
        if let Err(e) = self.sensor.validate("sensor") {
            return field("sensor", e.to_string());
        }
        if let Err(e) = self.planner.validate() {
            return field("planner", e.to_string());
        }
        if let Some(Err((f, m))) = self.depth_fit.as_ref().map(DepthFitConfig::validate) {
            return field(&format!("depth_fit.{f}"), m);
        }
        self.judge.validate().map_err(|m| ("judge".to_string(), m))
    }
}
