//! A command-line client of the pick action, for trying a running `densegrasp serve` from
//! another process (a Rust stand-in for `ros2 action send_goal`):
//!
//! ```sh
//! cargo run --example pick_client -- any
//! cargo run --example pick_client -- 005_tomato_soup_can --attempts 2 --plan-only --domain-id 7
//! ```
//!
//! Options: `--config FILE` (the server's config: action name, service mapping, domain;
//! default configs/server.yaml), `--domain-id D`, `--attempts N`, `--time-limit S`,
//! `--plan-only`, `--wait S` (seconds for the server and for the result, default 300).

use densegrasp_core::config::load_yaml;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::{bail, Context};
use densegrasp::serve::msgs::PickGoal;
use densegrasp::serve::ServerConfig;
use densegrasp::serve::{new_node, spin};
use densegrasp::serve::{ErrorCode, Stage};
use densegrasp::serve::{PickClient, PickOutcome};

struct Args {
    config: PathBuf,
    domain_id: Option<u16>,
    goal: PickGoal,
    wait: Duration,
}

fn parse() -> anyhow::Result<Args> {
    let mut args = Args {
        config: "configs/server.yaml".into(),
        domain_id: None,
        goal: PickGoal {
            object_name: String::new(),
            max_attempts: 0,
            plan_only: false,
            time_limit: 0.0,
        },
        wait: Duration::from_secs(300),
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        let mut value = |name: &str| it.next().with_context(|| format!("{name} needs a value"));
        match arg.as_str() {
            "--config" => args.config = value("--config")?.into(),
            "--domain-id" => args.domain_id = Some(value("--domain-id")?.parse()?),
            "--attempts" => args.goal.max_attempts = value("--attempts")?.parse()?,
            "--time-limit" => args.goal.time_limit = value("--time-limit")?.parse()?,
            "--wait" => args.wait = Duration::from_secs_f64(value("--wait")?.parse()?),
            "--plan-only" => args.goal.plan_only = true,
            flag if flag.starts_with("--") => bail!("unknown option {flag}"),
            name => args.goal.object_name = name.to_owned(),
        }
    }
    if args.goal.object_name.is_empty() {
        bail!("usage: pick_client OBJECT|any [--attempts N] [--plan-only] [--domain-id D] ...");
    }
    Ok(args)
}

fn main() -> anyhow::Result<()> {
    let args = parse()?;
    let mut config = load_yaml::<ServerConfig>(&args.config)?;
    if args.domain_id.is_some() {
        config.ros.domain_id = args.domain_id;
    }
    let domain = config.domain_id()?;
    let mut node = new_node("/", "pick_client", domain)?;
    let mut client = PickClient::new(
        &mut node,
        &config.node.action,
        config.ros.service_mapping.for_client(),
    )?;
    let spinner = spin(&mut node)?;
    let outcome = smol::block_on(smol::future::or(
        async {
            println!("waiting for {} on domain {domain}", config.node.action);
            client.wait_for_server(&node, args.wait).await?;
            println!("sending {:?}", args.goal);
            anyhow::Ok(client.pick(args.goal.clone(), args.wait, |_| false).await?)
        },
        async {
            spinner.await;
            bail!("the client node stopped")
        },
    ))?;
    match outcome {
        PickOutcome::Rejected(r) => {
            let code = ErrorCode::from_u8(r.error_code);
            println!("rejected: {code:?}: {}", r.reason);
        }
        PickOutcome::Finished {
            status,
            result,
            feedback,
            ..
        } => {
            for f in &feedback {
                let stage = Stage::from_u8(f.stage);
                println!(
                    "feedback: attempt {} {stage:?}, best score {:.3}, {:.2} s",
                    f.attempt, f.best_score, f.elapsed
                );
            }
            println!(
                "{status:?}: {:?}: {}",
                ErrorCode::from_u8(result.error_code),
                result.message
            );
            println!(
                "object {} at {:?} in {}",
                result.object_name, result.object_pose.pose, result.object_pose.header.frame_id
            );
            println!("grasp at {:?}", result.grasp_pose.pose);
            for a in &result.attempts {
                println!(
                    "attempt {}: success {}, {:?}, score {:.3} {}",
                    a.number,
                    a.success,
                    ErrorCode::from_u8(a.failure_code),
                    a.grasp_score,
                    a.failure_reason
                );
            }
            println!("timings {:?}", result.timings);
        }
    }
    Ok(())
}
