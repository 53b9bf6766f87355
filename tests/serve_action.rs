//! The pick action over loopback DDS: a real ros2-client action client against the server,
//! each test on its own DDS domain. The pipeline is a scripted one (known poses, set stage
//! times and failures), so what is checked is the ROS layer: goal semantics, feedback,
//! results, cancel, busy policy, time limit, and steadiness over many goals.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

mod serve_support;

use std::time::{Duration, Instant};

use densegrasp::serve::msgs::PickGoal;
use densegrasp::serve::BusyPolicy;
use densegrasp::serve::PickOutcome;
use densegrasp::serve::{ErrorCode, Stage};
use ros2_client::action::GoalStatusEnum;
use ros2_client::ServiceMapping;
use serve_support::*;

#[test]
fn a_goal_succeeds_on_its_second_attempt_with_the_full_feedback_sequence() {
    let stage_time = Duration::from_millis(20);
    let mut rig = rig(
        61,
        config(BusyPolicy::Reject),
        Scripted::boxed(stage_time, 1),
    );
    let outcome = rig.run(async |c, _| c.pick(goal("021_bleach_cleanser"), WAIT, |_| false).await);
    let (status, result, feedback) = finished(outcome.unwrap());
    assert_eq!(status, GoalStatusEnum::Succeeded);
    assert!(result.success);
    assert_eq!(result.error_code, ErrorCode::None as u8);
    assert_eq!(result.object_name, "021_bleach_cleanser");
    let expected: Vec<(u32, Stage)> = [1, 2]
        .into_iter()
        .flat_map(|n| Stage::FULL_ATTEMPT.map(|s| (n, s)))
        .collect();
    assert_eq!(stages(&feedback), expected);
    assert_eq!(
        feedback[0].best_score, 0.0,
        "no plan before the first planning stage"
    );
    assert_eq!(feedback[2].best_score, SCORE);
    assert!(feedback.windows(2).all(|w| w[1].elapsed >= w[0].elapsed));
    // Attempts: the first failed in verify with its reason, the second succeeded.
    assert_eq!(result.attempts.len(), 2);
    assert_eq!(
        result.attempts[0].failure_code,
        ErrorCode::GraspFailed as u8
    );
    assert!(result.attempts[0].failure_reason.contains("slipped"));
    assert!(result.attempts[1].success && result.attempts[1].number == 2);
    // Poses come back as sent by the pipeline, in the configured camera frame.
    let frame = config(BusyPolicy::Reject).frames.camera;
    assert_eq!(result.object_pose.header.frame_id, frame);
    let got = result.object_pose.pose.to_isometry();
    assert!((got.translation.vector - object_pose().translation.vector).norm() < 1e-12);
    assert!(got.rotation.angle_to(&object_pose().rotation) < 1e-9);
    // The covariance too, row-major: (4 mm)² on the translation diagonal, (2°)²/3 on the
    // rotation's, the x–rotation-about-y entry at (0, 4) and (4, 0), nothing else.
    let c = result.object_pose_covariance.0;
    let rotation = 2.0_f64.to_radians().powi(2) / 3.0;
    for (k, value) in c.iter().enumerate() {
        let (row, col) = (k / 6, k % 6);
        let want = match (row, col) {
            (r, c) if r == c && r < 3 => 0.004_f64.powi(2),
            (r, c) if r == c => rotation,
            (0, 4) | (4, 0) => 1e-5,
            _ => 0.0,
        };
        assert!(
            (value - want).abs() < 1e-15,
            "({row}, {col}): {value}, not {want}"
        );
    }
    let grasp = result.grasp_pose.pose.to_isometry();
    let want = object_pose() * grasp_offset();
    assert!((grasp.translation.vector - want.translation.vector).norm() < 1e-12);
    // Timings: each stage slept `stage_time` per call (2 attempts × 1 perceive, 3 execute…).
    let t = &result.timings;
    let s = stage_time.as_secs_f64();
    assert!(
        t.perceive >= 2.0 * s && t.execute >= 6.0 * s && t.verify >= 2.0 * s,
        "{t:?}"
    );
    assert!(
        t.total >= t.perceive + t.plan + t.execute + t.verify - 1e-9,
        "{t:?}"
    );
}

#[test]
fn plan_only_stops_after_planning() {
    let mut rig = rig(
        62,
        config(BusyPolicy::Reject),
        Scripted::boxed(Duration::ZERO, 0),
    );
    let outcome = rig.run(async |c, _| {
        c.pick(
            PickGoal {
                plan_only: true,
                ..goal("any")
            },
            WAIT,
            |_| false,
        )
        .await
    });
    let (status, result, feedback) = finished(outcome.unwrap());
    assert_eq!(status, GoalStatusEnum::Succeeded);
    assert_eq!(
        stages(&feedback),
        vec![(1, Stage::Perceiving), (1, Stage::Planning)]
    );
    assert_eq!(
        result.object_name, OBJECTS[0],
        "`any` resolves to the object perceived"
    );
    assert_eq!(result.attempts[0].grasp_score, SCORE);
}

#[test]
fn cancel_mid_way_ends_canceled_and_the_node_keeps_serving() {
    let mut rig = rig(
        63,
        config(BusyPolicy::Reject),
        Scripted::boxed(Duration::from_millis(60), 0),
    );
    let (canceled, next) = rig.run(async |c, _| {
        let canceled = c
            .pick(goal("011_banana"), WAIT, |f| {
                f.stage == Stage::Approaching as u8
            })
            .await;
        let next = c
            .pick(
                PickGoal {
                    plan_only: true,
                    ..goal("011_banana")
                },
                WAIT,
                |_| false,
            )
            .await;
        (canceled, next)
    });
    let (status, result, feedback) = finished(canceled.unwrap());
    assert_eq!(status, GoalStatusEnum::Canceled);
    assert_eq!(result.error_code, ErrorCode::Canceled as u8);
    assert!(!result.success);
    // The cancel lands during Approaching; the server stops before the next stage but one at most.
    let seen: Vec<Stage> = stages(&feedback).into_iter().map(|(_, s)| s).collect();
    assert!(
        seen.starts_with(&[Stage::Perceiving, Stage::Planning, Stage::Approaching]),
        "{seen:?}"
    );
    assert!(
        !seen.contains(&Stage::Verifying) && seen.len() <= 4,
        "{seen:?}"
    );
    assert_eq!(finished(next.unwrap()).0, GoalStatusEnum::Succeeded);
}

#[test]
fn busy_server_rejects_under_reject_policy() {
    let mut rig = rig(
        64,
        config(BusyPolicy::Reject),
        Scripted::boxed(Duration::from_millis(50), 0),
    );
    let (first, second) = rig.run_pair(async |a, b| {
        let first = a.pick(goal("011_banana"), WAIT, |_| false);
        let second = async {
            smol::Timer::after(Duration::from_millis(120)).await;
            b.pick(goal("021_bleach_cleanser"), WAIT, |_| false).await
        };
        futures::join!(first, second)
    });
    assert_eq!(finished(first.unwrap()).0, GoalStatusEnum::Succeeded);
    match second.unwrap() {
        PickOutcome::Rejected(r) => {
            assert_eq!(r.error_code, ErrorCode::Busy as u8);
            assert!(r.reason.contains("busy_policy: reject"), "{}", r.reason);
        }
        other => panic!("expected a rejection, got {other:?}"),
    }
}

#[test]
fn busy_server_queues_under_queue_policy() {
    let mut rig = rig(
        65,
        config(BusyPolicy::Queue),
        Scripted::boxed(Duration::from_millis(40), 0),
    );
    let ((first, first_done), (second, second_sent, second_done)) = rig.run_pair(async |a, b| {
        let first = async {
            let outcome = a.pick(goal("011_banana"), WAIT, |_| false).await;
            (outcome, Instant::now())
        };
        let second = async {
            smol::Timer::after(Duration::from_millis(100)).await;
            let sent = Instant::now();
            let outcome = b.pick(goal("021_bleach_cleanser"), WAIT, |_| false).await;
            (outcome, sent, Instant::now())
        };
        futures::join!(first, second)
    });
    assert_eq!(finished(first.unwrap()).0, GoalStatusEnum::Succeeded);
    let (status, result, _) = finished(second.unwrap());
    assert_eq!(status, GoalStatusEnum::Succeeded);
    assert_eq!(result.object_name, "021_bleach_cleanser");
    // It waited for the first: from sending to its result took its own run plus the rest of
    // the first goal's.
    assert!(first_done < second_done);
    let waited = first_done.duration_since(second_sent).as_secs_f64();
    let round_trip = second_done.duration_since(second_sent).as_secs_f64();
    assert!(
        waited > 0.05,
        "the second goal was sent after the first ended"
    );
    assert!(
        round_trip >= result.timings.total + 0.8 * waited,
        "{round_trip} vs {:?} + {waited}",
        result.timings
    );
}

#[test]
fn unknown_objects_and_bad_limits_are_rejected_with_the_reason() {
    let mut rig = rig(
        66,
        config(BusyPolicy::Reject),
        Scripted::boxed(Duration::ZERO, 0),
    );
    let (unknown, negative, too_many) = rig.run(async |c, _| {
        (
            c.pick(goal("012_strawberry"), WAIT, |_| false).await,
            c.pick(
                PickGoal {
                    time_limit: -1.0,
                    ..goal("any")
                },
                WAIT,
                |_| false,
            )
            .await,
            c.pick(
                PickGoal {
                    max_attempts: 1000,
                    ..goal("any")
                },
                WAIT,
                |_| false,
            )
            .await,
        )
    });
    let rejection = |o: Result<PickOutcome, _>| match o.unwrap() {
        PickOutcome::Rejected(r) => r,
        other => panic!("expected a rejection, got {other:?}"),
    };
    let r = rejection(unknown);
    assert_eq!(r.error_code, ErrorCode::UnknownObject as u8);
    assert!(
        r.reason.contains("012_strawberry") && r.reason.contains("011_banana"),
        "{}",
        r.reason
    );
    let r = rejection(negative);
    assert_eq!(r.error_code, ErrorCode::InvalidGoal as u8);
    assert!(r.reason.contains("time_limit"), "{}", r.reason);
    let r = rejection(too_many);
    assert_eq!(r.error_code, ErrorCode::InvalidGoal as u8);
    assert!(r.reason.contains("max_attempts"), "{}", r.reason);
}

#[test]
fn the_time_limit_aborts_with_the_timeout_code() {
    let stage_time = Duration::from_millis(200);
    let mut rig = rig(
        67,
        config(BusyPolicy::Reject),
        Scripted::boxed(stage_time, 0),
    );
    let limit = 0.5;
    let (outcome, took) = rig.run(async |c, _| {
        let sent = Instant::now();
        let outcome = c
            .pick(
                PickGoal {
                    time_limit: limit,
                    ..goal("011_banana")
                },
                WAIT,
                |_| false,
            )
            .await;
        (outcome, sent.elapsed())
    });
    let (status, result, _) = finished(outcome.unwrap());
    assert_eq!(status, GoalStatusEnum::Aborted);
    assert_eq!(result.error_code, ErrorCode::Timeout as u8);
    assert!(result.message.contains("time limit"), "{}", result.message);
    // Aborted at the limit (mid-stage), not at the end of the stage in flight or later.
    assert!(
        result.timings.total >= limit && result.timings.total < limit + 0.15,
        "{:?}",
        result.timings
    );
    assert!(took < Duration::from_secs_f64(limit + 1.0), "{took:?}");
}

#[test]
fn fast_dds_and_cyclone_mapping_clients_are_served_side_by_side() {
    // The shipped config tells the request conventions apart per request: a ros2-client client
    // of each mapping, goals in flight at once.
    let mut config = config(BusyPolicy::Queue);
    config.ros.service_mapping = densegrasp::serve::ServiceMappingName::Auto;
    let mut rig = rig(69, config, Scripted::boxed(Duration::from_millis(30), 0));
    let (enhanced, cyclone) = rig.run_pair_mapped(ServiceMapping::Cyclone, async |a, b| {
        futures::join!(
            a.pick(goal("011_banana"), WAIT, |_| false),
            b.pick(goal("021_bleach_cleanser"), WAIT, |_| false)
        )
    });
    for (outcome, object) in [(enhanced, "011_banana"), (cyclone, "021_bleach_cleanser")] {
        let (status, result, feedback) = finished(outcome.unwrap());
        assert_eq!(status, GoalStatusEnum::Succeeded, "{object}");
        assert_eq!(result.object_name, object);
        assert_eq!(
            stages(&feedback).len(),
            Stage::FULL_ATTEMPT.len(),
            "{object}"
        );
    }
}

#[test]
fn every_goal_stays_in_the_status_list_until_its_result_expires() {
    let mut config = config(BusyPolicy::Reject);
    let timeout = 1.5;
    config.goals.result_timeout = timeout;
    let mut rig = rig(70, config, Scripted::boxed(Duration::ZERO, 0));
    let (ids, listed, kept, after) = rig.run(async |c, _| {
        let mut ids = Vec::new();
        for object in OBJECTS {
            match c.pick(goal(object), WAIT, |_| false).await.unwrap() {
                PickOutcome::Finished { goal_id, .. } => ids.push(goal_id),
                other => panic!("{other:?}"),
            }
        }
        let listed = c
            .status_when(WAIT, |list| {
                list.len() == 2 && list.iter().all(|s| s.status == GoalStatusEnum::Succeeded)
            })
            .await
            .unwrap();
        let kept = c.result_of(ids[0], WAIT).await.unwrap();
        let expired = Instant::now();
        c.status_when(WAIT, |list| list.is_empty()).await.unwrap();
        let after = (c.result_of(ids[0], WAIT).await.unwrap(), expired.elapsed());
        (ids, listed, kept, after)
    });
    // Both goals listed, in acceptance order, though the second came after the first ended.
    let listed: Vec<_> = listed.iter().map(|s| s.goal_info.goal_id).collect();
    assert_eq!(listed, ids);
    // A later request gets the kept result: the first goal's.
    assert_eq!(kept.0, GoalStatusEnum::Succeeded);
    assert_eq!(kept.1.object_name, OBJECTS[0]);
    // Once expired, the goal answers as an unknown one: status UNKNOWN, an empty result.
    let ((status, result), waited) = after;
    assert_eq!(status, GoalStatusEnum::Unknown);
    assert_eq!(result, densegrasp::serve::msgs::PickResult::default());
    assert!(waited.as_secs_f64() < timeout + 1.0, "{waited:?}");
}
