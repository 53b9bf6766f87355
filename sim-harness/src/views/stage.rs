//! The third-person scene of an attempt: the floor, the table, the objects in the colours of
//! their roles and the robot's links at their poses, rendered by the project's renderer from
//! a camera that frames the table and the robot.

use std::collections::BTreeMap;

use densegrasp_core::{CameraIntrinsics, DataError, Mesh, ObjectModel, Table};
use image::RgbImage;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use robot_model::RobotModel;

use super::framing::frame_points;
use super::robot::{link_meshes, LinkMesh};
use crate::render::{Instance, Lighting, Paint, RenderMesh, RenderOutput, Renderer};

/// The robot's links.
pub const ROBOT_COLOUR: [u8; 3] = [60, 105, 235];
/// A link that touched something where the attempt failed.
pub const COLLIDING_COLOUR: [u8; 3] = [235, 25, 25];
/// The object the attempt is for.
pub const TARGET_COLOUR: [u8; 3] = [250, 150, 20];
/// Every other object on the table.
pub const OTHER_COLOUR: [u8; 3] = [110, 185, 110];
/// Marks drawn into the scene: a dropped object's path, a slip.
pub const MARK_COLOUR: [u8; 3] = [205, 40, 205];
/// The table (its top and legs).
pub(super) const TABLE_COLOUR: [u8; 3] = [205, 180, 145];
const FLOOR_COLOUR: [u8; 3] = [120, 120, 126];
const BACKGROUND: [u8; 3] = [236, 239, 244];

/// The third-person camera of the stills: 480 × 360 pixels, about 55° across.
pub const VIEW_CAMERA: CameraIntrinsics = CameraIntrinsics {
    width: 480,
    height: 360,
    fx: 460.0,
    fy: 460.0,
    cx: 239.5,
    cy: 179.5,
};

/// The same view at 320 × 240 for the animations (two thirds of the stills' side: the
/// frames of a clearing stay within a few megabytes): `VIEW_CAMERA.scaled(2.0 / 3.0)` but for
/// the last bit of the focal lengths, spelled out to stay a constant.
pub const MOTION_CAMERA: CameraIntrinsics = CameraIntrinsics {
    width: 320,
    height: 240,
    fx: 460.0 * 2.0 / 3.0,
    fy: 460.0 * 2.0 / 3.0,
    cx: 159.5,
    cy: 119.5,
};

/// Where the camera looks from: front left of the robot (its arm's side), above the table.
const VIEW_FROM: [f64; 3] = [0.7, 1.0, 0.75];
/// Thickness of a drawn mark, metres.
const MARK_WIDTH: f64 = 0.008;
/// Side of the square floor drawn around the robot, metres.
const FLOOR_SIDE: f64 = 8.0;
/// The renderer's near plane, metres.
const NEAR: f64 = 0.05;

/// Which colour an object is drawn in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// The object of the attempt.
    Target,
    /// Anything else on the table.
    Other,
}

/// An object at a pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Posed {
    /// Its catalog id.
    pub obj_id: u32,
    /// model → world.
    pub pose: Isometry3<f64>,
    /// The colour it gets.
    pub role: Role,
}

/// One picture's content.
#[derive(Clone, Copy, Debug)]
pub struct Shot<'a> {
    /// World pose of every link of the robot (`RobotModel::link_poses` order).
    pub link_poses: &'a [Isometry3<f64>],
    /// The objects on the table (or in the hand).
    pub objects: &'a [Posed],
    /// Links drawn in the colliding colour, by name.
    pub colliding: &'a [String],
    /// Polylines drawn as thin marks (world points).
    pub marks: &'a [Vec<Point3<f64>>],
}

/// The meshes of the scene, prepared once.
pub struct Stage {
    links: Vec<(LinkMesh, RenderMesh, RenderMesh)>,
    objects: BTreeMap<u32, (RenderMesh, RenderMesh)>,
    fixtures: Vec<RenderMesh>,
    table: Table,
}

impl Stage {
    /// The robot's links, the catalog's objects and the table, ready to render.
    pub fn new(
        robot: &RobotModel,
        models: &[ObjectModel],
        table: Table,
    ) -> Result<Self, DataError> {
        let links = link_meshes(robot, ROBOT_COLOUR)?
            .into_iter()
            .map(|l| {
                let normal = RenderMesh::new(&l.mesh, &l.name)?;
                let red = recoloured(&normal, COLLIDING_COLOUR);
                Ok((l, normal, red))
            })
            .collect::<Result<Vec<_>, DataError>>()?;
        let mut objects = BTreeMap::new();
        for m in models {
            let mesh = RenderMesh::new(&m.mesh, &m.name)?;
            objects.insert(
                m.id,
                (
                    recoloured(&mesh, TARGET_COLOUR),
                    recoloured(&mesh, OTHER_COLOUR),
                ),
            );
        }
        let fixtures = table_meshes(&table)
            .iter()
            .chain(std::iter::once(&floor_mesh()))
            .map(|m| RenderMesh::new(m, "stage.fixtures"))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            links,
            objects,
            fixtures,
            table,
        })
    }

    /// A camera pose that frames the table and the robot's links at every one of
    /// `link_poses` (one or more robot poses) in either camera, seen from the front left.
    pub fn frame(&self, link_poses: &[&[Isometry3<f64>]]) -> Isometry3<f64> {
        let (cuboid, pose) = self.table.cuboid();
        let h = cuboid.half_extents;
        // The top's corners and the floor below them.
        let mut points = Vec::new();
        for (sx, sy) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
            let corner = pose * Point3::new(sx * h.x, sy * h.y, h.z);
            points.extend([corner, Point3::new(corner.x, corner.y, 0.0)]);
        }
        for poses in link_poses {
            for (l, _, _) in &self.links {
                points.extend(l.mesh.positions.iter().map(|p| poses[l.link] * p));
            }
        }
        frame_points(&VIEW_CAMERA, &Vector3::from(VIEW_FROM), &points)
    }

    /// The table on the stage.
    pub fn table(&self) -> &Table {
        &self.table
    }

    /// The robot's link meshes.
    pub fn links(&self) -> Vec<LinkMesh> {
        self.links.iter().map(|(l, _, _)| l.clone()).collect()
    }

    /// The instance id a link's pixels carry in [`Stage::render`]'s output.
    pub fn link_instance(&self, name: &str) -> Option<u16> {
        self.links
            .iter()
            .position(|(l, _, _)| l.name == name)
            .map(|i| i as u16 + 1)
    }

    /// Renders `shot` with `camera` ([`VIEW_CAMERA`] or [`MOTION_CAMERA`]) at
    /// `world_from_camera`.
    pub fn render(
        &self,
        shot: &Shot,
        camera: CameraIntrinsics,
        world_from_camera: &Isometry3<f64>,
    ) -> Result<RenderOutput, DataError> {
        let camera_from_world = world_from_camera.inverse();
        let marks: Vec<RenderMesh> = shot
            .marks
            .iter()
            .filter_map(|line| polyline_mesh(line))
            .map(|m| RenderMesh::new(&m, "stage.marks"))
            .collect::<Result<_, _>>()?;
        let robot = self.links.iter().map(|(l, normal, red)| {
            let mesh = if shot.colliding.contains(&l.name) {
                red
            } else {
                normal
            };
            (mesh, shot.link_poses[l.link])
        });
        let objects = shot.objects.iter().filter_map(|o| {
            let (target, other) = self.objects.get(&o.obj_id)?;
            let mesh = match o.role {
                Role::Target => target,
                Role::Other => other,
            };
            Some((mesh, o.pose))
        });
        let fixed = self
            .fixtures
            .iter()
            .chain(&marks)
            .map(|m| (m, Isometry3::identity()));
        let instances: Vec<Instance> = robot
            .chain(objects)
            .chain(fixed)
            .zip(1u16..)
            .map(|((mesh, world_from_model), id)| Instance {
                mesh,
                model_to_camera: camera_from_world * world_from_model,
                id,
            })
            .collect();
        let sun = camera_from_world.rotation * Vector3::new(0.4, -0.3, 1.0);
        Renderer::new(camera, NEAR)?.render(
            &instances,
            &Lighting::single(sun, 0.45, 0.6),
            BACKGROUND,
        )
    }
}

/// A rendered frame as an image.
pub fn image_of(frame: RenderOutput) -> Result<RgbImage, DataError> {
    RgbImage::from_raw(frame.width, frame.height, frame.rgb)
        .ok_or_else(|| DataError::invalid("stage.image", "size does not match the camera"))
}

fn recoloured(mesh: &RenderMesh, colour: [u8; 3]) -> RenderMesh {
    mesh.repainted(Paint::Colour(colour))
        .unwrap_or_else(|| unreachable!("a plain colour fits any mesh"))
}

/// The table's top slab and four legs down to the floor (world frame).
pub fn table_meshes(table: &Table) -> Vec<Mesh> {
    let (cuboid, pose) = table.cuboid();
    let h = cuboid.half_extents;
    let mut meshes = vec![moved(
        Mesh::cuboid(Point3::origin(), 2.0 * h, TABLE_COLOUR),
        &pose,
    )];
    let leg = 0.04;
    let underside = pose * Point3::new(0.0, 0.0, -h.z);
    for (sx, sy) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
        let foot = pose * Point3::new(sx * (h.x - leg), sy * (h.y - leg), -h.z);
        let centre = Point3::new(foot.x, foot.y, underside.z / 2.0);
        let size = Vector3::new(leg, leg, underside.z.max(leg));
        meshes.push(Mesh::cuboid(centre, size, TABLE_COLOUR));
    }
    meshes
}

/// A square floor at z = 0 around the robot, facing up.
fn floor_mesh() -> Mesh {
    let s = FLOOR_SIDE / 2.0;
    let positions = vec![
        Point3::new(-s, -s, 0.0),
        Point3::new(s, -s, 0.0),
        Point3::new(s, s, 0.0),
        Point3::new(-s, s, 0.0),
    ];
    Mesh::uniform(positions, vec![[0, 1, 2], [0, 2, 3]], FLOOR_COLOUR)
}

/// A thin square bar along each segment of `line`; `None` for fewer than two points.
fn polyline_mesh(line: &[Point3<f64>]) -> Option<Mesh> {
    let mut mesh: Option<Mesh> = None;
    for w in line.windows(2) {
        let along = w[1] - w[0];
        let length = along.norm();
        if length < 1e-6 {
            continue;
        }
        let turn = UnitQuaternion::rotation_between(&Vector3::z(), &along).unwrap_or_else(|| {
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
        });
        let pose = Isometry3::from_parts(
            Translation3::from(nalgebra::center(&w[0], &w[1]).coords),
            turn,
        );
        let bar = moved(
            Mesh::cuboid(
                Point3::origin(),
                Vector3::new(MARK_WIDTH, MARK_WIDTH, length + MARK_WIDTH),
                MARK_COLOUR,
            ),
            &pose,
        );
        mesh = Some(match mesh {
            None => bar,
            Some(m) => joined(m, bar),
        });
    }
    mesh
}

fn moved(mut mesh: Mesh, pose: &Isometry3<f64>) -> Mesh {
    mesh.positions.iter_mut().for_each(|p| *p = pose * *p);
    mesh
}

fn joined(mut a: Mesh, b: Mesh) -> Mesh {
    let first = a.positions.len() as u32;
    a.triangles
        .extend(b.triangles.iter().map(|t| t.map(|i| i + first)));
    a.positions.extend(b.positions);
    if let (Some(ca), Some(cb)) = (&mut a.colors, b.colors) {
        ca.extend(cb);
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;
    use robot_model::{Gripper, JointConfig};

    /// Whether a pixel has the robot's colour (lit or in shade).
    fn is_robot_colour(rgb: [u8; 3]) -> bool {
        let [r, g, b] = rgb.map(i32::from);
        b > r + 60 && b > g + 40
    }

    /// The robot alone at `link_poses`, in the stills' camera at `camera`.
    fn robot_only(
        stage: &Stage,
        link_poses: &[Isometry3<f64>],
        colliding: &[String],
        camera: &Isometry3<f64>,
    ) -> RenderOutput {
        let shot = Shot {
            link_poses,
            objects: &[],
            colliding,
            marks: &[],
        };
        stage.render(&shot, VIEW_CAMERA, camera).unwrap()
    }

    /// The pixels (indices) of an instance.
    fn pixels_of(frame: &RenderOutput, id: u16) -> impl Iterator<Item = usize> + '_ {
        frame
            .visible_mask(id)
            .into_iter()
            .enumerate()
            .filter_map(|(k, on)| on.then_some(k))
    }

    #[test]
    fn the_animations_camera_is_the_stills_camera_at_two_thirds() {
        let scaled = VIEW_CAMERA.scaled(2.0 / 3.0);
        assert_eq!(
            (MOTION_CAMERA.width, MOTION_CAMERA.height),
            (scaled.width, scaled.height)
        );
        for (a, b) in [
            (MOTION_CAMERA.fx, scaled.fx),
            (MOTION_CAMERA.fy, scaled.fy),
            (MOTION_CAMERA.cx, scaled.cx),
            (MOTION_CAMERA.cy, scaled.cy),
        ] {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
    }

    fn table() -> Table {
        Table {
            top: Isometry3::translation(0.75, 0.0, 0.72),
            half_extents: Vector2::new(0.25, 0.45),
            thickness: 0.04,
        }
    }

    /// The arm reaching forward over the table, the hand at `motor`.
    fn reaching(robot: &RobotModel, motor: f64) -> Vec<Isometry3<f64>> {
        let q = JointConfig::new()
            .with("arm_lift_joint", 0.3)
            .with("arm_flex_joint", -1.2)
            .with("wrist_flex_joint", -0.4)
            .with("hand_motor_joint", motor);
        robot.link_poses(&robot.joint_values(&q).unwrap())
    }

    fn pixel(frame: &RenderOutput, camera: &Isometry3<f64>, p: &Point3<f64>) -> (usize, [u8; 3]) {
        let (u, v) = VIEW_CAMERA.pixel_of(&(camera.inverse() * p)).unwrap();
        let i = (v * frame.width + u) as usize;
        (i, [0, 1, 2].map(|k| frame.rgb[3 * i + k]))
    }

    #[test]
    fn the_hand_is_drawn_in_the_robot_colour_where_kinematics_puts_it() {
        let robot = RobotModel::hsrb();
        let stage = Stage::new(&robot, &[], table()).unwrap();
        let poses = reaching(&robot, 0.5);
        let camera = stage.frame(&[&poses]);
        let frame = robot_only(&stage, &poses, &[], &camera);
        let description = robot.description();
        let palm = description.link_index("hand_palm_link").unwrap();
        let (_, local) = &description.links[palm].shapes[0];
        let centre = poses[palm] * Point3::from(local.translation.vector);
        let (i, rgb) = pixel(&frame, &camera, &centre);
        assert!(is_robot_colour(rgb), "{rgb:?} at the palm");
        // A robot link's pixel (the palm, or a link of the hand in front of it).
        let links = stage.links().len() as u16;
        assert!(
            (1..=links).contains(&frame.instance[i]),
            "{}",
            frame.instance[i]
        );
        // The table's far corner, away from the robot, is not robot coloured.
        let corner = Point3::new(0.95, 0.4, 0.72);
        let (_, rgb) = pixel(&frame, &camera, &corner);
        assert!(!is_robot_colour(rgb), "{rgb:?} on the table");
    }

    #[test]
    fn a_colliding_link_is_drawn_red_and_the_others_stay_blue() {
        let robot = RobotModel::hsrb();
        let stage = Stage::new(&robot, &[], table()).unwrap();
        let poses = reaching(&robot, 0.5);
        let camera = stage.frame(&[&poses]);
        let colliding = vec!["arm_flex_link".to_string()];
        let frame = robot_only(&stage, &poses, &colliding, &camera);
        let flex = stage.link_instance("arm_flex_link").unwrap();
        let palm = stage.link_instance("hand_palm_link").unwrap();
        let colours = |id: u16| {
            pixels_of(&frame, id)
                .map(|k| [0, 1, 2].map(|c| frame.rgb[3 * k + c]))
                .collect::<Vec<_>>()
        };
        let red = |[r, g, b]: [u8; 3]| i32::from(r) > i32::from(g) + 60 && g.abs_diff(b) < 30;
        let flex = colours(flex);
        assert!(!flex.is_empty() && flex.iter().all(|&c| red(c)));
        let palm = colours(palm);
        assert!(!palm.is_empty() && palm.iter().all(|&c| is_robot_colour(c)));
    }

    #[test]
    fn the_fingers_are_closer_in_the_picture_once_closed() {
        let robot = RobotModel::hsrb();
        let gripper = Gripper::hsrb();
        let stage = Stage::new(&robot, &[], table()).unwrap();
        let (min, max) = gripper.opening_range();
        let open = reaching(&robot, gripper.motor_angle(max).unwrap());
        let closed = reaching(&robot, gripper.motor_angle(min + 0.01).unwrap());
        // Seen across the closing axis (palm y), from the side.
        let palm = robot.description().link_index("hand_palm_link").unwrap();
        let closing = open[palm].rotation * Vector3::y();
        let from = Vector3::z().cross(&closing) + Vector3::new(0.0, 0.0, 0.3);
        let hand = [Point3::from(open[palm].translation.vector)];
        let mut camera = frame_points(&VIEW_CAMERA, &from, &hand);
        camera.translation.vector -= camera.rotation * Vector3::z() * 0.45;
        let finger_gap = |poses: &[Isometry3<f64>]| {
            let frame = robot_only(&stage, poses, &[], &camera);
            let centroid = |link: &str| {
                let id = stage.link_instance(link).unwrap();
                let (sum, n) = pixels_of(&frame, id).fold((Vector2::zeros(), 0.0), |(s, n), k| {
                    let (u, v) = (k as u32 % frame.width, k as u32 / frame.width);
                    (s + Vector2::new(f64::from(u), f64::from(v)), n + 1.0)
                });
                assert!(n > 20.0, "{link} barely visible");
                sum / n
            };
            (centroid("hand_l_distal_link") - centroid("hand_r_distal_link")).norm()
        };
        let (gap_open, gap_closed) = (finger_gap(&open), finger_gap(&closed));
        assert!(
            gap_closed < 0.6 * gap_open,
            "{gap_closed} px vs {gap_open} px"
        );
    }
}
