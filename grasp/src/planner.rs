//! The grasp planner: for one target, the paper's closing-axis tiers, candidates, hand
//! checks, then force closure and whole-body reach for the best of them.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use densegrasp_core::config::Validate;
use densegrasp_core::{ObjectModel, Table};
use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::shape::{Cuboid, SharedShape};
use rayon::prelude::*;
use robot_model::{Gripper, RobotModel};

use crate::candidates::{tier_candidates, Candidate};
use crate::closing::closing_tiers;
use crate::config::PlannerConfig;
use crate::contacts::{find_contacts, ContactPair};
use crate::error::{GraspError, Result};
use crate::force_closure::{ClosureFailure, Friction};
use crate::hand::HandModel;
use crate::loads::{required_grip_force, shake_loads, HeldBody, Load};
use crate::model::PreparedModel;
use crate::obstacles::{HandPart, Include, ObstacleKind, SceneObstacles};
use crate::plan::{GraspPlan, PlanReport, RejectReason, Rejection, ScoreTerms, Stage};
use crate::reach::{HsrReach, ReachEnvironment, ReachRequest};
use crate::scene::Scene;
use crate::support::settle_on_table;
use crate::world_pose::WorldObjectPose;

pub struct GraspPlanner<'m> {
    config: PlannerConfig,
    models: BTreeMap<u32, PreparedModel>,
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
    prelim_score: f64,
}

/// Everything about one target that every candidate check reads.
struct TargetContext<'a> {
    model: &'a PreparedModel,
    pose: Isometry3<f64>,
    obstacles: SceneObstacles<'a>,
}

impl<'m> GraspPlanner<'m> {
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
        for model in models {
            let id = model.id;
            if prepared.insert(id, PreparedModel::new(model)?).is_some() {
                return Err(GraspError::invalid(
                    "models",
                    format!("object id {id} appears twice"),
                ));
            }
        }
        Ok(Self {
            config,
            models: prepared,
            hand,
            reach,
        })
    }

    pub fn config(&self) -> &PlannerConfig {
        &self.config
    }

    /// Ranked plans for `target_id`; the other poses are obstacles.
    pub fn plan(
        &self,
        target_id: u32,
        poses: &[WorldObjectPose],
        scene: &Scene,
    ) -> Result<PlanReport> {
        scene.validate()?;
        let table = scene.require_table()?;
        let mut settled = Vec::with_capacity(poses.len());
        for p in poses {
            p.validate()?;
            let pose = settle_on_table(
                self.model(p.obj_id)?,
                &p.pose,
                table,
                self.config.checks.settle_on_table_within,
            );
            settled.push(WorldObjectPose { pose, ..*p });
        }
        let poses = &settled;
        let model = self.model(target_id)?;
        let target = poses
            .iter()
            .find(|p| p.obj_id == target_id)
            .ok_or_else(|| {
                GraspError::invalid(
                    "poses",
                    format!("no pose for the target object {target_id}"),
                )
            })?;
        let cloud = self.obstacle_points(scene, table, model, &target.pose);
        let others = poses
            .iter()
            .filter(|p| p.obj_id != target_id)
            .map(|p| Ok((p.obj_id, self.model(p.obj_id)?, p.pose)))
            .collect::<Result<Vec<_>>>()?;
        let near_cloud = self.near_target(&cloud, model, &target.pose);
        let ctx = TargetContext {
            model,
            pose: target.pose,
            obstacles: SceneObstacles::new(
                table.cuboid(),
                (model.trimesh(), target.pose),
                others
                    .iter()
                    .map(|(id, m, pose)| (*id, m.hull.as_ref(), *pose))
                    .collect(),
                &near_cloud,
                self.config.checks.cloud_point_radius,
            ),
        };
        let reach_env = ReachEnvironment {
            table,
            others: others
                .iter()
                .map(|(id, m, pose)| (*id, m.hull.clone(), *pose))
                .collect(),
            target: (target_id, model.hull.clone(), target.pose),
            cloud: &cloud,
            point_radius: self.config.checks.cloud_point_radius,
        };

        let mut report = PlanReport {
            obj_id: target_id,
            ..PlanReport::default()
        };
        let (_, max_opening) = self.hand.opening_range();
        let clearance = self.config.candidates.opening_clearance;
        for (index, tier) in closing_tiers(model, &target.pose, self.config.candidates.roll_steps)
            .iter()
            .enumerate()
        {
            let first_id = report.candidates();
            let candidates = tier_candidates(
                model,
                &target.pose,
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
                report
                    .rejected
                    .extend(candidates.into_iter().map(|candidate| Rejection {
                        candidate,
                        reason: reason.clone(),
                    }));
                continue;
            }
            self.plan_tier(&ctx, candidates, scene, &reach_env, &mut report);
            if !report.plans.is_empty() {
                break;
            }
        }
        report
            .plans
            .sort_by(|a, b| b.score.total.total_cmp(&a.score.total));
        Ok(report)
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
        scene: &Scene,
        reach_env: &ReachEnvironment,
        report: &mut PlanReport,
    ) {
        let checks = &self.config.checks;
        let hand_start = Instant::now();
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
        let mut hand_time = hand_start.elapsed();
        let mut verify_time = Duration::ZERO;
        let mut checked: Vec<HandChecked> = Vec::new();
        let mut next = 0;
        let mut verified = 0;
        while report.plans.len() < checks.max_plans && verified < checks.max_verified {
            let bound_left = pending.get(next).map(|s| s.score_bound);
            // The best checked candidates that no unchecked one can outscore, one per
            // thread: verified together, taken in score order.
            let room = (checks.max_verified - verified).min(rayon::current_num_threads());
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
            if !ready.is_empty() {
                let verify_start = Instant::now();
                verified += ready.len();
                let results: Vec<_> = ready
                    .par_iter()
                    .map(|h| self.verify(ctx, h, scene, reach_env))
                    .collect();
                for (h, result) in ready.iter().zip(results) {
                    match result {
                        // Plans beyond the limit were verified only to keep the threads busy.
                        Ok(_) if report.plans.len() >= checks.max_plans => report.not_examined += 1,
                        Ok(plan) => report.plans.push(plan),
                        Err(reason) => report.rejected.push(Rejection {
                            candidate: h.candidate,
                            reason,
                        }),
                    }
                }
                verify_time += verify_start.elapsed();
                continue;
            }
            if next == pending.len() {
                break;
            }
            let hand_start = Instant::now();
            let end = (next + checks.scene_check_batch).min(pending.len());
            let results: Vec<_> = pending[next..end]
                .par_iter()
                .map(|s| self.check_scene(ctx, s))
                .collect();
            for (s, result) in pending[next..end].iter().zip(results) {
                match result {
                    Ok(h) => checked.push(h),
                    Err(reason) => report.rejected.push(Rejection {
                        candidate: s.candidate,
                        reason,
                    }),
                }
            }
            next = end;
            hand_time += hand_start.elapsed();
        }
        report.not_examined += checked.len();
        report.not_checked += pending.len() - next;
        report.timing.hand_checks += hand_time.as_secs_f64();
        report.timing.verification += verify_time.as_secs_f64();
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
        scene: &Scene,
        table: &Table,
        model: &PreparedModel,
        pose: &Isometry3<f64>,
    ) -> Vec<Point3<f64>> {
        let checks = &self.config.checks;
        let bbox = model.model.mesh.aabb();
        let margin = Vector3::repeat(checks.cloud_target_margin);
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
        let (min_opening, _) = self.hand.opening_range();
        let opening = c.extent + 2.0 * cand.opening_clearance;
        let palm = c.frame() * self.hand.palm_in_grasp_frame(c.extent);
        let open_hand = self.hand.place(opening, &palm);
        if ctx.obstacles.overlaps_table(&open_hand) {
            return Err(RejectReason::HandCollision {
                stage: Stage::Grasp,
                with: ObstacleKind::Table,
            });
        }
        let pair = find_contacts(
            ctx.model.trimesh(),
            &ctx.pose,
            c,
            opening,
            &checks.edge_probe_offsets,
            checks.edge_normal_tolerance,
        )
        .ok_or(RejectReason::NoContact)?;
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
            score_bound: self.score_terms(&pair, to_table, 1.0).total,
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
            prelim_score: self.score_terms(&s.pair, clearance, 1.0).total,
        })
    }

    /// Force closure against the weight, then whole-body reach of the three hand poses.
    fn verify(
        &self,
        ctx: &TargetContext,
        h: &HandChecked,
        scene: &Scene,
        env: &ReachEnvironment,
    ) -> std::result::Result<GraspPlan, RejectReason> {
        let checks = &self.config.checks;
        let held = HeldBody::of(ctx.model, &ctx.pose);
        let friction = Friction {
            mu: checks.friction_mu,
            torsional: checks.torsional_friction,
        };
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
            ClosureFailure::Solver(s) => RejectReason::ClosureSolver(s),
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
            score: self.score_terms(&h.pair, h.clearance, 1.0 - required / limit),
            bodies,
        })
    }

    fn score_terms(&self, pair: &ContactPair, clearance: f64, force_margin: f64) -> ScoreTerms {
        let w = &self.config.score;
        let antipodality = pair.antipodality.clamp(0.0, 1.0);
        let edge_margin = (pair.edge_margin / w.edge_margin_cap).min(1.0);
        let collision_margin = (clearance / w.collision_margin_cap).clamp(0.0, 1.0);
        let force_margin = force_margin.clamp(0.0, 1.0);
        ScoreTerms {
            antipodality,
            edge_margin,
            collision_margin,
            force_margin,
            total: w.antipodality * antipodality
                + w.edge_margin * edge_margin
                + w.collision_margin * collision_margin
                + w.force_margin * force_margin,
        }
    }
}
