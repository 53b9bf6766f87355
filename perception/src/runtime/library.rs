//! Finding and loading the ONNX Runtime shared library (ort's `load-dynamic`).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use ort::environment::Environment;

use densegrasp_core::{DataError, Result};

/// Environment variable naming the library file (ort's own convention).
pub const ORT_DYLIB_VAR: &str = "ORT_DYLIB_PATH";

/// The library in this order: `configured`, `$ORT_DYLIB_PATH`, else the first
/// `.venv/lib/python3*/site-packages/onnxruntime/capi/libonnxruntime.so.*` found in the
/// current directory, the executable's folder, or one of their ancestors.
pub fn find_onnxruntime(configured: Option<&Path>) -> Result<PathBuf> {
    let explicit = configured
        .map(|p| (p.to_path_buf(), "runtime.onnxruntime_library"))
        .or_else(|| std::env::var_os(ORT_DYLIB_VAR).map(|p| (PathBuf::from(p), ORT_DYLIB_VAR)));
    if let Some((path, origin)) = explicit {
        return if path.is_file() {
            Ok(path)
        } else {
            Err(DataError::invalid(
                origin,
                format!("{} is not a file", path.display()),
            ))
        };
    }
    let mut roots = Vec::new();
    if let Ok(cwd) = std::env::current_dir() {
        roots.push(cwd);
    }
    if let Some(dir) = std::env::current_exe()
        .ok()
        .and_then(|e| e.parent().map(Path::to_path_buf))
    {
        roots.push(dir);
    }
    roots
        .iter()
        .flat_map(|r| r.ancestors())
        .find_map(|dir| in_venv(&dir.join(".venv")))
        .ok_or_else(|| {
            DataError::invalid(
                ORT_DYLIB_VAR,
                "ONNX Runtime library not found: set ORT_DYLIB_PATH (or runtime.onnxruntime_library) to \
                 libonnxruntime.so.*, or install the onnxruntime wheel in the project's .venv (scripts/setup-python.sh)",
            )
        })
}

fn in_venv(venv: &Path) -> Option<PathBuf> {
    let lib = venv.join("lib");
    let mut pythons: Vec<PathBuf> = std::fs::read_dir(&lib)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("python3"))
        })
        .collect();
    pythons.sort();
    pythons.iter().find_map(|py| {
        let capi = py.join("site-packages/onnxruntime/capi");
        let mut libs: Vec<PathBuf> = std::fs::read_dir(&capi)
            .ok()?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with("libonnxruntime.so."))
            })
            .collect();
        libs.sort();
        libs.pop()
    })
}

static ENVIRONMENT: OnceLock<Environment> = OnceLock::new();

/// The process-wide ONNX Runtime environment, loading the library on first use. ort loads
/// one library per process: a later call with another path reuses the first.
pub fn environment(configured: Option<&Path>) -> Result<&'static Environment> {
    if let Some(env) = ENVIRONMENT.get() {
        return Ok(env);
    }
    let path = find_onnxruntime(configured)?;
    let built = ort::init_from(&path)
        .map_err(|e| DataError::format(&path, "onnxruntime", e.to_string()))?
        .with_name("densegrasp")
        .build()
        .map_err(|e| DataError::format(&path, "onnxruntime", e.to_string()))?;
    Ok(ENVIRONMENT.get_or_init(|| built))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn configured_path_wins_and_a_missing_file_names_its_origin() {
        let dir = tempfile::tempdir().unwrap();
        let lib = dir.path().join("libonnxruntime.so.1.32.0");
        std::fs::write(&lib, b"").unwrap();
        assert_eq!(find_onnxruntime(Some(&lib)).unwrap(), lib);
        let err = find_onnxruntime(Some(&dir.path().join("nope.so")))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("runtime.onnxruntime_library") && err.contains("nope.so"),
            "{err}"
        );
    }

    #[test]
    fn venv_layout_is_searched() {
        let dir = tempfile::tempdir().unwrap();
        let capi = dir
            .path()
            .join(".venv/lib/python3.12/site-packages/onnxruntime/capi");
        std::fs::create_dir_all(&capi).unwrap();
        assert_eq!(in_venv(&dir.path().join(".venv")), None);
        std::fs::write(capi.join("libonnxruntime.so.1.32.0"), b"").unwrap();
        std::fs::write(capi.join("libonnxruntime_providers_shared.so"), b"").unwrap();
        assert_eq!(
            in_venv(&dir.path().join(".venv")),
            Some(capi.join("libonnxruntime.so.1.32.0"))
        );
    }
}
