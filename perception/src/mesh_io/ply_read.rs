//! PLY reader: ascii and binary (little or big endian), any elements, picking out vertex
//! positions, colours and texture coordinates and the face lists (polygons fan-triangulated).

use std::path::Path;
use std::str::SplitAsciiWhitespace;

use nalgebra::Point3;

use super::texture::resolve_texture;
use super::MeshOptions;
use densegrasp_core::Mesh;
use densegrasp_core::{DataError, Result};

#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Self::I8,
            "uchar" | "uint8" => Self::U8,
            "short" | "int16" => Self::I16,
            "ushort" | "uint16" => Self::U16,
            "int" | "int32" => Self::I32,
            "uint" | "uint32" => Self::U32,
            "float" | "float32" => Self::F32,
            "double" | "float64" => Self::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }
}

#[derive(Debug)]
enum Property {
    Scalar {
        name: String,
        ty: Scalar,
    },
    List {
        name: String,
        count: Scalar,
        item: Scalar,
    },
}

impl Property {
    fn name(&self) -> &str {
        match self {
            Self::Scalar { name, .. } | Self::List { name, .. } => name,
        }
    }
}

#[derive(Debug)]
struct Element {
    name: String,
    count: usize,
    properties: Vec<Property>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Encoding {
    Ascii,
    BinaryLittleEndian,
    BinaryBigEndian,
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    texture_file: Option<String>,
    /// Byte offset of the body.
    body_start: usize,
}

/// Loads a PLY file into a mesh in metres.
pub(super) fn load(path: &Path, options: &MeshOptions) -> Result<Mesh> {
    let bytes = std::fs::read(path).map_err(|e| DataError::io(path, e))?;
    let fail = |field: &str, message: String| DataError::format(path, field, message);
    let header = parse_header(&bytes).map_err(|m| fail("header", m))?;
    let body = &bytes[header.body_start..];
    let mut reader = match header.encoding {
        Encoding::Ascii => Body::Ascii(
            std::str::from_utf8(body)
                .map_err(|e| fail("body", format!("ascii body is not text: {e}")))?
                .split_ascii_whitespace(),
        ),
        Encoding::BinaryLittleEndian | Encoding::BinaryBigEndian => Body::Binary {
            bytes: body,
            pos: 0,
            big_endian: header.encoding == Encoding::BinaryBigEndian,
        },
    };

    let scale = options.unit.metres_per_unit();
    let mut geometry = Geometry::default();
    for element in &header.elements {
        let mut values = Vec::with_capacity(element.properties.len());
        let mut list = Vec::new();
        let layout = VertexLayout::of(element);
        for row in 0..element.count {
            values.clear();
            for property in &element.properties {
                let at =
                    |e: String| fail(&format!("{}[{row}].{}", element.name, property.name()), e);
                match property {
                    Property::Scalar { ty, .. } => values.push(reader.read(*ty).map_err(at)?),
                    Property::List { name, count, item } => {
                        let n = reader.read(*count).map_err(at)?;
                        list.clear();
                        for _ in 0..as_index(n).map_err(at)? {
                            list.push(reader.read(*item).map_err(at)?);
                        }
                        if element.name == "face" && is_face_list(name) {
                            geometry.add_face(&list).map_err(at)?;
                        }
                    }
                }
            }
            if element.name == "vertex" {
                geometry.add_vertex(&layout, &values, scale);
            }
        }
    }
    geometry.finish(path, header.texture_file.as_deref(), options)
}

fn is_face_list(name: &str) -> bool {
    name == "vertex_indices" || name == "vertex_index"
}

fn as_index(v: f64) -> std::result::Result<u32, String> {
    if v >= 0.0 && v <= f64::from(u32::MAX) && v.fract() == 0.0 {
        Ok(v as u32)
    } else {
        Err(format!("{v} is not a valid count or index"))
    }
}

/// Where the vertex attributes sit among a vertex element's scalar values.
struct VertexLayout {
    position: Option<[usize; 3]>,
    /// Channel indices, and whether they are floats in [0, 1] rather than bytes.
    color: Option<([usize; 3], bool)>,
    uv: Option<[usize; 2]>,
}

impl VertexLayout {
    fn of(element: &Element) -> Self {
        // Indices among the scalar values only: lists are not pushed to `values`.
        let scalars: Vec<(&str, Scalar)> = element
            .properties
            .iter()
            .filter_map(|p| match p {
                Property::Scalar { name, ty } => Some((name.as_str(), *ty)),
                Property::List { .. } => None,
            })
            .collect();
        let find = |names: &[&str]| scalars.iter().position(|(n, _)| names.contains(n));
        let position = find(&["x"]).zip(find(&["y"])).zip(find(&["z"]));
        let color = find(&["red", "diffuse_red"])
            .zip(find(&["green", "diffuse_green"]))
            .zip(find(&["blue", "diffuse_blue"]));
        let uv = find(&["texture_u", "s"]).zip(find(&["texture_v", "t"]));
        Self {
            position: position.map(|((x, y), z)| [x, y, z]),
            color: color
                .map(|((r, g), b)| ([r, g, b], matches!(scalars[r].1, Scalar::F32 | Scalar::F64))),
            uv: uv.map(|(u, v)| [u, v]),
        }
    }
}

/// What the mesh needs from the elements, gathered while reading.
#[derive(Default)]
struct Geometry {
    positions: Vec<Point3<f64>>,
    colors: Vec<[u8; 3]>,
    uvs: Vec<[f32; 2]>,
    triangles: Vec<[u32; 3]>,
}

impl Geometry {
    fn add_vertex(&mut self, layout: &VertexLayout, values: &[f64], scale: f64) {
        if let Some([x, y, z]) = layout.position {
            self.positions
                .push(Point3::new(values[x], values[y], values[z]) * scale);
        }
        if let Some(([r, g, b], is_float)) = layout.color {
            let channel = |v: f64| {
                let v = if is_float { v * 255.0 } else { v };
                v.round().clamp(0.0, 255.0) as u8
            };
            self.colors
                .push([channel(values[r]), channel(values[g]), channel(values[b])]);
        }
        if let Some([u, v]) = layout.uv {
            self.uvs.push([values[u] as f32, values[v] as f32]);
        }
    }

    fn add_face(&mut self, corners: &[f64]) -> std::result::Result<(), String> {
        if corners.len() < 3 {
            return Err(format!(
                "a face needs 3 or more vertices, got {}",
                corners.len()
            ));
        }
        let first = as_index(corners[0])?;
        for pair in corners[1..].windows(2) {
            self.triangles
                .push([first, as_index(pair[0])?, as_index(pair[1])?]);
        }
        Ok(())
    }

    fn finish(
        self,
        path: &Path,
        texture_file: Option<&str>,
        options: &MeshOptions,
    ) -> Result<Mesh> {
        if self.positions.is_empty() {
            return Err(DataError::format(
                path,
                "vertex",
                "no vertices with x, y, z properties",
            ));
        }
        let n = self.positions.len();
        let mut colors = (!self.colors.is_empty() && !options.geometry_only).then_some(self.colors);
        let uvs = (!self.uvs.is_empty()).then_some(self.uvs);
        let texture = match (texture_file, &uvs) {
            (Some(file), Some(_)) if !options.geometry_only => {
                let dir = path.parent().unwrap_or(Path::new("."));
                Some(resolve_texture(
                    &dir.join(file),
                    path,
                    "comment TextureFile",
                )?)
            }
            _ => None,
        };
        if texture.is_none() && colors.is_none() {
            colors = options.fallback_color.map(|c| vec![c; n]);
        }
        Ok(Mesh {
            positions: self.positions,
            triangles: self.triangles,
            colors,
            uvs: texture.as_ref().and(uvs),
            texture,
        })
    }
}

fn parse_header(bytes: &[u8]) -> std::result::Result<Header, String> {
    const END: &[u8] = b"end_header";
    let end = bytes
        .windows(END.len())
        .position(|w| w == END)
        .ok_or("no `end_header` line (file truncated or not a PLY file)")?;
    let mut body_start = end + END.len();
    if bytes.get(body_start) == Some(&b'\r') {
        body_start += 1;
    }
    if bytes.get(body_start) == Some(&b'\n') {
        body_start += 1;
    }
    let text = std::str::from_utf8(&bytes[..end]).map_err(|_| "header is not text")?;
    let mut lines = text.lines().map(str::trim);
    if lines.next() != Some("ply") {
        return Err("the file does not start with `ply`".into());
    }
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut texture_file = None;
    for line in lines {
        let words: Vec<&str> = line.split_ascii_whitespace().collect();
        match words.as_slice() {
            [] => {}
            ["format", kind, _version] => {
                encoding = Some(match *kind {
                    "ascii" => Encoding::Ascii,
                    "binary_little_endian" => Encoding::BinaryLittleEndian,
                    "binary_big_endian" => Encoding::BinaryBigEndian,
                    other => return Err(format!("unknown format `{other}`")),
                })
            }
            ["comment", "TextureFile", file @ ..] => texture_file = Some(file.join(" ")),
            ["comment", ..] | ["obj_info", ..] => {}
            ["element", name, count] => elements.push(Element {
                name: (*name).to_string(),
                count: count
                    .parse()
                    .map_err(|_| format!("element `{name}` has a bad count `{count}`"))?,
                properties: Vec::new(),
            }),
            ["property", rest @ ..] => {
                let element = elements
                    .last_mut()
                    .ok_or("a property comes before any element")?;
                let ty = |name: &str| {
                    Scalar::parse(name).ok_or_else(|| format!("unknown property type `{name}`"))
                };
                let property = match rest {
                    ["list", count, item, name] => Property::List {
                        name: (*name).to_string(),
                        count: ty(count)?,
                        item: ty(item)?,
                    },
                    [t, name] => Property::Scalar {
                        name: (*name).to_string(),
                        ty: ty(t)?,
                    },
                    _ => return Err(format!("malformed line `{line}`")),
                };
                element.properties.push(property);
            }
            _ => return Err(format!("unexpected line `{line}`")),
        }
    }
    Ok(Header {
        encoding: encoding.ok_or("no `format` line")?,
        elements,
        texture_file,
        body_start,
    })
}

/// The body's values, read one scalar at a time.
enum Body<'a> {
    Ascii(SplitAsciiWhitespace<'a>),
    Binary {
        bytes: &'a [u8],
        pos: usize,
        big_endian: bool,
    },
}

impl Body<'_> {
    fn read(&mut self, ty: Scalar) -> std::result::Result<f64, String> {
        match self {
            Self::Ascii(words) => {
                let word = words
                    .next()
                    .ok_or("unexpected end of data (file truncated)")?;
                word.parse::<f64>()
                    .map_err(|_| format!("`{word}` is not a number"))
            }
            Self::Binary {
                bytes,
                pos,
                big_endian,
            } => {
                let n = ty.size();
                let raw = bytes
                    .get(*pos..*pos + n)
                    .ok_or("unexpected end of data (file truncated)")?;
                *pos += n;
                let mut b = [0u8; 8];
                b[..n].copy_from_slice(raw);
                if *big_endian {
                    b[..n].reverse();
                }
                Ok(match ty {
                    Scalar::I8 => f64::from(b[0] as i8),
                    Scalar::U8 => f64::from(b[0]),
                    Scalar::I16 => f64::from(i16::from_le_bytes([b[0], b[1]])),
                    Scalar::U16 => f64::from(u16::from_le_bytes([b[0], b[1]])),
                    Scalar::I32 => f64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])),
                    Scalar::U32 => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
                    Scalar::F32 => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
                    Scalar::F64 => f64::from_le_bytes(b),
                })
            }
        }
    }
}
