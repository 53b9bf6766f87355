//! What scene construction needs to know of a model: its convex hull and the faces it rests
//! on stably ([`densegrasp_core::stable_faces`]).

use densegrasp_core::{centre_of_mass, stable_faces, FieldError, ObjectModel, RestingFace};
use nalgebra::Point3;
use parry3d_f64::shape::ConvexPolyhedron;

use super::SceneError;

/// What scene construction needs to know of a model: its hull and its stable faces.
#[derive(Clone, Debug)]
pub struct RigidBody {
    /// BOP id of the model.
    pub obj_id: u32,
    /// Convex hull of the mesh, object frame, metres: what rests on the table and what
    /// collision tests between placed objects use.
    pub hull: ConvexPolyhedron,
    /// Centre of mass, object frame (uniform density; the vertex mean of an open mesh).
    pub centre_of_mass: Point3<f64>,
    /// The hull faces the object rests on stably (centre of mass strictly inside); never empty.
    pub stable_faces: Vec<RestingFace>,
}

impl RigidBody {
    /// The hull and stable faces of `model`; an error when its mesh has no hull (flat) or no
    /// stable face.
    pub fn of(model: &ObjectModel) -> Result<Self, SceneError> {
        let hull = ConvexPolyhedron::from_convex_hull(&model.mesh.positions).ok_or_else(|| {
            SceneError::from(FieldError::new(
                format!("objects[{}].mesh", model.name),
                "the mesh is flat or degenerate: no convex hull",
            ))
        })?;
        let centre_of_mass = centre_of_mass(&model.mesh);
        let stable_faces = stable_faces(&hull, &centre_of_mass);
        if stable_faces.is_empty() {
            return Err(SceneError::from(FieldError::new(
                format!("objects[{}].mesh", model.name),
                "no stable resting face (centre of mass outside every hull face)",
            )));
        }
        Ok(Self {
            obj_id: model.id,
            hull,
            centre_of_mass,
            stable_faces,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::Catalog;
    use nalgebra::Vector3;

    fn body(name: &str) -> RigidBody {
        let catalog = Catalog::builtin().unwrap();
        RigidBody::of(catalog.by_name(name).unwrap()).unwrap()
    }

    #[test]
    fn box_rests_on_its_six_faces_with_their_areas() {
        let b = body("distractor_box");
        assert_eq!(b.stable_faces.len(), 6);
        let mut areas: Vec<f64> = b.stable_faces.iter().map(|f| f.area).collect();
        areas.sort_by(f64::total_cmp);
        // 120 × 80 × 50 mm: faces 50×80, 50×120, 80×120 mm², twice each.
        let expected = [0.004, 0.004, 0.006, 0.006, 0.0096, 0.0096];
        for (a, e) in areas.iter().zip(expected) {
            assert!((a - e).abs() < 1e-9, "{areas:?}");
        }
        assert!(b.centre_of_mass.coords.norm() < 1e-12);
    }

    #[test]
    fn face_down_puts_the_normal_down() {
        let b = body("006_mustard_bottle");
        for face in &b.stable_faces {
            let down = face.face_down() * face.normal;
            assert!((down + Vector3::z()).norm() < 1e-9);
        }
    }

    #[test]
    fn standing_can_is_stable_and_lying_can_too() {
        let b = body("005_tomato_soup_can");
        let standing = b
            .stable_faces
            .iter()
            .filter(|f| f.normal.z.abs() > 0.999)
            .count();
        let lying = b
            .stable_faces
            .iter()
            .filter(|f| f.normal.z.abs() < 1e-6)
            .count();
        assert_eq!(standing, 2);
        assert!(lying >= 32, "{lying} side faces");
        // A tilted face of the bevelled rim is not stable: the centre projects outside it.
        assert!(b
            .stable_faces
            .iter()
            .all(|f| f.normal.z.abs() > 0.999 || f.normal.z.abs() < 1e-6));
    }

    #[test]
    fn centre_of_mass_of_an_offset_cube_is_its_centre() {
        let mut mesh = Catalog::builtin()
            .unwrap()
            .by_name("distractor_box")
            .unwrap()
            .mesh
            .clone();
        for p in &mut mesh.positions {
            p.x += 0.3;
        }
        let com = centre_of_mass(&mesh);
        assert!((com - Point3::new(0.3, 0.0, 0.0)).norm() < 1e-12);
    }
}
