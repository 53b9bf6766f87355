//! The second look: after the first plan the robot observes the table again from its observe
//! posture (a fresh frame through the sensor model, the pose source again: fresh noise for
//! `noisy`), fuses the two estimates of each object by their covariances, and re-plans when
//! the fusion moved the target's estimate by more than a threshold.

use densegrasp_core::{fuse_estimates, PoseUncertainty};
use grasp::WorldObjectPose;

use super::error::ProtocolError;
use super::poses::Poses;
use super::report::{FailureReason, SecondLookRecord};
use super::table::{ChosenPlan, Observation, SimTable};

/// A plan, or why there is none (the failure the attempt reports).
type Planned = Result<ChosenPlan, (FailureReason, String)>;

/// What the second look leaves the attempt with.
pub struct SecondLook {
    /// The plan to execute, or why there is none.
    pub planned: Planned,
    /// What the look did, for the report.
    pub record: SecondLookRecord,
    /// The fused observation the grasp was re-planned against; `None` when the first plan
    /// stands.
    pub replanned_from: Option<Observation>,
    /// Seconds spent rendering the second frame and on its pose source (0 when not taken).
    pub render_s: f64,
    pub perception_s: f64,
}

/// The second look at the table for `target`, first planned as `plan` against `first`;
/// `seed` drives the new frame and noise. An estimate reported as exact would not be
/// corrected, and one the table plans as exact is not corrected, so neither is looked at
/// again.
pub fn look_again(
    table: &SimTable,
    poses: &mut Poses,
    seed: u64,
    target: u32,
    first: &Observation,
    plan: ChosenPlan,
) -> Result<SecondLook, ProtocolError> {
    let config = &table.config().second_look;
    let find = |o: &Observation| o.estimates.iter().find(|p| p.obj_id == target).copied();
    let stands = |plan, moved: Option<(f64, f64)>, seen: Option<&Observation>| SecondLook {
        planned: Ok(plan),
        record: SecondLookRecord {
            moved_m: moved.map(|m| m.0),
            turned_deg: moved.map(|m| m.1),
            replanned: false,
        },
        replanned_from: None,
        render_s: seen.map_or(0.0, |o| o.render_s),
        perception_s: seen.map_or(0.0, |o| o.perception_s),
    };
    let Some(before) =
        find(first).filter(|b| b.uncertainty != PoseUncertainty::EXACT && !table.plans_as_exact())
    else {
        return Ok(stands(plan, None, None));
    };
    let second = table.observe(poses, seed)?;
    let Some(after) = find(&second) else {
        return Ok(stands(plan, None, Some(&second)));
    };
    let moved = PoseUncertainty::error_between(&before.pose, &after.pose);
    let moved = (
        moved.fixed_rows::<3>(0).norm(),
        moved.fixed_rows::<3>(3).norm().to_degrees(),
    );
    let (corrected, _) = fuse_estimates(
        (&before.pose, &before.uncertainty),
        (&after.pose, &after.uncertainty),
    );
    let correction = PoseUncertainty::error_between(&before.pose, &corrected);
    let replanned = correction.fixed_rows::<3>(0).norm() > config.translation_threshold
        || correction.fixed_rows::<3>(3).norm().to_degrees() > config.rotation_threshold_deg;
    if !replanned {
        return Ok(stands(plan, Some(moved), Some(&second)));
    }
    let (render_s, perception_s) = (second.render_s, second.perception_s);
    let fused = Observation {
        estimates: fused_estimates(&first.estimates, &second.estimates),
        ..second
    };
    Ok(SecondLook {
        planned: table.plan(target, &fused),
        record: SecondLookRecord {
            moved_m: Some(moved.0),
            turned_deg: Some(moved.1),
            replanned: true,
        },
        replanned_from: Some(fused),
        render_s,
        perception_s,
    })
}

/// Every object of `second` fused with its estimate in `first` when there is one.
fn fused_estimates(first: &[WorldObjectPose], second: &[WorldObjectPose]) -> Vec<WorldObjectPose> {
    second
        .iter()
        .map(|b| match first.iter().find(|a| a.obj_id == b.obj_id) {
            Some(a) => {
                let (pose, uncertainty) =
                    fuse_estimates((&a.pose, &a.uncertainty), (&b.pose, &b.uncertainty));
                WorldObjectPose {
                    pose,
                    uncertainty,
                    ..*b
                }
            }
            None => *b,
        })
        .collect()
}
