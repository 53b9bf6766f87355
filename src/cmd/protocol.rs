//! `densegrasp protocol`: the 60-grasp experiment in simulation; prints the report and
//! writes it (JSON, Markdown, pictures, the config used) to the output folder.

use densegrasp_core::config::{load_yaml, write_yaml, Validate};
use densegrasp_core::{check_output_file, StagedDir};
use std::path::{Path, PathBuf};

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use sim_harness::catalog::{Catalog, CatalogConfig, DirCatalog};
use sim_harness::protocol::{
    run_protocol, table_top, JudgeKind, PoseSourceKind, Poses, ProtocolConfig, ProtocolReport,
    Showcase, Showing, ThirdPerson, Which,
};

#[derive(clap::Args)]
pub struct Args {
    /// Protocol config (YAML).
    #[arg(long, default_value = "configs/protocol.yaml")]
    pub config: PathBuf,
    /// Overrides the config's pose source.
    #[arg(long, value_enum)]
    pub poses: Option<PoseArg>,
    /// Overrides the config's judge (`judge.kind`): physics, analytic, or both (physics
    /// decides; the report adds the two judges' agreement).
    #[arg(long, value_enum)]
    pub judge: Option<JudgeArg>,
    /// Overrides the config's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Overrides the number of random locations per object (4 in the paper).
    #[arg(long)]
    pub locations: Option<usize>,
    /// Overrides the number of random orientations per location (3 in the paper).
    #[arg(long)]
    pub orientations: Option<usize>,
    /// Every mesh in DIR as the objects instead of the built-in ones (`DIR/NAME/textured.obj`,
    /// `DIR/NAME.obj` or `.ply`, metres; YCB-Video names get BOP YCB-V's ids), e.g.
    /// ../shared/assets/ycb16k.
    #[arg(long)]
    pub objects: Option<PathBuf>,
    /// DenseFusion model folder matching the objects (overrides the config's `models`).
    #[arg(long)]
    pub models: Option<PathBuf>,
    /// Output folder: report.json, report.md, images/, protocol.used.yaml. Written in full or
    /// not at all; one holding another run's files is refused unless --overwrite.
    #[arg(long, default_value = "out/protocol")]
    pub out: PathBuf,
    /// Replace the output folder's files from an earlier run.
    #[arg(long)]
    pub overwrite: bool,
    /// Also write the JSON report here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Overrides the `noisy` source's per-axis translation σ, metres (`noise.translation_sigma`).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub noise_translation: Option<f64>,
    /// Overrides the `noisy` source's rotation σ, degrees (`noise.rotation_sigma_deg`).
    #[arg(long, value_name = "D", allow_negative_numbers = true)]
    pub noise_rotation_deg: Option<f64>,
    /// Runs the `noisy` source at each noise level of the sweep, with the planner nominal and
    /// robust, each without and with the second look; writes sweep.md, sweep.json and
    /// sweep.png (success versus noise) into the output folder.
    #[arg(long, conflicts_with_all = ["poses", "noise_translation", "noise_rotation_deg", "json"])]
    pub sweep_noise: bool,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum PoseArg {
    Densefusion,
    Oracle,
    Noisy,
}

impl From<PoseArg> for PoseSourceKind {
    fn from(p: PoseArg) -> Self {
        match p {
            PoseArg::Densefusion => Self::Densefusion,
            PoseArg::Oracle => Self::Oracle,
            PoseArg::Noisy => Self::Noisy,
        }
    }
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum JudgeArg {
    Physics,
    Analytic,
    Both,
}

impl From<JudgeArg> for JudgeKind {
    fn from(j: JudgeArg) -> Self {
        match j {
            JudgeArg::Physics => Self::Physics,
            JudgeArg::Analytic => Self::Analytic,
            JudgeArg::Both => Self::Both,
        }
    }
}

/// The config with the command line's overrides applied.
pub fn effective_config(args: &Args) -> anyhow::Result<ProtocolConfig> {
    let mut config = load_yaml::<ProtocolConfig>(&args.config)?;
    if let Some(p) = args.poses {
        config.poses = p.into();
    }
    if let Some(judge) = args.judge {
        config.judge.kind = judge.into();
    }
    if let Some(seed) = args.seed {
        config.seed = seed;
    }
    if let Some(n) = args.locations {
        config.locations = n;
    }
    if let Some(n) = args.orientations {
        config.orientations = n;
    }
    if let Some(dir) = &args.objects {
        config.objects = CatalogConfig::Dir(DirCatalog::all_in(dir));
    }
    if let Some(models) = &args.models {
        config.models = models.clone();
    }
    if let Some(sigma) = args.noise_translation {
        config.noise.translation_sigma = sigma;
    }
    if let Some(sigma) = args.noise_rotation_deg {
        config.noise.rotation_sigma_deg = sigma;
    }
    // The flags' values are checked as the config file's are.
    config.validate().map_err(|e| e.in_file(&args.config))?;
    Ok(config)
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let config = effective_config(&args)?;
    if let Some(json) = &args.json {
        check_output_file("--json", json)?;
    }
    let out = StagedDir::begin(&args.out, args.overwrite)?;
    if args.sweep_noise {
        let sweep = super::noise_sweep::run(&config, &super::noise_sweep::LEVELS, out.path())?;
        let out = out.commit()?;
        print!("{}", sweep.to_markdown());
        println!("sweep: {}", out.join("sweep.md").display());
        return Ok(());
    }
    // The report shows the robot at each failed attempt.
    let showing = Showing {
        which: Which::Failures,
        animate: false,
        record: false,
    };
    let report = run_and_write(&config, out.path(), "protocol", showing, None)?;
    let out = out.commit()?;
    print!("{}", summary(&report));
    if let Some(json) = &args.json {
        densegrasp_core::write_atomic(json, report.to_json().as_bytes())
            .with_context(|| format!("writing {}", json.display()))?;
    }
    println!("report: {}", out.join("report.md").display());
    Ok(())
}

/// Runs the protocol and writes report.json, report.md and `<name>.used.yaml` into the
/// existing folder `out`; with the config's `images`, the third-person pictures `showing`
/// asks for; with `gltf`, the 3D recording of every attempt there.
pub fn run_and_write(
    config: &ProtocolConfig,
    out: &Path,
    name: &str,
    showing: Showing,
    gltf: Option<&Path>,
) -> anyhow::Result<ProtocolReport> {
    let poses = Poses::from_kind(config.poses, config.noise, &config.models, config.runtime())?;
    let catalog = Catalog::from_config(&config.objects, Path::new("."))?;
    write_yaml(&out.join(format!("{name}.used.yaml")), config)?;
    let progress = ProgressBar::new(0).with_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} attempts [{elapsed_precise} < {eta}]")
            .context("progress bar template")?,
    );
    let showing = Showing {
        record: gltf.is_some(),
        ..showing
    };
    let mut views = if config.images || showing.record {
        Some(ThirdPerson::new(out, &catalog, table_top(config), showing)?)
    } else {
        None
    };
    let showcase: &mut dyn Showcase = match &mut views {
        Some(v) => v,
        None => &mut (),
    };
    let report = run_protocol(config, &catalog, poses, Some(out), &progress, showcase)?;
    progress.finish_and_clear();
    if let (Some(path), Some(views)) = (gltf, &views) {
        densegrasp_core::write_atomic(path, &views.recording())
            .with_context(|| format!("writing {}", path.display()))?;
    }
    write(&out.join("report.json"), &report.to_json())?;
    write(&out.join("report.md"), &report.to_markdown())?;
    Ok(report)
}

fn write(path: &Path, text: &str) -> anyhow::Result<()> {
    densegrasp_core::write_atomic(path, text.as_bytes())
        .with_context(|| format!("writing {}", path.display()))
}

/// Per-object successes, total, failure reasons and wall time, for the terminal.
pub fn summary(report: &ProtocolReport) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "poses: {}, judge: {}, seed {}",
        report.pose_source, report.judge, report.seed
    );
    for (name, t) in &report.objects {
        let _ = writeln!(
            s,
            "  {name:<22} {:>2}/{:<2}  Wilson 95 % [{:.0}, {:.0}] %",
            t.successes,
            t.attempts,
            100.0 * t.wilson_low,
            100.0 * t.wilson_high
        );
    }
    let _ = writeln!(
        s,
        "  total                  {}/{} = {:.0} % (paper: 44/60 = 73 %, banana 7/12)",
        report.successes,
        report.attempts,
        100.0 * report.total.rate()
    );
    for (reason, n) in report.failures.iter().filter(|(_, n)| **n > 0) {
        let _ = writeln!(s, "  failure {reason}: {n}");
    }
    if let Some(a) = &report.agreement {
        let _ = writeln!(
            s,
            "  judges: both succeed {}, physics only {}, analytic only {}, both fail {}",
            a.both_success, a.physics_only, a.analytic_only, a.both_fail
        );
    }
    let _ = writeln!(s, "  wall time {:.1} s", report.wall_s);
    s
}
