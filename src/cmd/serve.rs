use std::path::PathBuf;

use anyhow::Context;
use densegrasp::serve::config::{ServerConfig, WorldConfig};
use densegrasp::serve::node::{create_node, spin};
use densegrasp::serve::pipeline::PickPipeline;
use densegrasp::serve::server::PickServer;
use densegrasp::serve::sim::{grasp_object_names, SimPipeline};
use densegrasp::serve::topics::{TopicsPipeline, Unavailable};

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
    let mut config = ServerConfig::load(&args.config)?;
    if let Some(id) = args.domain_id {
        config.ros.domain_id = Some(id);
        config.validate()?;
    }
    let domain_id = config.domain_id()?;
    tracing::info!(domain_id, "config in use:\n{}", config.to_yaml());
    let mut node = create_node(&config, domain_id)?;
    let pipeline: Box<dyn PickPipeline> = match &config.world {
        WorldConfig::Sim { seed } => Box::new(SimPipeline::new(*seed).context("sim mode")?),
        WorldConfig::Topics(topics) => Box::new(TopicsPipeline::new(
            &mut node,
            topics,
            &config.frames.camera,
            grasp_object_names().context("topics mode: the object catalog")?,
            Box::new(Unavailable("the DenseFusion runtime is not built yet")),
            Box::new(Unavailable("the grasp planner is not built yet")),
        )?),
    };
    let server = PickServer::new(&mut node, &config, pipeline)?;
    let spinner = spin(&mut node)?;
    smol::block_on(smol::future::or(server.serve(), spinner));
    Ok(())
}
