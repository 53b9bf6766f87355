//! Domain randomization of synthesized frames, so that networks trained on renders only meet
//! real cameras (`randomization:` in `configs/synth.yaml`): procedural or photo textures on
//! the table, floor and wall; distractors repainted in random colours and textures; extra
//! lights of random colour, intensity and direction, with highlights; the colour camera's
//! exposure, white balance, gamma, saturation, blur and noise; depth holes on dark and glossy
//! surfaces and colour–depth misregistration.
//!
//! Every draw comes from its own seed stream of the scene or view seed, so a config without
//! randomization renders exactly what it rendered before the section existed, and the same
//! seed gives the same bytes.

mod config;
pub mod depth;
pub mod image;
pub mod textures;

use std::path::Path;
use std::sync::Arc;

use densegrasp_core::config::Validate;
use densegrasp_core::{mix, CameraIntrinsics, DataError, Texture};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub use config::{
    DepthConfig, ImageConfig, LightsConfig, PaintConfig, RandomizationConfig, SurfaceConfig,
};

use crate::render::{Light, Paint, RenderMesh};
use crate::scene::{Interval, Scene};

/// Seed streams of the randomization, one per kind of draw.
const SURFACES: u64 = 0xD5_0001;
const LIGHTS: u64 = 0xD5_0002;
const PAINT: u64 = 0xD5_0003;
const IMAGE: u64 = 0xD5_0004;
const DEPTH: u64 = 0xD5_0005;

/// A uniform draw from `[lo, hi]`, `lo` without drawing when the interval is one value.
pub(crate) fn draw(rng: &mut ChaCha8Rng, [lo, hi]: Interval) -> f64 {
    if hi > lo {
        rng.random_range(lo..=hi)
    } else {
        lo
    }
}

/// The randomization of one config, its photos loaded.
pub struct Randomizer {
    config: RandomizationConfig,
    photos: Vec<Arc<Texture>>,
}

impl Randomizer {
    /// Checks `config` and loads its photos (a relative folder from `base`).
    pub fn new(config: RandomizationConfig, base: &Path) -> Result<Self, DataError> {
        config.validate().map_err(|e| e.within("randomization"))?;
        let photos = match &config.surfaces.photos {
            Some(dir) => textures::load_photos(&base.join(dir), "randomization.surfaces.photos")?,
            None => Vec::new(),
        };
        Ok(Self { config, photos })
    }

    /// Textures the scene's fixtures and adds lights; `seed` is the scene's.
    pub fn dress_scene(&self, scene: &mut Scene, seed: u64) {
        let s = &self.config.surfaces;
        let mut rng = ChaCha8Rng::seed_from_u64(mix(seed, SURFACES));
        for fixture in &mut scene.fixtures {
            if !rng.random_bool(s.textured) {
                continue;
            }
            let texture = if !self.photos.is_empty() && rng.random_bool(s.photo_share) {
                Arc::clone(&self.photos[rng.random_range(0..self.photos.len())])
            } else {
                Arc::new(textures::procedural(&mut rng))
            };
            // The wall stands in the y–z plane; table and floor lie in x–y.
            let axes = if fixture.name == "wall" {
                [1, 2]
            } else {
                [0, 1]
            };
            let tile = draw(&mut rng, s.tile);
            let mesh = &mut fixture.mesh;
            mesh.uvs = Some(textures::planar_uvs(&mesh.positions, axes, tile));
            mesh.texture = Some(texture);
            mesh.colors = None;
        }
        self.add_lights(scene, seed);
    }

    fn add_lights(&self, scene: &mut Scene, seed: u64) {
        let l = &self.config.lights;
        let mut rng = ChaCha8Rng::seed_from_u64(mix(seed, LIGHTS));
        let extra = if l.extra[1] > l.extra[0] {
            rng.random_range(l.extra[0]..=l.extra[1])
        } else {
            l.extra[0]
        };
        for _ in 0..extra {
            let elevation = draw(&mut rng, l.elevation_deg).to_radians();
            let azimuth = rng.random_range(0.0..std::f64::consts::TAU);
            let intensity = draw(&mut rng, l.intensity);
            scene.lighting.lights.push(Light {
                direction: Vector3::new(
                    elevation.cos() * azimuth.cos(),
                    elevation.cos() * azimuth.sin(),
                    elevation.sin(),
                ),
                colour: [intensity; 3],
                specular: 0.0,
                shininess: 1.0,
            });
        }
        let mut tint = |c: &mut [f64; 3]| {
            if l.tint > 0.0 {
                c.iter_mut()
                    .for_each(|c| *c *= 1.0 + rng.random_range(-l.tint..=l.tint));
            }
        };
        tint(&mut scene.lighting.ambient);
        for light in &mut scene.lighting.lights {
            tint(&mut light.colour);
        }
        for light in &mut scene.lighting.lights {
            light.specular = draw(&mut rng, l.specular);
            light.shininess = draw(&mut rng, l.shininess).max(1.0);
        }
    }

    /// A new look for distractor `mesh` in a scene (`seed`: the scene's and the placement's),
    /// or `None` to keep its own.
    pub fn paint(&self, mesh: &RenderMesh, seed: u64) -> Option<RenderMesh> {
        let p = &self.config.distractors;
        let mut rng = ChaCha8Rng::seed_from_u64(mix(seed, PAINT));
        if !rng.random_bool(p.repainted) {
            return None;
        }
        let paint = if rng.random_bool(p.textured) {
            let texture = Arc::new(textures::procedural(&mut rng));
            let axes = [[0, 1], [1, 2], [0, 2]][rng.random_range(0..3)];
            let tile = draw(&mut rng, p.tile);
            Paint::Texture {
                uvs: textures::planar_uvs(mesh.positions(), axes, tile),
                texture,
            }
        } else {
            Paint::Colour(textures::random_colour(&mut rng))
        };
        mesh.repainted(paint)
    }

    /// The camera effects on one measured view (`seed`: the view's): colour in place, then
    /// the depth artefacts, which look at the rendered colour `clean_rgb`.
    pub fn camera_effects(
        &self,
        camera: &CameraIntrinsics,
        clean_rgb: &[u8],
        rgb: &mut [u8],
        depth: &mut Vec<f32>,
        seed: u64,
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(mix(seed, IMAGE));
        image::apply(&self.config.image, rgb, camera.width as usize, &mut rng);
        let mut rng = ChaCha8Rng::seed_from_u64(mix(seed, DEPTH));
        depth::apply(&self.config.depth, camera, clean_rgb, depth, &mut rng);
    }
}
