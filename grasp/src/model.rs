//! An object model made ready for planning: validated, with its collision mesh built once.

use densegrasp_core::{stable_faces, ObjectModel, RestingFace};
use nalgebra::{Point3, Rotation3, Unit, Vector3};
use parry3d_f64::shape::{SharedShape, TriMesh};

use crate::error::{GraspError, Result};
use crate::obb::{box_axes, projection_range};

/// Extents below this (metres) make a mesh flat or a point: nothing to grasp or collide with.
const MIN_EXTENT: f64 = 1e-3;

/// An object model checked for planning (a valid mesh at least 1 mm thick along every
/// axis, a positive mass), with its collision shapes, symmetry axis, centre of mass and
/// box axes computed once.
pub struct PreparedModel {
    /// The model as given: id, mesh in metres (model frame), mass in kilograms, symmetries.
    pub model: ObjectModel,
    /// The model's surface (a `TriMesh`) in its own frame, for ray casts and collisions.
    pub shape: SharedShape,
    /// The convex hull of the surface: what the robot's body is checked against. It holds
    /// the object, so a body clear of it is clear of the object, and convex-against-convex
    /// distances cost a fraction of mesh ones in every sample of a swept motion.
    pub hull: SharedShape,
    /// The first continuous symmetry axis (model frame), if any.
    pub symmetry_axis: Option<Unit<Vector3<f64>>>,
    /// Centroid of the enclosed volume (model frame), where gravity acts.
    pub centre_of_mass: Point3<f64>,
    /// Axes (columns, model frame) of the model's oriented bounding box.
    pub box_axes: Rotation3<f64>,
    /// The hull's faces the object rests on stably (model frame).
    pub resting_faces: Vec<RestingFace>,
}

impl PreparedModel {
    /// Checks `model` and builds its shapes; [`GraspError::DegenerateModel`] when the mesh is
    /// invalid or thinner than 1 mm, the mass is not positive and finite, or parry cannot
    /// build the surface's collision mesh or convex hull.
    pub fn new(model: ObjectModel) -> Result<Self> {
        let degenerate = |message: String| GraspError::DegenerateModel {
            obj_id: model.id,
            name: model.name.clone(),
            message,
        };
        model
            .mesh
            .validate(&model.name)
            .map_err(|e| degenerate(e.to_string()))?;
        let size = model.mesh.aabb().size();
        if size.iter().any(|s| s.is_nan() || *s < MIN_EXTENT) {
            return Err(degenerate(format!(
                "extent {:.4} × {:.4} × {:.4} m is flat (below {MIN_EXTENT} m)",
                size.x, size.y, size.z
            )));
        }
        if !(model.mass.is_finite() && model.mass > 0.0) {
            return Err(degenerate(format!(
                "mass {} kg is not positive",
                model.mass
            )));
        }
        let trimesh: TriMesh =
            TriMesh::new(model.mesh.positions.clone(), model.mesh.triangles.clone())
                .map_err(|e| degenerate(format!("collision mesh: {e}")))?;
        let hull = SharedShape::convex_hull(&model.mesh.positions)
            .ok_or_else(|| degenerate("its convex hull is flat".to_owned()))?;
        let symmetry_axis = model.symmetry.continuous.first().map(|s| s.axis);
        let box_axes = hull
            .as_convex_polyhedron()
            .map_or(Rotation3::identity(), |h| box_axes(h.points()));
        let centre_of_mass = model
            .mesh
            .volume_centroid()
            .unwrap_or_else(|| model.mesh.aabb().center());
        let resting_faces = hull
            .as_convex_polyhedron()
            .map_or_else(Vec::new, |h| stable_faces(h, &centre_of_mass));
        Ok(Self {
            model,
            shape: SharedShape::new(trimesh),
            hull,
            symmetry_axis,
            centre_of_mass,
            box_axes,
            resting_faces,
        })
    }

    /// The surface as a `TriMesh` in the model frame, for the finger contacts' ray casts.
    pub fn trimesh(&self) -> &TriMesh {
        self.shape
            .as_trimesh()
            .unwrap_or_else(|| unreachable!("built from a TriMesh in `new`"))
    }

    /// Width of the model along a model-frame unit direction: (min, max) of the projections.
    pub fn extent_along(&self, dir: &Vector3<f64>) -> (f64, f64) {
        projection_range(&self.model.mesh.positions, dir)
    }

    /// Centre of the model's bounding box (model frame).
    pub fn box_centre(&self) -> Point3<f64> {
        self.model.mesh.aabb().center()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use densegrasp_core::Symmetry;
    use parry3d_f64::query::PointQuery;

    #[test]
    fn hull_holds_a_concave_mesh() {
        // An L-shaped prism: the hull must also cover the notch between the legs.
        let outline = [
            (0.0, 0.0),
            (0.06, 0.0),
            (0.06, 0.02),
            (0.02, 0.02),
            (0.02, 0.06),
            (0.0, 0.06),
        ];
        let positions: Vec<Point3<f64>> = [0.0, 0.03]
            .iter()
            .flat_map(|&z| outline.map(|(x, y)| Point3::new(x, y, z)))
            .collect();
        let n = outline.len() as u32;
        let mut triangles = Vec::new();
        for k in 0..n {
            let j = (k + 1) % n;
            triangles.push([k, j, j + n]);
            triangles.push([k, j + n, k + n]);
        }
        for cap in [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]] {
            triangles.push([cap[0], cap[2], cap[1]]);
            triangles.push([cap[0] + n, cap[1] + n, cap[2] + n]);
        }
        let mesh = densegrasp_core::Mesh::uniform(positions.clone(), triangles, [0, 0, 0]);
        let model = ObjectModel::from_mesh(1, "ell", mesh, Symmetry::none(), 0.1, 50, 1).unwrap();
        let prepared = PreparedModel::new(model).unwrap();
        let identity = nalgebra::Isometry3::identity();
        for p in &positions {
            assert!(prepared.hull.distance_to_point(&identity, p, true) < 1e-9);
        }
        let notch = Point3::new(0.04, 0.04, 0.015);
        assert!(prepared.hull.contains_point(&identity, &notch));
        // 2 cm from the nearest face of the mesh itself.
        let to_mesh = prepared
            .trimesh()
            .distance_to_point(&identity, &notch, false);
        assert!((to_mesh - 0.02).abs() < 1e-9, "{to_mesh}");
    }
}
