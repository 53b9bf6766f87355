use super::*;

type Table = GoalTable<&'static str, u32>;

fn id(n: u8) -> GoalId {
    // Distinct, non-zero ids from the CDR bytes of a UUID.
    let mut bytes = [0_u8; 16];
    bytes[0] = n;
    ros2_client::dds::rustdds::serialization::deserialize_from_cdr_with_rep_id::<GoalId>(
        &bytes,
        ros2_client::dds::rustdds::RepresentationIdentifier::CDR_LE,
    )
    .unwrap()
    .0
}

fn at(sec: i32) -> Time {
    Time::new(sec, 0)
}

fn info(goal: GoalId, stamp: Time) -> GoalInfo {
    GoalInfo {
        goal_id: goal,
        stamp,
    }
}

fn statuses(table: &Table) -> Vec<(GoalId, GoalStatusEnum)> {
    table
        .status_list()
        .into_iter()
        .map(|s| (s.goal_info.goal_id, s.status))
        .collect()
}

fn status_of(table: &Table, goal: GoalId) -> Option<GoalStatusEnum> {
    statuses(table)
        .into_iter()
        .find_map(|(g, s)| (g == goal).then_some(s))
}

#[test]
fn the_status_list_keeps_every_goal_until_its_result_expires() {
    let mut table = Table::default();
    let t0 = Instant::now();
    for n in 1..=3 {
        table.accept(id(n), at(n.into())).unwrap();
    }
    table.execute(&id(1)).unwrap();
    table
        .finish(&id(1), GoalStatusEnum::Succeeded, "one", t0)
        .unwrap();
    table.execute(&id(2)).unwrap();
    assert_eq!(
        statuses(&table),
        vec![
            (id(1), GoalStatusEnum::Succeeded),
            (id(2), GoalStatusEnum::Executing),
            (id(3), GoalStatusEnum::Accepted),
        ]
    );
    let timeout = Duration::from_secs(10);
    assert_eq!(
        table.expire(t0 + timeout, timeout),
        0,
        "kept up to the timeout"
    );
    assert_eq!(
        table.expire(t0 + timeout + Duration::from_millis(1), timeout),
        1
    );
    assert_eq!(
        statuses(&table),
        vec![
            (id(2), GoalStatusEnum::Executing),
            (id(3), GoalStatusEnum::Accepted)
        ]
    );
    // Goals that have not ended never expire.
    assert_eq!(table.expire(t0 + 100 * timeout, timeout), 0);
}

#[test]
fn result_requests_wait_for_the_end_and_expired_goals_are_unknown() {
    let mut table = Table::default();
    let t0 = Instant::now();
    table.accept(id(1), at(1)).unwrap();
    assert_eq!(table.result_for(&id(1), 10), ResultAnswer::Parked);
    assert_eq!(table.result_for(&id(1), 11), ResultAnswer::Parked);
    assert_eq!(table.result_for(&id(9), 12), ResultAnswer::Unknown);
    let waiting = table
        .finish(&id(1), GoalStatusEnum::Aborted, "gave up", t0)
        .unwrap();
    assert_eq!(waiting, vec![10, 11]);
    assert_eq!(
        table.result_for(&id(1), 13),
        ResultAnswer::Ready(GoalStatusEnum::Aborted, "gave up")
    );
    table.expire(t0 + Duration::from_secs(2), Duration::from_secs(1));
    assert_eq!(table.result_for(&id(1), 14), ResultAnswer::Unknown);
    assert!(!table.contains(&id(1)));
}

#[test]
fn a_goal_ends_once_and_only_with_a_terminal_status() {
    let mut table = Table::default();
    let now = Instant::now();
    table.accept(id(1), at(1)).unwrap();
    assert_eq!(table.accept(id(1), at(2)), Err(GoalError::Duplicate(id(1))));
    assert_eq!(
        table.finish(&id(1), GoalStatusEnum::Executing, "x", now),
        Err(GoalError::NotTerminal(GoalStatusEnum::Executing))
    );
    table
        .finish(&id(1), GoalStatusEnum::Succeeded, "x", now)
        .unwrap();
    assert_eq!(
        table.finish(&id(1), GoalStatusEnum::Aborted, "y", now),
        Err(GoalError::Ended(id(1), GoalStatusEnum::Succeeded))
    );
    assert_eq!(
        table.execute(&id(1)),
        Err(GoalError::Ended(id(1), GoalStatusEnum::Succeeded))
    );
    assert_eq!(table.execute(&id(2)), Err(GoalError::Unknown(id(2))));
}

#[test]
fn cancel_follows_the_cancel_goal_service_rules() {
    let mut table = Table::default();
    let now = Instant::now();
    for n in 1..=4 {
        table.accept(id(n), at(n.into())).unwrap();
    }
    table.execute(&id(1)).unwrap();
    table
        .finish(&id(4), GoalStatusEnum::Succeeded, "done", now)
        .unwrap();
    // An unknown id alone.
    let (code, canceling) = table.cancel(&info(id(9), Time::ZERO));
    assert_eq!(code, CancelGoalResponseEnum::UnknownGoal);
    assert!(canceling.is_empty());
    // An ended goal.
    assert_eq!(
        table.cancel(&info(id(4), Time::ZERO)).0,
        CancelGoalResponseEnum::GoalTerminated
    );
    // Everything accepted at or before t = 2: goals 1 (executing) and 2 (accepted).
    let (code, canceling) = table.cancel(&info(GoalId::ZERO, at(2)));
    assert_eq!(code, CancelGoalResponseEnum::None);
    let ids: Vec<GoalId> = canceling.iter().map(|i| i.goal_id).collect();
    assert_eq!(ids, vec![id(1), id(2)]);
    assert_eq!(canceling[1].stamp, at(2));
    assert_eq!(status_of(&table, id(1)), Some(GoalStatusEnum::Canceling));
    // Canceling goals are not canceled again; a canceled-before-start goal stays canceling.
    assert_eq!(
        table.cancel(&info(id(2), Time::ZERO)).0,
        CancelGoalResponseEnum::Rejected
    );
    table.execute(&id(2)).unwrap();
    assert_eq!(status_of(&table, id(2)), Some(GoalStatusEnum::Canceling));
    // Zero id and zero stamp: all that are left (goal 3).
    let (code, canceling) = table.cancel(&info(GoalId::ZERO, Time::ZERO));
    assert_eq!(code, CancelGoalResponseEnum::None);
    assert_eq!(canceling.len(), 1);
    assert_eq!(canceling[0].goal_id, id(3));
    // An unknown id with a stamp still cancels by the stamp (nothing left: rejected).
    let (code, canceling) = table.cancel(&info(id(9), at(10)));
    assert_eq!(code, CancelGoalResponseEnum::Rejected);
    assert!(canceling.is_empty());
}
