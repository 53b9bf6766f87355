//! A pose evaluator in detectron2's style: `reset`, `process` one instance at a time,
//! `evaluate` to the paper's summary, per object and pooled over instances.

use std::collections::BTreeMap;

use nalgebra::Isometry3;
use serde::Serialize;

use crate::metrics::auc::{share_below, share_below_each, ycb_auc};
use crate::metrics::distance::ModelPoints;
use densegrasp_core::{DataError, Result};

/// ADD-S below this counts as a success in the paper's "< 2 cm" column.
pub const SUCCESS_DISTANCE: f64 = 0.02;

/// What the evaluator knows of one object.
#[derive(Clone, Debug)]
pub struct EvalObject {
    /// BOP object id that [`PoseEvaluator::process`] is called with.
    pub obj_id: u32,
    /// Object name, the key of [`EvaluationSummary::objects`].
    pub name: String,
    /// Model points (object frame, metres) that ADD and ADD-S average over.
    pub points: ModelPoints,
    /// Metres.
    pub diameter: f64,
    /// Whether the object has a symmetry, so that ADD(-S) uses ADD-S rather than ADD.
    pub symmetric: bool,
}

/// One processed instance; distances are `INFINITY` when the object was not found.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct InstanceRecord {
    pub obj_id: u32,
    pub add: f64,
    pub adds: f64,
    /// ADD for objects without symmetry, ADD-S for symmetric ones.
    pub add_s: f64,
    pub diameter: f64,
    /// Invisible surface percentage under the true pose, when known.
    pub occlusion: Option<f64>,
}

/// Scores over a set of instances (percentages 0–100).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MetricSummary {
    /// Instances scored.
    pub count: usize,
    /// Instances the pipeline did not find (their distances are infinite).
    pub missed: usize,
    /// AUC of ADD-S up to 0.1 m, YCB-Video toolbox style.
    pub adds_auc: f64,
    /// Share with ADD-S below 2 cm (`SUCCESS_DISTANCE`), percent.
    pub adds_lt_2cm: f64,
    /// AUC of plain ADD up to 0.1 m, for symmetric objects too.
    pub add_auc: f64,
    /// AUC of ADD(-S): ADD for objects without symmetry, ADD-S for symmetric ones.
    pub add_s_auc: f64,
    /// Share with ADD(-S) below 0.1 × diameter (the LineMOD metric).
    pub add_s_lt_0_1d: f64,
}

impl MetricSummary {
    fn of(records: &[&InstanceRecord]) -> Self {
        let column =
            |f: fn(&InstanceRecord) -> f64| records.iter().map(|r| f(r)).collect::<Vec<_>>();
        let adds = column(|r| r.adds);
        let per_diameter: Vec<(f64, f64)> = records
            .iter()
            .map(|r| (r.add_s, 0.1 * r.diameter))
            .collect();
        Self {
            count: records.len(),
            missed: records.iter().filter(|r| !r.adds.is_finite()).count(),
            adds_auc: ycb_auc(&adds),
            adds_lt_2cm: share_below(&adds, SUCCESS_DISTANCE),
            add_auc: ycb_auc(&column(|r| r.add)),
            add_s_auc: ycb_auc(&column(|r| r.add_s)),
            add_s_lt_0_1d: share_below_each(&per_diameter),
        }
    }
}

/// Accuracy (ADD-S < 2 cm) of the instances whose invisible surface percentage lies in
/// `[lower, upper)` (the last bin includes 100).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OcclusionBin {
    /// Lower bound of the bin, invisible surface percent (inclusive).
    pub lower: f64,
    /// Upper bound of the bin, invisible surface percent (exclusive, except for the last bin).
    pub upper: f64,
    /// Instances in the bin (those without a known occlusion are in none).
    pub count: usize,
    /// Share of the bin's instances with ADD-S below 2 cm, percent; 0 for an empty bin.
    pub adds_lt_2cm: f64,
}

/// What [`PoseEvaluator::evaluate`] returns: the pooled, per-object and per-occlusion scores.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EvaluationSummary {
    /// Every processed instance, pooled over objects.
    pub all: MetricSummary,
    /// Keyed by object name.
    pub objects: BTreeMap<String, MetricSummary>,
    /// Bins of the invisible surface percentage from 0 to 100, `bin_width` wide, ascending.
    pub occlusion_bins: Vec<OcclusionBin>,
}

/// Scores pose estimates against ground truth one instance at a time and sums them up as
/// the paper's tables do.
pub struct PoseEvaluator {
    objects: BTreeMap<u32, EvalObject>,
    records: Vec<InstanceRecord>,
    bin_width: f64,
}

impl PoseEvaluator {
    /// `bin_width` in percent (the occlusion bins), e.g. 10.
    pub fn new(objects: Vec<EvalObject>, bin_width: f64) -> Result<Self> {
        if !(bin_width.is_finite() && bin_width > 0.0 && bin_width <= 100.0) {
            return Err(DataError::invalid(
                "occlusion_bin_width",
                format!("{bin_width} is not in (0, 100]"),
            ));
        }
        Ok(Self {
            objects: objects.into_iter().map(|o| (o.obj_id, o)).collect(),
            records: Vec::new(),
            bin_width,
        })
    }

    /// Forgets every processed instance; the objects and the bin width stay.
    pub fn reset(&mut self) {
        self.records.clear();
    }

    /// The evaluated object with BOP id `obj_id`; `None` when it is not among them.
    pub fn object(&self, obj_id: u32) -> Option<&EvalObject> {
        self.objects.get(&obj_id)
    }

    /// Scores one instance: `estimate` is `None` when the pipeline did not find the object.
    pub fn process(
        &mut self,
        obj_id: u32,
        truth: &Isometry3<f64>,
        estimate: Option<&Isometry3<f64>>,
        occlusion: Option<f64>,
    ) -> Result<InstanceRecord> {
        let object = self.objects.get(&obj_id).ok_or_else(|| {
            DataError::invalid(
                "obj_id",
                format!("object {obj_id} is not among the evaluated models"),
            )
        })?;
        let (add, adds) = match estimate {
            Some(e) => (object.points.add(e, truth), object.points.adds(e, truth)),
            None => (f64::INFINITY, f64::INFINITY),
        };
        let record = InstanceRecord {
            obj_id,
            add,
            adds,
            add_s: if object.symmetric { adds } else { add },
            diameter: object.diameter,
            occlusion,
        };
        self.records.push(record);
        Ok(record)
    }

    /// The instances processed since creation or the last [`PoseEvaluator::reset`], in order.
    pub fn records(&self) -> &[InstanceRecord] {
        &self.records
    }

    /// Summarises the processed instances; an object without instances is left out of
    /// `objects`.
    pub fn evaluate(&self) -> EvaluationSummary {
        let all: Vec<&InstanceRecord> = self.records.iter().collect();
        let objects = self
            .objects
            .values()
            .filter_map(|o| {
                let mine: Vec<&InstanceRecord> = all
                    .iter()
                    .copied()
                    .filter(|r| r.obj_id == o.obj_id)
                    .collect();
                (!mine.is_empty()).then(|| (o.name.clone(), MetricSummary::of(&mine)))
            })
            .collect();
        EvaluationSummary {
            all: MetricSummary::of(&all),
            objects,
            occlusion_bins: self.occlusion_bins(),
        }
    }

    fn occlusion_bins(&self) -> Vec<OcclusionBin> {
        let n_bins = (100.0 / self.bin_width).ceil() as usize;
        (0..n_bins)
            .map(|b| {
                let lower = b as f64 * self.bin_width;
                let upper = (lower + self.bin_width).min(100.0);
                let last = b + 1 == n_bins;
                let adds: Vec<f64> = self
                    .records
                    .iter()
                    .filter(|r| {
                        r.occlusion
                            .is_some_and(|o| o >= lower && (o < upper || last))
                    })
                    .map(|r| r.adds)
                    .collect();
                OcclusionBin {
                    lower,
                    upper,
                    count: adds.len(),
                    adds_lt_2cm: share_below(&adds, SUCCESS_DISTANCE),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point3, Translation3};

    fn object(obj_id: u32, name: &str, symmetric: bool) -> EvalObject {
        let points = (0..20)
            .map(|i| Point3::new(0.01 * i as f64, 0.0, 0.0))
            .collect();
        EvalObject {
            obj_id,
            name: name.into(),
            points: ModelPoints::new(name, points).unwrap(),
            diameter: 0.19,
            symmetric,
        }
    }

    #[test]
    fn shifted_instances_give_the_toolbox_numbers_per_object_and_pooled() {
        let mut eval =
            PoseEvaluator::new(vec![object(1, "can", true), object(2, "box", false)], 25.0)
                .unwrap();
        let truth = Isometry3::translation(0.0, 0.0, 1.0);
        // Shift along y: no model point is nearer than the shifted one, so ADD = ADD-S = d.
        let shifted = Translation3::new(0.0, 0.01, 0.0) * truth;
        for _ in 0..10 {
            eval.process(1, &truth, Some(&shifted), Some(10.0)).unwrap();
        }
        eval.process(2, &truth, None, Some(80.0)).unwrap();
        let summary = eval.evaluate();
        let can = &summary.objects["can"];
        assert_eq!(can.count, 10);
        assert!((can.adds_auc - 91.0).abs() < 1e-9);
        assert!((can.add_auc - 91.0).abs() < 1e-9);
        assert_eq!(can.adds_lt_2cm, 100.0);
        assert_eq!(can.add_s_lt_0_1d, 100.0);
        let bx = &summary.objects["box"];
        assert_eq!((bx.count, bx.missed, bx.adds_auc), (1, 1, 0.0));
        assert_eq!(summary.all.count, 11);
        assert!((summary.all.adds_lt_2cm - 100.0 * 10.0 / 11.0).abs() < 1e-9);
        let bins: Vec<(usize, f64)> = summary
            .occlusion_bins
            .iter()
            .map(|b| (b.count, b.adds_lt_2cm))
            .collect();
        assert_eq!(bins, vec![(10, 100.0), (0, 0.0), (0, 0.0), (1, 0.0)]);
        eval.reset();
        assert_eq!(eval.evaluate().all.count, 0);
    }

    #[test]
    fn unknown_object_and_bad_bin_width_are_errors() {
        let mut eval = PoseEvaluator::new(vec![object(1, "can", true)], 10.0).unwrap();
        let pose = Isometry3::identity();
        assert!(eval
            .process(9, &pose, Some(&pose), None)
            .unwrap_err()
            .to_string()
            .contains("object 9"));
        assert!(PoseEvaluator::new(vec![], 0.0).is_err());
    }
}
