//! Ground truth: `scene_gt.json` (poses) and `scene_gt_info.json` (boxes, pixel counts).

use std::collections::BTreeMap;
use std::path::Path;

use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

use super::geometry::{pose_from_mm, pose_to_mm};
use super::json::{read_json, write_json};
use densegrasp_core::ObjectPose;
use densegrasp_core::{DataError, Result};

/// BOP's `visib_gt_min`: an instance less visible than this is not an evaluation target (one
/// out of view or fully hidden leaves nothing to estimate from).
pub const MIN_VISIB_FRACT: f64 = 0.1;

/// One annotated object instance of an image: model → camera, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GtInstance {
    /// The object's BOP id (`obj_id`), as in `models_info.json`.
    pub obj_id: u32,
    /// Model frame → camera frame (BOP's `cam_R_m2c`, `cam_t_m2c`), translation in metres.
    pub pose: Isometry3<f64>,
}

impl GtInstance {
    /// The instance as an [`ObjectPose`] with score 1.
    pub fn object_pose(&self) -> ObjectPose {
        ObjectPose {
            obj_id: self.obj_id,
            pose: self.pose,
            score: 1.0,
        }
    }
}

/// One instance's entry of `scene_gt_info.json`. Boxes are `[x, y, w, h]` in pixels,
/// `[-1, -1, -1, -1]` when empty.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GtInfo {
    /// Box of the full silhouette, clipped to the image.
    pub bbox_obj: [i32; 4],
    /// Box of the visible part of the silhouette.
    pub bbox_visib: [i32; 4],
    /// Pixels of the full silhouette (inside the image).
    pub px_count_all: u64,
    /// Pixels of the full silhouette with a depth measurement.
    pub px_count_valid: u64,
    /// Pixels where the instance is visible.
    pub px_count_visib: u64,
    /// `px_count_visib / px_count_all` (0 when the silhouette is empty).
    pub visib_fract: f64,
}

impl GtInfo {
    /// `Err((field, why))` when the entry cannot be what BOP's tools compute: a visible
    /// fraction outside [0, 1], or more visible or valid pixels than the silhouette has.
    fn check(&self) -> std::result::Result<(), (&'static str, String)> {
        if !(0.0..=1.0).contains(&self.visib_fract) {
            return Err((
                "visib_fract",
                format!("{} is not a fraction in [0, 1]", self.visib_fract),
            ));
        }
        for (field, count) in [
            ("px_count_visib", self.px_count_visib),
            ("px_count_valid", self.px_count_valid),
        ] {
            if count > self.px_count_all {
                return Err((
                    field,
                    format!("{count} exceeds px_count_all {}", self.px_count_all),
                ));
            }
        }
        Ok(())
    }

    /// Computes the entry from an instance's full and visible masks and the frame's depth
    /// (row-major, `width` pixels a row). `bbox_obj` is the full mask's box, so it is clipped
    /// to the image (BOP's own tools box the projected model, which may reach outside).
    pub fn from_masks(full: &[bool], visible: &[bool], depth: &[f32], width: u32) -> Self {
        let count = |m: &[bool]| m.iter().filter(|v| **v).count() as u64;
        let px_count_all = count(full);
        let px_count_visib = count(visible);
        let px_count_valid = full
            .iter()
            .zip(depth)
            .filter(|(m, d)| **m && **d > 0.0)
            .count() as u64;
        Self {
            bbox_obj: bounding_box(full, width),
            bbox_visib: bounding_box(visible, width),
            px_count_all,
            px_count_valid,
            px_count_visib,
            visib_fract: if px_count_all == 0 {
                0.0
            } else {
                px_count_visib as f64 / px_count_all as f64
            },
        }
    }
}

fn bounding_box(mask: &[bool], width: u32) -> [i32; 4] {
    let w = width as usize;
    let mut bounds: Option<[usize; 4]> = None; // min x, min y, max x, max y
    for (i, _) in mask.iter().enumerate().filter(|(_, m)| **m) {
        let (x, y) = (i % w, i / w);
        let b = bounds.get_or_insert([x, y, x, y]);
        *b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)];
    }
    match bounds {
        Some([x0, y0, x1, y1]) => [
            x0 as i32,
            y0 as i32,
            (x1 - x0 + 1) as i32,
            (y1 - y0 + 1) as i32,
        ],
        None => [-1; 4],
    }
}

#[derive(Serialize, Deserialize)]
struct RawGt {
    #[serde(rename = "cam_R_m2c")]
    cam_r_m2c: [f64; 9],
    #[serde(rename = "cam_t_m2c")]
    cam_t_m2c: [f64; 3],
    obj_id: u32,
}

pub(crate) fn read_scene_gt(path: &Path) -> Result<BTreeMap<u32, Vec<GtInstance>>> {
    let raw: BTreeMap<u32, Vec<RawGt>> = read_json(path)?;
    raw.into_iter()
        .map(|(im_id, list)| {
            let instances = list
                .iter()
                .enumerate()
                .map(|(k, g)| {
                    let pose = pose_from_mm(&g.cam_r_m2c, &g.cam_t_m2c).map_err(|m| {
                        DataError::format(path, format!("{im_id}[{k}].cam_R_m2c"), m)
                    })?;
                    Ok(GtInstance {
                        obj_id: g.obj_id,
                        pose,
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            Ok((im_id, instances))
        })
        .collect()
}

pub(crate) fn write_scene_gt(path: &Path, gt: &BTreeMap<u32, Vec<GtInstance>>) -> Result<()> {
    let raw: BTreeMap<u32, Vec<RawGt>> = gt
        .iter()
        .map(|(&im_id, list)| {
            let list = list
                .iter()
                .map(|g| {
                    let (r, t) = pose_to_mm(&g.pose);
                    RawGt {
                        cam_r_m2c: r,
                        cam_t_m2c: t,
                        obj_id: g.obj_id,
                    }
                })
                .collect();
            (im_id, list)
        })
        .collect();
    write_json(path, &raw)
}

pub(crate) fn read_scene_gt_info(path: &Path) -> Result<BTreeMap<u32, Vec<GtInfo>>> {
    let info: BTreeMap<u32, Vec<GtInfo>> = read_json(path)?;
    for (im_id, list) in &info {
        for (k, entry) in list.iter().enumerate() {
            entry.check().map_err(|(field, m)| {
                DataError::format(path, format!("{im_id}[{k}].{field}"), m)
            })?;
        }
    }
    Ok(info)
}

pub(crate) fn write_scene_gt_info(path: &Path, info: &BTreeMap<u32, Vec<GtInfo>>) -> Result<()> {
    write_json(path, info)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn info_from_masks_counts_and_boxes() {
        // 4×3 image; the object covers columns 1..=2 of rows 0..=1; row 0 is occluded.
        let full = [
            false, true, true, false, false, true, true, false, false, false, false, false,
        ];
        let mut visible = full;
        visible[1] = false;
        visible[2] = false;
        let mut depth = [1.0f32; 12];
        depth[6] = 0.0;
        let info = GtInfo::from_masks(&full, &visible, &depth, 4);
        assert_eq!(info.bbox_obj, [1, 0, 2, 2]);
        assert_eq!(info.bbox_visib, [1, 1, 2, 1]);
        assert_eq!(
            (info.px_count_all, info.px_count_valid, info.px_count_visib),
            (4, 3, 2)
        );
        assert_eq!(info.visib_fract, 0.5);
        let empty = GtInfo::from_masks(&[false; 12], &[false; 12], &depth, 4);
        assert_eq!((empty.bbox_visib, empty.visib_fract), ([-1; 4], 0.0));
    }
}
