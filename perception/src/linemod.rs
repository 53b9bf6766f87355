//! LineMOD as preprocessed for DenseFusion (`Linemod_preprocessed/data/XX/`): `gt.yml` (per
//! image a list of `cam_R_m2c` row-major, `cam_t_m2c` mm, `obj_bb` x y w h, `obj_id`),
//! `info.yml` (per image `cam_K` row-major, `depth_scale` mm per unit), `rgb/NNNN.png`,
//! `depth/NNNN.png` (u16), `mask/NNNN.png`, and the split lists `train.txt` / `test.txt`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::camera::CameraIntrinsics;
use crate::error::{PerceptionError, Result};
use crate::frame::RgbdFrame;
use crate::pose::{isometry_from_rt, ObjectPose};
use crate::raster;

#[derive(Deserialize)]
struct RawGt {
    #[serde(rename = "cam_R_m2c")]
    cam_r_m2c: [f64; 9],
    cam_t_m2c: [f64; 3],
    obj_bb: [f64; 4],
    obj_id: u32,
}

#[derive(Deserialize)]
struct RawInfo {
    #[serde(rename = "cam_K")]
    cam_k: [f64; 9],
    depth_scale: f64,
}

/// One annotated instance; the pose is in metres.
#[derive(Clone, Debug, PartialEq)]
pub struct LinemodGt {
    pub pose: ObjectPose,
    /// x, y, width, height in pixels.
    pub bbox: [f64; 4],
}

/// One object's folder `data/XX`.
#[derive(Clone, Debug)]
pub struct LinemodSequence {
    pub dir: PathBuf,
    pub gt: BTreeMap<u32, Vec<LinemodGt>>,
    /// Per image: row-major K and metres per depth unit.
    info: BTreeMap<u32, ([f64; 9], f64)>,
}

fn read_yaml<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T> {
    let text = std::fs::read_to_string(path).map_err(|e| PerceptionError::io(path, e))?;
    serde_saphyr::from_str(&text).map_err(|e| PerceptionError::format(path, "yaml", e.to_string()))
}

impl LinemodSequence {
    pub fn open(dir: &Path) -> Result<Self> {
        let gt_path = dir.join("gt.yml");
        let raw_gt: BTreeMap<u32, Vec<RawGt>> = read_yaml(&gt_path)?;
        let mut gt = BTreeMap::new();
        for (im_id, list) in raw_gt {
            let instances = list
                .into_iter()
                .enumerate()
                .map(|(k, g)| {
                    let t = g.cam_t_m2c.map(|v| v / 1000.0);
                    ObjectPose::new(g.obj_id, isometry_from_rt(&g.cam_r_m2c, t), 1.0)
                        .map(|pose| LinemodGt {
                            pose,
                            bbox: g.obj_bb,
                        })
                        .map_err(|e| {
                            PerceptionError::format(
                                &gt_path,
                                format!("{im_id}[{k}]"),
                                e.to_string(),
                            )
                        })
                })
                .collect::<Result<Vec<_>>>()?;
            gt.insert(im_id, instances);
        }
        let info_path = dir.join("info.yml");
        let raw_info: BTreeMap<u32, RawInfo> = read_yaml(&info_path)?;
        let mut info = BTreeMap::new();
        for (im_id, i) in raw_info {
            if !(i.depth_scale.is_finite() && i.depth_scale > 0.0) {
                return Err(PerceptionError::format(
                    &info_path,
                    format!("{im_id}.depth_scale"),
                    format!("{} is not > 0", i.depth_scale),
                ));
            }
            info.insert(im_id, (i.cam_k, i.depth_scale / 1000.0));
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            gt,
            info,
        })
    }

    /// Image ids of a split file (`train` or `test`), one id per line.
    pub fn split(&self, name: &str) -> Result<Vec<u32>> {
        let path = self.dir.join(format!("{name}.txt"));
        let text = std::fs::read_to_string(&path).map_err(|e| PerceptionError::io(&path, e))?;
        text.lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
            .map(|(i, l)| {
                l.trim().parse().map_err(|_| {
                    PerceptionError::format(
                        &path,
                        format!("line {}", i + 1),
                        format!("`{l}` is not an image id"),
                    )
                })
            })
            .collect()
    }

    fn image_path(&self, kind: &str, im_id: u32) -> PathBuf {
        self.dir.join(kind).join(format!("{im_id:04}.png"))
    }

    /// The RGB-D frame of an image, depth in metres.
    pub fn frame(&self, im_id: u32) -> Result<RgbdFrame> {
        let info_path = self.dir.join("info.yml");
        let (k, metres_per_unit) = *self.info.get(&im_id).ok_or_else(|| {
            PerceptionError::format(&info_path, im_id.to_string(), "no entry for this image")
        })?;
        let rgb_path = self.image_path("rgb", im_id);
        let rgb = raster::read_rgb(&rgb_path)?;
        let depth_path = self.image_path("depth", im_id);
        let depth = raster::read_u16(&depth_path)?;
        raster::check_size(
            &depth_path,
            depth.width,
            depth.height,
            (rgb.width, rgb.height),
        )?;
        let intrinsics = CameraIntrinsics::from_k_row_major(&k, rgb.width, rgb.height);
        RgbdFrame::new(
            intrinsics,
            raster::rgb_bytes(&rgb.pixels),
            raster::depth_metres(&depth.pixels, metres_per_unit),
        )
        .map_err(|e| PerceptionError::format(&info_path, format!("{im_id}.cam_K"), e.to_string()))
    }

    /// The object mask of an image (DenseFusion's masks are 255 on the object).
    pub fn mask(&self, im_id: u32) -> Result<Vec<bool>> {
        Ok(raster::read_u8(&self.image_path("mask", im_id))?
            .pixels
            .iter()
            .map(|&p| p > 0)
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{GrayImage, ImageBuffer, Luma, RgbImage};

    /// A two-image sequence written the way DenseFusion's preprocessing lays it out.
    fn fixture(dir: &Path) {
        std::fs::write(
            dir.join("gt.yml"),
            "0:\n- cam_R_m2c: [1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0]\n  cam_t_m2c: [10.0, -20.0, 800.0]\n  obj_bb: [2, 1, 3, 2]\n  obj_id: 1\n\
             4:\n- cam_R_m2c: [0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]\n  cam_t_m2c: [0.0, 0.0, 1000.0]\n  obj_bb: [0, 0, 8, 6]\n  obj_id: 1\n",
        )
        .unwrap();
        let info = "  cam_K: [57.24114, 0.0, 3.5, 0.0, 57.357043, 2.5, 0.0, 0.0, 1.0]\n  depth_scale: 1.0\n";
        std::fs::write(dir.join("info.yml"), format!("0:\n{info}4:\n{info}")).unwrap();
        std::fs::write(dir.join("test.txt"), "0000\n0004\n").unwrap();
        for sub in ["rgb", "depth", "mask"] {
            std::fs::create_dir(dir.join(sub)).unwrap();
        }
        RgbImage::from_pixel(8, 6, image::Rgb([10, 20, 30]))
            .save(dir.join("rgb/0000.png"))
            .unwrap();
        let depth: ImageBuffer<Luma<u16>, Vec<u16>> =
            ImageBuffer::from_fn(8, 6, |u, _| Luma([if u < 4 { 800 } else { 0 }]));
        depth.save(dir.join("depth/0000.png")).unwrap();
        GrayImage::from_fn(8, 6, |u, v| {
            Luma([if (2..5).contains(&u) && (1..3).contains(&v) {
                255
            } else {
                0
            }])
        })
        .save(dir.join("mask/0000.png"))
        .unwrap();
    }

    #[test]
    fn reads_poses_in_metres_intrinsics_depth_and_masks() {
        let dir = tempfile::tempdir().unwrap();
        fixture(dir.path());
        let seq = LinemodSequence::open(dir.path()).unwrap();
        assert_eq!(seq.split("test").unwrap(), vec![0, 4]);
        let gt = &seq.gt[&0][0];
        assert_eq!(gt.pose.obj_id, 1);
        assert_eq!(gt.bbox, [2.0, 1.0, 3.0, 2.0]);
        let t = gt.pose.pose.translation.vector;
        assert!((t - nalgebra::Vector3::new(0.01, -0.02, 0.8)).norm() < 1e-12);
        // R = diag(1, −1, −1): the model's y axis maps to the camera's −y.
        let y = gt.pose.pose.rotation * nalgebra::Vector3::y();
        assert!((y + nalgebra::Vector3::y()).norm() < 1e-12);
        let frame = seq.frame(0).unwrap();
        assert_eq!((frame.intrinsics.fx, frame.intrinsics.cy), (57.24114, 2.5));
        assert_eq!((frame.depth_at(1, 1), frame.depth_at(6, 1)), (0.8, 0.0));
        assert_eq!(frame.rgb_at(3, 3), [10, 20, 30]);
        let mask = seq.mask(0).unwrap();
        assert_eq!(mask.iter().filter(|m| **m).count(), 6);
        assert!(mask[8 + 2] && !mask[8 + 5]);
    }

    #[test]
    fn missing_images_and_bad_fields_are_named() {
        let dir = tempfile::tempdir().unwrap();
        fixture(dir.path());
        let seq = LinemodSequence::open(dir.path()).unwrap();
        let err = seq.frame(4).unwrap_err().to_string();
        assert!(err.contains("rgb/0004.png"), "{err}");
        assert!(seq.frame(7).unwrap_err().to_string().contains("info.yml"));
        std::fs::write(
            dir.path().join("info.yml"),
            "0:\n  cam_K: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n  depth_scale: -1\n",
        )
        .unwrap();
        let err = LinemodSequence::open(dir.path()).unwrap_err().to_string();
        assert!(
            err.contains("info.yml") && err.contains("0.depth_scale"),
            "{err}"
        );
        std::fs::write(dir.path().join("gt.yml"), "0:\n- cam_R_m2c: [1, 0]\n").unwrap();
        assert!(LinemodSequence::open(dir.path())
            .unwrap_err()
            .to_string()
            .contains("gt.yml"));
    }
}
