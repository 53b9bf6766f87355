//! What a run shows of its attempts besides the head camera: third-person stills of each
//! attempt's story (at pre-grasp, closed, after the lift) and, when asked, an animated PNG
//! of its motion, written beside the report.

use std::path::{Path, PathBuf};

use densegrasp_core::{CameraIntrinsics, DataError, Table};
use image::RgbImage;
use nalgebra::{Isometry3, Point3};
use perception::raster::write_png;
use robot_model::{RobotModel, RobotModelError, HAND_LINK};

use super::error::ProtocolError;
use super::report::View;
use super::story::Story;
use crate::catalog::Catalog;
use crate::views::{
    image_of, table_meshes, write_apng, Clip, Recording, Shot, Stage, MOTION_CAMERA, VIEW_CAMERA,
};

/// Frames per second of the animations.
pub const ANIMATION_FPS: u32 = 12;
/// Samples per second of the 3D recording.
pub const RECORDING_RATE: u32 = 24;

/// One attempt as the runner hands it to a [`Showcase`].
pub struct Shown<'a> {
    /// The file stem its pictures get: configuration, step and object.
    pub name: &'a str,
    /// Whether the attempt failed.
    pub failed: bool,
    /// Its motion and marks.
    pub story: &'a Story,
}

/// What a run shows of each attempt; the pictures it wrote go into the attempt's record.
pub trait Showcase {
    /// Shows one attempt; returns the pictures written (relative to the run's folder).
    fn show(&mut self, attempt: &Shown) -> Result<Vec<View>, ProtocolError>;

    /// Whether [`Self::show`] uses an attempt that `failed` (or not): the story is told only
    /// for those.
    fn wants(&self, failed: bool) -> bool;
}

/// Shows nothing.
impl Showcase for () {
    fn show(&mut self, _: &Shown) -> Result<Vec<View>, ProtocolError> {
        Ok(Vec::new())
    }

    fn wants(&self, _: bool) -> bool {
        false
    }
}

/// Which attempts get third-person pictures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// Only the failed ones (the protocol's report).
    Failures,
    /// Every attempt (the demo).
    All,
}

/// What a [`ThirdPerson`] shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Showing {
    /// Which attempts get stills.
    pub which: Which,
    /// An animated PNG of each of those too.
    pub animate: bool,
    /// Every attempt kept for the 3D recording ([`ThirdPerson::recording`]).
    pub record: bool,
}

/// Third-person stills (and animations) into `OUT/images`, and the 3D recording, of
/// attempts on `'c`'s catalog.
pub struct ThirdPerson<'c> {
    stage: Stage,
    robot: RobotModel,
    dir: PathBuf,
    showing: Showing,
    catalog: &'c Catalog,
    clips: Vec<Clip>,
}

impl<'c> ThirdPerson<'c> {
    /// Pictures of attempts on `table` with `catalog`'s objects into `out/images` (made
    /// when missing), as `showing` says; animations at [`ANIMATION_FPS`].
    pub fn new(
        out: &Path,
        catalog: &'c Catalog,
        table: Table,
        showing: Showing,
    ) -> Result<Self, ProtocolError> {
        let robot = RobotModel::hsrb();
        let dir = out.join("images");
        std::fs::create_dir_all(&dir).map_err(|e| DataError::io(&dir, e))?;
        Ok(Self {
            stage: Stage::new(&robot, &catalog.objects, table)?,
            robot,
            dir,
            showing,
            catalog,
            clips: Vec::new(),
        })
    }

    /// The `.glb` of every attempt shown so far, one after another.
    pub fn recording(&self) -> Vec<u8> {
        Recording {
            links: &self.stage.links(),
            objects: &self
                .catalog
                .objects
                .iter()
                .map(|m| (m.id, (m.name.as_str(), &m.mesh)))
                .collect(),
            table: &table_meshes(self.stage.table()),
            clips: &self.clips,
        }
        .to_glb()
    }

    /// The story sampled for the recording.
    fn clip(&self, story: &Story) -> Result<Clip, ProtocolError> {
        let hand = self
            .robot
            .description()
            .link_index(HAND_LINK)
            .ok_or_else(|| RobotModelError::UnknownLink(HAND_LINK.into()))?;
        let mut clip = Clip {
            cloud: story.cloud.clone(),
            grasp: story.grasp.map(|g| g.segments()).unwrap_or_default(),
            passed: story.weighed.passed.clone(),
            rejected: story.weighed.rejected.clone(),
            ..Clip::default()
        };
        for t in story.motion.frame_times(RECORDING_RATE) {
            let q = story.motion.joints_at(t);
            let poses = self.robot.link_poses(&self.robot.joint_values(&q)?);
            clip.path.push(Point3::from(poses[hand].translation.vector));
            clip.times.push(t);
            clip.link_poses.push(poses);
            clip.objects.push(
                story
                    .motion
                    .objects_at(t)
                    .iter()
                    .map(|o| (o.obj_id, o.pose, o.role))
                    .collect(),
            );
        }
        Ok(clip)
    }

    /// The story's picture at time `t` taken by `camera` at `pose`.
    pub fn picture(
        &self,
        story: &Story,
        t: f64,
        camera: CameraIntrinsics,
        pose: &Isometry3<f64>,
    ) -> Result<RgbImage, ProtocolError> {
        let q = story.motion.joints_at(t);
        let link_poses = self.robot.link_poses(&self.robot.joint_values(&q)?);
        let objects = story.motion.objects_at(t);
        let ended = story.stills.last().is_some_and(|s| t >= s.time - 1e-9);
        let colliding = if t >= story.colliding_from {
            story.colliding.as_slice()
        } else {
            &[]
        };
        let shot = Shot {
            link_poses: &link_poses,
            objects: &objects,
            colliding,
            marks: if ended { &story.marks } else { &[] },
        };
        Ok(image_of(self.stage.render(&shot, camera, pose)?)?)
    }

    /// The camera that frames the table and the robot over the whole story.
    pub fn camera(&self, story: &Story) -> Result<Isometry3<f64>, ProtocolError> {
        let poses = story
            .motion
            .robot
            .iter()
            .map(|(_, q)| Ok(self.robot.link_poses(&self.robot.joint_values(q)?)))
            .collect::<Result<Vec<_>, ProtocolError>>()?;
        let refs: Vec<&[Isometry3<f64>]> = poses.iter().map(Vec::as_slice).collect();
        Ok(self.stage.frame(&refs))
    }

    fn save(&self, image: &RgbImage, file: &str) -> Result<String, ProtocolError> {
        write_png(&self.dir.join(file), image)?;
        Ok(format!("images/{file}"))
    }
}

impl Showcase for ThirdPerson<'_> {
    fn wants(&self, failed: bool) -> bool {
        self.showing.record || self.showing.which == Which::All || failed
    }

    fn show(&mut self, attempt: &Shown) -> Result<Vec<View>, ProtocolError> {
        let story = attempt.story;
        if self.showing.record {
            let clip = self.clip(story)?;
            self.clips.push(clip);
        }
        if self.showing.which == Which::Failures && !attempt.failed {
            return Ok(Vec::new());
        }
        let camera = self.camera(story)?;
        let mut views = Vec::new();
        for (k, still) in story.stills.iter().enumerate() {
            let image = self.picture(story, still.time, VIEW_CAMERA, &camera)?;
            views.push(View {
                image: self.save(&image, &format!("{}_view{k}.png", attempt.name))?,
                caption: still.caption.clone(),
            });
        }
        if self.showing.animate {
            let frames = story
                .motion
                .frame_times(ANIMATION_FPS)
                .into_iter()
                .map(|t| self.picture(story, t, MOTION_CAMERA, &camera))
                .collect::<Result<Vec<_>, _>>()?;
            let file = format!("{}_motion.png", attempt.name);
            write_apng(&self.dir.join(&file), &frames, ANIMATION_FPS)?;
            views.push(View {
                image: format!("images/{file}"),
                caption: format!(
                    "The motion: {:.1} s at {ANIMATION_FPS} frames per second ({} frames).",
                    story.motion.duration(),
                    frames.len()
                ),
            });
        }
        Ok(views)
    }
}
