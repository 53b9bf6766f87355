//! The second look: once the hand is at the pre-grasp, the robot observes the table again (a
//! fresh frame through the sensor model, the pose source again: fresh noise for `noisy`),
//! fuses the two estimates of each object by their covariances, and re-plans when the
//! target's estimate moved by more than a threshold.

use densegrasp_core::{fuse_estimates, PoseUncertainty};
use grasp::{GraspPlan, WorldObjectPose};

use super::error::ProtocolError;
use super::poses::Poses;
use super::report::{FailureReason, SecondLookRecord};
use super::table::{Observation, SimTable};

/// A plan, or why there is none (the failure the attempt reports).
type Planned = Result<GraspPlan, (FailureReason, String)>;

/// The plan to execute after the second look at the table for `target`, first planned as
/// `plan` against `first`, and what the look did; `seed` drives the new frame and noise.
pub fn look_again(
    table: &SimTable,
    poses: &mut Poses,
    seed: u64,
    target: u32,
    first: &Observation,
    plan: GraspPlan,
) -> Result<(Planned, SecondLookRecord), ProtocolError> {
    let config = &table.config().second_look;
    let second = table.observe(poses, seed)?;
    let find = |o: &Observation| o.estimates.iter().find(|p| p.obj_id == target).copied();
    let (Some(before), Some(after)) = (find(first), find(&second)) else {
        let record = SecondLookRecord {
            moved_m: None,
            turned_deg: None,
            replanned: false,
        };
        return Ok((Ok(plan), record));
    };
    let fused = fused_estimates(&first.estimates, &second.estimates);
    let corrected = fused
        .iter()
        .find(|p| p.obj_id == target)
        .map_or(after.pose, |p| p.pose);
    let moved = PoseUncertainty::error_between(&before.pose, &after.pose);
    let moved_m = moved.fixed_rows::<3>(0).norm();
    let turned_deg = moved.fixed_rows::<3>(3).norm().to_degrees();
    // What the fusion corrects decides: an estimate reported as exact is not corrected.
    let correction = PoseUncertainty::error_between(&before.pose, &corrected);
    let replanned = correction.fixed_rows::<3>(0).norm() > config.translation_threshold
        || correction.fixed_rows::<3>(3).norm().to_degrees() > config.rotation_threshold_deg;
    let record = SecondLookRecord {
        moved_m: Some(moved_m),
        turned_deg: Some(turned_deg),
        replanned,
    };
    if !replanned {
        return Ok((Ok(plan), record));
    }
    let fused = Observation {
        estimates: fused,
        ..second
    };
    Ok((table.plan(target, &fused), record))
}

/// Every object of `second` fused with its estimate in `first` when there is one.
fn fused_estimates(first: &[WorldObjectPose], second: &[WorldObjectPose]) -> Vec<WorldObjectPose> {
    second
        .iter()
        .map(|b| match first.iter().find(|a| a.obj_id == b.obj_id) {
            Some(a) => {
                let (pose, uncertainty, _) =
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
