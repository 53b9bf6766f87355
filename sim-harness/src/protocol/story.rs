//! An attempt told as motion, for the views: the executed plan's joint trajectory from the
//! observe posture (reach, approach, close, lift, hold, and with physics the shake) and the
//! objects' motion as the judge saw it, where it failed and a caption for each of the three
//! stills. With the physics judge the motion from pre-grasp on is the simulation's, sampled;
//! otherwise it is told from the plan's keyframes and the verdict (the target riding rigidly
//! with the hand from the close, left behind by a slip, dropped in the shake).

use grasp::GraspPlan;
use nalgebra::{Isometry3, Point3};
use robot_model::{
    Gripper, IkOptions, JointConfig, JointKind, RobotModel, RobotModelError, WholeBodyIk,
    HAND_LINK, MOTOR_JOINT,
};

use super::judge::Evidence;
use super::picture::{GraspSketch, Weighed};
use super::report::FailureReason;
use super::table::{ChosenPlan, Executed};
use crate::physics::TrialMotion;
use crate::scene::Placement;
use crate::views::{interpolate, Motion, Role, Track};

/// Joint speeds of the animated motion: radians and metres per second.
const TURN_SPEED: f64 = 0.8;
const SLIDE_SPEED: f64 = 0.15;
/// Shortest time of one leg of the motion, seconds.
const MIN_LEG: f64 = 0.4;
/// Time the fingers take to close, the hand holds after the lift, a dropped object falls.
const CLOSE_TIME: f64 = 0.6;
const HOLD_TIME: f64 = 0.8;
const FALL_TIME: f64 = 0.4;
/// Keyframes per second of an object riding in the hand.
const RIDE_RATE: f64 = 30.0;
/// A let-go target this far below where it stood, metres, fell off the table.
const FELL_OFF_DROP: f64 = 0.1;

/// One still of the story: when, and what it shows.
#[derive(Clone, Debug, PartialEq)]
pub struct Still {
    /// Seconds into the motion.
    pub time: f64,
    /// What the picture shows, for a person.
    pub caption: String,
}

/// An attempt's motion and what to mark in its pictures.
#[derive(Clone, Debug, PartialEq)]
pub struct Story {
    /// The robot's and the objects' motion.
    pub motion: Motion,
    /// At pre-grasp; with the fingers closed (or where the approach stopped); after the
    /// lift (or the end).
    pub stills: Vec<Still>,
    /// Links that touched something, drawn red from `colliding_from` on.
    pub colliding: Vec<String>,
    /// Seconds into the motion when they touched.
    pub colliding_from: f64,
    /// Polylines to draw (world): a slip, a dropped object's path.
    pub marks: Vec<Vec<Point3<f64>>>,
    /// The planned grasp, when there was a plan.
    pub grasp: Option<GraspSketch>,
    /// The other candidates the planner weighed.
    pub weighed: Weighed,
    /// The measured points of the head camera's frame (world), the scene the plan saw.
    pub cloud: Vec<Point3<f64>>,
}

/// What the story is told from.
pub struct Attempted<'a> {
    /// The objects on the table when the attempt began (true poses).
    pub objects: &'a [Placement],
    /// The target's id.
    pub target: u32,
    /// The robot while it observed the table.
    pub observe: &'a JointConfig,
    /// The plan executed, with what the planner weighed besides it, if there was one.
    pub plan: Option<&'a ChosenPlan>,
    /// What executing it gave.
    pub executed: Option<&'a Executed>,
    /// The measured points the robot saw (world).
    pub cloud: Vec<Point3<f64>>,
}

/// Tells `attempt` with `robot`'s kinematics and `gripper`'s hand.
pub fn tell(
    robot: &RobotModel,
    gripper: &Gripper,
    attempt: &Attempted,
) -> Result<Story, RobotModelError> {
    let (Some(plan), Some(executed)) = (attempt.plan, attempt.executed) else {
        return Ok(Story {
            motion: Motion {
                robot: vec![
                    (0.0, attempt.observe.clone()),
                    (1.0, attempt.observe.clone()),
                ],
                objects: tracks(attempt, |_| vec![]),
            },
            stills: vec![Still {
                time: 0.0,
                caption: "The robot at its observe posture: there was no grasp to execute.".into(),
            }],
            colliding: Vec::new(),
            colliding_from: 0.0,
            marks: Vec::new(),
            grasp: None,
            weighed: Weighed::default(),
            cloud: attempt.cloud.clone(),
        });
    };
    let (weighed, plan) = (&plan.weighed, &plan.plan);
    let setting = Setting::new(robot, gripper, attempt, plan, executed)?;
    let observe = attempt.observe.clone().with(MOTOR_JOINT, setting.open);
    let t_pre = setting.legs.duration(&observe, &setting.pre);
    let keys = vec![(0.0, observe), (t_pre, setting.pre.clone())];
    let pre_still = Still {
        time: t_pre,
        caption: format!(
            "Pre-grasp: the open hand (pads {:.0} mm apart) lined up on the approach.",
            1e3 * plan.opening
        ),
    };
    // The physics trial's motion where it ran; a collision of the arm on the lift is found
    // after the trial, which then lifted as if the arm were not there.
    let told = match &executed.motion {
        Some(m) if setting.reason != Some(FailureReason::CollisionOnLift) => {
            setting.followed(m, keys)?
        }
        _ => setting.keyframed(keys),
    };
    let last = setting.closing_words(&told);
    Ok(Story {
        motion: Motion {
            robot: told.robot,
            objects: told.objects,
        },
        stills: vec![
            pre_still,
            told.middle,
            Still {
                time: told.end,
                caption: last,
            },
        ],
        colliding: setting.evidence.colliding_links.clone(),
        colliding_from: told.colliding_from,
        marks: told.marks,
        grasp: Some(GraspSketch::of(plan)),
        weighed: weighed.clone(),
        cloud: attempt.cloud.clone(),
    })
}

/// What both ways of telling an attempt start from.
struct Setting<'a> {
    robot: &'a RobotModel,
    gripper: &'a Gripper,
    attempt: &'a Attempted<'a>,
    /// The hand link's index in the robot's links.
    hand: usize,
    legs: Legs,
    reason: Option<FailureReason>,
    /// The verdict's words for its failure.
    detail: String,
    evidence: &'a Evidence,
    /// The hand motor at the plan's opening.
    open: f64,
    closed_width: f64,
    /// The plan's configurations: at pre-grasp and grasp with the hand open, closed at the
    /// grasp and after the lift.
    pre: JointConfig,
    at_grasp: JointConfig,
    closed: JointConfig,
    lifted: JointConfig,
}

/// The motion from pre-grasp on, as one of the two tellings gives it.
struct Told {
    /// Every robot keyframe, from the observe posture.
    robot: Vec<(f64, JointConfig)>,
    objects: Vec<Track>,
    /// The still with the fingers closed, or where the motion stopped.
    middle: Still,
    colliding_from: f64,
    marks: Vec<Vec<Point3<f64>>>,
    /// How far the target ended from where the hand would hold it, when it was let go.
    slip: Option<f64>,
    /// The let-go target ended below the table top: it fell off the table.
    fell_off: bool,
    /// Seconds into the motion at its end.
    end: f64,
}

impl<'a> Setting<'a> {
    fn new(
        robot: &'a RobotModel,
        gripper: &'a Gripper,
        attempt: &'a Attempted<'a>,
        plan: &GraspPlan,
        executed: &'a Executed,
    ) -> Result<Self, RobotModelError> {
        let verdict = &executed.verdict;
        let evidence = &verdict.evidence;
        let open = plan.bodies[0].joints.get(MOTOR_JOINT);
        let closed_width = shown_width(gripper, evidence.closed_width);
        let closed_motor = gripper.motor_angle(closed_width)?;
        let with_motor = |q: &JointConfig, m: f64| q.clone().with(MOTOR_JOINT, m);
        for body in &plan.bodies {
            robot.joint_values(&body.joints)?;
        }
        robot.joint_values(attempt.observe)?;
        Ok(Self {
            robot,
            gripper,
            attempt,
            hand: robot
                .description()
                .link_index(HAND_LINK)
                .ok_or_else(|| RobotModelError::UnknownLink(HAND_LINK.into()))?,
            legs: Legs::new(robot),
            reason: verdict.failure.as_ref().map(|(r, _)| *r),
            detail: verdict
                .failure
                .as_ref()
                .map_or_else(String::new, |(_, d)| d.clone()),
            evidence,
            open,
            closed_width,
            pre: with_motor(&plan.bodies[0].joints, open),
            at_grasp: with_motor(&plan.bodies[1].joints, open),
            closed: with_motor(&plan.bodies[1].joints, closed_motor),
            lifted: with_motor(&plan.bodies[2].joints, closed_motor),
        })
    }

    /// The story told from the plan's keyframes and the verdict alone (the analytic judge,
    /// or an arm that collided): straight joint moves at the joints' speeds, the target
    /// riding rigidly in the hand from the close while the judge says it was held.
    fn keyframed(&self, mut keys: Vec<(f64, JointConfig)>) -> Told {
        let (legs, reason) = (&self.legs, self.reason);
        let mut push = |q: JointConfig, duration: f64| {
            let t = keys.last().map_or(0.0, |k| k.0) + duration;
            keys.push((t, q));
            t
        };
        let stop = self.evidence.stopped_at.unwrap_or(1.0);
        let (pre, at_grasp, closed, lifted) =
            (&self.pre, &self.at_grasp, &self.closed, &self.lifted);
        let mut colliding_from = 0.0;
        let mut held: Option<(f64, f64)> = None;
        let (middle, end);
        if reason == Some(FailureReason::CollisionOnApproach) {
            let q = interpolate(pre, at_grasp, stop);
            let t = push(q.clone(), stop * legs.duration(pre, at_grasp));
            colliding_from = t;
            middle = Still {
                time: t,
                caption: format!(
                    "Approach stopped {:.0} % of the way in: {} (red) meets something.",
                    100.0 * stop,
                    links_in_words(&self.evidence.colliding_links)
                ),
            };
            end = push(q, HOLD_TIME);
        } else {
            push(at_grasp.clone(), legs.duration(pre, at_grasp));
            let t_closed = push(closed.clone(), CLOSE_TIME);
            middle = self.closed_still(t_closed);
            let closes_only = matches!(
                reason,
                Some(
                    FailureReason::MissedContact
                        | FailureReason::PushedOnClose
                        | FailureReason::Tipped
                )
            );
            if closes_only {
                end = push(closed.clone(), HOLD_TIME);
            } else if reason == Some(FailureReason::CollisionOnLift) {
                let q = interpolate(closed, lifted, stop);
                let t = push(q.clone(), stop * legs.duration(closed, lifted));
                colliding_from = t;
                held = Some((t_closed, t));
                end = push(q, HOLD_TIME);
            } else {
                let t_lift = push(lifted.clone(), legs.duration(closed, lifted));
                end = push(lifted.clone(), HOLD_TIME);
                let release = match reason {
                    Some(FailureReason::SlippedOnLift) => t_closed,
                    Some(FailureReason::DroppedInShake) => t_lift,
                    _ => end,
                };
                held = Some((t_closed, release));
            }
        }
        let motion = Motion {
            robot: keys,
            objects: Vec::new(),
        };
        let palm = |t: f64| self.palm(&motion.joints_at(t));
        let target_start = self
            .attempt
            .objects
            .iter()
            .find(|p| p.obj_id == self.attempt.target)
            .map_or(Isometry3::identity(), |p| p.world_from_object);
        // From the close on, the target keeps the pose in the palm it had at the close.
        let held = held.map(|(from, release)| (from, release, palm(from).inverse() * target_start));
        let mut marks = Vec::new();
        let mut slip = None;
        let objects = tracks(self.attempt, |i| {
            let start = self.attempt.objects[i].world_from_object;
            let is_target = self.attempt.objects[i].obj_id == self.attempt.target;
            let Some((from, release, in_palm)) = held.filter(|_| is_target) else {
                return vec![];
            };
            let mut keys = vec![(from, start)];
            let steps = ((release - from) * RIDE_RATE).ceil() as usize;
            keys.extend((1..=steps).map(|k| {
                let t = from + (release - from) * k as f64 / steps as f64;
                (t, palm(t) * in_palm)
            }));
            if self.lets_go() {
                // The analytic judge does not say where a let-go target lies: back at its
                // start.
                let would_be = palm(end) * in_palm;
                let dropped_from = keys.last().map_or(start, |k| k.1);
                let finish = start;
                keys.push(((release + FALL_TIME).min(end), finish));
                marks.push(if reason == Some(FailureReason::SlippedOnLift) {
                    vec![point(&finish), point(&would_be)]
                } else {
                    vec![point(&dropped_from), point(&finish)]
                });
                slip = Some((point(&would_be) - point(&finish)).norm());
            }
            keys
        });
        Told {
            robot: motion.robot,
            objects,
            middle,
            colliding_from,
            marks,
            slip,
            fell_off: false,
            end,
        }
    }

    /// The story told from the physics trial's samples: the arm follows the simulated palm
    /// (along the plan's straight joint moves on the approach and the lift, by whole-body IK
    /// through the shake), the fingers close as the simulated pads did, and every object
    /// moves as simulated; the gripped target is drawn where the simulation had it in the
    /// palm, so the drawn hand's small departures from the simulated palm do not part them.
    fn followed(
        &self,
        trial: &TrialMotion,
        mut keys: Vec<(f64, JointConfig)>,
    ) -> Result<Told, RobotModelError> {
        let t0 = keys.last().map_or(0.0, |k| k.0);
        let ik = WholeBodyIk::new(self.robot)?;
        let never = |t: Option<f64>| t.unwrap_or(f64::INFINITY);
        let (approached, closed, lifted) = (
            never(trial.approached),
            never(trial.closed),
            never(trial.lifted),
        );
        let palms = [&self.pre, &self.at_grasp, &self.lifted].map(|q| self.palm(q));
        // The simulated palm where the shake starts, which the drawn palm at `lifted` stands for.
        let lift_palm = trial
            .samples
            .iter()
            .find(|s| s.time >= lifted)
            .map(|s| s.palm);
        let mut palm_drawn = Vec::with_capacity(trial.samples.len());
        for s in &trial.samples {
            let arm = if s.time <= approached {
                interpolate(
                    &self.pre,
                    &self.at_grasp,
                    along(&s.palm, &palms[0], &palms[1]),
                )
            } else if s.time <= closed {
                self.at_grasp.clone()
            } else if s.time <= lifted {
                interpolate(
                    &self.at_grasp,
                    &self.lifted,
                    along(&s.palm, &palms[1], &palms[2]),
                )
            } else {
                let previous = keys.last().map_or(&self.lifted, |k| &k.1);
                let goal = palms[2] * lift_palm.unwrap_or(s.palm).inverse() * s.palm;
                // From the last posture, without the pull toward a preferred one: the
                // smallest joint motion that follows the palm.
                let options = IkOptions {
                    initial: Some(previous.clone()),
                    max_restarts: 0,
                    posture_gain: 0.0,
                    ..IkOptions::default()
                };
                ik.solve(&goal, &options)
                    .map_or_else(|_| previous.clone(), |solution| solution.config)
            };
            let motor = self
                .gripper
                .motor_angle(shown_width(self.gripper, Some(s.width)))?;
            let q = arm.with(MOTOR_JOINT, motor);
            self.robot.joint_values(&q)?;
            palm_drawn.push(self.palm(&q));
            keys.push((t0 + s.time, q));
        }
        let last_sample = trial.samples.last().map_or(0.0, |s| s.time);
        let mut end = t0 + last_sample;
        if trial.lifted.is_none() {
            // Stopped before the shake: hold the last pose a moment.
            if let Some(last) = keys.last().cloned() {
                end += HOLD_TIME;
                keys.push((end, last.1));
            }
        }
        let target = self
            .attempt
            .objects
            .iter()
            .position(|p| p.obj_id == self.attempt.target);
        let drawn = |k: usize, i: usize| {
            let s = &trial.samples[k];
            if Some(i) == target && s.gripped {
                palm_drawn[k] * s.palm.inverse() * s.objects[i]
            } else {
                s.objects[i]
            }
        };
        let objects = tracks(self.attempt, |i| {
            let start = self.attempt.objects[i].world_from_object;
            let moved = trial.samples.iter().any(|s| s.objects[i] != start);
            if !moved {
                return vec![];
            }
            (0..trial.samples.len())
                .map(|k| (t0 + trial.samples[k].time, drawn(k, i)))
                .collect()
        });
        let stop_time = t0 + last_sample;
        let red = if self.evidence.colliding_links.is_empty() {
            String::new()
        } else {
            format!(
                "; {} in red",
                links_in_words(&self.evidence.colliding_links)
            )
        };
        let middle = match (trial.approached, trial.closed) {
            (_, Some(t)) => self.closed_still(t0 + t),
            (Some(_), None) => Still {
                time: stop_time,
                caption: format!(
                    "At the grasp pose, before the fingers closed: {}{red}.",
                    self.detail
                ),
            },
            (None, _) => Still {
                time: stop_time,
                caption: format!("Approach stopped: {}{red}.", self.detail),
            },
        };
        let colliding_from = if self.reason == Some(FailureReason::CollisionOnApproach) {
            stop_time
        } else {
            0.0
        };
        let (mut marks, mut slip, mut fell_off) = (Vec::new(), None, false);
        if let (true, Some(t), Some(closed_at)) = (
            self.lets_go(),
            target,
            trial.samples.iter().position(|s| s.time >= closed),
        ) {
            let last = trial.samples.len() - 1;
            let in_palm = palm_drawn[closed_at].inverse() * drawn(closed_at, t);
            let would_be = palm_drawn[last] * in_palm;
            let finish = drawn(last, t);
            let release = (closed_at..=last)
                .find(|&k| !trial.samples[k].gripped)
                .unwrap_or(last);
            marks.push(if self.reason == Some(FailureReason::SlippedOnLift) {
                vec![point(&finish), point(&would_be)]
            } else {
                (release..=last).map(|k| point(&drawn(k, t))).collect()
            });
            slip = Some((point(&would_be) - point(&finish)).norm());
            let start = self.attempt.objects[t].world_from_object.translation.z;
            fell_off = finish.translation.z < start - FELL_OFF_DROP;
        }
        Ok(Told {
            robot: keys,
            objects,
            middle,
            colliding_from,
            marks,
            slip,
            fell_off,
            end,
        })
    }

    /// The still with the fingers closed.
    fn closed_still(&self, time: f64) -> Still {
        let width = 1e3 * self.closed_width;
        Still {
            time,
            caption: match self.reason {
                Some(
                    FailureReason::MissedContact
                    | FailureReason::PushedOnClose
                    | FailureReason::Tipped,
                ) => format!("Fingers closed to {width:.0} mm without a hold on the target."),
                _ => format!("Grasp: fingers closed to {width:.0} mm across the target."),
            },
        }
    }

    /// The last still's caption.
    fn closing_words(&self, told: &Told) -> String {
        let stop = self.evidence.stopped_at.unwrap_or(1.0);
        match (self.reason, told.slip) {
            (Some(FailureReason::SlippedOnLift), Some(s)) => format!(
                "After the lift: the target slipped out of the grip{}, {:.0} mm below the hand (magenta).",
                if told.fell_off { " and off the table" } else { "" },
                1e3 * s
            ),
            (Some(FailureReason::DroppedInShake), Some(s)) => format!(
                "Shaken after the lift, the target dropped {:.0} mm{} (magenta: its path).",
                1e3 * s,
                if told.fell_off { ", off the table" } else { "" },
            ),
            (Some(FailureReason::CollisionOnLift), _) => format!(
                "Lift stopped {:.0} % of the way up: {} (red) meets something.",
                100.0 * stop,
                links_in_words(&self.evidence.colliding_links)
            ),
            (Some(FailureReason::CollisionOnApproach), _) => {
                "The arm stays where it collided.".into()
            }
            (Some(r), _) if r != FailureReason::KnockedNeighbour => {
                format!("Not lifted: {}.", r.as_str().replace('_', " "))
            }
            (Some(_), _) => "After the lift: another object was knocked out of place.".into(),
            (None, _) => "After the lift: the target held in the closed hand.".into(),
        }
    }

    /// The target left the hand on the lift or in the shake.
    fn lets_go(&self) -> bool {
        matches!(
            self.reason,
            Some(FailureReason::SlippedOnLift | FailureReason::DroppedInShake)
        )
    }

    /// The palm's world pose at `q`, a blend of checked keyframes.
    fn palm(&self, q: &JointConfig) -> Isometry3<f64> {
        // A blend of configurations within the limits is within them.
        let values = self
            .robot
            .joint_values(q)
            .unwrap_or_else(|e| unreachable!("a blend of checked keyframes: {e}"));
        self.robot.link_poses(&values)[self.hand]
    }
}

/// How far `palm` is along the straight way from `from` to `to`: 0 at `from`, 1 at `to`.
fn along(palm: &Isometry3<f64>, from: &Isometry3<f64>, to: &Isometry3<f64>) -> f64 {
    let way = to.translation.vector - from.translation.vector;
    let length = way.norm_squared();
    if length == 0.0 {
        return 1.0;
    }
    ((palm.translation.vector - from.translation.vector).dot(&way) / length).clamp(0.0, 1.0)
}

/// The closed width drawn: the judge's measurement (the physics judge's may lie a little
/// outside the hand's range), else the hand fully closed; within the opening range.
fn shown_width(gripper: &Gripper, measured: Option<f64>) -> f64 {
    let (min_width, max_width) = gripper.opening_range();
    measured.unwrap_or(min_width).clamp(min_width, max_width)
}

/// Every object's track: at its start pose from time 0, then the keyframes `later` gives
/// (by index into the attempt's objects).
fn tracks(
    attempt: &Attempted,
    mut later: impl FnMut(usize) -> Vec<(f64, Isometry3<f64>)>,
) -> Vec<Track> {
    (0..attempt.objects.len())
        .map(|i| {
            let p = &attempt.objects[i];
            let mut keys = vec![(0.0, p.world_from_object)];
            keys.extend(later(i));
            Track {
                obj_id: p.obj_id,
                role: if p.obj_id == attempt.target {
                    Role::Target
                } else {
                    Role::Other
                },
                keys,
            }
        })
        .collect()
}

/// How long the motion between two configurations takes at the joints' speeds.
struct Legs {
    speeds: Vec<(String, f64)>,
}

impl Legs {
    fn new(robot: &RobotModel) -> Self {
        let speeds = robot
            .description()
            .joints
            .iter()
            .filter_map(|j| match j.kind {
                JointKind::Fixed => None,
                JointKind::Revolute { .. } => Some((j.name.clone(), TURN_SPEED)),
                JointKind::Prismatic { .. } => Some((j.name.clone(), SLIDE_SPEED)),
            })
            .collect();
        Self { speeds }
    }

    fn duration(&self, a: &JointConfig, b: &JointConfig) -> f64 {
        self.speeds
            .iter()
            .map(|(j, speed)| (b.get(j) - a.get(j)).abs() / speed)
            .fold(MIN_LEG, f64::max)
    }
}

fn point(pose: &Isometry3<f64>) -> Point3<f64> {
    Point3::from(pose.translation.vector)
}

fn links_in_words(links: &[String]) -> String {
    match links {
        [] => "the robot".into(),
        [one] => one.clone(),
        many => format!("{} and {} more links", many[0], many.len() - 1),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_measured_width_outside_the_opening_range_still_gives_a_motor_angle() {
        let gripper = Gripper::hsrb();
        let (min, max) = gripper.opening_range();
        for measured in [
            Some(min - 1e-3),
            Some(max + 1e-3),
            None,
            Some(0.5 * (min + max)),
        ] {
            let width = shown_width(&gripper, measured);
            assert!((min..=max).contains(&width), "{width} from {measured:?}");
            assert!(gripper.motor_angle(width).is_ok(), "{width}");
        }
        assert_eq!(shown_width(&gripper, None), min);
        assert_eq!(shown_width(&gripper, Some(max + 1e-3)), max);
    }
}
