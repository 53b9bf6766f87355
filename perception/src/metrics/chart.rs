//! A bar chart of accuracy per occlusion bin (the paper's occlusion figure) as a PNG.
//! Drawn pixel by pixel: the y axis runs 0–100 % with a grid line every 10 %; each bin holds
//! one bar per series, in the series' colour; empty bins get no bar.

use std::io::Cursor;
use std::path::Path;

use image::{ImageFormat, Rgb, RgbImage};

use crate::atomic::write_atomic;
use crate::error::{PerceptionError, Result};
use crate::metrics::evaluator::OcclusionBin;

pub const CHART_WIDTH: u32 = 640;
pub const CHART_HEIGHT: u32 = 400;
/// Plot area inside the margins.
const LEFT: u32 = 40;
const RIGHT: u32 = 620;
const TOP: u32 = 20;
const BOTTOM: u32 = 370;
/// Series colours in order (blue, orange, green, red).
pub const SERIES_COLOURS: [[u8; 3]; 4] =
    [[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40]];
const BACKGROUND: [u8; 3] = [255, 255, 255];
const GRID: [u8; 3] = [220, 220, 220];
const AXIS: [u8; 3] = [0, 0, 0];

/// Row of the plot area at accuracy `percent`.
fn row_of(percent: f64) -> u32 {
    let span = f64::from(BOTTOM - TOP);
    BOTTOM - (percent.clamp(0.0, 100.0) / 100.0 * span).round() as u32
}

/// Draws the chart; every series must have the same bins.
pub fn draw_occlusion_chart(series: &[&[OcclusionBin]]) -> Result<RgbImage> {
    if series.is_empty() || series.len() > SERIES_COLOURS.len() {
        return Err(PerceptionError::invalid(
            "chart.series",
            format!("{} series (1 to 4 can be drawn)", series.len()),
        ));
    }
    let n_bins = series[0].len();
    if n_bins == 0 || series.iter().any(|s| s.len() != n_bins) {
        return Err(PerceptionError::invalid(
            "chart.series",
            "series are empty or differ in their number of bins",
        ));
    }
    let mut img = RgbImage::from_pixel(CHART_WIDTH, CHART_HEIGHT, Rgb(BACKGROUND));
    let fill = |img: &mut RgbImage, x0: u32, x1: u32, y0: u32, y1: u32, c: [u8; 3]| {
        for y in y0..y1 {
            for x in x0..x1 {
                img.put_pixel(x, y, Rgb(c));
            }
        }
    };
    for tenth in 1..=10 {
        let y = row_of(f64::from(tenth) * 10.0);
        fill(&mut img, LEFT, RIGHT, y, y + 1, GRID);
    }
    let bin_px = (RIGHT - LEFT) / n_bins as u32;
    let bar_px = (bin_px * 4 / 5) / series.len() as u32;
    for (s, bins) in series.iter().enumerate() {
        for (b, bin) in bins.iter().enumerate() {
            if bin.count == 0 {
                continue;
            }
            let x0 = LEFT + b as u32 * bin_px + bin_px / 10 + s as u32 * bar_px;
            fill(
                &mut img,
                x0,
                x0 + bar_px,
                row_of(bin.adds_lt_2cm),
                BOTTOM,
                SERIES_COLOURS[s],
            );
        }
    }
    fill(&mut img, LEFT, RIGHT, BOTTOM, BOTTOM + 1, AXIS);
    fill(&mut img, LEFT - 1, LEFT, TOP, BOTTOM + 1, AXIS);
    // Tick marks under each bin boundary.
    for b in 0..=n_bins as u32 {
        let x = (LEFT + b * bin_px).min(RIGHT - 1);
        fill(&mut img, x, x + 1, BOTTOM, BOTTOM + 6, AXIS);
    }
    Ok(img)
}

/// Draws the chart and writes it as PNG (atomically).
pub fn write_occlusion_chart(path: &Path, series: &[&[OcclusionBin]]) -> Result<()> {
    let img = draw_occlusion_chart(series)?;
    let mut bytes = Cursor::new(Vec::new());
    img.write_to(&mut bytes, ImageFormat::Png)
        .map_err(|e| PerceptionError::format(path, "png", e.to_string()))?;
    write_atomic(path, bytes.get_ref())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bins(acc: &[(usize, f64)]) -> Vec<OcclusionBin> {
        acc.iter()
            .enumerate()
            .map(|(i, &(count, adds_lt_2cm))| OcclusionBin {
                lower: 25.0 * i as f64,
                upper: 25.0 * (i + 1) as f64,
                count,
                adds_lt_2cm,
            })
            .collect()
    }

    /// Height in pixels of the run of `colour` in column `x` above the axis.
    fn bar_height(img: &RgbImage, x: u32, colour: [u8; 3]) -> u32 {
        (TOP..BOTTOM)
            .filter(|&y| img.get_pixel(x, y).0 == colour)
            .count() as u32
    }

    #[test]
    fn bar_heights_are_proportional_to_accuracy() {
        let a = bins(&[(5, 100.0), (3, 50.0), (0, 0.0), (2, 20.0)]);
        let b = bins(&[(5, 80.0), (3, 50.0), (0, 0.0), (2, 0.0)]);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("occlusion.png");
        write_occlusion_chart(&path, &[&a, &b]).unwrap();
        let img = image::open(&path).unwrap().into_rgb8();
        assert_eq!(img.dimensions(), (CHART_WIDTH, CHART_HEIGHT));
        let span = BOTTOM - TOP;
        let bin_px = (RIGHT - LEFT) / 4;
        let bar_px = (bin_px * 4 / 5) / 2;
        let centre = |bin: u32, s: u32| LEFT + bin * bin_px + bin_px / 10 + s * bar_px + bar_px / 2;
        assert_eq!(bar_height(&img, centre(0, 0), SERIES_COLOURS[0]), span);
        assert_eq!(
            bar_height(&img, centre(0, 1), SERIES_COLOURS[1]),
            (0.8 * f64::from(span)).round() as u32
        );
        assert_eq!(bar_height(&img, centre(1, 0), SERIES_COLOURS[0]), span / 2);
        assert_eq!(bar_height(&img, centre(2, 0), SERIES_COLOURS[0]), 0);
        assert_eq!(bar_height(&img, centre(3, 1), SERIES_COLOURS[1]), 0);
    }

    #[test]
    fn mismatched_series_are_rejected() {
        let a = bins(&[(1, 10.0)]);
        let b = bins(&[(1, 10.0), (1, 10.0)]);
        assert!(draw_occlusion_chart(&[&a, &b]).is_err());
        assert!(draw_occlusion_chart(&[]).is_err());
    }
}
