//! The depth fit on the real YCB-Video sample frame (the shared assets): from each annotated
//! object's true pose turned by 25° and moved by 1.5 cm, the fit to the frame's measured depth
//! inside the object's label comes back to the annotation.

use densegrasp_core::testing::shared_asset;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use perception::metrics::ModelPoints;
use perception::runtime::DepthFitConfig;
use perception::runtime::{fit_to_depth, FitModel};
use perception::ycbv::{points_path, read_classes, read_frame, read_xyz};

#[test]
fn perturbed_true_poses_come_back_to_the_annotation() {
    let Some(root) = shared_asset("ycbv") else {
        return;
    };
    let root = root.as_path();
    let sample = read_frame(&root.join("frames/sample"), "000002").unwrap();
    let classes = read_classes(&root.join("classes.txt")).unwrap();
    let frame = &sample.frame;
    let width = frame.width() as usize;
    let config = DepthFitConfig::default();
    for (k, gt) in sample.poses.iter().enumerate() {
        let name = &classes[gt.obj_id as usize - 1];
        let points = ModelPoints::new(name, read_xyz(&points_path(root, name)).unwrap()).unwrap();
        let observed: Vec<Point3<f64>> = (0..frame.depth.len())
            .filter(|&p| u32::from(sample.labels[p]) == gt.obj_id && frame.depth[p] > 0.0)
            .map(|p| {
                let (u, v) = ((p % width) as f64, (p / width) as f64);
                frame
                    .intrinsics
                    .back_project(u, v, f64::from(frame.depth[p]))
            })
            .collect();
        let step = observed.len().div_ceil(500).max(1);
        let observed: Vec<Point3<f64>> = observed.into_iter().step_by(step).collect();
        // A different axis per object, 25° about it, and 1.5 cm off along another.
        let axis = Vector3::new(1.0, k as f64 - 2.0, 0.5 + k as f64).normalize();
        let off = Isometry3::from_parts(
            Translation3::from(Vector3::new(0.5, 1.0, -(k as f64)).normalize() * 0.015),
            UnitQuaternion::from_scaled_axis(axis * 25f64.to_radians()),
        );
        let start = gt.pose * off;
        let model = FitModel::new(points.clone());
        let fit = fit_to_depth(&model, &observed, frame, &start, &config);
        let (before, after) = (
            points.adds(&start, &gt.pose),
            points.adds(&fit.pose, &gt.pose),
        );
        eprintln!(
            "{name}: {} points, ADD-S {:.1} mm -> {:.1} mm, ADD {:.1} mm, score {:.4}",
            observed.len(),
            before * 1e3,
            after * 1e3,
            points.add(&fit.pose, &gt.pose) * 1e3,
            fit.score
        );
        assert!(after < 0.01, "{name}: ADD-S {after} after the fit");
        assert!(after < before, "{name}");
        // The pitcher has no geometric symmetry: its rotation must come back too (the sugar
        // box's half turn about its long axis fits the depth alike, the cans' turns too).
        if name == "019_pitcher_base" {
            assert!(points.add(&fit.pose, &gt.pose) < 0.01, "{name}");
        }
    }
}
