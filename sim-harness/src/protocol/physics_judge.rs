//! The physics judge of a protocol attempt: the arm's paths checked against the true world,
//! the hand's motion simulated with every object on the table ([`crate::physics`]).

use std::collections::BTreeMap;
use std::sync::Arc;

use densegrasp_core::{DataError, ObjectModel, Table};
use grasp::GraspPlan;
use nalgebra::Isometry3;
use robot_model::{Gripper, RobotModel};

use super::arm_path::ArmPath;
use super::judge::{hand_link_names, Evidence, JudgeConfig, Verdict};
use super::report::FailureReason;
use super::true_world::TrueWorld;
use crate::physics::{
    settle, ConvexPieces, GraspTrial, ObjectBody, PalmPath, PieceCache, TrialMotion,
};

/// Executes grasp plans in the physics world.
pub struct PhysicsJudge<'m> {
    config: JudgeConfig,
    gripper: &'m Gripper,
    arm: ArmPath<'m>,
    /// Each catalog object's convex pieces, by BOP id.
    pieces: BTreeMap<u32, Arc<ConvexPieces>>,
    masses: BTreeMap<u32, (String, f64)>,
}

/// A physics verdict and where it left the objects.
pub struct PhysicsVerdict {
    /// The verdict.
    pub verdict: Verdict,
    /// Every object's pose (`TrueWorld::objects` order) when the simulation stopped.
    pub poses_after: Vec<Isometry3<f64>>,
    /// The simulated motion; none when the arm's path failed before the hand moved.
    pub motion: Option<TrialMotion>,
}

impl<'m> PhysicsJudge<'m> {
    /// A judge for `robot` and its `gripper` with `config`'s physics; the objects of `models`
    /// are decomposed now (or read from the configured cache).
    pub fn new(
        config: JudgeConfig,
        robot: &'m RobotModel,
        gripper: &'m Gripper,
        models: &[ObjectModel],
    ) -> Result<Self, DataError> {
        let cache = PieceCache::new(&config.physics);
        let mut pieces = BTreeMap::new();
        let mut masses = BTreeMap::new();
        for m in models {
            pieces.insert(m.id, cache.pieces(&m.mesh, &m.name)?);
            masses.insert(m.id, (m.name.clone(), m.mass));
        }
        Ok(Self {
            arm: ArmPath::new(robot, config.sweep_step),
            config,
            gripper,
            pieces,
            masses,
        })
    }

    /// Executes `plan` on object `target` of `world` (index into `world.objects`).
    pub fn judge(&self, plan: &GraspPlan, world: &TrueWorld, target: usize) -> PhysicsVerdict {
        let unmoved = || world.objects.iter().map(|o| o.pose).collect();
        let failed = |reason, detail, evidence| PhysicsVerdict {
            verdict: Verdict {
                failure: Some((reason, detail)),
                contacts: None,
                required_force: None,
                evidence,
            },
            poses_after: unmoved(),
            motion: None,
        };
        if let Some(hit) = self.arm.approach(plan, world, target) {
            return failed(
                FailureReason::CollisionOnApproach,
                format!("arm meets {}", hit.what),
                Evidence::of_hit(&hit),
            );
        }
        let base = world.robot_base;
        let trial = GraspTrial {
            table: world.table,
            objects: world
                .objects
                .iter()
                .map(|o| self.body(o.prepared.model.id, o.pose))
                .collect(),
            target,
            path: PalmPath {
                pre_grasp: base * plan.pre_grasp,
                grasp: base * plan.grasp,
                lift: base * plan.lift,
                opening: plan.opening,
                closed_width: plan.closed_width,
            },
        };
        let outcome = match trial.run(&self.config, self.gripper) {
            Ok(o) => o,
            Err(e) => {
                return failed(
                    FailureReason::NoPlan,
                    format!("the plan's opening is not the hand's: {e}"),
                    Evidence::default(),
                )
            }
        };
        let mut failure = outcome.failure;
        let mut evidence = Evidence {
            closed_width: outcome.closed_width,
            ..Evidence::default()
        };
        if failure
            .as_ref()
            .is_some_and(|(r, _)| *r == FailureReason::CollisionOnApproach)
        {
            // The simulated hand met the table or pushed the target.
            evidence.colliding_links = hand_link_names(self.gripper);
        }
        if failure.is_none() {
            if let Some(hit) = self.arm.lift(plan, world, target) {
                failure = Some((
                    FailureReason::CollisionOnLift,
                    format!("arm meets {}", hit.what),
                ));
                evidence = Evidence {
                    closed_width: outcome.closed_width,
                    ..Evidence::of_hit(&hit)
                };
            }
        }
        PhysicsVerdict {
            verdict: Verdict {
                failure,
                contacts: None,
                required_force: None,
                evidence,
            },
            poses_after: outcome.poses_after,
            motion: Some(outcome.motion),
        }
    }

    /// The poses `objects` (BOP id, pose) come to rest in on `table`.
    pub fn settle(&self, table: &Table, objects: &[(u32, Isometry3<f64>)]) -> Vec<Isometry3<f64>> {
        let bodies: Vec<ObjectBody> = objects
            .iter()
            .map(|(id, pose)| self.body(*id, *pose))
            .collect();
        settle(&self.config.physics, table, &bodies)
    }

    fn body(&self, id: u32, pose: Isometry3<f64>) -> ObjectBody<'_> {
        let (name, mass) = &self.masses[&id];
        ObjectBody {
            name,
            pieces: &self.pieces[&id],
            mass: *mass,
            pose,
        }
    }
}
