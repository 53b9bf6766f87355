//! One rapier world: the sets, the fixed-step pipeline, and the few queries the judge asks of
//! it (body poses, which colliders touch, contact forces). Pads get the judge's friction
//! through a contact hook, every other pair the surface friction.

use densegrasp_core::Table;
use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d_f64::prelude::*;

use super::config::PhysicsConfig;
use super::pieces::ConvexPieces;

/// Gravity, world frame (z up), m/s².
pub const GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// Colliders nearer than this count as touching, metres (rapier keeps contacts a little
/// ahead of impact; this is below its prediction distance).
const TOUCH_DISTANCE: f64 = 0.0005;

/// An object to put in the world.
#[derive(Clone, Copy)]
pub struct ObjectBody<'a> {
    /// The object's name, for what the verdict says.
    pub name: &'a str,
    /// Its collision shape.
    pub pieces: &'a ConvexPieces,
    /// Kilograms.
    pub mass: f64,
    /// model → world.
    pub pose: Isometry3<f64>,
}

/// Sets the pads' friction on every contact they make.
struct PadFriction {
    mu: f64,
}

impl PhysicsHooks for PadFriction {
    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        for contact in context.solver_contacts.iter_mut() {
            contact.friction = self.mu;
        }
    }
}

/// A rapier world stepped at a fixed timestep, single-threaded (same inputs, same bytes).
pub struct World {
    params: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    /// The bodies.
    pub bodies: RigidBodySet,
    /// The colliders.
    pub colliders: ColliderSet,
    /// The hand's finger joints.
    pub joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    ccd: CCDSolver,
    pads: PadFriction,
    surface_friction: f64,
    time: f64,
}

impl World {
    /// An empty world with `config`'s solver; the hand (colliders made by [`Self::hand_collider`])
    /// grip with friction `pad_mu`.
    pub fn new(config: &PhysicsConfig, pad_mu: f64) -> Self {
        let params = IntegrationParameters {
            dt: config.timestep,
            num_solver_iterations: config.solver_iterations,
            // One Coulomb cone per contact point: the "simplified" model's single cone per
            // manifold with a twist constraint is a game approximation.
            friction_model: FrictionModel::Coulomb,
            // Resting contacts may sink this deep (rapier's default is 1 mm, as much as a
            // resting pose is allowed to drift).
            normalized_allowed_linear_error: 0.0002,
            contact_softness: SpringCoefficients {
                natural_frequency: config.contact_frequency,
                ..SpringCoefficients::contact_defaults()
            },
            ..IntegrationParameters::default()
        };
        Self {
            params,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            ccd: CCDSolver::new(),
            pads: PadFriction { mu: pad_mu },
            surface_friction: config.surface_friction,
            time: 0.0,
        }
    }

    /// The fixed step, seconds.
    pub fn dt(&self) -> f64 {
        self.params.dt
    }

    /// The solver's substep (the step over its iterations), seconds: what a joint's impulse
    /// is counted over.
    pub fn substep(&self) -> f64 {
        self.params.dt / self.params.num_solver_iterations as f64
    }

    /// Simulated time so far, seconds.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Advances the world by one step.
    pub fn step(&mut self) {
        self.pipeline.step(
            &GRAVITY,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.joints,
            &mut self.multibody_joints,
            &mut self.ccd,
            &self.pads,
            &(),
        );
        self.time += self.params.dt;
    }

    /// Steps for `seconds` (at least one step).
    pub fn run_for(&mut self, seconds: f64) {
        for _ in 0..self.steps_in(seconds) {
            self.step();
        }
    }

    /// How many steps `seconds` take (at least one).
    pub fn steps_in(&self, seconds: f64) -> usize {
        (seconds / self.params.dt).ceil().max(1.0) as usize
    }

    /// The table as a fixed box.
    pub fn add_table(&mut self, table: &Table) -> ColliderHandle {
        let (cuboid, pose) = table.cuboid();
        let body = self.bodies.insert(RigidBodyBuilder::fixed().pose(pose));
        let collider = ColliderBuilder::new(polyhedral(&SharedShape::new(cuboid)))
            .friction(self.surface_friction)
            .build();
        self.colliders
            .insert_with_parent(collider, body, &mut self.bodies)
    }

    /// `object` as a dynamic body; its centre of mass and inertia are those of its pieces'
    /// volume scaled to its mass.
    pub fn add_object(&mut self, object: &ObjectBody) -> (RigidBodyHandle, ColliderHandle) {
        let body = self.bodies.insert(
            RigidBodyBuilder::dynamic()
                .pose(object.pose)
                .can_sleep(false),
        );
        let collider = ColliderBuilder::new(object.pieces.shape())
            .mass_properties(object.pieces.mass_properties(object.mass))
            .friction(self.surface_friction)
            .build();
        let collider = self
            .colliders
            .insert_with_parent(collider, body, &mut self.bodies);
        (body, collider)
    }

    /// A hand collider: it grips with the pads' friction and reports touching fixed bodies too
    /// (a kinematic palm meeting the table).
    pub fn hand_collider(shape: &SharedShape, local: Isometry3<f64>, mass: f64) -> Collider {
        ColliderBuilder::new(polyhedral(shape))
            .position(local)
            .mass(mass)
            .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS)
            .active_collision_types(ActiveCollisionTypes::all())
            .collision_groups(HAND_GROUPS)
            .build()
    }

    /// The world pose of `body`.
    pub fn pose(&self, body: RigidBodyHandle) -> Isometry3<f64> {
        self.bodies
            .get(body)
            .map_or_else(Isometry3::identity, |b| *b.position())
    }

    /// Whether colliders `a` and `b` are within the touch distance of each other.
    pub fn touching(&self, a: ColliderHandle, b: ColliderHandle) -> bool {
        self.narrow_phase.contact_pair(a, b).is_some_and(|pair| {
            pair.manifolds
                .iter()
                .any(|m| m.points.iter().any(|p| p.dist < TOUCH_DISTANCE))
        })
    }

    /// Linear and angular speed of `body`, m/s and rad/s.
    pub fn speeds(&self, body: RigidBodyHandle) -> (f64, f64) {
        self.bodies
            .get(body)
            .map_or((0.0, 0.0), |b| (b.linvel().norm(), b.angvel().norm()))
    }
}

/// `shape`, a box made a convex polyhedron of its corners (anything else as it is): parry
/// 0.25's box–polyhedron contacts jitter (a resting box hull spins up to several rad/s on a
/// box table), while polyhedron–polyhedron contacts rest still.
fn polyhedral(shape: &SharedShape) -> SharedShape {
    let Some(cuboid) = shape.as_cuboid() else {
        return shape.clone();
    };
    let h = cuboid.half_extents;
    let corners: Vec<Point3<f64>> = (0..8)
        .map(|k| {
            let s = |bit: usize| if k & (1 << bit) == 0 { -1.0 } else { 1.0 };
            Point3::new(s(0) * h.x, s(1) * h.y, s(2) * h.z)
        })
        .collect();
    SharedShape::convex_hull(&corners).unwrap_or_else(|| shape.clone())
}

/// The hand's colliders: they meet everything but each other.
const HAND_GROUPS: InteractionGroups =
    InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);
