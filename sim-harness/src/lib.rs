//! The simulated table of the paper's experiment: an object catalog (the five YCB grasp
//! objects, user meshes, distractors), random table scenes with the HSR's head camera, a
//! software RGB-D renderer and the Xtion's sensor model, BOP dataset synthesis for training,
//! and the 60-grasp protocol that perceives, plans, executes and judges each attempt.

#![warn(missing_docs)]

pub mod catalog;
pub mod physics;
pub mod protocol;
pub mod randomize;
pub mod render;
pub mod scene;
pub mod sensor;
pub mod synth;
pub mod views;
