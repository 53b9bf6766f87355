//! Reading a URDF into a checked kinematic tree with collision shapes.
//!
//! `urdf-rs` parses; this module checks what `k` would otherwise panic or loop on (missing
//! links, cycles, several roots, mimics of unknown joints), rejects joint types the kinematics
//! cannot represent, and turns collision geometry into parry shapes (URDF cylinders and
//! capsules run along z, parry's along y; STL meshes become their convex hulls).

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use parry3d_f64::shape::SharedShape;

use crate::error::RobotModelError;
use crate::stl::read_stl_vertices;

/// Maps ROS package names to folders, to resolve `package://NAME/rest` mesh paths.
#[derive(Debug, Clone, Default)]
pub struct PackageMap {
    folders: HashMap<String, PathBuf>,
}

impl PackageMap {
    /// An empty map: every `package://` mesh path fails to resolve.
    pub fn new() -> Self {
        Self::default()
    }

    /// `package://name/...` resolves to `folder/...`.
    pub fn with(mut self, name: &str, folder: impl Into<PathBuf>) -> Self {
        self.folders.insert(name.to_owned(), folder.into());
        self
    }

    /// Resolves a URDF mesh file name; plain paths are relative to the URDF's folder.
    fn resolve(&self, filename: &str, urdf_dir: &Path) -> Result<PathBuf, ResolveError> {
        if let Some(rest) = filename.strip_prefix("package://") {
            let (package, inner) = rest.split_once('/').unwrap_or((rest, ""));
            let folder = self
                .folders
                .get(package)
                .ok_or_else(|| ResolveError::UnknownPackage {
                    package: package.to_owned(),
                })?;
            return Ok(folder.join(inner));
        }
        let path = filename.strip_prefix("file://").unwrap_or(filename);
        Ok(urdf_dir.join(path))
    }
}

/// Why a mesh file name resolves to no path.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
enum ResolveError {
    /// A `package://NAME/...` name whose package has no folder in the map.
    #[error("package `{package}` is not in the package map")]
    UnknownPackage { package: String },
}

/// How a joint moves its child.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// Rigid: the child does not move.
    Fixed,
    /// Turns about `axis` (joint frame), radians.
    Revolute {
        /// Rotation axis in the joint frame.
        axis: Unit<Vector3<f64>>,
    },
    /// Slides along `axis` (joint frame), metres.
    Prismatic {
        /// Translation axis in the joint frame.
        axis: Unit<Vector3<f64>>,
    },
}

/// `value = multiplier * value(joint) + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    pub joint: usize,
    pub multiplier: f64,
    pub offset: f64,
}

#[derive(Debug, Clone)]
pub struct JointInfo {
    pub name: String,
    pub parent: usize,
    pub child: usize,
    pub origin: Isometry3<f64>,
    pub kind: JointKind,
    /// `None` for continuous joints.
    pub limits: Option<(f64, f64)>,
    pub mimic: Option<Mimic>,
}

impl JointInfo {
    /// The child frame relative to the parent link frame at joint value `value`.
    pub fn transform(&self, value: f64) -> Isometry3<f64> {
        match self.kind {
            JointKind::Fixed => self.origin,
            JointKind::Revolute { axis } => {
                self.origin * UnitQuaternion::from_axis_angle(&axis, value)
            }
            JointKind::Prismatic { axis } => {
                self.origin * Translation3::from(axis.into_inner() * value)
            }
        }
    }
}

/// Collision shapes with their poses in a link's frame.
pub type LinkShapes = Vec<(SharedShape, Isometry3<f64>)>;

#[derive(Clone)]
pub struct LinkInfo {
    pub name: String,
    pub shapes: LinkShapes,
}

/// A checked robot: links, joints in parent-before-child order, and the parsed URDF for `k`.
#[derive(Clone)]
pub struct Description {
    pub file: PathBuf,
    pub links: Vec<LinkInfo>,
    pub joints: Vec<JointInfo>,
    pub root: usize,
    pub urdf: urdf_rs::Robot,
}

impl Description {
    pub fn from_file(path: &Path, packages: &PackageMap) -> Result<Self, RobotModelError> {
        let text = std::fs::read_to_string(path).map_err(|e| RobotModelError::Urdf {
            file: path.to_owned(),
            message: e.to_string(),
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::from_str(&text, path, dir, packages)
    }

    /// `file` names the source in errors; `dir` anchors relative mesh paths.
    pub fn from_str(
        text: &str,
        file: &Path,
        dir: &Path,
        packages: &PackageMap,
    ) -> Result<Self, RobotModelError> {
        let urdf = urdf_rs::read_from_string(text).map_err(|e| RobotModelError::Urdf {
            file: file.to_owned(),
            message: e.to_string(),
        })?;
        let link_index = index_links(&urdf, file)?;
        let (joints, root) = check_tree(&urdf, &link_index, file)?;
        let links = urdf
            .links
            .iter()
            .map(|link| {
                Ok(LinkInfo {
                    name: link.name.clone(),
                    shapes: link_shapes(link, file, dir, packages)?,
                })
            })
            .collect::<Result<Vec<_>, RobotModelError>>()?;
        Ok(Self {
            file: file.to_owned(),
            links,
            joints,
            root,
            urdf,
        })
    }

    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// The joint whose child is `link`; `None` for the root.
    pub fn parent_joint(&self, link: usize) -> Option<usize> {
        self.joints.iter().position(|j| j.child == link)
    }

    /// Joints from the root down to `link`, root first.
    pub fn path_to(&self, link: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut current = link;
        while let Some(joint) = self.parent_joint(current) {
            path.push(joint);
            current = self.joints[joint].parent;
        }
        path.reverse();
        path
    }
}

fn index_links(
    urdf: &urdf_rs::Robot,
    file: &Path,
) -> Result<HashMap<String, usize>, RobotModelError> {
    let mut index = HashMap::new();
    for (i, link) in urdf.links.iter().enumerate() {
        if index.insert(link.name.clone(), i).is_some() {
            return Err(RobotModelError::Duplicate {
                file: file.to_owned(),
                what: "link",
                name: link.name.clone(),
            });
        }
    }
    Ok(index)
}

/// Checks that the joints make one tree and returns them parent-before-child, with the root.
fn check_tree(
    urdf: &urdf_rs::Robot,
    links: &HashMap<String, usize>,
    file: &Path,
) -> Result<(Vec<JointInfo>, usize), RobotModelError> {
    let (unordered, parent_of) = read_joints(urdf, links, file)?;
    let root = find_root(urdf, &parent_of, file)?;
    let ordered_ids = order_from_root(&unordered, root, urdf, file)?;
    let new_index: HashMap<usize, usize> = ordered_ids
        .iter()
        .enumerate()
        .map(|(new, &old)| (old, new))
        .collect();
    let mut ordered: Vec<JointInfo> = ordered_ids
        .iter()
        .map(|&old| unordered[old].clone())
        .collect();
    resolve_mimics(&mut ordered, urdf, &new_index, file)?;
    Ok((ordered, root))
}

/// Reads the joints in file order, checking unique names, known links and one parent per
/// link; returns them with each child link's parent joint name.
fn read_joints<'u>(
    urdf: &'u urdf_rs::Robot,
    links: &HashMap<String, usize>,
    file: &Path,
) -> Result<(Vec<JointInfo>, HashMap<usize, &'u str>), RobotModelError> {
    let mut names = HashSet::new();
    let mut parent_of: HashMap<usize, &str> = HashMap::new();
    let mut unordered = Vec::with_capacity(urdf.joints.len());
    for joint in &urdf.joints {
        if !names.insert(joint.name.as_str()) {
            return Err(RobotModelError::Duplicate {
                file: file.to_owned(),
                what: "joint",
                name: joint.name.clone(),
            });
        }
        let find = |field: &'static str, link: &str| {
            links
                .get(link)
                .copied()
                .ok_or_else(|| RobotModelError::MissingLink {
                    file: file.to_owned(),
                    joint: joint.name.clone(),
                    field,
                    link: link.to_owned(),
                })
        };
        let parent = find("parent", &joint.parent.link)?;
        let child = find("child", &joint.child.link)?;
        if let Some(first) = parent_of.insert(child, &joint.name) {
            return Err(RobotModelError::SeveralParents {
                file: file.to_owned(),
                link: joint.child.link.clone(),
                first: first.to_owned(),
                second: joint.name.clone(),
            });
        }
        unordered.push(joint_info(joint, parent, child, file)?);
    }
    Ok((unordered, parent_of))
}

/// The one link that is no joint's child; none means a cycle, several a forest.
fn find_root(
    urdf: &urdf_rs::Robot,
    parent_of: &HashMap<usize, &str>,
    file: &Path,
) -> Result<usize, RobotModelError> {
    let roots: Vec<usize> = (0..urdf.links.len())
        .filter(|l| !parent_of.contains_key(l))
        .collect();
    match roots.as_slice() {
        [root] => Ok(*root),
        [] => Err(RobotModelError::Cycle {
            file: file.to_owned(),
            link: urdf
                .links
                .first()
                .map(|l| l.name.clone())
                .unwrap_or_default(),
        }),
        _ => Err(RobotModelError::Roots {
            file: file.to_owned(),
            count: roots.len(),
            roots: roots
                .iter()
                .map(|&l| urdf.links[l].name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        }),
    }
}

/// Indices into `joints` in the order a walk down from `root` meets them (a stack, so
/// depth-first); with one parent per link, a joint left unreached lies on a cycle.
fn order_from_root(
    joints: &[JointInfo],
    root: usize,
    urdf: &urdf_rs::Robot,
    file: &Path,
) -> Result<Vec<usize>, RobotModelError> {
    let mut ordered_ids = Vec::with_capacity(joints.len());
    let mut frontier = vec![root];
    while let Some(link) = frontier.pop() {
        for (id, joint) in joints.iter().enumerate() {
            if joint.parent == link {
                ordered_ids.push(id);
                frontier.push(joint.child);
            }
        }
    }
    if ordered_ids.len() != joints.len() {
        let reached: HashSet<usize> = ordered_ids.iter().copied().collect();
        let stray = (0..joints.len())
            .find(|id| !reached.contains(id))
            .unwrap_or(0);
        return Err(RobotModelError::Cycle {
            file: file.to_owned(),
            link: urdf.links[joints[stray].child].name.clone(),
        });
    }
    Ok(ordered_ids)
}

fn joint_info(
    joint: &urdf_rs::Joint,
    parent: usize,
    child: usize,
    file: &Path,
) -> Result<JointInfo, RobotModelError> {
    let bad = |field: &'static str, message: String| RobotModelError::BadJointField {
        file: file.to_owned(),
        joint: joint.name.clone(),
        field,
        message,
    };
    let axis = || {
        let a = Vector3::from(*joint.axis.xyz);
        Unit::try_new(a, 1e-9)
            .filter(|_| a.iter().all(|v| v.is_finite()))
            .ok_or_else(|| bad("axis", format!("{a:?} is not a direction")))
    };
    let limits = || {
        let (lower, upper) = (joint.limit.lower, joint.limit.upper);
        if lower.is_finite() && upper.is_finite() && lower <= upper {
            Ok(Some((lower, upper)))
        } else {
            Err(bad(
                "limit",
                format!("lower {lower} and upper {upper} are not an interval"),
            ))
        }
    };
    use urdf_rs::JointType as U;
    let (kind, limits) = match joint.joint_type {
        U::Fixed => (JointKind::Fixed, None),
        U::Revolute => (JointKind::Revolute { axis: axis()? }, limits()?),
        U::Continuous => (JointKind::Revolute { axis: axis()? }, None),
        U::Prismatic => (JointKind::Prismatic { axis: axis()? }, limits()?),
        ref other => {
            return Err(RobotModelError::UnsupportedJointType {
                file: file.to_owned(),
                joint: joint.name.clone(),
                joint_type: format!("{other:?}").to_lowercase(),
            })
        }
    };
    let [x, y, z] = *joint.origin.xyz;
    let [roll, pitch, yaw] = *joint.origin.rpy;
    if ![x, y, z, roll, pitch, yaw].iter().all(|v| v.is_finite()) {
        return Err(bad("origin", "not finite".into()));
    }
    Ok(JointInfo {
        name: joint.name.clone(),
        parent,
        child,
        origin: Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        ),
        kind,
        limits,
        mimic: None,
    })
}

fn resolve_mimics(
    joints: &mut [JointInfo],
    urdf: &urdf_rs::Robot,
    new_index: &HashMap<usize, usize>,
    file: &Path,
) -> Result<(), RobotModelError> {
    for (old, joint) in urdf.joints.iter().enumerate() {
        let Some(mimic) = &joint.mimic else { continue };
        let bad = || RobotModelError::BadMimic {
            file: file.to_owned(),
            joint: joint.name.clone(),
            target: mimic.joint.clone(),
        };
        let target = joints
            .iter()
            .position(|j| j.name == mimic.joint)
            .ok_or_else(bad)?;
        // `k` propagates one level only, so a mimic of a mimic would silently stay put.
        let target_joint = &joints[target];
        if target_joint.kind == JointKind::Fixed
            || urdf
                .joints
                .iter()
                .any(|j| j.name == mimic.joint && j.mimic.is_some())
        {
            return Err(bad());
        }
        joints[new_index[&old]].mimic = Some(Mimic {
            joint: target,
            multiplier: mimic.multiplier.unwrap_or(1.0),
            offset: mimic.offset.unwrap_or(0.0),
        });
    }
    Ok(())
}

fn link_shapes(
    link: &urdf_rs::Link,
    file: &Path,
    dir: &Path,
    packages: &PackageMap,
) -> Result<LinkShapes, RobotModelError> {
    let geometry_error = |message: String| RobotModelError::Geometry {
        file: file.to_owned(),
        link: link.name.clone(),
        message,
    };
    let positive = |what: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(geometry_error(format!("{what} {v} must be positive")))
        }
    };
    // parry's cylinders and capsules run along y; URDF's along z.
    let z_to_y = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    let mut shapes = Vec::new();
    for collision in &link.collision {
        let origin = Isometry3::from_parts(
            Translation3::from(Vector3::from(*collision.origin.xyz)),
            UnitQuaternion::from_euler_angles(
                collision.origin.rpy[0],
                collision.origin.rpy[1],
                collision.origin.rpy[2],
            ),
        );
        use urdf_rs::Geometry as G;
        let (shape, pose) = match &collision.geometry {
            G::Box { size } => {
                let half = Vector3::new(
                    positive("box x", size[0])?,
                    positive("box y", size[1])?,
                    positive("box z", size[2])?,
                ) / 2.0;
                (SharedShape::cuboid(half.x, half.y, half.z), origin)
            }
            G::Cylinder { radius, length } => (
                SharedShape::cylinder(
                    positive("cylinder length", *length)? / 2.0,
                    positive("cylinder radius", *radius)?,
                ),
                origin * z_to_y,
            ),
            G::Capsule { radius, length } => (
                SharedShape::capsule_y(
                    positive("capsule length", *length)? / 2.0,
                    positive("capsule radius", *radius)?,
                ),
                origin * z_to_y,
            ),
            G::Sphere { radius } => (
                SharedShape::ball(positive("sphere radius", *radius)?),
                origin,
            ),
            G::Mesh { filename, scale } => {
                let scale = scale.as_ref().map(|s| **s).unwrap_or([1.0; 3]);
                (
                    load_mesh_hull(filename, scale, link, file, dir, packages)?,
                    origin,
                )
            }
        };
        shapes.push((shape, pose));
    }
    Ok(shapes)
}

fn load_mesh_hull(
    filename: &str,
    scale: [f64; 3],
    link: &urdf_rs::Link,
    file: &Path,
    dir: &Path,
    packages: &PackageMap,
) -> Result<SharedShape, RobotModelError> {
    let mesh_error = |message: String| RobotModelError::Mesh {
        file: file.to_owned(),
        link: link.name.clone(),
        mesh: filename.to_owned(),
        message,
    };
    let path = packages
        .resolve(filename, dir)
        .map_err(|e| mesh_error(e.to_string()))?;
    let is_stl = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("stl"));
    if !is_stl {
        return Err(mesh_error("only STL collision meshes are supported".into()));
    }
    let bytes = std::fs::read(&path).map_err(|e| mesh_error(format!("{}: {e}", path.display())))?;
    let vertices =
        read_stl_vertices(&bytes).map_err(|e| mesh_error(format!("{}: {e}", path.display())))?;
    let points: Vec<Point3<f64>> = vertices
        .iter()
        .map(|v| Point3::new(v[0] * scale[0], v[1] * scale[1], v[2] * scale[2]))
        .collect();
    SharedShape::convex_hull(&points)
        .ok_or_else(|| mesh_error("its vertices have no convex hull".into()))
}
