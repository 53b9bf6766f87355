use nalgebra::Point2;
use parry3d_f64::shape::ConvexPolyhedron;

use super::*;

fn xtion() -> CameraIntrinsics {
    CameraIntrinsics::hsr_xtion()
}

fn world_vertices(catalog: &Catalog, p: &Placement) -> Vec<Point3<f64>> {
    let model = catalog.by_id(p.obj_id).unwrap();
    model
        .mesh
        .positions
        .iter()
        .map(|v| p.world_from_object * v)
        .collect()
}

/// Every object rests stably on a stable face inside the table and touches no other object.
fn assert_valid_scene(catalog: &Catalog, table: &TableConfig, scene: &Scene, label: &str) {
    let clouds: Vec<Vec<Point3<f64>>> = scene
        .objects
        .iter()
        .map(|p| world_vertices(catalog, p))
        .collect();
    for (p, cloud) in scene.objects.iter().zip(&clouds) {
        let lowest = cloud.iter().map(|v| v.z).fold(f64::INFINITY, f64::min);
        assert!(
            (lowest - table.height).abs() < 1e-9,
            "{label}: obj {} floats",
            p.obj_id
        );
        for v in cloud {
            assert!((v.x - table.centre_x).abs() <= table.size[0] / 2.0 + 1e-9);
            assert!(v.y.abs() <= table.size[1] / 2.0 + 1e-9);
        }
        // Stable: the centre of mass is above the contact polygon.
        let model = catalog.by_id(p.obj_id).unwrap();
        let com = p.world_from_object * densegrasp_core::centre_of_mass(&model.mesh);
        let contact: Vec<Point2<f64>> = cloud
            .iter()
            .filter(|v| v.z < table.height + 1e-7)
            .map(|v| v.xy())
            .collect();
        let polygon = densegrasp_core::convex_hull_2d(&contact);
        assert!(
            polygon.len() >= 3,
            "{label}: obj {} touches in {} points",
            p.obj_id,
            contact.len()
        );
        let n = polygon.len();
        let inside = (0..n).all(|i| {
            let (a, b) = (polygon[i], polygon[(i + 1) % n]);
            (b - a).perp(&(com.xy() - a)) >= -1e-12
        });
        assert!(
            inside,
            "{label}: obj {}: centre of mass outside its contact polygon",
            p.obj_id
        );
    }
    for i in 0..clouds.len() {
        for j in i + 1..clouds.len() {
            let a = ConvexPolyhedron::from_convex_hull(&clouds[i]).unwrap();
            let b = ConvexPolyhedron::from_convex_hull(&clouds[j]).unwrap();
            let id = Isometry3::identity();
            let d = parry3d_f64::query::distance(&id, &a, &id, &b).unwrap();
            assert!(d > 0.0, "{label}: objects {i} and {j} intersect");
        }
    }
}

#[test]
fn objects_rest_stably_on_the_table_without_touching_each_other() {
    let catalog = Catalog::builtin().unwrap();
    let config = SceneConfig::default();
    let builder = SceneBuilder::new(config.clone(), &catalog, xtion()).unwrap();
    for seed in 0..4 {
        let scene = builder.scene(seed).unwrap();
        assert_eq!(scene.objects.iter().filter(|p| p.annotated).count(), 5);
        assert_valid_scene(&catalog, &config.table, &scene, &format!("seed {seed}"));
    }
}

#[test]
fn protocol_layouts_keep_locations_across_orientations() {
    let catalog = Catalog::builtin().unwrap();
    let config = SceneConfig::default();
    let builder = SceneBuilder::new(config.clone(), &catalog, xtion()).unwrap();
    for location in 0..4 {
        let layouts: Vec<Scene> = (0..3)
            .map(|o| builder.protocol_layout(location, 100 + o).unwrap())
            .collect();
        for (o, scene) in layouts.iter().enumerate() {
            let annotated = scene.objects.iter().filter(|p| p.annotated).count();
            assert_eq!(annotated, catalog.objects.len(), "every grasp object, once");
            let label = format!("location {location}, orientation {o}");
            assert_valid_scene(&catalog, &config.table, scene, &label);
        }
        let (first, second) = (&layouts[0], &layouts[1]);
        assert_eq!(first.fixtures, second.fixtures);
        assert_eq!(first.lighting, second.lighting);
        for (a, b) in first.objects.iter().zip(&second.objects) {
            assert_eq!(a.obj_id, b.obj_id);
            let (ta, tb) = (
                a.world_from_object.translation,
                b.world_from_object.translation,
            );
            assert_eq!((ta.x, ta.y), (tb.x, tb.y), "obj {} moved", a.obj_id);
            assert!(
                a.world_from_object
                    .rotation
                    .angle_to(&b.world_from_object.rotation)
                    > 1e-6
            );
        }
    }
    let again = builder.protocol_layout(2, 101).unwrap();
    assert_eq!(
        again.objects,
        builder.protocol_layout(2, 101).unwrap().objects
    );
    let moved = builder.protocol_layout(3, 101).unwrap();
    assert_ne!(
        again.objects[0].world_from_object.translation,
        moved.objects[0].world_from_object.translation
    );
}

#[test]
fn scenes_are_deterministic_in_their_seed() {
    let catalog = Catalog::builtin().unwrap();
    let builder = SceneBuilder::new(SceneConfig::default(), &catalog, xtion()).unwrap();
    let (a, b) = (builder.scene(7).unwrap(), builder.scene(7).unwrap());
    assert_eq!(a.objects, b.objects);
    assert_eq!(a.fixtures, b.fixtures);
    assert_eq!(builder.camera(3), builder.camera(3));
    assert_ne!(a.objects, builder.scene(8).unwrap().objects);
}

#[test]
fn cans_also_lie_on_their_side() {
    let catalog = Catalog::builtin().unwrap();
    let builder = SceneBuilder::new(SceneConfig::default(), &catalog, xtion()).unwrap();
    let soup = catalog.by_name("005_tomato_soup_can").unwrap().id;
    let (mut standing, mut lying) = (0, 0);
    for seed in 0..30 {
        let scene = builder.scene(seed).unwrap();
        let can = scene.objects.iter().find(|p| p.obj_id == soup).unwrap();
        let axis = can.world_from_object.rotation * Vector3::z();
        if axis.z.abs() > 0.999 {
            standing += 1;
        } else if axis.z.abs() < 1e-6 {
            lying += 1;
        }
    }
    assert_eq!(standing + lying, 30);
    assert!(
        standing > 0 && lying > 0,
        "standing {standing}, lying {lying}"
    );
}

#[test]
fn a_table_too_small_is_refused_naming_the_field() {
    let catalog = Catalog::builtin().unwrap();
    let mut config = SceneConfig::default();
    config.table.size = [0.25, 0.3];
    config.placement.max_attempts = 50;
    let builder = SceneBuilder::new(config, &catalog, xtion()).unwrap();
    let err = builder.scene(1).unwrap_err();
    assert!(
        matches!(err, SceneError::TableTooSmall { attempts: 50, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("table.size"), "{err}");
}

#[test]
fn a_camera_below_the_table_top_is_refused() {
    let catalog = Catalog::builtin().unwrap();
    let mut config = SceneConfig::default();
    config.camera.tilt_deg = [-20.0, 10.0];
    let err = SceneBuilder::new(config, &catalog, xtion())
        .unwrap_err()
        .to_string();
    assert!(err.contains("camera.tilt_deg"), "{err}");
}

#[test]
fn fixtures_are_closed_boxes() {
    let catalog = Catalog::builtin().unwrap();
    let builder = SceneBuilder::new(SceneConfig::default(), &catalog, xtion()).unwrap();
    let scene = builder.scene(0).unwrap();
    let names: Vec<&str> = scene.fixtures.iter().map(|f| f.name).collect();
    assert_eq!(names, ["table", "floor", "wall"]);
    let table = &scene.fixtures[0].mesh;
    table.check_watertight("table").unwrap();
    let size = SceneConfig::default().table.size;
    assert!((table.volume() - size[0] * size[1] * 0.04).abs() < 1e-12);
    assert!((table.aabb().max.z - 0.72).abs() < 1e-12);
}

#[test]
fn light_is_expressed_in_the_camera_frame() {
    let catalog = Catalog::builtin().unwrap();
    let builder = SceneBuilder::new(SceneConfig::default(), &catalog, xtion()).unwrap();
    let scene = builder.scene(2).unwrap();
    let camera = builder.camera(2);
    let light = scene.light_in(&camera);
    let world = scene.lighting.lights[0].direction;
    let back = camera.rotation * light.lights[0].direction;
    assert!((back - world).norm() < 1e-12);
    assert!(world.z > 0.0, "the light comes from above");
}

#[test]
fn protocol_layouts_fit_the_five_objects_for_every_seed_tried() {
    let catalog = Catalog::builtin().unwrap();
    let config = SceneConfig {
        distractors_per_scene: [0, 0],
        ..SceneConfig::default()
    };
    let builder = SceneBuilder::new(config, &catalog, xtion()).unwrap();
    let failed: Vec<u64> = (0..100)
        .filter(|&s| builder.protocol_layout(s, s + 1).is_err())
        .collect();
    assert!(failed.is_empty(), "no layout for location seeds {failed:?}");
}
