//! The Toyota HSR-B for densegrasp: its URDF, forward kinematics, whole-body inverse
//! kinematics of the hand, collision checking and the gripper model.
//!
//! All poses are `nalgebra::Isometry3<f64>` (nalgebra 0.34) in metres and radians; the world
//! frame is the root of the built-in URDF (`world`), with the base on planar joints
//! `base_x_joint`, `base_y_joint`, `base_yaw_joint`.
//!
//! ```
//! use densegrasp_core::Table;
//! use nalgebra::{Translation3, Vector2};
//! use robot_model::{CollisionModel, Environment, Gripper, IkOptions, JointConfig, RobotModel, WholeBodyIk};
//!
//! let robot = RobotModel::hsrb();
//! let q = JointConfig::new().with("arm_lift_joint", 0.2).with("arm_flex_joint", -1.0);
//! let hand = robot.fk_link(&q, "hand_palm_link").unwrap();
//! let _camera = robot.camera_pose(&q).unwrap(); // optical frame, z forward
//!
//! // Reach the same hand pose again from scratch.
//! let ik = WholeBodyIk::new(&robot).unwrap();
//! let solution = ik.solve(&hand, &IkOptions::default()).unwrap();
//! assert!(solution.position_error < 1e-3);
//!
//! // Nothing but a table far away: free.
//! let table = Table { top: Translation3::new(3.0, 0.0, 0.72).into(), half_extents: Vector2::new(0.4, 0.6), thickness: 0.72 };
//! let env = Environment { table: Some(table), ..Environment::default() };
//! let collision = CollisionModel::hsrb(&robot);
//! assert!(collision.check(&solution.config, &env).unwrap().is_none());
//!
//! // The hand alone, 8 cm open, in the palm frame.
//! let gripper = Gripper::hsrb();
//! assert!(gripper.shapes(0.08).unwrap().len() >= 5);
//! ```

#![warn(missing_docs)]

pub mod bench;
mod collision;
mod description;
mod error;
mod gripper;
mod head;
mod ik;
mod k_convert;
mod model;
mod stl;

pub use collision::{
    swept_hand_motion, Collider, CollisionModel, CollisionReport, Contact, Environment,
    SweepFailure, SweepOptions, SweptMotion, HSRB_ALLOWED_PAIRS,
};
pub use description::{JointKind, PackageMap};
pub use error::RobotModelError;
pub use gripper::{Gripper, HandShapes};
pub use head::{aim_head, HEAD_PAN_JOINT, HEAD_TILT_JOINT};
pub use ik::{BasePose, IkFailure, IkOptions, IkSolution, WholeBodyIk, WHOLE_BODY_JOINTS};
pub use model::{JointConfig, RobotModel, CAMERA_LINK, HAND_LINK, HSRB_URDF, MOTOR_JOINT};
