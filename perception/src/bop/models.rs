//! Object models: `models/models_info.json` and `models/obj_OBJID.ply` (mm).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::{Point3, Unit, Vector3};
use serde::{Deserialize, Serialize};

use super::geometry::{transform_from_mm, transform_to_mm};
use super::json::{read_json, write_json};
use crate::mesh_io::{load_mesh, write_ply, LengthUnit};
use densegrasp_core::{Aabb, ContinuousSymmetry, ObjectModel, Symmetry};
use densegrasp_core::{DataError, Result};

/// One object's entry of `models_info.json`, in metres.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelInfo {
    /// Largest distance between two surface points, metres (the file's `diameter`, mm).
    pub diameter: f64,
    /// Model-frame bounding box, metres (the file's `min_*` and `size_*`, mm).
    pub bbox: Aabb,
    /// Declared symmetries (`symmetries_discrete`, `symmetries_continuous`); empty when none.
    pub symmetry: Symmetry,
}

impl ModelInfo {
    /// The entry of `model`: its diameter, box and symmetries.
    pub fn of_model(model: &ObjectModel) -> Self {
        Self {
            diameter: model.diameter,
            bbox: model.bbox,
            symmetry: model.symmetry.clone(),
        }
    }
}

/// `models_info.json`: object id → info.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelsInfo {
    /// BOP object id → its entry, ascending by id.
    pub objects: BTreeMap<u32, ModelInfo>,
}

#[derive(Serialize, Deserialize)]
struct RawModelInfo {
    diameter: f64,
    min_x: f64,
    min_y: f64,
    min_z: f64,
    size_x: f64,
    size_y: f64,
    size_z: f64,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    symmetries_discrete: Vec<[f64; 16]>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    symmetries_continuous: Vec<RawContinuousSymmetry>,
}

#[derive(Serialize, Deserialize)]
struct RawContinuousSymmetry {
    axis: [f64; 3],
    offset: [f64; 3],
}

impl ModelsInfo {
    /// The entries of `models`, keyed by their ids.
    pub fn from_models(models: &[ObjectModel]) -> Self {
        Self {
            objects: models
                .iter()
                .map(|m| (m.id, ModelInfo::of_model(m)))
                .collect(),
        }
    }

    /// Reads `models_info.json`, converting mm to metres. Refuses a diameter that is not > 0, a
    /// negative size, a discrete symmetry that is not a rigid transform and a zero-length axis.
    pub fn read(path: &Path) -> Result<Self> {
        let raw: BTreeMap<u32, RawModelInfo> = read_json(path)?;
        let objects = raw
            .into_iter()
            .map(|(id, r)| Ok((id, info_from_raw(path, id, r)?)))
            .collect::<Result<_>>()?;
        Ok(Self { objects })
    }

    /// Writes `models_info.json` atomically, in millimetres.
    pub fn write(&self, path: &Path) -> Result<()> {
        let raw: BTreeMap<u32, RawModelInfo> = self
            .objects
            .iter()
            .map(|(&id, info)| (id, info_to_raw(info)))
            .collect();
        write_json(path, &raw)
    }
}

fn info_from_raw(path: &Path, id: u32, r: RawModelInfo) -> Result<ModelInfo> {
    let fail = |field: String, m: String| DataError::format(path, format!("{id}.{field}"), m);
    if !r.diameter.is_finite() || r.diameter <= 0.0 {
        return Err(fail(
            "diameter".into(),
            format!("must be > 0 mm, got {}", r.diameter),
        ));
    }
    let min = Point3::new(r.min_x, r.min_y, r.min_z) * 1e-3;
    let size = Vector3::new(r.size_x, r.size_y, r.size_z) * 1e-3;
    if size.iter().any(|s| *s < 0.0) {
        return Err(fail(
            "size_x".into(),
            format!("sizes must be >= 0 mm, got {:?}", size * 1e3),
        ));
    }
    let discrete = r
        .symmetries_discrete
        .iter()
        .enumerate()
        .map(|(k, m)| {
            transform_from_mm(m).map_err(|e| fail(format!("symmetries_discrete[{k}]"), e))
        })
        .collect::<Result<_>>()?;
    let continuous = r
        .symmetries_continuous
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let axis = Unit::try_new(Vector3::from(s.axis), 1e-9).ok_or_else(|| {
                fail(
                    format!("symmetries_continuous[{k}].axis"),
                    "axis has zero length".into(),
                )
            })?;
            Ok(ContinuousSymmetry {
                axis,
                offset: Point3::from(s.offset) * 1e-3,
            })
        })
        .collect::<Result<_>>()?;
    Ok(ModelInfo {
        diameter: r.diameter * 1e-3,
        bbox: Aabb {
            min,
            max: min + size,
        },
        symmetry: Symmetry {
            continuous,
            discrete,
        },
    })
}

fn info_to_raw(info: &ModelInfo) -> RawModelInfo {
    let (min, size) = (info.bbox.min * 1e3, info.bbox.size() * 1e3);
    RawModelInfo {
        diameter: info.diameter * 1e3,
        min_x: min.x,
        min_y: min.y,
        min_z: min.z,
        size_x: size.x,
        size_y: size.y,
        size_z: size.z,
        symmetries_discrete: info.symmetry.discrete.iter().map(transform_to_mm).collect(),
        symmetries_continuous: info
            .symmetry
            .continuous
            .iter()
            .map(|s| RawContinuousSymmetry {
                axis: s.axis.into_inner().into(),
                offset: (s.offset * 1e3).into(),
            })
            .collect(),
    }
}

/// `obj_000007.ply` for object 7.
pub fn model_file_name(obj_id: u32) -> String {
    format!("obj_{obj_id:06}.ply")
}

/// Writes `dir/obj_OBJID.ply` (mm, vertex colours; textures baked to the vertices) for each
/// model and `dir/models_info.json`. Creates `dir`.
pub fn write_models(dir: impl AsRef<Path>, models: &[ObjectModel]) -> Result<()> {
    let dir = dir.as_ref();
    std::fs::create_dir_all(dir).map_err(|e| DataError::io(dir, e))?;
    let mut ids = std::collections::BTreeSet::new();
    for model in models {
        if !ids.insert(model.id) {
            return Err(DataError::invalid(
                format!("models[{}].id", model.name),
                format!("object id {} appears twice", model.id),
            ));
        }
        write_ply(
            dir.join(model_file_name(model.id)),
            &model.mesh,
            LengthUnit::Millimetres,
        )?;
    }
    ModelsInfo::from_models(models).write(&dir.join("models_info.json"))
}

/// How to turn BOP models into `ObjectModel`s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelLoading {
    /// Surface points sampled per model (`ObjectModel::points`).
    pub n_points: usize,
    /// Sampling seed; object `id` uses `seed + id`.
    pub seed: u64,
    /// BOP has no masses: mass = density × enclosed mesh volume (kg/m³).
    pub density: f64,
}

/// Loads every model that `models_info.json` in `dir` lists. Diameter and symmetries come
/// from `models_info.json` (BOP's evaluation uses those); the box from the mesh.
pub fn load_models(dir: impl AsRef<Path>, loading: &ModelLoading) -> Result<Vec<ObjectModel>> {
    let dir = dir.as_ref();
    let info_path = dir.join("models_info.json");
    let info = ModelsInfo::read(&info_path)?;
    info.objects
        .into_iter()
        .map(|(id, info)| {
            let ply: PathBuf = dir.join(model_file_name(id));
            let mesh = load_mesh(&ply, LengthUnit::Millimetres)?;
            let mass = loading.density * mesh.volume().abs();
            let name = format!("obj_{id:06}");
            let mut model = ObjectModel::from_mesh(
                id,
                name,
                mesh,
                info.symmetry,
                mass,
                loading.n_points,
                loading.seed + u64::from(id),
            )
            .map_err(|e| e.in_file(&ply))?;
            model.diameter = info.diameter;
            Ok(model)
        })
        .collect()
}
