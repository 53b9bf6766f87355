//! One module per subcommand; each parses its flags and calls into the library crates.

pub mod bench;
pub mod bench_grasp;
pub mod bench_ik;
pub mod bench_judge;
pub mod bench_perception;
pub mod bench_render;
pub mod bench_serve;
pub mod demo;
pub mod estimate;
pub mod eval;
pub mod noise_sweep;
pub mod protocol;
pub mod robot;
pub mod serve;
pub mod synth;

use std::path::Path;

use anyhow::Context;

/// Writes `value` as pretty JSON through a temporary file, so a crash leaves no half-written file.
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> anyhow::Result<()> {
    let text = serde_json::to_string_pretty(value)?;
    densegrasp_core::write_atomic(path, text.as_bytes())
        .with_context(|| format!("writing {}", path.display()))
}
