//! The node itself: a DDS participant on the configured domain and a ROS 2 node on it.

use ros2_client::{Context, ContextOptions, Node, NodeName, NodeOptions};

use super::config::ServerConfig;
use super::server::ServeError;

/// Creates a context on `domain_id` and the node named in the config. The node's spinner
/// (ROS graph discovery, parameter services) must be driven: see [`spin`].
pub fn create_node(config: &ServerConfig, domain_id: u16) -> Result<Node, ServeError> {
    new_node(&config.node.namespace, &config.node.name, domain_id)
}

/// A node with its own participant on `domain_id` (also what test clients use).
pub fn new_node(namespace: &str, name: &str, domain_id: u16) -> Result<Node, ServeError> {
    let context = Context::with_options(ContextOptions::new().domain_id(domain_id)).map_err(|e| {
        ServeError::Create {
            what: format!("a DDS participant on domain {domain_id}"),
            message: format!("{e:?}"),
        }
    })?;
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
