//! Finger contacts: rays cast from each finger pad along the closing axis onto the model,
//! and probe rays around each contact that measure how far it sits from a face edge.

use nalgebra::{Isometry3, Point3, Unit, Vector3};
use parry3d_f64::query::{Ray, RayCast};
use parry3d_f64::shape::TriMesh;

use crate::candidates::Candidate;
use crate::force_closure::Contact;

/// Where both fingers touch, and their distance to the edges of the faces they touch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactPair {
    /// The first finger's contact, then the second's (see [`Candidate::closing`]), world frame.
    pub contacts: [Contact; 2],
    /// Distance between the contacts along the closing axis: the closed opening, metres.
    pub width: f64,
    /// Cosine of the worst angle between a contact normal and the closing axis.
    pub antipodality: f64,
    /// The smallest probe offset at which a probe left the face, metres (0: none held).
    pub edge_margin: f64,
}

/// The surface hit by a ray (world frame): point and the inward normal (along the ray).
fn hit(
    mesh: &TriMesh,
    pose: &Isometry3<f64>,
    origin: Point3<f64>,
    dir: &Vector3<f64>,
    reach: f64,
) -> Option<Contact> {
    let ray = Ray::new(origin, *dir);
    let h = mesh.cast_ray_and_get_normal(pose, &ray, reach, true)?;
    let outward = h.normal;
    let inward = if outward.dot(dir) < 0.0 {
        -outward
    } else {
        outward
    };
    Some(Contact {
        point: ray.point_at(h.time_of_impact),
        normal: Unit::try_new(inward, 1e-12)?,
    })
}

/// Casts from both pads (open by `opening` around `centre` along `closing`) towards each
/// other. `None` when a finger finds no surface or the fingers would pass each other.
pub fn find_contacts(
    mesh: &TriMesh,
    pose: &Isometry3<f64>,
    candidate: &Candidate,
    opening: f64,
    probe_offsets: &[f64],
    normal_tolerance: f64,
) -> Option<ContactPair> {
    let (centre, approach) = (&candidate.centre, &candidate.approach);
    let c = candidate.closing.into_inner();
    let half = 0.5 * opening;
    let pads = [(centre - c * half, c), (centre + c * half, -c)];
    let first = hit(mesh, pose, pads[0].0, &pads[0].1, opening)?;
    let second = hit(mesh, pose, pads[1].0, &pads[1].1, opening)?;
    let width = (second.point - first.point).dot(&c);
    if width <= 0.0 {
        return None;
    }
    let antipodality = first.normal.dot(&c).min(second.normal.dot(&-c));
    let in_plane = [approach.into_inner(), c.cross(approach)];
    let cos_tol = normal_tolerance.cos();
    let holds =
        |(origin, dir): (Point3<f64>, Vector3<f64>), normal: &Unit<Vector3<f64>>, delta: f64| {
            in_plane.iter().flat_map(|u| [*u, -u]).all(|u| {
                hit(mesh, pose, origin + u * delta, &dir, opening)
                    .is_some_and(|p| p.normal.dot(normal) >= cos_tol)
            })
        };
    let edge_margin = probe_offsets
        .iter()
        .take_while(|&&d| holds(pads[0], &first.normal, d) && holds(pads[1], &second.normal, d))
        .last()
        .copied()
        .unwrap_or(0.0);
    Some(ContactPair {
        contacts: [first, second],
        width,
        antipodality,
        edge_margin,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry3d_f64::shape::Cuboid;

    #[test]
    fn box_contacts_width_normals_and_edge_margin() {
        let (v, i) = Cuboid::new(Vector3::new(0.02, 0.05, 0.05)).to_trimesh();
        let mesh = TriMesh::new(v, i).unwrap();
        let pose = Isometry3::translation(0.3, 0.0, 0.05);
        let probes = [0.002, 0.004, 0.008, 0.016, 0.032, 0.064];
        // Centre 1 cm below the top face, approach from above: the top edge limits the margin.
        let mut candidate = Candidate {
            id: 0,
            tier: 0,
            closing: Vector3::x_axis(),
            approach: -Vector3::z_axis(),
            centre: Point3::new(0.3, 0.0, 0.09),
            extent: 0.04,
        };
        let pair = find_contacts(&mesh, &pose, &candidate, 0.08, &probes, 0.3).unwrap();
        assert!((pair.width - 0.04).abs() < 1e-9);
        assert!((pair.antipodality - 1.0).abs() < 1e-9);
        assert!((pair.contacts[0].point.x - 0.28).abs() < 1e-9);
        assert_eq!(pair.contacts[0].normal.into_inner(), Vector3::x());
        assert_eq!(pair.edge_margin, 0.008);
        // A centre beside the box: the rays miss.
        candidate.centre = Point3::new(0.3, 0.2, 0.05);
        assert!(find_contacts(&mesh, &pose, &candidate, 0.08, &probes, 0.3).is_none());
    }
}
