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
    PreGrasp,
    Approach,
    Grasp,
    Lift,
}

/// Why a candidate was dropped.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum RejectReason {
    /// The object is wider along this closing axis (plus the clearance) than the hand opens.
    TooWide { extent: f64, max_opening: f64 },
    /// Palm or a finger meets an obstacle.
    HandCollision { stage: Stage, with: ObstacleKind },
    /// A finger's ray along the closing axis finds no surface of the object.
    NoContact,
    /// The contacts close narrower than the hand can.
    BelowMinOpening { width: f64, min_opening: f64 },
    /// No forces inside the friction cones hold the object's weight.
    NoForceClosure,
    /// Holding the weight needs more normal force than the hand has (safety factor applied).
    ForceLimit { required: f64, limit: f64 },
    /// The cone solver failed (numerics), so closure is unproven.
    ClosureSolver(String),
    /// Whole-body IK found no configuration for this stage's hand pose.
    Unreachable { stage: Stage, reason: String },
    /// The arm or body collides at this stage.
    ArmCollision { stage: Stage, detail: String },
}

impl RejectReason {
    /// A short name of the kind of failure, for summaries.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::TooWide { .. } => "too wide for the gripper",
            Self::HandCollision { .. } => "hand collision",
            Self::NoContact => "no contact",
            Self::BelowMinOpening { .. } => "below the minimum opening",
            Self::NoForceClosure => "no force closure",
            Self::ForceLimit { .. } => "grip force limit",
            Self::ClosureSolver(_) => "closure solver failure",
            Self::Unreachable { .. } => "unreachable",
            Self::ArmCollision { .. } => "arm collision",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Rejection {
    pub candidate: Candidate,
    pub reason: RejectReason,
}

/// The score's terms, each in [0, 1], and their weighted sum.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ScoreTerms {
    pub antipodality: f64,
    pub edge_margin: f64,
    pub collision_margin: f64,
    pub force_margin: f64,
    pub total: f64,
}

/// A whole-body configuration and the base pose it puts the robot at (world frame).
#[derive(Clone, Debug, PartialEq)]
pub struct BodyPose {
    pub joints: JointConfig,
    pub base_in_world: Isometry3<f64>,
}

/// A checked grasp. Hand poses are `hand_palm_link` in the robot's base frame.
#[derive(Clone, Debug, PartialEq)]
pub struct GraspPlan {
    pub obj_id: u32,
    pub candidate: Candidate,
    pub pre_grasp: Isometry3<f64>,
    pub grasp: Isometry3<f64>,
    pub lift: Isometry3<f64>,
    /// Pad distance when the hand arrives, metres.
    pub opening: f64,
    /// Pad distance once closed on the object, metres.
    pub closed_width: f64,
    pub contacts: [Contact; 2],
    /// Smallest normal force per finger that holds the weight, newtons.
    pub required_force: f64,
    pub score: ScoreTerms,
    /// Whole-body configurations at pre-grasp, grasp and lift.
    pub bodies: [BodyPose; 3],
}

/// The planner's answer for one object.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanReport {
    pub obj_id: u32,
    /// Best first.
    pub plans: Vec<GraspPlan>,
    pub rejected: Vec<Rejection>,
    /// Candidates that passed the hand checks but are not among the plans: not verified once
    /// enough plans were found, or verified alongside the last plan, beyond the limit.
    pub not_examined: usize,
    /// Candidates whose scene checks never ran: enough plans were found among candidates
    /// that bound them in score.
    pub not_checked: usize,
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
