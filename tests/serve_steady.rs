//! Steadiness over many goals: threads and memory of this process, which is why this test has
//! a binary of its own (tests running beside it would start and stop threads).
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

mod serve_support;

use densegrasp::serve::BusyPolicy;
use densegrasp::serve::Stage;
use ros2_client::action::GoalStatusEnum;
use serve_support::*;

fn threads() -> usize {
    std::fs::read_dir("/proc/self/task").unwrap().count()
}

fn rss_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap()
}

#[test]
fn a_hundred_goals_leave_threads_and_memory_flat_and_each_gets_one_result() {
    let mut rig = rig(
        68,
        config(BusyPolicy::Reject),
        Scripted::boxed(std::time::Duration::ZERO, 0),
    );
    let (before, after) = rig.run(async |c, _| {
        let mut run = async |n: usize| {
            for i in 0..n {
                let name = OBJECTS[i % 2];
                let (status, result, feedback) =
                    finished(c.pick(goal(name), WAIT, |_| false).await.unwrap());
                assert_eq!(status, GoalStatusEnum::Succeeded, "goal {i}");
                assert_eq!(
                    result.object_name, name,
                    "goal {i} got another goal's result"
                );
                assert_eq!(feedback.len(), Stage::FULL_ATTEMPT.len(), "goal {i}");
            }
        };
        run(20).await; // warm up: DDS buffers, allocator pools
        let before = (threads(), rss_kib());
        run(100).await;
        (before, (threads(), rss_kib()))
    });
    println!("threads, RSS KiB before {before:?}, after 100 goals {after:?}");
    assert_eq!(after.0, before.0, "thread count changed over 100 goals");
    let grown = after.1.saturating_sub(before.1);
    assert!(
        grown < 2048,
        "RSS grew by {grown} KiB over 100 goals ({before:?} → {after:?})"
    );
    assert_eq!(
        rig.client.unclaimed_results(),
        0,
        "a goal got more than one result"
    );
}
