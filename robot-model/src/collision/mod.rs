//! Collision checking of a configuration: the robot's link shapes against each other
//! (adjacent links excluded) and against the environment (a table, object shapes, a point
//! cloud with a radius per point).

mod swept;

pub use swept::{swept_hand_motion, SweepFailure, SweepOptions, SweptMotion};

use densegrasp_core::{PlacedShape, Table};
use nalgebra::{Isometry3, Point3};
use parry3d_f64::bounding_volume::BoundingVolume;
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;

use crate::description::{Description, JointKind, LinkShapes};
use crate::error::RobotModelError;
use crate::model::{JointConfig, RobotModel};

/// Link pairs of the HSR-B that cannot meet although they are not adjacent: the wrist roll
/// housing turns inside the arm roll link's fork around the wrist flex axis, and the
/// proximal finger links pivot inside the palm housing on the wrist roll link.
pub const HSRB_ALLOWED_PAIRS: [(&str, &str); 3] = [
    ("arm_roll_link", "wrist_roll_link"),
    ("wrist_roll_link", "hand_l_proximal_link"),
    ("wrist_roll_link", "hand_r_proximal_link"),
];

/// What the robot must not touch. Points are world-frame samples of observed surfaces, each
/// a ball of `point_radius`.
#[derive(Clone, Default)]
pub struct Environment {
    /// The table as a solid box, world frame; `None` for no table.
    pub table: Option<Table>,
    /// Object shapes at their world poses; a contact names an object by its `name`.
    pub objects: Vec<PlacedShape>,
    /// Observed surface points, world frame; a contact names a point by its index here.
    pub points: Vec<Point3<f64>>,
    /// Radius of the ball each point stands for, metres.
    pub point_radius: f64,
}

/// What a link touched.
#[derive(Clone, Debug, PartialEq)]
pub enum Collider {
    /// Another link of the robot (self-collision), by name.
    Link(String),
    /// The environment's table, as its solid box.
    Table,
    /// An environment object, by its `PlacedShape::name`.
    Object(String),
    /// Index into `Environment::points`.
    Point(usize),
}

/// One robot link touching something, or closer to the environment than the check's
/// margin.
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    /// The robot link, by name.
    pub link: String,
    /// What it touches.
    pub other: Collider,
}

/// Every contact found in one configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionReport {
    /// Never empty: the self-collisions first, then per link its contacts with the table,
    /// each object and the first point it touches.
    pub contacts: Vec<Contact>,
}

struct Body {
    link: usize,
    shapes: LinkShapes,
}

/// The robot's collision geometry, with the link pairs checked for self-collision.
pub struct CollisionModel<'m> {
    model: &'m RobotModel,
    bodies: Vec<Body>,
    self_pairs: Vec<(usize, usize)>,
    /// Per joint: how far any point of a link it moves can be from its axis (m), for
    /// revolute joints; 1 for prismatic ones (a point moves as far as the joint).
    lever: Vec<f64>,
}

impl<'m> CollisionModel<'m> {
    /// Self-collision skips links adjacent in the tree (through shapeless links) and the
    /// `allowed` pairs.
    pub fn new(model: &'m RobotModel, allowed: &[(&str, &str)]) -> Self {
        let description = model.description();
        let bodies: Vec<Body> = description
            .links
            .iter()
            .enumerate()
            .filter(|(_, link)| !link.shapes.is_empty())
            .map(|(link, info)| Body {
                link,
                shapes: info.shapes.clone(),
            })
            .collect();
        let nearest_body_ancestor = |link: usize| {
            let mut current = link;
            while let Some(joint) = description.parent_joint(current) {
                current = description.joints[joint].parent;
                if !description.links[current].shapes.is_empty() {
                    return Some(current);
                }
            }
            None
        };
        let named = |a: usize, b: usize| {
            let (a, b) = (&description.links[a].name, &description.links[b].name);
            allowed
                .iter()
                .any(|(x, y)| (x == a && y == b) || (x == b && y == a))
        };
        let mut self_pairs = Vec::new();
        for i in 0..bodies.len() {
            for j in i + 1..bodies.len() {
                let (a, b) = (bodies[i].link, bodies[j].link);
                let adjacent =
                    nearest_body_ancestor(a) == Some(b) || nearest_body_ancestor(b) == Some(a);
                if !adjacent && !named(a, b) {
                    self_pairs.push((i, j));
                }
            }
        }
        let lever = lever_arms(description);
        Self {
            model,
            bodies,
            self_pairs,
            lever,
        }
    }

    /// The built-in HSR-B's collision model.
    pub fn hsrb(model: &'m RobotModel) -> Self {
        Self::new(model, &HSRB_ALLOWED_PAIRS)
    }

    /// The robot model whose links are checked.
    pub fn model(&self) -> &RobotModel {
        self.model
    }

    /// Self-collision pairs checked, by link name.
    pub fn self_pairs(&self) -> impl Iterator<Item = (&str, &str)> {
        let links = &self.model.description().links;
        self.self_pairs.iter().map(|&(i, j)| {
            (
                links[self.bodies[i].link].name.as_str(),
                links[self.bodies[j].link].name.as_str(),
            )
        })
    }

    /// All contacts at `q`, or `None` when it is free.
    pub fn check(
        &self,
        q: &JointConfig,
        env: &Environment,
    ) -> Result<Option<CollisionReport>, RobotModelError> {
        self.check_with_margin(q, env, 0.0)
    }

    /// As [`CollisionModel::check`], but anything closer than `margin` to the environment
    /// counts as a contact (self-collision stays exact).
    pub fn check_with_margin(
        &self,
        q: &JointConfig,
        env: &Environment,
        margin: f64,
    ) -> Result<Option<CollisionReport>, RobotModelError> {
        let values = self.model.joint_values(q)?;
        Ok(self.check_values(&values, env, margin))
    }

    pub(crate) fn check_values(
        &self,
        values: &[f64],
        env: &Environment,
        margin: f64,
    ) -> Option<CollisionReport> {
        let poses = self.model.link_poses(values);
        let world: Vec<Vec<(&SharedShape, Isometry3<f64>)>> = self
            .bodies
            .iter()
            .map(|body| {
                body.shapes
                    .iter()
                    .map(|(shape, local)| (shape, poses[body.link] * local))
                    .collect()
            })
            .collect();
        let links = &self.model.description().links;
        let name = |body: usize| links[self.bodies[body].link].name.clone();
        let mut contacts = Vec::new();
        for &(i, j) in &self.self_pairs {
            if any_pair_within(&world[i], &world[j], 0.0) {
                contacts.push(Contact {
                    link: name(i),
                    other: Collider::Link(name(j)),
                });
            }
        }
        let table = env.table.as_ref().map(|t| {
            let (cuboid, pose) = t.cuboid();
            (SharedShape::new(cuboid), pose)
        });
        for (body, shapes) in world.iter().enumerate() {
            if let Some((shape, pose)) = &table {
                if any_pair_within(shapes, &[(shape, *pose)], margin) {
                    contacts.push(Contact {
                        link: name(body),
                        other: Collider::Table,
                    });
                }
            }
            for object in &env.objects {
                if any_pair_within(shapes, &[(&object.shape, object.pose)], margin) {
                    contacts.push(Contact {
                        link: name(body),
                        other: Collider::Object(object.name.clone()),
                    });
                }
            }
            if let Some(point) = first_point_within(shapes, &env.points, env.point_radius + margin)
            {
                contacts.push(Contact {
                    link: name(body),
                    other: Collider::Point(point),
                });
            }
        }
        (!contacts.is_empty()).then_some(CollisionReport { contacts })
    }

    /// An upper bound on how far any point of any link moves when the joints move
    /// linearly from `from` to `to` (values as from [`RobotModel::joint_values`]).
    pub fn displacement_bound(&self, from: &[f64], to: &[f64]) -> f64 {
        from.iter()
            .zip(to)
            .zip(&self.lever)
            .map(|((a, b), lever)| (b - a).abs() * lever)
            .sum()
    }
}

fn any_pair_within(
    a: &[(&SharedShape, Isometry3<f64>)],
    b: &[(&SharedShape, Isometry3<f64>)],
    margin: f64,
) -> bool {
    a.iter().any(|(sa, pa)| {
        b.iter().any(|(sb, pb)| {
            // Unsupported pairs cannot occur for the primitive and convex shapes used here;
            // counting them as contacts keeps the check on the safe side.
            if margin <= 0.0 {
                query::intersection_test(pa, sa.as_ref(), pb, sb.as_ref()).unwrap_or(true)
            } else {
                query::distance(pa, sa.as_ref(), pb, sb.as_ref()).map_or(true, |d| d < margin)
            }
        })
    })
}

fn first_point_within(
    shapes: &[(&SharedShape, Isometry3<f64>)],
    points: &[Point3<f64>],
    radius: f64,
) -> Option<usize> {
    shapes.iter().find_map(|(shape, pose)| {
        let aabb = shape.compute_aabb(pose).loosened(radius.max(0.0));
        points.iter().position(|p| {
            aabb.contains_local_point(p) && shape.distance_to_point(pose, p, true) < radius
        })
    })
}

/// For every joint, the farthest any collision shape it moves can get from its frame origin,
/// whatever the other joints do (sum of the offsets and travels on the way, plus the shape's
/// bounding sphere).
fn lever_arms(description: &Description) -> Vec<f64> {
    let link_radius: Vec<f64> = description
        .links
        .iter()
        .map(|link| {
            link.shapes
                .iter()
                .map(|(shape, local)| {
                    local.translation.vector.norm() + shape.compute_local_bounding_sphere().radius()
                })
                .fold(0.0, f64::max)
        })
        .collect();
    let reach_from = |joint: usize, link: usize| -> f64 {
        // Joints strictly below `joint` on the way to `link`.
        let path = description.path_to(link);
        let below = path.iter().skip_while(|&&j| j != joint).skip(1);
        below
            .map(|&j| {
                let info = &description.joints[j];
                let travel = match (info.kind, info.limits) {
                    (JointKind::Prismatic { .. }, Some((lo, hi))) => lo.abs().max(hi.abs()),
                    _ => 0.0,
                };
                info.origin.translation.vector.norm() + travel
            })
            .sum::<f64>()
            + link_radius[link]
    };
    description
        .joints
        .iter()
        .enumerate()
        .map(|(id, joint)| match joint.kind {
            JointKind::Fixed => 0.0,
            JointKind::Prismatic { .. } => 1.0,
            JointKind::Revolute { .. } => (0..description.links.len())
                .filter(|&link| {
                    !description.links[link].shapes.is_empty()
                        && description.path_to(link).contains(&id)
                })
                .map(|link| reach_from(id, link))
                .fold(0.0, f64::max),
        })
        .collect()
}
