#[path = "../tests/common/mod.rs"]
mod common;
use common::*;
use grasp::bench::*;
use rand::SeedableRng;
fn main() {
    let robot = Robot::hsrb();
    let models = grasp_objects();
    let mut config = grasp::PlannerConfig::default();
    config.reach.sweep_step = std::env::args().nth(1).unwrap().parse().unwrap();
    config.reach.ik_max_restarts = std::env::args().nth(2).unwrap().parse().unwrap();
    let planner = grasp::GraspPlanner::new(config, models.clone(), &robot.robot, &robot.gripper).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let table = bench_table(TABLE_HEIGHT);
    let poses = random_scene(&models, TABLE_HEIGHT, &mut rng);
    let scene = grasp::Scene { table: Some(table), cloud: observed_cloud(&models, &poses, &table, 150), robot_base: nalgebra::Isometry3::identity() };
    for p in &poses {
        let r = planner.plan(p.obj_id, &poses, &scene).unwrap();
        println!("obj {} timing {:?} plans {}", p.obj_id, r.timing, r.plans.len());
        for x in &r.rejected {
            match &x.reason {
                grasp::RejectReason::ArmCollision { stage, .. } => println!("  arm {:?}", stage),
                grasp::RejectReason::Unreachable { stage, reason } => println!("  unreach {:?} {}", stage, reason),
                _ => {}
            }
        }
    }
}
