//! The runtime against the real ONNX Runtime with tiny analytic networks that
//! `make_test_models.py` writes (see its docstring for what each network computes).
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use densegrasp_core::{CameraIntrinsics, RgbdFrame};
use nalgebra::{Point3, UnitQuaternion, Vector3};
use perception::runtime::{DepthFitConfig, NotFound, PoseEstimator, RuntimeConfig};

const WORKSPACE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn python() -> PathBuf {
    let venv = Path::new(WORKSPACE).join(".venv/bin/python");
    assert!(
        venv.is_file(),
        "{} is missing: run scripts/setup-python.sh",
        venv.display()
    );
    venv
}

/// Builds the model folders of every variant once per test process.
fn model_dir(variant: &str) -> PathBuf {
    static ROOT: OnceLock<tempfile::TempDir> = OnceLock::new();
    let root = ROOT.get_or_init(|| {
        let root = tempfile::tempdir().unwrap();
        let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/make_test_models.py");
        let status = Command::new(python())
            .arg(&script)
            .arg(root.path())
            .status()
            .unwrap();
        assert!(status.success(), "make_test_models.py failed");
        root
    });
    root.path().join(variant)
}

fn estimator() -> PoseEstimator {
    PoseEstimator::load(&model_dir("ok"), RuntimeConfig::default()).unwrap()
}

const W: usize = 64;
const H: usize = 48;

fn camera() -> CameraIntrinsics {
    CameraIntrinsics {
        width: W as u32,
        height: H as u32,
        fx: 60.0,
        fy: 60.0,
        cx: 31.5,
        cy: 23.5,
    }
}

fn red(u: usize, v: usize) -> bool {
    (10..22).contains(&u) && (10..20).contains(&v)
}

fn green(u: usize, v: usize) -> bool {
    (40..52).contains(&u) && (20..32).contains(&v)
}

/// Grey background at 1.5 m, a red patch near 0.8 m and a green one near 1.0 m; depth rises
/// with u and v so every pixel's depth is distinct.
fn frame() -> RgbdFrame {
    let mut rgb = Vec::with_capacity(3 * W * H);
    let mut depth = Vec::with_capacity(W * H);
    for v in 0..H {
        for u in 0..W {
            let ramp = 0.001 * u as f32 + 0.0001 * v as f32;
            let (c, d) = if red(u, v) {
                ([255, 0, 0], 0.8 + ramp)
            } else if green(u, v) {
                ([0, 255, 0], 1.0 + ramp)
            } else {
                ([128, 128, 128], 1.5)
            };
            rgb.extend(c);
            depth.push(d);
        }
    }
    RgbdFrame::new(camera(), rgb, depth).unwrap()
}

/// The contract's sampling, restated: pixels in row-major order, index floor(k·n/N).
fn sampled_points(
    frame: &RgbdFrame,
    inside: fn(usize, usize) -> bool,
    count: usize,
) -> Vec<Point3<f64>> {
    let pixels: Vec<(usize, usize)> = (0..H)
        .flat_map(|v| (0..W).map(move |u| (u, v)))
        .filter(|&(u, v)| inside(u, v))
        .collect();
    (0..count)
        .map(|k| {
            let (u, v) = pixels[k * pixels.len() / count];
            let z = f64::from(frame.depth_at(u as u32, v as u32));
            frame.intrinsics.back_project(u as f64, v as f64, z)
        })
        .collect()
}

#[test]
fn pipeline_gives_the_analytic_poses_of_both_objects() {
    let mut est = estimator();
    assert_eq!(est.refine_iterations(), 2);
    let f = frame();
    let labels = est.segment(&f).unwrap();
    for v in 0..H {
        for u in 0..W {
            let expected = if red(u, v) {
                1
            } else if green(u, v) {
                2
            } else {
                0
            };
            assert_eq!(labels[v * W + u], expected, "label at ({u}, {v})");
        }
    }
    let result = est.estimate(&f).unwrap();
    assert_eq!(result.detections.len(), 2);
    let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
    let rx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    for (det, inside, name) in [
        (
            &result.detections[0],
            red as fn(usize, usize) -> bool,
            "red_cube",
        ),
        (&result.detections[1], green, "green_cube"),
    ] {
        assert_eq!(det.name, name);
        let found = det.result.as_ref().unwrap();
        let points = sampled_points(&f, inside, 16);
        // Confidence = sigmoid(z): the per-pixel pose sits at the deepest sampled point.
        let deepest = points
            .iter()
            .copied()
            .fold(points[0], |a, p| if p.z > a.z { p } else { a });
        assert!((found.per_pixel.translation.vector - deepest.coords).norm() < 1e-6);
        assert!(found.per_pixel.rotation.angle_to(&rz) < 1e-6);
        assert!((found.pose.score - 1.0 / (1.0 + (-deepest.z).exp())).abs() < 1e-6);
        // Each refiner step returns the mean object-frame point as Δt: t becomes the centroid.
        let centroid =
            points.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / points.len() as f64;
        assert_eq!(found.iterations.len(), 2);
        assert!((found.pose.pose.translation.vector - centroid).norm() < 1e-5);
        // R ← R·ΔR twice, ΔR = 90° about x.
        assert!(found.pose.pose.rotation.angle_to(&(rz * rx * rx)) < 1e-5);
        assert!(found.iterations[0].rotation.angle_to(&(rz * rx)) < 1e-5);
        assert_eq!(det.mask_pixels, if name == "red_cube" { 120 } else { 144 });
    }
    let t = result.timings;
    assert!(t.segmentation_s > 0.0 && t.estimation_s > 0.0 && t.refinement_s > 0.0);
    assert!(t.total_s >= t.segmentation_s + t.estimation_s + t.refinement_s - 1e-9);
}

#[test]
fn refinement_iterations_can_be_overridden() {
    let config = RuntimeConfig {
        refine_iterations: Some(0),
        ..RuntimeConfig::default()
    };
    let mut est = PoseEstimator::load(&model_dir("ok"), config).unwrap();
    let result = est.estimate(&frame()).unwrap();
    let found = result.detections[0].result.as_ref().unwrap();
    assert!(found.iterations.is_empty());
    assert_eq!(found.pose.pose, found.per_pixel);
}

#[test]
fn given_masks_empty_masks_and_missing_depth_give_reasons() {
    let mut est = estimator();
    let mut f = frame();
    let red_mask: Vec<bool> = (0..W * H).map(|p| red(p % W, p / W)).collect();
    let result = est
        .estimate_with_masks(&f, &[(1, red_mask.clone()), (2, vec![false; W * H])])
        .unwrap();
    assert!(result.detections[0].result.is_ok());
    assert_eq!(
        result.detections[1].result.as_ref().unwrap_err(),
        &NotFound::EmptyMask
    );
    // The networks did not run on it: no confidence, no fit score, nothing refused.
    let empty = &result.detections[1];
    assert_eq!((empty.confidence(), empty.depth_fit_score()), (None, None));
    assert!(empty.rejected.is_none() && empty.estimated().is_none());
    assert!(result.detections[0].confidence().is_some());
    for (p, d) in f.depth.iter_mut().enumerate() {
        if red_mask[p] {
            *d = 0.0;
        }
    }
    let result = est.estimate_with_masks(&f, &[(1, red_mask)]).unwrap();
    let reason = result.detections[0].result.as_ref().unwrap_err();
    assert_eq!(reason, &NotFound::NoValidDepth);
    assert_eq!(reason.to_string(), "no valid depth inside the mask");
    // A mask of the wrong size or an unknown object is a typed error, not a panic.
    let err = est
        .estimate_with_masks(&f, &[(1, vec![true; 10])])
        .unwrap_err()
        .to_string();
    assert!(err.contains("masks[obj 1]"), "{err}");
    assert!(est
        .estimate_with_masks(&f, &[(7, vec![true; W * H])])
        .is_err());
    // Intrinsics that disagree with the image size are rejected before inference.
    let mut bad = frame();
    bad.intrinsics.width = 32;
    assert!(est
        .estimate(&bad)
        .unwrap_err()
        .to_string()
        .contains("frame.rgb"));
}

#[test]
fn small_segments_are_not_found_with_the_reason() {
    let config = RuntimeConfig {
        min_mask_pixels: 130,
        ..RuntimeConfig::default()
    };
    let mut est = PoseEstimator::load(&model_dir("ok"), config).unwrap();
    let result = est.estimate(&frame()).unwrap();
    let reason = result.detections[0].result.as_ref().unwrap_err();
    assert_eq!(
        reason,
        &NotFound::SegmentTooSmall {
            pixels: 120,
            min_pixels: 130
        }
    );
    let text = reason.to_string();
    assert!(
        text.contains("120 px") && text.contains("min_mask_pixels 130"),
        "{text}"
    );
    assert!(result.detections[1].result.is_ok());
}

#[test]
fn models_that_break_the_contract_are_refused_at_load() {
    let cases = [
        ("wrong_points", "input.points"),
        ("wrong_dtype", "input.choose"),
        ("wrong_name", "output.confidence"),
    ];
    for (variant, field) in cases {
        let err = PoseEstimator::load(&model_dir(variant), RuntimeConfig::default())
            .err()
            .unwrap()
            .to_string();
        assert!(
            err.contains("estimator.onnx") && err.contains(field),
            "{variant}: {err}"
        );
    }
    let dir = tempfile::tempdir().unwrap();
    let err = PoseEstimator::load(dir.path(), RuntimeConfig::default())
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("manifest.yaml"), "{err}");
}

#[test]
fn the_depth_fit_keeps_the_network_stages_and_scores_every_pose() {
    let plain = estimator().estimate(&frame()).unwrap();
    // The rejection switched off: every fit stands, whatever it scores.
    let config = RuntimeConfig {
        depth_fit: Some(DepthFitConfig {
            reject_above: None,
            ..DepthFitConfig::default()
        }),
        ..RuntimeConfig::default()
    };
    let mut est = PoseEstimator::load(&model_dir("ok"), config).unwrap();
    let fitted = est.estimate(&frame()).unwrap();
    assert!(fitted.timings.depth_fit_s > 0.0);
    for (a, b) in plain.detections.iter().zip(&fitted.detections) {
        assert!(a.rejected.is_none() && b.rejected.is_none());
        assert_eq!(
            b.depth_fit_score(),
            b.result.as_ref().unwrap().depth_fit_score
        );
        let (a, b) = (a.result.as_ref().unwrap(), b.result.as_ref().unwrap());
        assert_eq!(a.depth_fit_score, None);
        assert!(b.depth_fit_score.is_some_and(|s| s.is_finite() && s >= 0.0));
        assert_eq!(a.network_pose(), b.network_pose());
        assert_eq!(a.pose.pose, a.network_pose());
    }
}

#[test]
fn a_fit_worse_than_the_limit_is_not_found_and_bad_settings_are_refused() {
    let config = |fit: DepthFitConfig| RuntimeConfig {
        depth_fit: Some(fit),
        ..RuntimeConfig::default()
    };
    let strict = DepthFitConfig {
        reject_above: Some(1e-9),
        ..DepthFitConfig::default()
    };
    let plain = estimator().estimate(&frame()).unwrap();
    let mut est = PoseEstimator::load(&model_dir("ok"), config(strict)).unwrap();
    let refused = est.estimate(&frame()).unwrap();
    for (det, plain) in refused.detections.iter().zip(&plain.detections) {
        let reason = det.result.as_ref().unwrap_err();
        let NotFound::RejectedByDepthFit { score, limit } = reason else {
            panic!("{reason}");
        };
        assert_eq!(*limit, 1e-9);
        assert!(reason.to_string().contains("depth does not confirm"));
        // The refused pose is kept beside the reason, with the networks' confidence and poses.
        let rejected = det.rejected.as_ref().unwrap();
        let plain = plain.result.as_ref().unwrap();
        assert_eq!(rejected.depth_fit_score, Some(*score));
        assert_eq!(det.depth_fit_score(), Some(*score));
        assert_eq!(det.confidence(), Some(plain.pose.score));
        assert_eq!(rejected.network_pose(), plain.network_pose());
        assert_eq!(det.estimated(), Some(rejected));
    }
    let bad = DepthFitConfig {
        max_correspondence: -0.01,
        ..DepthFitConfig::default()
    };
    let err = PoseEstimator::load(&model_dir("ok"), config(bad))
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("runtime.depth_fit.max_correspondence"),
        "{err}"
    );
}
