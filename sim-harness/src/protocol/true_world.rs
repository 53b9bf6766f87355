//! The world as it really is during one attempt: the table, every object at its true pose,
//! and the robot's base: what the judges execute a plan against.

use densegrasp_core::{ObjectModel, Table};
use grasp::PreparedModel;
use nalgebra::Isometry3;
use parry3d_f64::shape::ConvexPolyhedron;

/// One true object: its model, the shapes the judge tests it with, and its world pose.
pub struct TrueBody<'a> {
    /// The model with its surface (finger rays, hand contacts) and centre of mass.
    pub prepared: &'a PreparedModel,
    /// The convex hull, for object–object tests of the lift.
    pub hull: &'a ConvexPolyhedron,
    /// model → world.
    pub pose: Isometry3<f64>,
}

impl TrueBody<'_> {
    pub(super) fn model(&self) -> &ObjectModel {
        &self.prepared.model
    }
}

/// The world as it really is during one attempt.
pub struct TrueWorld<'a> {
    /// The table top, in the world frame.
    pub table: Table,
    /// Every object on the table, the target included, at its true pose.
    pub objects: Vec<TrueBody<'a>>,
    /// The robot's odometry origin in the world (the plans' frame).
    pub robot_base: Isometry3<f64>,
}
