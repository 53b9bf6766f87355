//! `densegrasp bench perception`: latency per frame, by stage.
//! By default the frame is synthetic, 640×480 (five textured patches at 0.7–1.1 m on a table
//! plane); the segmentation network runs on it, and the five objects' masks are given so that
//! every run estimates exactly five objects whatever the network segments. The depth fit (on
//! unless `--no-depth-fit`) runs in full on each of them: the patches are flat, so it refuses
//! them after trying every start, the fit's worst case. With `--data` it times the whole
//! pipeline as `estimate` runs it (the network's masks, the depth regions and proposals, the
//! depth fit) on the frames of a BOP dataset, where a fit that matches early stops early.

use std::path::{Path, PathBuf};
use std::time::Instant;

use densegrasp_core::{CameraIntrinsics, RgbdFrame};
use perception::bop::BopDataset;
use perception::runtime::{PoseEstimator, StageTimings};
use serde_json::json;

use super::estimate::RuntimeArgs;

#[derive(clap::Args, Debug, serde::Serialize)]
pub struct Args {
    /// Also write the figures as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Timed frames (after two warm-up frames); with --data, the first of the split's images
    /// (fewer when it has fewer).
    #[arg(long, default_value_t = 20)]
    pub frames: usize,
    /// Time the whole pipeline on this BOP dataset's frames instead of the synthetic frame.
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// The dataset's split (with --data).
    #[arg(long, default_value = "test", requires = "data")]
    pub split: String,
    #[command(flatten)]
    pub runtime: RuntimeArgs,
}

const WIDTH: usize = 640;
const HEIGHT: usize = 480;
const PATCH: usize = 90;

/// Five patches in a row; each gets its own colour pattern and a depth that varies over it.
fn five_object_frame() -> anyhow::Result<(RgbdFrame, Vec<[usize; 2]>)> {
    let intrinsics = CameraIntrinsics {
        width: WIDTH as u32,
        height: HEIGHT as u32,
        fx: 537.4,
        fy: 537.4,
        cx: 319.5,
        cy: 239.5,
    };
    let corners: Vec<[usize; 2]> = (0..5).map(|k| [40 + k * 115, 150 + (k % 2) * 60]).collect();
    let mut rgb = vec![0u8; 3 * WIDTH * HEIGHT];
    let mut depth = vec![0f32; WIDTH * HEIGHT];
    for v in 0..HEIGHT {
        for u in 0..WIDTH {
            let p = v * WIDTH + u;
            depth[p] = 1.2 - 0.0004 * v as f32;
            let grain = ((u * 7 + v * 13) % 32) as u8;
            rgb[3 * p..3 * p + 3].copy_from_slice(&[150 + grain, 140 + grain, 120 + grain]);
            for (k, [x, y]) in corners.iter().enumerate() {
                if (*x..x + PATCH).contains(&u) && (*y..y + PATCH).contains(&v) {
                    let shade = (((u - x) / 10 + (v - y) / 10) % 2) as u8 * 60;
                    rgb[3 * p..3 * p + 3].copy_from_slice(&[
                        40 * k as u8 + shade,
                        200 - 30 * k as u8,
                        90 + shade,
                    ]);
                    depth[p] = 0.7 + 0.08 * k as f32 + 0.0003 * (u - x) as f32;
                }
            }
        }
    }
    Ok((RgbdFrame::new(intrinsics, rgb, depth)?, corners))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

/// Seconds per stage of one frame: segmentation, estimation, refinement, depth fit, total.
type StageRow = [f64; 5];

/// What was timed: the rows and a line saying what the frames held.
struct Timed {
    rows: Vec<StageRow>,
    described: String,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let mut estimator = args.runtime.load()?;
    let timed = match &args.data {
        Some(data) => time_dataset(&mut estimator, data, &args)?,
        None => time_synthetic(&mut estimator, &args)?,
    };
    let col = |k: usize| median(timed.rows.iter().map(|r| r[k] * 1000.0).collect());
    let ms = [col(0), col(1), col(2), col(3), col(4)];
    let [seg, est, refine, fit, total] = ms;
    println!(
        "perception, {}, {} threads, {} refinement iterations, median of {} frames ({}):",
        timed.described,
        args.runtime.threads,
        estimator.refine_iterations(),
        timed.rows.len(),
        args.runtime.models.display()
    );
    let fit = if args.runtime.depth_fit {
        format!(", depth fit {fit:.1} ms")
    } else {
        String::new()
    };
    println!("  segmentation {seg:.1} ms, pose estimation {est:.1} ms, refinement {refine:.1} ms{fit}, total {total:.1} ms per frame");
    if let Some(path) = &args.json {
        write_json(path, &args, &timed.described, ms)?;
    }
    Ok(())
}

fn stage_row(timings: &StageTimings, segmentation_s: f64, total_s: f64) -> StageRow {
    [
        segmentation_s,
        timings.estimation_s,
        timings.refinement_s,
        timings.depth_fit_s,
        total_s,
    ]
}

/// The synthetic frame, `args.frames` times after two warm-up runs.
fn time_synthetic(estimator: &mut PoseEstimator, args: &Args) -> anyhow::Result<Timed> {
    let (frame, corners) = five_object_frame()?;
    let ids: Vec<u32> = estimator
        .model()
        .manifest
        .objects
        .iter()
        .map(|o| o.id)
        .collect();
    let masks: Vec<(u32, Vec<bool>)> = corners
        .iter()
        .enumerate()
        .map(|(k, [x, y])| {
            let mask = (0..WIDTH * HEIGHT)
                .map(|p| {
                    (*x..x + PATCH).contains(&(p % WIDTH)) && (*y..y + PATCH).contains(&(p / WIDTH))
                })
                .collect();
            (ids[k % ids.len()], mask)
        })
        .collect();
    let mut rows = Vec::new();
    let mut refused = 0;
    for i in 0..args.frames + 2 {
        let start = Instant::now();
        estimator.segment(&frame)?;
        let segmentation = start.elapsed().as_secs_f64();
        let estimate = estimator.estimate_with_masks(&frame, &masks)?;
        let total = start.elapsed().as_secs_f64();
        // Estimated: found, or refused by the depth fit after it ran.
        let estimated = estimate
            .detections
            .iter()
            .filter(|d| d.estimated().is_some())
            .count();
        anyhow::ensure!(
            estimated == masks.len(),
            "only {estimated} of {} objects estimated",
            masks.len()
        );
        if i >= 2 {
            refused = estimate
                .detections
                .iter()
                .filter(|d| d.rejected.is_some())
                .count();
            rows.push(stage_row(&estimate.timings, segmentation, total));
        }
    }
    let described = if args.runtime.depth_fit {
        format!(
            "640x480 synthetic frame, 5 objects ({refused} of {} refused by the depth fit)",
            masks.len()
        )
    } else {
        "640x480 synthetic frame, 5 objects".to_owned()
    };
    Ok(Timed { rows, described })
}

/// The first `args.frames` images of the dataset's split, the first two run once more
/// beforehand as warm-up.
fn time_dataset(estimator: &mut PoseEstimator, data: &Path, args: &Args) -> anyhow::Result<Timed> {
    let dataset = BopDataset::open(data)?;
    let mut frames = Vec::new();
    'scenes: for &scene_id in dataset.scene_ids(&args.split)? {
        let scene = dataset.scene(&args.split, scene_id)?;
        for im_id in scene.image_ids() {
            if frames.len() == args.frames {
                break 'scenes;
            }
            let shown = scene.gt.get(&im_id).map_or(0, |g| {
                g.iter()
                    .filter(|g| estimator.model().manifest.class_index(g.obj_id).is_some())
                    .count()
            });
            frames.push((scene.load_frame(im_id)?, shown));
        }
    }
    anyhow::ensure!(
        !frames.is_empty(),
        "{}: the split `{}` has no image",
        data.display(),
        args.split
    );
    for (frame, _) in frames.iter().take(2) {
        estimator.estimate(frame)?;
    }
    let (mut rows, mut found, mut shown) = (Vec::new(), 0, 0);
    for (frame, instances) in &frames {
        let estimate = estimator.estimate(frame)?;
        let t = &estimate.timings;
        rows.push(stage_row(t, t.segmentation_s, t.total_s));
        found += estimate
            .detections
            .iter()
            .filter(|d| d.result.is_ok())
            .count();
        shown += instances;
    }
    let n = frames.len() as f64;
    let [w, h] = [frames[0].0.intrinsics.width, frames[0].0.intrinsics.height];
    let described = format!(
        "{w}x{h} frames of {} ({}), {:.1} of the model's objects annotated and {:.1} found per frame",
        data.display(),
        args.split,
        shown as f64 / n,
        found as f64 / n
    );
    Ok(Timed { rows, described })
}

fn write_json(path: &Path, args: &Args, frames: &str, ms: [f64; 5]) -> anyhow::Result<()> {
    let report = json!({
        "frames_timed": frames,
        "threads": args.runtime.threads, "frames": args.frames, "models": args.runtime.models,
        "median_ms": {"segmentation": ms[0], "estimation": ms[1], "refinement": ms[2],
                      "depth_fit": ms[3], "total": ms[4]},
        "config": args,
    });
    super::write_json(path, &report)?;
    Ok(())
}
