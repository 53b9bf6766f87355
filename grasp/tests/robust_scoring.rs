//! Robust scoring over pose samples on hand-made scenes: the real planner, hand, IK and force
//! closure; expectations from the geometry.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

mod common;

use common::*;
use densegrasp_core::{PoseUncertainty, Symmetry};
use grasp::{GraspPlan, GraspPlanner, PlannerConfig, WorldObjectPose};
use nalgebra::{UnitQuaternion, Vector3};

fn planner_with<'r>(
    robot: &'r Robot,
    models: Vec<densegrasp_core::ObjectModel>,
    tune: impl FnOnce(&mut PlannerConfig),
) -> GraspPlanner<'r> {
    let mut config = PlannerConfig::default();
    tune(&mut config);
    GraspPlanner::new(config, models, &robot.robot, &robot.gripper).expect("planner builds")
}

fn best(planner: &GraspPlanner, target: u32, poses: &[WorldObjectPose]) -> GraspPlan {
    let report = planner.plan(target, poses, &scene(Vec::new())).unwrap();
    report.plans.first().cloned().expect("a plan")
}

/// Yaw only: σ `sigma_deg` about the world's vertical.
fn yaw_uncertainty(sigma_deg: f64) -> PoseUncertainty {
    let mut u = PoseUncertainty::EXACT;
    u.covariance[(5, 5)] = sigma_deg.to_radians().powi(2);
    u
}

#[test]
fn a_box_of_uncertain_yaw_is_gripped_across_its_narrow_axis_on_every_sample() {
    let robot = Robot::hsrb();
    let brick = model(
        1,
        "brick",
        box_mesh([0.16, 0.05, 0.08]),
        Symmetry::none(),
        0.3,
    );
    let planner = planner_with(&robot, vec![brick.clone()], |_| {});
    let yaw = 0.3;
    let pose = rest_on_table(&brick, UnitQuaternion::identity(), 0.65, 0.0, yaw);
    let estimate = WorldObjectPose {
        // ±10° as two σ: the brick then spans at most 7.7 cm across the closing axis
        // (5 cm·cos 10° + 16 cm·sin 10°), within the hand's opening.
        uncertainty: yaw_uncertainty(5.0),
        ..world_pose(1, pose)
    };
    let plan = best(&planner, 1, &[estimate]);
    let narrow = pose.rotation * Vector3::y();
    assert!(
        plan.candidate.closing.dot(&narrow).abs() > 0.95,
        "closing {:?} is not across the narrow axis {narrow:?}",
        plan.candidate.closing
    );
    assert_eq!(plan.score.robustness, 1.0, "{:?}", plan.score);
}

#[test]
fn in_tight_clutter_the_robust_plan_holds_where_the_nominal_one_fails() {
    let robot = Robot::hsrb();
    let models = grasp_objects();
    let can = &models[0];
    let bleach = &models[4];
    let uncertainty = PoseUncertainty::isotropic(0.01, 10f64.to_radians());
    let can_pose = rest_on_table(can, UnitQuaternion::identity(), 0.65, 0.0, 0.0);
    let bleach_pose = rest_on_table(bleach, UnitQuaternion::identity(), 0.65, 0.1, 0.0);
    let poses = [
        WorldObjectPose {
            uncertainty,
            ..world_pose(5, can_pose)
        },
        WorldObjectPose {
            uncertainty,
            ..world_pose(21, bleach_pose)
        },
    ];
    // The nominal ranking, with the samples only measured (weight 0, no widening).
    let nominal = planner_with(&robot, models.clone(), |c| {
        c.robust.weight = 0.0;
        c.robust.opening_sigmas = 0.0;
        c.robust.cloud_margin_sigmas = 0.0;
    });
    let robust = planner_with(&robot, models.clone(), |_| {});
    let (n, r) = (best(&nominal, 5, &poses), best(&robust, 5, &poses));
    // Another grasp, or the same one opened wider for the uncertain surface.
    assert!(
        n.candidate != r.candidate || r.opening > n.opening,
        "{n:?} vs {r:?}"
    );
    assert!(n.score.robustness < 1.0, "nominal {:?}", n.score);
    assert!(
        r.score.robustness > n.score.robustness,
        "robust {:?} vs nominal {:?}",
        r.score,
        n.score
    );
}

#[test]
fn sampled_scoring_repeats_for_a_seed() {
    let robot = Robot::hsrb();
    let models = grasp_objects();
    let banana = &models[3];
    let pose = rest_on_table(banana, UnitQuaternion::identity(), 0.65, 0.05, 0.7);
    let estimate = [WorldObjectPose {
        uncertainty: PoseUncertainty::isotropic(0.01, 10f64.to_radians()),
        ..world_pose(11, pose)
    }];
    let seeded = |seed| planner_with(&robot, models.clone(), |c| c.robust.seed = seed);
    let first = best(&seeded(7), 11, &estimate);
    assert_eq!(first, best(&seeded(7), 11, &estimate));
    // Another seed draws other samples: the plan may differ, but it is still a plan.
    let other = best(&seeded(8), 11, &estimate);
    assert!(other.score.robustness > 0.0);
}

#[test]
fn an_invalid_covariance_names_the_field() {
    let robot = Robot::hsrb();
    let planner = planner_with(&robot, grasp_objects(), |_| {});
    let pose = rest_on_table(
        &grasp_objects()[0],
        UnitQuaternion::identity(),
        0.65,
        0.0,
        0.0,
    );
    let mut uncertainty = PoseUncertainty::isotropic(0.01, 0.1);
    uncertainty.covariance[(0, 0)] = -1.0;
    let err = planner
        .plan(
            5,
            &[WorldObjectPose {
                uncertainty,
                ..world_pose(5, pose)
            }],
            &scene(Vec::new()),
        )
        .unwrap_err()
        .to_string();
    assert!(err.contains("uncertainty.covariance"), "{err}");
}
