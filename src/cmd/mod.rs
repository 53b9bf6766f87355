//! One module per subcommand; each parses its flags and calls into the library crates.

pub mod bench;
pub mod bench_grasp;
pub mod bench_ik;
pub mod bench_perception;
pub mod bench_render;
pub mod demo;
pub mod estimate;
pub mod eval;
pub mod protocol;
pub mod serve;
pub mod synth;
