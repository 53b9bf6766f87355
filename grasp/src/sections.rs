//! Closing axes from local cross-sections of long objects.
//!
//! The paper's rule reads the narrow dimension off the whole object's box. For a curved
//! object (a banana) that box measures the arc, not the body: its middle axis spans the bend,
//! wider than the body, and its narrowest may stand vertical, under which no finger fits. A
//! section reads the dimensions off the body where the fingers go instead. At a position
//! along the box's long axis, the surface samples in a slab there give the local tangent
//! (the line through the centroids of thin slices of the slab, which lie on the body's
//! centreline however the slab cuts it); across that tangent, a slab through the centroid
//! gives the cross-section, its narrowest direction and the one across it (and, last, every
//! direction across the tangent). The planner tries these after the whole-object tiers, so
//! the objects the rule grasps keep their grasps.
//!
//! Pure geometry in the model frame, computed once per model. A slab is assumed to cut the
//! body once: true for arcs up to half a turn, not for a U whose arms both cross it.

use densegrasp_core::Mesh;
use nalgebra::{Matrix3, Point3, Unit, UnitQuaternion, Vector3};

use crate::closing::{any_perpendicular, rolls_across};
use crate::config::CandidateConfig;
use crate::model::PreparedModel;
use crate::obb::{projection_range, range};

/// Slices of the slab whose centroids give the tangent.
const TANGENT_SLICES: usize = 4;
/// Rounds of (tangent, slab across the tangent): the first slab is across the box's long
/// axis, the second across the first estimate of the tangent.
const TANGENT_ROUNDS: usize = 2;
/// Fewest samples in a slab that make a section (fewer: the position is off the body).
const MIN_SLAB_SAMPLES: usize = 16;
/// Most grid divisions of one triangle's edge (a huge triangle is sampled no finer).
const MAX_GRID_DIVISIONS: usize = 400;
/// Directions across the tangent searched for the narrowest width, over half a turn.
const NARROW_SEARCH_STEPS: usize = 180;
/// Grasp positions along the long axis closer than this are the same, metres.
const COINCIDENT: f64 = 1e-3;

/// Which directions across a section's tangent the fingers close along.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SectionAxis {
    /// The cross-section's narrowest direction (the paper's rule, locally).
    Narrow,
    /// Across the tangent and the narrowest direction.
    Across,
    /// Every direction across the tangent, rolled over half a turn from the most horizontal
    /// one: a near-round body (a banana) has no narrowest direction worth the name, and the
    /// one the search finds may be tilted so that a finger meets the table, where a level
    /// closing fits.
    Around,
}

impl SectionAxis {
    /// The section tiers in the order the planner tries them.
    pub const ALL: [Self; 3] = [Self::Narrow, Self::Across, Self::Around];
}

/// The body of a model around one position along its long axis (model frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Section {
    /// Centroid of the cross-section's samples: the grasp centre along the tangent.
    pub centroid: Point3<f64>,
    /// The body's direction there.
    pub tangent: Unit<Vector3<f64>>,
    /// The narrowest direction across the tangent.
    pub narrow: Unit<Vector3<f64>>,
    /// `tangent × narrow`: the cross-section's other direction.
    pub across: Unit<Vector3<f64>>,
    /// The surface samples in the slab across the tangent through the centroid.
    pub points: Vec<Point3<f64>>,
}

impl Section {
    /// The closing directions of `axis` (model frame, unit) for a model turned by `rotation`
    /// (model to world); `Around` gives `roll_steps` of them.
    pub fn directions(
        &self,
        axis: SectionAxis,
        rotation: &UnitQuaternion<f64>,
        roll_steps: usize,
    ) -> Vec<Vector3<f64>> {
        match axis {
            SectionAxis::Narrow => vec![self.narrow.into_inner()],
            SectionAxis::Across => vec![self.across.into_inner()],
            SectionAxis::Around => rolls_across(&self.tangent, rotation, roll_steps),
        }
    }

    /// (min, max) of the cross-section's samples projected on a model-frame direction.
    pub fn range_along(&self, dir: &Vector3<f64>) -> (f64, f64) {
        projection_range(&self.points, dir)
    }

    /// The cross-section's width along a model-frame unit direction, metres.
    pub fn width_along(&self, dir: &Vector3<f64>) -> f64 {
        let (lo, hi) = self.range_along(dir);
        hi - lo
    }
}

/// The sections of `model` at the grasp positions along its box's long axis (the
/// candidates' `long_axis_offsets`, and the centre of mass when `through_centre_of_mass`);
/// empty when `local_sections.enabled` is off. A position is dropped where its slab holds
/// too few samples or the object is not `min_elongation` times longer than the section's
/// wider side.
pub fn local_sections(model: &PreparedModel, config: &CandidateConfig) -> Vec<Section> {
    let settings = &config.local_sections;
    if !settings.enabled {
        return Vec::new();
    }
    let samples = surface_grid(&model.model.mesh, settings.sample_spacing);
    let long = longest_box_axis(model);
    let (lo, hi) = range(samples.iter().map(|s| s.point.coords.dot(&long)));
    let length = hi - lo;
    let half_slab = settings.slab_half_width * length;
    let mut positions: Vec<f64> = config
        .long_axis_offsets
        .iter()
        .map(|f| 0.5 * (lo + hi) + f * 0.5 * length)
        .collect();
    let com = model.centre_of_mass.coords.dot(&long);
    if config.through_centre_of_mass && positions.iter().all(|s| (s - com).abs() > COINCIDENT) {
        positions.push(com);
    }
    positions
        .into_iter()
        .filter_map(|s| section_at(&samples, &long, s, half_slab))
        .filter(|section| {
            let wider = section.width_along(&section.across);
            length >= settings.min_elongation * wider
        })
        .collect()
}

/// The longest axis of the model's box (model frame, unit).
fn longest_box_axis(model: &PreparedModel) -> Vector3<f64> {
    (0..3)
        .map(|k| model.box_axes.matrix().column(k).into_owned())
        .map(|d| {
            let (lo, hi) = model.extent_along(&d);
            (hi - lo, d)
        })
        .fold((f64::NEG_INFINITY, Vector3::x()), |best, v| {
            if v.0 > best.0 {
                v
            } else {
                best
            }
        })
        .1
}

/// A point of the surface standing for the patch of `area` around it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Sample {
    point: Point3<f64>,
    area: f64,
}

/// The surface of `mesh` as the centres of a regular grid of cells on each triangle, no cell
/// edge longer than about `spacing`, each weighted by its area: deterministic, and even over
/// the surface however unevenly the mesh's vertices are spread.
fn surface_grid(mesh: &Mesh, spacing: f64) -> Vec<Sample> {
    let mut samples = Vec::new();
    for t in 0..mesh.triangles.len() {
        let [a, b, c] = mesh.triangle(t);
        let (ab, ac) = (b - a, c - a);
        let area = 0.5 * ab.cross(&ac).norm();
        if area.is_nan() || area <= 0.0 {
            continue;
        }
        let longest = ab.norm().max(ac.norm()).max((c - b).norm());
        let n = ((longest / spacing).ceil() as usize).clamp(1, MAX_GRID_DIVISIONS);
        let cell = area / (n * n) as f64;
        let at = |u: f64, v: f64| a + ab * (u / n as f64) + ac * (v / n as f64);
        for i in 0..n {
            for j in 0..n - i {
                let (u, v) = (i as f64, j as f64);
                samples.push(Sample {
                    point: at(u + 1.0 / 3.0, v + 1.0 / 3.0),
                    area: cell,
                });
                if i + j + 1 < n {
                    samples.push(Sample {
                        point: at(u + 2.0 / 3.0, v + 2.0 / 3.0),
                        area: cell,
                    });
                }
            }
        }
    }
    samples
}

/// The section of `samples` at `position` along `long`, slabs `half_slab` thick either side.
fn section_at(
    samples: &[Sample],
    long: &Vector3<f64>,
    position: f64,
    half_slab: f64,
) -> Option<Section> {
    let mut tangent = *long;
    // The first slab: across the long axis at the position.
    let mut slab: Vec<Sample> = samples
        .iter()
        .filter(|s| (s.point.coords.dot(long) - position).abs() <= half_slab)
        .copied()
        .collect();
    for _ in 0..TANGENT_ROUNDS {
        let centre = centroid(&slab)?;
        tangent = slice_line(&slab, &centre, &tangent, half_slab).unwrap_or(tangent);
        slab = samples
            .iter()
            .filter(|s| (s.point - centre).dot(&tangent).abs() <= half_slab)
            .copied()
            .collect();
    }
    let centroid = centroid(&slab)?;
    let points: Vec<Point3<f64>> = slab.iter().map(|s| s.point).collect();
    let tangent = Unit::new_normalize(tangent);
    let narrow = narrowest_across(&points, &tangent);
    let across = Unit::new_normalize(tangent.cross(&narrow));
    Some(Section {
        centroid,
        tangent,
        narrow,
        across,
        points,
    })
}

/// The area-weighted centroid of `samples`; None when they are too few to be a section.
fn centroid(samples: &[Sample]) -> Option<Point3<f64>> {
    if samples.len() < MIN_SLAB_SAMPLES {
        return None;
    }
    let area: f64 = samples.iter().map(|s| s.area).sum();
    let moment: Vector3<f64> = samples.iter().map(|s| s.point.coords * s.area).sum();
    (area > 0.0).then(|| Point3::from(moment / area))
}

/// The principal direction of the centroids of `TANGENT_SLICES` slices of `slab` along
/// `direction` (within ±`half_slab` of `centre`), turned to point along `direction`; None
/// when fewer than two slices hold samples.
fn slice_line(
    slab: &[Sample],
    centre: &Point3<f64>,
    direction: &Vector3<f64>,
    half_slab: f64,
) -> Option<Vector3<f64>> {
    let mut sums = [(Vector3::zeros(), 0.0); TANGENT_SLICES];
    for s in slab {
        let t = ((s.point - centre).dot(direction) + half_slab) / (2.0 * half_slab);
        let k = ((t * TANGENT_SLICES as f64).floor().max(0.0) as usize).min(TANGENT_SLICES - 1);
        sums[k].0 += s.point.coords * s.area;
        sums[k].1 += s.area;
    }
    let centroids: Vec<Vector3<f64>> = sums
        .iter()
        .filter(|(_, area)| *area > 0.0)
        .map(|(moment, area)| moment / *area)
        .collect();
    if centroids.len() < 2 {
        return None;
    }
    let mean = centroids.iter().sum::<Vector3<f64>>() / centroids.len() as f64;
    let scatter = centroids
        .iter()
        .map(|c| (c - mean) * (c - mean).transpose())
        .sum::<Matrix3<f64>>();
    let eigen = scatter.symmetric_eigen();
    let largest = eigen.eigenvalues.imax();
    let line = eigen.eigenvectors.column(largest).into_owned();
    let line = line.try_normalize(1e-12)?;
    Some(if line.dot(direction) < 0.0 {
        -line
    } else {
        line
    })
}

/// The direction across `tangent` along which `points` are narrowest.
fn narrowest_across(points: &[Point3<f64>], tangent: &Unit<Vector3<f64>>) -> Unit<Vector3<f64>> {
    let first = any_perpendicular(tangent);
    let second = tangent.cross(&first);
    let (_, narrowest) = (0..NARROW_SEARCH_STEPS)
        .map(|k| {
            let phi = std::f64::consts::PI * k as f64 / NARROW_SEARCH_STEPS as f64;
            let d = first * phi.cos() + second * phi.sin();
            let (lo, hi) = projection_range(points, &d);
            (hi - lo, d)
        })
        .fold(
            (f64::INFINITY, first),
            |best, v| {
                if v.0 < best.0 {
                    v
                } else {
                    best
                }
            },
        );
    Unit::new_normalize(narrowest)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, TAU};

    use densegrasp_core::{ObjectModel, Symmetry};

    use super::*;

    /// A closed tube of elliptic cross-section (semi-axes `radial` in the bend plane, `up`
    /// along z) around an arc of radius `bend` in the x-y plane, ±`half_angle` about +x... the
    /// arc's apex at the origin, bending towards +y: a torus cut to an arc when the axes agree.
    fn bent_tube(bend: f64, half_angle: f64, radial: f64, up: f64) -> Mesh {
        let (rings, around) = (60, 32);
        let mut positions = Vec::new();
        for i in 0..=rings {
            let a = -half_angle + 2.0 * half_angle * i as f64 / rings as f64;
            let centre = Point3::new(bend * a.sin(), bend * (1.0 - a.cos()), 0.0);
            // u × z = tangent keeps the triangles facing outward.
            let u = Vector3::new(-a.sin(), a.cos(), 0.0);
            for k in 0..around {
                let phi = TAU * k as f64 / around as f64;
                positions.push(centre + u * (radial * phi.cos()) + Vector3::z() * (up * phi.sin()));
            }
        }
        let idx = |r: usize, k: usize| (r * around + k % around) as u32;
        let mut triangles = Vec::new();
        for r in 0..rings {
            for k in 0..around {
                triangles.push([idx(r, k), idx(r, k + 1), idx(r + 1, k + 1)]);
                triangles.push([idx(r, k), idx(r + 1, k + 1), idx(r + 1, k)]);
            }
        }
        let start = positions.len() as u32;
        let end_centre = |a: f64| Point3::new(bend * a.sin(), bend * (1.0 - a.cos()), 0.0);
        positions.push(end_centre(-half_angle));
        positions.push(end_centre(half_angle));
        for k in 0..around {
            triangles.push([start, idx(0, k + 1), idx(0, k)]);
            triangles.push([start + 1, idx(rings, k), idx(rings, k + 1)]);
        }
        Mesh::uniform(positions, triangles, [200, 200, 0])
    }

    fn prepared(mesh: Mesh) -> PreparedModel {
        let model = ObjectModel::from_mesh(1, "tube", mesh, Symmetry::none(), 0.1, 50, 1)
            .expect("valid test mesh");
        PreparedModel::new(model).expect("test model prepares")
    }

    /// The arc angle of the centreline point nearest to `p` (model frame), and the distance.
    fn nearest_on_arc(bend: f64, half_angle: f64, p: &Point3<f64>) -> (f64, f64) {
        (0..=2000)
            .map(|i| -half_angle + 2.0 * half_angle * i as f64 / 2000.0)
            .map(|a| {
                let c = Point3::new(bend * a.sin(), bend * (1.0 - a.cos()), 0.0);
                (a, (p - c).norm())
            })
            .fold((0.0, f64::INFINITY), |b, v| if v.1 < b.1 { v } else { b })
    }

    #[test]
    fn sections_of_a_bent_tube_follow_its_centreline_and_find_its_narrow_side() {
        // Elliptic, 24 mm tall, 40 mm across in the bend plane; bent along 160° of a 12 cm
        // radius, so that its box spans the bend (about 276 × 116 × 24 mm).
        let (bend, half_angle, radial, up) = (0.12, 80_f64.to_radians(), 0.02, 0.012);
        let model = prepared(bent_tube(bend, half_angle, radial, up));
        let config = CandidateConfig::default();
        let sections = local_sections(&model, &config);
        // Offsets 0 and ±0.3; the centre of mass lies at the apex's position along the chord.
        assert_eq!(sections.len(), 3, "{sections:?}");
        for s in &sections {
            let (a, off_centreline) = nearest_on_arc(bend, half_angle, &s.centroid);
            assert!(off_centreline < 0.002, "centroid {off_centreline} m off");
            let tangent = Vector3::new(a.cos(), a.sin(), 0.0);
            let angle = s.tangent.dot(&tangent).abs().min(1.0).acos();
            assert!(angle < 2_f64.to_radians(), "tangent {angle} rad off at {a}");
            // The narrow side is vertical and as wide as the tube is tall.
            assert!(
                s.narrow.z.abs() > 2_f64.to_radians().cos(),
                "{:?}",
                s.narrow
            );
            let narrow = s.width_along(&s.narrow);
            assert!((narrow - 2.0 * up).abs() < 0.001, "narrow width {narrow}");
            // Across: the tube's width in the bend plane, plus what the slab's own bend adds:
            // from the outer side at the centroid to the inner side at the slab's faces,
            // (R + a) − √((R − a)² − h²) (about 44 mm here).
            let h =
                config.local_sections.slab_half_width * 2.0 * (bend + radial) * half_angle.sin();
            let widest = (bend + radial) - ((bend - radial).powi(2) - h * h).sqrt();
            let across = s.width_along(&s.across);
            assert!(
                across > 2.0 * radial - 0.001 && across < widest + 0.001,
                "across width {across}, at most {widest}"
            );
            assert!(s.across.z.abs() < 0.05);
        }
        // One section at each end of the offsets, one at the apex.
        let mut angles: Vec<f64> = sections
            .iter()
            .map(|s| nearest_on_arc(bend, half_angle, &s.centroid).0)
            .collect();
        angles.sort_by(f64::total_cmp);
        assert!(
            angles[0] < -0.2 && angles[1].abs() < 0.02 && angles[2] > 0.2,
            "{angles:?}"
        );
    }

    #[test]
    fn sections_of_a_straight_box_are_its_box_axes() {
        let size = Vector3::new(0.04, 0.06, 0.2);
        let model = prepared(Mesh::cuboid(Point3::origin(), size, [9, 9, 9]));
        let sections = local_sections(&model, &CandidateConfig::default());
        assert_eq!(sections.len(), 3);
        for s in &sections {
            assert!(s.tangent.z.abs() > 1.0 - 1e-6, "{:?}", s.tangent);
            assert!(s.narrow.x.abs() > 1.0 - 1e-6, "{:?}", s.narrow);
            assert!(s.across.y.abs() > 1.0 - 1e-6, "{:?}", s.across);
            assert!((s.width_along(&s.narrow) - size.x).abs() < 1e-3);
            assert!((s.width_along(&s.across) - size.y).abs() < 1e-3);
            assert!(s.centroid.x.abs() < 1e-3 && s.centroid.y.abs() < 1e-3);
        }
    }

    #[test]
    fn squat_objects_and_a_disabled_config_get_no_sections() {
        let cube = prepared(Mesh::cuboid(
            Point3::origin(),
            Vector3::new(0.06, 0.07, 0.08),
            [9, 9, 9],
        ));
        assert!(local_sections(&cube, &CandidateConfig::default()).is_empty());
        let tube = prepared(bent_tube(0.12, 1.0, 0.02, 0.012));
        let mut config = CandidateConfig::default();
        assert!(!local_sections(&tube, &config).is_empty());
        config.local_sections.enabled = false;
        assert!(local_sections(&tube, &config).is_empty());
    }

    #[test]
    fn around_rolls_start_level() {
        let model = prepared(bent_tube(0.12, 1.0, 0.02, 0.012));
        let sections = local_sections(&model, &CandidateConfig::default());
        // The tube stood on one end of its chord: the rolls still start level in the world.
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), FRAC_PI_2 * 0.7);
        for s in &sections {
            let rolls = s.directions(SectionAxis::Around, &rotation, 12);
            assert_eq!(rolls.len(), 12);
            assert!((rotation * rolls[0]).z.abs() < 1e-9);
            for d in &rolls {
                assert!(d.dot(&s.tangent).abs() < 1e-9);
            }
            assert_eq!(
                s.directions(SectionAxis::Narrow, &rotation, 12),
                vec![s.narrow.into_inner()]
            );
        }
    }
}
