//! `densegrasp bench grasp`: planning time per object on the five catalog objects.

use std::path::Path;

use anyhow::Context;
use grasp::bench::{run_grasp_bench, GraspBenchConfig};
use grasp::{GraspPlanner, PlannerConfig};
use robot_model::{Gripper, RobotModel};

pub fn run(json: Option<&Path>) -> anyhow::Result<()> {
    let catalog =
        sim_harness::catalog::Catalog::builtin().context("building the object catalog")?;
    let robot = RobotModel::hsrb();
    let gripper = Gripper::hsrb();
    let planner_config = PlannerConfig::default();
    let planner = GraspPlanner::new(
        planner_config.clone(),
        catalog.objects.clone(),
        &robot,
        &gripper,
    )?;
    let config = GraspBenchConfig::default();
    let bar = indicatif::ProgressBar::new(config.scenes as u64);
    let report = run_grasp_bench(&planner, &catalog.objects, &config, || bar.inc(1))?;
    bar.finish_and_clear();
    println!(
        "grasp planning ({} threads): median {:.1} ms, p90 {:.1} ms per object over {} objects; plans found for {:.1} %; of {:.0} candidates per object {:.1} % checked, {:.1} % of those pass",
        rayon::current_num_threads(),
        report.median_ms_per_object,
        report.p90_ms_per_object,
        report.objects_planned,
        report.plans_found_rate * 100.0,
        report.candidates_per_object,
        report.candidate_checked_rate * 100.0,
        report.candidate_pass_rate * 100.0
    );
    println!(
        "  median per object: hand checks {:.1} ms, force closure and reach {:.1} ms",
        report.median_hand_check_ms, report.median_verification_ms
    );
    for (kind, count) in &report.rejections {
        println!("  rejected, {kind}: {count}");
    }
    if let Some(path) = json {
        let value = serde_json::json!({ "report": report, "planner": planner_config });
        super::write_json(path, &value)?;
    }
    Ok(())
}
