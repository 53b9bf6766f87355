//! One `densegrasp serve` process with the shipped config (sim mode, oracle poses), its
//! traffic on loopback only (ROS_LOCALHOST_ONLY=1), driven in turn by clients of every request
//! convention it must tell apart:
//! - an independent Python client on Cyclone DDS in `rmw_cyclonedds_cpp`'s convention (its own
//!   types from the interface files: `tests/interop/cyclone_pick_client.py`);
//! - a Rust client on RustDDS in `rmw_fastrtps_cpp`'s convention (plain payload, the reply
//!   reader named in `related_sample_identity`): the Python API cannot set that inline QoS;
//! - ros2-client clients of both its mappings.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

mod serve_support;

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use densegrasp::serve::msgs::{CancelGoalRequest, PickGoal, PickResult};
use densegrasp::serve::{spin, ErrorCode, PickClient, PickOutcome};
use ros2_client::action::{
    GetResultRequest, GetResultResponse, GoalId, GoalInfo, GoalStatusEnum, SendGoalRequest,
    SendGoalResponse,
};
use ros2_client::action_msgs::{CancelGoalResponse, CancelGoalResponseEnum};
use ros2_client::builtin_interfaces::Time;
use ros2_client::dds::rustdds::no_key::{DataWriterCdr, SimpleDataReaderCdr};
use ros2_client::dds::rustdds::rpc::SampleIdentity;
use ros2_client::dds::rustdds::{policy, RTPSEntity};
use ros2_client::dds::rustdds::{
    DataReaderStatus, DataWriterStatus, DomainParticipant, QosPolicies, QosPolicyBuilder,
    SequenceNumber, StatusEvented, TopicKind, WriteOptionsBuilder,
};
use ros2_client::ServiceMapping;
use serde::de::DeserializeOwned;
use serde::Serialize;
use serve_support::{loopback_node, loopback_participant, root, ServerProcess};

const DOMAIN: u16 = 77;
/// Goals render and plan on a debug build.
const WAIT: Duration = Duration::from_secs(240);

/// ROS 2's service QoS: reliable, volatile, keep last 10.
fn service_qos() -> QosPolicies {
    QosPolicyBuilder::new()
        .reliability(policy::Reliability::Reliable {
            max_blocking_time: ros2_client::dds::rustdds::Duration::from_millis(100),
        })
        .durability(policy::Durability::Volatile)
        .history(policy::History::KeepLast { depth: 10 })
        .build()
}

/// A service client as `rmw_fastrtps_cpp` writes one: the request payload alone, with the
/// client's reply reader in its `related_sample_identity` (sequence number unknown); a reply is
/// this client's when its `related_sample_identity` names that reader (or the request writer)
/// and the request's sequence number.
struct FastDdsService<Req: Serialize, Resp> {
    requests: DataWriterCdr<Req>,
    replies: SimpleDataReaderCdr<Resp>,
}

impl<Req: Serialize, Resp: DeserializeOwned + 'static> FastDdsService<Req, Resp> {
    fn new(participant: &DomainParticipant, service: &str, type_prefix: &str) -> Self {
        let qos = service_qos();
        let topic = |name: String, type_name: String| {
            participant
                .create_topic(name, type_name, &qos, TopicKind::NoKey)
                .unwrap()
        };
        let base = format!("densegrasp/pick/_action/{service}");
        let rq = topic(
            format!("rq/{base}Request"),
            format!("{type_prefix}_Request_"),
        );
        let rr = topic(
            format!("rr/{base}Reply"),
            format!("{type_prefix}_Response_"),
        );
        let requests = participant
            .create_publisher(&qos)
            .unwrap()
            .create_datawriter_no_key_cdr(&rq, Some(qos.clone()))
            .unwrap();
        let replies = participant
            .create_subscriber(&qos)
            .unwrap()
            .create_simple_datareader_no_key(&rr, Some(qos.clone()))
            .unwrap();
        FastDdsService { requests, replies }
    }

    /// Until the server's request reader and reply writer are matched.
    fn wait_for_server(&self, wait: Duration) {
        let started = Instant::now();
        let (mut writer, mut reader) = (false, false);
        while !(writer && reader) {
            assert!(
                started.elapsed() < wait,
                "the server's service was not matched"
            );
            while let Some(status) = self.requests.try_recv_status() {
                writer |= matches!(status, DataWriterStatus::PublicationMatched { .. });
            }
            while let Some(status) = self.replies.try_recv_status() {
                reader |= matches!(status, DataReaderStatus::SubscriptionMatched { .. });
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    fn call(&self, request: Req, wait: Duration) -> Resp {
        let reader = self.replies.guid();
        let named = SampleIdentity {
            writer_guid: reader,
            sequence_number: SequenceNumber::UNKNOWN,
        };
        let options = WriteOptionsBuilder::new()
            .related_sample_identity(named)
            .build();
        let sent = self
            .requests
            .write_with_options(request, options)
            .map_err(|e| e.to_string())
            .unwrap();
        let started = Instant::now();
        loop {
            assert!(started.elapsed() < wait, "no reply within {wait:?}");
            self.replies.drain_read_notifications();
            match self.replies.try_take_one() {
                Ok(Some(reply)) => {
                    let ours = reply.related_sample_identity().is_some_and(|r| {
                        (r.writer_guid == reader || r.writer_guid == self.requests.guid())
                            && r.sequence_number == sent.sequence_number
                    });
                    if ours {
                        return reply.into_value();
                    }
                }
                // A reply in another convention that does not decode: not ours.
                Err(_) => {}
                Ok(None) => std::thread::sleep(Duration::from_millis(2)),
            }
        }
    }
}

struct FastDdsPickClient {
    goals: FastDdsService<SendGoalRequest<PickGoal>, SendGoalResponse>,
    results: FastDdsService<GetResultRequest, GetResultResponse<PickResult>>,
    cancels: FastDdsService<CancelGoalRequest, CancelGoalResponse>,
}

impl FastDdsPickClient {
    fn new(participant: &DomainParticipant) -> Self {
        let action = "densegrasp_msgs::action::dds_::Pick";
        FastDdsPickClient {
            goals: FastDdsService::new(participant, "send_goal", &format!("{action}_SendGoal")),
            results: FastDdsService::new(participant, "get_result", &format!("{action}_GetResult")),
            cancels: FastDdsService::new(
                participant,
                "cancel_goal",
                "action_msgs::srv::dds_::CancelGoal",
            ),
        }
    }

    fn send(&self, goal: PickGoal) -> (GoalId, bool) {
        let goal_id = GoalId::new_random();
        let response = self.goals.call(SendGoalRequest { goal_id, goal }, WAIT);
        (goal_id, response.accepted)
    }

    fn result(&self, goal_id: GoalId) -> (GoalStatusEnum, PickResult) {
        let response = self.results.call(GetResultRequest { goal_id }, WAIT);
        (response.status, response.result)
    }
}

fn pick(object: &str, plan_only: bool) -> PickGoal {
    PickGoal {
        object_name: object.into(),
        max_attempts: 1,
        plan_only,
        time_limit: 300.0,
    }
}

fn python() -> std::path::PathBuf {
    let python = root().join(".venv/bin/python");
    assert!(
        python.is_file(),
        "{} is missing: run scripts/setup-python.sh",
        python.display()
    );
    python
}

fn cyclone_client(log: &Path) {
    let interop = root().join("tests/interop");
    let config = interop.join("cyclonedds-loopback.xml");
    let out = Command::new(python())
        .arg(interop.join("cyclone_pick_client.py"))
        .args(["--domain", &DOMAIN.to_string(), "--timeout", "240"])
        .env("CYCLONEDDS_URI", format!("file://{}", config.display()))
        .current_dir(&interop)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    println!("{text}{}", String::from_utf8_lossy(&out.stderr));
    assert!(
        out.status.success(),
        "the Cyclone DDS client failed (server log: {})",
        log.display()
    );
    assert!(text.contains("all checks passed"));
}

fn fast_dds_client(participant: &DomainParticipant) {
    let client = FastDdsPickClient::new(participant);
    client.goals.wait_for_server(WAIT);
    client.results.wait_for_server(WAIT);
    client.cancels.wait_for_server(WAIT);
    std::thread::sleep(Duration::from_millis(300));
    // A plan-only goal for the bottle, still on the table: the Python client canceled its goal.
    let (bottle, accepted) = client.send(pick("006_mustard_bottle", true));
    assert!(accepted);
    let (status, result) = client.result(bottle);
    assert_eq!(status, GoalStatusEnum::Succeeded, "{}", result.message);
    assert_eq!(result.object_name, "006_mustard_bottle");
    // A goal canceled as soon as it is accepted.
    let (bleach, accepted) = client.send(pick("021_bleach_cleanser", false));
    assert!(accepted);
    let cancel = client.cancels.call(
        CancelGoalRequest {
            goal_info: GoalInfo {
                goal_id: bleach,
                stamp: Time::ZERO,
            },
        },
        WAIT,
    );
    assert_eq!(cancel.return_code, CancelGoalResponseEnum::None);
    assert_eq!(cancel.goals_canceling.len(), 1);
    assert_eq!(cancel.goals_canceling[0].goal_id, bleach);
    let (status, result) = client.result(bleach);
    assert_eq!(status, GoalStatusEnum::Canceled);
    assert_eq!(result.error_code, ErrorCode::Canceled as u8);
    // Rejected, and an unknown goal's result.
    assert!(!client.send(pick("banana", false)).1);
    let (status, result) = client.result(GoalId::new_random());
    assert_eq!(status, GoalStatusEnum::Unknown);
    assert_eq!(result, PickResult::default());
}

fn ros2_client_clients() {
    let mut node = loopback_node(DOMAIN, "interop_client");
    let mut enhanced =
        PickClient::new(&mut node, "/densegrasp/pick", ServiceMapping::Enhanced).unwrap();
    let mut cyclone =
        PickClient::new(&mut node, "/densegrasp/pick", ServiceMapping::Cyclone).unwrap();
    let spinner = spin(&mut node).unwrap();
    let work = async {
        let mut outcomes = Vec::new();
        for client in [&mut enhanced, &mut cyclone] {
            client.wait_for_server(&node, WAIT).await.unwrap();
            outcomes.push(
                client
                    .pick(pick("any", true), WAIT, |_| false)
                    .await
                    .unwrap(),
            );
        }
        outcomes
    };
    let outcomes = smol::block_on(smol::future::or(work, async {
        spinner.await;
        unreachable!("the spinner ends only when the node stops")
    }));
    for outcome in outcomes {
        match outcome {
            PickOutcome::Finished { status, result, .. } => {
                assert_eq!(status, GoalStatusEnum::Succeeded, "{}", result.message)
            }
            other => panic!("{other:?}"),
        }
    }
}

/// The log without its ANSI colour sequences (ESC … m).
fn without_colours(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut escaped = false;
    for c in text.chars() {
        match (escaped, c) {
            (false, '\u{1b}') => escaped = true,
            (false, c) => out.push(c),
            (true, 'm') => escaped = false,
            (true, _) => {}
        }
    }
    out
}

#[test]
fn one_server_with_the_shipped_config_serves_every_request_convention() {
    let python = python();
    let has_cyclonedds = Command::new(&python)
        .args(["-c", "import cyclonedds"])
        .status()
        .unwrap()
        .success();
    assert!(
        has_cyclonedds,
        "the venv lacks the cyclonedds package: run scripts/setup-python.sh"
    );
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("server.log");
    let _server = ServerProcess::spawn(
        DOMAIN,
        &[
            ("ROS_LOCALHOST_ONLY", "1"),
            ("RUST_LOG", "info,rustdds=error,ros2_client=warn,k=warn"),
        ],
        Some(&log),
    );
    cyclone_client(&log);
    fast_dds_client(&loopback_participant(DOMAIN));
    ros2_client_clients();
    // The server told the conventions apart from the requests themselves.
    let text = without_colours(&std::fs::read_to_string(&log).unwrap());
    let accepted = |convention: &str| {
        text.lines()
            .filter(|l| {
                l.contains("goal accepted") && l.contains(&format!("convention={convention}"))
            })
            .count()
    };
    assert_eq!(accepted("CycloneHeader"), 2 + 1, "{text}");
    assert_eq!(accepted("Plain"), 2 + 1, "{text}");
}
