//! A named collision shape at a pose: how objects enter every collision query.

use nalgebra::Isometry3;
use parry3d_f64::shape::SharedShape;

/// Any parry shape at a pose in the frame of the query it takes part in.
#[derive(Clone)]
pub struct PlacedShape {
    /// What the shape is, for reports (`object 3`).
    pub name: String,
    /// The shape, shared between queries.
    pub shape: SharedShape,
    /// shape frame → query frame.
    pub pose: Isometry3<f64>,
}
