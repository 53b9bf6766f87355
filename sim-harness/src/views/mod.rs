//! What a person sees of an attempt besides the head camera: the robot, the table and the
//! objects from a third-person camera (stills and an animated PNG of the motion), and a
//! glTF recording of the motion to scrub in a 3D viewer.

mod apng;
mod framing;
mod gltf;
mod motion;
mod robot;
mod stage;

pub use apng::write_apng;
pub use framing::frame_points;
pub use gltf::{Clip, Recording};
pub use motion::{interpolate, Motion, Track};
pub use robot::{link_meshes, LinkMesh};
pub use stage::{
    image_of, table_meshes, Posed, Role, Shot, Stage, COLLIDING_COLOUR, MARK_COLOUR, MOTION_CAMERA,
    OTHER_COLOUR, ROBOT_COLOUR, TARGET_COLOUR, VIEW_CAMERA,
};
