//! Deferred shading of one pixel: exact depth, perspective-correct barycentrics, albedo
//! (vertex colours or a per-pixel bilinear texture lookup) and the lighting of
//! [`super::Lighting`].

use nalgebra::Vector3;

use super::lambert::ShadingLight;
use super::setup::{ShadeTri, TriAlbedo};

/// Camera-frame depth of the triangle at pixel centre (u, v). (The clamp is spelled out, as
/// `f64::clamp` does it, so that loops over a row vectorise.)
pub(crate) fn depth(tri: &ShadeTri, u: f64, v: f64) -> f64 {
    let [a, b, c] = tri.inv_z;
    let z = 1.0 / (a * u + b * v + c);
    let [near, far] = tri.z_range;
    let z = if z < near { near } else { z };
    if z > far {
        far
    } else {
        z
    }
}

/// Consecutive pixels of one row that one triangle owns: columns `x0..x0 + depth.len()` of
/// row `v`, with their colour (3 bytes each), depth and id.
pub(crate) struct Run<'o> {
    pub x0: usize,
    pub v: f64,
    pub rgb: &'o mut [u8],
    pub depth: &'o mut [f32],
    pub ids: &'o mut [u16],
}

impl Run<'_> {
    /// Depth, id and colour of every pixel of the run.
    pub fn shade(self, tri: &ShadeTri, light: &ShadingLight) {
        self.ids.fill(tri.id);
        // Image columns are small integers: converting through i32 is exact (and vectorises).
        let u = |k: usize| f64::from((self.x0 + k) as i32);
        if let TriAlbedo::Flat(rgb) = tri.albedo {
            for (k, z) in self.depth.iter_mut().enumerate() {
                *z = depth(tri, u(k), self.v) as f32;
            }
            self.rgb
                .chunks_exact_mut(3)
                .for_each(|px| px.copy_from_slice(&rgb));
        } else {
            let pixels = self.depth.iter_mut().zip(self.rgb.chunks_exact_mut(3));
            for (k, (z, px)) in pixels.enumerate() {
                let d = depth(tri, u(k), self.v);
                *z = d as f32;
                px.copy_from_slice(&colour(tri, u(k), self.v, d, light));
            }
        }
    }
}

/// Colour of the triangle at pixel centre (u, v), whose depth is `z`.
pub(crate) fn colour(tri: &ShadeTri, u: f64, v: f64, z: f64, light: &ShadingLight) -> [u8; 3] {
    let b = || {
        let plane = |p: &[f64; 3]| ((p[0] * u + p[1] * v + p[2]) * z).clamp(0.0, 1.0) as f32;
        let b0 = plane(&tri.bary[0]);
        let b1 = plane(&tri.bary[1]).min(1.0 - b0);
        [b0, b1, 1.0 - b0 - b1]
    };
    let mix3 = |b: &[f32; 3], c: &[[f32; 3]; 3]| {
        Vector3::from(c[0]) * b[0] + Vector3::from(c[1]) * b[1] + Vector3::from(c[2]) * b[2]
    };
    let (b, albedo) = match &tri.albedo {
        TriAlbedo::Flat(rgb) => return *rgb,
        TriAlbedo::Vertex(c) => {
            let b = b();
            (b, mix3(&b, c))
        }
        TriAlbedo::Texture { uvs, texture } => {
            let b = b();
            let s = b[0] * uvs[0][0] + b[1] * uvs[1][0] + b[2] * uvs[2][0];
            let t = b[0] * uvs[0][1] + b[1] * uvs[1][1] + b[2] * uvs[2][1];
            (b, Vector3::from(texture.sample(s, t)))
        }
    };
    light.shade(albedo, mix3(&b, &tri.normals), [u, v])
}
