//! Whether a goal is accepted: a known object, limits inside the server's, and room under the
//! busy policy. Each refusal carries the code and reason the client is told.

use std::collections::BTreeSet;
use std::time::Duration;

use super::codes::ErrorCode;
use super::config::{BusyPolicy, GoalLimits};
use super::msgs::PickGoal;
use super::pipeline::{Target, ANY_OBJECT};
use super::run::GoalSpec;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Refusal {
    pub code: ErrorCode,
    pub reason: String,
}

fn refuse(code: ErrorCode, reason: String) -> Refusal {
    Refusal { code, reason }
}

/// Checks a goal's fields; 0 attempts or a 0 time limit take the server's defaults.
pub fn validate_goal(
    goal: &PickGoal,
    limits: &GoalLimits,
    objects: &BTreeSet<String>,
) -> Result<GoalSpec, Refusal> {
    if goal.object_name != ANY_OBJECT && !objects.contains(&goal.object_name) {
        let known: Vec<&str> = objects.iter().map(String::as_str).collect();
        return Err(refuse(
            ErrorCode::UnknownObject,
            format!(
                "unknown object `{}`; known: {}, or `{ANY_OBJECT}`",
                goal.object_name,
                known.join(", ")
            ),
        ));
    }
    let attempts = match goal.max_attempts {
        0 => limits.default_attempts,
        n if n > limits.max_attempts => {
            return Err(refuse(
                ErrorCode::InvalidGoal,
                format!(
                    "max_attempts {n} is above the server's limit of {}",
                    limits.max_attempts
                ),
            ))
        }
        n => n,
    };
    let t = goal.time_limit;
    let seconds = if t == 0.0 {
        limits.default_time_limit
    } else if !(t.is_finite() && t > 0.0) {
        return Err(refuse(
            ErrorCode::InvalidGoal,
            format!("time_limit {t} is not a positive number of seconds"),
        ));
    } else if t > limits.max_time_limit {
        return Err(refuse(
            ErrorCode::InvalidGoal,
            format!(
                "time_limit {t} s is above the server's limit of {} s",
                limits.max_time_limit
            ),
        ));
    } else {
        t
    };
    Ok(GoalSpec {
        target: Target::from_goal_name(&goal.object_name),
        attempts,
        plan_only: goal.plan_only,
        time_limit: Duration::from_secs_f64(seconds),
    })
}

/// Whether a new goal fits next to the running one and those waiting.
pub fn admit(limits: &GoalLimits, running: bool, waiting: usize) -> Result<(), Refusal> {
    let busy = |why: String| Err(refuse(ErrorCode::Busy, why));
    match limits.busy_policy {
        BusyPolicy::Reject if running || waiting > 0 => {
            busy("another goal is running (busy_policy: reject)".into())
        }
        BusyPolicy::Queue if waiting >= limits.queue_capacity => busy(format!(
            "the queue is full ({waiting} goals waiting, queue_capacity {})",
            limits.queue_capacity
        )),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits(policy: BusyPolicy) -> GoalLimits {
        GoalLimits {
            busy_policy: policy,
            queue_capacity: 2,
            default_attempts: 3,
            max_attempts: 5,
            default_time_limit: 20.0,
            max_time_limit: 100.0,
            result_timeout: 60.0,
        }
    }

    fn goal(name: &str, attempts: u32, time_limit: f64) -> PickGoal {
        PickGoal {
            object_name: name.into(),
            max_attempts: attempts,
            plan_only: false,
            time_limit,
        }
    }

    fn objects() -> BTreeSet<String> {
        ["011_banana", "021_bleach_cleanser"]
            .map(String::from)
            .into()
    }

    #[test]
    fn zeros_take_the_defaults_and_values_pass_through() {
        let l = limits(BusyPolicy::Reject);
        let spec = validate_goal(&goal("011_banana", 0, 0.0), &l, &objects()).unwrap();
        assert_eq!(spec.attempts, 3);
        assert_eq!(spec.time_limit, Duration::from_secs(20));
        assert_eq!(spec.target, Target::Named("011_banana".into()));
        let spec = validate_goal(&goal("any", 5, 2.5), &l, &objects()).unwrap();
        assert_eq!(
            (spec.attempts, spec.time_limit),
            (5, Duration::from_millis(2500))
        );
        assert_eq!(spec.target, Target::Any);
    }

    #[test]
    fn refusals_carry_code_and_reason() {
        let l = limits(BusyPolicy::Reject);
        let r = validate_goal(&goal("012_strawberry", 0, 0.0), &l, &objects()).unwrap_err();
        assert_eq!(r.code, ErrorCode::UnknownObject);
        assert!(r.reason.contains("012_strawberry") && r.reason.contains("011_banana"));
        for (attempts, t) in [
            (6, 0.0),
            (0, -1.0),
            (0, f64::NAN),
            (0, f64::INFINITY),
            (0, 100.5),
        ] {
            let r = validate_goal(&goal("any", attempts, t), &l, &objects()).unwrap_err();
            assert_eq!(r.code, ErrorCode::InvalidGoal, "{attempts} {t}");
        }
    }

    #[test]
    fn busy_policy_decides() {
        let reject = limits(BusyPolicy::Reject);
        assert!(admit(&reject, false, 0).is_ok());
        assert_eq!(admit(&reject, true, 0).unwrap_err().code, ErrorCode::Busy);
        assert_eq!(admit(&reject, false, 1).unwrap_err().code, ErrorCode::Busy);
        let queue = limits(BusyPolicy::Queue);
        assert!(admit(&queue, true, 1).is_ok());
        assert_eq!(admit(&queue, true, 2).unwrap_err().code, ErrorCode::Busy);
    }
}
