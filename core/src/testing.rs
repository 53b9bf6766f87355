//! Test support: the read-only reference assets (real meshes, frames, the official HSR URDF)
//! that live beside the repository in `../shared`, not in it. Tests that need them skip,
//! saying so, where a checkout has no such folder.

use std::path::PathBuf;

/// `../shared/assets/RELATIVE` beside the workspace, or `None` (with a line on stderr naming
/// the missing path, so the test's output says why it did nothing) when it is absent.
pub fn shared_asset(relative: &str) -> Option<PathBuf> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/assets")
        .join(relative);
    if path.exists() {
        Some(path)
    } else {
        eprintln!("skipped: {} is not present", path.display());
        None
    }
}
