//! Finger contacts: each finger's pad shapes swept along the closing axis onto the model
//! (where the pads first touch, as a rigid pad does, not where a ray from the fingertip
//! would), and probe rays around each contact that measure how far it sits from a face edge.

use nalgebra::{Isometry3, Point3, Unit, Vector3};
use parry3d_f64::query::{self, Ray, RayCast, ShapeCastOptions, ShapeCastStatus};
use parry3d_f64::shape::TriMesh;

use crate::candidates::Candidate;
use crate::force_closure::Contact;
use crate::obstacles::HandPart;

/// Where both fingers touch, and their distance to the edges of the faces they touch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactPair {
    /// The first finger's contact, then the second's (see [`Candidate::closing`]), world frame.
    pub contacts: [Contact; 2],
    /// The pads' distance once both touch (the open distance less both fingers' travel): the
    /// closed opening, metres.
    pub width: f64,
    /// Cosine of the worst angle between a contact normal and the closing axis: the pads
    /// squeeze along that axis, and the squeeze stays put only while it lies inside both
    /// friction cones.
    pub antipodality: f64,
    /// The smallest probe offset at which a probe left the face, metres (0: none held).
    pub edge_margin: f64,
    /// How far the middle of the pad rows that touch lies from the nearer end of its pad,
    /// along the approach, the smaller of both fingers': 0 when a pad touches with its rim
    /// only (the object then slips out past it), half the pad's length when centred.
    pub pad_margin: f64,
}

/// Rows across each pad's face, along the approach, that [`find_contacts`] probes for the
/// pad's share in the contact.
const PAD_ROWS: usize = 21;

/// Columns across each pad's face, through the middle of its touching rows, that centre the
/// contact point across the pad.
const PAD_COLUMNS: usize = 7;

/// A pad row whose surface lies this close to the contact's tangent plane shares in the
/// contact, metres: the give of a pad's rubber and of a scanned surface.
const PAD_TOUCH_TOLERANCE: f64 = 0.002;

/// One finger's first touch: the contact, how far the finger travelled, and the pad margin.
struct PadTouch {
    contact: Contact,
    travel: f64,
    pad_margin: f64,
}

/// Sweeps one finger's `pads` (world) along `dir` by at most `reach` onto the mesh. `None` when
/// they touch nothing, or already overlap it.
fn touch(
    mesh: &TriMesh,
    pose: &Isometry3<f64>,
    pads: &[HandPart],
    dir: &Vector3<f64>,
    approach: &Vector3<f64>,
    reach: f64,
) -> Option<PadTouch> {
    let still = Vector3::zeros();
    let options = ShapeCastOptions::with_max_time_of_impact(reach);
    let (hit, pad) = pads
        .iter()
        .filter_map(|part| {
            let (shape, at) = part;
            let hit =
                query::cast_shapes(pose, &still, mesh, at, dir, shape.as_ref(), options).ok()??;
            Some((hit, part))
        })
        .min_by(|a, b| a.0.time_of_impact.total_cmp(&b.0.time_of_impact))?;
    if hit.status == ShapeCastStatus::PenetratingOrWithinTargetDist {
        return None;
    }
    let outward = pose * hit.normal1.into_inner();
    let inward = if outward.dot(dir) < 0.0 {
        -outward
    } else {
        outward
    };
    let first = Contact {
        point: pose * hit.witness1,
        normal: Unit::try_new(inward, 1e-12)?,
    };
    let travel = hit.time_of_impact;
    let patch = patch(mesh, pose, pad, &first, dir, approach, (travel, reach));
    Some(PadTouch {
        contact: Contact {
            point: patch.centre,
            ..first
        },
        travel,
        pad_margin: patch.margin,
    })
}

/// Where a pad shares in its contact: sample points on the pad's face (its local box's side
/// facing `dir`), the pad moved by `travel`, each with a ray along `dir`. Rows down the face
/// through the first touch, then columns across it through the touching rows' middle.
struct Patch {
    /// Distance from the touching rows' middle (down the face, along the box axis nearest the
    /// approach) to the nearer end of the face, metres; 0 when none touches.
    margin: f64,
    /// The patch's middle on the tangent plane (world): rows and columns through the first
    /// touch, each centred on its touching samples. The shape cast's own witness may lie
    /// anywhere along a line or face contact.
    centre: Point3<f64>,
}

fn patch(
    mesh: &TriMesh,
    pose: &Isometry3<f64>,
    (shape, at): &HandPart,
    contact: &Contact,
    dir: &Vector3<f64>,
    approach: &Vector3<f64>,
    (travel, reach): (f64, f64),
) -> Patch {
    let none = Patch {
        margin: 0.0,
        centre: contact.point,
    };
    let aabb = shape.compute_local_aabb();
    let (centre, half) = (aabb.center(), aabb.half_extents());
    let local_dir = at.inverse_transform_vector(dir);
    let face = local_dir.iamax();
    let local_approach = at.inverse_transform_vector(approach);
    let mut others = (0..3).filter(|&k| k != face);
    let (Some(a), Some(b)) = (others.next(), others.next()) else {
        return none;
    };
    let (along, across) = if local_approach[a].abs() >= local_approach[b].abs() {
        (a, b)
    } else {
        (b, a)
    };
    let n = contact.normal.into_inner();
    let facing = n.dot(dir);
    if facing <= 1e-6 {
        return none;
    }
    // Rays start a little behind the face, inside the pad, so a surface at the face counts.
    let back = 0.002;
    let moved = Isometry3::translation(dir.x * travel, dir.y * travel, dir.z * travel) * at;
    let to_pad = moved.inverse();
    let first = to_pad * contact.point;
    let on_face = |k_along: f64, k_across: f64| {
        let mut local = centre;
        local[face] += half[face] * local_dir[face].signum();
        local[along] = k_along;
        local[across] = k_across;
        moved * local - dir * back
    };
    // Down the face: the rows where the surface lies on the contact's tangent plane (within
    // the give). A flat face counts whole whatever the pad's tilt or the object's turn (the
    // squeeze turns it flush); a curved one only around the contact line, so a pad whose
    // end cuts that line touches with its rim.
    let on_tangent_plane = |origin: Point3<f64>| {
        let on_plane = n.dot(&(contact.point - origin)) / facing;
        let ray = Ray::new(origin, *dir);
        mesh.cast_ray(pose, &ray, on_plane + PAD_TOUCH_TOLERANCE, true)
            .is_some_and(|toi| (toi - on_plane).abs() <= PAD_TOUCH_TOLERANCE)
    };
    // Across it the squeeze turns the object about the approach until it bears on the pad
    // wherever it lies behind it: a column shares in the contact where its ray meets the
    // object within the finger's travel.
    let behind = |origin: Point3<f64>| {
        let ray = Ray::new(origin, *dir);
        mesh.cast_ray(pose, &ray, back + reach, true).is_some()
    };
    let samples = |axis: usize, count: usize| -> Vec<f64> {
        (0..count)
            .map(|r| centre[axis] + half[axis] * (2.0 * r as f64 / (count - 1) as f64 - 1.0))
            .collect()
    };
    let middle = |hits: Vec<f64>| Some(0.5 * (hits.first()? + hits.last()?));
    let across_at =
        first[across].clamp(centre[across] - half[across], centre[across] + half[across]);
    let Some(row_middle) = middle(
        samples(along, PAD_ROWS)
            .into_iter()
            .filter(|&k| on_tangent_plane(on_face(k, across_at)))
            .collect(),
    ) else {
        return none;
    };
    let column_middle = middle(
        samples(across, PAD_COLUMNS)
            .into_iter()
            .filter(|&k| behind(on_face(row_middle, k)))
            .collect(),
    )
    .unwrap_or(across_at);
    let origin = on_face(row_middle, column_middle);
    Patch {
        margin: (half[along] - (row_middle - centre[along]).abs()).max(0.0),
        centre: origin + dir * (n.dot(&(contact.point - origin)) / facing),
    }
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

/// Closes both fingers' `pads` (world, the hand open by `opening` at the candidate; the
/// first finger's at −closing) towards each other until each touches the model. `None` when a
/// pad finds no surface, starts inside it, or the fingers would pass each other.
pub fn find_contacts(
    mesh: &TriMesh,
    pose: &Isometry3<f64>,
    candidate: &Candidate,
    pads: &[Vec<HandPart>; 2],
    opening: f64,
    probe_offsets: &[f64],
    normal_tolerance: f64,
) -> Option<ContactPair> {
    let approach = &candidate.approach;
    let c = candidate.closing.into_inner();
    let dirs = [c, -c];
    let a = approach.into_inner();
    let first = touch(mesh, pose, &pads[0], &dirs[0], &a, opening)?;
    let second = touch(mesh, pose, &pads[1], &dirs[1], &a, opening)?;
    let width = opening - first.travel - second.travel;
    if width <= 0.0 || (second.contact.point - first.contact.point).dot(&c) <= 0.0 {
        return None;
    }
    let antipodality = first
        .contact
        .normal
        .dot(&c)
        .min(second.contact.normal.dot(&-c));
    // Probe rays start where each contact's pad point was with the hand open.
    let starts = [(&first, dirs[0]), (&second, dirs[1])]
        .map(|(t, dir)| (t.contact.point - dir * t.travel, dir));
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
        .take_while(|&&d| {
            holds(starts[0], &first.contact.normal, d)
                && holds(starts[1], &second.contact.normal, d)
        })
        .last()
        .copied()
        .unwrap_or(0.0);
    Some(ContactPair {
        contacts: [first.contact, second.contact],
        width,
        antipodality,
        edge_margin,
        pad_margin: first.pad_margin.min(second.pad_margin),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry3d_f64::shape::{Cuboid, SharedShape};

    /// Two 4 mm thick pads, 20 mm along the approach (z) and 20 mm wide, their inner faces
    /// `opening` apart along x around `centre`.
    fn pads(centre: Point3<f64>, opening: f64) -> [Vec<HandPart>; 2] {
        let pad = SharedShape::new(Cuboid::new(Vector3::new(0.002, 0.01, 0.01)));
        [-1.0, 1.0].map(|side: f64| {
            let at = centre + Vector3::x() * side * (0.5 * opening + 0.002);
            vec![(pad.clone(), Isometry3::translation(at.x, at.y, at.z))]
        })
    }

    #[test]
    fn box_contacts_width_normals_and_margins() {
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
        let open = 0.08;
        let find = |c: &Candidate| {
            find_contacts(&mesh, &pose, c, &pads(c.centre, open), open, &probes, 0.3)
        };
        let pair = find(&candidate).unwrap();
        assert!((pair.width - 0.04).abs() < 1e-6, "{}", pair.width);
        assert!((pair.antipodality - 1.0).abs() < 1e-9);
        assert!((pair.contacts[0].point.x - 0.28).abs() < 1e-6);
        assert!((pair.contacts[0].normal.into_inner() - Vector3::x()).norm() < 1e-9);
        assert!((pair.contacts[1].normal.into_inner() + Vector3::x()).norm() < 1e-9);
        assert_eq!(pair.edge_margin, 0.008);
        // The box face covers both pads whole: their middle, 10 mm from either end.
        assert!((pair.pad_margin - 0.01).abs() < 1e-9, "{}", pair.pad_margin);
        // A centre beside the box: the pads miss.
        candidate.centre = Point3::new(0.3, 0.2, 0.05);
        assert!(find(&candidate).is_none());
        // Pads whose middle is 4.5 mm above the top face reach it with their lower part.
        candidate.centre = Point3::new(0.3, 0.0, 0.1045);
        let rim = find(&candidate).unwrap();
        assert!((rim.width - 0.04).abs() < 1e-6);
        // Rows every 1 mm: those 10 to 5 mm below the middle meet the face, their middle 2.5 mm
        // from the rim.
        assert!((rim.pad_margin - 0.0025).abs() < 1e-9, "{}", rim.pad_margin);
        // Pads wholly above the box touch nothing.
        candidate.centre = Point3::new(0.3, 0.0, 0.115);
        assert!(find(&candidate).is_none());
    }

    #[test]
    fn pads_above_a_cylinders_axis_touch_its_shoulder_with_their_rim() {
        // A cylinder of radius 2 cm lying along y: pads whose lower edge is 5 mm above its axis
        // touch its upper half at the pad's edge, where the surface normal leans 14.5° up
        // (asin 0.25) from the closing axis and the contacts lie closer than the diameter.
        let cylinder = parry3d_f64::shape::Cylinder::new(0.05, 0.02);
        let (v, i) = cylinder.to_trimesh(256);
        let mesh = TriMesh::new(v, i).unwrap();
        let pose = Isometry3::identity();
        let candidate = Candidate {
            id: 0,
            tier: 0,
            closing: Vector3::x_axis(),
            approach: -Vector3::z_axis(),
            centre: Point3::new(0.0, 0.0, 0.015),
            extent: 0.04,
        };
        let open = 0.06;
        let pair = find_contacts(
            &mesh,
            &pose,
            &candidate,
            &pads(candidate.centre, open),
            open,
            &[0.002],
            0.3,
        )
        .unwrap();
        // Touching at its lower edge (5 mm above the axis, 19.36 mm out), the surface leaves
        // its tangent plane (slope 5/19.36) by 1.56 mm at the row 12 mm above the axis and by
        // 2.10 mm at 13 mm: rows 5–12 mm share in the contact, their middle 3.5 mm from the
        // rim.
        assert!(
            (pair.pad_margin - 0.0035).abs() < 1e-9,
            "{}",
            pair.pad_margin
        );
        let lean = pair.antipodality.acos();
        assert!(
            (lean - 0.25_f64.asin()).abs() < 0.02,
            "{}°",
            lean.to_degrees()
        );
        // Each normal leans up out of the grip (pushing the cylinder down, out of the hand).
        assert!(pair.contacts.iter().all(|k| k.normal.z < -0.2));
        let chord = 2.0 * (0.02_f64.powi(2) - 0.005_f64.powi(2)).sqrt();
        assert!(
            (pair.width - chord).abs() < 3e-4,
            "{} vs {chord}",
            pair.width
        );
        // Centred on the axis, the pad faces touch at the widest point, square on.
        let level = Candidate {
            centre: Point3::origin(),
            ..candidate
        };
        let square = find_contacts(
            &mesh,
            &pose,
            &level,
            &pads(level.centre, open),
            open,
            &[0.002],
            0.3,
        )
        .unwrap();
        assert!(square.antipodality > 0.9995 && (square.width - 0.04).abs() < 1e-4);
        // Rows within 8.7 mm of the axis touch (√(20² − 18²)), symmetric about the pads'
        // middle.
        assert!(
            (square.pad_margin - 0.01).abs() < 1e-9,
            "{}",
            square.pad_margin
        );
    }
}
