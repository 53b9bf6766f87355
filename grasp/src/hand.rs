//! robot-model's gripper as the planner queries it: palm and finger shapes at an opening,
//! sampled once on a fine grid of openings because each gripper query solves the finger
//! kinematics afresh.

use nalgebra::{Isometry3, Matrix3, Rotation3, UnitQuaternion, Vector3};
use robot_model::Gripper;

use crate::error::{GraspError, Result};
use crate::obstacles::HandPart;

/// Openings are sampled this finely (metres); a query takes the next wider sample, so the
/// open hand is never checked narrower than it is.
const OPENING_STEP: f64 = 0.001;

struct HandSample {
    opening: f64,
    parts: Vec<HandPart>,
    /// Each finger's shapes (palm frame), the first finger's at −closing.
    fingers: [Vec<HandPart>; 2],
    /// Each finger's pad shapes (palm frame), the first finger's at −closing.
    pads: [Vec<HandPart>; 2],
    /// How far the pads' middle reaches along the approach beyond the palm origin.
    pad_depth: f64,
}

/// robot-model's [`Gripper`] sampled every 1 mm of opening: the hand's shapes placed for
/// collision checks, the palm pose for a grasp frame, the opening range and force limit.
pub struct HandModel<'g> {
    gripper: &'g Gripper,
    samples: Vec<HandSample>,
    range: (f64, f64),
}

impl<'g> HandModel<'g> {
    /// Samples `gripper` over its opening range; an error when the range is not a finite,
    /// non-empty interval of non-negative openings or the gripper cannot evaluate a sample.
    pub fn new(gripper: &'g Gripper) -> Result<Self> {
        let range = gripper.opening_range();
        let (lo, hi) = range;
        if !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo < hi) {
            return Err(GraspError::invalid(
                "gripper.opening_range",
                format!("({lo}, {hi}) is not a range of openings"),
            ));
        }
        let count = ((hi - lo) / OPENING_STEP).ceil() as usize;
        let samples = (0..=count)
            .map(|k| {
                let opening = (lo + k as f64 * OPENING_STEP).min(hi);
                let bad = |e: robot_model::RobotModelError| {
                    GraspError::invalid("gripper", format!("at opening {opening:.4} m: {e}"))
                };
                let hand = gripper.hand_shapes(opening).map_err(bad)?;
                Ok(HandSample {
                    opening,
                    parts: gripper.shapes(opening).map_err(bad)?,
                    fingers: hand.fingers,
                    pads: hand.pads,
                    pad_depth: gripper.pad_depth(opening).map_err(bad)?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            gripper,
            samples,
            range,
        })
    }

    /// The sampled gripper, for exact queries between the samples (e.g. motor angles).
    pub fn gripper(&self) -> &Gripper {
        self.gripper
    }

    /// Smallest and largest fingertip distance, metres.
    pub fn opening_range(&self) -> (f64, f64) {
        self.range
    }

    /// Largest squeezing force of the fingers, newtons.
    pub fn max_grip_force(&self) -> f64 {
        Gripper::MAX_GRIP_FORCE
    }

    fn sample(&self, opening: f64) -> &HandSample {
        let k = ((opening - self.range.0) / OPENING_STEP).ceil().max(0.0) as usize;
        &self.samples[k.min(self.samples.len() - 1)]
    }

    /// The sampled opening used for `opening` (the next wider one).
    pub fn sampled_opening(&self, opening: f64) -> f64 {
        self.sample(opening).opening
    }

    /// Palm and finger shapes placed with the palm at `palm` (world), fingers `opening` apart.
    pub fn place(&self, opening: f64, palm: &Isometry3<f64>) -> Vec<HandPart> {
        placed(&self.sample(opening).parts, palm)
    }

    /// The hand as it comes in, the palm at `palm` (world): open to `opening`, and its
    /// fingers also in their posture at `width` set back to the opening (where the pads start
    /// closing from, [`Self::place_pads`]).
    pub fn place_approaching(
        &self,
        opening: f64,
        width: f64,
        palm: &Isometry3<f64>,
    ) -> Vec<HandPart> {
        let mut parts = self.place(opening, palm);
        parts.extend(
            self.place_fingers(opening, width, palm)
                .into_iter()
                .flatten(),
        );
        parts
    }

    /// Each finger's pad shapes as they close from `opening` onto an object about `width`
    /// wide, the palm at `palm` (world); the first finger's (at −closing) first. The pads
    /// have their posture at `width` (the HSR's fingers swing on an arc: open wide, the pads
    /// ride higher than where they meet the object), set back along the closing axis by half
    /// the difference, so that closing straight in brings them to it.
    pub fn place_pads(
        &self,
        opening: f64,
        width: f64,
        palm: &Isometry3<f64>,
    ) -> [Vec<HandPart>; 2] {
        self.closing_posture(&self.sample(width.min(opening)).pads, opening, width, palm)
    }

    /// Each finger's shapes as [`Self::place_pads`] places the pads: in their posture at
    /// `width`, set back to `opening`. Where the closing axis is not level this reaches lower
    /// than the open or the closed hand.
    fn place_fingers(&self, opening: f64, width: f64, palm: &Isometry3<f64>) -> [Vec<HandPart>; 2] {
        self.closing_posture(
            &self.sample(width.min(opening)).fingers,
            opening,
            width,
            palm,
        )
    }

    /// `parts` of each finger (palm frame, posture at `width`) set back to `opening`
    /// ([`Gripper::closing_set_back`]), with the palm at `palm`.
    fn closing_posture(
        &self,
        parts: &[Vec<HandPart>; 2],
        opening: f64,
        width: f64,
        palm: &Isometry3<f64>,
    ) -> [Vec<HandPart>; 2] {
        let set_back = Gripper::closing_set_back(opening, width);
        [0, 1].map(|f| placed(&parts[f], &(palm * set_back[f])))
    }

    /// The palm pose in the grasp frame (x = closing, z = approach, origin between the pads'
    /// middles) when the fingers close to `width` at that origin.
    pub fn palm_in_grasp_frame(&self, width: f64) -> Isometry3<f64> {
        let c = Gripper::closing_axis();
        let a = Gripper::approach_axis();
        // Rows: the palm-frame images of the grasp frame's x, y, z.
        let rows = Matrix3::from_rows(&[c.transpose(), a.cross(&c).transpose(), a.transpose()]);
        let rotation =
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rows));
        let pad_centre: Vector3<f64> = a * self.sample(width).pad_depth;
        Isometry3::from_parts((-(rotation * pad_centre)).into(), rotation)
    }

    /// Largest distance from the pad midpoint to any hand part at the widest opening.
    pub fn radius(&self) -> f64 {
        let widest = &self.samples[self.samples.len() - 1];
        let centre = Gripper::approach_axis() * widest.pad_depth;
        widest
            .parts
            .iter()
            .map(|(s, p)| {
                (p.translation.vector - centre).norm() + s.compute_local_bounding_sphere().radius
            })
            .fold(0.0, f64::max)
    }
}

/// `parts` (palm frame) moved with the palm to `palm`.
fn placed(parts: &[HandPart], palm: &Isometry3<f64>) -> Vec<HandPart> {
    parts
        .iter()
        .map(|(shape, pose)| (shape.clone(), palm * pose))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    #[test]
    fn palm_placement_puts_the_pads_middle_at_the_grasp_centre() {
        let gripper = Gripper::hsrb();
        let hand = HandModel::new(&gripper).unwrap();
        let (lo, hi) = hand.opening_range();
        assert!(
            lo >= 0.0 && hi > 0.1 && hi < 0.2,
            "HSR opens about 0.13 m: {lo}..{hi}"
        );
        let width = 0.06;
        let t = hand.palm_in_grasp_frame(width);
        // Palm closing axis → grasp x, approach → grasp z, pads' middle → origin.
        assert!((t * Gripper::closing_axis() - Vector3::x()).norm() < 1e-12);
        assert!((t * Gripper::approach_axis() - Vector3::z()).norm() < 1e-12);
        let depth = gripper.pad_depth(hand.sampled_opening(width)).unwrap();
        let tip = gripper
            .fingertip_depth(hand.sampled_opening(width))
            .unwrap();
        assert!(
            (0.015..0.035).contains(&(tip - depth)),
            "HSR pads are 43 mm long, their middle about 25 mm short of the tips: {depth} {tip}"
        );
        assert!(
            (t * Point3::from(Gripper::approach_axis() * depth))
                .coords
                .norm()
                < 1e-12
        );
        // A query never gets a narrower hand than it asked for, and at most one step wider.
        for w in [0.0, 0.0404, 0.1, hi] {
            let s = hand.sampled_opening(w);
            assert!(
                s >= w.min(hi) - 1e-12 && s <= w + OPENING_STEP + 1e-12,
                "{w} → {s}"
            );
        }
    }
}
