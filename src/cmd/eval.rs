//! `densegrasp eval`: the paper's evaluation on a BOP dataset — Table 1 (ADD-S AUC and
//! < 2 cm per object, per-pixel and iterative) and Table 3 (seconds per frame per stage).

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use perception::atomic::write_atomic;
use perception::bop::BopDataset;
use perception::metrics::bop_results::{write_bop_results, BopResult};
use perception::metrics::chart::write_occlusion_chart;
use perception::metrics::{
    invisible_surface_percentage, EvalObject, EvaluationSummary, ModelPoints, PoseEvaluator,
};
use perception::runtime::{Detection, PoseEstimator, StageTimings};
use serde_json::json;

use super::estimate::RuntimeArgs;

#[derive(Clone, Copy, Debug, PartialEq, clap::ValueEnum, serde::Serialize)]
pub enum MaskSource {
    /// Ground-truth visible masks (mask_visib/), as the paper's main table.
    Gt,
    /// The model's segmentation network.
    Net,
}

#[derive(clap::Args, Debug, serde::Serialize)]
pub struct Args {
    /// BOP dataset folder.
    #[arg(long)]
    pub data: PathBuf,
    #[arg(long, default_value = "test")]
    pub split: String,
    #[arg(long, value_enum, default_value_t = MaskSource::Gt)]
    pub masks: MaskSource,
    /// Also write the figures as JSON (and the config used beside it, FILE.config.json).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Also write the iterative poses as a BOP results CSV.
    #[arg(long)]
    pub results: Option<PathBuf>,
    /// Also draw accuracy per occlusion bin (per-pixel blue, iterative orange) as PNG.
    #[arg(long)]
    pub chart: Option<PathBuf>,
    /// Width of the occlusion bins, percent of invisible surface.
    #[arg(long, default_value_t = 10.0)]
    pub occlusion_bin: f64,
    /// Evaluate at most this many images (0 = all).
    #[arg(long, default_value_t = 0)]
    pub max_images: usize,
    #[command(flatten)]
    pub runtime: RuntimeArgs,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let dataset = BopDataset::open(&args.data)?;
    let mut estimator = args.runtime.load()?;
    let objects = eval_objects(&estimator)?;
    let mut per_pixel = PoseEvaluator::new(objects.clone(), args.occlusion_bin)?;
    let mut iterative = PoseEvaluator::new(objects, args.occlusion_bin)?;
    let scenes = dataset.scene_ids(&args.split)?.to_vec();
    let mut images = Vec::new();
    for &scene_id in &scenes {
        let scene = dataset.scene(&args.split, scene_id)?;
        images.extend(scene.image_ids().map(|im| (scene_id, im)));
    }
    if args.max_images > 0 {
        images.truncate(args.max_images);
    }
    let bar = ProgressBar::new(images.len() as u64).with_style(
        ProgressStyle::with_template("eval {bar:40} {pos}/{len} images, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut timing_sum = StageTimings::default();
    let mut results = Vec::new();
    let mut current_scene = None;
    for &(scene_id, im_id) in &images {
        if current_scene.as_ref().is_none_or(|(id, _)| *id != scene_id) {
            current_scene = Some((scene_id, dataset.scene(&args.split, scene_id)?));
        }
        let Some((_, scene)) = &current_scene else {
            continue;
        };
        let frame = scene.load_frame(im_id)?;
        let gt: Vec<_> = scene
            .gt
            .get(&im_id)
            .map(|v| {
                v.iter()
                    .enumerate()
                    .filter(|(_, g)| estimator.model().manifest.class_index(g.obj_id).is_some())
                    .collect()
            })
            .unwrap_or_default();
        let estimate = match args.masks {
            MaskSource::Gt => {
                let masks = scene.load_masks(im_id)?;
                // The first instance of each object id (the pipeline estimates one per id).
                let mut given: Vec<(u32, Vec<bool>)> = Vec::new();
                for (k, g) in &gt {
                    if let (false, Some(m)) =
                        (given.iter().any(|(id, _)| *id == g.obj_id), masks.get(*k))
                    {
                        given.push((g.obj_id, m.visible.clone()));
                    }
                }
                estimator.estimate_with_masks(&frame, &given)?
            }
            MaskSource::Net => estimator.estimate(&frame)?,
        };
        add_timings(&mut timing_sum, &estimate.timings);
        // One estimate per object id and frame: a second instance of the same object is missed.
        let mut used = Vec::new();
        for (_, g) in &gt {
            let found = estimate
                .detections
                .iter()
                .find(|d| d.obj_id == g.obj_id && !used.contains(&g.obj_id))
                .and_then(|d: &Detection| d.result.as_ref().ok());
            used.push(g.obj_id);
            let points = per_pixel
                .object(g.obj_id)
                .map(|o| o.points.points().to_vec())
                .unwrap_or_default();
            let occlusion =
                invisible_surface_percentage(&points, &g.pose, &frame.intrinsics, &frame.depth);
            per_pixel.process(g.obj_id, &g.pose, found.map(|f| &f.per_pixel), occlusion)?;
            iterative.process(g.obj_id, &g.pose, found.map(|f| &f.pose.pose), occlusion)?;
            if let Some(f) = found {
                results.push(BopResult {
                    scene_id,
                    im_id,
                    obj_id: g.obj_id,
                    score: f.pose.score,
                    pose: f.pose.pose,
                    time_s: estimate.timings.total,
                });
            }
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let n = images.len().max(1) as f64;
    let timing = StageTimings {
        segmentation: timing_sum.segmentation / n,
        estimation: timing_sum.estimation / n,
        refinement: timing_sum.refinement / n,
        total: timing_sum.total / n,
    };
    let (pp, it) = (per_pixel.evaluate(), iterative.evaluate());
    print_tables(&args, images.len(), &pp, &it, &timing);
    if let Some(path) = &args.json {
        let report = json!({
            "data": args.data, "split": args.split, "masks": args.masks, "images": images.len(),
            "per_pixel": pp, "iterative": it, "timing_s": timing,
        });
        write_atomic(path, serde_json::to_string_pretty(&report)?.as_bytes())?;
        let config_path = PathBuf::from(format!("{}.config.json", path.display()));
        write_atomic(
            &config_path,
            serde_json::to_string_pretty(&args)?.as_bytes(),
        )?;
    }
    if let Some(path) = &args.results {
        write_bop_results(path, &results)?;
    }
    if let Some(path) = &args.chart {
        write_occlusion_chart(path, &[&pp.occlusion_bins, &it.occlusion_bins])?;
    }
    Ok(())
}

fn add_timings(sum: &mut StageTimings, t: &StageTimings) {
    sum.segmentation += t.segmentation;
    sum.estimation += t.estimation;
    sum.refinement += t.refinement;
    sum.total += t.total;
}

/// The manifest's objects with their model points, as the evaluator needs them.
fn eval_objects(estimator: &PoseEstimator) -> anyhow::Result<Vec<EvalObject>> {
    let model = estimator.model();
    model
        .manifest
        .objects
        .iter()
        .zip(&model.points)
        .map(|(o, points)| {
            Ok(EvalObject {
                obj_id: o.id,
                name: o.name.clone(),
                points: ModelPoints::new(&o.name, points.clone())
                    .with_context(|| format!("model points of {}", o.name))?,
                diameter: o.diameter,
                symmetric: o.symmetric,
            })
        })
        .collect()
}

fn print_tables(
    args: &Args,
    images: usize,
    pp: &EvaluationSummary,
    it: &EvaluationSummary,
    t: &StageTimings,
) {
    println!(
        "Table 1: ADD-S on {} / {} ({:?} masks), {} images, {} instances",
        args.data.display(),
        args.split,
        args.masks,
        images,
        pp.all.count
    );
    println!(
        "{:<28} {:>6} | {:>9} {:>7} | {:>9} {:>7}",
        "object", "count", "pp AUC", "pp <2cm", "iter AUC", "it <2cm"
    );
    let mut rows: BTreeMap<
        &str,
        (
            &perception::metrics::MetricSummary,
            &perception::metrics::MetricSummary,
        ),
    > = BTreeMap::new();
    for (name, p) in &pp.objects {
        if let Some(i) = it.objects.get(name) {
            rows.insert(name, (p, i));
        }
    }
    for (name, (p, i)) in rows.into_iter().chain([("ALL", (&pp.all, &it.all))]) {
        println!(
            "{:<28} {:>6} | {:>9.1} {:>7.1} | {:>9.1} {:>7.1}",
            name, p.count, p.adds_auc, p.adds_lt_2cm, i.adds_auc, i.adds_lt_2cm
        );
    }
    println!(
        "ADD(-S) AUC: per-pixel {:.1}, iterative {:.1}; ADD(-S) < 0.1 d: {:.1} / {:.1}",
        pp.all.add_s_auc, it.all.add_s_auc, pp.all.add_s_lt_0_1d, it.all.add_s_lt_0_1d
    );
    println!();
    println!("Table 3: seconds per frame");
    println!(
        "{:>13} {:>16} {:>11} {:>9}",
        "segmentation", "pose estimation", "refinement", "total"
    );
    println!(
        "{:>13.4} {:>16.4} {:>11.4} {:>9.4}",
        t.segmentation, t.estimation, t.refinement, t.total
    );
}
