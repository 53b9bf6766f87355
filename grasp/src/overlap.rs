//! How far one object's estimate lies inside another's: two solid objects cannot share space,
//! so an obstacle estimate deep inside the target is a false detection, a model fitted to the
//! target's own surface (a banana fitted to a yellow mustard bottle), not a neighbour.

use nalgebra::Isometry3;
use parry3d_f64::bounding_volume::BoundingVolume;

use crate::model::PreparedModel;

/// A vertex counts as inside the target when it lies this far within the target's hull,
/// metres: a neighbour resting in the hull's concavities (a can in the banana's curve) or
/// touching with a few millimetres of pose error stays shallower.
pub const DEEP_INSIDE: f64 = 0.01;

/// The share of `other`'s vertices (at `other_pose`) that lie more than [`DEEP_INSIDE`]
/// within `target`'s convex hull (at `target_pose`).
pub fn share_deep_inside(
    target: &PreparedModel,
    target_pose: &Isometry3<f64>,
    other: &PreparedModel,
    other_pose: &Isometry3<f64>,
) -> f64 {
    let to_target = target_pose.inverse() * other_pose;
    // Only a vertex within the hull's box shrunk by the depth can lie that deep (none when
    // the object is thinner): the box spares the hull's projection almost every vertex.
    let reach = target.hull.compute_local_aabb().tightened(DEEP_INSIDE);
    let vertices = &other.model.mesh.positions;
    let inside = vertices
        .iter()
        .map(|v| to_target * v)
        .filter(|p| reach.contains_local_point(p))
        .filter(|p| {
            let projection = target.hull.project_local_point(p, false);
            projection.is_inside && (projection.point - p).norm() > DEEP_INSIDE
        })
        .count();
    inside as f64 / vertices.len().max(1) as f64
}
