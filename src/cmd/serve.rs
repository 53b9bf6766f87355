use std::path::PathBuf;

use densegrasp::serve::config::{ServerConfig, WorldConfig};
use densegrasp::serve::node::{run_node, MakePipeline};
use densegrasp::serve::pipeline::PickPipeline;
use densegrasp::serve::server::ServeError;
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
    let world = config.world.clone();
    let camera_frame = config.frames.camera.clone();
    let make_pipeline: MakePipeline = Box::new(move |node| {
        let catalog_error = |e: perception::PerceptionError| ServeError::Create {
            what: "the object catalog".into(),
            message: e.to_string(),
        };
        let pipeline: Box<dyn PickPipeline> = match &world {
            WorldConfig::Sim { seed } => Box::new(SimPipeline::new(*seed).map_err(catalog_error)?),
            WorldConfig::Topics(topics) => Box::new(TopicsPipeline::new(
                node,
                topics,
                &camera_frame,
                grasp_object_names().map_err(catalog_error)?,
                Box::new(Unavailable("the DenseFusion runtime is not built yet")),
                Box::new(Unavailable("the grasp planner is not built yet")),
            )?),
        };
        Ok(pipeline)
    });
    run_node(
        &config,
        domain_id,
        make_pipeline,
        || tracing::info!("ready"),
        std::future::pending(),
    )?;
    Ok(())
}
