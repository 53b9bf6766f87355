//! The HSR hand in the physics world: the palm a kinematic body that follows the executed
//! trajectory, each finger a dynamic body on a prismatic joint along the closing axis, driven
//! by a velocity motor whose force is capped at the hand's grip force. The palm's shapes are
//! robot-model's at the planned opening; each finger's are its links at the planned closed
//! width (the posture in which the HSR's arcing fingers meet the object, pads with their 5°
//! tilt), set back along the closing axis to the opening. What the prismatic joint leaves
//! out is the arc itself while the fingers travel: open, a wide hand's pads ride up to a
//! centimetre higher than the model puts them.

use nalgebra::{Isometry3, Unit, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;
use robot_model::{Gripper, RobotModelError};

use super::world::World;

/// Mass of each finger (proximal and distal link), kilograms.
const FINGER_MASS: f64 = 0.1;

/// The motor is a velocity servo: force = gain·(target speed − speed), capped at the grip
/// force. Its gain makes the force reach the cap once the finger is slowed by a hundredth of
/// its speed, so a stalled finger presses with the full cap and a free one runs at speed.
const SERVO_SATURATION: f64 = 100.0;

/// The hand's bodies and joints in a [`World`].
pub struct HandRig {
    palm: RigidBodyHandle,
    fingers: [RigidBodyHandle; 2],
    joints: [ImpulseJointHandle; 2],
    /// Palm-frame closing direction of each finger.
    axes: [Unit<Vector3<f64>>; 2],
    palm_colliders: Vec<ColliderHandle>,
    finger_colliders: [Vec<ColliderHandle>; 2],
    opening: f64,
    speed: f64,
    /// The servo's gain, N·s/m.
    gain: f64,
    /// Each finger's travel at the last step, for the linkage's damping.
    last_travel: Option<[f64; 2]>,
    /// The gripped object's orientation in the palm frame when the pads last stuck to it:
    /// the torsional friction pulls its twist about the closing axis back to it.
    stuck_at: Option<UnitQuaternion<f64>>,
}

/// The linkage that makes the HSR's fingers move as mirror images (one motor drives both):
/// a stiff spring and damper on the fingers' difference in travel, newtons per metre and per
/// m/s. Applied between the fingers, it leaves the squeeze to the motors and keeps the grip
/// centred on the palm (within 0.1 mm at the shake's accelerations).
const LINKAGE_STIFFNESS: f64 = 2.0e4;
const LINKAGE_DAMPING: f64 = 80.0;

/// Share of the twist drift the torsional friction takes back per step: all of it at once
/// fights the contact solver.
const DRIFT_RECOVERY: f64 = 0.2;

/// Target speed of a squeeze, m/s: far above what a stalled finger reaches, so the servo
/// presses with its full force cap (a velocity servo on a light finger asks, per solver
/// substep, only for the impulse that brings the finger to speed: at the closing speed that is
/// less than the cap).
const SQUEEZE_SPEED: f64 = 1.0;

/// How the finger motors are driven.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fingers {
    /// Pressed against the open stop.
    Open,
    /// Closing at the configured speed.
    Close,
    /// Pressing with the grip force cap (once they have stalled on the object).
    Squeeze,
}

impl HandRig {
    /// The hand with its palm at `palm` (world) and the pads `opening` apart, held open, the
    /// fingers in their posture at `width`; each finger pushes with at most `grip_force`
    /// newtons and closes at `speed` m/s.
    pub fn build(
        world: &mut World,
        gripper: &Gripper,
        (opening, width): (f64, f64),
        palm: &Isometry3<f64>,
        grip_force: f64,
        speed: f64,
    ) -> Result<Self, RobotModelError> {
        let shapes = gripper.hand_shapes(opening)?;
        let finger_shapes = gripper.hand_shapes(width.min(opening))?.fingers;
        let set_back = Gripper::closing_set_back(opening, width);
        let palm_body = world
            .bodies
            .insert(RigidBodyBuilder::kinematic_position_based().pose(*palm));
        let palm_colliders = attach(world, palm_body, &shapes.palm, 0.0);
        let gain = SERVO_SATURATION * grip_force / speed;
        let closing = Gripper::closing_axis();
        // The first finger sits at −closing and closes along +closing.
        let axes = [Unit::new_normalize(closing), Unit::new_normalize(-closing)];
        let mut fingers = [palm_body; 2];
        let mut finger_colliders: [Vec<ColliderHandle>; 2] = [Vec::new(), Vec::new()];
        let mut joints = [ImpulseJointHandle::invalid(); 2];
        for f in 0..2 {
            let body = world
                .bodies
                .insert(RigidBodyBuilder::dynamic().pose(*palm).can_sleep(false));
            let n = finger_shapes[f].len().max(1) as f64;
            let posed: Vec<_> = finger_shapes[f]
                .iter()
                .map(|(shape, local)| (shape.clone(), set_back[f] * local))
                .collect();
            finger_colliders[f] = attach(world, body, &posed, FINGER_MASS / n);
            let joint = PrismaticJointBuilder::new(axes[f])
                .limits([0.0, 0.5 * opening])
                .motor_model(MotorModel::ForceBased)
                .motor_velocity(-speed, gain)
                .motor_max_force(grip_force)
                .contacts_enabled(false);
            joints[f] = world.joints.insert(palm_body, body, joint, true);
            fingers[f] = body;
        }
        Ok(Self {
            palm: palm_body,
            fingers,
            joints,
            axes,
            palm_colliders,
            finger_colliders,
            opening,
            speed,
            gain,
            last_travel: None,
            stuck_at: None,
        })
    }

    /// Moves the palm to `pose` (world) over the next step.
    pub fn move_palm(&self, world: &mut World, pose: Isometry3<f64>) {
        if let Some(b) = world.bodies.get_mut(self.palm) {
            b.set_next_kinematic_position(pose);
        }
    }

    /// The palm's pose (world).
    pub fn palm_pose(&self, world: &World) -> Isometry3<f64> {
        world.pose(self.palm)
    }

    /// Applies the linkage's force for the coming step: equal and opposite along the fingers'
    /// axes, pulling their travels together.
    pub fn couple(&mut self, world: &mut World) {
        let travel = self.travel(world);
        let last = self.last_travel.unwrap_or(travel);
        self.last_travel = Some(travel);
        let dt = world.dt();
        let (gap, rate) = (
            travel[0] - travel[1],
            (travel[0] - last[0] - travel[1] + last[1]) / dt,
        );
        let force = -(LINKAGE_STIFFNESS * gap + LINKAGE_DAMPING * rate) / 2.0;
        let rotation = world.pose(self.palm).rotation;
        for (f, sign) in [(0, 1.0), (1, -1.0)] {
            let along = rotation * self.axes[f].into_inner();
            if let Some(b) = world.bodies.get_mut(self.fingers[f]) {
                b.apply_impulse(along * (sign * force * dt), true);
            }
        }
    }

    /// Soft-finger torsional friction of the pads on `object` (rapier has none: a contact
    /// point resists no twist, and a patch only through its points' spread): before the coming
    /// step, an angular impulse about the closing axis, at most `coefficient` (metres) times
    /// each touching pad's force, that stops the object's twist relative to the palm and
    /// takes back the twist it drifted since the pads last slipped. Stopping the twist alone
    /// would let a steady torque below the limit (the weight's, off the closing axis) turn the
    /// object a step's worth of acceleration every step.
    pub fn twist_friction(
        &mut self,
        world: &mut World,
        object: (RigidBodyHandle, ColliderHandle),
        coefficient: f64,
    ) {
        let touching = self.fingers_touching(world, object.1);
        let forces = self.motor_forces(world);
        let normal_force: f64 = (0..2)
            .filter(|&f| touching[f])
            .map(|f| forces[f].max(0.0))
            .sum();
        let Some(palm) = world.bodies.get(self.palm) else {
            return;
        };
        let palm_rotation = palm.position().rotation;
        let local_axis = self.axes[0].into_inner();
        let axis = palm_rotation * local_axis;
        let palm_spin = palm.angvel().dot(&axis);
        let dt = world.dt();
        let limit = coefficient * normal_force * dt;
        let Some(body) = world.bodies.get_mut(object.0) else {
            return;
        };
        let twist = body.angvel().dot(&axis) - palm_spin;
        let per_impulse = axis.dot(&(body.mass_properties().effective_world_inv_inertia * axis));
        if limit <= 0.0 || per_impulse <= 0.0 {
            self.stuck_at = None;
            return;
        }
        let in_palm = palm_rotation.inverse() * body.position().rotation;
        let stuck_at = *self.stuck_at.get_or_insert(in_palm);
        // The twist about the closing axis since the pads stuck (swing–twist split).
        let turn = (in_palm * stuck_at.inverse()).into_inner();
        let drift = 2.0 * (turn.w.signum() * turn.imag().dot(&local_axis)).atan2(turn.w.abs());
        let wanted = (twist + DRIFT_RECOVERY * drift / dt) / per_impulse;
        let impulse = wanted.clamp(-limit, limit);
        if impulse != wanted {
            // Slipping: the pads stick to the object where it is now.
            self.stuck_at = Some(in_palm);
        }
        body.apply_torque_impulse(-axis * impulse, true);
    }

    /// Drives both finger motors.
    pub fn drive(&self, world: &mut World, fingers: Fingers) {
        let v = match fingers {
            Fingers::Open => -self.speed,
            Fingers::Close => self.speed,
            Fingers::Squeeze => SQUEEZE_SPEED,
        };
        for j in self.joints {
            if let Some(joint) = world.joints.get_mut(j, true) {
                joint.data.set_motor_velocity(JointAxis::LinX, v, self.gain);
            }
        }
    }

    /// How far each finger has closed from the opening, metres.
    pub fn travel(&self, world: &World) -> [f64; 2] {
        let palm_inverse = world.pose(self.palm).inverse();
        [0, 1].map(|f| {
            let local = palm_inverse * world.pose(self.fingers[f]);
            local.translation.vector.dot(&self.axes[f])
        })
    }

    /// The pads' distance now, metres.
    pub fn width(&self, world: &World) -> f64 {
        let [a, b] = self.travel(world);
        self.opening - a - b
    }

    /// Which fingers touch collider `other`.
    pub fn fingers_touching(&self, world: &World, other: ColliderHandle) -> [bool; 2] {
        [0, 1].map(|f| {
            self.finger_colliders[f]
                .iter()
                .any(|&c| world.touching(c, other))
        })
    }

    /// Whether any part of the hand touches collider `other`.
    pub fn touches(&self, world: &World, other: ColliderHandle) -> bool {
        self.palm_colliders
            .iter()
            .chain(self.finger_colliders.iter().flatten())
            .any(|&c| world.touching(c, other))
    }

    /// How hard each finger's motor pushed over the last step, newtons (closing positive):
    /// with the finger stalled on an object, its grip force.
    pub fn motor_forces(&self, world: &World) -> [f64; 2] {
        self.joints.map(|j| {
            world
                .joints
                .get(j)
                .map_or(0.0, |joint| -joint.data.motors[0].impulse / world.substep())
        })
    }
}

/// `shapes` (palm frame) as hand colliders of `body`, each of `mass` kg.
fn attach(
    world: &mut World,
    body: RigidBodyHandle,
    shapes: &[(SharedShape, Isometry3<f64>)],
    mass: f64,
) -> Vec<ColliderHandle> {
    shapes
        .iter()
        .map(|(shape, local)| {
            let collider = World::hand_collider(shape, *local, mass);
            world
                .colliders
                .insert_with_parent(collider, body, &mut world.bodies)
        })
        .collect()
}
