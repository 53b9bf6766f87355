//! The scene around the target: the table, the observed point cloud, the robot's base.

use densegrasp_core::{isometry_is_finite, Table};
use nalgebra::{Isometry3, Point3};

use crate::error::{GraspError, Result};

/// What the planner knows of the world besides the object poses.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanningScene {
    /// The support table, world frame; planning needs one ([`GraspError::NoTable`] without).
    pub table: Option<Table>,
    /// Observed points in the world frame (they include the table and the objects; the
    /// planner drops those of the table top and of the target).
    pub cloud: Vec<Point3<f64>>,
    /// The robot's base (odometry origin) in the world: the plans' hand poses are in this
    /// frame, and whole-body IK moves the base relative to it.
    pub robot_base: Isometry3<f64>,
}

impl PlanningScene {
    /// The table, or the typed error that the planner cannot work without one.
    pub fn require_table(&self) -> Result<&Table> {
        let table = self.table.as_ref().ok_or(GraspError::NoTable)?;
        table.validate().map_err(|e| e.within("scene"))?;
        Ok(table)
    }

    /// Checks the table as [`PlanningScene::require_table`] does, and that every cloud point
    /// and the base pose are finite.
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
        if !isometry_is_finite(&self.robot_base) {
            return Err(GraspError::invalid(
                "scene.robot_base",
                "contains NaN or infinity",
            ));
        }
        Ok(())
    }
}
