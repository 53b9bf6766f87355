//! The loaded robot: named joint configurations and forward kinematics.
//!
//! FK for callers goes through the `k` chain built from the URDF (mimic joints follow their
//! leader through `k`'s checked setter). The collision checker and the IK evaluate the same
//! tree without `k`'s locks through [`RobotModel::link_poses`]; a test holds the two equal.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Mutex;

use nalgebra::Isometry3;
use rand::Rng;

use crate::description::{Description, JointKind, PackageMap};
use crate::error::RobotModelError;
use crate::k_convert::isometry_from_k;

/// The HSR-B description that ships with this crate.
pub const HSRB_URDF: &str = include_str!("../urdf/hsrb.urdf");
/// The head camera's optical frame (OpenCV: x right, y down, z forward).
pub const CAMERA_LINK: &str = "head_rgbd_sensor_link";
/// The hand frame; +z is the approach axis, the fingers close along y.
pub const HAND_LINK: &str = "hand_palm_link";
/// The hand's motor joint: it opens and closes the fingers (the finger joints mimic it).
pub const MOTOR_JOINT: &str = "hand_motor_joint";

/// Joint values by joint name; joints left out are at 0. Values given for mimic joints are
/// ignored: they follow their leader.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JointConfig {
    /// Value per joint name: radians for revolute joints, metres for prismatic ones.
    pub values: BTreeMap<String, f64>,
}

impl JointConfig {
    /// An empty configuration: every joint at 0.
    pub fn new() -> Self {
        Self::default()
    }

    /// [`JointConfig::set`], returning the configuration for chaining.
    pub fn with(mut self, joint: &str, value: f64) -> Self {
        self.set(joint, value);
        self
    }

    /// Sets `joint` to `value` (radians or metres), replacing an earlier value; the name is
    /// checked only when a model evaluates the configuration.
    pub fn set(&mut self, joint: &str, value: f64) {
        self.values.insert(joint.to_owned(), value);
    }

    /// The value of `joint`; 0 when it is not set.
    pub fn get(&self, joint: &str) -> f64 {
        self.values.get(joint).copied().unwrap_or(0.0)
    }
}

/// A robot description with its `k` chain.
pub struct RobotModel {
    description: Description,
    chain: Mutex<k::Chain<f64>>,
    /// For each movable `k` joint (in `k`'s order), its index in `description.joints`.
    k_order: Vec<usize>,
}

impl RobotModel {
    /// The built-in HSR-B (`urdf/hsrb.urdf`), with base joints `base_x_joint`,
    /// `base_y_joint`, `base_yaw_joint`.
    pub fn hsrb() -> Self {
        Self::from_urdf_str(
            HSRB_URDF,
            Path::new("robot-model/urdf/hsrb.urdf"),
            Path::new("."),
            &PackageMap::new(),
        )
        .unwrap_or_else(|e| unreachable!("the built-in URDF is checked by the tests: {e}"))
    }

    /// Any URDF file; `package://` mesh paths resolve through `packages`.
    pub fn from_urdf(path: &Path, packages: &PackageMap) -> Result<Self, RobotModelError> {
        Self::from_description(Description::from_file(path, packages)?)
    }

    /// URDF text; `file` names it in errors and `dir` anchors relative mesh paths.
    pub fn from_urdf_str(
        text: &str,
        file: &Path,
        dir: &Path,
        packages: &PackageMap,
    ) -> Result<Self, RobotModelError> {
        Self::from_description(Description::from_str(text, file, dir, packages)?)
    }

    fn from_description(description: Description) -> Result<Self, RobotModelError> {
        // Safe now: every link, parent and mimic target exists and the tree has one root.
        let chain = k::Chain::<f64>::from(&description.urdf);
        let k_order = chain
            .iter_joints()
            .map(|joint| {
                description.joint_index(&joint.name).ok_or_else(|| {
                    RobotModelError::Kinematics(format!(
                        "k joint `{}` is not in the URDF",
                        joint.name
                    ))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            description,
            chain: Mutex::new(chain),
            k_order,
        })
    }

    /// The checked description: links, joints in parent-before-child order, collision shapes.
    pub fn description(&self) -> &Description {
        &self.description
    }

    /// Names of all links in URDF order, which [`RobotModel::link_poses`] indexes by.
    pub fn link_names(&self) -> impl Iterator<Item = &str> {
        self.description.links.iter().map(|l| l.name.as_str())
    }

    /// One value per joint of the description (fixed joints 0, mimics from their leader),
    /// checked against names, finiteness and limits.
    pub fn joint_values(&self, q: &JointConfig) -> Result<Vec<f64>, RobotModelError> {
        let joints = &self.description.joints;
        let mut values = vec![0.0; joints.len()];
        for (name, &value) in &q.values {
            let index = self
                .description
                .joint_index(name)
                .ok_or_else(|| RobotModelError::UnknownJoint(name.clone()))?;
            if !value.is_finite() {
                return Err(RobotModelError::NonFiniteJointValue {
                    joint: name.clone(),
                    value,
                });
            }
            if joints[index].kind != JointKind::Fixed && joints[index].mimic.is_none() {
                values[index] = value;
            }
        }
        for (index, joint) in joints.iter().enumerate() {
            if let Some(mimic) = joint.mimic {
                values[index] = mimic.multiplier * values[mimic.joint] + mimic.offset;
            }
            if let Some((lower, upper)) = joint.limits {
                let value = values[index];
                // A hair of slack for values computed in floating point (mimics, IK clamps).
                if value < lower - 1e-9 || value > upper + 1e-9 {
                    return Err(RobotModelError::OutOfLimits {
                        joint: joint.name.clone(),
                        value,
                        lower,
                        upper,
                    });
                }
            }
        }
        Ok(values)
    }

    /// The world pose of `link` at `q`, through `k`.
    pub fn fk_link(&self, q: &JointConfig, link: &str) -> Result<Isometry3<f64>, RobotModelError> {
        let values = self.joint_values(q)?;
        if link == self.description.links[self.description.root].name {
            return Ok(Isometry3::identity());
        }
        let chain = self
            .chain
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        let positions: Vec<f64> = self.k_order.iter().map(|&j| values[j]).collect();
        chain
            .set_joint_positions(&positions)
            .map_err(|e| RobotModelError::Kinematics(e.to_string()))?;
        chain.update_transforms();
        let node = chain
            .find_link(link)
            .ok_or_else(|| RobotModelError::UnknownLink(link.to_owned()))?;
        let pose = node
            .world_transform()
            .ok_or_else(|| RobotModelError::Kinematics(format!("no transform for `{link}`")))?;
        Ok(isometry_from_k(&pose))
    }

    /// The head camera's optical frame in the world.
    pub fn camera_pose(&self, q: &JointConfig) -> Result<Isometry3<f64>, RobotModelError> {
        self.fk_link(q, CAMERA_LINK)
    }

    /// World poses of all links (indexed like `description().links`) from joint values as
    /// returned by [`RobotModel::joint_values`].
    pub fn link_poses(&self, values: &[f64]) -> Vec<Isometry3<f64>> {
        let mut poses = vec![Isometry3::identity(); self.description.links.len()];
        for (joint, &value) in self.description.joints.iter().zip(values) {
            poses[joint.child] = poses[joint.parent] * joint.transform(value);
        }
        poses
    }

    /// A configuration drawn uniformly within the joint limits (continuous joints in
    /// [-π, π]), redrawn until the mimic joints are within theirs too.
    pub fn random_config<R: Rng>(&self, rng: &mut R) -> JointConfig {
        let mut q = JointConfig::new();
        for _ in 0..100 {
            for joint in &self.description.joints {
                if joint.kind == JointKind::Fixed || joint.mimic.is_some() {
                    continue;
                }
                let (lower, upper) = joint
                    .limits
                    .unwrap_or((-std::f64::consts::PI, std::f64::consts::PI));
                q.set(&joint.name, rng.random_range(lower..=upper));
            }
            if self.joint_values(&q).is_ok() {
                break;
            }
        }
        q
    }

    /// World poses of all links by name.
    pub fn fk_all(
        &self,
        q: &JointConfig,
    ) -> Result<BTreeMap<String, Isometry3<f64>>, RobotModelError> {
        let poses = self.link_poses(&self.joint_values(q)?);
        Ok(self.link_names().map(str::to_owned).zip(poses).collect())
    }
}
