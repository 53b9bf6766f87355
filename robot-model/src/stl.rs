//! A minimal STL reader (binary and ASCII) for collision meshes.

/// The vertices of an STL file, three per triangle, in the file's units.
pub fn read_stl_vertices(bytes: &[u8]) -> Result<Vec<[f64; 3]>, String> {
    let looks_ascii = bytes.starts_with(b"solid")
        && bytes
            .get(..bytes.len().min(512))
            .is_some_and(|head| head.windows(5).any(|w| w == b"facet"));
    let vertices = if looks_ascii {
        read_ascii(bytes)?
    } else {
        read_binary(bytes)?
    };
    if vertices.is_empty() {
        return Err("no triangles".into());
    }
    Ok(vertices)
}

fn read_binary(bytes: &[u8]) -> Result<Vec<[f64; 3]>, String> {
    let count_bytes: [u8; 4] = bytes
        .get(80..84)
        .and_then(|b| b.try_into().ok())
        .ok_or("shorter than a binary STL header")?;
    let count = u32::from_le_bytes(count_bytes) as usize;
    let expected = 84 + 50 * count;
    if bytes.len() < expected {
        return Err(format!(
            "binary STL says {count} triangles ({expected} bytes) but has {} bytes",
            bytes.len()
        ));
    }
    let float =
        |at: usize| f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    let mut vertices = Vec::with_capacity(3 * count);
    for triangle in 0..count {
        let start = 84 + 50 * triangle + 12; // skip the normal
        for corner in 0..3 {
            let at = start + 12 * corner;
            vertices.push([float(at) as f64, float(at + 4) as f64, float(at + 8) as f64]);
        }
    }
    Ok(vertices)
}

fn read_ascii(bytes: &[u8]) -> Result<Vec<[f64; 3]>, String> {
    let text = std::str::from_utf8(bytes).map_err(|e| format!("ASCII STL is not UTF-8: {e}"))?;
    let mut vertices = Vec::new();
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() != Some("vertex") {
            continue;
        }
        let mut xyz = [0.0; 3];
        for value in &mut xyz {
            *value = words
                .next()
                .and_then(|w| w.parse::<f64>().ok())
                .ok_or_else(|| format!("line {}: bad vertex", number + 1))?;
        }
        vertices.push(xyz);
    }
    Ok(vertices)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_and_binary_give_the_same_triangle() {
        let ascii = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 2 0\nendloop\nendfacet\nendsolid t\n";
        let mut binary = vec![0u8; 80];
        binary.extend_from_slice(&1u32.to_le_bytes());
        for v in [
            0.0f32, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0, 0.0,
        ] {
            binary.extend_from_slice(&v.to_le_bytes());
        }
        binary.extend_from_slice(&[0, 0]);
        let expected = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0]];
        assert_eq!(read_stl_vertices(ascii).unwrap(), expected);
        assert_eq!(read_stl_vertices(&binary).unwrap(), expected);
    }

    #[test]
    fn truncated_binary_is_an_error() {
        let mut binary = vec![0u8; 80];
        binary.extend_from_slice(&3u32.to_le_bytes());
        assert!(read_stl_vertices(&binary)
            .unwrap_err()
            .contains("3 triangles"));
        assert!(read_stl_vertices(b"tiny").is_err());
    }
}
