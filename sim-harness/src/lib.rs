//! placeholder
pub mod catalog;
pub mod protocol;
pub mod render;
pub mod scene;
