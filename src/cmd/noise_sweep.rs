//! `densegrasp protocol --sweep-noise`: the protocol with the `noisy` source at growing pose
//! noise, once per planner setting (nominal or robust scoring, without or with the second
//! look); the success table as Markdown and JSON and the success-versus-noise chart.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Context;
use indicatif::ProgressBar;
use perception::metrics::{write_bar_chart, BarChart};
use serde::Serialize;
use sim_harness::catalog::Catalog;
use sim_harness::protocol::{run_protocol, PoseNoise, PoseSourceKind, Poses, ProtocolConfig};

/// The sweep's noise levels: per-axis translation σ (m), rotation σ (degrees).
pub const LEVELS: [PoseNoise; 5] = [
    noise(0.002, 2.0),
    noise(0.005, 5.0),
    noise(0.01, 10.0),
    noise(0.02, 15.0),
    noise(0.03, 30.0),
];

const fn noise(translation_sigma: f64, rotation_sigma_deg: f64) -> PoseNoise {
    PoseNoise {
        translation_sigma,
        rotation_sigma_deg,
    }
}

/// The planner settings compared: (name, robust scoring, second look).
const SETTINGS: [(&str, bool, bool); 4] = [
    ("nominal", false, false),
    ("robust", true, false),
    ("nominal+look", false, true),
    ("robust+look", true, true),
];

/// One noise level's successes per setting, in the order of the settings.
#[derive(Clone, Debug, Serialize)]
pub struct SweepRow {
    pub noise: PoseNoise,
    pub successes: Vec<usize>,
}

/// The sweep's result: the settings, the attempts per run, and one row per level.
#[derive(Clone, Debug, Serialize)]
pub struct Sweep {
    pub judge: String,
    pub seed: u64,
    pub settings: Vec<String>,
    pub attempts: usize,
    pub rows: Vec<SweepRow>,
}

impl Sweep {
    /// The table: one row per level, one column per setting.
    pub fn to_markdown(&self) -> String {
        let mut md = String::new();
        let _ = writeln!(
            md,
            "# Success versus pose noise — poses: noisy, judge: {}, seed {}\n",
            self.judge, self.seed
        );
        let _ = writeln!(
            md,
            "| translation σ, rotation σ | {} |",
            self.settings.join(" | ")
        );
        let _ = writeln!(md, "|---|{}", "---|".repeat(self.settings.len()));
        for row in &self.rows {
            let cells: Vec<String> = row
                .successes
                .iter()
                .map(|k| format!("{k}/{}", self.attempts))
                .collect();
            let _ = writeln!(
                md,
                "| {} | {} |",
                level_label(&row.noise),
                cells.join(" | ")
            );
        }
        md
    }

    /// Success rate per level, one series per setting.
    pub fn chart(&self) -> BarChart {
        let rate = |k: usize| Some(100.0 * k as f64 / self.attempts.max(1) as f64);
        BarChart {
            categories: self.rows.iter().map(|r| level_label(&r.noise)).collect(),
            x_title: "pose noise (translation sigma, rotation sigma)".into(),
            y_title: "grasp success (%)".into(),
            series: self
                .settings
                .iter()
                .enumerate()
                .map(|(s, name)| {
                    let values = self.rows.iter().map(|r| rate(r.successes[s])).collect();
                    (name.clone(), values)
                })
                .collect(),
        }
    }
}

/// "5mm/5deg": a level as the chart's ASCII font can draw it.
fn level_label(noise: &PoseNoise) -> String {
    format!(
        "{}mm/{}deg",
        1000.0 * noise.translation_sigma,
        noise.rotation_sigma_deg
    )
}

/// Runs `config` with the `noisy` source at every level of `levels` under every setting and
/// writes sweep.md, sweep.json and sweep.png into `out`.
pub fn run(config: &ProtocolConfig, levels: &[PoseNoise], out: &Path) -> anyhow::Result<Sweep> {
    let catalog = Catalog::from_config(&config.objects, Path::new("."))?;
    let mut rows = Vec::new();
    let mut attempts = 0;
    for level in levels {
        let mut successes = Vec::new();
        for (name, robust, look) in SETTINGS {
            let mut run = config.clone();
            run.poses = PoseSourceKind::Noisy;
            run.noise = *level;
            run.images = false;
            run.planner.robust.enabled = robust;
            run.second_look.enabled = look;
            let progress = ProgressBar::hidden();
            let report = run_protocol(
                &run,
                &catalog,
                Poses::Noisy(*level),
                None,
                &progress,
                &mut (),
            )
            .with_context(|| format!("sweep at {}, {name}", level_label(level)))?;
            tracing::info!(
                "{} {name}: {}/{}",
                level_label(level),
                report.successes,
                report.attempts
            );
            attempts = report.attempts;
            successes.push(report.successes);
        }
        rows.push(SweepRow {
            noise: *level,
            successes,
        });
    }
    let sweep = Sweep {
        judge: config.judge.kind.as_str().to_owned(),
        seed: config.seed,
        settings: SETTINGS.iter().map(|(n, _, _)| (*n).to_owned()).collect(),
        attempts,
        rows,
    };
    super::write_json(&out.join("sweep.json"), &sweep)?;
    densegrasp_core::write_atomic(out.join("sweep.md"), sweep.to_markdown().as_bytes())
        .context("writing sweep.md")?;
    write_bar_chart(&out.join("sweep.png"), &sweep.chart())?;
    // The base config: each run overrides its noise, robust scoring and second look as
    // sweep.json's rows and settings say.
    densegrasp_core::config::write_yaml(&out.join("protocol.used.yaml"), config)?;
    Ok(sweep)
}
