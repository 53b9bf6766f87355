//! What a ROS user looks at, all in the camera frame (`frames.camera`): every perception run as
//! `vision_msgs/Detection3DArray` on `~/detections`, the objects' boxes with their names and
//! the chosen grasp as `visualization_msgs/MarkerArray` on `~/markers`, and a TF frame per
//! object (`<node>/<object>`) and for the grasp (`<node>/grasp`) on `/tf`. Where no robot
//! publishes the camera's frame (sim mode), `world` → camera goes on `/tf_static`.

use std::time::SystemTime;

use nalgebra::{Isometry3, Translation3};
use robot_model::Gripper;
use ros2_client::builtin_interfaces::Time;
use ros2_client::qos::{Durability, History};
use ros2_client::{Node, Publisher, QosProfile};
use tracing::warn;

use super::config::ServerConfig;
use super::error::ServeError;
use super::msgs::{
    BoundingBox3D, ColorRgba, Covariance, Detection3D, Detection3DArray, Header, Marker,
    MarkerArray, ObjectHypothesis, ObjectHypothesisWithPose, Point, Pose, PoseWithCovariance,
    TfMessage, Transform, TransformStamped, Vector3,
};
use super::pipeline::{Detection, Detections, GraspPlan};
use super::topics::{output_qos, topic};

/// `~/detections`.
pub const DETECTIONS: &str = "detections";

/// How far back from the grasp the approach arrow starts, metres.
const ARROW_LENGTH: f64 = 0.12;
const BOX_COLOUR: ColorRgba = ColorRgba {
    r: 0.1,
    g: 0.8,
    b: 0.3,
    a: 0.5,
};
const GRASP_COLOUR: ColorRgba = ColorRgba {
    r: 1.0,
    g: 0.5,
    b: 0.0,
    a: 1.0,
};
const LABEL_COLOUR: ColorRgba = ColorRgba {
    r: 1.0,
    g: 1.0,
    b: 1.0,
    a: 1.0,
};
/// Height of the name labels, metres.
const LABEL_HEIGHT: f64 = 0.025;

/// The world frame of sim mode: the robot's base at the origin, z up (the URDF's root).
pub const WORLD_FRAME: &str = "world";

pub struct Visuals {
    /// Kept for late joiners: `/tf_static` is transient local.
    _camera_in_world: Option<Publisher<TfMessage>>,
    detections: Publisher<Detection3DArray>,
    markers: Publisher<MarkerArray>,
    tf: Publisher<TfMessage>,
    camera_frame: String,
    /// The node's name: child frames are `<prefix>/<object>` and `<prefix>/grasp`.
    prefix: String,
}

/// A topic in the node's private namespace (`~/name`), fully qualified.
pub fn private_topic(config: &ServerConfig, name: &str) -> String {
    let namespace = config.node.namespace.trim_end_matches('/');
    format!("{namespace}/{}/{name}", config.node.name)
}

/// `/tf` as tf2's broadcasters offer it: reliable, volatile, 100 deep.
fn tf_qos() -> QosProfile {
    QosProfile::publisher_default().history(History::KeepLast { depth: 100 })
}

/// `/tf_static` as tf2's static broadcasters offer it: reliable, transient local, 1 deep.
fn tf_static_qos() -> QosProfile {
    QosProfile::publisher_default()
        .durability(Durability::TransientLocal)
        .history(History::KeepLast { depth: 1 })
}

fn stamp(at: SystemTime) -> Time {
    let nanos = at
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| i64::try_from(d.as_nanos()).unwrap_or(i64::MAX));
    Time::from_nanos(nanos)
}

impl Visuals {
    /// The publishers on `node`; `world_from_camera`, when given, goes out once on
    /// `/tf_static`.
    pub fn new(
        node: &mut Node,
        config: &ServerConfig,
        world_from_camera: Option<Isometry3<f64>>,
    ) -> Result<Self, ServeError> {
        let create = |what: &str, e: &dyn std::fmt::Debug| ServeError::Create {
            what: what.to_owned(),
            message: format!("{e:?}"),
        };
        let detections_name = private_topic(config, DETECTIONS);
        let markers_name = private_topic(config, "markers");
        let t = topic(
            node,
            &detections_name,
            "vision_msgs",
            "Detection3DArray",
            &output_qos(),
        )?;
        let detections = node
            .create_publisher(&t, None)
            .map_err(|e| create(&detections_name, &e))?;
        let t = topic(
            node,
            &markers_name,
            "visualization_msgs",
            "MarkerArray",
            &output_qos(),
        )?;
        let markers = node
            .create_publisher(&t, None)
            .map_err(|e| create(&markers_name, &e))?;
        let t = topic(node, "/tf", "tf2_msgs", "TFMessage", &tf_qos())?;
        let tf = node
            .create_publisher(&t, None)
            .map_err(|e| create("/tf", &e))?;
        let camera_in_world = world_from_camera
            .map(|pose| {
                let t = topic(
                    node,
                    "/tf_static",
                    "tf2_msgs",
                    "TFMessage",
                    &tf_static_qos(),
                )?;
                let publisher = node
                    .create_publisher(&t, None)
                    .map_err(|e| create("/tf_static", &e))?;
                let message = TfMessage {
                    transforms: vec![TransformStamped {
                        header: Header::now(WORLD_FRAME),
                        child_frame_id: config.frames.camera.clone(),
                        transform: Transform::from_isometry(&pose),
                    }],
                };
                publisher
                    .publish(message)
                    .map_err(|e| create("/tf_static", &e))?;
                Ok(publisher)
            })
            .transpose()?;
        Ok(Visuals {
            _camera_in_world: camera_in_world,
            detections,
            markers,
            tf,
            camera_frame: config.frames.camera.clone(),
            prefix: config.node.name.clone(),
        })
    }

    fn header(&self, at: Time) -> Header {
        Header {
            stamp: at,
            frame_id: self.camera_frame.clone(),
        }
    }

    /// One perception run: its detections, a box and a label per object (replacing the
    /// previous run's markers, grasp included) and a TF frame per object.
    pub fn detected(&self, seen: &Detections) {
        let header = self.header(stamp(seen.stamp));
        let array = Detection3DArray {
            header: header.clone(),
            detections: seen
                .objects
                .iter()
                .map(|d| detection_message(&header, d))
                .collect(),
        };
        let mut clear = Marker::new(header.clone(), "", 0, Marker::CUBE);
        clear.action = Marker::DELETEALL;
        let mut markers = vec![clear];
        for (i, d) in (0..).zip(&seen.objects) {
            markers.extend(object_markers(&header, i, d));
        }
        let transforms = seen
            .objects
            .iter()
            .map(|d| self.frame(&header, &d.object_name, &d.pose))
            .collect();
        self.publish(array, MarkerArray { markers }, TfMessage { transforms });
    }

    /// The chosen grasp: an arrow along the approach ending at the grasp, and its TF frame.
    pub fn planned(&self, plan: &GraspPlan, at: SystemTime) {
        let header = self.header(stamp(at));
        let end = plan.grasp_pose.translation.vector;
        let start = end - plan.grasp_pose.rotation * Gripper::approach_axis() * ARROW_LENGTH;
        let point = |v: nalgebra::Vector3<f64>| Point {
            x: v.x,
            y: v.y,
            z: v.z,
        };
        let mut arrow = Marker::new(header.clone(), "grasp", 0, Marker::ARROW);
        arrow.points = vec![point(start), point(end)];
        arrow.scale = Vector3 {
            x: 0.01,
            y: 0.02,
            z: 0.03,
        };
        arrow.color = GRASP_COLOUR;
        let grasp = self.frame(&header, "grasp", &plan.grasp_pose);
        if let Err(e) = self.markers.publish(MarkerArray {
            markers: vec![arrow],
        }) {
            warn!("publishing the grasp marker: {e:?}");
        }
        if let Err(e) = self.tf.publish(TfMessage {
            transforms: vec![grasp],
        }) {
            warn!("publishing the grasp frame: {e:?}");
        }
    }

    fn frame(&self, header: &Header, child: &str, pose: &Isometry3<f64>) -> TransformStamped {
        TransformStamped {
            header: header.clone(),
            child_frame_id: format!("{}/{child}", self.prefix),
            transform: Transform::from_isometry(pose),
        }
    }

    fn publish(&self, detections: Detection3DArray, markers: MarkerArray, tf: TfMessage) {
        if let Err(e) = self.detections.publish(detections) {
            warn!("publishing detections: {e:?}");
        }
        if let Err(e) = self.markers.publish(markers) {
            warn!("publishing markers: {e:?}");
        }
        if let Err(e) = self.tf.publish(tf) {
            warn!("publishing object frames: {e:?}");
        }
    }
}

/// The model's box in the camera frame: its centre carried by the pose.
fn box_pose(d: &Detection) -> Isometry3<f64> {
    d.pose * Translation3::from(d.bounds.center().coords)
}

fn detection_message(header: &Header, d: &Detection) -> Detection3D {
    Detection3D {
        header: header.clone(),
        results: vec![ObjectHypothesisWithPose {
            hypothesis: ObjectHypothesis {
                class_id: d.object_name.clone(),
                score: d.score,
            },
            pose: PoseWithCovariance {
                pose: Pose::from_isometry(&d.pose),
                covariance: Covariance::of(&d.uncertainty),
            },
        }],
        bbox: BoundingBox3D {
            center: Pose::from_isometry(&box_pose(d)),
            size: d.bounds.size().into(),
        },
        id: d.object_name.clone(),
    }
}

fn object_markers(header: &Header, id: i32, d: &Detection) -> [Marker; 2] {
    let pose = Pose::from_isometry(&box_pose(d));
    let mut cube = Marker::new(header.clone(), "objects", id, Marker::CUBE);
    cube.pose = pose;
    cube.scale = d.bounds.size().into();
    cube.color = BOX_COLOUR;
    let mut label = Marker::new(header.clone(), "labels", id, Marker::TEXT_VIEW_FACING);
    label.pose = pose;
    label.scale.z = LABEL_HEIGHT;
    label.color = LABEL_COLOUR;
    label.text = format!("{} {:.2}", d.object_name, d.score);
    [cube, label]
}

#[cfg(test)]
mod tests {
    use super::*;
    use densegrasp_core::config::{load_yaml, parse_yaml};

    fn topics(value: &serde_json::Value, out: &mut Vec<String>) {
        match value {
            serde_json::Value::Object(map) => {
                if let Some(serde_json::Value::String(name)) =
                    map.get("Topic").and_then(|t| t.get("Value"))
                {
                    out.push(name.clone());
                }
                map.values().for_each(|v| topics(v, out));
            }
            serde_json::Value::Array(items) => items.iter().for_each(|v| topics(v, out)),
            _ => {}
        }
    }

    #[test]
    fn the_rviz_config_shows_what_the_shipped_node_publishes() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let config = load_yaml::<ServerConfig>(&root.join("configs/server.yaml")).unwrap();
        let text = std::fs::read_to_string(root.join("ros2/densegrasp.rviz")).unwrap();
        let rviz: serde_json::Value = parse_yaml(&text).unwrap();
        let mut shown = Vec::new();
        topics(&rviz, &mut shown);
        for name in [DETECTIONS, "markers"] {
            let topic = private_topic(&config, name);
            assert!(shown.contains(&topic), "{topic} not in {shown:?}");
        }
        let fixed = &rviz["Visualization Manager"]["Global Options"]["Fixed Frame"];
        assert_eq!(fixed, WORLD_FRAME);
    }

    #[test]
    fn private_topics_sit_under_the_node() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut config = load_yaml::<ServerConfig>(&root.join("configs/server.yaml")).unwrap();
        assert_eq!(private_topic(&config, DETECTIONS), "/densegrasp/detections");
        config.node.namespace = "/robot1/".into();
        assert_eq!(
            private_topic(&config, "markers"),
            "/robot1/densegrasp/markers"
        );
    }
}
