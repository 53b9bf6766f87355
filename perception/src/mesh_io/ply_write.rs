//! PLY writer: binary little endian, float positions in a chosen unit, vertex colours.

use std::path::Path;

use super::LengthUnit;
use densegrasp_core::write_atomic;
use densegrasp_core::Mesh;
use densegrasp_core::{DataError, Result};

/// Writes `mesh` as a binary little-endian PLY with coordinates in `unit` (as `float`, the BOP
/// convention) and, when the mesh has a texture or vertex colours, `red green blue` per vertex
/// (a texture is baked: each vertex gets the texel at its UV). Faces are
/// `list uchar int vertex_indices`. Written atomically.
pub fn write_ply(path: impl AsRef<Path>, mesh: &Mesh, unit: LengthUnit) -> Result<()> {
    let path = path.as_ref();
    mesh.validate(&path.display().to_string())?;
    if mesh.positions.len() > i32::MAX as usize {
        return Err(DataError::invalid(
            format!("{}.positions", path.display()),
            "too many vertices for PLY `int` indices",
        ));
    }
    let colors = (mesh.texture.is_some() || mesh.colors.is_some()).then(|| {
        (0..mesh.positions.len())
            .map(|i| mesh.vertex_color(i))
            .collect::<Vec<_>>()
    });
    let mut header = format!(
        "ply\nformat binary_little_endian 1.0\ncomment densegrasp perception, units: {unit}\n\
         element vertex {}\nproperty float x\nproperty float y\nproperty float z\n",
        mesh.positions.len()
    );
    if colors.is_some() {
        header.push_str("property uchar red\nproperty uchar green\nproperty uchar blue\n");
    }
    header.push_str(&format!(
        "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
        mesh.triangles.len()
    ));

    let vertex_size = 12 + if colors.is_some() { 3 } else { 0 };
    let mut bytes = Vec::with_capacity(
        header.len() + vertex_size * mesh.positions.len() + 13 * mesh.triangles.len(),
    );
    bytes.extend_from_slice(header.as_bytes());
    let per_metre = 1.0 / unit.metres_per_unit();
    for (i, p) in mesh.positions.iter().enumerate() {
        for c in p.coords.iter() {
            bytes.extend_from_slice(&((c * per_metre) as f32).to_le_bytes());
        }
        if let Some(colors) = &colors {
            bytes.extend_from_slice(&colors[i]);
        }
    }
    for t in &mesh.triangles {
        bytes.push(3);
        for &i in t {
            // In range: validated above against a vertex count that fits an i32.
            bytes.extend_from_slice(&(i as i32).to_le_bytes());
        }
    }
    write_atomic(path, &bytes)
}
