//! The scene around the target: the table, the observed point cloud, the robot's base.

use nalgebra::{Isometry3, Point3, Vector2, Vector3};
use parry3d_f64::shape::Cuboid;

use crate::error::{GraspError, Result};

/// A table: its top surface's centre and orientation (z is the top's outward normal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table {
    /// top-centre frame → world.
    pub top: Isometry3<f64>,
    /// Half length and half width of the top, metres.
    pub half_extents: Vector2<f64>,
    pub thickness: f64,
}

impl Table {
    /// The table as a solid box and its pose in the world.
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
        (self.top.inverse_transform_point(p)).z
    }

    pub fn validate(&self) -> Result<()> {
        let finite = self.top.translation.vector.iter().all(|v| v.is_finite())
            && self.top.rotation.coords.iter().all(|v| v.is_finite());
        if !finite {
            return Err(GraspError::invalid(
                "scene.table.top",
                "contains NaN or infinity",
            ));
        }
        let dims_ok = self.half_extents.iter().all(|v| v.is_finite() && *v > 0.0)
            && self.thickness.is_finite()
            && self.thickness > 0.0;
        if !dims_ok {
            return Err(GraspError::invalid(
                "scene.table",
                "half extents and thickness must be finite and > 0",
            ));
        }
        Ok(())
    }
}

/// What the planner knows of the world besides the object poses.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub table: Option<Table>,
    /// Observed points in the world frame (they include the table and the objects; the
    /// planner drops those of the table top and of the target).
    pub cloud: Vec<Point3<f64>>,
    /// The robot's base (odometry origin) in the world: the plans' hand poses are in this
    /// frame, and whole-body IK moves the base relative to it.
    pub robot_base: Isometry3<f64>,
}

impl Scene {
    /// The table, or the typed error that the planner cannot work without one.
    pub fn require_table(&self) -> Result<&Table> {
        let table = self.table.as_ref().ok_or(GraspError::NoTable)?;
        table.validate()?;
        Ok(table)
    }

    pub fn validate(&self) -> Result<()> {
        self.require_table()?;
        if let Some(i) = self
            .cloud
            .iter()
            .position(|p| !p.coords.iter().all(|c| c.is_finite()))
        {
            return Err(GraspError::invalid(
                format!("scene.cloud[{i}]"),
                "point is not finite",
            ));
        }
        let base = &self.robot_base;
        if !(base
            .translation
            .vector
            .iter()
            .chain(base.rotation.coords.iter()))
        .all(|v| v.is_finite())
        {
            return Err(GraspError::invalid(
                "scene.robot_base",
                "contains NaN or infinity",
            ));
        }
        Ok(())
    }
}
