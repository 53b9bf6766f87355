//! Animated PNG of rendered frames. Every frame after the first carries only the pixels that
//! changed (the others fully transparent, blended over the previous frame), so a still table
//! under a moving arm costs little.

use std::path::Path;

use densegrasp_core::DataError;
use image::RgbImage;

/// Writes `frames` (all one size, at least one) as an APNG shown at `fps` frames per second,
/// looping, through a temporary file.
pub fn write_apng(path: &Path, frames: &[RgbImage], fps: u32) -> Result<(), DataError> {
    let bytes = encode(frames, fps).map_err(|e| DataError::format(path, "apng", e))?;
    densegrasp_core::write_atomic(path, &bytes)
}

fn encode(frames: &[RgbImage], fps: u32) -> Result<Vec<u8>, String> {
    let first = frames.first().ok_or("no frames")?;
    let (w, h) = first.dimensions();
    if frames.iter().any(|f| f.dimensions() != (w, h)) {
        return Err("frames differ in size".into());
    }
    let delay = u16::try_from(fps).map_err(|_| format!("{fps} fps is too many"))?;
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, w, h);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let error = |e: png::EncodingError| e.to_string();
    encoder
        .set_animated(frames.len() as u32, 0)
        .map_err(error)?;
    encoder.set_frame_delay(1, delay).map_err(error)?;
    encoder.set_blend_op(png::BlendOp::Over).map_err(error)?;
    encoder
        .set_dispose_op(png::DisposeOp::None)
        .map_err(error)?;
    let mut writer = encoder.write_header().map_err(error)?;
    let mut previous: Option<&RgbImage> = None;
    for frame in frames {
        writer
            .write_image_data(&changed_pixels(frame, previous))
            .map_err(error)?;
        previous = Some(frame);
    }
    writer.finish().map_err(error)?;
    Ok(bytes)
}

/// RGBA of `frame`: opaque where it differs from `previous` (everywhere for the first),
/// transparent black elsewhere.
fn changed_pixels(frame: &RgbImage, previous: Option<&RgbImage>) -> Vec<u8> {
    let mut rgba = Vec::with_capacity(frame.len() / 3 * 4);
    for (k, px) in frame.pixels().enumerate() {
        let same = previous.is_some_and(|p| p.as_raw()[3 * k..3 * k + 3] == px.0);
        if same {
            rgba.extend([0, 0, 0, 0]);
        } else {
            rgba.extend([px.0[0], px.0[1], px.0[2], 255]);
        }
    }
    rgba
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgb;

    /// Frames of a square moving over a still background.
    fn frames() -> Vec<RgbImage> {
        (0..7)
            .map(|k| {
                RgbImage::from_fn(40, 30, |x, y| {
                    if (k * 4..k * 4 + 8).contains(&x) && (10..18).contains(&y) {
                        Rgb([200, 30, 30])
                    } else {
                        Rgb([(x * 6) as u8, (y * 8) as u8, 90])
                    }
                })
            })
            .collect()
    }

    #[test]
    fn decodes_back_to_every_frame_with_its_delay() {
        let frames = frames();
        let bytes = encode(&frames, 12).unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(&bytes))
            .read_info()
            .unwrap();
        let control = reader.info().animation_control.unwrap();
        assert_eq!((control.num_frames, control.num_plays), (7, 0));
        // Composite each frame over the canvas as a viewer does.
        let mut canvas = vec![0u8; 40 * 30 * 4];
        let mut buffer = vec![0; reader.output_buffer_size()];
        for expected in &frames {
            reader.next_frame(&mut buffer).unwrap();
            let fc = reader.info().frame_control.unwrap();
            assert_eq!((fc.delay_num, fc.delay_den), (1, 12));
            assert_eq!(
                (fc.width, fc.height, fc.x_offset, fc.y_offset),
                (40, 30, 0, 0)
            );
            for (dst, src) in canvas.chunks_exact_mut(4).zip(buffer.chunks_exact(4)) {
                if src[3] == 255 {
                    dst.copy_from_slice(src);
                } else {
                    assert_eq!(src[3], 0, "only opaque or transparent pixels");
                }
            }
            let rgb: Vec<u8> = canvas
                .chunks_exact(4)
                .flat_map(|p| [p[0], p[1], p[2]])
                .collect();
            assert_eq!(&rgb, expected.as_raw());
        }
    }

    #[test]
    fn refuses_no_frames_and_frames_of_different_sizes() {
        assert!(encode(&[], 10).is_err());
        let frames = frames();
        assert!(encode(&[frames[0].clone(), RgbImage::new(10, 10)], 10).is_err());
    }
}
