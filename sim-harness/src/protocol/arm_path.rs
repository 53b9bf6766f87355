//! The arm along a plan's joint paths, checked against the true world with the HSR-B's
//! collision model: what both judges ask before trusting the hand's motion (the physics world
//! holds the hand only, not the arm).

use densegrasp_core::PlacedShape;
use grasp::GraspPlan;
use robot_model::{CollisionModel, Environment, JointConfig, RobotModel};

use super::true_world::TrueWorld;
use crate::views::interpolate;

/// Where a motion met something.
#[derive(Clone, Debug, PartialEq)]
pub struct Hit {
    /// What was met, in words.
    pub what: String,
    /// The robot links that touched it, by name.
    pub links: Vec<String>,
    /// How far along the motion it happened: 0 at its start, 1 at its end.
    pub at: f64,
}

/// Sweeps the HSR-B's body along straight joint-space paths.
pub struct ArmPath<'m> {
    collision: CollisionModel<'m>,
    /// Largest joint step between two checked configurations (radians or metres).
    step: f64,
}

impl<'m> ArmPath<'m> {
    /// The sweeps of `robot` in joint steps of at most `step`.
    pub fn new(robot: &'m RobotModel, step: f64) -> Self {
        Self {
            collision: CollisionModel::hsrb(robot),
            step,
        }
    }

    /// What the body meets from pre-grasp to grasp, if anything.
    pub fn approach(&self, plan: &GraspPlan, world: &TrueWorld, target: usize) -> Option<Hit> {
        let env = environment(world, target);
        self.sweep(&plan.bodies[0].joints, &plan.bodies[1].joints, &env)
    }

    /// What the body meets from grasp to lift, if anything.
    pub fn lift(&self, plan: &GraspPlan, world: &TrueWorld, target: usize) -> Option<Hit> {
        let env = environment(world, target);
        self.sweep(&plan.bodies[1].joints, &plan.bodies[2].joints, &env)
    }

    /// The body along the straight joint-space path between two configurations, sampled so
    /// that no joint moves more than the step per sample.
    fn sweep(&self, from: &JointConfig, to: &JointConfig, env: &Environment) -> Option<Hit> {
        let largest = from
            .values
            .keys()
            .chain(to.values.keys())
            .map(|j| (to.get(j) - from.get(j)).abs())
            .fold(0.0, f64::max);
        let steps = (largest / self.step).ceil().max(1.0) as usize;
        for k in 0..=steps {
            let s = k as f64 / steps as f64;
            let q = interpolate(from, to, s);
            let hit = |what, links| Some(Hit { what, links, at: s });
            match self.collision.check(&q, env) {
                Ok(None) => {}
                Ok(Some(report)) => {
                    let what = report
                        .contacts
                        .first()
                        .map(|c| format!("{:?} (link {})", c.other, c.link))
                        .unwrap_or_default();
                    let mut links: Vec<String> =
                        report.contacts.iter().map(|c| c.link.clone()).collect();
                    links.sort_unstable();
                    links.dedup();
                    return hit(what, links);
                }
                Err(e) => return hit(format!("an unchecked configuration: {e}"), Vec::new()),
            }
        }
        None
    }
}

/// The true world in the robot's frame for the body check, without the target (the hand
/// around it is the hand check's job, as in the planner).
fn environment(world: &TrueWorld, target: usize) -> Environment {
    let to_robot = world.robot_base.inverse();
    Environment {
        table: Some(world.table.in_frame(&to_robot)),
        objects: world
            .objects
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != target)
            .map(|(_, o)| PlacedShape {
                name: o.prepared.model.name.clone(),
                shape: o.prepared.shape.clone(),
                pose: to_robot * o.pose,
            })
            .collect(),
        points: Vec::new(),
        point_radius: 0.0,
    }
}
