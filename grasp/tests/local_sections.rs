//! The local-section tiers: a bent tube whose whole-object box offers no closing width that
//! works is grasped across its body; straight objects keep the whole-object tiers' plans.

mod common;

use common::*;
use densegrasp_core::Symmetry;
use grasp::{GraspPlanner, PlannerConfig, RejectReason};
use nalgebra::{Point3, UnitQuaternion, Vector3};

/// Tiers of the paper's rule for an object without a symmetry axis (the box's three axes);
/// the local-section tiers come after them.
const WHOLE_OBJECT_TIERS: usize = 3;

/// A tube of 40 mm diameter bent along 160° of a 12 cm radius, lying in the x-y plane
/// (`banana_mesh` centres its box on the origin; the arc's apex then lies at -y).
const BEND: f64 = 0.12;
const HALF_ANGLE_DEG: f64 = 80.0;
const DIAMETER: f64 = 0.04;

fn bent_tube() -> densegrasp_core::ObjectModel {
    let length = 2.0 * HALF_ANGLE_DEG.to_radians() * BEND;
    model(
        30,
        "bent_tube",
        banana_mesh(length, DIAMETER, BEND),
        Symmetry::none(),
        0.1,
    )
}

/// The centreline's tangent at its point nearest to `p` (model frame), and the distance.
fn centreline_near(tube: &densegrasp_core::ObjectModel, p: &Point3<f64>) -> (Vector3<f64>, f64) {
    // `banana_mesh` shifts the arc by its box centre; the caps' centres are the last two
    // vertices, so the shift is recovered from the first one.
    let half = HALF_ANGLE_DEG.to_radians();
    let first_cap = tube.mesh.positions[tube.mesh.positions.len() - 2];
    let shift =
        first_cap.coords - Vector3::new(BEND * (-half).sin(), BEND * (1.0 - half.cos()), 0.0);
    (0..=4000)
        .map(|i| -half + 2.0 * half * f64::from(i) / 4000.0)
        .map(|a| {
            let c = Point3::new(BEND * a.sin(), BEND * (1.0 - a.cos()), 0.0) + shift;
            (Vector3::new(a.cos(), a.sin(), 0.0), (p - c).norm())
        })
        .fold(
            (Vector3::x(), f64::INFINITY),
            |b, v| if v.1 < b.1 { v } else { b },
        )
}

#[test]
fn a_bent_tube_on_the_table_is_gripped_across_its_body_at_a_section() {
    let robot = Robot::hsrb();
    let tube = bent_tube();
    // The whole box spans the bend: 40 mm tall (a finger would go under the tube), and
    // too wide for the hand along both of its other axes (about 123 and 276 mm).
    let size = tube.bbox.size();
    assert!((size.z - DIAMETER).abs() < 1e-3, "{size:?}");
    let (_, max_opening) = robot.gripper.opening_range();
    let clearance = PlannerConfig::default().candidates.opening_clearance;
    assert!(
        size.x.min(size.y) + 2.0 * clearance > max_opening,
        "{size:?}"
    );
    // A slab of half-thickness h across the body: from the outer side at the centre to the
    // inner side at the slab's faces, (R + r) − √((R − r)² − h²).
    let h = PlannerConfig::default()
        .candidates
        .local_sections
        .slab_half_width
        * size.x;
    let r = 0.5 * DIAMETER;
    let widest_section = (BEND + r) - ((BEND - r).powi(2) - h * h).sqrt();
    let planner = robot.planner(vec![tube.clone()]);
    for yaw in [0.0, 0.8, 2.0, -2.6] {
        let pose = rest_on_table(&tube, UnitQuaternion::identity(), 0.65, 0.0, yaw);
        let report = planner
            .plan(30, &[world_pose(30, pose)], &scene(Vec::new()))
            .unwrap();
        // The paper's rule alone finds nothing: its middle and long axes are too wide, its
        // narrowest (vertical) one puts a finger into the table.
        for r in &report.rejected {
            if r.candidate.tier == 1 || r.candidate.tier == 2 {
                assert!(matches!(r.reason, RejectReason::TooWide { .. }), "{r:?}");
            }
        }
        assert!(report.rejected.iter().any(|r| r.candidate.tier == 0));
        let best = report.plans.first().unwrap_or_else(|| {
            panic!(
                "yaw {yaw}: no plan; main failure {:?}",
                report.main_failure()
            )
        });
        let c = &best.candidate;
        assert!(c.tier >= WHOLE_OBJECT_TIERS, "yaw {yaw}: tier {}", c.tier);
        // The section's width is the tube's diameter, plus what the slab's own bend adds
        // (its inner side curves in by 4 mm within the slab); the contacts close on the
        // diameter.
        assert!(
            c.extent > DIAMETER - 0.001 && c.extent < widest_section + 0.001,
            "yaw {yaw}: extent {} (at most {widest_section})",
            c.extent
        );
        // On the bend's inner side the flat pad (39 mm wide) bridges the arc of radius
        // BEND − r: its contact sits on the chord, the sagitta w²/8(R − r) inside the tube.
        let [a, b] = best.contacts.map(|k| k.point);
        let across = (b - a).dot(&c.closing);
        let sagitta = 0.039_f64.powi(2) / (8.0 * (BEND - r));
        assert!(
            across > DIAMETER - sagitta - 0.0005 && across < DIAMETER + 0.001,
            "yaw {yaw}: contacts {across} apart (sagitta {sagitta})"
        );
        // The fingertip frames stop just inside the pad faces (0.65 mm, and the pads' 5°
        // tilt over their touching part): the closed width is a little under the diameter.
        assert!(
            best.closed_width < DIAMETER && best.closed_width > DIAMETER - 0.004,
            "yaw {yaw}: closed width {}",
            best.closed_width
        );
        // Level, across the body where the fingers are: perpendicular to the local tangent.
        assert!(c.closing.z.abs() < 0.1, "yaw {yaw}: {:?}", c.closing);
        let centre = pose.inverse_transform_point(&c.centre);
        let closing = pose.inverse_transform_vector(&c.closing);
        let (tangent, off_centreline) = centreline_near(&tube, &centre);
        assert!(
            closing.dot(&tangent).abs() < 5_f64.to_radians().sin(),
            "yaw {yaw}: closing {closing:?} along the tangent {tangent:?}"
        );
        // On the body: the centre at most the deepest depth offset above the centreline.
        assert!(
            off_centreline < 0.035,
            "yaw {yaw}: {off_centreline} m off the body"
        );
    }
}

#[test]
fn the_section_tiers_leave_the_whole_object_tiers_plans_as_they_were() {
    let robot = Robot::hsrb();
    let models = grasp_objects();
    let with_sections = robot.planner(models.clone());
    let mut config = PlannerConfig::default();
    config.candidates.local_sections.enabled = false;
    let without = GraspPlanner::new(config, models.clone(), &robot.robot, &robot.gripper).unwrap();
    let mut rng = rng(23);
    for model in &models {
        for trial in 0..2 {
            let pose = random_stable_pose(model, &mut rng);
            let poses = [world_pose(model.id, pose)];
            let a = with_sections
                .plan(model.id, &poses, &scene(Vec::new()))
                .unwrap();
            let b = without.plan(model.id, &poses, &scene(Vec::new())).unwrap();
            let name = &model.name;
            let best = a
                .plans
                .first()
                .unwrap_or_else(|| panic!("{name} {trial}: no plan"));
            assert!(
                best.candidate.tier < 3,
                "{name} {trial}: tier {}",
                best.candidate.tier
            );
            assert_eq!(a.plans, b.plans, "{name} {trial}");
            assert_eq!(a.rejected, b.rejected, "{name} {trial}");
            assert_eq!(a.candidates(), b.candidates(), "{name} {trial}");
        }
    }
}
