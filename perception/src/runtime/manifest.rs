//! The model folder's `manifest.yaml` (docs/model-contract.md).

use std::path::{Path, PathBuf};

use nalgebra::Point3;
use serde::Deserialize;

use crate::ycbv::read_xyz;
use densegrasp_core::{check_table_top_scale, farthest_pair_distance, DataError, Result};

pub const FORMAT_VERSION: u32 = 1;

/// Most refiner iterations accepted: the paper refines twice, and past a few the pose no
/// longer moves, so a larger count is a typo that would only cost time.
pub const MAX_REFINE_ITERATIONS: usize = 20;

/// How far the model points' farthest pair may lie from the manifest's diameter, as a
/// fraction of it: surface samples reach ~0.9–1.0 of the true diameter.
const POINTS_SPAN_OF_DIAMETER: (f64, f64) = (0.8, 1.05);

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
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
#[serde(deny_unknown_fields)]
pub struct Normalisation {
    pub mean: [f32; 3],
    pub std: [f32; 3],
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SegmentationEntry {
    pub file: PathBuf,
    pub input_height: usize,
    pub input_width: usize,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NetworkEntry {
    pub file: PathBuf,
}

/// A model folder's `manifest.yaml`: the objects the networks know, their tensor sizes,
/// the pre-processing constants and the three ONNX files (docs/model-contract.md).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Version of the manifest layout; only `FORMAT_VERSION` (1) is read.
    pub format_version: u32,
    /// Order = class index of the networks; segmentation class c + 1 is `objects[c]`.
    pub objects: Vec<ManifestObject>,
    /// N, the points sampled per object for the estimator and the refiner; > 0.
    pub num_points: usize,
    /// S, the side of the square colour crop fed to the estimator, pixels; > 0.
    pub crop_size: usize,
    /// Crop side as a multiple of the mask box's longer side; ≥ 1.
    pub crop_margin: f64,
    /// E, the channels of the estimator's colour embedding; > 0.
    pub embedding_dim: usize,
    /// Per-channel RGB mean and standard deviation: inputs are `(rgb / 255 − mean) / std`.
    pub image_normalisation: Normalisation,
    /// The segmentation network's file and input size (the image is resized to it).
    pub segmentation: SegmentationEntry,
    /// The estimator network's ONNX file, relative to the model folder.
    pub estimator: NetworkEntry,
    /// The refiner network's ONNX file, relative to the model folder.
    pub refiner: NetworkEntry,
    /// Refiner iterations K the model was trained for (`RuntimeConfig::refine_iterations`
    /// overrides it).
    pub refine_iterations: usize,
    /// Where the model came from (data, config, seed, commit, steps): free-form, not
    /// interpreted; `Null` when absent.
    #[serde(default)]
    pub provenance: serde_json::Value,
    /// The trainer's held-out metrics of the model: free-form, not interpreted; `Null` when
    /// absent.
    #[serde(default)]
    pub metrics: serde_json::Value,
}

impl Manifest {
    /// Reads and checks `manifest.yaml` (format version, at least one object, positive
    /// diameters and sizes, `crop_margin` ≥ 1, positive `std`); errors name the file and field.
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
        if self.refine_iterations > MAX_REFINE_ITERATIONS {
            return bad(
                "refine_iterations",
                format!(
                    "{} is more than {MAX_REFINE_ITERATIONS}",
                    self.refine_iterations
                ),
            );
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
    /// Each object's diameter must be a table-top object's, and its points must span it: a
    /// points file in millimetres, or another object's, is refused here rather than scoring 0 %.
    pub fn load_points(&self, dir: &Path) -> Result<Vec<Vec<Point3<f64>>>> {
        let manifest_path = dir.join("manifest.yaml");
        self.objects
            .iter()
            .enumerate()
            .map(|(i, o)| {
                check_table_top_scale(o.diameter).map_err(|m| {
                    DataError::format(&manifest_path, format!("objects[{i}].diameter"), m)
                })?;
                let path = dir.join(&o.points);
                let points = read_xyz(&path)?;
                let span = farthest_pair_distance(&points);
                let ratio = span / o.diameter;
                if !(POINTS_SPAN_OF_DIAMETER.0..=POINTS_SPAN_OF_DIAMETER.1).contains(&ratio) {
                    let hint = if (300.0..3000.0).contains(&ratio) {
                        ": millimetres? The points must be in metres"
                    } else {
                        ""
                    };
                    return Err(DataError::format(
                        &path,
                        "points",
                        format!(
                            "they span {span:.4} m, but manifest.yaml objects[{i}].diameter \
                             is {} m{hint}",
                            o.diameter
                        ),
                    ));
                }
                Ok(points)
            })
            .collect()
    }

    /// Class index (0-based, as the networks take it) of an object id.
    pub fn class_index(&self, obj_id: u32) -> Option<usize> {
        self.objects.iter().position(|o| o.id == obj_id)
    }
}
