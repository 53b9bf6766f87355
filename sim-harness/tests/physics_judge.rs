//! The physics judge against hand calculations, in real rapier physics: a gripped box's
//! friction threshold where μ·2F = m·(g + a), a bar gripped off its centre of mass turning
//! out, a parallel grip centring a light box it pushes, resting cylinders and a scanned
//! bottle staying put, and the same inputs giving the same outcome.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::path::Path;

use densegrasp_core::testing::shared_asset;
use densegrasp_core::{Mesh, Table};
use grasp::HandModel;
use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector2, Vector3};
use robot_model::Gripper;
use sim_harness::catalog::{Catalog, CatalogConfig};
use sim_harness::physics::{
    settle, ConvexPieces, GraspTrial, ObjectBody, PalmPath, PhysicsConfig, PieceCache,
    TrialOutcome, World, GRAVITY, MOTION_RATE,
};
use sim_harness::protocol::{FailureReason, JudgeConfig};

const TABLE_HEIGHT: f64 = 0.72;

fn table() -> Table {
    Table {
        top: Isometry3::translation(0.75, 0.0, TABLE_HEIGHT),
        half_extents: Vector2::new(0.25, 0.45),
        thickness: 0.04,
    }
}

/// A box of `size` standing on the table at (x, y), its frame at its centre.
fn standing_box(size: Vector3<f64>, x: f64, y: f64) -> (ConvexPieces, Isometry3<f64>) {
    let mesh = Mesh::cuboid(Point3::origin(), size, [200, 200, 200]);
    let pieces = ConvexPieces::decompose(&mesh, &PhysicsConfig::default(), "box").unwrap();
    let pose = Isometry3::translation(x, y, TABLE_HEIGHT + 0.5 * size.z);
    (pieces, pose)
}

/// A top-down grasp closing along world y with the pads' midpoint at `centre`: the palm
/// `opening` open (the pads in that posture), 10 cm above the grasp before, 10 cm above it
/// after the lift.
fn top_down(hand: &HandModel, centre: Point3<f64>, opening: f64) -> PalmPath {
    // Grasp frame: x = closing (world y), z = approach (world −z), y = z × x (world x).
    let frame = Isometry3::from_parts(
        Translation3::from(centre.coords),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[
            Vector3::y(),
            Vector3::x(),
            -Vector3::z(),
        ])),
    );
    let grasp = frame * hand.palm_in_grasp_frame(opening);
    let up = |h: f64| Translation3::new(0.0, 0.0, h) * grasp;
    PalmPath {
        pre_grasp: up(0.1),
        grasp,
        lift: up(0.1),
        opening,
        closed_width: opening,
    }
}

/// How much wider apart than the fingertip frames the pads' innermost points are at `opening`
/// (both sides together), from the pad boxes' corners.
fn pad_offset(opening: f64) -> f64 {
    let hand = Gripper::hsrb().hand_shapes(opening).unwrap();
    let closing = Gripper::closing_axis();
    let innermost = |f: usize, side: f64| {
        let (shape, pose) = &hand.pads[f][0];
        let half = shape.as_cuboid().unwrap().half_extents;
        let corners = (0..8).map(|k| {
            let s = |bit: usize| if k & (1 << bit) == 0 { -1.0 } else { 1.0 };
            pose * Point3::new(s(0) * half.x, s(1) * half.y, s(2) * half.z)
        });
        corners
            .map(|c| side * c.coords.dot(&closing))
            .fold(f64::INFINITY, f64::min)
    };
    // The first pad sits at −closing; its innermost point is its largest coordinate.
    let gap = innermost(1, 1.0) + innermost(0, -1.0);
    gap - opening
}

fn judge(mu: f64) -> JudgeConfig {
    JudgeConfig {
        friction_mu: mu,
        ..JudgeConfig::default()
    }
}

/// One object alone on the table, grasped along `path`.
fn grasp_alone(
    pieces: &ConvexPieces,
    mass: f64,
    pose: Isometry3<f64>,
    path: PalmPath,
    judge: &JudgeConfig,
) -> TrialOutcome {
    let trial = GraspTrial {
        table: table(),
        objects: vec![ObjectBody {
            name: "box",
            pieces,
            mass,
            pose,
        }],
        target: 0,
        path,
    };
    trial.run(judge, &Gripper::hsrb()).unwrap()
}

struct BoxGrip {
    pieces: ConvexPieces,
    pose: Isometry3<f64>,
    path: PalmPath,
}

const BOX_MASS: f64 = 0.3;

/// The 0.3 kg box, a 6 cm cube, gripped at its centre from above (its top stays below the
/// proximal finger links, so only the pads touch it).
fn box_grip() -> BoxGrip {
    let gripper = Gripper::hsrb();
    let hand = HandModel::new(&gripper).unwrap();
    let (pieces, pose) = standing_box(Vector3::new(0.06, 0.06, 0.06), 0.75, 0.0);
    let path = top_down(&hand, Point3::from(pose.translation.vector), 0.09);
    BoxGrip { pieces, pose, path }
}

fn holds(grip: &BoxGrip, judge: &JudgeConfig) -> bool {
    grasp_alone(&grip.pieces, BOX_MASS, grip.pose, grip.path, judge)
        .failure
        .is_none()
}

/// The smallest friction coefficient that holds, by bisection over [lo, hi].
fn threshold_mu(grip: &BoxGrip, judge: &JudgeConfig, mut lo: f64, mut hi: f64) -> f64 {
    assert!(!holds(
        grip,
        &JudgeConfig {
            friction_mu: lo,
            ..judge.clone()
        }
    ));
    assert!(holds(
        grip,
        &JudgeConfig {
            friction_mu: hi,
            ..judge.clone()
        }
    ));
    for _ in 0..7 {
        let mid = 0.5 * (lo + hi);
        if holds(
            grip,
            &JudgeConfig {
                friction_mu: mid,
                ..judge.clone()
            },
        ) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn a_box_gripped_at_its_centre_holds_through_lift_and_shake_with_the_hands_force() {
    let grip = box_grip();
    let config = judge(0.5);
    let outcome = grasp_alone(&grip.pieces, BOX_MASS, grip.pose, grip.path, &config);
    assert_eq!(outcome.failure, None, "{}", outcome.detail);
    // The pads close to the box's width, each pressing with the motor's force cap. The
    // opening is the fingertip frames' distance; the pads' innermost edges stand wider apart
    // than the frames, so the frames end that much closer than the box is wide.
    let width = outcome.closed_width.unwrap();
    let expected = 0.06 - pad_offset(grip.path.opening);
    assert!(
        (width - expected).abs() < 0.0005,
        "closed to {width}, expected {expected}"
    );
    for f in outcome.grip_forces.unwrap() {
        let cap = config.max_grip_force;
        assert!(
            (f - cap).abs() < 0.02 * cap,
            "finger force {f} N, cap {cap} N"
        );
    }
    // It ends lifted with the hand (10 cm). The pads touch along their tip edges, a hinge the
    // box swings about in the shake while its contacts creep: measured 14 mm lower in the grip.
    let rise = outcome.poses_after[0].translation.z - grip.pose.translation.z;
    assert!(
        rise > 0.075 && rise < 0.101,
        "risen {rise} m: {}",
        outcome.detail
    );
}

/// The trial's recorded motion: sampled at its rate from the start poses to where the run
/// stopped, the palm at the path's poses when the stages end, the approach as long as the
/// half-cosine move takes, the fingers at the opening until they close and on the box after.
#[test]
fn a_trial_records_the_hand_and_the_objects_stage_by_stage() {
    let grip = box_grip();
    let config = judge(0.5);
    let outcome = grasp_alone(&grip.pieces, BOX_MASS, grip.pose, grip.path, &config);
    assert_eq!(outcome.failure, None, "{}", outcome.detail);
    let motion = &outcome.motion;
    let samples = &motion.samples;
    let dt = config.physics.timestep;
    for pair in samples[..samples.len() - 1].windows(2) {
        let step = pair[1].time - pair[0].time;
        assert!((step - 1.0 / MOTION_RATE).abs() <= dt + 1e-9, "{step}");
    }
    let first = &samples[0];
    assert_eq!(first.time, 0.0);
    assert_eq!(first.objects, vec![grip.pose]);
    assert!(!first.gripped);
    assert!(
        (first.width - grip.path.opening).abs() < 1e-3,
        "{}",
        first.width
    );
    let last = samples.last().unwrap();
    assert_eq!(last.objects, outcome.poses_after);
    let (approached, closed, lifted) = (
        motion.approached.unwrap(),
        motion.closed.unwrap(),
        motion.lifted.unwrap(),
    );
    assert!(approached < closed && closed < lifted && lifted < last.time);
    // 10 cm at a peak speed of 0.1 m/s on a half-cosine profile: π/2 · 0.1 / 0.1 s.
    let expected = std::f64::consts::FRAC_PI_2 * 0.1 / config.physics.approach_speed;
    assert!((approached - expected).abs() <= dt + 1e-9, "{approached} s");
    let at = |t: f64| samples.iter().find(|s| s.time >= t - 1e-9).unwrap();
    let off = |a: &Isometry3<f64>, b: &Isometry3<f64>| {
        (a.translation.vector - b.translation.vector).norm()
    };
    assert!(off(&at(approached).palm, &grip.path.grasp) < 1e-3);
    assert!(off(&at(lifted).palm, &grip.path.lift) < 1e-3);
    assert!(off(&last.palm, &grip.path.lift) < 1e-3, "the shake returns");
    assert!((at(closed).width - outcome.closed_width.unwrap()).abs() < 1e-3);
    assert!(samples
        .iter()
        .filter(|s| s.time >= closed)
        .all(|s| s.gripped));
    // The shake moves the palm: each translation swings 2·a/ω² out and back.
    let omega = 2.0 * std::f64::consts::PI * config.physics.shake_frequency;
    let swing = 2.0 * config.shake_linear_accel / (omega * omega);
    let widest = samples
        .iter()
        .filter(|s| s.time > lifted)
        .map(|s| off(&s.palm, &grip.path.lift))
        .fold(0.0, f64::max);
    assert!(
        (widest - swing).abs() < 0.1 * swing,
        "{widest} m of {swing} m"
    );
}

#[test]
fn the_friction_threshold_sits_where_friction_carries_the_weight_and_the_shake() {
    let grip = box_grip();
    let force = JudgeConfig::default().max_grip_force;
    let g = -GRAVITY.z;
    // Lift only (no shake): μ·2F = m·g, the lift's own acceleration being ~0.2 m/s².
    let lift_only = JudgeConfig {
        shake_linear_accel: 0.0,
        shake_angular_accel: 0.0,
        ..judge(0.5)
    };
    let expected = BOX_MASS * g / (2.0 * force);
    let found = threshold_mu(&grip, &lift_only, 0.01, 0.2);
    assert!(
        (found - expected).abs() < 0.2 * expected,
        "lift-only threshold μ {found:.4}, hand calculation {expected:.4}"
    );
    // With the shake, friction holds without slipping down to μ·2F = m·(g + a) (the upward
    // stroke). Below that the box slips during the strokes' peaks, briefly, and may still be
    // held at the end: the threshold of being held lies between the lift's and that one, above
    // the lift's. μ 0.05, just above the lift's threshold, drops the box in the shake.
    let shaken = judge(0.05);
    let outcome = grasp_alone(&grip.pieces, BOX_MASS, grip.pose, grip.path, &shaken);
    assert_eq!(
        outcome.failure.as_ref().map(|f| f.0),
        Some(FailureReason::DroppedInShake),
        "{}",
        outcome.detail
    );
    let a = JudgeConfig::default().shake_linear_accel;
    let no_slip = BOX_MASS * (g + a) / (2.0 * force);
    let with_shake = threshold_mu(&grip, &judge(0.5), 0.01, 0.3);
    assert!(
        with_shake > found && with_shake < 1.2 * no_slip,
        "shake threshold μ {with_shake:.4}: not between the lift's {found:.4} and no slip's {no_slip:.4}"
    );
}

#[test]
fn a_bar_gripped_10_cm_off_its_centre_of_mass_turns_out_of_the_grip() {
    let gripper = Gripper::hsrb();
    let hand = HandModel::new(&gripper).unwrap();
    let (pieces, pose) = standing_box(Vector3::new(0.4, 0.04, 0.05), 0.75, 0.0);
    let mass = 0.75;
    let centre = |dx: f64| Point3::new(0.75 + dx, 0.0, TABLE_HEIGHT + 0.025);
    let config = judge(0.5);
    // At its centre the bar holds; 10 cm off, the weight's moment about the closing axis
    // (m·g·0.1 m = 0.74 N·m, 1.1 N·m at the shake's upward peak) turns it in the grip: the
    // pads' contacts lie within 2.7 cm of the grip's centre (μ·F·2.7 cm = 0.4 N·m each at
    // most, less while they carry the weight) and their torsional friction adds
    // 0.005 m·F = 0.15 N·m each.
    let centred = grasp_alone(
        &pieces,
        mass,
        pose,
        top_down(&hand, centre(0.0), 0.07),
        &config,
    );
    assert_eq!(centred.failure, None, "{}", centred.detail);
    let off = grasp_alone(
        &pieces,
        mass,
        pose,
        top_down(&hand, centre(0.1), 0.07),
        &config,
    );
    let reason = off.failure.as_ref().map(|f| f.0);
    assert!(
        matches!(
            reason,
            Some(FailureReason::DroppedInShake | FailureReason::SlippedOnLift)
        ),
        "{reason:?}: {}",
        off.detail
    );
    let turned = pose.rotation.angle_to(&off.poses_after[0].rotation);
    assert!(
        turned > 10f64.to_radians(),
        "turned {:.1}°",
        turned.to_degrees()
    );
}

#[test]
fn a_can_gripped_off_its_middle_stays_level_while_the_pads_friction_carries_its_moment() {
    let gripper = Gripper::hsrb();
    let hand = HandModel::new(&gripper).unwrap();
    let catalog = Catalog::builtin().unwrap();
    let can = catalog
        .objects
        .iter()
        .find(|m| m.name == "005_tomato_soup_can")
        .unwrap();
    let pieces = PieceCache::new(&PhysicsConfig::default())
        .pieces(&can.mesh, &can.name)
        .unwrap();
    // Lying along world x; gripped across its diameter at its axis' height, 3 cm along x
    // from its middle: the weight's moment about the closing axis, m·g·0.03 m = 0.10 N·m
    // (0.16 N·m at the shake's upward peak), is below what the pads' torsional friction
    // alone holds (0.005 m·F per pad, 0.3 N·m at 30 N), so the can stays level.
    let radius = 0.5 * can.mesh.aabb().size().x;
    let lying = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2);
    let pose = Isometry3::from_parts(Translation3::new(0.75, 0.0, TABLE_HEIGHT + radius), lying);
    let centre = Point3::new(0.78, 0.0, TABLE_HEIGHT + radius);
    let outcome = grasp_alone(
        &pieces,
        can.mass,
        pose,
        top_down(&hand, centre, 0.09),
        &judge(0.5),
    );
    assert_eq!(outcome.failure, None, "{}", outcome.detail);
    let turned = pose.rotation.angle_to(&outcome.poses_after[0].rotation);
    assert!(
        turned < 2f64.to_radians(),
        "turned {:.1}° in the grip",
        turned.to_degrees()
    );
}

#[test]
fn a_finger_touching_first_pushes_a_light_box_into_the_middle_of_the_grip() {
    let gripper = Gripper::hsrb();
    let hand = HandModel::new(&gripper).unwrap();
    let offset = 0.015;
    let (pieces, pose) = standing_box(Vector3::new(0.04, 0.04, 0.06), 0.75, offset);
    let centre = Point3::new(0.75, 0.0, TABLE_HEIGHT + 0.03);
    let outcome = grasp_alone(
        &pieces,
        0.05,
        pose,
        top_down(&hand, centre, 0.09),
        &judge(0.5),
    );
    assert_eq!(outcome.failure, None, "{}", outcome.detail);
    // The first finger pushed the box 15 mm until the second met it: it is held centred.
    let y = outcome.poses_after[0].translation.y;
    assert!(
        y.abs() < 0.003,
        "box held {:.1} mm off the grip's centre",
        1e3 * y
    );
}

#[test]
fn a_can_and_a_bottle_left_on_their_base_or_side_stay_put() {
    let catalog = Catalog::builtin().unwrap();
    let config = PhysicsConfig::default();
    // Their bases are many-sided faces: standing on them tests the pieces' feet.
    for name in ["005_tomato_soup_can", "006_mustard_bottle"] {
        let object = catalog.objects.iter().find(|m| m.name == name).unwrap();
        rests_in_place(object, &config);
    }
}

fn rests_in_place(object: &densegrasp_core::ObjectModel, config: &PhysicsConfig) {
    let bbox = object.mesh.aabb();
    let upright = Isometry3::translation(0.75, 0.0, TABLE_HEIGHT - bbox.min.z);
    let lying_turn =
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    // Lying on its side: after the turn the model's −y extent points down.
    let lying = Isometry3::from_parts(
        Translation3::new(0.75, 0.0, TABLE_HEIGHT - bbox.min.y),
        lying_turn,
    );
    for (how, placed) in [("on its base", upright), ("on its side", lying)] {
        stays_put(object, config, how, placed);
    }
}

/// Settled from `placed`, `object` rests next to where it was put (a polygonal side rolls
/// onto a facet) and then stays there.
fn stays_put(
    object: &densegrasp_core::ObjectModel,
    config: &PhysicsConfig,
    how: &str,
    placed: Isometry3<f64>,
) {
    let pieces = PieceCache::new(config)
        .pieces(&object.mesh, &object.name)
        .unwrap();
    let body = ObjectBody {
        name: &object.name,
        pieces: &pieces,
        mass: object.mass,
        pose: placed,
    };
    let pose = settle(config, &table(), &[body])[0];
    let shift = (pose.translation.vector - placed.translation.vector).norm();
    assert!(
        shift < 0.003,
        "{} {how}: settled {:.2} mm away",
        object.name,
        1e3 * shift
    );
    let mut world = World::new(config, 0.5);
    world.add_table(&table());
    let (handle, _) = world.add_object(&ObjectBody { pose, ..body });
    world.run_for(2.0);
    let now = world.pose(handle);
    let drift = (now.translation.vector - pose.translation.vector).norm();
    let turned = pose.rotation.angle_to(&now.rotation);
    assert!(
        drift < 0.001,
        "{} {how}: drifted {:.2} mm",
        object.name,
        1e3 * drift
    );
    assert!(
        turned < 1f64.to_radians(),
        "{} {how}: turned {:.2}°",
        object.name,
        turned.to_degrees()
    );
}

#[test]
fn a_scanned_bottle_on_its_base_of_many_near_coplanar_triangles_stays_put() {
    let Some(scans) = shared_asset("ycb16k") else {
        return;
    };
    // The scan's flat base is dozens of hull triangles flat to 0.03 mm: without one foot
    // across them it stood on one small triangle at a time and wandered millimetres a second.
    let yaml = format!(
        "dir: {}\nunit: m\nnames: [021_bleach_cleanser]\n",
        scans.display()
    );
    let config: CatalogConfig = serde_saphyr::from_str(&yaml).unwrap();
    let catalog = Catalog::from_config(&config, Path::new("/")).unwrap();
    let bottle = &catalog.objects[0];
    let upright = Isometry3::translation(0.75, 0.0, TABLE_HEIGHT - bottle.mesh.aabb().min.z);
    stays_put(bottle, &PhysicsConfig::default(), "on its base", upright);
}

#[test]
fn settling_drops_a_box_onto_the_table_at_rest() {
    let (pieces, pose) = standing_box(Vector3::new(0.05, 0.05, 0.08), 0.75, 0.1);
    let floating = Translation3::new(0.0, 0.0, 0.01) * pose;
    let settled = settle(
        &PhysicsConfig::default(),
        &table(),
        &[ObjectBody {
            name: "box",
            pieces: &pieces,
            mass: 0.2,
            pose: floating,
        }],
    );
    let z = settled[0].translation.z - TABLE_HEIGHT;
    assert!(
        (z - 0.04).abs() < 0.0005,
        "centre {:.2} mm above the top",
        1e3 * z
    );
    assert!(settled[0].rotation.angle_to(&pose.rotation) < 0.01);
}

#[test]
fn the_same_inputs_give_the_same_outcome() {
    let grip = box_grip();
    let config = judge(0.06);
    let a = grasp_alone(&grip.pieces, BOX_MASS, grip.pose, grip.path, &config);
    // Another trial in between leaves nothing behind.
    let _ = grasp_alone(&grip.pieces, BOX_MASS, grip.pose, grip.path, &judge(0.5));
    let b = grasp_alone(&grip.pieces, BOX_MASS, grip.pose, grip.path, &config);
    assert_eq!(a, b);
    let bits = |o: &TrialOutcome| -> Vec<u64> {
        o.poses_after
            .iter()
            .flat_map(|p| {
                p.to_homogeneous()
                    .iter()
                    .map(|v| v.to_bits())
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
}
