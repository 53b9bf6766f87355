//! The HSR-B hand as the grasp planner sees it: finger and palm shapes in the palm frame for
//! an opening, the opening range, and the approach and closing axes.
//!
//! Everything is evaluated from the model's hand links (palm, proximal and distal finger
//! links driven by `hand_motor_joint` through mimics), so the gripper and the robot's
//! collision model are the same geometry.

use nalgebra::{Isometry3, Translation3, Vector3};

use crate::description::LinkShapes;
use crate::error::RobotModelError;
use crate::model::{JointConfig, RobotModel, HAND_LINK, MOTOR_JOINT};

const TIPS: [&str; 2] = ["hand_l_finger_tip_frame", "hand_r_finger_tip_frame"];

/// The hand's shapes at one opening, grouped by the body that carries them (palm frame).
#[derive(Clone)]
pub struct HandShapes {
    /// Shapes fixed to the palm.
    pub palm: LinkShapes,
    /// Each finger's links, in the order of the fingertip frames (left, at −closing, first).
    pub fingers: [LinkShapes; 2],
    /// Each finger's pad: the shapes of the link its fingertip frame sits on (among `fingers`).
    pub pads: [LinkShapes; 2],
}

/// The two-finger hand.
pub struct Gripper {
    /// Hand links below the palm (palm included) with their shapes in the link frame, and the
    /// finger (index into the fingertips) whose chain holds the link, if any.
    links: Vec<(usize, LinkShapes, Option<usize>)>,
    /// The links the fingertip frames sit on.
    pad_links: [usize; 2],
    model_tips: [usize; 2],
    palm: usize,
    motor: (f64, f64),
    joint_count: usize,
    model: RobotModel,
}

impl Gripper {
    /// HSR-B's maximum grip force between the fingertips (N), from Toyota's published
    /// specification of the HSR hand (about 30 N).
    pub const MAX_GRIP_FORCE: f64 = 30.0;

    /// The fingers approach along +z of `hand_palm_link`.
    pub fn approach_axis() -> Vector3<f64> {
        Vector3::z()
    }

    /// The fingers close along y of `hand_palm_link`.
    pub fn closing_axis() -> Vector3<f64> {
        Vector3::y()
    }

    /// Where each finger's shapes in their posture at `width` sit (palm frame) while the hand
    /// is `opening` open: moved back along the closing axis by half the difference, so that
    /// closing straight in brings them to that posture (the HSR's fingers swing on an arc and
    /// meet the object in it). The first finger's (at −closing) first.
    pub fn closing_set_back(opening: f64, width: f64) -> [Isometry3<f64>; 2] {
        let back = 0.5 * (opening - width).max(0.0);
        [-1.0, 1.0]
            .map(|side| Isometry3::from(Translation3::from(Self::closing_axis() * side * back)))
    }

    /// The built-in HSR-B hand.
    pub fn hsrb() -> Self {
        Self::from_model(RobotModel::hsrb())
            .unwrap_or_else(|e| unreachable!("the built-in URDF has a hand (tested): {e}"))
    }

    /// The hand of any model with `hand_palm_link`, `hand_motor_joint` and fingertip frames.
    pub fn from_model(model: RobotModel) -> Result<Self, RobotModelError> {
        let description = model.description();
        let palm = description
            .link_index(HAND_LINK)
            .ok_or_else(|| RobotModelError::UnknownLink(HAND_LINK.into()))?;
        let motor_id =
            description
                .joint_index(MOTOR_JOINT)
                .ok_or(RobotModelError::MissingJoint {
                    joint: MOTOR_JOINT.into(),
                    user: "the gripper",
                })?;
        let mut model_tips = [0; 2];
        for (slot, tip) in model_tips.iter_mut().zip(TIPS) {
            *slot = description
                .link_index(tip)
                .ok_or_else(|| RobotModelError::UnknownLink(tip.into()))?;
        }
        let joints = &description.joints;
        // Finger travel: the motor's limits, narrowed by those of the mimics it drives.
        let mut motor = joints[motor_id].limits.unwrap_or((-1.0, 1.0));
        for joint in joints.iter() {
            if let (Some(m), Some((lo, hi))) = (joint.mimic, joint.limits) {
                if m.joint == motor_id && m.multiplier != 0.0 {
                    let (a, b) = (
                        (lo - m.offset) / m.multiplier,
                        (hi - m.offset) / m.multiplier,
                    );
                    motor = (motor.0.max(a.min(b)), motor.1.min(a.max(b)));
                }
            }
        }
        // A finger's links are those on the joint path from the palm down to its fingertip.
        let finger_links = model_tips.map(|tip| {
            description
                .path_to(tip)
                .iter()
                .skip_while(|&&j| joints[j].parent != palm)
                .map(|&j| joints[j].child)
                .collect::<Vec<_>>()
        });
        let links = (0..description.links.len())
            .filter(|&l| {
                l == palm
                    || description
                        .path_to(l)
                        .iter()
                        .any(|&j| joints[j].parent == palm)
            })
            .filter(|&l| !description.links[l].shapes.is_empty())
            .map(|l| {
                let finger = finger_links.iter().position(|f| f.contains(&l));
                (l, description.links[l].shapes.clone(), finger)
            })
            .collect();
        let pad_links = model_tips.map(|tip| {
            description
                .parent_joint(tip)
                .map_or(tip, |j| joints[j].parent)
        });
        let joint_count = joints.len();
        Ok(Self {
            links,
            pad_links,
            model_tips,
            palm,
            motor,
            joint_count,
            model,
        })
    }

    /// Link poses in the palm frame at a motor angle.
    fn hand_poses(&self, motor: f64) -> Vec<Isometry3<f64>> {
        let q = JointConfig::new().with(MOTOR_JOINT, motor);
        // Values in range by construction; fall back to the raw vector without checks.
        let values = self
            .model
            .joint_values(&q)
            .unwrap_or_else(|_| vec![0.0; self.joint_count]);
        let poses = self.model.link_poses(&values);
        let palm_inverse = poses[self.palm].inverse();
        poses.iter().map(|p| palm_inverse * p).collect()
    }

    fn opening_at(&self, motor: f64) -> f64 {
        let poses = self.hand_poses(motor);
        let [l, r] = self.model_tips.map(|t| poses[t].translation.vector);
        (r - l).dot(&Self::closing_axis())
    }

    /// Names of the hand's links that have shapes: the palm and the fingers.
    pub fn link_names(&self) -> Vec<&str> {
        let links = &self.model.description().links;
        self.links
            .iter()
            .map(|(l, _, _)| links[*l].name.as_str())
            .collect()
    }

    /// Fingertip (pad) distance range (m): 0 where the pads meet, up to fully open.
    pub fn opening_range(&self) -> (f64, f64) {
        (
            0.0_f64.max(self.opening_at(self.motor.0)),
            self.opening_at(self.motor.1),
        )
    }

    /// The motor angle giving a fingertip distance, by bisection (the opening grows with it).
    pub fn motor_angle(&self, opening: f64) -> Result<f64, RobotModelError> {
        let (min, max) = self.opening_range();
        if !(opening.is_finite() && (min..=max).contains(&opening)) {
            return Err(RobotModelError::OutOfLimits {
                joint: "gripper opening".into(),
                value: opening,
                lower: min,
                upper: max,
            });
        }
        let (mut lo, mut hi) = self.motor;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.opening_at(mid) < opening {
                lo = mid
            } else {
                hi = mid
            }
        }
        Ok(0.5 * (lo + hi))
    }

    /// How far along the approach axis the fingertips reach beyond the palm origin (m).
    pub fn fingertip_depth(&self, opening: f64) -> Result<f64, RobotModelError> {
        let poses = self.hand_poses(self.motor_angle(opening)?);
        Ok(self
            .model_tips
            .iter()
            .map(|&t| poses[t].translation.vector.dot(&Self::approach_axis()))
            .fold(f64::INFINITY, f64::min))
    }

    /// How far along the approach axis the middle of the pads reaches beyond the palm origin
    /// (m): the mean over both pads of their shapes' bounding-box centres. A grasp centred
    /// here puts the object in the middle of the pads; the fingertip frames sit at the pads'
    /// far end (the HSR's, 4 mm beyond the pad box), where only an edge would touch. A hand
    /// whose pad links have no shapes has its fingertip frames as pads.
    pub fn pad_depth(&self, opening: f64) -> Result<f64, RobotModelError> {
        let pads = self.hand_shapes(opening)?.pads;
        let centres: Vec<f64> = pads
            .iter()
            .flatten()
            .map(|(shape, pose)| {
                shape
                    .compute_aabb(pose)
                    .center()
                    .coords
                    .dot(&Self::approach_axis())
            })
            .collect();
        if centres.is_empty() {
            return self.fingertip_depth(opening);
        }
        Ok(centres.iter().sum::<f64>() / centres.len() as f64)
    }

    /// Palm and finger shapes with their poses in the palm frame, for a fingertip distance.
    pub fn shapes(&self, opening: f64) -> Result<LinkShapes, RobotModelError> {
        let poses = self.hand_poses(self.motor_angle(opening)?);
        Ok(self
            .links
            .iter()
            .flat_map(|(link, shapes, _)| placed(shapes, &poses[*link]))
            .collect())
    }

    /// [`Self::shapes`] grouped into the palm's and each finger's, with the pads named.
    pub fn hand_shapes(&self, opening: f64) -> Result<HandShapes, RobotModelError> {
        let poses = self.hand_poses(self.motor_angle(opening)?);
        let mut hand = HandShapes {
            palm: Vec::new(),
            fingers: [Vec::new(), Vec::new()],
            pads: [Vec::new(), Vec::new()],
        };
        for (link, shapes, finger) in &self.links {
            let placed = placed(shapes, &poses[*link]);
            match finger {
                Some(f) => {
                    if self.pad_links[*f] == *link {
                        hand.pads[*f].extend(placed.iter().cloned());
                    }
                    hand.fingers[*f].extend(placed);
                }
                None => hand.palm.extend(placed),
            }
        }
        Ok(hand)
    }
}

/// `shapes` (link frame) moved by the link's pose.
fn placed(shapes: &LinkShapes, link: &Isometry3<f64>) -> LinkShapes {
    shapes
        .iter()
        .map(|(shape, local)| (shape.clone(), link * local))
        .collect()
}
