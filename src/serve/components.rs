//! The real components behind `topics` mode: DenseFusion poses from the camera's frame and the
//! grasp planner (HSR whole-body IK) turning one into a joint motion.
//!
//! The robot's posture while its camera publishes, the table, the objects, the planner's
//! settings and the cloud stride come from a protocol-format config (`world.protocol`): the
//! node has no TF listener, so the camera's pose is the forward kinematics of that posture.

use densegrasp_core::config::load_yaml;
use std::collections::BTreeMap;
use std::path::Path;

use densegrasp_core::RgbdFrame;
use densegrasp_core::{Aabb, Table};
use grasp::{GraspPlanner, WorldObjectPose};
use nalgebra::Isometry3;
use perception::runtime::PoseEstimator;
use robot_model::JointConfig;
use sim_harness::catalog::Catalog;
use sim_harness::protocol::{best_plan, observe_posture, table_top, world_cloud};
use sim_harness::protocol::{load_estimator, ProtocolConfig};

use super::codes::ErrorCode;
use super::config::TopicsConfig;
use super::hsr::{hsr, joint_motion};
use super::pipeline::{Detection, GraspPlan, Perception, StageError, StageResult, Target};
use super::sim::{grasp_object_names, WorldError};
use super::topics::{Estimated, FrameEstimator, MotionPlanner};

/// DenseFusion on the camera's frames.
pub struct DenseFusion {
    estimator: PoseEstimator,
    /// The model boxes of the catalog's objects, by name.
    bounds: BTreeMap<String, Aabb>,
}

impl FrameEstimator for DenseFusion {
    fn estimate(&mut self, frame: &RgbdFrame, target: &Target) -> Estimated {
        let estimate = match self.estimator.estimate(frame) {
            Ok(estimate) => estimate,
            Err(e) => {
                return Estimated {
                    objects: Vec::new(),
                    target: Err(StageError::new(ErrorCode::BadCameraData, e.to_string())),
                }
            }
        };
        let mut why = Vec::new();
        let mut objects = Vec::new();
        for d in estimate.detections {
            match (d.result, self.bounds.get(&d.name)) {
                (Ok(found), Some(bounds)) => objects.push(Detection {
                    object_name: d.name,
                    pose: found.pose.pose,
                    score: found.pose.score.clamp(0.0, 1.0),
                    uncertainty: found.uncertainty,
                    bounds: *bounds,
                }),
                (Ok(_), None) => why.push(format!("{}: not in the catalog", d.name)),
                (Err(reason), _) => why.push(format!("{}: {reason}", d.name)),
            }
        }
        let best = objects
            .iter()
            .filter(|d| match target {
                Target::Named(want) => *want == d.object_name,
                Target::Any => true,
            })
            .max_by(|a, b| a.score.total_cmp(&b.score));
        let target = match best {
            Some(d) => Ok(Perception {
                object_name: d.object_name.clone(),
                object_pose: d.pose,
                uncertainty: d.uncertainty,
                confidence: d.score,
            }),
            None => Err(StageError::new(
                ErrorCode::ObjectNotFound,
                format!(
                    "DenseFusion found no {} in the frame{}",
                    match target {
                        Target::Named(name) => name.as_str(),
                        Target::Any => "object",
                    },
                    if why.is_empty() {
                        String::new()
                    } else {
                        format!(" ({})", why.join("; "))
                    }
                ),
            )),
        };
        Estimated { objects, target }
    }
}

/// The grasp planner for a robot standing at its base origin, looking from a fixed posture.
pub struct HsrPlanner {
    planner: GraspPlanner<'static>,
    ids: BTreeMap<String, u32>,
    posture: JointConfig,
    world_from_camera: Isometry3<f64>,
    table: Table,
    cloud_stride: usize,
}

impl MotionPlanner for HsrPlanner {
    fn plan(&mut self, frame: &RgbdFrame, perception: &Perception) -> StageResult<GraspPlan> {
        let obj_id = *self.ids.get(&perception.object_name).ok_or_else(|| {
            StageError::new(
                ErrorCode::UnknownObject,
                format!(
                    "`{}` is not among the planner's objects",
                    perception.object_name
                ),
            )
        })?;
        let estimates = [WorldObjectPose {
            obj_id,
            pose: self.world_from_camera * perception.object_pose,
            score: perception.confidence,
            // DenseFusion's poses are planned as exact, as the protocol plans them
            // (`Poses::plans_as_exact`); the result reports their covariance.
            uncertainty: densegrasp_core::PoseUncertainty::EXACT,
        }];
        let scene = grasp::PlanningScene {
            table: Some(self.table),
            // The other objects are in the cloud: the planner keeps clear of them.
            cloud: world_cloud(frame, &self.world_from_camera, self.cloud_stride),
            robot_base: Isometry3::identity(),
        };
        let plan = best_plan(&self.planner, obj_id, &estimates, &scene)
            .map_err(|(reason, detail)| {
                StageError::new(ErrorCode::NoGrasp, format!("{}: {detail}", reason.as_str()))
            })?
            .plan;
        Ok(GraspPlan {
            grasp_pose: self.world_from_camera.inverse() * plan.grasp,
            score: plan.score.total,
            motion: Some(joint_motion(&self.posture, &plan)),
        })
    }
}

/// What topics mode runs on.
pub struct TopicsComponents {
    pub estimator: Box<dyn FrameEstimator>,
    pub planner: Box<dyn MotionPlanner>,
    /// The objects goals may name.
    pub object_names: Vec<String>,
}

/// Topics mode's estimator, planner and object names; relative paths are taken from `base`.
pub fn topics_components(
    topics: &TopicsConfig,
    base: &Path,
) -> Result<TopicsComponents, WorldError> {
    let error = |what: &str, e: &dyn std::fmt::Display| {
        WorldError::new(format!("topics mode: {what}: {e}"))
    };
    let protocol = load_yaml::<ProtocolConfig>(&base.join(&topics.protocol))
        .map_err(|e| error("world.protocol", &e))?;
    let catalog = Catalog::from_config(&protocol.objects, base)
        .map_err(|e| error("the object catalog", &e))?;
    let estimator = load_estimator(&base.join(&topics.models), protocol.runtime())
        .map_err(|e| error("world.models", &e))?;
    let hsr = hsr().map_err(|e| error("the HSR hand model", &e))?;
    let planner = GraspPlanner::new(
        protocol.planner.clone(),
        catalog.objects.clone(),
        hsr.robot,
        hsr.gripper,
    )
    .map_err(|e| error("the grasp planner", &e))?;
    let posture = observe_posture(&protocol);
    let world_from_camera = hsr
        .robot
        .camera_pose(&posture)
        .map_err(|e| error("observe_joints", &e))?;
    let planner = HsrPlanner {
        planner,
        ids: catalog
            .objects
            .iter()
            .map(|m| (m.name.clone(), m.id))
            .collect(),
        posture,
        world_from_camera,
        table: table_top(&protocol),
        cloud_stride: protocol.cloud_stride,
    };
    Ok(TopicsComponents {
        estimator: Box::new(DenseFusion {
            estimator,
            bounds: catalog
                .objects
                .iter()
                .map(|m| (m.name.clone(), m.bbox))
                .collect(),
        }),
        planner: Box::new(planner),
        object_names: grasp_object_names(&catalog),
    })
}
