//! `sensor_msgs` camera messages → [`RgbdFrame`]: checks encodings, sizes and intrinsics, so a
//! bad message becomes a clear BAD_CAMERA_DATA instead of a wrong pose.

use densegrasp_core::config::Validate;
use densegrasp_core::{CameraIntrinsics, RgbdFrame};

use super::msgs::{CameraInfo, Image};

/// A camera message that cannot be used; names the topic role and the field.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
#[error("{source_name}.{field}: {message}")]
pub struct CameraMsgError {
    /// `rgb`, `depth` or `camera_info`.
    pub source_name: &'static str,
    pub field: &'static str,
    pub message: String,
}

fn bad(source_name: &'static str, field: &'static str, message: String) -> CameraMsgError {
    CameraMsgError {
        source_name,
        field,
        message,
    }
}

/// Builds a frame from a colour image (rgb8), a registered depth image (16UC1 in units of
/// `depth_unit_16uc1` metres, or 32FC1 metres) and the colour camera's info. Depth without a
/// measurement (0, NaN, ±inf, negative) becomes 0.
pub fn rgbd_frame(
    rgb: &Image,
    depth: &Image,
    info: &CameraInfo,
    depth_unit_16uc1: f64,
) -> Result<RgbdFrame, CameraMsgError> {
    let (width, height) = (info.width, info.height);
    for (name, image) in [("rgb", rgb), ("depth", depth)] {
        if (image.width, image.height) != (width, height) {
            return Err(bad(
                name,
                "width/height",
                format!(
                    "{}x{} does not match camera_info's {width}x{height}",
                    image.width, image.height
                ),
            ));
        }
    }
    if rgb.encoding != "rgb8" {
        return Err(bad(
            "rgb",
            "encoding",
            format!("`{}` is not supported (rgb8 expected)", rgb.encoding),
        ));
    }
    let rgb_rows = rows(rgb, "rgb", 3)?;
    let mut colour = Vec::with_capacity(3 * width as usize * height as usize);
    for row in rgb_rows {
        colour.extend_from_slice(row);
    }
    let values: Vec<f32> = match depth.encoding.as_str() {
        "16UC1" | "mono16" => rows(depth, "depth", 2)?
            .flat_map(|row| row.chunks_exact(2))
            .map(|b| {
                let raw = if depth.is_bigendian != 0 {
                    u16::from_be_bytes([b[0], b[1]])
                } else {
                    u16::from_le_bytes([b[0], b[1]])
                };
                (f64::from(raw) * depth_unit_16uc1) as f32
            })
            .collect(),
        "32FC1" => rows(depth, "depth", 4)?
            .flat_map(|row| row.chunks_exact(4))
            .map(|b| {
                let bytes = [b[0], b[1], b[2], b[3]];
                let d = if depth.is_bigendian != 0 {
                    f32::from_be_bytes(bytes)
                } else {
                    f32::from_le_bytes(bytes)
                };
                if d.is_finite() && d > 0.0 {
                    d
                } else {
                    0.0
                }
            })
            .collect(),
        other => {
            return Err(bad(
                "depth",
                "encoding",
                format!("`{other}` is not supported (16UC1 or 32FC1 expected)"),
            ))
        }
    };
    let intrinsics = CameraIntrinsics::from_k_row_major(&info.k, width, height);
    intrinsics
        .validate()
        .map_err(|e| bad("camera_info", "k", e.to_string()))?;
    RgbdFrame::new(intrinsics, colour, values).map_err(|e| bad("depth", "data", e.to_string()))
}

/// The image's rows, each `bytes_per_pixel · width` long, after checking `step` and the length.
fn rows<'a>(
    image: &'a Image,
    name: &'static str,
    bytes_per_pixel: usize,
) -> Result<impl Iterator<Item = &'a [u8]>, CameraMsgError> {
    let row_bytes = bytes_per_pixel * image.width as usize;
    let step = image.step as usize;
    if step < row_bytes {
        return Err(bad(
            name,
            "step",
            format!(
                "{step} bytes per row is less than width {} × {bytes_per_pixel}",
                image.width
            ),
        ));
    }
    let expected = step * image.height as usize;
    if image.data.len() != expected {
        return Err(bad(
            name,
            "data",
            format!(
                "{} bytes, but step {step} × height {} = {expected}",
                image.data.len(),
                image.height
            ),
        ));
    }
    Ok(image
        .data
        .chunks_exact(step.max(1))
        .map(move |row| &row[..row_bytes]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::serve::msgs::{Header, RegionOfInterest};

    fn info(width: u32, height: u32) -> CameraInfo {
        CameraInfo {
            header: Header::now("cam"),
            height,
            width,
            distortion_model: "plumb_bob".into(),
            d: vec![0.0; 5],
            // A ~60° field of view over these few pixels, as a real camera's would be.
            k: [2.5, 0.0, 1.5, 0.0, 2.6, 1.0, 0.0, 0.0, 1.0],
            r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            p: [0.0; 12],
            binning_x: 0,
            binning_y: 0,
            roi: RegionOfInterest::default(),
        }
    }

    fn image(width: u32, height: u32, encoding: &str, step: u32, data: Vec<u8>) -> Image {
        Image {
            header: Header::now("cam"),
            height,
            width,
            encoding: encoding.into(),
            is_bigendian: 0,
            step,
            data,
        }
    }

    #[test]
    fn converts_padded_rgb_and_16uc1_depth() {
        // 3×2, rows padded to 12 bytes (rgb) and 8 bytes (depth).
        let rgb_data: Vec<u8> = (0..2)
            .flat_map(|r| (0..12).map(move |i| if i < 9 { (r * 9 + i) as u8 } else { 255 }))
            .collect();
        let depth_mm: [u16; 6] = [0, 1000, 1500, 2000, 65535, 7];
        let mut depth_data = Vec::new();
        for row in depth_mm.chunks(3) {
            for d in row {
                depth_data.extend_from_slice(&d.to_le_bytes());
            }
            depth_data.extend_from_slice(&[9, 9]);
        }
        let frame = rgbd_frame(
            &image(3, 2, "rgb8", 12, rgb_data),
            &image(3, 2, "16UC1", 8, depth_data),
            &info(3, 2),
            0.001,
        )
        .unwrap();
        assert_eq!(frame.rgb, (0..18).collect::<Vec<u8>>());
        let expected = [0.0, 1.0, 1.5, 2.0, 65.535, 0.007];
        for (got, want) in frame.depth.iter().zip(expected) {
            assert!(
                (f64::from(*got) - want).abs() < 1e-6 * want.max(1.0),
                "{got} vs {want}"
            );
        }
        assert_eq!((frame.intrinsics.fx, frame.intrinsics.cy), (2.5, 1.0));
    }

    #[test]
    fn converts_big_endian_32fc1_and_drops_invalid_depth() {
        let values = [0.5f32, f32::NAN, -1.0, 2.25];
        let data: Vec<u8> = values.iter().flat_map(|v| v.to_be_bytes()).collect();
        let mut depth = image(2, 2, "32FC1", 8, data);
        depth.is_bigendian = 1;
        let frame = rgbd_frame(
            &image(2, 2, "rgb8", 6, vec![7; 12]),
            &depth,
            &info(2, 2),
            0.001,
        )
        .unwrap();
        assert_eq!(frame.depth, vec![0.5, 0.0, 0.0, 2.25]);
    }

    #[test]
    fn mismatches_name_the_source_and_field() {
        let rgb = image(2, 2, "rgb8", 6, vec![0; 12]);
        let depth = image(2, 2, "16UC1", 4, vec![0; 8]);
        let ok = rgbd_frame(&rgb, &depth, &info(2, 2), 0.001);
        assert!(ok.is_ok());
        let cases = [
            (
                image(2, 2, "bgr8", 6, vec![0; 12]),
                depth.clone(),
                info(2, 2),
                ("rgb", "encoding"),
            ),
            (
                image(2, 2, "rgb8", 6, vec![0; 11]),
                depth.clone(),
                info(2, 2),
                ("rgb", "data"),
            ),
            (
                image(2, 2, "rgb8", 5, vec![0; 10]),
                depth.clone(),
                info(2, 2),
                ("rgb", "step"),
            ),
            (
                rgb.clone(),
                image(2, 2, "8UC1", 2, vec![0; 4]),
                info(2, 2),
                ("depth", "encoding"),
            ),
            (
                rgb.clone(),
                image(3, 2, "16UC1", 6, vec![0; 12]),
                info(2, 2),
                ("depth", "width/height"),
            ),
            (
                rgb.clone(),
                depth.clone(),
                CameraInfo {
                    k: [0.0; 9],
                    ..info(2, 2)
                },
                ("camera_info", "k"),
            ),
        ];
        for (rgb, depth, info, (source, field)) in cases {
            let err = rgbd_frame(&rgb, &depth, &info, 0.001).unwrap_err();
            assert_eq!((err.source_name, err.field), (source, field), "{err}");
        }
    }
}
