//! Geometry's help to the segmentation network, the classic tabletop pipeline: the large
//! planes of the depth image (table, floor, walls) are removed, what stands out of them is
//! split into depth-continuous regions, and each region goes to the object class that the
//! network's labels inside it vote for. A network mask that bleeds onto the background or
//! breaks into pieces becomes the region of the object it found; a region no class claims
//! stays background (an object the model does not know). The object-sized regions are also
//! proposals in their own right: the pipeline tries each as every object of its size and lets
//! the depth fit decide, so an object the network does not label on a real frame is still
//! found where the depth shows it.

use densegrasp_core::config::{at_least_one, positive, Validate};
use densegrasp_core::{FieldError, RgbdFrame};
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::depth_fit::centroid;
use super::masks::{largest_component, neighbours4};

/// Settings of the region step (`RuntimeConfig::regions`).
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct RegionConfig {
    /// Largest planes removed, one after the other.
    pub planes: usize,
    /// A plane is removed only if its largest connected patch spans at least this, metres
    /// (`extent`): a table, a floor or a wall, not the face of a box or the lid of a can.
    pub min_plane_extent: f64,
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
    /// Each region also stands for every object whose size it has, and the depth fit decides
    /// which object it is, or none (`PoseEstimator::estimate`; needs the depth fit).
    pub proposals: bool,
    /// The largest regions proposed, at most this many.
    pub max_proposals: usize,
    /// A region is proposed as an object when its extent (twice the 95th percentile of its
    /// points' distances from their centroid) is at least this share of the object's
    /// diameter (occluded objects show less)…
    pub min_extent_ratio: f64,
    /// …and at most this share of it (depth noise and edge pixels widen a region).
    pub max_extent_ratio: f64,
    /// A proposed region is taken as an object only if the network's mean probability of
    /// that object over it is at least this (the network's own masks need no such word).
    pub min_class_probability: f64,
    /// …or at least this where it is the only one of several objects tried on the region that
    /// the depth confirms (the geometry tells the object; the network only must not rule it
    /// out).
    pub min_class_probability_alone: f64,
    /// Any mask is taken as an object only if it shows at least this share of the fitted
    /// model's camera-facing surface (`mask_support`).
    pub min_support: f64,
    /// Any mask is taken as an object only if at most this share of the model, at the fitted
    /// pose, lies more than `surface_margin` behind a removed plane, within the span of its
    /// patch (the pose passes through the table)…
    pub max_share_behind_surfaces: f64,
    /// …metres (above the planes' tolerance and the depth noise).
    pub surface_margin: f64,
    /// Seed of the RANSAC draws.
    pub seed: u64,
}

impl Default for RegionConfig {
    fn default() -> Self {
        Self {
            planes: 5,
            min_plane_extent: 0.35,
            plane_min_share: 0.03,
            plane_tolerance: 0.008,
            ransac_iterations: 150,
            sample_step: 4,
            depth_gap: 0.005,
            depth_gap_per_m: 0.02,
            min_region_pixels: 150,
            min_vote_share: 0.4,
            min_region_purity: 0.5,
            min_votes: 30,
            proposals: true,
            max_proposals: 12,
            min_extent_ratio: 0.3,
            max_extent_ratio: 1.2,
            min_class_probability: 0.2,
            min_class_probability_alone: 0.01,
            min_support: 0.5,
            max_share_behind_surfaces: 0.1,
            surface_margin: 0.015,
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
        positive("min_plane_extent", self.min_plane_extent)?;
        positive("surface_margin", self.surface_margin)?;
        positive("depth_gap", self.depth_gap)?;
        positive("min_extent_ratio", self.min_extent_ratio)?;
        if !(self.max_extent_ratio.is_finite() && self.max_extent_ratio >= self.min_extent_ratio) {
            return Err(FieldError::new(
                "max_extent_ratio",
                format!(
                    "must be finite and >= min_extent_ratio {}, got {}",
                    self.min_extent_ratio, self.max_extent_ratio
                ),
            ));
        }
        for (field, v) in [
            ("plane_min_share", self.plane_min_share),
            ("min_vote_share", self.min_vote_share),
            ("min_region_purity", self.min_region_purity),
            ("min_class_probability", self.min_class_probability),
            (
                "min_class_probability_alone",
                self.min_class_probability_alone,
            ),
            ("min_support", self.min_support),
            ("max_share_behind_surfaces", self.max_share_behind_surfaces),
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

/// A removed plane as a surface things stand on or in front of: its normal towards the
/// camera, and the rectangle (in plane coordinates) that its measured patch spans.
#[derive(Clone, Debug)]
struct Surface {
    normal: Vector3<f64>,
    offset: f64,
    /// Orthonormal in-plane axes.
    axes: [Vector3<f64>; 2],
    /// Per axis, the patch's lowest and highest coordinate.
    bounds: [(f64, f64); 2],
}

impl Surface {
    /// The plane turned to face the camera (at the origin), over the points of its patch.
    fn of(plane: &Plane, patch: &[Point3<f64>]) -> Self {
        let (normal, offset) = if plane.offset < 0.0 {
            (plane.normal, plane.offset)
        } else {
            (-plane.normal, -plane.offset)
        };
        let helper = if normal.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let a = normal.cross(&helper).normalize();
        let axes = [a, normal.cross(&a)];
        let bounds = axes.map(|axis| {
            patch
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    let x = axis.dot(&p.coords);
                    (lo.min(x), hi.max(x))
                })
        });
        Self {
            normal,
            offset,
            axes,
            bounds,
        }
    }

    /// Whether `p` lies more than `margin` behind the surface, within the span of its patch.
    fn behind(&self, p: &Point3<f64>, margin: f64) -> bool {
        self.normal.dot(&p.coords) - self.offset < -margin
            && self
                .axes
                .iter()
                .zip(&self.bounds)
                .all(|(axis, (lo, hi))| (*lo..=*hi).contains(&axis.dot(&p.coords)))
    }
}

/// The depth image split as the tabletop pipeline splits it: the large planes removed, the
/// rest in depth-continuous regions.
pub struct Regions {
    /// Each pixel's region, `None` on a plane or without depth.
    region: Vec<Option<u32>>,
    /// Pixels per region.
    sizes: Vec<usize>,
    /// Per region, twice the 95th percentile of its points' distances from their centroid,
    /// metres: its size, robust to the few edge pixels that bleed onto the background.
    extents: Vec<f64>,
    /// The removed planes.
    surfaces: Vec<Surface>,
    width: usize,
}

/// An object-sized region of the frame, offered as a mask to the pose estimator.
#[derive(Clone, Debug, PartialEq)]
pub struct Proposal {
    /// Row-major on the frame's grid.
    pub mask: Vec<bool>,
    /// Pixels of the mask.
    pub pixels: usize,
    /// See `Regions::extents`, metres.
    pub extent: f64,
}

impl Proposal {
    /// Whether an object of this diameter (metres) could show as this region.
    pub fn could_be(&self, diameter: f64, config: &RegionConfig) -> bool {
        (config.min_extent_ratio * diameter..=config.max_extent_ratio * diameter)
            .contains(&self.extent)
    }
}

impl Regions {
    /// The frame's planes (RANSAC) and regions (4-connected, depth-continuous).
    pub fn of(frame: &RgbdFrame, config: &RegionConfig) -> Self {
        let points = back_projected(frame);
        let mut free: Vec<bool> = points.iter().map(Option::is_some).collect();
        let surfaces = remove_planes(&points, &mut free, frame.width() as usize, config);
        let (region, sizes) = regions(frame, &points, &free, config);
        let extents = extents(&region, &points, sizes.len());
        Self {
            region,
            sizes,
            extents,
            surfaces,
            width: frame.width() as usize,
        }
    }

    /// The share of `points` (camera frame) that lie more than `margin` metres behind a
    /// removed plane, within the span of its patch: an object posed through the table or
    /// behind a wall; 0 without points.
    pub fn share_behind_surfaces(&self, points: &[Point3<f64>], margin: f64) -> f64 {
        let behind = points
            .iter()
            .filter(|p| self.surfaces.iter().any(|s| s.behind(p, margin)))
            .count();
        behind as f64 / points.len().max(1) as f64
    }

    /// The regions of at least `min_region_pixels`, largest first (the first region among
    /// equals), at most `max_proposals` of them.
    pub fn proposals(&self, config: &RegionConfig) -> Vec<Proposal> {
        let mut order: Vec<usize> = (0..self.sizes.len())
            .filter(|&r| self.sizes[r] >= config.min_region_pixels)
            .collect();
        order.sort_by_key(|&r| (std::cmp::Reverse(self.sizes[r]), r));
        order
            .into_iter()
            .take(config.max_proposals)
            .map(|r| Proposal {
                mask: self.region.iter().map(|&x| x == Some(r as u32)).collect(),
                pixels: self.sizes[r],
                extent: self.extents[r],
            })
            .collect()
    }

    /// The label image (0 background, c + 1 class c, `classes` classes) with each class that
    /// claims a region replaced by that region; classes that claim none keep their labels.
    pub fn refine_labels(&self, labels: &[u8], classes: usize, config: &RegionConfig) -> Vec<u8> {
        let (region, sizes) = (&self.region, &self.sizes);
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
                    for (o, reg) in out.iter_mut().zip(region) {
                        if *reg == Some(r as u32) {
                            *o = (*one + 1) as u8;
                        }
                    }
                }
                // Several objects in one region (touching at the same depth): each pixel goes
                // to the class of the nearest of their labels inside the region.
                many => split_region(&mut out, region, r as u32, labels, many, self.width),
            }
        }
        out
    }
}

/// Per region, `extent` of its points.
fn extents(region: &[Option<u32>], points: &[Option<Point3<f64>>], count: usize) -> Vec<f64> {
    let mut members: Vec<Vec<Point3<f64>>> = vec![Vec::new(); count];
    for (r, p) in region.iter().zip(points) {
        if let (Some(r), Some(p)) = (r, p) {
            members[*r as usize].push(*p);
        }
    }
    members.iter().map(|m| extent(m)).collect()
}

/// Twice the 95th percentile of the points' distances from their centroid, metres: a size
/// robust to the few edge pixels that bleed onto the background; 0 without points.
fn extent(points: &[Point3<f64>]) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let centre = centroid(points);
    let mut d: Vec<f64> = points.iter().map(|p| (p - centre).norm()).collect();
    d.sort_by(f64::total_cmp);
    2.0 * d[(d.len() - 1) * 95 / 100]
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

/// RANSAC the largest planes, one at a time, clear their pixels from `free` and return them.
/// A plane whose largest connected patch is smaller than `min_plane_extent` is an object's
/// face (a box side, a can's lid), not a support or a wall: it stays, and later draws skip it.
fn remove_planes(
    points: &[Option<Point3<f64>>],
    free: &mut [bool],
    width: usize,
    config: &RegionConfig,
) -> Vec<Surface> {
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let step = config.sample_step;
    let measured = free.iter().filter(|f| **f).count();
    let mut faces = vec![false; free.len()];
    let mut surfaces = Vec::new();
    for _ in 0..2 * config.planes {
        if surfaces.len() == config.planes {
            break;
        }
        let sample: Vec<Point3<f64>> = (0..points.len())
            .filter(|i| {
                (i % width).is_multiple_of(step)
                    && (i / width).is_multiple_of(step)
                    && free[*i]
                    && !faces[*i]
            })
            .filter_map(|i| points[i])
            .collect();
        if sample.len() < 3 {
            break;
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
            break;
        };
        let share = inliers as f64 * (step * step) as f64 / measured.max(1) as f64;
        if share < config.plane_min_share {
            break;
        }
        let on_plane: Vec<bool> = points
            .iter()
            .zip(free.iter())
            .map(|(p, &f)| f && p.is_some_and(|p| plane.distance(&p) < config.plane_tolerance))
            .collect();
        let patch: Vec<Point3<f64>> = largest_component(&on_plane, width)
            .map(|(patch, _)| {
                patch
                    .iter()
                    .zip(points)
                    .filter_map(|(&m, p)| p.filter(|_| m))
                    .collect()
            })
            .unwrap_or_default();
        let support = extent(&patch) >= config.min_plane_extent;
        tracing::debug!(
            normal = ?plane.normal.as_slice(),
            offset = plane.offset,
            inliers,
            patch = patch.len(),
            extent = extent(&patch),
            removed = support,
            "plane"
        );
        if support {
            surfaces.push(Surface::of(&plane, &patch));
        }
        for (i, _) in on_plane.iter().enumerate().filter(|(_, on)| **on) {
            if support {
                free[i] = false;
            } else {
                faces[i] = true;
            }
        }
    }
    surfaces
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
        let config = RegionConfig::default();
        let refined = Regions::of(&frame, &config).refine_labels(&labels, 3, &config);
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
        let config = RegionConfig::default();
        let refined = Regions::of(&frame, &config).refine_labels(&labels, 3, &config);
        assert_eq!(refined, labels);
    }

    #[test]
    fn a_large_box_face_is_a_region_not_a_plane_and_the_table_is_a_surface() {
        // The tilted table, and a box 0.6 m away whose face fills 150 × 150 px (about 4 % of
        // the image, above plane_min_share, but 17 cm across: an object's face).
        let cam = CameraIntrinsics::hsr_xtion();
        let (w, h) = (cam.width as usize, cam.height as usize);
        let table_at = |v: usize| 1.0 / (1.0 - 0.5 * (v as f64 - cam.cy) / cam.fy);
        let mut depth = vec![0f32; w * h];
        for v in 0..h {
            for u in 0..w {
                let face = (250..400).contains(&u) && (100..250).contains(&v);
                depth[v * w + u] = if face { 0.6 } else { table_at(v) as f32 };
            }
        }
        let frame = RgbdFrame::new(cam, vec![0; 3 * w * h], depth).unwrap();
        let config = RegionConfig::default();
        let regions = Regions::of(&frame, &config);
        let proposals = regions.proposals(&config);
        assert_eq!(proposals.len(), 1, "the box face alone stands out");
        assert_eq!(proposals[0].pixels, 150 * 150);
        let across = 2.0 * 75.0 * 0.6 / cam.fx;
        assert!(
            (proposals[0].extent - across).abs() < 0.25 * across,
            "extent {} m, the face is {across} m across",
            proposals[0].extent
        );
        // Points on the table's camera side count as in front; 3 cm through it, behind.
        let on_table = cam.back_project(100.0, 400.0, table_at(400));
        // The table z = 1 + 0.5 y: its normal towards the camera.
        let normal = Vector3::new(0.0, 0.5, -1.0).normalize();
        let above = on_table + normal * 0.03;
        let below = on_table - normal * 0.03;
        assert_eq!(regions.share_behind_surfaces(&[above], 0.015), 0.0);
        assert_eq!(regions.share_behind_surfaces(&[below], 0.015), 1.0);
        assert_eq!(regions.share_behind_surfaces(&[above, below], 0.015), 0.5);
        // Beyond the span of the table's patch the plane says nothing.
        let far_aside = below + Vector3::new(5.0, 0.0, 0.0);
        assert_eq!(regions.share_behind_surfaces(&[far_aside], 0.015), 0.0);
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
