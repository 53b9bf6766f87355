//! The protocol's configuration (`configs/protocol.yaml`): camera, objects, table, sensor,
//! robot posture, pose source, planner and judge.

use std::collections::BTreeMap;
use std::path::PathBuf;

use densegrasp_core::config::{at_least_one, non_negative, Validate};
use densegrasp_core::{CameraIntrinsics, FieldError, PoseUncertainty};
use grasp::PlannerConfig;
use perception::runtime::{DepthFitConfig, RegionConfig, RuntimeConfig};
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
    /// The config word of the source: `densefusion`, `oracle` or `noisy`.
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
    /// Standard deviation of each translation component, metres.
    pub translation_sigma: f64,
    /// Standard deviation of the rotation angle, degrees.
    pub rotation_sigma_deg: f64,
}

impl PoseNoise {
    /// The covariance the `noisy` source reports with its poses: exactly its own error.
    pub fn uncertainty(&self) -> PoseUncertainty {
        PoseUncertainty::isotropic(self.translation_sigma, self.rotation_sigma_deg.to_radians())
    }
}

/// The protocol's settings (`configs/protocol.yaml`; unknown fields are refused).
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
    /// Where the planner's poses come from (`densefusion`, `oracle`, `noisy`).
    pub poses: PoseSourceKind,
    /// Error of the `noisy` pose source (read, and validated, for every source).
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
    /// The objects on the table: `builtin` or a mesh folder.
    pub objects: CatalogConfig,
    /// The table and the placement of objects on it (the protocol puts every catalog object
    /// on the table, whatever `objects_per_scene` says).
    pub scene: SceneConfig,
    /// The Xtion sensor model applied to each rendered frame.
    pub sensor: XtionConfig,
    /// Robot joints while it looks at the table (the head camera's pose comes from FK).
    pub observe_joints: BTreeMap<String, f64>,
    /// Every n-th depth pixel (in both directions) goes into the planner's point cloud.
    pub cloud_stride: usize,
    /// Write one picture per attempt.
    pub images: bool,
    /// Physics of the judge that decides each attempt.
    pub judge: JudgeConfig,
    /// The grasp planner's settings; the planner's defaults when absent.
    #[serde(default)]
    pub planner: PlannerConfig,
    /// DenseFusion's poses verified and refined against the observed depth before planning
    /// (perception's depth fit); absent: the networks' poses go to the planner.
    #[serde(default)]
    pub depth_fit: Option<DepthFitConfig>,
    /// The segmentation's help from the depth (planes removed, depth regions, regions tried as
    /// objects: perception's `RegionConfig`); absent: the network's masks as they are.
    #[serde(default)]
    pub regions: Option<RegionConfig>,
    /// A second look at the table, from the observe posture, before the approach; on when
    /// absent.
    #[serde(default)]
    pub second_look: SecondLookConfig,
}

impl ProtocolConfig {
    /// Perception's settings for the DenseFusion source: the depth fit and the regions.
    pub fn runtime(&self) -> RuntimeConfig {
        RuntimeConfig {
            depth_fit: self.depth_fit.clone(),
            regions: self.regions.clone(),
            ..RuntimeConfig::default()
        }
    }

    /// Table configurations: every location in every orientation.
    pub fn configurations(&self) -> usize {
        self.locations * self.orientations
    }
}

impl Validate for ProtocolConfig {
    /// Checks the fields the runner relies on.
    fn validate(&self) -> Result<(), FieldError> {
        at_least_one("locations", self.locations)?;
        at_least_one("orientations", self.orientations)?;
        at_least_one("cloud_stride", self.cloud_stride)?;
        for (name, v) in [
            ("noise.translation_sigma", self.noise.translation_sigma),
            ("noise.rotation_sigma_deg", self.noise.rotation_sigma_deg),
            ("pose_error_limit", self.pose_error_limit),
        ] {
            non_negative(name, v)?;
        }
        if let Some((j, v)) = self.observe_joints.iter().find(|(_, v)| !v.is_finite()) {
            return Err(FieldError::new(
                format!("observe_joints.{j}"),
                format!("{v} is not finite"),
            ));
        }
        self.camera.validate().map_err(|e| e.within("camera"))?;
        self.scene.validate().map_err(|e| e.within("scene"))?;
        self.sensor.validate().map_err(|e| e.within("sensor"))?;
        self.planner.validate().map_err(|e| e.within("planner"))?;
        if let Some(fit) = &self.depth_fit {
            fit.validate().map_err(|e| e.within("depth_fit"))?;
        }
        if let Some(regions) = &self.regions {
            regions.validate().map_err(|e| e.within("regions"))?;
        }
        self.second_look
            .validate()
            .map_err(|e| e.within("second_look"))?;
        self.judge.validate().map_err(|e| e.within("judge"))
    }
}

/// Where the second look is taken from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LookFrom {
    /// The plan's pre-grasp configuration, the head turned to the target.
    PreGrasp,
    /// The observe posture, as the first look.
    Observe,
}

/// When the second look re-plans (YAML `second_look`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SecondLookConfig {
    /// Look again before the approach at all.
    pub enabled: bool,
    /// Where the robot looks from: `pre_grasp` (the plan's pre-grasp configuration, the head
    /// turned to the target's estimate) or `observe` (the observe posture again).
    pub from: LookFrom,
    /// Re-plan when the fusion moves the target's estimate further than this, metres …
    pub translation_threshold: f64,
    /// … or turned further than this, degrees.
    pub rotation_threshold_deg: f64,
}

impl Default for SecondLookConfig {
    fn default() -> Self {
        Self {
            enabled: true,
            from: LookFrom::PreGrasp,
            translation_threshold: 0.003,
            rotation_threshold_deg: 2.0,
        }
    }
}

impl Validate for SecondLookConfig {
    fn validate(&self) -> Result<(), FieldError> {
        non_negative("translation_threshold", self.translation_threshold)?;
        non_negative("rotation_threshold_deg", self.rotation_threshold_deg)
    }
}
