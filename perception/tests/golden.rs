//! Golden parity (docs/model-contract.md): the Rust pipeline reproduces the trainer's golden
//! file — `choose` exactly, `points` to 1e-6 m, poses within 1e-4 m and 1e-4 rad, labels on ≥ 99.9 %
//! of pixels. Runs on `$DENSEGRASP_GOLDEN_MODEL`, else on the built-in `models/default`.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::path::{Path, PathBuf};

use densegrasp_core::quaternion_from_wxyz;
use densegrasp_core::{CameraIntrinsics, RgbdFrame};
use nalgebra::{Isometry3, Translation3, Vector3};
use perception::raster;
use perception::runtime::{PoseEstimator, RuntimeConfig};
use serde_json::Value;

/// `$DENSEGRASP_GOLDEN_MODEL`, else the built-in model, which ships its golden file.
fn model_with_golden() -> PathBuf {
    std::env::var_os("DENSEGRASP_GOLDEN_MODEL")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/default"))
}

fn pose(entry: &Value) -> Isometry3<f64> {
    let q: Vec<f64> = entry["rotation_wxyz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let t: Vec<f64> = entry["translation"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    Isometry3::from_parts(
        Translation3::from(Vector3::new(t[0], t[1], t[2])),
        quaternion_from_wxyz([q[0], q[1], q[2], q[3]]).unwrap(),
    )
}

fn assert_close(ours: &Isometry3<f64>, theirs: &Isometry3<f64>, what: &str) {
    let dt = (ours.translation.vector - theirs.translation.vector).norm();
    let dr = ours.rotation.angle_to(&theirs.rotation);
    assert!(dt <= 1e-4 && dr <= 1e-4, "{what}: {dt} m, {dr} rad");
}

#[test]
fn rust_pipeline_reproduces_the_golden_file() {
    let dir = model_with_golden();
    assert!(
        dir.join("golden/golden.json").is_file(),
        "{} has no golden/golden.json",
        dir.display()
    );
    let golden_dir = dir.join("golden");
    let golden: Value =
        serde_json::from_str(&std::fs::read_to_string(golden_dir.join("golden.json")).unwrap())
            .unwrap();
    let cam: CameraIntrinsics = serde_json::from_value(golden["camera"].clone()).unwrap();
    let rgb = raster::read_rgb(&golden_dir.join("rgb.png")).unwrap();
    let depth = raster::read_u16(&golden_dir.join("depth.png")).unwrap();
    let frame = RgbdFrame::new(
        cam,
        raster::rgb_bytes(&rgb.pixels),
        raster::depth_metres(&depth.pixels, 1e-3),
    )
    .unwrap();
    let mut estimator = PoseEstimator::load(&dir, RuntimeConfig::default()).unwrap();

    let masks: Vec<(u32, Vec<bool>)> = golden["objects"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| {
            let mask = raster::read_u8(&golden_dir.join(o["mask"].as_str().unwrap())).unwrap();
            (
                o["obj_id"].as_u64().unwrap() as u32,
                mask.pixels.iter().map(|&p| p > 0).collect(),
            )
        })
        .collect();
    let result = estimator.estimate_with_masks(&frame, &masks).unwrap();
    let mut compared = 0;
    for (entry, det) in golden["objects"]
        .as_array()
        .unwrap()
        .iter()
        .zip(&result.detections)
    {
        let Some(choose) = entry.get("choose") else {
            assert!(
                det.result.is_err(),
                "obj {}: the trainer found nothing, we did",
                det.obj_id
            );
            continue;
        };
        let found = det.result.as_ref().unwrap();
        let choose: Vec<i64> = choose
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_i64().unwrap())
            .collect();
        assert_eq!(found.input.choose, choose, "obj {}: choose", det.obj_id);
        let points: Vec<[f32; 3]> = entry["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                let p = p.as_array().unwrap();
                std::array::from_fn(|k| p[k].as_f64().unwrap() as f32)
            })
            .collect();
        // RgbdFrame holds depth as f32 while the trainer back-projects f64 depth: the points
        // agree to the last f32 bit or two, well below a micrometre.
        assert_eq!(found.input.points.len(), points.len());
        for (k, (a, b)) in found.input.points.iter().zip(&points).enumerate() {
            let d = (0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0f32, f32::max);
            assert!(d <= 1e-6, "obj {}: point {k} differs by {d} m", det.obj_id);
        }
        assert_close(
            &found.per_pixel,
            &pose(&entry["per_pixel"]),
            &format!("obj {} per-pixel", det.obj_id),
        );
        let confidence = entry["per_pixel"]["confidence"].as_f64().unwrap();
        assert!(
            (found.pose.score - confidence).abs() < 1e-4,
            "obj {}: confidence",
            det.obj_id
        );
        let iterations = entry["iterations"].as_array().unwrap();
        assert_eq!(found.iterations.len(), iterations.len());
        for (k, (ours, theirs)) in found.iterations.iter().zip(iterations).enumerate() {
            assert_close(
                ours,
                &pose(theirs),
                &format!("obj {} iteration {k}", det.obj_id),
            );
        }
        compared += 1;
    }
    assert!(compared > 0, "golden file holds no estimated object");

    if let Some(labels_png) = golden["segmentation"]["labels_png"].as_str() {
        let theirs = raster::read_u8(&golden_dir.join(labels_png))
            .unwrap()
            .pixels;
        let ours = estimator.segment(&frame).unwrap();
        let same = ours.iter().zip(&theirs).filter(|(a, b)| a == b).count();
        assert!(
            same as f64 >= 0.999 * theirs.len() as f64,
            "labels agree on {same} of {} pixels",
            theirs.len()
        );
    }
}
