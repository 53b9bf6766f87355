//! The planning benchmark: the given objects in random stable poses on a table, all at
//! once (each the others' obstacle), with an observed cloud of their surfaces and the table.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::time::Instant;

use densegrasp_core::ObjectModel;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector2, Vector3};
use parry3d_f64::query;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::planner::GraspPlanner;
use crate::scene::PlanningScene;
use crate::world_pose::WorldObjectPose;
use densegrasp_core::{PoseUncertainty, Table};

/// What the planning benchmark runs (see [`run_grasp_bench`]); written into its report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GraspBenchConfig {
    /// Random scenes to plan, each with all the given models on the table at once.
    pub scenes: usize,
    /// Seed of the scenes' random faces, spots and yaws (ChaCha8): a run repeats exactly.
    pub seed: u64,
    /// Height of the table top above the floor (world z = 0, where the robot stands), metres.
    pub table_height: f64,
    /// Observed surface points per object in the cloud.
    pub cloud_points_per_object: usize,
    /// The uncertainty every pose is planned with: per-axis translation σ (metres) …
    pub translation_sigma: f64,
    /// … and RMS rotation angle (degrees), as the protocol's default `noisy` source.
    pub rotation_sigma_deg: f64,
}

impl Default for GraspBenchConfig {
    fn default() -> Self {
        Self {
            scenes: 10,
            seed: 7,
            table_height: 0.40,
            cloud_points_per_object: 150,
            translation_sigma: 0.005,
            rotation_sigma_deg: 5.0,
        }
    }
}

/// Outcome of [`run_grasp_bench`]: times per object in milliseconds, rates as fractions
/// in [0, 1].
#[derive(Clone, Debug, Serialize)]
pub struct GraspBenchReport {
    /// Planner calls over all scenes, one per object placed (an object that found no free
    /// spot in its scene is left out).
    pub objects_planned: usize,
    /// Median wall time of one [`GraspPlanner::plan`] call, milliseconds.
    pub median_ms_per_object: f64,
    /// 90th percentile (nearest rank) of the same wall times, milliseconds.
    pub p90_ms_per_object: f64,
    /// Medians of the stage times per object: hand-only checks, then force closure and reach.
    pub median_hand_check_ms: f64,
    /// Median per object of the verification stage (force closure and whole-body reach),
    /// milliseconds.
    pub median_verification_ms: f64,
    /// Share of objects with at least one plan.
    pub plans_found_rate: f64,
    /// Share of the candidates checked that passed every check run on them (candidates
    /// the lazy search never needed to check count in neither part).
    pub candidate_pass_rate: f64,
    /// Share of the candidates whose scene checks ran.
    pub candidate_checked_rate: f64,
    /// Mean number of candidates generated per object, checked or not.
    pub candidates_per_object: f64,
    /// Rejections by kind, over all objects.
    pub rejections: BTreeMap<String, usize>,
    /// The configuration the benchmark ran with.
    pub config: GraspBenchConfig,
}

/// A table in front of a robot standing at the world origin facing +x.
pub fn bench_table(height: f64) -> Table {
    Table {
        top: Isometry3::translation(0.85, 0.0, height),
        half_extents: Vector2::new(0.35, 0.6),
        thickness: 0.04,
    }
}

/// Rotations that rest a model on a face of its box: the six faces, or for an object
/// symmetric about z its ends and, when longer than wide, its side.
pub fn resting_rotations(model: &ObjectModel) -> Vec<UnitQuaternion<f64>> {
    let x = Vector3::x_axis();
    let y = Vector3::y_axis();
    let ends = [
        UnitQuaternion::identity(),
        UnitQuaternion::from_axis_angle(&x, PI),
    ];
    let sides = [
        UnitQuaternion::from_axis_angle(&x, 0.5 * PI),
        UnitQuaternion::from_axis_angle(&x, -0.5 * PI),
        UnitQuaternion::from_axis_angle(&y, 0.5 * PI),
        UnitQuaternion::from_axis_angle(&y, -0.5 * PI),
    ];
    let size = model.bbox.size();
    match model.symmetry.continuous.first() {
        Some(s) if s.axis.z.abs() > 0.99 => {
            let mut r = ends.to_vec();
            if size.z > size.x.max(size.y) {
                r.push(sides[0]);
            }
            r
        }
        _ => ends.into_iter().chain(sides).collect(),
    }
}

/// The pose that rests `rotation` (then turned by `yaw`) on the table, box centre at (x, y).
pub fn rest_on_table(
    model: &ObjectModel,
    table_height: f64,
    rotation: UnitQuaternion<f64>,
    x: f64,
    y: f64,
    yaw: f64,
) -> Isometry3<f64> {
    let r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * rotation;
    let lowest = model
        .mesh
        .positions
        .iter()
        .map(|p| (r * p).z)
        .fold(f64::INFINITY, f64::min);
    let centre = r * model.bbox.center();
    Isometry3::from_parts(
        Translation3::new(x - centre.x, y - centre.y, table_height - lowest),
        r,
    )
}

/// All models at random stable poses on random free spots near the robot's table edge.
pub fn random_scene(
    models: &[ObjectModel],
    table_height: f64,
    uncertainty: PoseUncertainty,
    rng: &mut ChaCha8Rng,
) -> Vec<WorldObjectPose> {
    let mut spots: Vec<(f64, f64)> = [0.62, 0.80]
        .iter()
        .flat_map(|&x| [-0.36, -0.18, 0.0, 0.18, 0.36].map(|y| (x, y)))
        .collect();
    spots.shuffle(rng);
    let mut placed: Vec<(usize, Isometry3<f64>)> = Vec::new();
    for (i, model) in models.iter().enumerate() {
        let faces = resting_rotations(model);
        for &(x, y) in &spots[placed.len()..] {
            let face = faces[rng.random_range(0..faces.len())];
            let yaw = rng.random_range(-PI..PI);
            let jitter = (rng.random_range(-0.02..0.02), rng.random_range(-0.02..0.02));
            let pose = rest_on_table(model, table_height, face, x + jitter.0, y + jitter.1, yaw);
            if !overlaps(models, &placed, model, &pose) {
                placed.push((i, pose));
                break;
            }
        }
    }
    placed
        .into_iter()
        .map(|(i, pose)| WorldObjectPose {
            obj_id: models[i].id,
            pose,
            score: 1.0,
            uncertainty,
        })
        .collect()
}

fn overlaps(
    models: &[ObjectModel],
    placed: &[(usize, Isometry3<f64>)],
    model: &ObjectModel,
    pose: &Isometry3<f64>,
) -> bool {
    let cuboid = |m: &ObjectModel, p: &Isometry3<f64>| {
        let c = m.bbox.center();
        (
            parry3d_f64::shape::Cuboid::new(0.5 * m.bbox.size()),
            p * Isometry3::translation(c.x, c.y, c.z),
        )
    };
    let (a, pa) = cuboid(model, pose);
    placed.iter().any(|(i, p)| {
        let (b, pb) = cuboid(&models[*i], p);
        query::intersection_test(&pa, &a, &pb, &b).unwrap_or(true)
    })
}

/// What the camera would see: surface samples of the objects and a patch of the table top.
pub fn observed_cloud(
    models: &[ObjectModel],
    poses: &[WorldObjectPose],
    table: &Table,
    per_object: usize,
) -> Vec<Point3<f64>> {
    let mut cloud = Vec::new();
    for p in poses {
        if let Some(m) = models.iter().find(|m| m.id == p.obj_id) {
            let step = (m.points.len() / per_object.max(1)).max(1);
            cloud.extend(m.points.iter().step_by(step).map(|q| p.pose * q));
        }
    }
    for i in 0..20 {
        for j in 0..30 {
            let local = Point3::new(-0.3 + 0.03 * i as f64, -0.45 + 0.03 * j as f64, 0.0);
            cloud.push(table.top * local);
        }
    }
    cloud
}

/// Plans every object of `config.scenes` random scenes; `progress` is called per scene.
pub fn run_grasp_bench(
    planner: &GraspPlanner,
    models: &[ObjectModel],
    config: &GraspBenchConfig,
    mut progress: impl FnMut(),
) -> Result<GraspBenchReport> {
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let table = bench_table(config.table_height);
    let mut times = Vec::new();
    let (mut hand_times, mut verify_times) = (Vec::new(), Vec::new());
    let (mut found, mut candidates, mut passed, mut unchecked) = (0, 0, 0, 0);
    let mut rejections = BTreeMap::new();
    let uncertainty = PoseUncertainty::isotropic(
        config.translation_sigma,
        config.rotation_sigma_deg.to_radians(),
    );
    for _ in 0..config.scenes {
        let poses = random_scene(models, config.table_height, uncertainty, &mut rng);
        let scene = PlanningScene {
            table: Some(table),
            cloud: observed_cloud(models, &poses, &table, config.cloud_points_per_object),
            robot_base: Isometry3::identity(),
        };
        for p in &poses {
            let start = Instant::now();
            let report = planner.plan(p.obj_id, &poses, &scene)?;
            times.push(start.elapsed().as_secs_f64() * 1e3);
            hand_times.push(report.timing.hand_checks * 1e3);
            verify_times.push(report.timing.verification * 1e3);
            found += usize::from(!report.plans.is_empty());
            candidates += report.candidates();
            passed += report.plans.len() + report.not_examined;
            unchecked += report.not_checked;
            for r in &report.rejected {
                *rejections.entry(r.reason.kind().to_owned()).or_insert(0) += 1;
            }
        }
        progress();
    }
    for t in [&mut times, &mut hand_times, &mut verify_times] {
        t.sort_by(f64::total_cmp);
    }
    let n = times.len().max(1) as f64;
    Ok(GraspBenchReport {
        objects_planned: times.len(),
        median_ms_per_object: quantile(&times, 0.5),
        p90_ms_per_object: quantile(&times, 0.9),
        median_hand_check_ms: quantile(&hand_times, 0.5),
        median_verification_ms: quantile(&verify_times, 0.5),
        plans_found_rate: found as f64 / n,
        candidate_pass_rate: passed as f64 / (candidates - unchecked).max(1) as f64,
        candidate_checked_rate: (candidates - unchecked) as f64 / candidates.max(1) as f64,
        candidates_per_object: candidates as f64 / n,
        rejections,
        config: config.clone(),
    })
}

/// The `q` quantile of sorted values; 0 for none.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    densegrasp_core::quantile(sorted, q).unwrap_or(0.0)
}
