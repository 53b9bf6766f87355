//! Errors of loading a robot description and of evaluating it.

use std::path::PathBuf;

/// Everything that can go wrong loading a URDF or evaluating a configuration.
#[derive(Debug, thiserror::Error)]
pub enum RobotModelError {
    #[error("{file}: cannot read the URDF: {message}")]
    Urdf { file: PathBuf, message: String },
    #[error("{file}: joint `{joint}` names a missing {field} link `{link}`")]
    MissingLink {
        file: PathBuf,
        joint: String,
        field: &'static str,
        link: String,
    },
    #[error("{file}: link `{link}` is the child of more than one joint (`{first}`, `{second}`)")]
    SeveralParents {
        file: PathBuf,
        link: String,
        first: String,
        second: String,
    },
    #[error("{file}: the joints form a cycle through link `{link}`")]
    Cycle { file: PathBuf, link: String },
    #[error("{file}: {count} root links ({roots}); a robot has exactly one")]
    Roots {
        file: PathBuf,
        count: usize,
        roots: String,
    },
    #[error("{file}: duplicate {what} name `{name}`")]
    Duplicate {
        file: PathBuf,
        what: &'static str,
        name: String,
    },
    #[error("{file}: joint `{joint}` has type `{joint_type}`, which is not supported (fixed, revolute, continuous, prismatic)")]
    UnsupportedJointType {
        file: PathBuf,
        joint: String,
        joint_type: String,
    },
    #[error(
        "{file}: joint `{joint}` mimics `{target}`, which is not a movable joint of this robot"
    )]
    BadMimic {
        file: PathBuf,
        joint: String,
        target: String,
    },
    #[error("{file}: joint `{joint}` field `{field}`: {message}")]
    BadJointField {
        file: PathBuf,
        joint: String,
        field: &'static str,
        message: String,
    },
    #[error("{file}: link `{link}` collision mesh `{mesh}`: {message}")]
    Mesh {
        file: PathBuf,
        link: String,
        mesh: String,
        message: String,
    },
    #[error("{file}: link `{link}` collision geometry: {message}")]
    Geometry {
        file: PathBuf,
        link: String,
        message: String,
    },
    #[error("no link named `{0}`")]
    UnknownLink(String),
    #[error("no joint named `{0}`")]
    UnknownJoint(String),
    #[error("joint `{joint}`: value {value} is not finite")]
    NonFiniteJointValue { joint: String, value: f64 },
    #[error("joint `{joint}`: value {value} is outside its limits [{lower}, {upper}]")]
    OutOfLimits {
        joint: String,
        value: f64,
        lower: f64,
        upper: f64,
    },
    #[error("the robot has no joint `{joint}`, which {user} needs")]
    MissingJoint { joint: String, user: &'static str },
    #[error("kinematics: {0}")]
    Kinematics(String),
}
