//! The paper's five grasp objects as procedural meshes with the real YCB objects' sizes.
//!
//! Object frame (all five): origin at the bounding-box centre, z along the long axis (the
//! symmetry axis of the cans); x is the wider of the two other extents (the mustard bottle's
//! and the bleach bottle's width, the banana's curve). Sizes are the bounding boxes of the
//! real scans; shapes are built in millimetres and scaled to those boxes exactly.

use std::f64::consts::PI;

use densegrasp_core::{Mesh, Symmetry};
use nalgebra::{Point3, Vector3};

use super::loft::{loft, stack_along_z, Ring, Station};
use super::{Paint, ProceduralObject};

const SEGMENTS: usize = 64;

const SILVER: Paint = [185, 188, 192];
const RED: Paint = [196, 30, 36];
const WHITE: Paint = [238, 236, 230];
const YELLOW: Paint = [242, 196, 24];
const NAVY: Paint = [24, 44, 110];
const GOLD: Paint = [214, 170, 60];
const BLUE: Paint = [30, 90, 190];
const DARK: Paint = [40, 40, 44];
const BROWN: Paint = [92, 60, 28];
const GREENISH: Paint = [190, 200, 60];

/// The five objects in BOP id order 1..5.
pub fn grasp_objects() -> Vec<ProceduralObject> {
    vec![
        ProceduralObject {
            name: "005_tomato_soup_can",
            size_mm: [68.0, 68.0, 102.0],
            mass: 0.349,
            symmetry: about_z,
            build: tomato_soup_can,
        },
        ProceduralObject {
            name: "006_mustard_bottle",
            size_mm: [97.0, 67.0, 191.0],
            mass: 0.603,
            symmetry: Symmetry::none,
            build: mustard_bottle,
        },
        ProceduralObject {
            name: "007_tuna_fish_can",
            size_mm: [86.0, 86.0, 34.0],
            mass: 0.171,
            symmetry: about_z,
            build: tuna_fish_can,
        },
        ProceduralObject {
            name: "011_banana",
            size_mm: [109.0, 37.0, 178.0],
            mass: 0.066,
            symmetry: Symmetry::none,
            build: banana,
        },
        ProceduralObject {
            name: "021_bleach_cleanser",
            size_mm: [102.0, 68.0, 251.0],
            mass: 1.131,
            symmetry: Symmetry::none,
            build: bleach_cleanser,
        },
    ]
}

/// A can: rolled rims (slightly narrower lids), and horizontal colour bands `(z_top, paint)`
/// from the bottom up — rotationally uniform, so the continuous symmetry is honest.
fn can(radius: f64, height: f64, bands: &[(f64, Paint)]) -> Mesh {
    let rim = 0.03 * height;
    let lid = radius - 2.0;
    let stations = [
        Station::circle(0.0, lid),
        Station::circle(rim, radius),
        Station::circle(height - rim, radius),
        Station::circle(height, lid),
    ];
    let mut all = stations.to_vec();
    let seams: Vec<f64> = bands[..bands.len() - 1].iter().map(|b| b.0).collect();
    all.extend(seams.iter().map(|&z| Station::circle(z, radius)));
    all.sort_by(|a, b| a.z.total_cmp(&b.z));
    let paint = |z: f64, _: f64, _: &Point3<f64>| {
        bands
            .iter()
            .find(|b| z < b.0)
            .map_or(bands[bands.len() - 1].1, |b| b.1)
    };
    stack_along_z(SEGMENTS, &all, &seams, paint)
}

fn tomato_soup_can() -> Mesh {
    can(
        34.0,
        102.0,
        &[
            (6.0, SILVER),
            (50.0, WHITE),
            (96.0, RED),
            (f64::INFINITY, SILVER),
        ],
    )
}

fn tuna_fish_can() -> Mesh {
    can(
        43.0,
        34.0,
        &[
            (4.0, SILVER),
            (14.0, NAVY),
            (20.0, GOLD),
            (30.0, NAVY),
            (f64::INFINITY, SILVER),
        ],
    )
}

/// Rounded bottle, shoulder, red cap and nozzle; a red banner on the front (+y) only, so the
/// front and back differ.
fn mustard_bottle() -> Mesh {
    let body = |z: f64, a: f64, b: f64| Station {
        exponent: 2.6,
        ..Station::ellipse(z, a, b)
    };
    let stations = [
        body(0.0, 44.0, 30.0),
        body(3.0, 48.5, 33.5),
        body(55.0, 48.5, 33.5),
        body(105.0, 48.5, 33.5),
        body(125.0, 46.0, 31.5),
        body(142.0, 30.0, 24.0),
        Station::circle(150.0, 17.0),
        Station::circle(172.0, 17.0),
        Station::circle(178.0, 8.0),
        Station::circle(191.0, 3.0),
    ];
    let seams = [55.0, 105.0, 150.0];
    let paint = |z: f64, theta: f64, _: &Point3<f64>| {
        let front = theta > 0.2 * PI && theta < 0.8 * PI;
        match z {
            z if z > 150.0 => RED,
            z if z > 55.0 && z < 105.0 && front => RED,
            _ => YELLOW,
        }
    };
    stack_along_z(SEGMENTS, &stations, &seams, paint)
}

/// A squared bottle with a flat grip on top (+x side, its opening painted dark as the
/// handle's hole: the grip is solid so the mesh stays genus 0), and a blue cap at −x.
fn bleach_cleanser() -> Mesh {
    let section = |z: f64, cx: f64, a: f64, b: f64, exponent: f64| Station {
        z,
        cx,
        a,
        b,
        exponent,
    };
    let stations = [
        section(0.0, 0.0, 48.0, 31.0, 4.0),
        section(4.0, 0.0, 51.0, 34.0, 4.0),
        section(40.0, 0.0, 51.0, 34.0, 4.0),
        section(150.0, 0.0, 51.0, 34.0, 4.0),
        section(170.0, 0.0, 51.0, 34.0, 4.0),
        section(182.0, 0.0, 50.0, 22.0, 4.0),
        section(215.0, 0.0, 50.0, 20.0, 4.0),
        section(228.0, -8.0, 42.0, 18.0, 3.0),
        section(234.0, -30.0, 16.0, 16.0, 2.0),
        section(251.0, -30.0, 15.0, 15.0, 2.0),
    ];
    let seams = [40.0, 150.0, 234.0];
    let paint = |z: f64, theta: f64, p: &Point3<f64>| {
        let front_or_back = theta.sin().abs() > 0.6;
        let in_handle_hole = z > 186.0 && z < 212.0 && p.x > 5.0 && p.x < 38.0;
        match z {
            z if z > 234.0 => BLUE,
            _ if in_handle_hole => DARK,
            z if z > 40.0 && z < 150.0 && front_or_back => BLUE,
            _ => WHITE,
        }
    };
    stack_along_z(SEGMENTS, &stations, &seams, paint)
}

/// An elliptic section swept along a circular arc in the x–z plane (bulging to +x), tapering to
/// brown tips; the stem end (+z) is darker and longer.
fn banana() -> Mesh {
    const RINGS: usize = 48;
    const AROUND: usize = 24;
    let half_span = 0.44 * PI;
    let radius = 89.0 / half_span.sin();
    let centre_at = |t: f64| {
        let alpha = -half_span + 2.0 * half_span * t;
        let along = Point3::new(radius * alpha.cos(), 0.0, radius * alpha.sin());
        (along, Vector3::new(alpha.cos(), 0.0, alpha.sin()))
    };
    let thickness = |t: f64| 0.15 + 0.85 * (PI * t).sin().powf(0.5);
    let paint = |t: f64| match t {
        t if t > 0.95 => BROWN,
        t if t > 0.88 => GREENISH,
        t if t < 0.04 => BROWN,
        _ => YELLOW,
    };
    let seams = [0.04, 0.88, 0.95];
    let mut ts: Vec<f64> = (0..RINGS)
        .map(|i| (i as f64 + 0.5) / RINGS as f64)
        .collect();
    ts.extend(seams);
    ts.sort_by(f64::total_cmp);
    let mut rings = Vec::new();
    for &t in &ts {
        let (c, normal) = centre_at(t);
        let (w, h) = (20.0 * thickness(t), 18.5 * thickness(t));
        let point = |theta: f64| c + normal * (w * theta.cos()) + Vector3::y() * (h * theta.sin());
        if seams.contains(&t) {
            rings.push(Ring::sampled(AROUND, point, |_, _| paint(t - 1e-9)));
            rings.push(Ring::sampled(AROUND, point, |_, _| paint(t + 1e-9)));
        } else {
            rings.push(Ring::sampled(AROUND, point, |_, _| paint(t)));
        }
    }
    let tip = |t: f64, out: f64| {
        let (c, _) = centre_at(t);
        let alpha = -half_span + 2.0 * half_span * t;
        let tangent = Vector3::new(-alpha.sin(), 0.0, alpha.cos());
        (c + tangent * out, paint(t))
    };
    loft(tip(0.0, -2.0), &rings, tip(1.0, 4.0))
}

fn about_z() -> Symmetry {
    Symmetry::about_axis(Vector3::z())
}
