//! How uncertain a found object's pose is: a camera-frame covariance (core's
//! [`PoseUncertainty`], error model `t_true = t + δt`, `R_true = exp(δθ)·R`) from what the
//! pipeline already knows: the confidence-weighted spread of the per-pixel hypotheses, the
//! depth fit's residual and its near-equal rivals, and the share of the object the mask sees
//! (docs/robust-grasping.md, "Uncertainty out of perception", states the formula).

use nalgebra::{Isometry3, Matrix3, Matrix6, Point3, Unit, UnitQuaternion, Vector3, Vector6};

use densegrasp_core::{CameraIntrinsics, PoseUncertainty};

/// Smallest per-axis translation σ reported, metres: below a millimetre the depth camera's
/// own noise and the model points' spacing dominate, so no estimate is better than that.
pub const TRANSLATION_FLOOR_M: f64 = 0.001;
/// Smallest rotation σ per axis, radians (0.5°): about 1 mm of surface motion at the grasp
/// objects' 6–13 cm radii, matching the translation floor.
pub const ROTATION_FLOOR_RAD: f64 = 0.5 * std::f64::consts::PI / 180.0;
/// Largest per-axis translation σ, metres: half the smallest grasp object; past this the
/// estimate says nothing a Gaussian could describe and the planner should not trust it.
pub const TRANSLATION_CAP_M: f64 = 0.05;
/// Largest rotation σ per axis, radians (45°): a rotation-vector Gaussian wider than this
/// wraps around and stops being a model of the error.
pub const ROTATION_CAP_RAD: f64 = std::f64::consts::FRAC_PI_4;
/// A depth-fit minimum scoring within this many of the fit's `turn_margin` of the best is a
/// rival the fit could not rule out: a turn the fit refused by its margin alone still counts.
pub const RIVAL_TURN_MARGINS: f64 = 2.0;
/// The visible fraction is taken as at least this: it divides the covariance, and a mask
/// that sees a tenth of the object already multiplies the variance by ten (σ by ~3.2).
pub const MIN_VISIBLE_FRACTION: f64 = 0.1;

/// One per-pixel pose hypothesis: its offset (δt, δθ) from the reference pose and its
/// confidence (any non-negative weight).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hypothesis {
    pub offset: Vector6<f64>,
    pub weight: f64,
}

/// What the covariance of one found object is made of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evidence<'a> {
    /// The per-pixel hypotheses, offsets from one reference pose.
    pub hypotheses: &'a [Hypothesis],
    /// The depth fit's final score, metres; `None` when the fit is off.
    pub fit_residual: Option<f64>,
    /// Offsets (δt, δθ) from the chosen pose of the fit's other minima that scored within
    /// [`RIVAL_TURN_MARGINS`] × the fit's `turn_margin` of it.
    pub rivals: &'a [Vector6<f64>],
    /// Share of the object the mask sees, 0–1.
    pub visible_fraction: f64,
    /// The object's radius (half its diameter), metres: the lever arm that turns the fit's
    /// residual into a rotation.
    pub radius: f64,
}

/// The covariance of the evidence, block-diagonal (translation, rotation):
/// `Σ = clamp((Σ_hyp + Σ_fit + Σ_rivals) / max(v, MIN_VISIBLE_FRACTION))`, each block's
/// eigenvalues clamped to [floor², cap²].
pub fn pose_covariance(evidence: &Evidence) -> PoseUncertainty {
    let (mut translation, mut rotation) = weighted_spread(evidence.hypotheses);
    if let Some(residual) = evidence.fit_residual.filter(|r| r.is_finite()) {
        // The residual is a surface distance: as much translation, and as much surface
        // motion at the object's radius.
        translation += Matrix3::identity() * residual.powi(2);
        rotation += Matrix3::identity() * (residual / evidence.radius.max(f64::EPSILON)).powi(2);
    }
    // Equal odds between the chosen pose and each rival: a mixture's second moment about
    // the chosen pose.
    let share = 1.0 / (1 + evidence.rivals.len()) as f64;
    for r in evidence.rivals {
        let (t, w) = split(r);
        translation += t * t.transpose() * share;
        rotation += w * w.transpose() * share;
    }
    let visible = if evidence.visible_fraction.is_finite() {
        evidence.visible_fraction.clamp(MIN_VISIBLE_FRACTION, 1.0)
    } else {
        MIN_VISIBLE_FRACTION
    };
    let mut covariance = Matrix6::zeros();
    covariance.fixed_view_mut::<3, 3>(0, 0).copy_from(&bounded(
        translation / visible,
        TRANSLATION_FLOOR_M,
        TRANSLATION_CAP_M,
    ));
    covariance.fixed_view_mut::<3, 3>(3, 3).copy_from(&bounded(
        rotation / visible,
        ROTATION_FLOOR_RAD,
        ROTATION_CAP_RAD,
    ));
    PoseUncertainty { covariance }
}

/// The error (δt, δθ) that moves `from` onto `to`; with a continuous symmetry `axis` (object
/// frame) the spin about it is left out of δθ (the swing of a swing–twist split), since the
/// object looks the same however far it is spun.
pub fn offset(
    from: &Isometry3<f64>,
    to: &Isometry3<f64>,
    axis: Option<&Unit<Vector3<f64>>>,
) -> Vector6<f64> {
    match axis {
        Some(axis) => {
            // Spinning `from` about its own axis turns about the axis in the camera frame.
            let turn = without_twist(
                to.rotation * from.rotation.inverse(),
                &(from.rotation * axis),
            );
            let unspun = Isometry3::from_parts(to.translation, turn * from.rotation);
            PoseUncertainty::error_between(from, &unspun)
        }
        None => PoseUncertainty::error_between(from, to),
    }
}

/// Share of `points` (object frame) that, posed by `pose`, project inside `mask` (row-major
/// on `camera`'s grid): the whole object projects inside its silhouette when nothing hides
/// it, so what falls outside the mask is occluded or out of view.
pub fn visible_fraction(
    points: &[Point3<f64>],
    pose: &Isometry3<f64>,
    camera: &CameraIntrinsics,
    mask: &[bool],
) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let width = camera.width as usize;
    let inside = points
        .iter()
        .filter_map(|p| camera.pixel_of(&(pose * p)))
        .filter(|&(u, v)| mask.get(v as usize * width + u as usize) == Some(&true))
        .count();
    inside as f64 / points.len() as f64
}

/// The symmetry axis of a body of revolution from its surface points (object frame): the
/// principal axis whose second moment stands apart from the other two, which are equal for
/// such a body. The manifest says only `symmetric`, not about which axis.
pub fn symmetry_axis(points: &[Point3<f64>]) -> Option<Unit<Vector3<f64>>> {
    if points.len() < 3 {
        return None;
    }
    let mean = points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / points.len() as f64;
    let moments: Matrix3<f64> = points
        .iter()
        .map(|p| (p.coords - mean) * (p.coords - mean).transpose())
        .sum();
    let eigen = moments.symmetric_eigen();
    let l = eigen.eigenvalues;
    // How far each eigenvalue lies from the nearer of the other two.
    let apart = |k: usize| {
        let (a, b) = ((k + 1) % 3, (k + 2) % 3);
        (l[k] - l[a]).abs().min((l[k] - l[b]).abs())
    };
    let axis = (0..3).max_by(|&a, &b| apart(a).total_cmp(&apart(b)))?;
    Unit::try_new(eigen.eigenvectors.column(axis).into_owned(), f64::EPSILON)
}

/// `turn` less its twist about `axis`: `turn = swing · twist`, the swing returned.
fn without_twist(turn: UnitQuaternion<f64>, axis: &Unit<Vector3<f64>>) -> UnitQuaternion<f64> {
    let q = turn.quaternion();
    let along = axis.into_inner() * q.imag().dot(axis);
    let twist = nalgebra::Quaternion::from_parts(q.w, along);
    match UnitQuaternion::try_new(twist, 1e-12) {
        Some(twist) => turn * twist.inverse(),
        // A half turn about an axis across the symmetry axis: there is no twist.
        None => turn,
    }
}

/// The weighted covariance (about the weighted mean) of the hypotheses' offsets: the
/// translation and rotation blocks; equal weights when none is positive.
fn weighted_spread(hypotheses: &[Hypothesis]) -> (Matrix3<f64>, Matrix3<f64>) {
    let weight = |h: &Hypothesis| {
        if h.weight.is_finite() {
            h.weight.max(0.0)
        } else {
            0.0
        }
    };
    let total: f64 = hypotheses.iter().map(weight).sum();
    let w = |h: &Hypothesis| {
        if total > 0.0 {
            weight(h) / total
        } else {
            1.0 / hypotheses.len() as f64
        }
    };
    let mean: Vector6<f64> = hypotheses.iter().map(|h| h.offset * w(h)).sum();
    let spread: Matrix6<f64> = hypotheses
        .iter()
        .map(|h| (h.offset - mean) * (h.offset - mean).transpose() * w(h))
        .sum();
    (
        spread.fixed_view::<3, 3>(0, 0).into_owned(),
        spread.fixed_view::<3, 3>(3, 3).into_owned(),
    )
}

fn split(v: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (
        v.fixed_rows::<3>(0).into_owned(),
        v.fixed_rows::<3>(3).into_owned(),
    )
}

/// `block` with its eigenvalues clamped to [floor², cap²] (symmetrised first); a block that
/// is not finite comes back at the cap.
fn bounded(block: Matrix3<f64>, floor: f64, cap: f64) -> Matrix3<f64> {
    if !block.iter().all(|v| v.is_finite()) {
        return Matrix3::identity() * cap * cap;
    }
    let eigen = (0.5 * (block + block.transpose())).symmetric_eigen();
    let clamped = eigen.eigenvalues.map(|l| l.clamp(floor * floor, cap * cap));
    let v = eigen.eigenvectors;
    let m = v * Matrix3::from_diagonal(&clamped) * v.transpose();
    0.5 * (m + m.transpose())
}

#[cfg(test)]
mod tests;
