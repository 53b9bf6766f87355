//! The protocol runner: table configurations cleared object by object. Each attempt renders
//! the head camera's view of what is still on the table, estimates poses, plans against the
//! estimate, executes against the truth and judges; the object then leaves the table.

use std::path::Path;
use std::time::Instant;

use densegrasp_core::{mix, DataError, FieldError};
use grasp::HandModel;
use indicatif::ProgressBar;
use nalgebra::Point3;
use robot_model::{Gripper, RobotModel};

use super::config::ProtocolConfig;
use super::error::ProtocolError;
use super::judge::{JudgeKind, Verdict};
use super::poses::Poses;
use super::report::{AttemptRecord, AttemptTimings, FailureReason, Opinion, ProtocolReport};
use super::second_look::look_again;
use super::showcase::{Showcase, Shown};
use super::story::{tell, Attempted};
use super::table::{observe_posture, world_cloud, ChosenPlan, Executed, SimTable};
use crate::catalog::Catalog;
use crate::scene::Placement;

/// Runs the table configurations: every location in every orientation. Head-camera pictures
/// go to `out/images` when `out` is given and `config.images` is set; `showcase` shows each
/// attempt's story as it likes.
pub fn run_protocol(
    config: &ProtocolConfig,
    catalog: &Catalog,
    mut poses: Poses,
    out: Option<&Path>,
    progress: &ProgressBar,
    showcase: &mut dyn Showcase,
) -> Result<ProtocolReport, ProtocolError> {
    let start = Instant::now();
    let robot = RobotModel::hsrb();
    let gripper = Gripper::hsrb();
    let hand = HandModel::new(&gripper)?;
    let mut table = SimTable::new(config.clone(), catalog.clone(), &robot, &gripper, &hand)?;
    let images = match out {
        Some(dir) if config.images => {
            let dir = dir.join("images");
            std::fs::create_dir_all(&dir).map_err(|e| DataError::io(&dir, e))?;
            Some(dir)
        }
        _ => None,
    };
    progress.set_length((config.configurations() * catalog.objects.len()) as u64);
    let observe = observe_posture(config);
    let mut records = Vec::new();
    for c in 0..config.configurations() {
        let (location, orientation) = (c / config.orientations, c % config.orientations);
        let location_seed = mix(config.seed, location as u64);
        let scene = table
            .builder()
            .protocol_layout(location_seed, mix(location_seed, orientation as u64 + 1))?;
        table.lay(scene)?;
        let mut step = 0;
        while let Some(target) = table.remaining().first().cloned() {
            let attempt = Attempt {
                configuration: c,
                step,
                seed: mix(mix(config.seed, c as u64), step as u64 + 1),
            };
            let AttemptOutcome {
                mut record,
                executed,
                cloud,
            } = attempt_on(&table, &attempt, &target, &mut poses, images.as_deref())?;
            if showcase.wants(!record.success) {
                let story = tell(
                    &robot,
                    &gripper,
                    &Attempted {
                        objects: table.remaining(),
                        target: target.obj_id,
                        observe: &observe,
                        plan: executed.as_ref().map(|e| &e.1),
                        executed: executed.as_ref().map(|e| &e.0),
                        cloud,
                    },
                )?;
                record.views = showcase.show(&Shown {
                    name: &attempt.stem(&record.object),
                    failed: !record.success,
                    story: &story,
                })?;
            }
            progress.inc(1);
            records.push(record);
            if let Some((executed, _)) = &executed {
                table.keep(executed, target.obj_id);
            }
            table.remove(target.obj_id);
            step += 1;
        }
    }
    Ok(ProtocolReport::from_records(
        poses.kind().as_str(),
        config.judge.kind.as_str(),
        config.seed,
        records,
        start.elapsed().as_secs_f64(),
    ))
}

/// The seed stream of an attempt's second look.
const SECOND_LOOK_STREAM: u64 = 0x0005_EC0D;

struct Attempt {
    configuration: usize,
    step: usize,
    seed: u64,
}

impl Attempt {
    /// The file stem of the attempt's pictures.
    fn stem(&self, object: &str) -> String {
        format!("c{:02}_s{}_{object}", self.configuration, self.step)
    }
}

/// What an attempt gave: its record, the execution and its plan when there was a plan, and
/// the measured points (world) of the look at the table.
struct AttemptOutcome {
    record: AttemptRecord,
    executed: Option<(Executed, ChosenPlan)>,
    cloud: Vec<Point3<f64>>,
}

/// One attempt of the protocol on `target`: observe, plan, execute and judge.
fn attempt_on(
    table: &SimTable,
    attempt: &Attempt,
    target: &Placement,
    poses: &mut Poses,
    images: Option<&Path>,
) -> Result<AttemptOutcome, ProtocolError> {
    let model = table.catalog().by_id(target.obj_id).ok_or_else(|| {
        FieldError::new(
            "objects",
            format!("scene object {} is not in the catalog", target.obj_id),
        )
    })?;
    let mut timings = AttemptTimings::default();

    let seen = table.observe(poses, attempt.seed)?;
    timings.render_s = seen.render_s;
    timings.perception_s = seen.perception_s;
    let clock = Instant::now();
    let planned = if seen.estimates.iter().any(|p| p.obj_id == target.obj_id) {
        table.plan(target.obj_id, &seen)
    } else {
        Err((
            FailureReason::ObjectNotFound,
            "the target was not detected".to_string(),
        ))
    };
    let (planned, second_look, replanned_from) = match planned {
        Ok(plan) if table.config().second_look.enabled => {
            let seed = mix(attempt.seed, SECOND_LOOK_STREAM);
            let look = look_again(table, poses, seed, target.obj_id, &seen, plan)?;
            // The second frame's rendering and perception count as such, not as planning.
            timings.render_s += look.render_s;
            timings.perception_s += look.perception_s;
            timings.planning_s -= look.render_s + look.perception_s;
            (look.planned, Some(look.record), look.replanned_from)
        }
        planned => (planned, None, None),
    };
    timings.planning_s += clock.elapsed().as_secs_f64();
    // What the executed plan was made from: the fused second look when it re-planned.
    let used = replanned_from.as_ref().unwrap_or(&seen);
    let estimate = used
        .estimates
        .iter()
        .find(|p| p.obj_id == target.obj_id)
        .copied();
    let pose_error = estimate.and_then(|e| table.pose_error(target.obj_id, &e.pose));
    let replay = match &planned {
        Ok(chosen) => table.executed_plan(&chosen.plan)?,
        Err(_) => None,
    };

    let clock = Instant::now();
    let both = table.judge_kind() == JudgeKind::Both;
    let outcome = |v: &Verdict| v.failure.clone().map_or(Ok(()), Err);
    let (plan, decided, analytic, executed) = match planned {
        // Without a plan both judges fail the attempt alike.
        Err(failure) => (
            None,
            Err(failure.clone()),
            both.then_some(Err(failure)),
            None,
        ),
        Ok(chosen) => {
            let executed = table.execute(&chosen.plan);
            let decided = outcome(&executed.verdict);
            let analytic = executed.analytic.as_ref().map(outcome);
            (Some(chosen), decided, analytic, Some(executed))
        }
    };
    timings.judge_s = clock.elapsed().as_secs_f64();

    let limit = table.config().pose_error_limit;
    let (failure, detail) = classify(decided, pose_error, limit);
    let analytic = analytic.map(|a| {
        let (failure, detail) = classify(a, pose_error, limit);
        Opinion {
            success: failure.is_none(),
            failure,
            detail,
        }
    });
    let image = match images {
        Some(dir) => {
            let name = format!("{}.png", attempt.stem(&model.name));
            table.picture(
                &dir.join(&name),
                target,
                estimate.as_ref(),
                plan.as_ref().map(|c| &c.plan),
                used,
            )?;
            Some(format!("images/{name}"))
        }
        None => None,
    };
    let record = AttemptRecord {
        configuration: attempt.configuration,
        step: attempt.step,
        object: model.name.clone(),
        success: failure.is_none(),
        failure,
        pose_error_adds_m: pose_error,
        timings,
        image,
        views: Vec::new(),
        detail,
        executed: replay,
        analytic,
        second_look,
    };
    let cloud = world_cloud(
        &used.frame,
        &used.world_from_camera,
        table.config().cloud_stride,
    );
    Ok(AttemptOutcome {
        record,
        executed: executed.zip(plan),
        cloud,
    })
}

/// The attempt's failure reason (none on success) and its detail. A failure whose estimate
/// was more than `pose_error_limit` off (ADD-S, metres) is the pose's fault, whatever stage
/// it failed at.
fn classify(
    outcome: Result<(), (FailureReason, String)>,
    pose_error: Option<f64>,
    pose_error_limit: f64,
) -> (Option<FailureReason>, String) {
    match outcome {
        Ok(()) => (None, "lifted and held through the shake".to_string()),
        Err((reason, detail)) => {
            let too_far = pose_error.is_some_and(|e| e > pose_error_limit);
            let reason = if too_far {
                FailureReason::PoseTooFarOff
            } else {
                reason
            };
            (Some(reason), detail)
        }
    }
}
