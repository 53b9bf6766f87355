//! End-to-end runs of the grasp protocol on the shipped config, with fewer configurations.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use densegrasp_core::config::load_yaml;
use std::path::Path;

use densegrasp_core::testing::shared_asset;

use indicatif::ProgressBar;
use perception::runtime::RuntimeConfig;
use sim_harness::catalog::{Catalog, CatalogConfig, DirCatalog};
use sim_harness::physics::MOTION_RATE;
use sim_harness::protocol::{
    load_estimator, run_protocol, FailureReason, JudgeKind, PoseSourceKind, Poses, ProtocolConfig,
    ProtocolError, ProtocolReport, Showcase, Shown, Story, View,
};

fn config(locations: usize, orientations: usize, poses: PoseSourceKind) -> ProtocolConfig {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/protocol.yaml"
    ));
    let mut config = load_yaml::<ProtocolConfig>(path).unwrap();
    config.locations = locations;
    config.orientations = orientations;
    config.poses = poses;
    config.images = false;
    config
}

fn run(config: &ProtocolConfig, poses: Poses) -> ProtocolReport {
    run_on(config, &Catalog::builtin().unwrap(), poses)
}

fn run_on(config: &ProtocolConfig, catalog: &Catalog, poses: Poses) -> ProtocolReport {
    run_protocol(
        config,
        catalog,
        poses,
        None,
        &ProgressBar::hidden(),
        &mut (),
    )
    .unwrap()
}

#[test]
fn oracle_poses_clear_the_tables() {
    let config = config(1, 2, PoseSourceKind::Oracle);
    let report = run(&config, Poses::Oracle);
    assert_eq!(report.attempts, 10, "five objects per table");
    assert!(report.objects.values().all(|t| t.attempts == 2));
    // The true pose is the estimate: no ADD-S error, and on these two tables every plan made
    // on the truth holds in physics: what fails, fails in planning.
    assert!(report
        .records
        .iter()
        .all(|r| r.pose_error_adds_m.is_some_and(|e| e < 1e-9)));
    let planning = [FailureReason::NoPlan, FailureReason::IkFailed];
    for r in report.records.iter().filter(|r| !r.success) {
        assert!(planning.contains(&r.failure.unwrap()), "{r:?}");
    }
    // Measured: 58/60 on the full protocol (seed 7, physics judge; one tuna can without a plan,
    // one soup can that drags the mustard bottle leaning on it).
    assert!(report.successes >= 9, "{}", report.to_markdown());
    assert_replayable(&report, &config);
}

/// Every attempt with a plan records what another simulator needs to replay it, and the
/// record keeps the plan's geometry: the approach is `standoff` long, the lift goes
/// `lift_height` straight up, the fingers close, and the pads meet at the target.
fn assert_replayable(report: &ProtocolReport, config: &ProtocolConfig) {
    let candidates = &config.planner.candidates;
    let at = |p: &densegrasp_core::PoseRecord| nalgebra::Vector3::from(p.translation);
    let mut planned = 0;
    for r in &report.records {
        let Some(e) = &r.executed else {
            assert_eq!(r.failure, Some(FailureReason::NoPlan), "{r:?}");
            continue;
        };
        planned += 1;
        assert_eq!(e.objects[e.target].name, r.object);
        let (pre, grasp, lift) = (at(&e.palm.pre_grasp), at(&e.palm.grasp), at(&e.palm.lift));
        assert!(((pre - grasp).norm() - candidates.standoff).abs() < 1e-9);
        assert!((lift - grasp - candidates.lift_height * nalgebra::Vector3::z()).norm() < 1e-9);
        assert!(e.closed_width_m < e.opening_m);
        // The pads (palm frame) stand further apart open than closed, and at the grasp their
        // midpoint lies inside the target's bounding sphere.
        let centre = |pads: &[Vec<sim_harness::protocol::PadBox>; 2], f: usize| {
            nalgebra::Vector3::from(pads[f][0].pose.translation)
        };
        let gap = |pads| (centre(pads, 0) - centre(pads, 1)).norm();
        assert!(gap(&e.pads_open) > gap(&e.pads_closed));
        let palm = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::from(grasp),
            densegrasp_core::quaternion_from_wxyz(e.palm.grasp.rotation_wxyz).unwrap(),
        );
        let midpoint = palm
            * nalgebra::Point3::from(0.5 * (centre(&e.pads_closed, 0) + centre(&e.pads_closed, 1)));
        let target = at(&e.objects[e.target].pose);
        assert!((midpoint.coords - target).norm() < 0.15, "{r:?}");
        assert!(e
            .bodies
            .iter()
            .all(|b| b.joints.contains_key("arm_lift_joint")));
    }
    assert!(planned > 0);
    let json: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
    let first = json["records"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| !r["executed"].is_null())
        .unwrap();
    assert_eq!(
        first["executed"]["palm"]["grasp"]["rotation_wxyz"]
            .as_array()
            .unwrap()
            .len(),
        4
    );
}

/// Keeps every attempt's story.
#[derive(Default)]
struct Stories(Vec<(bool, Story)>);

impl Showcase for Stories {
    fn show(&mut self, attempt: &Shown) -> Result<Vec<View>, ProtocolError> {
        self.0.push((attempt.failed, attempt.story.clone()));
        Ok(Vec::new())
    }

    fn wants(&self, _: bool) -> bool {
        true
    }
}

/// With the physics judge a held attempt's story is the simulation's: robot keyframes at the
/// trial's sampling rate from pre-grasp on, the drawn hand swinging through the shake as far
/// as the shake's translations take the palm (2·a/ω²), the target staying in the drawn hand
/// from the close to the end and ending lifted.
#[test]
fn a_physics_attempt_is_told_as_the_simulation_moved() {
    let config = config(1, 1, PoseSourceKind::Oracle);
    assert_eq!(config.judge.kind, JudgeKind::Physics);
    let mut stories = Stories::default();
    run_protocol(
        &config,
        &Catalog::builtin().unwrap(),
        Poses::Oracle,
        None,
        &ProgressBar::hidden(),
        &mut stories,
    )
    .unwrap();
    let robot = robot_model::RobotModel::hsrb();
    let hand = robot
        .description()
        .link_index(robot_model::HAND_LINK)
        .unwrap();
    let palm = |story: &Story, t: f64| {
        let q = story.motion.joints_at(t);
        robot.link_poses(&robot.joint_values(&q).unwrap())[hand]
    };
    let omega = 2.0 * std::f64::consts::PI * config.judge.physics.shake_frequency;
    let swing = 2.0 * config.judge.shake_linear_accel / (omega * omega);
    let held: Vec<&Story> = stories.0.iter().filter(|s| !s.0).map(|s| &s.1).collect();
    assert!(held.len() >= 4, "{} of 5 held", held.len());
    for story in held {
        let (pre, closed, end) = (
            story.stills[0].time,
            story.stills[1].time,
            story.stills[2].time,
        );
        let keys: Vec<f64> = story.motion.robot.iter().map(|k| k.0).collect();
        let after_pre: Vec<f64> = keys.iter().copied().filter(|&t| t >= pre).collect();
        assert!(
            after_pre
                .windows(2)
                .all(|w| w[1] - w[0] <= 1.0 / MOTION_RATE + config.judge.physics.timestep + 1e-9),
            "keyframes at the trial's rate: {:?}",
            after_pre
                .windows(2)
                .map(|w| w[1] - w[0])
                .fold(0.0, f64::max)
        );
        // The shake's six oscillations, then a hold, end the motion.
        let shake = 6.0 / config.judge.physics.shake_frequency;
        let times: Vec<f64> = (0..=200)
            .map(|k| end - (shake + 0.2) * f64::from(k) / 200.0)
            .collect();
        let rest = palm(story, end);
        let widest = times
            .iter()
            .map(|&t| (palm(story, t).translation.vector - rest.translation.vector).norm())
            .fold(0.0, f64::max);
        assert!(
            (widest - swing).abs() < 0.2 * swing,
            "the drawn palm swings {widest} m; the shake {swing} m"
        );
        let target = story
            .motion
            .objects
            .iter()
            .position(|t| t.role == sim_harness::views::Role::Target)
            .unwrap();
        let in_palm = |t: f64| palm(story, t).inverse() * story.motion.objects_at(t)[target].pose;
        // It creeps in the grip as the simulation had it (a few centimetres at most through
        // the shake), never jumping between the simulation's samples.
        let gripped = in_palm(closed);
        let mut previous = gripped;
        for t in (0..=300).map(|k| closed + (end - closed) * f64::from(k) / 300.0) {
            let now = in_palm(t);
            let drift = (now.translation.vector - gripped.translation.vector).norm();
            let jump = (now.translation.vector - previous.translation.vector).norm();
            assert!(drift < 0.03, "the target {drift} m off its grip at {t} s");
            assert!(
                jump < 0.003,
                "the target jumps {jump} m in the hand at {t} s"
            );
            previous = now;
        }
        let start = story.motion.objects_at(0.0)[target].pose;
        let rise = story.motion.objects_at(end)[target].pose.translation.z - start.translation.z;
        assert!(rise > 0.05, "risen {rise} m");
    }
}

#[test]
fn both_judges_report_their_agreement_on_every_attempt() {
    let mut config = config(1, 1, PoseSourceKind::Oracle);
    config.judge.kind = JudgeKind::Both;
    let report = run(&config, Poses::Oracle);
    assert_eq!(report.judge, "both");
    let a = report.agreement.as_ref().expect("both judges ran");
    assert_eq!(
        a.both_success + a.physics_only + a.analytic_only + a.both_fail,
        report.attempts
    );
    assert_eq!(a.disagreements.len(), a.physics_only + a.analytic_only);
    // Physics decides: the record's verdict is its, the analytic one rides along.
    let physics_successes = a.both_success + a.physics_only;
    assert_eq!(report.successes, physics_successes);
    assert!(report.records.iter().all(|r| r.analytic.is_some()));
    let json: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
    assert_eq!(json["agreement"]["both_fail"], a.both_fail);
}

#[test]
fn real_scans_in_their_own_frames_are_grasped_with_oracle_poses() {
    // The YCB scans sit at arbitrary angles in their mesh frames: the narrow dimension comes
    // from their oriented box, not the frame's axes (from the frame's axes the mustard bottle
    // lying on its side has no plan in any configuration).
    let Some(dir) = shared_asset("ycb16k") else {
        return;
    };
    let mut config = config(1, 1, PoseSourceKind::Oracle);
    config.objects = CatalogConfig::Dir(DirCatalog::all_in(&dir));
    let catalog = Catalog::from_config(&config.objects, Path::new(".")).unwrap();
    let report = run_on(&config, &catalog, Poses::Oracle);
    assert_eq!(report.attempts, 5);
    let mustard = &report.objects["006_mustard_bottle"];
    assert_eq!(mustard.successes, 1, "{}", report.to_markdown());
    // Measured with the physics judge: 5 of these 5, 53/60 on the full protocol (seed 7).
    assert!(report.successes >= 4, "{}", report.to_markdown());
}

#[test]
fn same_seed_gives_the_same_report_apart_from_timings() {
    let config = config(1, 1, PoseSourceKind::Noisy);
    let strip = |report: &ProtocolReport| {
        let mut json: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
        json["wall_s"] = serde_json::Value::Null;
        for r in json["records"].as_array_mut().unwrap() {
            r["timings"] = serde_json::Value::Null;
        }
        json
    };
    let a = run(&config, Poses::Noisy(config.noise));
    let b = run(&config, Poses::Noisy(config.noise));
    assert_eq!(strip(&a), strip(&b));
    // The noise is real: every estimate is off, by about the configured size.
    let errors: Vec<f64> = a
        .records
        .iter()
        .filter_map(|r| r.pose_error_adds_m)
        .collect();
    assert_eq!(errors.len(), 5);
    assert!(errors.iter().all(|e| *e > 0.0 && *e < 0.05), "{errors:?}");
}

#[test]
fn densefusion_without_a_model_is_a_clear_error() {
    let missing = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/no-such-model");
    let err = load_estimator(&missing, RuntimeConfig::default())
        .err()
        .expect("no model there")
        .to_string();
    assert!(
        err.contains("no-such-model") && err.contains("--poses oracle"),
        "{err}"
    );
}

/// The built-in model end to end on four of the twelve table configurations, with the depth
/// fit of `configs/protocol.yaml`. The floors sit below the shipped model's measured level
/// (`models/default`, measured 2026-12-17: 20/20 here, 58/60 on the full protocol; without the
/// depth fit 21/60) so that a regression in perception, planning or judging shows.
#[test]
fn densefusion_poses_run_end_to_end_above_the_shipped_models_floor() {
    let config = config(2, 2, PoseSourceKind::Densefusion);
    let estimator = load_estimator(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join(&config.models),
        config.runtime(),
    )
    .unwrap();
    let report = run(&config, Poses::DenseFusion(Box::new(estimator)));
    assert_eq!(report.attempts, 20);
    let not_found = report.failures[FailureReason::ObjectNotFound.as_str()];
    eprintln!("{}", report.to_markdown());
    assert!(report.successes >= 16, "{}", report.to_markdown());
    assert!(
        not_found <= 3,
        "segmentation lost {not_found} of 20 objects"
    );
}

/// The shipped config plans on the network's masks; a `regions:` section turns the perception
/// commands' depth regions and proposals on, and a bad field in it is named.
#[test]
fn a_regions_section_turns_the_depth_regions_on_and_names_a_bad_field() {
    use densegrasp_core::config::{parse_yaml, Validate};
    use perception::runtime::RegionConfig;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/configs/protocol.yaml");
    let text = std::fs::read_to_string(path).unwrap();
    let shipped = parse_yaml::<ProtocolConfig>(&text).unwrap();
    assert_eq!(shipped.runtime().regions, None);
    assert_eq!(shipped.runtime().depth_fit, shipped.depth_fit);
    let with = |section: &str| {
        parse_yaml::<ProtocolConfig>(&format!("{text}\nregions: {section}\n")).unwrap()
    };
    let on = with("{}");
    assert_eq!(on.runtime().regions, Some(RegionConfig::default()));
    assert!(on.validate().is_ok());
    let bad = with("{min_support: 2.0}");
    assert_eq!(bad.validate().unwrap_err().field, "regions.min_support");
}
