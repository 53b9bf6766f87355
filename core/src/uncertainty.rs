//! How uncertain a pose estimate is: a 6 × 6 covariance of its error, and samples drawn from
//! it.
//!
//! The error model, stated once: the true pose is the estimate moved by δt and turned by the
//! rotation vector δθ about the model origin, both in the frame the estimate is expressed in
//! (camera or world): `t_true = t + δt`, `R_true = exp(δθ) · R`. The covariance is over
//! (δt_x, δt_y, δt_z, δθ_x, δθ_y, δθ_z): metres, then radians.

use nalgebra::{Isometry3, Matrix3, Matrix6, Rotation3, Translation3, UnitQuaternion, Vector6};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::FieldError;

/// Relative tolerance of the symmetry and positive-semidefiniteness checks.
const TOLERANCE: f64 = 1e-9;

/// The covariance of a pose estimate's error (see the module's error model).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseUncertainty {
    /// Symmetric 6 × 6 (serialised as its 36 entries): translation (m²) then rotation
    /// vector (rad²), in the pose's frame.
    pub covariance: Matrix6<f64>,
}

impl PoseUncertainty {
    /// No error at all (ground truth).
    pub const EXACT: Self = Self::isotropic(0.0, 0.0);

    /// Each translation component normal with σ `translation_sigma` (m), and a rotation whose
    /// angle has RMS `rotation_sigma` (rad) about a direction uniform on the sphere: each
    /// rotation-vector component then has variance `rotation_sigma² / 3`.
    pub const fn isotropic(translation_sigma: f64, rotation_sigma: f64) -> Self {
        let t = translation_sigma * translation_sigma;
        let r = rotation_sigma * rotation_sigma / 3.0;
        #[rustfmt::skip]
        let covariance = Matrix6::new(
            t, 0.0, 0.0, 0.0, 0.0, 0.0,
            0.0, t, 0.0, 0.0, 0.0, 0.0,
            0.0, 0.0, t, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, r, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0, r, 0.0,
            0.0, 0.0, 0.0, 0.0, 0.0, r,
        );
        Self { covariance }
    }

    /// The translation block (m²).
    pub fn translation(&self) -> Matrix3<f64> {
        self.covariance.fixed_view::<3, 3>(0, 0).into_owned()
    }

    /// The rotation block (rad²).
    pub fn rotation(&self) -> Matrix3<f64> {
        self.covariance.fixed_view::<3, 3>(3, 3).into_owned()
    }

    /// RMS displacement of a surface point `radius` metres from the model origin, per axis:
    /// the translation's per-axis σ plus the rotation's lever arm.
    pub fn surface_sigma(&self, radius: f64) -> f64 {
        let per_axis = |m: Matrix3<f64>| (m.trace().max(0.0) / 3.0).sqrt();
        per_axis(self.translation()) + radius * per_axis(self.rotation())
    }

    /// The same uncertainty in another frame: for `b_from_a`, a covariance of errors in
    /// frame a becomes one in frame b (both blocks turned by its rotation).
    pub fn expressed_in(&self, b_from_a: &Rotation3<f64>) -> Self {
        let r = b_from_a.matrix();
        let mut turn = Matrix6::zeros();
        turn.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
        turn.fixed_view_mut::<3, 3>(3, 3).copy_from(r);
        Self {
            covariance: turn * self.covariance * turn.transpose(),
        }
    }

    /// Rejects a covariance that is not finite, not symmetric or not positive semidefinite.
    pub fn validate(&self) -> Result<(), FieldError> {
        let c = &self.covariance;
        if !c.iter().all(|v| v.is_finite()) {
            return Err(FieldError::new("covariance", "contains NaN or infinity"));
        }
        let scale = c.amax().max(f64::MIN_POSITIVE);
        if (c - c.transpose()).amax() > TOLERANCE * scale {
            return Err(FieldError::new("covariance", "is not symmetric"));
        }
        let lowest = c.symmetric_eigenvalues().min();
        if lowest < -TOLERANCE * scale {
            return Err(FieldError::new(
                "covariance",
                format!("is not positive semidefinite (eigenvalue {lowest:e})"),
            ));
        }
        Ok(())
    }

    /// `count` error draws (δt, δθ) from this covariance on the ChaCha8 stream `seed`; each
    /// moves an estimate to a possible true pose through [`PoseUncertainty::apply`]. The same
    /// seed gives the same draws.
    pub fn draws(&self, count: usize, seed: u64) -> Vec<Vector6<f64>> {
        // A symmetric square root through the eigen decomposition: exact for the singular
        // covariances (an axis known exactly) that a Cholesky factor refuses.
        let eigen = self.covariance.symmetric_eigen();
        let root = eigen.eigenvectors
            * Matrix6::from_diagonal(&eigen.eigenvalues.map(|l| l.max(0.0).sqrt()));
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..count)
            .map(|_| root * Vector6::from_fn(|_, _| StandardNormal.sample(&mut rng)))
            .collect()
    }

    /// `pose` moved by the error `draw` (δt, δθ) of the module's model.
    pub fn apply(pose: &Isometry3<f64>, draw: &Vector6<f64>) -> Isometry3<f64> {
        let shift = draw.fixed_rows::<3>(0).into_owned();
        let turn = UnitQuaternion::from_scaled_axis(draw.fixed_rows::<3>(3).into_owned());
        Isometry3::from_parts(
            Translation3::from(pose.translation.vector + shift),
            turn * pose.rotation,
        )
    }

    /// The error (δt, δθ) of the module's model that moves `from` onto `to`: the inverse of
    /// [`PoseUncertainty::apply`].
    pub fn error_between(from: &Isometry3<f64>, to: &Isometry3<f64>) -> Vector6<f64> {
        let shift = to.translation.vector - from.translation.vector;
        let turn = (to.rotation * from.rotation.inverse()).scaled_axis();
        Vector6::new(shift.x, shift.y, shift.z, turn.x, turn.y, turn.z)
    }
}

/// Two independent estimates of one pose fused (the Kalman update in the error model's
/// tangent space): `(pose, uncertainty)` of each in; the fused pose and its covariance. An
/// estimate reported as exact is kept.
pub fn fuse_estimates(
    first: (&Isometry3<f64>, &PoseUncertainty),
    second: (&Isometry3<f64>, &PoseUncertainty),
) -> (Isometry3<f64>, PoseUncertainty) {
    let (a, sa) = (first.1.covariance, second.1.covariance);
    let moved = PoseUncertainty::error_between(first.0, second.0);
    // A floor on the sum keeps the gain defined where both know an axis exactly (then 0).
    let floor = Matrix6::identity() * 1e-15;
    let gain = a * (a + sa + floor).try_inverse().unwrap_or(Matrix6::zeros());
    let fused = (Matrix6::identity() - gain) * a;
    let covariance = 0.5 * (fused + fused.transpose());
    (
        PoseUncertainty::apply(first.0, &(gain * moved)),
        PoseUncertainty { covariance },
    )
}

impl Default for PoseUncertainty {
    fn default() -> Self {
        Self::EXACT
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn draws_have_the_covariance_and_repeat_for_a_seed() {
        let u = PoseUncertainty::isotropic(0.01, 0.2);
        let draws = u.draws(4000, 3);
        assert_eq!(draws, u.draws(4000, 3));
        assert_ne!(draws, u.draws(4000, 4));
        let second = draws
            .iter()
            .fold(Matrix6::zeros(), |m, d| m + d * d.transpose())
            / draws.len() as f64;
        for k in 0..6 {
            let want = u.covariance[(k, k)];
            assert!((second[(k, k)] - want).abs() < 0.1 * want, "{k}: {second}");
        }
    }

    #[test]
    fn a_frame_change_turns_both_blocks() {
        let mut u = PoseUncertainty::EXACT;
        u.covariance[(0, 0)] = 4.0;
        u.covariance[(5, 5)] = 1.0;
        let turned = u.expressed_in(&Rotation3::from_axis_angle(
            &Vector3::y_axis(),
            std::f64::consts::FRAC_PI_2,
        ));
        // x ↦ −z, z ↦ x
        assert!((turned.covariance[(2, 2)] - 4.0).abs() < 1e-12);
        assert!((turned.covariance[(3, 3)] - 1.0).abs() < 1e-12);
        turned.validate().unwrap();
    }

    #[test]
    fn equal_estimates_fuse_halfway_with_half_the_covariance() {
        let u = PoseUncertainty::isotropic(0.01, 0.1);
        let first = Isometry3::translation(0.5, 0.0, 0.8);
        let second = Isometry3::from_parts(
            Translation3::new(0.52, 0.0, 0.8),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.2),
        );
        let (pose, fused) = fuse_estimates((&first, &u), (&second, &u));
        let moved = PoseUncertainty::error_between(&first, &second);
        assert!((moved[0] - 0.02).abs() < 1e-12 && (moved[5] - 0.2).abs() < 1e-12);
        assert!((pose.translation.x - 0.51).abs() < 1e-9);
        assert!((pose.rotation.angle() - 0.1).abs() < 1e-9);
        assert!((fused.covariance - u.covariance * 0.5).amax() < 1e-12);
        fused.validate().unwrap();
        // An exact first estimate stays where it is.
        let (kept, _) = fuse_estimates((&first, &PoseUncertainty::EXACT), (&second, &u));
        assert!((kept.translation.vector - first.translation.vector).norm() < 1e-6);
    }

    #[test]
    fn bad_covariances_are_refused() {
        let mut u = PoseUncertainty::isotropic(0.01, 0.1);
        u.covariance[(0, 1)] = 1.0;
        assert!(u.validate().unwrap_err().to_string().contains("symmetric"));
        u.covariance[(1, 0)] = 1.0;
        assert!(u
            .validate()
            .unwrap_err()
            .to_string()
            .contains("semidefinite"));
        u.covariance[(2, 2)] = f64::NAN;
        assert!(u.validate().unwrap_err().to_string().contains("NaN"));
    }
}
