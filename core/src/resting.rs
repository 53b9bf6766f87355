//! Stable resting poses of a rigid object on a horizontal plane, from its convex hull.
//!
//! An object at rest on a table touches it with a face of its convex hull; the rest is stable
//! when the centre of mass projects (along the face normal) strictly inside that face.

use nalgebra::{Point2, Point3, UnitQuaternion, Vector3};
use parry3d_f64::shape::ConvexPolyhedron;

use crate::Mesh;

/// One face an object can rest on, in the object frame.
#[derive(Clone, Debug, PartialEq)]
pub struct RestingFace {
    /// Outward normal of the hull face (points into the table when resting).
    pub normal: Vector3<f64>,
    /// Distance of the face plane from the object origin along `normal`.
    pub support: f64,
    /// Area of the hull face, square metres.
    pub area: f64,
}

impl RestingFace {
    /// The rotation that turns this face down (its normal to world −z), before any yaw.
    pub fn face_down(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::rotation_between(&self.normal, &-Vector3::z()).unwrap_or_else(|| {
            // The normal is +z: any half turn about a horizontal axis puts it down.
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
        })
    }
}

/// Centre of mass of the solid bounded by a closed mesh (uniform density); the vertex mean
/// when the mesh encloses no volume (an open scan).
pub fn centre_of_mass(mesh: &Mesh) -> Point3<f64> {
    mesh.volume_centroid().unwrap_or_else(|| {
        let sum: Vector3<f64> = mesh.positions.iter().map(|p| p.coords).sum();
        Point3::from(sum / mesh.positions.len().max(1) as f64)
    })
}

/// The faces of `hull` an object with its centre of mass at `com` rests on stably: the
/// centre projects (along the face normal) strictly inside the face.
pub fn stable_faces(hull: &ConvexPolyhedron, com: &Point3<f64>) -> Vec<RestingFace> {
    let adjacency = hull.vertices_adj_to_face();
    hull.faces()
        .iter()
        .filter_map(|face| {
            let first = face.first_vertex_or_edge as usize;
            let ids = &adjacency[first..first + face.num_vertices_or_edges as usize];
            let corners: Vec<Point3<f64>> =
                ids.iter().map(|&i| hull.points()[i as usize]).collect();
            let normal = face.normal.into_inner();
            let (u, v) = plane_axes(&normal);
            let flat = |p: &Point3<f64>| Point2::new(p.coords.dot(&u), p.coords.dot(&v));
            let polygon = convex_hull_2d(&corners.iter().map(flat).collect::<Vec<_>>());
            let area = polygon_area(&polygon);
            let inside = strictly_inside(&polygon, &flat(com));
            (area > 0.0 && inside).then(|| RestingFace {
                normal,
                support: corners[0].coords.dot(&normal),
                area,
            })
        })
        .collect()
}

/// Two orthonormal axes spanning the plane of the unit `normal` (face coordinates).
pub fn plane_axes(normal: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let u = normal
        .cross(&Vector3::x())
        .try_normalize(1e-6)
        .unwrap_or_else(|| normal.cross(&Vector3::y()).normalize());
    (u, normal.cross(&u))
}

/// Convex hull of planar points, counter-clockwise (Andrew's monotone chain; collinear
/// points dropped).
pub fn convex_hull_2d(points: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    let turns_left = |h: &[Point2<f64>], p: &Point2<f64>| {
        let (a, b) = (h[h.len() - 2], h[h.len() - 1]);
        (b - a).perp(&(p - a)) > 0.0
    };
    let mut hull: Vec<Point2<f64>> = Vec::with_capacity(2 * sorted.len());
    for pass in [sorted.clone(), sorted.into_iter().rev().collect()] {
        let start = hull.len();
        for p in pass {
            while hull.len() >= start + 2 && !turns_left(&hull, &p) {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Area of a counter-clockwise convex polygon.
fn polygon_area(polygon: &[Point2<f64>]) -> f64 {
    let n = polygon.len();
    (0..n)
        .map(|i| {
            let (a, b) = (polygon[i], polygon[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum::<f64>()
        .abs()
        / 2.0
}

/// Whether `p` lies inside a convex polygon, off its boundary (either winding).
pub fn strictly_inside(polygon: &[Point2<f64>], p: &Point2<f64>) -> bool {
    let n = polygon.len();
    if n < 3 {
        return false;
    }
    let side = |i: usize| {
        let (a, b) = (polygon[i], polygon[(i + 1) % n]);
        (b - a).perp(&(p - a))
    };
    let sides: Vec<f64> = (0..n).map(side).collect();
    sides.iter().all(|&s| s > 1e-12) || sides.iter().all(|&s| s < -1e-12)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planar_hull_drops_inner_and_collinear_points() {
        let p = |x: f64, y: f64| Point2::new(x, y);
        let points = [
            p(0., 0.),
            p(2., 0.),
            p(1., 0.),
            p(2., 2.),
            p(1., 1.),
            p(0., 2.),
            p(0., 1.),
        ];
        let hull = convex_hull_2d(&points);
        assert_eq!(hull, vec![p(0., 0.), p(2., 0.), p(2., 2.), p(0., 2.)]);
        assert_eq!(polygon_area(&hull), 4.0);
        assert!(strictly_inside(&hull, &p(1.0, 1.0)));
        assert!(!strictly_inside(&hull, &p(2.0, 1.0)));
    }
}
