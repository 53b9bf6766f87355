//! The goals an action server knows, with the life ROS 2 gives them: accepted → executing
//! (→ canceling) → succeeded, aborted or canceled. A result is kept for the result timeout
//! after its goal ended; then the goal is forgotten and answers as one never seen (status
//! UNKNOWN, an empty result). Result requests for a goal still running wait here for its end.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use ros2_client::action::{GoalId, GoalInfo, GoalStatusEnum};
use ros2_client::action_msgs::{CancelGoalResponseEnum, GoalStatus};
use ros2_client::builtin_interfaces::Time;

/// A goal's entry: `Q` is whatever identifies a waiting result request.
struct Entry<R, Q> {
    info: GoalInfo,
    /// Acceptance order, for the status list.
    order: u64,
    status: GoalStatusEnum,
    result: Option<R>,
    ended_at: Option<Instant>,
    waiting: Vec<Q>,
}

pub fn is_terminal(status: GoalStatusEnum) -> bool {
    matches!(
        status,
        GoalStatusEnum::Succeeded | GoalStatusEnum::Aborted | GoalStatusEnum::Canceled
    )
}

/// What a result request gets now.
#[derive(Debug, PartialEq)]
pub enum ResultAnswer<R> {
    /// The goal has ended: its status and result.
    Ready(GoalStatusEnum, R),
    /// The goal is still running; the request was parked and comes back from `finish`.
    Parked,
    /// Never seen, or expired.
    Unknown,
}

#[derive(Debug, PartialEq, thiserror::Error)]
pub enum GoalError {
    #[error("goal {0:?} is already known")]
    Duplicate(GoalId),
    #[error("goal {0:?} is not known")]
    Unknown(GoalId),
    #[error("goal {0:?} has already ended ({1:?})")]
    Ended(GoalId, GoalStatusEnum),
    #[error("{0:?} is not a terminal status")]
    NotTerminal(GoalStatusEnum),
}

pub struct GoalTable<R, Q> {
    goals: BTreeMap<GoalId, Entry<R, Q>>,
    accepted: u64,
}

impl<R: Clone, Q> Default for GoalTable<R, Q> {
    fn default() -> Self {
        GoalTable {
            goals: BTreeMap::new(),
            accepted: 0,
        }
    }
}

impl<R: Clone, Q> GoalTable<R, Q> {
    pub fn contains(&self, id: &GoalId) -> bool {
        self.goals.contains_key(id)
    }

    pub fn accept(&mut self, id: GoalId, stamp: Time) -> Result<(), GoalError> {
        if self.contains(&id) {
            return Err(GoalError::Duplicate(id));
        }
        self.accepted += 1;
        self.goals.insert(
            id,
            Entry {
                info: GoalInfo { goal_id: id, stamp },
                order: self.accepted,
                status: GoalStatusEnum::Accepted,
                result: None,
                ended_at: None,
                waiting: Vec::new(),
            },
        );
        Ok(())
    }

    /// ACCEPTED → EXECUTING. A goal canceled before it started stays CANCELING.
    pub fn execute(&mut self, id: &GoalId) -> Result<(), GoalError> {
        let entry = self.goals.get_mut(id).ok_or(GoalError::Unknown(*id))?;
        match entry.status {
            GoalStatusEnum::Accepted => entry.status = GoalStatusEnum::Executing,
            GoalStatusEnum::Executing | GoalStatusEnum::Canceling => {}
            ended => return Err(GoalError::Ended(*id, ended)),
        }
        Ok(())
    }

    /// Ends a goal with a terminal `status`; returns the result requests that waited for it.
    pub fn finish(
        &mut self,
        id: &GoalId,
        status: GoalStatusEnum,
        result: R,
        now: Instant,
    ) -> Result<Vec<Q>, GoalError> {
        if !is_terminal(status) {
            return Err(GoalError::NotTerminal(status));
        }
        let entry = self.goals.get_mut(id).ok_or(GoalError::Unknown(*id))?;
        if is_terminal(entry.status) {
            return Err(GoalError::Ended(*id, entry.status));
        }
        entry.status = status;
        entry.result = Some(result);
        entry.ended_at = Some(now);
        Ok(std::mem::take(&mut entry.waiting))
    }

    /// Answers a result request, parking `request` while the goal runs.
    pub fn result_for(&mut self, id: &GoalId, request: Q) -> ResultAnswer<R> {
        match self.goals.get_mut(id) {
            None => ResultAnswer::Unknown,
            Some(entry) => match &entry.result {
                Some(result) => ResultAnswer::Ready(entry.status, result.clone()),
                None => {
                    entry.waiting.push(request);
                    ResultAnswer::Parked
                }
            },
        }
    }

    /// A `CancelGoal` request as `action_msgs/srv/CancelGoal` defines it: a zero id and zero
    /// stamp cancel every goal; a non-zero stamp cancels every goal accepted at or before it;
    /// a non-zero id cancels that goal (as well). Goals that can be (ACCEPTED, EXECUTING) move
    /// to CANCELING and are returned with the response code.
    pub fn cancel(&mut self, request: &GoalInfo) -> (CancelGoalResponseEnum, Vec<GoalInfo>) {
        let by_id = request.goal_id != GoalId::ZERO;
        let by_stamp = request.stamp != Time::ZERO;
        let named = by_id.then(|| self.goals.get(&request.goal_id)).flatten();
        if by_id && named.is_none() && !by_stamp {
            return (CancelGoalResponseEnum::UnknownGoal, Vec::new());
        }
        let named_ended = named.is_some_and(|e| is_terminal(e.status));
        let mut canceling: Vec<&mut Entry<R, Q>> = self
            .goals
            .values_mut()
            .filter(|e| {
                let all = !by_id && !by_stamp;
                let hit = (by_id && e.info.goal_id == request.goal_id)
                    || (by_stamp && e.info.stamp <= request.stamp);
                (all || hit)
                    && matches!(
                        e.status,
                        GoalStatusEnum::Accepted | GoalStatusEnum::Executing
                    )
            })
            .collect();
        canceling.sort_by_key(|e| e.order);
        let infos: Vec<GoalInfo> = canceling
            .into_iter()
            .map(|e| {
                e.status = GoalStatusEnum::Canceling;
                e.info.clone()
            })
            .collect();
        let code = if !infos.is_empty() {
            CancelGoalResponseEnum::None
        } else if named_ended {
            CancelGoalResponseEnum::GoalTerminated
        } else {
            CancelGoalResponseEnum::Rejected
        };
        (code, infos)
    }

    /// Forgets goals that ended more than `timeout` ago; returns how many.
    pub fn expire(&mut self, now: Instant, timeout: Duration) -> usize {
        let before = self.goals.len();
        self.goals.retain(|_, e| {
            e.ended_at
                .is_none_or(|ended| now.saturating_duration_since(ended) <= timeout)
        });
        before - self.goals.len()
    }

    /// Every goal known, in acceptance order: what the status topic publishes.
    pub fn status_list(&self) -> Vec<GoalStatus> {
        let mut entries: Vec<&Entry<R, Q>> = self.goals.values().collect();
        entries.sort_by_key(|e| e.order);
        entries
            .into_iter()
            .map(|e| GoalStatus {
                goal_info: e.info.clone(),
                status: e.status,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests;
