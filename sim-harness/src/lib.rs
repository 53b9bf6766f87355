//! placeholder
pub mod catalog;
pub mod protocol;
pub mod render;
pub mod scene;
pub mod sensor;
pub mod synth;
