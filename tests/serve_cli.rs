//! `densegrasp serve` as its own process, in sim mode with the shipped config, answering a
//! client in this process over DDS.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

mod serve_support;

use std::time::Duration;

use densegrasp::serve::msgs::PickGoal;
use densegrasp::serve::BusyPolicy;
use densegrasp::serve::PickOutcome;
use densegrasp::serve::{ErrorCode, Stage};
use ros2_client::action::GoalStatusEnum;
use serve_support::*;

const DOMAIN: u16 = 72;

#[test]
fn the_serve_command_answers_goals_in_sim_mode() {
    let _server = ServerProcess::spawn(DOMAIN, &[("RUST_LOG", "warn")], None);
    let mut rig = client_rig(DOMAIN, &config(BusyPolicy::Reject));
    // The server loads the table and planner before it offers the action; goals render and
    // plan on a debug build.
    let wait = Duration::from_secs(240);
    let pick = PickGoal {
        max_attempts: 1,
        time_limit: 300.0,
        ..goal("005_tomato_soup_can")
    };
    let (known, unknown) = rig.run(async |c, _| {
        (
            c.pick(pick, wait, |_| false).await,
            c.pick(goal("banana"), wait, |_| false).await,
        )
    });
    // The shipped config: oracle poses on the first table of seed 4, where the can is picked.
    let (status, result, feedback) = finished(known.unwrap());
    assert_eq!(status, GoalStatusEnum::Succeeded, "{}", result.message);
    assert_eq!(result.error_code, ErrorCode::None as u8);
    assert_eq!(feedback.len(), Stage::FULL_ATTEMPT.len());
    match unknown.unwrap() {
        PickOutcome::Rejected(r) => {
            assert_eq!(r.error_code, ErrorCode::UnknownObject as u8);
            assert!(r.reason.contains("011_banana"), "{}", r.reason);
        }
        other => panic!("expected a rejection, got {other:?}"),
    }
}
