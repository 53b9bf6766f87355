//! Each object's convex decomposition (parry's VHACD, hulls of the mesh's own vertices): the
//! collision shape of its dynamic body. A mesh that fills nearly all of its convex hull is
//! that one hull: VHACD would only cut it into overlapping pieces, whose seams make rapier's
//! contacts with the table pump energy into a lying can until it spins away. Decomposing takes a while, so every mesh is decomposed
//! once per run (kept in memory) and, with a cache folder, once per mesh and VHACD settings
//! (kept on disk as JSON, named by a hash of both).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use densegrasp_core::{mix, write_atomic, DataError, Mesh};
use nalgebra::{Isometry3, Point3};
use parry3d_f64::mass_properties::MassProperties;
use parry3d_f64::shape::{ConvexPolyhedron, Shape, SharedShape};
use parry3d_f64::transformation::vhacd::{VHACDParameters, VHACD};
use serde::{Deserialize, Serialize};

use super::config::PhysicsConfig;
use super::feet::{feet, resting_planes};

/// Convex pieces of one object, model frame: the vertices of each piece's hull.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConvexPieces {
    /// Vertices of each piece (its convex hull is the piece), metres.
    pub hulls: Vec<Vec<Point3<f64>>>,
}

impl ConvexPieces {
    /// VHACD's decomposition of `mesh` with `config`'s settings; `name` is the object's, for
    /// the error when no piece has volume.
    pub fn decompose(mesh: &Mesh, config: &PhysicsConfig, name: &str) -> Result<Self, DataError> {
        if let Some(hull) = ConvexPolyhedron::from_convex_hull(&mesh.positions) {
            if mesh.volume() >= CONVEX_SHARE * hull.mass_properties(1.0).mass() {
                // The hull's own vertices: a mesh repeats corners per face (colours, seams).
                return Ok(Self {
                    hulls: vec![hull.points().to_vec()],
                });
            }
        }
        let decomposition = VHACD::decompose(
            &vhacd_parameters(config),
            &mesh.positions,
            &mesh.triangles,
            true,
        );
        let hulls: Vec<Vec<Point3<f64>>> = decomposition
            .compute_exact_convex_hulls(&mesh.positions, &mesh.triangles)
            .into_iter()
            .map(|(vertices, _)| vertices)
            .filter(|v| SharedShape::convex_hull(v).is_some())
            .collect();
        if hulls.is_empty() {
            return Err(DataError::invalid(
                format!("{name}.mesh"),
                "the convex decomposition has no piece with volume",
            ));
        }
        Ok(Self { hulls })
    }

    /// The pieces as one compound collision shape (model frame), each with the feet of its
    /// flat supports.
    pub fn shape(&self) -> SharedShape {
        let hulls = self.polyhedra();
        let com = self.mass_properties(1.0).local_com;
        let resting = resting_planes(&hulls, &com);
        let parts = hulls
            .into_iter()
            .flat_map(|hull| {
                let feet = feet(&hull, &resting);
                std::iter::once(SharedShape::new(hull)).chain(feet)
            })
            .map(|s| (Isometry3::identity(), s))
            .collect();
        SharedShape::compound(parts)
    }

    fn polyhedra(&self) -> Vec<ConvexPolyhedron> {
        self.hulls
            .iter()
            .filter_map(|v| ConvexPolyhedron::from_convex_hull(v))
            .collect()
    }

    /// Mass properties of the pieces (not their feet) filled to `mass` kg.
    pub fn mass_properties(&self, mass: f64) -> MassProperties {
        let hulls = self.polyhedra();
        let volume: f64 = hulls.iter().map(|h| h.mass_properties(1.0).mass()).sum();
        let density = mass / volume.max(f64::MIN_POSITIVE);
        hulls.iter().map(|h| h.mass_properties(density)).sum()
    }
}

/// A mesh whose volume is at least this share of its convex hull's is treated as convex.
const CONVEX_SHARE: f64 = 0.95;

fn vhacd_parameters(config: &PhysicsConfig) -> VHACDParameters {
    VHACDParameters {
        resolution: config.vhacd_resolution,
        concavity: config.vhacd_concavity,
        max_convex_hulls: config.max_convex_pieces,
        ..VHACDParameters::default()
    }
}

/// Decompositions computed so far in this run, and the folder that keeps them between runs.
pub struct PieceCache {
    config: PhysicsConfig,
    dir: Option<PathBuf>,
    memory: Mutex<BTreeMap<u64, Arc<ConvexPieces>>>,
}

impl PieceCache {
    /// A cache for `config`'s VHACD settings, on disk in `config.cache_dir` when given.
    pub fn new(config: &PhysicsConfig) -> Self {
        Self {
            config: config.clone(),
            dir: config.cache_dir.clone(),
            memory: Mutex::new(BTreeMap::new()),
        }
    }

    /// The pieces of `mesh` (object `name`): from memory, from the cache folder, or decomposed
    /// now (and then kept in both). An unreadable cache file is decomposed again and replaced.
    pub fn pieces(&self, mesh: &Mesh, name: &str) -> Result<Arc<ConvexPieces>, DataError> {
        let key = self.key(mesh);
        if let Some(found) = self.memory.lock().ok().and_then(|m| m.get(&key).cloned()) {
            return Ok(found);
        }
        let file = self
            .dir
            .as_ref()
            .map(|d| d.join(format!("{key:016x}.json")));
        let pieces = match file.as_deref().and_then(read_cached) {
            Some(p) => p,
            None => {
                let p = ConvexPieces::decompose(mesh, &self.config, name)?;
                if let Some(path) = &file {
                    store(path, &p)?;
                }
                p
            }
        };
        let pieces = Arc::new(pieces);
        if let Ok(mut m) = self.memory.lock() {
            m.insert(key, pieces.clone());
        }
        Ok(pieces)
    }

    /// A hash of the mesh's vertices and triangles and of the VHACD settings.
    fn key(&self, mesh: &Mesh) -> u64 {
        let c = &self.config;
        let settings = [
            u64::from(c.vhacd_resolution),
            c.vhacd_concavity.to_bits(),
            u64::from(c.max_convex_pieces),
        ];
        let vertices = mesh
            .positions
            .iter()
            .flat_map(|p| p.coords.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
        let triangles = mesh.triangles.iter().flatten().map(|&i| u64::from(i));
        settings
            .into_iter()
            .chain(vertices)
            .chain(triangles)
            .fold(0x0D3C_0A5E, mix)
    }
}

fn read_cached(path: &Path) -> Option<ConvexPieces> {
    let text = std::fs::read_to_string(path).ok()?;
    match serde_json::from_str::<ConvexPieces>(&text) {
        Ok(p) if !p.hulls.is_empty() => Some(p),
        _ => {
            tracing::warn!(
                "{}: not a convex decomposition; decomposing again",
                path.display()
            );
            None
        }
    }
}

fn store(path: &Path, pieces: &ConvexPieces) -> Result<(), DataError> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| DataError::io(dir, e))?;
    }
    let json =
        serde_json::to_string(pieces).map_err(|e| DataError::invalid("pieces", e.to_string()))?;
    write_atomic(path, json.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn a_box_is_one_piece_with_a_solid_boxs_inertia_and_the_cache_keeps_it_on_disk() {
        let mesh = Mesh::cuboid(Point3::origin(), Vector3::new(0.04, 0.06, 0.1), [9, 9, 9]);
        let dir = tempfile::tempdir().unwrap();
        let config = PhysicsConfig {
            cache_dir: Some(dir.path().to_path_buf()),
            ..PhysicsConfig::default()
        };
        let cache = PieceCache::new(&config);
        let pieces = cache.pieces(&mesh, "box").unwrap();
        assert_eq!(pieces.hulls.len(), 1);
        // 2 kg: I = m·(b² + c²)/12 about each axis, the centre of mass at the centre.
        let mass = pieces.mass_properties(2.0);
        assert!((mass.mass() - 2.0).abs() < 1e-9, "{}", mass.mass());
        assert!(mass.local_com.coords.norm() < 1e-12);
        let mut inertia: Vec<f64> = mass.principal_inertia().iter().copied().collect();
        inertia.sort_by(f64::total_cmp);
        let (a, b, c) = (0.04f64, 0.06f64, 0.1f64);
        let mut expected = [b * b + c * c, a * a + c * c, a * a + b * b].map(|s| 2.0 * s / 12.0);
        expected.sort_by(f64::total_cmp);
        for (i, e) in inertia.iter().zip(expected) {
            assert!(
                (i - e).abs() < 1e-9 * e.max(1e-6),
                "{inertia:?} vs {expected:?}"
            );
        }
        let files: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(files.len(), 1);
        // A fresh cache reads the file; a changed mesh is another key.
        let again = PieceCache::new(&config).pieces(&mesh, "box").unwrap();
        assert_eq!(*again, *pieces);
        let taller = Mesh::cuboid(Point3::origin(), Vector3::new(0.04, 0.06, 0.2), [9, 9, 9]);
        assert_ne!(cache.key(&taller), cache.key(&mesh));
    }
}
