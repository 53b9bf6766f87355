//! The robot as the third-person views draw it: one mesh per link, made from the URDF's own
//! collision geometry (boxes, cylinders, capsules, convex hulls), in the link's frame.

use densegrasp_core::{DataError, Mesh};
use nalgebra::{Isometry3, Point3};
use parry3d_f64::shape::{SharedShape, TypedShape};
use robot_model::RobotModel;

/// Segments around a cylinder or capsule: round enough at a few hundred pixels.
const ROUND_SEGMENTS: u32 = 20;

/// One drawable link of the robot.
#[derive(Clone, Debug)]
pub struct LinkMesh {
    /// Index of the link in the robot's description (and in `RobotModel::link_poses`).
    pub link: usize,
    /// The link's name.
    pub name: String,
    /// Its shapes merged into one mesh, link frame, triangles facing outward.
    pub mesh: Mesh,
}

/// Every link of `robot` that has collision geometry, as meshes of `colour`.
pub fn link_meshes(robot: &RobotModel, colour: [u8; 3]) -> Result<Vec<LinkMesh>, DataError> {
    let mut links = Vec::new();
    for (index, info) in robot.description().links.iter().enumerate() {
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        for (k, (shape, local)) in info.shapes.iter().enumerate() {
            let (points, tris) = trimesh(shape).ok_or_else(|| {
                DataError::invalid(
                    format!("{}.collision[{k}]", info.name),
                    "shape kind the views cannot draw",
                )
            })?;
            append_outward(&mut positions, &mut triangles, &points, &tris, local);
        }
        if !triangles.is_empty() {
            links.push(LinkMesh {
                link: index,
                name: info.name.clone(),
                mesh: Mesh::uniform(positions, triangles, colour),
            });
        }
    }
    Ok(links)
}

/// Vertices and triangles.
type Triangles = (Vec<Point3<f64>>, Vec<[u32; 3]>);

/// The triangles of one convex collision shape, in its own frame.
fn trimesh(shape: &SharedShape) -> Option<Triangles> {
    Some(match shape.as_typed_shape() {
        TypedShape::Cuboid(c) => c.to_trimesh(),
        TypedShape::Cylinder(c) => c.to_trimesh(ROUND_SEGMENTS),
        TypedShape::Capsule(c) => c.to_trimesh(ROUND_SEGMENTS, ROUND_SEGMENTS / 2),
        TypedShape::Ball(b) => b.to_trimesh(ROUND_SEGMENTS, ROUND_SEGMENTS / 2),
        TypedShape::ConvexPolyhedron(c) => c.to_trimesh(),
        _ => return None,
    })
}

/// Appends a convex shape's triangles moved by `local`, each turned to face away from the
/// shape's centre (the renderer culls back faces; parry's winding is not promised).
fn append_outward(
    positions: &mut Vec<Point3<f64>>,
    triangles: &mut Vec<[u32; 3]>,
    points: &[Point3<f64>],
    tris: &[[u32; 3]],
    local: &Isometry3<f64>,
) {
    let first = positions.len() as u32;
    let centre = points
        .iter()
        .map(|p| p.coords)
        .sum::<nalgebra::Vector3<f64>>()
        / points.len() as f64;
    positions.extend(points.iter().map(|p| local * p));
    for &[a, b, c] in tris {
        let [pa, pb, pc] = [a, b, c].map(|i| points[i as usize]);
        let normal = (pb - pa).cross(&(pc - pa));
        let outward = normal.dot(&(pa.coords - centre)) >= 0.0;
        let tri = if outward { [a, b, c] } else { [a, c, b] };
        triangles.push(tri.map(|i| first + i));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shaped_link_of_the_hsr_is_drawn_with_outward_triangles() {
        let robot = RobotModel::hsrb();
        let links = link_meshes(&robot, [1, 2, 3]).unwrap();
        let shaped = robot
            .description()
            .links
            .iter()
            .filter(|l| !l.shapes.is_empty())
            .count();
        assert_eq!(links.len(), shaped);
        for name in [
            "base_link",
            "arm_flex_link",
            "hand_palm_link",
            "hand_l_distal_link",
        ] {
            assert!(links.iter().any(|l| l.name == name), "{name}");
        }
        // Each link is a union of convex pieces: a closed surface with outward triangles has a
        // positive enclosed volume (divergence theorem), equal to the pieces' volumes.
        for l in &links {
            let volume: f64 = l
                .mesh
                .triangles
                .iter()
                .map(|t| {
                    let [a, b, c] = t.map(|i| l.mesh.positions[i as usize].coords);
                    a.dot(&b.cross(&c)) / 6.0
                })
                .sum();
            let info = &robot.description().links[l.link];
            let expected: f64 = info
                .shapes
                .iter()
                .map(|(s, _)| s.mass_properties(1.0).mass())
                .sum();
            assert!(
                (volume - expected).abs() < 0.05 * expected,
                "{}: {volume} vs {expected}",
                l.name
            );
        }
    }
}
