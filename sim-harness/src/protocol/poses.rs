//! Where the estimated poses of a run come from: the truth, the truth with noise, or
//! DenseFusion on the rendered frame.

use std::path::Path;

use densegrasp_core::{FieldError, PoseUncertainty};
use perception::runtime::{PoseEstimator, RuntimeConfig};

use super::config::{PoseNoise, PoseSourceKind};
use super::error::ProtocolError;

/// What the oracle reports with its exact poses: a millimetre and a tenth of a degree, so
/// that the planner keeps the margin any real estimate needs.
pub const ORACLE_UNCERTAINTY: PoseUncertainty =
    PoseUncertainty::isotropic(0.001, 0.1_f64 * std::f64::consts::PI / 180.0);

/// Where the estimated poses come from during a run.
pub enum Poses {
    /// The true poses, unchanged.
    Oracle,
    /// The true poses with random error of this size, drawn from the observation's seed.
    Noisy(PoseNoise),
    /// DenseFusion on the head camera's measured frame; the depth fit's score, when on, is the
    /// pose's score.
    DenseFusion(Box<PoseEstimator>),
}

impl Poses {
    /// Whether this source's poses are planned as exact and not looked at again: DenseFusion's.
    /// Measured (seed 7, physics): planned with perception's covariance, the robust planner
    /// cleared 1–2 fewer of the 60 grasps per seed; fused with a second look, 55 (from the
    /// observe posture) and 50 (from the pre-grasp) instead of 58: the depth-fitted poses are
    /// better than their covariance says, and the networks have not seen the pre-grasp's
    /// close views.
    pub fn plans_as_exact(&self) -> bool {
        matches!(self, Self::DenseFusion(_))
    }

    /// The source a config names; DenseFusion loads the model folder `models` with perception's
    /// `runtime` settings (`ProtocolConfig::runtime`).
    pub fn from_kind(
        kind: PoseSourceKind,
        noise: PoseNoise,
        models: &Path,
        runtime: RuntimeConfig,
    ) -> Result<Self, ProtocolError> {
        Ok(match kind {
            PoseSourceKind::Oracle => Self::Oracle,
            PoseSourceKind::Noisy => Self::Noisy(noise),
            PoseSourceKind::Densefusion => {
                Self::DenseFusion(Box::new(load_estimator(models, runtime)?))
            }
        })
    }

    /// The config's name of this source.
    pub fn kind(&self) -> PoseSourceKind {
        match self {
            Self::Oracle => PoseSourceKind::Oracle,
            Self::Noisy(_) => PoseSourceKind::Noisy,
            Self::DenseFusion(_) => PoseSourceKind::Densefusion,
        }
    }
}

/// Loads the DenseFusion model folder with perception's `runtime` settings, with a clear error
/// when it is missing.
pub fn load_estimator(dir: &Path, runtime: RuntimeConfig) -> Result<PoseEstimator, ProtocolError> {
    if !dir.join("manifest.yaml").is_file() {
        return Err(FieldError::new(
            "models",
            format!(
                "no DenseFusion model in {} (manifest.yaml missing): train and export one, or \
                 pass `--poses oracle` to run with the true poses",
                dir.display()
            ),
        )
        .into());
    }
    Ok(PoseEstimator::load(dir, runtime)?)
}
