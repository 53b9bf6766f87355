//! `topics` mode: a real robot's camera driver feeds the node (`sensor_msgs/Image` rgb8 and
//! 16UC1/32FC1 depth, `sensor_msgs/CameraInfo`); the node publishes each estimated pose
//! (`geometry_msgs/PoseStamped`) and the planned motion (`trajectory_msgs/JointTrajectory`)
//! and leaves execution to the robot's controllers.

use std::time::{Duration, Instant, SystemTime};

use densegrasp_core::RgbdFrame;
use ros2_client::{MessageTypeName, Name, Node, Publisher, QosProfile, Subscription};

use super::camera::rgbd_frame;
use super::codes::ErrorCode;
use super::config::TopicsConfig;
use super::error::ServeError;
use super::msgs::{
    CameraInfo, DurationMsg, Header, Image, JointTrajectory, JointTrajectoryPoint, Pose,
    PoseStamped,
};
use super::pipeline::{
    Detection, Detections, GraspPlan, JointMotion, MotionStep, Perceived, Perception, PickPipeline,
    StageError, StageResult, Target,
};

/// What an estimator made of a frame: every object it found (camera frame) and the target
/// among them, or why not.
pub struct Estimated {
    pub objects: Vec<Detection>,
    pub target: StageResult<Perception>,
}

/// Estimates the objects' poses in the camera frame (DenseFusion: [`super::components`]).
pub trait FrameEstimator: Send {
    fn estimate(&mut self, frame: &RgbdFrame, target: &Target) -> Estimated;
}

/// Plans a grasp and its motion for an object perceived in `frame` (the grasp planner with
/// the HSR's IK: [`super::components`]).
pub trait MotionPlanner: Send {
    fn plan(&mut self, frame: &RgbdFrame, perception: &Perception) -> StageResult<GraspPlan>;
}

/// How long perceive waits for a complete set of camera messages.
pub const FRAME_WAIT: Duration = Duration::from_secs(1);
const POLL: Duration = Duration::from_millis(5);

pub struct TopicsPipeline {
    rgb: Subscription<Image>,
    depth: Subscription<Image>,
    info: Subscription<CameraInfo>,
    latest: (Option<Image>, Option<Image>, Option<CameraInfo>),
    /// The frame the last perceive used; plan reads its cloud.
    frame: Option<RgbdFrame>,
    poses: Publisher<PoseStamped>,
    trajectory: Publisher<JointTrajectory>,
    estimator: Box<dyn FrameEstimator>,
    planner: Box<dyn MotionPlanner>,
    config: TopicsConfig,
    camera_frame: String,
    object_names: Vec<String>,
}

/// Best effort, as ROS 2's sensor-data profile: a best-effort reader matches reliable and
/// best-effort camera drivers alike; a reliable one would miss the latter.
fn sensor_qos() -> QosProfile {
    QosProfile::subscription_default().history(ros2_client::qos::History::KeepLast { depth: 2 })
}

pub(super) fn output_qos() -> QosProfile {
    QosProfile::publisher_default().history(ros2_client::qos::History::KeepLast { depth: 10 })
}

pub(super) fn topic(
    node: &mut Node,
    name: &str,
    package: &str,
    type_name: &str,
    qos: &QosProfile,
) -> Result<ros2_client::dds::rustdds::Topic, ServeError> {
    let create = |e: &dyn std::fmt::Debug| ServeError::Create {
        what: format!("topic `{name}`"),
        message: format!("{e:?}"),
    };
    let parsed = Name::parse(name).map_err(|e| create(&e))?;
    node.create_topic(&parsed, MessageTypeName::new(package, type_name), qos)
        .map_err(|e| create(&e))
}

impl TopicsPipeline {
    pub fn new(
        node: &mut Node,
        config: &TopicsConfig,
        camera_frame: &str,
        object_names: Vec<String>,
        estimator: Box<dyn FrameEstimator>,
        planner: Box<dyn MotionPlanner>,
    ) -> Result<Self, ServeError> {
        let create = |what: &str, e: &dyn std::fmt::Debug| ServeError::Create {
            what: what.to_owned(),
            message: format!("{e:?}"),
        };
        let sensor = sensor_qos();
        let output = output_qos();
        let t = topic(node, &config.rgb, "sensor_msgs", "Image", &sensor)?;
        let rgb = node
            .create_subscription(&t, None)
            .map_err(|e| create(&config.rgb, &e))?;
        let t = topic(node, &config.depth, "sensor_msgs", "Image", &sensor)?;
        let depth = node
            .create_subscription(&t, None)
            .map_err(|e| create(&config.depth, &e))?;
        let t = topic(
            node,
            &config.camera_info,
            "sensor_msgs",
            "CameraInfo",
            &sensor,
        )?;
        let info = node
            .create_subscription(&t, None)
            .map_err(|e| create(&config.camera_info, &e))?;
        let t = topic(node, &config.poses, "geometry_msgs", "PoseStamped", &output)?;
        let poses = node
            .create_publisher(&t, None)
            .map_err(|e| create(&config.poses, &e))?;
        let t = topic(
            node,
            &config.trajectory,
            "trajectory_msgs",
            "JointTrajectory",
            &output,
        )?;
        let trajectory = node
            .create_publisher(&t, None)
            .map_err(|e| create(&config.trajectory, &e))?;
        Ok(TopicsPipeline {
            rgb,
            depth,
            info,
            latest: (None, None, None),
            frame: None,
            poses,
            trajectory,
            estimator,
            planner,
            config: config.clone(),
            camera_frame: camera_frame.to_owned(),
            object_names,
        })
    }

    /// Takes everything queued on the camera topics, keeping the newest of each.
    fn drain(&mut self) {
        fn newest<M: serde::de::DeserializeOwned + 'static>(
            sub: &Subscription<M>,
            slot: &mut Option<M>,
        ) {
            while let Ok(Some((message, _))) = sub.take() {
                *slot = Some(message);
            }
        }
        newest(&self.rgb, &mut self.latest.0);
        newest(&self.depth, &mut self.latest.1);
        newest(&self.info, &mut self.latest.2);
    }

    /// The newest complete frame and its colour image's stamp, waiting up to [`FRAME_WAIT`]
    /// for the missing parts. Messages are used once: a goal never sees the frame a previous
    /// goal saw.
    fn take_frame(&mut self) -> StageResult<(RgbdFrame, SystemTime)> {
        let started = Instant::now();
        loop {
            self.drain();
            if let (Some(rgb), Some(depth), Some(info)) = &self.latest {
                let frame = rgbd_frame(rgb, depth, info, self.config.depth_unit_16uc1);
                let nanos = u64::try_from(rgb.header.stamp.to_nanos()).unwrap_or(0);
                let taken = SystemTime::UNIX_EPOCH + Duration::from_nanos(nanos);
                // Camera info is latched per camera; images are used once.
                self.latest.0 = None;
                self.latest.1 = None;
                return frame
                    .map(|frame| (frame, taken))
                    .map_err(|e| StageError::new(ErrorCode::BadCameraData, e.to_string()));
            }
            if started.elapsed() >= FRAME_WAIT {
                let missing: Vec<&str> = [
                    (self.latest.0.is_none(), self.config.rgb.as_str()),
                    (self.latest.1.is_none(), self.config.depth.as_str()),
                    (self.latest.2.is_none(), self.config.camera_info.as_str()),
                ]
                .into_iter()
                .filter_map(|(missing, name)| missing.then_some(name))
                .collect();
                return Err(StageError::new(
                    ErrorCode::NoCameraData,
                    format!(
                        "nothing received on {} within {FRAME_WAIT:?}",
                        missing.join(", ")
                    ),
                ));
            }
            std::thread::sleep(POLL);
        }
    }

    fn stamped(&self, pose: &nalgebra::Isometry3<f64>) -> PoseStamped {
        PoseStamped {
            header: Header::now(&self.camera_frame),
            pose: Pose::from_isometry(pose),
        }
    }
}

/// The motion as a `JointTrajectory` (positions only; the controller times and interpolates).
pub fn joint_trajectory(motion: &JointMotion, frame_id: &str) -> JointTrajectory {
    JointTrajectory {
        header: Header::now(frame_id),
        joint_names: motion.joint_names.clone(),
        points: motion
            .waypoints
            .iter()
            .map(|(t, positions)| JointTrajectoryPoint {
                positions: positions.clone(),
                velocities: Vec::new(),
                accelerations: Vec::new(),
                effort: Vec::new(),
                time_from_start: DurationMsg::from_secs_f64(*t),
            })
            .collect(),
    }
}

fn published<E: std::fmt::Debug>(what: &str, outcome: Result<(), E>) -> StageResult<()> {
    outcome.map_err(|e| StageError::new(ErrorCode::Internal, format!("publishing {what}: {e:?}")))
}

impl PickPipeline for TopicsPipeline {
    fn object_names(&self) -> Vec<String> {
        self.object_names.clone()
    }

    fn perceive(&mut self, target: &Target) -> Perceived {
        self.frame = None;
        let (frame, taken) = match self.take_frame() {
            Ok(taken) => taken,
            Err(e) => {
                return Perceived {
                    detections: None,
                    target: Err(e),
                }
            }
        };
        let estimated = self.estimator.estimate(&frame, target);
        self.frame = Some(frame);
        let target = estimated.target.and_then(|seen| {
            published(
                &self.config.poses,
                self.poses.publish(self.stamped(&seen.object_pose)),
            )?;
            Ok(seen)
        });
        Perceived {
            detections: Some(Detections {
                stamp: taken,
                objects: estimated.objects,
            }),
            target,
        }
    }

    fn plan(&mut self, perception: &Perception) -> StageResult<GraspPlan> {
        let frame = self
            .frame
            .as_ref()
            .ok_or_else(|| StageError::new(ErrorCode::Internal, "planning before perceiving"))?;
        let plan = self.planner.plan(frame, perception)?;
        let motion = plan.motion.as_ref().ok_or_else(|| {
            StageError::new(ErrorCode::Internal, "the planner returned no joint motion")
        })?;
        published(
            &self.config.trajectory,
            self.trajectory
                .publish(joint_trajectory(motion, &self.camera_frame)),
        )?;
        Ok(plan)
    }

    fn execute(&mut self, _: &GraspPlan, _: MotionStep) -> StageResult<()> {
        Err(StageError::new(
            ErrorCode::Unavailable,
            format!(
                "topics mode does not move the robot: the planned motion is on {}; send goals \
                 with plan_only",
                self.config.trajectory
            ),
        ))
    }

    fn verify(&mut self, _: &GraspPlan) -> StageResult<()> {
        Err(StageError::new(
            ErrorCode::Unavailable,
            "topics mode cannot judge a grasp",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trajectory_times_are_nanoseconds_from_start() {
        let motion = JointMotion {
            joint_names: vec!["arm_lift_joint".into(), "arm_flex_joint".into()],
            waypoints: vec![(0.0, vec![0.0, 0.0]), (1.25, vec![0.1, -0.5])],
        };
        let t = joint_trajectory(&motion, "base_link");
        assert_eq!(t.joint_names, motion.joint_names);
        assert_eq!(t.points[1].positions, vec![0.1, -0.5]);
        assert_eq!(
            t.points[1].time_from_start,
            DurationMsg {
                sec: 1,
                nanosec: 250_000_000
            }
        );
    }
}
