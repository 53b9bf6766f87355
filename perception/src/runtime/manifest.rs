//! The model folder's `manifest.yaml` (docs/model-contract.md).

use std::path::{Path, PathBuf};

use nalgebra::Point3;
use serde::Deserialize;

use crate::ycbv::read_xyz;
use densegrasp_core::{DataError, Result};

pub const FORMAT_VERSION: u32 = 1;

#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct ManifestObject {
    pub id: u32,
    pub name: String,
    pub symmetric: bool,
    /// Metres.
    pub diameter: f64,
    /// Relative to the model folder.
    pub points: PathBuf,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct Normalisation {
    pub mean: [f32; 3],
    pub std: [f32; 3],
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct SegmentationEntry {
    pub file: PathBuf,
    pub input_height: usize,
    pub input_width: usize,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct NetworkEntry {
    pub file: PathBuf,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct Manifest {
    pub format_version: u32,
    /// Order = class index of the networks; segmentation class c + 1 is `objects[c]`.
    pub objects: Vec<ManifestObject>,
    pub num_points: usize,
    pub crop_size: usize,
    pub crop_margin: f64,
    pub embedding_dim: usize,
    pub image_normalisation: Normalisation,
    pub segmentation: SegmentationEntry,
    pub estimator: NetworkEntry,
    pub refiner: NetworkEntry,
    pub refine_iterations: usize,
    #[serde(default)]
    pub provenance: serde_json::Value,
    #[serde(default)]
    pub metrics: serde_json::Value,
}

impl Manifest {
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| DataError::io(path, e))?;
        // The free-form `metrics` may hold `.inf` (e.g. a median of missed instances).
        let mut options = serde_saphyr::Options::default();
        options.non_finite_float_policy = serde_saphyr::NonFiniteFloatPolicy::PassThrough;
        let manifest: Self = serde_saphyr::from_str_with_options(&text, options)
            .map_err(|e| DataError::format(path, "manifest", e.to_string()))?;
        manifest.validate(path)?;
        Ok(manifest)
    }

    fn validate(&self, path: &Path) -> Result<()> {
        let bad = |field: &str, msg: String| Err(DataError::format(path, field, msg));
        if self.format_version != FORMAT_VERSION {
            return bad(
                "format_version",
                format!(
                    "{} (this runtime reads {FORMAT_VERSION})",
                    self.format_version
                ),
            );
        }
        if self.objects.is_empty() {
            return bad("objects", "no objects".into());
        }
        for (i, o) in self.objects.iter().enumerate() {
            if !(o.diameter.is_finite() && o.diameter > 0.0) {
                return bad(
                    &format!("objects[{i}].diameter"),
                    format!("{} is not > 0 m", o.diameter),
                );
            }
        }
        for (field, v) in [
            ("num_points", self.num_points),
            ("crop_size", self.crop_size),
            ("embedding_dim", self.embedding_dim),
            ("segmentation.input_height", self.segmentation.input_height),
            ("segmentation.input_width", self.segmentation.input_width),
        ] {
            if v == 0 {
                return bad(field, "must be > 0".into());
            }
        }
        if !(self.crop_margin.is_finite() && self.crop_margin >= 1.0) {
            return bad("crop_margin", format!("{} is not >= 1", self.crop_margin));
        }
        if self
            .image_normalisation
            .std
            .iter()
            .any(|s| !(s.is_finite() && *s > 0.0))
        {
            return bad("image_normalisation.std", "must be finite and > 0".into());
        }
        Ok(())
    }

    /// The model points of every object (manifest order), metres; `dir` is the model folder.
    pub fn load_points(&self, dir: &Path) -> Result<Vec<Vec<Point3<f64>>>> {
        self.objects
            .iter()
            .map(|o| read_xyz(&dir.join(&o.points)))
            .collect()
    }

    /// Class index (0-based, as the networks take it) of an object id.
    pub fn class_index(&self, obj_id: u32) -> Option<usize> {
        self.objects.iter().position(|o| o.id == obj_id)
    }
}
