//! The builtin catalog against the real objects: sizes, closed surfaces, masses, the YCB
//! scans' extents; and loading real meshes by config.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::path::Path;

use densegrasp_core::testing::shared_asset;
use densegrasp_core::{Aabb, ObjectModel};

use sim_harness::catalog::{Catalog, CatalogConfig, DirCatalog};

/// (name, bounding box x × y × z in mm, mass kg) of the paper's objects, in BOP id order.
const TARGETS: [(&str, [f64; 3], f64); 5] = [
    ("005_tomato_soup_can", [68.0, 68.0, 102.0], 0.349),
    ("006_mustard_bottle", [97.0, 67.0, 191.0], 0.603),
    ("007_tuna_fish_can", [86.0, 86.0, 34.0], 0.171),
    ("011_banana", [109.0, 37.0, 178.0], 0.066),
    ("021_bleach_cleanser", [102.0, 68.0, 251.0], 1.131),
];

fn sorted_extents(size: nalgebra::Vector3<f64>) -> [f64; 3] {
    let mut e = [size.x, size.y, size.z];
    e.sort_by(f64::total_cmp);
    e
}

#[test]
fn builtin_objects_have_the_real_sizes_ids_and_masses() {
    let catalog = Catalog::builtin().unwrap();
    assert_eq!(catalog.objects.len(), 5);
    for (k, (name, size_mm, mass)) in TARGETS.iter().enumerate() {
        let model = &catalog.objects[k];
        assert_eq!(model.id, k as u32 + 1);
        assert_eq!(&model.name, name);
        assert_eq!(model.mass, *mass);
        let size = model.bbox.size() * 1000.0;
        for axis in 0..3 {
            assert!((size[axis] - size_mm[axis]).abs() < 1.0, "{name}: {size:?}");
        }
        // Origin at the bounding-box centre.
        assert!(model.bbox.center().coords.norm() < 1e-9, "{name}");
        assert!(catalog.by_name(name).unwrap().id == model.id);
        assert!(catalog.by_id(model.id).unwrap().name == *name);
    }
}

#[test]
fn every_builtin_mesh_is_closed_coloured_and_encloses_volume() {
    let catalog = Catalog::builtin().unwrap();
    for model in catalog.all() {
        model.mesh.validate(&model.name).unwrap();
        model.mesh.check_watertight(&model.name).unwrap();
        let volume = model.mesh.volume();
        let box_volume = model.bbox.size().product();
        assert!(
            volume > 0.0 && volume <= box_volume * (1.0 + 1e-9),
            "{}: {volume}",
            model.name
        );
        let colours = model.mesh.colors.as_ref().unwrap();
        assert_eq!(colours.len(), model.mesh.positions.len());
    }
    // Distractors come after the annotated objects, with fresh ids.
    let ids: Vec<u32> = catalog.all().map(|m| m.id).collect();
    assert_eq!(ids, (1..=ids.len() as u32).collect::<Vec<_>>());
    assert!(catalog.distractors.len() >= 3);
}

#[test]
fn cylinder_volumes_match_the_analytic_value() {
    let catalog = Catalog::builtin().unwrap();
    // Soup can: radius 34 mm, 102 mm tall, lids bevelled over 3 % of the height at each end.
    let can = catalog.by_name("005_tomato_soup_can").unwrap();
    let cylinder = std::f64::consts::PI * 0.034f64.powi(2) * 0.102;
    let v = can.mesh.volume();
    assert!(v < cylinder && v > 0.97 * cylinder, "{v} vs {cylinder}");
    let cuboid = catalog.by_name("distractor_box").unwrap();
    assert!((cuboid.mesh.volume() - 0.12 * 0.08 * 0.05).abs() < 1e-12);
    // Ball: 35 mm radius.
    let ball = catalog.by_name("distractor_ball").unwrap();
    let sphere = 4.0 / 3.0 * std::f64::consts::PI * 0.035f64.powi(3);
    let v = ball.mesh.volume();
    assert!(v < sphere && v > 0.98 * sphere, "{v} vs {sphere}");
}

#[test]
fn symmetry_is_declared_only_where_the_pattern_allows() {
    let catalog = Catalog::builtin().unwrap();
    for (name, symmetric) in [
        ("005_tomato_soup_can", true),
        ("007_tuna_fish_can", true),
        ("006_mustard_bottle", false),
        ("011_banana", false),
        ("021_bleach_cleanser", false),
    ] {
        let model = catalog.by_name(name).unwrap();
        assert_eq!(model.symmetry.is_symmetric(), symmetric, "{name}");
        if symmetric {
            assert_eq!(model.symmetry.continuous[0].axis.z, 1.0);
            assert_can_colours_are_rotation_invariant(model);
        }
    }
}

/// Vertices at the same height and radius carry the same colour (uniform bands).
fn assert_can_colours_are_rotation_invariant(model: &ObjectModel) {
    let colours = model.mesh.colors.as_ref().unwrap();
    let mut bands: std::collections::BTreeMap<(i64, i64, [u8; 3]), usize> = Default::default();
    for (p, c) in model.mesh.positions.iter().zip(colours) {
        let key = (
            (p.z * 1e6).round() as i64,
            (p.coords.xy().norm() * 1e6).round() as i64,
            *c,
        );
        *bands.entry(key).or_default() += 1;
    }
    let mut per_ring: std::collections::BTreeMap<(i64, i64), usize> = Default::default();
    for (z, r, _) in bands.keys() {
        *per_ring.entry((*z, *r)).or_default() += 1;
    }
    // A seam ring holds two colours (below and above); never more, and no ring mixes
    // colours around its circumference otherwise.
    assert!(
        per_ring.values().all(|&n| n <= 2),
        "{}: mixed ring colours",
        model.name
    );
}

#[test]
fn builtin_extents_match_the_real_ycb_scans() {
    let Some(ycb_models) = shared_asset("ycbv/models") else {
        return;
    };
    let catalog = Catalog::builtin().unwrap();
    for (name, _, _) in TARGETS {
        let path = ycb_models.as_path().join(name).join("points.xyz");
        let text = std::fs::read_to_string(&path).unwrap();
        let points: Vec<nalgebra::Point3<f64>> = text
            .lines()
            .map(|l| {
                let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
                nalgebra::Point3::new(v[0], v[1], v[2])
            })
            .collect();
        let real = sorted_extents(Aabb::from_points(&points).size());
        let ours = sorted_extents(catalog.by_name(name).unwrap().bbox.size());
        for k in 0..3 {
            assert!(
                (real[k] - ours[k]).abs() < 0.003,
                "{name}: real {real:?}, ours {ours:?}"
            );
        }
    }
}

#[test]
fn real_meshes_load_from_a_folder_by_config() {
    let Some(scans) = shared_asset("ycb16k") else {
        return;
    };
    let yaml = format!(
        "dir: {}\nunit: m\nnames: [005_tomato_soup_can, 011_banana]\n",
        scans.display()
    );
    let config: CatalogConfig = serde_saphyr::from_str(&yaml).unwrap();
    let catalog = Catalog::from_config(&config, Path::new("/")).unwrap();
    assert_eq!(catalog.objects.len(), 2);
    // BOP YCB-V's ids; the mass from the folder's masses_kg.json.
    let banana = catalog.by_name("011_banana").unwrap();
    assert_eq!((banana.id, banana.mass), (10, 0.066));
    assert!(banana.mesh.texture.is_some(), "the scan keeps its texture");
    assert_eq!(catalog.by_name("005_tomato_soup_can").unwrap().id, 4);
    let ours = Catalog::builtin().unwrap();
    let real = sorted_extents(banana.bbox.size());
    let procedural = sorted_extents(ours.by_name("011_banana").unwrap().bbox.size());
    for k in 0..3 {
        assert!(
            (real[k] - procedural[k]).abs() < 0.003,
            "{real:?} vs {procedural:?}"
        );
    }
    // Distractors follow the loaded objects' highest id.
    assert_eq!(catalog.distractors[0].id, 11);
    let builtin: CatalogConfig = serde_saphyr::from_str("builtin").unwrap();
    assert!(matches!(builtin, CatalogConfig::Builtin(_)));
}

#[test]
fn a_whole_folder_loads_with_ycbv_ids_and_folder_distractors_skip_the_objects() {
    let (Some(scans), Some(models)) = (shared_asset("ycb16k"), shared_asset("ycbv/models")) else {
        return;
    };
    let catalog = Catalog::from_dir(&DirCatalog::all_in(&scans)).unwrap();
    let ids: Vec<(u32, &str)> = catalog
        .objects
        .iter()
        .map(|o| (o.id, o.name.as_str()))
        .collect();
    assert_eq!(
        ids,
        [
            (4, "005_tomato_soup_can"),
            (5, "006_mustard_bottle"),
            (6, "007_tuna_fish_can"),
            (10, "011_banana"),
            (12, "021_bleach_cleanser")
        ]
    );
    let catalog = catalog
        .with_distractors(
            &CatalogConfig::Dir(DirCatalog::all_in(&models)),
            Path::new("/"),
        )
        .unwrap();
    // The 21 YCB-Video models but the five objects, as shapes, ids after the objects'.
    assert_eq!(catalog.distractors.len(), 16);
    assert!(catalog
        .distractors
        .iter()
        .all(|d| catalog.objects.iter().all(|o| o.name != d.name)));
    assert_eq!(catalog.distractors[0].id, 13);
    let drill = catalog.by_name("035_power_drill").unwrap();
    assert!(drill.mesh.texture.is_none() && drill.mesh.colors.is_some());
    // Explicit ids are checked.
    let dup = DirCatalog {
        names: vec!["011_banana".into(), "005_tomato_soup_can".into()],
        ids: vec![3, 3],
        ..DirCatalog::all_in(&scans)
    };
    let err = Catalog::from_dir(&dup).unwrap_err().to_string();
    assert!(err.contains("objects.ids"), "{err}");
}

#[test]
fn unknown_objects_and_masses_are_named() {
    let Some(ycb_models) = shared_asset("ycbv/models") else {
        return;
    };
    let missing = DirCatalog {
        names: vec!["005_tomato_soup_can".into(), "999_nothing".into()],
        geometry_only: true,
        ..DirCatalog::all_in(&ycb_models)
    };
    let err = Catalog::from_dir(&missing).unwrap_err().to_string();
    assert!(
        err.contains("objects.names[1]") && err.contains("999_nothing"),
        "{err}"
    );
    let no_mass = DirCatalog {
        names: vec!["025_mug".into()],
        ..missing.clone()
    };
    let err = Catalog::from_dir(&no_mass).unwrap_err().to_string();
    assert!(err.contains("objects.masses.025_mug"), "{err}");
    // Read with its materials, the YCB-Video copy's missing texture is an error naming it.
    let strict = DirCatalog {
        names: vec!["005_tomato_soup_can".into()],
        geometry_only: false,
        ..missing
    };
    let err = Catalog::from_dir(&strict).unwrap_err().to_string();
    assert!(
        err.contains("textured.mtl") && err.contains("texture_map.png"),
        "{err}"
    );
}
