//! `densegrasp bench perception`: latency per 640×480 frame with five objects, by stage.
//! The frame is synthetic (five textured patches at 0.7–1.1 m on a table plane); the
//! segmentation network runs on it, and the five objects' masks are given so that every run
//! estimates exactly five objects whatever the network segments. The depth fit (on unless
//! `--no-depth-fit`) runs in full on each of them; the patches are flat, so it may refuse
//! some, which costs the same time and is counted.

use std::path::{Path, PathBuf};
use std::time::Instant;

use densegrasp_core::{CameraIntrinsics, RgbdFrame};
use serde_json::json;

use super::estimate::RuntimeArgs;

#[derive(clap::Args, Debug, serde::Serialize)]
pub struct Args {
    /// Also write the figures as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Timed frames (after two warm-up frames).
    #[arg(long, default_value_t = 20)]
    pub frames: usize,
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

pub fn run(args: Args) -> anyhow::Result<()> {
    let mut estimator = args.runtime.load()?;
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
            rows.push([
                segmentation,
                estimate.timings.estimation_s,
                estimate.timings.refinement_s,
                estimate.timings.depth_fit_s,
                total,
            ]);
        }
    }
    let col = |k: usize| median(rows.iter().map(|r| r[k] * 1000.0).collect());
    let (seg, est, refine, fit, total) = (col(0), col(1), col(2), col(3), col(4));
    println!(
        "perception, 640x480 frame, 5 objects, {} threads, {} refinement iterations, median of {} frames ({}):",
        args.runtime.threads,
        estimator.refine_iterations(),
        args.frames,
        args.runtime.models.display()
    );
    let fit = if args.runtime.depth_fit {
        format!(
            ", depth fit {fit:.1} ms ({refused} of {} refused)",
            masks.len()
        )
    } else {
        String::new()
    };
    println!("  segmentation {seg:.1} ms, pose estimation {est:.1} ms, refinement {refine:.1} ms{fit}, total {total:.1} ms per frame");
    if let Some(path) = &args.json {
        write_json(path, &args, [seg, est, refine, col(3), total])?;
    }
    Ok(())
}

fn write_json(path: &Path, args: &Args, ms: [f64; 5]) -> anyhow::Result<()> {
    let report = json!({
        "frame": {"width": WIDTH, "height": HEIGHT, "objects": 5},
        "threads": args.runtime.threads, "frames": args.frames, "models": args.runtime.models,
        "median_ms": {"segmentation": ms[0], "estimation": ms[1], "refinement": ms[2],
                      "depth_fit": ms[3], "total": ms[4]},
        "config": args,
    });
    super::write_json(path, &report)?;
    Ok(())
}
