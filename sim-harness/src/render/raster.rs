//! Coverage of triangles over a band of image rows, sampled at pixel centres: for each row the
//! exact run of covered pixels is solved from the fixed-point edge functions (integer
//! division), so large triangles cost per row, not per pixel of their bounding box.

use super::setup::{Edge, RasterTri};

/// Rows per band: the unit of parallel work (a band is rasterized and shaded by one task).
pub(crate) const BAND_ROWS: usize = 16;

/// For each band, the indices of the triangles whose bounding box reaches into it, in order.
pub(crate) fn bin_by_band(tris: &[RasterTri], height: u32) -> Vec<Vec<u32>> {
    let mut bins = vec![Vec::new(); (height as usize).div_ceil(BAND_ROWS)];
    for (i, t) in tris.iter().enumerate() {
        for bin in &mut bins[t.y0 as usize / BAND_ROWS..=t.y1 as usize / BAND_ROWS] {
            bin.push(i as u32);
        }
    }
    bins
}

/// A run of covered pixels on one row: columns `x0..=x1`, starting at pixel offset `offset`
/// within the band.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Span {
    pub offset: usize,
    pub x0: usize,
    pub x1: usize,
    pub y: usize,
}

impl Span {
    pub fn len(&self) -> usize {
        self.x1 - self.x0 + 1
    }
}

/// Narrows `x0..=x1` to the columns where `edge` is ≥ 0 on the row whose other terms sum to
/// `r` (`a·x + r ≥ 0`); exact, as the stepped edge functions it replaces.
fn clip_to_edge(edge: &Edge, r: i64, x0: &mut i64, x1: &mut i64) {
    match edge.a.signum() {
        1 => *x0 = (*x0).max(-(r.div_euclid(edge.a))),
        -1 => *x1 = (*x1).min(r.div_euclid(-edge.a)),
        _ if r < 0 => *x1 = *x0 - 1,
        _ => {}
    }
}

/// Calls `visit(span, triangle)` for every row run of pixel centres in rows
/// `rows.start..rows.end` that a triangle of `bin` covers, triangle by triangle in bin order.
pub(crate) fn rasterize_band(
    tris: &[RasterTri],
    bin: &[u32],
    rows: std::ops::Range<usize>,
    width: usize,
    mut visit: impl FnMut(Span, &RasterTri),
) {
    for &t in bin {
        let tri = &tris[t as usize];
        let y0 = (tri.y0 as usize).max(rows.start);
        let y1 = (tri.y1 as usize).min(rows.end - 1);
        for y in y0..=y1 {
            let (mut x0, mut x1) = (i64::from(tri.x0), i64::from(tri.x1));
            for e in &tri.edges {
                clip_to_edge(e, e.b * y as i64 + e.c, &mut x0, &mut x1);
            }
            if x0 <= x1 {
                let span = Span {
                    offset: (y - rows.start) * width + x0 as usize,
                    x0: x0 as usize,
                    x1: x1 as usize,
                    y,
                };
                visit(span, tri);
            }
        }
    }
}

/// Depth test of `tri` over `span`: where its 1/z beats `nearest` (1/z so far, 0: none), takes
/// the pixel (`nearest`, `owner` are the span's pixels). 1/z is the f32 plane evaluated at each
/// column; the loop has no branches, so it vectorises.
pub(crate) fn depth_test(tri: &RasterTri, span: &Span, nearest: &mut [f32], owner: &mut [u32]) {
    let [za, zb, zc] = tri.inv_z;
    let z_row = zb * span.y as f32 + zc;
    let x0 = span.x0 as i32;
    for (k, (near, o)) in nearest.iter_mut().zip(owner.iter_mut()).enumerate() {
        let inv_z = za * (x0 + k as i32) as f32 + z_row;
        let closer = inv_z > *near;
        *near = if closer { inv_z } else { *near };
        *o = if closer { tri.shade } else { *o };
    }
}
