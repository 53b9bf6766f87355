//! An attempt told as motion, for the views: the executed plan's joint trajectory from the
//! observe posture (reach, approach, close, lift, hold), the target's motion as the judge saw
//! it (riding rigidly with the hand from the close, left behind by a slip, dropped in the
//! shake; with physics, every object ends where the simulation left it), where it failed and
//! a caption for each of the three stills.

use grasp::GraspPlan;
use nalgebra::{Isometry3, Point3};
use robot_model::{
    Gripper, JointConfig, JointKind, RobotModel, RobotModelError, HAND_LINK, MOTOR_JOINT,
};

use super::picture::GraspSketch;
use super::report::FailureReason;
use super::table::Executed;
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
    /// The plan executed, if there was one.
    pub plan: Option<&'a GraspPlan>,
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
    let tracks_still = || tracks(attempt, |_| vec![]);
    let (Some(plan), Some(executed)) = (attempt.plan, attempt.executed) else {
        return Ok(Story {
            motion: Motion {
                robot: vec![
                    (0.0, attempt.observe.clone()),
                    (1.0, attempt.observe.clone()),
                ],
                objects: tracks_still(),
            },
            stills: vec![Still {
                time: 0.0,
                caption: "The robot at its observe posture: there was no grasp to execute.".into(),
            }],
            colliding: Vec::new(),
            colliding_from: 0.0,
            marks: Vec::new(),
            grasp: None,
            cloud: attempt.cloud.clone(),
        });
    };
    let legs = Legs::new(robot);
    let verdict = &executed.verdict;
    let reason = verdict.failure.as_ref().map(|(r, _)| *r);
    let evidence = &verdict.evidence;
    let open = plan.bodies[0].joints.get(MOTOR_JOINT);
    let closed_width = shown_width(gripper, evidence.closed_width);
    let closed_motor = gripper.motor_angle(closed_width)?;
    let with_motor = |q: &JointConfig, m: f64| q.clone().with(MOTOR_JOINT, m);
    let observe = with_motor(attempt.observe, open);
    let pre = with_motor(&plan.bodies[0].joints, open);
    let at_grasp = with_motor(&plan.bodies[1].joints, open);
    let closed = with_motor(&plan.bodies[1].joints, closed_motor);
    let lifted = with_motor(&plan.bodies[2].joints, closed_motor);

    let mut keys = vec![(0.0, observe.clone())];
    let mut push = |q: JointConfig, duration: f64| {
        let t = keys.last().map_or(0.0, |k| k.0) + duration;
        keys.push((t, q));
        t
    };
    let t_pre = push(pre.clone(), legs.duration(&observe, &pre));
    let stop = evidence.stopped_at.unwrap_or(1.0);
    let mut stills = vec![Still {
        time: t_pre,
        caption: format!(
            "Pre-grasp: the open hand (pads {:.0} mm apart) lined up on the approach.",
            1e3 * plan.opening
        ),
    }];
    let mut colliding_from = 0.0;
    let mut held: Option<(f64, f64)> = None;
    let end;
    match reason {
        Some(FailureReason::CollisionOnApproach) => {
            let q = interpolate(&pre, &at_grasp, stop);
            let t = push(q.clone(), stop * legs.duration(&pre, &at_grasp));
            colliding_from = t;
            stills.push(Still {
                time: t,
                caption: format!(
                    "Approach stopped {:.0} % of the way in: {} (red) meets something.",
                    100.0 * stop,
                    links_in_words(&evidence.colliding_links)
                ),
            });
            end = push(q, HOLD_TIME);
        }
        _ => {
            push(at_grasp.clone(), legs.duration(&pre, &at_grasp));
            let t_closed = push(closed.clone(), CLOSE_TIME);
            let closing = match reason {
                Some(FailureReason::MissedContact) => format!(
                    "Fingers closed to {:.0} mm without a hold on the target.",
                    1e3 * closed_width
                ),
                _ => format!(
                    "Grasp: fingers closed to {:.0} mm across the target.",
                    1e3 * closed_width
                ),
            };
            stills.push(Still {
                time: t_closed,
                caption: closing,
            });
            let closes_only = matches!(
                reason,
                Some(
                    FailureReason::MissedContact
                        | FailureReason::PushedOnClose
                        | FailureReason::Tipped
                )
            );
            if closes_only {
                end = push(closed, HOLD_TIME);
            } else if reason == Some(FailureReason::CollisionOnLift) {
                let q = interpolate(&closed, &lifted, stop);
                let t = push(q.clone(), stop * legs.duration(&closed, &lifted));
                colliding_from = t;
                held = Some((t_closed, t));
                end = push(q, HOLD_TIME);
            } else {
                let t_lift = push(lifted.clone(), legs.duration(&closed, &lifted));
                end = push(lifted, HOLD_TIME);
                let release = match reason {
                    Some(FailureReason::SlippedOnLift) => t_closed,
                    Some(FailureReason::DroppedInShake) => t_lift,
                    _ => end,
                };
                held = Some((t_closed, release));
            }
        }
    }
    let motion_robot = Motion {
        robot: keys,
        objects: Vec::new(),
    };
    let hand = robot
        .description()
        .link_index(HAND_LINK)
        .ok_or_else(|| RobotModelError::UnknownLink(HAND_LINK.into()))?;
    for (_, q) in &motion_robot.robot {
        robot.joint_values(q)?;
    }
    let palm = |t: f64| palm_pose(robot, hand, &motion_robot.joints_at(t));
    let target_start = attempt
        .objects
        .iter()
        .find(|p| p.obj_id == attempt.target)
        .map_or(Isometry3::identity(), |p| p.world_from_object);
    // From the close on, the target keeps the pose in the palm it had at the close.
    let held = held.map(|(from, release)| (from, release, palm(from).inverse() * target_start));
    let held_at = |t: f64, in_palm: &Isometry3<f64>| palm(t) * in_palm;
    let physics_end = |i: usize| executed.poses_after.as_ref().map(|p| p[i]);
    let mut marks = Vec::new();
    let mut slip_m = None;
    let objects = tracks(attempt, |i| {
        let is_target = attempt.objects[i].obj_id == attempt.target;
        let start = attempt.objects[i].world_from_object;
        let finish = physics_end(i).unwrap_or(start);
        if !is_target {
            return if finish == start {
                vec![]
            } else {
                vec![(end, finish)]
            };
        }
        let Some((from, release, in_palm)) = held else {
            return if finish == start {
                vec![]
            } else {
                vec![(stills[stills.len() - 1].time, finish)]
            };
        };
        let mut keys = vec![(from, start)];
        let steps = ((release - from) * RIDE_RATE).ceil() as usize;
        keys.extend((1..=steps).map(|k| {
            let t = from + (release - from) * k as f64 / steps as f64;
            (t, held_at(t, &in_palm))
        }));
        let let_go = matches!(
            reason,
            Some(FailureReason::SlippedOnLift | FailureReason::DroppedInShake)
        );
        if let_go {
            let would_be = held_at(end, &in_palm);
            let dropped_from = keys.last().map_or(start, |k| k.1);
            keys.push(((release + FALL_TIME).min(end), finish));
            let path = if reason == Some(FailureReason::SlippedOnLift) {
                vec![point(&finish), point(&would_be)]
            } else {
                vec![point(&dropped_from), point(&finish)]
            };
            slip_m = Some((point(&would_be) - point(&finish)).norm());
            marks.push(path);
        }
        keys
    });
    let last = match (reason, slip_m) {
        (Some(FailureReason::SlippedOnLift), Some(s)) => format!(
            "After the lift: the target slipped out of the grip, {:.0} mm below the hand (magenta).",
            1e3 * s
        ),
        (Some(FailureReason::DroppedInShake), Some(s)) => format!(
            "Shaken after the lift, the target dropped {:.0} mm (magenta: its path).",
            1e3 * s
        ),
        (Some(FailureReason::CollisionOnLift), _) => format!(
            "Lift stopped {:.0} % of the way up: {} (red) meets something.",
            100.0 * stop,
            links_in_words(&evidence.colliding_links)
        ),
        (Some(FailureReason::CollisionOnApproach), _) => "The arm stays where it collided.".into(),
        (Some(r), _) if r != FailureReason::KnockedNeighbour => {
            format!("Not lifted: {}.", r.as_str().replace('_', " "))
        }
        (Some(_), _) => "After the lift: another object was knocked out of place.".into(),
        (None, _) => "After the lift: the target held in the closed hand.".into(),
    };
    stills.push(Still {
        time: end,
        caption: last,
    });
    Ok(Story {
        motion: Motion {
            robot: motion_robot.robot,
            objects,
        },
        stills,
        colliding: evidence.colliding_links.clone(),
        colliding_from,
        marks,
        grasp: Some(GraspSketch::of(plan)),
        cloud: attempt.cloud.clone(),
    })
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

/// The palm's world pose at `q`, a joint-linear blend of checked keyframes.
fn palm_pose(robot: &RobotModel, hand: usize, q: &JointConfig) -> Isometry3<f64> {
    // A blend of configurations within the limits is within them.
    let values = robot
        .joint_values(q)
        .unwrap_or_else(|e| unreachable!("a blend of checked keyframes: {e}"));
    robot.link_poses(&values)[hand]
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
