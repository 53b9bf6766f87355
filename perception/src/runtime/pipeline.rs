//! The DenseFusion pipeline on one RGB-D frame: segmentation → per-class masks → crops and
//! points → one batched estimator call → the most confident per-pixel pose → K refiner
//! iterations, each batched over the frame's objects → optionally a fit to the observed depth
//! → each pose's covariance from the hypotheses' spread, the fit and the visible share. With
//! the depth's regions on, the object-sized regions are tried as every object of their size
//! beside the network's masks, and the depth fit decides which object each region shows.

use std::collections::HashMap;
use std::path::Path;
use std::time::Instant;

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use rayon::prelude::*;

use crate::metrics::ModelPoints;
use crate::runtime::class_scores::ClassScores;
use crate::runtime::decide::Candidates;
use crate::runtime::depth_fit::{fit_to_depth, DepthFit, FitModel};
use crate::runtime::detection::{Detection, FoundPose};
use crate::runtime::masks::largest_component;
use crate::runtime::model::{DenseFusionModel, RuntimeConfig};
use crate::runtime::not_found::NotFound;
use crate::runtime::preprocess::{
    argmax_labels, prepare_object, segmentation_input, upsample_labels, ObjectInput,
};
use crate::runtime::regions::{Proposal, RegionConfig, Regions};
use crate::runtime::support::mask_support;
use crate::runtime::uncertainty::{
    offset, pose_covariance, symmetry_axis, visible_fraction, Evidence, Hypothesis,
    RIVAL_TURN_MARGINS,
};
use densegrasp_core::config::Validate;
use densegrasp_core::RgbdFrame;
use densegrasp_core::{quaternion_from_wxyz, ObjectPose, PoseUncertainty};
use densegrasp_core::{DataError, Result};

/// Seconds spent per stage of one frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct StageTimings {
    /// Running segmentation and extracting the per-class masks; 0 when masks are given.
    pub segmentation_s: f64,
    /// Preparing the crops and points, the batched estimator call and picking each object's
    /// most confident pixel.
    pub estimation_s: f64,
    /// The refiner iterations.
    pub refinement_s: f64,
    /// The depth fit (0 when it is off).
    pub depth_fit_s: f64,
    /// The whole frame, from the call to its result.
    pub total_s: f64,
}

/// What [`PoseEstimator`] makes of one frame: one detection per object and the stage times.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameEstimate {
    /// One per manifest object (segmentation) or per given mask, in that order.
    pub detections: Vec<Detection>,
    /// Seconds per stage for this frame.
    pub timings: StageTimings,
}

/// One object's mask on the frame's grid (or why it has none) and the mask's pixel count.
struct ObjectMask {
    obj_id: u32,
    mask: std::result::Result<Vec<bool>, NotFound>,
    pixels: usize,
}

/// What the region proposals are tried with: the proposals, the regions they came from (for
/// the surfaces behind them) and the network's class probabilities.
struct Tried<'a> {
    proposals: &'a [Proposal],
    regions: &'a Regions,
    scores: &'a ClassScores,
}

/// A detection on its way through the stages.
struct Candidate {
    obj_id: u32,
    name: String,
    mask_pixels: usize,
    /// The estimator's inputs, or why the object cannot be estimated.
    prepared: std::result::Result<Prepared, NotFound>,
}

/// An object the networks run on: its manifest class and its estimator inputs.
struct Prepared {
    class: usize,
    input: ObjectInput,
    /// The object's mask on the frame's grid (for its visible share).
    mask: Vec<bool>,
}

/// One batched object's poses through the network stages and the depth fit.
#[derive(Default)]
struct Track {
    /// The most confident per-pixel pose and its confidence; `None` when it is not a pose.
    per_pixel: Option<(Isometry3<f64>, f64)>,
    /// After the refinement iterations so far (the confidence kept); `None` once a step is
    /// not a pose.
    current: Option<(Isometry3<f64>, f64)>,
    /// The pose after each refinement iteration.
    iterations: Vec<Isometry3<f64>>,
    /// The depth fit of `current`, when the fit is on and `current` is a pose.
    fit: Option<DepthFit>,
    /// `mask_support` of the fitted pose.
    support: Option<f64>,
    /// Every per-pixel pose, as its offset from `per_pixel`, with its confidence.
    hypotheses: Vec<Hypothesis>,
    /// The covariance of the final pose, once it is known.
    uncertainty: Option<PoseUncertainty>,
}

/// A session's named f32 outputs, flat row-major.
type Outputs = HashMap<String, Vec<f32>>;

/// DenseFusion on one frame at a time: a loaded model folder and the runtime settings,
/// with the model points the depth fit needs when it is on.
pub struct PoseEstimator {
    model: DenseFusionModel,
    config: RuntimeConfig,
    /// Per manifest object, for the depth fit (empty when it is off).
    fit_models: Vec<FitModel>,
    /// Per manifest object, the axis (object frame) of a `symmetric` one's rotation symmetry.
    symmetry_axes: Vec<Option<Unit<Vector3<f64>>>>,
}

impl PoseEstimator {
    /// Loads the model folder (see [`DenseFusionModel::load`]) and checks the depth fit's
    /// settings; errors name the file or the `runtime.depth_fit.` field.
    pub fn load(model_dir: &Path, config: RuntimeConfig) -> Result<Self> {
        config.validate()?;
        if let Some(regions) = &config.regions {
            regions
                .validate()
                .map_err(|e| e.within("regions").within("runtime"))?;
        }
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
        let symmetry_axes = model
            .manifest
            .objects
            .iter()
            .zip(&model.points)
            .map(|(o, p)| o.symmetric.then(|| symmetry_axis(p)).flatten())
            .collect();
        Ok(Self {
            model,
            config,
            fit_models,
            symmetry_axes,
        })
    }

    /// The loaded model folder.
    pub fn model(&self) -> &DenseFusionModel {
        &self.model
    }

    /// Refiner iterations per object: `RuntimeConfig::refine_iterations` when set, else the
    /// manifest's.
    pub fn refine_iterations(&self) -> usize {
        self.config
            .refine_iterations
            .unwrap_or(self.model.manifest.refine_iterations)
    }

    /// Full-resolution label image (0 = background, c + 1 = manifest object c).
    pub fn segment(&mut self, frame: &RgbdFrame) -> Result<Vec<u8>> {
        self.segment_scored(frame).map(|(labels, _)| labels)
    }

    /// The label image and the network's logits [classes, h, w] it was taken from.
    fn segment_scored(&mut self, frame: &RgbdFrame) -> Result<(Vec<u8>, Vec<f32>)> {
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
        let (width, height) = (frame.width() as usize, frame.height() as usize);
        Ok((upsample_labels(&low, h, w, width, height), logits))
    }

    /// Segments the frame and estimates the pose of every manifest object it finds.
    pub fn estimate(&mut self, frame: &RgbdFrame) -> Result<FrameEstimate> {
        let start = Instant::now();
        let (mut labels, logits) = self.segment_scored(frame)?;
        let regions = self
            .config
            .regions
            .clone()
            .map(|config| (Regions::of(frame, &config), config));
        if let Some((regions, config)) = &regions {
            let classes = self.model.manifest.objects.len();
            labels = regions.refine_labels(&labels, classes, config);
        }
        let width = frame.width() as usize;
        let masks: Vec<ObjectMask> = self
            .model
            .manifest
            .objects
            .iter()
            .enumerate()
            .map(|(c, o)| self.segment_mask(&labels, (c + 1) as u8, o.id, width))
            .collect();
        let proposals = match &regions {
            Some((regions, config)) if config.proposals && self.config.depth_fit.is_some() => {
                regions.proposals(config)
            }
            _ => Vec::new(),
        };
        let segmentation = start.elapsed().as_secs_f64();
        let mut estimate = match regions {
            Some((regions, config)) if !proposals.is_empty() => {
                let scores = self.class_scores(frame, &logits);
                let tried = Tried {
                    proposals: &proposals,
                    regions: &regions,
                    scores: &scores,
                };
                self.estimate_with_proposals(frame, masks, &tried, &config)?
            }
            _ => self.estimate_masks(frame, masks)?,
        };
        estimate.timings.segmentation_s = segmentation;
        estimate.timings.total_s = start.elapsed().as_secs_f64();
        Ok(estimate)
    }

    fn class_scores(&self, frame: &RgbdFrame, logits: &[f32]) -> ClassScores {
        let manifest = &self.model.manifest;
        let seg = &manifest.segmentation;
        ClassScores::from_logits(
            logits,
            manifest.objects.len() + 1,
            (seg.input_height, seg.input_width),
            (frame.width() as usize, frame.height() as usize),
        )
    }

    /// The network's masks and the proposed regions estimated in one batch, then each
    /// object's detection decided among its candidates (`Candidates::decide`).
    fn estimate_with_proposals(
        &mut self,
        frame: &RgbdFrame,
        masks: Vec<ObjectMask>,
        with: &Tried,
        config: &RegionConfig,
    ) -> Result<FrameEstimate> {
        let (proposals, regions, scores) = (with.proposals, with.regions, with.scores);
        let objects = masks.len();
        // The proposal each network mask is, where a region replaced it.
        let own: Vec<Option<usize>> = masks
            .iter()
            .map(|m| {
                let mask = m.mask.as_ref().ok()?;
                proposals.iter().position(|p| p.mask == *mask)
            })
            .collect();
        let tried = self.proposed_masks(&own, proposals, config);
        let proposal: Vec<Option<usize>> = own
            .into_iter()
            .chain(tried.iter().map(|(p, _)| Some(*p)))
            .collect();
        let tried: Vec<ObjectMask> = tried.into_iter().map(|(_, m)| m).collect();
        let shapes: Vec<Option<Vec<bool>>> = masks
            .iter()
            .chain(&tried)
            .map(|m| m.mask.as_ref().ok().cloned())
            .collect();
        let manifest = &self.model.manifest;
        let network_say: Vec<f64> = masks
            .iter()
            .chain(&tried)
            .zip(&shapes)
            .map(|(m, shape)| {
                let class = manifest.class_index(m.obj_id).unwrap_or(0);
                shape.as_ref().map_or(0.0, |s| scores.mean_over(s)[class])
            })
            .collect();
        let mut estimate = self.estimate_masks(frame, masks.into_iter().chain(tried).collect())?;
        let manifest = &self.model.manifest;
        let behind_surfaces = estimate
            .detections
            .iter()
            .map(|d| {
                d.estimated().map_or(0.0, |f| {
                    let class = manifest.class_index(d.obj_id).unwrap_or(0);
                    let posed: Vec<Point3<f64>> = self.model.points[class]
                        .iter()
                        .map(|p| f.pose.pose * p)
                        .collect();
                    regions.share_behind_surfaces(&posed, config.surface_margin)
                })
            })
            .collect();
        let candidates = Candidates {
            detections: estimate.detections,
            masks: shapes,
            network_say,
            behind_surfaces,
            proposal,
            objects,
        };
        estimate.detections = candidates.decide(config);
        Ok(estimate)
    }

    /// Each proposed region as every object it could be by its size, except where it is the
    /// object's own mask already (`own`: the proposal each network mask is), with the
    /// proposal's index.
    fn proposed_masks(
        &self,
        own: &[Option<usize>],
        proposals: &[Proposal],
        config: &RegionConfig,
    ) -> Vec<(usize, ObjectMask)> {
        let objects = &self.model.manifest.objects;
        proposals
            .iter()
            .enumerate()
            .flat_map(|(i, p)| {
                objects
                    .iter()
                    .zip(own)
                    .filter(move |(o, &own)| p.could_be(o.diameter, config) && own != Some(i))
                    .map(move |(o, _)| {
                        let mask = ObjectMask {
                            obj_id: o.id,
                            mask: Ok(p.mask.clone()),
                            pixels: p.pixels,
                        };
                        (i, mask)
                    })
            })
            .collect()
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
            list.push(ObjectMask {
                obj_id: *obj_id,
                mask: Ok(mask.clone()),
                pixels: mask.iter().filter(|m| **m).count(),
            });
        }
        let mut estimate = self.estimate_masks(frame, list)?;
        estimate.timings.total_s = start.elapsed().as_secs_f64();
        Ok(estimate)
    }

    /// The largest connected segment of `class` as the object's mask, or why there is none:
    /// stray pixels of the class elsewhere would pull the crop and the points off the object.
    fn segment_mask(&self, labels: &[u8], class: u8, obj_id: u32, width: usize) -> ObjectMask {
        let mask: Vec<bool> = labels.iter().map(|&l| l == class).collect();
        let min_pixels = self.config.min_mask_pixels;
        let (mask, pixels) = match largest_component(&mask, width) {
            None => (Err(NotFound::NotSegmented), 0),
            Some((_, size)) if size < min_pixels => (
                Err(NotFound::SegmentTooSmall {
                    pixels: size,
                    min_pixels,
                }),
                size,
            ),
            Some((component, size)) => (Ok(component), size),
        };
        ObjectMask {
            obj_id,
            mask,
            pixels,
        }
    }

    /// The pose of each masked object: prepare → one batched estimator call → the most
    /// confident pixel → the refinement iterations → the depth fit → the detections, timed.
    fn estimate_masks(
        &mut self,
        frame: &RgbdFrame,
        masks: Vec<ObjectMask>,
    ) -> Result<FrameEstimate> {
        let t0 = Instant::now();
        let candidates = self.prepare_candidates(frame, masks);
        // The objects the networks run on, in detection order; `tracks` follows this order.
        let batch: Vec<&Prepared> = candidates
            .iter()
            .filter_map(|c| c.prepared.as_ref().ok())
            .collect();
        let mut timings = StageTimings::default();
        if batch.is_empty() {
            timings.estimation_s = t0.elapsed().as_secs_f64();
            return Ok(FrameEstimate {
                detections: self.conclude(candidates, Vec::new()),
                timings,
            });
        }
        let out = self.estimate_batch(&batch)?;
        let mut tracks = self.most_confident_poses(&out, &batch);
        timings.estimation_s = t0.elapsed().as_secs_f64();

        let t1 = Instant::now();
        self.refine(&batch, &out["embedding"], &mut tracks)?;
        timings.refinement_s = t1.elapsed().as_secs_f64();

        let t2 = Instant::now();
        self.fit_depth(frame, &batch, &mut tracks);
        timings.depth_fit_s = t2.elapsed().as_secs_f64();
        self.assess(frame, &batch, &mut tracks);
        Ok(FrameEstimate {
            detections: self.conclude(candidates, tracks),
            timings,
        })
    }

    /// Per mask, the object's name and class and the estimator's crop, points and `choose`,
    /// or why it cannot be estimated: only prepared objects go into the batched calls.
    fn prepare_candidates(&self, frame: &RgbdFrame, masks: Vec<ObjectMask>) -> Vec<Candidate> {
        let manifest = &self.model.manifest;
        masks
            .into_iter()
            .map(|m| {
                let class = manifest.class_index(m.obj_id).unwrap_or(0);
                let prepared = m.mask.and_then(|mask| {
                    prepare_object(frame, &mask, manifest).map(|input| Prepared {
                        class,
                        input,
                        mask,
                    })
                });
                Candidate {
                    obj_id: m.obj_id,
                    name: manifest.objects[class].name.clone(),
                    mask_pixels: m.pixels,
                    prepared,
                }
            })
            .collect()
    }

    /// One estimator call on the whole batch (its rows concatenated in batch order), with the
    /// output lengths checked so that the stages after it can slice the rows unchecked.
    fn estimate_batch(&mut self, batch: &[&Prepared]) -> Result<Outputs> {
        let (n, e) = (
            self.model.manifest.num_points,
            self.model.manifest.embedding_dim,
        );
        let b = batch.len();
        let crops: Vec<f32> = batch
            .iter()
            .flat_map(|p| p.input.crop.iter().copied())
            .collect();
        let points: Vec<f32> = batch
            .iter()
            .flat_map(|p| p.input.points.iter().flatten().copied())
            .collect();
        let choose: Vec<i64> = batch
            .iter()
            .flat_map(|p| p.input.choose.iter().copied())
            .collect();
        let obj_index: Vec<i64> = batch.iter().map(|p| p.class as i64).collect();
        let out = self.model.run_estimator(crops, points, choose, obj_index)?;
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
        Ok(out)
    }

    /// The refiner's iterations, each one call batched over the objects that still have a
    /// pose; an object whose step is not a pose drops out with no pose.
    fn refine(
        &mut self,
        batch: &[&Prepared],
        embedding: &[f32],
        tracks: &mut [Track],
    ) -> Result<()> {
        for _ in 0..self.refine_iterations() {
            // Only objects with a valid pose take part; their rows are gathered in order.
            let active: Vec<(usize, Isometry3<f64>)> = tracks
                .iter()
                .enumerate()
                .filter_map(|(k, t)| t.current.map(|(pose, _)| (k, pose)))
                .collect();
            if active.is_empty() {
                break;
            }
            let steps = self.refine_step(batch, embedding, &active)?;
            for (&(k, _), step) in active.iter().zip(steps) {
                let track = &mut tracks[k];
                track.current = match (track.current, step) {
                    // p ← p · Δp: R ← R·ΔR, t ← R·Δt + t.
                    (Some((pose, score)), Some(step)) => Some((pose * step, score)),
                    _ => None,
                };
                if let Some((pose, _)) = track.current {
                    track.iterations.push(pose);
                }
            }
        }
        Ok(())
    }

    /// One refiner call: each active object's points taken into its object frame by its
    /// current pose, with its embedding; gives each one's step (`None` where it is not a pose).
    fn refine_step(
        &mut self,
        batch: &[&Prepared],
        embedding: &[f32],
        active: &[(usize, Isometry3<f64>)],
    ) -> Result<Vec<Option<Isometry3<f64>>>> {
        let (n, e) = (
            self.model.manifest.num_points,
            self.model.manifest.embedding_dim,
        );
        let mut object_points = Vec::with_capacity(active.len() * n * 3);
        let mut emb = Vec::with_capacity(active.len() * e * n);
        for &(k, pose) in active {
            let inverse = pose.inverse();
            for p in &batch[k].input.points {
                let q = inverse * Point3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
                object_points.extend([q.x as f32, q.y as f32, q.z as f32]);
            }
            emb.extend_from_slice(&embedding[k * e * n..(k + 1) * e * n]);
        }
        let index: Vec<i64> = active.iter().map(|&(k, _)| batch[k].class as i64).collect();
        let delta = self.model.run_refiner(object_points, emb, index)?;
        let m = active.len();
        for (name, len) in [("rotation", m * 4), ("translation", m * 3)] {
            expect_len(
                &self.model,
                "refiner",
                name,
                delta.get(name).map_or(0, Vec::len),
                len,
            )?;
        }
        let (rot, trans) = (&delta["rotation"], &delta["translation"]);
        Ok((0..m)
            .map(|row| pose_from(&rot[row * 4..row * 4 + 4], &trans[row * 3..row * 3 + 3]))
            .collect())
    }

    /// The fit of each refined pose to the object's observed points (when the fit is on),
    /// which verifies the networks' pose against the depth and refines it.
    fn fit_depth(&self, frame: &RgbdFrame, batch: &[&Prepared], tracks: &mut [Track]) {
        let Some(fit) = &self.config.depth_fit else {
            return;
        };
        let models = &self.fit_models;
        // Objects are independent: one per core.
        batch
            .par_iter()
            .zip(tracks.par_iter_mut())
            .for_each(|(prepared, track)| {
                let observed: Vec<Point3<f64>> = prepared
                    .input
                    .points
                    .iter()
                    .map(|p| Point3::new(p[0], p[1], p[2]).cast::<f64>())
                    .collect();
                let model = &models[prepared.class];
                track.fit = track
                    .current
                    .map(|(pose, _)| fit_to_depth(model, &observed, frame, &pose, fit));
                track.support = track.fit.as_ref().map(|f| {
                    mask_support(model, &f.pose, frame, &prepared.mask, fit.free_space_margin)
                });
            });
    }

    /// The covariance of each final pose (the fit's, else the networks'): the spread of the
    /// hypotheses, the fit's residual and its rivals, and the share of the object the mask
    /// sees, spin about a symmetry axis left out.
    fn assess(&self, frame: &RgbdFrame, batch: &[&Prepared], tracks: &mut [Track]) {
        let rival_margin = self
            .config
            .depth_fit
            .as_ref()
            .map_or(0.0, |f| RIVAL_TURN_MARGINS * f.turn_margin);
        for (prepared, track) in batch.iter().zip(tracks.iter_mut()) {
            let Some((network, _)) = track.current else {
                continue;
            };
            let axis = self.symmetry_axes[prepared.class].as_ref();
            let chosen = track.fit.as_ref().map_or(network, |f| f.pose);
            let rivals: Vec<_> = track.fit.as_ref().map_or_else(Vec::new, |fit| {
                fit.others
                    .iter()
                    .filter(|o| o.score <= fit.score + rival_margin)
                    .map(|o| offset(&chosen, &o.pose, axis))
                    .collect()
            });
            let points = &self.model.points[prepared.class];
            track.uncertainty = Some(pose_covariance(&Evidence {
                hypotheses: &track.hypotheses,
                fit_residual: track.fit.as_ref().map(|f| f.score),
                rivals: &rivals,
                visible_fraction: visible_fraction(
                    points,
                    &chosen,
                    &frame.intrinsics,
                    &prepared.mask,
                ),
                radius: self.model.manifest.objects[prepared.class].diameter / 2.0,
            }));
        }
    }

    /// Per batched object, the pose at its most confident pixel (the first among equals),
    /// which is DenseFusion's choice among the per-pixel predictions and the refiner's
    /// starting pose, and every pixel's pose as an offset from it (its hypotheses).
    fn most_confident_poses(&self, out: &Outputs, batch: &[&Prepared]) -> Vec<Track> {
        let n = self.model.manifest.num_points;
        let (rot, trans, conf) = (&out["rotation"], &out["translation"], &out["confidence"]);
        let pixel = |k: usize, i: usize| {
            let row = k * n + i;
            pose_from(&rot[row * 4..row * 4 + 4], &trans[row * 3..row * 3 + 3])
        };
        batch
            .iter()
            .enumerate()
            .map(|(k, prepared)| {
                let c = &conf[k * n..(k + 1) * n];
                let best = (0..n).fold(0, |best, i| if c[i] > c[best] { i } else { best });
                let per_pixel = pixel(k, best).map(|p| (p, f64::from(c[best])));
                let axis = self.symmetry_axes[prepared.class].as_ref();
                let hypotheses = per_pixel.map_or_else(Vec::new, |(reference, _)| {
                    (0..n)
                        .filter_map(|i| {
                            pixel(k, i).map(|p| Hypothesis {
                                offset: offset(&reference, &p, axis),
                                weight: f64::from(c[i]),
                            })
                        })
                        .collect()
                });
                Track {
                    per_pixel,
                    current: per_pixel,
                    hypotheses,
                    ..Track::default()
                }
            })
            .collect()
    }

    /// The detections in mask order: each prepared candidate takes the next track (the batch
    /// order), the others keep why they were not found; reasons become the public text here.
    fn conclude(&self, candidates: Vec<Candidate>, mut tracks: Vec<Track>) -> Vec<Detection> {
        let reject_above = self.config.depth_fit.as_ref().and_then(|f| f.reject_above);
        let mut row = 0;
        candidates
            .into_iter()
            .map(|c| {
                let (result, rejected) = match c.prepared {
                    Ok(prepared) => {
                        let track = std::mem::take(&mut tracks[row]);
                        row += 1;
                        found_pose(c.obj_id, prepared.input, track, reject_above)
                    }
                    Err(reason) => (Err(reason), None),
                };
                Detection {
                    obj_id: c.obj_id,
                    name: c.name,
                    mask_pixels: c.mask_pixels,
                    result,
                    rejected,
                }
            })
            .collect()
    }
}

/// One batched object's outcome: a pose from every network stage, `ObjectPose`'s checks of
/// the final pose, then the depth fit's verdict: a score above `reject_above` (or not a
/// number) refuses the pose, which comes back beside the reason.
fn found_pose(
    obj_id: u32,
    input: ObjectInput,
    track: Track,
    reject_above: Option<f64>,
) -> (std::result::Result<FoundPose, NotFound>, Option<FoundPose>) {
    let fit = track.fit;
    let (Some((first, score)), Some((last, _))) = (track.per_pixel, track.current) else {
        return (Err(NotFound::NotAPose), None);
    };
    let found = match ObjectPose::new(obj_id, fit.as_ref().map_or(last, |f| f.pose), score) {
        Ok(pose) => FoundPose {
            pose,
            per_pixel: first,
            iterations: track.iterations,
            depth_fit_score: fit.as_ref().map(|f| f.score),
            mask_support: track.support,
            uncertainty: track.uncertainty.unwrap_or(PoseUncertainty::EXACT),
            input,
        },
        Err(e) => return (Err(NotFound::InvalidPose(e.to_string())), None),
    };
    match fit.zip(reject_above) {
        Some((f, limit)) if f.score.is_nan() || f.score > limit => (
            Err(NotFound::RejectedByDepthFit {
                score: f.score,
                limit,
            }),
            Some(found),
        ),
        _ => (Ok(found), None),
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
