//! The fixed sets of numbers the Pick action speaks: stages (feedback) and error codes
//! (result, rejection). Their values are the constants of `ros2/densegrasp_msgs`.

/// A pipeline stage, as reported in feedback.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Stage {
    Perceiving = 1,
    Planning = 2,
    Approaching = 3,
    Closing = 4,
    Lifting = 5,
    Verifying = 6,
}

impl Stage {
    /// The stages of one attempt that moves the robot, in order.
    pub const FULL_ATTEMPT: [Stage; 6] = [
        Stage::Perceiving,
        Stage::Planning,
        Stage::Approaching,
        Stage::Closing,
        Stage::Lifting,
        Stage::Verifying,
    ];

    pub fn from_u8(value: u8) -> Option<Stage> {
        Stage::FULL_ATTEMPT.into_iter().find(|s| *s as u8 == value)
    }
}

/// Why a goal was rejected, aborted or canceled, or why an attempt failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum ErrorCode {
    None = 0,
    UnknownObject = 1,
    InvalidGoal = 2,
    Busy = 3,
    Timeout = 4,
    Canceled = 5,
    ObjectNotFound = 6,
    NoCameraData = 7,
    BadCameraData = 8,
    NoGrasp = 9,
    ExecutionFailed = 10,
    GraspFailed = 11,
    AttemptsExhausted = 12,
    Unavailable = 13,
    Internal = 14,
}

impl ErrorCode {
    const ALL: [ErrorCode; 15] = [
        ErrorCode::None,
        ErrorCode::UnknownObject,
        ErrorCode::InvalidGoal,
        ErrorCode::Busy,
        ErrorCode::Timeout,
        ErrorCode::Canceled,
        ErrorCode::ObjectNotFound,
        ErrorCode::NoCameraData,
        ErrorCode::BadCameraData,
        ErrorCode::NoGrasp,
        ErrorCode::ExecutionFailed,
        ErrorCode::GraspFailed,
        ErrorCode::AttemptsExhausted,
        ErrorCode::Unavailable,
        ErrorCode::Internal,
    ];

    pub fn from_u8(value: u8) -> Option<ErrorCode> {
        ErrorCode::ALL.into_iter().find(|c| *c as u8 == value)
    }

    /// Whether a failed attempt with this code may be followed by another attempt; the other
    /// codes end the goal (the world or the node is in a state another try will not change).
    pub fn is_retryable(self) -> bool {
        matches!(
            self,
            ErrorCode::ObjectNotFound
                | ErrorCode::NoGrasp
                | ErrorCode::ExecutionFailed
                | ErrorCode::GraspFailed
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip_through_u8_and_are_distinct() {
        for code in ErrorCode::ALL {
            assert_eq!(ErrorCode::from_u8(code as u8), Some(code));
        }
        assert_eq!(ErrorCode::from_u8(ErrorCode::ALL.len() as u8), None);
        for stage in Stage::FULL_ATTEMPT {
            assert_eq!(Stage::from_u8(stage as u8), Some(stage));
        }
        assert_eq!(Stage::from_u8(0), None);
    }

    #[test]
    fn the_action_file_defines_the_same_constants() {
        let action = include_str!("../../ros2/densegrasp_msgs/action/Pick.action");
        let constant = |name: &str| -> u8 {
            let line = action
                .lines()
                .find(|l| {
                    l.split_whitespace()
                        .nth(1)
                        .is_some_and(|n| n.starts_with(name) && n[name.len()..].starts_with('='))
                })
                .unwrap_or_else(|| panic!("{name} missing from Pick.action"));
            line.split('=')
                .nth(1)
                .and_then(|v| v.trim().parse().ok())
                .unwrap_or_else(|| panic!("bad value in {line}"))
        };
        let names = [
            ("ERROR_NONE", ErrorCode::None),
            ("ERROR_UNKNOWN_OBJECT", ErrorCode::UnknownObject),
            ("ERROR_INVALID_GOAL", ErrorCode::InvalidGoal),
            ("ERROR_BUSY", ErrorCode::Busy),
            ("ERROR_TIMEOUT", ErrorCode::Timeout),
            ("ERROR_CANCELED", ErrorCode::Canceled),
            ("ERROR_OBJECT_NOT_FOUND", ErrorCode::ObjectNotFound),
            ("ERROR_NO_CAMERA_DATA", ErrorCode::NoCameraData),
            ("ERROR_BAD_CAMERA_DATA", ErrorCode::BadCameraData),
            ("ERROR_NO_GRASP", ErrorCode::NoGrasp),
            ("ERROR_EXECUTION_FAILED", ErrorCode::ExecutionFailed),
            ("ERROR_GRASP_FAILED", ErrorCode::GraspFailed),
            ("ERROR_ATTEMPTS_EXHAUSTED", ErrorCode::AttemptsExhausted),
            ("ERROR_UNAVAILABLE", ErrorCode::Unavailable),
            ("ERROR_INTERNAL", ErrorCode::Internal),
        ];
        for (name, code) in names {
            assert_eq!(constant(name), code as u8, "{name}");
        }
        let stages = [
            ("STAGE_PERCEIVING", Stage::Perceiving),
            ("STAGE_PLANNING", Stage::Planning),
            ("STAGE_APPROACHING", Stage::Approaching),
            ("STAGE_CLOSING", Stage::Closing),
            ("STAGE_LIFTING", Stage::Lifting),
            ("STAGE_VERIFYING", Stage::Verifying),
        ];
        for (name, stage) in stages {
            assert_eq!(constant(name), stage as u8, "{name}");
        }
    }
}
