//! The paper's protocol layouts: every object at a few random locations on the table, and at
//! each location in a few random orientations (four locations × three orientations in the
//! paper, 12 attempts per object).
//!
//! A location is where the centre of an object's bounding box stands. Locations are drawn so
//! that the objects' bounding spheres about those centres are disjoint in plan view and inside
//! the table's margin; then every resting orientation at those locations lies on the table and clear of
//! the other objects (no stacking), so orientations are drawn independently of each other and
//! of the location.

use nalgebra::{Isometry3, Point2, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{table_centre, uniform, Placement, RigidBody, Scene, SceneBuilder, SceneError};

/// Whole layouts redrawn before a table counts as too small for the objects.
const LAYOUT_RESTARTS: usize = 20;

/// An object to place, with its bounding sphere: the centre of its bounding box (object
/// frame) and the largest distance of the hull from it. No rotation about the centre takes the
/// object out of the vertical cylinder of this radius around it.
#[derive(Clone, Copy)]
struct Piece<'b> {
    body: &'b RigidBody,
    annotated: bool,
    centre: Point3<f64>,
    radius: f64,
}

impl<'b> Piece<'b> {
    fn new(body: &'b RigidBody, annotated: bool) -> Self {
        let points = body.hull.points();
        let centre = densegrasp_core::Aabb::from_points(points).center();
        let radius = points
            .iter()
            .map(|p| (p - centre).norm())
            .fold(0.0, f64::max);
        Piece {
            body,
            annotated,
            centre,
            radius,
        }
    }
}

/// Where one object stands: the table position of its bounding sphere's centre.
struct Location<'b> {
    piece: Piece<'b>,
    xy: Point2<f64>,
}

impl SceneBuilder {
    /// Every catalog object (and the configured number of distractors) at locations drawn from
    /// `location_seed`, each resting on a stable face with a yaw drawn from
    /// `orientation_seed`. The table's look and the light come from the location seed, so the
    /// orientations of one location differ only in the objects' poses.
    pub fn protocol_layout(
        &self,
        location_seed: u64,
        orientation_seed: u64,
    ) -> Result<Scene, SceneError> {
        let mut rng = ChaCha8Rng::seed_from_u64(location_seed);
        let locations = self.locations(&mut rng)?;
        let mut orientation_rng = ChaCha8Rng::seed_from_u64(orientation_seed);
        let objects = locations
            .iter()
            .map(|location| {
                let piece = &location.piece;
                let face = self.pick_face(piece.body, &mut orientation_rng);
                let yaw = UnitQuaternion::from_axis_angle(
                    &Vector3::z_axis(),
                    orientation_rng.random_range(0.0..std::f64::consts::TAU),
                );
                let rotation = yaw * face.face_down();
                // The sphere's centre over the location; the face on the table.
                let centre = rotation * piece.centre;
                let position = Vector3::new(
                    location.xy.x - centre.x,
                    location.xy.y - centre.y,
                    self.config.table.height + face.support,
                );
                Placement {
                    obj_id: piece.body.obj_id,
                    world_from_object: Isometry3::from_parts(
                        Translation3::from(position),
                        rotation,
                    ),
                    annotated: piece.annotated,
                }
            })
            .collect();
        Ok(self.finish(objects, &mut rng))
    }

    fn locations(&self, rng: &mut ChaCha8Rng) -> Result<Vec<Location<'_>>, SceneError> {
        let c = &self.config;
        let n_distractors =
            rng.random_range(c.distractors_per_scene[0]..=c.distractors_per_scene[1]);
        let mut pieces: Vec<Piece> = self.objects.iter().map(|b| Piece::new(b, true)).collect();
        for _ in 0..n_distractors {
            let body = &self.distractors[rng.random_range(0..self.distractors.len())];
            pieces.push(Piece::new(body, false));
        }
        // The largest first: a big object finds no room between small ones scattered at random.
        pieces.sort_by(|a, b| b.radius.total_cmp(&a.radius));
        let mut stuck = None;
        for _ in 0..LAYOUT_RESTARTS {
            match self.try_locations(&pieces, rng) {
                Ok(locations) => return Ok(locations),
                Err(obj_id) => stuck = Some(obj_id),
            }
        }
        Err(SceneError::TableTooSmall {
            size_x: c.table.size[0],
            size_y: c.table.size[1],
            objects: pieces.len(),
            obj_id: stuck.unwrap_or_default(),
            attempts: c.placement.max_attempts * LAYOUT_RESTARTS,
        })
    }

    /// One sequential draw of all locations; `Err(obj_id)` names the object that found no room.
    fn try_locations<'b>(
        &self,
        pieces: &[Piece<'b>],
        rng: &mut ChaCha8Rng,
    ) -> Result<Vec<Location<'b>>, u32> {
        let table = &self.config.table;
        let centre = table_centre(table);
        let margin = self.config.placement.edge_margin;
        let mut placed: Vec<Location<'b>> = Vec::with_capacity(pieces.len());
        for &piece in pieces {
            let radius = piece.radius;
            let half = [
                table.size[0] / 2.0 - margin - radius,
                table.size[1] / 2.0 - margin - radius,
            ];
            if half[0] < 0.0 || half[1] < 0.0 {
                return Err(piece.body.obj_id);
            }
            let free = (0..self.config.placement.max_attempts).find_map(|_| {
                let xy = Point2::new(
                    uniform(rng, [centre.x - half[0], centre.x + half[0]]),
                    uniform(rng, [centre.y - half[1], centre.y + half[1]]),
                );
                let clear = placed
                    .iter()
                    .all(|other| (other.xy - xy).norm() >= radius + other.piece.radius);
                clear.then_some(xy)
            });
            let xy = free.ok_or(piece.body.obj_id)?;
            placed.push(Location { piece, xy });
        }
        Ok(placed)
    }
}
