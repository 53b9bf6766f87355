//! `densegrasp bench ik`: whole-body IK on random reachable targets and collision checks of
//! the solutions, timed on one core.

use std::time::Instant;

use densegrasp_core::{PlacedShape, Table};
use nalgebra::{Point3, Translation3, Vector2};
use parry3d_f64::shape::SharedShape;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::collision::{CollisionModel, Environment};
use crate::ik::{IkOptions, WholeBodyIk};
use crate::model::{JointConfig, RobotModel, HAND_LINK};

/// What the benchmark runs; written into its report.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct IkBenchConfig {
    /// Targets: the palm pose of random valid configurations, base within ±2 m.
    pub targets: usize,
    /// Seed of the random targets and of the obstacle cloud (ChaCha8): a run repeats exactly.
    pub seed: u64,
    /// Points of the synthetic obstacle cloud in the collision checks.
    pub cloud_points: usize,
    /// The settings of every IK solve.
    pub ik: IkOptions,
}

impl Default for IkBenchConfig {
    fn default() -> Self {
        Self {
            targets: 1000,
            seed: 0,
            cloud_points: 2000,
            ik: IkOptions::default(),
        }
    }
}

/// Outcome of [`run_ik_bench`]: IK success, speed and accuracy, and collision-check speed.
#[derive(Debug, Clone, serde::Serialize)]
pub struct IkBenchReport {
    /// Share of the targets solved within the IK tolerances, in [0, 1].
    pub success_rate: f64,
    /// IK solves per second of solve time on one core, failed solves included.
    pub solves_per_s: f64,
    /// Median time of one IK solve, failed ones included, milliseconds.
    pub median_ms: f64,
    /// 99th percentile (nearest rank) of the same solve times, milliseconds.
    pub p99_ms: f64,
    /// Worst palm position residual of the successful solves, millimetres.
    pub position_error_mm_max: f64,
    /// Worst palm rotation residual of the successful solves, degrees.
    pub orientation_error_deg_max: f64,
    /// Collision checks of the solutions per second, against a table, two objects and the
    /// obstacle cloud.
    pub collision_checks_per_s: f64,
    /// The configuration the benchmark ran with.
    pub config: IkBenchConfig,
}

/// Runs the benchmark; `progress` is called after each target.
pub fn run_ik_bench(config: &IkBenchConfig, mut progress: impl FnMut()) -> IkBenchReport {
    let robot = RobotModel::hsrb();
    let ik = WholeBodyIk::new(&robot)
        .unwrap_or_else(|e| unreachable!("the built-in HSR-B has the IK joints (tested): {e}"));
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut solves = solve_random_targets(&robot, &ik, config, &mut rng, &mut progress);
    let total: f64 = solves.times.iter().sum();
    solves.times.sort_by(f64::total_cmp);
    let environment = bench_environment(config.cloud_points, &mut rng);
    let (checks, check_time) = time_collision_checks(&robot, &solves.solutions, &environment);
    IkBenchReport {
        success_rate: solves.solutions.len() as f64 / config.targets.max(1) as f64,
        solves_per_s: solves.times.len() as f64 / total,
        median_ms: quantile(&solves.times, 0.5) * 1e3,
        p99_ms: quantile(&solves.times, 0.99) * 1e3,
        position_error_mm_max: solves.position_max * 1e3,
        orientation_error_deg_max: solves.orientation_max.to_degrees(),
        collision_checks_per_s: checks as f64 / check_time,
        config: config.clone(),
    }
}

/// What the IK runs gave: solve times (seconds, in run order), the solutions, worst errors.
struct IkSolves {
    times: Vec<f64>,
    solutions: Vec<JointConfig>,
    position_max: f64,
    orientation_max: f64,
}

/// Solves IK for the palm pose of `config.targets` random configurations (base within
/// ±2 m), timing each solve; targets whose FK fails are skipped.
fn solve_random_targets(
    robot: &RobotModel,
    ik: &WholeBodyIk,
    config: &IkBenchConfig,
    rng: &mut ChaCha8Rng,
    progress: &mut impl FnMut(),
) -> IkSolves {
    let mut solves = IkSolves {
        times: Vec::with_capacity(config.targets),
        solutions: Vec::new(),
        position_max: 0.0,
        orientation_max: 0.0,
    };
    for _ in 0..config.targets {
        let mut q = robot.random_config(rng);
        q.set("base_x_joint", rng.random_range(-2.0..=2.0));
        q.set("base_y_joint", rng.random_range(-2.0..=2.0));
        let Ok(target) = robot.fk_link(&q, HAND_LINK) else {
            continue;
        };
        let started = Instant::now();
        let result = ik.solve(&target, &config.ik);
        solves.times.push(started.elapsed().as_secs_f64());
        if let Ok(solution) = result {
            solves.position_max = solves.position_max.max(solution.position_error);
            solves.orientation_max = solves.orientation_max.max(solution.orientation_error);
            solves.solutions.push(solution.config);
        }
        progress();
    }
    solves
}

/// The `p` quantile of sorted values; NaN for none.
fn quantile(sorted: &[f64], p: f64) -> f64 {
    densegrasp_core::quantile(sorted, p).unwrap_or(f64::NAN)
}

/// The collision scene: a table, two objects on it and `cloud_points` random points above it.
fn bench_environment(cloud_points: usize, rng: &mut ChaCha8Rng) -> Environment {
    Environment {
        table: Some(Table {
            top: Translation3::new(0.9, 0.0, 0.72).into(),
            half_extents: Vector2::new(0.4, 0.8),
            thickness: 0.72,
        }),
        objects: vec![
            PlacedShape {
                name: "can".into(),
                shape: SharedShape::cylinder(0.05, 0.035),
                pose: Translation3::new(0.8, 0.1, 0.77).into(),
            },
            PlacedShape {
                name: "box".into(),
                shape: SharedShape::cuboid(0.05, 0.08, 0.1),
                pose: Translation3::new(0.9, -0.2, 0.82).into(),
            },
        ],
        points: (0..cloud_points)
            .map(|_| {
                Point3::new(
                    rng.random_range(0.5..1.3),
                    rng.random_range(-0.8..0.8),
                    rng.random_range(0.72..0.9),
                )
            })
            .collect(),
        point_radius: 0.005,
    }
}

/// Checks every solution against `environment`: the checks that ran, and their wall time
/// in seconds.
fn time_collision_checks(
    robot: &RobotModel,
    solutions: &[JointConfig],
    environment: &Environment,
) -> (usize, f64) {
    let collision = CollisionModel::hsrb(robot);
    let started = Instant::now();
    let mut checks = 0;
    for q in solutions {
        if collision.check(q, environment).is_ok() {
            checks += 1;
        }
    }
    (checks, started.elapsed().as_secs_f64())
}
