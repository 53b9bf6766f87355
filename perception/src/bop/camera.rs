//! `camera.json` (the dataset's camera) and `scene_camera.json` (per image).

use std::collections::BTreeMap;
use std::path::Path;

use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

use super::geometry::{pose_from_mm, pose_to_mm};
use super::json::{read_json, write_json};
use densegrasp_core::config::Validate;
use densegrasp_core::CameraIntrinsics;
use densegrasp_core::{DataError, Result};

/// `camera.json`: the intrinsics shared by the dataset and its depth scale (mm per unit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraInfo {
    /// Intrinsics of every image of the dataset (`fx`, `fy`, `cx`, `cy`, `width`, `height`).
    pub intrinsics: CameraIntrinsics,
    /// Millimetres per depth image unit (BOP's `depth_scale`); finite and > 0.
    pub depth_scale: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCameraInfo {
    cx: f64,
    cy: f64,
    depth_scale: f64,
    fx: f64,
    fy: f64,
    height: u32,
    width: u32,
}

impl CameraInfo {
    /// Reads and validates `camera.json`; errors name the file and the field.
    pub fn read(path: &Path) -> Result<Self> {
        let raw: RawCameraInfo = read_json(path)?;
        let info = Self {
            intrinsics: CameraIntrinsics {
                width: raw.width,
                height: raw.height,
                fx: raw.fx,
                fy: raw.fy,
                cx: raw.cx,
                cy: raw.cy,
            },
            depth_scale: raw.depth_scale,
        };
        info.validate().map_err(|e| e.in_file(path))?;
        Ok(info)
    }

    /// Validates and writes `camera.json` atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        self.validate()?;
        let c = &self.intrinsics;
        let raw = RawCameraInfo {
            cx: c.cx,
            cy: c.cy,
            depth_scale: self.depth_scale,
            fx: c.fx,
            fy: c.fy,
            height: c.height,
            width: c.width,
        };
        write_json(path, &raw)
    }

    /// Checks the intrinsics (error fields prefixed `camera.`) and that `depth_scale` is finite
    /// and > 0.
    pub fn validate(&self) -> Result<()> {
        self.intrinsics.validate().map_err(|e| e.within("camera"))?;
        validate_depth_scale("depth_scale", self.depth_scale)
    }
}

pub(crate) fn validate_depth_scale(field: &str, depth_scale: f64) -> Result<()> {
    if depth_scale.is_finite() && depth_scale > 0.0 {
        Ok(())
    } else {
        Err(DataError::invalid(
            field,
            format!("must be finite and > 0 mm per unit, got {depth_scale}"),
        ))
    }
}

/// One image's entry of `scene_camera.json`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneCamera {
    /// Row-major 3×3 K (pixels; BOP's `cam_K`).
    pub cam_k: [f64; 9],
    /// Millimetres per depth image unit.
    pub depth_scale: f64,
    /// World → camera transform in metres (`cam_R_w2c`, `cam_t_w2c`), when the file has it.
    pub camera_from_world: Option<Isometry3<f64>>,
}

impl SceneCamera {
    /// An entry for images taken with `intrinsics`, without a world → camera transform.
    pub fn new(intrinsics: &CameraIntrinsics, depth_scale: f64) -> Self {
        Self {
            cam_k: intrinsics.k_row_major(),
            depth_scale,
            camera_from_world: None,
        }
    }

    /// Intrinsics for an image of the given size.
    pub fn intrinsics(&self, width: u32, height: u32) -> CameraIntrinsics {
        CameraIntrinsics::from_k_row_major(&self.cam_k, width, height)
    }
}

#[derive(Serialize, Deserialize)]
struct RawSceneCamera {
    #[serde(rename = "cam_K")]
    cam_k: [f64; 9],
    depth_scale: f64,
    #[serde(rename = "cam_R_w2c", default, skip_serializing_if = "Option::is_none")]
    cam_r_w2c: Option<[f64; 9]>,
    #[serde(rename = "cam_t_w2c", default, skip_serializing_if = "Option::is_none")]
    cam_t_w2c: Option<[f64; 3]>,
}

pub(crate) fn read_scene_camera(path: &Path) -> Result<BTreeMap<u32, SceneCamera>> {
    let raw: BTreeMap<u32, RawSceneCamera> = read_json(path)?;
    raw.into_iter()
        .map(|(im_id, r)| {
            let field = |name: &str| format!("{im_id}.{name}");
            let fail = |name: &str, m: String| DataError::format(path, field(name), m);
            validate_depth_scale(&field("depth_scale"), r.depth_scale)
                .map_err(|e| e.in_file(path))?;
            let camera_from_world = match (r.cam_r_w2c, r.cam_t_w2c) {
                (Some(rot), Some(t)) => {
                    Some(pose_from_mm(&rot, &t).map_err(|m| fail("cam_R_w2c", m))?)
                }
                (None, None) => None,
                _ => {
                    return Err(fail(
                        "cam_R_w2c",
                        "cam_R_w2c and cam_t_w2c come together".into(),
                    ))
                }
            };
            Ok((
                im_id,
                SceneCamera {
                    cam_k: r.cam_k,
                    depth_scale: r.depth_scale,
                    camera_from_world,
                },
            ))
        })
        .collect()
}

pub(crate) fn write_scene_camera(path: &Path, cameras: &BTreeMap<u32, SceneCamera>) -> Result<()> {
    let raw: BTreeMap<u32, RawSceneCamera> = cameras
        .iter()
        .map(|(&im_id, c)| {
            let (r, t) = c.camera_from_world.as_ref().map(pose_to_mm).unzip();
            let raw = RawSceneCamera {
                cam_k: c.cam_k,
                depth_scale: c.depth_scale,
                cam_r_w2c: r,
                cam_t_w2c: t,
            };
            (im_id, raw)
        })
        .collect();
    write_json(path, &raw)
}
