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
    /// Grasp planning time per object (IK and collision checks included), plans found, candidates passing.
    Grasp {
        /// Also write the figures (and the planner config used) as JSON.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// Milliseconds per 640×480 five-object frame of the perception pipeline, by stage.
    Perception(super::bench_perception::Args),
    /// Milliseconds per attempt of the analytic and the physics judge on the protocol's tables.
    Judge(super::bench_judge::Args),
    /// The pick action in sim mode over DDS: goal → result of plan-and-execute goals, and
    /// detections' delay after the perception result (p50, p99).
    Serve(super::bench_serve::Args),
}

pub fn run(which: Which) -> anyhow::Result<()> {
    let json = match &which {
        Which::Render { json } | Which::Ik { json } | Which::Grasp { json } => json,
        Which::Perception(args) => &args.json,
        Which::Judge(args) => &args.json,
        Which::Serve(args) => &args.json,
    };
    if let Some(path) = json {
        densegrasp_core::check_output_file("--json", path)?;
    }
    match which {
        Which::Render { json } => super::bench_render::run(json.as_deref()),
        Which::Ik { json } => super::bench_ik::run(json.as_deref()),
        Which::Grasp { json } => super::bench_grasp::run(json.as_deref()),
        Which::Perception(args) => super::bench_perception::run(args),
        Which::Judge(args) => super::bench_judge::run(args),
        Which::Serve(args) => super::bench_serve::run(args),
    }
}
