//! Known objects: mesh, evaluation points, extent and symmetries.

use nalgebra::{Isometry3, Point3, Unit, Vector3};
use serde::{Deserialize, Serialize};

use crate::aabb::Aabb;
use crate::error::{DataError, Result};
use crate::mesh::Mesh;

/// Diameters, metres, that an object on a table for the HSR's hand can have: a unit
/// mistake (millimetres read as metres, or the other way) lands a factor 1000 outside.
pub const TABLE_TOP_DIAMETER_M: (f64, f64) = (0.005, 1.5);

/// `Err` says which unit mistake a diameter outside `TABLE_TOP_DIAMETER_M` suggests.
pub fn check_table_top_scale(diameter_m: f64) -> std::result::Result<(), String> {
    let (lo, hi) = TABLE_TOP_DIAMETER_M;
    if diameter_m > hi {
        Err(format!(
            "{diameter_m:.3} m across, larger than any table-top object ({lo}–{hi} m): \
             millimetres? Give the unit as mm"
        ))
    } else if diameter_m < lo {
        Err(format!(
            "{diameter_m:.6} m across, smaller than any graspable object ({lo}–{hi} m): \
             metres read as millimetres? Give the unit as m"
        ))
    } else {
        Ok(())
    }
}

/// Rotation symmetry about an axis through `offset` (object frame, metres).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContinuousSymmetry {
    /// Direction of the axis.
    pub axis: Unit<Vector3<f64>>,
    /// A point on the axis.
    pub offset: Point3<f64>,
}

/// The object's symmetries, as BOP declares them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Symmetry {
    /// Rotations about an axis by any angle.
    pub continuous: Vec<ContinuousSymmetry>,
    /// Transforms T with model(T·x) = model(x), identity excluded.
    pub discrete: Vec<Isometry3<f64>>,
}

impl Symmetry {
    /// No symmetry.
    pub fn none() -> Self {
        Self::default()
    }

    /// Rotation symmetry about `axis` through the origin.
    pub fn about_axis(axis: Vector3<f64>) -> Self {
        Self {
            continuous: vec![ContinuousSymmetry {
                axis: Unit::new_normalize(axis),
                offset: Point3::origin(),
            }],
            discrete: Vec::new(),
        }
    }

    /// Whether the object has any symmetry (ADD-S instead of ADD applies).
    pub fn is_symmetric(&self) -> bool {
        !self.continuous.is_empty() || !self.discrete.is_empty()
    }
}

/// A known object: what perception, grasping and the simulator need to know of it.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectModel {
    /// BOP object id (1-based).
    pub id: u32,
    /// Name, e.g. `011_banana`.
    pub name: String,
    /// The surface, object frame, metres.
    pub mesh: Mesh,
    /// Surface sample points used by the losses and the metrics.
    pub points: Vec<Point3<f64>>,
    /// Largest distance between two surface points, metres.
    pub diameter: f64,
    /// Bounding box of the mesh.
    pub bbox: Aabb,
    /// Symmetries, as BOP declares them.
    pub symmetry: Symmetry,
    /// Mass in kilograms (grasp force checks).
    pub mass: f64,
}

impl ObjectModel {
    /// Builds a model from a mesh, sampling `n_points` surface points with `seed`.
    pub fn from_mesh(
        id: u32,
        name: impl Into<String>,
        mesh: Mesh,
        symmetry: Symmetry,
        mass: f64,
        n_points: usize,
        seed: u64,
    ) -> Result<Self> {
        let name = name.into();
        mesh.validate(&name)?;
        if !(mass.is_finite() && mass > 0.0) {
            return Err(DataError::invalid(
                format!("{name}.mass"),
                format!("must be finite and > 0 kg, got {mass}"),
            ));
        }
        let points = mesh.sample_surface(n_points, seed);
        let diameter = mesh.diameter();
        if diameter <= 0.0 {
            return Err(DataError::invalid(
                format!("{name}.positions"),
                "mesh is degenerate (zero extent)",
            ));
        }
        Ok(Self {
            id,
            name,
            bbox: mesh.aabb(),
            mesh,
            points,
            diameter,
            symmetry,
            mass,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_top_scale_names_the_likely_unit() {
        assert!(check_table_top_scale(0.2).is_ok());
        assert!(check_table_top_scale(200.0)
            .unwrap_err()
            .contains("millimetres?"));
        assert!(check_table_top_scale(0.0002)
            .unwrap_err()
            .contains("metres read as millimetres"));
    }
    use crate::mesh::tests::unit_cube;

    #[test]
    fn model_from_cube() {
        let m =
            ObjectModel::from_mesh(1, "cube", unit_cube(), Symmetry::none(), 0.2, 100, 1).unwrap();
        assert_eq!(m.points.len(), 100);
        assert!((m.diameter - 3f64.sqrt()).abs() < 1e-12);
        assert_eq!(m.bbox.size(), Vector3::new(1.0, 1.0, 1.0));
        assert!(!m.symmetry.is_symmetric());
    }

    #[test]
    fn bad_mass_is_named() {
        let err = ObjectModel::from_mesh(1, "cube", unit_cube(), Symmetry::none(), -1.0, 10, 1)
            .unwrap_err()
            .to_string();
        assert!(err.contains("cube.mass"), "{err}");
    }
}
