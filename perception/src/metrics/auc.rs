//! The area under the accuracy–threshold curve as the YCB-Video toolbox computes it
//! (`evaluate_poses_keyframe.m` / `VOCap`), and shares below a threshold.

/// The largest threshold of the accuracy–threshold curve, metres.
pub const AUC_MAX_DISTANCE: f64 = 0.1;

/// AUC in percent of `distances` (metres; a missed instance is `f64::INFINITY` or NaN).
///
/// As the toolbox: distances above 0.1 m count as infinite; sort; accuracy_k = k/n;
/// rec = [0, finite distances below 0.1, 0.1], prec = [0, their accuracies, last accuracy];
/// make prec non-decreasing; sum (rec_i − rec_{i−1})·prec_i over the indices where rec
/// changes, divided by 0.1. Ten instances all at 1 cm give 91.0, not 90.0.
pub fn ycb_auc(distances: &[f64]) -> f64 {
    let n = distances.len();
    if n == 0 {
        return 0.0;
    }
    let mut finite: Vec<f64> = distances
        .iter()
        .copied()
        .filter(|d| d.is_finite() && *d < AUC_MAX_DISTANCE)
        .collect();
    finite.sort_by(f64::total_cmp);
    // The k-th (1-based) sorted distance has accuracy k/n; all kept distances come first.
    let mut rec = Vec::with_capacity(finite.len() + 2);
    let mut prec = Vec::with_capacity(finite.len() + 2);
    rec.push(0.0);
    prec.push(0.0);
    for (k, d) in finite.iter().enumerate() {
        rec.push(*d);
        prec.push((k + 1) as f64 / n as f64);
    }
    let last = *prec.last().unwrap_or(&0.0);
    rec.push(AUC_MAX_DISTANCE);
    prec.push(last);
    for i in 1..prec.len() {
        prec[i] = prec[i].max(prec[i - 1]);
    }
    let area: f64 = (1..rec.len())
        .filter(|&i| rec[i] != rec[i - 1])
        .map(|i| (rec[i] - rec[i - 1]) * prec[i])
        .sum();
    100.0 * area / AUC_MAX_DISTANCE
}

/// Percentage of `distances` strictly below `threshold` (missed instances count as above).
pub fn share_below(distances: &[f64], threshold: f64) -> f64 {
    if distances.is_empty() {
        return 0.0;
    }
    let below = distances.iter().filter(|d| **d < threshold).count();
    100.0 * below as f64 / distances.len() as f64
}

/// Percentage of instances whose distance is below their own threshold (0.1 × diameter).
pub fn share_below_each(pairs: &[(f64, f64)]) -> f64 {
    if pairs.is_empty() {
        return 0.0;
    }
    let below = pairs.iter().filter(|(d, limit)| d < limit).count();
    100.0 * below as f64 / pairs.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ten_instances_at_one_centimetre_give_91() {
        assert!((ycb_auc(&[0.01; 10]) - 91.0).abs() < 1e-9);
    }

    #[test]
    fn perfect_poses_give_100_and_misses_give_0() {
        assert!((ycb_auc(&[0.0; 4]) - 100.0).abs() < 1e-9);
        assert_eq!(ycb_auc(&[f64::INFINITY, f64::NAN, 0.2]), 0.0);
        assert_eq!(ycb_auc(&[]), 0.0);
    }

    #[test]
    fn two_instances_hand_computed() {
        // One at 2 cm, one missed: rec [0, .02, .1], prec [0, .5, .5] → (.02·.5 + .08·.5)/.1 = 50.
        assert!((ycb_auc(&[0.02, f64::INFINITY]) - 50.0).abs() < 1e-9);
        // At 2 cm and 6 cm: (.02·.5 + .04·1 + .04·1)/.1 = 90.
        assert!((ycb_auc(&[0.06, 0.02]) - 90.0).abs() < 1e-9);
    }

    #[test]
    fn auc_equals_mean_of_clipped_complement_for_distinct_distances() {
        // Summation by parts: for sorted distances below 0.1 the area is
        // 0.1 − mean(d) + max(d)/n; check the identity on a spread.
        let d = [0.003, 0.011, 0.027, 0.05, 0.081];
        let n = d.len() as f64;
        let expected: f64 = 100.0
            * d.iter()
                .map(|x| (AUC_MAX_DISTANCE - x) / AUC_MAX_DISTANCE)
                .sum::<f64>()
            / n
            + 100.0 * d[d.len() - 1] / AUC_MAX_DISTANCE / n;
        assert!((ycb_auc(&d) - expected).abs() < 1e-9);
    }

    #[test]
    fn shares_count_strictly_below() {
        assert_eq!(share_below(&[0.01, 0.02, 0.03, f64::INFINITY], 0.02), 25.0);
        assert_eq!(share_below_each(&[(0.01, 0.02), (0.03, 0.02)]), 50.0);
    }
}
