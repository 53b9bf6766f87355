//! Speed of the renderer on the five-object table scene ([`crate::scene::typical_scene`]):
//! milliseconds per frame (colour, depth, instance ids) on 1 and 2 threads.

use std::time::Instant;

use densegrasp_core::{CameraIntrinsics, FieldError};
use serde::Serialize;

use super::{Instance, RenderMesh, Renderer};
use crate::catalog::Catalog;
use crate::scene::{typical_scene, SceneError};

/// What to measure.
#[derive(Clone, Debug)]
pub struct RenderBenchConfig {
    /// The camera rendered with; its size sets the frame size.
    pub camera: CameraIntrinsics,
    /// Timed frames per thread count (after one warm-up frame); the median is reported.
    pub frames: usize,
    /// Seed of the table scene and its camera view.
    pub seed: u64,
}

impl Default for RenderBenchConfig {
    fn default() -> Self {
        Self {
            // The Xtion of configs/synth.yaml.
            camera: CameraIntrinsics::hsr_xtion(),
            frames: 50,
            seed: 1,
        }
    }
}

/// The figures (the field names are `bench render --json`'s output contract).
#[derive(Clone, Debug, Serialize)]
pub struct RenderBenchReport {
    /// Median milliseconds per frame on a one-thread pool.
    pub ms_per_frame_1_thread: f64,
    /// Median milliseconds per frame on a two-thread pool.
    pub ms_per_frame_2_threads: f64,
    /// Triangles of all instances (objects and fixtures) handed to the renderer.
    pub triangles: usize,
    /// Instances rendered: the scene's objects and fixtures.
    pub instances: usize,
    /// Pixels showing an object or fixture.
    pub covered_pixels: usize,
    /// Timed frames per thread count (the config's `frames`).
    pub frames: usize,
    /// Frame width, pixels.
    pub width: u32,
    /// Frame height, pixels.
    pub height: u32,
}

/// Renders the scene `frames` times on dedicated 1- and 2-thread pools; `on_frame` is called
/// after every frame (progress).
pub fn run_render_bench(
    config: &RenderBenchConfig,
    on_frame: impl Fn() + Sync,
) -> Result<RenderBenchReport, SceneError> {
    let catalog = Catalog::builtin()?;
    let (scene, world_from_camera) = typical_scene(&catalog, config.camera, config.seed)?;
    let camera_from_world = world_from_camera.inverse();
    let objects = scene
        .objects
        .iter()
        .map(|p| {
            let model = catalog.by_id(p.obj_id).ok_or_else(|| {
                SceneError::from(FieldError::new(
                    "objects",
                    format!("object {} is not in the catalog", p.obj_id),
                ))
            })?;
            Ok((
                RenderMesh::new(&model.mesh, &model.name)?,
                camera_from_world * p.world_from_object,
            ))
        })
        .collect::<Result<Vec<_>, SceneError>>()?;
    let fixtures = scene
        .fixtures
        .iter()
        .map(|f| Ok((RenderMesh::new(&f.mesh, f.name)?, camera_from_world)))
        .collect::<Result<Vec<_>, SceneError>>()?;
    let instances: Vec<Instance> = objects
        .iter()
        .chain(&fixtures)
        .zip(1..)
        .map(|((mesh, pose), id)| Instance {
            mesh,
            model_to_camera: *pose,
            id,
        })
        .collect();
    let renderer = Renderer::new(config.camera, 0.1)?;
    let light = scene.light_in(&world_from_camera);
    let median_ms = |threads: usize| -> Result<(f64, usize), SceneError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| SceneError::from(FieldError::new("threads", e.to_string())))?;
        pool.install(|| {
            let first = renderer.render(&instances, &light, scene.background_colour)?;
            let covered = first.instance.iter().filter(|&&i| i != 0).count();
            let mut times = Vec::with_capacity(config.frames);
            for _ in 0..config.frames {
                let start = Instant::now();
                let out = renderer.render(&instances, &light, scene.background_colour)?;
                times.push(start.elapsed().as_secs_f64() * 1e3);
                std::hint::black_box(out);
                on_frame();
            }
            times.sort_by(f64::total_cmp);
            Ok((
                times.get(times.len() / 2).copied().unwrap_or(f64::NAN),
                covered,
            ))
        })
    };
    let (ms_1, covered_pixels) = median_ms(1)?;
    let (ms_2, _) = median_ms(2)?;
    Ok(RenderBenchReport {
        ms_per_frame_1_thread: ms_1,
        ms_per_frame_2_threads: ms_2,
        triangles: instances.iter().map(|i| i.mesh.triangle_count()).sum(),
        instances: instances.len(),
        covered_pixels,
        frames: config.frames,
        width: config.camera.width,
        height: config.camera.height,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bench_renders_the_five_objects_on_the_table() {
        let config = RenderBenchConfig {
            frames: 1,
            ..RenderBenchConfig::default()
        };
        let report = run_render_bench(&config, || {}).unwrap();
        // Five objects plus at least the table.
        assert!(report.instances >= 6, "{report:?}");
        assert!(report.triangles > 1000, "{report:?}");
        // The table fills much of the view.
        assert!(report.covered_pixels > 640 * 480 / 4, "{report:?}");
        assert!(report.ms_per_frame_1_thread > 0.0 && report.ms_per_frame_2_threads > 0.0);
    }
}
