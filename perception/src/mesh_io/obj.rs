//! Wavefront OBJ reader with MTL materials: `v`, `vt`, `f` (any polygon, fan-triangulated;
//! `v`, `v/vt`, `v/vt/vn`, `v//vn`; negative indices count back from the latest element),
//! `mtllib`, `usemtl`; a material's `map_Kd` texture or else its `Kd` colour.
//!
//! `Mesh` keeps attributes per vertex, so an OBJ vertex used with two texture coordinates
//! (a UV seam) becomes two mesh vertices: one per unique (v, vt) pair.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use nalgebra::Point3;

use super::texture::resolve_texture;
use super::MeshOptions;
use densegrasp_core::{DataError, Result};
use densegrasp_core::{Mesh, Texture};

/// Texture coordinates beyond this magnitude are refused: wrapping tiles a texture, but no
/// real mesh tiles it thousands of times; such values are corrupt.
const UV_RANGE: f32 = 1000.0;

/// One face corner: 0-based indices into the file's `v` and `vt` lists.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct Corner {
    v: u32,
    vt: Option<u32>,
}

struct Face {
    corners: Vec<Corner>,
    material: Option<usize>,
    line: usize,
}

#[derive(Default)]
struct Material {
    name: String,
    /// The MTL file that defines it (errors about its texture name this file).
    library: std::path::PathBuf,
    kd: Option<[u8; 3]>,
    map_kd: Option<String>,
}

/// The OBJ file's content, indices resolved and checked.
#[derive(Default)]
struct ObjData {
    positions: Vec<Point3<f64>>,
    uvs: Vec<[f32; 2]>,
    normal_count: usize,
    faces: Vec<Face>,
    materials: Vec<Material>,
}

pub(super) fn load(path: &Path, options: &MeshOptions) -> Result<Mesh> {
    let text = std::fs::read_to_string(path).map_err(|e| DataError::io(path, e))?;
    let data = parse(path, &text, options)?;
    let texture = data.texture(path)?;
    data.build(path, texture, options)
}

fn parse(path: &Path, text: &str, options: &MeshOptions) -> Result<ObjData> {
    let scale = options.unit.metres_per_unit();
    let mut data = ObjData::default();
    let mut current_material = None;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let fail = |m: String| DataError::format(path, format!("line {line}"), m);
        let mut words = raw.split_ascii_whitespace();
        match words.next() {
            Some("v") => {
                let [x, y, z] = numbers::<3>(&mut words).map_err(fail)?;
                data.positions.push(Point3::new(x, y, z) * scale);
            }
            Some("vt") => {
                let [u, v] = numbers::<2>(&mut words).map_err(fail)?;
                data.uvs.push([u as f32, v as f32]);
            }
            Some("vn") => data.normal_count += 1,
            Some("f") => {
                let corners = words
                    .map(|w| data.corner(w))
                    .collect::<std::result::Result<Vec<_>, _>>()
                    .map_err(fail)?;
                if corners.len() < 3 {
                    return Err(fail(format!(
                        "a face needs 3 or more vertices, got {}",
                        corners.len()
                    )));
                }
                data.faces.push(Face {
                    corners,
                    material: current_material,
                    line,
                });
            }
            Some("mtllib" | "usemtl") if options.geometry_only => {}
            Some("mtllib") => {
                let file = rest_of_line(raw, "mtllib");
                let mtl = path.parent().unwrap_or(Path::new(".")).join(file);
                if !mtl.is_file() {
                    return Err(DataError::format(
                        path,
                        format!("line {line}: mtllib"),
                        format!("the material file {} does not exist", mtl.display()),
                    ));
                }
                load_materials(&mtl, &mut data.materials)?;
            }
            Some("usemtl") => {
                let name = rest_of_line(raw, "usemtl");
                current_material = data.materials.iter().position(|m| m.name == name);
                if current_material.is_none() {
                    tracing::warn!(file = %path.display(), line, material = name, "unknown material");
                }
            }
            _ => {} // comments, groups, smoothing, lines and points: not part of the surface
        }
    }
    if data.faces.is_empty() {
        return Err(DataError::format(path, "f", "the file has no faces"));
    }
    Ok(data)
}

fn rest_of_line<'a>(raw: &'a str, keyword: &str) -> &'a str {
    raw.trim_start()[keyword.len()..].trim()
}

/// The first N numbers of a statement; extra values (w, vertex colours) are ignored.
fn numbers<const N: usize>(
    words: &mut std::str::SplitAsciiWhitespace,
) -> std::result::Result<[f64; N], String> {
    let mut out = [0.0; N];
    for v in &mut out {
        let w = words.next().ok_or(format!("expected {N} numbers"))?;
        *v = w
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or(format!("`{w}` is not a finite number"))?;
    }
    Ok(out)
}

impl ObjData {
    /// Parses `v`, `v/vt`, `v/vt/vn` or `v//vn` against the elements read so far.
    fn corner(&self, word: &str) -> std::result::Result<Corner, String> {
        let mut parts = word.split('/');
        let v = resolve(parts.next(), "v", self.positions.len(), word)?
            .ok_or(format!("face corner `{word}` has no vertex index"))?;
        let vt = resolve(parts.next(), "vt", self.uvs.len(), word)?;
        resolve(parts.next(), "vn", self.normal_count, word)?;
        Ok(Corner { v, vt })
    }

    /// The one texture the used materials name (loaded), or `None` for an untextured mesh.
    fn texture(&self, path: &Path) -> Result<Option<Arc<Texture>>> {
        let mut named: Vec<&Material> = self
            .faces
            .iter()
            .filter_map(|f| f.material)
            .map(|m| &self.materials[m])
            .filter(|m| m.map_kd.is_some())
            .collect();
        named.sort_by_key(|m| m.map_kd.as_deref());
        named.dedup_by_key(|m| m.map_kd.as_deref());
        let material = match named.as_slice() {
            [] => return Ok(None),
            [one] => one,
            _ => {
                return Err(DataError::format(
                    path,
                    "usemtl",
                    "faces use more than one texture; one texture per mesh is supported",
                ))
            }
        };
        let file = material.map_kd.as_deref().unwrap_or_default();
        let library = &material.library;
        let texture_path = library.parent().unwrap_or(Path::new(".")).join(file);
        let field = format!("material `{}`.map_Kd", material.name);
        let texture = resolve_texture(&texture_path, library, &field)?;
        if let Some(face) = self.faces.iter().find(|f| {
            f.material
                .and_then(|m| self.materials[m].map_kd.as_ref())
                .is_none()
                || f.corners.iter().any(|c| c.vt.is_none())
        }) {
            return Err(DataError::format(
                path,
                format!("line {}", face.line),
                "in a textured mesh every face needs the texture and texture coordinates",
            ));
        }
        if let Some((i, uv)) = self.uvs.iter().enumerate().find(|(_, uv)| {
            !uv.iter()
                .all(|c| c.is_finite() && (-UV_RANGE..=UV_RANGE).contains(c))
        }) {
            return Err(DataError::format(
                path,
                format!("vt {}", i + 1),
                format!("texture coordinate {uv:?} lies outside ±{UV_RANGE} (tiling that far is a broken file)"),
            ));
        }
        Ok(Some(texture))
    }

    /// Splits vertices per unique (v, vt) pair when textured, per (v, material) otherwise.
    fn build(
        self,
        path: &Path,
        texture: Option<Arc<Texture>>,
        options: &MeshOptions,
    ) -> Result<Mesh> {
        let textured = texture.is_some();
        let color_of = |material: Option<usize>| {
            material
                .and_then(|m| self.materials[m].kd)
                .or(options.fallback_color)
        };
        let colored = !textured && self.faces.iter().any(|f| color_of(f.material).is_some());
        let mut index: HashMap<(u32, Option<u32>, Option<usize>), u32> = HashMap::new();
        let mut mesh = Mesh {
            positions: Vec::new(),
            triangles: Vec::new(),
            colors: colored.then(Vec::new),
            uvs: textured.then(Vec::new),
            texture,
        };
        for face in &self.faces {
            let mut ids = Vec::with_capacity(face.corners.len());
            for c in &face.corners {
                let key = if textured {
                    (c.v, c.vt, None)
                } else {
                    (c.v, None, face.material)
                };
                let next = mesh.positions.len() as u32;
                let id = *index.entry(key).or_insert_with(|| {
                    mesh.positions.push(self.positions[c.v as usize]);
                    if let (Some(uvs), Some(vt)) = (mesh.uvs.as_mut(), c.vt) {
                        uvs.push(self.uvs[vt as usize]);
                    }
                    if let Some(colors) = mesh.colors.as_mut() {
                        // Mid grey, as `Mesh::vertex_color` uses for "no colour".
                        colors.push(color_of(face.material).unwrap_or([128, 128, 128]));
                    }
                    next
                });
                ids.push(id);
            }
            for k in 1..ids.len() - 1 {
                mesh.triangles.push([ids[0], ids[k], ids[k + 1]]);
            }
        }
        if mesh.positions.len() > u32::MAX as usize {
            return Err(DataError::format(path, "f", "too many vertices"));
        }
        Ok(mesh)
    }
}

/// A 1-based (or negative, relative) OBJ index → 0-based; `None` when the slot is empty.
fn resolve(
    part: Option<&str>,
    kind: &str,
    count: usize,
    word: &str,
) -> std::result::Result<Option<u32>, String> {
    let Some(text) = part.filter(|t| !t.is_empty()) else {
        return Ok(None);
    };
    let i: i64 = text
        .parse()
        .map_err(|_| format!("`{word}`: `{text}` is not a {kind} index"))?;
    let resolved = if i > 0 { i - 1 } else { count as i64 + i };
    if i == 0 || resolved < 0 || resolved >= count as i64 {
        return Err(format!(
            "`{word}`: {kind} index {i} is out of range ({count} {kind} defined so far)"
        ));
    }
    Ok(Some(resolved as u32))
}

/// Appends the materials of an MTL file.
fn load_materials(mtl: &Path, out: &mut Vec<Material>) -> Result<()> {
    let text = std::fs::read_to_string(mtl).map_err(|e| DataError::io(mtl, e))?;
    for (i, raw) in text.lines().enumerate() {
        let fail = |m: String| DataError::format(mtl, format!("line {}", i + 1), m);
        let mut words = raw.split_ascii_whitespace();
        match words.next() {
            Some("newmtl") => out.push(Material {
                name: rest_of_line(raw, "newmtl").to_string(),
                library: mtl.to_path_buf(),
                ..Material::default()
            }),
            Some(keyword @ ("Kd" | "map_Kd")) => {
                let material = out
                    .last_mut()
                    .ok_or_else(|| fail(format!("`{keyword}` before any `newmtl`")))?;
                if keyword == "Kd" {
                    let rgb = numbers::<3>(&mut words).map_err(fail)?;
                    material.kd = Some(rgb.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8));
                } else {
                    // Options (`-s 1 1 1`, …) precede the file name, the last word.
                    let file = words
                        .last()
                        .ok_or_else(|| fail("`map_Kd` without a file".into()))?;
                    material.map_kd = Some(file.to_string());
                }
            }
            _ => {}
        }
    }
    Ok(())
}
