//! A multi-threaded software rasterizer for the simulated RGB-D camera.
//!
//! Conventions (those of [`densegrasp_core::CameraIntrinsics`]): pixel (u, v) is column u, row v, and its
//! centre lies at the continuous image coordinate (u, v). Triangle coverage is sampled at pixel
//! centres with the top-left fill rule (vertex positions snapped to 1/256 px, exact integer
//! edge functions), so two triangles sharing an edge cover each pixel on it exactly once, and
//! back-projecting pixel (u, v) with its rendered depth by
//! [`CameraIntrinsics::back_project`] gives the surface point the pixel centre's ray hits.
//! Depth is the camera-frame z (not the ray length), computed per pixel from the exact
//! camera-space plane of the triangle; colours use perspective-correct barycentrics.
//! Meshes are counter-clockwise seen from outside; back faces are culled, so meshes should be
//! closed (an open surface is visible from its front side only).
//!
//! Pipeline: per-frame setup (transform each vertex once, cull, clip against the near plane
//! and a guard band, fixed-point edge functions), then bands of 16 rows in
//! parallel, each rasterizing the triangles overlapping it (depth test on 1/z) and shading
//! its visible pixels once (deferred). Work is split the same way whatever the thread count,
//! so renders are bit-identical across thread pools. Run inside a `rayon::ThreadPool::install`
//! to choose the threads.

pub mod bench;
mod lambert;
mod mesh;
mod raster;
mod setup;
mod shade;

use densegrasp_core::config::Validate;
use densegrasp_core::{isometry_is_finite, CameraIntrinsics, DataError, Result};
use nalgebra::{Isometry3, Vector3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use mesh::{Paint, RenderMesh};
use raster::BAND_ROWS;

/// One object in the frame.
#[derive(Clone, Copy, Debug)]
pub struct Instance<'a> {
    /// The prepared mesh to draw (model frame, metres).
    pub mesh: &'a RenderMesh,
    /// Model frame → camera frame (OpenCV axes), metres.
    pub model_to_camera: Isometry3<f64>,
    /// Written to [`RenderOutput::instance`]; 0 is reserved for "nothing".
    pub id: u16,
}

/// The light of a frame: an ambient term and directional lights. The colour of a surface of
/// albedo `a` (per channel) is `a · (ambient + Σ colour · max(0, n·l)) + Σ highlight`, the
/// highlight of a light being `255 · specular · colour · max(0, n·h)^shininess` (Blinn–Phong,
/// `h` halfway between the light and the view direction) where the light reaches the surface.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lighting {
    /// Ambient share of the albedo per channel (R, G, B), lit whatever the normal; ≥ 0.
    pub ambient: [f64; 3],
    /// The directional lights.
    pub lights: Vec<Light>,
}

/// A directional light.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Light {
    /// Direction from the surface towards the light, camera frame (need not be unit).
    pub direction: Vector3<f64>,
    /// Weight of the Lambert term per channel (R, G, B): colour times intensity; ≥ 0.
    pub colour: [f64; 3],
    /// Strength of the highlight (0: none); ≥ 0.
    pub specular: f64,
    /// Blinn–Phong exponent of the highlight: larger is smaller and sharper; ≥ 1.
    pub shininess: f64,
}

impl Lighting {
    /// One white light of weight `diffuse` from `direction` and white ambient light.
    pub fn single(direction: Vector3<f64>, ambient: f64, diffuse: f64) -> Self {
        Self {
            ambient: [ambient; 3],
            lights: vec![Light {
                direction,
                colour: [diffuse; 3],
                specular: 0.0,
                shininess: 1.0,
            }],
        }
    }

    /// Checks every value; errors name the `lighting.` field.
    pub fn validate(&self) -> Result<()> {
        let non_negative = |field: String, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(DataError::invalid(
                    field,
                    format!("must be finite and >= 0, got {v}"),
                ))
            }
        };
        for (k, &a) in self.ambient.iter().enumerate() {
            non_negative(format!("lighting.ambient[{k}]"), a)?;
        }
        for (i, light) in self.lights.iter().enumerate() {
            let field = |name: &str| format!("lighting.lights[{i}].{name}");
            if !light.direction.iter().all(|c| c.is_finite()) || light.direction.norm() == 0.0 {
                return Err(DataError::invalid(
                    field("direction"),
                    format!(
                        "must be a finite non-zero vector, got {:?}",
                        light.direction.as_slice()
                    ),
                ));
            }
            for (k, &c) in light.colour.iter().enumerate() {
                non_negative(field(&format!("colour[{k}]")), c)?;
            }
            non_negative(field("specular"), light.specular)?;
            if !(light.shininess.is_finite() && light.shininess >= 1.0) {
                return Err(DataError::invalid(
                    field("shininess"),
                    format!("must be finite and >= 1, got {}", light.shininess),
                ));
            }
        }
        Ok(())
    }
}

impl Default for Lighting {
    /// One white light from above and behind the camera (camera y points down).
    fn default() -> Self {
        Self::single(Vector3::new(0.3, -1.0, -1.0), 0.35, 0.65)
    }
}

/// A rendered frame, row-major, `width × height` pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOutput {
    /// Image width, pixels (the camera's).
    pub width: u32,
    /// Image height, pixels (the camera's).
    pub height: u32,
    /// 3 bytes per pixel; the background colour where nothing was drawn.
    pub rgb: Vec<u8>,
    /// Camera-frame z in metres; 0 where nothing was drawn.
    pub depth: Vec<f32>,
    /// Id of the visible instance; 0 where nothing was drawn.
    pub instance: Vec<u16>,
}

impl RenderOutput {
    /// The visible part of an instance (BOP's `mask_visib`).
    pub fn visible_mask(&self, id: u16) -> Vec<bool> {
        self.instance.iter().map(|&i| i == id).collect()
    }
}

/// Renders frames of one camera.
#[derive(Clone, Debug)]
pub struct Renderer {
    camera: CameraIntrinsics,
    near: f64,
}

impl Renderer {
    /// A renderer for `camera`, drawing nothing closer than `near` metres.
    pub fn new(camera: CameraIntrinsics, near: f64) -> Result<Self> {
        camera.validate().map_err(|e| e.within("camera"))?;
        if !(near.is_finite() && near > 0.0) {
            return Err(DataError::invalid(
                "render.near",
                format!("near plane must be finite and > 0 m, got {near}"),
            ));
        }
        Ok(Self { camera, near })
    }

    /// The intrinsics the frames are rendered with.
    pub fn camera(&self) -> &CameraIntrinsics {
        &self.camera
    }

    /// Colour, depth and instance ids of the instances, lit by `lighting`, over `background`.
    pub fn render(
        &self,
        instances: &[Instance],
        lighting: &Lighting,
        background: [u8; 3],
    ) -> Result<RenderOutput> {
        validate_instances(instances)?;
        lighting.validate()?;
        let light = lambert::ShadingLight::new(lighting, &self.camera);
        let geometry = setup::build(instances, &self.camera, self.near, &light);
        let bins = raster::bin_by_band(&geometry.raster, self.camera.height);
        let width = self.camera.width as usize;
        let n = self.camera.pixel_count();
        let mut out = RenderOutput {
            width: self.camera.width,
            height: self.camera.height,
            rgb: vec![0; 3 * n],
            depth: vec![0.0; n],
            instance: vec![0; n],
        };
        let band_px = BAND_ROWS * width;
        let bands: Vec<_> = out
            .rgb
            .chunks_mut(3 * band_px)
            .zip(out.depth.chunks_mut(band_px))
            .zip(out.instance.chunks_mut(band_px))
            .zip(&bins)
            .enumerate()
            .collect();
        bands
            .into_par_iter()
            .for_each(|(band, (((rgb, depth), ids), bin))| {
                let mut band = Band {
                    first_row: band * BAND_ROWS,
                    width,
                    rgb,
                    depth,
                    ids,
                };
                let owner = band.rasterize(&geometry.raster, bin);
                band.shade(&owner, &geometry.shade, &light, background);
            });
        Ok(out)
    }

    /// The full silhouette of one instance, ignoring occlusion (BOP's `mask`).
    pub fn silhouette(&self, instance: &Instance) -> Result<Vec<bool>> {
        validate_instances(std::slice::from_ref(instance))?;
        let light = lambert::ShadingLight::new(&Lighting::default(), &self.camera);
        let geometry = setup::build(
            std::slice::from_ref(instance),
            &self.camera,
            self.near,
            &light,
        );
        let bins = raster::bin_by_band(&geometry.raster, self.camera.height);
        let width = self.camera.width as usize;
        let mut mask = vec![false; self.camera.pixel_count()];
        mask.par_chunks_mut(BAND_ROWS * width)
            .zip(&bins)
            .enumerate()
            .for_each(|(band, (mask, bin))| {
                let rows = band * BAND_ROWS..band * BAND_ROWS + mask.len() / width;
                raster::rasterize_band(&geometry.raster, bin, rows, width, |span, _| {
                    mask[span.offset..span.offset + span.len()].fill(true);
                });
            });
        Ok(mask)
    }
}

/// The rows of the output one parallel task renders.
struct Band<'o> {
    first_row: usize,
    width: usize,
    rgb: &'o mut [u8],
    depth: &'o mut [f32],
    ids: &'o mut [u16],
}

impl Band<'_> {
    /// Depth-tests every covered pixel; returns, per pixel, the index of the nearest
    /// [`setup::ShadeTri`] (`u32::MAX`: none) and leaves its 1/z in `depth` (0: none).
    fn rasterize(&mut self, tris: &[setup::RasterTri], bin: &[u32]) -> Vec<u32> {
        let rows = self.first_row..self.first_row + self.depth.len() / self.width;
        let mut owner = vec![u32::MAX; self.depth.len()];
        let nearest = &mut *self.depth;
        raster::rasterize_band(tris, bin, rows, self.width, |span, tri| {
            let run = span.offset..span.offset + span.len();
            raster::depth_test(tri, &span, &mut nearest[run.clone()], &mut owner[run]);
        });
        owner
    }

    /// Shades each pixel once, from its nearest triangle, row by row (deferred shading).
    fn shade(
        self,
        owner: &[u32],
        tris: &[setup::ShadeTri],
        light: &lambert::ShadingLight,
        background: [u8; 3],
    ) {
        let w = self.width;
        let rows = self
            .rgb
            .chunks_exact_mut(3 * w)
            .zip(self.depth.chunks_exact_mut(w))
            .zip(self.ids.chunks_exact_mut(w))
            .zip(owner.chunks_exact(w));
        for (row, (((rgb, depth), ids), owner)) in rows.enumerate() {
            let v = (self.first_row + row) as f64;
            // Runs of pixels owned by one triangle (or by none) are shaded together.
            let mut x = 0;
            while x < w {
                let o = owner[x];
                let end = owner[x..].iter().position(|&p| p != o).map_or(w, |n| x + n);
                let rgb = &mut rgb[3 * x..3 * end];
                match tris.get(o as usize) {
                    // Uncovered: depth and id keep their 0.
                    None => rgb
                        .chunks_exact_mut(3)
                        .for_each(|px| px.copy_from_slice(&background)),
                    Some(tri) => {
                        let run = shade::Run {
                            x0: x,
                            v,
                            rgb,
                            depth: &mut depth[x..end],
                            ids: &mut ids[x..end],
                        };
                        run.shade(tri, light);
                    }
                }
                x = end;
            }
        }
    }
}

fn validate_instances(instances: &[Instance]) -> Result<()> {
    for (k, inst) in instances.iter().enumerate() {
        if inst.id == 0 {
            return Err(DataError::invalid(
                format!("instances[{k}].id"),
                "instance id 0 is reserved for the background",
            ));
        }
        if !isometry_is_finite(&inst.model_to_camera) {
            return Err(DataError::invalid(
                format!("instances[{k}].model_to_camera"),
                "pose contains NaN or infinity",
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use densegrasp_core::Mesh;
    use nalgebra::Point3;

    use super::*;

    /// A fan of triangles around a pixel centre, with corners on pixel centres, so many
    /// pixel centres lie exactly on shared edges: each covered pixel is visited exactly once,
    /// and there are no holes inside the fan.
    #[test]
    fn shared_edges_are_covered_exactly_once() {
        let cam = CameraIntrinsics {
            width: 64,
            height: 48,
            fx: 50.0,
            fy: 50.0,
            cx: 31.5,
            cy: 23.5,
        };
        let at_pixel =
            |u: f64, v: f64| Point3::new((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
        let rim = [
            (40.0, 20.0),
            (36.0, 30.0),
            (24.0, 32.0),
            (14.0, 22.0),
            (20.0, 8.0),
            (34.0, 6.0),
        ];
        let mut positions = vec![at_pixel(28.0, 20.0)];
        positions.extend(rim.iter().map(|&(u, v)| at_pixel(u, v)));
        // Counter-clockwise seen from the camera: the rim runs clockwise in image coordinates.
        let triangles = (0..6u32).map(|k| [0, 1 + (k + 1) % 6, 1 + k]).collect();
        let mesh = RenderMesh::new(&Mesh::uniform(positions, triangles, [1, 2, 3]), "fan").unwrap();
        let instance = Instance {
            mesh: &mesh,
            model_to_camera: Isometry3::identity(),
            id: 1,
        };
        let light = lambert::ShadingLight::new(&Lighting::default(), &cam);
        let geometry = setup::build(std::slice::from_ref(&instance), &cam, 0.1, &light);
        assert_eq!(geometry.raster.len(), 6);
        let mut visits = vec![0u32; cam.pixel_count()];
        let bins = raster::bin_by_band(&geometry.raster, cam.height);
        for (band, bin) in bins.iter().enumerate() {
            let rows = band * BAND_ROWS..((band + 1) * BAND_ROWS).min(48);
            let offset = band * BAND_ROWS * 64;
            raster::rasterize_band(&geometry.raster, bin, rows, 64, |span, _| {
                let run = offset + span.offset..offset + span.offset + span.len();
                visits[run].iter_mut().for_each(|n| *n += 1);
            });
        }
        assert!(visits.iter().all(|&n| n <= 1), "a pixel was covered twice");
        // The fan's centre and the pixel centres along its spokes are covered.
        assert_eq!(visits[20 * 64 + 28], 1);
        assert_eq!(visits[20 * 64 + 34], 1, "on the spoke to (40, 20)");
        assert!(visits.iter().sum::<u32>() > 300);
    }
}
