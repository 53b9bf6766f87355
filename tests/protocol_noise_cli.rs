//! `densegrasp protocol` with the noise flags and the noise sweep, through the binary, on one
//! table configuration.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::path::Path;
use std::process::Command;

use densegrasp_core::config::load_yaml;
use sim_harness::protocol::ProtocolConfig;

fn protocol(out: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_densegrasp"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "protocol",
            "--locations",
            "1",
            "--orientations",
            "1",
            "--out",
        ])
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn noise_flags_override_the_noisy_source_and_show_in_the_config_echo() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let args = [
        "--poses",
        "noisy",
        "--noise-translation",
        "0.012",
        "--noise-rotation-deg",
        "7.5",
    ];
    let run = protocol(&out, &args);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let used = load_yaml::<ProtocolConfig>(&out.join("protocol.used.yaml")).unwrap();
    assert_eq!(used.noise.translation_sigma, 0.012);
    assert_eq!(used.noise.rotation_sigma_deg, 7.5);
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    let records = report["records"].as_array().unwrap();
    assert_eq!(records.len(), 5);
    // The second look ran wherever there was a first plan.
    assert!(records.iter().any(|r| r["second_look"].is_object()));

    let bad = protocol(&dir.path().join("bad"), &["--noise-translation", "-0.01"]);
    assert_eq!(bad.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(stderr.contains("noise.translation_sigma"), "{stderr}");
}

#[test]
fn the_noise_sweep_writes_its_table_and_chart() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let run = protocol(&out, &["--sweep-noise"]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let sweep: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(sweep["rows"].as_array().unwrap().len(), 5);
    assert_eq!(sweep["settings"].as_array().unwrap().len(), 4);
    assert_eq!(sweep["attempts"], 5);
    let md = std::fs::read_to_string(out.join("sweep.md")).unwrap();
    assert!(md.contains("| 10mm/10deg |"), "{md}");
    let png = image::open(out.join("sweep.png")).unwrap();
    assert_eq!(
        (png.width(), png.height()),
        (
            perception::metrics::CHART_WIDTH,
            perception::metrics::CHART_HEIGHT
        )
    );
}

/// The failure story end to end: at 3 cm / 30° noise (seed 5 slips the banana off the first
/// table) a failed attempt's report carries the three third-person stills, their captions
/// name what happened, and the last still draws the slip in magenta.
#[test]
fn a_failed_attempt_shows_its_failure_in_the_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let args = [
        "--poses",
        "noisy",
        "--noise-translation",
        "0.03",
        "--noise-rotation-deg",
        "30",
        "--seed",
        "5",
    ];
    let run = protocol(&out, &args);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    let records = report["records"].as_array().unwrap();
    let slipped = records
        .iter()
        .find(|r| r["failure"] == "slipped_on_lift")
        .expect("a slip at this noise and seed");
    let views = slipped["views"].as_array().unwrap();
    assert_eq!(views.len(), 3, "pre-grasp, grasp and after the lift");
    for v in views {
        let image = image::open(out.join(v["image"].as_str().unwrap()))
            .unwrap()
            .to_rgb8();
        assert_eq!(image.dimensions(), (480, 360));
    }
    let last = &views[2];
    let caption = last["caption"].as_str().unwrap();
    assert!(
        caption.contains("slipped") && caption.contains("mm"),
        "{caption}"
    );
    let still = image::open(out.join(last["image"].as_str().unwrap()))
        .unwrap()
        .to_rgb8();
    // Magenta, lit or in shade: red and blue well above green (no other role's colour is).
    let marked = still.pixels().filter(|p| {
        let [r, g, b] = p.0.map(i32::from);
        r > g + 60 && b > g + 60
    });
    assert!(marked.count() > 10, "the slip is drawn in magenta");
    // A successful attempt gets no stills in the protocol report.
    assert!(records
        .iter()
        .filter(|r| r["success"] == true)
        .all(|r| r["views"].as_array().is_none_or(|v| v.is_empty())));
}
