use densegrasp_core::config::load_yaml;
use std::path::PathBuf;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use sim_harness::synth::{synthesize, SynthConfig};

#[derive(clap::Args)]
pub struct Args {
    /// Synthesis config (YAML).
    #[arg(long, default_value = "configs/synth.yaml")]
    pub config: PathBuf,
    /// Output dataset folder (BOP layout); must be absent or empty.
    #[arg(long)]
    pub out: PathBuf,
    /// Overrides the config's number of scenes (train and test together).
    #[arg(long)]
    pub scenes: Option<usize>,
    /// Overrides the config's seed.
    #[arg(long)]
    pub seed: Option<u64>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let mut config = load_yaml::<SynthConfig>(&args.config)?;
    if let Some(scenes) = args.scenes {
        config.scenes = scenes;
    }
    if let Some(seed) = args.seed {
        config.seed = seed;
    }
    let config_dir = args.config.parent().unwrap_or_else(|| ".".as_ref());
    let progress = ProgressBar::new(0).with_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} frames [{elapsed_precise} < {eta}] {per_sec}",
        )
        .context("progress bar template")?,
    );
    let report = synthesize(&config, config_dir, &args.out, &progress)?;
    progress.finish_and_clear();
    println!(
        "wrote {} frames to {} in {:.1} s: {:.2} frames/s",
        report.frames,
        report.root.display(),
        report.seconds,
        report.frames_per_second()
    );
    Ok(())
}
