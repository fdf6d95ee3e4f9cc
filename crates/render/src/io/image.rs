//! Image files: EXR and PNG output, EXR/PNG/JPEG input.
//!
//! - `.exr`: linear f32 RGB (ZIP-compressed scanlines), the exact pixel values. **Exposure is not
//!   applied**: an EXR holds radiance, scale it in the viewer.
//! - `.png`: 8-bit sRGB. Each linear value is multiplied by `2^exposure_stops`, clamped to `[0, 1]`
//!   (NaN → 0), encoded with the exact piecewise sRGB curve (IEC 61966-2-1) and rounded to nearest.

use std::path::Path;

use crate::core::image::{Image, encode_srgb8, srgb_to_linear};
use crate::{Color, RenderError};

fn exr_error(path: &Path, e: exr::error::Error) -> RenderError {
    match e {
        exr::error::Error::Io(source) => RenderError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => RenderError::Image {
            path: path.to_path_buf(),
            message: other.to_string(),
        },
    }
}

fn image_error(path: &Path, e: image::ImageError) -> RenderError {
    match e {
        image::ImageError::IoError(source) => RenderError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => RenderError::Image {
            path: path.to_path_buf(),
            message: other.to_string(),
        },
    }
}

fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

/// Writes `image` to `path`, choosing the format by extension: `.exr` (linear f32 RGB, exposure not
/// applied) or `.png` (8-bit sRGB after multiplying by `2^exposure_stops`). Any other extension is an
/// error naming the accepted ones.
pub fn write_image(path: &Path, image: &Image, exposure_stops: f32) -> Result<(), RenderError> {
    image.check()?;
    match extension(path).as_str() {
        "exr" => write_exr(path, image),
        "png" => {
            if !exposure_stops.is_finite() {
                return Err(RenderError::invalid(
                    "exposure",
                    exposure_stops,
                    "a finite number of stops",
                ));
            }
            let bytes: Vec<u8> = image
                .pixels
                .iter()
                .flat_map(|c| c.to_array().map(|v| encode_srgb8(v, exposure_stops)))
                .collect();
            let buffer =
                image::RgbImage::from_raw(image.width, image.height, bytes).ok_or_else(|| {
                    RenderError::Image {
                        path: path.to_path_buf(),
                        message: "pixel buffer size does not match the resolution".into(),
                    }
                })?;
            buffer
                .save_with_format(path, image::ImageFormat::Png)
                .map_err(|e| image_error(path, e))
        }
        other => Err(RenderError::Image {
            path: path.to_path_buf(),
            message: format!(
                "unsupported output extension {other:?}: expected .exr (linear HDR) or .png (8-bit sRGB)"
            ),
        }),
    }
}

fn write_exr(path: &Path, image: &Image) -> Result<(), RenderError> {
    use exr::prelude::{Encoding, SpecificChannels, Vec2, WritableImage};
    let w = image.width as usize;
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let c = image.pixels[y * w + x];
        (c.x, c.y, c.z)
    });
    exr::prelude::Image::from_encoded_channels(
        (w, image.height as usize),
        Encoding::SMALL_LOSSLESS,
        channels,
    )
    .write()
    .to_file(path)
    .map_err(|e| exr_error(path, e))
}

/// Reads the first layer holding R, G and B channels of an OpenEXR file as linear RGB (any sample type,
/// converted to f32; other channels ignored). The image is the layer's data window.
pub fn read_exr_rgb(path: &Path) -> Result<Image, RenderError> {
    use exr::prelude::{Error, ReadChannels, ReadLayers, RgbChannels, Vec2};
    let read = exr::prelude::read()
        .no_deep_data()
        .largest_resolution_level()
        .rgb_channels(
            |size: Vec2<usize>, _: &RgbChannels| {
                (
                    size.width(),
                    vec![Color::ZERO; size.width() * size.height()],
                )
            },
            |(w, pixels): &mut (usize, Vec<Color>),
             pos: Vec2<usize>,
             (r, g, b): (f32, f32, f32)| {
                pixels[pos.y() * *w + pos.x()] = Color::new(r, g, b);
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_file(path);
    let image = match read {
        Ok(image) => image,
        Err(Error::Io(source)) => {
            return Err(RenderError::Io {
                path: path.to_path_buf(),
                source,
            });
        }
        Err(e) => {
            return Err(RenderError::Image {
                path: path.to_path_buf(),
                message: format!("not a readable OpenEXR file with R, G, B channels: {e}"),
            });
        }
    };
    let size = image.layer_data.size;
    let (_, pixels) = image.layer_data.channel_data.pixels;
    Ok(Image {
        width: size.width() as u32,
        height: size.height() as u32,
        pixels,
    })
}

/// Reads a texture as linear RGB: `.exr` through [`read_exr_rgb`] and Radiance `.hdr` (RGBE) through
/// the `image` crate (both already linear); `.png`, `.jpg`, `.jpeg` and `.bmp` through the `image` crate (8 or 16 bits, grey or colour, alpha dropped), decoded from sRGB
/// to linear unless `raw` (for data such as normal or roughness maps, which are stored linearly).
pub fn read_image_rgb(path: &Path, raw: bool) -> Result<Image, RenderError> {
    match extension(path).as_str() {
        "exr" => read_exr_rgb(path),
        "hdr" => read_hdr(path),
        "png" | "jpg" | "jpeg" | "bmp" => {
            let decoded = image::ImageReader::open(path)
                .map_err(|source| RenderError::Io {
                    path: path.to_path_buf(),
                    source,
                })?
                .with_guessed_format()
                .map_err(|source| RenderError::Io {
                    path: path.to_path_buf(),
                    source,
                })?
                .decode()
                .map_err(|e| image_error(path, e))?;
            let rgb = decoded.to_rgb32f();
            let convert = |v: f32| if raw { v } else { srgb_to_linear(v) };
            let pixels = rgb
                .pixels()
                .map(|p| Color::new(convert(p.0[0]), convert(p.0[1]), convert(p.0[2])))
                .collect();
            Ok(Image {
                width: rgb.width(),
                height: rgb.height(),
                pixels,
            })
        }
        other => Err(RenderError::Image {
            path: path.to_path_buf(),
            message: format!(
                "unsupported texture extension {other:?}: expected .exr, .hdr, .png, .jpg, .jpeg or .bmp"
            ),
        }),
    }
}

/// Reads a Radiance RGBE (`.hdr`) file as linear RGB. Radiance's header starts with `#?` and the name
/// of the program that wrote it; the `image` crate accepts only `#?RADIANCE`, so another name (such
/// as Mitsuba's `#?RGBE`) is replaced by it before decoding.
fn read_hdr(path: &Path) -> Result<Image, RenderError> {
    let mut bytes = std::fs::read(path).map_err(|source| RenderError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    if bytes.starts_with(b"#?") && !bytes.starts_with(b"#?RADIANCE") {
        let end = bytes
            .iter()
            .position(|&b| b == b'\n')
            .unwrap_or(bytes.len());
        bytes.splice(..end, b"#?RADIANCE".iter().copied());
    }
    let decoded = image::load_from_memory_with_format(&bytes, image::ImageFormat::Hdr)
        .map_err(|e| image_error(path, e))?;
    let rgb = decoded.to_rgb32f();
    Ok(Image {
        width: rgb.width(),
        height: rgb.height(),
        pixels: rgb
            .pixels()
            .map(|p| Color::new(p.0[0], p.0[1], p.0[2]))
            .collect(),
    })
}

/// A texture file's width and height, read from its header without decoding it (for memory
/// estimates before loading): `.exr` (the first layer), `.hdr`, `.png`, `.jpg`, `.jpeg`.
pub fn image_file_size(path: &Path) -> Result<(u32, u32), RenderError> {
    let io = |source| RenderError::Io {
        path: path.to_path_buf(),
        source,
    };
    match extension(path).as_str() {
        "exr" => {
            let meta = exr::meta::MetaData::read_from_file(path, false).map_err(|e| {
                RenderError::Image {
                    path: path.to_path_buf(),
                    message: e.to_string(),
                }
            })?;
            let size =
                meta.headers
                    .first()
                    .map(|h| h.layer_size)
                    .ok_or_else(|| RenderError::Image {
                        path: path.to_path_buf(),
                        message: "no layer".into(),
                    })?;
            Ok((size.width() as u32, size.height() as u32))
        }
        "hdr" => {
            // The resolution line ("-Y H +X W") ends the header.
            use std::io::BufRead;
            let f = std::io::BufReader::new(std::fs::File::open(path).map_err(io)?);
            for line in f.split(b'\n').take(1000) {
                let line = String::from_utf8_lossy(&line.map_err(io)?).into_owned();
                let w: Vec<&str> = line.split_whitespace().collect();
                if let [_, h, _, wd] = w.as_slice()
                    && let (Ok(h), Ok(wd)) = (h.parse::<u32>(), wd.parse::<u32>())
                {
                    return Ok((wd, h));
                }
            }
            Err(RenderError::Image {
                path: path.to_path_buf(),
                message: "no resolution line in the Radiance header".into(),
            })
        }
        _ => image::ImageReader::open(path)
            .map_err(io)?
            .with_guessed_format()
            .map_err(io)?
            .into_dimensions()
            .map_err(|e| image_error(path, e)),
    }
}
