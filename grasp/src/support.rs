//! The support prior: every object the planner sees rests on the table. A pose estimate's
//! depth error sinks an object into the table top or floats it above; moved along the table's
//! normal until its lowest point touches the top, it is where the object can physically be.

use nalgebra::{Isometry3, Translation3};

use crate::model::PreparedModel;
use densegrasp_core::Table;

/// `pose` moved along the table's normal so the model's lowest vertex lies on the top, if that
/// takes at most `max_shift` metres; otherwise (an object held, or on another one) unchanged.
pub fn settle_on_table(
    model: &PreparedModel,
    pose: &Isometry3<f64>,
    table: &Table,
    max_shift: f64,
) -> Isometry3<f64> {
    let to_top = table.top.inverse() * pose;
    let lowest = model
        .model
        .mesh
        .positions
        .iter()
        .map(|v| (to_top * v).z)
        .fold(f64::INFINITY, f64::min);
    let shift = -lowest;
    if !shift.is_finite() || shift.abs() > max_shift {
        return *pose;
    }
    let normal = table.top.rotation * nalgebra::Vector3::z();
    Translation3::from(normal * shift) * pose
}

#[cfg(test)]
mod tests {
    use super::*;
    use densegrasp_core::{Mesh, ObjectModel, Symmetry};
    use nalgebra::{Point3, UnitQuaternion, Vector2, Vector3};

    fn cube() -> PreparedModel {
        let mesh = Mesh::cuboid(Point3::origin(), Vector3::repeat(0.04), [200, 0, 0]);
        let model = ObjectModel::from_mesh(1, "cube", mesh, Symmetry::none(), 0.1, 200, 1).unwrap();
        PreparedModel::new(model).unwrap()
    }

    fn table() -> Table {
        Table {
            top: Isometry3::translation(0.8, 0.0, 0.72),
            half_extents: Vector2::new(0.25, 0.45),
            thickness: 0.04,
        }
    }

    #[test]
    fn a_sunk_or_floating_estimate_comes_to_rest_on_the_top() {
        let (model, table) = (cube(), table());
        let tilt = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.4);
        for dz in [-0.015, 0.01] {
            let pose = Isometry3::from_parts(Translation3::new(0.8, 0.1, 0.74 + dz), tilt);
            let settled = settle_on_table(&model, &pose, &table, 0.05);
            assert!((settled.translation.z - 0.74).abs() < 1e-12, "dz {dz}");
            assert_eq!(settled.rotation, pose.rotation);
            assert_eq!(settled.translation.x, pose.translation.x);
        }
    }

    #[test]
    fn a_pose_far_from_the_top_is_left_alone() {
        let (model, table) = (cube(), table());
        let lifted = Isometry3::translation(0.8, 0.0, 0.9);
        assert_eq!(settle_on_table(&model, &lifted, &table, 0.05), lifted);
        let tilted_cube = Isometry3::from_parts(
            Translation3::new(0.8, 0.0, 0.75),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_4),
        );
        // Resting on an edge: the lowest vertex is 0.02·√2 below the centre.
        let settled = settle_on_table(&model, &tilted_cube, &table, 0.05);
        assert!((settled.translation.z - (0.72 + 0.02 * 2f64.sqrt())).abs() < 1e-12);
    }
}
