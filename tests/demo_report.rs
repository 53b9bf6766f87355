//! The demo's report checked as a person would see it: the demo run twice with one seed gives
//! the same bytes (report images, animations, the glTF recording), and a real headless browser (Debian's
//! `chromium`; `scripts/test.sh` installs it when missing) loads every image of the page and
//! finds one section per step. The screenshot stays in `out/demo-report.png` for CI.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs the demo with oracle poses (no ONNX Runtime needed) into `out`.
fn demo(out: &Path, extra: &[&str]) {
    let status = Command::new(env!("CARGO_BIN_EXE_densegrasp"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["demo", "--poses", "oracle", "--seed", "11", "--out"])
        .arg(out)
        .args(extra)
        .status()
        .unwrap();
    assert!(status.success(), "demo failed");
}

/// Every file under `dir` (relative path → bytes).
fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut all = BTreeMap::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(d) = pending.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                pending.push(path);
            } else {
                let bytes = std::fs::read(&path).unwrap();
                all.insert(path.strip_prefix(dir).unwrap().to_path_buf(), bytes);
            }
        }
    }
    all
}

fn chromium() -> Option<PathBuf> {
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .map(|name| Path::new("/usr/bin").join(name))
        .find(|p| p.exists())
}

/// Runs headless `browser` on `page` with `extra` flags; returns its stdout once it exits
/// successfully.
fn browse(browser: &Path, page: &str, extra: &[String]) -> Vec<u8> {
    let run = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--virtual-time-budget=20000",
        ])
        .args(extra)
        .arg(page)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    run.stdout
}

#[test]
fn the_demo_report_is_deterministic_and_every_image_loads_in_a_browser() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let glb = dir.path().join("demo.glb");
    demo(&a, &["--gltf", glb.to_str().unwrap()]);
    let glb_b = dir.path().join("demo-b.glb");
    demo(&b, &["--gltf", glb_b.to_str().unwrap()]);
    let (fa, fb) = (files(&a), files(&b));
    let pictures: Vec<_> = fa
        .keys()
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    let motions = pictures
        .iter()
        .filter(|p| p.to_string_lossy().ends_with("_motion.png"))
        .count();
    assert_eq!(motions, 5, "one animation per step: {pictures:?}");
    for (path, bytes) in &fa {
        // Timings differ between runs; everything drawn is the same bytes.
        if path.extension().is_some_and(|e| e == "png") {
            assert!(fb.get(path) == Some(bytes), "{} differs", path.display());
        }
    }
    let animations: usize = fa
        .iter()
        .filter(|(p, _)| p.to_string_lossy().ends_with("_motion.png"))
        .map(|(_, b)| b.len())
        .sum();
    assert!(
        animations < 5_000_000,
        "{animations} bytes of animation: over 5 MB"
    );
    let recording = std::fs::read(&glb).unwrap();
    assert_eq!(&recording[..4], b"glTF", "a GLB container");
    assert!(
        std::fs::read(&glb_b).unwrap() == recording,
        "the recording differs"
    );

    let Some(browser) = chromium() else {
        eprintln!(
            "SKIPPED the browser check: no chromium in /usr/bin (scripts/test.sh installs it \
             with `apt-get install -y chromium`)"
        );
        return;
    };
    let page = format!("file://{}", a.join("index.html").display());
    let dom = String::from_utf8(browse(&browser, &page, &["--dump-dom".into()])).unwrap();
    let marker = "<pre id=\"image-check\" hidden=\"\">";
    let start = dom.find(marker).expect("the check element") + marker.len();
    let end = start + dom[start..].find("</pre>").unwrap();
    let check: serde_json::Value =
        serde_json::from_str(&dom[start..end].replace("&quot;", "\"")).unwrap();
    assert_eq!(check["sections"], 5, "one section per step");
    let images = check["images"].as_array().unwrap();
    // Per step: the head camera and the third-person views the report lists.
    let report: serde_json::Value = serde_json::from_slice(&fa[Path::new("report.json")]).unwrap();
    let listed: usize = report["records"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| usize::from(r["image"].is_string()) + r["views"].as_array().map_or(0, Vec::len))
        .sum();
    assert_eq!(images.len(), listed, "{images:?}");
    assert!(
        listed >= 5 * 3,
        "at least a head-camera view, a still and an animation per step"
    );
    for image in images {
        assert!(
            image["width"].as_u64().unwrap() > 0,
            "did not load: {image}"
        );
    }
    let shots = Path::new(env!("CARGO_MANIFEST_DIR")).join("out");
    std::fs::create_dir_all(&shots).unwrap();
    let screenshot = shots.join("demo-report.png");
    browse(
        &browser,
        &page,
        &[
            format!("--screenshot={}", screenshot.display()),
            "--window-size=1500,3000".into(),
        ],
    );
    let decoded = image::open(&screenshot).unwrap().to_rgb8();
    assert_eq!(decoded.dimensions(), (1500, 3000));
}
