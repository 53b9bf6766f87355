use std::path::PathBuf;

#[derive(clap::Subcommand)]
pub enum Which {
    /// Milliseconds per 640×480 frame of the five-object table scene.
    Render {
        /// Also write the figures as JSON.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// Whole-body IK solves per second, success rate, median and p99 time; collision checks per second.
    Ik {
        /// Also write the figures as JSON.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// Milliseconds per 640×480 five-object frame of the perception pipeline, by stage.
    Perception(super::bench_perception::Args),
}

pub fn run(which: Which) -> anyhow::Result<()> {
    match which {
        Which::Render { .. } => anyhow::bail!("bench render: under construction (issue 2)"),
        Which::Ik { json } => super::bench_ik::run(json.as_deref()),
        Which::Perception(args) => super::bench_perception::run(args),
    }
}
