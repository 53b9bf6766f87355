//! The Xtion model on clean renders: determinism, σ(z), missing depth, quantisation, colour.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use densegrasp_core::{CameraIntrinsics, Mesh};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use sim_harness::render::{Instance, Lighting, RenderMesh, RenderOutput, Renderer};
use sim_harness::sensor::{Quantisation, Xtion, XtionConfig};

fn camera() -> CameraIntrinsics {
    CameraIntrinsics {
        width: 160,
        height: 120,
        fx: 134.35,
        fy: 134.35,
        cx: 79.5,
        cy: 59.5,
    }
}

/// A plane facing the camera (normal −z after `tilt` about x), big enough to fill the view.
fn wall(depth: f64, tilt: f64) -> RenderOutput {
    let h = 20.0;
    let p = |x: f64, y: f64| Point3::new(x, y, 0.0);
    let mesh = Mesh::uniform(
        vec![p(-h, -h), p(h, -h), p(h, h), p(-h, h)],
        vec![[0, 1, 2], [0, 2, 3]],
        [120, 120, 120],
    );
    let mesh = RenderMesh::new(&mesh, "wall").unwrap();
    let pose = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, depth),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI + tilt),
    );
    Renderer::new(camera(), 0.05)
        .unwrap()
        .render(
            &[Instance {
                mesh: &mesh,
                model_to_camera: pose,
                id: 1,
            }],
            &Lighting::default(),
            [0; 3],
        )
        .unwrap()
}

fn noise_only() -> XtionConfig {
    XtionConfig {
        sigma_base: 0.0005,
        sigma_per_z2: 2e-3,
        ..XtionConfig::ideal()
    }
}

#[test]
fn same_seed_same_image_other_seed_other_noise() {
    let clean = wall(1.0, 0.2);
    let xtion = Xtion::new(XtionConfig::default(), camera()).unwrap();
    let a = xtion.observe(&clean, 7).unwrap();
    assert_eq!(a, xtion.observe(&clean, 7).unwrap());
    let b = xtion.observe(&clean, 8).unwrap();
    assert_ne!(a.depth, b.depth);
    assert_ne!(a.rgb, b.rgb);
    // And the thread count does not matter.
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    assert_eq!(one.install(|| xtion.observe(&clean, 7).unwrap()), a);
}

#[test]
fn ideal_sensor_measures_the_clean_frame() {
    let clean = wall(1.3, 0.4);
    let out = Xtion::new(XtionConfig::ideal(), camera())
        .unwrap()
        .observe(&clean, 1)
        .unwrap();
    assert_eq!(out.depth, clean.depth);
    assert_eq!(out.rgb, clean.rgb);
}

#[test]
fn depth_noise_sigma_follows_the_model_and_grows_with_distance() {
    let cfg = noise_only();
    let xtion = Xtion::new(cfg.clone(), camera()).unwrap();
    let mut sigmas = Vec::new();
    for z in [0.6, 1.2, 2.4] {
        let clean = wall(z, 0.0);
        let out = xtion.observe(&clean, 3).unwrap();
        let errors: Vec<f64> = out
            .depth
            .iter()
            .zip(&clean.depth)
            .map(|(m, c)| f64::from(*m) - f64::from(*c))
            .collect();
        let n = errors.len() as f64;
        let mean = errors.iter().sum::<f64>() / n;
        let sigma = (errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / n).sqrt();
        let expected = cfg.sigma(z);
        // 19,200 samples: the estimate of σ is within ~1 % (3 standard errors); allow 3 %.
        assert!(
            (sigma / expected - 1.0).abs() < 0.03,
            "z {z}: σ {sigma} vs {expected}"
        );
        assert!(mean.abs() < 4.0 * expected / n.sqrt(), "z {z}: bias {mean}");
        sigmas.push(sigma);
    }
    assert!(sigmas.windows(2).all(|w| w[1] > 2.0 * w[0]), "{sigmas:?}");
}

#[test]
fn disparity_quantisation_puts_depth_on_the_disparity_lattice() {
    let (baseline, focal_px, steps) = (0.075, 570.0, 8.0);
    let cfg = XtionConfig {
        quantisation: Quantisation::Disparity {
            baseline,
            focal_px,
            subpixel_steps: steps,
        },
        ..noise_only()
    };
    let out = Xtion::new(cfg, camera())
        .unwrap()
        .observe(&wall(1.1, 0.3), 5)
        .unwrap();
    for &z in out.depth.iter().filter(|&&z| z > 0.0) {
        let d = baseline * focal_px / f64::from(z) * steps;
        assert!((d - d.round()).abs() < 1e-3, "{z} m is disparity {d}/8");
    }
}

#[test]
fn grazing_surfaces_and_range_limits_lose_their_depth() {
    let cfg = XtionConfig {
        max_incidence: 70f64.to_radians(),
        ..XtionConfig::ideal()
    };
    let xtion = Xtion::new(cfg, camera()).unwrap();
    // Tilted 50° about x: the incidence ranges over roughly 30°–70° across the view.
    let clean = wall(1.0, 50f64.to_radians());
    let out = xtion.observe(&clean, 1).unwrap();
    let cam = camera();
    for v in 1..119 {
        for u in 1..159 {
            let i = v * 160 + u;
            let ray = Vector3::new(
                (u as f64 - cam.cx) / cam.fx,
                (v as f64 - cam.cy) / cam.fy,
                1.0,
            );
            let normal = Vector3::new(0.0, 50f64.to_radians().sin(), -50f64.to_radians().cos());
            let incidence = (ray.dot(&normal).abs() / ray.norm()).acos().to_degrees();
            if incidence < 69.0 {
                assert_eq!(
                    out.depth[i], clean.depth[i],
                    "pixel ({u}, {v}) at {incidence:.1}°"
                );
            } else if incidence > 71.0 {
                assert_eq!(out.depth[i], 0.0, "pixel ({u}, {v}) at {incidence:.1}°");
            }
        }
    }
    let ranged = XtionConfig {
        min_range: 0.5,
        max_range: 1.0,
        ..XtionConfig::ideal()
    };
    let out = Xtion::new(ranged, camera())
        .unwrap()
        .observe(&wall(1.2, 0.0), 1)
        .unwrap();
    assert!(out.depth.iter().all(|&z| z == 0.0));
}

#[test]
fn depth_edges_lose_their_depth_and_flat_surfaces_keep_it() {
    // A box 30 cm in front of a wall: its outline is a discontinuity.
    let cube = RenderMesh::new(
        &Mesh::cuboid(Point3::origin(), Vector3::repeat(0.2), [200, 0, 0]),
        "cube",
    )
    .unwrap();
    let p = |x: f64, y: f64| Point3::new(x, y, 0.0);
    let wall_mesh = Mesh::uniform(
        vec![p(-5.0, -5.0), p(-5.0, 5.0), p(5.0, 5.0), p(5.0, -5.0)],
        vec![[0, 1, 2], [0, 2, 3]],
        [90, 90, 90],
    );
    let wall_mesh = RenderMesh::new(&wall_mesh, "wall").unwrap();
    let clean = Renderer::new(camera(), 0.05)
        .unwrap()
        .render(
            &[
                Instance {
                    mesh: &wall_mesh,
                    model_to_camera: Isometry3::translation(0.0, 0.0, 1.5),
                    id: 1,
                },
                Instance {
                    mesh: &cube,
                    model_to_camera: Isometry3::translation(0.0, 0.0, 1.2),
                    id: 2,
                },
            ],
            &Lighting::default(),
            [0; 3],
        )
        .unwrap();
    let cfg = XtionConfig {
        edge_threshold: 0.05,
        edge_radius: 1,
        ..XtionConfig::ideal()
    };
    let out = Xtion::new(cfg, camera())
        .unwrap()
        .observe(&clean, 1)
        .unwrap();
    let id = |u: usize, v: usize| clean.instance[v * 160 + u];
    let depth = |u: usize, v: usize| clean.depth[v * 160 + u];
    let (mut edges, mut flat) = (0, 0);
    for v in 1..119 {
        for u in 1..159 {
            let around = || (v - 1..=v + 1).flat_map(move |y| (u - 1..=u + 1).map(move |x| (x, y)));
            let z = out.depth[v * 160 + u];
            if around().any(|(x, y)| id(x, y) != id(u, v)) {
                assert_eq!(z, 0.0, "edge pixel ({u}, {v})");
                edges += 1;
            } else if around().all(|(x, y)| (depth(x, y) - depth(u, v)).abs() < 1e-6) {
                assert_eq!(z, depth(u, v), "flat pixel ({u}, {v})");
                flat += 1;
            }
        }
    }
    assert!(
        edges > 50 && flat > 10_000,
        "{edges} edge, {flat} flat pixels"
    );
}

#[test]
fn colour_noise_has_the_configured_sigma() {
    let cfg = XtionConfig {
        colour_sigma: 3.0,
        ..XtionConfig::ideal()
    };
    let clean = wall(1.0, 0.0);
    let out = Xtion::new(cfg, camera())
        .unwrap()
        .observe(&clean, 11)
        .unwrap();
    let diffs: Vec<f64> = out
        .rgb
        .iter()
        .zip(&clean.rgb)
        .map(|(a, b)| f64::from(*a) - f64::from(*b))
        .collect();
    let sigma = (diffs.iter().map(|d| d * d).sum::<f64>() / diffs.len() as f64).sqrt();
    // Rounding to integers adds 1/12 to the variance.
    let expected = (9.0f64 + 1.0 / 12.0).sqrt();
    assert!(
        (sigma / expected - 1.0).abs() < 0.03,
        "{sigma} vs {expected}"
    );
}
