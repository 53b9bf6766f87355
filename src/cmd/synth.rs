use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Synthesis config (YAML).
    #[arg(long, default_value = "configs/synth.yaml")]
    pub config: PathBuf,
    /// Output dataset folder (BOP layout).
    #[arg(long)]
    pub out: PathBuf,
    /// Overrides the config's number of scenes.
    #[arg(long)]
    pub scenes: Option<usize>,
    /// Overrides the config's seed.
    #[arg(long)]
    pub seed: Option<u64>,
}

pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("synth: under construction (issue 2)")
}
