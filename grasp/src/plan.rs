//! What the planner returns: ranked plans, and a reason for every rejected candidate.

use nalgebra::Isometry3;
use robot_model::JointConfig;
use serde::Serialize;

use crate::candidates::Candidate;
use crate::force_closure::Contact;
use crate::obstacles::ObstacleKind;

/// The moments of a grasp a check is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Stage {
    /// The hand at the pre-grasp pose, `standoff` back along the approach from the grasp.
    PreGrasp,
    /// The straight move from the pre-grasp to the grasp, fingers open.
    Approach,
    /// The hand at the grasp pose, fingers around the object.
    Grasp,
    /// The straight lift of `lift_height` up from the grasp, the object held.
    Lift,
}

/// Why a candidate was dropped.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum RejectReason {
    /// The object is wider along this closing axis (plus the clearance) than the hand opens.
    TooWide {
        /// The object's width along the closing axis, metres.
        extent: f64,
        /// The hand's widest opening, metres.
        max_opening: f64,
    },
    /// Palm or a finger meets an obstacle.
    HandCollision {
        /// The stage at which the palm or a finger meets it.
        stage: Stage,
        /// The obstacle met first.
        with: ObstacleKind,
    },
    /// A finger's pads, closing along the closing axis, find no surface of the object.
    NoContact,
    /// A pad touches with its rim only: the middle of its touching rows lies closer to the
    /// pad's end than the configured minimum.
    PadRim {
        /// The smaller pad margin of the two fingers, metres.
        pad_margin: f64,
        /// `checks.min_pad_margin`, metres.
        min: f64,
    },
    /// A contact normal leans further from the closing axis than the friction cone less the
    /// configured margin allows: the squeeze would push the object along the pads.
    OutsideFrictionCone {
        /// The worst lean, degrees.
        lean_deg: f64,
        /// atan(μ) less `checks.friction_cone_margin_deg`, degrees.
        limit_deg: f64,
    },
    /// The contacts close narrower than the hand can.
    BelowMinOpening {
        /// Distance between the contacts along the closing axis, metres.
        width: f64,
        /// The narrowest the fingertips close, metres.
        min_opening: f64,
    },
    /// No forces inside the friction cones hold the object's weight.
    NoForceClosure,
    /// Holding the weight needs more normal force than the hand has (safety factor applied).
    ForceLimit {
        /// The largest normal force over the load cases times the grip safety factor,
        /// newtons.
        required: f64,
        /// The hand's maximum grip force, newtons.
        limit: f64,
    },
    /// The cone solver failed (numerics), so closure is unproven.
    ClosureSolver(String),
    /// Whole-body IK found no configuration for this stage's hand pose.
    Unreachable {
        /// The stage whose hand pose, or a sample of whose motion, IK could not reach.
        stage: Stage,
        /// The IK's or the sweep's failure, in words.
        reason: String,
    },
    /// The arm or body collides at this stage.
    ArmCollision {
        /// The stage at which the body collides.
        stage: Stage,
        /// The contacts found (robot link and what it touches), or the checker's error.
        detail: String,
    },
}

impl RejectReason {
    /// A short name of the kind of failure, for summaries.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::TooWide { .. } => "too wide for the gripper",
            Self::HandCollision { .. } => "hand collision",
            Self::NoContact => "no contact",
            Self::PadRim { .. } => "pad rim contact",
            Self::OutsideFrictionCone { .. } => "outside the friction cone",
            Self::BelowMinOpening { .. } => "below the minimum opening",
            Self::NoForceClosure => "no force closure",
            Self::ForceLimit { .. } => "grip force limit",
            Self::ClosureSolver(_) => "closure solver failure",
            Self::Unreachable { .. } => "unreachable",
            Self::ArmCollision { .. } => "arm collision",
        }
    }
}

/// A candidate the planner dropped, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Rejection {
    /// The candidate as generated (world frame).
    pub candidate: Candidate,
    /// The first check it failed.
    pub reason: RejectReason,
}

/// The score's terms, each in [0, 1], and their weighted sum.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ScoreTerms {
    /// Alignment of the contact normals with the closing axis: the cosine of the worse
    /// contact's angle, clamped to [0, 1].
    pub antipodality: f64,
    /// The contacts' distance to the face edges over `ScoreConfig::edge_margin_cap`, at most 1.
    pub edge_margin: f64,
    /// The open hand's clearance at the grasp to the table, other objects and observed points,
    /// over `ScoreConfig::collision_margin_cap`.
    pub collision_margin: f64,
    /// 1 − the required grip force (safety factor applied) / the hand's limit.
    pub force_margin: f64,
    /// The pads' margin over `ScoreConfig::pad_margin_cap`, at most 1.
    pub pad_margin: f64,
    /// The share of the target's pose samples on which the grasp holds (1 for an exact pose
    /// or with robust scoring off), weighted by `RobustConfig::weight`.
    pub robustness: f64,
    /// Σ weight × term with the weights of `ScoreConfig` (and `RobustConfig::weight`): plans
    /// rank by it, highest first.
    pub total: f64,
}

/// A whole-body configuration and the base pose it puts the robot at (world frame).
#[derive(Clone, Debug, PartialEq)]
pub struct BodyPose {
    /// Joint values of the whole robot: the IK's base and arm joints, the hand motor (open
    /// at the pre-grasp, closed at grasp and lift), the others from
    /// `ReachConfig::initial_joints`.
    pub joints: JointConfig,
    /// world_from_base of the moved base: the scene's
    /// [`robot_base`](crate::PlanningScene::robot_base) composed with the planar base
    /// joints' x, y and yaw.
    pub base_in_world: Isometry3<f64>,
}

/// A checked grasp. Hand poses are `hand_palm_link` in the robot's base frame.
#[derive(Clone, Debug, PartialEq)]
pub struct GraspPlan {
    /// BOP id of the object grasped.
    pub obj_id: u32,
    /// The candidate the plan was made from (world frame).
    pub candidate: Candidate,
    /// base_from_palm before the approach: the grasp pose moved `standoff` back along the
    /// approach.
    pub pre_grasp: Isometry3<f64>,
    /// base_from_palm at the grasp, the pads' midpoint on the candidate's centre.
    pub grasp: Isometry3<f64>,
    /// base_from_palm after the lift: the grasp pose raised `lift_height` along world z.
    pub lift: Isometry3<f64>,
    /// Pad distance when the hand arrives, metres.
    pub opening: f64,
    /// Pad distance once closed on the object, metres.
    pub closed_width: f64,
    /// Where the fingers touch the object, the first finger's first, world frame.
    pub contacts: [Contact; 2],
    /// Smallest normal force per finger that holds the weight, newtons.
    pub required_force: f64,
    /// The ranking score and its terms.
    pub score: ScoreTerms,
    /// Whole-body configurations at pre-grasp, grasp and lift.
    pub bodies: [BodyPose; 3],
}

/// The planner's answer for one object.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanReport {
    /// BOP id of the target object.
    pub obj_id: u32,
    /// Best first.
    pub plans: Vec<GraspPlan>,
    /// Every candidate dropped, with the first check it failed, in the order checked.
    pub rejected: Vec<Rejection>,
    /// Candidates that passed the hand checks but are not among the plans: not verified once
    /// enough plans were found, or verified alongside the last plan, beyond the limit.
    pub not_examined: usize,
    /// Candidates whose scene checks never ran: enough plans were found among candidates
    /// that bound them in score.
    pub not_checked: usize,
    /// The other objects left out of the obstacles, BOP ids: their estimates sink them into
    /// the table deeper than the support prior moves an estimate (`support::depth_in_table`).
    pub inside_table: Vec<u32>,
    /// The other objects left out of the obstacles, BOP ids: their estimates lie deep inside
    /// the target's (`overlap::share_deep_inside`).
    pub inside_target: Vec<u32>,
    /// Time spent in the planner's stages.
    pub timing: PlanTiming,
}

/// Wall time of the planner's stages for one object, seconds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PlanTiming {
    /// Candidate generation and the hand-only checks (collisions, contacts, clearance).
    pub hand_checks: f64,
    /// Force closure and whole-body reach of the best candidates.
    pub verification: f64,
}

impl PlanReport {
    /// All candidates generated for the object: the plans, the rejected, the not examined
    /// and the not checked.
    pub fn candidates(&self) -> usize {
        self.plans.len() + self.rejected.len() + self.not_examined + self.not_checked
    }

    /// The most frequent reason of rejection, as the answer to "why no plan?".
    pub fn main_failure(&self) -> Option<&RejectReason> {
        let (kind, _) = *self.rejection_counts().first()?;
        self.rejected
            .iter()
            .map(|r| &r.reason)
            .find(|r| r.kind() == kind)
    }

    /// How many candidates each kind of reason rejected, most frequent first.
    pub fn rejection_counts(&self) -> Vec<(&'static str, usize)> {
        let mut counts: Vec<(&'static str, usize)> = Vec::new();
        for r in &self.rejected {
            match counts.iter_mut().find(|(k, _)| *k == r.reason.kind()) {
                Some(entry) => entry.1 += 1,
                None => counts.push((r.reason.kind(), 1)),
            }
        }
        // Stable: equally frequent kinds keep the order they first appeared in.
        counts.sort_by_key(|&(_, n)| std::cmp::Reverse(n));
        counts
    }
}
