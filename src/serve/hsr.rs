//! The HSR as the world sources use it: its models, built once per process (the grasp planner
//! and the judge borrow them for the node's life), and the planned grasp as a joint motion.

use std::sync::OnceLock;

use grasp::HandModel;
use robot_model::{Gripper, JointConfig, RobotModel};

use super::pipeline::JointMotion;

/// The robot, its gripper and the hand model the planner and judge share.
#[derive(Clone, Copy)]
pub struct Hsr {
    pub robot: &'static RobotModel,
    pub gripper: &'static Gripper,
    pub hand: &'static HandModel<'static>,
}

static ROBOT: OnceLock<RobotModel> = OnceLock::new();
static GRIPPER: OnceLock<Gripper> = OnceLock::new();
static HAND: OnceLock<HandModel<'static>> = OnceLock::new();

/// The HSR-B's models; the first call builds them.
pub fn hsr() -> Result<Hsr, grasp::GraspError> {
    let robot = ROBOT.get_or_init(RobotModel::hsrb);
    let gripper = GRIPPER.get_or_init(Gripper::hsrb);
    let hand = match HAND.get() {
        Some(hand) => hand,
        None => {
            let hand = HandModel::new(gripper)?;
            // Another thread may have won the race; either value is the same model.
            let _ = HAND.set(hand);
            HAND.get().expect("set just above")
        }
    };
    Ok(Hsr {
        robot,
        gripper,
        hand,
    })
}

/// Joint speed the waypoint times assume, rad/s or m/s: a slow, safe pace for the HSR's arm
/// and base (the controller retimes within its own limits).
const NOMINAL_SPEED: f64 = 0.3;
/// The shortest time between two waypoints, seconds.
const MIN_SEGMENT: f64 = 1.0;

/// The plan's whole-body configurations (pre-grasp, grasp, lift) as a motion from `start`,
/// the posture the robot observed from; each segment takes as long as its largest joint
/// change at [`NOMINAL_SPEED`], at least [`MIN_SEGMENT`]. The hand is not part of it: the
/// HSR's gripper has its own controller.
pub fn joint_motion(start: &JointConfig, plan: &grasp::GraspPlan) -> JointMotion {
    let mut joint_names: Vec<String> = plan
        .bodies
        .iter()
        .flat_map(|b| b.joints.values.keys().cloned())
        .collect();
    joint_names.sort();
    joint_names.dedup();
    let positions =
        |q: &JointConfig| -> Vec<f64> { joint_names.iter().map(|j| q.get(j)).collect() };
    let mut previous = positions(start);
    let mut time = 0.0;
    let waypoints = plan
        .bodies
        .iter()
        .map(|body| {
            let next = positions(&body.joints);
            let largest = previous
                .iter()
                .zip(&next)
                .map(|(a, b)| (b - a).abs())
                .fold(0.0, f64::max);
            time += (largest / NOMINAL_SPEED).max(MIN_SEGMENT);
            previous = next.clone();
            (time, next)
        })
        .collect();
    JointMotion {
        joint_names,
        waypoints,
    }
}
