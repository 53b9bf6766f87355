//! The grasp-success judge on rigid-body physics (rapier3d-f64): objects as dynamic bodies of
//! convex pieces (VHACD of their meshes) with the catalog's masses, a static table, the HSR
//! hand with a kinematic palm on the executed path and force-limited fingers on prismatic
//! joints, then a lift and an ACRONYM-style shake; and the settling of a table's objects into
//! poses that are at rest in that physics.
//!
//! What rapier models here and what it does not: Coulomb friction per contact point (one
//! cone each, `FrictionModel::Coulomb`), so a pad's patch of contact points resists twisting
//! through their spread; rapier has no torsional (soft-finger) friction, which the hand adds
//! on the pads (`HandRig::twist_friction`); there is no rolling friction, no compliance of the
//! pads (rigid boxes; rapier's contacts are soft only through its solver's spring), and no arm:
//! the arm's path is checked kinematically by the protocol.
//! Runs are single-threaded at a fixed step: the same inputs give the same verdicts on the same
//! build (rapier's `enhanced-determinism`, bit-equal across platforms, is not switched on: it
//! would switch the whole workspace's nalgebra maths to libm).

mod config;
mod feet;
mod hand;
mod motion;
mod pieces;
mod settle;
mod trial;
mod world;

pub use config::PhysicsConfig;
pub use hand::{Fingers, HandRig};
pub use motion::{shake, Motion};
pub use pieces::{ConvexPieces, PieceCache};
pub use settle::settle;
pub use trial::{GraspTrial, PalmPath, TrialMotion, TrialOutcome, TrialSample, MOTION_RATE};
pub use world::{ObjectBody, World, GRAVITY};
