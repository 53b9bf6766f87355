//! Grasp candidates around the closing axes: approach directions across each closing
//! axis (side to top-down to side), offsets along the long axis, depths, hand flips; for a
//! local section's closing axis the same around the section's centroid.

use nalgebra::{Isometry3, Point3, Rotation3, Unit, UnitQuaternion, Vector3};

use crate::closing::{any_perpendicular, ClosingTier};
use crate::config::CandidateConfig;
use crate::model::PreparedModel;
use crate::obb::range;
use crate::sections::{Section, SectionAxis};

/// One grasp to check: where the pads' midpoint goes and how the hand is turned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Candidate {
    /// Number of the candidate within its object's [`PlanReport`](crate::PlanReport), in
    /// generation order across the tiers; equal scores rank the lower id first.
    pub id: usize,
    /// Index of the closing tier: the whole-object tiers first (0 = the paper's narrowest
    /// axis), then the local-section tiers (narrowest across the body, then across that).
    pub tier: usize,
    /// World direction from the first finger to the second.
    pub closing: Unit<Vector3<f64>>,
    /// World direction the hand moves in to grasp.
    pub approach: Unit<Vector3<f64>>,
    /// World point midway between the finger pads at the grasp.
    pub centre: Point3<f64>,
    /// The object's width along the closing axis, metres.
    pub extent: f64,
}

impl Candidate {
    /// The grasp frame: x = closing, z = approach, origin = pad midpoint.
    pub fn frame(&self) -> Isometry3<f64> {
        let x = self.closing.into_inner();
        let z = self.approach.into_inner();
        let rotation = Rotation3::from_basis_unchecked(&[x, z.cross(&x), z]);
        Isometry3::from_parts(
            self.centre.coords.into(),
            UnitQuaternion::from_rotation_matrix(&rotation),
        )
    }
}

/// Approach directions across `closing`: from horizontal over the most downward one to the
/// other horizontal; a full circle of horizontal ones when the closing axis is vertical.
pub fn approach_directions(closing: &Vector3<f64>, steps: usize) -> Vec<Unit<Vector3<f64>>> {
    let down = -Vector3::z();
    let in_plane = down - closing * closing.dot(&down);
    let (most_down, full_circle) = match in_plane.try_normalize(1e-6) {
        Some(d) => (d, false),
        None => (any_perpendicular(closing), true),
    };
    let side = closing.cross(&most_down);
    (0..steps)
        .map(|k| {
            let theta = if full_circle {
                std::f64::consts::TAU * k as f64 / steps as f64
            } else if steps == 1 {
                std::f64::consts::FRAC_PI_2
            } else {
                std::f64::consts::PI * k as f64 / (steps - 1) as f64
            };
            Unit::new_normalize(side * theta.cos() + most_down * theta.sin())
        })
        .collect()
}

/// Half-width of the slab of model points that gives a candidate its local cross-section,
/// as a fraction of the model's length along the long axis.
const SLAB_HALF_WIDTH: f64 = 0.1;

/// Grasp centres along the long axis closer than this are the same, metres.
const COINCIDENT: f64 = 1e-3;

/// All candidates of one tier, numbered from `first_id`. Each centre sits in the local
/// cross-section of the model at its offset along the long axis (the slab of model points
/// around it), so a curved object is gripped where it is, not at its box centre in the
/// empty space inside its arc; a slab holding no points (a box's sparse corners) falls
/// back to the whole model's extents.
pub fn tier_candidates(
    model: &PreparedModel,
    pose: &Isometry3<f64>,
    tier_index: usize,
    tier: &ClosingTier,
    config: &CandidateConfig,
    first_id: usize,
) -> Vec<Candidate> {
    let to_model = pose.rotation.inverse();
    let points = &model.model.mesh.positions;
    let mut out = Vec::new();
    for closing in &tier.directions {
        for approach in approach_directions(closing, config.approach_steps) {
            let long = closing.cross(&approach);
            // The axes (closing, long, approach) in the model frame.
            let axes = [closing.into_inner(), long, approach.into_inner()].map(|d| to_model * d);
            let projected: Vec<[f64; 3]> = points
                .iter()
                .map(|p| axes.map(|d| p.coords.dot(&d)))
                .collect();
            let span = |k: usize| range(projected.iter().map(|q| q[k]));
            let (l_lo, l_hi) = span(1);
            let half_slab = SLAB_HALF_WIDTH * (l_hi - l_lo);
            let mut along_long: Vec<f64> = config
                .long_axis_offsets
                .iter()
                .map(|offset| 0.5 * (l_lo + l_hi) + offset * 0.5 * (l_hi - l_lo))
                .collect();
            let com = model.centre_of_mass.coords.dot(&axes[1]);
            if config.through_centre_of_mass
                && along_long.iter().all(|l| (l - com).abs() > COINCIDENT)
            {
                along_long.push(com);
            }
            for along_l in along_long {
                let slab = || {
                    projected
                        .iter()
                        .filter(move |q| (q[1] - along_l).abs() <= half_slab)
                };
                let ((c_lo, c_hi), (a_lo, a_hi)) = match slab().next() {
                    Some(_) => (range(slab().map(|q| q[0])), range(slab().map(|q| q[2]))),
                    None => (span(0), span(2)),
                };
                for &depth in &config.depth_offsets {
                    let along_c = 0.5 * (c_lo + c_hi);
                    let along_a = 0.5 * (a_lo + a_hi) - depth;
                    let centre_model = axes[0] * along_c + axes[1] * along_l + axes[2] * along_a;
                    let centre = pose * Point3::from(centre_model);
                    push_flipped(
                        &mut out,
                        first_id,
                        hand_flips(config),
                        Candidate {
                            id: 0,
                            tier: tier_index,
                            closing: *closing,
                            approach,
                            centre,
                            extent: c_hi - c_lo,
                        },
                    );
                }
            }
        }
    }
    out
}

/// All candidates of one local-section tier, numbered from `first_id`: per section the
/// closing directions of `axis`, approach directions across each, depths and flips. The
/// centre lies at the section's centroid along the body and midway across the section's
/// samples along the closing axis and the approach (less the depth), so the open fingers
/// clear both sides; `extent` is the section's width along the closing axis.
pub fn section_candidates(
    pose: &Isometry3<f64>,
    tier_index: usize,
    sections: &[Section],
    axis: SectionAxis,
    config: &CandidateConfig,
    first_id: usize,
) -> Vec<Candidate> {
    let to_model = pose.rotation.inverse();
    let mut out = Vec::new();
    for section in sections {
        for closing_model in section.directions(axis, &pose.rotation, config.roll_steps) {
            let closing = Unit::new_normalize(pose.rotation * closing_model);
            let closing_model = closing_model.normalize();
            let (c_lo, c_hi) = section.range_along(&closing_model);
            let across = 0.5 * (c_lo + c_hi) - section.centroid.coords.dot(&closing_model);
            for approach in approach_directions(&closing, config.approach_steps) {
                let approach_model = to_model * approach.into_inner();
                let (a_lo, a_hi) = section.range_along(&approach_model);
                let mid = 0.5 * (a_lo + a_hi) - section.centroid.coords.dot(&approach_model);
                for &depth in &config.depth_offsets {
                    let centre_model =
                        section.centroid + closing_model * across + approach_model * (mid - depth);
                    let centre = pose * centre_model;
                    push_flipped(
                        &mut out,
                        first_id,
                        hand_flips(config),
                        Candidate {
                            id: 0,
                            tier: tier_index,
                            closing,
                            approach,
                            centre,
                            extent: c_hi - c_lo,
                        },
                    );
                }
            }
        }
    }
    out
}

/// The closing signs a candidate is tried with: both hand orientations, or the first only.
fn hand_flips(config: &CandidateConfig) -> &'static [f64] {
    if config.hand_flips {
        &[1.0, -1.0]
    } else {
        &[1.0]
    }
}

/// Pushes `candidate` once per closing sign of `flips`, numbered on from `first_id`.
fn push_flipped(out: &mut Vec<Candidate>, first_id: usize, flips: &[f64], candidate: Candidate) {
    for &sign in flips {
        out.push(Candidate {
            id: first_id + out.len(),
            closing: Unit::new_unchecked(candidate.closing.into_inner() * sign),
            ..candidate
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn approaches_are_across_the_closing_axis_and_never_upward() {
        for closing in [Vector3::x(), Vector3::new(0.3, 0.2, 0.5).normalize()] {
            let dirs = approach_directions(&closing, 7);
            assert_eq!(dirs.len(), 7);
            for a in &dirs {
                assert!(a.dot(&closing).abs() < 1e-12);
                assert!(a.z <= 1e-12, "upward approach {a:?}");
            }
            // The middle sample is the most downward direction across the axis.
            let best = dirs.iter().map(|a| -a.z).fold(f64::MIN, f64::max);
            assert!((-dirs[3].z - best).abs() < 1e-12);
        }
        assert!((approach_directions(&Vector3::x(), 7)[3].z + 1.0).abs() < 1e-12);
        for a in approach_directions(&Vector3::z(), 8) {
            assert!(
                a.z.abs() < 1e-12,
                "vertical closing allows only horizontal approaches"
            );
        }
    }

    #[test]
    fn grasp_frame_maps_axes() {
        let c = Candidate {
            id: 0,
            tier: 0,
            closing: Vector3::y_axis(),
            approach: -Vector3::z_axis(),
            centre: Point3::new(0.1, 0.2, 0.3),
            extent: 0.05,
        };
        let f = c.frame();
        assert!((f * Vector3::x() - Vector3::y()).norm() < 1e-12);
        assert!((f * Vector3::z() + Vector3::z()).norm() < 1e-12);
        assert!((f * Point3::origin() - c.centre).norm() < 1e-12);
    }
}
