//! The protocol runner: table configurations cleared object by object. Each attempt renders
//! the head camera's view of what is still on the table, estimates poses, plans against the
//! estimate, executes against the truth and judges; the object then leaves the table.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use grasp::model::PreparedModel;
use grasp::{GraspPlan, GraspPlanner, HandModel, RejectReason, Table, WorldObjectPose};
use indicatif::ProgressBar;
use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector2, Vector3};
use parry3d_f64::shape::ConvexPolyhedron;
use perception::metrics::ModelPoints;
use perception::runtime::PoseEstimator;
use perception::{PerceptionError, RgbdFrame};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use robot_model::{Gripper, JointConfig, RobotModel};

use super::config::{PoseNoise, PoseSourceKind, ProtocolConfig};
use super::judge::{Judge, TrueBody, TrueWorld};
use super::picture::{GraspSketch, Picture, ESTIMATE_COLOUR, TRUE_COLOUR};
use super::report::{AttemptRecord, FailureReason, ProtocolReport, StageTimings};
use crate::catalog::Catalog;
use crate::render::{Instance, RenderMesh, Renderer};
use crate::scene::{Placement, Scene, SceneBuilder, SceneError};
use crate::sensor::Xtion;

#[derive(Debug, thiserror::Error)]
pub enum ProtocolError {
    #[error(transparent)]
    Perception(#[from] PerceptionError),
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Grasp(#[from] grasp::GraspError),
    #[error("robot model: {0}")]
    Robot(#[from] robot_model::RobotModelError),
    #[error("field `{field}`: {message}")]
    Config { field: String, message: String },
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
}

/// Where the estimated poses come from during a run.
pub enum Poses<'a> {
    Oracle,
    Noisy(PoseNoise),
    DenseFusion(&'a mut PoseEstimator),
}

/// Loads the DenseFusion model folder, with a clear error when it is missing.
pub fn load_estimator(dir: &Path) -> Result<PoseEstimator, ProtocolError> {
    if !dir.join("manifest.yaml").is_file() {
        return Err(ProtocolError::Config {
            field: "models".into(),
            message: format!(
                "no DenseFusion model in {} (manifest.yaml missing): train and export one, or \
                 pass `--poses oracle` to run with the true poses",
                dir.display()
            ),
        });
    }
    Ok(PoseEstimator::load(
        dir,
        perception::runtime::RuntimeConfig::default(),
    )?)
}

/// Everything a run reads, prepared once.
struct World<'c> {
    config: &'c ProtocolConfig,
    catalog: &'c Catalog,
    builder: SceneBuilder,
    renderer: Renderer,
    sensor: Xtion,
    meshes: BTreeMap<u32, RenderMesh>,
    prepared: BTreeMap<u32, PreparedModel>,
    hulls: BTreeMap<u32, ConvexPolyhedron>,
    metrics: BTreeMap<u32, ModelPoints>,
    table: Table,
    world_from_camera: Isometry3<f64>,
}

/// Runs `config.configurations` table configurations. Pictures go to `out/images` when
/// `out` is given and `config.images` is set.
pub fn run_protocol(
    config: &ProtocolConfig,
    catalog: &Catalog,
    mut poses: Poses,
    out: Option<&Path>,
    progress: &ProgressBar,
) -> Result<ProtocolReport, ProtocolError> {
    let start = Instant::now();
    config
        .validate()
        .map_err(|(field, message)| ProtocolError::Config { field, message })?;
    let robot = RobotModel::hsrb();
    let gripper = Gripper::hsrb();
    let hand = HandModel::new(&gripper)?;
    let planner = GraspPlanner::new(
        config.planner.clone(),
        catalog.objects.clone(),
        &robot,
        &gripper,
    )?;
    let judge = Judge::new(config.judge.clone(), &robot, &hand);
    let world = World::new(config, catalog, &robot)?;
    let images = match out {
        Some(dir) if config.images => {
            let dir = dir.join("images");
            std::fs::create_dir_all(&dir).map_err(|source| ProtocolError::Io {
                path: dir.clone(),
                source,
            })?;
            Some(dir)
        }
        _ => None,
    };
    progress.set_length((config.configurations * catalog.objects.len()) as u64);
    let mut records = Vec::new();
    for c in 0..config.configurations {
        let scene = world.builder.scene(mix(config.seed, c as u64))?;
        let fixtures = scene
            .fixtures
            .iter()
            .map(|f| RenderMesh::new(&f.mesh, f.name))
            .collect::<Result<Vec<_>, _>>()?;
        let mut remaining: Vec<Placement> = scene.objects.clone();
        // The robot clears the table nearest object first.
        remaining.sort_by(|a, b| {
            let d = |p: &Placement| p.world_from_object.translation.vector.xy().norm();
            d(a).total_cmp(&d(b))
        });
        let mut step = 0;
        while !remaining.is_empty() {
            let attempt = Attempt {
                configuration: c,
                step,
                seed: mix(mix(config.seed, c as u64), step as u64 + 1),
            };
            let record = world.attempt(
                &attempt,
                &scene,
                &fixtures,
                &remaining,
                &mut poses,
                &planner,
                &judge,
                images.as_deref(),
            )?;
            progress.inc(1);
            records.push(record);
            remaining.remove(0);
            step += 1;
        }
    }
    Ok(ProtocolReport::from_records(
        pose_source_name(&poses),
        config.seed,
        records,
        start.elapsed().as_secs_f64(),
    ))
}

fn pose_source_name(poses: &Poses) -> &'static str {
    match poses {
        Poses::Oracle => PoseSourceKind::Oracle.as_str(),
        Poses::Noisy(_) => PoseSourceKind::Noisy.as_str(),
        Poses::DenseFusion(_) => PoseSourceKind::Densefusion.as_str(),
    }
}

struct Attempt {
    configuration: usize,
    step: usize,
    seed: u64,
}

impl<'c> World<'c> {
    fn new(
        config: &'c ProtocolConfig,
        catalog: &'c Catalog,
        robot: &RobotModel,
    ) -> Result<Self, ProtocolError> {
        let mut scene_config = config.scene.clone();
        let n = catalog.objects.len();
        scene_config.objects_per_scene = [n, n];
        let builder = SceneBuilder::new(scene_config, catalog, config.camera)?;
        let mut q = JointConfig::new();
        for (joint, value) in &config.observe_joints {
            q.set(joint, *value);
        }
        let world_from_camera = robot.camera_pose(&q)?;
        let t = &config.scene.table;
        let table = Table {
            top: Isometry3::translation(t.centre_x, 0.0, t.height),
            half_extents: Vector2::new(t.size[0] / 2.0, t.size[1] / 2.0),
            thickness: 0.04,
        };
        let mut meshes = BTreeMap::new();
        let mut prepared = BTreeMap::new();
        let mut hulls = BTreeMap::new();
        let mut metrics = BTreeMap::new();
        for m in &catalog.objects {
            meshes.insert(m.id, RenderMesh::new(&m.mesh, &m.name)?);
            prepared.insert(m.id, PreparedModel::new(m.clone())?);
            let hull = ConvexPolyhedron::from_convex_hull(&m.mesh.positions).ok_or_else(|| {
                PerceptionError::invalid(
                    format!("{}.positions", m.name),
                    "no convex hull (flat mesh)",
                )
            })?;
            hulls.insert(m.id, hull);
            metrics.insert(m.id, ModelPoints::new(&m.name, m.points.clone())?);
        }
        Ok(Self {
            config,
            catalog,
            builder,
            renderer: Renderer::new(config.camera, config.near)?,
            sensor: Xtion::new(config.sensor.clone(), config.camera)?,
            meshes,
            prepared,
            hulls,
            metrics,
            table,
            world_from_camera,
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn attempt(
        &self,
        attempt: &Attempt,
        scene: &Scene,
        fixtures: &[RenderMesh],
        remaining: &[Placement],
        poses: &mut Poses,
        planner: &GraspPlanner,
        judge: &Judge,
        images: Option<&Path>,
    ) -> Result<AttemptRecord, ProtocolError> {
        let target = &remaining[0];
        let model = self
            .catalog
            .by_id(target.obj_id)
            .ok_or_else(|| ProtocolError::Config {
                field: "objects".into(),
                message: format!("scene object {} is not in the catalog", target.obj_id),
            })?;
        let mut timings = StageTimings::default();

        let clock = Instant::now();
        let frame = self.render(scene, fixtures, remaining, attempt.seed)?;
        timings.render_s = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        let estimates = self.estimate(poses, &frame, remaining, attempt.seed)?;
        timings.perception_s = clock.elapsed().as_secs_f64();
        let estimate = estimates
            .iter()
            .find(|p| p.obj_id == target.obj_id)
            .copied();
        let pose_error =
            estimate.map(|e| self.metrics[&target.obj_id].adds(&e.pose, &target.world_from_object));

        let clock = Instant::now();
        let planned = match estimate {
            None => Err((
                FailureReason::ObjectNotFound,
                "the target was not detected".to_string(),
            )),
            Some(_) => self.plan(planner, target.obj_id, &estimates, &frame),
        };
        timings.planning_s = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        let (plan, outcome) = match planned {
            Err(failure) => (None, Err(failure)),
            Ok(plan) => {
                let verdict = judge.judge(&plan, &self.true_world(remaining), 0);
                (Some(plan), verdict.failure.map_or(Ok(()), Err))
            }
        };
        timings.judge_s = clock.elapsed().as_secs_f64();

        let (success, failure, detail) = match outcome {
            Ok(()) => (true, None, "lifted and held through the shake".to_string()),
            Err((reason, detail)) => {
                let too_far = pose_error.is_some_and(|e| e > self.config.pose_error_limit);
                let reason = if too_far {
                    FailureReason::PoseTooFarOff
                } else {
                    reason
                };
                (false, Some(reason), detail)
            }
        };
        let image = match images {
            Some(dir) => {
                let name = format!(
                    "c{:02}_s{}_{}.png",
                    attempt.configuration, attempt.step, model.name
                );
                self.picture(
                    &dir.join(&name),
                    target,
                    estimate.as_ref(),
                    plan.as_ref(),
                    &frame,
                )?;
                Some(format!("images/{name}"))
            }
            None => None,
        };
        Ok(AttemptRecord {
            configuration: attempt.configuration,
            step: attempt.step,
            object: model.name.clone(),
            success,
            failure,
            pose_error_adds_m: pose_error,
            timings,
            image,
            detail,
        })
    }

    /// The true world of one attempt: the table and what is still on it.
    fn true_world(&self, remaining: &[Placement]) -> TrueWorld<'_> {
        TrueWorld {
            table: self.table,
            objects: remaining
                .iter()
                .map(|p| TrueBody {
                    prepared: &self.prepared[&p.obj_id],
                    hull: &self.hulls[&p.obj_id],
                    pose: p.world_from_object,
                })
                .collect(),
            robot_base: Isometry3::identity(),
        }
    }

    /// The head camera's measured frame of what is on the table.
    fn render(
        &self,
        scene: &Scene,
        fixtures: &[RenderMesh],
        remaining: &[Placement],
        seed: u64,
    ) -> Result<RgbdFrame, ProtocolError> {
        let camera_from_world = self.world_from_camera.inverse();
        let instances: Vec<Instance> = remaining
            .iter()
            .map(|p| {
                (
                    &self.meshes[&p.obj_id],
                    camera_from_world * p.world_from_object,
                )
            })
            .chain(fixtures.iter().map(|m| (m, camera_from_world)))
            .zip(1u16..)
            .map(|((mesh, model_to_camera), id)| Instance {
                mesh,
                model_to_camera,
                id,
            })
            .collect();
        let light = scene.light_in(&self.world_from_camera);
        let clean = self
            .renderer
            .render(&instances, &light, scene.background_colour)?;
        let measured = self.sensor.observe(&clean, seed)?;
        Ok(RgbdFrame::new(
            self.config.camera,
            measured.rgb,
            measured.depth,
        )?)
    }

    /// World poses of the objects the source reports.
    fn estimate(
        &self,
        poses: &mut Poses,
        frame: &RgbdFrame,
        remaining: &[Placement],
        seed: u64,
    ) -> Result<Vec<WorldObjectPose>, ProtocolError> {
        let truth = |p: &Placement, pose| WorldObjectPose {
            obj_id: p.obj_id,
            pose,
            score: 1.0,
        };
        Ok(match poses {
            Poses::Oracle => remaining
                .iter()
                .map(|p| truth(p, p.world_from_object))
                .collect(),
            Poses::Noisy(noise) => {
                let mut rng = ChaCha8Rng::seed_from_u64(mix(seed, 0x0015E));
                remaining
                    .iter()
                    .map(|p| truth(p, perturb(&p.world_from_object, noise, &mut rng)))
                    .collect()
            }
            Poses::DenseFusion(estimator) => estimator
                .estimate(frame)?
                .detections
                .into_iter()
                .filter_map(|d| d.result.ok())
                .map(|found| WorldObjectPose {
                    obj_id: found.pose.obj_id,
                    pose: self.world_from_camera * found.pose.pose,
                    score: found.pose.score,
                })
                .collect(),
        })
    }

    /// The best plan for the target, or why there is none.
    fn plan(
        &self,
        planner: &GraspPlanner,
        target: u32,
        estimates: &[WorldObjectPose],
        frame: &RgbdFrame,
    ) -> Result<GraspPlan, (FailureReason, String)> {
        let scene = grasp::Scene {
            table: Some(self.table),
            cloud: self.cloud(frame),
            robot_base: Isometry3::identity(),
        };
        let report = planner
            .plan(target, estimates, &scene)
            .map_err(|e| (FailureReason::NoPlan, e.to_string()))?;
        let candidates = report.candidates();
        if let Some(best) = report.plans.first() {
            return Ok(best.clone());
        }
        Err(match report.main_failure() {
            Some(RejectReason::Unreachable { stage, reason }) => (
                FailureReason::IkFailed,
                format!("none of {candidates} candidates reachable; most: {stage:?}: {reason}"),
            ),
            Some(r) => (
                FailureReason::NoPlan,
                format!("none of {candidates} candidates passed; most: {r:?}"),
            ),
            None => (FailureReason::NoPlan, "no grasp candidates".to_string()),
        })
    }

    /// Measured points (world frame) on a grid of every `cloud_stride`-th pixel.
    fn cloud(&self, frame: &RgbdFrame) -> Vec<Point3<f64>> {
        let k = self.config.cloud_stride;
        let cam = &self.config.camera;
        let mut cloud = Vec::new();
        for v in (0..cam.height).step_by(k) {
            for u in (0..cam.width).step_by(k) {
                let z = frame.depth_at(u, v);
                if z > 0.0 {
                    let p = cam.back_project(f64::from(u), f64::from(v), f64::from(z));
                    cloud.push(self.world_from_camera * p);
                }
            }
        }
        cloud
    }

    fn picture(
        &self,
        path: &Path,
        target: &Placement,
        estimate: Option<&WorldObjectPose>,
        plan: Option<&GraspPlan>,
        frame: &RgbdFrame,
    ) -> Result<(), ProtocolError> {
        let mut picture = Picture::new(&frame.rgb, self.config.camera, &self.world_from_camera)?;
        let mesh = &self.meshes[&target.obj_id];
        picture.contour(&self.renderer, mesh, &target.world_from_object, TRUE_COLOUR)?;
        if let Some(e) = estimate {
            picture.contour(&self.renderer, mesh, &e.pose, ESTIMATE_COLOUR)?;
        }
        if let Some(plan) = plan {
            let c = &plan.candidate;
            let half = c.closing.into_inner() * (0.5 * plan.opening);
            let back = plan.pre_grasp.translation.vector - plan.grasp.translation.vector;
            picture.grasp(&GraspSketch {
                pre_grasp_centre: c.centre + back,
                grasp_centre: c.centre,
                pads: [c.centre - half, c.centre + half],
            });
        }
        Ok(picture.save(path)?)
    }
}

/// `pose` moved by a random translation and turned about its origin by a random rotation.
fn perturb(pose: &Isometry3<f64>, noise: &PoseNoise, rng: &mut ChaCha8Rng) -> Isometry3<f64> {
    let unit = Normal::new(0.0, 1.0).expect("unit normal is valid");
    let mut draw = || unit.sample(rng);
    let shift = Vector3::new(draw(), draw(), draw()) * noise.translation_sigma;
    let axis =
        Unit::try_new(Vector3::new(draw(), draw(), draw()), 1e-9).unwrap_or(Vector3::z_axis());
    let angle = draw() * noise.rotation_sigma_deg.to_radians();
    let turn = UnitQuaternion::from_axis_angle(&axis, angle);
    Isometry3::from_parts(
        Translation3::from(pose.translation.vector + shift),
        turn * pose.rotation,
    )
}

/// Derives independent seeds (splitmix64 finaliser).
fn mix(a: u64, b: u64) -> u64 {
    let mut z = a ^ b.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
