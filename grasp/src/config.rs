//! The planner's configuration: sampling density, check tolerances and score weights.
//! Every field has a default; `configs/planner.yaml` spells them out.

use crate::force_closure::Friction;
use densegrasp_core::config::{all_finite, in_range, non_empty, non_negative, positive, Validate};
use densegrasp_core::FieldError;
use serde::{Deserialize, Serialize};

/// Longest straight hand motion of a plan (approach standoff, lift), metres: the HSR's arm
/// lift travels 0.69 m, and a table-top pick needs far less.
const MAX_HAND_TRAVEL: f64 = 0.5;

/// Everything the grasp planner is tuned by, as `configs/planner.yaml` spells it out;
/// [`Validate`] checks the ranges the planner relies on.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlannerConfig {
    /// Candidate sampling: approaches, rolls, offsets, depths, standoff and lift.
    pub candidates: CandidateConfig,
    /// Friction, transport loads, cloud and edge tolerances, and the search's limits.
    pub checks: CheckConfig,
    /// Whole-body IK and arm collision settings for the pre-grasp, approach and lift.
    pub reach: ReachConfig,
    /// Weights and caps of the score that ranks the plans.
    pub score: ScoreConfig,
    /// Scoring over pose samples from each target's uncertainty.
    pub robust: RobustConfig,
}

/// Robust quality (Dex-Net style): the best hand-checked candidates are scored by the share
/// of pose samples, drawn from the target's uncertainty, on which they still hold (approach
/// clear of the moved target, both contacts found, weight held within the friction cones);
/// the hand opens wider and the target's own observed points are told apart with a margin
/// that grow with the uncertainty. A target known exactly is planned as without it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobustConfig {
    /// Score over pose samples at all.
    pub enabled: bool,
    /// Pose samples per target, shared by all its candidates.
    pub samples: usize,
    /// Seed of the samples (mixed with the target's id): the same seed gives the same plan.
    pub seed: u64,
    /// Hand-checked candidates, best first, scored on the samples before verification.
    pub pool: usize,
    /// Score weight of the share of samples held.
    pub weight: f64,
    /// Extra clearance per finger, in the target surface's σ (translation plus rotation over
    /// the object's half diagonal); the opening stays within the hand's range.
    pub opening_sigmas: f64,
    /// Extra margin, in the same σ, within which observed points count as the target's.
    pub cloud_margin_sigmas: f64,
}

/// How densely grasp candidates are sampled around the paper's closing axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CandidateConfig {
    /// Approach directions per closing axis, spread evenly over the half circle across the
    /// closing axis that runs from one horizontal side over top-down to the other.
    pub approach_steps: usize,
    /// Closing directions across a continuous symmetry axis, spread over half a turn.
    pub roll_steps: usize,
    /// Grasp-centre offsets along the object's long axis (the direction across both the
    /// closing axis and the approach), as fractions of the half extent there.
    pub long_axis_offsets: Vec<f64>,
    /// Also grasp where the centre of mass lies along the long axis: a heavy, long object
    /// (the bleach bottle) held off its centre of mass twists out of the fingers.
    pub through_centre_of_mass: bool,
    /// Grasp-centre shifts back towards the hand from the box centre, metres: shallower
    /// grasps keep the fingertips off the table for flat objects.
    pub depth_offsets: Vec<f64>,
    /// Also try each hand pose turned half a turn about the approach (the fingers swapped),
    /// which changes the arm configuration, not the contacts.
    pub hand_flips: bool,
    /// Pre-grasp distance back along the approach, metres.
    pub standoff: f64,
    /// Lift height straight up from the grasp, metres.
    pub lift_height: f64,
    /// Free space on each side between a finger and the object when the hand arrives, metres.
    pub opening_clearance: f64,
    /// Closing axes read off the body's local cross-sections, tried after the whole-object
    /// tiers.
    pub local_sections: SectionConfig,
}

/// Closing axes across the local direction of a long object's body, at the grasp positions
/// along its long axis (`long_axis_offsets`, the centre of mass): a curved object's whole box
/// measures its arc, not its body, so every box axis can be too wide or have a finger under
/// the object. Tried only after all whole-object tiers fail, so the paper's rule stays first.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SectionConfig {
    /// Offer the section tiers at all.
    pub enabled: bool,
    /// Half-thickness of the slab of surface around each grasp position, as a fraction of the
    /// object's length: thick enough that its slices give the body's direction, thin enough
    /// that the body is straight within it (and about a finger pad wide).
    pub slab_half_width: f64,
    /// A section counts only where the object is at least this many times longer than the
    /// section's wider side: a squat object has no body direction to read.
    pub min_elongation: f64,
    /// Spacing of the surface points the sections are cut from, metres: each triangle is cut
    /// into a regular grid this fine, its cells weighted by area, so that neither a scan's
    /// uneven vertex density nor random sampling pulls the centroids and the tangent.
    pub sample_spacing: f64,
}

/// Tolerances of the checks and the physics of the contacts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CheckConfig {
    /// Coulomb friction coefficient between finger pads and objects.
    pub friction_mu: f64,
    /// Soft-finger torsional friction: the largest twisting moment per newton of normal
    /// force, metres (about μ times the contact patch radius).
    pub torsional_friction: f64,
    /// Required normal force × this factor must stay within the hand's force limit
    /// (covers pose error and the friction coefficient's uncertainty).
    pub grip_safety_factor: f64,
    /// The hand's accelerations while it lifts and carries the object, which the grasp must
    /// hold through besides the weight (a shake along and about ±x, ±y, ±z): linear, m/s².
    pub transport_linear_accel: f64,
    /// … and angular about the pad midpoint, rad/s². Both zero: the weight only.
    pub transport_angular_accel: f64,
    /// Estimated poses within this distance of resting on the table are moved along its
    /// normal onto it (the support prior; a depth error otherwise sinks the object into the
    /// top and every grasp seems to hit the table), metres; 0 turns it off.
    pub settle_on_table_within: f64,
    /// Estimated poses within this turn of resting on one of the model's faces are turned
    /// onto it first (a rotation error otherwise tilts a lying object into the table),
    /// degrees; 0 turns it off.
    pub settle_tilt_within_deg: f64,
    /// Radius of each observed point taken as an obstacle, metres.
    pub cloud_point_radius: f64,
    /// Observed points within this distance of the target's box belong to the target, metres.
    pub cloud_target_margin: f64,
    /// Observed points lower than this above the table top belong to the table, metres.
    pub cloud_table_margin: f64,
    /// Offsets of the probe rays around each contact that measure the margin to an edge,
    /// metres, increasing.
    pub edge_probe_offsets: Vec<f64>,
    /// A probe whose surface normal turns further than this from the contact's is off the
    /// face, radians.
    pub edge_normal_tolerance: f64,
    /// Each pad's touching rows must centre at least this far from the pad's end, metres: a
    /// pad touching with its rim lets the object roll out past it on the lift.
    pub min_pad_margin: f64,
    /// Each contact normal must lean from the closing axis less than the friction cone's
    /// half-angle (atan μ) by this much, degrees: the margin for pose error and for a μ lower
    /// than assumed.
    pub friction_cone_margin_deg: f64,
    /// Stop after this many verified plans per object.
    pub max_plans: usize,
    /// Candidates that pass the hand-only checks are verified by force closure and
    /// whole-body IK in score order, at most this many per object.
    pub max_verified: usize,
    /// The scene checks run lazily, best score bound first, this many candidates at a time
    /// (in parallel): more keeps more threads busy, fewer checks less than the ranking needs.
    pub scene_check_batch: usize,
}

/// Whole-body IK and arm collision checks (robot-model).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ReachConfig {
    /// Distance the body keeps from the environment along approach and lift, metres (the
    /// sweep adds half its sampling step on top).
    pub arm_clearance: f64,
    /// Largest movement of any body point between two checked samples of a motion, metres.
    pub sweep_step: f64,
    /// IK restarts from random seeds after the warm start.
    pub ik_max_restarts: usize,
    /// Seed of the IK's restarts.
    pub seed: u64,
    /// Joint values of the robot before planning (warm start; head and other joints the IK
    /// does not move keep them). Missing joints are 0.
    pub initial_joints: std::collections::BTreeMap<String, f64>,
}

/// Score = Σ weight × term, each term in [0, 1]; the caps set where a margin stops counting.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScoreConfig {
    /// Alignment of the contact normals with the closing axis.
    pub antipodality: f64,
    /// Distance from the contacts to the face edges, relative to `edge_margin_cap`.
    pub edge_margin: f64,
    /// Edge distance at which the edge-margin term reaches 1, metres (the default is the
    /// largest of `CheckConfig::edge_probe_offsets`).
    pub edge_margin_cap: f64,
    /// Clearance of the hand at the grasp to the table, other objects and points, relative
    /// to `collision_margin_cap`.
    pub collision_margin: f64,
    /// Hand clearance at which the collision-margin term reaches 1, metres; clearances are
    /// not measured beyond it.
    pub collision_margin_cap: f64,
    /// 1 − required grip force / the hand's limit.
    pub force_margin: f64,
    /// The pads' margin (see `CheckConfig::min_pad_margin`) relative to `pad_margin_cap`.
    pub pad_margin: f64,
    /// Pad margin at which the pad-margin term reaches 1, metres.
    pub pad_margin_cap: f64,
}

impl Default for CandidateConfig {
    fn default() -> Self {
        Self {
            approach_steps: 7,
            roll_steps: 12,
            long_axis_offsets: vec![0.0, -0.3, 0.3],
            through_centre_of_mass: true,
            depth_offsets: vec![0.0, 0.015, 0.03],
            hand_flips: true,
            standoff: 0.08,
            lift_height: 0.10,
            opening_clearance: 0.01,
            local_sections: SectionConfig::default(),
        }
    }
}

impl Default for SectionConfig {
    fn default() -> Self {
        Self {
            enabled: true,
            slab_half_width: 0.1,
            min_elongation: 2.0,
            sample_spacing: 0.002,
        }
    }
}

impl CheckConfig {
    /// The pads' friction the checks assume.
    pub fn friction(&self) -> Friction {
        Friction {
            mu: self.friction_mu,
            torsional: self.torsional_friction,
        }
    }
}

impl Default for CheckConfig {
    fn default() -> Self {
        Self {
            friction_mu: 0.5,
            torsional_friction: 0.005,
            grip_safety_factor: 1.2,
            transport_linear_accel: 5.0,
            transport_angular_accel: 10.0,
            settle_on_table_within: 0.03,
            settle_tilt_within_deg: 10.0,
            cloud_point_radius: 0.003,
            cloud_target_margin: 0.01,
            cloud_table_margin: 0.005,
            edge_probe_offsets: vec![0.002, 0.004, 0.008, 0.012, 0.016],
            edge_normal_tolerance: 0.35,
            min_pad_margin: 0.003,
            friction_cone_margin_deg: 8.0,
            max_plans: 1,
            max_verified: 24,
            scene_check_batch: 8,
        }
    }
}

impl Default for ReachConfig {
    fn default() -> Self {
        Self {
            arm_clearance: 0.0,
            sweep_step: 0.01,
            ik_max_restarts: 8,
            seed: 0,
            initial_joints: [
                ("arm_lift_joint", 0.0),
                ("arm_flex_joint", -0.5),
                ("wrist_flex_joint", -1.0),
            ]
            .into_iter()
            .map(|(k, v)| (k.to_owned(), v))
            .collect(),
        }
    }
}

impl Default for RobustConfig {
    fn default() -> Self {
        Self {
            enabled: true,
            samples: 12,
            seed: 7,
            pool: 8,
            weight: 2.0,
            opening_sigmas: 1.5,
            cloud_margin_sigmas: 2.0,
        }
    }
}

impl Default for ScoreConfig {
    fn default() -> Self {
        Self {
            antipodality: 1.0,
            edge_margin: 1.0,
            edge_margin_cap: 0.016,
            collision_margin: 1.0,
            collision_margin_cap: 0.03,
            force_margin: 0.5,
            pad_margin: 2.0,
            pad_margin_cap: 0.015,
        }
    }
}

impl Validate for PlannerConfig {
    /// Checks ranges the planner relies on.
    fn validate(&self) -> Result<(), FieldError> {
        let c = &self.candidates;
        let k = &self.checks;
        let s = &self.score;
        positive("candidates.approach_steps", c.approach_steps as f64)?;
        positive("candidates.roll_steps", c.roll_steps as f64)?;
        non_empty("candidates.long_axis_offsets", &c.long_axis_offsets)?;
        non_empty("candidates.depth_offsets", &c.depth_offsets)?;
        if let Some(f) = c
            .long_axis_offsets
            .iter()
            .find(|f| !(-1.0..=1.0).contains(*f))
        {
            return Err(FieldError::new(
                "candidates.long_axis_offsets",
                format!("{f} is outside [-1, 1]"),
            ));
        }
        all_finite("candidates.depth_offsets", &c.depth_offsets)?;
        in_range("candidates.standoff", c.standoff, 0.0, MAX_HAND_TRAVEL)?;
        in_range(
            "candidates.lift_height",
            c.lift_height,
            0.0,
            MAX_HAND_TRAVEL,
        )?;
        non_negative("candidates.opening_clearance", c.opening_clearance)?;
        let l = &c.local_sections;
        if !(l.slab_half_width > 0.0 && l.slab_half_width <= 0.5) {
            return Err(FieldError::new(
                "candidates.local_sections.slab_half_width",
                format!("{} is outside (0, 0.5]", l.slab_half_width),
            ));
        }
        positive("candidates.local_sections.min_elongation", l.min_elongation)?;
        positive("candidates.local_sections.sample_spacing", l.sample_spacing)?;
        non_negative("checks.friction_mu", k.friction_mu)?;
        non_negative("checks.torsional_friction", k.torsional_friction)?;
        positive("checks.grip_safety_factor", k.grip_safety_factor)?;
        non_negative("checks.transport_linear_accel", k.transport_linear_accel)?;
        non_negative("checks.transport_angular_accel", k.transport_angular_accel)?;
        non_negative("checks.settle_on_table_within", k.settle_on_table_within)?;
        in_range(
            "checks.settle_tilt_within_deg",
            k.settle_tilt_within_deg,
            0.0,
            90.0,
        )?;
        non_negative("checks.cloud_point_radius", k.cloud_point_radius)?;
        non_negative("checks.cloud_target_margin", k.cloud_target_margin)?;
        non_negative("checks.cloud_table_margin", k.cloud_table_margin)?;
        non_empty("checks.edge_probe_offsets", &k.edge_probe_offsets)?;
        all_finite("checks.edge_probe_offsets", &k.edge_probe_offsets)?;
        if k.edge_probe_offsets.windows(2).any(|w| w[1] <= w[0]) || k.edge_probe_offsets[0] <= 0.0 {
            return Err(FieldError::new(
                "checks.edge_probe_offsets",
                "must be positive and increasing",
            ));
        }
        positive("checks.edge_normal_tolerance", k.edge_normal_tolerance)?;
        non_negative("checks.min_pad_margin", k.min_pad_margin)?;
        non_negative(
            "checks.friction_cone_margin_deg",
            k.friction_cone_margin_deg,
        )?;
        positive("checks.max_plans", k.max_plans as f64)?;
        positive("checks.max_verified", k.max_verified as f64)?;
        positive("checks.scene_check_batch", k.scene_check_batch as f64)?;
        non_negative("reach.arm_clearance", self.reach.arm_clearance)?;
        positive("reach.sweep_step", self.reach.sweep_step)?;
        if let Some((joint, v)) = self
            .reach
            .initial_joints
            .iter()
            .find(|(_, v)| !v.is_finite())
        {
            return Err(FieldError::new(
                format!("reach.initial_joints.{joint}"),
                format!("{v} is not finite"),
            ));
        }
        for (field, w) in [
            ("score.antipodality", s.antipodality),
            ("score.edge_margin", s.edge_margin),
            ("score.collision_margin", s.collision_margin),
            ("score.force_margin", s.force_margin),
            ("score.pad_margin", s.pad_margin),
        ] {
            non_negative(field, w)?;
        }
        positive("score.edge_margin_cap", s.edge_margin_cap)?;
        positive("score.pad_margin_cap", s.pad_margin_cap)?;
        let r = &self.robust;
        positive("robust.samples", r.samples as f64)?;
        positive("robust.pool", r.pool as f64)?;
        non_negative("robust.weight", r.weight)?;
        non_negative("robust.opening_sigmas", r.opening_sigmas)?;
        non_negative("robust.cloud_margin_sigmas", r.cloud_margin_sigmas)?;
        positive("score.collision_margin_cap", s.collision_margin_cap)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use densegrasp_core::config::{load_yaml, parse_yaml, to_yaml};
    use std::path::Path;

    #[test]
    fn yaml_round_trip_keeps_every_field() {
        let mut config = PlannerConfig::default();
        config.checks.friction_mu = 0.35;
        config.candidates.long_axis_offsets = vec![-0.5, 0.5];
        let back: PlannerConfig = parse_yaml(&to_yaml(&config).unwrap()).unwrap();
        assert_eq!(back, config);
    }

    #[test]
    fn shipped_config_loads_and_matches_defaults() {
        let path = Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../configs/planner.yaml"
        ));
        assert_eq!(
            load_yaml::<PlannerConfig>(path).unwrap(),
            PlannerConfig::default()
        );
    }

    #[test]
    fn bad_values_name_the_field() {
        let dir = std::env::temp_dir().join(format!("grasp-config-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("planner.yaml");
        std::fs::write(&path, "checks:\n  friction_mu: -0.2\n").unwrap();
        let err = load_yaml::<PlannerConfig>(&path).unwrap_err().to_string();
        assert!(
            err.contains("checks.friction_mu") && err.contains("planner.yaml"),
            "{err}"
        );
        std::fs::write(
            &path,
            "candidates:\n  local_sections:\n    slab_half_width: 0.7\n",
        )
        .unwrap();
        let err = load_yaml::<PlannerConfig>(&path).unwrap_err().to_string();
        assert!(
            err.contains("candidates.local_sections.slab_half_width"),
            "{err}"
        );
        std::fs::write(&path, "checks:\n  frictoin_mu: 0.2\n").unwrap();
        let err = load_yaml::<PlannerConfig>(&path).unwrap_err().to_string();
        assert!(err.contains("frictoin_mu"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
