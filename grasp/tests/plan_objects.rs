//! End-to-end planning on the five grasp objects' shapes in random stable poses.

mod common;

use common::*;
use densegrasp_core::Symmetry;
use grasp::{GraspError, ObstacleKind, RejectReason, Stage};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};

/// The paper's expected closing direction for a resting pose: the narrowest horizontal axis
/// of the model's box that fits, or for a symmetric object any direction across the axis.
fn closing_error_deg(
    model: &densegrasp_core::ObjectModel,
    pose: &Isometry3<f64>,
    closing: &Vector3<f64>,
) -> f64 {
    if let Some(s) = model.symmetry.continuous.first() {
        let axis = pose.rotation * s.axis.into_inner();
        return (90.0 - axis.dot(closing).abs().acos().to_degrees()).abs();
    }
    let size = model.bbox.size();
    let narrowest = (0..3)
        .map(|k| (size[k], pose.rotation * Vector3::ith(k, 1.0)))
        .filter(|(_, axis)| axis.z.abs() < 0.5)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, axis)| axis)
        .expect("a resting box has horizontal axes");
    narrowest.dot(closing).abs().min(1.0).acos().to_degrees()
}

#[test]
fn every_object_in_random_stable_poses_gets_a_plan_along_its_narrow_dimension() {
    let robot = Robot::hsrb();
    let models = grasp_objects();
    let planner = robot.planner(models.clone());
    let mut rng = rng(11);
    let scene = scene(Vec::new());
    for model in &models {
        for trial in 0..3 {
            let pose = random_stable_pose(model, &mut rng);
            let report = planner
                .plan(model.id, &[world_pose(model.id, pose)], &scene)
                .unwrap();
            let best = report.plans.first().unwrap_or_else(|| {
                panic!(
                    "{} trial {trial}: no plan; main failure {:?} of {} candidates",
                    model.name,
                    report.main_failure(),
                    report.candidates()
                )
            });
            let error = closing_error_deg(model, &pose, &best.candidate.closing);
            assert!(
                error <= 5.0,
                "{} trial {trial}: closing axis {error:.1}° off",
                model.name
            );
            // The plan's poses are consistent: lift straight above the grasp, pre-grasp behind it.
            let up = best.lift.translation.vector - best.grasp.translation.vector;
            assert!((up - Vector3::new(0.0, 0.0, 0.10)).norm() < 1e-9);
            let back = best.grasp.translation.vector - best.pre_grasp.translation.vector;
            assert!((back.normalize() - best.candidate.approach.into_inner()).norm() < 1e-9);
            let safety = grasp::PlannerConfig::default().checks.grip_safety_factor;
            assert!(best.required_force > 0.0 && best.required_force * safety <= 30.0);
            assert!(best.closed_width <= best.opening);
        }
    }
}

#[test]
fn object_wider_than_the_gripper_gets_no_plan_and_says_why() {
    let robot = Robot::hsrb();
    let crate_box = model(
        50,
        "crate",
        box_mesh([0.20, 0.18, 0.15]),
        Symmetry::none(),
        1.0,
    );
    let planner = robot.planner(vec![crate_box.clone()]);
    let pose = rest_on_table(&crate_box, UnitQuaternion::identity(), 0.65, 0.0, 0.3);
    let report = planner
        .plan(50, &[world_pose(50, pose)], &scene(Vec::new()))
        .unwrap();
    assert!(report.plans.is_empty());
    assert!(!report.rejected.is_empty());
    match report.main_failure() {
        Some(RejectReason::TooWide {
            extent,
            max_opening,
        }) => {
            assert!((extent - 0.15).abs() < 1e-9, "narrowest extent {extent}");
            assert!(*max_opening < 0.15);
        }
        other => panic!("expected TooWide, got {other:?}"),
    }
}

#[test]
fn a_candidate_through_the_table_is_rejected_for_the_table() {
    // A flat box lying on the table: its narrowest axis is vertical, so the first tier's
    // fingers would close from below the table top.
    let robot = Robot::hsrb();
    let slab = model(
        60,
        "slab",
        box_mesh([0.16, 0.09, 0.03]),
        Symmetry::none(),
        0.2,
    );
    let planner = robot.planner(vec![slab.clone()]);
    let pose = rest_on_table(&slab, UnitQuaternion::identity(), 0.65, 0.0, 0.0);
    let report = planner
        .plan(60, &[world_pose(60, pose)], &scene(Vec::new()))
        .unwrap();
    let vertical: Vec<_> = report
        .rejected
        .iter()
        .filter(|r| r.candidate.tier == 0)
        .collect();
    assert!(!vertical.is_empty());
    for r in &vertical {
        assert!(r.candidate.closing.z.abs() > 0.99);
        assert!(
            matches!(
                r.reason,
                RejectReason::HandCollision {
                    with: ObstacleKind::Table,
                    ..
                }
            ),
            "{:?}",
            r.reason
        );
    }
    // The plan found closes across the 9 cm side instead.
    let best = report.plans.first().expect("the 9 cm side fits");
    assert!(best.candidate.tier == 1 && (best.candidate.closing.y.abs() - 1.0).abs() < 1e-9);
}

#[test]
fn a_neighbour_in_the_way_blocks_the_hand() {
    let robot = Robot::hsrb();
    let models = grasp_objects();
    let planner = robot.planner(models.clone());
    let can = &models[0];
    let bleach = &models[4];
    let can_pose = rest_on_table(can, UnitQuaternion::identity(), 0.65, 0.0, 0.0);
    let report_alone = planner
        .plan(5, &[world_pose(5, can_pose)], &scene(Vec::new()))
        .unwrap();
    // The bleach bottle right beside the can: some candidates must now hit it.
    let bleach_pose = rest_on_table(bleach, UnitQuaternion::identity(), 0.65, 0.095, 0.0);
    let poses = [world_pose(5, can_pose), world_pose(21, bleach_pose)];
    let report = planner.plan(5, &poses, &scene(Vec::new())).unwrap();
    let hits = |r: &grasp::PlanReport| {
        r.rejected
            .iter()
            .filter(|x| {
                matches!(
                    x.reason,
                    RejectReason::HandCollision {
                        with: ObstacleKind::Object(21),
                        ..
                    }
                )
            })
            .count()
    };
    assert_eq!(hits(&report_alone), 0);
    assert!(hits(&report) > 0);
    for plan in &report.plans {
        assert!(
            plan.candidate.closing.y.abs() < 0.9,
            "fingers cannot go between can and bottle"
        );
    }
    let stages: Vec<Stage> = report
        .rejected
        .iter()
        .filter_map(|x| match x.reason {
            RejectReason::HandCollision {
                stage,
                with: ObstacleKind::Object(21),
            } => Some(stage),
            _ => None,
        })
        .collect();
    assert!(stages.contains(&Stage::Grasp));
}

#[test]
fn bad_input_gives_typed_errors() {
    let robot = Robot::hsrb();
    let models = grasp_objects();
    let planner = robot.planner(models.clone());
    let can_pose = rest_on_table(&models[0], UnitQuaternion::identity(), 0.65, 0.0, 0.0);
    let mut nan = can_pose;
    nan.translation.vector.x = f64::NAN;
    assert!(matches!(
        planner.plan(5, &[world_pose(5, nan)], &scene(Vec::new())),
        Err(GraspError::InvalidPose { obj_id: 5, .. })
    ));
    assert!(matches!(
        planner.plan(99, &[world_pose(99, can_pose)], &scene(Vec::new())),
        Err(GraspError::UnknownObject { obj_id: 99, .. })
    ));
    let mut no_table = scene(Vec::new());
    no_table.table = None;
    assert!(matches!(
        planner.plan(5, &[world_pose(5, can_pose)], &no_table),
        Err(GraspError::NoTable)
    ));
    let flat = box_mesh([0.1, 0.1, 0.0]);
    let flat_model = densegrasp_core::ObjectModel {
        id: 70,
        name: "flat".into(),
        bbox: flat.aabb(),
        points: flat.positions.clone(),
        diameter: 0.14,
        mesh: flat,
        symmetry: Symmetry::none(),
        mass: 0.1,
    };
    match grasp::GraspPlanner::new(
        grasp::PlannerConfig::default(),
        vec![flat_model],
        &robot.robot,
        &robot.gripper,
    ) {
        Err(GraspError::DegenerateModel {
            obj_id: 70,
            message,
            ..
        }) => assert!(message.contains("flat"), "{message}"),
        other => panic!("expected DegenerateModel, got {:?}", other.err()),
    }
}

#[test]
fn lazy_scene_checks_find_the_plan_that_checking_everything_finds() {
    // A batch larger than any tier checks every candidate before the first verification,
    // as an exhaustive planner would; the lazy search must pick the same grasp.
    let robot = Robot::hsrb();
    let models = grasp_objects();
    let mut rng = rng(5);
    let lazy = robot.planner(models.clone());
    let mut exhaustive_config = grasp::PlannerConfig::default();
    exhaustive_config.checks.scene_check_batch = usize::MAX / 2;
    let exhaustive = grasp::GraspPlanner::new(
        exhaustive_config,
        models.clone(),
        &robot.robot,
        &robot.gripper,
    )
    .unwrap();
    let scene = scene(Vec::new());
    for model in [&models[0], &models[1], &models[3]] {
        let poses = [world_pose(model.id, random_stable_pose(model, &mut rng))];
        let a = lazy.plan(model.id, &poses, &scene).unwrap();
        let b = exhaustive.plan(model.id, &poses, &scene).unwrap();
        assert_eq!(b.not_checked, 0);
        assert!(
            a.not_checked > 0,
            "{}: the lazy search checked everything",
            model.name
        );
        assert_eq!(a.candidates(), b.candidates());
        let (pa, pb) = (&a.plans[0], &b.plans[0]);
        assert_eq!(pa.candidate, pb.candidate, "{}", model.name);
        assert!((pa.score.total - pb.score.total).abs() < 1e-12);
    }
}

#[test]
fn a_strongly_curved_banana_lying_flat_gets_a_plan_on_its_body() {
    // Bent so far that the box centre lies in the empty space inside the arc: a grasp
    // centred on the box would find no contact for one finger.
    let robot = Robot::hsrb();
    let banana = model(
        12,
        "curved_banana",
        banana_mesh(0.24, 0.037, 0.085),
        Symmetry::none(),
        0.12,
    );
    let centre = banana.mesh.aabb().center();
    let inside_arc = banana
        .mesh
        .positions
        .iter()
        .map(|p| (p - centre).norm())
        .fold(f64::INFINITY, f64::min);
    assert!(
        inside_arc > 0.008,
        "box centre {inside_arc} m from the surface"
    );
    let planner = robot.planner(vec![banana.clone()]);
    for yaw in [0.0, 1.0, 2.5] {
        let pose = rest_on_table(&banana, UnitQuaternion::identity(), 0.65, 0.0, yaw);
        let report = planner
            .plan(12, &[world_pose(12, pose)], &scene(Vec::new()))
            .unwrap();
        let best = report.plans.first().unwrap_or_else(|| {
            panic!(
                "yaw {yaw}: no plan; main failure {:?}",
                report.main_failure()
            )
        });
        // The fingers close horizontally across the tube, not across the whole arc.
        assert!(
            best.candidate.closing.z.abs() < 0.1,
            "{:?}",
            best.candidate.closing
        );
        assert!(
            best.closed_width < 0.05,
            "closed width {}",
            best.closed_width
        );
        // The hand opens for the local cross-section (tube plus clearance), not for the
        // whole arc, and its centre lies on the body: within the tube's radius of a vertex.
        assert!(best.opening < 0.07, "opening {}", best.opening);
        let on_body = pose.inverse_transform_point(&best.candidate.centre);
        let to_surface = banana
            .mesh
            .positions
            .iter()
            .map(|p| (p - on_body).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            to_surface < 0.025,
            "grasp centre {to_surface} m from the surface"
        );
    }
}

#[test]
fn an_obstacle_sunk_into_the_table_is_a_false_detection_and_is_left_out() {
    let robot = Robot::hsrb();
    let models = grasp_objects();
    let planner = robot.planner(models.clone());
    let (can, tuna) = (&models[0], &models[2]);
    let tuna_pose = rest_on_table(tuna, UnitQuaternion::identity(), 0.65, 0.0, 0.0);
    // A soup can "seen" on the tuna's lid: its top at the lid, the rest of it in the table.
    let resting_can = rest_on_table(can, UnitQuaternion::identity(), 0.65, 0.0, 0.0);
    let sunk = |depth: f64| Isometry3::translation(0.0, 0.0, -depth) * resting_can;
    let phantom = sunk(0.102 - 0.034);
    let report = planner
        .plan(
            7,
            &[world_pose(7, tuna_pose), world_pose(5, phantom)],
            &scene(Vec::new()),
        )
        .unwrap();
    assert_eq!(report.inside_table, vec![5]);
    assert!(!report.plans.is_empty(), "{:?}", report.main_failure());
    // Within the support prior's reach (3 cm) a sunk estimate is a real object's depth error:
    // moved onto the table, it stays an obstacle.
    let beside = Isometry3::translation(0.0, 0.2, 0.0) * sunk(0.02);
    let report = planner
        .plan(
            7,
            &[world_pose(7, tuna_pose), world_pose(5, beside)],
            &scene(Vec::new()),
        )
        .unwrap();
    assert!(report.inside_table.is_empty());
}

#[test]
fn an_obstacle_deep_inside_the_target_is_a_false_detection_and_is_left_out() {
    let robot = Robot::hsrb();
    let models = grasp_objects();
    let planner = robot.planner(models.clone());
    let mustard = &models[1];
    // The 9.7 × 6.7 × 19.1 cm box standing, its 6.7 cm across y: the narrow axis to close on.
    let box_pose = rest_on_table(mustard, UnitQuaternion::identity(), 0.65, 0.0, 0.0);
    // A tuna can "seen" on the box's +y face, on its side, axis along y: half of it inside
    // the box (one rim 2.5 cm deep), the other rim 0.9 cm out of the face the pad meets.
    let on_its_side =
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    let inside_face = |y: f64| {
        Isometry3::from_parts(
            (box_pose.translation.vector + Vector3::new(0.0, y, 0.095)).into(),
            on_its_side,
        )
    };
    let report = planner
        .plan(
            6,
            &[world_pose(6, box_pose), world_pose(7, inside_face(0.025))],
            &scene(Vec::new()),
        )
        .unwrap();
    assert_eq!(report.inside_target, vec![7]);
    let best = report
        .plans
        .first()
        .expect("a plan once the phantom is left out");
    let closing = best.candidate.closing.into_inner();
    assert!(closing.y.abs() > 0.95, "closes along {closing:?}");
    // A real neighbour against the face, 3 mm into the box by its pose error, stays.
    let touching = inside_face(0.0335 + 0.017 - 0.003);
    let report = planner
        .plan(
            6,
            &[world_pose(6, box_pose), world_pose(7, touching)],
            &scene(Vec::new()),
        )
        .unwrap();
    assert!(report.inside_target.is_empty());
}
