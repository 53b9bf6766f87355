//! The segmentation network's output on one frame as class probabilities: the mean
//! probability of each class over a mask is the network's say on which object a depth region
//! shows, even where no pixel of it has the object's label.

use crate::runtime::preprocess::nearest;

/// Softmax of the segmentation logits [classes, h, w] (class 0 the background), read at full
/// resolution by nearest neighbour.
pub struct ClassScores {
    probabilities: Vec<f32>,
    classes: usize,
    h: usize,
    w: usize,
    width: usize,
    height: usize,
}

impl ClassScores {
    /// From logits [classes, h, w] of a `width` × `height` frame.
    pub fn from_logits(
        logits: &[f32],
        classes: usize,
        (h, w): (usize, usize),
        (width, height): (usize, usize),
    ) -> Self {
        let mut probabilities = vec![0.0f32; logits.len()];
        for p in 0..h * w {
            let max = (0..classes)
                .map(|c| logits[c * h * w + p])
                .fold(f32::NEG_INFINITY, f32::max);
            let sum: f32 = (0..classes)
                .map(|c| (logits[c * h * w + p] - max).exp())
                .sum();
            for c in 0..classes {
                probabilities[c * h * w + p] = (logits[c * h * w + p] - max).exp() / sum;
            }
        }
        Self {
            probabilities,
            classes,
            h,
            w,
            width,
            height,
        }
    }

    /// The low-resolution pixel that full-resolution pixel `i` reads.
    fn low(&self, i: usize) -> usize {
        let (u, v) = (i % self.width, i / self.width);
        nearest(v, self.h, self.height) * self.w + nearest(u, self.w, self.width)
    }

    /// The mean probability of each object class (background left out: entry c is class
    /// c + 1) over the pixels of `mask` (row-major, full resolution); zeros for an empty mask.
    pub fn mean_over(&self, mask: &[bool]) -> Vec<f64> {
        let plane = self.h * self.w;
        let mut sums = vec![0.0f64; self.classes - 1];
        let mut n = 0usize;
        for (i, _) in mask.iter().enumerate().filter(|(_, m)| **m) {
            let p = self.low(i);
            for (c, s) in sums.iter_mut().enumerate() {
                *s += f64::from(self.probabilities[(c + 1) * plane + p]);
            }
            n += 1;
        }
        sums.iter().map(|s| s / n.max(1) as f64).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn region_means_are_of_the_softmax_read_by_nearest_neighbour() {
        // Two classes on a 1 × 2 grid read by a 2 × 4 frame: pixel 0 favours class 1 by
        // ln 3 (p = 3/4), pixel 1 the background.
        let logits = [0.0, 1.0, 3f32.ln(), 0.0];
        let scores = ClassScores::from_logits(&logits, 2, (1, 2), (4, 2));
        let left: Vec<bool> = (0..8).map(|i| i % 4 < 2).collect();
        assert!((scores.mean_over(&left)[0] - 0.75).abs() < 1e-6);
        let all = vec![true; 8];
        let e = std::f64::consts::E;
        let right = 1.0 / (1.0 + e);
        assert!((scores.mean_over(&all)[0] - (0.75 + right) / 2.0).abs() < 1e-6);
        assert_eq!(scores.mean_over(&[false; 8]), vec![0.0]);
    }
}
