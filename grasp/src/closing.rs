//! The paper's rule: close the fingers along the object's narrowest graspable extent.
//!
//! The oriented bounding box is the model's (see `obb`) in the estimated pose. Its axes, narrowest
//! first, are the closing-axis tiers; for an object symmetric about an axis, every
//! direction across that axis is equally narrow and forms the first tier, the axis itself
//! the last. The planner tries a tier only when all narrower tiers failed, and the local
//! sections of a long object (`sections`) only when all of these did.

use nalgebra::{Isometry3, Unit, UnitQuaternion, Vector3};

use crate::model::PreparedModel;

/// Closing directions (world frame) that share one extent.
#[derive(Clone, Debug, PartialEq)]
pub struct ClosingTier {
    pub directions: Vec<Unit<Vector3<f64>>>,
    /// The object's width along these directions, metres.
    pub extent: f64,
}

/// The tiers of closing axes of a posed model, in the order the rule tries them.
pub fn closing_tiers(
    model: &PreparedModel,
    pose: &Isometry3<f64>,
    roll_steps: usize,
) -> Vec<ClosingTier> {
    let width = |d: &Vector3<f64>| {
        let (lo, hi) = model.extent_along(d);
        hi - lo
    };
    let to_world = |d: Vector3<f64>| Unit::new_normalize(pose.rotation * d);
    match model.symmetry_axis {
        Some(axis) => {
            let directions = rolls_across(&axis, &pose.rotation, roll_steps);
            let across = directions.iter().map(width).fold(0.0, f64::max);
            vec![
                ClosingTier {
                    directions: directions.into_iter().map(to_world).collect(),
                    extent: across,
                },
                ClosingTier {
                    directions: vec![to_world(axis.into_inner())],
                    extent: width(&axis),
                },
            ]
        }
        None => {
            let mut tiers: Vec<ClosingTier> = (0..3)
                .map(|k| model.box_axes.matrix().column(k).into_owned())
                .map(|d| ClosingTier {
                    extent: width(&d),
                    directions: vec![to_world(d)],
                })
                .collect();
            tiers.sort_by(|a, b| a.extent.total_cmp(&b.extent));
            tiers
        }
    }
}

/// `steps` directions across `axis` (model frame) over half a turn, starting at the most
/// horizontal one once `rotation` (model to world) turns them, so that the first sample is
/// the one a table grasp wants.
pub fn rolls_across(
    axis: &Unit<Vector3<f64>>,
    rotation: &UnitQuaternion<f64>,
    steps: usize,
) -> Vec<Vector3<f64>> {
    let axis_world = rotation * axis.into_inner();
    let first_world = axis_world
        .cross(&Vector3::z())
        .try_normalize(1e-9)
        .unwrap_or_else(|| any_perpendicular(&axis_world));
    let first = rotation.inverse() * first_world;
    let second = axis.cross(&first);
    (0..steps)
        .map(|k| {
            let phi = std::f64::consts::PI * k as f64 / steps as f64;
            first * phi.cos() + second * phi.sin()
        })
        .collect()
}

/// A unit vector perpendicular to `v` (v non-zero).
pub fn any_perpendicular(v: &Vector3<f64>) -> Vector3<f64> {
    let helper = if v.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    v.cross(&helper).normalize()
}
