//! Coverage of triangles over a band of image rows: bounding box scan with incremental
//! fixed-point edge functions, sampled at pixel centres.

use super::setup::RasterTri;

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

/// Calls `visit(pixel offset within the band, triangle, 1/z)` for every pixel centre of rows
/// `rows.start..rows.end` that a triangle of `bin` covers, triangle by triangle in bin order.
pub(crate) fn rasterize_band(
    tris: &[RasterTri],
    bin: &[u32],
    rows: std::ops::Range<usize>,
    width: usize,
    mut visit: impl FnMut(usize, &RasterTri, f32),
) {
    for &t in bin {
        let tri = &tris[t as usize];
        let y0 = (tri.y0 as usize).max(rows.start);
        let y1 = (tri.y1 as usize).min(rows.end - 1);
        let (x0, x1) = (i64::from(tri.x0), i64::from(tri.x1));
        let [e0, e1, e2] = tri.edges;
        let [za, zb, zc] = tri.inv_z;
        for y in y0..=y1 {
            let yi = y as i64;
            let mut w0 = e0.a * x0 + e0.b * yi + e0.c;
            let mut w1 = e1.a * x0 + e1.b * yi + e1.c;
            let mut w2 = e2.a * x0 + e2.b * yi + e2.c;
            let z_row = zb * y as f32 + zc;
            let row = (y - rows.start) * width;
            for x in x0..=x1 {
                if (w0 | w1 | w2) >= 0 {
                    visit(row + x as usize, tri, za * x as f32 + z_row);
                }
                w0 += e0.a;
                w1 += e1.a;
                w2 += e2.a;
            }
        }
    }
}
