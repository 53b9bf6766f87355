//! Whole-body inverse kinematics of the HSR-B hand: base x, y, yaw plus arm lift, arm flex,
//! arm roll, wrist flex and wrist roll — 8 joints for a 6-D pose.
//!
//! Weighted damped least squares on an analytic geometric Jacobian of the serial chain from
//! the world to the palm, extracted once from the model. Joint limits are kept by locking a
//! joint that would leave its range and re-solving with the others; the two redundant
//! directions pull, in the Jacobian's nullspace, toward a posture preference (base near a
//! preferred pose, arm joints near the middle of their ranges). Seeded restarts cover the
//! arm's branches.

use nalgebra::{
    Isometry3, Matrix6, SMatrix, SVector, Translation3, Unit, UnitQuaternion, Vector3, Vector6,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::description::JointKind;
use crate::error::RobotModelError;
use crate::model::{JointConfig, RobotModel, HAND_LINK};

/// The joints the whole-body IK moves, in the order of its solution vector: the base's planar
/// joints, then the arm's.
pub const WHOLE_BODY_JOINTS: [&str; 8] = [
    "base_x_joint",
    "base_y_joint",
    "base_yaw_joint",
    "arm_lift_joint",
    "arm_flex_joint",
    "arm_roll_joint",
    "wrist_flex_joint",
    "wrist_roll_joint",
];
const BASE_JOINTS: usize = 3;
const SHOULDER: usize = 4; // arm_flex_joint

type Q = SVector<f64, 8>;
type Jacobian = SMatrix<f64, 6, 8>;

/// A planar base pose in the world.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BasePose {
    /// Position along world x, metres (`base_x_joint`).
    pub x: f64,
    /// Position along world y, metres (`base_y_joint`).
    pub y: f64,
    /// Heading about world z, radians (`base_yaw_joint`).
    pub yaw: f64,
}

/// Tuning of one solve. The defaults meet ≤ 1 mm and ≤ 0.5° with a wide margin.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IkOptions {
    /// Stop when the hand is this close (m).
    pub position_tolerance: f64,
    /// ... and this close in rotation (rad).
    pub orientation_tolerance: f64,
    /// Damped least-squares steps from each seed before the next seed is tried.
    pub max_iterations: usize,
    /// Seeds tried after the first before giving up.
    pub max_restarts: usize,
    /// Pull the base toward this pose (e.g. facing the table edge) in the nullspace.
    pub preferred_base: Option<BasePose>,
    /// Nullspace gain toward the preferred posture, per iteration (0 turns it off).
    pub posture_gain: f64,
    /// Warm start; also the values of all joints the IK does not move (head, hand).
    pub initial: Option<JointConfig>,
    /// Seed of the restarts' random draws.
    pub seed: u64,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self {
            position_tolerance: 1e-4,
            orientation_tolerance: 1e-3,
            max_iterations: 60,
            max_restarts: 30,
            preferred_base: None,
            posture_gain: 0.05,
            initial: None,
            seed: 0,
        }
    }
}

/// A solved configuration with its residual error.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct IkSolution {
    /// All joints: the solved eight plus the others from `IkOptions::initial`.
    pub config: JointConfig,
    /// Distance left between the palm and the target, metres.
    pub position_error: f64,
    /// Angle of the rotation left between the palm and the target, radians.
    pub orientation_error: f64,
    /// Descent steps over all the seeds tried.
    pub iterations: usize,
    /// Seeds tried before the one that converged (0: the first).
    pub restarts: usize,
}

/// Why no configuration reaches the target.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkFailure {
    /// The target has a NaN or infinite entry or a non-unit quaternion, or
    /// `IkOptions::initial` is not a valid configuration (the reason).
    #[error("invalid target: {0}")]
    InvalidTarget(String),
    /// The target is higher or lower than the palm can get with the arm lift's travel.
    #[error("target height {height:.3} m is outside the hand's reach [{min:.3}, {max:.3}] m")]
    OutOfReach {
        /// The target's world z, metres.
        height: f64,
        /// Lowest palm height the arm lift and the arm's length can give, metres.
        min: f64,
        /// Highest palm height the arm lift and the arm's length can give, metres.
        max: f64,
    },
    /// No seed converged, and the best one ends with an arm or wrist joint at a limit.
    #[error("joint `{joint}` stops at its limit; best residual {position_error:.4} m, {orientation_error:.4} rad")]
    JointLimits {
        /// The first of the arm and wrist joints at its limit.
        joint: String,
        /// The best seed's position residual, metres.
        position_error: f64,
        /// The best seed's rotation residual, radians.
        orientation_error: f64,
    },
    /// No seed converged within `max_iterations` steps, and the best one is not stopped by
    /// an arm or wrist joint's limit.
    #[error("no convergence after {restarts} restarts; best residual {position_error:.4} m, {orientation_error:.4} rad")]
    NoConvergence {
        /// Seeds tried after the first (`IkOptions::max_restarts`).
        restarts: usize,
        /// The best seed's position residual, metres.
        position_error: f64,
        /// The best seed's rotation residual, radians.
        orientation_error: f64,
    },
}

/// One joint of the world-to-palm chain.
#[derive(Debug, Clone)]
struct ChainJoint {
    origin: Isometry3<f64>,
    motion: Motion,
}

#[derive(Debug, Clone, Copy)]
enum Motion {
    /// Fixed, or a joint the IK holds at its initial value (baked into `origin`).
    None,
    Revolute {
        axis: Unit<Vector3<f64>>,
        variable: usize,
    },
    Prismatic {
        axis: Unit<Vector3<f64>>,
        variable: usize,
    },
}

/// Whole-body IK for the hand of a model with the [`WHOLE_BODY_JOINTS`].
pub struct WholeBodyIk<'m> {
    model: &'m RobotModel,
    lower: Q,
    upper: Q,
    /// Index of each variable in the model's joints.
    joint_ids: [usize; 8],
    /// Joints past the shoulder sum to at most this distance from it (m).
    reach: f64,
}

impl<'m> WholeBodyIk<'m> {
    /// Finds the [`WHOLE_BODY_JOINTS`] and `hand_palm_link` in `model`; an error when a joint
    /// is missing or fixed, the hand link is missing, or a joint does not move the hand.
    pub fn new(model: &'m RobotModel) -> Result<Self, RobotModelError> {
        let description = model.description();
        let mut joint_ids = [0; 8];
        let mut lower = Q::zeros();
        let mut upper = Q::zeros();
        for (i, name) in WHOLE_BODY_JOINTS.iter().enumerate() {
            let id = description
                .joint_index(name)
                .filter(|&id| description.joints[id].kind != JointKind::Fixed)
                .ok_or(RobotModelError::MissingJoint {
                    joint: (*name).to_owned(),
                    user: "whole-body IK",
                })?;
            joint_ids[i] = id;
            let (lo, hi) = description.joints[id]
                .limits
                .unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
            lower[i] = lo;
            upper[i] = hi;
        }
        let hand = description
            .link_index(HAND_LINK)
            .ok_or_else(|| RobotModelError::UnknownLink(HAND_LINK.to_owned()))?;
        let path = description.path_to(hand);
        for id in joint_ids {
            if !path.contains(&id) {
                return Err(RobotModelError::Kinematics(format!(
                    "`{}` does not move `{HAND_LINK}`",
                    description.joints[id].name
                )));
            }
        }
        let shoulder_at = path
            .iter()
            .position(|&j| j == joint_ids[SHOULDER])
            .unwrap_or(0);
        let reach = path[shoulder_at + 1..]
            .iter()
            .map(|&j| description.joints[j].origin.translation.vector.norm())
            .sum();
        Ok(Self {
            model,
            lower,
            upper,
            joint_ids,
            reach,
        })
    }

    /// The world-to-palm chain with every joint but the eight frozen at `values`.
    fn chain(&self, values: &[f64]) -> Vec<ChainJoint> {
        let description = self.model.description();
        let hand = description.link_index(HAND_LINK).unwrap_or(0);
        let mut chain: Vec<ChainJoint> = Vec::new();
        let mut pending = Isometry3::identity();
        for joint_id in description.path_to(hand) {
            let joint = &description.joints[joint_id];
            let variable = self.joint_ids.iter().position(|&id| id == joint_id);
            let motion = match (variable, joint.kind) {
                (Some(variable), JointKind::Revolute { axis }) => {
                    Motion::Revolute { axis, variable }
                }
                (Some(variable), JointKind::Prismatic { axis }) => {
                    Motion::Prismatic { axis, variable }
                }
                _ => Motion::None,
            };
            match motion {
                Motion::None => pending *= joint.transform(values[joint_id]),
                _ => {
                    chain.push(ChainJoint {
                        origin: pending * joint.origin,
                        motion,
                    });
                    pending = Isometry3::identity();
                }
            }
        }
        chain.push(ChainJoint {
            origin: pending,
            motion: Motion::None,
        });
        chain
    }

    /// Solves for a world-frame palm pose.
    pub fn solve(
        &self,
        target: &Isometry3<f64>,
        options: &IkOptions,
    ) -> Result<IkSolution, IkFailure> {
        check_target(target)?;
        let initial = options.initial.clone().unwrap_or_default();
        let values = self
            .model
            .joint_values(&initial)
            .map_err(|e| IkFailure::InvalidTarget(format!("initial configuration: {e}")))?;
        let chain = self.chain(&values);
        let (min, max) = self.height_range(&chain);
        let height = target.translation.z;
        if height < min || height > max {
            return Err(IkFailure::OutOfReach { height, min, max });
        }
        let preferred = self.preferred_posture(options);
        let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
        let warm = options.initial.as_ref().map(|_| self.variables_of(&values));
        let mut best: Option<(Q, f64, f64)> = None;
        let mut iterations = 0;
        for restart in 0..=options.max_restarts {
            let seed = match (restart, warm) {
                (0, Some(warm)) => warm,
                _ => self.seed(&chain, target, restart, &mut rng),
            };
            let (q, position_error, orientation_error, used) =
                self.descend(&chain, target, seed, &preferred, options);
            iterations += used;
            if position_error <= options.position_tolerance
                && orientation_error <= options.orientation_tolerance
            {
                let mut config = initial;
                for (name, value) in WHOLE_BODY_JOINTS.iter().zip(q.iter()) {
                    config.set(name, *value);
                }
                return Ok(IkSolution {
                    config,
                    position_error,
                    orientation_error,
                    iterations,
                    restarts: restart,
                });
            }
            let score = position_error + 0.1 * orientation_error;
            if best.is_none_or(|(_, p, o)| score < p + 0.1 * o) {
                best = Some((q, position_error, orientation_error));
            }
        }
        let (q, position_error, orientation_error) =
            best.unwrap_or((Q::zeros(), f64::INFINITY, f64::INFINITY));
        let at_limit = (0..8).find(|&i| {
            (self.lower[i].is_finite() && q[i] <= self.lower[i] + 1e-9)
                || (self.upper[i].is_finite() && q[i] >= self.upper[i] - 1e-9)
        });
        Err(match at_limit {
            Some(i) if i >= BASE_JOINTS => IkFailure::JointLimits {
                joint: WHOLE_BODY_JOINTS[i].to_owned(),
                position_error,
                orientation_error,
            },
            _ => IkFailure::NoConvergence {
                restarts: options.max_restarts,
                position_error,
                orientation_error,
            },
        })
    }

    /// The palm pose and the world-frame Jacobian (rows: linear, angular) at `q`.
    fn forward(&self, chain: &[ChainJoint], q: &Q) -> (Isometry3<f64>, Jacobian) {
        let mut pose = Isometry3::identity();
        let mut axes = [(Vector3::zeros(), Vector3::zeros(), false); 8];
        for joint in chain {
            pose *= joint.origin;
            match joint.motion {
                Motion::None => {}
                Motion::Revolute { axis, variable } => {
                    axes[variable] = (
                        pose.rotation * axis.into_inner(),
                        pose.translation.vector,
                        true,
                    );
                    pose *= UnitQuaternion::from_axis_angle(&axis, q[variable]);
                }
                Motion::Prismatic { axis, variable } => {
                    axes[variable] = (
                        pose.rotation * axis.into_inner(),
                        pose.translation.vector,
                        false,
                    );
                    pose *= Translation3::from(axis.into_inner() * q[variable]);
                }
            }
        }
        let end = pose.translation.vector;
        let mut jacobian = Jacobian::zeros();
        for (i, (axis, point, revolute)) in axes.iter().enumerate() {
            let (linear, angular) = if *revolute {
                (axis.cross(&(end - point)), *axis)
            } else {
                (*axis, Vector3::zeros())
            };
            jacobian.fixed_view_mut::<3, 1>(0, i).copy_from(&linear);
            jacobian.fixed_view_mut::<3, 1>(3, i).copy_from(&angular);
        }
        (pose, jacobian)
    }

    /// Damped least-squares descent from `q`; returns the end point and its errors.
    fn descend(
        &self,
        chain: &[ChainJoint],
        target: &Isometry3<f64>,
        mut q: Q,
        preferred: &Preference,
        options: &IkOptions,
    ) -> (Q, f64, f64, usize) {
        const MAX_STEP: f64 = 0.25;
        for iteration in 0..options.max_iterations {
            let (pose, jacobian) = self.forward(chain, &q);
            let error = pose_error(&pose, target);
            let errors = (
                error.fixed_rows::<3>(0).norm(),
                error.fixed_rows::<3>(3).norm(),
            );
            if errors.0 <= options.position_tolerance && errors.1 <= options.orientation_tolerance {
                return (q, errors.0, errors.1, iteration);
            }
            let posture = preferred.pull(&q) * options.posture_gain;
            let mut free = Q::repeat(1.0);
            let mut step = Q::zeros();
            // Lock joints that the step would push out of range and solve again without them.
            for _ in 0..3 {
                step = damped_step(&jacobian, &error, &posture, &free);
                let largest = step.amax();
                if largest > MAX_STEP {
                    step *= MAX_STEP / largest;
                }
                let mut locked_any = false;
                for i in 0..8 {
                    let next = q[i] + step[i];
                    if free[i] > 0.0 && (next < self.lower[i] || next > self.upper[i]) {
                        free[i] = 0.0;
                        locked_any = true;
                    }
                }
                if !locked_any {
                    break;
                }
            }
            q += step;
            for i in 0..8 {
                q[i] = q[i].clamp(self.lower[i], self.upper[i]);
            }
            q[2] = wrap_angle(q[2]);
        }
        let (pose, _) = self.forward(chain, &q);
        let error = pose_error(&pose, target);
        (
            q,
            error.fixed_rows::<3>(0).norm(),
            error.fixed_rows::<3>(3).norm(),
            options.max_iterations,
        )
    }

    /// The lowest and highest palm heights any configuration reaches.
    fn height_range(&self, chain: &[ChainJoint]) -> (f64, f64) {
        let shoulder_height = |lift: f64| {
            let mut pose = Isometry3::identity();
            for joint in chain {
                pose *= joint.origin;
                match joint.motion {
                    Motion::Revolute { variable, .. } if variable == SHOULDER => {
                        return pose.translation.z
                    }
                    Motion::Prismatic { axis, variable } => {
                        pose *= Translation3::from(
                            axis.into_inner() * if variable == 3 { lift } else { 0.0 },
                        )
                    }
                    _ => {}
                }
            }
            pose.translation.z
        };
        let (low, high) = (
            shoulder_height(self.lower[3]),
            shoulder_height(self.upper[3]),
        );
        (low.min(high) - self.reach, low.max(high) + self.reach)
    }

    fn variables_of(&self, values: &[f64]) -> Q {
        Q::from_fn(|i, _| values[self.joint_ids[i]])
    }

    fn preferred_posture(&self, options: &IkOptions) -> Preference {
        let mut target = Q::zeros();
        let mut weight = Q::zeros();
        if let Some(base) = options.preferred_base {
            target
                .fixed_rows_mut::<3>(0)
                .copy_from(&Vector3::new(base.x, base.y, base.yaw));
            weight.fixed_rows_mut::<3>(0).fill(1.0);
        }
        for i in BASE_JOINTS..8 {
            if self.lower[i].is_finite() && self.upper[i].is_finite() {
                target[i] = 0.5 * (self.lower[i] + self.upper[i]);
                weight[i] = 1.0;
            }
        }
        Preference { target, weight }
    }

    /// Restart 0 places the base so that a canonical arm posture puts the palm on the
    /// target; later restarts perturb posture and heading at random.
    fn seed(
        &self,
        chain: &[ChainJoint],
        target: &Isometry3<f64>,
        restart: usize,
        rng: &mut ChaCha8Rng,
    ) -> Q {
        use std::f64::consts::FRAC_PI_2;
        let approach = target.rotation * Vector3::z();
        let wrist_flex = if approach.z < -0.5 {
            -FRAC_PI_2
        } else if approach.z > 0.5 {
            1.2
        } else {
            0.0
        };
        let mut q = Q::from_column_slice(&[0.0, 0.0, 0.0, 0.3, -FRAC_PI_2, 0.0, wrist_flex, 0.0]);
        let mut heading_noise = 0.0;
        if restart > 0 {
            q[3] = rng.random_range(self.lower[3]..=self.upper[3]);
            q[4] = rng.random_range(-2.4..-0.3);
            q[5] = rng.random_range(-1.5..1.5);
            q[6] = rng.random_range(-1.8..1.1);
            q[7] = rng.random_range(-1.8..3.5);
            heading_noise = rng.random_range(-1.0..1.0);
        }
        // Heading: line up the horizontal approach (or, top-down, the hand's x axis).
        let (hand, _) = self.forward(chain, &q);
        let pick = |r: &UnitQuaternion<f64>| {
            let a = r * Vector3::z();
            if a.xy().norm() > 0.3 {
                a.xy()
            } else {
                (r * Vector3::x()).xy()
            }
        };
        let (want, have) = (pick(&target.rotation), pick(&hand.rotation));
        let yaw = wrap_angle(want.y.atan2(want.x) - have.y.atan2(have.x) + heading_noise);
        q[2] = yaw;
        let (turned, _) = self.forward(chain, &q);
        let offset = target.translation.vector - turned.translation.vector;
        q[0] = (q[0] + offset.x).clamp(self.lower[0], self.upper[0]);
        q[1] = (q[1] + offset.y).clamp(self.lower[1], self.upper[1]);
        q[3] = (q[3] + offset.z).clamp(self.lower[3], self.upper[3]);
        q
    }
}

/// Where the nullspace pulls, and how much per joint.
struct Preference {
    target: Q,
    weight: Q,
}

impl Preference {
    fn pull(&self, q: &Q) -> Q {
        let mut pull = (self.target - q).component_mul(&self.weight);
        pull[2] = wrap_angle(pull[2]);
        pull
    }
}

/// `dq = F Jᵀ (J F Jᵀ + λ²)⁻¹ e + (I − F Jᵀ (J F Jᵀ + λ²)⁻¹ J) F z`, F the free joints.
fn damped_step(jacobian: &Jacobian, error: &Vector6<f64>, posture: &Q, free: &Q) -> Q {
    let jf = jacobian * SMatrix::<f64, 8, 8>::from_diagonal(free);
    let damping = 1e-6 + 1e-2 * error.norm_squared();
    let a = jf * jf.transpose() + Matrix6::identity() * damping;
    let Some(cholesky) = a.cholesky() else {
        return Q::zeros();
    };
    let z = posture.component_mul(free);
    let task = jf.transpose() * cholesky.solve(error);
    let null = z - jf.transpose() * cholesky.solve(&(jf * z));
    task + null
}

/// Linear error, then the rotation vector taking `pose` to `target`, both in the world.
fn pose_error(pose: &Isometry3<f64>, target: &Isometry3<f64>) -> Vector6<f64> {
    let linear = target.translation.vector - pose.translation.vector;
    let angular = (target.rotation * pose.rotation.inverse()).scaled_axis();
    Vector6::new(
        linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
    )
}

fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let wrapped = (angle + PI).rem_euclid(TAU) - PI;
    if wrapped.is_finite() {
        wrapped
    } else {
        0.0
    }
}

fn check_target(target: &Isometry3<f64>) -> Result<(), IkFailure> {
    let t = target.translation.vector;
    let q = target.rotation.quaternion().coords;
    if !t.iter().chain(q.iter()).all(|v| v.is_finite()) {
        return Err(IkFailure::InvalidTarget(format!(
            "pose has a non-finite component: translation {t:?}, quaternion {q:?}"
        )));
    }
    if (q.norm() - 1.0).abs() > 1e-6 {
        return Err(IkFailure::InvalidTarget(format!(
            "rotation quaternion has norm {}",
            q.norm()
        )));
    }
    Ok(())
}
