//! Grouped bar charts of percentages as PNGs: accuracy per occlusion bin (the paper's
//! occlusion figure), grasp success per pose-noise level. Drawn pixel by pixel: the y axis
//! runs 0–100 % with a grid line every 10 % and a label every 20 %, its title above it; each
//! category holds one bar per series, in the series' colour, and its label below the axis; a
//! missing value gets no bar. A legend above the plot names the series.

use std::path::Path;

use font8x8::legacy::BASIC_LEGACY;
use image::{Rgb, RgbImage};

use crate::metrics::evaluator::OcclusionBin;
use crate::raster::write_png;
use densegrasp_core::{DataError, Result};

/// Width of every chart, pixels.
pub const CHART_WIDTH: u32 = 640;
/// Height of every chart, pixels.
pub const CHART_HEIGHT: u32 = 420;
/// Plot area inside the margins: the legend row above it, labels and the axis title below.
const LEFT: u32 = 40;
const RIGHT: u32 = 620;
const TOP: u32 = 28;
const BOTTOM: u32 = 378;
/// Rows of the text above and below the plot.
const LEGEND_ROW: u32 = 8;
const BIN_LABEL_ROW: u32 = BOTTOM + 10;
const X_TITLE_ROW: u32 = BOTTOM + 26;
const GLYPH: u32 = 8;
/// Series colours in order (blue, orange, green, red).
pub const SERIES_COLOURS: [[u8; 3]; 4] =
    [[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40]];
const BACKGROUND: [u8; 3] = [255, 255, 255];
const GRID: [u8; 3] = [220, 220, 220];
const AXIS: [u8; 3] = [0, 0, 0];
pub const TEXT: [u8; 3] = [0, 0, 0];

/// Row of the plot area at accuracy `percent`.
fn row_of(percent: f64) -> u32 {
    let span = f64::from(BOTTOM - TOP);
    BOTTOM - (percent.clamp(0.0, 100.0) / 100.0 * span).round() as u32
}

fn fill(img: &mut RgbImage, x0: u32, x1: u32, y0: u32, y1: u32, colour: [u8; 3]) {
    for y in y0..y1.min(img.height()) {
        for x in x0..x1.min(img.width()) {
            img.put_pixel(x, y, Rgb(colour));
        }
    }
}

/// Width in pixels of `text` in the 8×8 font.
fn text_width(text: &str) -> u32 {
    text.chars().count() as u32 * GLYPH
}

/// Writes `text` with its top-left corner at (x, y); characters outside ASCII print as '?'.
/// The font's rows are bytes whose bit 0 is the leftmost pixel.
fn draw_text(img: &mut RgbImage, x: u32, y: u32, text: &str, colour: [u8; 3]) {
    for (k, c) in text.chars().enumerate() {
        let glyph = BASIC_LEGACY[if c.is_ascii() {
            c as usize
        } else {
            '?' as usize
        }];
        let left = x + k as u32 * GLYPH;
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..GLYPH {
                let (px, py) = (left + col, y + row as u32);
                if bits & (1 << col) != 0 && px < img.width() && py < img.height() {
                    img.put_pixel(px, py, Rgb(colour));
                }
            }
        }
    }
}

/// Bin ranges as labels: "0-10" from bounds 0 and 10 (percent).
fn bin_label(bin: &OcclusionBin) -> String {
    format!("{:.0}-{:.0}", bin.lower, bin.upper)
}

/// One series of the occlusion chart: its name in the legend and its bins.
pub type Series<'a> = (&'a str, &'a [OcclusionBin]);

/// A grouped bar chart of percentages: one bar per series in every category.
#[derive(Clone, Debug, PartialEq)]
pub struct BarChart {
    /// Under the axis, one per group of bars.
    pub categories: Vec<String>,
    /// The x axis' title, under the category labels.
    pub x_title: String,
    /// The y axis' title, above it.
    pub y_title: String,
    /// Name and per-category value (percent; `None`: no bar), 1 to 4 series.
    pub series: Vec<(String, Vec<Option<f64>>)>,
}

/// Draws the occlusion chart: ADD-S < 2 cm per occlusion bin; every series must have the
/// same bins.
pub fn draw_occlusion_chart(series: &[Series]) -> Result<RgbImage> {
    let categories = series
        .first()
        .map(|(_, bins)| bins.iter().map(bin_label).collect())
        .unwrap_or_default();
    draw_bar_chart(&BarChart {
        categories,
        x_title: "occlusion (%)".into(),
        y_title: "ADD-S < 2 cm (%)".into(),
        series: series
            .iter()
            .map(|(name, bins)| {
                let values = bins
                    .iter()
                    .map(|b| (b.count > 0).then_some(b.adds_lt_2cm))
                    .collect();
                ((*name).to_owned(), values)
            })
            .collect(),
    })
}

/// Draws `chart`; every series must have one value per category.
pub fn draw_bar_chart(chart: &BarChart) -> Result<RgbImage> {
    let series = &chart.series;
    if series.is_empty() || series.len() > SERIES_COLOURS.len() {
        return Err(DataError::invalid(
            "chart.series",
            format!("{} series (1 to 4 can be drawn)", series.len()),
        ));
    }
    let n_bins = chart.categories.len();
    if n_bins == 0 || series.iter().any(|(_, values)| values.len() != n_bins) {
        return Err(DataError::invalid(
            "chart.series",
            "series are empty or differ in their number of values",
        ));
    }
    let mut img = RgbImage::from_pixel(CHART_WIDTH, CHART_HEIGHT, Rgb(BACKGROUND));
    for tenth in 0..=10 {
        let y = row_of(f64::from(tenth) * 10.0);
        fill(&mut img, LEFT, RIGHT, y, y + 1, GRID);
        if tenth % 2 == 0 {
            let label = format!("{}", tenth * 10);
            let x = LEFT - 4 - text_width(&label);
            draw_text(&mut img, x, y.saturating_sub(GLYPH / 2), &label, TEXT);
        }
    }
    let bin_px = (RIGHT - LEFT) / n_bins as u32;
    let bar_px = (bin_px * 4 / 5) / series.len() as u32;
    for (s, (_, values)) in series.iter().enumerate() {
        for (b, value) in values.iter().enumerate() {
            let Some(percent) = value else { continue };
            let x0 = LEFT + b as u32 * bin_px + bin_px / 10 + s as u32 * bar_px;
            fill(
                &mut img,
                x0,
                x0 + bar_px,
                row_of(*percent),
                BOTTOM,
                SERIES_COLOURS[s],
            );
        }
    }
    fill(&mut img, LEFT, RIGHT, BOTTOM, BOTTOM + 1, AXIS);
    fill(&mut img, LEFT - 1, LEFT, TOP, BOTTOM + 1, AXIS);
    // Tick marks under each bin boundary, the bin's range under its middle.
    for b in 0..=n_bins as u32 {
        let x = (LEFT + b * bin_px).min(RIGHT - 1);
        fill(&mut img, x, x + 1, BOTTOM, BOTTOM + 6, AXIS);
    }
    for (b, label) in chart.categories.iter().enumerate() {
        let centre = LEFT + b as u32 * bin_px + bin_px / 2;
        let x = centre.saturating_sub(text_width(label) / 2);
        draw_text(&mut img, x, BIN_LABEL_ROW, label, TEXT);
    }
    let x = (LEFT + RIGHT).saturating_sub(text_width(&chart.x_title)) / 2;
    draw_text(&mut img, x, X_TITLE_ROW, &chart.x_title, TEXT);
    draw_text(&mut img, LEFT, LEGEND_ROW, &chart.y_title, TEXT);
    // The legend, right-aligned: a swatch and the name per series.
    let mut x = RIGHT;
    for (s, (name, _)) in series.iter().enumerate().rev() {
        x = x.saturating_sub(text_width(name));
        draw_text(&mut img, x, LEGEND_ROW, name, TEXT);
        x = x.saturating_sub(GLYPH + 4);
        fill(
            &mut img,
            x,
            x + GLYPH,
            LEGEND_ROW,
            LEGEND_ROW + GLYPH,
            SERIES_COLOURS[s],
        );
        x = x.saturating_sub(16);
    }
    Ok(img)
}

/// Draws the occlusion chart and writes it as PNG (atomically).
pub fn write_occlusion_chart(path: &Path, series: &[Series]) -> Result<()> {
    write_png(path, &draw_occlusion_chart(series)?)
}

/// Draws `chart` and writes it as PNG (atomically).
pub fn write_bar_chart(path: &Path, chart: &BarChart) -> Result<()> {
    write_png(path, &draw_bar_chart(chart)?)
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
        write_occlusion_chart(&path, &[("a", &a), ("b", &b)]).unwrap();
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

    /// The pixels of `colour` in the rectangle, row by row.
    fn pixels_of(
        img: &RgbImage,
        xs: std::ops::Range<u32>,
        ys: std::ops::Range<u32>,
        colour: [u8; 3],
    ) -> Vec<(u32, u32)> {
        ys.flat_map(|y| xs.clone().map(move |x| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0 == colour)
            .collect()
    }

    fn dark_pixels(img: &RgbImage, xs: std::ops::Range<u32>, ys: std::ops::Range<u32>) -> usize {
        pixels_of(img, xs, ys, TEXT).len()
    }

    #[test]
    fn glyphs_are_drawn_left_to_right_from_bit_zero() {
        // The font's '-' is one row of six pixels at the glyph's left (0x3F in row 3).
        let mut img = RgbImage::from_pixel(16, 8, Rgb(BACKGROUND));
        draw_text(&mut img, 8, 0, "-", TEXT);
        let set = pixels_of(&img, 0..16, 0..8, TEXT);
        assert_eq!(set, (8..14).map(|x| (x, 3)).collect::<Vec<_>>());
        assert_eq!(text_width("0-25"), 32);
    }

    #[test]
    fn axes_carry_labels_and_the_plot_area_stays_free_of_text() {
        let a = bins(&[(5, 100.0), (3, 50.0), (1, 10.0), (2, 20.0)]);
        let img = draw_occlusion_chart(&[("per-pixel", &a), ("iterative", &a)]).unwrap();
        // y labels at 0, 20, …, 100 left of the axis; none at the odd tenths
        for percent in [0.0, 20.0, 100.0] {
            let y = row_of(percent);
            assert!(
                dark_pixels(&img, 0..LEFT - 1, y - 4..y + 4) > 0,
                "{percent}"
            );
        }
        let y = row_of(50.0);
        assert_eq!(dark_pixels(&img, 0..LEFT - 1, y - 4..y + 4), 0);
        // bin ranges under the axis, the axis title below them, the legend above the plot
        let bin_px = (RIGHT - LEFT) / 4;
        for b in 0..4 {
            let x0 = LEFT + b * bin_px;
            let row = BIN_LABEL_ROW..BIN_LABEL_ROW + GLYPH;
            assert!(dark_pixels(&img, x0 + 1..x0 + bin_px, row) > 0, "bin {b}");
        }
        assert!(dark_pixels(&img, LEFT..RIGHT, X_TITLE_ROW..X_TITLE_ROW + GLYPH) > 0);
        let legend = LEGEND_ROW..LEGEND_ROW + GLYPH;
        for colour in &SERIES_COLOURS[..2] {
            let swatch = pixels_of(&img, LEFT..RIGHT, legend.clone(), *colour);
            assert_eq!(swatch.len() as u32, GLYPH * GLYPH);
        }
        assert_eq!(dark_pixels(&img, LEFT..RIGHT, TOP..BOTTOM), 0);
    }

    #[test]
    fn mismatched_series_are_rejected() {
        let a = bins(&[(1, 10.0)]);
        let b = bins(&[(1, 10.0), (1, 10.0)]);
        assert!(draw_occlusion_chart(&[("a", &a), ("b", &b)]).is_err());
        assert!(draw_occlusion_chart(&[]).is_err());
    }
}
