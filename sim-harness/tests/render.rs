//! The rasterizer against analytic geometry: planes, a sphere, a box, occlusion, threads.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::collections::HashMap;
use std::sync::Arc;

use densegrasp_core::{CameraIntrinsics, Mesh, Texture};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use sim_harness::render::{Instance, Light, Lighting, RenderMesh, RenderOutput, Renderer};

fn xtion() -> CameraIntrinsics {
    CameraIntrinsics {
        width: 640,
        height: 480,
        fx: 537.4,
        fy: 535.9,
        cx: 319.5,
        cy: 239.5,
    }
}

fn renderer() -> Renderer {
    Renderer::new(xtion(), 0.05).unwrap()
}

/// Unit ray direction scaled to z = 1 through pixel centre (u, v).
fn ray(cam: &CameraIntrinsics, u: usize, v: usize) -> Vector3<f64> {
    Vector3::new(
        (u as f64 - cam.cx) / cam.fx,
        (v as f64 - cam.cy) / cam.fy,
        1.0,
    )
}

/// A square of half-size `h` in the model's z = 0 plane, facing +z (two triangles).
fn square(h: f64) -> Mesh {
    let p = |x: f64, y: f64| Point3::new(x, y, 0.0);
    Mesh::uniform(
        vec![p(-h, -h), p(h, -h), p(h, h), p(-h, h)],
        vec![[0, 1, 2], [0, 2, 3]],
        [90, 160, 60],
    )
}

/// An axis-aligned box with half-extents `h` around the origin.
fn cuboid(h: Vector3<f64>, rgb: [u8; 3]) -> Mesh {
    Mesh::cuboid(Point3::origin(), 2.0 * h, rgb)
}

/// A unit-radius icosphere subdivided `levels` times.
fn icosphere(levels: u32) -> Mesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut positions: Vec<Point3<f64>> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|p| Point3::from(Vector3::from(*p).normalize()))
    .collect();
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut midpoint: HashMap<(u32, u32), u32> = HashMap::new();
        let mut mid = |a: u32, b: u32, positions: &mut Vec<Point3<f64>>| {
            *midpoint.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let m = (positions[a as usize].coords + positions[b as usize].coords).normalize();
                positions.push(Point3::from(m));
                positions.len() as u32 - 1
            })
        };
        triangles = triangles
            .iter()
            .flat_map(|&[a, b, c]| {
                let (ab, bc, ca) = (
                    mid(a, b, &mut positions),
                    mid(b, c, &mut positions),
                    mid(c, a, &mut positions),
                );
                [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
            })
            .collect();
    }
    Mesh::uniform(positions, triangles, [200, 40, 40])
}

fn scaled(mut mesh: Mesh, s: f64) -> Mesh {
    mesh.positions.iter_mut().for_each(|p| *p *= s);
    mesh
}

fn at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::translation(x, y, z)
}

fn render(instances: &[Instance]) -> RenderOutput {
    renderer()
        .render(instances, &Lighting::default(), [0, 0, 0])
        .unwrap()
}

#[test]
fn fronto_parallel_plane_has_its_exact_depth_everywhere() {
    let plane = RenderMesh::new(&square(5.0), "plane").unwrap();
    for d in [0.8, 1.37] {
        let out = render(&[Instance {
            mesh: &plane,
            model_to_camera: at(0.0, 0.0, d),
            id: 3,
        }]);
        // The plane faces +z in its model frame; seen from the camera it must face −z.
        assert!(
            out.depth.iter().all(|&z| z == 0.0),
            "a back face must be culled"
        );
        let facing = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, d),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
        );
        let out = render(&[Instance {
            mesh: &plane,
            model_to_camera: facing,
            id: 3,
        }]);
        assert!(out.depth.iter().all(|&z| z == d as f32), "depth {d}");
        assert!(out.instance.iter().all(|&i| i == 3));
    }
}

/// A large plane through (0, 0, 1.2) tilted 50° about x and 20° about y; its far corners reach
/// behind the camera, so it also exercises near-plane and guard-band clipping.
#[test]
fn tilted_plane_matches_the_ray_plane_intersection() {
    let cam = xtion();
    let plane = RenderMesh::new(&square(4.0), "plane").unwrap();
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.35)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI - 0.87);
    let pose = Isometry3::from_parts(Translation3::new(0.0, 0.0, 1.2), rotation);
    let out = render(&[Instance {
        mesh: &plane,
        model_to_camera: pose,
        id: 1,
    }]);
    let normal = rotation * Vector3::z();
    let origin = pose.translation.vector;
    let inverse = pose.inverse();
    let h = 4.0;
    let mut drawn = 0;
    for v in 0..480 {
        for u in 0..640 {
            let r = ray(&cam, u, v);
            let t = normal.dot(&origin) / normal.dot(&r);
            let q = inverse * Point3::from(r * t);
            let z = out.depth[v * 640 + u];
            if t > 0.05 && q.x.abs().max(q.y.abs()) < h - 1e-3 {
                let rel = (t - f64::from(z)).abs() / t;
                assert!(rel < 1e-6, "pixel ({u}, {v}): {z} vs {t}");
                drawn += 1;
            } else if t < 0.0 || q.x.abs().max(q.y.abs()) > h + 1e-3 {
                assert_eq!(z, 0.0, "pixel ({u}, {v}) misses the plane");
            }
        }
    }
    assert!(drawn > 100_000, "{drawn}");
    // The plane's nearest corner lies behind the camera: something was clipped, not dropped.
    let corners_z: Vec<f64> = plane_corner_depths(&pose, h);
    assert!(corners_z.iter().any(|&z| z < 0.0), "{corners_z:?}");
}

fn plane_corner_depths(pose: &Isometry3<f64>, h: f64) -> Vec<f64> {
    [(-h, -h), (h, -h), (h, h), (-h, h)]
        .iter()
        .map(|&(x, y)| (pose * Point3::new(x, y, 0.0)).z)
        .collect()
}

#[test]
fn sphere_silhouette_and_depth_match_the_analytic_sphere() {
    let cam = xtion();
    let radius = 0.1;
    let centre = Vector3::new(0.0, 0.0, 0.9);
    let sphere = RenderMesh::new(&scaled(icosphere(5), radius), "sphere").unwrap();
    let out = render(&[Instance {
        mesh: &sphere,
        model_to_camera: at(centre.x, centre.y, centre.z),
        id: 1,
    }]);
    // On the axis the silhouette is an ellipse with semi-axes f·R/√(D² − R²) (fx and fy).
    let d2 = centre.norm_squared() - radius * radius;
    let expected_area = std::f64::consts::PI * cam.fx * cam.fy * radius * radius / d2;
    let count = out.instance.iter().filter(|&&i| i == 1).count() as f64;
    assert!(
        (count / expected_area - 1.0).abs() < 0.01,
        "{count} pixels vs {expected_area:.0}"
    );
    let mut checked = 0;
    for v in 0..480 {
        for u in 0..640 {
            let r = ray(&cam, u, v);
            let b = r.dot(&centre);
            let disc = b * b - r.norm_squared() * d2;
            // disc / (R²·|r|²) falls from 1 at the centre to 0 at the rim; skip the rim, where
            // the inscribed mesh and the sphere part by more along the ray.
            if disc <= 0.1 * radius * radius * r.norm_squared() {
                continue;
            }
            let t = (b - disc.sqrt()) / r.norm_squared();
            let z = out.depth[v * 640 + u];
            assert!(
                (f64::from(z) - t).abs() < 2e-4,
                "pixel ({u}, {v}): {z} vs {t}"
            );
            checked += 1;
        }
    }
    assert!(checked as f64 > 0.8 * expected_area, "{checked}");
}

/// Signed distance of a model-frame point to the surface of a box with half-extents `h`
/// (exact outside near a face and inside).
fn box_surface_distance(q: &Point3<f64>, h: &Vector3<f64>) -> f64 {
    let d = q.coords.abs() - h;
    let outside = d.map(|c| c.max(0.0)).norm();
    outside + d.max().min(0.0)
}

#[test]
fn back_projected_pixels_lie_on_the_mesh_surface() {
    let cam = xtion();
    let h = Vector3::new(0.05, 0.12, 0.03);
    let mesh = RenderMesh::new(&cuboid(h, [20, 200, 20]), "box").unwrap();
    let pose = Isometry3::from_parts(
        Translation3::new(0.07, -0.04, 0.75),
        UnitQuaternion::from_euler_angles(0.6, -0.4, 1.1),
    );
    let out = render(&[Instance {
        mesh: &mesh,
        model_to_camera: pose,
        id: 9,
    }]);
    let mut n = 0;
    for v in 0..480 {
        for u in 0..640 {
            let z = out.depth[v * 640 + u];
            if z == 0.0 {
                continue;
            }
            let p = cam.back_project(u as f64, v as f64, f64::from(z));
            let dist = box_surface_distance(&(pose.inverse() * p), &h);
            assert!(
                dist.abs() < 1e-5,
                "pixel ({u}, {v}) is {dist} m off the surface"
            );
            n += 1;
        }
    }
    assert!(n > 5000, "{n}");
}

#[test]
fn nearer_object_hides_a_farther_one_whose_full_silhouette_stays_complete() {
    let far_box =
        RenderMesh::new(&cuboid(Vector3::new(0.1, 0.1, 0.1), [0, 0, 255]), "far").unwrap();
    let near_box =
        RenderMesh::new(&cuboid(Vector3::new(0.04, 0.04, 0.04), [255, 0, 0]), "near").unwrap();
    let far = Instance {
        mesh: &far_box,
        model_to_camera: at(0.02, 0.0, 1.2),
        id: 1,
    };
    let near = Instance {
        mesh: &near_box,
        model_to_camera: at(0.0, 0.01, 0.7),
        id: 2,
    };
    let renderer = renderer();
    let both = render(&[far, near]);
    let far_full = renderer.silhouette(&far).unwrap();
    let near_full = renderer.silhouette(&near).unwrap();
    // Each full silhouette is what the object alone renders.
    assert_eq!(far_full, render(&[far]).visible_mask(1));
    assert_eq!(near_full, render(&[near]).visible_mask(2));
    // The near box is fully visible; the far one only where the near one is not.
    assert_eq!(both.visible_mask(2), near_full);
    let far_visible = both.visible_mask(1);
    let hidden = far_full
        .iter()
        .zip(&near_full)
        .filter(|(&f, &n)| f && n)
        .count();
    assert!(
        hidden > 1000,
        "the near box must cover part of the far one ({hidden})"
    );
    for i in 0..far_full.len() {
        assert_eq!(far_visible[i], far_full[i] && !near_full[i], "pixel {i}");
    }
    // Input order does not matter for the depth test.
    assert_eq!(render(&[near, far]), both);
}

/// Pixel centres on the edges of an axis-aligned square with corners at pixel centres
/// belong to it on the top and left sides only: exactly side × side pixels.
#[test]
fn top_left_fill_rule_at_pixel_centres() {
    let cam = xtion();
    let z = 1.0;
    // Corners at pixel centres (100, 50) and (140, 90).
    let (x0, y0) = ((100.0 - cam.cx) * z / cam.fx, (50.0 - cam.cy) * z / cam.fy);
    let (x1, y1) = ((140.0 - cam.cx) * z / cam.fx, (90.0 - cam.cy) * z / cam.fy);
    let p = |x: f64, y: f64| Point3::new(x, y, z);
    // Counter-clockwise seen from the camera (y down).
    let mesh = Mesh::uniform(
        vec![p(x0, y0), p(x0, y1), p(x1, y1), p(x1, y0)],
        vec![[0, 1, 2], [0, 2, 3]],
        [255, 255, 255],
    );
    let mesh = RenderMesh::new(&mesh, "square").unwrap();
    let out = render(&[Instance {
        mesh: &mesh,
        model_to_camera: Isometry3::identity(),
        id: 1,
    }]);
    for v in 0..480 {
        for u in 0..640 {
            let inside = (100..140).contains(&u) && (50..90).contains(&v);
            assert_eq!(out.instance[v * 640 + u] == 1, inside, "pixel ({u}, {v})");
        }
    }
}

/// A checkerboard texture on a tilted quad: each pixel shows the bilinear blend of the four
/// texels around the point its ray hits (perspective-correct UVs), computed here from the ray
/// and the plane.
#[test]
fn textured_quad_shows_the_bilinear_texture_at_each_ray() {
    let cam = xtion();
    let texels = 8u32;
    let rgb = (0..texels * texels)
        .flat_map(|i| {
            let on = (i % texels + i / texels).is_multiple_of(2);
            if on {
                [250, 250, 250]
            } else {
                [10, 10, 10]
            }
        })
        .collect();
    let h = 0.3;
    let mut mesh = square(h);
    mesh.colors = None;
    mesh.uvs = Some(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
    mesh.texture = Some(Arc::new(Texture {
        width: texels,
        height: texels,
        rgb,
    }));
    let mesh = RenderMesh::new(&mesh, "checker").unwrap();
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI - 1.0);
    let pose = Isometry3::from_parts(Translation3::new(0.0, 0.0, 1.0), rotation);
    // Ambient light only: the pixel is the albedo.
    let light = Lighting::single(Vector3::new(0.0, 0.0, -1.0), 1.0, 0.0);
    let out = renderer()
        .render(
            &[Instance {
                mesh: &mesh,
                model_to_camera: pose,
                id: 1,
            }],
            &light,
            [0, 0, 0],
        )
        .unwrap();
    let inverse = pose.inverse();
    let texel = |x: i64, y: i64| {
        let (x, y) = (x.rem_euclid(texels as i64), y.rem_euclid(texels as i64));
        if (x + y) % 2 == 0 {
            250.0
        } else {
            10.0
        }
    };
    let mut checked = 0;
    for v in 0..480 {
        for u in 0..640 {
            let r = ray(&cam, u, v);
            let normal = rotation * Vector3::z();
            let t = normal.dot(&pose.translation.vector) / normal.dot(&r);
            let q = inverse * Point3::from(r * t);
            let (s, tt) = ((q.x + h) / (2.0 * h), (q.y + h) / (2.0 * h));
            // Keep off the quad's outline, where coverage decides, not the texture.
            if !(0.01..0.99).contains(&s) || !(0.01..0.99).contains(&tt) {
                continue;
            }
            // Texel centres at (i + ½) / texels; row 0 at v = 1.
            let (x, y) = (s * texels as f64 - 0.5, (1.0 - tt) * texels as f64 - 0.5);
            let (x0, y0) = (x.floor(), y.floor());
            let (fx, fy) = (x - x0, y - y0);
            let (i, j) = (x0 as i64, y0 as i64);
            let want = (1.0 - fy) * ((1.0 - fx) * texel(i, j) + fx * texel(i + 1, j))
                + fy * ((1.0 - fx) * texel(i, j + 1) + fx * texel(i + 1, j + 1));
            let got = f64::from(out.rgb[3 * (v * 640 + u)]);
            assert!(
                (got - want).abs() <= 2.0,
                "pixel ({u}, {v}): {got} vs {want:.2}"
            );
            checked += 1;
        }
    }
    assert!(checked > 20_000, "{checked}");
}

#[test]
fn renders_are_identical_on_one_and_two_threads() {
    let sphere = RenderMesh::new(&scaled(icosphere(3), 0.08), "sphere").unwrap();
    let block =
        RenderMesh::new(&cuboid(Vector3::new(0.06, 0.03, 0.1), [30, 90, 200]), "box").unwrap();
    let floor = RenderMesh::new(&square(1.0), "floor").unwrap();
    let floor_pose = Isometry3::from_parts(
        Translation3::new(0.0, 0.2, 1.0),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2 + 0.3),
    );
    let instances = [
        Instance {
            mesh: &floor,
            model_to_camera: floor_pose,
            id: 1,
        },
        Instance {
            mesh: &sphere,
            model_to_camera: at(-0.1, 0.05, 0.9),
            id: 2,
        },
        Instance {
            mesh: &block,
            model_to_camera: Isometry3::from_parts(
                Translation3::new(0.1, 0.02, 1.0),
                UnitQuaternion::from_euler_angles(0.3, 0.5, 0.2),
            ),
            id: 3,
        },
    ];
    let with_threads = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| render(&instances))
    };
    let one = with_threads(1);
    assert!(one.instance.contains(&1) && one.instance.contains(&3));
    assert_eq!(one, with_threads(2));
}

#[test]
fn bad_input_names_the_field() {
    let mesh = RenderMesh::new(&square(1.0), "plane").unwrap();
    let mut inst = Instance {
        mesh: &mesh,
        model_to_camera: at(0.0, 0.0, 1.0),
        id: 0,
    };
    let err = renderer()
        .render(&[inst], &Lighting::default(), [0; 3])
        .unwrap_err()
        .to_string();
    assert!(err.contains("instances[0].id"), "{err}");
    inst.id = 1;
    inst.model_to_camera.translation.vector.x = f64::NAN;
    let err = renderer().silhouette(&inst).unwrap_err().to_string();
    assert!(err.contains("instances[0].model_to_camera"), "{err}");
    let mut light = Lighting::default();
    light.ambient[1] = -1.0;
    inst.model_to_camera = at(0.0, 0.0, 1.0);
    let err = renderer()
        .render(&[inst], &light, [0; 3])
        .unwrap_err()
        .to_string();
    assert!(err.contains("lighting.ambient[1]"), "{err}");
    let mut light = Lighting::default();
    light.lights[0].shininess = 0.5;
    let err = renderer()
        .render(&[inst], &light, [0; 3])
        .unwrap_err()
        .to_string();
    assert!(err.contains("lighting.lights[0].shininess"), "{err}");
    let err = Renderer::new(xtion(), 0.0).unwrap_err().to_string();
    assert!(err.contains("render.near"), "{err}");
}

/// FNV-1a over a frame's colour, depth bits and ids, and a set of silhouettes.
fn digest(out: &RenderOutput, silhouettes: &[Vec<bool>]) -> u64 {
    let bytes = out
        .rgb
        .iter()
        .copied()
        .chain(out.depth.iter().flat_map(|d| d.to_bits().to_le_bytes()))
        .chain(out.instance.iter().flat_map(|i| i.to_le_bytes()))
        .chain(silhouettes.iter().flatten().map(|&b| u8::from(b)));
    bytes.fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Pins the exact output of a scene using every path of the renderer (flat, vertex-coloured
/// and textured triangles, near-plane and guard-band clipping, occlusion, shared edges) to the
/// renderer before its speed-up (the analytic tests above bound the geometry; this catches
/// any change in rounding, tie-breaking or shading). Update the digest only for an intended
/// change of the output, and say why.
#[test]
fn output_is_pinned_to_the_reference_renderer() {
    let sphere = RenderMesh::new(&scaled(icosphere(3), 0.09), "sphere").unwrap();
    let block = RenderMesh::new(
        &cuboid(Vector3::new(0.05, 0.04, 0.08), [30, 90, 200]),
        "box",
    )
    .unwrap();
    let mut checker = square(0.25);
    checker.colors = None;
    checker.uvs = Some(vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]);
    checker.texture = Some(Arc::new(Texture {
        width: 4,
        height: 4,
        rgb: (0..48).map(|i| (i * 37 % 251) as u8).collect(),
    }));
    let checker = RenderMesh::new(&checker, "checker").unwrap();
    let floor = RenderMesh::new(&square(4.0), "floor").unwrap();
    let instances = [
        // Reaches behind the camera: clipped against the near plane and the guard band.
        Instance {
            mesh: &floor,
            model_to_camera: Isometry3::from_parts(
                Translation3::new(0.0, 0.25, 1.0),
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
            ),
            id: 1,
        },
        Instance {
            mesh: &checker,
            model_to_camera: Isometry3::from_parts(
                Translation3::new(0.05, -0.05, 1.3),
                UnitQuaternion::from_euler_angles(std::f64::consts::PI - 0.5, 0.3, 0.2),
            ),
            id: 2,
        },
        Instance {
            mesh: &sphere,
            model_to_camera: at(-0.08, 0.04, 0.85),
            id: 3,
        },
        Instance {
            mesh: &block,
            model_to_camera: Isometry3::from_parts(
                Translation3::new(0.02, 0.06, 0.95),
                UnitQuaternion::from_euler_angles(0.3, 0.5, 0.2),
            ),
            id: 4,
        },
    ];
    let light = Lighting::single(Vector3::new(0.4, -1.0, -0.6), 0.3, 0.7);
    let out = renderer().render(&instances, &light, [7, 8, 9]).unwrap();
    let silhouettes: Vec<Vec<bool>> = instances
        .iter()
        .map(|i| renderer().silhouette(i).unwrap())
        .collect();
    for id in 1..=4 {
        assert!(out.instance.contains(&id), "instance {id} is visible");
    }
    assert!(out.instance.contains(&0), "some background is visible");
    // Textures are sampled bilinearly (Texture::sample).
    assert_eq!(digest(&out, &silhouettes), 0xc41a_408b_5472_a4ee, "digest");
}

/// Two coloured lights with a highlight on a flat white quad facing the camera: every pixel is
/// a · (ambient + Σ colour · n·l) + 255 · specular · colour · (n·h)^shininess, with the view
/// direction of its own ray (Blinn–Phong), computed here.
#[test]
fn coloured_lights_and_highlights_follow_blinn_phong() {
    let cam = xtion();
    // Fills the image at 1 m.
    let mut mesh = square(0.8);
    mesh.colors = Some(vec![[200, 200, 200]; 4]);
    let mesh = RenderMesh::new(&mesh, "quad").unwrap();
    // Turned to face the camera: its normal is −z in the camera frame.
    let pose = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 1.0),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
    );
    let lights = vec![
        Light {
            direction: Vector3::new(0.0, 0.0, -1.0),
            colour: [0.5, 0.3, 0.1],
            specular: 0.4,
            shininess: 60.0,
        },
        Light {
            direction: Vector3::new(0.5, 0.0, -1.0),
            colour: [0.0, 0.2, 0.4],
            specular: 0.0,
            shininess: 1.0,
        },
    ];
    let lighting = Lighting {
        ambient: [0.1, 0.2, 0.3],
        lights: lights.clone(),
    };
    let out = renderer()
        .render(
            &[Instance {
                mesh: &mesh,
                model_to_camera: pose,
                id: 1,
            }],
            &lighting,
            [0, 0, 0],
        )
        .unwrap();
    let n = Vector3::new(0.0, 0.0, -1.0);
    let mut checked = 0;
    for v in (0..480).step_by(7) {
        for u in (0..640).step_by(7) {
            if out.instance[v * 640 + u] != 1 {
                continue;
            }
            let view = -ray(&cam, u, v).normalize();
            for k in 0..3 {
                let mut value = 200.0 * lighting.ambient[k];
                for l in &lights {
                    let d = l.direction.normalize();
                    value += 200.0 * l.colour[k] * n.dot(&d).max(0.0);
                    let half = (d + view).normalize();
                    value +=
                        255.0 * l.specular * l.colour[k] * n.dot(&half).max(0.0).powf(l.shininess);
                }
                let want = value.round().clamp(0.0, 255.0);
                let got = f64::from(out.rgb[3 * (v * 640 + u) + k]);
                assert!(
                    (got - want).abs() <= 1.0,
                    "pixel ({u}, {v}) channel {k}: {got} vs {want}"
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 500, "{checked}");
    // The highlight sits where the view direction meets the light's mirror: the centre.
    let centre = out.rgb[3 * (240 * 640 + 320)];
    let edge = out.rgb[3 * (240 * 640 + 320 + 300)];
    assert!(centre > edge + 20, "centre {centre}, edge {edge}");
}
