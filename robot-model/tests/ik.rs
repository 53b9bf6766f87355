//! Whole-body IK on targets that are known reachable (FK of random valid configurations).

mod common;

use common::random_config;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use robot_model::{BasePose, IkFailure, IkOptions, RobotModel, WholeBodyIk, HAND_LINK};

#[test]
fn solves_1000_reachable_targets_within_1mm_and_half_a_degree() {
    let robot = RobotModel::hsrb();
    let ik = WholeBodyIk::new(&robot).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let options = IkOptions::default();
    let mut solved = 0;
    for _ in 0..1000 {
        let target = robot
            .fk_link(&random_config(&robot, &mut rng), HAND_LINK)
            .unwrap();
        let Ok(solution) = ik.solve(&target, &options) else {
            continue;
        };
        // Check independently through `k`, within the limits `k` enforces.
        let reached = robot.fk_link(&solution.config, HAND_LINK).unwrap();
        let position = (reached.translation.vector - target.translation.vector).norm();
        let angle = reached.rotation.angle_to(&target.rotation);
        assert!(
            position <= 1e-3 && angle <= 0.5_f64.to_radians(),
            "{position} m, {angle} rad"
        );
        assert!((position - solution.position_error).abs() < 1e-9);
        solved += 1;
    }
    assert!(solved >= 990, "solved {solved} of 1000");
}

#[test]
fn preferred_base_pulls_the_base_toward_it() {
    let robot = RobotModel::hsrb();
    let ik = WholeBodyIk::new(&robot).unwrap();
    // A top-down grasp at table height; ask for the base 0.55 m behind it, facing +x.
    let target = Isometry3::from_parts(
        Translation3::new(1.0, 0.3, 0.8),
        UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0),
    );
    let preferred = BasePose {
        x: 0.45,
        y: 0.3,
        yaw: 0.0,
    };
    let free = ik.solve(&target, &IkOptions::default()).unwrap();
    let options = IkOptions {
        preferred_base: Some(preferred),
        posture_gain: 0.2,
        max_iterations: 200,
        ..IkOptions::default()
    };
    let pulled = ik.solve(&target, &options).unwrap();
    let gap = |q: &robot_model::JointConfig| {
        Vector3::new(
            q.get("base_x_joint") - preferred.x,
            q.get("base_y_joint") - preferred.y,
            0.0,
        )
        .norm()
    };
    assert!(
        gap(&pulled.config) <= gap(&free.config) + 1e-9,
        "pulled {} vs free {}",
        gap(&pulled.config),
        gap(&free.config)
    );
    assert!(pulled.position_error <= 1e-4);
}

#[test]
fn typed_failures() {
    let robot = RobotModel::hsrb();
    let ik = WholeBodyIk::new(&robot).unwrap();
    let options = IkOptions::default();
    let mut nan = Isometry3::identity();
    nan.translation.x = f64::NAN;
    assert!(matches!(
        ik.solve(&nan, &options),
        Err(IkFailure::InvalidTarget(_))
    ));
    let too_high = Isometry3::translation(0.5, 0.0, 2.5);
    assert!(matches!(
        ik.solve(&too_high, &options),
        Err(IkFailure::OutOfReach { .. })
    ));
    // 1.5 m up is within the shoulder's sphere but not with the palm facing straight down:
    // the wrist would have to be above the shoulder's highest reach.
    let down = UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0);
    let unreachable = Isometry3::from_parts(Translation3::new(0.5, 0.0, 1.5), down);
    let quick = IkOptions {
        max_restarts: 3,
        ..IkOptions::default()
    };
    match ik.solve(&unreachable, &quick) {
        Err(IkFailure::JointLimits { .. } | IkFailure::NoConvergence { .. }) => {}
        other => panic!("expected a limit or convergence failure, got {other:?}"),
    }
}
