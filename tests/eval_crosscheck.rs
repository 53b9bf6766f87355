//! The evaluators cross-checked: the Rust `densegrasp eval --score` and the trainer's
//! `densegrasp-train eval --results` score the same BOP results CSV to the same figures
//! (1e-6), on a small simulator dataset of the built-in objects and the shipped model's points.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::path::{Path, PathBuf};
use std::process::Command;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use perception::bop::BopDataset;
use perception::metrics::{write_bop_results, BopResult};
use perception::runtime::Manifest;
use serde_json::Value;

/// The larger split of a ten-scene dataset: ~100 instances.
const SPLIT: &str = "train";

fn workspace() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn run(command: &mut Command) -> String {
    let out = command.output().unwrap();
    assert!(
        out.status.success(),
        "{command:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The ground truth of the split with deterministic errors from 0 to ~12 cm and 0–40°,
/// every seventh instance missed, and decoys that the matching must rank below the real one.
fn results_for(dataset: &BopDataset) -> Vec<BopResult> {
    let mut rows = Vec::new();
    let mut k = 0usize;
    for &scene_id in dataset.scene_ids(SPLIT).unwrap() {
        let scene = dataset.scene(SPLIT, scene_id).unwrap();
        for (&im_id, instances) in &scene.gt {
            for g in instances {
                k += 1;
                if k.is_multiple_of(7) {
                    continue;
                }
                let s = k as f64;
                let axis = Vector3::new(s.sin(), (1.7 * s).cos(), 0.5).normalize();
                let error = Isometry3::from_parts(
                    Translation3::from(axis * 0.004 * (k % 30) as f64),
                    UnitQuaternion::from_scaled_axis(
                        axis.cross(&Vector3::z()) * 0.05 * (k % 14) as f64,
                    ),
                );
                let row = |score: f64, pose: Isometry3<f64>| BopResult {
                    scene_id,
                    im_id,
                    obj_id: g.obj_id,
                    score,
                    pose,
                    time_s: 0.1,
                };
                rows.push(row(0.5 + 0.01 * (k % 11) as f64, g.pose * error));
                if k.is_multiple_of(5) {
                    // A worse, lower-scored duplicate: it must not displace the estimate.
                    rows.push(row(0.1, Translation3::new(0.2, 0.0, 0.0) * g.pose));
                }
            }
        }
    }
    rows
}

#[test]
fn rust_and_trainer_eval_agree_on_the_same_poses() {
    let venv_eval = workspace().join(".venv/bin/densegrasp-train");
    assert!(
        venv_eval.is_file(),
        "{} is missing: run scripts/setup-python.sh",
        venv_eval.display()
    );
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    run(Command::new(env!("CARGO_BIN_EXE_densegrasp"))
        .current_dir(workspace())
        .args([
            "synth",
            "--config",
            "configs/synth.yaml",
            "--scenes",
            "10",
            "--out",
        ])
        .arg(&data));
    let dataset = BopDataset::open(&data).unwrap();
    let rows = results_for(&dataset);
    assert!(rows.len() > 20, "{} estimates", rows.len());
    let csv = dir.path().join("results.csv");
    write_bop_results(&csv, &rows).unwrap();

    let models: PathBuf = workspace().join("models/default");
    let rust_json = dir.path().join("rust.json");
    run(Command::new(env!("CARGO_BIN_EXE_densegrasp"))
        .args(["eval", "--split", SPLIT, "--data"])
        .arg(&data)
        .arg("--models")
        .arg(&models)
        .arg("--score")
        .arg(&csv)
        .arg("--json")
        .arg(&rust_json));
    let python_json = dir.path().join("python.json");
    run(Command::new(&venv_eval)
        .args(["eval", "--split", SPLIT, "--data"])
        .arg(&data)
        .arg("--results")
        .arg(&csv)
        .arg("--output")
        .arg(&python_json));
    let read =
        |p: &Path| -> Value { serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap() };
    let (rust_report, python_report) = (read(&rust_json), read(&python_json));
    // The same instances under the visibility floor are left out by both.
    assert_eq!(rust_report["excluded"], python_report["excluded"]);
    let (rust, python) = (
        rust_report["estimates"].clone(),
        python_report["estimates"].clone(),
    );

    let manifest = Manifest::load(&models.join("manifest.yaml")).unwrap();
    let mut groups = vec![(
        rust["all"].clone(),
        python["pooled"].clone(),
        "pooled".to_string(),
    )];
    for o in &manifest.objects {
        let r = rust["objects"][&o.name].clone();
        if r.is_null() {
            continue;
        }
        groups.push((
            r,
            python[format!("obj_{:06}", o.id)].clone(),
            o.name.clone(),
        ));
    }
    assert!(groups.len() > 3, "too few objects in the split");
    let pairs = [
        ("count", "instances"),
        ("adds_auc", "adds_auc"),
        ("adds_lt_2cm", "adds_below_2cm"),
        ("add_auc", "add_auc"),
        ("add_s_auc", "addx_auc"),
        ("add_s_lt_0_1d", "addx_below_0.1d"),
    ];
    for (r, p, name) in &groups {
        for (rk, pk) in pairs {
            let (a, b) = (r[rk].as_f64(), p[pk].as_f64());
            let (Some(a), Some(b)) = (a, b) else {
                panic!("{name}: {rk} = {:?}, {pk} = {:?}", r[rk], p[pk]);
            };
            assert!(
                (a - b).abs() <= 1e-6,
                "{name}: Rust {rk} {a} vs trainer {pk} {b}"
            );
        }
    }
    // The errors span the curve: neither all perfect nor all missed.
    let auc = rust["all"]["adds_auc"].as_f64().unwrap();
    assert!(auc > 20.0 && auc < 95.0, "pooled ADD-S AUC {auc}");
    assert!(rust["all"]["missed"].as_u64().unwrap() > 0);
}
