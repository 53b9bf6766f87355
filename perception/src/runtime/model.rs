//! A loaded model folder: manifest, model points and the three ONNX Runtime sessions, each
//! checked against the manifest's tensor names, shapes and dtypes at load.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::Point3;
use ort::environment::Environment;
use ort::session::builder::GraphOptimizationLevel;
use ort::session::{Session, SessionInputValue};
use ort::value::{Outlet, Tensor, TensorElementType, ValueType};
use serde::Deserialize;

use crate::runtime::depth_fit::DepthFitConfig;
use crate::runtime::library::environment;
use crate::runtime::manifest::{Manifest, MAX_REFINE_ITERATIONS};
use crate::runtime::regions::RegionConfig;
use densegrasp_core::{DataError, Result};

/// Runtime settings (the `runtime` section of the perception config).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct RuntimeConfig {
    /// The ONNX Runtime library; else `ORT_DYLIB_PATH`, else the project's `.venv`.
    pub onnxruntime_library: Option<PathBuf>,
    /// ONNX Runtime intra-op threads per session.
    pub threads: usize,
    /// Segmented components smaller than this are "not found".
    pub min_mask_pixels: usize,
    /// Overrides the manifest's `refine_iterations`.
    pub refine_iterations: Option<usize>,
    /// Verifies and refines the networks' poses against the observed depth, and refuses
    /// those it contradicts (`DepthFitConfig::reject_above`); `None`: the networks' poses
    /// stand. `None` in `RuntimeConfig::default()`, the networks alone; the CLI's perception
    /// commands and the shipped protocol config turn it on.
    pub depth_fit: Option<DepthFitConfig>,
    /// Replaces each segmented object's mask by the depth region its labels vote for (planes
    /// removed, depth-continuous regions; `RegionConfig`); `None`: the network's masks.
    pub regions: Option<RegionConfig>,
}

impl RuntimeConfig {
    /// Checks the counts; errors name the `runtime.` field.
    pub fn validate(&self) -> Result<()> {
        if let Some(k) = self.refine_iterations {
            if k > MAX_REFINE_ITERATIONS {
                return Err(DataError::invalid(
                    "runtime.refine_iterations",
                    format!("{k} is more than {MAX_REFINE_ITERATIONS}"),
                ));
            }
        }
        if self.threads == 0 || self.threads > 1024 {
            return Err(DataError::invalid(
                "runtime.threads",
                format!("{} is outside 1..=1024", self.threads),
            ));
        }
        Ok(())
    }
}

impl Default for RuntimeConfig {
    fn default() -> Self {
        Self {
            onnxruntime_library: None,
            threads: 2,
            min_mask_pixels: 50,
            refine_iterations: None,
            depth_fit: None,
            regions: None,
        }
    }
}

/// One axis of an expected tensor shape.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Dim {
    /// The dynamic batch axis B.
    Batch,
    /// A fixed size; a batch axis fixed at 1 may also be dynamic.
    Fixed(i64),
    OneOrDynamic,
}

struct Spec {
    name: &'static str,
    ty: TensorElementType,
    dims: Vec<Dim>,
}

fn spec(name: &'static str, ty: TensorElementType, dims: Vec<Dim>) -> Spec {
    Spec { name, ty, dims }
}

fn check_outlets(path: &Path, role: &str, outlets: &[Outlet], specs: &[Spec]) -> Result<()> {
    let bad = |field: String, msg: String| Err(DataError::format(path, field, msg));
    let names: Vec<&str> = outlets.iter().map(|o| o.name()).collect();
    for s in specs {
        let Some(outlet) = outlets.iter().find(|o| o.name() == s.name) else {
            return bad(
                format!("{role}.{}", s.name),
                format!("missing (the model has {names:?})"),
            );
        };
        let field = format!("{role}.{}", s.name);
        let ValueType::Tensor { ty, shape, .. } = outlet.dtype() else {
            return bad(field, "is not a tensor".into());
        };
        if *ty != s.ty {
            return bad(field, format!("dtype {ty:?}, the contract says {:?}", s.ty));
        }
        let ok = shape.len() == s.dims.len()
            && shape.iter().zip(&s.dims).all(|(&d, e)| match e {
                Dim::Batch => d < 0,
                Dim::Fixed(v) => d == *v,
                Dim::OneOrDynamic => d == 1 || d < 0,
            });
        if !ok {
            let expected: Vec<String> = s
                .dims
                .iter()
                .map(|e| match e {
                    Dim::Batch => "B".to_string(),
                    Dim::Fixed(v) => v.to_string(),
                    Dim::OneOrDynamic => "1".to_string(),
                })
                .collect();
            return bad(
                field,
                format!(
                    "shape {:?}, the manifest implies [{}]",
                    &shape[..],
                    expected.join(", ")
                ),
            );
        }
    }
    if role == "input" {
        if let Some(extra) = names.iter().find(|n| !specs.iter().any(|s| s.name == **n)) {
            return bad(
                format!("input.{extra}"),
                "is not an input of the contract".into(),
            );
        }
    }
    Ok(())
}

/// A network's input and output tensors as the contract states them for one manifest.
struct Contract {
    inputs: Vec<Spec>,
    outputs: Vec<Spec>,
}

/// A manifest size as a fixed axis.
fn fixed(v: usize) -> Dim {
    Dim::Fixed(v as i64)
}

/// The segmentation network's tensors: one image in, per-class logits out.
fn segmentation_contract(manifest: &Manifest) -> Contract {
    use Dim::{Fixed, OneOrDynamic};
    use TensorElementType::Float32;
    let (h, w) = (
        fixed(manifest.segmentation.input_height),
        fixed(manifest.segmentation.input_width),
    );
    let classes = fixed(manifest.objects.len() + 1);
    Contract {
        inputs: vec![spec("rgb", Float32, vec![OneOrDynamic, Fixed(3), h, w])],
        outputs: vec![spec("logits", Float32, vec![OneOrDynamic, classes, h, w])],
    }
}

/// The estimator's tensors: per object a crop, N points and `choose` in, per-pixel poses,
/// confidences and the embedding out.
fn estimator_contract(manifest: &Manifest) -> Contract {
    use Dim::{Batch, Fixed};
    use TensorElementType::{Float32, Int64};
    let (n, s, e) = (
        fixed(manifest.num_points),
        fixed(manifest.crop_size),
        fixed(manifest.embedding_dim),
    );
    Contract {
        inputs: vec![
            spec("rgb_crop", Float32, vec![Batch, Fixed(3), s, s]),
            spec("points", Float32, vec![Batch, n, Fixed(3)]),
            spec("choose", Int64, vec![Batch, n]),
            spec("obj_index", Int64, vec![Batch]),
        ],
        outputs: vec![
            spec("rotation", Float32, vec![Batch, n, Fixed(4)]),
            spec("translation", Float32, vec![Batch, n, Fixed(3)]),
            spec("confidence", Float32, vec![Batch, n]),
            spec("embedding", Float32, vec![Batch, e, n]),
        ],
    }
}

/// The refiner's tensors: per object its points in the object frame and its embedding in,
/// one pose step out.
fn refiner_contract(manifest: &Manifest) -> Contract {
    use Dim::{Batch, Fixed};
    use TensorElementType::{Float32, Int64};
    let (n, e) = (fixed(manifest.num_points), fixed(manifest.embedding_dim));
    Contract {
        inputs: vec![
            spec("points", Float32, vec![Batch, n, Fixed(3)]),
            spec("embedding", Float32, vec![Batch, e, n]),
            spec("obj_index", Int64, vec![Batch]),
        ],
        outputs: vec![
            spec("rotation", Float32, vec![Batch, Fixed(4)]),
            spec("translation", Float32, vec![Batch, Fixed(3)]),
        ],
    }
}

/// Checks a session's inputs, then its outputs, against its contract, so that a model that
/// breaks it is refused at load with the file and the tensor named.
fn check_session(path: &Path, session: &Session, contract: &Contract) -> Result<()> {
    check_outlets(path, "input", session.inputs(), &contract.inputs)?;
    check_outlets(path, "output", session.outputs(), &contract.outputs)
}

/// Opens one ONNX file as a session with the runtime's threads; a missing file is an I/O
/// error that names it.
fn open_session(env: &Environment, path: &Path, threads: usize) -> Result<(PathBuf, Session)> {
    if !path.is_file() {
        return Err(DataError::io(
            path,
            std::io::Error::new(std::io::ErrorKind::NotFound, "ONNX file not found"),
        ));
    }
    // The three sessions run one after another on the same cores: pool threads left
    // spinning after one session's run would take the cores from the next one.
    let session = Session::builder(env)
        .and_then(|b| {
            b.with_optimization_level(GraphOptimizationLevel::Level3)?
                .with_intra_threads(threads.max(1))?
                .with_intra_op_spinning(false)
                .map_err(Into::into)
        })
        .and_then(|mut b| b.commit_from_file(path))
        .map_err(|e| DataError::format(path, "onnx", e.to_string()))?;
    Ok((path.to_path_buf(), session))
}

/// A model folder loaded into ONNX Runtime.
pub struct DenseFusionModel {
    /// The model folder the files were loaded from.
    pub dir: PathBuf,
    /// The folder's `manifest.yaml`.
    pub manifest: Manifest,
    /// Model points per manifest object (same order), metres.
    pub points: Vec<Vec<Point3<f64>>>,
    segmentation: Session,
    estimator: Session,
    refiner: Session,
}

impl DenseFusionModel {
    /// Loads a model folder: the manifest, the three sessions (each checked against the
    /// contract before anything runs on it) and the model points.
    pub fn load(dir: &Path, config: &RuntimeConfig) -> Result<Self> {
        let manifest = Manifest::load(&dir.join("manifest.yaml"))?;
        let env = environment(config.onnxruntime_library.as_deref())?;
        let open = |file: &Path| open_session(env, &dir.join(file), config.threads);
        let (seg_path, segmentation) = open(&manifest.segmentation.file)?;
        let (est_path, estimator) = open(&manifest.estimator.file)?;
        let (ref_path, refiner) = open(&manifest.refiner.file)?;
        check_session(&seg_path, &segmentation, &segmentation_contract(&manifest))?;
        check_session(&est_path, &estimator, &estimator_contract(&manifest))?;
        check_session(&ref_path, &refiner, &refiner_contract(&manifest))?;
        let points = manifest.load_points(dir)?;
        Ok(Self {
            dir: dir.to_path_buf(),
            manifest,
            points,
            segmentation,
            estimator,
            refiner,
        })
    }

    /// Segmentation logits [C + 1, h, w] of a normalised [3, h, w] image.
    pub(crate) fn run_segmentation(&mut self, image: Vec<f32>) -> Result<Vec<f32>> {
        let (h, w) = (
            self.manifest.segmentation.input_height,
            self.manifest.segmentation.input_width,
        );
        let path = self.dir.join(&self.manifest.segmentation.file);
        let mut out = run(
            &mut self.segmentation,
            &path,
            vec![("rgb", f32_tensor(&path, vec![1, 3, h, w], image)?)],
            &["logits"],
        )?;
        Ok(out.remove("logits").unwrap_or_default())
    }

    /// Estimator outputs (rotation, translation, confidence, embedding), flat row-major.
    pub(crate) fn run_estimator(
        &mut self,
        crops: Vec<f32>,
        points: Vec<f32>,
        choose: Vec<i64>,
        obj_index: Vec<i64>,
    ) -> Result<HashMap<String, Vec<f32>>> {
        let (b, n, s) = (
            obj_index.len(),
            self.manifest.num_points,
            self.manifest.crop_size,
        );
        let path = self.dir.join(&self.manifest.estimator.file);
        let inputs = vec![
            ("rgb_crop", f32_tensor(&path, vec![b, 3, s, s], crops)?),
            ("points", f32_tensor(&path, vec![b, n, 3], points)?),
            ("choose", i64_tensor(&path, vec![b, n], choose)?),
            ("obj_index", i64_tensor(&path, vec![b], obj_index)?),
        ];
        run(
            &mut self.estimator,
            &path,
            inputs,
            &["rotation", "translation", "confidence", "embedding"],
        )
    }

    /// Refiner outputs (rotation [B, 4], translation [B, 3]).
    pub(crate) fn run_refiner(
        &mut self,
        points: Vec<f32>,
        embedding: Vec<f32>,
        obj_index: Vec<i64>,
    ) -> Result<HashMap<String, Vec<f32>>> {
        let (b, n, e) = (
            obj_index.len(),
            self.manifest.num_points,
            self.manifest.embedding_dim,
        );
        let path = self.dir.join(&self.manifest.refiner.file);
        let inputs = vec![
            ("points", f32_tensor(&path, vec![b, n, 3], points)?),
            ("embedding", f32_tensor(&path, vec![b, e, n], embedding)?),
            ("obj_index", i64_tensor(&path, vec![b], obj_index)?),
        ];
        run(
            &mut self.refiner,
            &path,
            inputs,
            &["rotation", "translation"],
        )
    }
}

fn f32_tensor(
    path: &Path,
    shape: Vec<usize>,
    data: Vec<f32>,
) -> Result<SessionInputValue<'static>> {
    Tensor::from_array((shape, data))
        .map(Into::into)
        .map_err(|e| DataError::format(path, "input", e.to_string()))
}

fn i64_tensor(
    path: &Path,
    shape: Vec<usize>,
    data: Vec<i64>,
) -> Result<SessionInputValue<'static>> {
    Tensor::from_array((shape, data))
        .map(Into::into)
        .map_err(|e| DataError::format(path, "input", e.to_string()))
}

/// Runs a session and copies the named f32 outputs out.
fn run(
    session: &mut Session,
    path: &Path,
    inputs: Vec<(&'static str, SessionInputValue<'static>)>,
    outputs: &[&str],
) -> Result<HashMap<String, Vec<f32>>> {
    let result = session
        .run(inputs)
        .map_err(|e| DataError::format(path, "run", e.to_string()))?;
    outputs
        .iter()
        .map(|name| {
            let value = result.get(*name).ok_or_else(|| {
                DataError::format(
                    path,
                    format!("output.{name}"),
                    "missing from the run's outputs",
                )
            })?;
            let (_, data) = value
                .try_extract_tensor::<f32>()
                .map_err(|e| DataError::format(path, format!("output.{name}"), e.to_string()))?;
            Ok((name.to_string(), data.to_vec()))
        })
        .collect()
}
