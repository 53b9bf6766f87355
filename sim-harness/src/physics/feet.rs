//! A piece's feet: thin slabs just inside its flat supports. Parry's contact manifolds keep
//! four corners of one face (the first four, one after another), so a body on a support of
//! more corners, or on one that its hull splits into many faces, touches the table on a
//! sliver of it and rocks: a can on its many-sided base touches along its rim, and a scanned
//! bottle whose flat base is dozens of near-coplanar triangles stands on one small triangle at
//! a time and never comes to rest. The slabs make the whole support one contact face; they lie
//! inside the piece (within a support's flatness), so the shape does not change.

use densegrasp_core::{convex_hull_2d, plane_axes, strictly_inside};
use nalgebra::{Point2, Point3, Vector3};
use parry3d_f64::shape::{ConvexPolyhedron, SharedShape};

/// How far a foot reaches into its piece, metres.
const FOOT_THICKNESS: f64 = 0.002;

/// Faces whose normals are within this angle of a larger face's (cosine, 0.5°) and whose
/// corners lie within [`FLAT_WITHIN`] of its plane make one flat support with it.
const SAME_NORMAL_COS: f64 = 0.999_962;

/// Metres: a scan's flat base is flat to a fraction of a millimetre.
const FLAT_WITHIN: f64 = 0.0002;

/// A plane the whole body can rest on: a flat support of its hull with the centre of mass
/// over it.
#[derive(Clone, Copy, Debug)]
pub(super) struct RestingPlane {
    /// Outward normal.
    normal: Vector3<f64>,
    /// The plane's distance from the model origin along `normal`.
    offset: f64,
}

/// The planes the body made of `pieces` rests on: its hull's faces grouped into flat
/// supports (near-coplanar faces together), those with `com` projecting inside.
pub(super) fn resting_planes(pieces: &[ConvexPolyhedron], com: &Point3<f64>) -> Vec<RestingPlane> {
    let points: Vec<Point3<f64>> = pieces.iter().flat_map(|p| p.points().to_vec()).collect();
    let Some(hull) = ConvexPolyhedron::from_convex_hull(&points) else {
        return Vec::new();
    };
    let mut faces = hull_faces(&hull);
    // Largest first: each support grows around its largest face.
    faces.sort_by(|a, b| b.area.total_cmp(&a.area));
    let mut taken = vec![false; faces.len()];
    let mut planes = Vec::new();
    for seed in 0..faces.len() {
        if taken[seed] {
            continue;
        }
        let plane = faces[seed].plane();
        let members: Vec<usize> = (seed..faces.len())
            .filter(|&k| !taken[k] && faces[k].lies_on(&plane))
            .collect();
        for &k in &members {
            taken[k] = true;
        }
        let corners: Vec<Point3<f64>> = members
            .iter()
            .flat_map(|&k| faces[k].corners.iter().copied())
            .collect();
        let (u, v) = plane_axes(&plane.normal);
        let flat = |p: &Point3<f64>| Point2::new(p.coords.dot(&u), p.coords.dot(&v));
        let outline = convex_hull_2d(&corners.iter().map(flat).collect::<Vec<_>>());
        if strictly_inside(&outline, &flat(com)) {
            planes.push(plane);
        }
    }
    planes
}

/// The feet of one piece: two quadrilaterals half a quarter turn apart (an eight-cornered
/// cover) for each of its faces of more than four corners, and for each resting plane that
/// several of its faces share.
pub(super) fn feet(piece: &ConvexPolyhedron, resting: &[RestingPlane]) -> Vec<SharedShape> {
    let faces = hull_faces(piece);
    let many_cornered = faces
        .iter()
        .filter(|f| f.corners.len() > 4)
        .map(|f| f.corners.clone());
    let merged = resting.iter().filter_map(|plane| {
        let on: Vec<&Face> = faces.iter().filter(|f| f.lies_on(plane)).collect();
        (on.len() >= 2).then(|| {
            let corners = on.iter().flat_map(|f| f.corners.iter().copied()).collect();
            outline_on(corners, plane)
        })
    });
    let points = piece.points();
    let centre = points.iter().fold(Point3::origin(), |c, p| c + p.coords) / points.len() as f64;
    let mut feet = Vec::new();
    for ring in many_cornered.chain(merged).filter(|r| r.len() >= 3) {
        let n = ring.len();
        for start in [0, n / 8] {
            let corners: Vec<Point3<f64>> = (0..4).map(|k| ring[(start + k * n / 4) % n]).collect();
            let inner = corners.iter().map(|&p| {
                let to_centre = centre - p;
                let t = (FOOT_THICKNESS / to_centre.norm().max(FOOT_THICKNESS)).min(0.5);
                p + t * to_centre
            });
            let slab: Vec<Point3<f64>> = corners.iter().copied().chain(inner).collect();
            if let Some(foot) = SharedShape::convex_hull(&slab) {
                feet.push(foot);
            }
        }
    }
    feet
}

/// One of a hull's faces: its outward normal and its corners in order around it.
struct Face {
    normal: Vector3<f64>,
    corners: Vec<Point3<f64>>,
    area: f64,
}

impl Face {
    fn plane(&self) -> RestingPlane {
        RestingPlane {
            normal: self.normal,
            offset: self.corners[0].coords.dot(&self.normal),
        }
    }

    /// Whether the face is part of the flat support on `plane`.
    fn lies_on(&self, plane: &RestingPlane) -> bool {
        self.normal.dot(&plane.normal) >= SAME_NORMAL_COS
            && self
                .corners
                .iter()
                .all(|p| (p.coords.dot(&plane.normal) - plane.offset).abs() <= FLAT_WITHIN)
    }
}

fn hull_faces(hull: &ConvexPolyhedron) -> Vec<Face> {
    let adjacent = hull.vertices_adj_to_face();
    hull.faces()
        .iter()
        .map(|face| {
            let ring = &adjacent[face.first_vertex_or_edge as usize..]
                [..face.num_vertices_or_edges as usize];
            let corners: Vec<Point3<f64>> =
                ring.iter().map(|&i| hull.points()[i as usize]).collect();
            let normal = face.normal.into_inner();
            let area = (1..corners.len().saturating_sub(1))
                .map(|k| {
                    0.5 * (corners[k] - corners[0])
                        .cross(&(corners[k + 1] - corners[0]))
                        .norm()
                })
                .sum();
            Face {
                normal,
                corners,
                area,
            }
        })
        .collect()
}

/// The convex outline of `corners` seen along the plane's normal, counter-clockwise, lifted
/// onto the outermost of them (what the body rests on).
fn outline_on(corners: Vec<Point3<f64>>, plane: &RestingPlane) -> Vec<Point3<f64>> {
    let normal = plane.normal;
    let (u, v) = plane_axes(&normal);
    let outermost = corners
        .iter()
        .map(|p| p.coords.dot(&normal))
        .fold(f64::MIN, f64::max);
    let flat: Vec<Point2<f64>> = corners
        .iter()
        .map(|p| Point2::new(p.coords.dot(&u), p.coords.dot(&v)))
        .collect();
    convex_hull_2d(&flat)
        .into_iter()
        .map(|q| Point3::from(u * q.x + v * q.y + normal * outermost))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hull(points: &[Point3<f64>]) -> ConvexPolyhedron {
        ConvexPolyhedron::from_convex_hull(points).unwrap()
    }

    /// A 10 cm square base whose centre and an edge's midpoint sit up to 0.1 mm below its
    /// corners, under an apex: the hull splits the base into near-coplanar triangles.
    fn pyramid_with_a_rough_base() -> ConvexPolyhedron {
        hull(&[
            Point3::new(-0.05, -0.05, 0.0),
            Point3::new(0.05, -0.05, 0.0),
            Point3::new(0.05, 0.05, 0.0),
            Point3::new(-0.05, 0.05, 0.0),
            Point3::new(0.0, 0.0, 0.08),
            Point3::new(0.0, 0.0, -0.0001),
            Point3::new(0.0, -0.05, -0.00005),
        ])
    }

    #[test]
    fn a_base_split_into_near_coplanar_faces_is_one_resting_plane_with_one_foot_across_it() {
        let pyramid = pyramid_with_a_rough_base();
        assert!(
            hull_faces(&pyramid)
                .iter()
                .filter(|f| f.normal.z < -0.99)
                .count()
                >= 3
        );
        let com = Point3::new(0.0, 0.0, 0.02);
        let planes = resting_planes(std::slice::from_ref(&pyramid), &com);
        // The base is one plane (the squat pyramid rests on its sides too: single faces).
        let base: Vec<_> = planes.iter().filter(|p| p.normal.z < -0.999).collect();
        assert_eq!(base.len(), 1, "{planes:?}");
        assert!(base[0].offset.abs() < 0.0002, "{planes:?}");
        let feet = feet(&pyramid, &planes);
        assert_eq!(feet.len(), 2);
        for foot in &feet {
            // Across the whole base, within its flatness, and no thicker than a foot.
            let aabb = foot.compute_local_aabb();
            assert!(aabb.mins.x < -0.0495 && aabb.maxs.x > 0.0495, "{aabb:?}");
            assert!(aabb.mins.z > -0.0002 && aabb.maxs.z < 0.0025, "{aabb:?}");
        }
        // Without the centre of mass over it, the base gets no foot.
        let beside = resting_planes(&[pyramid_with_a_rough_base()], &Point3::new(0.2, 0.0, 0.02));
        assert!(beside.iter().all(|p| p.normal.z > -0.999), "{beside:?}");
    }

    #[test]
    fn a_cube_gets_no_foot_and_a_prism_one_per_cap() {
        let cube: Vec<Point3<f64>> = (0..8)
            .map(|k| Point3::new((k & 1) as f64, ((k >> 1) & 1) as f64, ((k >> 2) & 1) as f64))
            .collect();
        let cube = hull(&cube);
        let centre = Point3::new(0.5, 0.5, 0.5);
        assert!(feet(&cube, &resting_planes(std::slice::from_ref(&cube), &centre)).is_empty());
        // A 64-sided prism: its sides are 5.6° apart, too far to merge; its caps are
        // many-cornered faces, two quadrilaterals each.
        let prism: Vec<Point3<f64>> = (0..128)
            .map(|k| {
                let a = (k % 64) as f64 * std::f64::consts::TAU / 64.0;
                Point3::new(0.03 * a.cos(), 0.03 * a.sin(), 0.1 * (k / 64) as f64)
            })
            .collect();
        let prism = hull(&prism);
        let planes = resting_planes(std::slice::from_ref(&prism), &Point3::new(0.0, 0.0, 0.05));
        assert_eq!(feet(&prism, &planes).len(), 4);
    }
}
