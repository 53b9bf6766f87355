//! The grasp-success judge: executes a plan against the TRUE world and says whether physics
//! would let it succeed, with one failure reason when not.
//!
//! Checks in execution order, each against the true object poses: the open hand (palm and
//! fingers) swept from pre-grasp to grasp and the arm along the planned joint path meet
//! nothing; finger rays along the closing axis touch the true target surface before the hand
//! closes fully; the real contacts hold the weight within the friction cones and the hand's
//! force limit; they also hold it through a shake (translational accelerations along ±x, ±y,
//! ±z and rotational ones about the same axes through the pad midpoint, like ACRONYM's);
//! the lifted object and hand meet no other object and the arm nothing on the way up.

use densegrasp_core::config::{non_negative, positive, Validate};
use densegrasp_core::FieldError;
use grasp::{
    find_contacts, required_grip_force, shake_loads, Candidate, Contact, ContactPair, Friction,
    GraspPlan, HandModel, HeldBody, Load,
};
use nalgebra::{Isometry3, Point3, Translation3, Unit, Vector3};
use parry3d_f64::query::intersection_test;
use parry3d_f64::shape::Shape;
use robot_model::{Gripper, RobotModel};
use serde::{Deserialize, Serialize};

use super::arm_path::{ArmPath, Hit};
use super::report::FailureReason;
use super::true_world::{TrueBody, TrueWorld};
use crate::physics::PhysicsConfig;

/// Which judge decides an attempt (YAML `judge.kind`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JudgeKind {
    /// The rigid-body simulation (`crate::physics`).
    Physics,
    /// The contact and load model of this module.
    #[default]
    Analytic,
    /// Both: physics decides, the analytic verdict is recorded beside it.
    Both,
}

impl JudgeKind {
    /// The config word: `physics`, `analytic` or `both`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Physics => "physics",
            Self::Analytic => "analytic",
            Self::Both => "both",
        }
    }

    /// Whether the physics judge runs.
    pub fn runs_physics(self) -> bool {
        self != Self::Analytic
    }
}

/// The physics the judge assumes (YAML `judge`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JudgeConfig {
    /// Which judge decides (`physics`, `analytic`, `both`); `analytic` when absent.
    #[serde(default)]
    pub kind: JudgeKind,
    /// Coulomb friction between finger pads and objects.
    pub friction_mu: f64,
    /// Soft-finger torsional friction, metres (moment per newton of normal force).
    pub torsional_friction: f64,
    /// Largest squeezing force per finger, newtons.
    pub max_grip_force: f64,
    /// Shake: translational acceleration of the hand, m/s².
    pub shake_linear_accel: f64,
    /// Shake: rotational acceleration about the pad midpoint, rad/s².
    pub shake_angular_accel: f64,
    /// Largest step between two checked poses of a swept motion, metres.
    pub sweep_step: f64,
    /// Probe offsets and normal tolerance of the finger contact search (as the planner's).
    pub edge_probe_offsets: Vec<f64>,
    /// A probe whose surface normal turns further than this from the contact's is off the
    /// face, radians.
    pub edge_normal_tolerance: f64,
    /// The physics judge's solver, motions, decomposition and tolerances; its defaults when
    /// absent.
    #[serde(default)]
    pub physics: PhysicsConfig,
}

impl Default for JudgeConfig {
    fn default() -> Self {
        Self {
            kind: JudgeKind::default(),
            physics: PhysicsConfig::default(),
            friction_mu: 0.5,
            torsional_friction: 0.005,
            max_grip_force: robot_model::Gripper::MAX_GRIP_FORCE,
            shake_linear_accel: 5.0,
            shake_angular_accel: 10.0,
            sweep_step: 0.005,
            edge_probe_offsets: vec![0.002, 0.004],
            edge_normal_tolerance: 0.35,
        }
    }
}

impl Validate for JudgeConfig {
    fn validate(&self) -> Result<(), FieldError> {
        for (field, v) in [
            ("friction_mu", self.friction_mu),
            ("torsional_friction", self.torsional_friction),
            ("shake_linear_accel", self.shake_linear_accel),
            ("shake_angular_accel", self.shake_angular_accel),
        ] {
            non_negative(field, v)?;
        }
        positive("max_grip_force", self.max_grip_force)?;
        positive("sweep_step", self.sweep_step)?;
        positive("edge_normal_tolerance", self.edge_normal_tolerance)?;
        if self.edge_probe_offsets.is_empty()
            || self.edge_probe_offsets[0] <= 0.0
            || self.edge_probe_offsets.windows(2).any(|w| w[1] <= w[0])
        {
            return Err(FieldError::new(
                "edge_probe_offsets",
                "must be positive and increasing",
            ));
        }
        self.physics.validate().map_err(|e| e.within("physics"))
    }
}

/// What happened when the plan was executed.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// `None` on success.
    pub failure: Option<(FailureReason, String)>,
    /// The real finger contacts, when both fingers touched.
    pub contacts: Option<[Contact; 2]>,
    /// Largest normal force the hold and the shake needed, newtons.
    pub required_force: Option<f64>,
    /// What the views show of where it failed.
    pub evidence: Evidence,
}

/// Where an execution went wrong, as far as a judge saw it (empty on success but for the
/// closed width).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Evidence {
    /// The robot links that touched something, by name (the hand's links when the swept
    /// hand did).
    pub colliding_links: Vec<String>,
    /// How far along the failing motion (approach or lift) it stopped: 0 at the motion's
    /// start, 1 at its end.
    pub stopped_at: Option<f64>,
    /// The pads' distance once the fingers closed, metres.
    pub closed_width: Option<f64>,
}

impl Evidence {
    /// The links of a hit, and where on its motion it happened.
    pub(super) fn of_hit(hit: &Hit) -> Self {
        Self {
            colliding_links: hit.links.clone(),
            stopped_at: Some(hit.at),
            closed_width: None,
        }
    }
}

/// A failed stage of an execution, with what was known of the grip by then.
struct Failed {
    reason: FailureReason,
    detail: String,
    contacts: Option<[Contact; 2]>,
    required_force: Option<f64>,
    evidence: Evidence,
}

impl Failed {
    fn new(reason: FailureReason, detail: String) -> Self {
        Self {
            reason,
            detail,
            contacts: None,
            required_force: None,
            evidence: Evidence::default(),
        }
    }
}

/// Executes grasp plans against the true world: the HSR-B's collision model, its hand and
/// the physics of a [`JudgeConfig`].
pub struct Judge<'m> {
    config: JudgeConfig,
    hand: &'m HandModel<'m>,
    arm: ArmPath<'m>,
}

impl<'m> Judge<'m> {
    /// A judge for `robot` (its HSR-B collision model) and `hand`, with `config`'s physics;
    /// `config` is not checked here.
    pub fn new(config: JudgeConfig, robot: &'m RobotModel, hand: &'m HandModel<'m>) -> Self {
        Self {
            arm: ArmPath::new(robot, config.sweep_step),
            config,
            hand,
        }
    }

    /// Executes `plan` on object `target` of `world` (index into `world.objects`).
    pub fn judge(&self, plan: &GraspPlan, world: &TrueWorld, target: usize) -> Verdict {
        match self.execute(plan, world, target) {
            Ok((pair, required)) => Verdict {
                failure: None,
                contacts: Some(pair.contacts),
                required_force: Some(required),
                evidence: Evidence {
                    closed_width: Some(pair.width),
                    ..Evidence::default()
                },
            },
            Err(f) => Verdict {
                failure: Some((f.reason, f.detail)),
                contacts: f.contacts,
                required_force: f.required_force,
                evidence: f.evidence,
            },
        }
    }

    /// The stages of one execution in order: approach, closing, hold and shake, lift. Success
    /// gives the finger contacts and the largest force they needed.
    fn execute(
        &self,
        plan: &GraspPlan,
        world: &TrueWorld,
        target: usize,
    ) -> Result<(ContactPair, f64), Box<Failed>> {
        let base = world.robot_base;
        let [pre, grasp, lift] = [plan.pre_grasp, plan.grasp, plan.lift].map(|p| base * p);
        let open = self.hand.place(plan.opening, &pre);
        let stopped = |reason, detail, evidence| Failed {
            evidence,
            ..Failed::new(reason, detail)
        };
        if let Some(hit) = self.sweep_hand(&open, &pre, &grasp, world, None) {
            return Err(Box::new(stopped(
                FailureReason::CollisionOnApproach,
                format!("hand meets {}", hit.what),
                Evidence::of_hit(&hit),
            )));
        }
        if let Some(hit) = self.arm.approach(plan, world, target) {
            return Err(Box::new(stopped(
                FailureReason::CollisionOnApproach,
                format!("arm meets {}", hit.what),
                Evidence::of_hit(&hit),
            )));
        }
        let body = &world.objects[target];
        let candidate = executed_candidate(self.hand, &grasp, plan.candidate);
        let pads = self
            .hand
            .place_pads(plan.opening, plan.closed_width, &grasp);
        let pair = self.close_fingers(body, &candidate, &pads, plan.opening)?;
        let required = self
            .hold_and_shake(&pair.contacts, body, &candidate.centre)
            .map_err(|mut f| {
                f.evidence.closed_width = Some(pair.width);
                f
            })?;
        let lifted = |detail, hit: &Hit| Failed {
            contacts: Some(pair.contacts),
            required_force: Some(required),
            evidence: Evidence {
                closed_width: Some(pair.width),
                ..Evidence::of_hit(hit)
            },
            ..Failed::new(FailureReason::CollisionOnLift, detail)
        };
        let closed = self.hand.place(pair.width, &grasp);
        if let Some(hit) = self.sweep_hand(&closed, &grasp, &lift, world, Some(target)) {
            let detail = format!("lifted object or hand meets {}", hit.what);
            return Err(Box::new(lifted(detail, &hit)));
        }
        if let Some(hit) = self.arm.lift(plan, world, target) {
            return Err(Box::new(lifted(format!("arm meets {}", hit.what), &hit)));
        }
        Ok((pair, required))
    }

    /// Where the fingers, closing from `opening`, touch the true object: both must land on
    /// its surface at a width the hand can close to.
    fn close_fingers(
        &self,
        body: &TrueBody,
        candidate: &Candidate,
        pads: &[Vec<grasp::HandPart>; 2],
        opening: f64,
    ) -> Result<ContactPair, Box<Failed>> {
        let (min_opening, _) = self.hand.opening_range();
        let pair = find_contacts(
            body.prepared.trimesh(),
            &body.pose,
            candidate,
            pads,
            opening,
            &self.config.edge_probe_offsets,
            self.config.edge_normal_tolerance,
        );
        match pair {
            Some(p) if p.width >= min_opening => Ok(p),
            Some(p) => Err(Box::new(Failed {
                evidence: Evidence {
                    closed_width: Some(p.width),
                    ..Evidence::default()
                },
                ..Failed::new(
                    FailureReason::MissedContact,
                    format!(
                        "fingers close to {:.1} mm, below the hand's minimum",
                        1e3 * p.width
                    ),
                )
            })),
            None => Err(Box::new(Failed::new(
                FailureReason::MissedContact,
                "a finger touches no surface of the target".into(),
            ))),
        }
    }

    /// The grip force holding the object still and through the shake, within the hand's
    /// limit: the larger of the two, newtons per finger.
    fn hold_and_shake(
        &self,
        contacts: &[Contact; 2],
        body: &TrueBody,
        pivot: &Point3<f64>,
    ) -> Result<f64, Box<Failed>> {
        let failed = |reason, detail, force| Failed {
            contacts: Some(*contacts),
            required_force: force,
            ..Failed::new(reason, detail)
        };
        let limit = self.config.max_grip_force;
        let hold = match self.required_force(contacts, body, pivot, &[Load::Still]) {
            Ok(f) if f <= limit => f,
            Ok(f) => {
                return Err(Box::new(failed(
                    FailureReason::SlippedOnLift,
                    format!("holding the weight needs {f:.1} N per finger"),
                    Some(f),
                )))
            }
            Err(e) => return Err(Box::new(failed(FailureReason::SlippedOnLift, e, None))),
        };
        let shake = shake_loads(
            self.config.shake_linear_accel,
            self.config.shake_angular_accel,
        );
        match self.required_force(contacts, body, pivot, &shake) {
            Ok(f) if f <= limit => Ok(f.max(hold)),
            Ok(f) => Err(Box::new(failed(
                FailureReason::DroppedInShake,
                format!("the shake needs {f:.1} N per finger"),
                Some(f),
            ))),
            Err(e) => Err(Box::new(failed(
                FailureReason::DroppedInShake,
                e,
                Some(hold),
            ))),
        }
    }

    /// The hand parts (placed at `from`) moved rigidly to `to`, checked in steps against the
    /// table and the true objects. With `carrying`, that object moves with the hand and the
    /// table is not checked (the object leaves it).
    fn sweep_hand(
        &self,
        parts: &[grasp::HandPart],
        from: &Isometry3<f64>,
        to: &Isometry3<f64>,
        world: &TrueWorld,
        carrying: Option<usize>,
    ) -> Option<Hit> {
        let shift = to.translation.vector - from.translation.vector;
        let steps = (shift.norm() / self.config.sweep_step).ceil().max(1.0) as usize;
        let (table_box, table_pose) = world.table.cuboid();
        let hand_links = hand_link_names(self.hand.gripper());
        for k in 0..=steps {
            let at = k as f64 / steps as f64;
            let t = Translation3::from(shift * at);
            let moved = |pose: &Isometry3<f64>| t * pose;
            let hit = |what: String| {
                Some(Hit {
                    what,
                    links: hand_links.clone(),
                    at,
                })
            };
            for (shape, pose) in parts {
                let pose = moved(pose);
                if carrying.is_none() && touches(&pose, shape.as_ref(), &table_pose, &table_box) {
                    return hit("the table".into());
                }
                for (i, o) in world.objects.iter().enumerate() {
                    if Some(i) != carrying
                        && touches(&pose, shape.as_ref(), &o.pose, o.prepared.shape.as_ref())
                    {
                        return hit(o.model().name.clone());
                    }
                }
            }
            if let Some(c) = carrying {
                let held = moved(&world.objects[c].pose);
                for (i, o) in world.objects.iter().enumerate() {
                    if i != c && touches(&held, world.objects[c].hull, &o.pose, o.hull) {
                        return hit(o.model().name.clone());
                    }
                }
            }
        }
        None
    }

    /// The largest per-finger normal force over `loads`, or why the contacts cannot hold one.
    fn required_force(
        &self,
        contacts: &[Contact; 2],
        body: &TrueBody,
        pivot: &Point3<f64>,
        loads: &[Load],
    ) -> Result<f64, String> {
        let held = HeldBody::of(body.prepared, &body.pose);
        let friction = Friction {
            mu: self.config.friction_mu,
            torsional: self.config.torsional_friction,
        };
        required_grip_force(contacts, &held, pivot, loads, friction)
            .map_err(|(load, e)| format!("{load:?}: {e}"))
    }
}

/// The names of the hand's links, as the evidence of a hand collision lists them.
pub(super) fn hand_link_names(gripper: &Gripper) -> Vec<String> {
    gripper
        .link_names()
        .into_iter()
        .map(str::to_owned)
        .collect()
}

/// The grasp the executed palm pose realises: the planner's grasp frame recovered from the palm.
fn executed_candidate(hand: &HandModel, palm: &Isometry3<f64>, planned: Candidate) -> Candidate {
    let frame = palm * hand.palm_in_grasp_frame(planned.extent).inverse();
    Candidate {
        closing: Unit::new_normalize(frame.rotation * Vector3::x()),
        approach: Unit::new_normalize(frame.rotation * Vector3::z()),
        centre: Point3::from(frame.translation.vector),
        ..planned
    }
}

fn touches(p1: &Isometry3<f64>, s1: &dyn Shape, p2: &Isometry3<f64>, s2: &dyn Shape) -> bool {
    // An unsupported shape pair counts as touching: never judge a grasp free unchecked.
    intersection_test(p1, s1, p2, s2).unwrap_or(true)
}
