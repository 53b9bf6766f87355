use std::path::Path;

use densegrasp_core::testing::shared_asset;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use super::*;
use densegrasp_core::CameraIntrinsics;
use densegrasp_core::RgbdFrame;
use densegrasp_core::{ObjectModel, Symmetry};

const W: u32 = 8;
const H: u32 = 6;

fn camera() -> CameraInfo {
    CameraInfo {
        intrinsics: CameraIntrinsics {
            width: W,
            height: H,
            fx: 10.0,
            fy: 11.0,
            cx: 3.5,
            cy: 2.5,
        },
        depth_scale: 0.1,
    }
}

/// A frame with varied colour and depth (some pixels without depth), and two instances whose
/// masks are rectangles, the second partly hidden by the first.
fn sample_image() -> (RgbdFrame, Vec<GtInstance>, Vec<InstanceMasks>) {
    let n = (W * H) as usize;
    let rgb = (0..3 * n).map(|i| (i * 37 % 256) as u8).collect();
    let depth = (0..n)
        .map(|i| {
            if i % 7 == 0 {
                0.0
            } else {
                0.3 + 0.0123457 * i as f32
            }
        })
        .collect();
    let frame = RgbdFrame::new(camera().intrinsics, rgb, depth).unwrap();
    let rect = |x0: u32, y0: u32, x1: u32, y1: u32| -> Vec<bool> {
        (0..n as u32)
            .map(|i| (x0..=x1).contains(&(i % W)) && (y0..=y1).contains(&(i / W)))
            .collect()
    };
    let first = rect(1, 1, 3, 3);
    let second_full = rect(3, 2, 6, 4);
    let second_visible = second_full
        .iter()
        .zip(&first)
        .map(|(s, f)| *s && !f)
        .collect();
    let pose = |t: [f64; 3], r: [f64; 3]| {
        Isometry3::from_parts(
            Translation3::new(t[0], t[1], t[2]),
            UnitQuaternion::from_scaled_axis(Vector3::from(r)),
        )
    };
    let instances = vec![
        GtInstance {
            obj_id: 1,
            pose: pose([0.01, -0.02, 0.7], [0.3, -1.2, 2.5]),
        },
        GtInstance {
            obj_id: 7,
            pose: pose([-0.15, 0.05, 1.3], [-2.0, 0.1, 0.4]),
        },
    ];
    let masks = vec![
        InstanceMasks {
            full: first.clone(),
            visible: first,
        },
        InstanceMasks {
            full: second_full,
            visible: second_visible,
        },
    ];
    (frame, instances, masks)
}

fn cube_model(id: u32, symmetry: Symmetry) -> ObjectModel {
    let mut mesh = unit_cube();
    mesh.positions
        .iter_mut()
        .for_each(|p| *p = Point3::from(p.coords * 0.06 - Vector3::repeat(0.03)));
    ObjectModel::from_mesh(id, format!("cube{id}"), mesh, symmetry, 0.2, 50, 3).unwrap()
}

fn models() -> Vec<ObjectModel> {
    let mut symmetric = Symmetry::about_axis(Vector3::new(0.0, 0.0, 2.0));
    symmetric.continuous[0].offset = Point3::new(0.001, 0.0, -0.002);
    symmetric.discrete.push(Isometry3::new(
        Vector3::new(0.0, 0.0, 0.004),
        Vector3::new(std::f64::consts::PI, 0.0, 0.0),
    ));
    vec![cube_model(1, Symmetry::none()), cube_model(7, symmetric)]
}

/// Writes a one-scene dataset with the sample image as image 4 of `train_synt/000002`.
fn write_sample(root: &Path) -> (RgbdFrame, Vec<GtInstance>, Vec<GtInfo>, Vec<InstanceMasks>) {
    let (frame, instances, masks) = sample_image();
    let infos: Vec<GtInfo> = masks
        .iter()
        .map(|m| GtInfo::from_masks(&m.full, &m.visible, &frame.depth, W))
        .collect();
    let writer = DatasetWriter::create(root, &camera(), IfExists::Refuse).unwrap();
    writer.write_models(&models()).unwrap();
    let mut scene = writer.scene("train_synt", 2).unwrap();
    let camera_from_world = Some(Isometry3::new(
        Vector3::new(0.1, 0.2, 1.5),
        Vector3::new(2.0, 0.0, 0.0),
    ));
    scene
        .add_image(
            4,
            &ImageRecord {
                frame: &frame,
                depth_scale: 0.1,
                camera_from_world,
                instances: &instances,
                infos: &infos,
                masks: &masks,
            },
        )
        .unwrap();
    scene.finish().unwrap();
    assert_eq!(writer.finish().unwrap(), root);
    (frame, instances, infos, masks)
}

fn assert_isometry_close(a: &Isometry3<f64>, b: &Isometry3<f64>, tol: f64) {
    let d = (a.to_homogeneous() - b.to_homogeneous()).abs().max();
    assert!(d < tol, "{a} vs {b}");
}

#[test]
fn dataset_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("synth");
    let (frame, instances, infos, masks) = write_sample(&root);
    assert!(!dir.path().join("synth.partial").exists());
    for file in [
        "rgb/000004.png",
        "depth/000004.png",
        "mask/000004_000001.png",
        "mask_visib/000004_000000.png",
    ] {
        assert!(
            root.join("train_synt/000002").join(file).is_file(),
            "{file}"
        );
    }

    let dataset = BopDataset::open(&root).unwrap();
    assert_eq!(dataset.camera(), Some(&camera()));
    assert_eq!(dataset.splits().collect::<Vec<_>>(), vec!["train_synt"]);
    assert_eq!(dataset.scene_ids("train_synt").unwrap(), &[2]);
    let scene = dataset.scene("train_synt", 2).unwrap();
    assert_eq!(scene.image_ids().collect::<Vec<_>>(), vec![4]);
    let cam = &scene.cameras[&4];
    assert_eq!(cam.cam_k, camera().intrinsics.k_row_major());
    assert_eq!(cam.depth_scale, 0.1);
    let w2c = Isometry3::new(Vector3::new(0.1, 0.2, 1.5), Vector3::new(2.0, 0.0, 0.0));
    assert_isometry_close(&cam.camera_from_world.unwrap(), &w2c, 1e-12);
    for (got, want) in scene.gt[&4].iter().zip(&instances) {
        assert_eq!(got.obj_id, want.obj_id);
        assert_isometry_close(&got.pose, &want.pose, 1e-12);
    }
    assert_eq!(scene.gt_info[&4], infos);

    let back = scene.load_frame(4).unwrap();
    assert_eq!(back.intrinsics, frame.intrinsics);
    assert_eq!(back.rgb, frame.rgb);
    // Quantisation: within depth_scale / 2 = 0.05 mm (plus f32 rounding).
    for (got, want) in back.depth.iter().zip(&frame.depth) {
        assert!((got - want).abs() <= 0.05e-3 + 1e-6, "{got} vs {want}");
        assert_eq!(*got == 0.0, *want == 0.0);
    }
    assert_eq!(scene.load_masks(4).unwrap(), masks);

    let written = models();
    let info = dataset.models_info().unwrap();
    assert_eq!(info.objects.keys().copied().collect::<Vec<_>>(), vec![1, 7]);
    let sym = &info.objects[&7].symmetry;
    let want = &written[1].symmetry;
    assert_isometry_close(&sym.discrete[0], &want.discrete[0], 1e-12);
    assert!((sym.continuous[0].axis.into_inner() - Vector3::z()).norm() < 1e-12);
    assert!((sym.continuous[0].offset - want.continuous[0].offset).norm() < 1e-12);
    assert!(info.objects[&1].symmetry == Symmetry::none());
    let loaded = dataset
        .load_models(&ModelLoading {
            n_points: 40,
            seed: 1,
            density: 1000.0,
        })
        .unwrap();
    for (got, want) in loaded.iter().zip(&written) {
        assert_eq!(got.id, want.id);
        assert_eq!(got.points.len(), 40);
        assert!((got.diameter - want.diameter).abs() < 1e-12);
        assert!((got.bbox.min - want.bbox.min).norm() < 1e-8);
        assert_eq!(got.mesh.triangles, want.mesh.triangles);
        assert_eq!(got.mesh.colors, want.mesh.colors);
        // 1000 kg/m³ × (6 cm)³.
        assert!((got.mass - 0.216).abs() < 1e-6, "{}", got.mass);
    }
}

#[test]
fn existing_root_is_refused_unless_overwriting() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("data");
    std::fs::create_dir(&root).unwrap();
    std::fs::write(root.join("keep.txt"), "precious").unwrap();
    let err = DatasetWriter::create(&root, &camera(), IfExists::Refuse)
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("not empty") && err.contains("data"), "{err}");
    assert!(root.join("keep.txt").exists());

    let writer = DatasetWriter::create(&root, &camera(), IfExists::Overwrite).unwrap();
    // The old dataset stays until the new one is complete.
    assert!(root.join("keep.txt").exists());
    writer.finish().unwrap();
    assert!(!root.join("keep.txt").exists());
    assert!(root.join("camera.json").is_file());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn unfinished_scene_keeps_the_dataset_partial() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("data");
    let writer = DatasetWriter::create(&root, &camera(), IfExists::Refuse).unwrap();
    let scene = writer.scene("train", 0).unwrap();
    assert!(writer.scene("train", 0).is_err(), "a scene opens once");
    drop(scene);
    let err = writer.finish().unwrap_err().to_string();
    assert!(
        err.contains("train/000000") && err.contains("not finished"),
        "{err}"
    );
    assert!(!root.exists());
    assert!(dir.path().join("data.partial").exists());
}

#[test]
fn bad_images_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let writer = DatasetWriter::create(dir.path().join("d"), &camera(), IfExists::Refuse).unwrap();
    let mut scene = writer.scene("train", 1).unwrap();
    let (mut frame, instances, masks) = sample_image();
    let infos = vec![GtInfo::from_masks(&masks[0].full, &masks[0].visible, &frame.depth, W); 2];
    frame.depth[9] = 7.0; // 70000 units at 0.1 mm
    let record = ImageRecord {
        frame: &frame,
        depth_scale: 0.1,
        camera_from_world: None,
        instances: &instances,
        infos: &infos,
        masks: &masks,
    };
    let err = scene.add_image(0, &record).unwrap_err().to_string();
    assert!(
        err.contains("frame.depth[1, 1]") && err.contains("16-bit"),
        "{err}"
    );
    let err = scene
        .add_image(
            0,
            &ImageRecord {
                infos: &infos[..1],
                ..record
            },
        )
        .unwrap_err()
        .to_string();
    assert!(err.contains("2 instances but 1 infos"), "{err}");
}

#[test]
fn reads_lmo_camera_scene_and_models_info() {
    let Some(lmo_root) = shared_asset("lmo") else {
        return;
    };
    let dataset = BopDataset::open(&lmo_root).unwrap();
    let camera = dataset.camera().unwrap();
    assert_eq!(
        (camera.intrinsics.width, camera.intrinsics.height),
        (640, 480)
    );
    assert_eq!((camera.intrinsics.fx, camera.depth_scale), (572.4114, 1.0));
    assert_eq!(dataset.splits().collect::<Vec<_>>(), vec!["test"]);
    assert_eq!(dataset.scene_ids("test").unwrap(), &[2]);

    let scene = dataset.scene("test", 2).unwrap();
    assert_eq!(scene.cameras.len(), 200);
    assert_eq!(scene.gt.len(), 200);
    assert_eq!(scene.gt.values().map(Vec::len).sum::<usize>(), 1517);
    assert_eq!(scene.gt_info.values().map(Vec::len).sum::<usize>(), 1517);
    let first = &scene.gt[&3][0];
    assert_eq!(first.obj_id, 1);
    let t = first.pose.translation.vector;
    assert!((t - Vector3::new(0.16168945982, -0.11374032768, 1.11283112737)).norm() < 1e-12);
    let info = &scene.gt_info[&3][0];
    assert_eq!(
        (info.bbox_obj, info.bbox_visib),
        ([388, 164, 34, 45], [401, 164, 20, 33])
    );
    assert_eq!(
        (info.px_count_all, info.px_count_valid, info.px_count_visib),
        (1127, 1105, 225)
    );

    // Independent cross-check of poses, intrinsics and boxes: each object's origin (inside
    // its model) projects into its annotated box.
    let mut inside = 0;
    for (im_id, instances) in &scene.gt {
        let intrinsics = scene.cameras[im_id].intrinsics(640, 480);
        for (g, info) in instances.iter().zip(&scene.gt_info[im_id]) {
            let uv = intrinsics
                .project(&Point3::from(g.pose.translation.vector))
                .unwrap();
            let [x, y, w, h] = info.bbox_obj.map(f64::from);
            inside += usize::from(uv.x >= x && uv.x <= x + w && uv.y >= y && uv.y <= y + h);
        }
    }
    assert!(
        inside >= 1500,
        "{inside} of 1517 origins inside their boxes"
    );

    let models = dataset.models_info().unwrap();
    assert_eq!(
        models.objects.keys().copied().collect::<Vec<_>>(),
        vec![1, 5, 6, 8, 9, 10, 11, 12]
    );
    let glue = &models.objects[&10];
    assert!((glue.diameter - 0.164628).abs() < 1e-12);
    assert!((glue.bbox.size() - Vector3::new(0.150185, 0.107075, 0.0692414)).norm() < 1e-9);
    let flip = glue.symmetry.discrete[0];
    assert!(
        (flip.translation.vector - Vector3::new(0.232611e-3, 0.694388e-3, -0.0792063e-3)).norm()
            < 1e-12
    );
    // A 180° turn about (almost) z.
    assert!((flip.rotation.angle() - std::f64::consts::PI).abs() < 0.02);
    assert!(!models.objects[&1].symmetry.is_symmetric());
}

#[test]
fn targets_follow_the_visibility_floor_and_need_the_gt_info() {
    let Some(lmo_root) = shared_asset("lmo") else {
        return;
    };
    // The LM-O sample: 1,517 annotated instances, 43 of them under 10 % visible (3 fully
    // hidden), counted from its scene_gt_info.json with Python.
    let scene = BopDataset::open(&lmo_root)
        .unwrap()
        .scene("test", 2)
        .unwrap();
    let count = |floor: f64| -> usize {
        scene
            .gt
            .keys()
            .map(|&im| scene.targets(im, floor).unwrap().len())
            .sum()
    };
    assert_eq!(
        (count(0.0), count(MIN_VISIB_FRACT), count(1e-9)),
        (1517, 1474, 1514)
    );
    let im = *scene.gt.keys().next().unwrap();
    let indices: Vec<usize> = scene
        .targets(im, 0.0)
        .unwrap()
        .iter()
        .map(|t| t.0)
        .collect();
    assert_eq!(indices, (0..scene.gt[&im].len()).collect::<Vec<_>>());

    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("synth");
    write_sample(&root);
    let scene_dir = root.join("train_synt/000002");
    std::fs::remove_file(scene_dir.join("scene_gt_info.json")).unwrap();
    let scene = BopScene::open(&scene_dir).unwrap();
    let err = scene.targets(4, MIN_VISIB_FRACT).unwrap_err().to_string();
    assert!(
        err.contains("scene_gt_info.json") && err.contains("4[0].visib_fract"),
        "{err}"
    );
    assert_eq!(scene.targets(4, 0.0).unwrap().len(), 2);
}

#[test]
fn impossible_gt_info_entries_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("synth");
    write_sample(&root);
    let info_path = root.join("train_synt/000002/scene_gt_info.json");
    let original = std::fs::read_to_string(&info_path).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&original).unwrap();
    for (field, value, why) in [
        ("visib_fract", serde_json::json!(-0.2), "not a fraction"),
        ("visib_fract", serde_json::json!(1.5), "not a fraction"),
        (
            "px_count_visib",
            serde_json::json!(1_000_000),
            "exceeds px_count_all",
        ),
    ] {
        let mut bad = json.clone();
        bad["4"][0][field] = value;
        std::fs::write(&info_path, bad.to_string()).unwrap();
        let Err(err) = BopScene::open(root.join("train_synt/000002")) else {
            panic!("an impossible {field} opens");
        };
        let err = err.to_string();
        assert!(
            err.contains("scene_gt_info.json")
                && err.contains(&format!("4[0].{field}"))
                && err.contains(why),
            "{err}"
        );
    }
    json["4"][0]["visib_fract"] = serde_json::json!(1.0);
    std::fs::write(&info_path, json.to_string()).unwrap();
    assert!(BopScene::open(root.join("train_synt/000002")).is_ok());
}

#[test]
fn lmo_model_loads_into_an_object_model() {
    let Some(lmo_root) = shared_asset("lmo") else {
        return;
    };
    // All eight LM-O models take seconds in the dev profile (exact O(n²) diameters): load the
    // ape alone, from a folder that links its PLY and keeps only its models_info entry.
    let dir = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink(
        lmo_root.join("models/obj_000001.ply"),
        dir.path().join("obj_000001.ply"),
    )
    .unwrap();
    let mut info = ModelsInfo::read(&lmo_root.join("models/models_info.json")).unwrap();
    info.objects.retain(|id, _| *id == 1);
    info.write(&dir.path().join("models_info.json")).unwrap();
    let loading = ModelLoading {
        n_points: 100,
        seed: 5,
        density: 1000.0,
    };
    let models = load_models(dir.path(), &loading).unwrap();
    assert_eq!(models.len(), 1);
    let ape = &models[0];
    assert_eq!(
        (ape.id, ape.mesh.positions.len(), ape.points.len()),
        (1, 5841, 100)
    );
    assert!((ape.diameter - 0.102099).abs() < 1e-12);
    assert!((ape.bbox.min - Point3::new(-0.0379343, -0.0387996, -0.0458845)).norm() < 1e-6);
    assert!(ape.mesh.colors.is_some());
    // The ape's volume is well below its box's (75.9 × 77.6 × 91.8 mm = 540 cm³).
    assert!(ape.mass > 0.02 && ape.mass < 0.54, "{} kg", ape.mass);
    assert_eq!(
        load_models(dir.path(), &loading).unwrap(),
        models,
        "deterministic"
    );
}

#[test]
fn missing_files_and_corrupt_fields_are_named() {
    let Some(lmo_root) = shared_asset("lmo") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let scene_dir = dir.path().join("000012");
    std::fs::create_dir(&scene_dir).unwrap();
    let err = BopScene::open(&scene_dir).unwrap_err().to_string();
    assert!(err.contains("000012/scene_camera.json"), "{err}");

    std::fs::write(
        scene_dir.join("scene_camera.json"),
        r#"{"12": {"cam_K": [500, 0, 320, 0, 500, 240, 0, 0, 1], "depth_scale": 0.1}}"#,
    )
    .unwrap();
    let rotation = "[1, 0, 0, 0, 1, 0, 0, 0, 1]";
    let gt = |r: &str, t: &str| {
        format!(r#"{{"12": [{{"cam_R_m2c": {r}, "cam_t_m2c": {t}, "obj_id": 3}}]}}"#)
    };
    std::fs::write(scene_dir.join("scene_gt.json"), gt(rotation, "[1, 2]")).unwrap();
    let err = BopScene::open(&scene_dir).unwrap_err().to_string();
    assert!(
        err.contains("scene_gt.json: field `12[0].cam_t_m2c`"),
        "{err}"
    );
    std::fs::write(
        scene_dir.join("scene_gt.json"),
        gt("[2, 0, 0, 0, 1, 0, 0, 0, 1]", "[1, 2, 3]"),
    )
    .unwrap();
    let err = BopScene::open(&scene_dir).unwrap_err().to_string();
    assert!(
        err.contains("scene_gt.json: field `12[0].cam_R_m2c`"),
        "{err}"
    );
    std::fs::write(scene_dir.join("scene_gt.json"), gt(rotation, "[1, 2, 3]")).unwrap();
    let scene = BopScene::open(&scene_dir).unwrap();
    assert!((scene.gt[&12][0].pose.translation.z - 0.003).abs() < 1e-15);
    let err = scene.load_frame(12).unwrap_err().to_string();
    assert!(err.contains("rgb/000012.png"), "{err}");

    // The LM-O copy ships colour images but no depth.
    let lmo_scene = BopScene::open(lmo_root.join("test/000002")).unwrap();
    let err = lmo_scene.load_frame(3).unwrap_err().to_string();
    assert!(err.contains("depth/000003.png"), "{err}");

    let info = dir.path().join("models_info.json");
    std::fs::write(
        &info,
        r#"{"3": {"diameter": 10, "min_x": 0, "min_y": 0, "min_z": 0, "size_x": 1, "size_y": 1}}"#,
    )
    .unwrap();
    let err = ModelsInfo::read(&info).unwrap_err().to_string();
    assert!(
        err.contains("models_info.json: field `3`") && err.contains("size_z"),
        "{err}"
    );
}

/// The unit cube [0, 1]³ with outward-facing triangles.
fn unit_cube() -> densegrasp_core::Mesh {
    densegrasp_core::Mesh::cuboid(
        nalgebra::Point3::new(0.5, 0.5, 0.5),
        nalgebra::Vector3::repeat(1.0),
        [200, 10, 10],
    )
}
