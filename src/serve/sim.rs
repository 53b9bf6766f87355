//! `sim` mode: the pick pipeline over the simulated table of sim-harness.
//!
//! What it does today: the goal's object names are the sim-harness catalog's (the paper's five
//! grasp objects). What it does not do yet: sim-harness has no scene module (table layouts with
//! ground-truth poses) and the grasp planner and the execution + success judge are not built,
//! so every stage answers ERROR_UNAVAILABLE naming the missing part. The goal then ends
//! ABORTED with that code and message, which is what a client sees from `densegrasp serve`
//! in sim mode until those parts land.

use sim_harness::catalog::Catalog;

use super::codes::ErrorCode;
use super::pipeline::{
    GraspPlan, MotionStep, Perception, PickPipeline, StageError, StageResult, Target,
};

/// The names of the catalog's grasp objects: what goals may ask for.
pub fn grasp_object_names() -> Result<Vec<String>, perception::PerceptionError> {
    let catalog = Catalog::builtin()?;
    Ok(GRASP_OBJECT_IDS
        .filter_map(|id| catalog.by_id(id).map(|m| m.name.clone()))
        .collect())
}

pub struct SimPipeline {
    object_names: Vec<String>,
    seed: u64,
}

/// The catalog's grasp objects (ids 1..=5); the distractors after them are not pick targets.
const GRASP_OBJECT_IDS: std::ops::RangeInclusive<u32> = 1..=5;

impl SimPipeline {
    pub fn new(seed: u64) -> Result<Self, perception::PerceptionError> {
        Ok(SimPipeline {
            object_names: grasp_object_names()?,
            seed,
        })
    }

    fn missing(&self, part: &str) -> StageError {
        StageError::new(
            ErrorCode::Unavailable,
            format!(
                "sim mode (seed {}): {part} is not available in sim-harness yet",
                self.seed
            ),
        )
    }
}

impl PickPipeline for SimPipeline {
    fn object_names(&self) -> Vec<String> {
        self.object_names.clone()
    }

    fn perceive(&mut self, _: &Target) -> StageResult<Perception> {
        Err(self.missing("the table scene (ground-truth poses)"))
    }

    fn plan(&mut self, _: &Perception) -> StageResult<GraspPlan> {
        Err(self.missing("the grasp planner"))
    }

    fn execute(&mut self, _: &GraspPlan, _: MotionStep) -> StageResult<()> {
        Err(self.missing("grasp execution"))
    }

    fn verify(&mut self, _: &GraspPlan) -> StageResult<()> {
        Err(self.missing("the success judge"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offers_the_five_grasp_objects_and_names_what_is_missing() {
        let mut sim = SimPipeline::new(3).unwrap();
        assert_eq!(
            sim.object_names(),
            [
                "005_tomato_soup_can",
                "006_mustard_bottle",
                "007_tuna_fish_can",
                "011_banana",
                "021_bleach_cleanser"
            ]
        );
        let err = sim.perceive(&Target::Any).unwrap_err();
        assert_eq!(err.code, ErrorCode::Unavailable);
        assert!(err.message.contains("scene"), "{}", err.message);
    }
}
