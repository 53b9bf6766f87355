//! Box geometry of point sets: projection ranges, and the axes of a model's oriented
//! bounding box (the paper's rule reads the narrow dimension off it). Pure geometry on
//! points, used by `model`; it depends on no other module of the crate.
//!
//! A model made for the catalog has its box along its frame's axes, but a scanned mesh (YCB,
//! a user's object) sits in its frame at whatever angle the scanner left it, so the box is
//! searched for: the smallest-volume box, by rotations about its own axes.

use nalgebra::{Point3, Rotation3, Unit, Vector3};

/// Search grid over a rotation about one axis (a box repeats every 90°), then refinement.
const COARSE_STEP_DEG: f64 = 2.0;
const FINE_STEP_DEG: f64 = 0.05;
/// Rounds of rotations about the three axes.
const MAX_ROUNDS: usize = 8;
/// The model's own frame is kept unless a box at least this much smaller (relative volume)
/// is found, so catalog models keep their axes exactly.
const KEEP_OWN_FRAME: f64 = 1e-3;

/// Range of `values` (INFINITY, NEG_INFINITY when empty).
pub(crate) fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    })
}

/// (min, max) of the projections of `points` on `dir`.
pub(crate) fn projection_range(points: &[Point3<f64>], dir: &Vector3<f64>) -> (f64, f64) {
    range(points.iter().map(|p| p.coords.dot(dir)))
}

/// Volume of the box along the columns of `axes` that holds `points`.
fn box_volume(points: &[Point3<f64>], axes: &Rotation3<f64>) -> f64 {
    (0..3)
        .map(|k| {
            let (lo, hi) = projection_range(points, &axes.matrix().column(k).into_owned());
            hi - lo
        })
        .product()
}

/// `axes` turned by `deg` degrees about its own axis `k`.
fn turned(axes: &Rotation3<f64>, k: usize, deg: f64) -> Rotation3<f64> {
    axes * Rotation3::from_axis_angle(&Unit::new_unchecked(Vector3::ith(k, 1.0)), deg.to_radians())
}

/// The best rotation of `axes` about its own axis `k` within ±45° (`step`-spaced around
/// `centre_deg`, `count` samples each side).
fn best_turn(
    points: &[Point3<f64>],
    axes: &Rotation3<f64>,
    k: usize,
    centre_deg: f64,
    step: f64,
    count: i32,
) -> (f64, f64) {
    (-count..=count)
        .map(|i| {
            let deg = centre_deg + f64::from(i) * step;
            (box_volume(points, &turned(axes, k, deg)), deg)
        })
        .fold(
            (f64::INFINITY, 0.0),
            |best, v| if v.0 < best.0 { v } else { best },
        )
}

/// Axes (columns, model frame) of the smallest box found around `points`, by coordinate
/// descent over rotations about the box's axes from the model frame and from the principal
/// axes; the model frame itself when no box is clearly smaller.
pub fn box_axes(points: &[Point3<f64>]) -> Rotation3<f64> {
    let own = Rotation3::identity();
    let own_volume = box_volume(points, &own);
    let best = [own, principal_axes(points)]
        .into_iter()
        .map(|start| descend(points, start))
        .fold(
            (own, own_volume),
            |best, v| if v.1 < best.1 { v } else { best },
        );
    if best.1 < own_volume * (1.0 - KEEP_OWN_FRAME) {
        best.0
    } else {
        own
    }
}

fn descend(points: &[Point3<f64>], start: Rotation3<f64>) -> (Rotation3<f64>, f64) {
    let mut axes = start;
    let mut volume = box_volume(points, &axes);
    for _ in 0..MAX_ROUNDS {
        let before = volume;
        for k in 0..3 {
            let coarse = (45.0 / COARSE_STEP_DEG) as i32;
            let (_, deg) = best_turn(points, &axes, k, 0.0, COARSE_STEP_DEG, coarse);
            let fine = (COARSE_STEP_DEG / FINE_STEP_DEG) as i32;
            let (v, deg) = best_turn(points, &axes, k, deg, FINE_STEP_DEG, fine);
            if v < volume {
                axes = turned(&axes, k, deg);
                volume = v;
            }
        }
        if volume >= before * (1.0 - 1e-9) {
            break;
        }
    }
    (axes, volume)
}

/// Eigenvectors of the points' covariance as a right-handed frame.
fn principal_axes(points: &[Point3<f64>]) -> Rotation3<f64> {
    let n = points.len().max(1) as f64;
    let mean = points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / n;
    let covariance = points
        .iter()
        .map(|p| (p.coords - mean) * (p.coords - mean).transpose())
        .sum::<nalgebra::Matrix3<f64>>()
        / n;
    let mut vectors = covariance.symmetric_eigen().eigenvectors;
    if vectors.determinant() < 0.0 {
        vectors.column_mut(2).neg_mut();
    }
    Rotation3::from_matrix_unchecked(vectors)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The eight corners of an a × b × c box turned by `rotation`, and points on its faces.
    fn turned_box(size: [f64; 3], rotation: &Rotation3<f64>) -> Vec<Point3<f64>> {
        let mut points = Vec::new();
        for i in 0..=4 {
            for j in 0..=4 {
                for k in 0..=4 {
                    let on_face = [i, j, k].iter().any(|&v| v == 0 || v == 4);
                    if on_face {
                        let f = |v: i32, s: f64| (f64::from(v) / 4.0 - 0.5) * s;
                        points.push(
                            rotation * Point3::new(f(i, size[0]), f(j, size[1]), f(k, size[2])),
                        );
                    }
                }
            }
        }
        points
    }

    #[test]
    fn a_turned_box_is_found_along_its_edges() {
        let rotation = Rotation3::from_euler_angles(0.35, -0.5, 0.9);
        let size = [0.04, 0.1, 0.18];
        let axes = box_axes(&turned_box(size, &rotation));
        // Every found axis is parallel to one of the box's edges.
        for k in 0..3 {
            let found = axes.matrix().column(k).into_owned();
            let best = (0..3)
                .map(|j| found.dot(&rotation.matrix().column(j)).abs())
                .fold(0.0, f64::max);
            assert!(best > (0.1_f64).to_radians().cos(), "axis {k}: cos {best}");
        }
        let volume = box_volume(&turned_box(size, &rotation), &axes);
        assert!(
            (volume / size.iter().product::<f64>() - 1.0).abs() < 1e-4,
            "{volume}"
        );
    }

    #[test]
    fn a_box_along_its_frame_keeps_the_frame() {
        let points = turned_box([0.05, 0.07, 0.2], &Rotation3::identity());
        assert_eq!(box_axes(&points), Rotation3::identity());
    }
}
