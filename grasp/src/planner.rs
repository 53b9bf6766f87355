//! The grasp planner: for one target, the paper's closing-axis tiers (then the local-section
//! tiers of a long object), candidates, hand checks, then force closure and whole-body reach
//! for the best of them.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use densegrasp_core::config::Validate;
use densegrasp_core::{ObjectModel, Table};
use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::shape::{Cuboid, SharedShape};
use rayon::prelude::*;
use robot_model::{Gripper, RobotModel};

use crate::candidates::{section_candidates, tier_candidates, Candidate};
use crate::closing::closing_tiers;
use crate::config::PlannerConfig;
use crate::contacts::{find_contacts, ContactPair};
use crate::error::{GraspError, Result};
use crate::force_closure::ClosureFailure;
use crate::hand::HandModel;
use crate::loads::{required_grip_force, shake_loads, HeldBody, Load};
use crate::model::PreparedModel;
use crate::obstacles::{HandPart, Include, ObstacleKind, SceneObstacles};
use crate::overlap::share_deep_inside;
use crate::plan::{GraspPlan, PlanReport, RejectReason, Rejection, ScoreTerms, Stage};
use crate::reach::{HsrReach, ReachEnvironment, ReachRequest};
use crate::robust::{surface_sigma, target_samples, SampleCheck};
use crate::scene::PlanningScene;
use crate::sections::{local_sections, Section, SectionAxis};
use crate::support::{depth_in_table, settle_on_table, SupportPrior};
use crate::world_pose::WorldObjectPose;

/// An obstacle estimate with more of its vertices deep inside the target than this is a false
/// detection (a few millimetres of pose error between touching neighbours puts none there).
const MAX_SHARE_INSIDE_TARGET: f64 = 0.05;

/// Plans grasps of known objects for the HSR-B: the models prepared by id (with their local
/// sections), the hand sampled and whole-body reach set up once, borrowing the robot model
/// and gripper.
pub struct GraspPlanner<'m> {
    config: PlannerConfig,
    models: BTreeMap<u32, PreparedModel>,
    sections: BTreeMap<u32, Vec<Section>>,
    hand: HandModel<'m>,
    reach: HsrReach<'m>,
}

/// A candidate that passed the checks against the table and the target alone.
struct Screened {
    candidate: Candidate,
    palm_in_world: Isometry3<f64>,
    opening: f64,
    open_hand: Vec<HandPart>,
    pair: ContactPair,
    /// The score with the table's clearance standing in for the whole scene's: no
    /// candidate scores higher once checked.
    score_bound: f64,
}

/// A candidate that passed the hand-only checks.
struct HandChecked {
    candidate: Candidate,
    palm_in_world: Isometry3<f64>,
    opening: f64,
    pair: ContactPair,
    clearance: f64,
    /// The share of the target's pose samples the grasp holds on (1 until scored on them).
    robustness: f64,
    prelim_score: f64,
}

/// An object with its prepared model and world pose.
type PlacedModel<'a> = (u32, &'a PreparedModel, Isometry3<f64>);

/// Everything about one target that every candidate check reads.
struct TargetContext<'a> {
    model: &'a PreparedModel,
    /// The model's local sections (model frame), for the tiers after the whole-object ones.
    sections: &'a [Section],
    pose: Isometry3<f64>,
    obstacles: SceneObstacles<'a>,
    /// Possible true poses of the target (empty: its pose is taken as exact).
    samples: Vec<Isometry3<f64>>,
    /// σ of the target's surface under its uncertainty, metres (0 with robust scoring off).
    surface_sigma: f64,
}

impl<'m> GraspPlanner<'m> {
    /// Validates `config`, samples the gripper and prepares every model; an error for an
    /// invalid config, gripper or `reach.initial_joints`, a degenerate model, or an object id
    /// given twice.
    pub fn new(
        config: PlannerConfig,
        models: Vec<ObjectModel>,
        robot: &'m RobotModel,
        gripper: &'m Gripper,
    ) -> Result<Self> {
        config.validate()?;
        let hand = HandModel::new(gripper)?;
        let reach = HsrReach::new(robot, &config.reach)?;
        let mut prepared = BTreeMap::new();
        let mut sections = BTreeMap::new();
        for model in models {
            let id = model.id;
            let model = PreparedModel::new(model)?;
            sections.insert(id, local_sections(&model, &config.candidates));
            if prepared.insert(id, model).is_some() {
                return Err(GraspError::invalid(
                    "models",
                    format!("object id {id} appears twice"),
                ));
            }
        }
        Ok(Self {
            config,
            models: prepared,
            sections,
            hand,
            reach,
        })
    }

    /// The configuration the planner was built with (validated).
    pub fn config(&self) -> &PlannerConfig {
        &self.config
    }

    /// Ranked plans for `target_id`; the other poses are obstacles.
    pub fn plan(
        &self,
        target_id: u32,
        poses: &[WorldObjectPose],
        scene: &PlanningScene,
    ) -> Result<PlanReport> {
        scene.validate()?;
        let table = scene.require_table()?;
        let mut poses = self.settle_poses(poses, table)?;
        // An obstacle still sunk into the table after the support prior (deeper than it moves
        // an estimate) cannot be there: a false detection, a model fitted to a patch of
        // another surface with the rest of it hidden in the table. Nor can one deep inside
        // the target: a model fitted to the target's own surface. The observed points stand
        // for whatever is really there. The target stays: its candidates say what is wrong.
        let reach = self.config.checks.settle_on_table_within;
        let estimate = target_pose(&poses, target_id)?;
        let (target, uncertainty) = (estimate.pose, estimate.uncertainty);
        let model = self.model(target_id)?;
        let (mut inside_table, mut inside_target) = (Vec::new(), Vec::new());
        for p in poses.iter().filter(|p| p.obj_id != target_id) {
            let other = self.model(p.obj_id)?;
            if depth_in_table(other, &p.pose, table) > reach {
                inside_table.push(p.obj_id);
            } else if share_deep_inside(model, &target, other, &p.pose) > MAX_SHARE_INSIDE_TARGET {
                inside_target.push(p.obj_id);
            }
        }
        poses.retain(|p| !inside_table.contains(&p.obj_id) && !inside_target.contains(&p.obj_id));
        let sigma = surface_sigma(model, &uncertainty, &self.config.robust);
        let cloud = self.obstacle_points(scene, table, model, &target, sigma);
        let others = self.other_objects(&poses, target_id)?;
        let samples = target_samples(
            model,
            &target,
            &uncertainty,
            table,
            &self.config.robust,
            &SupportPrior::of(&self.config.checks),
        );
        let ctx = self.target_context(table, model, (target, sigma, samples), &others, &cloud);
        let reach_env = self.reach_environment(table, (target_id, model, target), &others, &cloud);
        let mut report = PlanReport {
            obj_id: target_id,
            inside_table,
            inside_target,
            ..PlanReport::default()
        };
        self.plan_tiers(&ctx, scene, &reach_env, &mut report);
        report
            .plans
            .sort_by(|a, b| b.score.total.total_cmp(&a.score.total));
        Ok(report)
    }

    /// Validates every pose and settles it onto the table top when it is close enough.
    fn settle_poses(
        &self,
        poses: &[WorldObjectPose],
        table: &Table,
    ) -> Result<Vec<WorldObjectPose>> {
        let mut settled = Vec::with_capacity(poses.len());
        for p in poses {
            p.validate()?;
            let pose = settle_on_table(
                self.model(p.obj_id)?,
                &p.pose,
                table,
                &SupportPrior::of(&self.config.checks),
            );
            settled.push(WorldObjectPose { pose, ..*p });
        }
        Ok(settled)
    }

    /// The objects other than the target, with their models and poses, in the poses' order.
    fn other_objects<'s>(
        &'s self,
        poses: &[WorldObjectPose],
        target_id: u32,
    ) -> Result<Vec<PlacedModel<'s>>> {
        poses
            .iter()
            .filter(|p| p.obj_id != target_id)
            .map(|p| Ok((p.obj_id, self.model(p.obj_id)?, p.pose)))
            .collect()
    }

    /// What the hand checks read: the target (its pose, the σ of its surface and its pose
    /// samples) and the obstacles near it (table, other objects' hulls, the observed points
    /// the hand can meet).
    fn target_context<'s>(
        &'s self,
        table: &Table,
        model: &'s PreparedModel,
        (pose, surface_sigma, samples): (Isometry3<f64>, f64, Vec<Isometry3<f64>>),
        others: &[PlacedModel<'s>],
        cloud: &[Point3<f64>],
    ) -> TargetContext<'s> {
        let near_cloud = self.near_target(cloud, model, &pose);
        TargetContext {
            model,
            sections: self
                .sections
                .get(&model.model.id)
                .map_or(&[], Vec::as_slice),
            pose,
            obstacles: SceneObstacles::new(
                table.cuboid(),
                (model.trimesh(), pose),
                others
                    .iter()
                    .map(|(id, m, pose)| (*id, m.hull.as_ref(), *pose))
                    .collect(),
                &near_cloud,
                self.config.checks.cloud_point_radius,
            ),
            samples,
            surface_sigma,
        }
    }

    /// What the whole-body checks read: the table, every object's hull and the obstacle cloud.
    fn reach_environment<'e>(
        &self,
        table: &'e Table,
        (target_id, model, pose): PlacedModel,
        others: &[PlacedModel],
        cloud: &'e [Point3<f64>],
    ) -> ReachEnvironment<'e> {
        ReachEnvironment {
            table,
            others: others
                .iter()
                .map(|(id, m, pose)| (*id, m.hull.clone(), *pose))
                .collect(),
            target: (target_id, model.hull.clone(), pose),
            cloud,
            point_radius: self.config.checks.cloud_point_radius,
        }
    }

    /// The closing-axis tiers in order: a tier too wide for the hand is rejected whole,
    /// the others planned until one yields a plan; then, if none did, the local-section
    /// tiers, whose candidates too wide for the hand are rejected one by one.
    fn plan_tiers(
        &self,
        ctx: &TargetContext,
        scene: &PlanningScene,
        reach_env: &ReachEnvironment,
        report: &mut PlanReport,
    ) {
        let (_, max_opening) = self.hand.opening_range();
        let clearance = self.config.candidates.opening_clearance;
        let tiers = closing_tiers(ctx.model, &ctx.pose, self.config.candidates.roll_steps);
        for (index, tier) in tiers.iter().enumerate() {
            let first_id = report.candidates();
            let candidates = tier_candidates(
                ctx.model,
                &ctx.pose,
                index,
                tier,
                &self.config.candidates,
                first_id,
            );
            if tier.extent + 2.0 * clearance > max_opening {
                let reason = RejectReason::TooWide {
                    extent: tier.extent,
                    max_opening,
                };
                reject_all(report, candidates, &reason);
                continue;
            }
            self.plan_tier(ctx, candidates, scene, reach_env, report);
            if !report.plans.is_empty() {
                return;
            }
        }
        for (k, axis) in SectionAxis::ALL.into_iter().enumerate() {
            let (fits, too_wide): (Vec<_>, Vec<_>) = section_candidates(
                &ctx.pose,
                tiers.len() + k,
                ctx.sections,
                axis,
                &self.config.candidates,
                report.candidates(),
            )
            .into_iter()
            .partition(|c| c.extent + 2.0 * clearance <= max_opening);
            for candidate in too_wide {
                let reason = RejectReason::TooWide {
                    extent: candidate.extent,
                    max_opening,
                };
                report.rejected.push(Rejection { candidate, reason });
            }
            self.plan_tier(ctx, fits, scene, reach_env, report);
            if !report.plans.is_empty() {
                return;
            }
        }
    }

    /// One tier's candidates: the cheap target-and-table screen for all, then the scene
    /// checks and verification lazily, best first. A candidate's screened score bounds its
    /// final one (the table's clearance bounds the scene's), so the scene checks run only
    /// until the best checked candidate beats every bound left: plans come out in the order
    /// checking everything would give, without checking everything.
    fn plan_tier(
        &self,
        ctx: &TargetContext,
        candidates: Vec<Candidate>,
        scene: &PlanningScene,
        reach_env: &ReachEnvironment,
        report: &mut PlanReport,
    ) {
        let checks = &self.config.checks;
        let hand_start = Instant::now();
        let pending = self.screen_all(ctx, candidates, report);
        let mut hand_time = hand_start.elapsed();
        let mut verify_time = Duration::ZERO;
        let mut checked: Vec<HandChecked> = Vec::new();
        let mut next = 0;
        let mut verified = 0;
        let threads = rayon::current_num_threads();
        // With pose samples a pool of the best is scored on them first, then verified in
        // the order of that score; without, one per thread, verified together.
        let pool = if ctx.samples.is_empty() {
            threads
        } else {
            self.config.robust.pool
        };
        while report.plans.len() < checks.max_plans && verified < checks.max_verified {
            let bound_left = pending.get(next).map(|s| s.score_bound);
            let room = (checks.max_verified - verified).min(pool);
            let mut ready = take_ready(&mut checked, bound_left, room);
            if !ready.is_empty() {
                let verify_start = Instant::now();
                self.score_on_samples(ctx, &mut ready);
                for batch in ready.chunks(threads) {
                    if report.plans.len() >= checks.max_plans {
                        report.not_examined += batch.len();
                        continue;
                    }
                    verified += batch.len();
                    self.verify_batch(ctx, batch, scene, reach_env, report);
                }
                verify_time += verify_start.elapsed();
                continue;
            }
            if next == pending.len() {
                break;
            }
            let hand_start = Instant::now();
            let end = (next + checks.scene_check_batch).min(pending.len());
            self.check_scene_batch(ctx, &pending[next..end], &mut checked, report);
            next = end;
            hand_time += hand_start.elapsed();
        }
        report.not_examined += checked.len();
        report.not_checked += pending.len() - next;
        report.timing.hand_checks += hand_time.as_secs_f64();
        report.timing.verification += verify_time.as_secs_f64();
    }

    /// Screens every candidate in parallel, records the rejected, and returns the rest by
    /// score bound, highest first.
    fn screen_all(
        &self,
        ctx: &TargetContext,
        candidates: Vec<Candidate>,
        report: &mut PlanReport,
    ) -> Vec<Screened> {
        let screened: Vec<_> = candidates.par_iter().map(|c| self.screen(ctx, c)).collect();
        let mut pending = Vec::new();
        for (candidate, result) in candidates.into_iter().zip(screened) {
            match result {
                Ok(s) => pending.push(s),
                Err(reason) => report.rejected.push(Rejection { candidate, reason }),
            }
        }
        // Stable: equal bounds keep the candidates' order.
        pending.sort_by(|a, b| b.score_bound.total_cmp(&a.score_bound));
        pending
    }

    /// Scores `ready` on the target's pose samples in parallel and orders it by the new
    /// score, best first (ties: the earlier candidate); unchanged without samples.
    fn score_on_samples(&self, ctx: &TargetContext, ready: &mut [HandChecked]) {
        if ctx.samples.is_empty() {
            return;
        }
        let check = SampleCheck {
            hand: &self.hand,
            model: ctx.model,
            obstacles: &ctx.obstacles,
            checks: &self.config.checks,
            standoff: self.config.candidates.standoff,
        };
        let rates: Vec<f64> = ready
            .par_iter()
            .map(|h| check.success_rate(&ctx.samples, &h.candidate, &h.palm_in_world, h.opening))
            .collect();
        for (h, rate) in ready.iter_mut().zip(rates) {
            h.robustness = rate;
            h.prelim_score = self.score_terms(&h.pair, h.clearance, 1.0, rate).total;
        }
        ready.sort_by(|a, b| {
            b.prelim_score
                .total_cmp(&a.prelim_score)
                .then(a.candidate.id.cmp(&b.candidate.id))
        });
    }

    /// Verifies `ready` in parallel and records, in order, each plan or rejection; plans
    /// past `max_plans` count as not examined.
    fn verify_batch(
        &self,
        ctx: &TargetContext,
        ready: &[HandChecked],
        scene: &PlanningScene,
        reach_env: &ReachEnvironment,
        report: &mut PlanReport,
    ) {
        let max_plans = self.config.checks.max_plans;
        let results: Vec<_> = ready
            .par_iter()
            .map(|h| self.verify(ctx, h, scene, reach_env))
            .collect();
        for (h, result) in ready.iter().zip(results) {
            match result {
                // Plans beyond the limit were verified only to keep the threads busy.
                Ok(_) if report.plans.len() >= max_plans => report.not_examined += 1,
                Ok(plan) => report.plans.push(plan),
                Err(reason) => report.rejected.push(Rejection {
                    candidate: h.candidate,
                    reason,
                }),
            }
        }
    }

    /// Runs the scene checks on `batch` in parallel; the passed join `checked`, the
    /// rejected the report, in the batch's order.
    fn check_scene_batch(
        &self,
        ctx: &TargetContext,
        batch: &[Screened],
        checked: &mut Vec<HandChecked>,
        report: &mut PlanReport,
    ) {
        let results: Vec<_> = batch.par_iter().map(|s| self.check_scene(ctx, s)).collect();
        for (s, result) in batch.iter().zip(results) {
            match result {
                Ok(h) => checked.push(h),
                Err(reason) => report.rejected.push(Rejection {
                    candidate: s.candidate,
                    reason,
                }),
            }
        }
    }

    fn model(&self, obj_id: u32) -> Result<&PreparedModel> {
        self.models
            .get(&obj_id)
            .ok_or_else(|| GraspError::UnknownObject {
                obj_id,
                known: self.models.keys().copied().collect(),
            })
    }

    /// Observed points that are obstacles: not on the table top, not on the target.
    fn obstacle_points(
        &self,
        scene: &PlanningScene,
        table: &Table,
        model: &PreparedModel,
        pose: &Isometry3<f64>,
        surface_sigma: f64,
    ) -> Vec<Point3<f64>> {
        let checks = &self.config.checks;
        let bbox = model.model.mesh.aabb();
        // An uncertain estimate leaves some of the target's own points outside its box.
        let margin = Vector3::repeat(
            checks.cloud_target_margin + self.config.robust.cloud_margin_sigmas * surface_sigma,
        );
        let (lo, hi) = (bbox.min - margin, bbox.max + margin);
        scene
            .cloud
            .iter()
            .filter(|p| table.height_above(p) >= checks.cloud_table_margin)
            .filter(|p| {
                let q = pose.inverse_transform_point(p);
                !(0..3).all(|k| lo[k] <= q[k] && q[k] <= hi[k])
            })
            .copied()
            .collect()
    }

    /// The points the hand can meet anywhere between pre-grasp and lift.
    fn near_target(
        &self,
        cloud: &[Point3<f64>],
        model: &PreparedModel,
        pose: &Isometry3<f64>,
    ) -> Vec<Point3<f64>> {
        let c = &self.config.candidates;
        let hand_radius = self.hand.radius();
        let reach = 0.5 * model.model.mesh.aabb().size().norm()
            + c.standoff
            + c.lift_height
            + hand_radius
            + c.depth_offsets.iter().fold(0.0_f64, |m, d| m.max(d.abs()))
            + self.config.checks.cloud_point_radius;
        let centre = pose * model.box_centre();
        cloud
            .iter()
            .filter(|p| (*p - centre).norm() <= reach)
            .copied()
            .collect()
    }

    /// The checks that need only the table and the target: the open hand against the
    /// table at the grasp, the contacts, the closed width; then the score bound.
    fn screen(
        &self,
        ctx: &TargetContext,
        c: &Candidate,
    ) -> std::result::Result<Screened, RejectReason> {
        let cand = &self.config.candidates;
        let checks = &self.config.checks;
        let (min_opening, max_opening) = self.hand.opening_range();
        // Wider for an uncertain pose, as far as the hand opens.
        let clearance =
            cand.opening_clearance + self.config.robust.opening_sigmas * ctx.surface_sigma;
        let opening = (c.extent + 2.0 * clearance)
            .min(max_opening)
            .max(c.extent + 2.0 * cand.opening_clearance);
        let place = |c: &Candidate| {
            let palm = c.frame() * self.hand.palm_in_grasp_frame(c.extent);
            (palm, self.hand.place_approaching(opening, c.extent, &palm))
        };
        // The hand open and closed to the object's width: both must keep off the table.
        let open_and_closed = |c: &Candidate| {
            let (palm, mut parts) = place(c);
            parts.extend(self.hand.place(c.extent, &palm));
            parts
        };
        let (mut c, (mut palm, mut open_hand)) = (*c, place(c));
        // The reach's sweep keeps the hand this far from the table; a grasp that comes closer
        // backs off along the approach as far as the depth offsets reach, and goes in until it
        // stops that far short: the deepest grasp the table allows.
        let reach = &self.config.reach;
        let gap = reach.arm_clearance + 0.5 * reach.sweep_step + TABLE_GAP_SLACK;
        if ctx.obstacles.table_clearance(&open_and_closed(&c), gap) < gap {
            let back = cand.depth_offsets.iter().fold(0.0_f64, |m, d| m.max(*d));
            let approach = c.approach.into_inner();
            let backed = Candidate {
                centre: c.centre - approach * back,
                ..c
            };
            let backed_hand = open_and_closed(&backed);
            // Cast the gap beyond the candidate: it came within the gap, not necessarily into
            // the table.
            let travel = back + gap;
            let advance = ctx
                .obstacles
                .table_hit(&backed_hand, &(approach * travel))
                .map(|t| (t * travel - gap).min(back))
                .filter(|a| *a > 0.0)
                .ok_or(RejectReason::HandCollision {
                    stage: Stage::Grasp,
                    with: ObstacleKind::Table,
                })?;
            c = Candidate {
                centre: backed.centre + approach * advance,
                ..c
            };
            (palm, open_hand) = place(&c);
        }
        let c = &c;
        let pair = find_contacts(
            ctx.model.trimesh(),
            &ctx.pose,
            c,
            &self.hand.place_pads(opening, c.extent, &palm),
            opening,
            &checks.edge_probe_offsets,
            checks.edge_normal_tolerance,
        )
        .ok_or(RejectReason::NoContact)?;
        if pair.pad_margin < checks.min_pad_margin {
            return Err(RejectReason::PadRim {
                pad_margin: pair.pad_margin,
                min: checks.min_pad_margin,
            });
        }
        let lean_deg = pair.antipodality.clamp(-1.0, 1.0).acos().to_degrees();
        let limit_deg = checks.friction_mu.atan().to_degrees() - checks.friction_cone_margin_deg;
        if lean_deg > limit_deg {
            return Err(RejectReason::OutsideFrictionCone {
                lean_deg,
                limit_deg,
            });
        }
        if pair.width < min_opening {
            return Err(RejectReason::BelowMinOpening {
                width: pair.width,
                min_opening,
            });
        }
        let to_table = ctx
            .obstacles
            .table_clearance(&open_hand, self.config.score.collision_margin_cap);
        Ok(Screened {
            candidate: *c,
            palm_in_world: palm,
            opening,
            open_hand,
            pair,
            score_bound: self.score_terms(&pair, to_table, 1.0, 1.0).total,
        })
    }

    /// The rest of the scene: the open hand at the grasp, along the approach from the
    /// pre-grasp, the closed hand with the object along the lift; then the clearance.
    fn check_scene(
        &self,
        ctx: &TargetContext,
        s: &Screened,
    ) -> std::result::Result<HandChecked, RejectReason> {
        let cand = &self.config.candidates;
        let (c, palm, opening) = (&s.candidate, s.palm_in_world, s.opening);
        if let Some(with) = ctx.obstacles.overlap(&s.open_hand, Include::ALL_BUT_TABLE) {
            return Err(RejectReason::HandCollision {
                stage: Stage::Grasp,
                with,
            });
        }
        let approach = c.approach.into_inner() * cand.standoff;
        let pre_grasp =
            Isometry3::from_parts((palm.translation.vector - approach).into(), palm.rotation);
        let at_pre_grasp = self.hand.place(opening, &pre_grasp);
        if let Some((with, toi)) =
            ctx.obstacles
                .first_hit(&at_pre_grasp, &approach, Include::EVERYTHING)
        {
            let stage = if toi <= 0.0 {
                Stage::PreGrasp
            } else {
                Stage::Approach
            };
            return Err(RejectReason::HandCollision { stage, with });
        }
        let mut carrying = self.hand.place(s.pair.width, &palm);
        let bbox = ctx.model.model.mesh.aabb();
        carrying.push((
            SharedShape::new(Cuboid::new(0.5 * bbox.size())),
            ctx.pose * Isometry3::translation(bbox.center().x, bbox.center().y, bbox.center().z),
        ));
        let lift = Vector3::z() * cand.lift_height;
        if let Some((with, _)) = ctx.obstacles.first_hit(&carrying, &lift, Include::OTHERS) {
            return Err(RejectReason::HandCollision {
                stage: Stage::Lift,
                with,
            });
        }
        let clearance = ctx
            .obstacles
            .clearance(&s.open_hand, self.config.score.collision_margin_cap);
        Ok(HandChecked {
            candidate: *c,
            palm_in_world: palm,
            opening,
            pair: s.pair,
            clearance,
            robustness: 1.0,
            prelim_score: self.score_terms(&s.pair, clearance, 1.0, 1.0).total,
        })
    }

    /// Force closure against the weight, then whole-body reach of the three hand poses.
    fn verify(
        &self,
        ctx: &TargetContext,
        h: &HandChecked,
        scene: &PlanningScene,
        env: &ReachEnvironment,
    ) -> std::result::Result<GraspPlan, RejectReason> {
        let checks = &self.config.checks;
        let held = HeldBody::of(ctx.model, &ctx.pose);
        let friction = checks.friction();
        let mut loads = vec![Load::Still];
        loads.extend(shake_loads(
            checks.transport_linear_accel,
            checks.transport_angular_accel,
        ));
        let force = required_grip_force(
            &h.pair.contacts,
            &held,
            &h.candidate.centre,
            &loads,
            friction,
        )
        .map_err(|(_, e)| match e {
            ClosureFailure::Infeasible => RejectReason::NoForceClosure,
            ClosureFailure::Solver(s) => RejectReason::ClosureSolver(s.to_string()),
        })?;
        let required = force * checks.grip_safety_factor;
        let limit = self.hand.max_grip_force();
        if required > limit {
            return Err(RejectReason::ForceLimit { required, limit });
        }
        let c = &self.config.candidates;
        let palm = h.palm_in_world;
        let shifted = |v: Vector3<f64>| {
            Isometry3::from_parts((palm.translation.vector + v).into(), palm.rotation)
        };
        let palms = [
            shifted(-h.candidate.approach.into_inner() * c.standoff),
            palm,
            shifted(Vector3::z() * c.lift_height),
        ];
        let request = ReachRequest {
            palms,
            opening: h.opening,
            closed_width: h.pair.width,
        };
        let bodies = self
            .reach
            .reach(&request, &scene.robot_base, &self.hand, env)?;
        let to_base = scene.robot_base.inverse();
        Ok(GraspPlan {
            obj_id: ctx.model.model.id,
            candidate: h.candidate,
            pre_grasp: to_base * palms[0],
            grasp: to_base * palms[1],
            lift: to_base * palms[2],
            opening: h.opening,
            closed_width: h.pair.width,
            contacts: h.pair.contacts,
            required_force: force,
            score: self.score_terms(&h.pair, h.clearance, 1.0 - required / limit, h.robustness),
            bodies,
        })
    }

    fn score_terms(
        &self,
        pair: &ContactPair,
        clearance: f64,
        force_margin: f64,
        robustness: f64,
    ) -> ScoreTerms {
        let w = &self.config.score;
        let robust_weight = self.config.robust.weight;
        let antipodality = pair.antipodality.clamp(0.0, 1.0);
        let edge_margin = (pair.edge_margin / w.edge_margin_cap).min(1.0);
        let pad_margin = (pair.pad_margin / w.pad_margin_cap).min(1.0);
        let collision_margin = (clearance / w.collision_margin_cap).clamp(0.0, 1.0);
        let force_margin = force_margin.clamp(0.0, 1.0);
        ScoreTerms {
            antipodality,
            edge_margin,
            collision_margin,
            force_margin,
            pad_margin,
            robustness,
            total: w.antipodality * antipodality
                + w.edge_margin * edge_margin
                + w.pad_margin * pad_margin
                + w.collision_margin * collision_margin
                + w.force_margin * force_margin
                + robust_weight * robustness,
        }
    }
}

/// The settled pose of the target object, with its uncertainty.
fn target_pose(poses: &[WorldObjectPose], target_id: u32) -> Result<WorldObjectPose> {
    poses
        .iter()
        .find(|p| p.obj_id == target_id)
        .copied()
        .ok_or_else(|| {
            GraspError::invalid(
                "poses",
                format!("no pose for the target object {target_id}"),
            )
        })
}

/// Rejects every candidate of `candidates` for the same `reason`.
fn reject_all(report: &mut PlanReport, candidates: Vec<Candidate>, reason: &RejectReason) {
    report
        .rejected
        .extend(candidates.into_iter().map(|candidate| Rejection {
            candidate,
            reason: reason.clone(),
        }));
}

/// How much further than the reach sweep's margin a grasp moved back off the table stops
/// short of it, metres (the IK's residual and the pads' arc fit in it).
const TABLE_GAP_SLACK: f64 = 0.001;

/// Takes out of `checked`, best first, up to `room` candidates that no unchecked one can
/// outscore (`bound_left`: the best bound among the unchecked, if any).
fn take_ready(
    checked: &mut Vec<HandChecked>,
    bound_left: Option<f64>,
    room: usize,
) -> Vec<HandChecked> {
    let mut ready = Vec::new();
    while ready.len() < room {
        let best = (0..checked.len()).max_by(|&i, &j| {
            let (a, b) = (&checked[i], &checked[j]);
            // Ties go to the earlier candidate, as a stable sort would order them.
            a.prelim_score
                .total_cmp(&b.prelim_score)
                .then(b.candidate.id.cmp(&a.candidate.id))
        });
        match best {
            Some(i) if bound_left.is_none_or(|b| checked[i].prelim_score >= b) => {
                ready.push(checked.remove(i));
            }
            _ => break,
        }
    }
    ready
}
