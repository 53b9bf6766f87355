//! The grasp-success judge on a planned grasp of a box: success against the truth it was
//! planned on; each failure reason when the truth or the physics differ in one way.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use densegrasp_core::Table;
use densegrasp_core::{Mesh, ObjectModel, Symmetry};
use grasp::PreparedModel;
use grasp::{GraspPlan, GraspPlanner, HandModel, PlannerConfig, PlanningScene, WorldObjectPose};
use nalgebra::{Isometry3, Point3, Vector2, Vector3};
use parry3d_f64::shape::ConvexPolyhedron;
use robot_model::{Gripper, RobotModel};
use sim_harness::protocol::{FailureReason, Judge, JudgeConfig, TrueBody, TrueWorld};

const G: f64 = 9.81;
const TABLE_HEIGHT: f64 = 0.72;
const MASS: f64 = 0.4;

fn box_model(id: u32, size: [f64; 3], mass: f64) -> ObjectModel {
    let h = Vector3::from(size) * 0.5;
    let positions: Vec<Point3<f64>> = (0..8)
        .map(|i| {
            let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
            Point3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)
        })
        .collect();
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let triangles = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    let mesh = Mesh::uniform(positions, triangles, [200, 200, 200]);
    ObjectModel::from_mesh(id, format!("box{id}"), mesh, Symmetry::none(), mass, 300, 1).unwrap()
}

fn table() -> Table {
    Table {
        top: Isometry3::translation(0.75, 0.0, TABLE_HEIGHT),
        half_extents: Vector2::new(0.25, 0.45),
        thickness: 0.04,
    }
}

/// A 5 × 5 × 12 cm box standing on the table in front of the robot.
fn box_pose() -> Isometry3<f64> {
    Isometry3::translation(0.62, 0.0, TABLE_HEIGHT + 0.06)
}

struct Fixture {
    robot: RobotModel,
    gripper: Gripper,
    target: ObjectModel,
}

impl Fixture {
    fn new() -> Self {
        Self {
            robot: RobotModel::hsrb(),
            gripper: Gripper::hsrb(),
            target: box_model(1, [0.05, 0.05, 0.12], MASS),
        }
    }

    /// The planner's best grasp of the box, centred on it (no offsets: the contact line
    /// passes through the centre of mass).
    fn plan(&self) -> GraspPlan {
        let mut config = PlannerConfig::default();
        config.candidates.long_axis_offsets = vec![0.0];
        config.candidates.depth_offsets = vec![0.0];
        let planner = GraspPlanner::new(
            config,
            vec![self.target.clone()],
            &self.robot,
            &self.gripper,
        )
        .unwrap();
        let poses = [WorldObjectPose {
            obj_id: 1,
            pose: box_pose(),
            score: 1.0,
            uncertainty: densegrasp_core::PoseUncertainty::EXACT,
        }];
        let scene = PlanningScene {
            table: Some(table()),
            cloud: Vec::new(),
            robot_base: Isometry3::identity(),
        };
        let report = planner.plan(1, &poses, &scene).unwrap();
        report.plans.first().cloned().expect("the box is graspable")
    }
}

/// Judges `plan` with the box at `truth` and optionally a second box at `other`.
fn judge(
    fx: &Fixture,
    plan: &GraspPlan,
    config: JudgeConfig,
    truth: Isometry3<f64>,
    other: Option<(&PreparedModel, &ConvexPolyhedron, Isometry3<f64>)>,
) -> Option<FailureReason> {
    let hand = HandModel::new(&fx.gripper).unwrap();
    let judge = Judge::new(config, &fx.robot, &hand);
    let prepared = PreparedModel::new(fx.target.clone()).unwrap();
    let hull = ConvexPolyhedron::from_convex_hull(&fx.target.mesh.positions).unwrap();
    let mut objects = vec![TrueBody {
        prepared: &prepared,
        hull: &hull,
        pose: truth,
    }];
    if let Some((prepared, hull, pose)) = other {
        objects.push(TrueBody {
            prepared,
            hull,
            pose,
        });
    }
    let world = TrueWorld {
        table: table(),
        objects,
        robot_base: Isometry3::identity(),
    };
    judge
        .judge(plan, &world, 0)
        .failure
        .map(|(reason, _)| reason)
}

#[test]
fn each_physical_check_gives_its_failure_reason() {
    let fx = Fixture::new();
    let plan = fx.plan();
    let config = JudgeConfig::default();
    assert_eq!(
        judge(&fx, &plan, config.clone(), box_pose(), None),
        None,
        "as planned: success"
    );

    // The box really stands 15 cm further along the closing axis: the fingers close on air.
    let closing = plan.candidate.closing.into_inner();
    let moved = Isometry3::translation(0.15 * closing.x, 0.15 * closing.y, 0.0) * box_pose();
    assert_eq!(
        judge(&fx, &plan, config.clone(), moved, None),
        Some(FailureReason::MissedContact)
    );

    // Two antipodal side contacts through the centre of mass hold m·g with μ·(λ₁ + λ₂):
    // at least m·g / (2μ) per finger; a vertical shake of a needs m·(g + a) / (2μ).
    let hold = MASS * G / (2.0 * config.friction_mu);
    let weak = JudgeConfig {
        max_grip_force: 0.95 * hold,
        ..config.clone()
    };
    assert_eq!(
        judge(&fx, &plan, weak, box_pose(), None),
        Some(FailureReason::SlippedOnLift)
    );
    let shaken = MASS * (G + config.shake_linear_accel) / (2.0 * config.friction_mu);
    let between = JudgeConfig {
        max_grip_force: 0.5 * (hold + shaken),
        shake_angular_accel: 0.0,
        ..config.clone()
    };
    assert!(between.max_grip_force < shaken && between.max_grip_force > hold);
    assert_eq!(
        judge(&fx, &plan, between, box_pose(), None),
        Some(FailureReason::DroppedInShake)
    );

    // A plate hanging 8 cm above the grasped box (the lift is 10 cm): in the way of the lift, or of the approach
    // when the hand comes from above.
    let lid = box_model(2, [0.2, 0.2, 0.02], 0.1);
    let lid_prepared = PreparedModel::new(lid.clone()).unwrap();
    let lid_hull = ConvexPolyhedron::from_convex_hull(&lid.mesh.positions).unwrap();
    let above = Isometry3::translation(0.62, 0.0, TABLE_HEIGHT + 0.12 + 0.08);
    let verdict = judge(
        &fx,
        &plan,
        config,
        box_pose(),
        Some((&lid_prepared, &lid_hull, above)),
    );
    let expected = if plan.candidate.approach.z < -0.7 {
        FailureReason::CollisionOnApproach
    } else {
        FailureReason::CollisionOnLift
    };
    assert_eq!(verdict, Some(expected));
}
