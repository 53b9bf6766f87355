//! The figures of `densegrasp bench ik` without building the whole CLI:
//! `cargo run --release -p robot-model --example bench_ik`.

fn main() {
    let report =
        robot_model::bench::run_ik_bench(&robot_model::bench::IkBenchConfig::default(), || {});
    println!("{report:#?}");
}
