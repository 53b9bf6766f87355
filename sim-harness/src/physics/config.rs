//! The rigid-body judge's settings (YAML `judge.physics`): the solver, the hand's motion, the
//! convex decomposition of the objects and the tolerances that turn motion into a verdict.
//! Friction between pads and objects, grip force and shake come from the judge's own fields.

use std::path::PathBuf;

use densegrasp_core::config::{at_least_one, positive, Validate};
use densegrasp_core::FieldError;
use serde::{Deserialize, Serialize};

/// Settings of the physics judge; every field has a default (`PhysicsConfig::default`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhysicsConfig {
    /// Fixed simulation step, seconds.
    pub timestep: f64,
    /// Constraint solver iterations (substeps) per step.
    pub solver_iterations: usize,
    /// Natural frequency of rapier's soft contacts, Hz: how stiffly penetration is pushed
    /// out. Rapier's default (30 Hz) lets a 30 N pad sink about 9 mm into a light object;
    /// 1000 Hz keeps it near 0.2 mm.
    pub contact_frequency: f64,
    /// Coulomb friction between objects and the table and between objects (the pads' friction
    /// is the judge's `friction_mu`).
    pub surface_friction: f64,
    /// Speed of each finger while it closes, m/s (the HSR hand's motor turns at most 1 rad/s
    /// on 7 cm links: about 5 cm/s at the pad).
    pub finger_speed: f64,
    /// Speed of the palm from pre-grasp to grasp, m/s.
    pub approach_speed: f64,
    /// Speed of the palm on the lift, m/s (peak of a smooth profile).
    pub lift_speed: f64,
    /// Frequency of each shake oscillation, Hz; the amplitude follows from the judge's
    /// accelerations (a = A·ω²).
    pub shake_frequency: f64,
    /// A neighbour, or the target before the fingers close, that moves further than this has
    /// been knocked (metres).
    pub moved_tolerance: f64,
    /// The target turned further than this while the fingers closed has tipped, and so has a
    /// neighbour (degrees).
    pub tipped_deg: f64,
    /// A held object turned further than this in the grip has rotated out of it (degrees):
    /// pads that touch along their tip edges hold it like a hinge, about which it may swing.
    pub rotated_out_deg: f64,
    /// Longest time objects are given to come to rest when a table is laid, seconds.
    pub settle_time: f64,
    /// VHACD voxel resolution of the convex decomposition.
    pub vhacd_resolution: u32,
    /// VHACD's largest concavity left in a piece (relative to the object's size).
    pub vhacd_concavity: f64,
    /// Most convex pieces per object.
    pub max_convex_pieces: u32,
    /// Folder that keeps each object's decomposition between runs (relative paths: from the
    /// working directory); none: decomposed afresh each run.
    pub cache_dir: Option<PathBuf>,
}

impl Default for PhysicsConfig {
    fn default() -> Self {
        Self {
            timestep: 1.0 / 500.0,
            solver_iterations: 8,
            contact_frequency: 1000.0,
            surface_friction: 0.5,
            finger_speed: 0.05,
            approach_speed: 0.1,
            lift_speed: 0.1,
            shake_frequency: 2.0,
            moved_tolerance: 0.01,
            tipped_deg: 15.0,
            rotated_out_deg: 45.0,
            settle_time: 2.0,
            vhacd_resolution: 64,
            vhacd_concavity: 0.01,
            max_convex_pieces: 16,
            cache_dir: None,
        }
    }
}

impl Validate for PhysicsConfig {
    fn validate(&self) -> Result<(), FieldError> {
        for (field, v) in [
            ("timestep", self.timestep),
            ("contact_frequency", self.contact_frequency),
            ("surface_friction", self.surface_friction),
            ("finger_speed", self.finger_speed),
            ("approach_speed", self.approach_speed),
            ("lift_speed", self.lift_speed),
            ("shake_frequency", self.shake_frequency),
            ("moved_tolerance", self.moved_tolerance),
            ("tipped_deg", self.tipped_deg),
            ("rotated_out_deg", self.rotated_out_deg),
            ("settle_time", self.settle_time),
            ("vhacd_concavity", self.vhacd_concavity),
        ] {
            positive(field, v)?;
        }
        if self.timestep > 0.01 {
            return Err(FieldError::new(
                "timestep",
                format!(
                    "{} s is too coarse for a grip (at most 0.01 s)",
                    self.timestep
                ),
            ));
        }
        at_least_one("solver_iterations", self.solver_iterations)?;
        at_least_one("max_convex_pieces", self.max_convex_pieces as usize)?;
        if self.vhacd_resolution < 8 {
            return Err(FieldError::new(
                "vhacd_resolution",
                format!("must be at least 8, got {}", self.vhacd_resolution),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_name_their_field() {
        assert!(PhysicsConfig::default().validate().is_ok());
        let bad = PhysicsConfig {
            finger_speed: -0.1,
            ..PhysicsConfig::default()
        };
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("finger_speed"), "{e}");
        let coarse = PhysicsConfig {
            timestep: 0.05,
            ..PhysicsConfig::default()
        };
        assert!(coarse
            .validate()
            .unwrap_err()
            .to_string()
            .contains("timestep"));
        let none = PhysicsConfig {
            solver_iterations: 0,
            ..PhysicsConfig::default()
        };
        assert!(none
            .validate()
            .unwrap_err()
            .to_string()
            .contains("solver_iterations"));
    }
}
