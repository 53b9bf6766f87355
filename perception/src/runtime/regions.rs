//! Geometry's help to the segmentation network, the classic tabletop pipeline: the large
//! planes of the depth image (table, floor, walls) are removed, what stands out of them is
//! split into depth-continuous regions, and each region goes to the object class that the
//! network's labels inside it vote for. A network mask that bleeds onto the background or
//! breaks into pieces becomes the region of the object it found; a region no class claims
//! stays background (an object the model does not know).

use densegrasp_core::config::{at_least_one, positive, Validate};
use densegrasp_core::{FieldError, RgbdFrame};
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::masks::neighbours4;

/// Settings of the region step (`RuntimeConfig::regions`).
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RegionConfig {
    /// Largest planes removed, one after the other.
    pub planes: usize,
    /// A plane is removed only if it holds at least this share of the measured pixels.
    pub plane_min_share: f64,
    /// Points within this distance of a plane belong to it, metres (above depth noise, below
    /// the height of a lying can).
    pub plane_tolerance: f64,
    /// RANSAC hypotheses per plane.
    pub ransac_iterations: usize,
    /// RANSAC scores hypotheses on every k-th pixel in each direction.
    pub sample_step: usize,
    /// Neighbouring pixels belong to one region when their depths differ by less than
    /// `depth_gap` + `depth_gap_per_m` · depth, metres.
    pub depth_gap: f64,
    /// Growth of the allowed depth step with the depth (noise and steps grow with it).
    pub depth_gap_per_m: f64,
    /// Regions smaller than this are ignored, pixels.
    pub min_region_pixels: usize,
    /// A class takes the region holding most of its labels when the region holds at least
    /// this share of the class's labelled pixels that fall in any region…
    pub min_vote_share: f64,
    /// …or when the class labels at least this share of the region's pixels (labels that
    /// also bleed elsewhere do not keep an object from its own region).
    pub min_region_purity: f64,
    /// …and at least this many of them.
    pub min_votes: usize,
    /// Seed of the RANSAC draws.
    pub seed: u64,
}

impl Default for RegionConfig {
    fn default() -> Self {
        Self {
            planes: 3,
            plane_min_share: 0.08,
            plane_tolerance: 0.008,
            ransac_iterations: 150,
            sample_step: 4,
            depth_gap: 0.005,
            depth_gap_per_m: 0.02,
            min_region_pixels: 150,
            min_vote_share: 0.4,
            min_region_purity: 0.5,
            min_votes: 30,
            seed: 1,
        }
    }
}

impl Validate for RegionConfig {
    fn validate(&self) -> Result<(), FieldError> {
        at_least_one("ransac_iterations", self.ransac_iterations)?;
        at_least_one("sample_step", self.sample_step)?;
        at_least_one("min_region_pixels", self.min_region_pixels)?;
        positive("plane_tolerance", self.plane_tolerance)?;
        positive("depth_gap", self.depth_gap)?;
        for (field, v) in [
            ("plane_min_share", self.plane_min_share),
            ("min_vote_share", self.min_vote_share),
            ("min_region_purity", self.min_region_purity),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return Err(FieldError::new(
                    field,
                    format!("must lie in [0, 1], got {v}"),
                ));
            }
        }
        if !(self.depth_gap_per_m.is_finite() && self.depth_gap_per_m >= 0.0) {
            return Err(FieldError::new(
                "depth_gap_per_m",
                format!("must be finite and >= 0, got {}", self.depth_gap_per_m),
            ));
        }
        Ok(())
    }
}

/// A plane n·p = d with unit normal n.
#[derive(Clone, Copy, Debug)]
struct Plane {
    normal: Vector3<f64>,
    offset: f64,
}

impl Plane {
    fn through(a: &Point3<f64>, b: &Point3<f64>, c: &Point3<f64>) -> Option<Self> {
        let normal = (b - a).cross(&(c - a)).try_normalize(1e-12)?;
        Some(Self {
            normal,
            offset: normal.dot(&a.coords),
        })
    }

    fn distance(&self, p: &Point3<f64>) -> f64 {
        (self.normal.dot(&p.coords) - self.offset).abs()
    }
}

/// The label image (0 background, c + 1 class c, `classes` classes) with each class that
/// claims a region replaced by that region; classes that claim none keep their labels.
pub fn refine_labels(
    frame: &RgbdFrame,
    labels: &[u8],
    classes: usize,
    config: &RegionConfig,
) -> Vec<u8> {
    let points = back_projected(frame);
    let mut free: Vec<bool> = points.iter().map(Option::is_some).collect();
    remove_planes(&points, &mut free, frame.width() as usize, config);
    let (region, sizes) = regions(frame, &points, &free, config);
    // votes[r][c]: labels of class c inside region r.
    let mut votes = vec![vec![0usize; classes]; sizes.len()];
    for (r, &l) in region.iter().zip(labels) {
        if let (Some(r), true) = (r, l > 0 && usize::from(l) <= classes) {
            votes[*r as usize][usize::from(l) - 1] += 1;
        }
    }
    let claimed: Vec<Option<usize>> = (0..classes)
        .map(|c| {
            let total: usize = votes.iter().map(|v| v[c]).sum();
            let (best, n) = votes
                .iter()
                .enumerate()
                .filter(|(r, _)| sizes[*r] >= config.min_region_pixels)
                .map(|(r, v)| (r, v[c]))
                .max_by_key(|&(r, n)| (n, std::cmp::Reverse(r)))?;
            let share = n as f64 >= config.min_vote_share * total as f64;
            let purity = n as f64 >= config.min_region_purity * sizes[best] as f64;
            (n >= config.min_votes && (share || purity)).then_some(best)
        })
        .collect();
    let mut out: Vec<u8> = labels
        .iter()
        .map(|&l| match l {
            0 => 0,
            l if claimed.get(usize::from(l) - 1).is_some_and(Option::is_some) => 0,
            l => l,
        })
        .collect();
    // The classes of each claimed region.
    let mut owners: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for (c, r) in claimed.iter().enumerate() {
        if let Some(r) = r {
            owners.entry(*r).or_default().push(c);
        }
    }
    for (r, classes) in owners {
        match classes.as_slice() {
            [one] => {
                for (o, reg) in out.iter_mut().zip(&region) {
                    if *reg == Some(r as u32) {
                        *o = (*one + 1) as u8;
                    }
                }
            }
            // Several objects in one region (touching at the same depth): each pixel goes to
            // the class of the nearest of their labels inside the region.
            many => split_region(
                &mut out,
                &region,
                r as u32,
                labels,
                many,
                frame.width() as usize,
            ),
        }
    }
    out
}

fn back_projected(frame: &RgbdFrame) -> Vec<Option<Point3<f64>>> {
    let w = frame.width() as usize;
    frame
        .depth
        .iter()
        .enumerate()
        .map(|(i, &z)| {
            (z > 0.0 && z.is_finite()).then(|| {
                frame
                    .intrinsics
                    .back_project((i % w) as f64, (i / w) as f64, f64::from(z))
            })
        })
        .collect()
}

/// RANSAC the largest planes, one at a time, and clear their pixels from `free`.
fn remove_planes(
    points: &[Option<Point3<f64>>],
    free: &mut [bool],
    width: usize,
    config: &RegionConfig,
) {
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let step = config.sample_step;
    let measured = free.iter().filter(|f| **f).count();
    for _ in 0..config.planes {
        let sample: Vec<Point3<f64>> = (0..points.len())
            .filter(|i| {
                (i % width).is_multiple_of(step) && (i / width).is_multiple_of(step) && free[*i]
            })
            .filter_map(|i| points[i])
            .collect();
        if sample.len() < 3 {
            return;
        }
        let mut best: Option<(Plane, usize)> = None;
        for _ in 0..config.ransac_iterations {
            let pick = |rng: &mut ChaCha8Rng| sample[rng.random_range(0..sample.len())];
            let (a, b, c) = (pick(&mut rng), pick(&mut rng), pick(&mut rng));
            let Some(plane) = Plane::through(&a, &b, &c) else {
                continue;
            };
            let inliers = sample
                .iter()
                .filter(|p| plane.distance(p) < config.plane_tolerance)
                .count();
            if best.is_none_or(|(_, n)| inliers > n) {
                best = Some((plane, inliers));
            }
        }
        let Some((plane, inliers)) = best else {
            return;
        };
        let share = inliers as f64 * (step * step) as f64 / measured.max(1) as f64;
        if share < config.plane_min_share {
            return;
        }
        for (f, p) in free.iter_mut().zip(points) {
            if let Some(p) = p {
                if plane.distance(p) < config.plane_tolerance {
                    *f = false;
                }
            }
        }
    }
}

/// 4-connected regions of the free pixels whose depth is continuous; each pixel's region
/// index (or `None`) and the regions' sizes.
fn regions(
    frame: &RgbdFrame,
    points: &[Option<Point3<f64>>],
    free: &[bool],
    config: &RegionConfig,
) -> (Vec<Option<u32>>, Vec<usize>) {
    let w = frame.width() as usize;
    let h = frame.height() as usize;
    let mut region = vec![None; free.len()];
    let mut sizes = Vec::new();
    let mut stack = Vec::new();
    let joined = |a: usize, b: usize| {
        let (za, zb) = (f64::from(frame.depth[a]), f64::from(frame.depth[b]));
        (za - zb).abs() < config.depth_gap + config.depth_gap_per_m * za.min(zb)
    };
    for start in 0..free.len() {
        if !free[start] || region[start].is_some() || points[start].is_none() {
            continue;
        }
        let id = sizes.len() as u32;
        region[start] = Some(id);
        stack.push(start);
        let mut size = 0;
        while let Some(p) = stack.pop() {
            size += 1;
            for q in neighbours4(p, w, h) {
                if free[q] && region[q].is_none() && points[q].is_some() && joined(p, q) {
                    region[q] = Some(id);
                    stack.push(q);
                }
            }
        }
        sizes.push(size);
    }
    (region, sizes)
}

/// Gives each pixel of region `r` to the class (of `owners`) of its nearest labelled pixel
/// inside the region: a breadth-first growth from the network's labels of those classes.
fn split_region(
    out: &mut [u8],
    region: &[Option<u32>],
    r: u32,
    labels: &[u8],
    owners: &[usize],
    width: usize,
) {
    let height = out.len() / width;
    let mut queue = std::collections::VecDeque::new();
    let mut owner = vec![0u8; out.len()];
    for (i, &l) in labels.iter().enumerate() {
        if region[i] == Some(r) && l > 0 && owners.contains(&(usize::from(l) - 1)) {
            owner[i] = l;
            queue.push_back(i);
        }
    }
    while let Some(p) = queue.pop_front() {
        for q in neighbours4(p, width, height) {
            if region[q] == Some(r) && owner[q] == 0 {
                owner[q] = owner[p];
                queue.push_back(q);
            }
        }
    }
    for (o, (&reg, &w)) in out.iter_mut().zip(region.iter().zip(&owner)) {
        if reg == Some(r) {
            *o = w;
        }
    }
}

#[cfg(test)]
mod tests {
    use densegrasp_core::CameraIntrinsics;

    use super::*;

    /// A tilted table plane 1 m away with two boxes standing on it, side by side with a gap,
    /// and a third box touching the second at the same depth.
    fn scene() -> (RgbdFrame, Vec<u8>) {
        let cam = CameraIntrinsics::hsr_xtion();
        let (w, h) = (cam.width as usize, cam.height as usize);
        let mut depth = vec![0f32; w * h];
        let mut truth = vec![0u8; w * h];
        for v in 0..h {
            for u in 0..w {
                // The table: the plane z = 1 + 0.5 y, met by the pixel's ray (y/z, 1)·z.
                let table = 1.0 / (1.0 - 0.5 * (v as f64 - cam.cy) / cam.fy);
                // The boxes' fronts face the camera, in front of the table.
                let (z, id) = if (100..160).contains(&u) && (150..260).contains(&v) {
                    (0.85, 1)
                } else if (300..360).contains(&u) && (150..260).contains(&v) {
                    (0.83, 2)
                } else if (360..420).contains(&u) && (150..260).contains(&v) {
                    (0.83, 3)
                } else {
                    (table, 0)
                };
                depth[v * w + u] = z as f32;
                truth[v * w + u] = id;
            }
        }
        let frame = RgbdFrame::new(cam, vec![0; 3 * w * h], depth).unwrap();
        (frame, truth)
    }

    #[test]
    fn regions_replace_bleeding_and_broken_labels() {
        let (frame, truth) = scene();
        let w = frame.width() as usize;
        // The network's view: class 1 bleeds onto the table and misses its lower half, class
        // 2 is two fragments, class 3 touches class 2 at the same depth.
        let mut labels = vec![0u8; truth.len()];
        for (i, l) in labels.iter_mut().enumerate() {
            let (u, v) = (i % w, i / w);
            *l = match truth[i] {
                1 if v < 200 => 1,
                2 if (150..180).contains(&v) || (230..260).contains(&v) => 2,
                3 if (380..420).contains(&u) => 3,
                _ => 0,
            };
            if (40..100).contains(&u) && (150..200).contains(&v) {
                *l = 1; // the bleed onto the table
            }
        }
        let refined = refine_labels(&frame, &labels, 3, &RegionConfig::default());
        for class in 1..=3u8 {
            let want: Vec<bool> = truth.iter().map(|&t| t == class).collect();
            let got: Vec<bool> = refined.iter().map(|&l| l == class).collect();
            let wrong = want.iter().zip(&got).filter(|(a, b)| a != b).count();
            let size = want.iter().filter(|x| **x).count();
            // Class 2 and 3 share a region: split at the nearest label, the boundary may
            // shift by the width of the unlabelled band (20 px of class 3's 60).
            let allowed = if class == 1 { 0 } else { size / 3 };
            assert!(
                wrong <= allowed,
                "class {class}: {wrong} of {size} pixels wrong"
            );
        }
    }

    #[test]
    fn a_region_no_class_claims_stays_background_and_unclaimed_labels_stay() {
        let (frame, truth) = scene();
        // Only a few stray labels on box 1 (below min_votes) and none on boxes 2 and 3.
        let mut labels = vec![0u8; truth.len()];
        let w = frame.width() as usize;
        for v in 200..203 {
            for u in 120..125 {
                labels[v * w + u] = 1;
            }
        }
        let refined = refine_labels(&frame, &labels, 3, &RegionConfig::default());
        assert_eq!(refined, labels);
    }

    #[test]
    fn bad_settings_name_the_field() {
        let config = RegionConfig {
            min_vote_share: 1.5,
            ..RegionConfig::default()
        };
        assert_eq!(config.validate().unwrap_err().field, "min_vote_share");
    }
}
