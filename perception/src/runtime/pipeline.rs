//! The DenseFusion pipeline on one RGB-D frame: segmentation → per-class masks → crops and
//! points → one batched estimator call → the most confident per-pixel pose → K refiner
//! iterations, each batched over the frame's objects → optionally a fit to the observed depth.

use std::path::Path;
use std::time::Instant;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rayon::prelude::*;

use crate::metrics::ModelPoints;
use crate::runtime::depth_fit::{fit_to_depth, DepthFit, FitModel};
use crate::runtime::masks::largest_component;
use crate::runtime::model::{DenseFusionModel, RuntimeConfig};
use crate::runtime::preprocess::{
    argmax_labels, prepare_object, segmentation_input, upsample_labels, ObjectInput,
};
use densegrasp_core::config::Validate;
use densegrasp_core::RgbdFrame;
use densegrasp_core::{quaternion_from_wxyz, ObjectPose};
use densegrasp_core::{DataError, Result};

/// Seconds spent per stage of one frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct StageTimings {
    pub segmentation: f64,
    pub estimation: f64,
    pub refinement: f64,
    /// The depth fit (0 when it is off).
    pub depth_fit: f64,
    pub total: f64,
}

/// A found object: the refined pose and what led to it.
#[derive(Clone, Debug, PartialEq)]
pub struct FoundPose {
    /// After the refinement iterations and the depth fit when it is on; `score` is the
    /// per-pixel confidence.
    pub pose: ObjectPose,
    /// The most confident per-pixel pose (before refinement).
    pub per_pixel: Isometry3<f64>,
    /// The pose after each refinement iteration.
    pub iterations: Vec<Isometry3<f64>>,
    /// The depth fit's score of `pose` (metres, lower is better), when the fit is on.
    pub depth_fit_score: Option<f64>,
    /// The estimator's inputs (crop, points, choose) for parity checks.
    pub input: ObjectInput,
}

impl FoundPose {
    /// The networks' pose: after the last refinement iteration, before any depth fit.
    pub fn network_pose(&self) -> Isometry3<f64> {
        self.iterations.last().copied().unwrap_or(self.per_pixel)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Detection {
    pub obj_id: u32,
    pub name: String,
    /// Pixels of the object's mask.
    pub mask_pixels: usize,
    /// The pose, or why the object was not found.
    pub result: std::result::Result<FoundPose, String>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct FrameEstimate {
    /// One per manifest object (segmentation) or per given mask, in that order.
    pub detections: Vec<Detection>,
    pub timings: StageTimings,
}

pub struct PoseEstimator {
    model: DenseFusionModel,
    config: RuntimeConfig,
    /// Per manifest object, for the depth fit (empty when it is off).
    fit_models: Vec<FitModel>,
}

impl PoseEstimator {
    pub fn load(model_dir: &Path, config: RuntimeConfig) -> Result<Self> {
        let model = DenseFusionModel::load(model_dir, &config)?;
        let fit_models = match &config.depth_fit {
            None => Vec::new(),
            Some(fit) => {
                fit.validate()
                    .map_err(|e| e.within("depth_fit").within("runtime"))?;
                model
                    .manifest
                    .objects
                    .iter()
                    .zip(&model.points)
                    .map(|(o, p)| ModelPoints::new(&o.name, p.clone()).map(FitModel::new))
                    .collect::<Result<_>>()?
            }
        };
        Ok(Self {
            model,
            config,
            fit_models,
        })
    }

    pub fn model(&self) -> &DenseFusionModel {
        &self.model
    }

    pub fn refine_iterations(&self) -> usize {
        self.config
            .refine_iterations
            .unwrap_or(self.model.manifest.refine_iterations)
    }

    /// Full-resolution label image (0 = background, c + 1 = manifest object c).
    pub fn segment(&mut self, frame: &RgbdFrame) -> Result<Vec<u8>> {
        frame.validate()?;
        let seg = &self.model.manifest.segmentation;
        let (h, w) = (seg.input_height, seg.input_width);
        let classes = self.model.manifest.objects.len() + 1;
        let input = segmentation_input(frame, h, w, &self.model.manifest.image_normalisation);
        let logits = self.model.run_segmentation(input)?;
        expect_len(
            &self.model,
            "segmentation",
            "logits",
            logits.len(),
            classes * h * w,
        )?;
        let low = argmax_labels(&logits, classes, h, w);
        Ok(upsample_labels(
            &low,
            h,
            w,
            frame.width() as usize,
            frame.height() as usize,
        ))
    }

    /// Segments the frame and estimates the pose of every manifest object it finds.
    pub fn estimate(&mut self, frame: &RgbdFrame) -> Result<FrameEstimate> {
        let start = Instant::now();
        let labels = self.segment(frame)?;
        let width = frame.width() as usize;
        let masks: Vec<(u32, std::result::Result<Vec<bool>, String>, usize)> = self
            .model
            .manifest
            .objects
            .iter()
            .enumerate()
            .map(|(c, o)| {
                let class = (c + 1) as u8;
                let mask: Vec<bool> = labels.iter().map(|&l| l == class).collect();
                match largest_component(&mask, width) {
                    None => (o.id, Err("not segmented".to_string()), 0),
                    Some((_, size)) if size < self.config.min_mask_pixels => (
                        o.id,
                        Err(format!(
                            "largest segment has {size} px, fewer than min_mask_pixels {}",
                            self.config.min_mask_pixels
                        )),
                        size,
                    ),
                    Some((component, size)) => (o.id, Ok(component), size),
                }
            })
            .collect();
        let segmentation = start.elapsed().as_secs_f64();
        let mut estimate = self.estimate_masks(frame, masks)?;
        estimate.timings.segmentation = segmentation;
        estimate.timings.total = start.elapsed().as_secs_f64();
        Ok(estimate)
    }

    /// Estimates poses from given masks (ground truth or another segmenter), row-major on the
    /// frame's grid, one per object id.
    pub fn estimate_with_masks(
        &mut self,
        frame: &RgbdFrame,
        masks: &[(u32, Vec<bool>)],
    ) -> Result<FrameEstimate> {
        let start = Instant::now();
        frame.validate()?;
        let mut list = Vec::with_capacity(masks.len());
        for (obj_id, mask) in masks {
            if self.model.manifest.class_index(*obj_id).is_none() {
                return Err(DataError::invalid(
                    format!("masks[obj {obj_id}]"),
                    "object is not in the model's manifest",
                ));
            }
            if mask.len() != frame.intrinsics.pixel_count() {
                return Err(DataError::invalid(
                    format!("masks[obj {obj_id}]"),
                    format!(
                        "{} pixels, the frame has {}",
                        mask.len(),
                        frame.intrinsics.pixel_count()
                    ),
                ));
            }
            let size = mask.iter().filter(|m| **m).count();
            list.push((*obj_id, Ok(mask.clone()), size));
        }
        let mut estimate = self.estimate_masks(frame, list)?;
        estimate.timings.total = start.elapsed().as_secs_f64();
        Ok(estimate)
    }

    fn estimate_masks(
        &mut self,
        frame: &RgbdFrame,
        masks: Vec<(u32, std::result::Result<Vec<bool>, String>, usize)>,
    ) -> Result<FrameEstimate> {
        let t0 = Instant::now();
        let manifest = &self.model.manifest;
        let mut detections: Vec<Detection> = Vec::with_capacity(masks.len());
        let mut batch: Vec<(usize, usize, ObjectInput)> = Vec::new(); // (detection, class, input)
        for (obj_id, mask, mask_pixels) in masks {
            let class = manifest.class_index(obj_id).unwrap_or(0);
            let name = manifest.objects[class].name.clone();
            let prepared = mask.and_then(|m| prepare_object(frame, &m, manifest));
            let result = match prepared {
                Ok(input) => {
                    batch.push((detections.len(), class, input));
                    Err("pending".to_string())
                }
                Err(reason) => Err(reason),
            };
            detections.push(Detection {
                obj_id,
                name,
                mask_pixels,
                result,
            });
        }
        let mut timings = StageTimings::default();
        if batch.is_empty() {
            timings.estimation = t0.elapsed().as_secs_f64();
            return Ok(FrameEstimate {
                detections,
                timings,
            });
        }
        let (n, e) = (manifest.num_points, manifest.embedding_dim);
        let b = batch.len();
        let obj_index: Vec<i64> = batch.iter().map(|(_, c, _)| *c as i64).collect();
        let crops: Vec<f32> = batch
            .iter()
            .flat_map(|(_, _, i)| i.crop.iter().copied())
            .collect();
        let points: Vec<f32> = batch
            .iter()
            .flat_map(|(_, _, i)| i.points.iter().flatten().copied())
            .collect();
        let choose: Vec<i64> = batch
            .iter()
            .flat_map(|(_, _, i)| i.choose.iter().copied())
            .collect();
        let out = self
            .model
            .run_estimator(crops, points, choose, obj_index.clone())?;
        for (name, len) in [
            ("rotation", b * n * 4),
            ("translation", b * n * 3),
            ("confidence", b * n),
            ("embedding", b * e * n),
        ] {
            expect_len(
                &self.model,
                "estimator",
                name,
                out.get(name).map_or(0, Vec::len),
                len,
            )?;
        }
        let (rot, trans, conf) = (&out["rotation"], &out["translation"], &out["confidence"]);
        let mut current: Vec<Option<(Isometry3<f64>, f64)>> = (0..b)
            .map(|k| {
                let c = &conf[k * n..(k + 1) * n];
                let best = (0..n).fold(0, |best, i| if c[i] > c[best] { i } else { best });
                let q = &rot[(k * n + best) * 4..(k * n + best) * 4 + 4];
                let t = &trans[(k * n + best) * 3..(k * n + best) * 3 + 3];
                pose_from(q, t).map(|p| (p, f64::from(c[best])))
            })
            .collect();
        let per_pixel = current.clone();
        timings.estimation = t0.elapsed().as_secs_f64();

        let t1 = Instant::now();
        let mut iterations: Vec<Vec<Isometry3<f64>>> = vec![Vec::new(); b];
        let embedding = &out["embedding"];
        for _ in 0..self.refine_iterations() {
            // Only objects with a valid pose take part; their rows are gathered in order.
            let active: Vec<usize> = (0..b).filter(|&k| current[k].is_some()).collect();
            if active.is_empty() {
                break;
            }
            let mut object_points = Vec::with_capacity(active.len() * n * 3);
            let mut emb = Vec::with_capacity(active.len() * e * n);
            for &k in &active {
                let Some((pose, _)) = current[k] else {
                    continue;
                };
                let inverse = pose.inverse();
                for p in &batch[k].2.points {
                    let q =
                        inverse * Point3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
                    object_points.extend([q.x as f32, q.y as f32, q.z as f32]);
                }
                emb.extend_from_slice(&embedding[k * e * n..(k + 1) * e * n]);
            }
            let index: Vec<i64> = active.iter().map(|&k| obj_index[k]).collect();
            let delta = self.model.run_refiner(object_points, emb, index)?;
            let m = active.len();
            expect_len(
                &self.model,
                "refiner",
                "rotation",
                delta.get("rotation").map_or(0, Vec::len),
                m * 4,
            )?;
            expect_len(
                &self.model,
                "refiner",
                "translation",
                delta.get("translation").map_or(0, Vec::len),
                m * 3,
            )?;
            for (row, &k) in active.iter().enumerate() {
                let step = pose_from(
                    &delta["rotation"][row * 4..row * 4 + 4],
                    &delta["translation"][row * 3..row * 3 + 3],
                );
                current[k] = match (current[k], step) {
                    // p ← p · Δp: R ← R·ΔR, t ← R·Δt + t.
                    (Some((pose, score)), Some(step)) => Some((pose * step, score)),
                    _ => None,
                };
                if let Some((pose, _)) = current[k] {
                    iterations[k].push(pose);
                }
            }
        }
        timings.refinement = t1.elapsed().as_secs_f64();

        let t2 = Instant::now();
        let fits: Vec<Option<DepthFit>> = match &self.config.depth_fit {
            None => vec![None; b],
            // Objects are independent: one per core.
            Some(fit) => batch
                .par_iter()
                .zip(&current)
                .map(|((_, class, input), c)| {
                    let observed: Vec<Point3<f64>> = input
                        .points
                        .iter()
                        .map(|p| Point3::new(p[0], p[1], p[2]).cast::<f64>())
                        .collect();
                    c.map(|(pose, _)| {
                        fit_to_depth(&self.fit_models[*class], &observed, frame, &pose, fit)
                    })
                })
                .collect(),
        };
        timings.depth_fit = t2.elapsed().as_secs_f64();

        let reject_above = self.config.depth_fit.as_ref().and_then(|f| f.reject_above);
        for (k, (det_index, _, input)) in batch.into_iter().enumerate() {
            let det = &mut detections[det_index];
            let fit = fits[k];
            let refused = fit.zip(reject_above).filter(|(f, limit)| f.score > *limit);
            det.result = match (refused, per_pixel[k], current[k]) {
                (Some((f, limit)), _, _) => Err(format!(
                    "the depth does not confirm the pose: fit score {:.4} m above {limit:.4} m",
                    f.score
                )),
                (None, Some((first, score)), Some((last, _))) => {
                    ObjectPose::new(det.obj_id, fit.map_or(last, |f| f.pose), score)
                        .map(|pose| FoundPose {
                            pose,
                            per_pixel: first,
                            iterations: std::mem::take(&mut iterations[k]),
                            depth_fit_score: fit.map(|f| f.score),
                            input,
                        })
                        .map_err(|e| format!("network output is not a pose: {e}"))
                }
                _ => Err("network output is not a pose (NaN or zero quaternion)".to_string()),
            };
        }
        Ok(FrameEstimate {
            detections,
            timings,
        })
    }
}

/// A pose from a (w, x, y, z) quaternion and a translation; `None` when not finite.
fn pose_from(q: &[f32], t: &[f32]) -> Option<Isometry3<f64>> {
    let rotation: UnitQuaternion<f64> =
        quaternion_from_wxyz([q[0], q[1], q[2], q[3]].map(f64::from)).ok()?;
    let t = Vector3::new(f64::from(t[0]), f64::from(t[1]), f64::from(t[2]));
    t.iter()
        .all(|v| v.is_finite())
        .then(|| Isometry3::from_parts(Translation3::from(t), rotation))
}

fn expect_len(
    model: &DenseFusionModel,
    network: &str,
    name: &str,
    got: usize,
    expected: usize,
) -> Result<()> {
    if got == expected {
        return Ok(());
    }
    Err(DataError::format(
        model.dir.join(format!("{network}.onnx")),
        format!("output.{name}"),
        format!("{got} values, {expected} expected"),
    ))
}
