//! The lighting model: ambient light plus directional lights, each with a Lambert term and an
//! optional Blinn–Phong highlight.

use densegrasp_core::CameraIntrinsics;
use nalgebra::Vector3;

use super::Lighting;

struct Source {
    direction: Vector3<f32>,
    colour: Vector3<f32>,
    specular: f32,
    shininess: f32,
}

/// The lighting as the shading loop uses it.
pub(crate) struct ShadingLight {
    ambient: Vector3<f32>,
    sources: Vec<Source>,
    /// Some light has a highlight: shading then needs the view direction of each pixel.
    specular: bool,
    /// fx, fy, cx, cy of the camera, for the view rays of highlights.
    camera: [f32; 4],
}

impl ShadingLight {
    pub fn new(lighting: &Lighting, camera: &CameraIntrinsics) -> Self {
        let v = |c: [f64; 3]| Vector3::from(c).cast::<f32>();
        let sources: Vec<Source> = lighting
            .lights
            .iter()
            .map(|l| Source {
                direction: l.direction.normalize().cast::<f32>(),
                colour: v(l.colour),
                specular: l.specular as f32,
                shininess: l.shininess as f32,
            })
            .collect();
        Self {
            ambient: v(lighting.ambient),
            specular: sources.iter().any(|s| s.specular > 0.0),
            sources,
            camera: [camera.fx, camera.fy, camera.cx, camera.cy].map(|c| c as f32),
        }
    }

    /// Whether a pixel's colour depends on where it is seen from (highlights).
    pub fn view_dependent(&self) -> bool {
        self.specular
    }

    /// The colour of a surface point of `albedo` (0–255) with `normal` (any length), seen at
    /// pixel (u, v) (where highlights are seen from).
    pub fn shade(&self, albedo: Vector3<f32>, normal: Vector3<f32>, pixel: [f64; 2]) -> [u8; 3] {
        // The division after the dot product (not a normalised normal) keeps one white light's
        // result bit-identical to the single-light model's.
        let length = normal.norm().max(f32::MIN_POSITIVE);
        let mut intensity = self.ambient;
        let mut highlight = Vector3::zeros();
        let view = self.specular.then(|| self.view_direction(pixel));
        for s in &self.sources {
            let cos = normal.dot(&s.direction) / length;
            if cos <= 0.0 {
                continue;
            }
            intensity += s.colour * cos;
            if let (Some(view), true) = (view, s.specular > 0.0) {
                let half = (s.direction + view).normalize();
                let along = (normal.dot(&half) / length).max(0.0);
                highlight += s.colour * (255.0 * s.specular * along.powf(s.shininess));
            }
        }
        let lit = albedo.component_mul(&intensity);
        let lit = if self.specular { lit + highlight } else { lit };
        lit.map(|c| c.round().clamp(0.0, 255.0) as u8).into()
    }

    /// Unit vector from the surface point seen at pixel (u, v) towards the camera.
    fn view_direction(&self, [u, v]: [f64; 2]) -> Vector3<f32> {
        let [fx, fy, cx, cy] = self.camera;
        let ray = Vector3::new((u as f32 - cx) / fx, (v as f32 - cy) / fy, 1.0);
        -ray.normalize()
    }
}
