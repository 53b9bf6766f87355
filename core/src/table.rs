//! The table the objects stand on: one definition for the planner, the robot's collision
//! check and the simulator.

use nalgebra::{Isometry3, Point3, Vector2, Vector3};
use parry3d_f64::shape::Cuboid;

use crate::error::FieldError;
use crate::pose::isometry_is_finite;

/// A box table given by its top surface: the top's centre frame (z the top's outward
/// normal), the top's half length and half width, and the thickness below it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table {
    /// top-centre frame → world.
    pub top: Isometry3<f64>,
    /// Half length (x) and half width (y) of the top, metres.
    pub half_extents: Vector2<f64>,
    /// Thickness of the box below the top, metres.
    pub thickness: f64,
}

impl Table {
    /// The table as a solid box and the box centre's pose in the world.
    pub fn cuboid(&self) -> (Cuboid, Isometry3<f64>) {
        let half = Vector3::new(
            self.half_extents.x,
            self.half_extents.y,
            0.5 * self.thickness,
        );
        let centre = self.top * Isometry3::translation(0.0, 0.0, -0.5 * self.thickness);
        (Cuboid::new(half), centre)
    }

    /// Signed height of a world point above the top plane.
    pub fn height_above(&self, p: &Point3<f64>) -> f64 {
        self.top.inverse_transform_point(p).z
    }

    /// The same table seen from another frame: `frame_from_world` maps world to that frame.
    pub fn in_frame(&self, frame_from_world: &Isometry3<f64>) -> Self {
        Self {
            top: frame_from_world * self.top,
            ..*self
        }
    }

    /// Rejects a non-finite pose and extents or a thickness that are not > 0.
    pub fn validate(&self) -> Result<(), FieldError> {
        if !isometry_is_finite(&self.top) {
            return Err(FieldError::new("table.top", "contains NaN or infinity"));
        }
        let dims_ok = self.half_extents.iter().all(|v| v.is_finite() && *v > 0.0)
            && self.thickness.is_finite()
            && self.thickness > 0.0;
        if !dims_ok {
            return Err(FieldError::new(
                "table",
                "half extents and thickness must be finite and > 0",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_sits_below_the_top() {
        let table = Table {
            top: Isometry3::translation(1.0, 0.0, 0.7),
            half_extents: Vector2::new(0.4, 0.3),
            thickness: 0.04,
        };
        let (cuboid, centre) = table.cuboid();
        assert_eq!(cuboid.half_extents, Vector3::new(0.4, 0.3, 0.02));
        assert!((centre.translation.z - 0.68).abs() < 1e-12);
        assert!((table.height_above(&Point3::new(1.2, 0.1, 0.75)) - 0.05).abs() < 1e-12);
        let moved = table.in_frame(&Isometry3::translation(-1.0, 0.0, 0.0));
        assert!((moved.top.translation.x).abs() < 1e-12);
        assert!(table.validate().is_ok());
        let bad = Table {
            thickness: 0.0,
            ..table
        };
        assert_eq!(bad.validate().unwrap_err().field, "table");
    }
}
