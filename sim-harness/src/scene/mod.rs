//! Table scenes: objects resting stably on a table in front of the HSR, seen by its head
//! camera.
//!
//! World frame: z up, the robot at the origin facing +x, the table centred on the x axis with
//! its top at z = table height. Object poses are world-from-object; camera poses are
//! world-from-camera with OpenCV optical axes; an object's pose in a view (BOP's m2c) is
//! `camera.inverse() * object`.
//!
//! Objects rest on a stable face of their convex hull (see [`RestingFace`]), at a random position
//! and yaw, never intersecting another object's hull (so never on top of one); partial
//! occlusion in the views is allowed. A crowded table is resampled a counted number of times
//! (`placement.max_attempts` per object) and then refused with [`SceneError::TableTooSmall`].

mod camera;
mod config;
mod layout;
mod resting;

use densegrasp_core::config::Validate;
use densegrasp_core::{CameraIntrinsics, DataError, FieldError, Mesh};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::query::intersection_test;
use rand::seq::IndexedRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::catalog::Catalog;
use crate::render::Lighting;

pub use camera::{check_camera_sees_table, CameraChoice};
pub(crate) use config::interval;
pub use config::{
    CameraConfig, FaceChoice, Interval, LightingConfig, PlacementConfig, SceneConfig, TableConfig,
};
pub use densegrasp_core::RestingFace;
pub use resting::RigidBody;

/// Why a scene could not be built.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// An object found no free spot on the table in the allowed tries: the table is too small
    /// or too crowded for the scene.
    #[error(
        "field `table.size`: the {size_x}×{size_y} m table is too small for {objects} objects: \
         object {obj_id} found no free place in {attempts} attempts"
    )]
    TableTooSmall {
        /// Table extent along x, metres (`table.size[0]`).
        size_x: f64,
        /// Table extent along y, metres (`table.size[1]`).
        size_y: f64,
        /// Objects and distractors the scene was to hold.
        objects: usize,
        /// BOP id of the object that found no place.
        obj_id: u32,
        /// Positions tried (`placement.max_attempts`, times the whole-layout restarts of a
        /// protocol layout).
        attempts: usize,
    },
    /// A config or model is invalid (names the field), or a file could not be read.
    #[error(transparent)]
    Data(#[from] DataError),
}

impl From<FieldError> for SceneError {
    fn from(e: FieldError) -> Self {
        Self::Data(e.into())
    }
}

/// One object on the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Placement {
    /// BOP id of the object, in the scene's catalog.
    pub obj_id: u32,
    /// Object frame → world frame, metres; the object rests on the table top.
    pub world_from_object: Isometry3<f64>,
    /// Annotated (in the dataset's ground truth) or clutter.
    pub annotated: bool,
}

/// A static, uniformly coloured box of the world (table, floor, wall).
#[derive(Clone, Debug, PartialEq)]
pub struct Fixture {
    /// `"table"`, `"floor"` or `"wall"`.
    pub name: &'static str,
    /// The box in world coordinates, metres, vertex-coloured (its model frame is the world
    /// frame).
    pub mesh: Mesh,
}

/// A table scene: the objects, the fixtures and the light (world frame).
#[derive(Clone, Debug)]
pub struct Scene {
    /// Everything resting on the table: annotated objects and distractors.
    pub objects: Vec<Placement>,
    /// The table top and, with `background`, the floor and the wall behind the table.
    pub fixtures: Vec<Fixture>,
    /// The light, its directions (from the surfaces towards each light) in the world frame:
    /// one white light drawn from `lighting` (domain randomization may add more).
    pub lighting: Lighting,
    /// RGB where nothing is drawn.
    pub background_colour: [u8; 3],
}

impl Scene {
    /// The light as seen from a camera at `world_from_camera`.
    pub fn light_in(&self, world_from_camera: &Isometry3<f64>) -> Lighting {
        let mut lighting = self.lighting.clone();
        for light in &mut lighting.lights {
            light.direction = world_from_camera.inverse_transform_vector(&light.direction);
        }
        lighting
    }
}

/// Builds scenes from one config and catalog (hulls and stable faces computed once).
#[derive(Debug)]
pub struct SceneBuilder {
    config: SceneConfig,
    intrinsics: CameraIntrinsics,
    objects: Vec<RigidBody>,
    distractors: Vec<RigidBody>,
}

impl SceneBuilder {
    /// Checks the config (including that the camera can see the table) and prepares the
    /// catalog's bodies.
    pub fn new(
        config: SceneConfig,
        catalog: &Catalog,
        intrinsics: CameraIntrinsics,
    ) -> Result<Self, SceneError> {
        config.validate()?;
        intrinsics.validate().map_err(|e| e.within("camera"))?;
        check_camera_sees_table(&config.camera, &intrinsics, table_centre(&config.table))?;
        if config.objects_per_scene[1] > catalog.objects.len() {
            return Err(SceneError::from(FieldError::new(
                "objects_per_scene",
                format!(
                    "up to {} distinct objects asked, the catalog has {}",
                    config.objects_per_scene[1],
                    catalog.objects.len()
                ),
            )));
        }
        if config.distractors_per_scene[1] > 0 && catalog.distractors.is_empty() {
            return Err(SceneError::from(FieldError::new(
                "distractors_per_scene",
                "the catalog has no distractors",
            )));
        }
        let bodies = |models: &[densegrasp_core::ObjectModel]| {
            models
                .iter()
                .map(RigidBody::of)
                .collect::<Result<Vec<_>, _>>()
        };
        Ok(Self {
            objects: bodies(&catalog.objects)?,
            distractors: bodies(&catalog.distractors)?,
            config,
            intrinsics,
        })
    }

    /// The scene config the builder was made with (validated).
    pub fn config(&self) -> &SceneConfig {
        &self.config
    }

    /// The camera intrinsics the builder checked the view of the table with.
    pub fn intrinsics(&self) -> &CameraIntrinsics {
        &self.intrinsics
    }

    /// A random scene, deterministic in `seed`.
    pub fn scene(&self, seed: u64) -> Result<Scene, SceneError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let c = &self.config;
        let n_objects = rng.random_range(c.objects_per_scene[0]..=c.objects_per_scene[1]);
        let n_distractors =
            rng.random_range(c.distractors_per_scene[0]..=c.distractors_per_scene[1]);
        let mut chosen: Vec<(&RigidBody, bool)> = self
            .objects
            .choose_multiple(&mut rng, n_objects)
            .map(|b| (b, true))
            .collect();
        for _ in 0..n_distractors {
            let k = rng.random_range(0..self.distractors.len());
            chosen.push((&self.distractors[k], false));
        }
        let total = chosen.len();
        let mut placed: Vec<(Placement, &RigidBody)> = Vec::with_capacity(total);
        for (body, annotated) in chosen {
            let pose = self
                .place(body, &placed, &mut rng)
                .ok_or(SceneError::TableTooSmall {
                    size_x: c.table.size[0],
                    size_y: c.table.size[1],
                    objects: total,
                    obj_id: body.obj_id,
                    attempts: c.placement.max_attempts,
                })?;
            let placement = Placement {
                obj_id: body.obj_id,
                world_from_object: pose,
                annotated,
            };
            placed.push((placement, body));
        }
        Ok(self.finish(placed.into_iter().map(|(p, _)| p).collect(), &mut rng))
    }

    /// The scene around placed objects: fixtures and light drawn from `rng`.
    fn finish(&self, objects: Vec<Placement>, rng: &mut ChaCha8Rng) -> Scene {
        let lighting = &self.config.lighting;
        Scene {
            objects,
            fixtures: self.fixtures(rng),
            lighting: {
                // Drawn in this order whatever else changes: the scenes' bytes depend on it.
                let direction = light_direction(lighting, rng);
                let ambient = uniform(rng, lighting.ambient);
                let diffuse = uniform(rng, lighting.diffuse);
                Lighting::single(direction, ambient, diffuse)
            },
            background_colour: random_colour(rng, [[40, 40, 40], [200, 200, 200]]),
        }
    }

    /// A random camera pose for a view of a scene, deterministic in `seed`.
    pub fn camera(&self, seed: u64) -> Isometry3<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let c = &self.config.camera;
        let jitter = c.target_jitter;
        let mut target = table_centre(&self.config.table);
        target.x += uniform(&mut rng, [-jitter, jitter]);
        target.y += uniform(&mut rng, [-jitter, jitter]);
        CameraChoice {
            target,
            distance: uniform(&mut rng, c.distance),
            tilt: uniform(&mut rng, c.tilt_deg).to_radians(),
            azimuth: uniform(&mut rng, c.azimuth_deg).to_radians(),
            pan_offset: uniform(&mut rng, c.pan_offset_deg).to_radians(),
        }
        .world_from_camera()
    }

    /// A resting pose on a free spot of the table, or `None` after the allowed attempts.
    fn place(
        &self,
        body: &RigidBody,
        placed: &[(Placement, &RigidBody)],
        rng: &mut ChaCha8Rng,
    ) -> Option<Isometry3<f64>> {
        let table = &self.config.table;
        let margin = self.config.placement.edge_margin;
        let centre = table_centre(table);
        let half = [table.size[0] / 2.0 - margin, table.size[1] / 2.0 - margin];
        for _ in 0..self.config.placement.max_attempts {
            let face = self.pick_face(body, rng);
            let yaw = UnitQuaternion::from_axis_angle(
                &Vector3::z_axis(),
                rng.random_range(0.0..std::f64::consts::TAU),
            );
            let rotation = yaw * face.face_down();
            // The footprint's extent around the object origin, to keep it on the table.
            let (lo, hi) = footprint(body, &rotation);
            let x_range = [centre.x - half[0] - lo.x, centre.x + half[0] - hi.x];
            let y_range = [centre.y - half[1] - lo.y, centre.y + half[1] - hi.y];
            if x_range[0] > x_range[1] || y_range[0] > y_range[1] {
                continue;
            }
            let position = Vector3::new(
                uniform(rng, x_range),
                uniform(rng, y_range),
                table.height + face.support,
            );
            let pose = Isometry3::from_parts(Translation3::from(position), rotation);
            let collides = placed.iter().any(|(other, other_body)| {
                intersection_test(
                    &pose,
                    &body.hull,
                    &other.world_from_object,
                    &other_body.hull,
                )
                .unwrap_or(true)
            });
            if !collides {
                return Some(pose);
            }
        }
        None
    }

    fn pick_face<'a>(&self, body: &'a RigidBody, rng: &mut ChaCha8Rng) -> &'a RestingFace {
        let faces = &body.stable_faces;
        match self.config.placement.face_choice {
            FaceChoice::Uniform => &faces[rng.random_range(0..faces.len())],
            FaceChoice::Area => {
                let total: f64 = faces.iter().map(|f| f.area).sum();
                let mut r = rng.random_range(0.0..total);
                faces
                    .iter()
                    .find(|f| {
                        r -= f.area;
                        r < 0.0
                    })
                    .unwrap_or(&faces[faces.len() - 1])
            }
        }
    }

    /// Table top, and (with `background`) a floor and a wall behind the table.
    fn fixtures(&self, rng: &mut ChaCha8Rng) -> Vec<Fixture> {
        let table = &self.config.table;
        let centre = table_centre(table);
        let thickness = 0.04;
        let mut fixtures = vec![Fixture {
            name: "table",
            mesh: Mesh::cuboid(
                Point3::new(centre.x, 0.0, table.height - thickness / 2.0),
                Vector3::new(table.size[0], table.size[1], thickness),
                random_colour(rng, table.colour),
            ),
        }];
        if self.config.background {
            let floor_colour = random_colour(rng, [[60, 50, 40], [180, 170, 160]]);
            fixtures.push(Fixture {
                name: "floor",
                mesh: Mesh::cuboid(
                    Point3::new(centre.x, 0.0, -0.05),
                    Vector3::new(8.0, 8.0, 0.1),
                    floor_colour,
                ),
            });
            let wall_distance = centre.x + table.size[0] / 2.0 + uniform(rng, [0.3, 1.5]);
            let wall_colour = random_colour(rng, [[90, 90, 90], [240, 240, 230]]);
            fixtures.push(Fixture {
                name: "wall",
                mesh: Mesh::cuboid(
                    Point3::new(wall_distance + 0.05, 0.0, 1.5),
                    Vector3::new(0.1, 8.0, 3.0),
                    wall_colour,
                ),
            });
        }
        fixtures
    }
}

/// Centre of the table top, world frame.
pub fn table_centre(table: &TableConfig) -> Point3<f64> {
    Point3::new(table.centre_x, 0.0, table.height)
}

/// Horizontal extent (min, max) of the hull rotated by `rotation`, relative to the origin.
fn footprint(body: &RigidBody, rotation: &UnitQuaternion<f64>) -> (Point3<f64>, Point3<f64>) {
    let rotated: Vec<Point3<f64>> = body.hull.points().iter().map(|p| rotation * p).collect();
    let aabb = densegrasp_core::Aabb::from_points(&rotated);
    (aabb.min, aabb.max)
}

fn uniform(rng: &mut ChaCha8Rng, [lo, hi]: Interval) -> f64 {
    if hi > lo {
        rng.random_range(lo..hi)
    } else {
        lo
    }
}

fn random_colour(rng: &mut ChaCha8Rng, [a, b]: [[u8; 3]; 2]) -> [u8; 3] {
    let t: f64 = rng.random();
    std::array::from_fn(|k| {
        (f64::from(a[k]) + t * (f64::from(b[k]) - f64::from(a[k]))).round() as u8
    })
}

fn light_direction(lighting: &LightingConfig, rng: &mut ChaCha8Rng) -> Vector3<f64> {
    let elevation = uniform(rng, lighting.elevation_deg).to_radians();
    let azimuth = rng.random_range(0.0..std::f64::consts::TAU);
    Vector3::new(
        elevation.cos() * azimuth.cos(),
        elevation.cos() * azimuth.sin(),
        elevation.sin(),
    )
}

/// The five-object table scene of the paper's experiment with the default config and one
/// camera view: what benchmarks and examples render.
pub fn typical_scene(
    catalog: &Catalog,
    intrinsics: CameraIntrinsics,
    seed: u64,
) -> Result<(Scene, Isometry3<f64>), SceneError> {
    let config = SceneConfig {
        distractors_per_scene: [0, 0],
        ..SceneConfig::default()
    };
    let builder = SceneBuilder::new(config, catalog, intrinsics)?;
    Ok((builder.scene(seed)?, builder.camera(seed)))
}

#[cfg(test)]
mod tests;
