//! Checking a straight-line hand motion (approach, lift) for collisions between samples too.
//!
//! The hand's line is sampled, each sample solved by the whole-body IK warm-started from the
//! previous one, and the robot is assumed to move joint-linearly between samples. With the
//! lever arms of [`CollisionModel`] that motion moves no point of any link farther than a
//! bound `D`; so a point is never farther than `D / 2` from where it was at one of the two
//! samples. Samples are refined until `D ≤ max_displacement` for every pair of neighbours,
//! and each sample is checked with a margin of `clearance + max_displacement / 2`: the whole
//! continuous motion then keeps `clearance` from the environment.

use nalgebra::{Translation3, Vector3};

use super::{CollisionModel, CollisionReport, Environment};
use crate::error::RobotModelError;
use crate::ik::{IkFailure, IkOptions, WholeBodyIk};
use crate::model::{JointConfig, HAND_LINK};

/// How finely [`swept_hand_motion`] samples a motion and the clearance it keeps.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOptions {
    /// Distance kept from the environment along the whole motion (m).
    pub clearance: f64,
    /// Largest movement of any link point between two samples (m).
    pub max_displacement: f64,
    /// Give up rather than sample more finely than this many samples.
    pub max_samples: usize,
    /// Per-sample IK settings (the warm start is set by the sweep).
    pub ik: IkOptions,
}

impl Default for SweepOptions {
    fn default() -> Self {
        Self {
            clearance: 0.01,
            max_displacement: 0.01,
            max_samples: 5000,
            ik: IkOptions {
                max_restarts: 0,
                posture_gain: 0.0,
                ..IkOptions::default()
            },
        }
    }
}

/// The checked motion: configurations along the line, start first.
#[derive(Debug, Clone)]
pub struct SweptMotion {
    /// Whole-robot configurations along the line, the start first and the end last.
    pub configs: Vec<JointConfig>,
    /// The largest displacement bound between consecutive samples (m).
    pub max_displacement: f64,
}

/// Why [`swept_hand_motion`] finds no collision-free straight motion.
#[derive(Debug, thiserror::Error)]
pub enum SweepFailure {
    /// The model rejects the start configuration (unknown joint, value not finite or out of
    /// limits) or a solved one, or cannot place the hand at the start.
    #[error("the start configuration: {0}")]
    Model(#[from] RobotModelError),
    /// The IK, warm-started from the previous sample, does not reach the hand pose of a
    /// sample.
    #[error("no IK solution at {fraction:.3} of the motion: {failure}")]
    Ik {
        /// How far along the motion the sample lies, 0 (start) to 1 (end).
        fraction: f64,
        /// Why the IK failed there.
        failure: IkFailure,
    },
    /// A sample touches itself, or comes within `clearance + max_displacement / 2` of the
    /// environment.
    #[error("collision at {fraction:.3} of the motion: {report:?}")]
    Collision {
        /// How far along the motion the sample lies, 0 (start) to 1 (end).
        fraction: f64,
        /// Everything the sample touches.
        report: CollisionReport,
    },
    /// Keeping the displacement between samples within `max_displacement` needs more than
    /// `max_samples` samples, the number it holds.
    #[error("the motion needs more than {0} samples (the IK jumps between branches)")]
    TooManySamples(usize),
}

/// Moves the hand from its pose at `start` by `translation` (world frame, orientation kept)
/// and checks the whole motion against `env` and self-collision.
pub fn swept_hand_motion(
    collision: &CollisionModel,
    ik: &WholeBodyIk,
    start: &JointConfig,
    translation: &Vector3<f64>,
    env: &Environment,
    options: &SweepOptions,
) -> Result<SweptMotion, SweepFailure> {
    let model = collision.model();
    let hand_start = model.fk_link(start, HAND_LINK)?;
    let mut previous = (start.clone(), model.joint_values(start)?);
    // Any point between two samples is within max_displacement / 2 of one of them.
    let margin = options.clearance + options.max_displacement / 2.0;
    let check = |values: &[f64], fraction: f64| match collision.check_values(values, env, margin) {
        Some(report) => Err(SweepFailure::Collision { fraction, report }),
        None => Ok(()),
    };
    check(&previous.1, 0.0)?;
    let length = translation.norm();
    let mut configs = vec![start.clone()];
    let mut worst = 0.0_f64;
    let mut done = 0.0;
    let mut step = if length > 0.0 {
        (options.max_displacement / length).min(1.0)
    } else {
        1.0
    };
    while done < 1.0 {
        if configs.len() >= options.max_samples {
            return Err(SweepFailure::TooManySamples(options.max_samples));
        }
        let fraction = (done + step).min(1.0);
        let target = Translation3::from(translation * fraction) * hand_start;
        let ik_options = IkOptions {
            initial: Some(previous.0.clone()),
            ..options.ik.clone()
        };
        let solution = ik
            .solve(&target, &ik_options)
            .map_err(|failure| SweepFailure::Ik { fraction, failure })?;
        let values = model.joint_values(&solution.config)?;
        let displacement = collision.displacement_bound(&previous.1, &values);
        if displacement > options.max_displacement && step > 1.0 / options.max_samples as f64 {
            step /= 2.0;
            continue;
        }
        if displacement > options.max_displacement {
            return Err(SweepFailure::TooManySamples(options.max_samples));
        }
        check(&values, fraction)?;
        worst = worst.max(displacement);
        configs.push(solution.config.clone());
        previous = (solution.config, values);
        done = fraction;
    }
    Ok(SweptMotion {
        configs,
        max_displacement: worst,
    })
}
