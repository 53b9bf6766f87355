//! Dropping a table's objects onto it and letting them come to rest, so that the resting poses
//! the attempts start from are stable in the same physics that judges them.

use densegrasp_core::Table;
use nalgebra::{Isometry3, Translation3};

use super::config::PhysicsConfig;
use super::world::{ObjectBody, World};

/// Height above their placement the objects are dropped from, metres.
const DROP_HEIGHT: f64 = 0.002;

/// Objects slower than this (m/s, and rad/s for the same number) are at rest.
const REST_SPEED: f64 = 0.002;

/// At rest this long, seconds, the objects have settled.
const REST_TIME: f64 = 0.5;

/// The poses `objects` come to rest in when dropped onto `table` from just above their
/// placements (together, so they may lean on each other), after `config.settle_time` at most.
pub fn settle(
    config: &PhysicsConfig,
    table: &Table,
    objects: &[ObjectBody],
) -> Vec<Isometry3<f64>> {
    let mut world = World::new(config, config.surface_friction);
    world.add_table(table);
    let up = Translation3::new(0.0, 0.0, DROP_HEIGHT);
    let bodies: Vec<_> = objects
        .iter()
        .map(|o| {
            world
                .add_object(&ObjectBody {
                    pose: up * o.pose,
                    ..*o
                })
                .0
        })
        .collect();
    let rest_steps = world.steps_in(REST_TIME);
    let mut still = 0;
    for _ in 0..world.steps_in(config.settle_time) {
        world.step();
        let resting = bodies.iter().all(|&b| {
            let (v, w) = world.speeds(b);
            v < REST_SPEED && w < REST_SPEED
        });
        still = if resting { still + 1 } else { 0 };
        if still >= rest_steps {
            break;
        }
    }
    bodies.iter().map(|&b| world.pose(b)).collect()
}
