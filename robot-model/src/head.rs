//! Pointing the head: pan and tilt turned so that the head camera's optical axis passes
//! through a world point, the rest of the robot where it is.

use nalgebra::{Matrix2, Point3, Vector2};

use crate::error::RobotModelError;
use crate::model::{JointConfig, RobotModel};

/// The head's pan joint (about the torso's vertical).
pub const HEAD_PAN_JOINT: &str = "head_pan_joint";
/// The head's tilt joint.
pub const HEAD_TILT_JOINT: &str = "head_tilt_joint";

/// Newton steps at most; each costs three forward-kinematics calls.
const MAX_STEPS: usize = 20;
/// Stop when the target lies this close to the optical axis, radians.
const ON_AXIS: f64 = 1e-9;
/// Finite-difference step of the Jacobian, radians.
const DELTA: f64 = 1e-6;

/// `q` with the head turned to look at `target` (world): the optical axis through it when the
/// pan and tilt limits allow, else as near as the limits let the head turn. An error only for
/// a configuration the model refuses or a model without the head joints.
pub fn aim_head(
    robot: &RobotModel,
    q: &JointConfig,
    target: &Point3<f64>,
) -> Result<JointConfig, RobotModelError> {
    let limits = |name: &str| {
        let description = robot.description();
        description
            .joint_index(name)
            .map(|i| {
                description.joints[i]
                    .limits
                    .unwrap_or((-f64::MAX, f64::MAX))
            })
            .ok_or_else(|| RobotModelError::MissingJoint {
                joint: name.to_owned(),
                user: "head aiming",
            })
    };
    let (pan_limits, tilt_limits) = (limits(HEAD_PAN_JOINT)?, limits(HEAD_TILT_JOINT)?);
    let mut head = Vector2::new(q.get(HEAD_PAN_JOINT), q.get(HEAD_TILT_JOINT));
    let at = |head: &Vector2<f64>| {
        q.clone()
            .with(HEAD_PAN_JOINT, head.x)
            .with(HEAD_TILT_JOINT, head.y)
    };
    let off = |head: &Vector2<f64>| -> Result<Vector2<f64>, RobotModelError> {
        Ok(off_axis(
            &(robot.camera_pose(&at(head))?.inverse() * target),
        ))
    };
    for _ in 0..MAX_STEPS {
        let error = off(&head)?;
        if error.norm() < ON_AXIS {
            break;
        }
        let mut jacobian = Matrix2::zeros();
        for (k, (_, upper)) in [pan_limits, tilt_limits].into_iter().enumerate() {
            // Backwards at the upper limit: the model refuses a joint past it.
            let delta = if head[k] + DELTA <= upper {
                DELTA
            } else {
                -DELTA
            };
            let mut moved = head;
            moved[k] += delta;
            jacobian.set_column(k, &((off(&moved)? - error) / delta));
        }
        let Some(step) = jacobian.lu().solve(&error) else {
            break;
        };
        let next = Vector2::new(
            (head.x - step.x).clamp(pan_limits.0, pan_limits.1),
            (head.y - step.y).clamp(tilt_limits.0, tilt_limits.1),
        );
        if next == head {
            break;
        }
        head = next;
    }
    Ok(at(&head))
}

/// The angles of `p` (camera frame) off the optical axis: right of it and below it.
fn off_axis(p: &Point3<f64>) -> Vector2<f64> {
    Vector2::new(p.x.atan2(p.z), p.y.atan2(p.z))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn observe() -> JointConfig {
        JointConfig::new()
            .with("arm_lift_joint", 0.2)
            .with("wrist_flex_joint", -1.57)
            .with(HEAD_TILT_JOINT, -0.5)
    }

    #[test]
    fn the_aimed_camera_looks_straight_at_table_points_from_anywhere_the_base_stands() {
        let robot = RobotModel::hsrb();
        let stances = [
            observe(),
            observe()
                .with("base_x_joint", 0.3)
                .with("base_y_joint", -0.2)
                .with("base_yaw_joint", 0.8),
        ];
        let targets = [
            Point3::new(0.6, 0.3, 0.75),
            Point3::new(0.9, -0.3, 0.72),
            Point3::new(0.7, 0.0, 0.9),
        ];
        for q in &stances {
            for target in &targets {
                let aimed = aim_head(&robot, q, target).unwrap();
                let p = robot.camera_pose(&aimed).unwrap().inverse() * target;
                assert!(p.z > 0.0, "in front of the camera: {p:?}");
                assert!(
                    (p.x / p.z).abs() < 1e-6 && (p.y / p.z).abs() < 1e-6,
                    "{target:?} lies off the optical axis: {p:?}"
                );
                // Only the head moved.
                for (joint, value) in &q.values {
                    if joint != HEAD_PAN_JOINT && joint != HEAD_TILT_JOINT {
                        assert_eq!(aimed.get(joint), *value, "{joint}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_target_past_the_tilt_limit_gets_the_head_at_its_limit() {
        let robot = RobotModel::hsrb();
        let description = robot.description();
        let tilt = description.joint_index(HEAD_TILT_JOINT).unwrap();
        let (_, upper) = description.joints[tilt].limits.unwrap();
        // Straight above the head: looking up by more than the tilt's upper limit.
        let head = robot.camera_pose(&observe()).unwrap().translation.vector;
        let above = Point3::new(head.x + 0.05, head.y, head.z + 3.0);
        let aimed = aim_head(&robot, &observe(), &above).unwrap();
        assert!((aimed.get(HEAD_TILT_JOINT) - upper).abs() < 1e-12);
    }
}
