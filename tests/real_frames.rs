//! The shipped real-object model (models/ycb-scans) on REAL YCB-Video frames
//! (../shared/assets/ycbv_real: Asus Xtion, the five grasp objects, ground truth fitted to the
//! measured depth), through `densegrasp eval` with the network's masks and the depth fit, as
//! a user runs it. Floors a little below what the model measures (README, "Where it stands").
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::path::Path;
use std::process::Command;

use densegrasp_core::testing::shared_asset;
use serde_json::Value;

/// Share of the five instances with ADD-S < 2 cm after the depth fit, percent (measured 100:
/// each object's depth region, taken as the object the network favours among those the depth
/// fit confirms, or the only one the depth confirms; the floor allows one miss).
const FLOOR_BELOW_2CM: f64 = 80.0;
/// False detections (objects found that the image does not show, or found with ADD-S ≥ 5 cm)
/// per image, at most (measured 0; the floor allows one in the two frames).
const MAX_FALSE_PER_IMAGE: f64 = 0.5;

#[test]
fn ycb_scans_model_finds_the_real_objects_with_net_masks_and_the_depth_fit() {
    let Some(data) = shared_asset("ycbv_real") else {
        return;
    };
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tmp = tempfile::tempdir().unwrap();
    let json = tmp.path().join("real.json");
    let out = Command::new(env!("CARGO_BIN_EXE_densegrasp"))
        .current_dir(workspace)
        .args(["eval", "--data"])
        .arg(&data)
        .args(["--models", "models/ycb-scans", "--masks", "net", "--json"])
        .arg(&json)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let pooled = &report["depth_fit"]["all"];
    assert_eq!(pooled["count"], 5, "{stdout}");
    let below = pooled["adds_lt_2cm"].as_f64().unwrap();
    assert!(
        below >= FLOOR_BELOW_2CM,
        "ADD-S < 2 cm: {below} %\n{stdout}"
    );
    let images = report["images"].as_f64().unwrap();
    let false_per_image = report["false_detections"].as_f64().unwrap() / images;
    assert!(
        false_per_image <= MAX_FALSE_PER_IMAGE,
        "{false_per_image} false detections per image\n{stdout}"
    );
}
