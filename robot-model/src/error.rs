//! Errors of loading a robot description and of evaluating it.

use std::path::PathBuf;

/// Everything that can go wrong loading a URDF or evaluating a configuration.
#[derive(Debug, thiserror::Error)]
pub enum RobotModelError {
    /// The URDF cannot be read, or is not URDF that `urdf-rs` parses.
    #[error("{file}: cannot read the URDF: {message}")]
    Urdf {
        /// The URDF file, or the name given to URDF text.
        file: PathBuf,
        /// The reader's or the parser's message.
        message: String,
    },
    /// A joint names a parent or child link the URDF does not define.
    #[error("{file}: joint `{joint}` names a missing {field} link `{link}`")]
    MissingLink {
        /// The URDF file, or the name given to URDF text.
        file: PathBuf,
        /// The joint that names the link.
        joint: String,
        /// `parent` or `child`.
        field: &'static str,
        /// The undefined link's name.
        link: String,
    },
    /// A link is the child of two joints: the links do not form a tree.
    #[error("{file}: link `{link}` is the child of more than one joint (`{first}`, `{second}`)")]
    SeveralParents {
        /// The URDF file, or the name given to URDF text.
        file: PathBuf,
        /// The link with two parent joints.
        link: String,
        /// The earlier joint in file order with it as child.
        first: String,
        /// The later one.
        second: String,
    },
    /// The joints form a loop: no link is free of a parent, or some joints are not reached
    /// from the root.
    #[error("{file}: the joints form a cycle through link `{link}`")]
    Cycle {
        /// The URDF file, or the name given to URDF text.
        file: PathBuf,
        /// A link on the loop.
        link: String,
    },
    /// Several links are no joint's child: a forest, not one robot.
    #[error("{file}: {count} root links ({roots}); a robot has exactly one")]
    Roots {
        /// The URDF file, or the name given to URDF text.
        file: PathBuf,
        /// How many root links there are (at least 2).
        count: usize,
        /// Their names, comma-separated.
        roots: String,
    },
    /// Two links or two joints share a name.
    #[error("{file}: duplicate {what} name `{name}`")]
    Duplicate {
        /// The URDF file, or the name given to URDF text.
        file: PathBuf,
        /// `link` or `joint`.
        what: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A joint type the kinematics cannot represent (floating, planar, spherical).
    #[error("{file}: joint `{joint}` has type `{joint_type}`, which is not supported (fixed, revolute, continuous, prismatic)")]
    UnsupportedJointType {
        /// The URDF file, or the name given to URDF text.
        file: PathBuf,
        /// The joint's name.
        joint: String,
        /// Its URDF type, lower case.
        joint_type: String,
    },
    /// A joint mimics an unknown or fixed joint, or one that mimics another itself (`k`
    /// propagates a mimic one level only).
    #[error(
        "{file}: joint `{joint}` mimics `{target}`, which is not a movable joint of this robot"
    )]
    BadMimic {
        /// The URDF file, or the name given to URDF text.
        file: PathBuf,
        /// The mimicking joint.
        joint: String,
        /// The joint it is to follow.
        target: String,
    },
    /// A joint's axis is not a finite non-zero direction, its limits are not an interval,
    /// or its origin is not finite.
    #[error("{file}: joint `{joint}` field `{field}`: {message}")]
    BadJointField {
        /// The URDF file, or the name given to URDF text.
        file: PathBuf,
        /// The joint's name.
        joint: String,
        /// `axis`, `limit` or `origin`.
        field: &'static str,
        /// What is wrong with the value.
        message: String,
    },
    /// A collision mesh is unusable: its path does not resolve, it is not STL, it cannot be
    /// read, or its vertices have no convex hull.
    #[error("{file}: link `{link}` collision mesh `{mesh}`: {message}")]
    Mesh {
        /// The URDF file, or the name given to URDF text.
        file: PathBuf,
        /// The link the mesh belongs to.
        link: String,
        /// The mesh file name as the URDF writes it.
        mesh: String,
        /// What went wrong.
        message: String,
    },
    /// A box, cylinder, capsule or sphere with a size that is not positive and finite.
    #[error("{file}: link `{link}` collision geometry: {message}")]
    Geometry {
        /// The URDF file, or the name given to URDF text.
        file: PathBuf,
        /// The link the geometry belongs to.
        link: String,
        /// Which size is bad, and its value.
        message: String,
    },
    /// A link that a query or a component needs is not in the model (its name).
    #[error("no link named `{0}`")]
    UnknownLink(String),
    /// A configuration names a joint the model does not have (its name).
    #[error("no joint named `{0}`")]
    UnknownJoint(String),
    /// A configuration gives a joint a NaN or infinite value.
    #[error("joint `{joint}`: value {value} is not finite")]
    NonFiniteJointValue {
        /// The joint's name.
        joint: String,
        /// The value given.
        value: f64,
    },
    /// A joint value, mimics applied, outside the joint's limits (by more than 1e-9); also a
    /// gripper opening outside the gripper's range.
    #[error("joint `{joint}`: value {value} is outside its limits [{lower}, {upper}]")]
    OutOfLimits {
        /// The joint's name, or `gripper opening`.
        joint: String,
        /// The value: radians or metres as the joint moves, metres for an opening.
        value: f64,
        /// The lower limit, in the value's unit.
        lower: f64,
        /// The upper limit, in the value's unit.
        upper: f64,
    },
    /// A joint that the IK or the gripper needs is missing (or, for the IK, fixed).
    #[error("the robot has no joint `{joint}`, which {user} needs")]
    MissingJoint {
        /// The joint needed.
        joint: String,
        /// Who needs it: `whole-body IK` or `the gripper`.
        user: &'static str,
    },
    /// The kinematics cannot be built or evaluated: `k` disagrees with the description or
    /// refuses the joint values, or an IK joint does not move the hand (the message).
    #[error("kinematics: {0}")]
    Kinematics(String),
}
