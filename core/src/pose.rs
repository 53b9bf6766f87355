//! Estimated or true object poses.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

use crate::error::{DataError, Result};

/// The pose of an object's model frame in the camera frame (BOP's m2c), with a score.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectPose {
    /// BOP object id.
    pub obj_id: u32,
    /// model → camera.
    pub pose: Isometry3<f64>,
    /// Confidence in [0, 1] (1 for ground truth).
    pub score: f64,
}

impl ObjectPose {
    /// A checked pose.
    pub fn new(obj_id: u32, pose: Isometry3<f64>, score: f64) -> Result<Self> {
        let p = Self {
            obj_id,
            pose,
            score,
        };
        p.validate()?;
        Ok(p)
    }

    /// Rejects non-finite entries and a non-finite score.
    pub fn validate(&self) -> Result<()> {
        if !isometry_is_finite(&self.pose) {
            return Err(DataError::invalid(
                format!("pose[obj {}]", self.obj_id),
                "pose contains NaN or infinity",
            ));
        }
        if !self.score.is_finite() {
            return Err(DataError::invalid(
                format!("pose[obj {}].score", self.obj_id),
                "score is not finite",
            ));
        }
        Ok(())
    }
}

/// Whether every entry of the pose (translation and quaternion) is finite.
pub fn isometry_is_finite(pose: &Isometry3<f64>) -> bool {
    pose.translation
        .vector
        .iter()
        .chain(pose.rotation.coords.iter())
        .all(|v| v.is_finite())
}

/// Quaternion (w, x, y, z) — the serialised order everywhere in the project.
pub fn quaternion_wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

/// A pose as the project's JSON writes it: translation in metres, rotation (w, x, y, z).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PoseRecord {
    /// Metres.
    pub translation: [f64; 3],
    /// Unit quaternion (w, x, y, z).
    pub rotation_wxyz: [f64; 4],
}

impl From<&Isometry3<f64>> for PoseRecord {
    fn from(pose: &Isometry3<f64>) -> Self {
        let t = pose.translation.vector;
        Self {
            translation: [t.x, t.y, t.z],
            rotation_wxyz: quaternion_wxyz(&pose.rotation),
        }
    }
}

/// Unit quaternion from (w, x, y, z); normalises, rejects a zero or non-finite quaternion.
pub fn quaternion_from_wxyz(q: [f64; 4]) -> Result<UnitQuaternion<f64>> {
    let raw = Quaternion::new(q[0], q[1], q[2], q[3]);
    if !q.iter().all(|v| v.is_finite()) || raw.norm() < 1e-12 {
        return Err(DataError::invalid(
            "quaternion",
            format!("{q:?} is not a rotation"),
        ));
    }
    Ok(UnitQuaternion::from_quaternion(raw))
}

/// Largest deviation of RᵀR from the identity accepted as a rotation: LM-O's annotations
/// deviate by up to 2e-3; a corrupt matrix by far more. Accepted ones are re-orthonormalised.
pub const ORTHONORMAL_TOLERANCE: f64 = 1e-2;

/// Isometry from a row-major rotation matrix and a translation (any unit); `Err` says why the
/// matrix is not a rotation (a scaled, sheared, mirrored or non-finite one is refused, never
/// projected onto a rotation).
pub fn isometry_from_rt(r: &[f64; 9], t: [f64; 3]) -> std::result::Result<Isometry3<f64>, String> {
    let m = nalgebra::Matrix3::from_row_slice(r);
    let deviation = (m.transpose() * m - nalgebra::Matrix3::identity())
        .abs()
        .max();
    let det = m.determinant();
    if !deviation.is_finite() || deviation >= ORTHONORMAL_TOLERANCE || det < 0.0 {
        return Err(format!(
            "{r:?} is not a rotation matrix (RᵀR deviates from I by {deviation:.2e}, det {det:.3})"
        ));
    }
    if !t.iter().all(|v| v.is_finite()) {
        return Err(format!("translation {t:?} is not finite"));
    }
    let rot = nalgebra::Rotation3::from_matrix(&m);
    Ok(Isometry3::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        UnitQuaternion::from_rotation_matrix(&rot),
    ))
}

/// Row-major rotation matrix of an isometry.
pub fn rotation_row_major(pose: &Isometry3<f64>) -> [f64; 9] {
    let m = pose.rotation.to_rotation_matrix();
    let m = m.matrix();
    [
        m[(0, 0)],
        m[(0, 1)],
        m[(0, 2)],
        m[(1, 0)],
        m[(1, 1)],
        m[(1, 2)],
        m[(2, 0)],
        m[(2, 1)],
        m[(2, 2)],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn rt_round_trip() {
        let pose = Isometry3::new(Vector3::new(0.1, -0.2, 0.9), Vector3::new(0.3, -1.1, 2.0));
        let back =
            isometry_from_rt(&rotation_row_major(&pose), pose.translation.vector.into()).unwrap();
        assert!((back.to_homogeneous() - pose.to_homogeneous()).abs().max() < 1e-12);
    }

    #[test]
    fn non_rotations_are_refused_not_projected() {
        let id = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        let scaled = id.map(|v| v * 2.0);
        let mirror = id.map(|v| -v);
        let sheared = [1.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        for bad in [scaled, mirror, sheared, [0.0; 9], [f64::NAN; 9]] {
            assert!(isometry_from_rt(&bad, [0.0; 3]).is_err(), "{bad:?}");
        }
        assert!(isometry_from_rt(&mirror, [0.0; 3])
            .unwrap_err()
            .contains("det -1"));
        assert!(isometry_from_rt(&id, [f64::INFINITY, 0.0, 0.0]).is_err());
    }

    #[test]
    fn wxyz_round_trip_and_nan_rejected() {
        let q = UnitQuaternion::from_euler_angles(0.2, -0.4, 1.3);
        let back = quaternion_from_wxyz(quaternion_wxyz(&q)).unwrap();
        assert!(q.angle_to(&back) < 1e-12);
        assert!(quaternion_from_wxyz([f64::NAN, 0., 0., 0.]).is_err());
        let nan_pose = Isometry3::translation(f64::NAN, 0.0, 0.0);
        assert!(ObjectPose::new(3, nan_pose, 1.0).is_err());
    }
}
