//! The benchmark loop on the test objects: every object planned, figures in range.

mod common;

use common::*;
use grasp::bench::{run_grasp_bench, GraspBenchConfig};

#[test]
fn bench_runs_and_reports_consistent_figures() {
    let robot = Robot::hsrb();
    let models = grasp_objects();
    let planner = robot.planner(models.clone());
    let config = GraspBenchConfig {
        scenes: 1,
        table_height: TABLE_HEIGHT,
        ..GraspBenchConfig::default()
    };
    let mut scenes = 0;
    let report = run_grasp_bench(&planner, &models, &config, || scenes += 1).unwrap();
    println!("{report:?}");
    assert_eq!(scenes, 1);
    assert_eq!(report.objects_planned, models.len());
    assert!((0.0..=1.0).contains(&report.plans_found_rate));
    assert!(report.plans_found_rate >= 0.5, "{report:?}");
    // The lazy search checks some candidates, not all, and some of those pass.
    assert!(
        report.candidate_checked_rate > 0.0 && report.candidate_checked_rate < 1.0,
        "{report:?}"
    );
    assert!(report.candidate_pass_rate > 0.0 && report.candidate_pass_rate <= 1.0);
    assert!(
        report.median_ms_per_object > 0.0
            && report.p90_ms_per_object >= report.median_ms_per_object
    );
}
