//! Mesh files → [`Mesh`] in metres: OBJ (+ MTL, one UV texture) and PLY (ascii or binary,
//! vertex colours or a `TextureFile` texture); and a PLY writer for BOP models.
//!
//! ```no_run
//! use perception::mesh_io::{load_mesh, load_mesh_with, write_ply, LengthUnit, MeshOptions};
//! # fn main() -> densegrasp_core::Result<()> {
//! let banana = load_mesh("models/011_banana/textured.obj", LengthUnit::Metres)?;
//! // The shape alone (materials and textures not read), one colour on every vertex.
//! let can = load_mesh_with(
//!     "models/005_tomato_soup_can/textured.obj",
//!     &MeshOptions { fallback_color: Some([200, 30, 30]), ..MeshOptions::geometry_only(LengthUnit::Metres) },
//! )?;
//! write_ply("obj_000001.ply", &banana, LengthUnit::Millimetres)?;
//! # Ok(()) }
//! ```

mod obj;
mod ply_read;
mod ply_write;
mod texture;
mod unit;

use std::path::Path;

pub use ply_write::write_ply;
pub use texture::load_texture;
pub use unit::LengthUnit;

use densegrasp_core::Mesh;
use densegrasp_core::{DataError, Result};

/// How to read a mesh file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshOptions {
    /// Unit of the coordinates in the file.
    pub unit: LengthUnit,
    /// Colour for a mesh without colour information (no texture, no `Kd`, no vertex
    /// colours); `None` leaves such a mesh uncoloured.
    pub fallback_color: Option<[u8; 3]>,
    /// Read the shape only: MTL files, textures and vertex colours are not read (for meshes
    /// that get their look elsewhere, such as randomly painted distractors). Otherwise every
    /// file a mesh names must exist: a missing MTL or texture is an error naming it.
    pub geometry_only: bool,
}

impl MeshOptions {
    /// Strict loading: every file the mesh names must exist.
    pub fn strict(unit: LengthUnit) -> Self {
        Self {
            unit,
            fallback_color: None,
            geometry_only: false,
        }
    }

    /// The shape alone: materials, textures and colours skipped.
    pub fn geometry_only(unit: LengthUnit) -> Self {
        Self {
            geometry_only: true,
            ..Self::strict(unit)
        }
    }
}

/// Loads an `.obj` or `.ply` mesh, strictly (see [`MeshOptions::strict`]).
pub fn load_mesh(path: impl AsRef<Path>, unit: LengthUnit) -> Result<Mesh> {
    load_mesh_with(path, &MeshOptions::strict(unit))
}

/// Loads an `.obj` or `.ply` mesh (by extension) and checks it (`Mesh::validate`); errors
/// name the file and where in it the problem is.
pub fn load_mesh_with(path: impl AsRef<Path>, options: &MeshOptions) -> Result<Mesh> {
    let path = path.as_ref();
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let mesh = match extension.as_deref() {
        Some("obj") => obj::load(path, options)?,
        Some("ply") => ply_read::load(path, options)?,
        _ => {
            return Err(DataError::format(
                path,
                "extension",
                "unknown mesh format (expected .obj or .ply)",
            ))
        }
    };
    mesh.validate("mesh").map_err(|e| e.in_file(path))?;
    Ok(mesh)
}

#[cfg(test)]
mod tests;
