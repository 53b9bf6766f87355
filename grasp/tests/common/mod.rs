//! Test objects with the five grasp objects' dimensions, a table scene and stable poses.
#![allow(dead_code)]

use std::f64::consts::{PI, TAU};

use densegrasp_core::Table;
use densegrasp_core::{Mesh, ObjectModel, Symmetry};
use grasp::{GraspPlanner, PlannerConfig, PlanningScene, WorldObjectPose};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use robot_model::{Gripper, RobotModel};

pub const TABLE_HEIGHT: f64 = 0.40;

/// An axis-aligned box centred on the origin, outward-facing triangles.
pub fn box_mesh(size: [f64; 3]) -> Mesh {
    Mesh::cuboid(Point3::origin(), Vector3::from(size), [200, 200, 200])
}

/// A closed tube around a centreline, `rings` × `around` vertices plus two cap centres.
fn tube(
    centreline: &[Point3<f64>],
    frames: &[(Vector3<f64>, Vector3<f64>)],
    radius: f64,
    around: usize,
) -> Mesh {
    let mut positions = Vec::new();
    for (c, (u, v)) in centreline.iter().zip(frames) {
        for k in 0..around {
            let phi = TAU * k as f64 / around as f64;
            positions.push(c + (u * phi.cos() + v * phi.sin()) * radius);
        }
    }
    let rings = centreline.len();
    let idx = |r: usize, k: usize| (r * around + k % around) as u32;
    let mut triangles = Vec::new();
    for r in 0..rings - 1 {
        for k in 0..around {
            triangles.push([idx(r, k), idx(r, k + 1), idx(r + 1, k + 1)]);
            triangles.push([idx(r, k), idx(r + 1, k + 1), idx(r + 1, k)]);
        }
    }
    let start = positions.len() as u32;
    positions.push(centreline[0]);
    positions.push(centreline[rings - 1]);
    for k in 0..around {
        triangles.push([start, idx(0, k + 1), idx(0, k)]);
        triangles.push([start + 1, idx(rings - 1, k), idx(rings - 1, k + 1)]);
    }
    Mesh::uniform(positions, triangles, [200, 200, 200])
}

/// A cylinder about z, centred on the origin.
pub fn cylinder_mesh(diameter: f64, height: f64) -> Mesh {
    let centreline = [
        Point3::new(0.0, 0.0, -0.5 * height),
        Point3::new(0.0, 0.0, 0.5 * height),
    ];
    tube(
        &centreline,
        &[(Vector3::x(), Vector3::y()); 2],
        0.5 * diameter,
        32,
    )
}

/// A banana: a tube of `thickness` along an arc of `length` in the x-y plane, bent towards +y.
pub fn banana_mesh(length: f64, thickness: f64, bend_radius: f64) -> Mesh {
    let half_angle = 0.5 * length / bend_radius;
    let n = 24;
    let mut centreline = Vec::new();
    let mut frames = Vec::new();
    for i in 0..=n {
        let a = -half_angle + 2.0 * half_angle * i as f64 / n as f64;
        centreline.push(Point3::new(
            bend_radius * a.sin(),
            bend_radius * (1.0 - a.cos()),
            0.0,
        ));
        let tangent = Vector3::new(a.cos(), a.sin(), 0.0);
        let normal = Vector3::new(-a.sin(), a.cos(), 0.0);
        // (u, v) with u × v = tangent keeps the triangles facing outward.
        debug_assert!((normal.cross(&Vector3::z()) - tangent).norm() < 1e-12);
        frames.push((normal, Vector3::z()));
    }
    let mut mesh = tube(&centreline, &frames, 0.5 * thickness, 20);
    // Centre the bounding box on the origin.
    let c = mesh.aabb().center();
    for p in &mut mesh.positions {
        *p -= c.coords;
    }
    mesh
}

pub fn model(id: u32, name: &str, mesh: Mesh, symmetry: Symmetry, mass: f64) -> ObjectModel {
    ObjectModel::from_mesh(id, name, mesh, symmetry, mass, 200, 1).expect("test mesh is valid")
}

/// The five grasp objects, BOP ids of the YCB-Video set.
pub fn grasp_objects() -> Vec<ObjectModel> {
    let about_z = || Symmetry::about_axis(Vector3::z());
    vec![
        model(5, "soup_can", cylinder_mesh(0.068, 0.102), about_z(), 0.35),
        model(
            6,
            "mustard",
            box_mesh([0.097, 0.067, 0.191]),
            Symmetry::none(),
            0.6,
        ),
        model(7, "tuna", cylinder_mesh(0.086, 0.034), about_z(), 0.17),
        model(
            11,
            "banana",
            banana_mesh(0.178, 0.037, 0.2),
            Symmetry::none(),
            0.12,
        ),
        model(
            21,
            "bleach",
            box_mesh([0.102, 0.068, 0.251]),
            Symmetry::none(),
            1.1,
        ),
    ]
}

pub fn table() -> Table {
    grasp::bench::bench_table(TABLE_HEIGHT)
}

pub fn scene(cloud: Vec<Point3<f64>>) -> PlanningScene {
    PlanningScene {
        table: Some(table()),
        cloud,
        robot_base: Isometry3::identity(),
    }
}

/// Rotations that rest the model on one of its stable faces (model frame → world, before yaw).
pub fn resting_rotations(model: &ObjectModel) -> Vec<UnitQuaternion<f64>> {
    let x = Vector3::x_axis();
    let y = Vector3::y_axis();
    let faces = vec![
        UnitQuaternion::identity(),
        UnitQuaternion::from_axis_angle(&x, PI),
        UnitQuaternion::from_axis_angle(&x, 0.5 * PI),
        UnitQuaternion::from_axis_angle(&x, -0.5 * PI),
        UnitQuaternion::from_axis_angle(&y, 0.5 * PI),
        UnitQuaternion::from_axis_angle(&y, -0.5 * PI),
    ];
    let size = model.bbox.size();
    match model.name.as_str() {
        // Ends down; the can also on its side (a squat tuna tin would roll off its rim).
        "soup_can" => vec![faces[0], faces[1], faces[2]],
        "tuna" => vec![faces[0], faces[1]],
        // Flat on either side of its bend plane.
        "banana" => vec![faces[0], faces[1]],
        _ if size.min() > 0.0 => faces,
        _ => vec![],
    }
}

/// A pose resting `rotation`'s lowest point on the table at (x, y) with a yaw.
pub fn rest_on_table(
    model: &ObjectModel,
    rotation: UnitQuaternion<f64>,
    x: f64,
    y: f64,
    yaw: f64,
) -> Isometry3<f64> {
    grasp::bench::rest_on_table(model, TABLE_HEIGHT, rotation, x, y, yaw)
}

/// A random stable pose near the robot's side of the table.
pub fn random_stable_pose(model: &ObjectModel, rng: &mut ChaCha8Rng) -> Isometry3<f64> {
    let faces = resting_rotations(model);
    let face = faces[rng.random_range(0..faces.len())];
    let x = rng.random_range(0.60..0.70);
    let y = rng.random_range(-0.15..0.15);
    let yaw = rng.random_range(-PI..PI);
    rest_on_table(model, face, x, y, yaw)
}

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

pub fn world_pose(obj_id: u32, pose: Isometry3<f64>) -> WorldObjectPose {
    WorldObjectPose {
        obj_id,
        pose,
        score: 1.0,
        uncertainty: densegrasp_core::PoseUncertainty::EXACT,
    }
}

pub struct Robot {
    pub robot: RobotModel,
    pub gripper: Gripper,
}

impl Robot {
    pub fn hsrb() -> Self {
        Self {
            robot: RobotModel::hsrb(),
            gripper: Gripper::hsrb(),
        }
    }

    pub fn planner(&self, models: Vec<ObjectModel>) -> GraspPlanner<'_> {
        GraspPlanner::new(PlannerConfig::default(), models, &self.robot, &self.gripper)
            .expect("planner builds")
    }
}
