//! Robust quality (Dex-Net style): a grasp scored by the share of pose samples, drawn from the
//! target's uncertainty, on which it still holds. The hand stays where the plan puts it; each
//! sample moves the target (settled on the table as the estimate is). A sample holds when the
//! open hand's approach from the pre-grasp misses the moved target, both fingers find its
//! surface at a width the hand closes to, and those contacts hold its weight within the
//! friction cones and the hand's force limit (safety factor applied).

use densegrasp_core::{mix, PoseUncertainty, Table};
use nalgebra::{Isometry3, Vector3};

use crate::candidates::Candidate;
use crate::config::{CheckConfig, RobustConfig};
use crate::contacts::find_contacts;
use crate::hand::HandModel;
use crate::loads::{required_grip_force, HeldBody, Load};
use crate::model::PreparedModel;
use crate::obstacles::{HandPart, SceneObstacles};
use crate::support::{settle_on_table, SupportPrior};

/// The target's possible true poses: `config.samples` draws from `uncertainty` around
/// `pose`, each settled on the table; none when robust scoring is off or the pose is exact.
pub fn target_samples(
    model: &PreparedModel,
    pose: &Isometry3<f64>,
    uncertainty: &PoseUncertainty,
    table: &Table,
    config: &RobustConfig,
    prior: &SupportPrior,
) -> Vec<Isometry3<f64>> {
    if !config.enabled || *uncertainty == PoseUncertainty::EXACT {
        return Vec::new();
    }
    uncertainty
        .draws(config.samples, mix(config.seed, u64::from(model.model.id)))
        .iter()
        .map(|d| settle_on_table(model, &PoseUncertainty::apply(pose, d), table, prior))
        .collect()
}

/// RMS displacement per axis of the target's surface under `uncertainty` (a point at the
/// model's half diagonal); 0 with robust scoring off, so nothing widens.
pub fn surface_sigma(
    model: &PreparedModel,
    uncertainty: &PoseUncertainty,
    config: &RobustConfig,
) -> f64 {
    if !config.enabled {
        return 0.0;
    }
    uncertainty.surface_sigma(0.5 * model.model.mesh.aabb().size().norm())
}

/// What a sample's check reads besides the grasp.
pub struct SampleCheck<'a> {
    pub hand: &'a HandModel<'a>,
    pub model: &'a PreparedModel,
    pub obstacles: &'a SceneObstacles<'a>,
    pub checks: &'a CheckConfig,
    pub standoff: f64,
}

impl SampleCheck<'_> {
    /// The share of `samples` on which `candidate`, the hand at `palm` opened to `opening`,
    /// holds (1 without samples).
    pub fn success_rate(
        &self,
        samples: &[Isometry3<f64>],
        candidate: &Candidate,
        palm: &Isometry3<f64>,
        opening: f64,
    ) -> f64 {
        if samples.is_empty() {
            return 1.0;
        }
        let approach = candidate.approach.into_inner() * self.standoff;
        let pre_grasp =
            Isometry3::from_parts((palm.translation.vector - approach).into(), palm.rotation);
        let open_hand = self
            .hand
            .place_approaching(opening, candidate.extent, &pre_grasp);
        let pads = self.hand.place_pads(opening, candidate.extent, palm);
        let held = samples
            .iter()
            .filter(|pose| self.holds(pose, candidate, &open_hand, &pads, &approach, opening))
            .count();
        held as f64 / samples.len() as f64
    }

    fn holds(
        &self,
        pose: &Isometry3<f64>,
        candidate: &Candidate,
        open_hand: &[HandPart],
        pads: &[Vec<HandPart>; 2],
        approach: &Vector3<f64>,
        opening: f64,
    ) -> bool {
        if self.obstacles.hits_target_at(open_hand, approach, pose) {
            return false;
        }
        let checks = self.checks;
        let Some(pair) = find_contacts(
            self.model.trimesh(),
            pose,
            candidate,
            pads,
            opening,
            &checks.edge_probe_offsets,
            checks.edge_normal_tolerance,
        ) else {
            return false;
        };
        if pair.width < self.hand.opening_range().0 {
            return false;
        }
        let friction = checks.friction();
        let held = HeldBody::of(self.model, pose);
        required_grip_force(
            &pair.contacts,
            &held,
            &candidate.centre,
            &[Load::Still],
            friction,
        )
        .is_ok_and(|f| f * checks.grip_safety_factor <= self.hand.max_grip_force())
    }
}
