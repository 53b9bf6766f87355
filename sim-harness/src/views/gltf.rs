//! A glTF 2.0 binary (`.glb`) recording of a clearing, for any glTF viewer: the robot's links
//! and the objects as meshes with keyframe animation of their poses, the table, and per
//! attempt the observed point cloud (a POINTS primitive), the planned grasp (LINES: approach
//! and closing axis), the other candidates the planner weighed (LINES: those that passed every
//! check, and those rejected) and the palm's path (LINE_STRIP), each shown while its attempt
//! plays.
//! Written here on `serde_json`: no glTF crate needed.

use std::collections::BTreeMap;

use densegrasp_core::Mesh;
use nalgebra::{Isometry3, Point3};
use serde_json::{json, Value};

use super::robot::LinkMesh;
use super::stage::{Role, MARK_COLOUR, OTHER_COLOUR, ROBOT_COLOUR, TABLE_COLOUR, TARGET_COLOUR};

const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const POINTS: u32 = 0;
const LINES: u32 = 1;
const LINE_STRIP: u32 = 3;
const TRIANGLES: u32 = 4;
const CLOUD_COLOUR: [u8; 3] = [90, 90, 90];
const PASSED_COLOUR: [u8; 3] = [250, 220, 30];
const REJECTED_COLOUR: [u8; 3] = [150, 70, 70];

/// One attempt's part of the recording, on its own clock from 0.
#[derive(Clone, Debug, Default)]
pub struct Clip {
    /// Sample times, seconds, increasing.
    pub times: Vec<f64>,
    /// Per sample, every link's world pose (`RobotModel::link_poses` order).
    pub link_poses: Vec<Vec<Isometry3<f64>>>,
    /// Per sample, the objects on the table: (catalog id, model → world, role).
    pub objects: Vec<Vec<(u32, Isometry3<f64>, Role)>>,
    /// The observed point cloud, world frame.
    pub cloud: Vec<Point3<f64>>,
    /// The planned grasp as segments: approach, closing axis.
    pub grasp: Vec<[Point3<f64>; 2]>,
    /// The other candidates that passed every check, as segments.
    pub passed: Vec<[Point3<f64>; 2]>,
    /// The rejected candidates, as segments.
    pub rejected: Vec<[Point3<f64>; 2]>,
    /// The palm's path.
    pub path: Vec<Point3<f64>>,
}

/// An object's pose and role at a sample.
type Placed = (Isometry3<f64>, Role);

/// The recording's content: meshes, then the attempts played one after another.
pub struct Recording<'a> {
    /// The robot's links.
    pub links: &'a [LinkMesh],
    /// The objects' meshes by catalog id, with their names.
    pub objects: &'a BTreeMap<u32, (&'a str, &'a Mesh)>,
    /// The table's meshes (world frame).
    pub table: &'a [Mesh],
    /// The attempts.
    pub clips: &'a [Clip],
}

impl Recording<'_> {
    /// The `.glb` bytes. Node order: the links, the objects, the table, then per clip its
    /// cloud, grasp, candidates and path (each only when it has points), and the z-up root.
    pub fn to_glb(&self) -> Vec<u8> {
        let mut w = Writer::default();
        let robot = w.material("robot", ROBOT_COLOUR);
        let target = w.material("target", TARGET_COLOUR);
        let other = w.material("other", OTHER_COLOUR);
        let table = w.material("table", TABLE_COLOUR);
        let cloud = w.material("cloud", CLOUD_COLOUR);
        let mark = w.material("marks", MARK_COLOUR);
        let passed = w.material("candidates passed", PASSED_COLOUR);
        let rejected = w.material("candidates rejected", REJECTED_COLOUR);
        let offsets = self.clip_offsets();
        let total = offsets.last().copied().unwrap_or(0.0);
        let mut children = Vec::new();

        for link in self.links {
            let mesh = w.triangles(&link.name, &link.mesh, robot);
            let node = w.node(json!({"name": link.name, "mesh": mesh}));
            let poses: Vec<(f64, Isometry3<f64>)> = self
                .samples(&offsets)
                .map(|(t, c, s)| (t, self.clips[c].link_poses[s][link.link]))
                .collect();
            w.animate_pose(node, &poses);
            children.push(node);
        }
        for (id, (name, model)) in self.objects {
            // An object's role changes between attempts: one child per colour, the one of
            // its role shown; both hidden once it has left the table.
            let samples: Vec<(f64, Option<Placed>)> = self
                .samples(&offsets)
                .map(|(t, c, s)| {
                    let found = self.clips[c].objects[s].iter().find(|o| o.0 == *id);
                    (t, found.map(|o| (o.1, o.2)))
                })
                .collect();
            let mut coloured = Vec::new();
            for (role, material) in [(Role::Target, target), (Role::Other, other)] {
                let mesh = w.triangles(name, model, material);
                let child = w.node(json!({"name": format!("{name} ({role:?})"), "mesh": mesh}));
                let shown: Vec<(f64, bool)> = samples
                    .iter()
                    .map(|(t, o)| (*t, o.is_some_and(|o| o.1 == role)))
                    .collect();
                w.animate_shown(child, &shown);
                coloured.push(child);
            }
            let node = w.node(json!({"name": name, "children": coloured}));
            let poses: Vec<(f64, Isometry3<f64>)> = samples
                .iter()
                .map(|(t, o)| (*t, o.map_or(Isometry3::identity(), |o| o.0)))
                .collect();
            w.animate_pose(node, &poses);
            children.push(node);
        }
        for (k, m) in self.table.iter().enumerate() {
            let mesh = w.triangles(&format!("table {k}"), m, table);
            children.push(w.node(json!({"name": format!("table {k}"), "mesh": mesh})));
        }
        for (c, clip) in self.clips.iter().enumerate() {
            let window = (offsets[c], offsets[c + 1]);
            let segments = |s: &[[Point3<f64>; 2]]| s.iter().flatten().copied().collect();
            let parts = [
                ("cloud", POINTS, clip.cloud.clone(), cloud),
                ("grasp", LINES, segments(&clip.grasp), mark),
                ("candidates passed", LINES, segments(&clip.passed), passed),
                (
                    "candidates rejected",
                    LINES,
                    segments(&clip.rejected),
                    rejected,
                ),
                ("palm path", LINE_STRIP, clip.path.clone(), mark),
            ];
            for (what, mode, points, material) in parts {
                if points.is_empty() {
                    continue;
                }
                let name = format!("attempt {} {what}", c + 1);
                let mesh = w.primitive(&name, &points, None, mode, material);
                let node = w.node(json!({"name": name, "mesh": mesh}));
                let mut shown = vec![(window.0, true)];
                if window.0 > 0.0 {
                    shown.insert(0, (0.0, false));
                }
                if window.1 < total {
                    shown.push((window.1, false));
                }
                w.animate_shown(node, &shown);
                children.push(node);
            }
        }
        // glTF is y-up; the world is z-up: the root turns z into y.
        let half = std::f64::consts::FRAC_1_SQRT_2;
        let root = w.node(json!({
            "name": "world (z up)",
            "rotation": [-half, 0.0, 0.0, half],
            "children": children,
        }));
        w.finish(root)
    }

    /// Where each clip starts on the recording's clock, and the end.
    fn clip_offsets(&self) -> Vec<f64> {
        let mut offsets = vec![0.0];
        for clip in self.clips {
            let last = offsets[offsets.len() - 1];
            offsets.push(last + clip.times.last().copied().unwrap_or(0.0) + 1e-3);
        }
        offsets
    }

    /// Every sample on the recording's clock: (time, clip, sample in the clip).
    fn samples<'s>(&'s self, offsets: &'s [f64]) -> impl Iterator<Item = (f64, usize, usize)> + 's {
        self.clips.iter().enumerate().flat_map(move |(c, clip)| {
            clip.times
                .iter()
                .enumerate()
                .map(move |(s, t)| (offsets[c] + t, c, s))
        })
    }
}

/// The JSON arrays and the binary buffer being built.
#[derive(Default)]
struct Writer {
    bin: Vec<u8>,
    buffer_views: Vec<Value>,
    accessors: Vec<Value>,
    meshes: Vec<Value>,
    materials: Vec<Value>,
    nodes: Vec<Value>,
    channels: Vec<Value>,
    samplers: Vec<Value>,
}

impl Writer {
    fn material(&mut self, name: &str, rgb: [u8; 3]) -> usize {
        let [r, g, b] = rgb.map(|c| f64::from(c) / 255.0);
        self.materials.push(json!({
            "name": name,
            "pbrMetallicRoughness": {
                "baseColorFactor": [r, g, b, 1.0],
                "metallicFactor": 0.0,
                "roughnessFactor": 0.8,
            },
        }));
        self.materials.len() - 1
    }

    fn triangles(&mut self, name: &str, mesh: &Mesh, material: usize) -> usize {
        let indices: Vec<u32> = mesh.triangles.iter().flatten().copied().collect();
        self.primitive(name, &mesh.positions, Some(&indices), TRIANGLES, material)
    }

    /// A mesh of one primitive; returns the mesh index.
    fn primitive(
        &mut self,
        name: &str,
        positions: &[Point3<f64>],
        indices: Option<&[u32]>,
        mode: u32,
        material: usize,
    ) -> usize {
        let position = self.vec3s(positions, Some(ARRAY_BUFFER), true);
        let mut primitive = json!({
            "attributes": {"POSITION": position},
            "mode": mode,
            "material": material,
        });
        if let Some(indices) = indices {
            let bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
            let view = self.view(&bytes, Some(ELEMENT_ARRAY_BUFFER));
            primitive["indices"] = self.accessor(json!({
                "bufferView": view,
                "componentType": UNSIGNED_INT,
                "count": indices.len(),
                "type": "SCALAR",
            }));
        }
        self.meshes
            .push(json!({"name": name, "primitives": [primitive]}));
        self.meshes.len() - 1
    }

    fn node(&mut self, node: Value) -> usize {
        self.nodes.push(node);
        self.nodes.len() - 1
    }

    /// Animates `node`'s translation and rotation through `poses` (time, pose).
    fn animate_pose(&mut self, node: usize, poses: &[(f64, Isometry3<f64>)]) {
        if poses.is_empty() {
            return;
        }
        let times: Vec<f64> = poses.iter().map(|p| p.0).collect();
        let input = self.times(&times);
        let translations: Vec<Point3<f64>> = poses
            .iter()
            .map(|p| Point3::from(p.1.translation.vector))
            .collect();
        let translation = self.vec3s(&translations, None, false);
        let rotations: Vec<f32> = poses
            .iter()
            .flat_map(|p| {
                let q = p.1.rotation.coords; // x, y, z, w: glTF's order
                [q.x, q.y, q.z, q.w].map(|c| c as f32)
            })
            .collect();
        let rotation = self.floats(&rotations, "VEC4", poses.len());
        self.channel(node, "translation", input, translation, "LINEAR");
        self.channel(node, "rotation", input, rotation, "LINEAR");
    }

    /// Shows `node` (scale 1) or hides it (scale 0) from each time of `shown` on.
    fn animate_shown(&mut self, node: usize, shown: &[(f64, bool)]) {
        if shown.is_empty() {
            return;
        }
        let times: Vec<f64> = shown.iter().map(|k| k.0).collect();
        let input = self.times(&times);
        let scales: Vec<Point3<f64>> = shown
            .iter()
            .map(|k| Point3::from([if k.1 { 1.0 } else { 0.0 }; 3]))
            .collect();
        let output = self.vec3s(&scales, None, false);
        self.channel(node, "scale", input, output, "STEP");
    }

    fn channel(
        &mut self,
        node: usize,
        path: &str,
        input: usize,
        output: usize,
        interpolation: &str,
    ) {
        self.samplers.push(json!({
            "input": input,
            "output": output,
            "interpolation": interpolation,
        }));
        self.channels.push(json!({
            "sampler": self.samplers.len() - 1,
            "target": {"node": node, "path": path},
        }));
    }

    /// Sampler input: times as floats, with the bounds glTF requires.
    fn times(&mut self, times: &[f64]) -> usize {
        let floats: Vec<f32> = times.iter().map(|&t| t as f32).collect();
        let accessor = self.floats(&floats, "SCALAR", times.len());
        let lo = floats.iter().copied().fold(f32::INFINITY, f32::min);
        let hi = floats.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        self.accessors[accessor]["min"] = json!([lo]);
        self.accessors[accessor]["max"] = json!([hi]);
        accessor
    }

    fn vec3s(&mut self, points: &[Point3<f64>], target: Option<u32>, bounds: bool) -> usize {
        let floats: Vec<f32> = points
            .iter()
            .flat_map(|p| [p.x, p.y, p.z].map(|c| c as f32))
            .collect();
        let bytes: Vec<u8> = floats.iter().flat_map(|f| f.to_le_bytes()).collect();
        let view = self.view(&bytes, target);
        let mut accessor = json!({
            "bufferView": view,
            "componentType": FLOAT,
            "count": points.len(),
            "type": "VEC3",
        });
        if bounds {
            let axis = |k: usize| floats.iter().skip(k).step_by(3).copied();
            let lo: Vec<f32> = (0..3)
                .map(|k| axis(k).fold(f32::INFINITY, f32::min))
                .collect();
            let hi: Vec<f32> = (0..3)
                .map(|k| axis(k).fold(f32::NEG_INFINITY, f32::max))
                .collect();
            accessor["min"] = json!(lo);
            accessor["max"] = json!(hi);
        }
        let index = self.accessors.len();
        self.accessors.push(accessor);
        index
    }

    fn floats(&mut self, floats: &[f32], kind: &str, count: usize) -> usize {
        let bytes: Vec<u8> = floats.iter().flat_map(|f| f.to_le_bytes()).collect();
        let view = self.view(&bytes, None);
        let index = self.accessors.len();
        self.accessors.push(json!({
            "bufferView": view,
            "componentType": FLOAT,
            "count": count,
            "type": kind,
        }));
        index
    }

    fn accessor(&mut self, accessor: Value) -> Value {
        self.accessors.push(accessor);
        json!(self.accessors.len() - 1)
    }

    /// Appends `bytes` to the buffer, 4-byte aligned; returns the buffer view.
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        let mut view = json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len()});
        if let Some(t) = target {
            view["target"] = json!(t);
        }
        self.buffer_views.push(view);
        self.buffer_views.len() - 1
    }

    /// The GLB container: header, JSON chunk (space padded), BIN chunk (zero padded).
    fn finish(self, root: usize) -> Vec<u8> {
        let mut document = json!({
            "asset": {"version": "2.0", "generator": "densegrasp"},
            "scene": 0,
            "scenes": [{"nodes": [root]}],
            "nodes": self.nodes,
            "meshes": self.meshes,
            "materials": self.materials,
            "accessors": self.accessors,
            "bufferViews": self.buffer_views,
            "buffers": [{"byteLength": self.bin.len()}],
        });
        if !self.channels.is_empty() {
            document["animations"] = json!([{
                "name": "clearing",
                "channels": self.channels,
                "samplers": self.samplers,
            }]);
        }
        let mut text = document.to_string().into_bytes();
        text.resize(text.len().next_multiple_of(4), b' ');
        let length = 12 + 8 + text.len() + 8 + self.bin.len();
        let mut glb = Vec::with_capacity(length);
        glb.extend_from_slice(b"glTF");
        glb.extend_from_slice(&2u32.to_le_bytes());
        glb.extend_from_slice(&(length as u32).to_le_bytes());
        glb.extend_from_slice(&(text.len() as u32).to_le_bytes());
        glb.extend_from_slice(b"JSON");
        glb.extend_from_slice(&text);
        glb.extend_from_slice(&(self.bin.len() as u32).to_le_bytes());
        glb.extend_from_slice(b"BIN\0");
        glb.extend_from_slice(&self.bin);
        glb
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;
    use robot_model::RobotModel;

    /// An independent reading of a GLB: the JSON document and the binary chunk.
    fn read_glb(glb: &[u8]) -> (Value, Vec<u8>) {
        let u32_at = |i: usize| u32::from_le_bytes(glb[i..i + 4].try_into().unwrap()) as usize;
        assert_eq!(&glb[0..4], b"glTF");
        assert_eq!(u32_at(4), 2, "version");
        assert_eq!(u32_at(8), glb.len(), "total length");
        let json_len = u32_at(12);
        assert_eq!(&glb[16..20], b"JSON");
        assert_eq!(json_len % 4, 0);
        let doc: Value = serde_json::from_slice(&glb[20..20 + json_len]).unwrap();
        let bin_at = 20 + json_len;
        let bin_len = u32_at(bin_at);
        assert_eq!(&glb[bin_at + 4..bin_at + 8], b"BIN\0");
        assert_eq!(bin_at + 8 + bin_len, glb.len());
        (doc, glb[bin_at + 8..].to_vec())
    }

    /// The floats an accessor holds.
    fn floats(doc: &Value, bin: &[u8], accessor: usize) -> Vec<f32> {
        let a = &doc["accessors"][accessor];
        let view = &doc["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
        let offset = view["byteOffset"].as_u64().unwrap() as usize;
        let length = view["byteLength"].as_u64().unwrap() as usize;
        assert_eq!(a["componentType"], FLOAT);
        bin[offset..offset + length]
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
            .collect()
    }

    #[test]
    fn a_written_recording_reads_back_with_consistent_buffers_bounds_and_times() {
        let robot = RobotModel::hsrb();
        let links = crate::views::link_meshes(&robot, ROBOT_COLOUR).unwrap();
        let cube = Mesh::cuboid(Point3::origin(), Vector3::new(0.05, 0.05, 0.1), [1, 1, 1]);
        let objects: BTreeMap<u32, (&str, &Mesh)> =
            [(1, ("box", &cube)), (2, ("other", &cube))].into();
        let clip = |n: usize, target: u32| {
            let times: Vec<f64> = (0..n).map(|k| k as f64 / 10.0).collect();
            let q = |t: f64| robot_model::JointConfig::new().with("arm_lift_joint", 0.1 * t);
            Clip {
                link_poses: times
                    .iter()
                    .map(|&t| robot.link_poses(&robot.joint_values(&q(t)).unwrap()))
                    .collect(),
                objects: times
                    .iter()
                    .map(|&t| {
                        let mut on = vec![(
                            target,
                            Isometry3::translation(0.7, 0.0, 0.8 + t),
                            Role::Target,
                        )];
                        if target == 1 {
                            on.push((2, Isometry3::translation(0.8, 0.1, 0.8), Role::Other));
                        }
                        on
                    })
                    .collect(),
                times,
                cloud: vec![Point3::new(0.7, 0.0, 0.75), Point3::new(0.9, -0.2, 0.72)],
                grasp: vec![[Point3::new(0.6, 0.0, 0.8), Point3::new(0.7, 0.0, 0.8)]],
                passed: vec![[Point3::new(0.65, 0.0, 0.85), Point3::new(0.7, 0.0, 0.8)]],
                rejected: (0..target)
                    .map(|k| {
                        [
                            Point3::new(0.7, 0.1, 0.8),
                            Point3::new(0.7, 0.0, 0.8 + 0.01 * f64::from(k)),
                        ]
                    })
                    .collect(),
                path: vec![Point3::new(0.5, 0.0, 1.0), Point3::new(0.6, 0.0, 0.9)],
            }
        };
        let clips = [clip(5, 1), clip(4, 2)];
        let table = [Mesh::cuboid(
            Point3::new(0.75, 0.0, 0.7),
            Vector3::new(0.5, 0.9, 0.04),
            [1, 1, 1],
        )];
        let glb = Recording {
            links: &links,
            objects: &objects,
            table: &table,
            clips: &clips,
        }
        .to_glb();
        let (doc, bin) = read_glb(&glb);
        assert_eq!(
            doc["buffers"][0]["byteLength"].as_u64().unwrap() as usize,
            bin.len()
        );
        // The root, a node per link, per object a posed node and its two colours, the table,
        // and per clip its cloud, grasp, passed and rejected candidates, and path.
        let nodes = doc["nodes"].as_array().unwrap();
        assert_eq!(nodes.len(), 1 + links.len() + 3 * 2 + 1 + 2 * 5);
        let size = |kind: &str| match kind {
            "SCALAR" => 1,
            "VEC3" => 3,
            "VEC4" => 4,
            other => panic!("{other}"),
        };
        for (k, a) in doc["accessors"].as_array().unwrap().iter().enumerate() {
            let view = &doc["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
            let offset = view["byteOffset"].as_u64().unwrap() as usize;
            let length = view["byteLength"].as_u64().unwrap() as usize;
            assert_eq!(offset % 4, 0);
            assert!(offset + length <= bin.len());
            let count = a["count"].as_u64().unwrap() as usize;
            assert_eq!(
                4 * count * size(a["type"].as_str().unwrap()),
                length,
                "accessor {k}"
            );
        }
        for mesh in doc["meshes"].as_array().unwrap() {
            let p = &mesh["primitives"][0];
            let position = p["attributes"]["POSITION"].as_u64().unwrap() as usize;
            let values = floats(&doc, &bin, position);
            for axis in 0..3 {
                let data = values.iter().skip(axis).step_by(3);
                let lo = data.clone().copied().fold(f32::INFINITY, f32::min);
                let hi = data.copied().fold(f32::NEG_INFINITY, f32::max);
                let a = &doc["accessors"][position];
                assert_eq!(a["min"][axis].as_f64().unwrap() as f32, lo);
                assert_eq!(a["max"][axis].as_f64().unwrap() as f32, hi);
            }
            if let Some(indices) = p["indices"].as_u64() {
                let count = doc["accessors"][indices as usize]["count"]
                    .as_u64()
                    .unwrap();
                assert_eq!(count % 3, 0, "whole triangles");
            }
        }
        let cloud = doc["meshes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == "attempt 1 cloud")
            .unwrap();
        assert_eq!(cloud["primitives"][0]["mode"], POINTS);
        // The second clip's two rejected candidates: four points of LINES.
        let rejected = doc["meshes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == "attempt 2 candidates rejected")
            .unwrap();
        let p = &rejected["primitives"][0];
        assert_eq!(p["mode"], LINES);
        let position = p["attributes"]["POSITION"].as_u64().unwrap() as usize;
        assert_eq!(doc["accessors"][position]["count"], 4);
        let animation = &doc["animations"][0];
        for sampler in animation["samplers"].as_array().unwrap() {
            let input = sampler["input"].as_u64().unwrap() as usize;
            let times = floats(&doc, &bin, input);
            assert!(times.windows(2).all(|w| w[1] > w[0]), "{times:?}");
            let output = sampler["output"].as_u64().unwrap() as usize;
            assert_eq!(
                doc["accessors"][output]["count"],
                doc["accessors"][input]["count"]
            );
        }
        // The links play every sample of both clips: 9 keyframes each.
        let first_link = &animation["channels"][0];
        assert_eq!(first_link["target"]["node"], 0);
        let input = animation["samplers"][0]["input"].as_u64().unwrap() as usize;
        assert_eq!(doc["accessors"][input]["count"], 9);
    }
}
