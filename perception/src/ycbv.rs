//! YCB-Video native frames (`NNNNNN-color.png`, `-depth.png`, `-label.png`, `-meta.mat`) and
//! the toolbox's model files (`classes.txt`, `models/NAME/points.xyz`).
//!
//! `-meta.mat` holds `poses` (3×4×N, metres, model → camera), `cls_indexes` (N, 1-based into
//! classes.txt), `intrinsic_matrix` (3×3) and `factor_depth` (depth units per metre, 10000).

mod mat5;

use std::path::{Path, PathBuf};

use nalgebra::Point3;

use crate::raster;
use densegrasp_core::CameraIntrinsics;
use densegrasp_core::RgbdFrame;
use densegrasp_core::{isometry_from_rt, ObjectPose};
use densegrasp_core::{DataError, Result};

pub use mat5::{parse_mat, read_mat_file, MatArray};

/// One YCB-Video frame with its ground truth.
#[derive(Clone, Debug)]
pub struct YcbvFrame {
    /// Colour, depth (metres, from `-depth.png` divided by `factor_depth`) and the intrinsics of
    /// `intrinsic_matrix`.
    pub frame: RgbdFrame,
    /// Per pixel the 1-based class index (0 = background), row-major.
    pub labels: Vec<u8>,
    /// Ground-truth poses; `obj_id` is the 1-based class index.
    pub poses: Vec<ObjectPose>,
    /// Depth units per metre (`factor_depth`).
    pub factor_depth: f64,
}

fn field<'a>(
    path: &Path,
    vars: &'a std::collections::BTreeMap<String, MatArray>,
    name: &str,
) -> Result<&'a MatArray> {
    vars.get(name)
        .ok_or_else(|| DataError::format(path, name, "missing"))
}

/// Reads `DIR/PREFIX-{color,depth,label}.png` and `DIR/PREFIX-meta.mat`.
pub fn read_frame(dir: &Path, prefix: &str) -> Result<YcbvFrame> {
    let file = |suffix: &str| dir.join(format!("{prefix}-{suffix}"));
    let meta_path = file("meta.mat");
    let vars = read_mat_file(&meta_path)?;
    let k = field(&meta_path, &vars, "intrinsic_matrix")?;
    if k.dims != [3, 3] {
        return Err(DataError::format(
            &meta_path,
            "intrinsic_matrix",
            format!("dimensions {:?}, 3x3 expected", k.dims),
        ));
    }
    let factor_depth = field(&meta_path, &vars, "factor_depth")?
        .data
        .first()
        .copied()
        .unwrap_or(0.0);
    if !(factor_depth.is_finite() && factor_depth > 0.0) {
        return Err(DataError::format(
            &meta_path,
            "factor_depth",
            format!("{factor_depth} is not > 0"),
        ));
    }
    let color_path = file("color.png");
    let color = raster::read_rgb(&color_path)?;
    let k_at = |r: usize, c: usize| k.at(&[r, c]).unwrap_or(f64::NAN);
    let intrinsics = CameraIntrinsics {
        width: color.width,
        height: color.height,
        fx: k_at(0, 0),
        fy: k_at(1, 1),
        cx: k_at(0, 2),
        cy: k_at(1, 2),
    };
    let depth_path = file("depth.png");
    let depth = raster::read_u16(&depth_path)?;
    raster::check_size(
        &depth_path,
        (depth.width, depth.height),
        &color_path,
        (color.width, color.height),
    )?;
    let label_path = file("label.png");
    let labels = raster::read_u8(&label_path)?;
    raster::check_size(
        &label_path,
        (labels.width, labels.height),
        &color_path,
        (color.width, color.height),
    )?;
    let frame = RgbdFrame::new(
        intrinsics,
        raster::rgb_bytes(&color.pixels),
        raster::depth_metres(&depth.pixels, 1.0 / factor_depth),
    )
    .map_err(|e| DataError::format(&meta_path, "frame", e.to_string()))?;
    Ok(YcbvFrame {
        frame,
        labels: labels.pixels,
        poses: read_poses(&meta_path, &vars)?,
        factor_depth,
    })
}

fn read_poses(
    path: &Path,
    vars: &std::collections::BTreeMap<String, MatArray>,
) -> Result<Vec<ObjectPose>> {
    let classes = field(path, vars, "cls_indexes")?;
    let poses = field(path, vars, "poses")?;
    let n = classes.data.len();
    let dims_ok = poses.dims.len() >= 2
        && poses.dims[0] == 3
        && poses.dims[1] == 4
        && poses.data.len() == 12 * n;
    if !dims_ok {
        return Err(DataError::format(
            path,
            "poses",
            format!(
                "dimensions {:?} for {n} objects, 3x4xN expected",
                poses.dims
            ),
        ));
    }
    (0..n)
        .map(|i| {
            let cls = classes.data[i];
            if !(cls >= 1.0 && cls.fract() == 0.0) {
                return Err(DataError::format(
                    path,
                    format!("cls_indexes[{i}]"),
                    format!("{cls} is not a class index"),
                ));
            }
            let at = |r: usize, c: usize| poses.data[r + 3 * c + 12 * i];
            let rot = [
                at(0, 0),
                at(0, 1),
                at(0, 2),
                at(1, 0),
                at(1, 1),
                at(1, 2),
                at(2, 0),
                at(2, 1),
                at(2, 2),
            ];
            let pose = isometry_from_rt(&rot, [at(0, 3), at(1, 3), at(2, 3)])
                .map_err(|m| DataError::format(path, format!("poses[{i}]"), m))?;
            ObjectPose::new(cls as u32, pose, 1.0)
                .map_err(|e| DataError::format(path, format!("poses[{i}]"), e.to_string()))
        })
        .collect()
}

/// Class names in order (line k is class k + 1).
pub fn read_classes(path: &Path) -> Result<Vec<String>> {
    let text = std::fs::read_to_string(path).map_err(|e| DataError::io(path, e))?;
    Ok(text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(String::from)
        .collect())
}

/// Points of an `x y z` per line file (metres).
pub fn read_xyz(path: &Path) -> Result<Vec<Point3<f64>>> {
    let text = std::fs::read_to_string(path).map_err(|e| DataError::io(path, e))?;
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, line)| {
            let v: Vec<f64> = line
                .split_whitespace()
                .filter_map(|t| t.parse().ok())
                .collect();
            match v.as_slice() {
                [x, y, z, ..]
                    if v.len() == line.split_whitespace().count()
                        && [x, y, z].iter().all(|c| c.is_finite()) =>
                {
                    Ok(Point3::new(*x, *y, *z))
                }
                _ => Err(DataError::format(
                    path,
                    format!("line {}", i + 1),
                    format!("`{line}` is not three numbers"),
                )),
            }
        })
        .collect()
}

/// `ROOT/models/NAME/points.xyz`.
pub fn points_path(root: &Path, class_name: &str) -> PathBuf {
    root.join("models").join(class_name).join("points.xyz")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::ModelPoints;
    use densegrasp_core::testing::shared_asset;
    use nalgebra::Translation3;

    fn sample(root: &Path) -> YcbvFrame {
        read_frame(&root.join("frames/sample"), "000002").unwrap()
    }

    /// The sample frame is from the UW Asus camera: its `fu fv u0 v0` in asus-uw.json
    /// (the first, colour camera) must be the meta file's intrinsics.
    #[test]
    fn intrinsics_and_depth_scale_match_the_files() {
        let Some(root) = shared_asset("ycbv") else {
            return;
        };
        let f = sample(&root);
        let rig: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(root.as_path().join("asus-uw.json")).unwrap(),
        )
        .unwrap();
        let params = &rig["rig"]["camera"][0]["camera_model"]["params"];
        let p = |i: usize| params[i].as_f64().unwrap();
        let cam = f.frame.intrinsics;
        assert_eq!((cam.width, cam.height), (640, 480));
        assert!(
            (cam.fx - p(0)).abs() < 1e-3 && (cam.fy - p(1)).abs() < 1e-3,
            "{cam:?}"
        );
        assert!(
            (cam.cx - p(2)).abs() < 1e-3 && (cam.cy - p(3)).abs() < 1e-3,
            "{cam:?}"
        );
        assert_eq!(f.factor_depth, 10000.0);
        // Depth PNG units are 0.1 mm: the stored u16 divided by 10000 is the metric depth.
        let raw = raster::read_u16(&root.as_path().join("frames/sample/000002-depth.png")).unwrap();
        let i = raw.pixels.iter().position(|&d| d > 0).unwrap();
        assert!((f64::from(f.frame.depth[i]) - f64::from(raw.pixels[i]) / 10000.0).abs() < 1e-6);
        // A table-top scene lies between 0.3 and 3 m.
        let valid: Vec<f32> = f.frame.depth.iter().copied().filter(|d| *d > 0.0).collect();
        let mean = valid.iter().sum::<f32>() / valid.len() as f32;
        assert!((0.3..3.0).contains(&mean), "{mean}");
    }

    #[test]
    fn ground_truth_gives_adds_zero_and_a_centimetre_shift_about_a_centimetre() {
        let Some(root) = shared_asset("ycbv") else {
            return;
        };
        let f = sample(&root);
        let classes = read_classes(&root.as_path().join("classes.txt")).unwrap();
        // The box file lists the same objects as the meta file's classes.
        let boxes =
            std::fs::read_to_string(root.as_path().join("frames/sample/000002-box.txt")).unwrap();
        let names: Vec<&str> = boxes
            .lines()
            .filter_map(|l| l.split_whitespace().next())
            .collect();
        let ours: Vec<&str> = f
            .poses
            .iter()
            .map(|p| classes[p.obj_id as usize - 1].as_str())
            .collect();
        assert_eq!(ours, names);
        for gt in &f.poses {
            let name = &classes[gt.obj_id as usize - 1];
            let model =
                ModelPoints::new(name, read_xyz(&points_path(root.as_path(), name)).unwrap())
                    .unwrap();
            assert!(model.adds(&gt.pose, &gt.pose) < 1e-6);
            // A 1 cm shift: ADD is exactly 1 cm; ADD-S is at most that, and less because the
            // surface partly slides onto itself (a can shifted sideways: about 4 mm).
            let shift = |d: f64| Translation3::new(d, 0.0, 0.0) * gt.pose;
            let adds_1cm = model.adds(&shift(0.01), &gt.pose);
            assert!((model.add(&shift(0.01), &gt.pose) - 0.01).abs() < 1e-9);
            assert!(
                (0.002..=0.01 + 1e-9).contains(&adds_1cm),
                "{name}: {adds_1cm}"
            );
            assert!(model.adds(&shift(0.02), &gt.pose) > adds_1cm, "{name}");
            // Shifted far beyond its size, every point is at least (shift − diameter) away.
            let diameter = densegrasp_core::farthest_pair_distance(model.points());
            assert!(
                model.adds(&shift(0.5), &gt.pose) >= 0.5 - diameter,
                "{name}"
            );
            // The labelled pixels of the class are where the posed model projects.
            let centroid = model
                .points()
                .iter()
                .fold(nalgebra::Vector3::zeros(), |a, p| a + p.coords)
                / model.points().len() as f64;
            let (u, v) = f
                .frame
                .intrinsics
                .pixel_of(&(gt.pose * Point3::from(centroid)))
                .unwrap();
            let near = (v.saturating_sub(15)..v + 15)
                .flat_map(|y| (u.saturating_sub(15)..u + 15).map(move |x| (x, y)))
                .filter(|&(x, y)| {
                    x < 640 && y < 480 && u32::from(f.labels[(y * 640 + x) as usize]) == gt.obj_id
                })
                .count();
            assert!(
                near > 0,
                "{name}: no label pixels near the projected centroid"
            );
        }
    }

    #[test]
    fn missing_and_corrupt_files_are_named() {
        let Some(root) = shared_asset("ycbv") else {
            return;
        };
        let err = read_frame(&root.as_path().join("frames/sample"), "999999")
            .unwrap_err()
            .to_string();
        assert!(err.contains("999999-meta.mat"), "{err}");
        let dir = tempfile::tempdir().unwrap();
        let bad = dir.path().join("p.xyz");
        std::fs::write(&bad, "0.1 0.2 0.3\n0.1 x 0.3\n").unwrap();
        let err = read_xyz(&bad).unwrap_err().to_string();
        assert!(err.contains("p.xyz") && err.contains("line 2"), "{err}");
    }
}
