//! Whole-body reach through robot-model: IK at the pre-grasp, the approach and the lift
//! swept with the body checked against the environment.

use densegrasp_core::{PlacedShape, Table};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::shape::SharedShape;
use robot_model::{
    swept_hand_motion, BasePose, CollisionModel, Environment, IkFailure, IkOptions, JointConfig,
    RobotModel, SweepFailure, SweepOptions, WholeBodyIk, MOTOR_JOINT,
};

use crate::config::ReachConfig;
use crate::error::{GraspError, Result};
use crate::hand::HandModel;
use crate::plan::{BodyPose, RejectReason, Stage};

/// The world as the body sees it (world frame).
pub struct ReachEnvironment<'a> {
    /// The support table (moved into the robot's frame for the checks).
    pub table: &'a Table,
    /// The other objects with their collision shapes (convex hulls) and poses.
    pub others: Vec<(u32, SharedShape, Isometry3<f64>)>,
    /// The object grasped: id, convex hull and model-to-world pose. An obstacle at the
    /// pre-grasp only: the approach and the lift touch it.
    pub target: (u32, SharedShape, Isometry3<f64>),
    /// Observed points of neither the table nor the target.
    pub cloud: &'a [Point3<f64>],
    /// Radius of the ball each cloud point stands for, metres.
    pub point_radius: f64,
}

/// The three hand poses of a grasp and the finger openings there.
pub struct ReachRequest {
    /// `hand_palm_link` in the world at pre-grasp, grasp and lift.
    pub palms: [Isometry3<f64>; 3],
    /// Pad distance at the pre-grasp and along the approach, metres.
    pub opening: f64,
    /// Pad distance once closed on the object, along the lift, metres.
    pub closed_width: f64,
}

/// Whole-body reach of the HSR-B for the planner: IK warm-started from the configured
/// initial joints, and the body's collision checks at the pre-grasp and along the
/// approach and lift.
pub struct HsrReach<'m> {
    robot: &'m RobotModel,
    ik: WholeBodyIk<'m>,
    collision: CollisionModel<'m>,
    initial: JointConfig,
    config: ReachConfig,
}

impl<'m> HsrReach<'m> {
    /// Sets up IK and collision checks for `robot`; an error when it lacks the IK's joints or
    /// `config.initial_joints` names an unknown joint or gives a value that is not finite
    /// or is outside the joint's limits.
    pub fn new(robot: &'m RobotModel, config: &ReachConfig) -> Result<Self> {
        let ik =
            WholeBodyIk::new(robot).map_err(|e| GraspError::invalid("robot", e.to_string()))?;
        let mut initial = JointConfig::new();
        for (joint, value) in &config.initial_joints {
            initial.set(joint, *value);
        }
        robot
            .joint_values(&initial)
            .map_err(|e| GraspError::invalid("reach.initial_joints", e.to_string()))?;
        Ok(Self {
            robot,
            ik,
            collision: CollisionModel::hsrb(robot),
            initial,
            config: config.clone(),
        })
    }

    /// Solves and checks the three stages; hand poses are converted into the robot's frame
    /// (`robot_base` maps it into the world).
    pub fn reach(
        &self,
        request: &ReachRequest,
        robot_base: &Isometry3<f64>,
        hand: &HandModel,
        env: &ReachEnvironment,
    ) -> std::result::Result<[BodyPose; 3], RejectReason> {
        let to_robot = robot_base.inverse();
        let with_target = robot_environment(env, &to_robot, true);
        let without_target = robot_environment(env, &to_robot, false);
        let motor = |opening: f64| {
            hand.gripper()
                .motor_angle(opening.clamp(hand.opening_range().0, hand.opening_range().1))
                .unwrap_or(0.0)
        };
        let mut initial = self.initial.clone();
        initial.set(MOTOR_JOINT, motor(request.opening));
        // Prefer the base to stay where it stands.
        let preferred_base = Some(BasePose {
            x: initial.get("base_x_joint"),
            y: initial.get("base_y_joint"),
            yaw: initial.get("base_yaw_joint"),
        });
        let ik_options = IkOptions {
            initial: Some(initial),
            preferred_base,
            max_restarts: self.config.ik_max_restarts,
            seed: self.config.seed,
            ..IkOptions::default()
        };
        let pre = self
            .ik
            .solve(&(to_robot * request.palms[0]), &ik_options)
            .map_err(|e| unreachable(Stage::PreGrasp, &e))?;
        if let Some(report) = self.check(&pre.config, &with_target) {
            return Err(RejectReason::ArmCollision {
                stage: Stage::PreGrasp,
                detail: report,
            });
        }
        let sweep = SweepOptions {
            clearance: self.config.arm_clearance,
            max_displacement: self.config.sweep_step,
            ..SweepOptions::default()
        };
        let approach = to_robot.rotation
            * (request.palms[1].translation.vector - request.palms[0].translation.vector);
        let grasp = self.sweep(
            &pre.config,
            &approach,
            &without_target,
            &sweep,
            Stage::Approach,
        )?;
        let mut closed = grasp.clone();
        closed.set(MOTOR_JOINT, motor(request.closed_width));
        let lift = to_robot.rotation
            * (request.palms[2].translation.vector - request.palms[1].translation.vector);
        let lifted = self.sweep(&closed, &lift, &without_target, &sweep, Stage::Lift)?;
        Ok([pre.config, closed, lifted].map(|joints| BodyPose {
            base_in_world: robot_base * base_of(&joints),
            joints,
        }))
    }

    fn check(&self, q: &JointConfig, env: &Environment) -> Option<String> {
        match self.collision.check(q, env) {
            Ok(Some(report)) => Some(format!("{:?}", report.contacts)),
            Ok(None) => None,
            Err(e) => Some(e.to_string()),
        }
    }

    fn sweep(
        &self,
        start: &JointConfig,
        translation: &Vector3<f64>,
        env: &Environment,
        options: &SweepOptions,
        stage: Stage,
    ) -> std::result::Result<JointConfig, RejectReason> {
        match swept_hand_motion(&self.collision, &self.ik, start, translation, env, options) {
            Ok(motion) => Ok(motion
                .configs
                .last()
                .cloned()
                .unwrap_or_else(|| start.clone())),
            Err(SweepFailure::Ik { failure, .. }) => Err(unreachable(stage, &failure)),
            Err(SweepFailure::Collision { report, .. }) => Err(RejectReason::ArmCollision {
                stage,
                detail: format!("{:?}", report.contacts),
            }),
            Err(other) => Err(RejectReason::Unreachable {
                stage,
                reason: other.to_string(),
            }),
        }
    }

    /// The robot model the IK and the collision checks evaluate.
    pub fn robot(&self) -> &RobotModel {
        self.robot
    }
}

fn unreachable(stage: Stage, failure: &IkFailure) -> RejectReason {
    RejectReason::Unreachable {
        stage,
        reason: failure.to_string(),
    }
}

/// The planar base pose a configuration puts the robot at, in the robot's frame.
fn base_of(q: &JointConfig) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(q.get("base_x_joint"), q.get("base_y_joint"), 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q.get("base_yaw_joint")),
    )
}

/// The environment in the robot's frame, with or without the target.
fn robot_environment(
    env: &ReachEnvironment,
    to_robot: &Isometry3<f64>,
    with_target: bool,
) -> Environment {
    let obstacle = |(id, shape, pose): &(u32, SharedShape, Isometry3<f64>)| PlacedShape {
        name: format!("object {id}"),
        shape: shape.clone(),
        pose: to_robot * pose,
    };
    let mut objects: Vec<PlacedShape> = env.others.iter().map(obstacle).collect();
    if with_target {
        objects.push(obstacle(&env.target));
    }
    Environment {
        table: Some(env.table.in_frame(to_robot)),
        objects,
        points: env.cloud.iter().map(|p| to_robot * p).collect(),
        point_radius: env.point_radius,
    }
}
