//! placeholder
pub mod catalog;
pub mod protocol;
pub mod render;
pub mod sensor;
pub mod scene;
pub mod synth;
