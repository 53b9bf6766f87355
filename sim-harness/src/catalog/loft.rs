//! Closed meshes lofted through a stack of cross-section rings.
//!
//! Every procedural object of the catalog is a loft: rings of equal vertex count, capped by a
//! pole vertex at each end, so the surface is closed by construction. Two consecutive rings at
//! exactly the same positions mark a colour seam: no strip joins them (it would have no
//! area), and welding by position (`Mesh::check_watertight`) still sees one closed surface.

use densegrasp_core::Mesh;
use nalgebra::{Point3, Vector3};

/// One cross-section: a closed loop of points with a colour per point.
#[derive(Clone, Debug)]
pub struct Ring {
    /// The loop's points in order, in the mesh's frame and unit.
    pub points: Vec<Point3<f64>>,
    /// Colour of each point (same length as `points`), 8-bit RGB.
    pub colors: Vec<[u8; 3]>,
}

impl Ring {
    /// A ring of `n` points `shape(θ)` for θ = 2πk/n, each coloured by `color(θ, point)`.
    pub fn sampled(
        n: usize,
        shape: impl Fn(f64) -> Point3<f64>,
        color: impl Fn(f64, &Point3<f64>) -> [u8; 3],
    ) -> Self {
        let angles: Vec<f64> = (0..n)
            .map(|k| std::f64::consts::TAU * k as f64 / n as f64)
            .collect();
        let points: Vec<Point3<f64>> = angles.iter().map(|&t| shape(t)).collect();
        let colors = angles
            .iter()
            .zip(&points)
            .map(|(&t, p)| color(t, p))
            .collect();
        Self { points, colors }
    }

    /// The same positions in another colour (the start of a new colour band).
    pub fn recoloured(&self, color: impl Fn(usize) -> [u8; 3]) -> Self {
        Self {
            points: self.points.clone(),
            colors: (0..self.points.len()).map(color).collect(),
        }
    }
}

/// Builds the closed mesh through `rings`, from the pole `start` to the pole `end`.
///
/// The triangles face outward whichever way the rings wind: the orientation is chosen so that
/// the enclosed volume is positive.
pub fn loft(start: (Point3<f64>, [u8; 3]), rings: &[Ring], end: (Point3<f64>, [u8; 3])) -> Mesh {
    let n = rings[0].points.len();
    assert!(
        rings
            .iter()
            .all(|r| r.points.len() == n && r.colors.len() == n),
        "loft rings must all have the same number of points"
    );
    let mut positions = vec![start.0];
    let mut colors = vec![start.1];
    for ring in rings {
        positions.extend_from_slice(&ring.points);
        colors.extend_from_slice(&ring.colors);
    }
    positions.push(end.0);
    colors.push(end.1);
    let end_index = (positions.len() - 1) as u32;
    let ring_vertex = |r: usize, k: usize| (1 + r * n + k % n) as u32;

    let mut triangles = Vec::with_capacity(2 * n * rings.len());
    for k in 0..n {
        triangles.push([0, ring_vertex(0, k + 1), ring_vertex(0, k)]);
    }
    for r in 0..rings.len() - 1 {
        if rings[r].points == rings[r + 1].points {
            continue;
        }
        for k in 0..n {
            let (a0, a1) = (ring_vertex(r, k), ring_vertex(r, k + 1));
            let (b0, b1) = (ring_vertex(r + 1, k), ring_vertex(r + 1, k + 1));
            triangles.push([a0, a1, b1]);
            triangles.push([a0, b1, b0]);
        }
    }
    let last = rings.len() - 1;
    for k in 0..n {
        triangles.push([end_index, ring_vertex(last, k), ring_vertex(last, k + 1)]);
    }
    let mut mesh = Mesh {
        positions,
        triangles,
        colors: Some(colors),
        uvs: None,
        texture: None,
    };
    if mesh.volume() < 0.0 {
        for t in &mut mesh.triangles {
            t.swap(1, 2);
        }
    }
    mesh
}

/// A superellipse cross-section |x−cx|^e/a^e + |y|^e/b^e = 1 at height `z` (any length unit).
#[derive(Clone, Copy, Debug)]
pub struct Station {
    /// Height of the section along z.
    pub z: f64,
    /// x of the section's centre (its y centre is 0).
    pub cx: f64,
    /// Half-width along x.
    pub a: f64,
    /// Half-width along y.
    pub b: f64,
    /// 2 is an ellipse; larger values square the corners.
    pub exponent: f64,
}

impl Station {
    /// A circle of radius `r` about the z axis at height `z`.
    pub fn circle(z: f64, r: f64) -> Self {
        Self::ellipse(z, r, r)
    }

    /// An ellipse about the z axis at height `z`, half-widths `a` along x and `b` along y.
    pub fn ellipse(z: f64, a: f64, b: f64) -> Self {
        Self {
            z,
            cx: 0.0,
            a,
            b,
            exponent: 2.0,
        }
    }

    fn point(&self, theta: f64) -> Point3<f64> {
        let signed_power = |c: f64| c.signum() * c.abs().powf(2.0 / self.exponent);
        Point3::new(
            self.cx + self.a * signed_power(theta.cos()),
            self.b * signed_power(theta.sin()),
            self.z,
        )
    }
}

/// A solid stacked along +z through `stations` (increasing z), flat-capped at both ends and
/// painted by `paint(z, θ, point)`. At each height in `seams` the ring is doubled, painted
/// just below and just above, so colour bands there have a sharp edge.
pub fn stack_along_z(
    n: usize,
    stations: &[Station],
    seams: &[f64],
    paint: impl Fn(f64, f64, &Point3<f64>) -> [u8; 3],
) -> Mesh {
    const SEAM_EPS: f64 = 1e-9;
    let mut rings = Vec::new();
    for s in stations {
        let ring_painted_at = |z: f64| Ring::sampled(n, |t| s.point(t), |t, p| paint(z, t, p));
        if seams.contains(&s.z) {
            let below = ring_painted_at(s.z - SEAM_EPS);
            let above = ring_painted_at(s.z + SEAM_EPS);
            rings.push(below);
            rings.push(above);
        } else {
            rings.push(ring_painted_at(s.z));
        }
    }
    let pole = |s: &Station, z: f64| {
        let p = Point3::new(s.cx, 0.0, s.z);
        (p, paint(z, 0.0, &p))
    };
    let (first, last) = (&stations[0], &stations[stations.len() - 1]);
    loft(pole(first, first.z), &rings, pole(last, last.z))
}

/// Scales the mesh per axis so its bounding box has exactly `size`, centred at the origin.
pub fn fit_to_box(mesh: &mut Mesh, size: Vector3<f64>) {
    let aabb = mesh.aabb();
    let (centre, current) = (aabb.center(), aabb.size());
    for p in &mut mesh.positions {
        for k in 0..3 {
            p[k] = (p[k] - centre[k]) * size[k] / current[k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cylinder(rings_z: &[f64], n: usize) -> Mesh {
        let rings: Vec<Ring> = rings_z
            .iter()
            .map(|&z| Ring::sampled(n, |t| Point3::new(t.cos(), t.sin(), z), |_, _| [1, 2, 3]))
            .collect();
        let z0 = rings_z[0];
        let z1 = rings_z[rings_z.len() - 1];
        loft(
            (Point3::new(0.0, 0.0, z0), [0; 3]),
            &rings,
            (Point3::new(0.0, 0.0, z1), [0; 3]),
        )
    }

    #[test]
    fn lofted_cylinder_is_closed_with_the_prism_volume() {
        let n = 32;
        let mesh = cylinder(&[0.0, 0.5, 2.0], n);
        mesh.check_watertight("cylinder").unwrap();
        // Volume of the inscribed regular n-gon prism of height 2.
        let polygon_area = 0.5 * n as f64 * (std::f64::consts::TAU / n as f64).sin();
        assert!((mesh.volume() - 2.0 * polygon_area).abs() < 1e-12);
    }

    #[test]
    fn reversed_rings_still_face_outward() {
        let mesh = cylinder(&[2.0, 0.0], 16);
        mesh.check_watertight("reversed").unwrap();
        assert!(mesh.volume() > 0.0);
    }

    #[test]
    fn colour_seam_keeps_the_surface_closed() {
        let base = Ring::sampled(12, |t| Point3::new(t.cos(), t.sin(), 0.5), |_, _| [9; 3]);
        let rings = vec![
            Ring::sampled(12, |t| Point3::new(t.cos(), t.sin(), 0.0), |_, _| [9; 3]),
            base.clone(),
            base.recoloured(|_| [200; 3]),
            Ring::sampled(12, |t| Point3::new(t.cos(), t.sin(), 1.0), |_, _| [200; 3]),
        ];
        let mesh = loft(
            (Point3::origin(), [9; 3]),
            &rings,
            (Point3::new(0.0, 0.0, 1.0), [200; 3]),
        );
        mesh.check_watertight("seam").unwrap();
        // No zero-area strip was emitted between the seam rings.
        assert_eq!(mesh.triangles.len(), 12 * (2 + 2 * 2));
    }

    #[test]
    fn fit_to_box_gives_the_exact_size() {
        let mut mesh = cylinder(&[0.0, 3.0], 20);
        fit_to_box(&mut mesh, Vector3::new(0.1, 0.2, 0.3));
        let aabb = mesh.aabb();
        assert!((aabb.size() - Vector3::new(0.1, 0.2, 0.3)).norm() < 1e-12);
        assert!(aabb.center().coords.norm() < 1e-12);
    }
}
