//! The lighting model: one directional light with Lambert shading plus an ambient term.

use nalgebra::Vector3;

use super::Light;

/// The light as the shading loop uses it.
pub(crate) struct ShadingLight {
    direction: Vector3<f32>,
    ambient: f32,
    diffuse: f32,
}

impl ShadingLight {
    pub fn new(light: &Light) -> Self {
        Self {
            direction: light.direction.normalize().cast::<f32>(),
            ambient: light.ambient as f32,
            diffuse: light.diffuse as f32,
        }
    }

    /// Lambert plus ambient; `normal` need not be unit length.
    pub fn shade(&self, albedo: Vector3<f32>, normal: Vector3<f32>) -> [u8; 3] {
        let cos = normal.dot(&self.direction) / normal.norm().max(f32::MIN_POSITIVE);
        let intensity = self.ambient + self.diffuse * cos.max(0.0);
        (albedo * intensity)
            .map(|c| c.round().clamp(0.0, 255.0) as u8)
            .into()
    }
}
