//! `sim` mode: the pick pipeline over the simulated table of sim-harness
//! ([`sim_harness::protocol::SimTable`], the protocol runner's table).
//!
//! Perceive renders the head camera's measured frame of what is on the table and takes the
//! target's pose from the configured source (true poses, noisy true poses, or DenseFusion on
//! the frame); plan runs the grasp planner (whole-body IK) against the estimates and the
//! frame's cloud; approach runs the grasp-success judge against the TRUE poses, and each motion
//! step and verify report the judge's failure where it physically happens. A picked object
//! leaves the table; once it is empty the next configuration is drawn.

use std::time::SystemTime;

use densegrasp_core::mix;
use ros2_client::{Node, Publisher};
use sim_harness::catalog::Catalog;
use sim_harness::protocol::{
    observe_posture, FailureReason, Observation, Poses, ProtocolConfig, SimTable, Verdict,
};

use super::codes::{ErrorCode, Stage};
use super::config::SimConfig;
use super::error::ServeError;
use super::hsr::{hsr, joint_motion};
use super::msgs::{Header, Pose, PoseStamped};
use super::pipeline::{
    Detection, Detections, GraspPlan, MotionStep, Perceived, Perception, PickPipeline, StageError,
    StageResult, Target,
};
use super::topics::{output_qos, topic};

/// The names of the catalog's grasp objects: what goals may ask for.
pub fn grasp_object_names(catalog: &Catalog) -> Vec<String> {
    catalog.objects.iter().map(|m| m.name.clone()).collect()
}

/// Configurations skipped in a row before drawing gives up.
const MAX_SKIPPED: usize = 8;

/// What the last perceive saw of the target.
struct Seen {
    obj_id: u32,
    observation: Observation,
    /// ADD-S of the estimate against the truth, metres: the simulation knows it.
    pose_error: Option<f64>,
}

pub struct SimPipeline {
    table: SimTable<'static>,
    /// Where each look's estimated poses go, in `camera_frame`.
    poses_out: Option<(Publisher<PoseStamped>, String)>,
    poses: Poses,
    object_names: Vec<String>,
    seed: u64,
    /// Configuration numbers tried so far; the one on the table is the last that fit.
    drawn: u64,
    /// Looks at the current configuration (each one's sensor noise differs).
    looks: u64,
    seen: Option<Seen>,
    planned: Option<grasp::GraspPlan>,
    verdict: Option<Verdict>,
}

/// A world source could not be built: a config file, the object catalog, the model folder.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct WorldError(String);

impl WorldError {
    pub fn new(message: impl Into<String>) -> Self {
        WorldError(message.into())
    }
}

impl SimPipeline {
    /// The table of `protocol` (its camera, objects, table, sensor, posture, planner, judge)
    /// with the pose source and seed of `sim`; relative paths are taken from `base`.
    pub fn new(
        sim: &SimConfig,
        protocol: ProtocolConfig,
        base: &std::path::Path,
    ) -> Result<Self, WorldError> {
        let error =
            |what: &str, e: &dyn std::fmt::Display| WorldError(format!("sim mode: {what}: {e}"));
        let catalog = Catalog::from_config(&protocol.objects, base)
            .map_err(|e| error("the object catalog", &e))?;
        let poses = Poses::from_kind(
            sim.poses,
            protocol.noise,
            &base.join(&sim.models),
            protocol.runtime(),
        )
        .map_err(|e| error("world.models", &e))?;
        let hsr = hsr().map_err(|e| error("the HSR hand model", &e))?;
        let object_names = grasp_object_names(&catalog);
        let table = SimTable::new(protocol, catalog, hsr.robot, hsr.gripper, hsr.hand)
            .map_err(|e| error("the simulated table", &e))?;
        Ok(SimPipeline {
            table,
            poses_out: None,
            poses,
            object_names,
            seed: sim.seed,
            drawn: 0,
            looks: 0,
            seen: None,
            planned: None,
            verdict: None,
        })
    }

    /// Publishes every estimated pose of each look on `sim.pose_topic` of `node`, in
    /// `camera_frame`.
    pub fn publish_poses(
        mut self,
        node: &mut Node,
        sim: &SimConfig,
        camera_frame: &str,
    ) -> Result<Self, ServeError> {
        let t = topic(
            node,
            &sim.pose_topic,
            "geometry_msgs",
            "PoseStamped",
            &output_qos(),
        )?;
        let publisher = node
            .create_publisher(&t, None)
            .map_err(|e| ServeError::Create {
                what: sim.pose_topic.clone(),
                message: format!("{e:?}"),
            })?;
        self.poses_out = Some((publisher, camera_frame.to_owned()));
        Ok(self)
    }

    fn publish(&self, observation: &Observation) -> StageResult<()> {
        let Some((publisher, frame)) = &self.poses_out else {
            return Ok(());
        };
        let camera_from_world = self.table.world_from_camera().inverse();
        for e in &observation.estimates {
            let message = PoseStamped {
                header: Header::now(frame),
                pose: Pose::from_isometry(&(camera_from_world * e.pose)),
            };
            publisher.publish(message).map_err(|e| {
                StageError::new(ErrorCode::Internal, format!("publishing a pose: {e:?}"))
            })?;
        }
        Ok(())
    }

    /// Lays the next configuration of the seed: number `drawn` is the protocol's first
    /// orientation of its location number `drawn`. A location the objects do not fit on is
    /// skipped (up to [`MAX_SKIPPED`] in a row).
    fn draw(&mut self) -> StageResult<()> {
        let mut skipped = 0;
        loop {
            let location_seed = mix(self.seed, self.drawn);
            self.drawn += 1;
            match self
                .table
                .builder()
                .protocol_layout(location_seed, mix(location_seed, 1))
            {
                Ok(scene) => {
                    self.table.lay(scene).map_err(internal)?;
                    self.looks = 0;
                    return Ok(());
                }
                Err(_) if skipped < MAX_SKIPPED => skipped += 1,
                Err(e) => {
                    return Err(internal(format!(
                        "no table configuration could be laid ({} tried): {e}",
                        skipped + 1
                    )))
                }
            }
        }
    }

    fn id_of(&self, name: &str) -> Option<u32> {
        self.table
            .catalog()
            .objects
            .iter()
            .find(|m| m.name == name)
            .map(|m| m.id)
    }

    fn name_of(&self, obj_id: u32) -> String {
        self.table
            .catalog()
            .by_id(obj_id)
            .map_or_else(|| format!("object {obj_id}"), |m| m.name.clone())
    }

    /// The judge's failure if it happens at `stage`.
    fn judged_at(&self, stage: Stage) -> StageResult<()> {
        let Some(verdict) = &self.verdict else {
            return Err(StageError::new(
                ErrorCode::Internal,
                format!("{stage:?} before the approach was executed"),
            ));
        };
        match &verdict.failure {
            Some((reason, detail)) if reported_at(*reason) == stage => {
                let mut message = format!("{}: {detail}", reason.as_str());
                if let Some(e) = self.seen.as_ref().and_then(|s| s.pose_error) {
                    message += &format!(" (pose error ADD-S {:.1} mm)", 1e3 * e);
                }
                Err(StageError::new(judged(*reason).1, message))
            }
            _ => Ok(()),
        }
    }

    /// Renders the head camera's frame of the table (laying the next configuration when it is
    /// empty) and estimates the poses in it.
    fn look(&mut self) -> StageResult<Observation> {
        self.seen = None;
        self.planned = None;
        self.verdict = None;
        if self.table.remaining().is_empty() {
            self.draw()?;
        }
        self.looks += 1;
        let seed = mix(mix(self.seed, self.drawn), self.looks);
        let observation = self
            .table
            .observe(&mut self.poses, seed)
            .map_err(internal)?;
        self.publish(&observation)?;
        Ok(observation)
    }

    /// Every estimate of a look in the camera frame; the frame's time is now, when its poses
    /// exist (the simulated camera has no exposure time of its own).
    fn detections(&self, observation: &Observation) -> Detections {
        let camera_from_world = self.table.world_from_camera().inverse();
        let camera_rotation = camera_from_world.rotation.to_rotation_matrix();
        let objects = observation
            .estimates
            .iter()
            .filter_map(|e| {
                let model = self.table.catalog().by_id(e.obj_id)?;
                Some(Detection {
                    object_name: model.name.clone(),
                    pose: camera_from_world * e.pose,
                    score: e.score.clamp(0.0, 1.0),
                    uncertainty: e.uncertainty.expressed_in(&camera_rotation),
                    bounds: model.bbox,
                })
            })
            .collect();
        Detections {
            stamp: SystemTime::now(),
            objects,
        }
    }

    /// The goal's target among the estimates.
    fn choose(&mut self, target: &Target, observation: Observation) -> StageResult<Perception> {
        let estimate = match target {
            Target::Named(name) => {
                let id = self.id_of(name).ok_or_else(|| {
                    StageError::new(
                        ErrorCode::UnknownObject,
                        format!("`{name}` is not in the catalog"),
                    )
                })?;
                if self.table.placement(id).is_none() {
                    return Err(StageError::new(
                        ErrorCode::ObjectNotFound,
                        format!("{name} is not on the table (picked earlier)"),
                    ));
                }
                observation.estimates.iter().find(|e| e.obj_id == id)
            }
            // The nearest object, as the protocol clears the table.
            Target::Any => observation.estimates.iter().min_by(|a, b| {
                let d = |e: &grasp::WorldObjectPose| e.pose.translation.vector.xy().norm();
                d(a).total_cmp(&d(b))
            }),
        };
        let estimate = *estimate.ok_or_else(|| {
            StageError::new(
                ErrorCode::ObjectNotFound,
                format!(
                    "{} not detected in the head camera's frame",
                    match target {
                        Target::Named(name) => name.as_str(),
                        Target::Any => "no object",
                    }
                ),
            )
        })?;
        let camera_from_world = self.table.world_from_camera().inverse();
        let perception = Perception {
            object_name: self.name_of(estimate.obj_id),
            object_pose: camera_from_world * estimate.pose,
            uncertainty: estimate
                .uncertainty
                .expressed_in(&camera_from_world.rotation.to_rotation_matrix()),
            confidence: estimate.score.clamp(0.0, 1.0),
        };
        self.seen = Some(Seen {
            obj_id: estimate.obj_id,
            pose_error: self.table.pose_error(estimate.obj_id, &estimate.pose),
            observation,
        });
        Ok(perception)
    }
}

fn internal(e: impl std::fmt::Display) -> StageError {
    StageError::new(ErrorCode::Internal, e.to_string())
}

/// The execution stage that reports a failure of the judge: where it happens, or the
/// approach for one that would have stopped the pick before it.
fn reported_at(reason: FailureReason) -> Stage {
    match judged(reason).0 {
        Stage::Perceiving | Stage::Planning => Stage::Approaching,
        stage => stage,
    }
}

/// Where in the pick a failure of the judge (or of planning) happens, and its code.
fn judged(reason: FailureReason) -> (Stage, ErrorCode) {
    match reason {
        FailureReason::ObjectNotFound => (Stage::Perceiving, ErrorCode::ObjectNotFound),
        FailureReason::NoPlan | FailureReason::IkFailed => (Stage::Planning, ErrorCode::NoGrasp),
        FailureReason::CollisionOnApproach | FailureReason::KnockedNeighbour => {
            (Stage::Approaching, ErrorCode::ExecutionFailed)
        }
        FailureReason::PushedOnClose | FailureReason::Tipped | FailureReason::MissedContact => {
            (Stage::Closing, ErrorCode::GraspFailed)
        }
        FailureReason::SlippedOnLift => (Stage::Lifting, ErrorCode::GraspFailed),
        FailureReason::CollisionOnLift => (Stage::Lifting, ErrorCode::ExecutionFailed),
        // PoseTooFarOff is the protocol report's relabelling of a failure with a large pose
        // error, never the judge's own reason; it counts as a failed grasp.
        FailureReason::DroppedInShake | FailureReason::PoseTooFarOff => {
            (Stage::Verifying, ErrorCode::GraspFailed)
        }
    }
}

impl PickPipeline for SimPipeline {
    fn object_names(&self) -> Vec<String> {
        self.object_names.clone()
    }

    fn world_from_camera(&self) -> Option<nalgebra::Isometry3<f64>> {
        Some(*self.table.world_from_camera())
    }

    fn perceive(&mut self, target: &Target) -> Perceived {
        match self.look() {
            Err(e) => Perceived {
                detections: None,
                target: Err(e),
            },
            Ok(observation) => Perceived {
                detections: Some(self.detections(&observation)),
                target: self.choose(target, observation),
            },
        }
    }

    fn plan(&mut self, _: &Perception) -> StageResult<GraspPlan> {
        let seen = self
            .seen
            .as_ref()
            .ok_or_else(|| StageError::new(ErrorCode::Internal, "planning before perceiving"))?;
        let plan = self
            .table
            .plan(seen.obj_id, &seen.observation)
            .map_err(|(reason, detail)| {
                StageError::new(judged(reason).1, format!("{}: {detail}", reason.as_str()))
            })?
            .plan;
        let camera_from_world = self.table.world_from_camera().inverse();
        let planned = GraspPlan {
            // Plans are in the robot's base frame, which is the simulated world's.
            grasp_pose: camera_from_world * plan.grasp,
            score: plan.score.total,
            motion: Some(joint_motion(&observe_posture(self.table.config()), &plan)),
        };
        self.planned = Some(plan);
        Ok(planned)
    }

    fn execute(&mut self, _: &GraspPlan, step: MotionStep) -> StageResult<()> {
        let stage = match step {
            MotionStep::Approach => {
                let plan = self.planned.as_ref().ok_or_else(|| {
                    StageError::new(ErrorCode::Internal, "executing before planning")
                })?;
                // The judge runs the whole motion against the truth at once; each step then
                // reports what happened during it. What it pushed stays pushed.
                let executed = self.table.execute(plan);
                self.table.keep(&executed, plan.obj_id);
                self.verdict = Some(executed.verdict);
                Stage::Approaching
            }
            MotionStep::Close => Stage::Closing,
            MotionStep::Lift => Stage::Lifting,
        };
        self.judged_at(stage)
    }

    fn verify(&mut self, _: &GraspPlan) -> StageResult<()> {
        self.judged_at(Stage::Verifying)?;
        if let Some(seen) = self.seen.take() {
            self.table.remove(seen.obj_id);
        }
        self.planned = None;
        self.verdict = None;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn judge_failures_are_reported_at_the_stage_they_happen() {
        assert_eq!(
            judged(FailureReason::CollisionOnApproach),
            (Stage::Approaching, ErrorCode::ExecutionFailed)
        );
        assert_eq!(
            judged(FailureReason::MissedContact),
            (Stage::Closing, ErrorCode::GraspFailed)
        );
        assert_eq!(
            judged(FailureReason::CollisionOnLift),
            (Stage::Lifting, ErrorCode::ExecutionFailed)
        );
        assert_eq!(
            judged(FailureReason::DroppedInShake),
            (Stage::Verifying, ErrorCode::GraspFailed)
        );
        assert_eq!(judged(FailureReason::IkFailed).1, ErrorCode::NoGrasp);
    }
}
