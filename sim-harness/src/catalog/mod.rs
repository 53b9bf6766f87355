//! The object catalog: the models a scene may contain, looked up by BOP id or name.
//!
//! [`Catalog::builtin`] holds the paper's five grasp objects (ids 1..5: 005_tomato_soup_can,
//! 006_mustard_bottle, 007_tuna_fish_can, 011_banana, 021_bleach_cleanser) as procedural,
//! watertight, vertex-coloured meshes with the real objects' bounding boxes and masses
//! (frames: origin at the box centre, z the long axis, x the wider of the other two), followed by clutter distractors (ids 6..). [`Catalog::from_dir`]
//! loads real meshes instead (e.g. the textured YCB scans, unit "m"), in their files' frames,
//! with BOP YCB-V's ids for YCB-Video names. [`CatalogConfig`] picks one from YAML:
//! `objects: builtin` or `objects: {dir, unit, names, …}`; [`Catalog::with_distractors`]
//! takes the clutter from a folder too.

mod distractors;
mod loft;
mod ycb;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use densegrasp_core::{check_table_top_scale, DataError, Mesh, ObjectModel, Symmetry};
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

/// The YCB-Video classes in their order: BOP YCB-V's object id of a class is its position
/// plus one (005_tomato_soup_can 4, 006_mustard_bottle 5, 007_tuna_fish_can 6, 011_banana 10,
/// 021_bleach_cleanser 12).
pub const YCBV_CLASSES: [&str; 21] = [
    "002_master_chef_can",
    "003_cracker_box",
    "004_sugar_box",
    "005_tomato_soup_can",
    "006_mustard_bottle",
    "007_tuna_fish_can",
    "008_pudding_box",
    "009_gelatin_box",
    "010_potted_meat_can",
    "011_banana",
    "019_pitcher_base",
    "021_bleach_cleanser",
    "024_bowl",
    "025_mug",
    "035_power_drill",
    "036_wood_block",
    "037_scissors",
    "040_large_marker",
    "051_large_clamp",
    "052_extra_large_clamp",
    "061_foam_brick",
];

/// BOP YCB-V's object id of a YCB-Video class name.
pub fn ycbv_id(name: &str) -> Option<u32> {
    YCBV_CLASSES
        .iter()
        .position(|c| *c == name)
        .map(|i| i as u32 + 1)
}

/// The file in a mesh folder that may list masses: `{"NAME": kg, …}`.
pub const MASSES_FILE: &str = "masses_kg.json";

/// Density (kg/m³) that gives folder distractors a mass from their volume: they are never
/// grasped, only placed.
pub const DISTRACTOR_DENSITY: f64 = 400.0;

/// Colours of meshes that bring none (no texture, no vertex colours), one per object in turn,
/// so that untextured objects stay distinguishable.
const UNTEXTURED_COLOURS: [[u8; 3]; 8] = [
    [200, 60, 50],
    [230, 190, 40],
    [60, 140, 210],
    [90, 170, 80],
    [170, 90, 190],
    [240, 130, 40],
    [120, 120, 120],
    [40, 170, 170],
];

/// Where the catalog comes from (YAML: `builtin`, or a map with `dir`, `unit`, `names`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum CatalogConfig {
    /// The built-in procedural objects and distractors ([`Catalog::builtin`]); YAML `builtin`.
    Builtin(BuiltinTag),
    /// Meshes from a folder ([`Catalog::from_dir`]); YAML `{dir, unit, names, …}`.
    Dir(DirCatalog),
}

/// The word `builtin`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BuiltinTag {
    /// The only value: the YAML word `builtin`.
    Builtin,
}

/// Real meshes in a folder: `DIR/NAME/textured.obj`, `DIR/NAME.obj` or `DIR/NAME.ply`
/// (OBJ with MTL and texture, or PLY with vertex colours or a texture).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DirCatalog {
    /// Folder holding the meshes; relative to the config's folder when read by
    /// [`Catalog::from_config`].
    pub dir: PathBuf,
    /// Unit of the mesh files' coordinates (`m` for the YCB models, `mm` for BOP's).
    pub unit: LengthUnit,
    /// Objects to load; empty: every mesh in the folder, by name.
    #[serde(default)]
    pub names: Vec<String>,
    /// BOP object ids, parallel to `names`; empty: BOP YCB-V's ids when every name is a
    /// YCB-Video class ([`YCBV_CLASSES`]), else 1, 2, … in name order.
    #[serde(default)]
    pub ids: Vec<u32>,
    /// Masses in kg, for objects that neither `DIR/masses_kg.json` nor [`YCB_MASSES`] knows.
    #[serde(default)]
    pub masses: BTreeMap<String, f64>,
    /// Read the shapes only (materials and textures not read; for meshes whose MTL names
    /// textures that are not there); each object then gets a colour of its own.
    #[serde(default)]
    pub geometry_only: bool,
}

impl DirCatalog {
    /// The folder's meshes in metres, all of them (`names` empty).
    pub fn all_in(dir: impl Into<PathBuf>) -> Self {
        Self {
            dir: dir.into(),
            unit: LengthUnit::Metres,
            names: Vec::new(),
            ids: Vec::new(),
            masses: BTreeMap::new(),
            geometry_only: false,
        }
    }

    /// The same folder taken from `base` when relative.
    fn relative_to(&self, base: &Path) -> Self {
        Self {
            dir: base.join(&self.dir),
            ..self.clone()
        }
    }

    /// The names asked for, or every mesh in the folder (sorted) when none are.
    fn resolved_names(&self, section: &str) -> Result<Vec<String>, DataError> {
        if !self.dir.is_dir() {
            return Err(DataError::invalid(
                format!("{section}.dir"),
                format!("the mesh folder {} does not exist", self.dir.display()),
            ));
        }
        if !self.names.is_empty() {
            return Ok(self.names.clone());
        }
        let entries = std::fs::read_dir(&self.dir).map_err(|e| DataError::io(&self.dir, e))?;
        let mut names = Vec::new();
        for entry in entries {
            let path = entry.map_err(|e| DataError::io(&self.dir, e))?.path();
            let name = if path.is_dir() {
                path.join("textured.obj")
                    .is_file()
                    .then(|| path.file_name())
                    .flatten()
            } else {
                let mesh = matches!(
                    path.extension().and_then(|e| e.to_str()),
                    Some("obj" | "ply" | "OBJ" | "PLY")
                );
                mesh.then(|| path.file_stem()).flatten()
            };
            if let Some(name) = name.and_then(|n| n.to_str()) {
                names.push(name.to_string());
            }
        }
        names.sort();
        names.dedup();
        if names.is_empty() {
            return Err(DataError::invalid(
                "objects.dir",
                format!(
                    "{} holds no meshes (NAME/textured.obj, NAME.obj or NAME.ply)",
                    self.dir.display()
                ),
            ));
        }
        Ok(names)
    }

    /// The BOP id of each name (see `ids`).
    fn resolved_ids(&self, names: &[String]) -> Result<Vec<u32>, DataError> {
        if !self.ids.is_empty() {
            if self.ids.len() != names.len() {
                return Err(DataError::invalid(
                    "objects.ids",
                    format!("{} ids for {} names", self.ids.len(), names.len()),
                ));
            }
            let mut sorted = self.ids.clone();
            sorted.sort_unstable();
            if sorted.contains(&0) || sorted.windows(2).any(|w| w[0] == w[1]) {
                return Err(DataError::invalid(
                    "objects.ids",
                    format!("{:?}: ids must be distinct and >= 1", self.ids),
                ));
            }
            return Ok(self.ids.clone());
        }
        Ok(names
            .iter()
            .map(|n| ycbv_id(n))
            .collect::<Option<Vec<u32>>>()
            .unwrap_or_else(|| (1..=names.len() as u32).collect()))
    }

    /// Masses of `DIR/masses_kg.json`, if the folder has one.
    fn masses_file(&self) -> Result<BTreeMap<String, f64>, DataError> {
        let path = self.dir.join(MASSES_FILE);
        if !path.is_file() {
            return Ok(BTreeMap::new());
        }
        let text = std::fs::read_to_string(&path).map_err(|e| DataError::io(&path, e))?;
        let masses: BTreeMap<String, f64> = serde_json::from_str(&text)
            .map_err(|e| DataError::format(&path, "(document)", e.to_string()))?;
        if let Some((name, m)) = masses.iter().find(|(_, m)| !(m.is_finite() && **m > 0.0)) {
            return Err(DataError::format(
                &path,
                name,
                format!("mass must be finite and > 0 kg, got {m}"),
            ));
        }
        Ok(masses)
    }

    /// Loads the meshes of `names` with `ids`; `mass` gives each object's mass (or why not);
    /// errors name `section` (`objects`, `distractors`).
    fn load(
        &self,
        section: &str,
        names: &[String],
        ids: &[u32],
        geometry_only: bool,
        mass: impl Fn(&str, &Mesh) -> Result<f64, DataError>,
    ) -> Result<Vec<ObjectModel>, DataError> {
        let options = MeshOptions {
            unit: self.unit,
            fallback_color: None,
            geometry_only,
        };
        let mut untextured = 0;
        names
            .iter()
            .zip(ids)
            .enumerate()
            .map(|(i, (name, &id))| {
                let path = mesh_file(&self.dir, name).ok_or_else(|| {
                    DataError::invalid(
                        format!("{section}.names[{i}]"),
                        format!("no mesh for `{name}` in {}", self.dir.display()),
                    )
                })?;
                let mut mesh = load_mesh_with(&path, &options)?;
                if mesh.texture.is_none() && mesh.colors.is_none() {
                    let colour = UNTEXTURED_COLOURS[untextured % UNTEXTURED_COLOURS.len()];
                    untextured += 1;
                    tracing::info!(
                        object = name.as_str(),
                        mesh = %path.display(),
                        ?colour,
                        "no texture or vertex colours: rendered in one colour of its own"
                    );
                    mesh.colors = Some(vec![colour; mesh.positions.len()]);
                }
                if let Err(e) = mesh.check_watertight(name) {
                    tracing::warn!(
                        mesh = %path.display(),
                        "{e}: a volume-based mass and the physics' inertia may be off"
                    );
                }
                // The box's diagonal bounds the diameter from above and costs nothing: a unit
                // mistake is a factor 1000, far beyond the difference.
                let aabb = mesh.aabb();
                check_table_top_scale((aabb.max - aabb.min).norm()).map_err(|m| {
                    DataError::format(
                        &path,
                        "unit",
                        format!("read in {}: {m}", self.unit.as_str()),
                    )
                })?;
                let mass = mass(name, &mesh)?;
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
            .collect()
    }
}

/// The models of a world: annotated objects and unannotated clutter, ids unique across both.
#[derive(Clone, Debug)]
pub struct Catalog {
    /// The annotated objects: the ones that get ground truth and that the protocol grasps.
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

    /// Loads the objects of `config` from its folder (ids: see [`DirCatalog::ids`]), followed
    /// by the builtin distractors. Masses come from the config, then `DIR/masses_kg.json`,
    /// then [`YCB_MASSES`]; an object none of them knows is an error naming it.
    pub fn from_dir(config: &DirCatalog) -> Result<Self, DataError> {
        let names = config.resolved_names("objects")?;
        let ids = config.resolved_ids(&names)?;
        let file = config.masses_file()?;
        let objects = config.load("objects", &names, &ids, config.geometry_only, |name, _| {
            config
                .masses
                .get(name)
                .or_else(|| file.get(name))
                .copied()
                .or_else(|| YCB_MASSES.iter().find(|m| m.0 == name).map(|m| m.1))
                .ok_or_else(|| {
                    DataError::invalid(
                        format!("objects.masses.{name}"),
                        format!(
                            "unknown mass: give it in the config or in {}",
                            config.dir.join(MASSES_FILE).display()
                        ),
                    )
                })
        })?;
        Self::with_builtin_distractors(objects)
    }

    /// The catalog a config names; a relative `dir` is taken from `base` (the config's folder).
    pub fn from_config(config: &CatalogConfig, base: &Path) -> Result<Self, DataError> {
        match config {
            CatalogConfig::Builtin(_) => Self::builtin(),
            CatalogConfig::Dir(dir) => Self::from_dir(&dir.relative_to(base)),
        }
    }

    /// The same objects with the distractors `config` names (relative to `base`) in place of
    /// the current ones. From a folder: its shapes only (they are painted by whoever renders
    /// them), every mesh but the catalog's objects when `names` is empty, ids following the
    /// objects', masses from their volume at [`DISTRACTOR_DENSITY`].
    pub fn with_distractors(self, config: &CatalogConfig, base: &Path) -> Result<Self, DataError> {
        let dir = match config {
            CatalogConfig::Builtin(_) => return Self::with_builtin_distractors(self.objects),
            CatalogConfig::Dir(dir) => dir.relative_to(base),
        };
        let names: Vec<String> = dir
            .resolved_names("distractors")?
            .into_iter()
            .filter(|n| dir.names.contains(n) || self.objects.iter().all(|o| &o.name != n))
            .collect();
        let first_id = self.objects.iter().map(|o| o.id).max().unwrap_or(0) + 1;
        let ids: Vec<u32> = (first_id..).take(names.len()).collect();
        let distractors = dir.load("distractors", &names, &ids, true, |name, mesh| {
            let mass = mesh.volume() * DISTRACTOR_DENSITY;
            if mass.is_finite() && mass > 0.0 {
                Ok(mass)
            } else {
                Err(DataError::invalid(
                    format!("distractors.{name}"),
                    format!("the mesh encloses no volume ({} m³)", mesh.volume()),
                ))
            }
        })?;
        Ok(Self {
            objects: self.objects,
            distractors,
        })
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
