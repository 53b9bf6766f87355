//! `densegrasp demo`: one table configuration cleared with the full pipeline (rendered view →
//! DenseFusion → plan → IK → execution → judge); an HTML page of the steps and a summary.

use densegrasp_core::config::{load_yaml, Validate};
use densegrasp_core::StagedDir;
use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use sim_harness::protocol::{ProtocolConfig, ProtocolReport};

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
    let out = StagedDir::begin(&args.out, args.overwrite)?;
    let report = run_and_write(&config, out.path(), "demo")?;
    let page = out.path().join("index.html");
    densegrasp_core::write_atomic(&page, html(&report).as_bytes())
        .with_context(|| format!("writing {}", page.display()))?;
    let out = out.commit()?;
    print!("{}", summary(&report));
    println!("steps: {}", out.join("index.html").display());
    Ok(())
}

/// One section per attempt: the head camera's picture and what happened.
fn html(report: &ProtocolReport) -> String {
    let mut h = String::new();
    let _ = writeln!(
        h,
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>densegrasp demo</title>\
         <style>body{{font-family:sans-serif;max-width:900px;margin:auto}}img{{max-width:100%}}\
         .ok{{color:#080}}.fail{{color:#b00}}</style></head><body>"
    );
    let _ = writeln!(
        h,
        "<h1>Clearing one table — poses: {}, seed {}</h1><p>{}/{} objects grasped, lifted and \
         shaken. Green: true contour; red: estimated; yellow: approach; cyan: finger pads.</p>",
        report.pose_source, report.seed, report.successes, report.attempts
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
            "<h2>Step {}: {}</h2><p class=\"{class}\"><b>{result}</b> — {}</p><p>ADD-S of the \
             estimate: {adds}. Render {:.2} s, perception {:.2} s, planning and IK {:.2} s, \
             judge {:.2} s.</p>",
            r.step + 1,
            escape(&r.object),
            escape(&r.detail),
            t.render_s,
            t.perception_s,
            t.planning_s,
            t.judge_s
        );
        if let Some(img) = &r.image {
            let _ = writeln!(
                h,
                "<img src=\"{}\" alt=\"step {}\">",
                escape(img),
                r.step + 1
            );
        }
    }
    h.push_str("</body></html>\n");
    h
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
