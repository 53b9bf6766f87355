//! The gripper model against the robot's own finger kinematics.

use nalgebra::{Isometry3, Translation3};
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;
use robot_model::{Gripper, JointConfig, RobotModel, HAND_LINK};

#[test]
fn opening_range_is_about_13_cm_and_matches_the_fingertip_frames() {
    let gripper = Gripper::hsrb();
    let (min, max) = gripper.opening_range();
    assert_eq!(min, 0.0);
    assert!((0.12..0.15).contains(&max), "fully open {max} m");
    let robot = RobotModel::hsrb();
    for opening in [0.02, 0.06, 0.1, max] {
        let motor = gripper.motor_angle(opening).unwrap();
        let q = JointConfig::new().with("hand_motor_joint", motor);
        let palm = robot.fk_link(&q, HAND_LINK).unwrap().inverse();
        let l = palm * robot.fk_link(&q, "hand_l_finger_tip_frame").unwrap();
        let r = palm * robot.fk_link(&q, "hand_r_finger_tip_frame").unwrap();
        let gap = r.translation.vector - l.translation.vector;
        assert!(
            (gap.y - opening).abs() < 1e-9 && gap.x.abs() < 1e-9,
            "{opening}: {gap:?}"
        );
        // Proximal link turned by the motor angle, distal pad by −0.087 rad net (its mimic
        // counter-rotates): the pad's tip frame depth along the approach axis.
        let net = -0.087_f64;
        let depth = -0.0175 + 0.07 * motor.cos() + 0.01865 * net.sin() + 0.04289 * net.cos();
        assert!(
            (gripper.fingertip_depth(opening).unwrap() - depth).abs() < 1e-9,
            "{opening}"
        );
    }
    assert!(gripper.motor_angle(0.5).is_err() && gripper.motor_angle(f64::NAN).is_err());
}

#[test]
fn a_box_fits_between_open_fingers_only_if_narrower_than_the_opening() {
    let gripper = Gripper::hsrb();
    let opening = 0.08;
    let depth = gripper.fingertip_depth(opening).unwrap();
    let shapes = gripper.shapes(opening).unwrap();
    assert_eq!(shapes.len(), 5, "palm and two links per finger");
    // A box just under the pads, centred between them, 20 mm tall.
    let hits = |width: f64| {
        let object = SharedShape::cuboid(0.01, width / 2.0, 0.01);
        let at: Isometry3<f64> = Translation3::new(0.0, 0.0, depth - 0.012).into();
        shapes
            .iter()
            .any(|(s, p)| query::intersection_test(p, s.as_ref(), &at, object.as_ref()).unwrap())
    };
    assert!(!hits(0.07));
    assert!(hits(0.09));
    assert_eq!(Gripper::approach_axis(), nalgebra::Vector3::z());
}

#[test]
fn hand_shapes_split_the_hand_into_palm_and_fingers_with_their_pads_at_the_tips() {
    let gripper = Gripper::hsrb();
    let opening = 0.08;
    let hand = gripper.hand_shapes(opening).unwrap();
    assert_eq!(
        hand.palm.len() + hand.fingers[0].len() + hand.fingers[1].len(),
        gripper.shapes(opening).unwrap().len(),
        "every shape in exactly one group"
    );
    assert_eq!((hand.fingers[0].len(), hand.fingers[1].len()), (2, 2));
    let closing = Gripper::closing_axis();
    for (f, side) in [(0, -1.0), (1, 1.0)] {
        assert_eq!(hand.pads[f].len(), 1, "one pad box per finger");
        // The pad sits on its own side of the palm, about half the opening out, and is the
        // finger link farthest along the approach (the tip).
        let pad = hand.pads[f][0].1.translation.vector;
        assert!(side * pad.dot(&closing) > 0.3 * opening, "{pad:?}");
        let deepest = hand.fingers[f]
            .iter()
            .map(|(_, p)| p.translation.vector.dot(&Gripper::approach_axis()))
            .fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(pad.dot(&Gripper::approach_axis()), deepest);
    }
}
