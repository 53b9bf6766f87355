//! Wire types of the node: the `densegrasp_msgs` interfaces and the standard ROS 2 messages it
//! uses, as serde structs whose field order matches the `.msg`/`.action` files (CDR encodes
//! fields in declaration order, nothing else). Keep them in step with `ros2/densegrasp_msgs/`.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use ros2_client::action::GoalInfo;
use ros2_client::builtin_interfaces::Time;
use ros2_client::message::Message;
use ros2_client::unique_identifier_msgs::UUID;
use serde::{Deserialize, Serialize};

/// `std_msgs/Header`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Header {
    pub stamp: Time,
    pub frame_id: String,
}

impl Header {
    pub fn now(frame_id: &str) -> Self {
        Header {
            stamp: Time::now(),
            frame_id: frame_id.to_owned(),
        }
    }
}

/// `geometry_msgs/Point`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// `geometry_msgs/Quaternion` (ROS order on the wire: x, y, z, w; the default is the identity,
/// as ROS 2 declares it).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct QuaternionMsg {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

/// `geometry_msgs/Pose`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    pub position: Point,
    pub orientation: QuaternionMsg,
}

impl Default for QuaternionMsg {
    fn default() -> Self {
        Pose::IDENTITY.orientation
    }
}

impl Pose {
    pub const IDENTITY: Pose = Pose {
        position: Point {
            x: 0.0,
            y: 0.0,
            z: 0.0,
        },
        orientation: QuaternionMsg {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        },
    };

    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        let t = iso.translation.vector;
        let q = iso.rotation.quaternion();
        Pose {
            position: Point {
                x: t.x,
                y: t.y,
                z: t.z,
            },
            orientation: QuaternionMsg {
                x: q.i,
                y: q.j,
                z: q.k,
                w: q.w,
            },
        }
    }

    /// The isometry; the quaternion is normalised (ROS senders rarely send exact unit ones).
    pub fn to_isometry(&self) -> Isometry3<f64> {
        let o = self.orientation;
        let p = self.position;
        Isometry3::from_parts(
            Translation3::new(p.x, p.y, p.z),
            UnitQuaternion::from_quaternion(Quaternion::new(o.w, o.x, o.y, o.z)),
        )
    }
}

/// `geometry_msgs/PoseStamped`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    pub header: Header,
    pub pose: Pose,
}
impl Message for PoseStamped {}

impl Default for PoseStamped {
    fn default() -> Self {
        PoseStamped::none()
    }
}

impl PoseStamped {
    /// An empty pose (identity, no frame) for results that have none.
    pub fn none() -> Self {
        PoseStamped {
            header: Header {
                stamp: Time::ZERO,
                frame_id: String::new(),
            },
            pose: Pose::IDENTITY,
        }
    }
}

/// `geometry_msgs/Vector3`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl From<nalgebra::Vector3<f64>> for Vector3 {
    fn from(v: nalgebra::Vector3<f64>) -> Self {
        Vector3 {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

/// `geometry_msgs/Transform`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    pub translation: Vector3,
    pub rotation: QuaternionMsg,
}

impl Transform {
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        let pose = Pose::from_isometry(iso);
        Transform {
            translation: iso.translation.vector.into(),
            rotation: pose.orientation,
        }
    }
}

/// `geometry_msgs/TransformStamped`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TransformStamped {
    pub header: Header,
    pub child_frame_id: String,
    pub transform: Transform,
}

/// `tf2_msgs/TFMessage`, what `/tf` carries.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TfMessage {
    pub transforms: Vec<TransformStamped>,
}
impl Message for TfMessage {}

/// The `float64[36]` covariance of `geometry_msgs/PoseWithCovariance` (row-major 6 × 6 over
/// x, y, z and the rotations about them). CDR writes a fixed array as its elements alone;
/// serde derives arrays only up to 32, hence the hand-written impls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Covariance(pub [f64; 36]);

impl Covariance {
    /// ROS's unknown covariance: zeros.
    pub const UNKNOWN: Self = Self([0.0; 36]);

    /// `uncertainty`'s covariance. Its error model's translation then rotation vector, both in
    /// the pose's parent frame, is `PoseWithCovariance`'s order and its fixed-axis rotations.
    pub fn of(uncertainty: &densegrasp_core::PoseUncertainty) -> Self {
        let c = &uncertainty.covariance;
        Self(std::array::from_fn(|k| c[(k / 6, k % 6)]))
    }
}

impl Default for Covariance {
    fn default() -> Self {
        Self::UNKNOWN
    }
}

impl Serialize for Covariance {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeTuple;
        let mut tuple = serializer.serialize_tuple(36)?;
        for value in &self.0 {
            tuple.serialize_element(value)?;
        }
        tuple.end()
    }
}

impl<'de> Deserialize<'de> for Covariance {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Elements;
        impl<'de> serde::de::Visitor<'de> for Elements {
            type Value = Covariance;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("36 numbers")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<Covariance, A::Error> {
                let mut values = [0.0; 36];
                for (i, value) in values.iter_mut().enumerate() {
                    *value = seq
                        .next_element()?
                        .ok_or_else(|| serde::de::Error::invalid_length(i, &self))?;
                }
                Ok(Covariance(values))
            }
        }
        deserializer.deserialize_tuple(36, Elements)
    }
}

/// `geometry_msgs/PoseWithCovariance`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    pub pose: Pose,
    pub covariance: Covariance,
}

/// `vision_msgs/ObjectHypothesis` (vision_msgs 4, ROS 2 Humble and later).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectHypothesis {
    pub class_id: String,
    pub score: f64,
}

/// `vision_msgs/ObjectHypothesisWithPose`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectHypothesisWithPose {
    pub hypothesis: ObjectHypothesis,
    pub pose: PoseWithCovariance,
}

/// `vision_msgs/BoundingBox3D`: a box of `size` centred at `center`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BoundingBox3D {
    pub center: Pose,
    pub size: Vector3,
}

/// `vision_msgs/Detection3D`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Detection3D {
    pub header: Header,
    pub results: Vec<ObjectHypothesisWithPose>,
    pub bbox: BoundingBox3D,
    pub id: String,
}

/// `vision_msgs/Detection3DArray`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Detection3DArray {
    pub header: Header,
    pub detections: Vec<Detection3D>,
}
impl Message for Detection3DArray {}

/// `std_msgs/ColorRGBA`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ColorRgba {
    pub r: f32,
    pub g: f32,
    pub b: f32,
    pub a: f32,
}

/// `sensor_msgs/CompressedImage`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CompressedImage {
    pub header: Header,
    pub format: String,
    pub data: Vec<u8>,
}

/// `visualization_msgs/UVCoordinate`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct UvCoordinate {
    pub u: f32,
    pub v: f32,
}

/// `visualization_msgs/MeshFile`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MeshFile {
    pub filename: String,
    pub data: Vec<u8>,
}

/// `visualization_msgs/Marker` (Humble and later: with the texture and mesh-file fields).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    pub header: Header,
    pub ns: String,
    pub id: i32,
    #[serde(rename = "type")]
    pub kind: i32,
    pub action: i32,
    pub pose: Pose,
    pub scale: Vector3,
    pub color: ColorRgba,
    pub lifetime: DurationMsg,
    pub frame_locked: bool,
    pub points: Vec<Point>,
    pub colors: Vec<ColorRgba>,
    pub texture_resource: String,
    pub texture: CompressedImage,
    pub uv_coordinates: Vec<UvCoordinate>,
    pub text: String,
    pub mesh_resource: String,
    pub mesh_file: MeshFile,
    pub mesh_use_embedded_materials: bool,
}

impl Marker {
    pub const ARROW: i32 = 0;
    pub const CUBE: i32 = 1;
    pub const TEXT_VIEW_FACING: i32 = 9;
    pub const ADD: i32 = 0;
    pub const DELETEALL: i32 = 3;

    /// A marker of `kind` with every optional part empty.
    pub fn new(header: Header, ns: &str, id: i32, kind: i32) -> Self {
        Marker {
            texture: CompressedImage {
                header: header.clone(),
                format: String::new(),
                data: Vec::new(),
            },
            header,
            ns: ns.to_owned(),
            id,
            kind,
            action: Marker::ADD,
            pose: Pose::IDENTITY,
            scale: Vector3::default(),
            color: ColorRgba::default(),
            lifetime: DurationMsg::default(),
            frame_locked: false,
            points: Vec::new(),
            colors: Vec::new(),
            texture_resource: String::new(),
            uv_coordinates: Vec::new(),
            text: String::new(),
            mesh_resource: String::new(),
            mesh_file: MeshFile::default(),
            mesh_use_embedded_materials: false,
        }
    }
}

/// `visualization_msgs/MarkerArray`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MarkerArray {
    pub markers: Vec<Marker>,
}
impl Message for MarkerArray {}

/// `sensor_msgs/Image`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Image {
    pub header: Header,
    pub height: u32,
    pub width: u32,
    pub encoding: String,
    pub is_bigendian: u8,
    pub step: u32,
    pub data: Vec<u8>,
}
impl Message for Image {}

/// `sensor_msgs/RegionOfInterest`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RegionOfInterest {
    pub x_offset: u32,
    pub y_offset: u32,
    pub height: u32,
    pub width: u32,
    pub do_rectify: bool,
}

/// `sensor_msgs/CameraInfo` (fixed arrays `d` is a sequence, `k`, `r`, `p` are fixed-size).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CameraInfo {
    pub header: Header,
    pub height: u32,
    pub width: u32,
    pub distortion_model: String,
    pub d: Vec<f64>,
    pub k: [f64; 9],
    pub r: [f64; 9],
    pub p: [f64; 12],
    pub binning_x: u32,
    pub binning_y: u32,
    pub roi: RegionOfInterest,
}
impl Message for CameraInfo {}

/// `builtin_interfaces/Duration`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct DurationMsg {
    pub sec: i32,
    pub nanosec: u32,
}

impl DurationMsg {
    /// From seconds ≥ 0, rounded to the nanosecond.
    pub fn from_secs_f64(seconds: f64) -> Self {
        let nanos = (seconds * 1e9).round() as i64;
        DurationMsg {
            sec: (nanos.div_euclid(1_000_000_000)) as i32,
            nanosec: nanos.rem_euclid(1_000_000_000) as u32,
        }
    }
}

/// `trajectory_msgs/JointTrajectoryPoint`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointTrajectoryPoint {
    pub positions: Vec<f64>,
    pub velocities: Vec<f64>,
    pub accelerations: Vec<f64>,
    pub effort: Vec<f64>,
    pub time_from_start: DurationMsg,
}

/// `trajectory_msgs/JointTrajectory`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointTrajectory {
    pub header: Header,
    pub joint_names: Vec<String>,
    pub points: Vec<JointTrajectoryPoint>,
}
impl Message for JointTrajectory {}

/// `densegrasp_msgs/action/Pick` goal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PickGoal {
    /// A catalog name, or `"any"`.
    pub object_name: String,
    /// 0: the server's default.
    pub max_attempts: u32,
    /// Perceive and plan, do not move.
    pub plan_only: bool,
    /// Seconds; 0: the server's default.
    pub time_limit: f64,
}
impl Message for PickGoal {}

/// `densegrasp_msgs/action/Pick` feedback.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PickFeedback {
    /// One of [`super::codes::Stage`] as u8.
    pub stage: u8,
    /// 1-based.
    pub attempt: u32,
    /// Best grasp candidate score so far in this goal (0 before any plan).
    pub best_score: f64,
    /// Seconds since the goal started executing.
    pub elapsed: f64,
}
impl Message for PickFeedback {}

/// `densegrasp_msgs/msg/PickAttempt`: one attempt and why it failed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PickAttempt {
    pub number: u32,
    pub success: bool,
    /// One of [`super::codes::ErrorCode`] as u8 (NONE on success).
    pub failure_code: u8,
    pub failure_reason: String,
    pub grasp_score: f64,
}

/// `densegrasp_msgs/msg/StageTimings`, seconds summed over all attempts.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StageTimings {
    pub perceive: f64,
    pub plan: f64,
    pub execute: f64,
    pub verify: f64,
    pub total: f64,
}

/// `densegrasp_msgs/action/Pick` result; the default is the empty one a ROS 2 server sends for
/// an unknown goal.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PickResult {
    pub success: bool,
    /// One of [`super::codes::ErrorCode`] as u8.
    pub error_code: u8,
    pub message: String,
    /// The name of the object picked (resolves "any").
    pub object_name: String,
    pub object_pose: PoseStamped,
    /// `object_pose`'s error covariance (zeros without a pose).
    pub object_pose_covariance: Covariance,
    pub grasp_pose: PoseStamped,
    pub attempts: Vec<PickAttempt>,
    pub timings: StageTimings,
}
impl Message for PickResult {}

/// `action_msgs/srv/CancelGoal` request (ros2-client's keeps its field private).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CancelGoalRequest {
    pub goal_info: GoalInfo,
}
impl Message for CancelGoalRequest {}

/// `densegrasp_msgs/msg/GoalRejection`: why a goal was rejected (the action protocol's goal
/// response carries only a boolean), published on `<action>/rejections`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GoalRejection {
    pub goal_id: UUID,
    pub error_code: u8,
    pub reason: String,
}
impl Message for GoalRejection {}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn pose_round_trips_through_the_message() {
        let iso = Isometry3::new(Vector3::new(0.1, -0.2, 0.7), Vector3::new(0.3, -1.1, 0.4));
        let back = Pose::from_isometry(&iso).to_isometry();
        assert!((back.translation.vector - iso.translation.vector).norm() < 1e-12);
        assert!(back.rotation.angle_to(&iso.rotation) < 1e-12);
    }

    #[test]
    fn message_quaternion_is_x_y_z_w() {
        // 90° about z: (w, x, y, z) = (cos 45°, 0, 0, sin 45°).
        let iso = Isometry3::rotation(Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2));
        let q = Pose::from_isometry(&iso).orientation;
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((q.z - h).abs() < 1e-12 && (q.w - h).abs() < 1e-12);
        assert!(q.x.abs() < 1e-12 && q.y.abs() < 1e-12);
    }
}
