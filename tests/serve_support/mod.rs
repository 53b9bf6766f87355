//! Shared by the serve_* tests: a scripted pipeline (known poses, set stage times and
//! failures), sim mode as shipped, the shipped config, and a rig of server thread + client
//! node on one DDS domain.
// Each test binary uses a different subset of these helpers.
#![allow(dead_code)]

use densegrasp_core::config::load_yaml;
use std::future::Future;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::Arc;
use std::time::Duration;

use densegrasp::serve::msgs::{PickFeedback, PickGoal, PickResult};
use densegrasp::serve::SimPipeline;
use densegrasp::serve::{new_node, node_on, spin, MakePipeline, NodeThread};
use densegrasp::serve::{BusyPolicy, ServerConfig, WorldConfig};
use densegrasp::serve::{
    Detection, Detections, Estimated, GraspPlan, MotionStep, Perceived, Perception, PickPipeline,
    StageError, StageResult, Target,
};
use densegrasp::serve::{ErrorCode, Stage};
use densegrasp::serve::{PickClient, PickOutcome};
use densegrasp_core::Aabb;
use nalgebra::{Isometry3, Point3, Vector3};
use ros2_client::action::GoalStatusEnum;
use ros2_client::dds::rustdds::{DomainParticipant, DomainParticipantBuilder};
use ros2_client::{Context, Node, ServiceMapping};
use sim_harness::protocol::{PoseSourceKind, ProtocolConfig};

pub const WAIT: Duration = Duration::from_secs(10);

/// `densegrasp serve` as its own process with the shipped config on `domain`, run from the
/// repository root; killed however the test ends.
pub struct ServerProcess(std::process::Child);

impl ServerProcess {
    /// `env` is added to the process's environment; its log goes to `log` (or nowhere).
    pub fn spawn(domain: u16, env: &[(&str, &str)], log: Option<&std::path::Path>) -> Self {
        let stderr = match log {
            Some(path) => std::process::Stdio::from(std::fs::File::create(path).unwrap()),
            None => std::process::Stdio::null(),
        };
        let child = std::process::Command::new(env!("CARGO_BIN_EXE_densegrasp"))
            .args(["serve", "--config", "configs/server.yaml"])
            .args(["--domain-id", &domain.to_string()])
            .current_dir(root())
            .envs(env.iter().copied())
            .stdin(std::process::Stdio::null())
            .stderr(stderr)
            .spawn()
            .expect("densegrasp serve starts");
        ServerProcess(child)
    }

    /// Whether the process still runs (it has not crashed or exited).
    pub fn is_running(&mut self) -> bool {
        self.0.try_wait().unwrap().is_none()
    }

    /// The process's resident memory, KiB.
    pub fn rss_kib(&self) -> u64 {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.0.id())).unwrap();
        status
            .lines()
            .find_map(|l| l.strip_prefix("VmRSS:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
            .unwrap()
    }
}

impl Drop for ServerProcess {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A participant on 127.0.0.1 alone, as `ROS_LOCALHOST_ONLY=1` makes the server's.
pub fn loopback_participant(domain: u16) -> DomainParticipant {
    DomainParticipantBuilder::new(domain)
        .with_only_networks([std::net::Ipv4Addr::LOCALHOST])
        .build()
        .unwrap()
}

/// A client node on its own loopback participant.
pub fn loopback_node(domain: u16, name: &str) -> Node {
    let context = Context::from_domain_participant(loopback_participant(domain)).unwrap();
    node_on(&context, "/test", name).unwrap()
}
/// For the server to come up: sim and topics mode load models and build the planner first.
pub const SERVER_WAIT: Duration = Duration::from_secs(60);

/// Known pose of the scripted object and the grasp's offset from it.
pub fn object_pose() -> Isometry3<f64> {
    Isometry3::new(
        Vector3::new(0.05, -0.02, 0.61),
        Vector3::new(0.2, -0.4, 1.1),
    )
}
/// 4 mm and 2° isotropic, with x correlated with the rotation about y (1e-5 m·rad): an entry
/// off the diagonal shows where row-major puts it.
pub fn object_uncertainty() -> densegrasp_core::PoseUncertainty {
    let mut u = densegrasp_core::PoseUncertainty::isotropic(0.004, 2.0_f64.to_radians());
    u.covariance[(0, 4)] = 1e-5;
    u.covariance[(4, 0)] = 1e-5;
    u
}
pub fn grasp_offset() -> Isometry3<f64> {
    Isometry3::new(Vector3::new(0.0, 0.0, -0.12), Vector3::zeros())
}
pub const SCORE: f64 = 0.75;
pub const OBJECTS: [&str; 2] = ["011_banana", "021_bleach_cleanser"];

/// A pipeline with set stage durations whose first `failed_verifies` verify calls fail.
pub struct Scripted {
    stage_time: Duration,
    failed_verifies: Arc<AtomicU32>,
}

impl Scripted {
    pub fn boxed(stage_time: Duration, failed_verifies: u32) -> Box<dyn PickPipeline> {
        Box::new(Scripted {
            stage_time,
            failed_verifies: Arc::new(AtomicU32::new(failed_verifies)),
        })
    }
}

impl PickPipeline for Scripted {
    fn object_names(&self) -> Vec<String> {
        OBJECTS.map(String::from).to_vec()
    }
    fn perceive(&mut self, target: &Target) -> Perceived {
        std::thread::sleep(self.stage_time);
        let name = match target {
            Target::Named(name) => name.clone(),
            Target::Any => OBJECTS[0].to_owned(),
        };
        let estimated = only(Perception {
            object_name: name,
            object_pose: object_pose(),
            uncertainty: object_uncertainty(),
            confidence: 0.9,
        });
        Perceived {
            detections: Some(Detections {
                stamp: std::time::SystemTime::now(),
                objects: estimated.objects,
            }),
            target: estimated.target,
        }
    }
    fn plan(&mut self, perception: &Perception) -> StageResult<GraspPlan> {
        std::thread::sleep(self.stage_time);
        Ok(GraspPlan {
            grasp_pose: perception.object_pose * grasp_offset(),
            score: SCORE,
            motion: None,
        })
    }
    fn execute(&mut self, _: &GraspPlan, _: MotionStep) -> StageResult<()> {
        std::thread::sleep(self.stage_time);
        Ok(())
    }
    fn verify(&mut self, _: &GraspPlan) -> StageResult<()> {
        std::thread::sleep(self.stage_time);
        let left = self.failed_verifies.load(Ordering::SeqCst);
        if left > 0 {
            self.failed_verifies.store(left - 1, Ordering::SeqCst);
            return Err(StageError::new(
                ErrorCode::GraspFailed,
                "object slipped during the lift",
            ));
        }
        Ok(())
    }
}

/// The box the scripted objects have: 10 cm across.
pub fn scripted_bounds() -> Aabb {
    Aabb {
        min: Point3::new(-0.05, -0.05, -0.05),
        max: Point3::new(0.05, 0.05, 0.05),
    }
}

/// An estimate that found one object, the target.
pub fn only(perception: Perception) -> Estimated {
    Estimated {
        objects: vec![Detection {
            object_name: perception.object_name.clone(),
            pose: perception.object_pose,
            score: perception.confidence,
            uncertainty: perception.uncertainty,
            bounds: scripted_bounds(),
        }],
        target: Ok(perception),
    }
}

pub fn config(policy: BusyPolicy) -> ServerConfig {
    let mut config = load_yaml::<ServerConfig>(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/server.yaml"
    )))
    .unwrap();
    config.goals.busy_policy = policy;
    config.goals.result_timeout = 60.0;
    config
}

/// The repository root: relative paths in the configs start there.
pub fn root() -> &'static std::path::Path {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The shipped simulated world (`configs/protocol.yaml`).
pub fn protocol_config() -> ProtocolConfig {
    load_yaml::<ProtocolConfig>(&root().join("configs/protocol.yaml")).unwrap()
}

/// Sim mode as the shipped server config sets it up, with `poses` as the pose source and
/// the estimated poses published on the config's `pose_topic`.
pub fn sim_pipeline(poses: PoseSourceKind, protocol: ProtocolConfig) -> MakePipeline {
    let config = config(BusyPolicy::Reject);
    let WorldConfig::Sim(mut sim) = config.world else {
        panic!("the shipped server config is in sim mode");
    };
    sim.poses = poses;
    let camera_frame = config.frames.camera;
    Box::new(move |node| {
        let pipeline = SimPipeline::new(&sim, protocol, root())
            .unwrap()
            .publish_poses(node, &sim, &camera_frame)?;
        Ok(Box::new(pipeline))
    })
}

/// Server on its own thread and a client node, both on `domain`.
pub struct Rig {
    _server: Option<NodeThread>,
    pub node: Node,
    pub client: PickClient,
    config: ServerConfig,
}

pub fn rig(domain: u16, config: ServerConfig, pipeline: Box<dyn PickPipeline>) -> Rig {
    rig_with(domain, config, Box::new(move |_| Ok(pipeline)))
}

/// A rig whose pipeline is built on the server's node (topics mode).
pub fn rig_with(domain: u16, config: ServerConfig, make_pipeline: MakePipeline) -> Rig {
    let server = NodeThread::spawn(config.clone(), domain, make_pipeline).unwrap();
    Rig {
        _server: Some(server),
        ..client_rig(domain, &config)
    }
}

/// A client for a server elsewhere (another process).
pub fn client_rig(domain: u16, config: &ServerConfig) -> Rig {
    let mut node = new_node("/test", "pick_client", domain).unwrap();
    let client = new_client(&mut node, config);
    Rig {
        _server: None,
        node,
        client,
        config: config.clone(),
    }
}

fn new_client(node: &mut Node, config: &ServerConfig) -> PickClient {
    PickClient::new(
        node,
        &config.node.action,
        config.ros.service_mapping.for_client(),
    )
    .unwrap()
}

impl Rig {
    /// Runs `work` with the client node's spinner beside it.
    pub fn run<T>(&mut self, work: impl AsyncFnOnce(&mut PickClient, &Node) -> T) -> T {
        let spinner = spin(&mut self.node).unwrap();
        let (client, node) = (&mut self.client, &self.node);
        beside_spinner(spinner, async {
            client.wait_for_server(node, SERVER_WAIT).await.unwrap();
            work(client, node).await
        })
    }

    /// Runs `work` with a second client on the same node: two goals in flight at once need
    /// two clients (a client follows one goal at a time).
    pub fn run_pair<T>(
        &mut self,
        work: impl AsyncFnOnce(&mut PickClient, &mut PickClient) -> T,
    ) -> T {
        let mapping = self.config.ros.service_mapping.for_client();
        self.run_pair_mapped(mapping, work)
    }

    /// [`Rig::run_pair`] with the second client speaking `mapping`.
    pub fn run_pair_mapped<T>(
        &mut self,
        mapping: ServiceMapping,
        work: impl AsyncFnOnce(&mut PickClient, &mut PickClient) -> T,
    ) -> T {
        let mut second =
            PickClient::new(&mut self.node, &self.config.node.action, mapping).unwrap();
        let spinner = spin(&mut self.node).unwrap();
        let (first, node) = (&mut self.client, &self.node);
        beside_spinner(spinner, async {
            let (a, b) = futures::join!(
                first.wait_for_server(node, SERVER_WAIT),
                second.wait_for_server(node, SERVER_WAIT)
            );
            a.and(b).unwrap();
            work(first, &mut second).await
        })
    }
}

fn beside_spinner<T>(spinner: impl Future<Output = ()>, work: impl Future<Output = T>) -> T {
    smol::block_on(smol::future::or(work, async {
        spinner.await;
        unreachable!("the spinner ends only when the node stops")
    }))
}

pub fn goal(name: &str) -> PickGoal {
    PickGoal {
        object_name: name.into(),
        max_attempts: 0,
        plan_only: false,
        time_limit: 0.0,
    }
}

pub fn finished(outcome: PickOutcome) -> (GoalStatusEnum, PickResult, Vec<PickFeedback>) {
    match outcome {
        PickOutcome::Finished {
            status,
            result,
            feedback,
            ..
        } => (status, *result, feedback),
        PickOutcome::Rejected(r) => panic!("goal rejected: {r:?}"),
    }
}

pub fn stages(feedback: &[PickFeedback]) -> Vec<(u32, Stage)> {
    feedback
        .iter()
        .map(|f| (f.attempt, Stage::from_u8(f.stage).expect("a known stage")))
        .collect()
}
