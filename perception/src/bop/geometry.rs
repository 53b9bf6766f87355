//! Poses and transforms at the BOP boundary: row-major rotations, translations in mm.

use nalgebra::{Isometry3, Matrix4};

use densegrasp_core::{isometry_from_rt, rotation_row_major};

/// A pose in metres from a row-major rotation and a translation in mm; `Err` explains why the
/// rotation is not one.
pub(crate) fn pose_from_mm(r: &[f64; 9], t_mm: &[f64; 3]) -> Result<Isometry3<f64>, String> {
    isometry_from_rt(r, t_mm.map(|v| v * 1e-3))
}

/// Row-major rotation and translation in mm of a pose in metres.
pub(crate) fn pose_to_mm(pose: &Isometry3<f64>) -> ([f64; 9], [f64; 3]) {
    let t = pose.translation.vector * 1e3;
    (rotation_row_major(pose), [t.x, t.y, t.z])
}

/// A transform from a row-major 4×4 matrix with translation in mm.
pub(crate) fn transform_from_mm(m: &[f64; 16]) -> Result<Isometry3<f64>, String> {
    if m[12..] != [0.0, 0.0, 0.0, 1.0] {
        return Err(format!("last row {:?} is not [0, 0, 0, 1]", &m[12..]));
    }
    let r = [m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]];
    pose_from_mm(&r, &[m[3], m[7], m[11]])
}

/// Row-major 4×4 with translation in mm.
pub(crate) fn transform_to_mm(pose: &Isometry3<f64>) -> [f64; 16] {
    let mut h: Matrix4<f64> = pose.to_homogeneous();
    for row in 0..3 {
        h[(row, 3)] *= 1e3;
    }
    let mut out = [0.0; 16];
    for (k, v) in out.iter_mut().enumerate() {
        *v = h[(k / 4, k % 4)];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn pose_and_transform_round_trips() {
        let pose = Isometry3::new(Vector3::new(0.1, -0.25, 0.9), Vector3::new(-0.4, 2.1, 0.3));
        let (r, t) = pose_to_mm(&pose);
        assert!((t[2] - 900.0).abs() < 1e-9);
        let back = pose_from_mm(&r, &t).unwrap();
        assert!((back.to_homogeneous() - pose.to_homogeneous()).abs().max() < 1e-12);
        let m = transform_to_mm(&pose);
        assert_eq!((m[3], m[15]), (pose.translation.x * 1e3, 1.0));
        let back = transform_from_mm(&m).unwrap();
        assert!((back.to_homogeneous() - pose.to_homogeneous()).abs().max() < 1e-12);
    }

    #[test]
    fn non_rotations_are_rejected() {
        let scaled = [2.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        assert!(pose_from_mm(&scaled, &[0.0; 3]).is_err());
        let mirror = [-1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        assert!(pose_from_mm(&mirror, &[0.0; 3])
            .unwrap_err()
            .contains("det"));
        let mut m = transform_to_mm(&Isometry3::identity());
        m[14] = 0.5;
        assert!(transform_from_mm(&m).is_err());
    }
}
