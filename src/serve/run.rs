//! One goal, start to end: attempts of perceive → plan → approach → close → lift → verify on
//! the pipeline worker, with the cancel flag and the time limit checked before every stage and
//! the time limit also raced against the stage in flight.

use std::cell::Cell;
use std::future::Future;
use std::time::{Duration, Instant, SystemTime};

use futures::FutureExt;

use super::codes::{ErrorCode, Stage};
use super::msgs::{
    Covariance, Header, PickAttempt, PickFeedback, PickResult, Pose, PoseStamped, StageTimings,
};
use super::pipeline::{GraspPlan, MotionStep, Perception, PickPipeline, StageError, Target};
use super::visuals::Visuals;
use super::worker::PipelineWorker;

/// A validated goal.
#[derive(Clone, Debug, PartialEq)]
pub struct GoalSpec {
    pub target: Target,
    pub attempts: u32,
    pub plan_only: bool,
    pub time_limit: Duration,
}

/// How a goal ended, in ROS 2 action terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ending {
    Succeeded,
    Aborted,
    Canceled,
}

/// Why an attempt stopped short.
enum Interrupt {
    /// The stage failed; another attempt may help if the code is retryable.
    Failed(StageError),
    /// Cancel requested, or time is up: the goal ends now.
    Stop(Ending, StageError),
}

pub struct GoalRun<'a, F> {
    worker: &'a PipelineWorker,
    visuals: &'a Visuals,
    spec: &'a GoalSpec,
    camera_frame: &'a str,
    cancel: &'a Cell<bool>,
    feedback: F,
    started: Instant,
    attempt: u32,
    best_score: f64,
    timings: StageTimings,
}

impl<'a, F, Fut> GoalRun<'a, F>
where
    F: FnMut(PickFeedback) -> Fut,
    Fut: Future<Output = ()>,
{
    pub fn new(
        worker: &'a PipelineWorker,
        visuals: &'a Visuals,
        spec: &'a GoalSpec,
        camera_frame: &'a str,
        cancel: &'a Cell<bool>,
        feedback: F,
    ) -> Self {
        GoalRun {
            worker,
            visuals,
            spec,
            camera_frame,
            cancel,
            feedback,
            started: Instant::now(),
            attempt: 0,
            best_score: 0.0,
            timings: StageTimings::default(),
        }
    }

    /// Runs the goal to its end; every path gives exactly one result.
    pub async fn run(mut self) -> (Ending, PickResult) {
        let mut attempts = Vec::new();
        let mut last: (Option<Perception>, Option<GraspPlan>) = (None, None);
        let mut ending = (Ending::Aborted, ErrorCode::AttemptsExhausted, String::new());
        for number in 1..=self.spec.attempts {
            self.attempt = number;
            let mut perception = None;
            let mut plan = None;
            let outcome = self.attempt_once(&mut perception, &mut plan).await;
            let score = plan.as_ref().map_or(0.0, |p| p.score);
            last = (perception.or(last.0), plan.or(last.1));
            match outcome {
                Ok(()) => {
                    attempts.push(attempt_record(number, None, score));
                    ending = (
                        Ending::Succeeded,
                        ErrorCode::None,
                        success_message(self.spec),
                    );
                    break;
                }
                Err(Interrupt::Failed(e)) => {
                    let retry = e.code.is_retryable();
                    attempts.push(attempt_record(number, Some(&e), score));
                    if !retry {
                        ending = (Ending::Aborted, e.code, e.message);
                        break;
                    }
                    ending.2 = format!(
                        "all {} attempts failed; last: {}",
                        self.spec.attempts, e.message
                    );
                }
                Err(Interrupt::Stop(end, e)) => {
                    attempts.push(attempt_record(number, Some(&e), score));
                    ending = (end, e.code, e.message);
                    break;
                }
            }
        }
        self.timings.total = self.started.elapsed().as_secs_f64();
        let pose = |iso: Option<&nalgebra::Isometry3<f64>>| {
            iso.map_or_else(PoseStamped::none, |iso| PoseStamped {
                header: Header::now(self.camera_frame),
                pose: Pose::from_isometry(iso),
            })
        };
        let result = PickResult {
            success: ending.0 == Ending::Succeeded,
            error_code: ending.1 as u8,
            message: ending.2,
            object_name: last
                .0
                .as_ref()
                .map(|p| p.object_name.clone())
                .unwrap_or_default(),
            object_pose: pose(last.0.as_ref().map(|p| &p.object_pose)),
            object_pose_covariance: last
                .0
                .as_ref()
                .map_or(Covariance::UNKNOWN, |p| Covariance::of(&p.uncertainty)),
            grasp_pose: pose(last.1.as_ref().map(|p| &p.grasp_pose)),
            attempts,
            timings: self.timings.clone(),
        };
        (ending.0, result)
    }

    async fn attempt_once(
        &mut self,
        perception: &mut Option<Perception>,
        plan: &mut Option<GraspPlan>,
    ) -> Result<(), Interrupt> {
        let target = self.spec.target.clone();
        let perceived = self
            .stage(Stage::Perceiving, move |p| Ok(p.perceive(&target)))
            .await?;
        if let Some(detections) = &perceived.detections {
            self.visuals.detected(detections);
        }
        let seen = perceived.target.map_err(Interrupt::Failed)?;
        *perception = Some(seen.clone());
        let planned = self.stage(Stage::Planning, move |p| p.plan(&seen)).await?;
        self.visuals.planned(&planned, SystemTime::now());
        self.best_score = self.best_score.max(planned.score);
        *plan = Some(planned.clone());
        if self.spec.plan_only {
            return Ok(());
        }
        for (stage, step) in [
            (Stage::Approaching, MotionStep::Approach),
            (Stage::Closing, MotionStep::Close),
            (Stage::Lifting, MotionStep::Lift),
        ] {
            let plan = planned.clone();
            self.stage(stage, move |p| p.execute(&plan, step)).await?;
        }
        self.stage(Stage::Verifying, move |p| p.verify(&planned))
            .await
    }

    /// One stage: checks cancel and time, reports feedback, runs the call on the worker.
    async fn stage<T: Send + 'static>(
        &mut self,
        stage: Stage,
        call: impl FnOnce(&mut dyn PickPipeline) -> Result<T, StageError> + Send + 'static,
    ) -> Result<T, Interrupt> {
        if self.cancel.get() {
            return Err(Interrupt::Stop(
                Ending::Canceled,
                StageError::new(ErrorCode::Canceled, format!("canceled before {stage:?}")),
            ));
        }
        let limit = self.spec.time_limit;
        let timeout = || {
            Interrupt::Stop(
                Ending::Aborted,
                StageError::new(
                    ErrorCode::Timeout,
                    format!(
                        "time limit of {:.3} s reached during {stage:?}",
                        limit.as_secs_f64()
                    ),
                ),
            )
        };
        let left = limit
            .checked_sub(self.started.elapsed())
            .ok_or_else(timeout)?;
        (self.feedback)(PickFeedback {
            stage: stage as u8,
            attempt: self.attempt,
            best_score: self.best_score,
            elapsed: self.started.elapsed().as_secs_f64(),
        })
        .await;
        let began = Instant::now();
        let outcome = futures::select! {
            reply = self.worker.call(call).fuse() => Some(reply),
            _ = FutureExt::fuse(smol::Timer::after(left)) => None,
        };
        let spent = began.elapsed().as_secs_f64();
        let slot = match stage {
            Stage::Perceiving => &mut self.timings.perceive,
            Stage::Planning => &mut self.timings.plan,
            Stage::Approaching | Stage::Closing | Stage::Lifting => &mut self.timings.execute,
            Stage::Verifying => &mut self.timings.verify,
        };
        *slot += spent;
        match outcome {
            None => Err(timeout()),
            Some(Err(gone)) => Err(Interrupt::Failed(StageError::new(
                ErrorCode::Internal,
                gone.to_string(),
            ))),
            Some(Ok(reply)) => reply.map_err(Interrupt::Failed),
        }
    }
}

fn attempt_record(number: u32, failure: Option<&StageError>, grasp_score: f64) -> PickAttempt {
    PickAttempt {
        number,
        success: failure.is_none(),
        failure_code: failure.map_or(ErrorCode::None, |e| e.code) as u8,
        failure_reason: failure.map(|e| e.message.clone()).unwrap_or_default(),
        grasp_score,
    }
}

fn success_message(spec: &GoalSpec) -> String {
    if spec.plan_only {
        "grasp planned (plan only)".into()
    } else {
        "object picked".into()
    }
}
