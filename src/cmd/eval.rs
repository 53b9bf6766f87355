//! `densegrasp eval`: the paper's evaluation on a BOP dataset — Table 1 (ADD-S AUC and
//! < 2 cm per object, per-pixel and iterative, and after the depth fit unless
//! `--no-depth-fit`) and Table 3 (seconds per frame per stage).
//! The per-pixel and iterative columns score the networks' poses of every object they ran on,
//! also those the depth fit then refuses; the fit column is the pipeline's output, in which a
//! refused object is missed (as in the results CSV).
//! With `--score CSV` it scores given poses (a BOP results file) instead of running the model.
//! Both score BOP's targets: the instances at least 10 % visible (`--min-visib-fract`).

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use anyhow::Context;
use densegrasp_core::{check_output_file, write_atomic, ObjectPose, RgbdFrame};
use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::Point3;
use perception::bop::{BopDataset, BopScene, GtInstance, MIN_VISIB_FRACT};
use perception::metrics::write_occlusion_chart;
use perception::metrics::{
    invisible_surface_percentage, EvalObject, EvaluationSummary, ModelPoints, PoseEvaluator,
};
use perception::metrics::{parse_bop_results, write_bop_results, BopResult};
use perception::runtime::{Detection, FrameEstimate, Manifest, StageTimings};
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
    /// Also write the final poses as a BOP results CSV (after the depth fit unless
    /// --no-depth-fit; objects it refuses are left out).
    #[arg(long)]
    pub results: Option<PathBuf>,
    /// Score the poses of this BOP results CSV instead of running the model (whose folder
    /// still gives the objects and their model points): each instance takes the
    /// highest-scoring unused estimate of its object in its image, as the trainer's
    /// `eval --results` does; an instance without one is missed.
    #[arg(long, conflicts_with_all = ["results", "masks"])]
    pub score: Option<PathBuf>,
    /// Also draw ADD-S < 2 cm per occlusion bin as a PNG bar chart: per-pixel, iterative and
    /// (unless --no-depth-fit) the depth fit, with labelled axes and a legend.
    #[arg(long)]
    pub chart: Option<PathBuf>,
    /// Width of the occlusion bins, percent of invisible surface.
    #[arg(long, default_value_t = 10.0)]
    pub occlusion_bin: f64,
    /// Evaluate at most this many images (0 = all).
    #[arg(long, default_value_t = 0)]
    pub max_images: usize,
    /// Score only the instances at least this visible (`visib_fract` of scene_gt_info.json,
    /// BOP's `visib_gt_min`); 0 scores every annotated instance.
    #[arg(long, default_value_t = MIN_VISIB_FRACT, value_parser = parse_fraction)]
    pub min_visib_fract: f64,
    #[command(flatten)]
    pub runtime: RuntimeArgs,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    for (flag, path) in [
        ("--json", &args.json),
        ("--results", &args.results),
        ("--chart", &args.chart),
    ] {
        if let Some(path) = path {
            check_output_file(flag, path)?;
        }
    }
    if let Some(csv) = &args.score {
        return score_results(&args, csv);
    }
    let dataset = BopDataset::open(&args.data)?;
    let mut estimator = args.runtime.load()?;
    let objects = eval_objects(&estimator.model().manifest, &estimator.model().points)?;
    let mut scores = NetworkScores::new(objects, args.occlusion_bin, args.runtime.depth_fit)?;
    let images = image_list(&dataset, &args)?;
    let bar = progress_bar(images.len());
    let mut timing_sum = StageTimings::default();
    let mut results = Vec::new();
    let mut scenes = SceneCache::default();
    let mut left_out = LeftOut::default();
    let mut rejected = 0;
    // Objects reported found that the image does not show at all (no annotated instance), or
    // found off the object (ADD-S ≥ MISPLACED_ADDS).
    let mut false_detections = 0;
    for &(scene_id, im_id) in &images {
        let scene = scenes.get(&dataset, &args.split, scene_id)?;
        let frame = scene.load_frame(im_id)?;
        let manifest = &estimator.model().manifest;
        let image = image_targets(scene, im_id, args.min_visib_fract, |id| {
            manifest.class_index(id).is_some()
        })?;
        left_out.add(&image);
        let gt = image.targets;
        let estimate = match args.masks {
            MaskSource::Gt => {
                estimator.estimate_with_masks(&frame, &gt_masks(scene, im_id, &gt)?)?
            }
            MaskSource::Net => estimator.estimate(&frame)?,
        };
        add_timings(&mut timing_sum, &estimate.timings);
        rejected += estimate
            .detections
            .iter()
            .filter(|d| d.rejected.is_some())
            .count();
        let shown = |id: u32| {
            scene
                .gt
                .get(&im_id)
                .is_some_and(|g| g.iter().any(|g| g.obj_id == id))
        };
        false_detections += estimate
            .detections
            .iter()
            .filter(|d| d.result.is_ok() && !shown(d.obj_id))
            .count();
        let (found_poses, misplaced) = scores.process(&gt, &estimate, &frame)?;
        false_detections += misplaced;
        for (obj_id, found) in found_poses {
            results.push(BopResult {
                scene_id,
                im_id,
                obj_id,
                score: found.score,
                pose: found.pose,
                time_s: estimate.timings.total_s,
            });
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let timing = mean_timings(&timing_sum, images.len());
    let (pp, it) = (scores.per_pixel.evaluate(), scores.iterative.evaluate());
    let fit = scores.fitted.map(|f| f.evaluate());
    let mut columns = vec![("pp", &pp), ("iter", &it)];
    columns.extend(fit.as_ref().map(|f| ("fit", f)));
    print_accuracy(
        &args,
        &format!("{:?} masks", args.masks),
        images.len(),
        &left_out,
        &columns,
    );
    if args.runtime.depth_fit {
        println!(
            "Refused after the depth fit: {rejected} estimated objects (above reject_above, or \
             with the regions: too little of the model shown, through a surface, or another \
             object's region; `estimate` gives each reason)."
        );
    }
    println!(
        "False detections (found, not in the image or ADD-S >= 5 cm): {false_detections} in {} images, {:.2} per image.",
        images.len(),
        false_detections as f64 / images.len().max(1) as f64
    );
    print_timing(&timing);
    let mut report = json!({
        "data": args.data, "split": args.split, "masks": args.masks, "images": images.len(),
        "min_visib_fract": args.min_visib_fract, "excluded": left_out.below_visib_fract,
        "unknown_objects": left_out.unknown_objects,
        "per_pixel": pp, "iterative": it, "timing_s": timing,
        "false_detections": false_detections,
    });
    if let Some(f) = &fit {
        report["depth_fit"] = json!(f);
        report["depth_fit_rejected"] = json!(rejected);
    }
    write_report(&args, report)?;
    if let Some(path) = &args.results {
        write_bop_results(path, &results)?;
    }
    if let Some(path) = &args.chart {
        let mut series = vec![
            ("per-pixel", &pp.occlusion_bins[..]),
            ("iterative", &it.occlusion_bins[..]),
        ];
        series.extend(fit.as_ref().map(|f| ("depth fit", &f.occlusion_bins[..])));
        write_occlusion_chart(path, &series)?;
    }
    Ok(())
}

/// The ground-truth visible mask of the first instance of each object id among the targets
/// (the pipeline estimates one instance per id).
fn gt_masks(
    scene: &BopScene,
    im_id: u32,
    targets: &[(usize, &GtInstance)],
) -> anyhow::Result<Vec<(u32, Vec<bool>)>> {
    let masks = scene.load_masks(im_id)?;
    let mut given: Vec<(u32, Vec<bool>)> = Vec::new();
    for (k, g) in targets {
        if let (false, Some(m)) = (given.iter().any(|(id, _)| *id == g.obj_id), masks.get(*k)) {
            given.push((g.obj_id, m.visible.clone()));
        }
    }
    Ok(given)
}

/// A found pose this far from the truth (ADD-S, metres) is off the object: a false detection
/// as much as one of an object the image does not show.
const MISPLACED_ADDS: f64 = 0.05;

/// The three columns of the paper's table for the networks: the per-pixel pose, the refined
/// one, and (unless `--no-depth-fit`) the fitted one.
struct NetworkScores {
    per_pixel: PoseEvaluator,
    iterative: PoseEvaluator,
    fitted: Option<PoseEvaluator>,
}

impl NetworkScores {
    fn new(objects: Vec<EvalObject>, occlusion_bin: f64, depth_fit: bool) -> anyhow::Result<Self> {
        Ok(Self {
            per_pixel: PoseEvaluator::new(objects.clone(), occlusion_bin)?,
            iterative: PoseEvaluator::new(objects.clone(), occlusion_bin)?,
            fitted: depth_fit
                .then(|| PoseEvaluator::new(objects, occlusion_bin))
                .transpose()?,
        })
    }

    /// Scores one frame's estimate against its targets; returns the final pose of each target
    /// found. One estimate per object id and frame: a second instance of an object is missed.
    /// The networks' columns take the poses of objects the depth fit refused too: they score
    /// the networks; the fit column and the returned poses only what the pipeline found.
    fn process(
        &mut self,
        targets: &[(usize, &GtInstance)],
        estimate: &FrameEstimate,
        frame: &RgbdFrame,
    ) -> anyhow::Result<(Vec<(u32, ObjectPose)>, usize)> {
        let mut used = Vec::new();
        let mut found_poses = Vec::new();
        let mut misplaced = 0;
        for (_, g) in targets {
            let detection = estimate
                .detections
                .iter()
                .find(|d| d.obj_id == g.obj_id && !used.contains(&g.obj_id));
            let found = detection.and_then(|d: &Detection| d.result.as_ref().ok());
            let estimated = detection.and_then(Detection::estimated);
            used.push(g.obj_id);
            let points = self
                .per_pixel
                .object(g.obj_id)
                .map(|o| o.points.points().to_vec())
                .unwrap_or_default();
            let occlusion =
                invisible_surface_percentage(&points, &g.pose, &frame.intrinsics, &frame.depth);
            let per_pixel = estimated.map(|f| &f.per_pixel);
            self.per_pixel
                .process(g.obj_id, &g.pose, per_pixel, occlusion)?;
            let network = estimated.map(|f| f.network_pose());
            self.iterative
                .process(g.obj_id, &g.pose, network.as_ref(), occlusion)?;
            if let Some(fitted) = &mut self.fitted {
                fitted.process(g.obj_id, &g.pose, found.map(|f| &f.pose.pose), occlusion)?;
            }
            if let (Some(f), Some(o)) = (found, self.per_pixel.object(g.obj_id)) {
                misplaced += usize::from(o.points.adds(&f.pose.pose, &g.pose) >= MISPLACED_ADDS);
            }
            found_poses.extend(found.map(|f| (g.obj_id, f.pose)));
        }
        Ok((found_poses, misplaced))
    }
}

/// Seconds per stage and frame over `images` frames.
fn mean_timings(sum: &StageTimings, images: usize) -> StageTimings {
    let n = images.max(1) as f64;
    StageTimings {
        segmentation_s: sum.segmentation_s / n,
        estimation_s: sum.estimation_s / n,
        refinement_s: sum.refinement_s / n,
        depth_fit_s: sum.depth_fit_s / n,
        total_s: sum.total_s / n,
    }
}

fn add_timings(sum: &mut StageTimings, t: &StageTimings) {
    sum.segmentation_s += t.segmentation_s;
    sum.estimation_s += t.estimation_s;
    sum.refinement_s += t.refinement_s;
    sum.depth_fit_s += t.depth_fit_s;
    sum.total_s += t.total_s;
}

/// Scores the poses of a results CSV (`--score`) against the dataset's ground truth.
fn score_results(args: &Args, csv: &Path) -> anyhow::Result<()> {
    let dataset = BopDataset::open(&args.data)?;
    let models = &args.runtime.models;
    let manifest = Manifest::load(&models.join("manifest.yaml"))?;
    let points = manifest.load_points(models)?;
    let mut evaluator = PoseEvaluator::new(eval_objects(&manifest, &points)?, args.occlusion_bin)?;
    let text =
        std::fs::read_to_string(csv).with_context(|| format!("reading {}", csv.display()))?;
    let mut estimates: HashMap<(u32, u32, u32), Vec<BopResult>> = HashMap::new();
    for row in parse_bop_results(csv, &text)? {
        estimates
            .entry((row.scene_id, row.im_id, row.obj_id))
            .or_default()
            .push(row);
    }
    // Best first; the sort is stable, so equal scores keep the file's order.
    for rows in estimates.values_mut() {
        rows.sort_by(|a, b| b.score.total_cmp(&a.score));
    }
    let images = image_list(&dataset, args)?;
    let bar = progress_bar(images.len());
    let mut scenes = SceneCache::default();
    let mut left_out = LeftOut::default();
    for &(scene_id, im_id) in &images {
        let scene = scenes.get(&dataset, &args.split, scene_id)?;
        let frame = scene.load_frame(im_id)?;
        let mut used: HashMap<u32, usize> = HashMap::new();
        let image = image_targets(scene, im_id, args.min_visib_fract, |id| {
            evaluator.object(id).is_some()
        })?;
        left_out.add(&image);
        for (_, g) in image.targets {
            let Some(object) = evaluator.object(g.obj_id) else {
                continue;
            };
            let rank = used.entry(g.obj_id).or_default();
            let estimate = estimates
                .get(&(scene_id, im_id, g.obj_id))
                .and_then(|rows| rows.get(*rank))
                .map(|r| r.pose);
            *rank += 1;
            let occlusion = invisible_surface_percentage(
                object.points.points(),
                &g.pose,
                &frame.intrinsics,
                &frame.depth,
            );
            evaluator.process(g.obj_id, &g.pose, estimate.as_ref(), occlusion)?;
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let summary = evaluator.evaluate();
    let source = format!("poses of {}", csv.display());
    print_accuracy(args, &source, images.len(), &left_out, &[("est", &summary)]);
    write_report(
        args,
        json!({
            "data": args.data, "split": args.split, "images": images.len(),
            "min_visib_fract": args.min_visib_fract, "excluded": left_out.below_visib_fract,
            "unknown_objects": left_out.unknown_objects,
            "results": csv, "estimates": summary,
        }),
    )
}

/// The image's targets (`Scene::targets`) among the objects `known` and how many instances of
/// those objects the visibility floor left out.
/// One image's evaluation targets and the annotated instances left out of them.
struct ImageTargets<'a> {
    targets: Vec<(usize, &'a GtInstance)>,
    /// Instances of known objects below the visibility floor.
    below_visib: usize,
    /// Object ids of instances the models do not cover (never scored, always reported).
    unknown: Vec<u32>,
}

fn image_targets(
    scene: &BopScene,
    im_id: u32,
    min_visib_fract: f64,
    known: impl Fn(u32) -> bool,
) -> anyhow::Result<ImageTargets<'_>> {
    let annotated = scene.gt.get(&im_id).map_or(&[][..], Vec::as_slice);
    let unknown: Vec<u32> = annotated
        .iter()
        .map(|g| g.obj_id)
        .filter(|&id| !known(id))
        .collect();
    let targets: Vec<_> = scene
        .targets(im_id, min_visib_fract)?
        .into_iter()
        .filter(|(_, g)| known(g.obj_id))
        .collect();
    let below_visib = annotated.len() - unknown.len() - targets.len();
    Ok(ImageTargets {
        targets,
        below_visib,
        unknown,
    })
}

/// The instances left out of the scores: how many fell below the visibility floor, and how
/// many of each object the models do not know.
#[derive(Default)]
struct LeftOut {
    below_visib_fract: usize,
    unknown_objects: BTreeMap<u32, usize>,
}

impl LeftOut {
    fn add(&mut self, image: &ImageTargets) {
        self.below_visib_fract += image.below_visib;
        for &id in &image.unknown {
            *self.unknown_objects.entry(id).or_default() += 1;
        }
    }

    fn describe(&self, min_visib_fract: f64) -> String {
        let mut text = format!(
            "{} below visib_fract {min_visib_fract} not scored",
            self.below_visib_fract
        );
        if !self.unknown_objects.is_empty() {
            let list: Vec<String> = self
                .unknown_objects
                .iter()
                .map(|(id, n)| format!("obj_id {id}: {n}"))
                .collect();
            text += &format!("; not in the models, not scored: {}", list.join(", "));
        }
        text
    }
}

fn parse_fraction(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if (0.0..=1.0).contains(&v) => Ok(v),
        _ => Err(format!("{text:?} is not a fraction in [0, 1]")),
    }
}

/// The images of the split, in scene order, cut to `--max-images`.
fn image_list(dataset: &BopDataset, args: &Args) -> anyhow::Result<Vec<(u32, u32)>> {
    let mut images = Vec::new();
    for &scene_id in dataset.scene_ids(&args.split)? {
        let scene = dataset.scene(&args.split, scene_id)?;
        images.extend(scene.image_ids().map(|im| (scene_id, im)));
    }
    if args.max_images > 0 {
        images.truncate(args.max_images);
    }
    Ok(images)
}

fn progress_bar(images: usize) -> ProgressBar {
    ProgressBar::new(images as u64).with_style(
        ProgressStyle::with_template("eval {bar:40} {pos}/{len} images, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    )
}

/// The scene of the current image, loaded once per run of images of the same scene.
#[derive(Default)]
struct SceneCache {
    current: Option<(u32, BopScene)>,
}

impl SceneCache {
    fn get(
        &mut self,
        dataset: &BopDataset,
        split: &str,
        scene_id: u32,
    ) -> anyhow::Result<&BopScene> {
        let scene = match self.current.take() {
            Some((id, scene)) if id == scene_id => scene,
            _ => dataset.scene(split, scene_id)?,
        };
        Ok(&self.current.insert((scene_id, scene)).1)
    }
}

/// The JSON report (`--json`) and the arguments used beside it (FILE.config.json).
fn write_report(args: &Args, report: serde_json::Value) -> anyhow::Result<()> {
    let Some(path) = &args.json else {
        return Ok(());
    };
    write_atomic(path, serde_json::to_string_pretty(&report)?.as_bytes())?;
    let config_path = PathBuf::from(format!("{}.config.json", path.display()));
    write_atomic(&config_path, serde_json::to_string_pretty(args)?.as_bytes())?;
    Ok(())
}

/// The manifest's objects with their model points, as the evaluator needs them.
fn eval_objects(
    manifest: &Manifest,
    points: &[Vec<Point3<f64>>],
) -> anyhow::Result<Vec<EvalObject>> {
    manifest
        .objects
        .iter()
        .zip(points)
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

/// Table 1: ADD-S AUC and share below 2 cm per object, one column pair per pose source.
fn print_accuracy(
    args: &Args,
    source: &str,
    images: usize,
    left_out: &LeftOut,
    columns: &[(&str, &EvaluationSummary)],
) {
    let Some((_, first)) = columns.first() else {
        return;
    };
    println!(
        "Table 1: ADD-S on {} / {} ({source}), {images} images, {} instances \
         ({})",
        args.data.display(),
        args.split,
        first.all.count,
        left_out.describe(args.min_visib_fract)
    );
    let mut header = format!("{:<28} {:>6}", "object", "count");
    for (label, _) in columns {
        header += &format!(
            " | {:>9} {:>7}",
            format!("{label} AUC"),
            format!("{label} <2cm")
        );
    }
    println!("{header}");
    let names = first.objects.keys().map(String::as_str).chain(["ALL"]);
    for name in names {
        let of = |s: &'_ EvaluationSummary| -> Option<perception::metrics::MetricSummary> {
            if name == "ALL" {
                Some(s.all.clone())
            } else {
                s.objects.get(name).cloned()
            }
        };
        let Some(count) = of(first).map(|m| m.count) else {
            continue;
        };
        let mut line = format!("{name:<28} {count:>6}");
        for (_, summary) in columns {
            match of(summary) {
                Some(m) => line += &format!(" | {:>9.1} {:>7.1}", m.adds_auc, m.adds_lt_2cm),
                None => line += &format!(" | {:>9} {:>7}", "-", "-"),
            }
        }
        println!("{line}");
    }
    let add_s: Vec<String> = columns
        .iter()
        .map(|(label, s)| {
            format!(
                "{label} {:.1} / {:.1}",
                s.all.add_s_auc, s.all.add_s_lt_0_1d
            )
        })
        .collect();
    println!("ADD(-S) AUC / share below 0.1 d: {}", add_s.join("; "));
}

/// Table 3: seconds per frame per stage.
fn print_timing(t: &StageTimings) {
    println!();
    println!("Table 3: seconds per frame");
    println!(
        "{:>13} {:>16} {:>11} {:>10} {:>9}",
        "segmentation", "pose estimation", "refinement", "depth fit", "total"
    );
    println!(
        "{:>13.4} {:>16.4} {:>11.4} {:>10.4} {:>9.4}",
        t.segmentation_s, t.estimation_s, t.refinement_s, t.depth_fit_s, t.total_s
    );
}
