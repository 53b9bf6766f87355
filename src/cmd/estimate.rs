//! `densegrasp estimate`: poses of the known objects in one RGB-D frame, as JSON and as an
//! overlay PNG with the model contours drawn at the estimated poses.

use std::path::{Path, PathBuf};

use anyhow::Context;
use densegrasp_core::PoseRecord;
use densegrasp_core::RgbdFrame;
use densegrasp_core::{write_atomic, StagedDir};
use image::{Rgb, RgbImage};
use nalgebra::Point3;
use perception::bop::CameraInfo;
use perception::raster;
use perception::runtime::{DepthFitConfig, Detection, PoseEstimator, RegionConfig, RuntimeConfig};
use serde_json::json;

/// Flags shared by the perception subcommands.
#[derive(clap::Args, Clone, Debug, serde::Serialize)]
pub struct RuntimeArgs {
    /// Model folder (manifest.yaml + three ONNX files).
    #[arg(long, default_value = "models/default")]
    pub models: PathBuf,
    /// ONNX Runtime library (else ORT_DYLIB_PATH, else the project's .venv).
    #[arg(long)]
    pub onnxruntime: Option<PathBuf>,
    /// ONNX Runtime threads.
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
    /// Overrides the manifest's refinement iterations.
    #[arg(long)]
    pub refine_iterations: Option<usize>,
    /// Segments smaller than this many pixels are "not found".
    #[arg(long, default_value_t = 50)]
    pub min_mask_pixels: usize,
    /// Skip the depth fit: report the networks' poses as they are, none refused. Without
    /// this flag the poses are verified and refined against the observed depth (ICP from the
    /// pose and its 23 axis turns, scored by fit and free space; DepthFitConfig's defaults)
    /// and an object whose best fit scores above 7 mm is "not found".
    #[arg(
        long = "no-depth-fit",
        action = clap::ArgAction::SetFalse,
        overrides_with = "depth_fit_flag"
    )]
    pub depth_fit: bool,
    /// Run the depth fit (the default; accepted so that older command lines keep working).
    #[arg(long = "depth-fit", overrides_with = "depth_fit")]
    #[serde(skip)]
    pub depth_fit_flag: bool,
    /// Keep the segmentation network's masks as they are. Without this flag each object's
    /// mask becomes the depth region its network labels vote for: the large planes removed,
    /// depth-continuous regions (RegionConfig's defaults).
    #[arg(
        long = "no-regions",
        action = clap::ArgAction::SetFalse,
        overrides_with = "regions_flag"
    )]
    pub regions: bool,
    /// Masks from the depth regions (the default; accepted for symmetry with --no-regions).
    #[arg(long = "regions", overrides_with = "regions")]
    #[serde(skip)]
    pub regions_flag: bool,
    /// Do not try the object-sized depth regions as objects. Without this flag each region is
    /// also estimated as every object of its size, and taken as the object the network's
    /// class probabilities favour among those the depth fit confirms (RegionConfig's
    /// proposals); an object the network labels nowhere can still be found where the depth
    /// shows it.
    #[arg(long = "no-proposals", action = clap::ArgAction::SetFalse)]
    pub proposals: bool,
}

impl RuntimeArgs {
    pub fn config(&self) -> RuntimeConfig {
        RuntimeConfig {
            onnxruntime_library: self.onnxruntime.clone(),
            threads: self.threads,
            min_mask_pixels: self.min_mask_pixels,
            refine_iterations: self.refine_iterations,
            depth_fit: self.depth_fit.then(DepthFitConfig::default),
            regions: self.regions.then(|| RegionConfig {
                proposals: self.proposals,
                ..RegionConfig::default()
            }),
        }
    }

    pub fn load(&self) -> anyhow::Result<PoseEstimator> {
        PoseEstimator::load(&self.models, self.config())
            .with_context(|| format!("loading the model folder {}", self.models.display()))
    }
}

#[derive(clap::Args, Debug, serde::Serialize)]
pub struct Args {
    /// Colour image (PNG).
    #[arg(long)]
    pub rgb: PathBuf,
    /// Depth image (16-bit PNG, units of the camera file's depth_scale mm).
    #[arg(long)]
    pub depth: PathBuf,
    /// Camera in BOP camera.json form: fx, fy, cx, cy, width, height, depth_scale.
    #[arg(long)]
    pub camera: PathBuf,
    /// Folder of given masks `mask_OBJID.png` (OBJID in six digits as BOP writes ids, e.g.
    /// `mask_000005.png`; non-zero inside) instead of segmentation.
    #[arg(long)]
    pub masks: Option<PathBuf>,
    /// Output folder for poses.json, overlay.png and config.json. Written in full or not at
    /// all; one holding another run's files is refused unless --overwrite.
    #[arg(long, default_value = "estimate-out")]
    pub out: PathBuf,
    /// Replace the output folder's files from an earlier run.
    #[arg(long)]
    pub overwrite: bool,
    #[command(flatten)]
    pub runtime: RuntimeArgs,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let out = StagedDir::begin(&args.out, args.overwrite)?;
    let camera = CameraInfo::read(&args.camera)?;
    let rgb = raster::read_rgb(&args.rgb)?;
    raster::check_size(
        &args.rgb,
        (rgb.width, rgb.height),
        &args.camera,
        (camera.intrinsics.width, camera.intrinsics.height),
    )?;
    let depth = raster::read_u16(&args.depth)?;
    raster::check_size(
        &args.depth,
        (depth.width, depth.height),
        &args.rgb,
        (rgb.width, rgb.height),
    )?;
    let frame = RgbdFrame::new(
        camera.intrinsics,
        raster::rgb_bytes(&rgb.pixels),
        raster::depth_metres(&depth.pixels, camera.depth_scale * 1e-3),
    )?;
    let mut estimator = args.runtime.load()?;
    let estimate = match &args.masks {
        Some(dir) => {
            let masks = read_mask_folder(dir, &estimator)?;
            estimator.estimate_with_masks(&frame, &masks)?
        }
        None => estimator.estimate(&frame)?,
    };
    let objects: Vec<_> = estimate.detections.iter().map(detection_json).collect();
    let poses = json!({ "timings_s": estimate.timings, "objects": objects });
    write_atomic(
        out.path().join("poses.json"),
        serde_json::to_string_pretty(&poses)?.as_bytes(),
    )?;
    write_atomic(
        out.path().join("config.json"),
        serde_json::to_string_pretty(&args)?.as_bytes(),
    )?;
    let overlay = draw_overlay(&frame, &estimate.detections, &estimator);
    perception::raster::write_png(&out.path().join("overlay.png"), &overlay)?;
    out.commit()?;
    println!("{}", serde_json::to_string_pretty(&poses)?);
    Ok(())
}

/// Every `mask_OBJID.png` of the folder whose object the model knows.
fn read_mask_folder(
    dir: &Path,
    estimator: &PoseEstimator,
) -> anyhow::Result<Vec<(u32, Vec<bool>)>> {
    let mut masks = Vec::new();
    for o in &estimator.model().manifest.objects {
        let path = dir.join(format!("mask_{:06}.png", o.id));
        if path.is_file() {
            masks.push((
                o.id,
                raster::read_u8(&path)?
                    .pixels
                    .iter()
                    .map(|&p| p > 0)
                    .collect(),
            ));
        }
    }
    anyhow::ensure!(
        !masks.is_empty(),
        "{}: no mask_OBJID.png of a model object",
        dir.display()
    );
    Ok(masks)
}

/// One object of `poses.json`. Every object, found or not, has `score` (the networks'
/// confidence at the most confident pixel), `depth_fit_score` (metres, lower is better) and
/// `mask_support` (the share of the fitted model's camera-facing surface its mask shows),
/// each `null` where that stage did not run on it (no mask, no depth; the fit off). A found
/// object adds its pose and the per-pixel pose; one not found its `reason`, e.g. the depth
/// fit's refusal of a pose the measured depth contradicts.
pub fn detection_json(d: &Detection) -> serde_json::Value {
    let mut object = json!({
        "obj_id": d.obj_id, "name": d.name, "found": d.result.is_ok(),
        "mask_pixels": d.mask_pixels, "score": d.confidence(),
        "depth_fit_score": d.depth_fit_score(),
        "mask_support": d.estimated().and_then(|f| f.mask_support),
    });
    match &d.result {
        Ok(found) => {
            let pose = PoseRecord::from(&found.pose.pose);
            object["rotation_wxyz"] = json!(pose.rotation_wxyz);
            object["translation"] = json!(pose.translation);
            object["per_pixel"] = json!(PoseRecord::from(&found.per_pixel));
            let u = &found.uncertainty;
            // Row-major 6 × 6, camera frame: translation (m²) then rotation vector (rad²).
            let rows: Vec<Vec<f64>> = (0..6)
                .map(|r| (0..6).map(|c| u.covariance[(r, c)]).collect())
                .collect();
            object["covariance"] = json!(rows);
            // The σ along the least certain direction of each block.
            let worst = |m: nalgebra::Matrix3<f64>| m.symmetric_eigenvalues().max().max(0.0).sqrt();
            object["sigma_translation_m"] = json!(worst(u.translation()));
            object["sigma_rotation_deg"] = json!(worst(u.rotation()).to_degrees());
        }
        Err(reason) => object["reason"] = json!(reason.to_string()),
    }
    object
}

/// The frame with each found object's silhouette outline: model points projected at the
/// estimated pose, dilated by a pixel, and the boundary of that silhouette drawn.
pub fn draw_overlay(
    frame: &RgbdFrame,
    detections: &[Detection],
    estimator: &PoseEstimator,
) -> RgbImage {
    const COLOURS: [[u8; 3]; 6] = [
        [0, 255, 0],
        [255, 0, 255],
        [0, 255, 255],
        [255, 255, 0],
        [255, 128, 0],
        [0, 128, 255],
    ];
    let (w, h) = (frame.width(), frame.height());
    let mut img = RgbImage::from_fn(w, h, |u, v| Rgb(frame.rgb_at(u, v)));
    let manifest = &estimator.model().manifest;
    for (k, d) in detections.iter().enumerate() {
        let (Ok(found), Some(class)) = (&d.result, manifest.class_index(d.obj_id)) else {
            continue;
        };
        let mut silhouette = vec![false; (w * h) as usize];
        for p in &estimator.model().points[class] {
            if let Some((u, v)) = frame
                .intrinsics
                .pixel_of(&(found.pose.pose * Point3::from(p.coords)))
            {
                for (du, dv) in [(0i64, 0i64), (1, 0), (-1, 0), (0, 1), (0, -1)] {
                    let (x, y) = (i64::from(u) + du, i64::from(v) + dv);
                    if (0..i64::from(w)).contains(&x) && (0..i64::from(h)).contains(&y) {
                        silhouette[(y * i64::from(w) + x) as usize] = true;
                    }
                }
            }
        }
        let inside = |x: i64, y: i64| {
            (0..i64::from(w)).contains(&x)
                && (0..i64::from(h)).contains(&y)
                && silhouette[(y * i64::from(w) + x) as usize]
        };
        for y in 0..i64::from(h) {
            for x in 0..i64::from(w) {
                let edge = inside(x, y)
                    && [(1, 0), (-1, 0), (0, 1), (0, -1)]
                        .iter()
                        .any(|(dx, dy)| !inside(x + dx, y + dy));
                if edge {
                    img.put_pixel(x as u32, y as u32, Rgb(COLOURS[k % COLOURS.len()]));
                }
            }
        }
    }
    img
}
