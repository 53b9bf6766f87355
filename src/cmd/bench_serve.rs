//! `densegrasp bench serve`: the pick action end to end in sim mode, server and client in this
//! process on DDS (its own domain): the time from sending a plan-and-execute goal to its
//! result, and from each perception result to its detections arriving on `~/detections`.

use std::cell::RefCell;
use std::path::PathBuf;
use std::time::{Duration, Instant, SystemTime};

use anyhow::{bail, Context};
use densegrasp::serve::msgs::{Detection3DArray, PickGoal};
use densegrasp::serve::{
    new_node, private_topic, spin, until_matched, NodeThread, PickClient, PickOutcome,
    ServerConfig, WorldConfig, DETECTIONS,
};
use densegrasp_core::config::load_yaml;
use densegrasp_core::quantile;
use futures::StreamExt;
use ros2_client::action::GoalStatusEnum;
use ros2_client::{MessageTypeName, Name, QosProfile};
use serde::Serialize;

#[derive(clap::Args)]
pub struct Args {
    /// Server config (YAML); sim mode. The shipped one takes oracle poses.
    #[arg(long, default_value = "configs/server.yaml")]
    pub config: PathBuf,
    /// Goals to time (after one untimed warm-up goal).
    #[arg(long, default_value_t = 100)]
    pub goals: usize,
    /// DDS domain of the benchmark's server and client.
    #[arg(long, default_value_t = 211)]
    pub domain_id: u16,
    /// Also write the figures as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Seconds: p50, p99, max.
#[derive(Serialize)]
struct Spread {
    p50: f64,
    p99: f64,
    max: f64,
    count: usize,
}

impl Spread {
    fn of(mut values: Vec<f64>) -> Spread {
        values.sort_by(f64::total_cmp);
        let q = |q| quantile(&values, q).unwrap_or(f64::NAN);
        Spread {
            p50: q(0.5),
            p99: q(0.99),
            max: q(1.0),
            count: values.len(),
        }
    }
}

#[derive(Serialize)]
struct Report {
    goals: usize,
    succeeded: usize,
    poses: String,
    goal_to_result_s: Spread,
    detections_after_perception_s: Spread,
    mean_perceive_s: f64,
    mean_plan_s: f64,
    mean_execute_s: f64,
}

fn goal() -> PickGoal {
    PickGoal {
        object_name: "any".into(),
        max_attempts: 1,
        plan_only: false,
        time_limit: 0.0,
    }
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let config = load_yaml::<ServerConfig>(&args.config)?;
    let WorldConfig::Sim(sim) = &config.world else {
        bail!("{}: world.mode must be sim", args.config.display());
    };
    let poses = format!("{:?}", sim.poses).to_lowercase();
    let domain = args.domain_id;
    let make_pipeline = super::serve::world_pipeline(&config);
    let _server =
        NodeThread::spawn(config.clone(), domain, make_pipeline).context("starting the server")?;
    let mut node = new_node("/bench", "pick_bench", domain)?;
    let mut client = PickClient::new(
        &mut node,
        &config.node.action,
        config.ros.service_mapping.for_client(),
    )?;
    let detections_name = private_topic(&config, DETECTIONS);
    let topic = node
        .create_topic(
            &Name::parse(&detections_name).map_err(|e| anyhow::anyhow!("{e:?}"))?,
            MessageTypeName::new("vision_msgs", "Detection3DArray"),
            &QosProfile::publisher_default(),
        )
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    let detections = node
        .create_subscription::<Detection3DArray>(&topic, None)
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    let spinner = spin(&mut node)?;
    let wait = Duration::from_secs(120);
    let delays = RefCell::new(Vec::new());
    let bar = indicatif::ProgressBar::new(args.goals as u64);
    let work = async {
        client.wait_for_server(&node, wait).await?;
        until_matched(|| detections.wait_for_publisher(&node)).await;
        // Arrival minus stamp: the stamp is the moment the perception result was made.
        let listen = async {
            let stream = detections.async_stream();
            futures::pin_mut!(stream);
            while let Some(Ok((array, _))) = stream.next().await {
                let stamp = SystemTime::UNIX_EPOCH
                    + Duration::from_nanos(
                        u64::try_from(array.header.stamp.to_nanos()).unwrap_or(0),
                    );
                if let Ok(delay) = SystemTime::now().duration_since(stamp) {
                    delays.borrow_mut().push(delay.as_secs_f64());
                }
            }
        };
        let goals = async {
            client.pick(goal(), wait, |_| false).await?;
            delays.borrow_mut().clear();
            let mut times = Vec::new();
            let mut results = Vec::new();
            for _ in 0..args.goals {
                let sent = Instant::now();
                let outcome = client.pick(goal(), wait, |_| false).await?;
                times.push(sent.elapsed().as_secs_f64());
                results.push(outcome);
                bar.inc(1);
            }
            // The last look's detections may still be in flight.
            smol::Timer::after(Duration::from_millis(200)).await;
            anyhow::Ok((times, results))
        };
        futures::pin_mut!(listen);
        let (times, results) = smol::future::or(goals, async {
            listen.await;
            bail!("the detections stream ended")
        })
        .await?;
        anyhow::Ok((times, results))
    };
    let (times, results) = smol::block_on(smol::future::or(work, async {
        spinner.await;
        bail!("the client node stopped")
    }))?;
    bar.finish_and_clear();
    let mut succeeded = 0;
    let (mut perceive, mut plan, mut execute) = (0.0, 0.0, 0.0);
    for outcome in &results {
        let PickOutcome::Finished { status, result, .. } = outcome else {
            bail!("a goal was rejected: {outcome:?}");
        };
        succeeded += usize::from(*status == GoalStatusEnum::Succeeded);
        perceive += result.timings.perceive;
        plan += result.timings.plan;
        execute += result.timings.execute;
    }
    let n = results.len().max(1) as f64;
    let report = Report {
        goals: results.len(),
        succeeded,
        poses,
        goal_to_result_s: Spread::of(times),
        detections_after_perception_s: Spread::of(delays.into_inner()),
        mean_perceive_s: perceive / n,
        mean_plan_s: plan / n,
        mean_execute_s: execute / n,
    };
    let g = &report.goal_to_result_s;
    println!(
        "goal → result, {} plan-and-execute goals (sim, {} poses): p50 {:.3} s, p99 {:.3} s, max {:.3} s; {} succeeded",
        report.goals, report.poses, g.p50, g.p99, g.max, report.succeeded
    );
    println!(
        "  per goal: perceive {:.3} s, plan {:.3} s, execute {:.3} s (means)",
        report.mean_perceive_s, report.mean_plan_s, report.mean_execute_s
    );
    let d = &report.detections_after_perception_s;
    println!(
        "detections on {detections_name} after the perception result ({} looks): p50 {:.1} ms, p99 {:.1} ms, max {:.1} ms",
        d.count,
        d.p50 * 1e3,
        d.p99 * 1e3,
        d.max * 1e3
    );
    if let Some(path) = &args.json {
        super::write_json(path, &report)?;
    }
    Ok(())
}
