//! An object model made ready for planning: validated, with its collision mesh built once.

use nalgebra::{Point3, Unit, Vector3};
use parry3d_f64::shape::{SharedShape, TriMesh};
use perception::ObjectModel;

use crate::error::{GraspError, Result};

/// Extents below this (metres) make a mesh flat or a point: nothing to grasp or collide with.
const MIN_EXTENT: f64 = 1e-3;

pub struct PreparedModel {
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
}

impl PreparedModel {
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
        let centre_of_mass =
            volume_centroid(&model.mesh).unwrap_or_else(|| model.mesh.aabb().center());
        Ok(Self {
            model,
            shape: SharedShape::new(trimesh),
            hull,
            symmetry_axis,
            centre_of_mass,
        })
    }

    pub fn trimesh(&self) -> &TriMesh {
        self.shape
            .as_trimesh()
            .unwrap_or_else(|| unreachable!("built from a TriMesh in `new`"))
    }

    /// Width of the model along a model-frame unit direction: (min, max) of the projections.
    pub fn extent_along(&self, dir: &Vector3<f64>) -> (f64, f64) {
        self.model
            .mesh
            .positions
            .iter()
            .map(|p| p.coords.dot(dir))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    }

    /// Centre of the model's bounding box (model frame).
    pub fn box_centre(&self) -> Point3<f64> {
        self.model.mesh.aabb().center()
    }
}

/// Centroid of the volume a closed mesh encloses (signed tetrahedra from the origin);
/// `None` when the mesh encloses no volume (open or flat).
fn volume_centroid(mesh: &perception::Mesh) -> Option<Point3<f64>> {
    let mut volume = 0.0;
    let mut moment = Vector3::zeros();
    for t in 0..mesh.triangles.len() {
        let [a, b, c] = mesh.triangle(t);
        let v = a.coords.dot(&b.coords.cross(&c.coords)) / 6.0;
        volume += v;
        moment += (a.coords + b.coords + c.coords) * (v / 4.0);
    }
    (volume.abs() > 1e-12).then(|| Point3::from(moment / volume))
}
