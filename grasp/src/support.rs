//! The support prior: every object the planner sees rests on the table. A pose estimate's
//! depth error sinks an object into the table top or floats it above, and its rotation error
//! tilts it off the faces it can rest on; turned onto the nearest such face (when that is a
//! small turn) and moved along the table's normal until its lowest point touches the top, it
//! is where the object can physically be.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::config::CheckConfig;
use crate::model::PreparedModel;
use densegrasp_core::Table;

/// How far the support prior moves an estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SupportPrior {
    /// Along the table's normal, metres.
    pub max_shift: f64,
    /// Turned onto a resting face, radians.
    pub max_tilt: f64,
}

impl SupportPrior {
    /// The prior of the planner's checks.
    pub fn of(checks: &CheckConfig) -> Self {
        Self {
            max_shift: checks.settle_on_table_within,
            max_tilt: checks.settle_tilt_within_deg.to_radians(),
        }
    }
}

/// `pose` turned about the centre of mass onto the resting face nearest to facing the table
/// (when that turn is at most `prior.max_tilt`) and moved along the table's normal so the
/// model's lowest vertex lies on the top, if that takes at most `prior.max_shift`; otherwise
/// (an object held, on another one or leaning) unchanged.
pub fn settle_on_table(
    model: &PreparedModel,
    pose: &Isometry3<f64>,
    table: &Table,
    prior: &SupportPrior,
) -> Isometry3<f64> {
    let max_shift = prior.max_shift;
    let down = table.top.rotation * -Vector3::z();
    let turned = nearest_rest(model, pose, &down)
        .filter(|turn| turn.angle() <= prior.max_tilt)
        .map_or(*pose, |turn| {
            let com = pose * model.centre_of_mass;
            Translation3::from(com.coords) * turn * Translation3::from(-com.coords) * pose
        });
    let shift = depth_in_table(model, &turned, table);
    if !shift.is_finite() || shift.abs() > max_shift {
        return *pose;
    }
    let normal = table.top.rotation * Vector3::z();
    Translation3::from(normal * shift) * turned
}

/// How deep `pose` sinks the model into the table: the depth of its lowest vertex below the
/// top, metres (negative when it floats above).
pub fn depth_in_table(model: &PreparedModel, pose: &Isometry3<f64>, table: &Table) -> f64 {
    let to_top = table.top.inverse() * pose;
    -model
        .model
        .mesh
        .positions
        .iter()
        .map(|v| (to_top * v).z)
        .fold(f64::INFINITY, f64::min)
}

/// The smallest turn (world) that puts one of the model's resting faces at `pose` facing
/// `down`.
fn nearest_rest(
    model: &PreparedModel,
    pose: &Isometry3<f64>,
    down: &Vector3<f64>,
) -> Option<UnitQuaternion<f64>> {
    model
        .resting_faces
        .iter()
        .map(|face| pose.rotation * face.normal)
        .max_by(|a, b| a.dot(down).total_cmp(&b.dot(down)))
        .and_then(|n| UnitQuaternion::rotation_between(&n, down))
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

    /// 5 cm of shift and `tilt_deg` of turn.
    fn prior(tilt_deg: f64) -> SupportPrior {
        SupportPrior {
            max_shift: 0.05,
            max_tilt: tilt_deg.to_radians(),
        }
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
            let settled = settle_on_table(&model, &pose, &table, &prior(0.0));
            assert!((settled.translation.z - 0.74).abs() < 1e-12, "dz {dz}");
            assert_eq!(settled.rotation, pose.rotation);
            assert_eq!(settled.translation.x, pose.translation.x);
        }
    }

    #[test]
    fn a_pose_far_from_the_top_is_left_alone() {
        let (model, table) = (cube(), table());
        let lifted = Isometry3::translation(0.8, 0.0, 0.9);
        assert_eq!(
            settle_on_table(&model, &lifted, &table, &prior(0.0)),
            lifted
        );
        let tilted_cube = Isometry3::from_parts(
            Translation3::new(0.8, 0.0, 0.75),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_4),
        );
        // Resting on an edge: the lowest vertex is 0.02·√2 below the centre.
        let settled = settle_on_table(&model, &tilted_cube, &table, &prior(0.0));
        assert!((settled.translation.z - (0.72 + 0.02 * 2f64.sqrt())).abs() < 1e-12);
    }

    #[test]
    fn a_slightly_tilted_cube_is_turned_onto_its_face_and_a_leaning_one_is_not() {
        let (model, table) = (cube(), table());
        assert_eq!(model.resting_faces.len(), 6, "every face of a cube");
        let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.4);
        for (tilt_deg, turned) in [(6.0_f64, true), (20.0, false)] {
            let tilt = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), tilt_deg.to_radians());
            let pose = Isometry3::from_parts(Translation3::new(0.8, 0.1, 0.76), tilt * yaw);
            let settled = settle_on_table(&model, &pose, &table, &prior(10.0));
            // Turned: level again, its yaw kept, its centre where it was but for the height,
            // which is then the half side.
            let level = settled.rotation.angle_to(&yaw) < 1e-9;
            assert_eq!(level, turned, "tilted {tilt_deg}°");
            if turned {
                assert!((settled.translation.z - 0.74).abs() < 1e-12);
                assert!((settled.translation.x - 0.8).abs() < 1e-12);
                assert!((settled.translation.y - 0.1).abs() < 1e-12);
            } else {
                assert_eq!(settled.rotation, pose.rotation);
            }
        }
    }
}
