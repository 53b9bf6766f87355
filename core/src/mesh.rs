//! Triangle meshes with optional per-vertex colours or a UV-mapped texture.

use std::collections::HashMap;
use std::sync::Arc;

use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::aabb::Aabb;
use crate::error::{DataError, Result};

/// An RGB texture, row-major, row 0 at the top (image convention; UV v = 0 is the bottom row).
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Row-major texels, 3 bytes each.
    pub rgb: Vec<u8>,
}

impl Texture {
    /// Bilinear lookup with wrap-around (tiling), UV with v pointing up: texel (x, y) has its
    /// centre at u = (x + ½) / width, v = 1 − (y + ½) / height. Channels 0–255.
    pub fn sample(&self, u: f32, v: f32) -> [f32; 3] {
        let (w, h) = (self.width as usize, self.height as usize);
        let x = (u - u.floor()) * w as f32 - 0.5;
        let y = (1.0 - (v - v.floor())) * h as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        // Wrap: -1 is the last column or row, `w` the first.
        let wrap = |i: f32, n: usize| (i as isize).rem_euclid(n as isize) as usize;
        let (xa, xb) = (wrap(x0, w), wrap(x0 + 1.0, w));
        let (ya, yb) = (wrap(y0, h), wrap(y0 + 1.0, h));
        let texel = |x: usize, y: usize, k: usize| f32::from(self.rgb[3 * (y * w + x) + k]);
        std::array::from_fn(|k| {
            let top = texel(xa, ya, k) * (1.0 - fx) + texel(xb, ya, k) * fx;
            let bottom = texel(xa, yb, k) * (1.0 - fx) + texel(xb, yb, k) * fx;
            top * (1.0 - fy) + bottom * fy
        })
    }
}

/// A triangle mesh in metres. Triangles are counter-clockwise seen from outside.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// Vertex positions, metres.
    pub positions: Vec<Point3<f64>>,
    /// Vertex indices, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// Per-vertex colour, if the mesh has one.
    pub colors: Option<Vec<[u8; 3]>>,
    /// Per-vertex texture coordinates; meaningful together with `texture`.
    pub uvs: Option<Vec<[f32; 2]>>,
    /// Texture the UVs sample, shared between meshes.
    pub texture: Option<Arc<Texture>>,
}

impl Mesh {
    /// A mesh with one colour on every vertex.
    pub fn uniform(positions: Vec<Point3<f64>>, triangles: Vec<[u32; 3]>, rgb: [u8; 3]) -> Self {
        let colors = Some(vec![rgb; positions.len()]);
        Self {
            positions,
            triangles,
            colors,
            uvs: None,
            texture: None,
        }
    }

    /// An axis-aligned closed box of `size` around `centre`, outward-facing triangles.
    pub fn cuboid(centre: Point3<f64>, size: Vector3<f64>, rgb: [u8; 3]) -> Self {
        let h = size / 2.0;
        // Vertex i has x from bit 0, y from bit 1, z from bit 2.
        let positions: Vec<Point3<f64>> = (0..8)
            .map(|i| {
                let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
                centre + Vector3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)
            })
            .collect();
        let triangles = vec![
            [0, 2, 3],
            [0, 3, 1],
            [4, 5, 7],
            [4, 7, 6],
            [0, 1, 5],
            [0, 5, 4],
            [2, 6, 7],
            [2, 7, 3],
            [0, 4, 6],
            [0, 6, 2],
            [1, 3, 7],
            [1, 7, 5],
        ];
        Self::uniform(positions, triangles, rgb)
    }

    /// Checks indices, finiteness and attribute lengths; `name` prefixes the field in errors.
    pub fn validate(&self, name: &str) -> Result<()> {
        if self.triangles.is_empty() {
            return Err(DataError::invalid(
                format!("{name}.triangles"),
                "mesh has no triangles",
            ));
        }
        if let Some(i) = self
            .positions
            .iter()
            .position(|p| !p.coords.iter().all(|c| c.is_finite()))
        {
            return Err(DataError::invalid(
                format!("{name}.positions[{i}]"),
                "vertex is not finite",
            ));
        }
        let n = self.positions.len() as u32;
        if let Some(t) = self
            .triangles
            .iter()
            .position(|t| t.iter().any(|&i| i >= n))
        {
            return Err(DataError::invalid(
                format!("{name}.triangles[{t}]"),
                format!("index out of range (mesh has {n} vertices)"),
            ));
        }
        let check_len = |field: &str, len: Option<usize>| match len {
            Some(l) if l != self.positions.len() => Err(DataError::invalid(
                format!("{name}.{field}"),
                format!("{l} entries for {} vertices", self.positions.len()),
            )),
            _ => Ok(()),
        };
        check_len("colors", self.colors.as_ref().map(Vec::len))?;
        check_len("uvs", self.uvs.as_ref().map(Vec::len))?;
        if self.texture.is_some() && self.uvs.is_none() {
            return Err(DataError::invalid(
                format!("{name}.uvs"),
                "a texture needs texture coordinates",
            ));
        }
        Ok(())
    }

    /// Checks that the surface is closed and consistently oriented: every edge is used exactly
    /// once in each direction, after welding vertices that share a position (seams of UV maps
    /// duplicate vertices). Degenerate (zero-area) triangles are ignored.
    pub fn check_watertight(&self, name: &str) -> Result<()> {
        let weld = self.position_welding();
        let mut directed: HashMap<(u32, u32), u32> = HashMap::new();
        for t in &self.triangles {
            let w = [
                weld[t[0] as usize],
                weld[t[1] as usize],
                weld[t[2] as usize],
            ];
            if w[0] == w[1] || w[1] == w[2] || w[0] == w[2] {
                continue;
            }
            for k in 0..3 {
                *directed.entry((w[k], w[(k + 1) % 3])).or_default() += 1;
            }
        }
        for (&(a, b), &count) in &directed {
            let reverse = directed.get(&(b, a)).copied().unwrap_or(0);
            if count != 1 || reverse != 1 {
                let p = self.positions[a as usize];
                return Err(DataError::invalid(
                    format!("{name}.triangles"),
                    format!(
                        "not watertight: edge at ({:.4}, {:.4}, {:.4}) is used {count}× forward and {reverse}× backward",
                        p.x, p.y, p.z
                    ),
                ));
            }
        }
        Ok(())
    }

    /// For each vertex, the index of the first vertex at exactly the same position.
    fn position_welding(&self) -> Vec<u32> {
        let mut first: HashMap<[u64; 3], u32> = HashMap::new();
        self.positions
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let key = [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
                *first.entry(key).or_insert(i as u32)
            })
            .collect()
    }

    /// The vertices' bounding box.
    pub fn aabb(&self) -> Aabb {
        Aabb::from_points(&self.positions)
    }

    /// The corners of triangle `t`.
    pub fn triangle(&self, t: usize) -> [Point3<f64>; 3] {
        let [a, b, c] = self.triangles[t];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Area-weighted unit normal of triangle `t` (zero for a degenerate triangle).
    pub fn face_normal(&self, t: usize) -> Vector3<f64> {
        let [a, b, c] = self.triangle(t);
        (b - a)
            .cross(&(c - a))
            .try_normalize(0.0)
            .unwrap_or_else(Vector3::zeros)
    }

    /// Total triangle area, m².
    pub fn surface_area(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| {
                let [a, b, c] = self.triangle(t);
                0.5 * (b - a).cross(&(c - a)).norm()
            })
            .sum()
    }

    /// Enclosed volume (positive for an outward-oriented closed mesh).
    pub fn volume(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| {
                let [a, b, c] = self.triangle(t);
                a.coords.dot(&b.coords.cross(&c.coords)) / 6.0
            })
            .sum()
    }

    /// Centroid of the enclosed solid (uniform density, signed tetrahedra from the origin);
    /// `None` when the mesh encloses no volume (open or flat).
    pub fn volume_centroid(&self) -> Option<Point3<f64>> {
        let mut volume = 0.0;
        let mut moment = Vector3::zeros();
        for t in 0..self.triangles.len() {
            let [a, b, c] = self.triangle(t);
            let v = a.coords.dot(&b.coords.cross(&c.coords)) / 6.0;
            volume += v;
            moment += (a.coords + b.coords + c.coords) * (v / 4.0);
        }
        (volume.abs() > 1e-12).then(|| Point3::from(moment / volume))
    }

    /// `n` points drawn uniformly over the surface (area-weighted), deterministic in `seed`.
    pub fn sample_surface(&self, n: usize, seed: u64) -> Vec<Point3<f64>> {
        let mut cumulative = Vec::with_capacity(self.triangles.len());
        let mut total = 0.0;
        for t in 0..self.triangles.len() {
            let [a, b, c] = self.triangle(t);
            total += 0.5 * (b - a).cross(&(c - a)).norm();
            cumulative.push(total);
        }
        if total <= 0.0 {
            return Vec::new();
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let r = rng.random::<f64>() * total;
                let t = cumulative
                    .partition_point(|&c| c < r)
                    .min(cumulative.len() - 1);
                let [a, b, c] = self.triangle(t);
                let (mut s, mut q) = (rng.random::<f64>(), rng.random::<f64>());
                if s + q > 1.0 {
                    (s, q) = (1.0 - s, 1.0 - q);
                }
                a + (b - a) * s + (c - a) * q
            })
            .collect()
    }

    /// Colour of vertex `i` (texture lookup, vertex colour, or mid grey).
    pub fn vertex_color(&self, i: usize) -> [u8; 3] {
        match (&self.texture, &self.uvs, &self.colors) {
            (Some(tex), Some(uv), _) => tex
                .sample(uv[i][0], uv[i][1])
                .map(|c| c.round().clamp(0.0, 255.0) as u8),
            (_, _, Some(c)) => c[i],
            _ => [128, 128, 128],
        }
    }

    /// Largest distance between two vertices (the object's diameter).
    pub fn diameter(&self) -> f64 {
        farthest_pair_distance(&self.positions)
    }
}

/// Largest pairwise distance of a point set (exact, O(n²) over the points given).
pub fn farthest_pair_distance(points: &[Point3<f64>]) -> f64 {
    use rayon::prelude::*;
    points
        .par_iter()
        .enumerate()
        .map(|(i, p)| {
            points[i + 1..]
                .iter()
                .map(|q| (p - q).norm_squared())
                .fold(0.0, f64::max)
        })
        .reduce(|| 0.0, f64::max)
        .sqrt()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Bilinear sampling against hand-computed values: texel centres give the texels, the
    /// point between four centres their mean, and the border wraps to the opposite side.
    #[test]
    fn texture_sampling_is_bilinear_and_wraps() {
        // 2 × 2, row 0 at the top: (0,0) 0, (1,0) 100, (0,1) 200, (1,1) 40 (red channel).
        let texture = Texture {
            width: 2,
            height: 2,
            rgb: [0u8, 100, 200, 40]
                .iter()
                .flat_map(|&r| [r, 7, 9])
                .collect(),
        };
        let red = |u: f32, v: f32| texture.sample(u, v)[0];
        // Texel (x, y) has its centre at u = (x + ½)/2, v = 1 − (y + ½)/2.
        assert_eq!(red(0.25, 0.75), 0.0);
        assert_eq!(red(0.75, 0.75), 100.0);
        assert_eq!(red(0.25, 0.25), 200.0);
        assert_eq!(red(0.75, 0.25), 40.0);
        assert!((red(0.5, 0.5) - 85.0).abs() < 1e-4);
        // Halfway between (0,0) and (1,0) along the top row.
        assert!((red(0.5, 0.75) - 50.0).abs() < 1e-4);
        // u = 0 lies between the last column's centre and the first's: wraps.
        assert!((red(0.0, 0.75) - 50.0).abs() < 1e-4);
        assert!((red(1.0, 0.75) - 50.0).abs() < 1e-4);
        // Tiling: u + 3 samples what u does.
        assert!((red(3.3, 0.6) - red(0.3, 0.6)).abs() < 1e-3);
        assert_eq!(texture.sample(0.3, 0.6)[1], 7.0);
    }

    /// The unit cube [0, 1]³ with outward-facing triangles.
    pub fn unit_cube() -> Mesh {
        Mesh::cuboid(
            Point3::new(0.5, 0.5, 0.5),
            Vector3::repeat(1.0),
            [200, 10, 10],
        )
    }

    #[test]
    fn cube_measures() {
        let cube = unit_cube();
        cube.validate("cube").unwrap();
        cube.check_watertight("cube").unwrap();
        assert!((cube.volume() - 1.0).abs() < 1e-12);
        let centroid = cube.volume_centroid().unwrap();
        assert!((centroid - Point3::new(0.5, 0.5, 0.5)).norm() < 1e-12);
        assert!((cube.surface_area() - 6.0).abs() < 1e-12);
        assert!((cube.diameter() - 3f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn open_mesh_is_not_watertight() {
        let mut cube = unit_cube();
        cube.triangles.pop();
        let err = cube.check_watertight("cube").unwrap_err().to_string();
        assert!(err.contains("not watertight"), "{err}");
    }

    #[test]
    fn surface_samples_lie_on_the_surface_and_are_deterministic() {
        let cube = unit_cube();
        let a = cube.sample_surface(500, 7);
        assert_eq!(a, cube.sample_surface(500, 7));
        for p in &a {
            let on_face = p
                .coords
                .iter()
                .any(|c| c.abs() < 1e-12 || (c - 1.0).abs() < 1e-12);
            assert!(on_face, "{p}");
        }
    }

    #[test]
    fn bad_index_names_the_triangle() {
        let mut cube = unit_cube();
        cube.triangles[3] = [0, 1, 99];
        let err = cube.validate("cube").unwrap_err().to_string();
        assert!(err.contains("cube.triangles[3]"), "{err}");
    }
}
