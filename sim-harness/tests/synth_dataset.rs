//! A small dataset written by `synthesize`, checked through the BOP reader against the
//! geometry: masks, visibility, depth, poses, determinism, and refusals of bad input.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use densegrasp_core::config::load_yaml;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use indicatif::ProgressBar;
use nalgebra::{Isometry3, Point3};
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::TriMesh;
use perception::bop::BopDataset;
use sim_harness::synth::{synthesize, Occlusion, Split, SynthConfig, SynthError, Synthesizer};

const CONFIG: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../configs/synth.yaml");

/// configs/synth.yaml, small, without its randomization: plain renders, whose masks, depth
/// and poses agree exactly.
fn small_config() -> SynthConfig {
    let mut config = load_yaml::<SynthConfig>(Path::new(CONFIG)).unwrap();
    config.scenes = 2; // one train scene, one test scene
    config.views_per_scene = 2;
    config.randomization = None;
    config
}

fn config_dir() -> &'static Path {
    Path::new(CONFIG).parent().unwrap()
}

fn write(config: &SynthConfig, out: &Path) -> Result<PathBuf, SynthError> {
    synthesize(config, config_dir(), out, &ProgressBar::hidden()).map(|r| r.root)
}

/// Every file below `root`, by relative path.
fn files(root: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else {
                let bytes = std::fs::read(&path).unwrap();
                out.insert(path.strip_prefix(root).unwrap().to_path_buf(), bytes);
            }
        }
    }
    out
}

#[test]
fn written_dataset_is_complete_consistent_and_deterministic() {
    let tmp = tempfile::tempdir().unwrap();
    let config = small_config();
    let root = write(&config, &tmp.path().join("a")).unwrap();
    let synth = Synthesizer::new(config.clone(), config_dir()).unwrap();
    let catalog = synth.catalog();
    let dataset = BopDataset::open(&root).unwrap();

    // Layout: every file of the BOP layout, plus the occlusion files and the config copy.
    let all = files(&root);
    for name in [
        "camera.json",
        "models/models_info.json",
        "synth_config.yaml",
    ] {
        assert!(all.contains_key(Path::new(name)), "{name} missing");
    }
    for id in 1..=5 {
        assert!(all.contains_key(&PathBuf::from(format!("models/obj_{id:06}.ply"))));
    }
    let copy: SynthConfig =
        serde_saphyr::from_str(std::str::from_utf8(&all[Path::new("synth_config.yaml")]).unwrap())
            .unwrap();
    assert_eq!(copy, config);
    let mut splits: Vec<&str> = dataset.splits().collect();
    splits.sort();
    assert_eq!(splits, ["test", "train"]);
    assert_eq!(dataset.scene_ids("train").unwrap(), [0]);
    assert_eq!(dataset.scene_ids("test").unwrap(), [0]);

    let mut checked_instances = 0;
    for (split_name, split) in [("train", Split::Train), ("test", Split::Test)] {
        for &scene_id in dataset.scene_ids(split_name).unwrap() {
            let scene = dataset.scene(split_name, scene_id).unwrap();
            let expected = synth.scene_views(split, scene_id).unwrap();
            let occlusion: BTreeMap<u32, Vec<Occlusion>> = serde_json::from_slice(
                &std::fs::read(scene.dir().join("scene_occlusion.json")).unwrap(),
            )
            .unwrap();
            let mut world_poses: BTreeMap<(u32, usize), Isometry3<f64>> = BTreeMap::new();
            for (im_id, view) in scene.image_ids().zip(&expected) {
                let frame = scene.load_frame(im_id).unwrap();
                let masks = scene.load_masks(im_id).unwrap();
                let gt = &scene.gt[&im_id];
                let info = &scene.gt_info[&im_id];
                let cam = &scene.cameras[&im_id];

                // Round trip: the files hold what was rendered, up to depth quantisation.
                assert_eq!(frame.rgb, view.rgbd.rgb);
                let half_unit = config.depth_scale / 2.0 / 1000.0 + 1e-7;
                for (a, b) in frame.depth.iter().zip(&view.rgbd.depth) {
                    assert!(f64::from((a - b).abs()) <= half_unit, "{a} vs {b}");
                }
                assert_eq!(masks, view.masks);
                assert_eq!(info, &view.infos);
                assert_eq!(occlusion[&im_id], view.occlusion);
                assert_eq!(gt.len(), view.instances.len());
                for (read, made) in gt.iter().zip(&view.instances) {
                    assert_eq!(read.obj_id, made.obj_id);
                    let d = read.pose.inverse() * made.pose;
                    assert!(d.translation.vector.norm() < 1e-6 && d.rotation.angle() < 1e-6);
                }

                let camera_from_world = cam.camera_from_world.expect("cam_R_w2c written");
                for (k, ((g, m), i)) in gt.iter().zip(&masks).zip(info).enumerate() {
                    let model = catalog.by_id(g.obj_id).unwrap();
                    // visib_fract agrees with the mask files.
                    let count = |mask: &[bool]| mask.iter().filter(|v| **v).count() as u64;
                    assert_eq!(i.px_count_all, count(&m.full));
                    assert_eq!(i.px_count_visib, count(&m.visible));
                    assert!(m.visible.iter().zip(&m.full).all(|(v, f)| !v || *f));
                    if i.px_count_all > 0 {
                        let fract = count(&m.visible) as f64 / count(&m.full) as f64;
                        assert!((i.visib_fract - fract).abs() < 1e-12);
                    }
                    // The static scene: every view implies the same world pose of an object.
                    let world = camera_from_world.inverse() * g.pose;
                    let key = (g.obj_id, k);
                    if let Some(first) = world_poses.get(&key) {
                        let d = first.inverse() * world;
                        assert!(d.translation.vector.norm() < 1e-5 && d.rotation.angle() < 1e-6);
                    }
                    world_poses.insert(key, world);
                    // It rests on the table top.
                    let lowest = model
                        .mesh
                        .positions
                        .iter()
                        .map(|p| (world * p).z)
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        (lowest - config.scene.table.height).abs() < 1e-5,
                        "{lowest}"
                    );

                    if i.px_count_visib < 200 {
                        continue;
                    }
                    checked_instances += 1;
                    check_pose_against_images(model, &g.pose, &frame, &m.visible);
                }
            }
        }
    }
    assert!(
        checked_instances >= 6,
        "only {checked_instances} well-visible instances"
    );

    // Determinism: a second run gives the same bytes.
    let again = write(&config, &tmp.path().join("b")).unwrap();
    let second = files(&again);
    assert_eq!(
        all.keys().collect::<Vec<_>>(),
        second.keys().collect::<Vec<_>>()
    );
    for (path, bytes) in &all {
        assert!(
            bytes == &second[path],
            "{} differs between runs",
            path.display()
        );
    }
}

/// configs/synth.yaml as it is, randomization on: the same seed gives the same bytes, another
/// seed other images; the randomization changes what the plain config renders; every image
/// records which of the config's cameras took it.
#[test]
fn randomized_synthesis_is_deterministic_in_its_seed() {
    let tmp = tempfile::tempdir().unwrap();
    let mut config = load_yaml::<SynthConfig>(Path::new(CONFIG)).unwrap();
    assert!(
        config.randomization.is_some(),
        "configs/synth.yaml randomizes"
    );
    config.scenes = 2;
    config.views_per_scene = 4;
    let a = files(&write(&config, &tmp.path().join("a")).unwrap());
    let b = files(&write(&config, &tmp.path().join("b")).unwrap());
    assert_eq!(a, b, "same config and seed, same bytes");
    let rgb = |files: &BTreeMap<PathBuf, Vec<u8>>| -> Vec<Vec<u8>> {
        files
            .iter()
            .filter(|(p, _)| p.to_string_lossy().contains("/rgb/"))
            .map(|(_, bytes)| bytes.clone())
            .collect()
    };
    let mut reseeded = config.clone();
    reseeded.seed += 1;
    let c = files(&write(&reseeded, &tmp.path().join("c")).unwrap());
    assert!(rgb(&a).iter().zip(&rgb(&c)).all(|(x, y)| x != y));
    let plain = SynthConfig {
        randomization: None,
        ..config.clone()
    };
    let plain = files(&write(&plain, &tmp.path().join("d")).unwrap());
    assert!(rgb(&a).iter().zip(&rgb(&plain)).all(|(x, y)| x != y));

    let dataset = BopDataset::open(tmp.path().join("a")).unwrap();
    let cameras = config.cameras();
    assert_eq!(cameras.len(), 2);
    let mut used = std::collections::BTreeSet::new();
    for split in ["train", "test"] {
        for &scene_id in dataset.scene_ids(split).unwrap() {
            let scene = dataset.scene(split, scene_id).unwrap();
            for im_id in scene.image_ids() {
                let k = scene.cameras[&im_id].cam_k;
                let which = cameras
                    .iter()
                    .position(|c| (c.fx - k[0]).abs() < 1e-6 && (c.cx - k[2]).abs() < 1e-6)
                    .expect("an image's camera is one of the config's");
                used.insert(which);
                // Ground truth stays consistent: the visible mask lies inside the full one.
                for m in scene.load_masks(im_id).unwrap() {
                    assert!(m.visible.iter().zip(&m.full).all(|(v, f)| !v || *f));
                }
            }
        }
    }
    assert_eq!(used.len(), 2, "8 views use both cameras");
}

/// Model points that the depth image shows (|projected z − depth| < 1 cm) fall into the
/// visible mask; the depth inside the mask lies on the posed model surface.
fn check_pose_against_images(
    model: &densegrasp_core::ObjectModel,
    pose: &Isometry3<f64>,
    frame: &densegrasp_core::RgbdFrame,
    visible: &[bool],
) {
    let cam = &frame.intrinsics;
    let width = cam.width as usize;
    let (mut shown, mut inside) = (0, 0);
    for p in &model.points {
        let q = pose * p;
        if let Some((u, v)) = cam.pixel_of(&q) {
            let i = v as usize * width + u as usize;
            let d = f64::from(frame.depth[i]);
            if d > 0.0 && (q.z - d).abs() < 0.01 {
                shown += 1;
                inside += usize::from(visible[i]);
            }
        }
    }
    assert!(shown > 0);
    let share = inside as f64 / shown as f64;
    assert!(
        share >= 0.95,
        "{}: {share:.3} of shown points in mask_visib",
        model.name
    );

    let vertices: Vec<Point3<f64>> = model.mesh.positions.iter().map(|p| pose * p).collect();
    let surface = TriMesh::new(vertices, model.mesh.triangles.clone()).unwrap();
    let mut errors: Vec<f64> = (0..visible.len())
        .filter(|&i| visible[i] && frame.depth[i] > 0.0)
        .map(|i| {
            let p = cam.back_project(
                (i % width) as f64,
                (i / width) as f64,
                f64::from(frame.depth[i]),
            );
            surface.distance_to_local_point(&p, true)
        })
        .collect();
    errors.sort_by(f64::total_cmp);
    let median = errors[errors.len() / 2];
    let p90 = errors[errors.len() * 9 / 10];
    // Sensor noise σ ≈ 1.4 mm·(z/1 m)² plus disparity steps of ~3 mm at 1 m.
    assert!(
        median < 0.003 && p90 < 0.008,
        "{}: median {median}, p90 {p90}",
        model.name
    );
}

#[test]
fn a_table_too_small_names_the_field_and_leaves_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("small_table");
    let mut config = small_config();
    config.scene.table.size = [0.3, 0.3];
    config.scene.placement.max_attempts = 30;
    let err = write(&config, &out).unwrap_err();
    assert!(err.to_string().contains("table.size"), "{err}");
    assert_eq!(
        std::fs::read_dir(tmp.path()).unwrap().count(),
        0,
        "leftovers in the folder"
    );
}

#[test]
fn a_camera_looking_away_names_the_field_and_leaves_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("away");
    let mut config = small_config();
    config.scene.camera.pan_offset_deg = [80.0, 100.0];
    let err = write(&config, &out).unwrap_err();
    assert!(err.to_string().contains("camera.pan_offset_deg"), "{err}");
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0);
}

#[test]
fn an_existing_dataset_is_not_overwritten() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("keep.txt"), b"mine").unwrap();
    let err = write(&small_config(), tmp.path()).unwrap_err();
    assert!(matches!(err, SynthError::OutputExists { .. }), "{err}");
    assert_eq!(std::fs::read(tmp.path().join("keep.txt")).unwrap(), b"mine");
}

#[test]
fn config_errors_name_the_file_and_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(CONFIG)
        .unwrap()
        .replace("views_per_scene: 3", "views_per_scene: 0");
    let path = tmp.path().join("bad.yaml");
    std::fs::write(&path, text).unwrap();
    let err = load_yaml::<SynthConfig>(&path).unwrap_err().to_string();
    assert!(
        err.contains("bad.yaml") && err.contains("views_per_scene"),
        "{err}"
    );
    let text = std::fs::read_to_string(CONFIG)
        .unwrap()
        .replace("tilt_deg: [35.0, 60.0]", "tilt_deg: [-10.0, 60.0]");
    std::fs::write(&path, text).unwrap();
    let err = load_yaml::<SynthConfig>(&path).unwrap_err().to_string();
    assert!(
        err.contains("bad.yaml") && err.contains("camera.tilt_deg"),
        "{err}"
    );
}
