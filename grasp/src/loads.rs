//! Load cases on a held object — its weight, and the accelerations of the hand carrying it
//! (a lift, a shake) — and the finger force that holds it through all of them. The planner
//! plans for the motion's accelerations; the grasp-success judge applies its own shake with
//! the same model.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

use crate::force_closure::{min_grip_wrench, ClosureFailure, Contact, Friction};
use crate::model::PreparedModel;

pub const GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// One load case: the object held still, or the hand accelerating.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Load {
    /// The object held at rest: its weight only.
    Still,
    /// Hand acceleration, world frame, m/s².
    Linear(Vector3<f64>),
    /// Angular acceleration about the pad midpoint, world frame, rad/s².
    Angular(Vector3<f64>),
}

/// The held object's mass properties, world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeldBody {
    /// Mass of the object, kilograms.
    pub mass: f64,
    /// Where gravity acts, world frame, metres.
    pub centre_of_mass: Point3<f64>,
    /// Inertia about the centre of mass.
    pub inertia: Matrix3<f64>,
}

impl HeldBody {
    /// A prepared model at `pose`: its mass and centre of mass, the box inertia of its extent.
    pub fn of(model: &PreparedModel, pose: &Isometry3<f64>) -> Self {
        Self::solid_box(
            model.model.mass,
            &model.model.bbox.size(),
            pose,
            pose * model.centre_of_mass,
        )
    }

    /// A solid box of the model's bounding-box `size` (object frame) at `pose`, its mass
    /// concentrated as the box's: a fair inertia for the compact objects grasped here.
    pub fn solid_box(
        mass: f64,
        size: &Vector3<f64>,
        pose: &Isometry3<f64>,
        centre_of_mass: Point3<f64>,
    ) -> Self {
        let m = mass / 12.0;
        let local = Matrix3::from_diagonal(&Vector3::new(
            m * (size.y * size.y + size.z * size.z),
            m * (size.x * size.x + size.z * size.z),
            m * (size.x * size.x + size.y * size.y),
        ));
        let r = pose.rotation.to_rotation_matrix();
        HeldBody {
            mass,
            centre_of_mass,
            inertia: r.matrix() * local * r.matrix().transpose(),
        }
    }
}

/// A shake: linear accelerations along ±x, ±y, ±z and angular ones about the same axes.
pub fn shake_loads(linear_accel: f64, angular_accel: f64) -> Vec<Load> {
    let signed: Vec<Vector3<f64>> = [Vector3::x(), Vector3::y(), Vector3::z()]
        .iter()
        .flat_map(|a| [*a, -a])
        .collect();
    let linear = signed.iter().map(|a| Load::Linear(a * linear_accel));
    let angular = signed.iter().map(|a| Load::Angular(a * angular_accel));
    linear.chain(angular).collect()
}

/// The largest finger normal force over `loads` (newtons), or the first load case no forces
/// within the friction cones hold. `pivot` is the point angular accelerations turn about.
pub fn required_grip_force(
    contacts: &[Contact],
    body: &HeldBody,
    pivot: &Point3<f64>,
    loads: &[Load],
    friction: Friction,
) -> Result<f64, (Load, ClosureFailure)> {
    let com = body.centre_of_mass;
    let mut worst: f64 = 0.0;
    for &load in loads {
        // The contacts supply m·(a − g) and I·α; the load they balance is its negative.
        let (accel, alpha) = match load {
            Load::Still => (Vector3::zeros(), Vector3::zeros()),
            Load::Linear(a) => (a, Vector3::zeros()),
            Load::Angular(alpha) => (alpha.cross(&(com - pivot)), alpha),
        };
        let force = body.mass * (GRAVITY - accel);
        let moment = -(body.inertia * alpha);
        let forces =
            min_grip_wrench(contacts, &com, &force, &moment, friction).map_err(|e| (load, e))?;
        worst = worst.max(forces.max_normal_force);
    }
    Ok(worst)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Unit;

    /// Two pads squeezing a body along x, at ±half-width from its centre of mass.
    fn pads(half_width: f64) -> [Contact; 2] {
        [
            Contact {
                point: Point3::new(-half_width, 0.0, 0.0),
                normal: Unit::new_normalize(Vector3::x()),
            },
            Contact {
                point: Point3::new(half_width, 0.0, 0.0),
                normal: Unit::new_normalize(-Vector3::x()),
            },
        ]
    }

    fn body(mass: f64) -> HeldBody {
        HeldBody::solid_box(
            mass,
            &Vector3::new(0.06, 0.06, 0.2),
            &Isometry3::identity(),
            Point3::origin(),
        )
    }

    #[test]
    fn still_needs_the_weight_over_two_friction_cones() {
        let friction = Friction {
            mu: 0.5,
            torsional: 0.0,
        };
        let f = required_grip_force(
            &pads(0.03),
            &body(1.0),
            &Point3::origin(),
            &[Load::Still],
            friction,
        )
        .unwrap();
        // Each pad carries half the weight by friction: λ = m g / (2 μ).
        assert!((f - 9.81 / (2.0 * 0.5)).abs() < 1e-4, "{f}");
    }

    #[test]
    fn an_upward_acceleration_adds_to_the_weight() {
        let friction = Friction {
            mu: 0.5,
            torsional: 0.0,
        };
        let up = Load::Linear(Vector3::new(0.0, 0.0, 5.0));
        let f = required_grip_force(
            &pads(0.03),
            &body(1.0),
            &Point3::origin(),
            &[Load::Still, up],
            friction,
        )
        .unwrap();
        assert!((f - (9.81 + 5.0) / (2.0 * 0.5)).abs() < 1e-4, "{f}");
    }

    #[test]
    fn the_shake_covers_every_axis_both_ways() {
        let loads = shake_loads(2.0, 3.0);
        assert_eq!(loads.len(), 12);
        for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
            for sign in [1.0, -1.0] {
                assert!(loads.contains(&Load::Linear(axis * 2.0 * sign)));
                assert!(loads.contains(&Load::Angular(axis * 3.0 * sign)));
            }
        }
    }

    #[test]
    fn box_inertia_is_rotated_into_the_world() {
        let size = Vector3::new(0.1, 0.2, 0.3);
        let quarter = Isometry3::rotation(Vector3::z() * std::f64::consts::FRAC_PI_2);
        let a = HeldBody::solid_box(12.0, &size, &Isometry3::identity(), Point3::origin());
        let b = HeldBody::solid_box(12.0, &size, &quarter, Point3::origin());
        assert!((a.inertia[(0, 0)] - (0.04 + 0.09)).abs() < 1e-12);
        // A quarter turn about z swaps the x and y moments.
        assert!((b.inertia[(0, 0)] - a.inertia[(1, 1)]).abs() < 1e-12);
        assert!((b.inertia[(1, 1)] - a.inertia[(0, 0)]).abs() < 1e-12);
    }
}
