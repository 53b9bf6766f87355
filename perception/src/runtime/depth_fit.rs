//! Geometric verification of a network pose against the observed depth. The network's
//! rotation can be far off while its translation is close; ICP of the observed points onto the
//! model, started from the pose and from its turns by the 24 rotations that map the model's
//! axes onto themselves, finds the poses the points allow: a coarse pass from every start on a
//! subsample with a wide correspondence radius, then the best few on all points. The winner
//! explains the observed points best without putting model surface where the camera saw free
//! space (a surface in front of the measured depth): the visible side alone cannot tell a pose
//! from its mirror image, what the camera saw through can.

use nalgebra::{
    Isometry3, Matrix3, Matrix6, Point3, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6,
};

use crate::metrics::ModelPoints;
use densegrasp_core::config::{at_least_one, non_negative, positive, Validate};
use densegrasp_core::{FieldError, RgbdFrame};

/// `DepthFitConfig::reject_above` by default, metres: above the 1.5–5 mm that correct
/// detections of the five grasp objects score on renders, below most of the 4–60 mm of false
/// ones.
pub const DEFAULT_REJECT_ABOVE: f64 = 0.007;

/// Settings of the depth fit (`RuntimeConfig::depth_fit`; absent: the network's pose stands).
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct DepthFitConfig {
    /// Coarse ICP iterations from each start, on `coarse_points` observed points, pairing
    /// points up to `coarse_correspondence` metres apart.
    pub coarse_iterations: usize,
    /// Observed points the coarse pass runs on: every k-th point, k chosen so that at most
    /// this many remain (at least 1).
    pub coarse_points: usize,
    /// Pairing radius of the coarse ICP steps, metres.
    pub coarse_correspondence: f64,
    /// The network's start and the best-scoring coarse fits of the others, refined on all
    /// points (this many in all).
    pub refined_starts: usize,
    /// Fine ICP iterations.
    pub iterations: usize,
    /// Observed points farther than this from the posed model take no part in a fine ICP
    /// step, metres.
    pub max_correspondence: f64,
    /// Distances above this count as this in the fit score, metres.
    pub score_truncation: f64,
    /// A model point nearer the camera than the measured depth at its pixel by more than this
    /// lies in free space, metres…
    pub free_space_margin: f64,
    /// …when every pixel within this many pixels of it (a square) has a depth and is that
    /// much farther: a real camera's depth misses and misplaces the few pixels at an object's
    /// outline (holes, colour–depth misregistration), which would otherwise count as free.
    pub free_space_window: u32,
    /// Score: mean truncated distance plus this times the share of model points in free
    /// space, metres.
    pub free_space_weight: f64,
    /// Start from the pose's 23 axis turns too (else from the pose only).
    pub axis_turns: bool,

    /// A turned start wins only if it scores better than the network's own start by more
    /// than this, metres.
    pub turn_margin: f64,
    /// The network's own start scoring this or better is kept without trying the turns,
    /// metres (0: always search).
    pub accept_below: f64,
    /// An object whose best score is above this is "not found": the depth does not confirm
    /// it (a mask on another object, or on the background), metres. On by default at 7 mm
    /// (on renders correct detections score 1.5–5 mm, false ones 4–60 mm); `None` (YAML
    /// `reject_above: null`) turns the rejection off and every fit stands. A config that
    /// leaves the field out gets the default.
    pub reject_above: Option<f64>,
}

impl Default for DepthFitConfig {
    fn default() -> Self {
        Self {
            coarse_iterations: 15,
            coarse_points: 60,
            coarse_correspondence: 0.1,
            refined_starts: 3,
            iterations: 15,
            max_correspondence: 0.02,
            score_truncation: 0.01,
            free_space_margin: 0.01,
            free_space_window: 2,
            free_space_weight: 0.05,
            axis_turns: true,
            turn_margin: 0.0005,
            accept_below: 0.0025,
            reject_above: Some(DEFAULT_REJECT_ABOVE),
        }
    }
}

impl Validate for DepthFitConfig {
    fn validate(&self) -> Result<(), FieldError> {
        at_least_one("coarse_points", self.coarse_points)?;
        at_least_one("refined_starts", self.refined_starts)?;
        for (field, value) in [
            ("coarse_correspondence", self.coarse_correspondence),
            ("max_correspondence", self.max_correspondence),
            ("score_truncation", self.score_truncation),
            ("free_space_margin", self.free_space_margin),
            ("reject_above", self.reject_above.unwrap_or(1.0)),
        ] {
            positive(field, value)?;
        }
        for (field, value) in [
            ("free_space_weight", self.free_space_weight),
            ("turn_margin", self.turn_margin),
            ("accept_below", self.accept_below),
        ] {
            non_negative(field, value)?;
        }
        Ok(())
    }
}

/// The fitted pose and its score (lower is better), metres, with the other minima the fit
/// refined and did not choose (the competing poses the depth allows).
#[derive(Clone, Debug, PartialEq)]
pub struct DepthFit {
    pub pose: Isometry3<f64>,
    pub score: f64,
    /// The other refined fits (the network's own start or turned starts), each with no
    /// `others` of its own; empty when the own start was accepted without a search.
    pub others: Vec<DepthFit>,
}

/// An object's model points with a surface normal at each (from its nearest neighbours).
#[derive(Clone, Debug)]
pub struct FitModel {
    points: ModelPoints,
    normals: Vec<Vector3<f64>>,
}

impl FitModel {
    /// Normals from the covariance of each point's 12 nearest model points: the direction of
    /// least spread.
    pub fn new(points: ModelPoints) -> Self {
        const NEIGHBOURS: usize = 12;
        let normals = points
            .points()
            .iter()
            .map(|p| {
                let near: Vec<Point3<f64>> = points
                    .nearest_n(p, NEIGHBOURS)
                    .into_iter()
                    .map(|i| points.points()[i])
                    .collect();
                let mean = centroid(&near);
                let covariance: Matrix3<f64> = near
                    .iter()
                    .map(|q| (q - mean) * (q - mean).transpose())
                    .sum();
                let eigen = covariance.symmetric_eigen();
                let weakest = eigen.eigenvalues.imin();
                eigen.eigenvectors.column(weakest).normalize()
            })
            .collect();
        Self { points, normals }
    }

    /// The model's points, object frame.
    pub fn points(&self) -> &[Point3<f64>] {
        self.points.points()
    }

    /// The unsigned unit normal at each point.
    pub fn normals(&self) -> &[Vector3<f64>] {
        &self.normals
    }

    /// The mean of the model's points.
    pub fn centroid(&self) -> Point3<f64> {
        centroid(self.points.points())
    }
}

/// The best pose of `model` for the `observed` camera-frame points of one object, started from
/// the network's `pose` (camera from object).
pub fn fit_to_depth(
    model: &FitModel,
    observed: &[Point3<f64>],
    frame: &RgbdFrame,
    pose: &Isometry3<f64>,
    config: &DepthFitConfig,
) -> DepthFit {
    let centre = centroid(model.points.points());
    let step = observed.len().div_ceil(config.coarse_points).max(1);
    let coarse: Vec<Point3<f64>> = observed.iter().step_by(step).copied().collect();
    let coarse_fit = |turn: &Rotation3<f64>| {
        // Turned about the model's centroid, so the start keeps the network's position.
        let about_centre = Translation3::from(centre.coords)
            * UnitQuaternion::from_rotation_matrix(turn)
            * Translation3::from(-centre.coords);
        let start = pose * about_centre;
        let pose = icp(
            model,
            &coarse,
            &start,
            config.coarse_iterations,
            config.coarse_correspondence,
        );
        DepthFit {
            pose,
            score: score(model, &coarse, frame, &pose, config, step),
            others: Vec::new(),
        }
    };
    let refine = |c: &DepthFit| {
        let pose = icp(
            model,
            observed,
            &c.pose,
            config.iterations,
            config.max_correspondence,
        );
        DepthFit {
            pose,
            score: score(model, observed, frame, &pose, config, 1),
            others: Vec::new(),
        }
    };
    // The network's own start (the identity turn) is always refined: where the geometry
    // cannot tell a turn from it (a box's half turn), the colour that chose it decides; a fit
    // that good already needs no search.
    let own = refine(&coarse_fit(&Rotation3::identity()));
    if own.score <= config.accept_below {
        return own;
    }
    let mut others: Vec<DepthFit> = if config.axis_turns {
        axis_turns().iter().skip(1).map(coarse_fit).collect()
    } else {
        Vec::new()
    };
    others.sort_by(|a, b| a.score.total_cmp(&b.score));
    let mut refined: Vec<DepthFit> = others
        .iter()
        .take(config.refined_starts.saturating_sub(1))
        .map(refine)
        .collect();
    let best = (0..refined.len()).min_by(|&a, &b| refined[a].score.total_cmp(&refined[b].score));
    let mut winner = match best {
        Some(k) if refined[k].score + config.turn_margin < own.score => {
            let turned = refined.swap_remove(k);
            refined.push(own);
            turned
        }
        _ => own,
    };
    winner.others = refined;
    winner
}

/// The 24 proper rotations among the signed axis permutations; the identity first.
fn axis_turns() -> Vec<Rotation3<f64>> {
    const PERMUTATIONS: [[usize; 3]; 6] = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let mut turns = Vec::with_capacity(24);
    for perm in PERMUTATIONS {
        for signs in 0..8u32 {
            let mut m = Matrix3::zeros();
            for (row, &col) in perm.iter().enumerate() {
                m[(row, col)] = if signs & (1 << row) == 0 { 1.0 } else { -1.0 };
            }
            if m.determinant() > 0.0 {
                turns.push(Rotation3::from_matrix_unchecked(m));
            }
        }
    }
    turns
}

/// Point-to-plane ICP in the model frame: each step pairs every observed point within
/// `max_distance` of the posed model with its nearest model point and takes the Gauss–Newton
/// step of the small motion that moves the points onto the tangent planes there.
fn icp(
    model: &FitModel,
    observed: &[Point3<f64>],
    start: &Isometry3<f64>,
    iterations: usize,
    max_distance: f64,
) -> Isometry3<f64> {
    let mut pose = *start;
    let limit = max_distance * max_distance;
    for _ in 0..iterations {
        let inverse = pose.inverse();
        let mut normal_matrix = Matrix6::<f64>::zeros();
        let mut rhs = Vector6::<f64>::zeros();
        let mut pairs = 0;
        for p in observed {
            let q = inverse * p;
            let (index, squared) = model.points.nearest(&q);
            if squared > limit {
                continue;
            }
            let n = model.normals[index];
            let residual = (q - model.points.points()[index]).dot(&n);
            let row = Vector6::from_iterator(q.coords.cross(&n).iter().chain(n.iter()).copied());
            normal_matrix += row * row.transpose();
            rhs -= row * residual;
            pairs += 1;
        }
        if pairs < 6 {
            break;
        }
        // Damped: a turn the surface does not constrain (about a can's axis) stays put.
        let damping = 1e-6 * normal_matrix.trace().max(f64::MIN_POSITIVE);
        normal_matrix += Matrix6::identity() * damping;
        let Some(step) = normal_matrix.cholesky().map(|c| c.solve(&rhs)) else {
            break;
        };
        let motion = Isometry3::from_parts(
            Translation3::new(step[3], step[4], step[5]),
            UnitQuaternion::from_scaled_axis(Vector3::new(step[0], step[1], step[2])),
        );
        // The motion moves the observed points in the model frame: T⁻¹ ← M·T⁻¹.
        pose *= motion.inverse();
        if step.norm() < 1e-7 {
            break;
        }
    }
    pose
}

/// Mean truncated distance of the observed points to the posed model plus the weighted share
/// of model points in observed free space (every `model_stride`-th model point checked).
fn score(
    model: &FitModel,
    observed: &[Point3<f64>],
    frame: &RgbdFrame,
    pose: &Isometry3<f64>,
    config: &DepthFitConfig,
    model_stride: usize,
) -> f64 {
    let inverse = pose.inverse();
    let fit = observed
        .iter()
        .map(|p| {
            let squared = model.points.nearest(&(inverse * p)).1;
            squared.sqrt().min(config.score_truncation)
        })
        .sum::<f64>()
        / observed.len().max(1) as f64;
    let checked: Vec<&Point3<f64>> = model
        .points
        .points()
        .iter()
        .step_by(model_stride.max(1))
        .collect();
    let in_free_space = checked
        .iter()
        .filter(|m| in_free_space(frame, &(pose * **m), config))
        .count();
    fit + config.free_space_weight * in_free_space as f64 / checked.len().max(1) as f64
}

/// Whether the camera saw through `c` (camera frame): every pixel of the window around its
/// pixel has a depth beyond it by more than the margin.
fn in_free_space(frame: &RgbdFrame, c: &Point3<f64>, config: &DepthFitConfig) -> bool {
    let Some((u, v)) = frame.intrinsics.pixel_of(c) else {
        return false;
    };
    let (w, h) = (frame.width(), frame.height());
    let r = config.free_space_window;
    let (u0, u1) = (u.saturating_sub(r), (u + r).min(w - 1));
    let (v0, v1) = (v.saturating_sub(r), (v + r).min(h - 1));
    (v0..=v1).all(|y| {
        (u0..=u1).all(|x| {
            let depth = f64::from(frame.depth[(y * w + x) as usize]);
            depth > 0.0 && c.z < depth - config.free_space_margin
        })
    })
}

/// The mean of the points (the origin for none).
pub(crate) fn centroid(points: &[Point3<f64>]) -> Point3<f64> {
    let sum: Vector3<f64> = points.iter().map(|p| p.coords).sum();
    Point3::from(sum / points.len().max(1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use densegrasp_core::CameraIntrinsics;

    /// The surface of an L-shaped block (no symmetry but the identity) 12 × 4 × 2 cm: 3,000
    /// points drawn uniformly on the faces of its two arms, those inside the other arm
    /// dropped (a regular grid would let ICP lock one spacing off).
    fn l_block() -> FitModel {
        use rand::{Rng, SeedableRng};
        let arms = [
            (Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.12, 0.012, 0.02)),
            (Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.012, 0.04, 0.02)),
        ];
        let inside = |p: &Vector3<f64>, (lo, hi): &(Vector3<f64>, Vector3<f64>)| {
            (0..3).all(|i| p[i] > lo[i] + 1e-9 && p[i] < hi[i] - 1e-9)
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut points = Vec::new();
        while points.len() < 3000 {
            let (k, axis) = (rng.random_range(0..2), rng.random_range(0..3));
            let (lo, hi) = arms[k];
            let mut p: Vector3<f64> = Vector3::from_fn(|i, _| rng.random_range(lo[i]..hi[i]));
            p[axis] = if rng.random() { lo[axis] } else { hi[axis] };
            // Faces by area: keep a draw on face `axis` in proportion to its area.
            let area = (0..3)
                .filter(|&i| i != axis)
                .map(|i| hi[i] - lo[i])
                .product::<f64>();
            if rng.random::<f64>() * 0.12 * 0.04 > area || inside(&p, &arms[1 - k]) {
                continue;
            }
            points.push(Point3::from(p - Vector3::new(0.05, 0.02, 0.01)));
        }
        FitModel::new(ModelPoints::new("l_block", points).unwrap())
    }

    /// A depth image of the model's points at `pose` (nearest point per pixel) and the
    /// visible points, as a camera would see them.
    fn view(model: &FitModel, pose: &Isometry3<f64>) -> (RgbdFrame, Vec<Point3<f64>>) {
        let intrinsics = CameraIntrinsics::hsr_xtion();
        let (w, h) = (intrinsics.width as usize, intrinsics.height as usize);
        let mut depth = vec![0.0f32; w * h];
        let mut nearest: Vec<Option<Point3<f64>>> = vec![None; w * h];
        for m in model.points.points() {
            let c = pose * m;
            // Splat 5 × 5 pixels so the sparse model reads as a closed surface.
            let Some(uv) = intrinsics.project(&c) else {
                continue;
            };
            for du in -2..=2 {
                for dv in -2..=2 {
                    let (u, v) = (uv.x.round() as i64 + du, uv.y.round() as i64 + dv);
                    if u < 0 || v < 0 || u >= w as i64 || v >= h as i64 {
                        continue;
                    }
                    let i = v as usize * w + u as usize;
                    if depth[i] == 0.0 || (c.z as f32) < depth[i] {
                        depth[i] = c.z as f32;
                        nearest[i] = Some(c);
                    }
                }
            }
        }
        let mut seen: Vec<Point3<f64>> = nearest.into_iter().flatten().collect();
        seen.dedup();
        let frame = RgbdFrame::new(intrinsics, vec![128; w * h * 3], depth).unwrap();
        (frame, seen)
    }

    fn truth() -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(0.02, -0.01, 0.6),
            UnitQuaternion::from_euler_angles(0.4, -0.3, 0.8),
        )
    }

    fn angle(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
        a.rotation.angle_to(&b.rotation)
    }

    #[test]
    fn the_24_axis_turns_are_distinct_proper_rotations() {
        let turns = axis_turns();
        assert_eq!(turns.len(), 24);
        assert_eq!(turns[0], Rotation3::identity());
        for (i, a) in turns.iter().enumerate() {
            assert!((a.matrix().determinant() - 1.0).abs() < 1e-12);
            for b in &turns[i + 1..] {
                assert!(a.angle_to(b) > 1.0, "two turns coincide");
            }
        }
    }

    #[test]
    fn normals_of_a_sphere_point_along_its_radii() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let points: Vec<Point3<f64>> = (0..2000)
            .map(|_| {
                let v = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
                Point3::from(v.normalize() * 0.05)
            })
            .collect();
        let model = FitModel::new(ModelPoints::new("sphere", points).unwrap());
        for (p, n) in model.points.points().iter().zip(&model.normals) {
            let cos = n.dot(&p.coords.normalize()).abs();
            assert!(cos > 10f64.to_radians().cos(), "{cos} at {p}");
        }
    }

    #[test]
    fn icp_converges_from_a_small_offset() {
        let model = l_block();
        let truth = truth();
        let observed: Vec<_> = model.points.points().iter().map(|p| truth * p).collect();
        let offset = Isometry3::from_parts(
            Translation3::new(0.005, -0.004, 0.003),
            UnitQuaternion::from_euler_angles(0.08, -0.05, 0.1),
        );
        let found = icp(&model, &observed, &(truth * offset), 30, 0.05);
        assert!(angle(&found, &truth) < 1e-3, "{}", angle(&found, &truth));
        assert!((found.translation.vector - truth.translation.vector).norm() < 1e-4);
    }

    #[test]
    fn a_pose_off_by_a_half_turn_and_a_shift_is_brought_back() {
        let model = l_block();
        let truth = truth();
        let (frame, seen) = view(&model, &truth);
        // The network's pose: turned 170° about the model's z axis and 1 cm off.
        let off = Isometry3::from_parts(
            Translation3::new(0.01, 0.0, 0.0),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 170f64.to_radians()),
        );
        let estimate = truth * off;
        let fit = fit_to_depth(&model, &seen, &frame, &estimate, &DepthFitConfig::default());
        assert!(
            angle(&fit.pose, &truth) < 2f64.to_radians(),
            "{}",
            angle(&fit.pose, &truth)
        );
        let offset = (fit.pose.translation.vector - truth.translation.vector).norm();
        assert!(
            offset < 0.002,
            "{offset} m, {} rad",
            angle(&fit.pose, &truth)
        );
        // Without the turns ICP stays near the wrong start.
        let alone = DepthFitConfig {
            axis_turns: false,
            ..DepthFitConfig::default()
        };
        let stuck = fit_to_depth(&model, &seen, &frame, &estimate, &alone);
        assert!(angle(&stuck.pose, &truth) > 1.0);
        assert!(stuck.score > fit.score);
    }

    #[test]
    fn an_outline_the_depth_misplaces_by_a_few_pixels_is_not_free_space() {
        let model = l_block();
        let truth = truth();
        let (mut frame, seen) = view(&model, &truth);
        // A wall 1 m away behind the block, and the colour–depth misregistration of a real
        // camera: the depth 4 px to the right (the view's splats already widen it by 2).
        let w = frame.width() as usize;
        let walled: Vec<f32> = frame
            .depth
            .iter()
            .map(|&z| if z > 0.0 { z } else { 1.0 })
            .collect();
        let shifted: Vec<f32> = (0..walled.len())
            .map(|i| if i % w >= 4 { walled[i - 4] } else { 1.0 })
            .collect();
        frame.depth = shifted;
        let config = |free_space_window| DepthFitConfig {
            free_space_window,
            ..DepthFitConfig::default()
        };
        let free_share = |window| {
            let c = config(window);
            let fit = score(&model, &seen, &frame, &truth, &c, 1);
            let without = DepthFitConfig {
                free_space_weight: 0.0,
                ..c.clone()
            };
            let mean = score(&model, &seen, &frame, &truth, &without, 1);
            (fit - mean) / c.free_space_weight
        };
        // Pixel by pixel, the block's left outline lies over the background.
        assert!(free_share(0) > 0.01, "{}", free_share(0));
        assert!(free_share(2) < 0.002, "{}", free_share(2));
    }

    #[test]
    fn rejection_is_on_by_default_and_a_config_can_turn_it_off() {
        use densegrasp_core::config::{parse_yaml, to_yaml};
        assert_eq!(
            DepthFitConfig::default().reject_above,
            Some(DEFAULT_REJECT_ABOVE)
        );
        assert_eq!(DEFAULT_REJECT_ABOVE, 0.007);
        // A section without the field gets the default; an explicit null turns it off.
        let parse = |text: &str| parse_yaml::<DepthFitConfig>(text).unwrap();
        assert_eq!(parse("{}"), DepthFitConfig::default());
        assert_eq!(parse("iterations: 10").reject_above, Some(0.007));
        assert_eq!(parse("reject_above: 0.01").reject_above, Some(0.01));
        for off in ["reject_above: null", "reject_above: ~"] {
            let config = parse(off);
            assert_eq!(config.reject_above, None, "{off}");
            assert!(config.validate().is_ok());
            // Written back (a run's `*.used.yaml`), it stays off.
            let written = to_yaml(&config).unwrap();
            assert_eq!(parse(&written).reject_above, None, "{written}");
        }
        for bad in ["reject_above: 0.0", "reject_above: -0.007"] {
            let err = parse(bad).validate().unwrap_err();
            assert_eq!(err.field, "reject_above", "{bad}");
        }
    }

    /// The visible cap of a ball of `radius` centred at `centre` (camera frame), as the
    /// camera would measure it: a depth image and (every third pixel's) points.
    fn ball_view(centre: Point3<f64>, radius: f64) -> (RgbdFrame, Vec<Point3<f64>>) {
        let intrinsics = CameraIntrinsics::hsr_xtion();
        let (w, h) = (intrinsics.width as usize, intrinsics.height as usize);
        let mut depth = vec![0.0f32; w * h];
        let mut seen = Vec::new();
        for v in 0..h {
            for u in 0..w {
                // The ray through the pixel meets the ball's near side at t·ray.
                let ray = intrinsics.back_project(u as f64, v as f64, 1.0).coords;
                let (a, b) = (ray.norm_squared(), ray.dot(&centre.coords));
                let disc = b * b - a * (centre.coords.norm_squared() - radius * radius);
                if disc < 0.0 {
                    continue;
                }
                let t = (b - disc.sqrt()) / a;
                depth[v * w + u] = t as f32;
                // Every third pixel each way is plenty for the fit.
                if u % 3 == 0 && v % 3 == 0 {
                    seen.push(Point3::from(ray * t));
                }
            }
        }
        let frame = RgbdFrame::new(intrinsics, vec![128; w * h * 3], depth).unwrap();
        (frame, seen)
    }

    #[test]
    fn the_default_limit_passes_a_true_view_and_refuses_another_shape() {
        let model = l_block();
        let truth = truth();
        let config = DepthFitConfig::default();
        let limit = config.reject_above.unwrap();
        let (frame, seen) = view(&model, &truth);
        let own = fit_to_depth(&model, &seen, &frame, &truth, &config);
        assert!(own.score < limit, "true view: {}", own.score);
        // A segment of another object where the block is believed to be: a 6 cm ball at the
        // block's position. No pose of the block explains its points.
        let centre = Point3::from(truth.translation.vector);
        let (frame, seen) = ball_view(centre, 0.06);
        let other = fit_to_depth(&model, &seen, &frame, &truth, &config);
        assert!(other.score > limit, "ball: {}", other.score);
    }

    #[test]
    fn a_pose_in_front_of_the_measured_surface_scores_worse() {
        let model = l_block();
        let truth = truth();
        let (frame, seen) = view(&model, &truth);
        let config = DepthFitConfig::default();
        let at_truth = score(&model, &seen, &frame, &truth, &config, 1);
        assert!(at_truth < 0.002, "{at_truth}");
        // Pushed 3 cm toward the camera: the surface stands in front of what was measured.
        let nearer = Translation3::new(0.0, 0.0, -0.03) * truth;
        assert!(score(&model, &seen, &frame, &nearer, &config, 1) > at_truth + 0.01);
    }
}
