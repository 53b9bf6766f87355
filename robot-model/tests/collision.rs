//! Collision checks on configurations whose answer is known by construction.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

mod common;

use densegrasp_core::{PlacedShape, Table};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector2, Vector3};
use parry3d_f64::shape::SharedShape;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use robot_model::{
    swept_hand_motion, Collider, CollisionModel, Environment, IkOptions, JointConfig, RobotModel,
    SweepFailure, SweepOptions, WholeBodyIk, HAND_LINK,
};

/// A 4 cm table top at 0.56–0.60 m, from x = 0.6 to 1.4.
fn table() -> Table {
    Table {
        top: Translation3::new(1.0, 0.0, 0.6).into(),
        half_extents: Vector2::new(0.4, 0.6),
        thickness: 0.04,
    }
}

fn top_down(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0),
    )
}

/// Whole-body IK with the base kept clear of the table (behind x = 0.6).
fn reach(ik: &WholeBodyIk, target: &Isometry3<f64>) -> JointConfig {
    let options = IkOptions {
        preferred_base: Some(robot_model::BasePose {
            x: 0.3,
            y: target.translation.y,
            yaw: 0.0,
        }),
        posture_gain: 0.1,
        max_iterations: 300,
        ..IkOptions::default()
    };
    ik.solve(target, &options).unwrap().config
}

fn contacts_with(report: &Option<robot_model::CollisionReport>, other: &Collider) -> Vec<String> {
    report
        .iter()
        .flat_map(|r| r.contacts.iter())
        .filter(|c| &c.other == other)
        .map(|c| c.link.clone())
        .collect()
}

#[test]
fn neutral_pose_is_free_and_self_pairs_skip_neighbours() {
    let robot = RobotModel::hsrb();
    let collision = CollisionModel::hsrb(&robot);
    assert_eq!(
        collision
            .check(&JointConfig::new(), &Environment::default())
            .unwrap(),
        None
    );
    let pairs: Vec<_> = collision.self_pairs().collect();
    let has = |a: &str, b: &str| {
        pairs
            .iter()
            .any(|&(x, y)| (x == a && y == b) || (x == b && y == a))
    };
    assert!(
        !has("arm_flex_link", "arm_roll_link") && !has("hand_palm_link", "hand_l_proximal_link")
    );
    // Through shapeless links the base is still the neighbour of nothing but its children.
    assert!(
        has("base_link", "arm_flex_link")
            && has("hand_l_distal_link", "hand_r_distal_link")
            && has("torso_lift_link", "hand_palm_link")
    );
}

#[test]
fn hand_folded_back_into_the_torso_collides() {
    let robot = RobotModel::hsrb();
    let collision = CollisionModel::hsrb(&robot);
    // Arm straight up, the wrist bent fully back: the hand swings over the torso top.
    let folded = JointConfig::new().with("wrist_flex_joint", 1.22);
    let report = collision
        .check(&folded, &Environment::default())
        .unwrap()
        .expect("collides");
    let hand_parts = [
        "hand_palm_link",
        "hand_l_proximal_link",
        "hand_r_proximal_link",
        "hand_l_distal_link",
        "hand_r_distal_link",
        "wrist_roll_link",
    ];
    assert!(
        report
            .contacts
            .iter()
            .any(|c| hand_parts.contains(&c.link.as_str())
                || matches!(&c.other, Collider::Link(l) if hand_parts.contains(&l.as_str()))),
        "{report:?}"
    );
    // Bent forward instead: free.
    let forward = JointConfig::new().with("wrist_flex_joint", -1.22);
    assert_eq!(
        collision.check(&forward, &Environment::default()).unwrap(),
        None
    );
}

#[test]
fn closing_the_fingers_onto_each_other_collides() {
    let robot = RobotModel::hsrb();
    let collision = CollisionModel::hsrb(&robot);
    let pinched = JointConfig::new()
        .with("arm_flex_joint", -1.5)
        .with("hand_motor_joint", -0.5);
    let report = collision
        .check(&pinched, &Environment::default())
        .unwrap()
        .expect("fingers meet");
    assert!(report.contacts.iter().any(|c| c.link.starts_with("hand_l")
        && matches!(&c.other, Collider::Link(l) if l.starts_with("hand_r"))));
    let open = JointConfig::new()
        .with("arm_flex_joint", -1.5)
        .with("hand_motor_joint", 0.8);
    assert_eq!(
        collision.check(&open, &Environment::default()).unwrap(),
        None
    );
}

#[test]
fn table_objects_and_points() {
    let robot = RobotModel::hsrb();
    let collision = CollisionModel::hsrb(&robot);
    let ik = WholeBodyIk::new(&robot).unwrap();
    let env = Environment {
        table: Some(table()),
        ..Environment::default()
    };
    // Fingertips reach about 9.5 cm beyond the palm: 0.80 clears the top (0.60), 0.66 does not.
    let above = reach(&ik, &top_down(0.9, 0.0, 0.80));
    assert_eq!(collision.check(&above, &env).unwrap(), None);
    let into = reach(&ik, &top_down(0.9, 0.0, 0.66));
    let touching = contacts_with(&collision.check(&into, &env).unwrap(), &Collider::Table);
    assert!(
        touching.iter().all(|l| l.starts_with("hand_")) && !touching.is_empty(),
        "{touching:?}"
    );
    // 6.5 cm above the top: free, but not with a 7 cm margin.
    let hover = reach(&ik, &top_down(0.9, 0.0, 0.60 + 0.0955 + 0.065));
    assert_eq!(collision.check(&hover, &env).unwrap(), None);
    assert!(collision
        .check_with_margin(&hover, &env, 0.07)
        .unwrap()
        .is_some());

    // A can right where the palm is, then far away.
    let palm = robot.fk_link(&above, HAND_LINK).unwrap();
    let can = |at: Isometry3<f64>| Environment {
        objects: vec![PlacedShape {
            name: "can".into(),
            shape: SharedShape::cylinder(0.05, 0.035),
            pose: at,
        }],
        ..Environment::default()
    };
    let hit = collision.check(&above, &can(palm)).unwrap();
    assert!(!contacts_with(&hit, &Collider::Object("can".into())).is_empty());
    assert_eq!(
        collision
            .check(&above, &can(Translation3::new(5.0, 5.0, 0.0).into()))
            .unwrap(),
        None
    );

    // Points: one inside the palm, the rest far off.
    let mut points = vec![Point3::new(9.0, 9.0, 9.0); 10];
    points.push(palm * Point3::new(0.0, 0.0, -0.02));
    let cloud = Environment {
        points,
        point_radius: 0.003,
        ..Environment::default()
    };
    let hit = collision.check(&above, &cloud).unwrap();
    let touching = contacts_with(&hit, &Collider::Point(10));
    assert!(
        touching.contains(&"hand_palm_link".to_string()),
        "{touching:?}"
    );
    assert!(hit
        .unwrap()
        .contacts
        .iter()
        .all(|c| c.other == Collider::Point(10)));
}

#[test]
fn displacement_bound_covers_every_shape_point() {
    let robot = RobotModel::hsrb();
    let collision = CollisionModel::hsrb(&robot);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let links = &robot.description().links;
    for _ in 0..100 {
        let a = robot
            .joint_values(&common::random_config(&robot, &mut rng))
            .unwrap();
        let b_config = common::random_config(&robot, &mut rng);
        let b_full = robot.joint_values(&b_config).unwrap();
        // A short joint-linear move, 5 % of the way to another configuration.
        let b: Vec<f64> = a
            .iter()
            .zip(&b_full)
            .map(|(x, y)| x + 0.05 * (y - x))
            .collect();
        let bound = collision.displacement_bound(&a, &b);
        let (pa, pb) = (robot.link_poses(&a), robot.link_poses(&b));
        for (link, info) in links.iter().enumerate() {
            for (shape, local) in &info.shapes {
                // Corners of the shape's bounding box stand for its points.
                let aabb = shape.compute_local_aabb();
                for corner in aabb.vertices() {
                    let moved = ((pb[link] * local) * corner - (pa[link] * local) * corner).norm();
                    assert!(moved <= bound + 1e-12, "{}: {moved} > {bound}", info.name);
                }
            }
        }
    }
}

#[test]
fn swept_motion_finds_a_thin_plate_between_free_endpoints() {
    let robot = RobotModel::hsrb();
    let collision = CollisionModel::hsrb(&robot);
    let ik = WholeBodyIk::new(&robot).unwrap();
    let start = reach(&ik, &top_down(0.9, 0.0, 0.95));
    let down = Vector3::new(0.0, 0.0, -0.12);
    let env = Environment {
        table: Some(table()),
        ..Environment::default()
    };
    let options = SweepOptions::default();
    // Palm 0.95 → 0.83: fingertips stay ≥ 13 cm above the top.
    let motion = swept_hand_motion(&collision, &ik, &start, &down, &env, &options).unwrap();
    assert!(motion.max_displacement <= options.max_displacement);
    let end = robot
        .fk_link(motion.configs.last().unwrap(), HAND_LINK)
        .unwrap();
    assert!((end.translation.z - 0.83).abs() < 1e-3);
    // A 2 mm plate standing across a 30 cm sideways move at finger height: both ends of
    // the move clear it, the move does not.
    let side = Vector3::new(0.0, 0.3, 0.0);
    let plate = PlacedShape {
        name: "plate".into(),
        shape: SharedShape::cuboid(0.05, 0.001, 0.03),
        pose: Translation3::new(0.9, 0.15, 0.90).into(),
    };
    let with_plate = Environment {
        objects: vec![plate],
        ..env.clone()
    };
    let sideways = swept_hand_motion(&collision, &ik, &start, &side, &env, &options).unwrap();
    let end_config = sideways.configs.last().unwrap();
    assert_eq!(collision.check(&start, &with_plate).unwrap(), None);
    assert_eq!(collision.check(end_config, &with_plate).unwrap(), None);
    match swept_hand_motion(&collision, &ik, &start, &side, &with_plate, &options) {
        Err(SweepFailure::Collision { fraction, .. }) => assert!(fraction > 0.0 && fraction < 1.0),
        other => panic!("expected a collision, got {other:?}"),
    }
    // Down into the table: a collision before the end.
    let into = Vector3::new(0.0, 0.0, -0.3);
    assert!(matches!(
        swept_hand_motion(&collision, &ik, &start, &into, &env, &options),
        Err(SweepFailure::Collision { .. })
    ));
}
