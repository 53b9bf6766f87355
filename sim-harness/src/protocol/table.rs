//! The simulated table, one attempt at a time: the HSR looks at a table configuration from its
//! observe pose, poses are estimated from the head camera's measured frame, grasps are planned
//! against the estimates, executed and judged against the TRUE poses, and objects leave the
//! table. The protocol runner and `densegrasp serve`'s sim mode both drive it, so there is one
//! implementation of "an attempt on the simulated table".

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use densegrasp_core::config::Validate;
use densegrasp_core::{mix, PoseUncertainty, Table};
use densegrasp_core::{DataError, FieldError, RgbdFrame};
use grasp::PreparedModel;
use grasp::{GraspPlan, GraspPlanner, HandModel, RejectReason, WorldObjectPose};
use nalgebra::{Isometry3, Point3, Unit, Vector2, Vector3, Vector6};
use parry3d_f64::shape::ConvexPolyhedron;
use perception::metrics::ModelPoints;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use robot_model::{Gripper, JointConfig, RobotModel};

use super::config::{PoseNoise, ProtocolConfig};
use super::error::ProtocolError;
use super::judge::{Evidence, Judge, JudgeKind, Verdict};
use super::physics_judge::PhysicsJudge;
use super::picture::{GraspSketch, Picture, Weighed, ESTIMATE_COLOUR, TRUE_COLOUR};
use super::poses::{Poses, ORACLE_UNCERTAINTY};
use super::replay::ExecutedPlan;
use super::report::FailureReason;
use super::true_world::{TrueBody, TrueWorld};
use crate::catalog::Catalog;
use crate::physics::TrialMotion;
use crate::render::{Instance, RenderMesh, Renderer};
use crate::scene::{Placement, Scene, SceneBuilder};
use crate::sensor::Xtion;

/// What executing a plan gave.
pub struct Executed {
    /// The deciding judge's verdict.
    pub verdict: Verdict,
    /// The analytic judge's verdict beside it, when the judge kind is `both`.
    pub analytic: Option<Verdict>,
    /// With physics, every object still on the table where the attempt left it (the table's
    /// order).
    pub poses_after: Option<Vec<Isometry3<f64>>>,
    /// With physics, what the hand and the objects did (the table's order).
    pub motion: Option<TrialMotion>,
}

/// The table, the robot looking at it, and everything an attempt reads, prepared once.
pub struct SimTable<'m> {
    config: ProtocolConfig,
    catalog: Catalog,
    builder: SceneBuilder,
    renderer: Renderer,
    sensor: Xtion,
    meshes: BTreeMap<u32, RenderMesh>,
    prepared: BTreeMap<u32, PreparedModel>,
    hulls: BTreeMap<u32, ConvexPolyhedron>,
    metrics: BTreeMap<u32, ModelPoints>,
    table: Table,
    world_from_camera: Isometry3<f64>,
    planner: GraspPlanner<'m>,
    robot: &'m RobotModel,
    gripper: &'m Gripper,
    judge: Judge<'m>,
    /// The physics judge, when the config's judge kind runs it.
    physics: Option<PhysicsJudge<'m>>,
    layout: Option<Layout>,
}

/// The configuration on the table now.
struct Layout {
    scene: Scene,
    fixtures: Vec<RenderMesh>,
    /// What is still on the table, nearest to the robot first.
    remaining: Vec<Placement>,
}

/// What the robot saw in one look at the table.
pub struct Observation {
    /// The head camera's measured frame.
    pub frame: RgbdFrame,
    /// Where the head camera was (optical frame in the world).
    pub world_from_camera: Isometry3<f64>,
    /// The source's poses are planned as exact, their covariance only reported
    /// ([`Poses::plans_as_exact`]).
    pub plans_as_exact: bool,
    /// World poses of the objects the pose source reports.
    pub estimates: Vec<WorldObjectPose>,
    /// Seconds spent rendering the frame and applying the sensor model.
    pub render_s: f64,
    /// Seconds the pose source took on the frame.
    pub perception_s: f64,
}

impl<'m> SimTable<'m> {
    /// Prepares the table of `config` with `catalog`'s objects, empty until [`Self::lay`].
    pub fn new(
        config: ProtocolConfig,
        catalog: Catalog,
        robot: &'m RobotModel,
        gripper: &'m Gripper,
        hand: &'m HandModel<'m>,
    ) -> Result<Self, ProtocolError> {
        config.validate()?;
        let planner = GraspPlanner::new(
            config.planner.clone(),
            catalog.objects.clone(),
            robot,
            gripper,
        )?;
        let judge = Judge::new(config.judge.clone(), robot, hand);
        let physics = if config.judge.kind.runs_physics() {
            Some(PhysicsJudge::new(
                config.judge.clone(),
                robot,
                gripper,
                &catalog.objects,
            )?)
        } else {
            None
        };
        let mut scene_config = config.scene.clone();
        let n = catalog.objects.len();
        scene_config.objects_per_scene = [n, n];
        let builder = SceneBuilder::new(scene_config, &catalog, config.camera)?;
        let world_from_camera = robot.camera_pose(&observe_posture(&config))?;
        let table = table_top(&config);
        let mut meshes = BTreeMap::new();
        let mut prepared = BTreeMap::new();
        let mut hulls = BTreeMap::new();
        let mut metrics = BTreeMap::new();
        for m in &catalog.objects {
            meshes.insert(m.id, RenderMesh::new(&m.mesh, &m.name)?);
            prepared.insert(m.id, PreparedModel::new(m.clone())?);
            let hull = ConvexPolyhedron::from_convex_hull(&m.mesh.positions).ok_or_else(|| {
                DataError::invalid(
                    format!("{}.positions", m.name),
                    "no convex hull (flat mesh)",
                )
            })?;
            hulls.insert(m.id, hull);
            metrics.insert(m.id, ModelPoints::new(&m.name, m.points.clone())?);
        }
        Ok(Self {
            renderer: Renderer::new(config.camera, config.near)?,
            sensor: Xtion::new(config.sensor.clone(), config.camera)?,
            config,
            catalog,
            builder,
            meshes,
            prepared,
            hulls,
            metrics,
            table,
            world_from_camera,
            planner,
            robot,
            gripper,
            judge,
            physics,
            layout: None,
        })
    }

    /// Builds table configurations (every catalog object on the table).
    pub fn builder(&self) -> &SceneBuilder {
        &self.builder
    }

    /// The config the table was prepared from.
    pub fn config(&self) -> &ProtocolConfig {
        &self.config
    }

    /// The catalog whose objects the table holds.
    pub fn catalog(&self) -> &Catalog {
        &self.catalog
    }

    /// The head camera's optical frame in the world while the robot observes.
    pub fn world_from_camera(&self) -> &Isometry3<f64> {
        &self.world_from_camera
    }

    /// The head camera's optical frame in the world with the robot at `posture` and its head
    /// turned to look at `target` (world) as far as the head's limits allow.
    pub fn camera_looking_at(
        &self,
        posture: &JointConfig,
        target: &Point3<f64>,
    ) -> Result<Isometry3<f64>, ProtocolError> {
        let aimed = robot_model::aim_head(self.robot, posture, target)?;
        Ok(self.robot.camera_pose(&aimed)?)
    }

    /// Puts `scene` on the table in place of whatever was there; with the physics judge its
    /// objects are first dropped onto the table and settled there.
    pub fn lay(&mut self, scene: Scene) -> Result<(), ProtocolError> {
        let fixtures = scene
            .fixtures
            .iter()
            .map(|f| RenderMesh::new(&f.mesh, f.name))
            .collect::<Result<Vec<_>, _>>()?;
        let mut remaining = scene.objects.clone();
        if let Some(physics) = &self.physics {
            let placed: Vec<_> = remaining
                .iter()
                .map(|p| (p.obj_id, p.world_from_object))
                .collect();
            for (p, settled) in remaining
                .iter_mut()
                .zip(physics.settle(&self.table, &placed))
            {
                p.world_from_object = settled;
            }
        }
        // The robot clears the table nearest object first.
        remaining.sort_by(|a, b| {
            let d = |p: &Placement| p.world_from_object.translation.vector.xy().norm();
            d(a).total_cmp(&d(b))
        });
        self.layout = Some(Layout {
            scene,
            fixtures,
            remaining,
        });
        Ok(())
    }

    /// What is still on the table (true poses), nearest to the robot first.
    pub fn remaining(&self) -> &[Placement] {
        self.layout
            .as_ref()
            .map_or(&[][..], |l| l.remaining.as_slice())
    }

    /// The true placement of object `obj_id`, if it is on the table.
    pub fn placement(&self, obj_id: u32) -> Option<&Placement> {
        self.remaining().iter().find(|p| p.obj_id == obj_id)
    }

    /// Takes object `obj_id` off the table (picked, or cleared by the protocol).
    pub fn remove(&mut self, obj_id: u32) {
        if let Some(layout) = &mut self.layout {
            layout.remaining.retain(|p| p.obj_id != obj_id);
        }
    }

    /// Renders what is on the table from the observe posture and estimates poses; `seed`
    /// drives the sensor (and noise).
    pub fn observe(&self, poses: &mut Poses, seed: u64) -> Result<Observation, ProtocolError> {
        self.observe_from(poses, seed, &self.world_from_camera)
    }

    /// [`Self::observe`] with the head camera at `world_from_camera`.
    pub fn observe_from(
        &self,
        poses: &mut Poses,
        seed: u64,
        world_from_camera: &Isometry3<f64>,
    ) -> Result<Observation, ProtocolError> {
        let layout = self
            .layout
            .as_ref()
            .ok_or_else(|| FieldError::new("table", "no configuration laid on the table"))?;
        let clock = Instant::now();
        let frame = self.render(layout, seed, world_from_camera)?;
        let render_s = clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        let estimates = self.estimate(poses, &frame, world_from_camera, &layout.remaining, seed)?;
        Ok(Observation {
            frame,
            world_from_camera: *world_from_camera,
            plans_as_exact: poses.plans_as_exact(),
            estimates,
            render_s,
            perception_s: clock.elapsed().as_secs_f64(),
        })
    }

    /// ADD-S of `estimate` against the true pose of object `obj_id`, if it is on the table.
    pub fn pose_error(&self, obj_id: u32, estimate: &Isometry3<f64>) -> Option<f64> {
        let truth = self.placement(obj_id)?;
        Some(self.metrics[&obj_id].adds(estimate, &truth.world_from_object))
    }

    /// The best plan for `target` against the observed estimates and cloud, or why there is
    /// none.
    pub fn plan(
        &self,
        target: u32,
        observation: &Observation,
    ) -> Result<ChosenPlan, (FailureReason, String)> {
        let scene = grasp::PlanningScene {
            table: Some(self.table),
            cloud: world_cloud(
                &observation.frame,
                &observation.world_from_camera,
                self.config.cloud_stride,
            ),
            robot_base: Isometry3::identity(),
        };
        let mut estimates = observation.estimates.clone();
        if observation.plans_as_exact {
            for e in &mut estimates {
                e.uncertainty = PoseUncertainty::EXACT;
            }
        }
        best_plan(&self.planner, target, &estimates, &scene)
    }

    /// The judge that decides the attempts: `physics`, `analytic` or `both` (physics decides).
    pub fn judge_kind(&self) -> JudgeKind {
        self.config.judge.kind
    }

    /// Executes `plan` against the true world and judges it with the deciding judge (physics
    /// when it runs). The table is unchanged: the caller decides what leaves it (and, with
    /// physics, keeps where the attempt left the other objects through [`Self::keep`]).
    pub fn execute(&self, plan: &GraspPlan) -> Executed {
        let remaining = self.remaining();
        let Some(target) = remaining.iter().position(|p| p.obj_id == plan.obj_id) else {
            return Executed {
                verdict: Verdict {
                    failure: Some((
                        FailureReason::ObjectNotFound,
                        format!("object {} is not on the table", plan.obj_id),
                    )),
                    contacts: None,
                    required_force: None,
                    evidence: Evidence::default(),
                },
                analytic: None,
                poses_after: None,
                motion: None,
            };
        };
        let world = self.true_world(remaining);
        let analytic = || self.judge.judge(plan, &world, target);
        match (&self.physics, self.config.judge.kind) {
            (Some(physics), kind) => {
                let judged = physics.judge(plan, &world, target);
                Executed {
                    verdict: judged.verdict,
                    analytic: (kind == JudgeKind::Both).then(analytic),
                    poses_after: Some(judged.poses_after),
                    motion: judged.motion,
                }
            }
            (None, _) => Executed {
                verdict: analytic(),
                analytic: None,
                poses_after: None,
                motion: None,
            },
        }
    }

    /// `plan` as it will be executed against the table now, for a replay elsewhere; `None`
    /// when its object is not on the table.
    pub fn executed_plan(&self, plan: &GraspPlan) -> Result<Option<ExecutedPlan>, ProtocolError> {
        let remaining = self.remaining();
        let Some(target) = remaining.iter().position(|p| p.obj_id == plan.obj_id) else {
            return Ok(None);
        };
        let world = self.true_world(remaining);
        Ok(Some(ExecutedPlan::new(plan, &world, target, self.gripper)?))
    }

    /// Keeps the objects other than `target` where `executed` left them (they were pushed, or
    /// stayed put), as the next look at the table will see them.
    pub fn keep(&mut self, executed: &Executed, target: u32) {
        let (Some(layout), Some(poses)) = (&mut self.layout, &executed.poses_after) else {
            return;
        };
        for (p, pose) in layout.remaining.iter_mut().zip(poses) {
            if p.obj_id != target {
                p.world_from_object = *pose;
            }
        }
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
        layout: &Layout,
        seed: u64,
        world_from_camera: &Isometry3<f64>,
    ) -> Result<RgbdFrame, ProtocolError> {
        let camera_from_world = world_from_camera.inverse();
        let instances: Vec<Instance> = layout
            .remaining
            .iter()
            .map(|p| {
                (
                    &self.meshes[&p.obj_id],
                    camera_from_world * p.world_from_object,
                )
            })
            .chain(layout.fixtures.iter().map(|m| (m, camera_from_world)))
            .zip(1u16..)
            .map(|((mesh, model_to_camera), id)| Instance {
                mesh,
                model_to_camera,
                id,
            })
            .collect();
        let light = layout.scene.light_in(world_from_camera);
        let clean = self
            .renderer
            .render(&instances, &light, layout.scene.background_colour)?;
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
        world_from_camera: &Isometry3<f64>,
        remaining: &[Placement],
        seed: u64,
    ) -> Result<Vec<WorldObjectPose>, ProtocolError> {
        let truth = |p: &Placement, pose, uncertainty| WorldObjectPose {
            obj_id: p.obj_id,
            pose,
            score: 1.0,
            uncertainty,
        };
        Ok(match poses {
            Poses::Oracle => remaining
                .iter()
                .map(|p| truth(p, p.world_from_object, ORACLE_UNCERTAINTY))
                .collect(),
            Poses::Noisy(noise) => {
                let mut rng = ChaCha8Rng::seed_from_u64(mix(seed, 0x0015E));
                remaining
                    .iter()
                    .map(|p| {
                        let pose = perturb(&p.world_from_object, noise, &mut rng);
                        truth(p, pose, noise.uncertainty())
                    })
                    .collect()
            }
            Poses::DenseFusion(estimator) => estimator
                .estimate(frame)?
                .detections
                .into_iter()
                .filter_map(|d| d.result.ok())
                .map(|found| WorldObjectPose {
                    obj_id: found.pose.obj_id,
                    pose: world_from_camera * found.pose.pose,
                    // The networks' confidence: what a pick's feedback reports.
                    score: found.pose.score,
                    // Perception's covariance, turned into the world; reported, not planned
                    // with (`Poses::plans_as_exact`).
                    uncertainty: found
                        .uncertainty
                        .expressed_in(&world_from_camera.rotation.to_rotation_matrix()),
                })
                .collect(),
        })
    }

    /// A picture of the attempt on `target`: its true and estimated contours and the grasp.
    pub fn picture(
        &self,
        path: &Path,
        target: &Placement,
        estimate: Option<&WorldObjectPose>,
        plan: Option<&GraspPlan>,
        observation: &Observation,
    ) -> Result<(), ProtocolError> {
        let mut picture = Picture::new(
            &observation.frame.rgb,
            self.config.camera,
            &observation.world_from_camera,
        )?;
        let mesh = &self.meshes[&target.obj_id];
        picture.contour(&self.renderer, mesh, &target.world_from_object, TRUE_COLOUR)?;
        if let Some(e) = estimate {
            picture.contour(&self.renderer, mesh, &e.pose, ESTIMATE_COLOUR)?;
        }
        if let Some(plan) = plan {
            picture.grasp(&GraspSketch::of(plan));
        }
        Ok(picture.save(path)?)
    }
}

/// The robot's posture while it looks at the table.
pub fn observe_posture(config: &ProtocolConfig) -> JointConfig {
    let mut q = JointConfig::new();
    for (joint, value) in &config.observe_joints {
        q.set(joint, *value);
    }
    q
}

/// The table of `config` as the planner and judge see it (robot base frame).
pub fn table_top(config: &ProtocolConfig) -> Table {
    let t = &config.scene.table;
    Table {
        top: Isometry3::translation(t.centre_x, 0.0, t.height),
        half_extents: Vector2::new(t.size[0] / 2.0, t.size[1] / 2.0),
        thickness: 0.04,
    }
}

/// Measured points of `frame` (world frame) on a grid of every `stride`-th pixel.
pub fn world_cloud(
    frame: &RgbdFrame,
    world_from_camera: &Isometry3<f64>,
    stride: usize,
) -> Vec<Point3<f64>> {
    let cam = &frame.intrinsics;
    let mut cloud = Vec::new();
    for v in (0..cam.height).step_by(stride) {
        for u in (0..cam.width).step_by(stride) {
            let z = frame.depth_at(u, v);
            if z > 0.0 {
                let p = cam.back_project(f64::from(u), f64::from(v), f64::from(z));
                cloud.push(world_from_camera * p);
            }
        }
    }
    cloud
}

/// The plan chosen for a target, and what the planner weighed besides it (for the views).
#[derive(Clone, Debug, PartialEq)]
pub struct ChosenPlan {
    /// The best plan.
    pub plan: GraspPlan,
    /// The other plans and the rejected candidates.
    pub weighed: Weighed,
}

/// The planner's best plan for `target` in `scene`, or why there is none (the most frequent
/// rejection among the candidates).
pub fn best_plan(
    planner: &GraspPlanner,
    target: u32,
    estimates: &[WorldObjectPose],
    scene: &grasp::PlanningScene,
) -> Result<ChosenPlan, (FailureReason, String)> {
    let report = planner
        .plan(target, estimates, scene)
        .map_err(|e| (FailureReason::NoPlan, e.to_string()))?;
    let candidates = report.candidates();
    if let Some(best) = report.plans.first() {
        return Ok(ChosenPlan {
            plan: best.clone(),
            weighed: Weighed::of(&report),
        });
    }
    Err(match report.main_failure() {
        Some(RejectReason::Unreachable { stage, reason }) => (
            FailureReason::IkFailed,
            format!("none of {candidates} candidates reachable; most: {stage:?}: {reason}"),
        ),
        Some(r) => {
            let counts: Vec<String> = report
                .rejection_counts()
                .iter()
                .map(|(kind, n)| format!("{kind} {n}"))
                .collect();
            (
                FailureReason::NoPlan,
                format!(
                    "none of {candidates} candidates passed ({}); most: {r:?}",
                    counts.join(", ")
                ),
            )
        }
        None => (FailureReason::NoPlan, "no grasp candidates".to_string()),
    })
}

/// `pose` moved by a random translation and turned about its origin by a random rotation.
fn perturb(pose: &Isometry3<f64>, noise: &PoseNoise, rng: &mut ChaCha8Rng) -> Isometry3<f64> {
    let unit = Normal::new(0.0, 1.0).expect("unit normal is valid");
    let mut draw = || unit.sample(rng);
    let shift = Vector3::new(draw(), draw(), draw()) * noise.translation_sigma;
    let axis =
        Unit::try_new(Vector3::new(draw(), draw(), draw()), 1e-9).unwrap_or(Vector3::z_axis());
    let turn = axis.into_inner() * (draw() * noise.rotation_sigma_deg.to_radians());
    PoseUncertainty::apply(
        pose,
        &Vector6::new(shift.x, shift.y, shift.z, turn.x, turn.y, turn.z),
    )
}
