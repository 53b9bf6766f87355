//! `configs/server.yaml`: the node's names, DDS interop settings, goal limits and world source.

use std::path::PathBuf;

use densegrasp_core::config::{positive, Validate};
use densegrasp_core::FieldError;

use ros2_client::ServiceMapping;

use super::rpc::{Convention, Policy};
use serde::{Deserialize, Serialize};
use sim_harness::protocol::PoseSourceKind;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServerConfig {
    pub node: NodeConfig,
    pub ros: RosConfig,
    pub goals: GoalLimits,
    /// Frame ids of the published poses.
    pub frames: FrameConfig,
    pub world: WorldConfig,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeConfig {
    pub name: String,
    pub namespace: String,
    /// Fully qualified action name, e.g. `/densegrasp/pick`.
    pub action: String,
}

/// DDS interop: what other ROS 2 nodes must agree on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RosConfig {
    /// The ROS 2 distro the peers run; must match the cargo feature this binary was built with
    /// (`jazzy`, the default, or `humble`).
    pub distro: String,
    /// Request/reply convention of the action's services on DDS, which differs between RMWs:
    /// `auto` tells them apart per request; a named one is the only one read.
    pub service_mapping: ServiceMappingName,
    /// DDS domain; absent: `ROS_DOMAIN_ID`, else 0.
    #[serde(default)]
    pub domain_id: Option<u16>,
}

/// The request/reply convention by name, for YAML (ros2-client's [`ServiceMapping`] names).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ServiceMappingName {
    /// Each request's own: Fast DDS's and Cyclone DDS's side by side.
    Auto,
    /// Fast DDS (`rmw_fastrtps_cpp`) and Connext with `RMW_CONNEXT_REQUEST_REPLY_MAPPING=extended`.
    Enhanced,
    /// The RPC-over-DDS basic mapping.
    Basic,
    /// Cyclone DDS (`rmw_cyclonedds_cpp`).
    Cyclone,
}

impl ServiceMappingName {
    /// How the server reads requests.
    pub fn policy(self) -> Policy {
        match self {
            ServiceMappingName::Auto => Policy::Detect,
            ServiceMappingName::Enhanced => Policy::Fixed(Convention::Plain),
            ServiceMappingName::Basic => Policy::Fixed(Convention::BasicHeader),
            ServiceMappingName::Cyclone => Policy::Fixed(Convention::CycloneHeader),
        }
    }

    /// The one mapping a client speaks: the named one; for `auto`, Fast DDS's (ROS 2's
    /// default RMW).
    pub fn for_client(self) -> ServiceMapping {
        match self {
            ServiceMappingName::Auto | ServiceMappingName::Enhanced => ServiceMapping::Enhanced,
            ServiceMappingName::Basic => ServiceMapping::Basic,
            ServiceMappingName::Cyclone => ServiceMapping::Cyclone,
        }
    }
}

/// What to do with a goal that arrives while another runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BusyPolicy {
    /// Reject it with ERROR_BUSY.
    Reject,
    /// Accept it and run it after the goals before it (up to `queue_capacity` waiting).
    Queue,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoalLimits {
    pub busy_policy: BusyPolicy,
    /// Goals that may wait under the `queue` policy.
    pub queue_capacity: usize,
    /// Attempts when a goal says 0.
    pub default_attempts: u32,
    /// Goals asking for more are rejected.
    pub max_attempts: u32,
    /// Seconds, when a goal says 0.
    pub default_time_limit: f64,
    /// Seconds; goals asking for more are rejected.
    pub max_time_limit: f64,
    /// Seconds an ended goal's result is kept for clients to ask (ROS 2's `result_timeout`;
    /// its default is 900). The goal stays in the status list until then; afterwards it
    /// answers as an unknown goal.
    pub result_timeout: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameConfig {
    /// Frame of the camera the poses are expressed in.
    pub camera: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)]
pub enum WorldConfig {
    /// The simulated table of sim-harness.
    Sim(SimConfig),
    /// A real camera's topics in, planned motion and poses out.
    Topics(TopicsConfig),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimConfig {
    /// Table configurations are drawn from it: the first, then the next once the table is empty.
    pub seed: u64,
    /// Where the poses the planner sees come from: `oracle` (the true poses), `noisy` (the
    /// true poses with the protocol config's `noise`) or `densefusion` (the model in `models`
    /// on the head camera's frame).
    pub poses: PoseSourceKind,
    /// DenseFusion model folder (`poses: densefusion`).
    pub models: PathBuf,
    /// The simulated world: camera, objects, table, sensor, robot posture, planner and judge
    /// (the protocol's config file).
    pub protocol: PathBuf,
    /// `geometry_msgs/PoseStamped` out: every estimated object pose of each look.
    pub pose_topic: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TopicsConfig {
    /// `sensor_msgs/Image`, rgb8.
    pub rgb: String,
    /// `sensor_msgs/Image`, 16UC1 (millimetres) or 32FC1 (metres), registered to the colour image.
    pub depth: String,
    /// `sensor_msgs/CameraInfo` of the colour camera.
    pub camera_info: String,
    /// `trajectory_msgs/JointTrajectory` out: the planned motion.
    pub trajectory: String,
    /// `geometry_msgs/PoseStamped` out: one message per estimated object pose.
    pub poses: String,
    /// Metres per unit of 16UC1 depth (0.001 for the usual millimetres).
    pub depth_unit_16uc1: f64,
    /// DenseFusion model folder.
    pub models: PathBuf,
    /// The robot's posture while the camera publishes (`observe_joints`: the camera's pose by
    /// forward kinematics), the table, the objects and the planner: a protocol-format config.
    pub protocol: PathBuf,
}

impl Validate for ServerConfig {
    fn validate(&self) -> Result<(), FieldError> {
        if self.ros.distro != COMPILED_DISTRO {
            return Err(FieldError::new(
                "ros.distro",
                format!(
                    "`{}`, but this binary speaks `{COMPILED_DISTRO}`; rebuild with \
                     `--no-default-features --features {}`",
                    self.ros.distro, self.ros.distro
                ),
            ));
        }
        if let Some(id) = self.ros.domain_id {
            check_domain_id("ros.domain_id", id)?;
        }
        let g = &self.goals;
        if g.default_attempts == 0 || g.default_attempts > g.max_attempts {
            return Err(FieldError::new(
                "goals.default_attempts",
                "must be in 1..=goals.max_attempts",
            ));
        }
        positive("goals.default_time_limit", g.default_time_limit)?;
        positive("goals.max_time_limit", g.max_time_limit)?;
        positive("goals.result_timeout", g.result_timeout)?;
        if g.default_time_limit > g.max_time_limit {
            return Err(FieldError::new(
                "goals.default_time_limit",
                "must not exceed goals.max_time_limit",
            ));
        }
        if g.busy_policy == BusyPolicy::Queue && g.queue_capacity == 0 {
            return Err(FieldError::new(
                "goals.queue_capacity",
                "must be ≥ 1 with busy_policy queue",
            ));
        }
        if !self.node.action.starts_with('/') {
            return Err(FieldError::new(
                "node.action",
                "must be a fully qualified name starting with /",
            ));
        }
        if let WorldConfig::Topics(t) = &self.world {
            if !(t.depth_unit_16uc1.is_finite() && t.depth_unit_16uc1 > 0.0) {
                return Err(FieldError::new(
                    "world.depth_unit_16uc1",
                    "must be a positive number of metres",
                ));
            }
        }
        Ok(())
    }
}

impl ServerConfig {
    /// The DDS domain: the config's, else `ROS_DOMAIN_ID`, else 0.
    pub fn domain_id(&self) -> Result<u16, FieldError> {
        domain_id_from(
            self.ros.domain_id,
            std::env::var("ROS_DOMAIN_ID").ok().as_deref(),
        )
    }
}

/// The distro this binary's message definitions follow (cargo feature).
#[cfg(not(feature = "jazzy"))]
pub const COMPILED_DISTRO: &str = "humble";
#[cfg(feature = "jazzy")]
pub const COMPILED_DISTRO: &str = "jazzy";

/// The largest domain id whose ports stay valid with the default DDS port mapping.
const MAX_DOMAIN_ID: u16 = 232;

fn check_domain_id(field: &str, id: u16) -> Result<u16, FieldError> {
    if id <= MAX_DOMAIN_ID {
        Ok(id)
    } else {
        Err(FieldError::new(
            field,
            format!("{id} is above {MAX_DOMAIN_ID}"),
        ))
    }
}

fn domain_id_from(configured: Option<u16>, env: Option<&str>) -> Result<u16, FieldError> {
    match (configured, env.map(str::trim).filter(|s| !s.is_empty())) {
        (Some(id), _) => check_domain_id("ros.domain_id", id),
        (None, Some(text)) => {
            let id = text.parse().map_err(|_| {
                FieldError::new("ROS_DOMAIN_ID", format!("`{text}` is not a domain id"))
            })?;
            check_domain_id("ROS_DOMAIN_ID", id)
        }
        (None, None) => Ok(0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use densegrasp_core::config::{load_yaml, parse_yaml, to_yaml};
    use std::path::Path;

    fn shipped() -> ServerConfig {
        load_yaml::<ServerConfig>(Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/configs/server.yaml"
        )))
        .expect("the shipped config loads")
    }

    #[test]
    fn shipped_config_loads_and_round_trips() {
        let config = shipped();
        let back: ServerConfig = parse_yaml(&to_yaml(&config).unwrap()).unwrap();
        assert_eq!(back, config);
    }

    #[test]
    fn domain_id_prefers_config_then_environment() {
        assert_eq!(domain_id_from(Some(7), Some("3")).unwrap(), 7);
        assert_eq!(domain_id_from(None, Some(" 3 ")).unwrap(), 3);
        assert_eq!(domain_id_from(None, None).unwrap(), 0);
        assert_eq!(domain_id_from(None, Some("")).unwrap(), 0);
        let err = domain_id_from(None, Some("x")).unwrap_err().to_string();
        assert!(err.contains("ROS_DOMAIN_ID"), "{err}");
        assert!(domain_id_from(Some(233), None).is_err());
    }

    #[test]
    fn bad_fields_are_named() {
        let mut config = shipped();
        config.ros.distro = "foxy".into();
        assert!(config
            .validate()
            .unwrap_err()
            .to_string()
            .contains("ros.distro"));
        let mut config = shipped();
        config.goals.default_time_limit = f64::NAN;
        let err = config.validate().unwrap_err().to_string();
        assert!(err.contains("goals.default_time_limit"), "{err}");
        let mut config = shipped();
        config.goals.default_attempts = config.goals.max_attempts + 1;
        assert!(config
            .validate()
            .unwrap_err()
            .to_string()
            .contains("default_attempts"));
    }

    #[test]
    fn unknown_yaml_field_is_refused_with_the_file_name() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("server.yaml");
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/configs/server.yaml"))
                .unwrap()
                .replace("busy_policy:", "busy_polcy:");
        std::fs::write(&path, text).unwrap();
        let err = load_yaml::<ServerConfig>(&path).unwrap_err().to_string();
        assert!(
            err.contains("server.yaml") && err.contains("busy_polcy"),
            "{err}"
        );
    }
}
