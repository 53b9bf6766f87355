//! `densegrasp`: the one command-line entry point of the workspace.

mod cmd;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "densegrasp",
    version,
    about = "DenseFusion-based robot grasping pipeline"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a synthetic BOP dataset of the simulated table.
    Synth(cmd::synth::Args),
    /// Estimate object poses in one RGB-D frame (JSON and an overlay PNG).
    Estimate(cmd::estimate::Args),
    /// Evaluate pose accuracy on a BOP dataset (the paper's Tables 1 and 3).
    Eval(cmd::eval::Args),
    /// Print speed figures of a component.
    Bench {
        #[command(subcommand)]
        which: cmd::bench::Which,
    },
    /// Run the ROS 2 node offering the /densegrasp/pick action.
    Serve(cmd::serve::Args),
    /// The paper's 60-grasp experiment in simulation, with its report.
    Protocol(cmd::protocol::Args),
    /// Clear one simulated table with the full pipeline; an HTML page of the steps.
    Demo(cmd::demo::Args),
    /// Check a robot description (URDF) and print its joints and limits.
    Robot(cmd::robot::Args),
}

fn main() -> anyhow::Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info,k=warn")),
        )
        .with_writer(std::io::stderr)
        .init();
    match Cli::parse().command {
        Command::Synth(args) => cmd::synth::run(args),
        Command::Estimate(args) => cmd::estimate::run(args),
        Command::Eval(args) => cmd::eval::run(args),
        Command::Bench { which } => cmd::bench::run(which),
        Command::Serve(args) => cmd::serve::run(args),
        Command::Protocol(args) => cmd::protocol::run(args),
        Command::Demo(args) => cmd::demo::run(args),
        Command::Robot(args) => cmd::robot::run(args),
    }
}
