//! One attempt's picture: the head-camera image with the true (green) and estimated (red)
//! model contours and the planned grasp (yellow approach, cyan finger pads).

use std::path::Path;

use densegrasp_core::{CameraIntrinsics, DataError};
use grasp::{Candidate, GraspPlan, PlanReport};
use image::{Rgb, RgbImage};
use nalgebra::{Isometry3, Point3};

use crate::render::{Instance, RenderMesh, Renderer};

pub const TRUE_COLOUR: [u8; 3] = [40, 220, 40];
pub const ESTIMATE_COLOUR: [u8; 3] = [230, 40, 40];
const APPROACH_COLOUR: [u8; 3] = [250, 220, 30];
const PADS_COLOUR: [u8; 3] = [30, 220, 240];

/// The planned grasp in the world: pad midpoints at pre-grasp and grasp, and both pads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GraspSketch {
    /// The pads' midpoint at pre-grasp.
    pub pre_grasp_centre: Point3<f64>,
    /// The pads' midpoint at the grasp.
    pub grasp_centre: Point3<f64>,
    /// Each pad's centre at the grasp, the hand open.
    pub pads: [Point3<f64>; 2],
}

impl GraspSketch {
    /// The sketch of `plan`'s grasp.
    pub fn of(plan: &GraspPlan) -> Self {
        let c = &plan.candidate;
        let half = c.closing.into_inner() * (0.5 * plan.opening);
        let back = plan.pre_grasp.translation.vector - plan.grasp.translation.vector;
        Self {
            pre_grasp_centre: c.centre + back,
            grasp_centre: c.centre,
            pads: [c.centre - half, c.centre + half],
        }
    }

    /// The approach and the closing axis as segments.
    pub fn segments(&self) -> Vec<[Point3<f64>; 2]> {
        vec![[self.pre_grasp_centre, self.grasp_centre], self.pads]
    }
}

/// Length of the approach stem drawn for a candidate, metres.
const CANDIDATE_STEM: f64 = 0.04;

/// What the planner weighed for a target besides the chosen grasp, each candidate as two
/// segments (its approach stem ending at the pads' midpoint, and its closing axis across the
/// object's width there), world frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Weighed {
    /// The other plans: candidates that passed every check, best first.
    pub passed: Vec<[Point3<f64>; 2]>,
    /// The candidates a check rejected.
    pub rejected: Vec<[Point3<f64>; 2]>,
}

impl Weighed {
    /// The sketches of `report`'s plans after the first, and of its rejected candidates.
    pub fn of(report: &PlanReport) -> Self {
        Self {
            passed: report
                .plans
                .iter()
                .skip(1)
                .flat_map(|p| candidate_segments(&p.candidate))
                .collect(),
            rejected: report
                .rejected
                .iter()
                .flat_map(|r| candidate_segments(&r.candidate))
                .collect(),
        }
    }
}

fn candidate_segments(c: &Candidate) -> [[Point3<f64>; 2]; 2] {
    let half = c.closing.into_inner() * (0.5 * c.extent);
    [
        [
            c.centre - c.approach.into_inner() * CANDIDATE_STEM,
            c.centre,
        ],
        [c.centre - half, c.centre + half],
    ]
}

pub struct Picture {
    image: RgbImage,
    camera: CameraIntrinsics,
    camera_from_world: Isometry3<f64>,
}

impl Picture {
    pub fn new(
        rgb: &[u8],
        camera: CameraIntrinsics,
        world_from_camera: &Isometry3<f64>,
    ) -> Result<Self, DataError> {
        let image = RgbImage::from_raw(camera.width, camera.height, rgb.to_vec())
            .ok_or_else(|| DataError::invalid("picture.rgb", "size does not match the camera"))?;
        Ok(Self {
            image,
            camera,
            camera_from_world: world_from_camera.inverse(),
        })
    }

    /// Draws the outline of `mesh` at `world_from_object`.
    pub fn contour(
        &mut self,
        renderer: &Renderer,
        mesh: &RenderMesh,
        world_from_object: &Isometry3<f64>,
        colour: [u8; 3],
    ) -> Result<(), DataError> {
        let mask = renderer.silhouette(&Instance {
            mesh,
            model_to_camera: self.camera_from_world * world_from_object,
            id: 1,
        })?;
        let (w, h) = (self.camera.width as usize, self.camera.height as usize);
        for v in 0..h {
            for u in 0..w {
                let inside = |du: isize, dv: isize| {
                    let (x, y) = (u as isize + du, v as isize + dv);
                    x >= 0
                        && y >= 0
                        && (x as usize) < w
                        && (y as usize) < h
                        && mask[y as usize * w + x as usize]
                };
                let edge = inside(0, 0)
                    && !(inside(1, 0) && inside(-1, 0) && inside(0, 1) && inside(0, -1));
                if edge {
                    self.image.put_pixel(u as u32, v as u32, Rgb(colour));
                }
            }
        }
        Ok(())
    }

    pub fn grasp(&mut self, sketch: &GraspSketch) {
        self.line(
            &sketch.pre_grasp_centre,
            &sketch.grasp_centre,
            APPROACH_COLOUR,
        );
        self.line(&sketch.pads[0], &sketch.pads[1], PADS_COLOUR);
    }

    /// A straight segment between two world points, both in front of the camera.
    fn line(&mut self, a: &Point3<f64>, b: &Point3<f64>, colour: [u8; 3]) {
        let (Some(pa), Some(pb)) = (
            self.camera.project(&(self.camera_from_world * a)),
            self.camera.project(&(self.camera_from_world * b)),
        ) else {
            return;
        };
        let steps = (pb - pa).norm().ceil().max(1.0) as usize;
        for k in 0..=steps {
            let p = pa + (pb - pa) * (k as f64 / steps as f64);
            for (du, dv) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let (u, v) = (p.x.round() as i64 + du, p.y.round() as i64 + dv);
                if u >= 0
                    && v >= 0
                    && u < i64::from(self.camera.width)
                    && v < i64::from(self.camera.height)
                {
                    self.image.put_pixel(u as u32, v as u32, Rgb(colour));
                }
            }
        }
    }

    /// Writes the PNG through a temporary file.
    pub fn save(&self, path: &Path) -> Result<(), DataError> {
        perception::raster::write_png(path, &self.image)
    }
}
