//! A reader for the subset of MATLAB v5 MAT-files that YCB-Video's `-meta.mat` uses: top-level
//! numeric matrices (any numeric storage type, converted to f64), possibly zlib-compressed
//! (miCOMPRESSED). Cells, structs, strings and sparse matrices are skipped.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

use densegrasp_core::{DataError, Result};

const HEADER_LEN: usize = 128;
const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;
/// mxDOUBLE_CLASS ..= mxUINT64_CLASS are the numeric array classes.
const NUMERIC_CLASSES: std::ops::RangeInclusive<u8> = 6..=15;

/// A numeric array: `dims` as MATLAB gives them, `data` in column-major order.
#[derive(Clone, Debug, PartialEq)]
pub struct MatArray {
    /// Size along each axis as the file gives it (MATLAB stores at least two; a 3×4×N pose
    /// stack is `[3, 4, N]`).
    pub dims: Vec<usize>,
    /// The elements converted to f64, column-major (first index fastest).
    pub data: Vec<f64>,
}

impl MatArray {
    /// Element at a column-major multi-index.
    pub fn at(&self, index: &[usize]) -> Option<f64> {
        let mut offset = 0;
        let mut stride = 1;
        for (k, &i) in index.iter().enumerate() {
            let dim = self.dims.get(k).copied().unwrap_or(1);
            if i >= dim {
                return None;
            }
            offset += i * stride;
            stride *= dim;
        }
        self.data.get(offset).copied()
    }
}

/// Reads every top-level numeric matrix of a MAT-file, keyed by variable name.
pub fn read_mat_file(path: &Path) -> Result<BTreeMap<String, MatArray>> {
    let bytes = std::fs::read(path).map_err(|e| DataError::io(path, e))?;
    parse_mat(path, &bytes)
}

/// Parses the bytes of a little-endian MAT-file (v5, optionally zlib-compressed elements)
/// into its top-level numeric matrices by name; `path` names the file in errors.
pub fn parse_mat(path: &Path, bytes: &[u8]) -> Result<BTreeMap<String, MatArray>> {
    let err = |field: &str, msg: String| DataError::format(path, field, msg);
    if bytes.len() < HEADER_LEN || !bytes.starts_with(b"MATLAB 5.0 MAT-file") {
        return Err(err("header", "not a MATLAB 5.0 MAT-file".into()));
    }
    if &bytes[126..128] != b"IM" {
        return Err(err(
            "header.endian",
            "only little-endian MAT-files are supported".into(),
        ));
    }
    let mut out = BTreeMap::new();
    let mut reader = Cursor {
        path,
        bytes,
        pos: HEADER_LEN,
    };
    while reader.pos < bytes.len() {
        let (ty, body) = reader.element()?;
        let matrix = match ty {
            MI_COMPRESSED => {
                let mut inflated = Vec::new();
                flate2::read::ZlibDecoder::new(body)
                    .read_to_end(&mut inflated)
                    .map_err(|e| err("miCOMPRESSED", format!("zlib stream is corrupt: {e}")))?;
                let mut inner = Cursor {
                    path,
                    bytes: &inflated,
                    pos: 0,
                };
                let (ty, body) = inner.element()?;
                (ty == MI_MATRIX)
                    .then(|| parse_matrix(path, body))
                    .transpose()?
                    .flatten()
            }
            MI_MATRIX => parse_matrix(path, body)?,
            _ => None,
        };
        if let Some((name, array)) = matrix {
            out.insert(name, array);
        }
    }
    Ok(out)
}

struct Cursor<'a> {
    path: &'a Path,
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Cursor<'a> {
    fn u32_at(&self, pos: usize) -> Result<u32> {
        self.bytes
            .get(pos..pos + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .ok_or_else(|| {
                DataError::format(self.path, "element", format!("truncated at byte {pos}"))
            })
    }

    /// Next data element: (type, body). Handles the small-element format (data packed in the
    /// tag) and the 8-byte alignment of regular elements (compressed ones are not padded).
    fn element(&mut self) -> Result<(u32, &'a [u8])> {
        let first = self.u32_at(self.pos)?;
        if first >> 16 != 0 {
            let (ty, len) = (first & 0xffff, (first >> 16) as usize);
            if len > 4 {
                return Err(DataError::format(
                    self.path,
                    "element",
                    format!("small element of {len} bytes at byte {}", self.pos),
                ));
            }
            let body = &self.bytes[self.pos + 4..(self.pos + 4 + len).min(self.bytes.len())];
            self.pos += 8;
            return Ok((ty, body));
        }
        let len = self.u32_at(self.pos + 4)? as usize;
        let start = self.pos + 8;
        let body = self.bytes.get(start..start + len).ok_or_else(|| {
            DataError::format(
                self.path,
                "element",
                format!(
                    "element at byte {} claims {len} bytes past the end",
                    self.pos
                ),
            )
        })?;
        self.pos = if first == MI_COMPRESSED {
            start + len
        } else {
            start + len.div_ceil(8) * 8
        };
        Ok((first, body))
    }
}

/// Parses a miMATRIX body; `None` for classes other than numeric, and for complex arrays.
fn parse_matrix(path: &Path, body: &[u8]) -> Result<Option<(String, MatArray)>> {
    let mut c = Cursor {
        path,
        bytes: body,
        pos: 0,
    };
    let (_, flags) = c.element()?;
    let class = *flags
        .first()
        .ok_or_else(|| DataError::format(path, "array flags", "empty"))?;
    let is_complex = flags.get(1).is_some_and(|f| f & 0x08 != 0);
    let (_, dims_raw) = c.element()?;
    let dims: Vec<usize> = dims_raw
        .chunks_exact(4)
        .map(|b| i32::from_le_bytes([b[0], b[1], b[2], b[3]]).max(0) as usize)
        .collect();
    let (_, name_raw) = c.element()?;
    let name = String::from_utf8_lossy(name_raw).into_owned();
    if !NUMERIC_CLASSES.contains(&class) || is_complex {
        return Ok(None);
    }
    let (ty, real) = c.element()?;
    let data = decode_numbers(ty, real).ok_or_else(|| {
        DataError::format(
            path,
            format!("{name}.data"),
            format!("unsupported storage type {ty}"),
        )
    })?;
    let expected: usize = dims.iter().product();
    if data.len() != expected {
        return Err(DataError::format(
            path,
            format!("{name}.data"),
            format!("{} values for dimensions {dims:?}", data.len()),
        ));
    }
    Ok(Some((name, MatArray { dims, data })))
}

/// MAT-files may store a double array in a narrower type (e.g. miUINT8); widen to f64.
fn decode_numbers(ty: u32, raw: &[u8]) -> Option<Vec<f64>> {
    fn each<const N: usize>(raw: &[u8], f: impl Fn([u8; N]) -> f64) -> Vec<f64> {
        raw.chunks_exact(N)
            .map(|b| f(b.try_into().unwrap_or([0; N])))
            .collect()
    }
    Some(match ty {
        1 => raw.iter().map(|&b| f64::from(b as i8)).collect(),
        2 => raw.iter().map(|&b| f64::from(b)).collect(),
        3 => each::<2>(raw, |b| f64::from(i16::from_le_bytes(b))),
        4 => each::<2>(raw, |b| f64::from(u16::from_le_bytes(b))),
        5 => each::<4>(raw, |b| f64::from(i32::from_le_bytes(b))),
        6 => each::<4>(raw, |b| f64::from(u32::from_le_bytes(b))),
        7 => each::<4>(raw, |b| f64::from(f32::from_le_bytes(b))),
        9 => each::<8>(raw, f64::from_le_bytes),
        12 => each::<8>(raw, |b| i64::from_le_bytes(b) as f64),
        13 => each::<8>(raw, |b| u64::from_le_bytes(b) as f64),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn tag(ty: u32, body: &[u8]) -> Vec<u8> {
        let mut v = Vec::new();
        v.extend(ty.to_le_bytes());
        v.extend((body.len() as u32).to_le_bytes());
        v.extend(body);
        v.resize(v.len().div_ceil(8) * 8, 0);
        v
    }

    /// A miMATRIX element of class double with the values stored as `storage` bytes.
    fn matrix(name: &str, dims: &[i32], storage: u32, values: &[u8]) -> Vec<u8> {
        let mut body = tag(6, &[6, 0, 0, 0, 0, 0, 0, 0]);
        body.extend(tag(
            5,
            &dims
                .iter()
                .flat_map(|d| d.to_le_bytes())
                .collect::<Vec<_>>(),
        ));
        body.extend(tag(1, name.as_bytes()));
        body.extend(tag(storage, values));
        tag(MI_MATRIX, &body)
    }

    fn header() -> Vec<u8> {
        let mut h = b"MATLAB 5.0 MAT-file, test".to_vec();
        h.resize(124, b' ');
        h.extend([0, 1, b'I', b'M']);
        h
    }

    #[test]
    fn plain_and_compressed_matrices_with_narrow_storage() {
        let doubles: Vec<u8> = [1.5f64, -2.0, 3.25, 4.0, 5.0, 6.0]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let mut file = header();
        file.extend(matrix("poses", &[2, 3], 9, &doubles));
        let plain = matrix("cls_indexes", &[3, 1], 2, &[1, 4, 10]);
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        z.write_all(&plain).unwrap();
        let compressed = z.finish().unwrap();
        file.extend(15u32.to_le_bytes());
        file.extend((compressed.len() as u32).to_le_bytes());
        file.extend(&compressed);
        let vars = parse_mat(Path::new("t.mat"), &file).unwrap();
        let poses = &vars["poses"];
        assert_eq!(poses.dims, vec![2, 3]);
        // Column-major: (row 1, column 1) is the fourth stored value.
        assert_eq!(poses.at(&[1, 1]), Some(4.0));
        assert_eq!(poses.at(&[0, 2]), Some(5.0));
        assert_eq!(poses.at(&[2, 0]), None);
        assert_eq!(vars["cls_indexes"].data, vec![1.0, 4.0, 10.0]);
    }

    #[test]
    fn corrupt_files_are_errors_naming_the_file() {
        assert!(parse_mat(Path::new("x.mat"), b"hello")
            .unwrap_err()
            .to_string()
            .contains("x.mat"));
        let mut file = header();
        file.extend(14u32.to_le_bytes());
        file.extend(1000u32.to_le_bytes());
        let err = parse_mat(Path::new("y.mat"), &file)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("y.mat") && err.contains("past the end"),
            "{err}"
        );
        let mut file = header();
        file.extend(15u32.to_le_bytes());
        file.extend(4u32.to_le_bytes());
        file.extend([1, 2, 3, 4]);
        assert!(parse_mat(Path::new("z.mat"), &file)
            .unwrap_err()
            .to_string()
            .contains("zlib"));
    }
}
