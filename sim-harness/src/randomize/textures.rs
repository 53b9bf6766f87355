//! Procedural textures for randomized surfaces (tables, floors, walls, distractors) and a
//! folder of photos to draw from instead.

use std::path::Path;
use std::sync::Arc;

use densegrasp_core::{DataError, Texture};
use nalgebra::Point3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Side of a procedural texture, texels.
const SIZE: u32 = 128;

/// A random colour, each channel uniform in 0–255.
pub fn random_colour(rng: &mut ChaCha8Rng) -> [u8; 3] {
    std::array::from_fn(|_| rng.random_range(0..=255))
}

/// One of the procedural patterns in random colours: checkerboard, stripes, smooth noise
/// (carpet, stone) or wood-like grain.
pub fn procedural(rng: &mut ChaCha8Rng) -> Texture {
    // The second colour lies part of the way from the first to another random one: mostly
    // related tones (wood, carpet, stone), sometimes a strong contrast (a chessboard).
    let a = random_colour(rng);
    let other = random_colour(rng);
    let contrast: f32 = rng.random_range(0.15..1.0);
    let b: [u8; 3] = std::array::from_fn(|k| {
        (f32::from(a[k]) + contrast * (f32::from(other[k]) - f32::from(a[k]))).round() as u8
    });
    let texel: Box<dyn Fn(f32, f32) -> f32> = match rng.random_range(0..4) {
        0 => {
            let cells = rng.random_range(2..=12) as f32;
            Box::new(move |x, y| (((x * cells).floor() + (y * cells).floor()) as i32 & 1) as f32)
        }
        1 => {
            let period = rng.random_range(3.0..16.0f32);
            let angle = rng.random_range(0.0..std::f32::consts::PI);
            let duty = rng.random_range(0.2..0.8f32);
            let (s, c) = angle.sin_cos();
            Box::new(move |x, y| {
                let t = (x * c + y * s) * period;
                f32::from(u8::from(t - t.floor() < duty))
            })
        }
        2 => {
            let cells = rng.random_range(4..=32);
            let noise = ValueNoise::new(rng, cells);
            let fine = ValueNoise::new(rng, 64);
            Box::new(move |x, y| 0.7 * noise.at(x, y) + 0.3 * fine.at(x, y))
        }
        _ => {
            let rings = rng.random_range(4.0..20.0f32);
            let warp = ValueNoise::new(rng, 6);
            Box::new(move |x, y| {
                let t = (x * rings + 2.0 * warp.at(x, y)) * std::f32::consts::TAU;
                0.5 + 0.5 * t.sin()
            })
        }
    };
    let mut rgb = Vec::with_capacity((3 * SIZE * SIZE) as usize);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let t = texel(x as f32 / SIZE as f32, y as f32 / SIZE as f32).clamp(0.0, 1.0);
            rgb.extend((0..3).map(|k| {
                (f32::from(a[k]) + t * (f32::from(b[k]) - f32::from(a[k]))).round() as u8
            }));
        }
    }
    Texture {
        width: SIZE,
        height: SIZE,
        rgb,
    }
}

/// Smooth random values on a periodic grid, bilinearly interpolated (so textures tile).
struct ValueNoise {
    cells: usize,
    values: Vec<f32>,
}

impl ValueNoise {
    fn new(rng: &mut ChaCha8Rng, cells: usize) -> Self {
        Self {
            cells,
            values: (0..cells * cells).map(|_| rng.random()).collect(),
        }
    }

    fn at(&self, x: f32, y: f32) -> f32 {
        let n = self.cells;
        let (gx, gy) = (x * n as f32, y * n as f32);
        let (x0, y0) = (gx.floor(), gy.floor());
        let (fx, fy) = (gx - x0, gy - y0);
        let v = |i: f32, j: f32| self.values[(j as usize % n) * n + (i as usize % n)];
        let top = v(x0, y0) * (1.0 - fx) + v(x0 + 1.0, y0) * fx;
        let bottom = v(x0, y0 + 1.0) * (1.0 - fx) + v(x0 + 1.0, y0 + 1.0) * fx;
        top * (1.0 - fy) + bottom * fy
    }
}

/// Every image (PNG, JPEG) in `dir`, by file name; an empty folder is an error naming `field`.
pub fn load_photos(dir: &Path, field: &str) -> Result<Vec<Arc<Texture>>, DataError> {
    let entries = std::fs::read_dir(dir).map_err(|e| DataError::io(dir, e))?;
    let mut paths: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            matches!(
                p.extension()
                    .and_then(|e| e.to_str())
                    .map(str::to_ascii_lowercase)
                    .as_deref(),
                Some("png" | "jpg" | "jpeg")
            )
        })
        .collect();
    paths.sort();
    if paths.is_empty() {
        return Err(DataError::invalid(
            field,
            format!("{} holds no PNG or JPEG images", dir.display()),
        ));
    }
    paths
        .iter()
        .map(|p| perception::mesh_io::load_texture(p).map(Arc::new))
        .collect()
}

/// Texture coordinates of `positions` projected on the plane of the two axes `axes` (0 x,
/// 1 y, 2 z) with one texture repeat per `tile` metres.
pub fn planar_uvs(positions: &[Point3<f64>], axes: [usize; 2], tile: f64) -> Vec<[f32; 2]> {
    positions
        .iter()
        .map(|p| [(p[axes[0]] / tile) as f32, (p[axes[1]] / tile) as f32])
        .collect()
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;

    #[test]
    fn procedural_textures_follow_their_seed_and_tile() {
        let make = |seed| procedural(&mut ChaCha8Rng::seed_from_u64(seed));
        assert_eq!(make(3), make(3));
        assert_ne!(make(3), make(4));
        let t = make(5);
        assert_eq!(t.rgb.len(), (3 * SIZE * SIZE) as usize);
        // UVs one repeat apart sample the same colour: the patterns tile.
        let (a, b) = (t.sample(0.3, 0.7), t.sample(1.3, -0.3));
        assert!(
            a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-3),
            "{a:?} {b:?}"
        );
    }

    #[test]
    fn photos_load_by_name_and_an_empty_folder_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let err = load_photos(dir.path(), "randomization.surfaces.photos")
            .unwrap_err()
            .to_string();
        assert!(err.contains("randomization.surfaces.photos"), "{err}");
        for (name, rgb) in [("b.png", [0u8, 0, 255]), ("a.png", [255, 0, 0])] {
            image::RgbImage::from_pixel(4, 2, image::Rgb(rgb))
                .save(dir.path().join(name))
                .unwrap();
        }
        std::fs::write(dir.path().join("notes.txt"), "not an image").unwrap();
        let photos = load_photos(dir.path(), "photos").unwrap();
        assert_eq!(photos.len(), 2);
        assert_eq!((photos[0].width, photos[0].height), (4, 2));
        assert_eq!(&photos[0].rgb[..3], &[255, 0, 0], "a.png first");
    }

    #[test]
    fn planar_uvs_repeat_once_per_tile() {
        let p = [Point3::new(0.5, 0.25, 9.0), Point3::new(-1.0, 2.0, 0.0)];
        assert_eq!(planar_uvs(&p, [0, 1], 0.5), vec![[1.0, 0.5], [-2.0, 4.0]]);
    }
}
