//! Scene parameters (YAML), with the ranges random choices are drawn from.

use serde::{Deserialize, Serialize};

use densegrasp_core::config::{at_least_one, non_negative, positive, Validate};
use densegrasp_core::FieldError;

/// A closed interval `[min, max]` of a random quantity.
pub type Interval = [f64; 2];

/// Everything that decides how scenes look.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneConfig {
    /// The table's size, height, position and colour.
    pub table: TableConfig,
    /// The ranges the head camera's pose is drawn from.
    pub camera: CameraConfig,
    /// How many annotated catalog objects per scene (distinct objects, drawn at random).
    pub objects_per_scene: [usize; 2],
    /// How many unannotated distractors per scene (repeats allowed).
    pub distractors_per_scene: [usize; 2],
    /// The ranges the light is drawn from.
    pub lighting: LightingConfig,
    /// How objects are placed on the table.
    pub placement: PlacementConfig,
    /// Floor and a wall behind the table, randomly coloured (background clutter).
    pub background: bool,
}

/// The table in front of the robot. World frame: z up, the robot at the origin facing +x, the
/// table centred on the x axis, its top at z = `height`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableConfig {
    /// Extent along x (depth, away from the robot) and y (width), metres.
    pub size: [f64; 2],
    /// Height of the table top above the floor (world z = 0), metres.
    pub height: f64,
    /// Distance from the robot to the table's centre, metres.
    pub centre_x: f64,
    /// Top colours are drawn between these two RGB colours.
    pub colour: [[u8; 3]; 2],
}

/// Where the head camera looks from. The camera looks at a point of the table top near its
/// centre from `distance` metres, with its optical axis `tilt_deg` below horizontal, from
/// `azimuth_deg` around the robot's forward direction; `pan_offset_deg` then turns the head
/// about the vertical, away from that point (0: looking straight at it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraConfig {
    /// Camera distance to the look-at point, metres; min > 0.
    pub distance: Interval,
    /// Tilt of the optical axis below horizontal, degrees; strictly between 0 and 90.
    pub tilt_deg: Interval,
    /// Direction the camera looks from, degrees about world z (0: from the robot's side, −x).
    pub azimuth_deg: Interval,
    /// Head turn away from the look-at point, degrees; the table centre must stay in the image
    /// at both ends.
    pub pan_offset_deg: Interval,
    /// Half width of the square around the table centre the look-at point is drawn from.
    pub target_jitter: f64,
}

/// A directional light from `elevation_deg` above the horizon, any azimuth.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightingConfig {
    /// Light elevation above the horizon, degrees.
    pub elevation_deg: Interval,
    /// Ambient weight, white (see [`Lighting`](crate::render::Lighting)); min ≥ 0.
    pub ambient: Interval,
    /// Diffuse weight of the white light (see [`Lighting`](crate::render::Lighting)); min ≥ 0.
    pub diffuse: Interval,
}

/// How objects are put on the table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlacementConfig {
    /// Which stable face an object rests on: weighted by face area, or uniformly.
    pub face_choice: FaceChoice,
    /// Free border along the table's edges, metres.
    pub edge_margin: f64,
    /// Random positions tried per object before the scene is given up as too crowded.
    pub max_attempts: usize,
}

/// Which of an object's stable faces it rests on (YAML `area` or `uniform`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaceChoice {
    /// A face with probability proportional to its area (large faces more often).
    Area,
    /// Every stable face equally likely.
    Uniform,
}

impl Default for SceneConfig {
    /// A 1.2 × 0.8 m table at 0.72 m, seen from 0.6–1.2 m like the paper's HSR setup.
    fn default() -> Self {
        Self {
            table: TableConfig {
                size: [0.8, 1.2],
                height: 0.72,
                centre_x: 0.9,
                colour: [[120, 90, 60], [215, 200, 180]],
            },
            camera: CameraConfig {
                distance: [0.6, 1.2],
                tilt_deg: [35.0, 60.0],
                azimuth_deg: [-25.0, 25.0],
                pan_offset_deg: [-5.0, 5.0],
                target_jitter: 0.08,
            },
            objects_per_scene: [5, 5],
            distractors_per_scene: [0, 3],
            lighting: LightingConfig {
                elevation_deg: [35.0, 85.0],
                ambient: [0.25, 0.45],
                diffuse: [0.5, 0.8],
            },
            placement: PlacementConfig {
                face_choice: FaceChoice::Area,
                edge_margin: 0.05,
                max_attempts: 200,
            },
            background: true,
        }
    }
}

impl Validate for SceneConfig {
    /// Checks every field; errors name it (`camera.tilt_deg`, …).
    fn validate(&self) -> Result<(), FieldError> {
        let t = &self.table;
        for (field, v) in [
            ("table.size[0]", t.size[0]),
            ("table.size[1]", t.size[1]),
            ("table.height", t.height),
            ("table.centre_x", t.centre_x),
        ] {
            positive(field, v)?;
        }
        let c = &self.camera;
        interval("camera.distance", c.distance)?;
        positive("camera.distance", c.distance[0])?;
        interval("camera.tilt_deg", c.tilt_deg)?;
        if c.tilt_deg[0] <= 0.0 || c.tilt_deg[1] >= 90.0 {
            return Err(FieldError::new(
                "camera.tilt_deg",
                format!(
                    "{:?}: the camera must look down at the table (0° < tilt < 90°); at or below \
                     the horizon it is not above the table top and cannot see it",
                    c.tilt_deg
                ),
            ));
        }
        interval("camera.azimuth_deg", c.azimuth_deg)?;
        interval("camera.pan_offset_deg", c.pan_offset_deg)?;
        non_negative("camera.target_jitter", c.target_jitter)?;
        for (field, [lo, hi]) in [
            ("objects_per_scene", self.objects_per_scene),
            ("distractors_per_scene", self.distractors_per_scene),
        ] {
            if lo > hi {
                return Err(FieldError::new(field, format!("min {lo} > max {hi}")));
            }
        }
        let l = &self.lighting;
        interval("lighting.elevation_deg", l.elevation_deg)?;
        interval("lighting.ambient", l.ambient)?;
        interval("lighting.diffuse", l.diffuse)?;
        non_negative("lighting.ambient", l.ambient[0])?;
        non_negative("lighting.diffuse", l.diffuse[0])?;
        non_negative("placement.edge_margin", self.placement.edge_margin)?;
        at_least_one("placement.max_attempts", self.placement.max_attempts)
    }
}

/// Checks that `[lo, hi]` is a finite interval (lo ≤ hi); the error names `field`.
pub(crate) fn interval(field: &str, [lo, hi]: Interval) -> Result<(), FieldError> {
    if lo.is_finite() && hi.is_finite() && lo <= hi {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!("[{lo}, {hi}] is not an interval"),
        ))
    }
}
