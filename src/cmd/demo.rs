//! `densegrasp demo`: one table configuration cleared with the full pipeline (rendered view →
//! DenseFusion → plan → IK → execution → judge); an HTML page of the steps and a summary.

use densegrasp_core::config::{load_yaml, Validate};
use densegrasp_core::{check_output_file, StagedDir};
use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use sim_harness::protocol::{ProtocolConfig, ProtocolReport, Showing, Which};

use super::protocol::{run_and_write, summary, PoseArg};

#[derive(clap::Args)]
pub struct Args {
    /// The protocol's config; the demo clears `--locations` × `--orientations` of its tables.
    #[arg(long, default_value = "configs/protocol.yaml")]
    pub config: PathBuf,
    /// Random table locations of every object (the protocol's 4 would be 12 tables).
    #[arg(long, default_value_t = 1)]
    pub locations: usize,
    /// Random orientations at each location.
    #[arg(long, default_value_t = 1)]
    pub orientations: usize,
    /// Pose source; DenseFusion from the config's `models` folder unless given.
    #[arg(long, value_enum)]
    pub poses: Option<PoseArg>,
    #[arg(long)]
    pub seed: Option<u64>,
    /// Output folder: index.html, images/, the report and the config used.
    /// Written in full or not at all; one holding another run's files is refused unless
    /// --overwrite.
    #[arg(long, default_value = "out/demo")]
    pub out: PathBuf,
    /// Replace the output folder's files from an earlier run.
    #[arg(long)]
    pub overwrite: bool,
    /// Also write a glTF 2.0 binary recording of the clearing here (`.glb`): the robot, the
    /// objects, the point clouds, the grasps and the palm's path, animated.
    #[arg(long)]
    pub gltf: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let mut config = load_yaml::<ProtocolConfig>(&args.config)?;
    config.locations = args.locations;
    config.orientations = args.orientations;
    config.validate()?;
    if let Some(p) = args.poses {
        config.poses = p.into();
    }
    if let Some(seed) = args.seed {
        config.seed = seed;
    }
    if let Some(gltf) = &args.gltf {
        check_output_file("--gltf", gltf)?;
    }
    let out = StagedDir::begin(&args.out, args.overwrite)?;
    let showing = Showing {
        which: Which::All,
        animate: true,
        record: false,
    };
    let report = run_and_write(&config, out.path(), "demo", showing, args.gltf.as_deref())?;
    let page = out.path().join("index.html");
    densegrasp_core::write_atomic(&page, html(&report).as_bytes())
        .with_context(|| format!("writing {}", page.display()))?;
    let out = out.commit()?;
    print!("{}", summary(&report));
    println!("steps: {}", out.join("index.html").display());
    Ok(())
}

/// One section per attempt: the head camera's picture, the third-person views with their
/// captions, the animation, and what happened. Self-contained (no external scripts, fonts or
/// styles); a small script records whether every image loaded, for the browser test.
fn html(report: &ProtocolReport) -> String {
    let mut h = String::new();
    let _ = writeln!(
        h,
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>densegrasp demo</title>\
         <style>body{{font-family:sans-serif;max-width:1500px;margin:auto;padding:0 1em}}\
         .views{{display:flex;flex-wrap:wrap;gap:8px}}figure{{margin:0;width:480px}}\
         img{{max-width:100%}}figcaption{{font-size:90%}}.ok{{color:#080}}.fail{{color:#b00}}\
         </style></head><body>"
    );
    let _ = writeln!(
        h,
        "<h1>Clearing one table — poses: {}, judge: {}, seed {}</h1><p>{}/{} objects grasped, \
         lifted and shaken. Head camera: green true contour, red estimate, yellow approach, \
         cyan finger pads. Third person: blue robot, orange target, green other objects, red a \
         link that collided, magenta a slip or a dropped object's path.</p>",
        report.pose_source, report.judge, report.seed, report.successes, report.attempts
    );
    for r in &report.records {
        let (class, result) = match r.failure {
            None => ("ok", "success".to_string()),
            Some(f) => ("fail", f.as_str().to_string()),
        };
        let adds = r
            .pose_error_adds_m
            .map(|e| format!("{:.1} mm", 1e3 * e))
            .unwrap_or_else(|| "not found".into());
        let t = &r.timings;
        let _ = writeln!(
            h,
            "<section class=\"step\" id=\"step-{n}\"><h2>Step {n}: {}</h2><p class=\"{class}\">\
             <b>{result}</b> — {}</p><p>ADD-S of the estimate: {adds}. Render {:.2} s, perception \
             {:.2} s, planning and IK {:.2} s, judge {:.2} s.</p><div class=\"views\">",
            escape(&r.object),
            escape(&r.detail),
            t.render_s,
            t.perception_s,
            t.planning_s,
            t.judge_s,
            n = r.step + 1,
        );
        let head = r.image.iter().map(|image| {
            (
                image.as_str(),
                "Head camera: what the robot saw, with the true and the estimated contour.",
            )
        });
        let views = r
            .views
            .iter()
            .map(|v| (v.image.as_str(), v.caption.as_str()));
        for (image, caption) in head.chain(views) {
            let _ = writeln!(
                h,
                "<figure><img src=\"{}\" alt=\"{caption}\"><figcaption>{caption}</figcaption></figure>",
                escape(image),
                caption = escape(caption),
            );
        }
        h.push_str("</div></section>\n");
    }
    h.push_str(IMAGE_CHECK);
    h.push_str("</body></html>\n");
    h
}

/// Writes, once the page has loaded, each image's natural width and the number of step
/// sections into a hidden element, where a headless browser's DOM dump reads them.
const IMAGE_CHECK: &str = "<pre id=\"image-check\" hidden></pre><script>\
window.addEventListener('load',function(){var images=Array.prototype.map.call(document.images,\
function(i){return {src:i.getAttribute('src'),width:i.complete?i.naturalWidth:0};});\
document.getElementById('image-check').textContent=JSON.stringify({images:images,\
sections:document.querySelectorAll('section.step').length});});</script>\n";

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
