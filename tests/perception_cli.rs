//! `densegrasp eval` and `estimate` end to end on a one-image BOP dataset, with the analytic
//! test networks of perception/tests/make_test_models.py (real ONNX Runtime). Their poses (an
//! eight-corner cube model on flat patches) are ones the measured depth contradicts: the
//! depth fit, on by default, refuses them; `--no-depth-fit` reports them.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::path::{Path, PathBuf};
use std::process::Command;

use densegrasp_core::{CameraIntrinsics, RgbdFrame};
use nalgebra::{Isometry3, Translation3};
use perception::bop::{
    CameraInfo, DatasetWriter, GtInfo, GtInstance, IfExists, ImageRecord, InstanceMasks,
};
use perception::runtime::{PoseEstimator, RuntimeConfig};
use serde_json::Value;

const W: usize = 64;
const H: usize = 48;

fn models(root: &Path) -> PathBuf {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"));
    let python = workspace.join(".venv/bin/python");
    assert!(
        python.is_file(),
        "{} is missing: run scripts/setup-python.sh",
        python.display()
    );
    let status = Command::new(python)
        .arg(workspace.join("perception/tests/make_test_models.py"))
        .arg(root)
        .status()
        .unwrap();
    assert!(status.success());
    root.join("ok")
}

fn densegrasp() -> Command {
    Command::new(env!("CARGO_BIN_EXE_densegrasp"))
}

/// Runs `command`, failing the test with its stderr unless it succeeds.
fn succeeded(command: &mut Command) -> std::process::Output {
    let out = command.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn patch(obj: u32, u: usize, v: usize) -> bool {
    match obj {
        1 => (10..22).contains(&u) && (10..20).contains(&v),
        _ => (40..52).contains(&u) && (20..32).contains(&v),
    }
}

/// Red and green patches on grey; depth in whole 0.1 mm units so the dataset stores it exactly.
fn frame() -> RgbdFrame {
    let cam = CameraIntrinsics {
        width: W as u32,
        height: H as u32,
        fx: 60.0,
        fy: 60.0,
        cx: 31.5,
        cy: 23.5,
    };
    let (mut rgb, mut depth) = (Vec::new(), Vec::new());
    for v in 0..H {
        for u in 0..W {
            let (c, units) = if patch(1, u, v) {
                ([255, 0, 0], 8000 + 10 * u + v)
            } else if patch(2, u, v) {
                ([0, 255, 0], 10000 + 10 * u + v)
            } else {
                ([128, 128, 128], 15000)
            };
            rgb.extend(c);
            depth.push((units as f64 * (0.1 * 1e-3)) as f32);
        }
    }
    RgbdFrame::new(cam, rgb, depth).unwrap()
}

fn mask(obj: u32) -> Vec<bool> {
    (0..W * H).map(|p| patch(obj, p % W, p / W)).collect()
}

#[test]
fn eval_scores_exact_and_missed_poses_and_estimate_writes_its_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let model_dir = models(&dir.path().join("models"));
    let f = frame();
    // Ground truth: object 1 exactly where the pipeline puts it, object 2 15 cm away from it,
    // and a second object 1 hidden behind the first (no visible pixel: not a target).
    let mut est = PoseEstimator::load(&model_dir, RuntimeConfig::default()).unwrap();
    let result = est
        .estimate_with_masks(&f, &[(1, mask(1)), (2, mask(2))])
        .unwrap();
    let pose =
        |k: usize| -> Isometry3<f64> { result.detections[k].result.as_ref().unwrap().pose.pose };
    let gt = [
        GtInstance {
            obj_id: 1,
            pose: pose(0),
        },
        GtInstance {
            obj_id: 2,
            pose: Translation3::new(0.15, 0.0, 0.0) * pose(1),
        },
        GtInstance {
            obj_id: 1,
            pose: Translation3::new(0.0, 0.0, 0.1) * pose(0),
        },
    ];
    let mut masks: Vec<InstanceMasks> = [1, 2]
        .iter()
        .map(|&o| InstanceMasks {
            full: mask(o),
            visible: mask(o),
        })
        .collect();
    masks.push(InstanceMasks {
        full: mask(1),
        visible: vec![false; W * H],
    });
    let infos: Vec<GtInfo> = masks
        .iter()
        .map(|m| GtInfo::from_masks(&m.full, &m.visible, &f.depth, W as u32))
        .collect();
    let data = dir.path().join("data");
    let camera = CameraInfo {
        intrinsics: f.intrinsics,
        depth_scale: 0.1,
    };
    let writer = DatasetWriter::create(&data, &camera, IfExists::Refuse).unwrap();
    let mut scene = writer.scene("test", 0).unwrap();
    let record = ImageRecord {
        frame: &f,
        depth_scale: 0.1,
        camera_from_world: None,
        instances: &gt,
        infos: &infos,
        masks: &masks,
    };
    scene.add_image(0, &record).unwrap();
    scene.finish().unwrap();
    writer.finish().unwrap();

    let json_path = dir.path().join("eval.json");
    let csv_path = dir.path().join("results.csv");
    let eval = |flags: &[&str]| {
        let out = succeeded(
            densegrasp()
                .args(["eval", "--data"])
                .arg(&data)
                .arg("--models")
                .arg(&model_dir)
                .arg("--json")
                .arg(&json_path)
                .arg("--results")
                .arg(&csv_path)
                .args(flags),
        );
        let report = read_json(&json_path);
        let csv = std::fs::read_to_string(&csv_path).unwrap();
        (
            String::from_utf8_lossy(&out.stdout).into_owned(),
            report,
            csv,
        )
    };
    const CSV_HEADER: &str = "scene_id,im_id,obj_id,score,R,t,time\n";

    // By default the depth fit runs and refuses both poses: the fit column misses them and
    // the results file holds none, while the networks' columns still score their poses.
    let (stdout, report, csv) = eval(&[]);
    assert!(stdout.contains("fit AUC"), "{stdout}");
    assert!(
        stdout.contains("Refused after the depth fit: 2 estimated objects"),
        "{stdout}"
    );
    assert_eq!(report["depth_fit_rejected"].as_u64(), Some(2), "{report}");
    let fit = &report["depth_fit"]["all"];
    assert_eq!(
        (fit["count"].as_u64(), fit["missed"].as_u64()),
        (Some(2), Some(2)),
        "{fit}"
    );
    assert_eq!(csv, CSV_HEADER);
    let config: Value = serde_json::from_str(
        &std::fs::read_to_string(json_path.with_extension("json.config.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        config["runtime"]["depth_fit"].as_bool(),
        Some(true),
        "{config}"
    );

    // `--no-depth-fit`: the networks' poses are the output.
    let (stdout, report, csv) = eval(&["--no-depth-fit"]);
    assert!(
        stdout.contains("Table 1") && stdout.contains("Table 3") && stdout.contains("red_cube"),
        "{stdout}"
    );
    assert!(!stdout.contains("fit AUC"), "{stdout}");
    assert!(report.get("depth_fit").is_none() && report.get("depth_fit_rejected").is_none());
    let it = &report["iterative"];
    let red = &it["objects"]["red_cube"];
    assert!(red["adds_auc"].as_f64().unwrap() > 99.99, "{red}");
    assert_eq!(red["adds_lt_2cm"].as_f64(), Some(100.0));
    assert_eq!(red["count"].as_u64(), Some(1));
    let green = &it["objects"]["green_cube"];
    assert_eq!(green["add_auc"].as_f64(), Some(0.0), "{green}");
    assert_eq!(it["all"]["count"].as_u64(), Some(2));
    assert_eq!(
        (
            report["excluded"].as_u64(),
            report["min_visib_fract"].as_f64()
        ),
        (Some(1), Some(0.1))
    );
    assert!((it["all"]["adds_lt_2cm"].as_f64().unwrap() - 50.0).abs() < 1e-9);
    // One instance below 0.1 m scores AUC 100 in the toolbox's formula, so only the count is
    // checked for the per-pixel column.
    assert_eq!(report["per_pixel"]["all"]["count"].as_u64(), Some(2));
    for key in ["segmentation_s", "estimation_s", "refinement_s", "total_s"] {
        assert!(report["timing_s"][key].as_f64().is_some(), "timing_s.{key}");
    }
    assert!(csv.starts_with(&format!("{CSV_HEADER}0,0,1,")), "{csv}");
    // The networks' columns are the same with the fit on: the refused poses count there.
    let (_, with_fit, _) = eval(&["--depth-fit"]);
    for column in ["per_pixel", "iterative"] {
        assert_eq!(with_fit[column], report[column], "{column}");
    }

    // Every annotated instance scored: the hidden one counts as missed.
    let eval_all = |floor: &str| {
        let mut command = densegrasp();
        command
            .args(["eval", "--min-visib-fract", floor, "--data"])
            .arg(&data)
            .arg("--models")
            .arg(&model_dir)
            .arg("--json")
            .arg(&json_path);
        command
    };
    succeeded(&mut eval_all("0"));
    let report = read_json(&json_path);
    let all = &report["iterative"]["all"];
    assert_eq!(
        (
            all["count"].as_u64(),
            all["missed"].as_u64(),
            report["excluded"].as_u64()
        ),
        (Some(3), Some(1), Some(0)),
        "{report}"
    );
    let out = eval_all("1.5").output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("--min-visib-fract"),
        "{stderr}"
    );

    // estimate on the dataset's own files, segmenting with the network.
    let out_dir = dir.path().join("estimate");
    let scene_dir = data.join("test/000000");
    let estimate_command = || {
        let mut command = densegrasp();
        command
            .arg("estimate")
            .arg("--rgb")
            .arg(scene_dir.join("rgb/000000.png"))
            .arg("--depth")
            .arg(scene_dir.join("depth/000000.png"))
            .arg("--camera")
            .arg(data.join("camera.json"))
            .arg("--models")
            .arg(&model_dir)
            .arg("--out")
            .arg(&out_dir);
        command
    };
    let estimate = |flags: &[&str]| -> Value {
        succeeded(estimate_command().arg("--overwrite").args(flags));
        read_json(&out_dir.join("poses.json"))
    };
    // By default (and with the old `--depth-fit`, now the default) both objects are refused,
    // each with the reason, the networks' confidence and the fit's score.
    let refused = estimate(&[]);
    assert_eq!(estimate(&["--depth-fit"])["objects"], refused["objects"]);
    // Another run's files are kept unless the run is told to replace them.
    let refusal = estimate_command().output().unwrap();
    let stderr = String::from_utf8_lossy(&refusal.stderr);
    assert!(
        refusal.status.code() == Some(1) && stderr.contains("--overwrite"),
        "{stderr}"
    );
    assert_eq!(
        read_json(&out_dir.join("poses.json"))["objects"],
        refused["objects"]
    );
    let objects = refused["objects"].as_array().unwrap();
    assert_eq!(objects.len(), 2);
    for object in objects {
        assert_eq!(object["found"].as_bool(), Some(false), "{object}");
        let reason = object["reason"].as_str().unwrap();
        assert!(reason.contains("depth does not confirm"), "{reason}");
        let confidence = object["score"].as_f64().unwrap();
        assert!(confidence > 0.0 && confidence < 1.0, "{object}");
        assert!(
            object["depth_fit_score"].as_f64().unwrap() > 0.007,
            "{object}"
        );
        assert!(object.get("translation").is_none(), "{object}");
    }
    // The overlay draws no refused object: the frame as it was.
    let overlay = image::open(out_dir.join("overlay.png"))
        .unwrap()
        .into_rgb8();
    assert!(overlay
        .enumerate_pixels()
        .all(|(u, _, p)| u >= 32 || p.0 != [0, 255, 0]));

    let poses = estimate(&["--no-depth-fit"]);
    let first = &poses["objects"][0];
    assert_eq!(first["found"].as_bool(), Some(true), "{first}");
    assert!(first["depth_fit_score"].is_null(), "{first}");
    assert_eq!(first["score"], objects[0]["score"], "the same confidence");
    let t: Vec<f64> = first["translation"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(
        (t[0] - pose(0).translation.x).abs() < 1e-5 && (t[2] - pose(0).translation.z).abs() < 1e-5,
        "{t:?}"
    );
    let overlay = image::open(out_dir.join("overlay.png"))
        .unwrap()
        .into_rgb8();
    assert_eq!(overlay.dimensions(), (W as u32, H as u32));
    // The first object's contour colour (green) appears on the left half, where the input
    // image holds only red and grey.
    let drawn = overlay
        .enumerate_pixels()
        .filter(|(u, _, p)| *u < 32 && p.0 == [0, 255, 0])
        .count();
    assert!(drawn > 0);
}
