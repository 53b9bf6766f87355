//! The protocol's report: per-object tallies with Wilson intervals, the failure histogram,
//! every attempt, as JSON and Markdown.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::Serialize;

use super::replay::ExecutedPlan;

/// Why an attempt failed; exactly one per failed attempt.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureReason {
    /// The pose source did not report the target (or the planned object is not on the
    /// table).
    ObjectNotFound,
    /// The attempt failed and the estimate was further off than `pose_error_limit` (ADD-S):
    /// the pose's fault, whatever stage it failed at.
    PoseTooFarOff,
    /// The planner found no grasp that passes its checks (or could not plan at all).
    NoPlan,
    /// The candidates' most frequent rejection was that whole-body IK could not reach them.
    IkFailed,
    /// The open hand on its way from pre-grasp to grasp, or the arm on its path there, met
    /// something (physics: the table, or the target, pushed out of place).
    CollisionOnApproach,
    /// Physics: the hand or the target moved another object out of place.
    KnockedNeighbour,
    /// Physics: the fingers did not both close on the target, and it was pushed away.
    PushedOnClose,
    /// Physics: the fingers did not both close on the target, and it tipped over.
    Tipped,
    /// A finger touched no surface of the true target, or the fingers closed below the hand's
    /// minimum width.
    MissedContact,
    /// The lift leaves the object behind: holding its weight needs more grip force than the
    /// hand has or is impossible within the friction cones (physics: it is no longer held
    /// between both fingers off the table after the lift).
    SlippedOnLift,
    /// The grip holds still but not through the shake.
    DroppedInShake,
    /// The lifted object or the hand met another object, or the arm met something, on the way
    /// up.
    CollisionOnLift,
}

impl FailureReason {
    /// Every reason, in the order of the attempt's stages (detection first, lift last).
    pub const ALL: [FailureReason; 12] = [
        Self::ObjectNotFound,
        Self::PoseTooFarOff,
        Self::NoPlan,
        Self::IkFailed,
        Self::CollisionOnApproach,
        Self::KnockedNeighbour,
        Self::PushedOnClose,
        Self::Tipped,
        Self::MissedContact,
        Self::SlippedOnLift,
        Self::DroppedInShake,
        Self::CollisionOnLift,
    ];

    /// The reason's `snake_case` name, as in the JSON report and the failure histogram.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::ObjectNotFound => "object_not_found",
            Self::PoseTooFarOff => "pose_too_far_off",
            Self::NoPlan => "no_plan",
            Self::IkFailed => "ik_failed",
            Self::CollisionOnApproach => "collision_on_approach",
            Self::KnockedNeighbour => "knocked_neighbour",
            Self::PushedOnClose => "pushed_on_close",
            Self::Tipped => "tipped",
            Self::MissedContact => "missed_contact",
            Self::SlippedOnLift => "slipped_on_lift",
            Self::DroppedInShake => "dropped_in_shake",
            Self::CollisionOnLift => "collision_on_lift",
        }
    }
}

/// Seconds spent in each stage of one attempt.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct AttemptTimings {
    pub render_s: f64,
    pub perception_s: f64,
    pub planning_s: f64,
    pub judge_s: f64,
}

/// One grasp attempt.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AttemptRecord {
    /// Index of the table configuration (0-based).
    pub configuration: usize,
    /// Order of this attempt within its configuration.
    pub step: usize,
    /// Name of the target object (the catalog's).
    pub object: String,
    /// Whether the judge passed every stage.
    pub success: bool,
    /// Why the attempt failed; `None` on success.
    pub failure: Option<FailureReason>,
    /// ADD-S of the estimated pose against the true one (metres), when the object was found.
    pub pose_error_adds_m: Option<f64>,
    /// Seconds spent per stage of the attempt.
    pub timings: AttemptTimings,
    /// Picture of the attempt, relative to the report's folder.
    pub image: Option<String>,
    /// Third-person pictures of the attempt (relative to the report's folder) with their
    /// captions, when the run shows them.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub views: Vec<View>,
    /// What the judge saw: why it failed, or how it succeeded.
    pub detail: String,
    /// What the robot executed, in the world it executed it in (none without a plan).
    pub executed: Option<ExecutedPlan>,
    /// With the judge kind `both`: the analytic judge's verdict on the same attempt (the
    /// fields above are the physics judge's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub analytic: Option<Opinion>,
    /// What the second look saw and did, when it ran (there was a first plan).
    pub second_look: Option<SecondLookRecord>,
}

/// A picture of an attempt and what it shows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct View {
    /// The image, relative to the report's folder.
    pub image: String,
    /// What it shows, for a person.
    pub caption: String,
}

/// What the second look of one attempt saw and did.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SecondLookRecord {
    /// How far the target's second estimate lay from the first, metres (`None`: the target
    /// was not found again, and the first plan stands).
    pub moved_m: Option<f64>,
    /// How far it turned, degrees.
    pub turned_deg: Option<f64>,
    /// Whether the grasp was re-planned against the fused estimates.
    pub replanned: bool,
}

/// One judge's verdict on an attempt.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Opinion {
    /// Whether it passed every stage.
    pub success: bool,
    /// Why it failed; `None` on success.
    pub failure: Option<FailureReason>,
    /// What it saw.
    pub detail: String,
}

/// How the physics and the analytic judge agreed over a run (judge kind `both`).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Agreement {
    /// Attempts both judged a success.
    pub both_success: usize,
    /// Attempts only physics judged a success.
    pub physics_only: usize,
    /// Attempts only the analytic judge judged a success.
    pub analytic_only: usize,
    /// Attempts both failed (for the same reason or not).
    pub both_fail: usize,
    /// The attempts whose success the two judges disagree on.
    pub disagreements: Vec<Disagreement>,
}

/// An attempt the two judges disagree on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Disagreement {
    /// Index of the table configuration.
    pub configuration: usize,
    /// Order of the attempt within it.
    pub step: usize,
    /// The target.
    pub object: String,
    /// The physics judge's reason (`None`: success) and detail.
    pub physics: (Option<FailureReason>, String),
    /// The analytic judge's reason (`None`: success) and detail.
    pub analytic: (Option<FailureReason>, String),
}

impl Agreement {
    /// The agreement over `records` that carry an analytic opinion; `None` when none does.
    pub fn of(records: &[AttemptRecord]) -> Option<Self> {
        let mut agreement = Self::default();
        let mut any = false;
        for r in records {
            let Some(a) = &r.analytic else { continue };
            any = true;
            match (r.success, a.success) {
                (true, true) => agreement.both_success += 1,
                (false, false) => agreement.both_fail += 1,
                (physics, _) => {
                    if physics {
                        agreement.physics_only += 1;
                    } else {
                        agreement.analytic_only += 1;
                    }
                    agreement.disagreements.push(Disagreement {
                        configuration: r.configuration,
                        step: r.step,
                        object: r.object.clone(),
                        physics: (r.failure, r.detail.clone()),
                        analytic: (a.failure, a.detail.clone()),
                    });
                }
            }
        }
        any.then_some(agreement)
    }
}

/// Successes of one object with the Wilson 95 % interval of its success rate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Tally {
    pub attempts: usize,
    pub successes: usize,
    pub wilson_low: f64,
    pub wilson_high: f64,
}

impl Tally {
    pub fn new(attempts: usize, successes: usize) -> Self {
        let (wilson_low, wilson_high) = wilson_interval(successes, attempts);
        Self {
            attempts,
            successes,
            wilson_low,
            wilson_high,
        }
    }

    pub fn rate(&self) -> f64 {
        self.successes as f64 / self.attempts.max(1) as f64
    }
}

/// Wilson score interval at 95 % for `k` successes in `n` trials; (0, 1) when n = 0.
pub fn wilson_interval(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    const Z: f64 = 1.959_963_984_540_054;
    let n = n as f64;
    let p = k as f64 / n;
    let z2 = Z * Z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = Z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// The paper's real-robot result, for the comparison line.
pub const PAPER_SUCCESSES: usize = 44;
pub const PAPER_ATTEMPTS: usize = 60;
pub const PAPER_BANANA_SUCCESSES: usize = 7;

/// The result of a protocol run: totals, per-object tallies, the failure histogram and
/// every attempt (serialised as the JSON report).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ProtocolReport {
    /// The pose source's config word (`densefusion`, `oracle`, `noisy`).
    pub pose_source: String,
    /// The judge kind (`physics`, `analytic`, `both`: physics decides).
    pub judge: String,
    /// The config's seed, from which every random choice of the run derives.
    pub seed: u64,
    /// Attempts made (one per object per table configuration).
    pub attempts: usize,
    /// Attempts judged a success.
    pub successes: usize,
    /// All attempts pooled, with the Wilson interval.
    pub total: Tally,
    /// Object name → its tally.
    pub objects: BTreeMap<String, Tally>,
    /// Failure reason name → count; every reason is listed, 0 when it never occurred.
    pub failures: BTreeMap<String, usize>,
    /// With the judge kind `both`: how the two judges agreed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub agreement: Option<Agreement>,
    /// Wall-clock seconds of the whole run.
    pub wall_s: f64,
    /// Every attempt, in the order made.
    pub records: Vec<AttemptRecord>,
}

impl ProtocolReport {
    /// Tallies `records` per object and per failure reason, and the judges' agreement when
    /// the records carry both; `pose_source`, `judge` and `seed` are recorded as given,
    /// `wall_s` in seconds.
    pub fn from_records(
        pose_source: &str,
        judge: &str,
        seed: u64,
        records: Vec<AttemptRecord>,
        wall_s: f64,
    ) -> Self {
        let mut per_object: BTreeMap<String, (usize, usize)> = BTreeMap::new();
        let mut failures: BTreeMap<String, usize> = FailureReason::ALL
            .iter()
            .map(|r| (r.as_str().to_string(), 0))
            .collect();
        for r in &records {
            let e = per_object.entry(r.object.clone()).or_default();
            e.0 += 1;
            e.1 += usize::from(r.success);
            if let Some(f) = r.failure {
                *failures.entry(f.as_str().to_string()).or_default() += 1;
            }
        }
        let attempts = records.len();
        let successes = records.iter().filter(|r| r.success).count();
        Self {
            pose_source: pose_source.to_string(),
            judge: judge.to_string(),
            agreement: Agreement::of(&records),
            seed,
            attempts,
            successes,
            total: Tally::new(attempts, successes),
            objects: per_object
                .into_iter()
                .map(|(name, (n, k))| (name, Tally::new(n, k)))
                .collect(),
            failures,
            wall_s,
            records,
        }
    }

    /// The report as pretty-printed JSON (the fields of this struct).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("report serialises: plain data")
    }

    /// The report as a Markdown table, with the comparison line against the paper.
    pub fn to_markdown(&self) -> String {
        let mut md = String::new();
        let pct = |t: &Tally| 100.0 * t.rate();
        let _ = writeln!(
            md,
            "# 60-grasp protocol — poses: {}, judge: {}, seed {}\n",
            self.pose_source, self.judge, self.seed
        );
        let _ = writeln!(md, "| object | successes | rate | Wilson 95 % |");
        let _ = writeln!(md, "|---|---|---|---|");
        for (name, t) in &self.objects {
            let _ = writeln!(
                md,
                "| {name} | {}/{} | {:.0} % | [{:.0}, {:.0}] % |",
                t.successes,
                t.attempts,
                pct(t),
                100.0 * t.wilson_low,
                100.0 * t.wilson_high
            );
        }
        let t = &self.total;
        let _ = writeln!(
            md,
            "| **total** | **{}/{}** | **{:.0} %** | [{:.0}, {:.0}] % |\n",
            t.successes,
            t.attempts,
            pct(t),
            100.0 * t.wilson_low,
            100.0 * t.wilson_high
        );
        let banana = self
            .objects
            .iter()
            .find(|(n, _)| n.contains("banana"))
            .map(|(_, t)| format!("{}/{}", t.successes, t.attempts))
            .unwrap_or_else(|| "n/a".into());
        let _ = writeln!(
            md,
            "Paper (real HSR, DenseFusion): {PAPER_SUCCESSES}/{PAPER_ATTEMPTS} = {:.0} %, banana {PAPER_BANANA_SUCCESSES}/12. This run: {}/{} = {:.0} %, banana {banana}.\n",
            100.0 * PAPER_SUCCESSES as f64 / PAPER_ATTEMPTS as f64,
            t.successes,
            t.attempts,
            pct(t)
        );
        let _ = writeln!(md, "| failure reason | count |\n|---|---|");
        for (reason, n) in self.failures.iter().filter(|(_, n)| **n > 0) {
            let _ = writeln!(md, "| {reason} | {n} |");
        }
        if let Some(a) = &self.agreement {
            let _ = writeln!(
                md,
                "\n| judges | both succeed | physics only | analytic only | both fail |\n|---|---|---|---|---|\n| attempts | {} | {} | {} | {} |",
                a.both_success, a.physics_only, a.analytic_only, a.both_fail
            );
            for d in &a.disagreements {
                let name = |f: &Option<FailureReason>| f.map_or("success", |r| r.as_str());
                let _ = writeln!(
                    md,
                    "- config {} step {} {}: physics {} ({}), analytic {} ({})",
                    d.configuration,
                    d.step,
                    d.object,
                    name(&d.physics.0),
                    d.physics.1,
                    name(&d.analytic.0),
                    d.analytic.1
                );
            }
        }
        let _ = writeln!(md, "\nWall time: {:.1} s\n", self.wall_s);
        let _ = writeln!(
            md,
            "| config | step | object | result | ADD-S (mm) | second look | image |\n|---|---|---|---|---|---|---|"
        );
        for r in &self.records {
            let result = match (r.success, r.failure) {
                (true, _) => "success".to_string(),
                (false, Some(f)) => f.as_str().to_string(),
                (false, None) => "failure".to_string(),
            };
            let err = r
                .pose_error_adds_m
                .map(|e| format!("{:.1}", 1000.0 * e))
                .unwrap_or_else(|| "—".into());
            let img: Vec<String> = r
                .image
                .iter()
                .map(|p| format!("![]({p})"))
                .chain(r.views.iter().map(|v| {
                    format!(
                        "![{}]({})",
                        v.caption.replace(['[', ']', '|'], " "),
                        v.image
                    )
                }))
                .collect();
            let img = img.join(" ");
            let look = match r.second_look {
                None => "—".to_string(),
                Some(SecondLookRecord {
                    moved_m: Some(m),
                    turned_deg: Some(d),
                    replanned,
                }) => format!(
                    "moved {:.1} mm, {d:.1}°{}",
                    1000.0 * m,
                    if replanned { ", re-planned" } else { "" }
                ),
                Some(_) => "target not found again".to_string(),
            };
            let _ = writeln!(
                md,
                "| {} | {} | {} | {result} | {err} | {look} | {img} |",
                r.configuration, r.step, r.object
            );
        }
        md
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_reference_values() {
        // Reference values as statsmodels' proportion_confint(k, n, method="wilson") gives them.
        let (lo, hi) = wilson_interval(44, 60);
        assert!(
            (lo - 0.6099).abs() < 5e-4 && (hi - 0.8287).abs() < 5e-4,
            "{lo} {hi}"
        );
        let (lo, hi) = wilson_interval(7, 12);
        assert!(
            (lo - 0.3195).abs() < 5e-4 && (hi - 0.8067).abs() < 5e-4,
            "{lo} {hi}"
        );
        let (lo, hi) = wilson_interval(12, 12);
        assert!(hi == 1.0 && (lo - 0.7575).abs() < 5e-4, "{lo}");
        assert_eq!(wilson_interval(0, 0), (0.0, 1.0));
    }

    fn record(object: &str, success: bool, failure: Option<FailureReason>) -> AttemptRecord {
        AttemptRecord {
            second_look: None,
            configuration: 0,
            step: 0,
            object: object.into(),
            success,
            failure,
            pose_error_adds_m: Some(0.004),
            timings: AttemptTimings::default(),
            image: None,
            views: Vec::new(),
            detail: String::new(),
            executed: None,
            analytic: None,
        }
    }

    #[test]
    fn tallies_and_histogram_add_up() {
        let records = vec![
            record("011_banana", true, None),
            record("011_banana", false, Some(FailureReason::SlippedOnLift)),
            record("007_tuna_fish_can", false, Some(FailureReason::NoPlan)),
            record("007_tuna_fish_can", true, None),
            record("007_tuna_fish_can", true, None),
        ];
        let report = ProtocolReport::from_records("oracle", "analytic", 3, records, 1.5);
        assert_eq!((report.attempts, report.successes), (5, 3));
        assert_eq!(report.objects["011_banana"].successes, 1);
        assert_eq!(report.objects["007_tuna_fish_can"].attempts, 3);
        assert_eq!(report.failures["slipped_on_lift"], 1);
        assert_eq!(report.failures["no_plan"], 1);
        assert_eq!(report.failures.values().sum::<usize>(), 2);
        let json: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
        assert_eq!(json["objects"]["011_banana"]["attempts"], 2);
        assert_eq!(json["failures"]["dropped_in_shake"], 0);
        let md = report.to_markdown();
        assert!(md.contains("| **total** | **3/5** |"), "{md}");
        assert!(md.contains("banana 1/2"), "{md}");
        assert!(json.get("agreement").is_none());
    }

    #[test]
    fn agreement_counts_each_pair_of_verdicts_and_lists_the_disagreements() {
        let opinion = |success: bool| Opinion {
            success,
            failure: (!success).then_some(FailureReason::DroppedInShake),
            detail: String::new(),
        };
        let with = |physics: bool, analytic: bool| AttemptRecord {
            second_look: None,
            analytic: Some(opinion(analytic)),
            ..record(
                "011_banana",
                physics,
                (!physics).then_some(FailureReason::SlippedOnLift),
            )
        };
        let records = vec![
            with(true, true),
            with(true, true),
            with(true, false),
            with(false, true),
            with(false, true),
            with(false, false),
        ];
        let report = ProtocolReport::from_records("oracle", "both", 7, records, 1.0);
        let a = report.agreement.as_ref().unwrap();
        assert_eq!(
            (a.both_success, a.physics_only, a.analytic_only, a.both_fail),
            (2, 1, 2, 1)
        );
        assert_eq!(a.disagreements.len(), 3);
        assert_eq!(
            a.disagreements[0].analytic.0,
            Some(FailureReason::DroppedInShake)
        );
        let json: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
        assert_eq!(json["judge"], "both");
        assert_eq!(json["agreement"]["analytic_only"], 2);
        assert!(report
            .to_markdown()
            .contains("| attempts | 2 | 1 | 2 | 1 |"));
    }
}
