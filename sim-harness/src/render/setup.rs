//! Per-frame triangle setup: model → camera transform, back-face culling, clipping against the
//! near plane and a guard band, and the two per-triangle records the later stages read —
//! [`RasterTri`] (exact fixed-point coverage) and [`ShadeTri`] (perspective-correct depth and
//! barycentrics from the unclipped camera-space triangle).

use densegrasp_core::{CameraIntrinsics, Texture};
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use super::lambert::ShadingLight;
use super::mesh::Albedo;
use super::Instance;

/// Sub-pixel precision of vertex positions: 1/256 px.
const SUBPIXEL: f64 = 256.0;
const SUBPIXEL_I: i64 = 256;
/// Triangles reaching further than this outside the image are clipped, which bounds the
/// fixed-point values (|coordinate| < 2^22, edge products < 2^45: no i64 overflow).
const GUARD_BAND_PX: f64 = 4096.0;
/// Triangles per parallel setup task.
const CHUNK: usize = 512;

/// Edge function `E(px, py) = a·px + b·py + c` in fixed point at integer pixel centres; the
/// top-left fill rule is folded into `c`, so a pixel is covered iff all three are ≥ 0.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Edge {
    pub a: i64,
    pub b: i64,
    pub c: i64,
}

/// Screen-space coverage record of one (possibly clipped) triangle.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RasterTri {
    /// Inclusive pixel bounding box, inside the image.
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
    pub edges: [Edge; 3],
    /// 1/z as a plane in pixel coordinates (for the depth test only).
    pub inv_z: [f32; 3],
    /// Index of the [`ShadeTri`] it belongs to.
    pub shade: u32,
}

/// Colour source of one triangle.
#[derive(Clone, Copy, Debug)]
pub(crate) enum TriAlbedo<'a> {
    /// Final colour, when albedo and normal are constant over the triangle.
    Flat([u8; 3]),
    Vertex([[f32; 3]; 3]),
    Texture {
        uvs: [[f32; 2]; 3],
        texture: &'a Texture,
    },
}

/// What the shading stage needs of a visible source triangle. With the ray
/// r(u, v) = ((u − cx)/fx, (v − cy)/fy, 1) and corners P0, P1, P2, the camera-frame depth is
/// z = V / (r·n) and the barycentric of corner i is z·(r·(Pj × Pk)) / V (V = det(P0, P1, P2),
/// n the face normal): exact perspective-correct interpolation, unaffected by clipping.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ShadeTri<'a> {
    /// (r·n)/V = 1/z as a plane a·u + b·v + c.
    pub inv_z: [f64; 3],
    /// Barycentrics of corners 0 and 1, divided by z, as planes.
    pub bary: [[f64; 3]; 2],
    /// Depth range of the corners (guards sub-pixel snapping on grazing triangles).
    pub z_range: [f64; 2],
    /// Unit shading normals of the corners, camera frame.
    pub normals: [[f32; 3]; 3],
    pub albedo: TriAlbedo<'a>,
    pub id: u16,
}

/// All triangles of a frame, in instance and triangle order.
pub(crate) struct Geometry<'a> {
    pub shade: Vec<ShadeTri<'a>>,
    pub raster: Vec<RasterTri>,
}

/// A camera-frame vertex and, when it needs no clipping, its fixed-point image position.
#[derive(Clone, Copy)]
struct CameraVertex {
    p: Point3<f64>,
    screen: Option<[i64; 2]>,
}

/// The camera-space planes a·x + b·y + c·z + d ≥ 0 that bound the drawable region.
struct ClipVolume {
    planes: [[f64; 4]; 5],
}

impl ClipVolume {
    fn new(cam: &CameraIntrinsics, near: f64) -> Self {
        let (w, h) = (f64::from(cam.width) - 1.0, f64::from(cam.height) - 1.0);
        let g = GUARD_BAND_PX;
        Self {
            planes: [
                [0.0, 0.0, 1.0, -near],
                [cam.fx, 0.0, cam.cx + g, 0.0],
                [-cam.fx, 0.0, w + g - cam.cx, 0.0],
                [0.0, cam.fy, cam.cy + g, 0.0],
                [0.0, -cam.fy, h + g - cam.cy, 0.0],
            ],
        }
    }

    fn distance(plane: &[f64; 4], p: &Point3<f64>) -> f64 {
        plane[0] * p.x + plane[1] * p.y + plane[2] * p.z + plane[3]
    }

    fn contains(&self, p: &Point3<f64>) -> bool {
        self.planes.iter().all(|pl| Self::distance(pl, p) >= 0.0)
    }

    /// Sutherland–Hodgman clipping of a convex polygon; returns the clipped polygon.
    fn clip(&self, triangle: [Point3<f64>; 3]) -> Vec<Point3<f64>> {
        let mut poly = triangle.to_vec();
        let mut next = Vec::with_capacity(8);
        for plane in &self.planes {
            next.clear();
            for (i, a) in poly.iter().enumerate() {
                let b = &poly[(i + 1) % poly.len()];
                let (da, db) = (Self::distance(plane, a), Self::distance(plane, b));
                if da >= 0.0 {
                    next.push(*a);
                }
                if (da >= 0.0) != (db >= 0.0) {
                    next.push(a + (b - a) * (da / (da - db)));
                }
            }
            std::mem::swap(&mut poly, &mut next);
            if poly.len() < 3 {
                return Vec::new();
            }
        }
        poly
    }
}

/// Fixed-point image position of a camera-frame point in front of the camera.
fn to_screen(cam: &CameraIntrinsics, p: &Point3<f64>) -> [i64; 2] {
    let u = cam.fx * p.x / p.z + cam.cx;
    let v = cam.fy * p.y / p.z + cam.cy;
    [(u * SUBPIXEL).round() as i64, (v * SUBPIXEL).round() as i64]
}

/// Coverage record of a screen triangle, `None` if back-facing, degenerate or covering no
/// pixel centre. A front face (counter-clockwise seen from outside) has a negative signed
/// area in the image's x-right, y-down coordinates.
fn raster_tri(v: [[i64; 2]; 3], cam: &CameraIntrinsics) -> Option<RasterTri> {
    let area =
        (v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[1][1] - v[0][1]) * (v[2][0] - v[0][0]);
    if area >= 0 {
        return None;
    }
    // Reorder to positive area, for which the interior is where every edge function is ≥ 0.
    let v = [v[0], v[2], v[1]];
    let min = |k: usize| v[0][k].min(v[1][k]).min(v[2][k]);
    let max = |k: usize| v[0][k].max(v[1][k]).max(v[2][k]);
    let ceil_px = |x: i64| -(-x).div_euclid(SUBPIXEL_I);
    let floor_px = |x: i64| x.div_euclid(SUBPIXEL_I);
    let x0 = ceil_px(min(0)).max(0);
    let y0 = ceil_px(min(1)).max(0);
    let x1 = floor_px(max(0)).min(i64::from(cam.width) - 1);
    let y1 = floor_px(max(1)).min(i64::from(cam.height) - 1);
    if x0 > x1 || y0 > y1 {
        return None;
    }
    let edge = |a: [i64; 2], b: [i64; 2]| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        // Top-left rule (y down, positive area): top edges run +x, left edges run −y. Pixel
        // centres exactly on other edges belong to the neighbouring triangle.
        let top_left = dy < 0 || (dy == 0 && dx > 0);
        Edge {
            a: -dy * SUBPIXEL_I,
            b: dx * SUBPIXEL_I,
            c: dy * a[0] - dx * a[1] - i64::from(!top_left),
        }
    };
    Some(RasterTri {
        x0: x0 as i32,
        y0: y0 as i32,
        x1: x1 as i32,
        y1: y1 as i32,
        edges: [edge(v[0], v[1]), edge(v[1], v[2]), edge(v[2], v[0])],
        inv_z: [0.0; 3],
        shade: 0,
    })
}

/// `c·r(u, v)` as a plane in pixel coordinates.
fn ray_plane(c: &Vector3<f64>, cam: &CameraIntrinsics) -> [f64; 3] {
    let (a, b) = (c.x / cam.fx, c.y / cam.fy);
    [a, b, c.z - a * cam.cx - b * cam.cy]
}

struct Frame<'c> {
    cam: &'c CameraIntrinsics,
    near: f64,
    clip: ClipVolume,
    light: &'c ShadingLight,
}

impl Frame<'_> {
    /// Shading record of a front-facing triangle; `None` if it is edge-on to the camera.
    fn shade_tri<'m>(
        &self,
        inst: &Instance<'m>,
        t: usize,
        p: [Point3<f64>; 3],
    ) -> Option<ShadeTri<'m>> {
        let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
        let volume = n.dot(&p[0].coords);
        if volume == 0.0 || !volume.is_finite() {
            return None;
        }
        let per_volume = |c: Vector3<f64>| ray_plane(&c, self.cam).map(|x| x / volume);
        let rotation = inst.model_to_camera.rotation;
        let normals: [[f32; 3]; 3] =
            inst.mesh.corner_normals[t].map(|n| (rotation * n).cast::<f32>().into());
        let corners = inst.mesh.triangles[t].map(|i| i as usize);
        let albedo = match &inst.mesh.albedo {
            Albedo::Vertex(colours) => {
                let c = corners.map(|i| colours[i]);
                if !self.light.view_dependent()
                    && c[0] == c[1]
                    && c[1] == c[2]
                    && normals[0] == normals[1]
                    && normals[1] == normals[2]
                {
                    TriAlbedo::Flat(self.light.shade(c[0].into(), normals[0].into(), [0.0; 2]))
                } else {
                    TriAlbedo::Vertex(c)
                }
            }
            Albedo::Texture { uvs, texture } => TriAlbedo::Texture {
                uvs: corners.map(|i| uvs[i]),
                texture,
            },
        };
        let zs = p.map(|q| q.z);
        Some(ShadeTri {
            inv_z: per_volume(n),
            bary: [
                per_volume(p[1].coords.cross(&p[2].coords)),
                per_volume(p[2].coords.cross(&p[0].coords)),
            ],
            z_range: [zs[0].min(zs[1]).min(zs[2]), zs[0].max(zs[1]).max(zs[2])],
            normals,
            albedo,
            id: inst.id,
        })
    }

    /// Setup of the triangles `first..first + count` of one instance.
    fn setup_chunk<'m>(
        &self,
        inst: &Instance<'m>,
        vertices: &[CameraVertex],
        first: usize,
        count: usize,
    ) -> Geometry<'m> {
        let mut out = Geometry {
            shade: Vec::with_capacity(count),
            raster: Vec::with_capacity(count),
        };
        let mut pieces: Vec<RasterTri> = Vec::with_capacity(8);
        for t in first..first + count {
            let tri = inst.mesh.triangles[t].map(|i| vertices[i as usize]);
            pieces.clear();
            match tri.map(|v| v.screen) {
                [Some(a), Some(b), Some(c)] => pieces.extend(raster_tri([a, b, c], self.cam)),
                _ if tri.iter().all(|v| v.p.z < self.near) => continue,
                _ => {
                    let poly = self.clip.clip(tri.map(|v| v.p));
                    let screen: Vec<[i64; 2]> =
                        poly.iter().map(|p| to_screen(self.cam, p)).collect();
                    for k in 1..screen.len().saturating_sub(1) {
                        pieces.extend(raster_tri([screen[0], screen[k], screen[k + 1]], self.cam));
                    }
                }
            }
            if pieces.is_empty() {
                continue;
            }
            let Some(shade) = self.shade_tri(inst, t, tri.map(|v| v.p)) else {
                continue;
            };
            let index = out.shade.len() as u32;
            let inv_z = shade.inv_z.map(|x| x as f32);
            out.shade.push(shade);
            out.raster.extend(pieces.iter().map(|r| RasterTri {
                inv_z,
                shade: index,
                ..*r
            }));
        }
        out
    }
}

/// Transforms and sets up every triangle of `instances`, in parallel but in a fixed order.
pub(crate) fn build<'m>(
    instances: &[Instance<'m>],
    cam: &CameraIntrinsics,
    near: f64,
    light: &ShadingLight,
) -> Geometry<'m> {
    let frame = Frame {
        cam,
        near,
        clip: ClipVolume::new(cam, near),
        light,
    };
    let mut all = Geometry {
        shade: Vec::new(),
        raster: Vec::new(),
    };
    let vertices: Vec<Vec<CameraVertex>> = instances
        .par_iter()
        .map(|inst| {
            let to_vertex = |p: &Point3<f64>| {
                let p = inst.model_to_camera * p;
                let screen = frame.clip.contains(&p).then(|| to_screen(cam, &p));
                CameraVertex { p, screen }
            };
            inst.mesh.positions.par_iter().map(to_vertex).collect()
        })
        .collect();
    // One task list over all instances, so that a scene of a few large meshes still splits
    // evenly across threads; collecting in order keeps the output independent of the split.
    let tasks: Vec<(usize, usize)> = instances
        .iter()
        .enumerate()
        .flat_map(|(k, inst)| {
            (0..inst.mesh.triangles.len())
                .step_by(CHUNK)
                .map(move |t| (k, t))
        })
        .collect();
    let chunks: Vec<Geometry<'m>> = tasks
        .into_par_iter()
        .map(|(k, first)| {
            let count = CHUNK.min(instances[k].mesh.triangles.len() - first);
            frame.setup_chunk(&instances[k], &vertices[k], first, count)
        })
        .collect();
    // Sized once: growing these frame-sized buffers step by step costs copies and page faults.
    all.shade
        .reserve_exact(chunks.iter().map(|c| c.shade.len()).sum());
    all.raster
        .reserve_exact(chunks.iter().map(|c| c.raster.len()).sum());
    for chunk in chunks {
        let offset = all.shade.len() as u32;
        all.shade.extend(chunk.shade);
        all.raster
            .extend(chunk.raster.into_iter().map(|r| RasterTri {
                shade: r.shade + offset,
                ..r
            }));
    }
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam() -> CameraIntrinsics {
        CameraIntrinsics {
            width: 64,
            height: 48,
            fx: 50.0,
            fy: 50.0,
            cx: 31.5,
            cy: 23.5,
        }
    }

    #[test]
    fn clipping_keeps_the_part_in_front_of_the_near_plane() {
        let clip = ClipVolume::new(&cam(), 0.1);
        // One corner behind the camera, two in front: a quadrilateral remains.
        let poly = clip.clip([
            Point3::new(0.0, 0.0, -1.0),
            Point3::new(0.1, 0.0, 1.0),
            Point3::new(0.0, 0.1, 1.0),
        ]);
        assert_eq!(poly.len(), 4);
        for p in &poly {
            assert!(p.z >= 0.1 - 1e-12, "{p}");
            assert!(clip.contains(&Point3::new(p.x, p.y, p.z + 1e-9)), "{p}");
        }
        // Entirely behind the near plane: nothing.
        assert!(clip
            .clip([
                Point3::new(0.0, 0.0, 0.05),
                Point3::new(0.1, 0.0, 0.05),
                Point3::new(0.0, 0.1, -3.0)
            ])
            .is_empty());
    }

    #[test]
    fn only_front_faces_are_rasterized() {
        let s = |x: f64, y: f64| [(x * SUBPIXEL) as i64, (y * SUBPIXEL) as i64];
        // Seen from the camera (y down): (2,2) → (2,10) → (10,2) turns counter-clockwise.
        let front = [s(2.0, 2.0), s(2.0, 10.0), s(10.0, 2.0)];
        assert!(raster_tri(front, &cam()).is_some());
        assert!(raster_tri([front[0], front[2], front[1]], &cam()).is_none());
        // A triangle between pixel centres covers nothing.
        assert!(raster_tri([s(2.1, 2.1), s(2.1, 2.9), s(2.9, 2.1)], &cam()).is_none());
    }
}
