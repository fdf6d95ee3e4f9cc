//! Files: images (EXR, PNG, JPEG), meshes (OBJ, PLY) and, with the `progress` feature, the progress
//! bar. Behind the default `io` feature: the core renders without any of it (and builds for wasm32).
//! Partial-film files are in [`crate::film`] (`film/exr.rs`), also under `io`.

mod image;
mod mesh;

pub use image::{image_file_size, read_exr_rgb, read_image_rgb, write_image};
pub use mesh::{MeshFileSize, mesh_file_size};
