//! Fuzzing of every reader: structure-aware mutations of valid documents (tokens replaced by
//! hostile values, deleted, repeated; files cut short; bytes flipped) fed to the BOP JSON
//! readers, the PNG depth/mask/colour readers, OBJ/PLY and STL (through a URDF), the results
//! CSV, the YAML configs, the model manifest, the URDF reader and the ROS 2 goal message.
//! Each must return (Ok or a typed error) without a panic.
//!
//! CI runs `FUZZ_CASES` (default 200) inputs per reader. The long run, one million per reader:
//! `FUZZ_CASES=1000000 cargo test --release --test fuzz_readers -- --nocapture`; it prints
//! inputs per second for each reader.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::path::{Path, PathBuf};
use std::time::Instant;

use densegrasp::serve::msgs::PickGoal;
use densegrasp::serve::{validate_goal, ServerConfig};
use densegrasp_core::config::{parse_yaml, Validate};
use perception::bop::{BopScene, CameraInfo, ModelsInfo};
use perception::mesh_io::{load_mesh, LengthUnit};
use perception::metrics::parse_bop_results;
use perception::raster;
use perception::runtime::Manifest;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use robot_model::{PackageMap, RobotModel};
use serde::{Deserialize, Serialize};
use sim_harness::protocol::ProtocolConfig;
use sim_harness::synth::SynthConfig;

const WORKSPACE: &str = env!("CARGO_MANIFEST_DIR");

/// Values that break a reader's assumptions, put in place of a token.
const HOSTILE: &[&str] = &[
    "-1",
    "0",
    "-0",
    "1e308",
    "-1e308",
    "1e-320",
    "nan",
    ".nan",
    "NaN",
    "inf",
    "-.inf",
    "4294967296",
    "18446744073709551616",
    "99999999999",
    "\"\"",
    "[]",
    "{}",
    "null",
    "~",
    "true",
    "[[[[[[[[",
    "\u{0}",
    "é",
    " ",
    "\n",
    ",",
    ":",
    "\"",
    "<",
    "/>",
    "&amp;",
    "-",
];

#[derive(Clone, Debug)]
enum Edit {
    /// Token `at` (modulo the count) becomes `HOSTILE[value]` or, for odd `value`s, another
    /// token of the document.
    Replace {
        at: usize,
        value: usize,
    },
    Delete {
        at: usize,
    },
    /// Tokens `at..at + len` appear twice.
    Repeat {
        at: usize,
        len: usize,
    },
    /// The document ends after `at` bytes.
    Truncate {
        at: usize,
    },
    /// Byte `at` is XOR-ed with `mask` (binary formats).
    Flip {
        at: usize,
        mask: u8,
    },
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        4 => (any::<usize>(), any::<usize>()).prop_map(|(at, value)| Edit::Replace { at, value }),
        2 => any::<usize>().prop_map(|at| Edit::Delete { at }),
        1 => (any::<usize>(), 1usize..8).prop_map(|(at, len)| Edit::Repeat { at, len }),
        1 => any::<usize>().prop_map(|at| Edit::Truncate { at }),
        2 => (any::<usize>(), 1u8..=255).prop_map(|(at, mask)| Edit::Flip { at, mask }),
    ]
}

/// Runs of letters, digits and `.+-_` are tokens; every other byte is one.
fn tokens(text: &[u8]) -> Vec<Vec<u8>> {
    let word = |b: u8| b.is_ascii_alphanumeric() || b".+-_".contains(&b);
    let mut out: Vec<Vec<u8>> = Vec::new();
    for &b in text {
        match out.last_mut() {
            Some(last) if word(b) && last.last().is_some_and(|&l| word(l)) => last.push(b),
            _ => out.push(vec![b]),
        }
    }
    out
}

fn mutate(seed: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut toks = tokens(seed);
    let mut truncate = None;
    let mut flips = Vec::new();
    for e in edits {
        let n = toks.len().max(1);
        match *e {
            Edit::Replace { at, value } => {
                if toks.is_empty() {
                    continue;
                }
                let replacement = if value % 2 == 0 {
                    HOSTILE[value / 2 % HOSTILE.len()].as_bytes().to_vec()
                } else {
                    toks[value / 2 % toks.len()].clone()
                };
                toks[at % n] = replacement;
            }
            Edit::Delete { at } => {
                if !toks.is_empty() {
                    toks.remove(at % n);
                }
            }
            Edit::Repeat { at, len } => {
                let start = at % n;
                let end = (start + len).min(toks.len());
                let copy: Vec<_> = toks[start..end].to_vec();
                toks.splice(end..end, copy);
            }
            Edit::Truncate { at } => truncate = Some(at),
            Edit::Flip { at, mask } => flips.push((at, mask)),
        }
    }
    let mut bytes: Vec<u8> = toks.concat();
    for (at, mask) in flips {
        if !bytes.is_empty() {
            let i = at % bytes.len();
            bytes[i] ^= mask;
        }
    }
    if let Some(at) = truncate {
        bytes.truncate(at % (bytes.len() + 1));
    }
    bytes
}

fn cases() -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(200)
}

/// Feeds `cases()` mutations of the seeds to `read`; a panic fails the test (proptest catches
/// it and shrinks the input).
fn fuzz(reader: &str, seeds: &[Vec<u8>], read: impl Fn(&[u8])) {
    let cases = cases();
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    let strategy = (0..seeds.len(), prop::collection::vec(edit(), 1..6));
    let start = Instant::now();
    runner
        .run(&strategy, |(seed, edits)| {
            read(&mutate(&seeds[seed], &edits));
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{reader}: {e}"));
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "{reader}: {cases} inputs, no panic, {:.0} inputs/s",
        f64::from(cases) / seconds
    );
}

/// A scratch folder in memory where the system has one (the readers open files).
fn scratch_dir() -> tempfile::TempDir {
    let shm = Path::new("/dev/shm");
    if shm.is_dir() {
        tempfile::tempdir_in(shm).unwrap()
    } else {
        tempfile::tempdir().unwrap()
    }
}

/// A scratch file that the reader under test opens.
fn scratch(name: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = scratch_dir();
    let path = dir.path().join(name);
    (dir, path)
}

fn text_seed(path: &str) -> Vec<u8> {
    std::fs::read(Path::new(WORKSPACE).join(path)).unwrap()
}

#[test]
fn fuzz_results_csv() {
    let seed = b"scene_id,im_id,obj_id,score,R,t,time\n\
        48,1,5,0.9,1 0 0 0 1 0 0 0 1,10 -20 700,0.05\n\
        48,1,6,0.4,0 -1 0 1 0 0 0 0 1,0 0 650,0.05\n"
        .to_vec();
    fuzz("results CSV", &[seed], |input| {
        let _ = parse_bop_results(Path::new("fuzz.csv"), &String::from_utf8_lossy(input));
    });
}

#[test]
fn fuzz_bop_scene_json() {
    let gt = br#"{"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 700], "obj_id": 1}, {"cam_R_m2c": [0, -1, 0, 1, 0, 0, 0, 0, 1], "cam_t_m2c": [50, 0, 800], "obj_id": 2}]}"#;
    let info = br#"{"0": [{"bbox_obj": [1, 2, 30, 40], "bbox_visib": [1, 2, 30, 40], "px_count_all": 100, "px_count_valid": 90, "px_count_visib": 80, "visib_fract": 0.8}, {"bbox_obj": [-1, -1, -1, -1], "bbox_visib": [-1, -1, -1, -1], "px_count_all": 0, "px_count_valid": 0, "px_count_visib": 0, "visib_fract": 0.0}]}"#;
    let camera = br#"{"0": {"cam_K": [537.4, 0, 319.5, 0, 537.4, 239.5, 0, 0, 1], "depth_scale": 0.1, "cam_R_w2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_w2c": [0, 0, 0]}}"#;
    let files = ["scene_gt.json", "scene_gt_info.json", "scene_camera.json"];
    let seeds = [gt.to_vec(), info.to_vec(), camera.to_vec()];
    let dir = scratch_dir();
    let scene = dir.path().join("000000");
    std::fs::create_dir_all(&scene).unwrap();
    // Each seed index mutates its own file; the two others stay valid.
    let tagged: Vec<Vec<u8>> = (0..3)
        .map(|k| {
            let mut s = vec![k as u8];
            s.extend(&seeds[k]);
            s
        })
        .collect();
    fuzz("BOP scene JSON", &tagged, |input| {
        let Some((&k, body)) = input.split_first() else {
            return;
        };
        let k = usize::from(k) % 3;
        for (j, file) in files.iter().enumerate() {
            let bytes: &[u8] = if j == k { body } else { &seeds[j] };
            std::fs::write(scene.join(file), bytes).unwrap();
        }
        if let Ok(scene) = BopScene::open(&scene) {
            for im in scene.image_ids() {
                let _ = scene.targets(im, 0.1);
                let _ = scene.load_masks(im);
            }
        }
    });
}

#[test]
fn fuzz_camera_and_models_info_json() {
    let camera = br#"{"cx": 319.5, "cy": 239.5, "depth_scale": 0.1, "fx": 537.4, "fy": 537.4, "height": 480, "width": 640}"#;
    let (_d, path) = scratch("camera.json");
    fuzz("camera.json", &[camera.to_vec()], |input| {
        std::fs::write(&path, input).unwrap();
        let _ = CameraInfo::read(&path);
    });
    let info = br#"{"1": {"diameter": 120.4, "min_x": -34, "min_y": -34, "min_z": -51, "size_x": 68, "size_y": 68, "size_z": 102, "symmetries_continuous": [{"axis": [0, 0, 1], "offset": [0, 0, 0]}]}, "2": {"diameter": 90, "min_x": -1, "min_y": -1, "min_z": -1, "size_x": 2, "size_y": 2, "size_z": 2, "symmetries_discrete": [[-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]]}}"#;
    let (_d, path) = scratch("models_info.json");
    fuzz("models_info.json", &[info.to_vec()], |input| {
        std::fs::write(&path, input).unwrap();
        let _ = ModelsInfo::read(&path);
    });
}

fn png(image: image::DynamicImage) -> Vec<u8> {
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .unwrap();
    bytes
}

#[test]
fn fuzz_png_depth_masks_and_colour() {
    let depth = png(image::DynamicImage::ImageLuma16(
        image::ImageBuffer::from_fn(8, 6, |u, v| image::Luma([(1000 + 37 * u + 101 * v) as u16])),
    ));
    let mask = png(image::DynamicImage::ImageLuma8(
        image::ImageBuffer::from_fn(8, 6, |u, _| image::Luma([if u < 4 { 255 } else { 0 }])),
    ));
    let rgb = png(image::DynamicImage::ImageRgb8(image::ImageBuffer::from_fn(
        8,
        6,
        |u, v| image::Rgb([u as u8 * 30, v as u8 * 40, 7]),
    )));
    let (_d, path) = scratch("image.png");
    fuzz("PNG (depth, mask, colour)", &[depth, mask, rgb], |input| {
        std::fs::write(&path, input).unwrap();
        let _ = raster::read_u16(&path);
        let _ = raster::read_u8(&path);
        let _ = raster::read_rgb(&path);
    });
}

#[test]
fn fuzz_obj_and_ply_meshes() {
    let obj = b"mtllib none.mtl\nv 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n\
        f 1/1/1 3/3/1 2/2/1\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
        .to_vec();
    let (_d, path) = scratch("mesh.obj");
    fuzz("OBJ", &[obj], |input| {
        std::fs::write(&path, input).unwrap();
        let _ = load_mesh(&path, LengthUnit::Metres);
    });
    let ascii = b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
        property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n\
        element face 4\nproperty list uchar int vertex_indices\nend_header\n\
        0 0 0 255 0 0\n50 0 0 0 255 0\n0 50 0 0 0 255\n0 0 50 9 9 9\n\
        3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
        .to_vec();
    let mut binary = b"ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n\
        property float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\n\
        end_header\n"
        .to_vec();
    for p in [[0f32, 0., 0.], [50., 0., 0.], [0., 50., 0.], [0., 0., 50.]] {
        for c in p {
            binary.extend(c.to_le_bytes());
        }
    }
    for f in [[0i32, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]] {
        binary.push(3);
        for i in f {
            binary.extend(i.to_le_bytes());
        }
    }
    let (_d, path) = scratch("mesh.ply");
    fuzz("PLY (ascii, binary)", &[ascii, binary], |input| {
        std::fs::write(&path, input).unwrap();
        let _ = load_mesh(&path, LengthUnit::Millimetres);
    });
}

#[test]
fn fuzz_yaml_configs_and_manifest() {
    let seeds = [
        text_seed("configs/synth.yaml"),
        text_seed("configs/protocol.yaml"),
        text_seed("configs/server.yaml"),
    ];
    fuzz("YAML configs (synth, protocol, server)", &seeds, |input| {
        let text = String::from_utf8_lossy(input);
        if let Ok(c) = parse_yaml::<SynthConfig>(&text) {
            let _ = c.validate();
        }
        if let Ok(c) = parse_yaml::<ProtocolConfig>(&text) {
            let _ = c.validate();
        }
        if let Ok(c) = parse_yaml::<ServerConfig>(&text) {
            let _ = c.validate();
        }
    });
}

#[test]
fn fuzz_model_manifest() {
    let (_d, path) = scratch("manifest.yaml");
    fuzz(
        "model manifest",
        &[text_seed("models/default/manifest.yaml")],
        |input| {
            std::fs::write(&path, input).unwrap();
            let _ = Manifest::load(&path);
        },
    );
}

#[test]
fn fuzz_urdf_and_stl() {
    let dir = scratch_dir();
    let stl_path = dir.path().join("part.stl");
    let urdf = br#"<?xml version="1.0"?>
<robot name="fuzz">
  <link name="base"><collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><box size="0.2 0.2 0.2"/></geometry></collision></link>
  <link name="arm"><collision><geometry><cylinder radius="0.03" length="0.4"/></geometry></collision></link>
  <link name="hand"><collision><geometry><mesh filename="part.stl" scale="0.001 0.001 0.001"/></geometry></collision></link>
  <joint name="lift" type="prismatic"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="0" upper="0.5" effort="10" velocity="0.1"/></joint>
  <joint name="wrist" type="revolute"><parent link="arm"/><child link="hand"/><origin xyz="0 0 0.4" rpy="0 1.57 0"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/><mimic joint="lift" multiplier="2" offset="0.1"/></joint>
</robot>"#
        .to_vec();
    let stl = b"solid part\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 10 0 0\nvertex 0 10 0\nendloop\nendfacet\nendsolid part\n";
    std::fs::write(&stl_path, stl).unwrap();
    let packages = PackageMap::new();
    fuzz("URDF", std::slice::from_ref(&urdf), |input| {
        let _ = RobotModel::from_urdf_str(
            &String::from_utf8_lossy(input),
            Path::new("fuzz.urdf"),
            dir.path(),
            &packages,
        );
    });
    let mut binary = vec![0u8; 80];
    binary.extend(2u32.to_le_bytes());
    for tri in [
        [[0f32, 0., 0.], [10., 0., 0.], [0., 10., 0.]],
        [[0., 0., 0.], [0., 10., 0.], [0., 0., 10.]],
    ] {
        binary.extend([0u8; 12]);
        for v in tri {
            for c in v {
                binary.extend(c.to_le_bytes());
            }
        }
        binary.extend([0u8; 2]);
    }
    let urdf_text = String::from_utf8(urdf).unwrap();
    fuzz(
        "STL (ascii, binary; through the URDF)",
        &[stl.to_vec(), binary],
        |input| {
            std::fs::write(&stl_path, input).unwrap();
            let _ = RobotModel::from_urdf_str(
                &urdf_text,
                Path::new("fuzz.urdf"),
                dir.path(),
                &packages,
            );
        },
    );
}

/// The send_goal request of `densegrasp_msgs/action/Pick` as it travels (goal id, goal).
#[derive(Serialize, Deserialize)]
struct SendGoalRequest {
    goal_id: [u8; 16],
    goal: PickGoal,
}

#[test]
fn fuzz_ros2_goal_message() {
    let request = SendGoalRequest {
        goal_id: [7; 16],
        goal: PickGoal {
            object_name: "011_banana".into(),
            max_attempts: 3,
            plan_only: false,
            time_limit: 30.0,
        },
    };
    let seed = cdr_encoding::to_vec::<_, byteorder::LittleEndian>(&request).unwrap();
    let limits =
        parse_yaml::<ServerConfig>(&String::from_utf8(text_seed("configs/server.yaml")).unwrap())
            .unwrap()
            .goals;
    let objects = ["011_banana".to_string(), "005_tomato_soup_can".to_string()].into();
    fuzz("ROS 2 Pick goal (CDR)", &[seed], |input| {
        let Ok((r, _)) =
            cdr_encoding::from_bytes::<SendGoalRequest, byteorder::LittleEndian>(input)
        else {
            return;
        };
        // What the server does next: a decoded goal is judged, and an accepted one is within
        // the server's limits.
        if let Ok(spec) = validate_goal(&r.goal, &limits, &objects) {
            assert!(spec.attempts >= 1 && spec.attempts <= limits.max_attempts);
            assert!(spec.time_limit.as_secs_f64() <= limits.max_time_limit);
        }
    });
}
