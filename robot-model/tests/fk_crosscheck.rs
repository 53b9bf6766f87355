//! The project's URDF against the official HSR-B description, and `k` against the internal
//! tree evaluation.

mod common;

use common::{official, pose_gap, random_config};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use robot_model::{JointConfig, RobotModel, CAMERA_LINK, HAND_LINK};

/// The official file has no base joints: its world is our `base_link`. Its three fixed joints
/// written as revolute with limits [0, 0] (bumpers, wrist force sensor) stay at 0, which
/// `JointConfig` gives every joint it does not name.
fn official_config(q: &JointConfig) -> JointConfig {
    let mut out = q.clone();
    // Its distal finger limits are narrower than the motor's range; the hand does not
    // move the palm or the camera.
    for base in [
        "base_x_joint",
        "base_y_joint",
        "base_yaw_joint",
        "hand_motor_joint",
    ] {
        out.values.remove(base);
    }
    out
}

#[test]
fn hand_and_camera_match_the_official_urdf_on_1000_configurations() {
    let ours = RobotModel::hsrb();
    let Some(theirs) = official() else {
        return;
    };
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut worst_t, mut worst_r) = (0.0_f64, 0.0_f64);
    for _ in 0..1000 {
        let q = random_config(&ours, &mut rng);
        let base = ours.fk_link(&q, "base_link").unwrap();
        let q_official = official_config(&q);
        for link in [HAND_LINK, CAMERA_LINK] {
            let mine = ours.fk_link(&q, link).unwrap();
            let reference = base * theirs.fk_link(&q_official, link).unwrap();
            let (dt, dr) = pose_gap(&mine, &reference);
            worst_t = worst_t.max(dt);
            worst_r = worst_r.max(dr);
        }
    }
    assert!(
        worst_t <= 1e-6 && worst_r <= 1e-6,
        "worst gap {worst_t} m, {worst_r} rad"
    );
}

#[test]
fn fingertips_match_the_official_urdf() {
    let ours = RobotModel::hsrb();
    let Some(theirs) = official() else {
        return;
    };
    for motor in [0.0, 0.4, 1.0] {
        let q = JointConfig::new()
            .with("hand_motor_joint", motor)
            .with("arm_flex_joint", -0.7);
        for tip in ["hand_l_finger_tip_frame", "hand_r_finger_tip_frame"] {
            let (dt, dr) = pose_gap(
                &ours.fk_link(&q, tip).unwrap(),
                &theirs.fk_link(&q, tip).unwrap(),
            );
            assert!(
                dt < 1e-9 && dr < 1e-9,
                "{tip} at motor {motor}: {dt} m, {dr} rad"
            );
        }
    }
}

#[test]
fn internal_tree_equals_k_for_every_link() {
    let ours = RobotModel::hsrb();
    for model in std::iter::once(RobotModel::hsrb()).chain(official()) {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for _ in 0..50 {
            let mut q = random_config(&ours, &mut rng);
            if model.description().joint_index("base_x_joint").is_none() {
                q = official_config(&q);
            }
            let all = model.fk_all(&q).unwrap();
            for (link, pose) in &all {
                let (dt, dr) = pose_gap(pose, &model.fk_link(&q, link).unwrap());
                assert!(dt < 1e-12 && dr < 1e-9, "{link}: {dt} m, {dr} rad");
            }
        }
    }
}

#[test]
fn torso_follows_half_the_arm_lift() {
    let robot = RobotModel::hsrb();
    let at = |lift: f64| {
        robot
            .fk_link(
                &JointConfig::new().with("arm_lift_joint", lift),
                "torso_lift_link",
            )
            .unwrap()
            .translation
            .z
    };
    assert!((at(0.0) - 0.752).abs() < 1e-12);
    assert!((at(0.6) - (0.752 + 0.3)).abs() < 1e-12);
    // A value given for the mimic itself is ignored.
    let forced = JointConfig::new()
        .with("arm_lift_joint", 0.2)
        .with("torso_lift_joint", 0.3);
    assert!(
        (robot
            .fk_link(&forced, "torso_lift_link")
            .unwrap()
            .translation
            .z
            - 0.852)
            .abs()
            < 1e-12
    );
}

#[test]
fn analytic_poses_of_simple_configurations() {
    let robot = RobotModel::hsrb();
    // Arm straight up, base at (1, 2) turned 90°: the palm is above the flex joint at
    // 0.345 + 0.1405 m plus the roll offset, rotated into the world by the base yaw.
    let q = JointConfig::new()
        .with("base_x_joint", 1.0)
        .with("base_y_joint", 2.0)
        .with("base_yaw_joint", std::f64::consts::FRAC_PI_2);
    let palm = robot.fk_link(&q, HAND_LINK).unwrap();
    let (bx, by) = (0.141 + 0.005 + 0.012, 0.078);
    let expected = nalgebra::Vector3::new(1.0 - by, 2.0 + bx, 0.34 + 0.345 + 0.1405);
    assert!(
        (palm.translation.vector - expected).norm() < 1e-12,
        "{:?}",
        palm.translation
    );
    // The palm's approach axis points up, its x axis backward (the hand joint turns it by π).
    let approach = palm.rotation * nalgebra::Vector3::z();
    assert!((approach - nalgebra::Vector3::z()).norm() < 1e-12);
}

#[test]
fn bad_joint_values_are_typed_errors() {
    let robot = RobotModel::hsrb();
    let err = robot
        .fk_link(&JointConfig::new().with("arm_flex_joint", 0.5), HAND_LINK)
        .unwrap_err();
    assert!(
        err.to_string().contains("arm_flex_joint") && err.to_string().contains("outside"),
        "{err}"
    );
    let err = robot
        .fk_link(&JointConfig::new().with("elbow", 0.1), HAND_LINK)
        .unwrap_err();
    assert!(err.to_string().contains("elbow"), "{err}");
    let err = robot
        .fk_link(
            &JointConfig::new().with("arm_roll_joint", f64::NAN),
            HAND_LINK,
        )
        .unwrap_err();
    assert!(err.to_string().contains("not finite"), "{err}");
    let err = robot
        .fk_link(&JointConfig::new(), "no_such_link")
        .unwrap_err();
    assert!(err.to_string().contains("no_such_link"), "{err}");
}
