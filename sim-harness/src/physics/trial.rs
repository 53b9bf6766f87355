//! One grasp executed in the physics world: the table and every object at its true pose, the
//! hand on the executed palm path. In time order: the open hand moves from pre-grasp to
//! grasp, the fingers close until they stall, the palm lifts, holds, and shakes. What the
//! objects did decides the verdict, at the first stage that goes wrong:
//!
//! | stage | failure | what happened |
//! |---|---|---|
//! | approach | `collision_on_approach` | the hand met the table, or pushed the target further than `moved_tolerance` |
//! | any | `knocked_neighbour` | another object moved further than `moved_tolerance` or turned more than `tipped_deg` |
//! | close | `tipped` | the fingers do not both hold the target, and it turned more than `tipped_deg` |
//! | close | `pushed_on_close` | the fingers do not both hold the target, and it moved further than `moved_tolerance` |
//! | close | `missed_contact` | a finger closed on nothing |
//! | lift | `slipped_on_lift` | after the lift the target is not held off the table between both fingers, or has rotated out of the grip (`rotated_out_deg`) |
//! | shake | `dropped_in_shake` | after the shake it is not, or has |

use nalgebra::{Isometry3, Point3};
use rapier3d_f64::prelude::{ColliderHandle, RigidBodyHandle};
use robot_model::{Gripper, RobotModelError};

use super::hand::{Fingers, HandRig};
use super::motion::{shake, Motion};
use super::world::{ObjectBody, World};
use crate::protocol::{FailureReason, JudgeConfig};
use densegrasp_core::Table;

/// Fingers slower than this (m/s) have stalled on something or on their stop.
const STALL_SPEED: f64 = 0.002;

/// Stalled this long, seconds, the close is over.
const STALL_TIME: f64 = 0.05;

/// After each motion the hand holds still this long, seconds, before the grip is judged.
const HOLD_TIME: f64 = 0.2;

/// The held target must rise at least this share of the palm's rise.
const LIFTED_SHARE: f64 = 0.5;

/// Samples per second of simulated time in a trial's [`TrialMotion`].
pub const MOTION_RATE: f64 = 30.0;

/// The palm's path: palm poses (world) at pre-grasp, grasp and after the lift, and the pads'
/// distance on arrival.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PalmPath {
    /// Where the open hand starts.
    pub pre_grasp: Isometry3<f64>,
    /// Where the fingers close.
    pub grasp: Isometry3<f64>,
    /// Where the lift ends and the shake happens.
    pub lift: Isometry3<f64>,
    /// The pads' distance on arrival, metres.
    pub opening: f64,
    /// The width the fingers are planned to close to, metres: the pads take their posture
    /// there (see [`HandRig::build`]).
    pub closed_width: f64,
}

/// One grasp to simulate.
pub struct GraspTrial<'a> {
    /// The table top.
    pub table: Table,
    /// Every object on the table, the target included, at its true pose.
    pub objects: Vec<ObjectBody<'a>>,
    /// Index of the target in `objects`.
    pub target: usize,
    /// Where the palm goes.
    pub path: PalmPath,
}

/// What the simulation found.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialOutcome {
    /// `None` when the target was held through the shake.
    pub failure: Option<(FailureReason, String)>,
    /// What happened, on success as on failure.
    pub detail: String,
    /// The pads' distance once the fingers stalled, metres (when they got that far).
    pub closed_width: Option<f64>,
    /// Each finger's normal force on the target once the fingers stalled, newtons.
    pub grip_forces: Option<[f64; 2]>,
    /// Every object's pose (`objects` order) when the simulation stopped.
    pub poses_after: Vec<Isometry3<f64>>,
    /// What the hand and the objects did, sampled, up to where the simulation stopped.
    pub motion: TrialMotion,
}

/// One sampled instant of a trial.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialSample {
    /// Seconds since the hand left pre-grasp.
    pub time: f64,
    /// The palm's pose (world).
    pub palm: Isometry3<f64>,
    /// The pads' distance, metres.
    pub width: f64,
    /// Every object's pose (`objects` order).
    pub objects: Vec<Isometry3<f64>>,
    /// Both fingers touch the target.
    pub gripped: bool,
}

/// A trial's motion at [`MOTION_RATE`] (and its last instant), with the time each stage
/// ended; a stage the trial stopped in or never reached has none.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrialMotion {
    /// In time order, from the start.
    pub samples: Vec<TrialSample>,
    /// The open hand arrived at the grasp pose.
    pub approached: Option<f64>,
    /// The fingers stalled, squeezed and held.
    pub closed: Option<f64>,
    /// The lift and its hold are over; the shake follows.
    pub lifted: Option<f64>,
}

type Stage = Result<String, (FailureReason, String)>;

impl GraspTrial<'_> {
    /// Runs the trial with `judge`'s friction, grip force, shake and physics settings on
    /// `gripper`'s hand; an error only when the hand cannot be built at the path's opening.
    pub fn run(
        &self,
        judge: &JudgeConfig,
        gripper: &Gripper,
    ) -> Result<TrialOutcome, RobotModelError> {
        let config = &judge.physics;
        let mut world = World::new(config, judge.friction_mu);
        let table = world.add_table(&self.table);
        let bodies: Vec<_> = self.objects.iter().map(|o| world.add_object(o)).collect();
        let hand = HandRig::build(
            &mut world,
            gripper,
            (self.path.opening, self.path.closed_width),
            &self.path.pre_grasp,
            judge.max_grip_force,
            config.finger_speed,
        )?;
        let pad_depth = gripper.pad_depth(self.path.closed_width.min(self.path.opening))?;
        let mut sim = Sim {
            world,
            hand,
            table,
            bodies,
            trial: self,
            judge,
            start: self.objects.iter().map(|o| o.pose).collect(),
            closed_width: None,
            grip_forces: None,
            motion: TrialMotion::default(),
        };
        sim.sample();
        let result = sim.stages(pad_depth);
        sim.sample();
        let poses_after = sim.bodies.iter().map(|(b, _)| sim.world.pose(*b)).collect();
        let (failure, detail) = match result {
            Ok(detail) => (None, detail),
            Err((reason, detail)) => (Some((reason, detail.clone())), detail),
        };
        Ok(TrialOutcome {
            failure,
            detail,
            closed_width: sim.closed_width,
            grip_forces: sim.grip_forces,
            poses_after,
            motion: sim.motion,
        })
    }
}

struct Sim<'t, 'a> {
    world: World,
    hand: HandRig,
    table: ColliderHandle,
    bodies: Vec<(RigidBodyHandle, ColliderHandle)>,
    trial: &'t GraspTrial<'a>,
    judge: &'t JudgeConfig,
    /// Every object's pose before the hand moved.
    start: Vec<Isometry3<f64>>,
    closed_width: Option<f64>,
    grip_forces: Option<[f64; 2]>,
    motion: TrialMotion,
}

impl Sim<'_, '_> {
    fn stages(&mut self, pad_depth: f64) -> Stage {
        let path = self.trial.path;
        let physics = &self.judge.physics;
        self.approach()?;
        self.close()?;
        let grasped = self.target_in_palm();
        self.follow(
            Motion::straight(path.grasp, path.lift, physics.lift_speed),
            |_| None,
        )?;
        self.hold(path.lift);
        self.motion.lifted = Some(self.world.time());
        self.neighbours_in_place()?;
        if !self.held(&grasped) {
            return Err((
                FailureReason::SlippedOnLift,
                format!(
                    "the lift leaves the target behind ({})",
                    self.grip(&grasped)
                ),
            ));
        }
        let pivot = path.lift * Point3::from(Gripper::approach_axis() * pad_depth);
        for m in shake(
            path.lift,
            pivot,
            self.judge.shake_linear_accel,
            self.judge.shake_angular_accel,
            physics.shake_frequency,
        ) {
            self.follow(m, |_| None)?;
        }
        self.hold(path.lift);
        if !self.held(&grasped) {
            return Err((
                FailureReason::DroppedInShake,
                format!(
                    "the shake shakes the target loose ({})",
                    self.grip(&grasped)
                ),
            ));
        }
        let shift = grasped.inverse() * self.target_in_palm();
        Ok(format!(
            "held through the shake; moved {:.1} mm and turned {:.1}° in the grip",
            1e3 * shift.translation.vector.norm(),
            shift.rotation.angle().to_degrees()
        ))
    }

    /// The open hand from pre-grasp to grasp.
    fn approach(&mut self) -> Stage {
        let path = self.trial.path;
        let speed = self.judge.physics.approach_speed;
        self.follow(Motion::straight(path.pre_grasp, path.grasp, speed), |sim| {
            sim.hand.touches(&sim.world, sim.table).then(|| {
                (
                    FailureReason::CollisionOnApproach,
                    "the open hand meets the table".to_string(),
                )
            })
        })?;
        self.motion.approached = Some(self.world.time());
        self.neighbours_in_place()?;
        let (moved, _) = self.moved(self.trial.target);
        if moved > self.judge.physics.moved_tolerance {
            return Err((
                FailureReason::CollisionOnApproach,
                format!("the open hand pushes the target {:.0} mm", 1e3 * moved),
            ));
        }
        Ok(String::new())
    }

    /// The fingers close until both stall, then squeeze and hold.
    fn close(&mut self) -> Stage {
        let physics = &self.judge.physics;
        let grasp = self.trial.path.grasp;
        let before = self.pose(self.trial.target);
        self.hand.drive(&mut self.world, Fingers::Close);
        let longest = 0.5 * self.trial.path.opening / physics.finger_speed + 0.5;
        // Stalled: the pads' distance changed by less than the stall speed allows over the
        // stall time.
        let window = self.world.steps_in(STALL_TIME);
        let mut widths = vec![self.hand.width(&self.world)];
        for _ in 0..self.world.steps_in(longest) {
            self.advance(grasp);
            widths.push(self.hand.width(&self.world));
            if widths.len() > window
                && widths[widths.len() - 1 - window] - widths[widths.len() - 1]
                    < STALL_SPEED * STALL_TIME
            {
                break;
            }
        }
        self.hand.drive(&mut self.world, Fingers::Squeeze);
        self.hold(grasp);
        self.motion.closed = Some(self.world.time());
        let width = self.hand.width(&self.world);
        self.closed_width = Some(width);
        let target = self.collider(self.trial.target);
        self.grip_forces = Some(self.hand.motor_forces(&self.world));
        self.neighbours_in_place()?;
        let touching = self.hand.fingers_touching(&self.world, target);
        if touching.iter().all(|t| *t) {
            return Ok(String::new());
        }
        let now = self.pose(self.trial.target);
        let shift = before.inverse() * now;
        let (moved, turned) = (
            (now.translation.vector - before.translation.vector).norm(),
            shift.rotation.angle(),
        );
        let lost = format!(
            "finger {} closes on nothing ({:.1} mm apart)",
            touching.iter().position(|t| !t).unwrap_or(0) + 1,
            1e3 * width
        );
        Err(if turned > physics.tipped_deg.to_radians() {
            (
                FailureReason::Tipped,
                format!("the target tips {:.0}°; {lost}", turned.to_degrees()),
            )
        } else if moved > physics.moved_tolerance {
            (
                FailureReason::PushedOnClose,
                format!(
                    "the closing fingers push the target {:.0} mm; {lost}",
                    1e3 * moved
                ),
            )
        } else {
            (FailureReason::MissedContact, lost)
        })
    }

    /// Runs `motion` with the palm on it, stopped by the first failure `watch` sees after a
    /// step.
    fn follow(
        &mut self,
        motion: Motion,
        watch: impl Fn(&Self) -> Option<(FailureReason, String)>,
    ) -> Result<(), (FailureReason, String)> {
        let steps = self.world.steps_in(motion.duration());
        for k in 1..=steps {
            let t = motion.duration() * k as f64 / steps as f64;
            self.advance(motion.pose_at(t));
            if let Some(failure) = watch(self) {
                return Err(failure);
            }
        }
        Ok(())
    }

    /// Holds the palm at `pose` for the hold time.
    fn hold(&mut self, pose: Isometry3<f64>) {
        for _ in 0..self.world.steps_in(HOLD_TIME) {
            self.advance(pose);
        }
    }

    /// One step with the palm moving to `palm`, the fingers' linkage and the pads' torsional
    /// friction on the target acting.
    fn advance(&mut self, palm: Isometry3<f64>) {
        self.hand.move_palm(&mut self.world, palm);
        self.hand.couple(&mut self.world);
        let target = self.bodies[self.trial.target];
        self.hand
            .twist_friction(&mut self.world, target, self.judge.torsional_friction);
        self.world.step();
        let due = self.motion.samples.len() as f64 / MOTION_RATE;
        if self.world.time() >= due - 1e-9 {
            self.sample();
        }
    }

    /// Records the instant now (once: a second call at the same time does nothing).
    fn sample(&mut self) {
        let time = self.world.time();
        if self.motion.samples.last().is_some_and(|s| s.time >= time) {
            return;
        }
        let target = self.collider(self.trial.target);
        self.motion.samples.push(TrialSample {
            time,
            palm: self.hand.palm_pose(&self.world),
            width: self.hand.width(&self.world),
            objects: (0..self.bodies.len()).map(|i| self.pose(i)).collect(),
            gripped: self
                .hand
                .fingers_touching(&self.world, target)
                .iter()
                .all(|t| *t),
        });
    }

    /// The target between both fingers, off the table, risen with the palm, and not rotated
    /// out of the grip (turned by more than `rotated_out_deg` since the fingers closed).
    fn held(&self, grasped: &Isometry3<f64>) -> bool {
        let turned = grasped.rotation.angle_to(&self.target_in_palm().rotation);
        let target = self.collider(self.trial.target);
        let rise =
            self.hand.palm_pose(&self.world).translation.z - self.trial.path.grasp.translation.z;
        let risen = self.pose(self.trial.target).translation.z
            - self.start[self.trial.target].translation.z;
        self.hand
            .fingers_touching(&self.world, target)
            .iter()
            .all(|t| *t)
            && !self.world.touching(target, self.table)
            && risen >= LIFTED_SHARE * rise
            && turned <= self.judge.physics.rotated_out_deg.to_radians()
    }

    /// The grip now, for a verdict's detail.
    fn grip(&self, grasped: &Isometry3<f64>) -> String {
        let turned = grasped.rotation.angle_to(&self.target_in_palm().rotation);
        let target = self.collider(self.trial.target);
        let touching = self.hand.fingers_touching(&self.world, target);
        let risen = self.pose(self.trial.target).translation.z
            - self.start[self.trial.target].translation.z;
        format!(
            "fingers touching it: {}, target {:.0} mm above its start, turned {:.0}° in the grip",
            touching.iter().filter(|t| **t).count(),
            1e3 * risen,
            turned.to_degrees()
        )
    }

    /// The first neighbour knocked out of place, as a failure.
    fn neighbours_in_place(&self) -> Result<(), (FailureReason, String)> {
        let physics = &self.judge.physics;
        for i in (0..self.bodies.len()).filter(|&i| i != self.trial.target) {
            let (moved, turned) = self.moved(i);
            if moved > physics.moved_tolerance || turned > physics.tipped_deg.to_radians() {
                return Err((
                    FailureReason::KnockedNeighbour,
                    format!(
                        "{} moved {:.0} mm and turned {:.0}°",
                        self.trial.objects[i].name,
                        1e3 * moved,
                        turned.to_degrees()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// How far object `i` moved (metres) and turned (radians) since the start.
    fn moved(&self, i: usize) -> (f64, f64) {
        let (start, now) = (self.start[i], self.pose(i));
        (
            (now.translation.vector - start.translation.vector).norm(),
            start.rotation.angle_to(&now.rotation),
        )
    }

    fn pose(&self, i: usize) -> Isometry3<f64> {
        self.world.pose(self.bodies[i].0)
    }

    fn collider(&self, i: usize) -> ColliderHandle {
        self.bodies[i].1
    }

    /// The target's pose in the palm frame.
    fn target_in_palm(&self) -> Isometry3<f64> {
        self.hand.palm_pose(&self.world).inverse() * self.pose(self.trial.target)
    }
}
