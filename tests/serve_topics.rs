//! `topics` mode over loopback DDS: camera messages in (good, mis-sized, wrongly encoded,
//! missing), estimated pose and planned trajectory out, the node serving throughout. The
//! message checks run with small stand-ins whose outputs follow from the frame alone; one
//! test feeds a rendered frame of the simulated table through the real components
//! (DenseFusion from models/default, the grasp planner with whole-body IK).
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

mod serve_support;

use std::time::Duration;

use densegrasp::serve::hsr;
use densegrasp::serve::msgs::{
    CameraInfo, Header, Image, JointTrajectory, PickGoal, PoseStamped, RegionOfInterest,
};
use densegrasp::serve::topics_components;
use densegrasp::serve::until_matched;
use densegrasp::serve::ErrorCode;
use densegrasp::serve::{BusyPolicy, TopicsConfig, WorldConfig};
use densegrasp::serve::{Estimated, FrameEstimator, MotionPlanner, TopicsPipeline};
use densegrasp::serve::{GraspPlan, JointMotion, Perception, StageResult, Target};
use densegrasp_core::mix;
use densegrasp_core::RgbdFrame;
use nalgebra::{Isometry3, Translation3};
use ros2_client::action::GoalStatusEnum;
use ros2_client::{MessageTypeName, Name, Node, Publisher, QosProfile, Subscription};
use serve_support::*;
use sim_harness::catalog::Catalog;
use sim_harness::protocol::{Poses, SimTable};

/// Puts the object at the back-projected principal-point pixel: a pose that follows from the
/// frame alone, so the test knows it.
struct CentrePixel;

impl FrameEstimator for CentrePixel {
    fn estimate(&mut self, frame: &RgbdFrame, target: &Target) -> Estimated {
        let k = frame.intrinsics;
        let (u, v) = (k.cx.round() as u32, k.cy.round() as u32);
        let z = f64::from(frame.depth_at(u, v));
        let p = k.back_project(f64::from(u), f64::from(v), z);
        only(Perception {
            object_name: match target {
                Target::Named(n) => n.clone(),
                Target::Any => OBJECTS[0].into(),
            },
            object_pose: Isometry3::from_parts(Translation3::from(p.coords), Default::default()),
            uncertainty: densegrasp_core::PoseUncertainty::EXACT,
            confidence: 1.0,
        })
    }
}

/// Lifts the arm to the object's depth over two seconds.
struct LiftToDepth;

impl MotionPlanner for LiftToDepth {
    fn plan(&mut self, _: &RgbdFrame, perception: &Perception) -> StageResult<GraspPlan> {
        let z = perception.object_pose.translation.z;
        Ok(GraspPlan {
            grasp_pose: perception.object_pose,
            score: 0.5,
            motion: Some(JointMotion {
                joint_names: vec!["arm_lift_joint".into()],
                waypoints: vec![(0.0, vec![0.0]), (2.0, vec![z])],
            }),
        })
    }
}

fn topics() -> TopicsConfig {
    TopicsConfig {
        rgb: "/cam/rgb".into(),
        depth: "/cam/depth".into(),
        camera_info: "/cam/info".into(),
        trajectory: "/densegrasp/trajectory".into(),
        poses: "/densegrasp/poses".into(),
        depth_unit_16uc1: 0.001,
        models: "models/default".into(),
        protocol: "configs/protocol.yaml".into(),
    }
}

const W: u32 = 4;
const H: u32 = 3;
const DEPTH: f32 = 0.8;

fn header() -> Header {
    Header::now("cam")
}

fn rgb_image(encoding: &str) -> Image {
    Image {
        header: header(),
        height: H,
        width: W,
        encoding: encoding.into(),
        is_bigendian: 0,
        step: 3 * W,
        data: vec![128; (3 * W * H) as usize],
    }
}

fn depth_image(pixels: u32) -> Image {
    Image {
        header: header(),
        height: H,
        width: W,
        encoding: "32FC1".into(),
        is_bigendian: 0,
        step: 4 * W,
        data: (0..pixels).flat_map(|_| DEPTH.to_le_bytes()).collect(),
    }
}

fn camera_info() -> CameraInfo {
    CameraInfo {
        header: header(),
        height: H,
        width: W,
        distortion_model: "plumb_bob".into(),
        d: vec![0.0; 5],
        k: [100.0, 0.0, 1.5, 0.0, 100.0, 1.0, 0.0, 0.0, 1.0],
        r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        p: [
            100.0, 0.0, 1.5, 0.0, 0.0, 100.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0,
        ],
        binning_x: 0,
        binning_y: 0,
        roi: RegionOfInterest::default(),
    }
}

fn topic(
    node: &Node,
    name: &str,
    package: &str,
    type_name: &str,
) -> ros2_client::dds::rustdds::Topic {
    node.create_topic(
        &Name::parse(name).unwrap(),
        MessageTypeName::new(package, type_name),
        &QosProfile::publisher_default(),
    )
    .unwrap()
}

struct Camera {
    rgb: Publisher<Image>,
    depth: Publisher<Image>,
    info: Publisher<CameraInfo>,
}

impl Camera {
    fn send(&self, rgb: Image, depth: Image) {
        self.send_frame(camera_info(), rgb, depth);
    }

    fn send_frame(&self, info: CameraInfo, rgb: Image, depth: Image) {
        self.info.publish(info).unwrap();
        self.rgb.publish(rgb).unwrap();
        self.depth.publish(depth).unwrap();
    }
}

/// The test's ends of the node's topics: camera publishers, pose and trajectory readers.
struct Wires {
    camera: Camera,
    poses: Subscription<PoseStamped>,
    trajectories: Subscription<JointTrajectory>,
}

impl Wires {
    fn new(node: &mut Node, t: &TopicsConfig) -> Wires {
        let camera = Camera {
            rgb: node
                .create_publisher(&topic(node, &t.rgb, "sensor_msgs", "Image"), None)
                .unwrap(),
            depth: node
                .create_publisher(&topic(node, &t.depth, "sensor_msgs", "Image"), None)
                .unwrap(),
            info: node
                .create_publisher(
                    &topic(node, &t.camera_info, "sensor_msgs", "CameraInfo"),
                    None,
                )
                .unwrap(),
        };
        let poses = node
            .create_subscription(&topic(node, &t.poses, "geometry_msgs", "PoseStamped"), None)
            .unwrap();
        let trajectories = node
            .create_subscription(
                &topic(node, &t.trajectory, "trajectory_msgs", "JointTrajectory"),
                None,
            )
            .unwrap();
        Wires {
            camera,
            poses,
            trajectories,
        }
    }
}

/// Waits until the node has matched every topic, then a little for discovery to settle.
async fn connected(
    node: &Node,
    camera: &Camera,
    poses: &Subscription<PoseStamped>,
    trajectories: &Subscription<JointTrajectory>,
) {
    until_matched(|| async {
        futures::join!(
            camera.rgb.wait_for_subscription(node),
            camera.depth.wait_for_subscription(node),
            camera.info.wait_for_subscription(node),
            poses.wait_for_publisher(node),
            trajectories.wait_for_publisher(node),
        );
    })
    .await;
    smol::Timer::after(Duration::from_millis(300)).await;
}

#[test]
fn camera_messages_are_checked_and_the_node_keeps_serving() {
    let mut config = config(BusyPolicy::Reject);
    let t = topics();
    config.world = WorldConfig::Topics(t.clone());
    let camera_frame = config.frames.camera.clone();
    let world = t.clone();
    let mut rig = rig_with(
        71,
        config,
        Box::new(move |node| {
            Ok(Box::new(TopicsPipeline::new(
                node,
                &world,
                &camera_frame,
                OBJECTS.map(String::from).to_vec(),
                Box::new(CentrePixel),
                Box::new(LiftToDepth),
            )?))
        }),
    );
    let Wires {
        camera,
        poses,
        trajectories,
    } = Wires::new(&mut rig.node, &t);
    let plan = |name: &str| PickGoal {
        plan_only: true,
        time_limit: 5.0,
        ..goal(name)
    };
    let outcomes = rig.run(async |c, node| {
        connected(node, &camera, &poses, &trajectories).await;
        let mut outcomes = Vec::new();
        // Nothing sent yet.
        outcomes.push(c.pick(plan("011_banana"), WAIT, |_| false).await);
        // Wrong colour encoding, then a depth image one pixel short.
        camera.send(rgb_image("bgr8"), depth_image(W * H));
        outcomes.push(c.pick(plan("011_banana"), WAIT, |_| false).await);
        camera.send(rgb_image("rgb8"), depth_image(W * H - 1));
        outcomes.push(c.pick(plan("011_banana"), WAIT, |_| false).await);
        // A good frame.
        camera.send(rgb_image("rgb8"), depth_image(W * H));
        outcomes.push(c.pick(plan("021_bleach_cleanser"), WAIT, |_| false).await);
        outcomes
    });
    let mut ends = outcomes.into_iter().map(|o| finished(o.unwrap()));
    let (status, result, _) = ends.next().unwrap();
    assert_eq!(
        (status, result.error_code),
        (GoalStatusEnum::Aborted, ErrorCode::NoCameraData as u8)
    );
    assert!(
        result.message.contains("/cam/rgb") && result.message.contains("/cam/info"),
        "{}",
        result.message
    );
    let (status, result, _) = ends.next().unwrap();
    assert_eq!(
        (status, result.error_code),
        (GoalStatusEnum::Aborted, ErrorCode::BadCameraData as u8)
    );
    assert!(
        result.message.contains("rgb.encoding") && result.message.contains("bgr8"),
        "{}",
        result.message
    );
    let (status, result, _) = ends.next().unwrap();
    assert_eq!(
        (status, result.error_code),
        (GoalStatusEnum::Aborted, ErrorCode::BadCameraData as u8)
    );
    assert!(result.message.contains("depth.data"), "{}", result.message);
    let (status, result, _) = ends.next().unwrap();
    assert_eq!(status, GoalStatusEnum::Succeeded, "{}", result.message);
    // Centre pixel (2, 1) at 0.8 m with fx = 100, cx = 1.5, cy = 1: x = 0.5·0.8/100, y = 0.
    let expected = [0.004, 0.0, f64::from(DEPTH)];
    let p = result.object_pose.pose.position;
    for (got, want) in [p.x, p.y, p.z].into_iter().zip(expected) {
        assert!((got - want).abs() < 1e-6, "{got} vs {want}");
    }
    let (pose, _) = poses.take().unwrap().expect("a pose was published");
    assert_eq!(pose.pose, result.object_pose.pose);
    assert_eq!(pose.header.frame_id, result.object_pose.header.frame_id);
    let (trajectory, _) = trajectories
        .take()
        .unwrap()
        .expect("a trajectory was published");
    assert_eq!(trajectory.joint_names, ["arm_lift_joint"]);
    assert!((trajectory.points[1].positions[0] - f64::from(DEPTH)).abs() < 1e-6);
    assert_eq!(
        (
            trajectory.points[1].time_from_start.sec,
            trajectory.points[1].time_from_start.nanosec
        ),
        (2, 0)
    );
}

/// The can the oracle sim test picks on this table.
const CAN: &str = "005_tomato_soup_can";

/// A frame of the simulated table as the head camera's driver would publish it, and the
/// can's true pose in the camera frame.
fn rendered_frame() -> (Image, Image, CameraInfo, Isometry3<f64>) {
    let protocol = protocol_config();
    let hsr = hsr().unwrap();
    let catalog = Catalog::from_config(&protocol.objects, root()).unwrap();
    let can = catalog.objects.iter().find(|m| m.name == CAN).unwrap().id;
    let mut table = SimTable::new(protocol, catalog, hsr.robot, hsr.gripper, hsr.hand).unwrap();
    // A table as sim mode lays its first one (seed 1).
    let location = mix(1, 0);
    let scene = table
        .builder()
        .protocol_layout(location, mix(location, 1))
        .unwrap();
    table.lay(scene).unwrap();
    let frame = table.observe(&mut Poses::Oracle, 13).unwrap().frame;
    let can_pose =
        table.world_from_camera().inverse() * table.placement(can).unwrap().world_from_object;
    let k = frame.intrinsics;
    let (w, h) = (k.width, k.height);
    let rgb = Image {
        header: header(),
        height: h,
        width: w,
        encoding: "rgb8".into(),
        is_bigendian: 0,
        step: 3 * w,
        data: frame.rgb.clone(),
    };
    let depth = Image {
        header: header(),
        height: h,
        width: w,
        encoding: "32FC1".into(),
        is_bigendian: 0,
        step: 4 * w,
        data: frame.depth.iter().flat_map(|d| d.to_le_bytes()).collect(),
    };
    let info = CameraInfo {
        height: h,
        width: w,
        k: [k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0],
        p: [
            k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0,
        ],
        ..camera_info()
    };
    (rgb, depth, info, can_pose)
}

/// Knows where the can truly is (the simulation's answer): for the planner's side alone.
struct TrueCan(Isometry3<f64>);

impl FrameEstimator for TrueCan {
    fn estimate(&mut self, _: &RgbdFrame, _: &Target) -> Estimated {
        only(Perception {
            object_name: CAN.into(),
            object_pose: self.0,
            uncertainty: densegrasp_core::PoseUncertainty::EXACT,
            confidence: 1.0,
        })
    }
}

/// What came out of one plan-only goal on a streamed rendered frame.
struct Planned {
    status: GoalStatusEnum,
    result: densegrasp::serve::msgs::PickResult,
    pose: Option<PoseStamped>,
    trajectory: Option<JointTrajectory>,
}

/// Topics mode with the real planner (and the real DenseFusion unless `truth` is set), fed
/// the rendered frame at 10 Hz while one plan-only goal for `object` runs.
fn plan_on_rendered_frame(domain: u16, object: &str, truth: bool) -> Planned {
    let mut config = config(BusyPolicy::Reject);
    let t = TopicsConfig {
        rgb: "/sim/rgb".into(),
        depth: "/sim/depth".into(),
        camera_info: "/sim/info".into(),
        ..topics()
    };
    config.world = WorldConfig::Topics(t.clone());
    let camera_frame = config.frames.camera.clone();
    let world = t.clone();
    let (rgb, depth, info, can_pose) = rendered_frame();
    let mut rig = rig_with(
        domain,
        config,
        Box::new(move |node| {
            let parts = topics_components(&world, root()).unwrap();
            let estimator: Box<dyn FrameEstimator> = if truth {
                Box::new(TrueCan(can_pose))
            } else {
                parts.estimator
            };
            Ok(Box::new(TopicsPipeline::new(
                node,
                &world,
                &camera_frame,
                parts.object_names,
                estimator,
                parts.planner,
            )?))
        }),
    );
    let Wires {
        camera,
        poses,
        trajectories,
    } = Wires::new(&mut rig.node, &t);
    let outcome = rig.run(async |c, node| {
        connected(node, &camera, &poses, &trajectories).await;
        let goal = PickGoal {
            plan_only: true,
            max_attempts: 1,
            time_limit: 120.0,
            ..goal(object)
        };
        // As a camera driver does: frames at a steady rate (best effort drops some).
        let stream = async {
            loop {
                camera.send_frame(info.clone(), rgb.clone(), depth.clone());
                smol::Timer::after(Duration::from_millis(100)).await;
            }
        };
        smol::future::or(c.pick(goal, Duration::from_secs(180), |_| false), stream).await
    });
    let (status, result, _) = finished(outcome.unwrap());
    Planned {
        status,
        result,
        pose: poses.take().unwrap().map(|(p, _)| p),
        trajectory: trajectories.take().unwrap().map(|(t, _)| t),
    }
}

fn seconds(p: &densegrasp::serve::msgs::JointTrajectoryPoint) -> f64 {
    f64::from(p.time_from_start.sec) + 1e-9 * f64::from(p.time_from_start.nanosec)
}

#[test]
fn the_planner_publishes_a_whole_body_trajectory_for_a_rendered_frame() {
    let planned = plan_on_rendered_frame(77, CAN, true);
    assert_eq!(
        planned.status,
        GoalStatusEnum::Succeeded,
        "{}",
        planned.result.message
    );
    let pose = planned.pose.expect("the pose was published");
    assert_eq!(pose.pose, planned.result.object_pose.pose);
    let trajectory = planned
        .trajectory
        .expect("the planned motion was published");
    for joint in [
        "arm_lift_joint",
        "arm_flex_joint",
        "wrist_flex_joint",
        "base_x_joint",
    ] {
        assert!(
            trajectory.joint_names.iter().any(|j| j == joint),
            "{joint} missing from {:?}",
            trajectory.joint_names
        );
    }
    // Pre-grasp, grasp, lift, each at least a second after the one before.
    assert_eq!(trajectory.points.len(), 3);
    let mut previous = 0.0;
    for p in &trajectory.points {
        assert_eq!(p.positions.len(), trajectory.joint_names.len());
        assert!(
            seconds(p) >= previous + 1.0 - 1e-9,
            "{:?}",
            trajectory.points
        );
        previous = seconds(p);
    }
    // The lift raises the hand: the arm's lift joint does not go down from grasp to lift.
    let lift = trajectory
        .joint_names
        .iter()
        .position(|j| j == "arm_lift_joint")
        .unwrap();
    assert!(trajectory.points[2].positions[lift] >= trajectory.points[1].positions[lift] - 1e-6);
    // The grasp is at the can.
    let grasp = planned.result.grasp_pose.pose.to_isometry();
    let reach = (grasp.translation.vector
        - planned
            .result
            .object_pose
            .pose
            .to_isometry()
            .translation
            .vector)
        .norm();
    assert!(reach < 0.2, "{reach}");
}

#[test]
fn densefusion_on_a_rendered_frame_gives_a_trajectory_or_a_clear_reason() {
    let planned = plan_on_rendered_frame(76, "any", false);
    let result = &planned.result;
    let code = ErrorCode::from_u8(result.error_code).unwrap();
    if planned.status == GoalStatusEnum::Succeeded {
        let pose = planned.pose.expect("the estimated pose was published");
        assert_eq!(pose.pose, result.object_pose.pose);
        let trajectory = planned
            .trajectory
            .expect("the planned motion was published");
        assert_eq!(trajectory.points.len(), 3);
    } else {
        // The compact model is weak: no object found, or none graspable where it put it.
        assert_eq!(code, ErrorCode::AttemptsExhausted, "{}", result.message);
        let attempt = &result.attempts[0];
        let failure = ErrorCode::from_u8(attempt.failure_code).unwrap();
        assert!(
            [ErrorCode::ObjectNotFound, ErrorCode::NoGrasp].contains(&failure),
            "{failure:?}: {}",
            attempt.failure_reason
        );
        assert!(!attempt.failure_reason.is_empty());
        assert_eq!(
            planned.pose.is_some(),
            failure == ErrorCode::NoGrasp,
            "a pose is published exactly when one was found: {}",
            attempt.failure_reason
        );
        assert!(planned.trajectory.is_none());
    }
}
