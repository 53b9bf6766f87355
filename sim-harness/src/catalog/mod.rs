//! The object catalog: the models a scene may contain, looked up by BOP id or name.
//!
//! [`Catalog::builtin`] holds the paper's five grasp objects (ids 1..5: 005_tomato_soup_can,
//! 006_mustard_bottle, 007_tuna_fish_can, 011_banana, 021_bleach_cleanser) as procedural,
//! watertight, vertex-coloured meshes with the real objects' bounding boxes and masses
//! (frames: origin at the box centre, z the long axis, x the wider of the other two), followed by clutter distractors (ids 6..). [`Catalog::from_dir`]
//! loads real meshes instead (e.g. the YCB-Video models, unit "m"), in their files' frames.
//! [`CatalogConfig`] picks one from YAML: `objects: builtin` or `objects: {dir, unit, names}`.

mod distractors;
mod loft;
mod ycb;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use densegrasp_core::{DataError, Mesh, ObjectModel, Symmetry};
use perception::mesh_io::{load_mesh_with, LengthUnit, MeshOptions};
use serde::{Deserialize, Serialize};

pub use loft::{fit_to_box, loft, stack_along_z, Ring, Station};

/// An RGB colour of a painted region.
pub type Paint = [u8; 3];

/// Surface points sampled per model (the YCB-Video evaluation uses 2621).
pub const MODEL_POINTS: usize = 2000;

/// A procedural object: its generator and real-world facts.
pub struct ProceduralObject {
    /// The model's name: the YCB name of a grasp object (e.g. `005_tomato_soup_can`) or
    /// `distractor_*`.
    pub name: &'static str,
    /// Bounding box of the real object, x × y × z in millimetres (object frame).
    pub size_mm: [f64; 3],
    /// Mass of the real object, kg (the grasp force checks).
    pub mass: f64,
    /// The object's symmetries in its frame, as `models_info.json` declares them (e.g. the
    /// cans' rotation about z).
    pub symmetry: fn() -> Symmetry,
    /// Generates the watertight, vertex-coloured mesh at any scale; [`ProceduralObject::model`]
    /// scales it to `size_mm` and centres it.
    pub build: fn() -> Mesh,
}

impl ProceduralObject {
    /// The object as a model: built, scaled to its real size, centred, points sampled.
    pub fn model(&self, id: u32) -> Result<ObjectModel, DataError> {
        let mut mesh = (self.build)();
        let [x, y, z] = self.size_mm;
        fit_to_box(&mut mesh, nalgebra::Vector3::new(x, y, z) / 1000.0);
        ObjectModel::from_mesh(
            id,
            self.name,
            mesh,
            (self.symmetry)(),
            self.mass,
            MODEL_POINTS,
            u64::from(id),
        )
    }
}

/// Masses (kg) of the real YCB objects the catalog knows, for models loaded from files.
pub const YCB_MASSES: [(&str, f64); 5] = [
    ("005_tomato_soup_can", 0.349),
    ("006_mustard_bottle", 0.603),
    ("007_tuna_fish_can", 0.171),
    ("011_banana", 0.066),
    ("021_bleach_cleanser", 1.131),
];

/// Where the catalog comes from (YAML: `builtin`, or a map with `dir`, `unit`, `names`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum CatalogConfig {
    /// The built-in procedural objects and distractors ([`Catalog::builtin`]); YAML `builtin`.
    Builtin(BuiltinTag),
    /// Meshes from a folder ([`Catalog::from_dir`]); YAML `{dir, unit, names, masses}`.
    Dir(DirCatalog),
}

/// The word `builtin`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BuiltinTag {
    /// The only value: the YAML word `builtin`.
    Builtin,
}

/// Real meshes in a folder: `DIR/NAME/textured.obj`, `DIR/NAME.obj` or `DIR/NAME.ply`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DirCatalog {
    /// Folder holding the meshes; relative to the config's folder when read by
    /// [`Catalog::from_config`].
    pub dir: PathBuf,
    /// Unit of the mesh files' coordinates (`m` for the YCB-Video models, `mm` for BOP's).
    pub unit: LengthUnit,
    /// Objects in BOP id order (ids 1, 2, …).
    pub names: Vec<String>,
    /// Masses in kg for objects not in [`YCB_MASSES`].
    #[serde(default)]
    pub masses: BTreeMap<String, f64>,
}

/// The models of a world: annotated objects and unannotated clutter, ids unique across both.
#[derive(Clone, Debug)]
pub struct Catalog {
    /// The annotated objects, ids 1, 2, …: the ones that get ground truth and that the
    /// protocol grasps.
    pub objects: Vec<ObjectModel>,
    /// Clutter without annotations, ids following the objects'.
    pub distractors: Vec<ObjectModel>,
}

impl Catalog {
    /// The five procedural grasp objects (ids 1..5) and the distractors (ids 6..).
    pub fn builtin() -> Result<Self, DataError> {
        let objects = numbered_models(&ycb::grasp_objects(), 1)?;
        Self::with_builtin_distractors(objects)
    }

    /// Loads `names` from `dir` (ids 1.. in that order), followed by the builtin distractors.
    pub fn from_dir(config: &DirCatalog) -> Result<Self, DataError> {
        let options = MeshOptions {
            unit: config.unit,
            fallback_color: Some([150, 150, 150]),
        };
        let objects = config
            .names
            .iter()
            .enumerate()
            .map(|(i, name)| {
                let field = format!("objects.names[{i}]");
                let path = mesh_file(&config.dir, name).ok_or_else(|| {
                    DataError::invalid(
                        &field,
                        format!("no mesh for `{name}` in {}", config.dir.display()),
                    )
                })?;
                let mass = config
                    .masses
                    .get(name)
                    .copied()
                    .or_else(|| YCB_MASSES.iter().find(|m| m.0 == name).map(|m| m.1))
                    .ok_or_else(|| {
                        DataError::invalid(
                            format!("objects.masses.{name}"),
                            "unknown mass: give it in the config",
                        )
                    })?;
                let mesh = load_mesh_with(&path, &options)?;
                let id = i as u32 + 1;
                ObjectModel::from_mesh(
                    id,
                    name.clone(),
                    mesh,
                    Symmetry::none(),
                    mass,
                    MODEL_POINTS,
                    u64::from(id),
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        Self::with_builtin_distractors(objects)
    }

    /// The catalog a config names; a relative `dir` is taken from `base` (the config's folder).
    pub fn from_config(config: &CatalogConfig, base: &Path) -> Result<Self, DataError> {
        match config {
            CatalogConfig::Builtin(_) => Self::builtin(),
            CatalogConfig::Dir(dir) => Self::from_dir(&DirCatalog {
                dir: base.join(&dir.dir),
                ..dir.clone()
            }),
        }
    }

    fn with_builtin_distractors(objects: Vec<ObjectModel>) -> Result<Self, DataError> {
        let first_id = objects.iter().map(|o| o.id).max().unwrap_or(0) + 1;
        let distractors = numbered_models(&distractors::distractor_objects(), first_id)?;
        Ok(Self {
            objects,
            distractors,
        })
    }

    /// Every model, annotated ones first.
    pub fn all(&self) -> impl Iterator<Item = &ObjectModel> {
        self.objects.iter().chain(&self.distractors)
    }

    /// The model with BOP id `id`, object or distractor; `None` when the catalog has none.
    pub fn by_id(&self, id: u32) -> Option<&ObjectModel> {
        self.all().find(|o| o.id == id)
    }

    /// The model called `name`, object or distractor; `None` when the catalog has none.
    pub fn by_name(&self, name: &str) -> Option<&ObjectModel> {
        self.all().find(|o| o.name == name)
    }
}

fn numbered_models(
    objects: &[ProceduralObject],
    first_id: u32,
) -> Result<Vec<ObjectModel>, DataError> {
    objects
        .iter()
        .zip(first_id..)
        .map(|(o, id)| o.model(id))
        .collect()
}

fn mesh_file(dir: &Path, name: &str) -> Option<PathBuf> {
    [
        dir.join(name).join("textured.obj"),
        dir.join(format!("{name}.obj")),
        dir.join(format!("{name}.ply")),
    ]
    .into_iter()
    .find(|p| p.is_file())
}
