use densegrasp_core::config::load_yaml;
use std::path::PathBuf;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use sim_harness::catalog::{CatalogConfig, DirCatalog};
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
    /// The annotated objects: every mesh in DIR (`NAME/textured.obj`, `NAME.obj`, `NAME.ply`;
    /// metres; YCB-Video names get BOP YCB-V's ids, masses from DIR/masses_kg.json), e.g.
    /// ../shared/assets/ycb16k.
    #[arg(long, value_name = "DIR")]
    pub objects: Option<PathBuf>,
    /// The clutter: the shapes of every mesh in DIR but the objects, e.g.
    /// ../shared/assets/ycbv/models.
    #[arg(long, value_name = "DIR")]
    pub distractors: Option<PathBuf>,
    /// Renders without the config's `randomization:` section (plain renders of the scene config).
    #[arg(long)]
    pub no_randomization: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let mut config = load_yaml::<SynthConfig>(&args.config)?;
    if let Some(scenes) = args.scenes {
        config.scenes = scenes;
    }
    if let Some(seed) = args.seed {
        config.seed = seed;
    }
    // Folders from the command line are the caller's, not relative to the config's folder.
    let from_cwd = |dir: &PathBuf| {
        std::path::absolute(dir).with_context(|| format!("resolving {}", dir.display()))
    };
    if let Some(dir) = &args.objects {
        config.objects = CatalogConfig::Dir(DirCatalog::all_in(from_cwd(dir)?));
    }
    if let Some(dir) = &args.distractors {
        config.distractors = CatalogConfig::Dir(DirCatalog::all_in(from_cwd(dir)?));
    }
    if args.no_randomization {
        config.randomization = None;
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
