//! The executed plan of an attempt as the protocol JSON records it: enough to replay the
//! attempt in another simulator. World frame, metres, quaternions (w, x, y, z).

use std::collections::BTreeMap;

use densegrasp_core::PoseRecord;
use grasp::GraspPlan;
use robot_model::{Gripper, RobotModelError};
use serde::Serialize;

use super::true_world::TrueWorld;

/// What the robot executed, and the world it executed it in.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExecutedPlan {
    /// Every object on the table during the attempt at its true pose (model → world), in the
    /// table's order.
    pub objects: Vec<PlacedObject>,
    /// The target's index in `objects`.
    pub target: usize,
    /// world_from_palm (`hand_palm_link`) at pre-grasp, grasp and lift.
    pub palm: PalmPoses,
    /// Pad distance on the approach, metres.
    pub opening_m: f64,
    /// Pad distance the plan expects once the fingers close on the target, metres.
    pub closed_width_m: f64,
    /// Each finger's pad boxes in the palm frame at the opening, the first finger (at
    /// −closing) first.
    pub pads_open: [Vec<PadBox>; 2],
    /// The same at the closed width.
    pub pads_closed: [Vec<PadBox>; 2],
    /// Whole-body joint values at pre-grasp, grasp and lift (radians, metres; the hand motor
    /// open at the first, closed at the others), with world_from_base of the moved base.
    pub bodies: [BodyRecord; 3],
}

/// An object at its pose.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlacedObject {
    /// The catalog's name.
    pub name: String,
    /// BOP id.
    pub obj_id: u32,
    /// Kilograms.
    pub mass_kg: f64,
    /// model → world.
    pub pose: PoseRecord,
}

/// The palm at the plan's three waypoints.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PalmPoses {
    /// Before the approach.
    pub pre_grasp: PoseRecord,
    /// Where the fingers close.
    pub grasp: PoseRecord,
    /// After the lift.
    pub lift: PoseRecord,
}

/// A pad's collision box: half extents along its own axes, and its pose in the palm frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PadBox {
    /// Metres.
    pub half_extents: [f64; 3],
    /// Box → palm.
    pub pose: PoseRecord,
}

/// A whole-body configuration.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BodyRecord {
    /// Value per joint name.
    pub joints: BTreeMap<String, f64>,
    /// world_from_base.
    pub base_in_world: PoseRecord,
}

impl ExecutedPlan {
    /// `plan` as executed on object `target` of `world` by a hand of `gripper`'s geometry.
    pub fn new(
        plan: &GraspPlan,
        world: &TrueWorld,
        target: usize,
        gripper: &Gripper,
    ) -> Result<Self, RobotModelError> {
        let base = world.robot_base;
        let palm = |pose| PoseRecord::from(&(base * pose));
        Ok(Self {
            objects: world
                .objects
                .iter()
                .map(|o| PlacedObject {
                    name: o.model().name.clone(),
                    obj_id: o.model().id,
                    mass_kg: o.model().mass,
                    pose: PoseRecord::from(&o.pose),
                })
                .collect(),
            target,
            palm: PalmPoses {
                pre_grasp: palm(plan.pre_grasp),
                grasp: palm(plan.grasp),
                lift: palm(plan.lift),
            },
            opening_m: plan.opening,
            closed_width_m: plan.closed_width,
            pads_open: pad_boxes(gripper, plan.opening)?,
            pads_closed: pad_boxes(gripper, plan.closed_width)?,
            bodies: plan.bodies.clone().map(|b| BodyRecord {
                joints: b.joints.values,
                base_in_world: PoseRecord::from(&b.base_in_world),
            }),
        })
    }
}

/// Each finger's pad boxes (palm frame) at pad distance `width`.
fn pad_boxes(gripper: &Gripper, width: f64) -> Result<[Vec<PadBox>; 2], RobotModelError> {
    let hand = gripper.hand_shapes(width)?;
    Ok(hand.pads.map(|pads| {
        pads.iter()
            .filter_map(|(shape, pose)| {
                let h = shape.as_cuboid()?.half_extents;
                Some(PadBox {
                    half_extents: [h.x, h.y, h.z],
                    pose: PoseRecord::from(pose),
                })
            })
            .collect()
    }))
}
