//! `densegrasp bench judge`: milliseconds per attempt of each grasp-success judge, on the
//! protocol's tables with oracle poses. Each judge has its own run: with physics the tables
//! are settled first and pushed objects stay pushed, so the plans can differ.

use std::path::{Path, PathBuf};

use anyhow::Context;
use densegrasp_core::config::{load_yaml, Validate};
use densegrasp_core::quantile;
use indicatif::ProgressBar;
use serde::Serialize;
use sim_harness::catalog::Catalog;
use sim_harness::protocol::{run_protocol, JudgeKind, PoseSourceKind, Poses, ProtocolConfig};

#[derive(clap::Args)]
pub struct Args {
    /// Protocol config (YAML): its tables, planner and judge settings.
    #[arg(long, default_value = "configs/protocol.yaml")]
    pub config: PathBuf,
    /// Random locations per object (each laid in every orientation).
    #[arg(long, default_value_t = 1)]
    pub locations: usize,
    /// Random orientations per location.
    #[arg(long, default_value_t = 3)]
    pub orientations: usize,
    /// Also write the figures (and the config used) as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// One judge's time per attempt.
#[derive(Serialize)]
struct JudgeTiming {
    judge: &'static str,
    attempts: usize,
    successes: usize,
    median_ms: f64,
    p90_ms: f64,
    max_ms: f64,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let mut config = load_yaml::<ProtocolConfig>(&args.config)?;
    config.poses = PoseSourceKind::Oracle;
    config.locations = args.locations;
    config.orientations = args.orientations;
    config.images = false;
    config
        .validate()
        .with_context(|| format!("{} with the command's overrides", args.config.display()))?;
    let used = config.clone();
    let catalog = Catalog::from_config(&config.objects, Path::new("."))?;
    let mut timings = Vec::new();
    for kind in [JudgeKind::Analytic, JudgeKind::Physics] {
        config.judge.kind = kind;
        let bar = ProgressBar::new(0).with_message(kind.as_str());
        let report = run_protocol(&config, &catalog, Poses::Oracle, None, &bar, &mut ())
            .with_context(|| format!("the protocol with the {} judge", kind.as_str()))?;
        bar.finish_and_clear();
        let mut ms: Vec<f64> = report
            .records
            .iter()
            .map(|r| 1e3 * r.timings.judge_s)
            .collect();
        ms.sort_by(f64::total_cmp);
        let q = |q| quantile(&ms, q).unwrap_or(f64::NAN);
        let t = JudgeTiming {
            judge: kind.as_str(),
            attempts: report.attempts,
            successes: report.successes,
            median_ms: q(0.5),
            p90_ms: q(0.9),
            max_ms: q(1.0),
        };
        println!(
            "judge {:<8} median {:.1} ms, p90 {:.1} ms, max {:.1} ms per attempt over {} attempts ({} succeeded, oracle poses)",
            t.judge, t.median_ms, t.p90_ms, t.max_ms, t.attempts, t.successes
        );
        timings.push(t);
    }
    if let Some(path) = &args.json {
        // The config as given; each entry of `judges` names the judge its run used.
        let value = serde_json::json!({ "judges": timings, "protocol": used });
        super::write_json(path, &value)?;
    }
    Ok(())
}
