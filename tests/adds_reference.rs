//! ADD-S against an independent implementation of the YCB-Video toolbox's formula
//! (`training/tests/reference_adi.py`: NumPy alone, brute force over all point pairs), on
//! hand-made poses and on the real YCB-Video frames' ground truth with perturbed estimates.
//! Rust must agree with it within 1e-9 m.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::path::Path;
use std::process::Command;

use densegrasp_core::rotation_row_major;
use densegrasp_core::testing::shared_asset;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use perception::bop::BopDataset;
use perception::metrics::ModelPoints;
use serde_json::{json, Value};

const TOLERANCE_M: f64 = 1e-9;

fn workspace() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Deterministic estimate errors: a turn in the model frame and a shift in the camera frame.
fn perturbations() -> Vec<(UnitQuaternion<f64>, Vector3<f64>)> {
    (1..=5)
        .map(|k| {
            let k = k as f64;
            let axis = Vector3::new(1.0, 2.0 * k, -3.0).normalize();
            (
                UnitQuaternion::from_scaled_axis(axis * 0.07 * k),
                Vector3::new(0.003, -0.002, 0.004) * k,
            )
        })
        .collect()
}

/// (estimate, truth) pairs around `truth`.
fn cases(truth: &Isometry3<f64>) -> Vec<(Isometry3<f64>, Isometry3<f64>)> {
    perturbations()
        .into_iter()
        .map(|(turn, shift)| {
            let estimate = Translation3::from(shift)
                * truth
                * Isometry3::from_parts(Translation3::identity(), turn);
            (estimate, *truth)
        })
        .collect()
}

/// The reference's ADD-S of each (estimate, truth) pair, computed by the venv's Python.
fn reference(points: &[Point3<f64>], pairs: &[(Isometry3<f64>, Isometry3<f64>)]) -> Vec<f64> {
    let python = workspace().join(".venv/bin/python");
    assert!(
        python.is_file(),
        "{} is missing: run scripts/setup-python.sh",
        python.display()
    );
    let pose = |p: &Isometry3<f64>| {
        (
            rotation_row_major(p).to_vec(),
            p.translation.vector.iter().copied().collect::<Vec<_>>(),
        )
    };
    let spec = json!({
        "points": points.iter().map(|p| [p.x, p.y, p.z]).collect::<Vec<_>>(),
        "cases": pairs.iter().map(|(e, t)| {
            let ((re, te), (rt, tt)) = (pose(e), pose(t));
            json!({"R_est": re, "t_est": te, "R_gt": rt, "t_gt": tt})
        }).collect::<Vec<_>>(),
    });
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("cases.json");
    std::fs::write(&input, spec.to_string()).unwrap();
    let out = Command::new(&python)
        .arg(workspace().join("training/tests/reference_adi.py"))
        .arg(&input)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "reference_adi.py: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let values: Value = serde_json::from_slice(&out.stdout).unwrap();
    values
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

fn assert_agrees(name: &str, points: Vec<Point3<f64>>, truths: &[Isometry3<f64>]) -> usize {
    let pairs: Vec<_> = truths.iter().flat_map(cases).collect();
    let expected = reference(&points, &pairs);
    let model = ModelPoints::new(name, points).unwrap();
    for ((estimate, truth), want) in pairs.iter().zip(&expected) {
        let got = model.adds(estimate, truth);
        assert!(
            (got - want).abs() < TOLERANCE_M,
            "{name}: Rust {got} against the reference {want}"
        );
        assert!(*want > 1e-4, "{name}: the perturbations must move the pose");
    }
    pairs.len()
}

#[test]
fn hand_made_poses_agree_with_the_toolbox_formula() {
    // A lopsided cloud (dense cluster and a sparse tail) so the two directions of the
    // nearest-point match differ.
    let points: Vec<Point3<f64>> = (0..600)
        .map(|i| {
            let t = i as f64;
            let r = if i % 5 == 0 { 0.09 } else { 0.02 };
            Point3::new(
                r * (0.37 * t).cos(),
                r * (0.73 * t).sin(),
                0.1 * ((0.11 * t).sin()),
            )
        })
        .collect();
    let truths = [
        Isometry3::new(Vector3::new(0.05, -0.02, 0.8), Vector3::new(0.3, -1.0, 0.2)),
        Isometry3::new(Vector3::new(-0.1, 0.1, 1.2), Vector3::new(2.0, 0.1, -0.7)),
    ];
    assert_eq!(assert_agrees("cloud", points, &truths), 10);
}

#[test]
fn real_frames_with_perturbed_poses_agree_with_the_toolbox_formula() {
    let (Some(real), Some(ycbv)) = (shared_asset("ycbv_real"), shared_asset("ycbv")) else {
        return;
    };
    let classes = std::fs::read_to_string(ycbv.join("classes.txt")).unwrap();
    let classes: Vec<&str> = classes.split_whitespace().collect();
    let dataset = BopDataset::open(&real).unwrap();
    let mut checked = 0;
    for &scene_id in dataset.scene_ids("test").unwrap() {
        let scene = dataset.scene("test", scene_id).unwrap();
        for instances in scene.gt.values() {
            for gt in instances {
                let name = classes[gt.obj_id as usize - 1];
                let text =
                    std::fs::read_to_string(ycbv.join("models").join(name).join("points.xyz"))
                        .unwrap();
                let points = text
                    .lines()
                    .map(|line| {
                        let v: Vec<f64> = line
                            .split_whitespace()
                            .map(|x| x.parse().unwrap())
                            .collect();
                        Point3::new(v[0], v[1], v[2])
                    })
                    .collect();
                checked += assert_agrees(name, points, &[gt.pose]);
            }
        }
    }
    assert_eq!(
        checked, 25,
        "five instances in the two frames, five estimates each"
    );
}
