use densegrasp_core::config::{load_yaml, to_yaml, Validate};
use std::path::{Path, PathBuf};

use densegrasp::serve::topics_components;
use densegrasp::serve::PickPipeline;
use densegrasp::serve::ServeError;
use densegrasp::serve::TopicsPipeline;
use densegrasp::serve::{run_node, MakePipeline};
use densegrasp::serve::{ServerConfig, WorldConfig};
use densegrasp::serve::{SimPipeline, WorldError};
use sim_harness::protocol::ProtocolConfig;

#[derive(clap::Args)]
pub struct Args {
    /// Server config (YAML).
    #[arg(long, default_value = "configs/server.yaml")]
    pub config: PathBuf,
    /// Overrides the config's DDS domain (and ROS_DOMAIN_ID).
    #[arg(long)]
    pub domain_id: Option<u16>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let mut config = load_yaml::<ServerConfig>(&args.config)?;
    if let Some(id) = args.domain_id {
        config.ros.domain_id = Some(id);
        config.validate()?;
    }
    let domain_id = config.domain_id()?;
    tracing::info!(domain_id, "config in use:\n{}", to_yaml(&config)?);
    run_node(
        &config,
        domain_id,
        world_pipeline(&config),
        || tracing::info!("ready"),
        std::future::pending(),
    )?;
    Ok(())
}

/// The config's world source, built once the node exists (topics mode subscribes on it).
/// Relative paths in the config are taken from the working directory, as everywhere.
pub fn world_pipeline(config: &ServerConfig) -> MakePipeline {
    let world = config.world.clone();
    let camera_frame = config.frames.camera.clone();
    Box::new(move |node| {
        let failed = |e: WorldError| ServeError::Create {
            what: "the world source".into(),
            message: e.to_string(),
        };
        let base = Path::new(".");
        let pipeline: Box<dyn PickPipeline> = match &world {
            WorldConfig::Sim(sim) => {
                let protocol = load_yaml::<ProtocolConfig>(&base.join(&sim.protocol))
                    .map_err(|e| failed(WorldError::new(format!("world.protocol: {e}"))))?;
                Box::new(
                    SimPipeline::new(sim, protocol, base)
                        .map_err(failed)?
                        .publish_poses(node, sim, &camera_frame)?,
                )
            }
            WorldConfig::Topics(topics) => {
                let parts = topics_components(topics, base).map_err(failed)?;
                Box::new(TopicsPipeline::new(
                    node,
                    topics,
                    &camera_frame,
                    parts.object_names,
                    parts.estimator,
                    parts.planner,
                )?)
            }
        };
        Ok(pipeline)
    })
}
