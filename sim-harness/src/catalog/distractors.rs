//! Clutter objects for training scenes: uniformly coloured, so their symmetries are exact.

use densegrasp_core::{Mesh, Symmetry};
use nalgebra::{Isometry3, Point3, Vector3};

use super::loft::{loft, stack_along_z, Ring, Station};
use super::ProceduralObject;

/// Distractors in id order (their ids follow the annotated objects').
pub fn distractor_objects() -> Vec<ProceduralObject> {
    vec![
        ProceduralObject {
            name: "distractor_box",
            size_mm: [120.0, 80.0, 50.0],
            mass: 0.2,
            symmetry: box_flips,
            build: cuboid,
        },
        ProceduralObject {
            name: "distractor_cup",
            size_mm: [80.0, 80.0, 95.0],
            mass: 0.15,
            symmetry: about_z,
            build: cup,
        },
        ProceduralObject {
            name: "distractor_ball",
            size_mm: [70.0, 70.0, 70.0],
            mass: 0.06,
            symmetry: sphere,
            build: ball,
        },
    ]
}

fn cuboid() -> Mesh {
    let corners = |z: f64| {
        let corner = |t: f64| {
            let t = t + std::f64::consts::FRAC_PI_4;
            Point3::new(t.cos().signum(), t.sin().signum(), z)
        };
        Ring::sampled(4, corner, |_, _| [220, 120, 30])
    };
    let face_centre = |z: f64| (Point3::new(0.0, 0.0, z), [220, 120, 30]);
    loft(
        face_centre(-1.0),
        &[corners(-1.0), corners(1.0)],
        face_centre(1.0),
    )
}

/// A closed cylinder with a dark top disc suggesting the opening.
fn cup() -> Mesh {
    let stations = [
        Station::circle(0.0, 37.0),
        Station::circle(2.0, 40.0),
        Station::circle(95.0, 40.0),
    ];
    let paint = |z: f64, _: f64, p: &Point3<f64>| {
        let rim = p.coords.xy().norm() > 38.0;
        if z >= 95.0 && !rim {
            [60, 30, 20]
        } else {
            [70, 150, 200]
        }
    };
    stack_along_z(48, &stations, &[], paint)
}

fn ball() -> Mesh {
    const RINGS: usize = 24;
    const GREEN: [u8; 3] = [60, 170, 80];
    let rings: Vec<Ring> = (1..RINGS)
        .map(|i| {
            let polar = std::f64::consts::PI * i as f64 / RINGS as f64;
            let point =
                |t: f64| Point3::new(polar.sin() * t.cos(), polar.sin() * t.sin(), -polar.cos());
            Ring::sampled(48, point, |_, _| GREEN)
        })
        .collect();
    let pole = |z: f64| (Point3::new(0.0, 0.0, z), GREEN);
    loft(pole(-1.0), &rings, pole(1.0))
}

fn about_z() -> Symmetry {
    Symmetry::about_axis(Vector3::z())
}

/// The three half turns about the box axes.
fn box_flips() -> Symmetry {
    let half_turn = |axis: Vector3<f64>| Isometry3::rotation(axis * std::f64::consts::PI);
    Symmetry {
        continuous: Vec::new(),
        discrete: vec![
            half_turn(Vector3::x()),
            half_turn(Vector3::y()),
            half_turn(Vector3::z()),
        ],
    }
}

/// Two continuous axes generate every rotation of the ball.
fn sphere() -> Symmetry {
    let mut s = about_z();
    s.continuous
        .extend(Symmetry::about_axis(Vector3::x()).continuous);
    s
}
