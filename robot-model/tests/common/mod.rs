//! Helpers shared by the integration tests.
#![allow(dead_code)]

use densegrasp_core::testing::shared_asset;
use nalgebra::Isometry3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use robot_model::{JointConfig, PackageMap, RobotModel};

/// `package://hsrb_meshes` resolved to the shared assets' official collision meshes (`None`
/// without them).
pub fn official_packages() -> Option<PackageMap> {
    Some(PackageMap::new().with("hsrb_meshes", shared_asset("hsr/hsrb_meshes")?))
}

/// The official HSR-B URDF of the shared assets, or `None` (the test skips) without them.
pub fn official() -> Option<RobotModel> {
    let urdf = shared_asset("hsr/hsrb4s.urdf")?;
    let packages = official_packages()?;
    Some(RobotModel::from_urdf(&urdf, &packages).expect("official URDF loads"))
}

/// A random configuration of the built-in HSR-B within its limits, with the base within
/// 2 m of the origin.
pub fn random_config(robot: &RobotModel, rng: &mut ChaCha8Rng) -> JointConfig {
    let mut q = robot.random_config(rng);
    q.set("base_x_joint", rng.random_range(-2.0..=2.0));
    q.set("base_y_joint", rng.random_range(-2.0..=2.0));
    q
}

/// Translation distance and rotation angle between two poses.
pub fn pose_gap(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation),
    )
}
