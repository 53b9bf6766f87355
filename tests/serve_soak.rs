//! Soak: one `densegrasp serve` process (shipped config, sim mode, loopback) under a seeded mix
//! of traffic: valid goals from clients of both request conventions, goals canceled at a
//! random stage, goals sent while another runs (busy_policy reject), malformed payloads on
//! every service, and clients that vanish with their goal running. Afterwards every accepted
//! goal has ended with a result any client can fetch, the status list shows them ended, the
//! server's memory grew by less than 20 MB after the warm-up, it still runs, and the next
//! valid goal succeeds.
//!
//! `cargo test --test serve_soak` runs a short soak; the long one (1,000 items) is
//! `cargo test --release --test serve_soak -- --ignored --nocapture`.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

mod serve_support;

use std::time::{Duration, Instant};

use densegrasp::serve::msgs::{PickGoal, PickResult};
use densegrasp::serve::rpc::{RawAdapter, RawSample};
use densegrasp::serve::{spin, ErrorCode, PickClient, PickOutcome};
use densegrasp_core::mix;
use ros2_client::action::{GoalId, GoalStatusEnum, SendGoalRequest};
use ros2_client::dds::rustdds::no_key::DataWriter;
use ros2_client::dds::rustdds::serialization::to_writer_with_rep_id;
use ros2_client::dds::rustdds::{
    DataWriterStatus, DomainParticipant, QosPolicies, RepresentationIdentifier, StatusEvented,
    TopicKind,
};
use ros2_client::{QosProfile, ServiceMapping};
use serve_support::{loopback_node, loopback_participant, ServerProcess};

/// Any one wait; past it the soak counts as deadlocked.
const WAIT: Duration = Duration::from_secs(60);
const SEED: u64 = 19;
const ACTION: &str = "/densegrasp/pick";
/// What goals ask for: the catalog's objects, or the nearest.
const TARGETS: [&str; 6] = [
    "005_tomato_soup_can",
    "006_mustard_bottle",
    "007_tuna_fish_can",
    "011_banana",
    "021_bleach_cleanser",
    "any",
];

/// What the soak sent and saw.
#[derive(Debug, Default)]
struct Tally {
    items: usize,
    goals: usize,
    accepted: Vec<GoalId>,
    succeeded: usize,
    canceled: usize,
    aborted: usize,
    busy: usize,
    malformed: usize,
    vanished: usize,
    /// The object of the latest plan-only goal that succeeded, while it is still on the
    /// table: the same goal must succeed again (the simulated table only changes by picks).
    plannable: Option<String>,
}

impl Tally {
    fn finished(&mut self, outcome: PickOutcome, plan_only: bool) {
        self.goals += 1;
        match outcome {
            PickOutcome::Finished {
                goal_id,
                status,
                result,
                ..
            } => {
                self.accepted.push(goal_id);
                match status {
                    GoalStatusEnum::Succeeded => {
                        self.succeeded += 1;
                        if plan_only {
                            self.plannable = Some(result.object_name);
                        } else if self.plannable.as_ref() == Some(&result.object_name) {
                            self.plannable = None; // picked: gone from the table
                        }
                    }
                    GoalStatusEnum::Canceled => self.canceled += 1,
                    GoalStatusEnum::Aborted => self.aborted += 1,
                    other => panic!("a goal ended {other:?}"),
                }
            }
            PickOutcome::Rejected(r) => {
                assert_eq!(r.error_code, ErrorCode::Busy as u8, "{r:?}");
                self.busy += 1;
            }
        }
    }
}

fn goal(object: &str, plan_only: bool) -> PickGoal {
    PickGoal {
        object_name: object.into(),
        max_attempts: 1,
        plan_only,
        time_limit: 0.0,
    }
}

/// Raw writers on the action's request topics, for payloads no client would send.
struct Garbage {
    writers: Vec<(DataWriter<RawSample, RawAdapter>, &'static str)>,
    _participant: DomainParticipant,
}

impl Garbage {
    fn new(participant: DomainParticipant) -> Self {
        let qos = QosPolicies::from(&QosProfile::publisher_default());
        let writers = [
            (
                "send_goal",
                "densegrasp_msgs::action::dds_::Pick_SendGoal_Request_",
            ),
            (
                "get_result",
                "densegrasp_msgs::action::dds_::Pick_GetResult_Request_",
            ),
            ("cancel_goal", "action_msgs::srv::dds_::CancelGoal_Request_"),
        ]
        .map(|(service, type_name)| {
            let topic = participant
                .create_topic(
                    format!("rq{ACTION}/_action/{service}Request"),
                    type_name.into(),
                    &qos,
                    TopicKind::NoKey,
                )
                .unwrap();
            let writer = participant
                .create_publisher(&qos)
                .unwrap()
                .create_datawriter_no_key::<RawSample, RawAdapter>(&topic, Some(qos.clone()))
                .unwrap();
            (writer, service)
        });
        Garbage {
            writers: writers.into(),
            _participant: participant,
        }
    }

    fn wait_for_server(&self) {
        let started = Instant::now();
        for (writer, service) in &self.writers {
            while !std::iter::from_fn(|| writer.try_recv_status())
                .any(|s| matches!(s, DataWriterStatus::PublicationMatched { .. }))
            {
                assert!(started.elapsed() < WAIT, "{service} not matched");
                std::thread::sleep(Duration::from_millis(20));
            }
        }
    }

    /// One malformed payload, drawn from `draw`, to one of the services.
    fn send(&self, draw: u64) {
        let bytes = malformed(draw);
        let (writer, _) = &self.writers[(mix(draw, 7) % 3) as usize];
        writer
            .write(
                RawSample {
                    bytes: bytes.into(),
                    encoding: RepresentationIdentifier::CDR_LE,
                },
                None,
            )
            .map_err(|e| e.to_string())
            .unwrap();
    }
}

/// A payload that is not a request: random bytes, a valid goal request cut short, a Cyclone
/// header before random bytes, or a string length far past the end.
fn malformed(draw: u64) -> Vec<u8> {
    let random = |n: usize| -> Vec<u8> { (0..n as u64).map(|i| mix(draw, i) as u8).collect() };
    let len = (mix(draw, 1) % 200) as usize;
    match mix(draw, 2) % 4 {
        0 => random(len),
        1 => {
            let mut valid = Vec::new();
            let request = SendGoalRequest {
                goal_id: GoalId::new_random(),
                goal: goal("011_banana", false),
            };
            to_writer_with_rep_id(&mut valid, &request, RepresentationIdentifier::CDR_LE).unwrap();
            valid.truncate(len % valid.len());
            valid
        }
        2 => {
            let mut header = random(16);
            header.extend(random(len));
            header
        }
        _ => {
            let mut request = random(16);
            request.extend(0xffff_fff0_u32.to_le_bytes());
            request.extend(b"011_banana\0");
            request
        }
    }
}

/// A client on a participant of its own: it discovers the server, sends `goal`, and is gone
/// (node and participant dropped) once the goal is answered, its goal still running. One at a
/// time: on loopback RustDDS announces itself to a host's first 12 participants only.
fn vanish_after_sending(domain: u16, name: &str, goal: PickGoal) -> (GoalId, bool) {
    let mut node = loopback_node(domain, name);
    let mut client = PickClient::new(&mut node, ACTION, ServiceMapping::Cyclone).unwrap();
    let spinner = spin(&mut node).unwrap();
    let work = async {
        client.wait_for_server(&node, WAIT).await.unwrap();
        client.send(goal, WAIT).await.unwrap()
    };
    smol::block_on(smol::future::or(work, async {
        spinner.await;
        unreachable!("the spinner ends only when the node stops")
    }))
}

struct Soak {
    items: usize,
    vanishing: usize,
    domain: u16,
}

struct Outcome {
    tally: Tally,
    rss_warm_kib: u64,
    rss_end_kib: u64,
    took: Duration,
}

fn soak(plan: Soak) -> Outcome {
    let mut server = ServerProcess::spawn(
        plan.domain,
        &[
            ("ROS_LOCALHOST_ONLY", "1"),
            ("RUST_LOG", "warn,rustdds=error"),
        ],
        None,
    );
    let mut node = loopback_node(plan.domain, "soak");
    let mut fast_dds = PickClient::new(&mut node, ACTION, ServiceMapping::Enhanced).unwrap();
    let mut cyclone = PickClient::new(&mut node, ACTION, ServiceMapping::Cyclone).unwrap();
    let garbage = Garbage::new(loopback_participant(plan.domain));
    garbage.wait_for_server();
    let spinner = spin(&mut node).unwrap();
    let warm_up = plan.items / 10;
    let mut tally = Tally::default();
    let mut rss_warm_kib = 0;
    let started = Instant::now();
    let work = async {
        fast_dds.wait_for_server(&node, WAIT).await.unwrap();
        cyclone.wait_for_server(&node, WAIT).await.unwrap();
        let mut vanished = 0;
        for i in 0..plan.items {
            if i == warm_up {
                smol::Timer::after(Duration::from_millis(500)).await;
                rss_warm_kib = server.rss_kib();
            }
            let draw = mix(SEED, i as u64);
            tally.items += 1;
            // Clients vanish at even intervals through the run, each once its goal is
            // accepted; another client then waits for that goal's result.
            if vanished < plan.vanishing
                && i + 1 >= (vanished + 1) * plan.items / (plan.vanishing + 1)
            {
                let (domain, name) = (plan.domain, format!("vanishing_{vanished}"));
                let (goal_id, accepted) =
                    smol::unblock(move || vanish_after_sending(domain, &name, goal("any", false)))
                        .await;
                assert!(accepted, "the server was idle");
                let (status, result) = fast_dds.result_of(goal_id, WAIT).await.unwrap();
                tally.finished(
                    PickOutcome::Finished {
                        goal_id,
                        status,
                        result: Box::new(result),
                        feedback: Vec::new(),
                    },
                    false,
                );
                tally.vanished += 1;
                vanished += 1;
                continue;
            }
            let client = if draw.is_multiple_of(2) {
                &mut fast_dds
            } else {
                &mut cyclone
            };
            let plan_only = mix(draw, 3).is_multiple_of(4);
            let target = TARGETS[(mix(draw, 6) % TARGETS.len() as u64) as usize];
            match mix(draw, 4) % 20 {
                // A valid goal.
                0..=7 => tally.finished(
                    client
                        .pick(goal(target, plan_only), WAIT, |_| false)
                        .await
                        .unwrap(),
                    plan_only,
                ),
                // Canceled at a random stage (or ended before it).
                8..=10 => {
                    let stage = (1 + mix(draw, 5) % 6) as u8;
                    let outcome = client
                        .pick(goal(target, false), WAIT, |f| f.stage >= stage)
                        .await
                        .unwrap();
                    tally.finished(outcome, false);
                }
                // A second goal while the first runs.
                11..=13 => {
                    let (first, second) = futures::join!(
                        fast_dds.pick(goal(target, false), WAIT, |_| false),
                        async {
                            smol::Timer::after(Duration::from_millis(10)).await;
                            cyclone.pick(goal("any", true), WAIT, |_| false).await
                        }
                    );
                    tally.finished(first.unwrap(), false);
                    tally.finished(second.unwrap(), true);
                }
                // Malformed payloads.
                _ => {
                    garbage.send(draw);
                    tally.malformed += 1;
                }
            }
        }
        // Every accepted goal has ended, and any client may fetch its result.
        for id in &tally.accepted {
            let (status, result): (GoalStatusEnum, PickResult) =
                fast_dds.result_of(*id, WAIT).await.unwrap();
            assert!(
                matches!(
                    status,
                    GoalStatusEnum::Succeeded | GoalStatusEnum::Aborted | GoalStatusEnum::Canceled
                ),
                "goal {id:?}: {status:?}"
            );
            assert!(
                !result.message.is_empty(),
                "goal {id:?}: an empty result {result:?}"
            );
        }
        let accepted = tally.accepted.clone();
        fast_dds
            .status_when(WAIT, |list| {
                accepted.iter().all(|id| {
                    list.iter().any(|s| {
                        s.goal_info.goal_id == *id
                            && matches!(
                                s.status,
                                GoalStatusEnum::Succeeded
                                    | GoalStatusEnum::Aborted
                                    | GoalStatusEnum::Canceled
                            )
                    })
                })
            })
            .await
            .unwrap();
        // The next valid goal still succeeds: planning again for the object last planned for.
        // Picks are the only change to the simulated table (a failed grasp leaves the object
        // where it was), so once every object planned for has been picked the table may hold
        // only objects no grasp reaches: then a goal for the nearest one succeeds or gets the
        // table's answer, no grasp.
        let object = tally.plannable.clone().unwrap_or_else(|| "any".to_owned());
        let (status, result, _) = serve_support::finished(
            cyclone
                .pick(goal(&object, true), WAIT, |_| false)
                .await
                .unwrap(),
        );
        let no_grasp = status == GoalStatusEnum::Aborted
            && result.attempts[0].failure_code == ErrorCode::NoGrasp as u8;
        assert!(
            status == GoalStatusEnum::Succeeded || (tally.plannable.is_none() && no_grasp),
            "{object}: {status:?}: {}",
            result.message
        );
        println!(
            "the next valid goal: plan for {object}: {status:?} ({})",
            result.message
        );
    };
    smol::block_on(smol::future::or(work, async {
        spinner.await;
        unreachable!("the spinner ends only when the node stops")
    }));
    let took = started.elapsed();
    assert!(server.is_running(), "the server exited");
    let rss_end_kib = server.rss_kib();
    Outcome {
        tally,
        rss_warm_kib,
        rss_end_kib,
        took,
    }
}

fn check(outcome: &Outcome) {
    let t = &outcome.tally;
    println!(
        "{} items in {:.1} s: {} goals ({} accepted: {} succeeded, {} canceled, {} aborted; {} rejected busy; {} from vanished clients), {} malformed payloads; server RSS {} KiB after warm-up, {} KiB at the end",
        t.items,
        outcome.took.as_secs_f64(),
        t.goals,
        t.accepted.len(),
        t.succeeded,
        t.canceled,
        t.aborted,
        t.busy,
        t.vanished,
        t.malformed,
        outcome.rss_warm_kib,
        outcome.rss_end_kib
    );
    let grown = outcome.rss_end_kib.saturating_sub(outcome.rss_warm_kib);
    assert!(grown < 20 * 1024, "RSS grew by {grown} KiB");
    assert!(
        t.succeeded > 0 && t.malformed > 0 && t.busy + t.canceled > 0,
        "{t:?}"
    );
}

#[test]
fn a_short_soak_leaves_every_goal_ended_and_the_server_serving() {
    let outcome = soak(Soak {
        items: 40,
        vanishing: 2,
        domain: 79,
    });
    check(&outcome);
    assert_eq!(outcome.tally.vanished, 2);
}

#[test]
#[ignore = "two minutes or more: cargo test --release --test serve_soak -- --ignored"]
fn a_thousand_item_soak() {
    let outcome = soak(Soak {
        items: 1000,
        vanishing: 20,
        domain: 80,
    });
    check(&outcome);
}
