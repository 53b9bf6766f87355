//! The node itself: a DDS participant on the configured domain and a ROS 2 node on it.

use std::future::Future;
use std::net::Ipv4Addr;
use std::time::Duration;

use ros2_client::dds::rustdds::DomainParticipantBuilder;
use ros2_client::{Context, Node, NodeName, NodeOptions};

use super::config::ServerConfig;
use super::error::ServeError;
use super::pipeline::PickPipeline;
use super::server::PickServer;

/// Whether ROS 2's environment asks to keep discovery on this host:
/// `ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST` (Jazzy), else `ROS_LOCALHOST_ONLY=1` (Humble).
fn localhost_only(range: Option<&str>, localhost_only: Option<&str>) -> bool {
    match range.map(str::trim).filter(|r| !r.is_empty()) {
        Some(range) => range.eq_ignore_ascii_case("LOCALHOST"),
        None => localhost_only.map(str::trim) == Some("1"),
    }
}

/// A DDS participant on `domain_id` (on the loopback interface only when the environment
/// asks for it, as ROS 2 nodes do) and its ros2-client context.
pub fn new_context(domain_id: u16) -> Result<Context, ServeError> {
    let create = |e: &dyn std::fmt::Debug| ServeError::Create {
        what: format!("a DDS participant on domain {domain_id}"),
        message: format!("{e:?}"),
    };
    let env = |name: &str| std::env::var(name).ok();
    let mut participant = DomainParticipantBuilder::new(domain_id);
    if localhost_only(
        env("ROS_AUTOMATIC_DISCOVERY_RANGE").as_deref(),
        env("ROS_LOCALHOST_ONLY").as_deref(),
    ) {
        participant = participant.with_only_networks([Ipv4Addr::LOCALHOST]);
    }
    let participant = participant.build().map_err(|e| create(&e))?;
    Context::from_domain_participant(participant).map_err(|e| create(&e))
}

/// The node `namespace`/`name` on `context`. Its spinner (ROS graph discovery, parameter
/// services) must be driven: see [`spin`].
pub fn node_on(context: &Context, namespace: &str, name: &str) -> Result<Node, ServeError> {
    let node_name = NodeName::new(namespace, name).map_err(|e| ServeError::Create {
        what: format!("node name `{namespace}` `{name}`"),
        message: format!("{e:?}"),
    })?;
    context
        .new_node(node_name, NodeOptions::new().enable_rosout(true))
        .map_err(|e| ServeError::Create {
            what: format!("node `{name}`"),
            message: format!("{e:?}"),
        })
}

/// A node with its own participant on `domain_id` (what clients use).
pub fn new_node(namespace: &str, name: &str, domain_id: u16) -> Result<Node, ServeError> {
    node_on(&new_context(domain_id)?, namespace, name)
}

/// The node's spinner as a future to run beside the server.
pub fn spin(node: &mut Node) -> Result<impl std::future::Future<Output = ()>, ServeError> {
    let spinner = node.spinner().map_err(|e| ServeError::Create {
        what: "the node spinner".into(),
        message: format!("{e:?}"),
    })?;
    Ok(async move {
        if let Err(e) = spinner.spin().await {
            tracing::warn!("node spinner stopped: {e:?}");
        }
    })
}

/// How often `until_matched` creates its match waits afresh.
const MATCH_RECHECK: Duration = Duration::from_millis(250);

/// Resolves once the match waits that `waits` creates do. ros2-client's waits (`wait_for_service`,
/// `wait_for_publisher`, …) look at the node's match table when created and afterwards only when
/// a remote entity is declared, so a match recorded after the last declaration would never wake
/// them; they are created afresh every `MATCH_RECHECK`.
pub async fn until_matched<F: Future<Output = ()>>(mut waits: impl FnMut() -> F) {
    loop {
        let matched = async {
            waits().await;
            true
        };
        let recheck = async {
            smol::Timer::after(MATCH_RECHECK).await;
            false
        };
        if smol::future::or(matched, recheck).await {
            return;
        }
    }
}

/// Builds the world source once the node exists (topics mode needs it for its subscriptions).
pub type MakePipeline =
    Box<dyn FnOnce(&mut Node) -> Result<Box<dyn PickPipeline>, ServeError> + Send>;

/// Runs the node on this thread: creates it, the pipeline and the server, calls `ready`, then
/// serves until `stop` resolves.
pub fn run_node(
    config: &ServerConfig,
    domain_id: u16,
    make_pipeline: MakePipeline,
    ready: impl FnOnce(),
    stop: impl std::future::Future<Output = ()>,
) -> Result<(), ServeError> {
    let context = new_context(domain_id)?;
    let mut node = node_on(&context, &config.node.namespace, &config.node.name)?;
    let pipeline = make_pipeline(&mut node)?;
    let server = PickServer::new(&mut node, &context.domain_participant(), config, pipeline)?;
    let spinner = spin(&mut node)?;
    ready();
    smol::block_on(smol::future::or(
        stop,
        smol::future::or(server.serve(), spinner),
    ));
    node.stop_spinner();
    Ok(())
}

/// A node serving on its own thread; dropping it stops and joins the thread.
pub struct NodeThread {
    stop: Option<smol::channel::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl NodeThread {
    /// Starts the node and returns once it serves (or failed to start).
    pub fn spawn(
        config: ServerConfig,
        domain_id: u16,
        make_pipeline: MakePipeline,
    ) -> Result<Self, ServeError> {
        let (stop, stopped) = smol::channel::bounded::<()>(1);
        let (started, start) = std::sync::mpsc::channel();
        let thread = std::thread::Builder::new()
            .name("pick-node".into())
            .spawn(move || {
                let failed = started.clone();
                let outcome = run_node(
                    &config,
                    domain_id,
                    make_pipeline,
                    move || {
                        let _ = started.send(Ok(()));
                    },
                    async move {
                        let _ = stopped.recv().await;
                    },
                );
                if let Err(e) = outcome {
                    let _ = failed.send(Err(e));
                }
            })
            .map_err(|e| ServeError::Create {
                what: "the node thread".into(),
                message: e.to_string(),
            })?;
        let thread = NodeThread {
            stop: Some(stop),
            thread: Some(thread),
        };
        match start.recv() {
            Ok(Ok(())) => Ok(thread),
            Ok(Err(e)) => Err(e),
            Err(_) => Err(ServeError::Create {
                what: "the node thread".into(),
                message: "exited before serving".into(),
            }),
        }
    }
}

impl Drop for NodeThread {
    fn drop(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.try_send(());
        }
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::localhost_only;

    #[test]
    fn the_discovery_range_decides_before_the_humble_switch() {
        assert!(localhost_only(Some("LOCALHOST"), None));
        assert!(localhost_only(Some("localhost"), Some("0")));
        assert!(!localhost_only(Some("SUBNET"), Some("1")));
        assert!(localhost_only(None, Some("1")));
        assert!(localhost_only(Some(""), Some("1")));
        assert!(!localhost_only(None, Some("0")));
        assert!(!localhost_only(None, None));
    }
}
