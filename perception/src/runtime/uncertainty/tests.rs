use super::*;
use nalgebra::Translation3;

fn at(x: f64, weight: f64) -> Hypothesis {
    Hypothesis {
        offset: Vector6::new(x, 0.0, 0.0, 0.0, 0.0, 0.0),
        weight,
    }
}

fn evidence(hypotheses: &[Hypothesis]) -> Evidence<'_> {
    Evidence {
        hypotheses,
        fit_residual: None,
        rivals: &[],
        visible_fraction: 1.0,
        radius: 0.06,
    }
}

fn sigma(u: &PoseUncertainty, k: usize) -> f64 {
    u.covariance[(k, k)].sqrt()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn two_hypotheses_a_centimetre_either_side_give_a_centimetre_sigma() {
    let u = pose_covariance(&evidence(&[at(-0.01, 0.5), at(0.01, 0.5)]));
    assert!(close(sigma(&u, 0), 0.01), "{}", u.covariance);
    // Nothing else is known: every other axis sits at its floor.
    assert!(close(sigma(&u, 1), TRANSLATION_FLOOR_M) && close(sigma(&u, 2), TRANSLATION_FLOOR_M));
    for k in 3..6 {
        assert!(close(sigma(&u, k), ROTATION_FLOOR_RAD));
    }
    u.validate().unwrap();
}

#[test]
fn confidences_weight_the_spread_about_the_weighted_mean() {
    // Weights 3 : 1 at 0 and 4 cm: mean 1 cm, variance 0.75·1² + 0.25·3² = 3 cm².
    let u = pose_covariance(&evidence(&[at(0.0, 0.3), at(0.04, 0.1)]));
    assert!(close(u.covariance[(0, 0)], 3e-4), "{}", u.covariance);
}

#[test]
fn the_fit_residual_adds_its_distance_and_its_turn_at_the_radius() {
    let u = pose_covariance(&Evidence {
        fit_residual: Some(0.003),
        ..evidence(&[])
    });
    for k in 0..3 {
        assert!(close(sigma(&u, k), 0.003));
        // 3 mm at a 6 cm radius: 0.05 rad.
        assert!(close(sigma(&u, k + 3), 0.05));
    }
}

#[test]
fn a_rival_minimum_enters_as_an_equal_odds_mixture() {
    let turn = 20f64.to_radians();
    let rival = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, turn);
    let u = pose_covariance(&Evidence {
        rivals: &[rival],
        ..evidence(&[])
    });
    assert!(close(u.covariance[(5, 5)], turn * turn / 2.0));
    assert!(close(sigma(&u, 3), ROTATION_FLOOR_RAD));
}

#[test]
fn a_quarter_visible_object_has_four_times_the_variance() {
    let u = pose_covariance(&Evidence {
        visible_fraction: 0.25,
        ..evidence(&[at(-0.01, 1.0), at(0.01, 1.0)])
    });
    assert!(close(sigma(&u, 0), 0.02));
    // Hidden entirely: bounded by the least visible fraction, and a NaN counts as hidden.
    let hidden = |v| {
        pose_covariance(&Evidence {
            visible_fraction: v,
            ..evidence(&[at(-0.01, 1.0), at(0.01, 1.0)])
        })
    };
    let want = 0.01 / MIN_VISIBLE_FRACTION.sqrt();
    assert!(close(sigma(&hidden(0.0), 0), want) && close(sigma(&hidden(f64::NAN), 0), want));
}

#[test]
fn sigmas_stop_at_the_cap_and_bad_numbers_do_not_escape() {
    let u = pose_covariance(&evidence(&[at(-0.2, 1.0), at(0.2, 1.0)]));
    assert!(close(sigma(&u, 0), TRANSLATION_CAP_M));
    let nan = pose_covariance(&Evidence {
        fit_residual: Some(f64::NAN),
        ..evidence(&[at(f64::NAN, 1.0), at(0.0, f64::NAN)])
    });
    nan.validate().unwrap();
    assert!(sigma(&nan, 0) <= TRANSLATION_CAP_M + 1e-12);
}

#[test]
fn the_spin_about_a_symmetry_axis_is_no_offset() {
    let from = Isometry3::from_parts(
        Translation3::new(0.1, 0.0, 0.8),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.7),
    );
    let axis = Vector3::z_axis();
    let spun = from * UnitQuaternion::from_axis_angle(&axis, 1.0);
    assert!(offset(&from, &spun, Some(&axis)).norm() < 1e-12);
    // Without the symmetry the same spin is a 1 rad turn.
    assert!(close(offset(&from, &spun, None).norm(), 1.0));
    // A 0.1 rad tilt across the axis (camera x is across it) survives the spin.
    let tilted = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.1) * spun.rotation;
    let tilted = Isometry3::from_parts(from.translation, tilted);
    assert!(close(offset(&from, &tilted, Some(&axis)).norm(), 0.1));
    // Hypotheses spinning about the axis leave the rotation at its floor.
    let hypotheses: Vec<Hypothesis> = (0..8)
        .map(|k| {
            let spin = UnitQuaternion::from_axis_angle(&axis, f64::from(k) * 0.8);
            Hypothesis {
                offset: offset(&from, &(from * spin), Some(&axis)),
                weight: 1.0,
            }
        })
        .collect();
    let u = pose_covariance(&evidence(&hypotheses));
    for k in 3..6 {
        assert!(close(sigma(&u, k), ROTATION_FLOOR_RAD));
    }
}

#[test]
fn a_cylinder_is_symmetric_about_its_axis() {
    let points: Vec<Point3<f64>> = (0..40)
        .flat_map(|a| {
            (0..10).map(move |h| {
                let a = f64::from(a) * std::f64::consts::TAU / 40.0;
                Point3::new(0.03 * a.cos(), 0.03 * a.sin(), 0.01 * f64::from(h))
            })
        })
        .collect();
    let axis = symmetry_axis(&points).unwrap();
    assert!(axis.z.abs() > 1.0 - 1e-9, "{axis:?}");
    assert!(symmetry_axis(&points[..2]).is_none());
}

#[test]
fn the_visible_fraction_counts_points_inside_the_mask() {
    let camera = CameraIntrinsics {
        width: 10,
        height: 10,
        fx: 100.0,
        fy: 100.0,
        cx: 4.5,
        cy: 4.5,
    };
    // Four points 1 m ahead, two on the left half of the image and two on the right.
    let points =
        [(-0.03, 0.0), (-0.02, 0.0), (0.02, 0.0), (0.03, 0.0)].map(|(x, y)| Point3::new(x, y, 0.0));
    let pose = Isometry3::translation(0.0, 0.0, 1.0);
    let left: Vec<bool> = (0..100).map(|p| p % 10 < 5).collect();
    assert!(close(visible_fraction(&points, &pose, &camera, &left), 0.5));
    assert!(close(
        visible_fraction(&points, &pose, &camera, &[true; 100]),
        1.0
    ));
    assert!(close(visible_fraction(&[], &pose, &camera, &left), 0.0));
}
