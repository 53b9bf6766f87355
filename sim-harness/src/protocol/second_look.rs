//! The second look: after the first plan the robot observes the table again, by default from
//! the plan's pre-grasp configuration with its head turned to the target's estimate (a fresh
//! frame through the sensor model, the pose source again: fresh noise for `noisy`), fuses the
//! two estimates of each object by their covariances, and re-plans when the fusion moved the
//! target's estimate by more than a threshold.

use densegrasp_core::{fuse_estimates, PoseUncertainty};
use grasp::WorldObjectPose;
use nalgebra::Point3;

use super::config::LookFrom;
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
        find(first).filter(|b| b.uncertainty != PoseUncertainty::EXACT && !first.plans_as_exact)
    else {
        return Ok(stands(plan, None, None));
    };
    let camera = match config.from {
        LookFrom::PreGrasp => {
            let pre_grasp = &plan.plan.bodies[0].joints;
            table.camera_looking_at(pre_grasp, &Point3::from(before.pose.translation.vector))?
        }
        LookFrom::Observe => *table.world_from_camera(),
    };
    let second = table.observe_from(poses, seed, &camera)?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::Catalog;
    use crate::protocol::{JudgeKind, ProtocolConfig};
    use densegrasp_core::config::load_yaml;
    use grasp::HandModel;
    use nalgebra::Translation3;
    use robot_model::{Gripper, RobotModel};

    /// The target's first estimate 2 cm off sideways and as uncertain as that; the oracle's
    /// second look from the pre-grasp sees it where it is: the fusion moves the estimate back
    /// onto the truth, the grasp is re-planned there and holds.
    #[test]
    fn a_target_estimated_2_cm_off_is_corrected_by_a_look_from_the_pre_grasp() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../configs/protocol.yaml");
        let mut config = load_yaml::<ProtocolConfig>(std::path::Path::new(path)).unwrap();
        config.judge.kind = JudgeKind::Analytic;
        assert_eq!(config.second_look.from, LookFrom::PreGrasp);
        let (robot, gripper) = (RobotModel::hsrb(), Gripper::hsrb());
        let hand = HandModel::new(&gripper).unwrap();
        let catalog = Catalog::builtin().unwrap();
        let mut table = SimTable::new(config, catalog, &robot, &gripper, &hand).unwrap();
        let scene = table.builder().protocol_layout(11, 12).unwrap();
        table.lay(scene).unwrap();
        let target = table.remaining()[0].clone();
        let truth = target.world_from_object;
        let mut poses = Poses::Oracle;
        let mut first = table.observe(&mut poses, 1).unwrap();
        let estimate = first
            .estimates
            .iter_mut()
            .find(|e| e.obj_id == target.obj_id)
            .unwrap();
        estimate.pose = Translation3::new(0.0, 0.02, 0.0) * estimate.pose;
        estimate.uncertainty = PoseUncertainty::isotropic(0.02, 5f64.to_radians());
        let shifted = Point3::from(estimate.pose.translation.vector);
        let plan = table.plan(target.obj_id, &first).unwrap();
        let pre_grasp = plan.plan.bodies[0].joints.clone();

        let look = look_again(&table, &mut poses, 2, target.obj_id, &first, plan).unwrap();
        assert!(look.record.replanned, "{:?}", look.record);
        assert!((look.record.moved_m.unwrap() - 0.02).abs() < 1e-9);
        let fused = look.replanned_from.unwrap();
        let corrected = fused
            .estimates
            .iter()
            .find(|e| e.obj_id == target.obj_id)
            .unwrap();
        // Variances 4e-4 and the oracle's 1e-6 m²: the fusion keeps 1/401 of the 2 cm.
        let left = (corrected.pose.translation.vector - truth.translation.vector).norm();
        assert!(left < 1e-4, "{left} m off after the fusion");
        // The second frame came from the pre-grasp, the head turned to the first estimate:
        // the true object lies within the shift's angle of the optical axis.
        let camera = table.camera_looking_at(&pre_grasp, &shifted).unwrap();
        assert_eq!(fused.world_from_camera, camera);
        let moved = camera.translation.vector - table.world_from_camera().translation.vector;
        assert!(moved.norm() > 0.05, "the head moved {moved:?}");
        let seen = camera.inverse() * Point3::from(truth.translation.vector);
        let off = (seen.x.hypot(seen.y) / seen.z).atan();
        assert!(
            off < (0.02 / seen.z).atan() + 1e-6,
            "{off} rad off the axis"
        );
        let replanned = look.planned.unwrap();
        let verdict = table.execute(&replanned.plan).verdict;
        assert_eq!(verdict.failure, None);
    }
}
