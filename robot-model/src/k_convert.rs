//! The one place where `k`'s nalgebra 0.30 meets the workspace's nalgebra 0.34.
//!
//! parry3d-f64 0.25 is on nalgebra 0.34 itself, so it needs no conversion.

use k::nalgebra as na30;
use nalgebra as na;

/// A `k` pose as a workspace pose.
pub fn isometry_from_k(pose: &na30::Isometry3<f64>) -> na::Isometry3<f64> {
    let t = pose.translation.vector;
    let q = pose.rotation.quaternion().coords;
    na::Isometry3::from_parts(
        na::Translation3::new(t.x, t.y, t.z),
        na::UnitQuaternion::new_unchecked(na::Quaternion::new(q.w, q.x, q.y, q.z)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A workspace pose as a `k` pose: the way back, for the round trip.
    fn isometry_to_k(pose: &na::Isometry3<f64>) -> na30::Isometry3<f64> {
        let t = pose.translation.vector;
        let q = pose.rotation.quaternion().coords;
        na30::Isometry3::from_parts(
            na30::Translation3::new(t.x, t.y, t.z),
            na30::UnitQuaternion::new_unchecked(na30::Quaternion::new(q.w, q.x, q.y, q.z)),
        )
    }

    #[test]
    fn round_trip_is_exact_and_means_the_same_transform() {
        let pose = na::Isometry3::new(
            na::Vector3::new(0.3, -1.2, 2.5),
            na::Vector3::new(0.4, -0.7, 1.9),
        );
        let k_pose = isometry_to_k(&pose);
        assert_eq!(isometry_from_k(&k_pose), pose);
        // The same point maps to the same place on both sides.
        let p = k_pose * na30::Point3::new(0.1, 0.2, 0.3);
        let q = pose * na::Point3::new(0.1, 0.2, 0.3);
        assert!(
            (p.x - q.x).abs() < 1e-15 && (p.y - q.y).abs() < 1e-15 && (p.z - q.z).abs() < 1e-15
        );
    }
}
