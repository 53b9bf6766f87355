//! ADD and ADD-S between an estimated and a true pose, over an object's model points.

use kiddo::immutable::float::kdtree::ImmutableKdTree;
use kiddo::SquaredEuclidean;
use nalgebra::{Isometry3, Point3};

use densegrasp_core::{DataError, Result};

/// An object's model points (object frame, metres) with a k-d tree over them for ADD-S.
#[derive(Clone, Debug)]
pub struct ModelPoints {
    points: Vec<Point3<f64>>,
    tree: ImmutableKdTree<f64, u32, 3, 32>,
}

impl ModelPoints {
    /// `name` labels the error when the points are empty or not finite.
    pub fn new(name: &str, points: Vec<Point3<f64>>) -> Result<Self> {
        if points.is_empty() {
            return Err(DataError::invalid(
                format!("{name}.points"),
                "no model points",
            ));
        }
        if let Some(i) = points
            .iter()
            .position(|p| !p.coords.iter().all(|c| c.is_finite()))
        {
            return Err(DataError::invalid(
                format!("{name}.points[{i}]"),
                "model point is not finite",
            ));
        }
        let coords: Vec<[f64; 3]> = points.iter().map(|p| [p.x, p.y, p.z]).collect();
        let tree = ImmutableKdTree::new_from_slice(&coords);
        Ok(Self { points, tree })
    }

    /// The model points, object frame, metres, in the order given to [`ModelPoints::new`].
    pub fn points(&self) -> &[Point3<f64>] {
        &self.points
    }

    /// The index of the model point nearest `p` (object frame) and the squared distance.
    pub fn nearest(&self, p: &Point3<f64>) -> (usize, f64) {
        let found = self.tree.nearest_one::<SquaredEuclidean>(&[p.x, p.y, p.z]);
        (found.item as usize, found.distance)
    }

    /// The indices of the `n` model points nearest `p` (object frame), nearest first.
    pub fn nearest_n(&self, p: &Point3<f64>, n: usize) -> Vec<usize> {
        let Some(n) = std::num::NonZeroUsize::new(n) else {
            return Vec::new();
        };
        self.tree
            .nearest_n::<SquaredEuclidean>(&[p.x, p.y, p.z], n)
            .into_iter()
            .map(|found| found.item as usize)
            .collect()
    }

    /// ADD: mean distance between corresponding model points under the two poses.
    pub fn add(&self, estimate: &Isometry3<f64>, truth: &Isometry3<f64>) -> f64 {
        let sum: f64 = self
            .points
            .iter()
            .map(|p| (estimate * p - truth * p).norm())
            .sum();
        sum / self.points.len() as f64
    }

    /// ADD-S as the YCB-Video toolbox and bop_toolkit (`adi`) compute it: for each model point
    /// in the true pose, the distance to the nearest model point in the estimated pose,
    /// averaged. (DenseFusion's training loss runs the other way; it is not this metric.)
    /// Queries run in the model frame: ‖T·x − E·y‖ = ‖E⁻¹T·x − y‖, so one tree serves all poses.
    pub fn adds(&self, estimate: &Isometry3<f64>, truth: &Isometry3<f64>) -> f64 {
        let relative = estimate.inverse() * truth;
        let sum: f64 = self
            .points
            .iter()
            .map(|p| self.nearest(&(relative * p)).1.sqrt())
            .sum();
        sum / self.points.len() as f64
    }

    /// ADD for objects without symmetry, ADD-S for symmetric ones (the LineMOD convention).
    pub fn add_or_adds(
        &self,
        estimate: &Isometry3<f64>,
        truth: &Isometry3<f64>,
        symmetric: bool,
    ) -> f64 {
        if symmetric {
            self.adds(estimate, truth)
        } else {
            self.add(estimate, truth)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Points on a cylinder of radius 0.04 m, height 0.1 m, axis z: symmetric about z.
    fn cylinder(n_around: usize, n_high: usize) -> Vec<Point3<f64>> {
        let mut points = Vec::new();
        for k in 0..n_high {
            let z = -0.05 + 0.1 * k as f64 / (n_high - 1) as f64;
            for a in 0..n_around {
                let phi = std::f64::consts::TAU * a as f64 / n_around as f64;
                points.push(Point3::new(0.04 * phi.cos(), 0.04 * phi.sin(), z));
            }
        }
        points
    }

    fn random_points(n: usize, seed: u64) -> Vec<Point3<f64>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                Point3::new(
                    rng.random_range(-0.1..0.1),
                    rng.random_range(-0.05..0.05),
                    rng.random_range(-0.02..0.2),
                )
            })
            .collect()
    }

    /// Mean over the points posed by `from` of the distance to the nearest point posed by `to`.
    fn nearest_mean_brute_force(
        points: &[Point3<f64>],
        from: &Isometry3<f64>,
        to: &Isometry3<f64>,
    ) -> f64 {
        let sum: f64 = points
            .iter()
            .map(|p| {
                let a = from * p;
                points
                    .iter()
                    .map(|q| (a - to * q).norm())
                    .fold(f64::INFINITY, f64::min)
            })
            .sum();
        sum / points.len() as f64
    }

    #[test]
    fn shift_by_d_gives_add_and_adds_d_when_far_from_neighbours() {
        let model = ModelPoints::new("obj", random_points(300, 1)).unwrap();
        let truth = Isometry3::new(Vector3::new(0.1, -0.05, 0.8), Vector3::new(0.3, 0.2, -1.0));
        let d = 0.013;
        let shift = Translation3::new(d * 0.6, -d * 0.8, 0.0);
        let estimate = shift * truth;
        assert!((model.add(&estimate, &truth) - d).abs() < 1e-12);
        // ADD-S can only be smaller than ADD (the corresponding point is one candidate).
        assert!(model.adds(&estimate, &truth) <= d + 1e-12);
    }

    #[test]
    fn rotation_about_symmetry_axis_gives_adds_near_zero_but_add_positive() {
        let model = ModelPoints::new("can", cylinder(360, 11)).unwrap();
        let truth = Isometry3::new(Vector3::new(0.0, 0.1, 0.7), Vector3::new(0.4, -0.3, 0.2));
        let spin = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.0);
        let estimate = truth * Isometry3::from_parts(Translation3::identity(), spin);
        // Spinning 1 rad moves every point by the chord 2·r·sin(0.5).
        let chord = 2.0 * 0.04 * 0.5f64.sin();
        assert!((model.add(&estimate, &truth) - chord).abs() < 1e-9);
        // 1 rad is 57.3 samples of 1°: residual at most half a sample's chord (0.35 mm).
        assert!(model.adds(&estimate, &truth) < 0.04 * std::f64::consts::TAU / 360.0 / 2.0 + 1e-9);
        assert!(model.add_or_adds(&estimate, &truth, true) < 1e-3);
        assert!(model.add_or_adds(&estimate, &truth, false) > 0.03);
    }

    #[test]
    fn kd_tree_adds_equals_brute_force_from_the_true_points() {
        let points = random_points(400, 7);
        let model = ModelPoints::new("obj", points.clone()).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..5 {
            let truth = Isometry3::new(
                Vector3::new(rng.random_range(-0.2..0.2), 0.0, rng.random_range(0.5..1.5)),
                Vector3::new(
                    rng.random_range(-2.0..2.0),
                    rng.random_range(-2.0..2.0),
                    0.5,
                ),
            );
            let estimate = Isometry3::new(
                Vector3::new(0.01, -0.02, 0.03),
                Vector3::new(0.2, -0.1, 0.3),
            ) * truth;
            let fast = model.adds(&estimate, &truth);
            // The toolbox's direction: from each true point to the nearest estimated one.
            let slow = nearest_mean_brute_force(&points, &truth, &estimate);
            assert!((fast - slow).abs() < 1e-12, "{fast} vs {slow}");
            assert!(fast > 0.0);
            // The loss's direction gives another value for these poses.
            let reverse = nearest_mean_brute_force(&points, &estimate, &truth);
            assert!((fast - reverse).abs() > 1e-6, "{fast} vs {reverse}");
        }
    }

    #[test]
    fn identical_poses_give_zero_and_bad_points_are_named() {
        let model = ModelPoints::new("obj", random_points(50, 2)).unwrap();
        let pose = Isometry3::new(Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.1, 0.2, 0.3));
        assert!(model.add(&pose, &pose) < 1e-15);
        assert!(model.adds(&pose, &pose) < 1e-7);
        let err = ModelPoints::new("mug", vec![]).unwrap_err().to_string();
        assert!(err.contains("mug.points"), "{err}");
        let err = ModelPoints::new("mug", vec![Point3::new(f64::NAN, 0.0, 0.0)])
            .unwrap_err()
            .to_string();
        assert!(err.contains("mug.points[0]"), "{err}");
    }
}
