//! `densegrasp bench ik`: a thin wrapper over `robot_model::bench`.

use std::path::Path;

use robot_model::bench::{run_ik_bench, IkBenchConfig};

pub fn run(json: Option<&Path>) -> anyhow::Result<()> {
    let config = IkBenchConfig::default();
    let bar = indicatif::ProgressBar::new(config.targets as u64);
    let report = run_ik_bench(&config, || bar.inc(1));
    bar.finish_and_clear();
    println!(
        "whole-body IK: {:.0} solves/s, success {:.1} %, median {:.3} ms, p99 {:.3} ms, max error {:.4} mm / {:.4}°",
        report.solves_per_s,
        report.success_rate * 100.0,
        report.median_ms,
        report.p99_ms,
        report.position_error_mm_max,
        report.orientation_error_deg_max
    );
    println!(
        "collision checks: {:.0} /s (table, 2 objects, {} cloud points)",
        report.collision_checks_per_s, config.cloud_points
    );
    if let Some(path) = json {
        super::write_json(path, &report)?;
    }
    Ok(())
}
