//! A mesh prepared once for rendering: per-corner shading normals and the albedo source.

use std::collections::HashMap;
use std::sync::Arc;

use densegrasp_core::Result;
use densegrasp_core::{Mesh, Texture};
use nalgebra::{Point3, Vector3};

/// Faces meeting at a steeper angle than this keep separate normals (a can's rim stays sharp,
/// its side is shaded smoothly).
const CREASE_ANGLE_DEG: f64 = 40.0;

/// Where a surface point gets its colour from.
#[derive(Clone, Debug)]
pub(crate) enum Albedo {
    /// Per-vertex colours, 0–255 as f32, interpolated across each triangle.
    Vertex(Vec<[f32; 3]>),
    /// Per-vertex UVs with a per-pixel texture lookup.
    Texture {
        uvs: Vec<[f32; 2]>,
        texture: Arc<Texture>,
    },
}

/// A [`Mesh`] with what the rasterizer needs precomputed. Build it once per object model and
/// reuse it for every frame; [`RenderMesh::repainted`] shares the geometry.
#[derive(Clone, Debug)]
pub struct RenderMesh {
    pub(crate) positions: Arc<Vec<Point3<f64>>>,
    pub(crate) triangles: Arc<Vec<[u32; 3]>>,
    /// Unit shading normal of each triangle corner in the model frame: the area-weighted mean
    /// of the faces around the corner's position that lie within the crease angle.
    pub(crate) corner_normals: Arc<Vec<[Vector3<f64>; 3]>>,
    pub(crate) albedo: Albedo,
}

/// A new look for a [`RenderMesh`].
#[derive(Clone, Debug)]
pub enum Paint {
    /// One colour everywhere.
    Colour([u8; 3]),
    /// A texture, with one texture coordinate per vertex of the mesh.
    Texture {
        /// Per-vertex UVs (see [`Texture::sample`]).
        uvs: Vec<[f32; 2]>,
        /// The image.
        texture: Arc<Texture>,
    },
}

impl RenderMesh {
    /// Validates `mesh` (`name` prefixes the field in errors) and precomputes its normals.
    pub fn new(mesh: &Mesh, name: &str) -> Result<Self> {
        mesh.validate(name)?;
        let albedo = match (&mesh.texture, &mesh.uvs) {
            (Some(texture), Some(uvs)) => Albedo::Texture {
                uvs: uvs.clone(),
                texture: Arc::clone(texture),
            },
            _ => Albedo::Vertex(
                (0..mesh.positions.len())
                    .map(|i| mesh.vertex_color(i).map(f32::from))
                    .collect(),
            ),
        };
        Ok(Self {
            positions: Arc::new(mesh.positions.clone()),
            triangles: Arc::new(mesh.triangles.clone()),
            corner_normals: Arc::new(corner_normals(mesh)),
            albedo,
        })
    }

    /// The same geometry with another look (no normals recomputed); `None` when a texture's
    /// UVs do not match the vertex count.
    pub fn repainted(&self, paint: Paint) -> Option<Self> {
        let albedo = match paint {
            Paint::Colour(rgb) => Albedo::Vertex(vec![rgb.map(f32::from); self.positions.len()]),
            Paint::Texture { uvs, texture } => {
                if uvs.len() != self.positions.len() {
                    return None;
                }
                Albedo::Texture { uvs, texture }
            }
        };
        Some(Self {
            positions: Arc::clone(&self.positions),
            triangles: Arc::clone(&self.triangles),
            corner_normals: Arc::clone(&self.corner_normals),
            albedo,
        })
    }

    /// Vertex positions, model frame, metres.
    pub fn positions(&self) -> &[Point3<f64>] {
        &self.positions
    }

    /// Triangles of the mesh, the renderer's unit of work.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }
}

fn corner_normals(mesh: &Mesh) -> Vec<[Vector3<f64>; 3]> {
    // Area-weighted (unnormalised) and unit face normals.
    let weighted: Vec<Vector3<f64>> = (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = mesh.triangle(t);
            (b - a).cross(&(c - a))
        })
        .collect();
    let unit: Vec<Vector3<f64>> = weighted
        .iter()
        .map(|n| n.try_normalize(0.0).unwrap_or_else(Vector3::zeros))
        .collect();
    // Faces around each position (welded, so UV seams do not split the shading).
    let mut first_at: HashMap<[u64; 3], usize> = HashMap::new();
    let weld: Vec<usize> = mesh
        .positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            *first_at
                .entry([p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
                .or_insert(i)
        })
        .collect();
    let mut faces_at: Vec<Vec<u32>> = vec![Vec::new(); mesh.positions.len()];
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for &v in tri {
            faces_at[weld[v as usize]].push(t as u32);
        }
    }
    let cos_crease = CREASE_ANGLE_DEG.to_radians().cos();
    mesh.triangles
        .iter()
        .enumerate()
        .map(|(t, tri)| {
            tri.map(|v| {
                let sum: Vector3<f64> = faces_at[weld[v as usize]]
                    .iter()
                    .filter(|&&f| unit[f as usize].dot(&unit[t]) >= cos_crease)
                    .map(|&f| weighted[f as usize])
                    .sum();
                sum.try_normalize(0.0).unwrap_or(unit[t])
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles folded along a shared edge: a gentle fold shares the averaged normal,
    /// a sharp one keeps the face normals.
    #[test]
    fn crease_angle_separates_sharp_folds_only() {
        let fold = |height: f64| {
            let p = vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
                Point3::new(-1.0, 0.5, height),
                Point3::new(1.0, 0.5, height),
            ];
            // Two triangles sharing the edge 0–1, folded by `height`.
            Mesh::uniform(p, vec![[0, 1, 2], [1, 0, 3]], [0, 0, 0])
        };
        // Gentle fold (each face tilted ~11°): the shared corners get the mean normal, +z.
        let gentle = RenderMesh::new(&fold(0.2), "gentle").unwrap();
        let n = gentle.corner_normals[0][0];
        assert!((n - Vector3::z()).norm() < 1e-12, "{n}");
        // Sharp fold (each face tilted ~63°): corners keep their face normal.
        let sharp_mesh = fold(2.0);
        let sharp = RenderMesh::new(&sharp_mesh, "sharp").unwrap();
        let n = sharp.corner_normals[0][0];
        assert!((n - sharp_mesh.face_normal(0)).norm() < 1e-12, "{n}");
    }
}
