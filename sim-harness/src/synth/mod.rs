//! Synthetic BOP datasets of the simulated table: scenes from [`crate::scene`], rendered by
//! [`crate::render`], measured through the Xtion model of [`crate::sensor`], written with
//! `perception::bop`.
//!
//! Output (`OUT/`): `camera.json`, `models/` (the annotated objects, mm), a train and a test
//! split (`SPLIT/SCENEID/` with every BOP file), per scene `scene_occlusion.json` (per image,
//! parallel to `scene_gt.json`: the paper's invisible surface percentage of each instance),
//! and `synth_config.yaml`, the config that made it. The dataset is assembled in
//! `OUT.staging` and renamed to `OUT` only when complete. Every random choice derives from the
//! config's seed, scene by scene, so the same config gives the same bytes whatever the thread
//! count; the test split draws from a seed stream of its own.

mod config;
mod visibility;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use densegrasp_core::config::{write_yaml, Validate};
use densegrasp_core::{
    mix, sibling_path, write_atomic, DataError, FieldError, ObjectModel, RgbdFrame,
};
use indicatif::ProgressBar;
use perception::bop::{
    CameraInfo, DatasetWriter, GtInfo, GtInstance, IfExists, ImageRecord, InstanceMasks,
};
use rayon::prelude::*;
use serde::Serialize;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::catalog::Catalog;
use crate::randomize::Randomizer;
use crate::render::{Instance, RenderMesh, Renderer};
use crate::scene::{check_camera_sees_table, table_centre, Scene, SceneBuilder, SceneError};
use crate::sensor::Xtion;

pub use config::SynthConfig;
pub use visibility::{invisible_surface_percentage, VISIBILITY_TOLERANCE};

/// Name of the per-scene occlusion file.
pub const SCENE_OCCLUSION: &str = "scene_occlusion.json";
/// Name of the config copy written into the dataset.
pub const CONFIG_COPY: &str = "synth_config.yaml";

/// Why synthesis stopped; [`synthesize`] then leaves nothing at the output folder.
#[derive(Debug, thiserror::Error)]
pub enum SynthError {
    /// A file or folder operation failed (checking the output folder, the final rename).
    #[error("{path}: {source}", path = path.display())]
    Io {
        /// The path the operation was on.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The output folder exists and is not empty; a run never writes into or over one.
    #[error("--out {path}: exists and is not empty; choose another folder", path = path.display())]
    OutputExists {
        /// The output folder given (`--out`).
        path: PathBuf,
    },
    /// A scene could not be built (e.g. the table is too small for its objects).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A config value, model or dataset file is invalid or could not be written; names the
    /// file and the field.
    #[error(transparent)]
    Data(#[from] DataError),
}

impl From<FieldError> for SynthError {
    fn from(e: FieldError) -> Self {
        Self::Data(e.into())
    }
}

/// What a run produced.
#[derive(Clone, Debug, PartialEq)]
pub struct SynthReport {
    /// The finished dataset's folder (`out`).
    pub root: PathBuf,
    /// Images written, both splits together.
    pub frames: usize,
    /// Wall-clock seconds of rendering and writing.
    pub seconds: f64,
}

impl SynthReport {
    /// Images written per wall-clock second.
    pub fn frames_per_second(&self) -> f64 {
        self.frames as f64 / self.seconds.max(1e-9)
    }
}

/// One instance's occlusion entry in `scene_occlusion.json`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct Occlusion {
    /// BOP id of the instance's object (as in `scene_gt.json`).
    pub obj_id: u32,
    /// Percentage (0–100) of the model's surface points the measured frame does not show
    /// (see [`invisible_surface_percentage`]).
    pub invisible_surface_percentage: f64,
}

/// The dataset's splits, in the order of their seed streams.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Split {
    /// The training split (`train_split`), seed stream 0.
    Train,
    /// The test split (`test_split`), seed stream 1.
    Test,
}

/// Everything needed to render a config's frames, prepared once.
pub struct Synthesizer {
    config: SynthConfig,
    catalog: Catalog,
    builder: SceneBuilder,
    /// One renderer and one sensor model per camera of `config.cameras()`.
    cameras: Vec<(Renderer, Xtion)>,
    randomizer: Option<Randomizer>,
    meshes: BTreeMap<u32, RenderMesh>,
}

/// Seed stream of a view's camera choice (drawn only when there are several cameras).
const CAMERA_CHOICE: u64 = 0xCA3E;
/// Seed stream of the distractors' paint of a scene.
const DISTRACTOR_PAINT: u64 = 0xD157;

/// Writes the dataset of `config` (catalog paths relative to `config_dir`) to `out`;
/// `progress` counts frames. Nothing appears at `out` unless the whole dataset was written.
pub fn synthesize(
    config: &SynthConfig,
    config_dir: &Path,
    out: &Path,
    progress: &ProgressBar,
) -> Result<SynthReport, SynthError> {
    config.validate()?;
    if !is_absent_or_empty(out)? {
        return Err(SynthError::OutputExists {
            path: out.to_path_buf(),
        });
    }
    let world = Synthesizer::new(config.clone(), config_dir)?;
    let staging = sibling_path(out, "staging");
    let result = world.write_staged(&staging, progress);
    let report = match result {
        Ok(report) => report,
        Err(e) => {
            remove_staging(&staging);
            return Err(e);
        }
    };
    std::fs::rename(&staging, out).map_err(|source| {
        remove_staging(&staging);
        SynthError::Io {
            path: out.to_path_buf(),
            source,
        }
    })?;
    Ok(SynthReport {
        root: out.to_path_buf(),
        ..report
    })
}

/// One rendered, measured and annotated image.
pub struct ViewFrame {
    /// The view's camera pose, camera frame → world frame, metres (written inverted, as
    /// `cam_R_w2c` / `cam_t_w2c`).
    pub world_from_camera: nalgebra::Isometry3<f64>,
    /// The measured frame: the render after the sensor model, depth in metres.
    pub rgbd: RgbdFrame,
    /// The annotated objects in ground-truth order, each with its model → camera pose.
    pub instances: Vec<GtInstance>,
    /// Boxes and pixel counts of each instance, parallel to `instances`.
    pub infos: Vec<GtInfo>,
    /// Full and visible silhouettes of each instance, parallel to `instances`.
    pub masks: Vec<InstanceMasks>,
    /// Invisible surface percentage of each instance, parallel to `instances`.
    pub occlusion: Vec<Occlusion>,
}

impl Synthesizer {
    /// Checks the config and prepares catalog, scene builder, renderer and sensor (catalog
    /// paths relative to `config_dir`).
    pub fn new(config: SynthConfig, config_dir: &Path) -> Result<Self, SynthError> {
        config.validate()?;
        let catalog = Catalog::from_config(&config.objects, config_dir)?
            .with_distractors(&config.distractors, config_dir)?;
        let builder = SceneBuilder::new(config.scene.clone(), &catalog, config.camera)?;
        let cameras = config
            .cameras()
            .iter()
            .map(|&camera| {
                let table = table_centre(&config.scene.table);
                check_camera_sees_table(&config.scene.camera, &camera, table)?;
                let renderer = Renderer::new(camera, config.near)?;
                let sensor = Xtion::new(config.sensor.clone(), camera)?;
                Ok((renderer, sensor))
            })
            .collect::<Result<_, SynthError>>()?;
        let randomizer = config
            .randomization
            .clone()
            .map(|r| Randomizer::new(r, config_dir))
            .transpose()?;
        let meshes = catalog
            .all()
            .map(|m| Ok((m.id, RenderMesh::new(&m.mesh, &m.name)?)))
            .collect::<Result<_, DataError>>()?;
        Ok(Self {
            config,
            catalog,
            builder,
            cameras,
            randomizer,
            meshes,
        })
    }

    /// The catalog the scenes draw their objects from.
    pub fn catalog(&self) -> &Catalog {
        &self.catalog
    }

    /// The views of scene `scene_id` of `split`, exactly as [`synthesize`] writes them.
    pub fn scene_views(&self, split: Split, scene_id: u32) -> Result<Vec<ViewFrame>, SynthError> {
        let seed = scene_seed(self.config.seed, split as u64, scene_id);
        let mut scene = self.builder.scene(seed)?;
        if let Some(r) = &self.randomizer {
            r.dress_scene(&mut scene, seed);
        }
        let fixtures = scene
            .fixtures
            .iter()
            .map(|f| RenderMesh::new(&f.mesh, f.name))
            .collect::<Result<Vec<_>, _>>()?;
        // Each distractor's look in this scene: repainted, or its own.
        let paint: Vec<Option<RenderMesh>> = scene
            .objects
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let r = self.randomizer.as_ref().filter(|_| !p.annotated)?;
                r.paint(
                    &self.meshes[&p.obj_id],
                    mix(mix(seed, DISTRACTOR_PAINT), k as u64),
                )
            })
            .collect();
        (0..self.config.views_per_scene as u64)
            .map(|view| self.render_view(&scene, &fixtures, &paint, mix(seed, 1 + view)))
            .collect()
    }

    /// Renders and writes every split into `staging`, then adds the occlusion files and the
    /// config copy.
    fn write_staged(
        &self,
        staging: &Path,
        progress: &ProgressBar,
    ) -> Result<SynthReport, SynthError> {
        let config = &self.config;
        let started = Instant::now();
        let camera = CameraInfo {
            intrinsics: config.camera,
            depth_scale: config.depth_scale,
        };
        let writer = DatasetWriter::create(staging, &camera, IfExists::Overwrite)?;
        writer.write_models(&self.catalog.objects)?;
        let (n_train, n_test) = config.split_sizes();
        progress.set_length(((n_train + n_test) * config.views_per_scene) as u64);
        let mut occlusion_files = Vec::new();
        for (split, name, n) in [
            (Split::Train, &config.train_split, n_train),
            (Split::Test, &config.test_split, n_test),
        ] {
            let per_scene: Vec<(u32, BTreeMap<u32, Vec<Occlusion>>)> = (0..n as u32)
                .into_par_iter()
                .map(|scene_id| {
                    let occlusion = self.write_scene(&writer, split, name, scene_id, progress)?;
                    Ok((scene_id, occlusion))
                })
                .collect::<Result<_, SynthError>>()?;
            occlusion_files.extend(
                per_scene
                    .into_iter()
                    .map(|(id, occ)| (name.clone(), id, occ)),
            );
        }
        let root = writer.finish()?;
        for (split, scene_id, occlusion) in occlusion_files {
            let path = root
                .join(&split)
                .join(perception::bop::scene_dir_name(scene_id))
                .join(SCENE_OCCLUSION);
            let json = serde_json::to_vec_pretty(&occlusion)
                .map_err(|e| DataError::format(&path, "(document)", e.to_string()))?;
            write_atomic(&path, &json)?;
        }
        write_yaml(&root.join(CONFIG_COPY), config)?;
        Ok(SynthReport {
            root,
            frames: (n_train + n_test) * config.views_per_scene,
            seconds: started.elapsed().as_secs_f64(),
        })
    }

    /// Renders the views of one scene and writes them; returns their occlusion entries.
    fn write_scene(
        &self,
        writer: &DatasetWriter,
        split: Split,
        split_name: &str,
        scene_id: u32,
        progress: &ProgressBar,
    ) -> Result<BTreeMap<u32, Vec<Occlusion>>, SynthError> {
        let views = self.scene_views(split, scene_id)?;
        let mut scene_writer = writer.scene(split_name, scene_id)?;
        let mut occlusion = BTreeMap::new();
        for (view, frame) in (0u32..).zip(views) {
            let record = ImageRecord {
                frame: &frame.rgbd,
                depth_scale: self.config.depth_scale,
                camera_from_world: Some(frame.world_from_camera.inverse()),
                instances: &frame.instances,
                infos: &frame.infos,
                masks: &frame.masks,
            };
            scene_writer.add_image(view, &record)?;
            occlusion.insert(view, frame.occlusion);
            progress.inc(1);
        }
        scene_writer.finish()?;
        Ok(occlusion)
    }

    /// Renders one view: annotated objects get render ids 1..=n in ground-truth order, then
    /// clutter and fixtures. `paint` holds each scene object's repainted mesh, if any.
    fn render_view(
        &self,
        scene: &Scene,
        fixtures: &[RenderMesh],
        paint: &[Option<RenderMesh>],
        seed: u64,
    ) -> Result<ViewFrame, SynthError> {
        let world_from_camera = self.builder.camera(seed);
        let camera_from_world = world_from_camera.inverse();
        let (renderer, sensor) = match self.cameras.as_slice() {
            [one] => one,
            all => {
                let mut rng = ChaCha8Rng::seed_from_u64(mix(seed, CAMERA_CHOICE));
                &all[rng.random_range(0..all.len())]
            }
        };
        let mut placements: Vec<_> = scene
            .objects
            .iter()
            .zip(paint)
            .filter(|(p, _)| p.annotated)
            .collect();
        let annotated = placements.len();
        placements.extend(
            scene
                .objects
                .iter()
                .zip(paint)
                .filter(|(p, _)| !p.annotated),
        );
        let mut instances: Vec<Instance> = placements
            .iter()
            .map(|(p, painted)| Instance {
                mesh: painted.as_ref().unwrap_or(&self.meshes[&p.obj_id]),
                model_to_camera: camera_from_world * p.world_from_object,
                id: 0,
            })
            .collect();
        instances.extend(fixtures.iter().map(|mesh| Instance {
            mesh,
            model_to_camera: camera_from_world,
            id: 0,
        }));
        for (k, inst) in instances.iter_mut().enumerate() {
            inst.id = u16::try_from(k + 1).map_err(|_| {
                FieldError::new(
                    "scene.distractors_per_scene",
                    "more than 65535 instances in one view",
                )
            })?;
        }
        let light = scene.light_in(&world_from_camera);
        let clean = renderer.render(&instances, &light, scene.background_colour)?;
        let mut measured = sensor.observe(&clean, mix(seed, 0x5E45))?;
        let intrinsics = *renderer.camera();
        if let Some(r) = &self.randomizer {
            r.camera_effects(
                &intrinsics,
                &clean.rgb,
                &mut measured.rgb,
                &mut measured.depth,
                seed,
            );
        }
        let rgbd = RgbdFrame::new(intrinsics, measured.rgb, measured.depth)?;

        let mut frame = ViewFrame {
            world_from_camera,
            instances: Vec::with_capacity(annotated),
            infos: Vec::with_capacity(annotated),
            masks: Vec::with_capacity(annotated),
            occlusion: Vec::with_capacity(annotated),
            rgbd,
        };
        for ((placement, _), instance) in placements.iter().zip(&instances).take(annotated) {
            let model: &ObjectModel = self
                .catalog
                .by_id(placement.obj_id)
                .expect("placements name catalog objects");
            let masks = InstanceMasks {
                full: renderer.silhouette(instance)?,
                visible: clean.visible_mask(instance.id),
            };
            frame.infos.push(GtInfo::from_masks(
                &masks.full,
                &masks.visible,
                &frame.rgbd.depth,
                intrinsics.width,
            ));
            frame.occlusion.push(Occlusion {
                obj_id: placement.obj_id,
                invisible_surface_percentage: invisible_surface_percentage(
                    model,
                    &instance.model_to_camera,
                    &intrinsics,
                    &frame.rgbd.depth,
                ),
            });
            frame.instances.push(GtInstance {
                obj_id: placement.obj_id,
                pose: instance.model_to_camera,
            });
            frame.masks.push(masks);
        }
        Ok(frame)
    }
}

/// Seed of scene `scene_id` of split `split_index`: distinct streams per split.
fn scene_seed(seed: u64, split_index: u64, scene_id: u32) -> u64 {
    mix(mix(seed, split_index), u64::from(scene_id))
}

/// Removes what a failed run left (best effort: the error that stopped it matters more).
fn remove_staging(staging: &Path) {
    for dir in [staging.to_path_buf(), sibling_path(staging, "partial")] {
        if dir.exists() {
            if let Err(e) = std::fs::remove_dir_all(&dir) {
                tracing::warn!(dir = %dir.display(), error = %e, "could not remove leftovers");
            }
        }
    }
}

fn is_absent_or_empty(path: &Path) -> Result<bool, SynthError> {
    match std::fs::read_dir(path) {
        Ok(mut entries) => Ok(entries.next().is_none()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(true),
        Err(source) => Err(SynthError::Io {
            path: path.to_path_buf(),
            source,
        }),
    }
}
