//! `densegrasp bench render`: a thin wrapper over `sim_harness::render::bench`.

use std::path::Path;

use sim_harness::render::bench::{run_render_bench, RenderBenchConfig};

pub fn run(json: Option<&Path>) -> anyhow::Result<()> {
    let config = RenderBenchConfig::default();
    let bar = indicatif::ProgressBar::new(2 * config.frames as u64);
    let report = run_render_bench(&config, || bar.inc(1))?;
    bar.finish_and_clear();
    println!(
        "render {}x{}, {} triangles in {} instances: {:.2} ms/frame on 1 thread, {:.2} ms/frame on 2 threads (median of {})",
        report.width,
        report.height,
        report.triangles,
        report.instances,
        report.ms_per_frame_1_thread,
        report.ms_per_frame_2_threads,
        report.frames
    );
    if let Some(path) = json {
        super::write_json(path, &report)?;
    }
    Ok(())
}
