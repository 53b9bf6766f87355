//! Which object each mask shows, when the depth's regions are tried as objects beside the
//! network's own masks. The network's class probabilities over a mask say which object it
//! is; the depth fit and the mask's support say whether the object is really there. A region
//! goes to the object the network favours most among those the depth confirms.

use crate::runtime::detection::Detection;
use crate::runtime::not_found::NotFound;
use crate::runtime::regions::RegionConfig;

/// One detection per candidate mask: the first `objects` from the network's masks, one per
/// manifest object in order; the rest from region proposals.
pub(crate) struct Candidates {
    pub detections: Vec<Detection>,
    /// Each candidate's mask (`None` where there was none to estimate on).
    pub masks: Vec<Option<Vec<bool>>>,
    /// Each candidate's mean class probability of its object over its mask.
    pub network_say: Vec<f64>,
    /// Each candidate's share of model points behind the frame's removed planes at its pose
    /// (`Regions::share_behind_surfaces`).
    pub behind_surfaces: Vec<f64>,
    /// The proposal each candidate's mask is (every candidate past the first `objects`, and a
    /// network mask that a region replaced).
    pub proposal: Vec<Option<usize>>,
    pub objects: usize,
}

impl Candidates {
    /// One detection per object. The confirmed candidates (found by the depth fit, the mask
    /// showing at least `min_support` of the fitted model, at most `max_share_behind_surfaces`
    /// of the model through the table or a wall; a proposal's object also given at least
    /// `min_class_probability` by the network, or `min_class_probability_alone` where it is
    /// the only one of several objects tried there that the depth confirms) are taken in order of the network's say, each
    /// unless its object is taken or its mask mostly overlaps a taken one. An object with no
    /// candidate taken keeps its own mask's detection, as not found: the depth fit's refusal,
    /// too little support, or its pixels taken by another object.
    pub fn decide(self, config: &RegionConfig) -> Vec<Detection> {
        let Self {
            detections,
            masks,
            network_say,
            behind_surfaces,
            proposal,
            objects,
        } = self;
        let ids: Vec<u32> = detections[..objects].iter().map(|d| d.obj_id).collect();
        let class_of = |d: &Detection| ids.iter().position(|&id| id == d.obj_id).unwrap_or(0);
        let geometric: Vec<Result<(), NotFound>> = detections
            .iter()
            .enumerate()
            .map(|(k, d)| {
                let found = d.result.as_ref().map_err(Clone::clone)?;
                let support = found.mask_support.unwrap_or(1.0);
                if support < config.min_support {
                    return Err(NotFound::MaskShowsTooLittle {
                        support,
                        min_support: config.min_support,
                    });
                }
                if behind_surfaces[k] > config.max_share_behind_surfaces {
                    return Err(NotFound::ThroughASurface {
                        share: behind_surfaces[k],
                    });
                }
                Ok(())
            })
            .collect();
        // Per proposal, the objects tried on it and those the depth confirms there.
        let mut on: std::collections::HashMap<usize, (usize, usize)> = Default::default();
        for (k, g) in geometric.iter().enumerate() {
            if let Some(p) = proposal[k] {
                let (tried, confirmed) = on.entry(p).or_default();
                *tried += 1;
                *confirmed += usize::from(g.is_ok());
            }
        }
        let verdicts: Vec<Result<(), NotFound>> = geometric
            .into_iter()
            .enumerate()
            .map(|(k, g)| {
                g?;
                let Some(p) = proposal[k].filter(|_| k >= objects) else {
                    return Ok(());
                };
                let say = network_say[k];
                // The geometry told it from the others: one of several tried.
                let alone = on[&p] == (on[&p].0.max(2), 1);
                if say >= config.min_class_probability
                    || (alone && say >= config.min_class_probability_alone)
                {
                    Ok(())
                } else {
                    Err(NotFound::NetworkDisagrees { probability: say })
                }
            })
            .collect();
        for (k, d) in detections.iter().enumerate() {
            tracing::debug!(
                candidate = k,
                object = %d.name,
                from = if k < objects { "network mask" } else { "region" },
                pixels = d.mask_pixels,
                network = network_say[k],
                fit = ?d.depth_fit_score(),
                support = ?d.estimated().and_then(|f| f.mask_support),
                behind = behind_surfaces[k],
                confirmed = verdicts[k].is_ok(),
                "detection candidate"
            );
        }
        let mut order: Vec<usize> = (0..detections.len())
            .filter(|&k| verdicts[k].is_ok())
            .collect();
        order.sort_by(|&a, &b| network_say[b].total_cmp(&network_say[a]).then(a.cmp(&b)));
        let mut chosen: Vec<Option<usize>> = vec![None; objects];
        let mut taken: Vec<usize> = Vec::new();
        let mut lost_to: Vec<Option<usize>> = vec![None; detections.len()];
        for k in order {
            let class = class_of(&detections[k]);
            if chosen[class].is_some() {
                continue;
            }
            if let Some(&w) = taken.iter().find(|&&w| {
                let sizes = (detections[k].mask_pixels, detections[w].mask_pixels);
                mostly_overlap(&masks[k], &masks[w], sizes)
            }) {
                lost_to[k] = Some(w);
                continue;
            }
            chosen[class] = Some(k);
            taken.push(k);
        }
        // An object none of whose candidates is taken: its own mask's detection, refused where
        // another object took that mask or a check failed; without a pose from a mask of its
        // own, the proposal the network favoured most among those the checks refused, with the
        // check's reason.
        let mut outcome: Vec<(usize, Option<NotFound>)> = (0..objects)
            .map(|c| match (chosen[c], lost_to[c]) {
                (Some(k), _) => (k, None),
                (None, Some(w)) => (
                    c,
                    Some(NotFound::ExplainedByAnother {
                        name: detections[w].name.clone(),
                        probability: network_say[w],
                    }),
                ),
                (None, None) if detections[c].result.is_ok() => (c, verdicts[c].clone().err()),
                (None, None) => (objects..detections.len())
                    .filter(|&k| class_of(&detections[k]) == c && detections[k].result.is_ok())
                    .filter_map(|k| verdicts[k].clone().err().map(|reason| (k, reason)))
                    .max_by(|a, b| {
                        network_say[a.0]
                            .total_cmp(&network_say[b.0])
                            .then(b.0.cmp(&a.0))
                    })
                    .map_or((c, None), |(k, reason)| (k, Some(reason))),
            })
            .collect();
        let mut slots: Vec<Option<Detection>> = detections.into_iter().map(Some).collect();
        outcome
            .iter_mut()
            .map(|(k, reason)| {
                let mut detection = slots[*k].take().expect("each object takes one detection");
                if let Some(reason) = reason.take() {
                    detection.rejected = detection.result.ok();
                    detection.result = Err(reason);
                }
                detection
            })
            .collect()
    }
}

/// Whether the two masks (of `pixels_a` and `pixels_b` pixels) share more than half of the
/// smaller one's pixels.
fn mostly_overlap(
    a: &Option<Vec<bool>>,
    b: &Option<Vec<bool>>,
    (pixels_a, pixels_b): (usize, usize),
) -> bool {
    let (Some(a), Some(b)) = (a, b) else {
        return false;
    };
    let shared = a.iter().zip(b).filter(|(x, y)| **x && **y).count();
    2 * shared > pixels_a.min(pixels_b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runtime::detection::FoundPose;
    use crate::runtime::preprocess::{CropWindow, ObjectInput};
    use densegrasp_core::{ObjectPose, PoseUncertainty};
    use nalgebra::{Isometry3, Translation3};

    const OBJECTS: [(u32, &str); 3] = [(1, "can"), (2, "bottle"), (3, "banana")];

    /// A candidate of object `id`, found by the depth fit with `support` at x = `x` m.
    fn found(id: u32, x: f64, support: f64) -> Detection {
        let pose = Isometry3::from_parts(Translation3::new(x, 0.0, 1.0), Default::default());
        let window = CropWindow {
            x0: 0.0,
            y0: 0.0,
            side: 1.0,
            size: 1,
        };
        let found = FoundPose {
            pose: ObjectPose::new(id, pose, 0.5).unwrap(),
            per_pixel: pose,
            iterations: Vec::new(),
            depth_fit_score: Some(0.003),
            mask_support: Some(support),
            uncertainty: PoseUncertainty::EXACT,
            input: ObjectInput {
                window,
                crop: Vec::new(),
                points: Vec::new(),
                choose: Vec::new(),
                valid_pixels: 0,
            },
        };
        Detection {
            obj_id: id,
            name: OBJECTS[id as usize - 1].1.to_string(),
            mask_pixels: 4,
            result: Ok(found),
            rejected: None,
        }
    }

    fn missing(id: u32) -> Detection {
        Detection {
            obj_id: id,
            name: OBJECTS[id as usize - 1].1.to_string(),
            mask_pixels: 0,
            result: Err(NotFound::NotSegmented),
            rejected: None,
        }
    }

    /// A mask of pixels `from..to` of 12.
    fn mask(from: usize, to: usize) -> Option<Vec<bool>> {
        Some((0..12).map(|i| (from..to).contains(&i)).collect())
    }

    fn x_of(d: &Detection) -> Option<f64> {
        d.result.as_ref().ok().map(|f| f.pose.pose.translation.x)
    }

    #[test]
    fn the_network_names_a_region_and_the_geometry_alone_can_name_one_it_does_not() {
        // The can's network mask (0..4) also holds the bottle's best proposal; region 4..8 is
        // the can by the network; region 8..12 fits only the banana of the two tried there.
        let candidates = Candidates {
            detections: vec![
                found(1, 0.0, 0.9),
                missing(2),
                missing(3),
                found(2, 0.1, 0.9), // bottle on the can's mask, network 0.1
                found(1, 0.2, 0.9), // can on region 4..8, network 0.6
                found(3, 0.3, 0.8), // banana on region 8..12, network 0.03, the only fit
                {
                    let mut d = found(2, 0.4, 0.9); // bottle there: refused by the fit
                    d.rejected = d.result.clone().ok();
                    d.result = Err(NotFound::RejectedByDepthFit {
                        score: 0.009,
                        limit: 0.007,
                    });
                    d
                },
            ],
            masks: vec![
                mask(0, 4),
                None,
                None,
                mask(0, 4),
                mask(4, 8),
                mask(8, 12),
                mask(8, 12),
            ],
            network_say: vec![0.4, 0.0, 0.0, 0.1, 0.6, 0.03, 0.3],
            behind_surfaces: vec![0.0; 7],
            proposal: vec![Some(0), None, None, Some(0), Some(1), Some(2), Some(2)],
            objects: 3,
        };
        let decided = candidates.decide(&RegionConfig::default());
        assert_eq!(decided.len(), 3);
        // The can goes to the region the network favours it on most.
        assert_eq!(x_of(&decided[0]), Some(0.2));
        // The bottle's only confirmed candidate has too little of the network's say (0.1 <
        // 0.2) and is not alone on its region (the can's mask is confirmed there too).
        assert!(
            matches!(
                decided[1].result,
                Err(NotFound::NetworkDisagrees { probability }) if probability == 0.1
            ),
            "{:?}",
            decided[1].result
        );
        // The banana: the one object of two tried that the depth confirms on its region.
        assert_eq!(x_of(&decided[2]), Some(0.3));
    }

    #[test]
    fn an_object_whose_mask_another_takes_or_whose_region_fails_a_check_says_why() {
        let config = RegionConfig::default();
        // The can's mask (0..6) is mostly the bottle's region (0..4), which the network gives
        // to the bottle; the banana has no mask of its own and one region (8..12).
        let run = |support: f64, behind: f64| {
            Candidates {
                detections: vec![
                    found(1, 0.0, 0.9),
                    missing(2),
                    missing(3),
                    found(2, 0.1, 0.9),
                    found(3, 0.3, support),
                ],
                masks: vec![mask(0, 6), None, None, mask(0, 4), mask(8, 12)],
                network_say: vec![0.3, 0.0, 0.0, 0.7, 0.6],
                behind_surfaces: vec![0.0, 0.0, 0.0, 0.0, behind],
                proposal: vec![None, None, None, Some(0), Some(1)],
                objects: 3,
            }
            .decide(&config)
        };
        let decided = run(0.9, 0.0);
        assert_eq!(x_of(&decided[1]), Some(0.1));
        match &decided[0].result {
            Err(NotFound::ExplainedByAnother { name, probability }) => {
                assert_eq!(name, "bottle");
                assert_eq!(*probability, 0.7);
            }
            other => panic!("{other:?}"),
        }
        assert!(decided[0].rejected.is_some(), "the refused pose is kept");
        assert_eq!(x_of(&decided[2]), Some(0.3));
        // The banana's region showing too little of it, or the pose through the table: not
        // found, with that check's reason and the refused pose.
        let low = run(0.3, 0.0);
        assert!(matches!(
            low[2].result,
            Err(NotFound::MaskShowsTooLittle { support, .. }) if support == 0.3
        ));
        assert!(low[2].rejected.is_some());
        let through = run(0.9, 0.5);
        assert!(matches!(
            through[2].result,
            Err(NotFound::ThroughASurface { share }) if share == 0.5
        ));
        // The network's own mask that shows too little of its fitted model: refused too.
        let alone = Candidates {
            detections: vec![found(1, 0.0, 0.3), missing(2), missing(3)],
            masks: vec![mask(0, 6), None, None],
            network_say: vec![0.9, 0.0, 0.0],
            behind_surfaces: vec![0.0; 3],
            proposal: vec![None; 3],
            objects: 3,
        }
        .decide(&config);
        assert!(matches!(
            alone[0].result,
            Err(NotFound::MaskShowsTooLittle { .. })
        ));
        assert!(alone[0].rejected.is_some());
    }
}
