//! Palm motions as functions of time: smooth straight moves (pre-grasp → grasp, the lift) and
//! the ACRONYM-style shake, one full oscillation along each of x, y, z and about each, world
//! axes through the pad midpoint. Each oscillation is `A·(1 − cos ωt)`: it starts and ends at
//! rest and reaches ±A·ω², so the configured acceleration is met in both directions.

use std::f64::consts::PI;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// A palm motion of known duration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motion {
    /// From one pose to another along a straight line (and the shortest turn), with a
    /// half-cosine speed profile.
    Move {
        /// Palm pose at the start (world).
        from: Isometry3<f64>,
        /// Palm pose at the end (world).
        to: Isometry3<f64>,
        /// Seconds.
        duration: f64,
    },
    /// One oscillation of the palm about its pose `base`.
    Oscillate {
        /// Palm pose at rest (world).
        base: Isometry3<f64>,
        /// The point turns are about (world).
        pivot: Point3<f64>,
        /// World direction moved along or turned about.
        axis: Vector3<f64>,
        /// A turn about `axis` through `pivot` (else a translation along `axis`).
        turn: bool,
        /// Metres, or radians for a turn: the offset swings from 0 to twice this and back.
        amplitude: f64,
        /// Seconds.
        period: f64,
    },
}

impl Motion {
    /// A move at `peak_speed` m/s at most (at least one timestep long when `from` = `to`).
    pub fn straight(from: Isometry3<f64>, to: Isometry3<f64>, peak_speed: f64) -> Self {
        // The half-cosine profile peaks at π/2 times the mean speed.
        let length = (to.translation.vector - from.translation.vector).norm();
        Self::Move {
            from,
            to,
            duration: (0.5 * PI * length / peak_speed).max(1e-3),
        }
    }

    /// Seconds the motion takes.
    pub fn duration(&self) -> f64 {
        match *self {
            Self::Move { duration, .. } => duration,
            Self::Oscillate { period, .. } => period,
        }
    }

    /// The palm pose `t` seconds in (clamped to the motion).
    pub fn pose_at(&self, t: f64) -> Isometry3<f64> {
        let s = (t / self.duration()).clamp(0.0, 1.0);
        match *self {
            Self::Move { from, to, .. } => {
                let k = 0.5 * (1.0 - (PI * s).cos());
                from.lerp_slerp(&to, k)
            }
            Self::Oscillate {
                base,
                pivot,
                axis,
                turn,
                amplitude,
                ..
            } => {
                let offset = amplitude * (1.0 - (2.0 * PI * s).cos());
                if turn {
                    let about = Translation3::from(pivot.coords)
                        * UnitQuaternion::from_scaled_axis(axis * offset)
                        * Translation3::from(-pivot.coords);
                    about * base
                } else {
                    Translation3::from(axis * offset) * base
                }
            }
        }
    }
}

/// The shake at `base` (palm pose) with the pads' midpoint at `pivot`: one oscillation along
/// and one about each world axis, reaching `linear_accel` m/s² and `angular_accel` rad/s² at
/// `frequency` Hz. A zero acceleration leaves its oscillations out.
pub fn shake(
    base: Isometry3<f64>,
    pivot: Point3<f64>,
    linear_accel: f64,
    angular_accel: f64,
    frequency: f64,
) -> Vec<Motion> {
    let omega = 2.0 * PI * frequency;
    let axes = [Vector3::x(), Vector3::y(), Vector3::z()];
    [(false, linear_accel), (true, angular_accel)]
        .into_iter()
        .filter(|(_, accel)| *accel > 0.0)
        .flat_map(|(turn, accel)| {
            axes.map(|axis| Motion::Oscillate {
                base,
                pivot,
                axis,
                turn,
                amplitude: accel / (omega * omega),
                period: 1.0 / frequency,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Second derivative of `f` at `t` by central differences.
    fn second_derivative(f: impl Fn(f64) -> f64, t: f64) -> f64 {
        let h = 1e-4;
        (f(t + h) - 2.0 * f(t) + f(t - h)) / (h * h)
    }

    #[test]
    fn the_shake_reaches_the_configured_accelerations_and_returns_to_its_start() {
        let base = Isometry3::translation(0.7, 0.1, 0.9);
        let pivot = Point3::new(0.7, 0.1, 0.8);
        let motions = shake(base, pivot, 5.0, 10.0, 2.0);
        assert_eq!(motions.len(), 6);
        for m in &motions {
            let end = m.pose_at(m.duration());
            assert!((end.translation.vector - base.translation.vector).norm() < 1e-12);
            assert!(end.rotation.angle_to(&base.rotation) < 1e-12);
        }
        // Linear along x: ±5 m/s² at the start and half way.
        let x = |t: f64| motions[0].pose_at(t).translation.x;
        assert!((second_derivative(x, 1e-3) - 5.0).abs() < 0.05);
        assert!((second_derivative(x, 0.25) + 5.0).abs() < 0.05);
        // Angular about z through the pivot: the pivot stays put, the angle reaches 10 rad/s².
        let turn = &motions[5];
        let moved = turn.pose_at(0.1) * base.inverse() * pivot;
        assert!((moved - pivot).norm() < 1e-12);
        let angle = |t: f64| turn.pose_at(t).rotation.scaled_axis().z;
        assert!((second_derivative(angle, 1e-3) - 10.0).abs() < 0.1);
    }

    #[test]
    fn a_straight_move_starts_and_ends_at_rest_below_its_peak_speed() {
        let from = Isometry3::translation(0.0, 0.0, 0.0);
        let to = Isometry3::translation(0.0, 0.0, 0.1);
        let m = Motion::straight(from, to, 0.1);
        let z = |t: f64| m.pose_at(t).translation.z;
        let h = 1e-5;
        let speed = |t: f64| (z(t + h) - z(t - h)) / (2.0 * h);
        assert!(speed(h).abs() < 1e-3 && speed(m.duration() - h).abs() < 1e-3);
        assert!((speed(0.5 * m.duration()) - 0.1).abs() < 1e-6);
        assert!((z(m.duration()) - 0.1).abs() < 1e-12);
    }
}
