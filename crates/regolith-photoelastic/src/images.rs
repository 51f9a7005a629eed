//! Image files: reading PNG, JPEG and TIFF (8 or 16 bits, grey or colour) into values 0..1,
//! writing pictures as PNG, and the animation of a rendered run (GIF).

use crate::render::Picture;
use crate::PhotoError;
use image::{DynamicImage, ImageEncoder, ImageFormat};
use std::path::Path;

/// Reads an image as values 0..1: grey images as one channel, everything else as RGB.
pub fn read_image(path: &Path) -> Result<Picture, PhotoError> {
    let bad = |m: String| PhotoError::Input(format!("{}: {m}", path.display()));
    let bytes = std::fs::read(path).map_err(|e| bad(format!("cannot read: {e}")))?;
    let format =
        image::guess_format(&bytes).map_err(|_| bad("not a PNG, JPEG or TIFF image".into()))?;
    if !matches!(
        format,
        ImageFormat::Png | ImageFormat::Jpeg | ImageFormat::Tiff
    ) {
        return Err(bad(format!(
            "{format:?} images are not read; allowed PNG, JPEG or TIFF"
        )));
    }
    if format == ImageFormat::Jpeg {
        // JPEG decoders fill a cut-off file with grey: require the end-of-image marker.
        let end = bytes.iter().rposition(|&b| b != 0).unwrap_or(0);
        if end < 1 || bytes[end - 1..=end] != [0xFF, 0xD9] {
            return Err(bad(
                "the JPEG has no end-of-image marker: the file is truncated".into(),
            ));
        }
    }
    let img = image::load_from_memory_with_format(&bytes, format)
        .map_err(|e| bad(format!("cannot decode ({e}); is the file truncated?")))?;
    // The file's bytes are not needed once decoded (a large PNG's are 100 MB and more).
    drop(bytes);
    Ok(picture_of(img))
}

fn picture_of(img: DynamicImage) -> Picture {
    let (width, height) = (img.width(), img.height());
    let grey = matches!(
        img,
        DynamicImage::ImageLuma8(_)
            | DynamicImage::ImageLuma16(_)
            | DynamicImage::ImageLumaA8(_)
            | DynamicImage::ImageLumaA16(_)
    );
    if grey {
        let g = img.to_luma32f();
        Picture {
            width,
            height,
            channels: 1,
            data: g.into_raw(),
        }
    } else {
        let c = img.to_rgb32f();
        Picture {
            width,
            height,
            channels: 3,
            data: c.into_raw(),
        }
    }
}

/// The PNG bytes of a picture (8 bits per channel).
pub fn png_bytes(pic: &Picture) -> Result<Vec<u8>, PhotoError> {
    let colour = if pic.channels == 1 {
        image::ExtendedColorType::L8
    } else {
        image::ExtendedColorType::Rgb8
    };
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(&pic.to_u8(), pic.width, pic.height, colour)
        .map_err(|e| PhotoError::Runtime(format!("cannot encode a PNG: {e}")))?;
    Ok(out)
}

/// Widest frame of the animation [px]; larger pictures are shrunk by whole factors.
const GIF_MAX_WIDTH: u32 = 960;

/// One frame of the animation: width, height and palette indices.
pub struct GifFrame {
    width: u16,
    height: u16,
    grey: bool,
    indices: Vec<u8>,
}

/// The animation frame of a picture, shrunk to at most [`GIF_MAX_WIDTH`] wide. Grey pictures
/// use 256 greys; colour pictures 16 levels each of red and green (the red-green set-up has
/// no blue; white light loses its blue here).
pub fn gif_frame(p: &Picture) -> GifFrame {
    let shrink = p.width.div_ceil(GIF_MAX_WIDTH).max(1);
    let w = u16::try_from((p.width / shrink).max(1)).unwrap_or(u16::MAX);
    let h = u16::try_from((p.height / shrink).max(1)).unwrap_or(u16::MAX);
    let mut indices = Vec::with_capacity(w as usize * h as usize);
    for y in 0..h as u32 {
        for x in 0..w as u32 {
            let mean = |c: usize| {
                let mut s = 0.0f32;
                for dy in 0..shrink {
                    for dx in 0..shrink {
                        s += p.at(x * shrink + dx, y * shrink + dy, c);
                    }
                }
                (s / (shrink * shrink) as f32).clamp(0.0, 1.0)
            };
            indices.push(if p.channels == 1 {
                (mean(0) * 255.0).round() as u8
            } else {
                let r = (mean(0) * 15.0).round() as u8;
                let g = (mean(1) * 15.0).round() as u8;
                (r << 4) | g
            });
        }
    }
    GifFrame {
        width: w,
        height: h,
        grey: p.channels == 1,
        indices,
    }
}

/// A looping GIF of `frames` (all the same size), `delay_cs` hundredths of a second each.
pub fn gif_bytes(frames: &[GifFrame], delay_cs: u16) -> Result<Vec<u8>, PhotoError> {
    let Some(first) = frames.first() else {
        return Ok(Vec::new());
    };
    let palette: Vec<u8> = if first.grey {
        (0..=255u8).flat_map(|v| [v, v, v]).collect()
    } else {
        (0..256u32)
            .flat_map(|k| [((k >> 4) * 17) as u8, ((k & 15) * 17) as u8, 0])
            .collect()
    };
    let err = |e: gif::EncodingError| PhotoError::Runtime(format!("cannot encode the GIF: {e}"));
    let mut out = Vec::new();
    {
        let mut enc =
            gif::Encoder::new(&mut out, first.width, first.height, &palette).map_err(err)?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(err)?;
        for f in frames {
            let mut fr =
                gif::Frame::from_indexed_pixels(f.width, f.height, f.indices.clone(), None);
            fr.delay = delay_cs;
            enc.write_frame(&fr).map_err(err)?;
        }
    }
    Ok(out)
}

/// One channel of a picture as a plane of values (`channel` of RGB; grey pictures have one).
pub fn channel(pic: &Picture, channel: usize) -> Vec<f32> {
    let c = channel.min(pic.channels - 1);
    pic.data
        .iter()
        .skip(c)
        .step_by(pic.channels)
        .copied()
        .collect()
}

/// The plane of the fringes a `--channel` names: `auto` (green of colour images, the grey of
/// grey ones), `red`, `green`, `blue`, or `grey` (the mean of the channels of a colour image).
pub fn fringe_plane(pic: &Picture, name: &str) -> Result<Vec<f32>, String> {
    match (name, pic.channels) {
        ("auto" | "grey", 1) => Ok(channel(pic, 0)),
        ("auto" | "green", _) => Ok(channel(pic, 1)),
        ("red", c) if c > 1 => Ok(channel(pic, 0)),
        ("blue", c) if c > 1 => Ok(channel(pic, 2)),
        ("grey", _) => {
            let (r, g, b) = (channel(pic, 0), channel(pic, 1), channel(pic, 2));
            Ok(r.iter()
                .zip(&g)
                .zip(&b)
                .map(|((r, g), b)| (r + g + b) / 3.0)
                .collect())
        }
        (other, 1) if ["red", "green", "blue"].contains(&other) => Err(format!(
            "--channel {other}: the image is grey; allowed auto or grey"
        )),
        (other, _) => Err(format!(
            "--channel {other}: allowed auto, red, green, blue or grey"
        )),
    }
}
