#[path = "../tests/common/mod.rs"]
mod common;
use common::*;
use grasp::bench::*;
fn main() {
    let robot = Robot::hsrb();
    let models = grasp_objects();
    let planner = robot.planner(models.clone());
    let config = GraspBenchConfig { table_height: TABLE_HEIGHT, ..GraspBenchConfig::default() };
    let report = run_grasp_bench(&planner, &models, &config, || ()).unwrap();
    println!("{report:?}");
}
