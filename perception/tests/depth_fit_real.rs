//! The depth fit on real data: on the real YCB-Video sample frame (the shared assets), from
//! each annotated object's true pose turned by 25° and moved by 1.5 cm, the fit to the frame's
//! measured depth inside the object's label comes back to the annotation; on the built-in
//! model's rendered golden frame, through ONNX Runtime, the default settings keep the true
//! detections and refuse masks moved off their objects onto the background or another object,
//! and every pose carries a covariance that grows when most of the object is hidden.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::path::Path;

use densegrasp_core::testing::shared_asset;
use densegrasp_core::{CameraIntrinsics, PoseUncertainty, RgbdFrame};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use perception::metrics::ModelPoints;
use perception::raster;
use perception::runtime::{fit_to_depth, FitModel};
use perception::runtime::{DepthFitConfig, NotFound, PoseEstimator, RuntimeConfig};
use perception::ycbv::{points_path, read_classes, read_frame, read_xyz};
use serde_json::Value;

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

/// The golden frame of `models/default` (a render of the five grasp objects on the table, its
/// depth in mm) and its objects' true visible masks, by object id.
fn golden_frame(golden: &Path) -> (RgbdFrame, Vec<(u32, Vec<bool>)>) {
    let meta: Value =
        serde_json::from_str(&std::fs::read_to_string(golden.join("golden.json")).unwrap())
            .unwrap();
    let camera: CameraIntrinsics = serde_json::from_value(meta["camera"].clone()).unwrap();
    let rgb = raster::read_rgb(&golden.join("rgb.png")).unwrap();
    let depth = raster::read_u16(&golden.join("depth.png")).unwrap();
    let frame = RgbdFrame::new(
        camera,
        raster::rgb_bytes(&rgb.pixels),
        raster::depth_metres(&depth.pixels, 1e-3),
    )
    .unwrap();
    let masks = meta["objects"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| {
            let mask = raster::read_u8(&golden.join(o["mask"].as_str().unwrap())).unwrap();
            let id = o["obj_id"].as_u64().unwrap() as u32;
            (id, mask.pixels.iter().map(|&p| p > 0).collect())
        })
        .collect();
    (frame, masks)
}

/// `mask` moved by (du, dv) pixels; what leaves the frame is dropped.
fn shifted(mask: &[bool], width: usize, du: i64, dv: i64) -> Vec<bool> {
    let height = mask.len() / width;
    let mut out = vec![false; mask.len()];
    for (p, _) in mask.iter().enumerate().filter(|(_, m)| **m) {
        let (u, v) = ((p % width) as i64 + du, (p / width) as i64 + dv);
        if (0..width as i64).contains(&u) && (0..height as i64).contains(&v) {
            out[v as usize * width + u as usize] = true;
        }
    }
    out
}

#[test]
fn by_default_the_fit_keeps_true_detections_and_refuses_masks_moved_off_them() {
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/default");
    let (frame, masks) = golden_frame(&models.join("golden"));
    let width = frame.width() as usize;
    let load = |depth_fit: DepthFitConfig| {
        let config = RuntimeConfig {
            depth_fit: Some(depth_fit),
            ..RuntimeConfig::default()
        };
        PoseEstimator::load(&models, config).unwrap()
    };
    let mut estimator = load(DepthFitConfig::default());

    // The true masks: every object found, its fit well inside the limit.
    let truth = estimator.estimate_with_masks(&frame, &masks).unwrap();
    for d in &truth.detections {
        eprintln!(
            "{} on its own mask: {:?}, confidence {:?}",
            d.name,
            d.depth_fit_score(),
            d.confidence()
        );
        let found = d
            .result
            .as_ref()
            .unwrap_or_else(|e| panic!("{}: {e}", d.name));
        assert!(d.rejected.is_none());
        assert!(found.depth_fit_score.unwrap() <= 0.007, "{}", d.name);
    }

    // Masks moved off their objects: the mustard's and the banana's onto the floor behind the
    // table (measured 2.5–2.7 m away), the bleach's over the mustard bottle and the table
    // beside it. The networks still give a pose, the depth contradicts it (each scores about
    // 10 mm), and the default settings refuse it. (Not every false mask is refused: a
    // silhouette moved onto the bare table top can fit the table plane within 7 mm;
    // docs/depth-fit.md, Limits.)
    let moves: [(u32, i64, i64); 3] = [(2, 0, -90), (4, -150, -120), (5, -150, -120)];
    let moved: Vec<(u32, Vec<bool>)> = moves
        .iter()
        .map(|&(id, du, dv)| {
            let (_, mask) = masks.iter().find(|(i, _)| *i == id).unwrap();
            (id, shifted(mask, width, du, dv))
        })
        .collect();
    let refused = estimator.estimate_with_masks(&frame, &moved).unwrap();
    for d in &refused.detections {
        eprintln!(
            "{} moved off its object: {:?}, confidence {:?}",
            d.name,
            d.depth_fit_score(),
            d.confidence()
        );
        let reason = d
            .result
            .as_ref()
            .err()
            .unwrap_or_else(|| panic!("{} found", d.name));
        let NotFound::RejectedByDepthFit { score, limit } = reason else {
            panic!("{}: {reason}", d.name);
        };
        assert_eq!(*limit, 0.007);
        assert!(*score > *limit);
        // What was refused stays visible: the networks' confidence and the fit's score.
        let rejected = d.rejected.as_ref().unwrap();
        assert_eq!(rejected.depth_fit_score, Some(*score));
        assert_eq!(d.depth_fit_score(), Some(*score));
        assert!(d.confidence().is_some_and(|c| c > 0.0 && c <= 1.0));
    }

    // With the rejection switched off the same poses are found: the limit is what refused them.
    let mut lenient = load(DepthFitConfig {
        reject_above: None,
        ..DepthFitConfig::default()
    });
    let kept = lenient.estimate_with_masks(&frame, &moved).unwrap();
    for (a, b) in refused.detections.iter().zip(&kept.detections) {
        let kept = b.result.as_ref().unwrap();
        assert_eq!(Some(kept), a.rejected.as_ref(), "{}", a.name);
    }
}

/// The σ along the least certain rotation direction, radians, and the translation block's
/// trace, m².
fn spread(u: &PoseUncertainty) -> (f64, f64) {
    (
        u.rotation().symmetric_eigenvalues().max().sqrt(),
        u.translation().trace(),
    )
}

#[test]
fn each_found_pose_carries_a_covariance_that_grows_when_the_object_is_hidden() {
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/default");
    let (frame, masks) = golden_frame(&models.join("golden"));
    let width = frame.width() as usize;
    let config = RuntimeConfig {
        depth_fit: Some(DepthFitConfig::default()),
        ..RuntimeConfig::default()
    };
    let mut estimator = PoseEstimator::load(&models, config).unwrap();

    // Segmented by the network: every found object's covariance is finite, symmetric, PSD.
    let segmented = estimator.estimate(&frame).unwrap();
    assert!(segmented.detections.iter().any(|d| d.result.is_ok()));
    for d in &segmented.detections {
        if let Ok(found) = &d.result {
            found.uncertainty.validate().unwrap();
        }
    }

    // The same objects with all but the left quarter of each mask hidden (an occluder in
    // front of the rest): the pose, found or refused, is less certain than when fully seen.
    let hidden: Vec<(u32, Vec<bool>)> = masks
        .iter()
        .map(|(id, mask)| {
            let columns: Vec<usize> = (0..mask.len())
                .filter(|&p| mask[p])
                .map(|p| p % width)
                .collect();
            let (lo, hi) = (columns.iter().min().unwrap(), columns.iter().max().unwrap());
            let cut = lo + (hi - lo) / 4;
            let kept = (0..mask.len())
                .map(|p| mask[p] && p % width <= cut)
                .collect();
            (*id, kept)
        })
        .collect();
    let seen = estimator.estimate_with_masks(&frame, &masks).unwrap();
    let partly = estimator.estimate_with_masks(&frame, &hidden).unwrap();
    for (d, part) in seen.detections.iter().zip(&partly.detections) {
        let full = d.estimated().unwrap().uncertainty;
        let Some(part) = part.estimated().map(|f| f.uncertainty) else {
            continue; // too little left to estimate: not found at all, which is also honest
        };
        full.validate().unwrap();
        part.validate().unwrap();
        let (a, b) = (spread(&full), spread(&part));
        eprintln!(
            "{}: seen σrot {:.1}°, tr {:.2e} m²; a quarter seen σrot {:.1}°, tr {:.2e} m²",
            d.name,
            a.0.to_degrees(),
            a.1,
            b.0.to_degrees(),
            b.1
        );
        assert!(b.0 > a.0 || b.1 > a.1, "{a:?} vs {b:?}");
    }
}
