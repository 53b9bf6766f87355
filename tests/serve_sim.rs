//! `sim` mode over loopback DDS with the real components: the simulated table of
//! sim-harness rendered by the head camera, the grasp planner with whole-body IK, and the
//! grasp-success judge against the true poses. Few goals, debug builds: each attempt renders
//! a 640 × 480 frame and plans.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

mod serve_support;

use std::time::Duration;

use densegrasp::serve::msgs::{
    Detection3DArray, Marker, MarkerArray, PickFeedback, PickGoal, PickResult, PoseStamped,
    TfMessage,
};
use densegrasp::serve::until_matched;
use densegrasp::serve::{BusyPolicy, WorldConfig};
use densegrasp::serve::{ErrorCode, Stage};
use nalgebra::Isometry3;
use robot_model::{JointConfig, RobotModel};
use ros2_client::action::GoalStatusEnum;
use ros2_client::{MessageTypeName, Name, Node, QosProfile, Subscription};
use serve_support::*;
use sim_harness::catalog::Catalog;
use sim_harness::protocol::{PoseNoise, PoseSourceKind, ProtocolConfig};

/// Goals here render and plan on a debug build: seconds, not milliseconds.
const SIM_WAIT: Duration = Duration::from_secs(240);

fn sim_goal(name: &str, attempts: u32) -> PickGoal {
    PickGoal {
        max_attempts: attempts,
        time_limit: 300.0,
        ..goal(name)
    }
}

/// The head camera's pose in the world while the robot observes, by the robot model's FK of
/// the config's posture (independent of the table code).
fn world_from_camera(protocol: &ProtocolConfig) -> Isometry3<f64> {
    let mut q = JointConfig::new();
    for (joint, value) in &protocol.observe_joints {
        q.set(joint, *value);
    }
    RobotModel::hsrb().camera_pose(&q).unwrap()
}

/// The result's object pose lies on the configured table, and the grasp is at the object.
fn assert_on_the_table(result: &PickResult, protocol: &ProtocolConfig) {
    let p = assert_pose_on_the_table(&result.object_pose.pose, protocol);
    let camera = world_from_camera(protocol);
    let grasp = camera * result.grasp_pose.pose.to_isometry();
    let reach = (grasp.translation.vector - p).norm();
    assert!(reach < 0.2, "the hand is {reach} m from the object");
}

/// A camera-frame pose on the configured table top; its world position.
fn assert_pose_on_the_table(
    pose: &densegrasp::serve::msgs::Pose,
    protocol: &ProtocolConfig,
) -> nalgebra::Vector3<f64> {
    let object = world_from_camera(protocol) * pose.to_isometry();
    let p = object.translation.vector;
    let t = &protocol.scene.table;
    assert!(
        (p.x - t.centre_x).abs() < t.size[0] / 2.0 && p.y.abs() < t.size[1] / 2.0,
        "object at {p:?} is off the table"
    );
    assert!(
        p.z > t.height && p.z < t.height + 0.3,
        "object at {p:?} is not on the table top at {}",
        t.height
    );
    p
}

/// The judge's reason names in failure messages, with the code and stage each is reported at.
const JUDGED: [(&str, ErrorCode, Stage); 5] = [
    (
        "collision_on_approach",
        ErrorCode::ExecutionFailed,
        Stage::Approaching,
    ),
    ("missed_contact", ErrorCode::GraspFailed, Stage::Closing),
    ("slipped_on_lift", ErrorCode::GraspFailed, Stage::Lifting),
    (
        "collision_on_lift",
        ErrorCode::ExecutionFailed,
        Stage::Lifting,
    ),
    ("dropped_in_shake", ErrorCode::GraspFailed, Stage::Verifying),
];

/// The last stage reported for attempt `number`.
fn last_stage(feedback: &[PickFeedback], number: u32) -> Option<Stage> {
    stages(feedback)
        .into_iter()
        .rev()
        .find(|(n, _)| *n == number)
        .map(|(_, s)| s)
}

#[test]
fn oracle_poses_pick_an_object_which_then_leaves_the_table() {
    let protocol = protocol_config();
    let mut rig = rig_with(
        73,
        config(BusyPolicy::Reject),
        sim_pipeline(PoseSourceKind::Oracle, protocol.clone()),
    );
    let object = "005_tomato_soup_can";
    let (first, again) = rig.run(async |c, _| {
        (
            c.pick(sim_goal(object, 1), SIM_WAIT, |_| false).await,
            c.pick(sim_goal(object, 1), SIM_WAIT, |_| false).await,
        )
    });
    let (status, result, feedback) = finished(first.unwrap());
    assert_eq!(status, GoalStatusEnum::Succeeded, "{}", result.message);
    assert!(result.success);
    assert_eq!(result.error_code, ErrorCode::None as u8);
    assert_eq!(result.object_name, object);
    let expected: Vec<(u32, Stage)> = Stage::FULL_ATTEMPT.map(|s| (1, s)).to_vec();
    assert_eq!(stages(&feedback), expected);
    assert!(result.attempts[0].grasp_score > 0.0);
    assert_eq!(
        feedback.last().unwrap().best_score,
        result.attempts[0].grasp_score
    );
    assert_on_the_table(&result, &protocol);
    assert!(result.timings.perceive > 0.0 && result.timings.plan > 0.0);
    // The oracle's covariance, isotropic and so the same in the camera frame: (1 mm)² per
    // axis, (0.1°)²/3 per rotation component.
    let c = result.object_pose_covariance.0;
    let rotation = 0.1_f64.to_radians().powi(2) / 3.0;
    for k in 0..6 {
        let want = if k < 3 { 1e-6 } else { rotation };
        let got = c[7 * k];
        assert!(
            (got - want).abs() < 1e-9 * want,
            "({k}, {k}): {got}, not {want}"
        );
    }
    assert!((0..36).filter(|k| k % 7 != 0).all(|k| c[k].abs() < 1e-15));
    // Picked objects are gone: the same request now finds nothing.
    let (status, result, _) = finished(again.unwrap());
    assert_eq!(status, GoalStatusEnum::Aborted);
    assert_eq!(result.error_code, ErrorCode::AttemptsExhausted as u8);
    assert_eq!(
        result.attempts[0].failure_code,
        ErrorCode::ObjectNotFound as u8
    );
    assert!(
        result.attempts[0]
            .failure_reason
            .contains("not on the table"),
        "{}",
        result.attempts[0].failure_reason
    );
}

#[test]
fn a_grasp_the_judge_fails_is_reported_with_its_code_where_it_happened() {
    // Positions off by centimetres (orientations true): nominal plans made on them miss the
    // true object or run into it (robust scoring would plan around the noise).
    let mut protocol = protocol_config();
    protocol.noise = PoseNoise {
        translation_sigma: 0.05,
        rotation_sigma_deg: 0.0,
    };
    protocol.planner.robust.enabled = false;
    let mut rig = rig_with(
        74,
        config(BusyPolicy::Reject),
        sim_pipeline(PoseSourceKind::Noisy, protocol),
    );
    let outcome = rig.run(async |c, _| {
        c.pick(sim_goal("005_tomato_soup_can", 6), SIM_WAIT, |_| false)
            .await
    });
    let (status, result, feedback) = finished(outcome.unwrap());
    let mut judged = 0;
    for attempt in result.attempts.iter().filter(|a| !a.success) {
        let reason = &attempt.failure_reason;
        let stage = last_stage(&feedback, attempt.number);
        match JUDGED.iter().find(|(name, _, _)| reason.starts_with(name)) {
            Some((_, code, at)) => {
                judged += 1;
                assert_eq!(attempt.failure_code, *code as u8, "{reason}");
                assert_eq!(stage, Some(*at), "{reason}");
                assert!(reason.contains("pose error ADD-S"), "{reason}");
            }
            // The noise can also leave no plan: reported at planning.
            None => {
                assert_eq!(attempt.failure_code, ErrorCode::NoGrasp as u8, "{reason}");
                assert_eq!(stage, Some(Stage::Planning), "{reason}");
            }
        }
    }
    assert!(judged >= 1, "no attempt failed in the judge: {result:?}");
    match status {
        GoalStatusEnum::Succeeded => assert!(result.attempts.last().unwrap().success),
        GoalStatusEnum::Aborted => {
            assert_eq!(result.error_code, ErrorCode::AttemptsExhausted as u8)
        }
        other => panic!("unexpected status {other:?}: {}", result.message),
    }
}

#[test]
fn densefusion_poses_end_to_end() {
    let config = config(BusyPolicy::Reject);
    let WorldConfig::Sim(sim) = &config.world else {
        panic!("the shipped server config is in sim mode");
    };
    let pose_topic = sim.pose_topic.clone();
    let mut rig = rig_with(
        75,
        config.clone(),
        sim_pipeline(PoseSourceKind::Densefusion, protocol_config()),
    );
    let node = &mut rig.node;
    let t = node
        .create_topic(
            &Name::parse(&pose_topic).unwrap(),
            MessageTypeName::new("geometry_msgs", "PoseStamped"),
            &QosProfile::publisher_default(),
        )
        .unwrap();
    let poses: Subscription<PoseStamped> = node.create_subscription(&t, None).unwrap();
    let outcome = rig.run(async |c, node| {
        until_matched(|| poses.wait_for_publisher(node)).await;
        smol::Timer::after(Duration::from_millis(300)).await;
        c.pick(sim_goal("005_tomato_soup_can", 1), SIM_WAIT, |_| false)
            .await
    });
    let (status, result, feedback) = finished(outcome.unwrap());
    // The compact model is weak: the pick may fail, but only for a perception or grasp
    // reason, with the attempt's reason given.
    let code = ErrorCode::from_u8(result.error_code).unwrap();
    let allowed = [
        ErrorCode::None,
        ErrorCode::AttemptsExhausted,
        ErrorCode::ObjectNotFound,
        ErrorCode::NoGrasp,
        ErrorCode::ExecutionFailed,
        ErrorCode::GraspFailed,
    ];
    assert!(allowed.contains(&code), "{code:?}: {}", result.message);
    assert_eq!(status == GoalStatusEnum::Succeeded, code == ErrorCode::None);
    assert_eq!(result.attempts.len(), 1);
    let attempt = &result.attempts[0];
    assert!(attempt.success || !attempt.failure_reason.is_empty());
    assert_eq!(stages(&feedback)[0], (1, Stage::Perceiving));
    let mut published = Vec::new();
    while let Ok(Some((pose, _))) = poses.take() {
        published.push(pose);
    }
    if attempt.failure_code != ErrorCode::ObjectNotFound as u8 {
        // DenseFusion found the object: its pose came back, in front of the camera, and was
        // published with the others it found.
        assert!(!result.object_name.is_empty());
        let z = result.object_pose.pose.position.z;
        assert!(z > 0.3 && z < 2.0, "{z}");
        // Perception's covariance: symmetric, every variance within perception's bounds
        // (1 mm / 0.5° to 5 cm / 45° per block).
        let c = result.object_pose_covariance.0;
        assert!((0..36).all(|k| (c[k] - c[(k % 6) * 6 + k / 6]).abs() < 1e-15));
        for k in 0..6 {
            let (lo, hi) = if k < 3 {
                (1e-3_f64, 0.05_f64)
            } else {
                (0.5_f64.to_radians(), 45.0_f64.to_radians())
            };
            let sigma = c[7 * k].sqrt();
            let within = sigma >= lo * (1.0 - 1e-9) && sigma <= hi * (1.0 + 1e-9);
            assert!(within, "σ {k}: {sigma}");
        }
        assert!(
            published.iter().any(|p| p.pose == result.object_pose.pose),
            "{published:?}"
        );
    }
    assert!(published
        .iter()
        .all(|p| p.header.frame_id == config.frames.camera));
}

fn subscribe<M: 'static>(
    node: &mut Node,
    name: &str,
    package: &str,
    type_name: &str,
) -> Subscription<M> {
    let qos =
        QosProfile::publisher_default().history(ros2_client::qos::History::KeepLast { depth: 100 });
    let t = node
        .create_topic(
            &Name::parse(name).unwrap(),
            MessageTypeName::new(package, type_name),
            &qos,
        )
        .unwrap();
    node.create_subscription(&t, None).unwrap()
}

fn drain<M: serde::de::DeserializeOwned + 'static>(sub: &Subscription<M>) -> Vec<M> {
    std::iter::from_fn(|| sub.take().ok().flatten().map(|(m, _)| m)).collect()
}

fn close(a: &densegrasp::serve::msgs::Pose, b: &densegrasp::serve::msgs::Pose) -> bool {
    let (a, b) = (a.to_isometry(), b.to_isometry());
    (a.translation.vector - b.translation.vector).norm() < 1e-9
        && a.rotation.angle_to(&b.rotation) < 1e-6
}

#[test]
fn every_look_is_published_as_detections_markers_and_frames() {
    let protocol = protocol_config();
    let config = config(BusyPolicy::Reject);
    let camera = config.frames.camera.clone();
    let mut rig = rig_with(
        76,
        config,
        sim_pipeline(PoseSourceKind::Oracle, protocol.clone()),
    );
    // The names docs/ros2.md gives: the node's private topics and /tf.
    let detections: Subscription<Detection3DArray> = subscribe(
        &mut rig.node,
        "/densegrasp/detections",
        "vision_msgs",
        "Detection3DArray",
    );
    let markers: Subscription<MarkerArray> = subscribe(
        &mut rig.node,
        "/densegrasp/markers",
        "visualization_msgs",
        "MarkerArray",
    );
    let tf: Subscription<TfMessage> = subscribe(&mut rig.node, "/tf", "tf2_msgs", "TFMessage");
    let latched = QosProfile::publisher_default()
        .durability(ros2_client::qos::Durability::TransientLocal)
        .history(ros2_client::qos::History::KeepLast { depth: 1 });
    let t = rig
        .node
        .create_topic(
            &Name::parse("/tf_static").unwrap(),
            MessageTypeName::new("tf2_msgs", "TFMessage"),
            &latched,
        )
        .unwrap();
    let tf_static: Subscription<TfMessage> = rig.node.create_subscription(&t, None).unwrap();
    let object = "006_mustard_bottle";
    let outcome = rig.run(async |c, node| {
        until_matched(|| async {
            futures::join!(
                detections.wait_for_publisher(node),
                markers.wait_for_publisher(node),
                tf.wait_for_publisher(node)
            );
        })
        .await;
        smol::Timer::after(Duration::from_millis(300)).await;
        let plan_only = PickGoal {
            plan_only: true,
            ..sim_goal(object, 1)
        };
        c.pick(plan_only, SIM_WAIT, |_| false).await
    });
    let received = std::time::SystemTime::now();
    let (status, result, _) = finished(outcome.unwrap());
    assert_eq!(status, GoalStatusEnum::Succeeded, "{}", result.message);

    // One look: every object on the table, each with its model's box, on the table top.
    let catalog = Catalog::from_config(&protocol.objects, root()).unwrap();
    let arrays = drain(&detections);
    assert_eq!(arrays.len(), 1, "one perception run, one array");
    let array = &arrays[0];
    assert_eq!(array.header.frame_id, camera);
    let mut ids: Vec<&str> = array.detections.iter().map(|d| d.id.as_str()).collect();
    ids.sort_unstable();
    let mut names: Vec<&str> = catalog.objects.iter().map(|m| m.name.as_str()).collect();
    names.sort_unstable();
    assert_eq!(ids, names, "the first table holds every catalog object");
    let stamp = std::time::UNIX_EPOCH
        + Duration::from_nanos(u64::try_from(array.header.stamp.to_nanos()).unwrap());
    assert!(received.duration_since(stamp).unwrap() < SIM_WAIT);
    for d in &array.detections {
        let model = catalog.objects.iter().find(|m| m.name == d.id).unwrap();
        assert_eq!(d.results.len(), 1);
        let hypothesis = &d.results[0];
        assert_eq!(hypothesis.hypothesis.class_id, d.id);
        assert!((0.0..=1.0).contains(&hypothesis.hypothesis.score));
        let size = model.bbox.size();
        assert!((d.bbox.size.x - size.x).abs() < 1e-12 && (d.bbox.size.z - size.z).abs() < 1e-12);
        assert_pose_on_the_table(&hypothesis.pose.pose, &protocol);
    }
    let target = array.detections.iter().find(|d| d.id == object).unwrap();
    assert!(close(
        &target.results[0].pose.pose,
        &result.object_pose.pose
    ));

    // Markers: the last look's cleared, then a box and a label per object; then the grasp.
    let marker_arrays = drain(&markers);
    assert_eq!(marker_arrays.len(), 2, "{marker_arrays:?}");
    let look = &marker_arrays[0].markers;
    assert_eq!(look[0].action, Marker::DELETEALL);
    let cubes: Vec<&Marker> = look
        .iter()
        .filter(|m| m.kind == Marker::CUBE && m.action == Marker::ADD)
        .collect();
    assert_eq!(cubes.len(), array.detections.len());
    for (cube, d) in cubes.iter().zip(&array.detections) {
        assert_eq!(cube.header.frame_id, camera);
        assert!(close(&cube.pose, &d.bbox.center));
        assert_eq!(
            (cube.scale.x, cube.scale.y, cube.scale.z),
            (d.bbox.size.x, d.bbox.size.y, d.bbox.size.z)
        );
    }
    let labels = look
        .iter()
        .filter(|m| m.kind == Marker::TEXT_VIEW_FACING)
        .count();
    assert_eq!(labels, array.detections.len());
    let arrow = &marker_arrays[1].markers[0];
    assert_eq!(arrow.kind, Marker::ARROW);
    let grasp = result.grasp_pose.pose.to_isometry();
    let tip = &arrow.points[1];
    assert!((nalgebra::Vector3::new(tip.x, tip.y, tip.z) - grasp.translation.vector).norm() < 1e-9);
    // The arrow points along the approach, hand_palm_link's +z.
    let tail = &arrow.points[0];
    let along = nalgebra::Vector3::new(tip.x - tail.x, tip.y - tail.y, tip.z - tail.z).normalize();
    assert!((along - grasp.rotation * nalgebra::Vector3::z()).norm() < 1e-9);

    // TF: a frame per object at its detected pose, then the grasp's.
    let frames: Vec<_> = drain(&tf).into_iter().flat_map(|m| m.transforms).collect();
    assert_eq!(frames.len(), array.detections.len() + 1);
    for d in &array.detections {
        let frame = frames
            .iter()
            .find(|f| f.child_frame_id == format!("densegrasp/{}", d.id))
            .unwrap();
        assert_eq!(frame.header.frame_id, camera);
        let t = frame.transform.translation;
        let p = d.results[0].pose.pose.position;
        assert!(
            (t.x - p.x).abs() < 1e-12 && (t.y - p.y).abs() < 1e-12 && (t.z - p.z).abs() < 1e-12
        );
    }
    let grasp_frame = frames
        .iter()
        .find(|f| f.child_frame_id == "densegrasp/grasp")
        .unwrap();
    // Nothing else publishes the simulated camera: world → camera on /tf_static, as the
    // robot model's forward kinematics of the observe posture puts it.
    let statics: Vec<_> = drain(&tf_static)
        .into_iter()
        .flat_map(|m| m.transforms)
        .collect();
    assert_eq!(statics.len(), 1);
    assert_eq!(
        (
            statics[0].header.frame_id.as_str(),
            statics[0].child_frame_id.as_str()
        ),
        ("world", camera.as_str())
    );
    let fk = world_from_camera(&protocol);
    let t = statics[0].transform.translation;
    assert!((nalgebra::Vector3::new(t.x, t.y, t.z) - fk.translation.vector).norm() < 1e-9);
    assert_eq!(
        grasp_frame.transform.rotation,
        result.grasp_pose.pose.orientation
    );
}
