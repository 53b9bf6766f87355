//! `topics` mode over loopback DDS: camera messages in (good, mis-sized, wrongly encoded,
//! missing), estimated pose and planned trajectory out, the node serving throughout.
//! The estimator and planner behind the camera stage are small stand-ins with analytic
//! outputs (the DenseFusion runtime and grasp planner are other crates' work).

mod serve_support;

use std::time::Duration;

use densegrasp::serve::codes::ErrorCode;
use densegrasp::serve::config::{BusyPolicy, TopicsConfig, WorldConfig};
use densegrasp::serve::msgs::{
    CameraInfo, Header, Image, JointTrajectory, PickGoal, PoseStamped, RegionOfInterest,
};
use densegrasp::serve::pipeline::{GraspPlan, JointMotion, Perception, StageResult, Target};
use densegrasp::serve::topics::{FrameEstimator, MotionPlanner, TopicsPipeline};
use nalgebra::{Isometry3, Translation3};
use perception::RgbdFrame;
use ros2_client::action::GoalStatusEnum;
use ros2_client::{MessageTypeName, Name, Node, Publisher, QosProfile, Subscription};
use serve_support::*;

/// Puts the object at the back-projected principal-point pixel: a pose that follows from the
/// frame alone, so the test knows it.
struct CentrePixel;

impl FrameEstimator for CentrePixel {
    fn estimate(&mut self, frame: &RgbdFrame, target: &Target) -> StageResult<Perception> {
        let k = frame.intrinsics;
        let (u, v) = (k.cx.round() as u32, k.cy.round() as u32);
        let z = f64::from(frame.depth_at(u, v));
        let p = k.back_project(f64::from(u), f64::from(v), z);
        Ok(Perception {
            object_name: match target {
                Target::Named(n) => n.clone(),
                Target::Any => OBJECTS[0].into(),
            },
            object_pose: Isometry3::from_parts(Translation3::from(p.coords), Default::default()),
            confidence: 1.0,
        })
    }
}

/// Lifts the arm to the object's depth over two seconds.
struct LiftToDepth;

impl MotionPlanner for LiftToDepth {
    fn plan(&mut self, perception: &Perception) -> StageResult<GraspPlan> {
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
        self.info.publish(camera_info()).unwrap();
        self.rgb.publish(rgb).unwrap();
        self.depth.publish(depth).unwrap();
    }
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
    let node = &mut rig.node;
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
    let poses: Subscription<PoseStamped> = node
        .create_subscription(&topic(node, &t.poses, "geometry_msgs", "PoseStamped"), None)
        .unwrap();
    let trajectories: Subscription<JointTrajectory> = node
        .create_subscription(
            &topic(node, &t.trajectory, "trajectory_msgs", "JointTrajectory"),
            None,
        )
        .unwrap();
    let plan = |name: &str| PickGoal {
        plan_only: true,
        time_limit: 5.0,
        ..goal(name)
    };
    let outcomes = rig.run(async |c, node| {
        futures::join!(
            camera.rgb.wait_for_subscription(node),
            camera.depth.wait_for_subscription(node),
            camera.info.wait_for_subscription(node),
            poses.wait_for_publisher(node),
            trajectories.wait_for_publisher(node),
        );
        smol::Timer::after(Duration::from_millis(300)).await;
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
