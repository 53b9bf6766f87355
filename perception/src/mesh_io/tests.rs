use std::path::{Path, PathBuf};

use densegrasp_core::testing::shared_asset;
use nalgebra::Point3;

use super::*;

/// Extents of a mesh in mm, sorted ascending.
fn sorted_extents_mm(mesh: &Mesh) -> [f64; 3] {
    let s = mesh.aabb().size() * 1000.0;
    let mut e = [s.x, s.y, s.z];
    e.sort_by(f64::total_cmp);
    e
}

#[test]
fn ycb_banana_is_textured_and_banana_sized() {
    let Some(assets) = shared_asset("") else {
        return;
    };
    let mesh = load_mesh(
        assets.join("ycbv/models/011_banana/textured.obj"),
        LengthUnit::Metres,
    )
    .unwrap();
    let texture = mesh.texture.as_ref().expect("banana has texture_map.png");
    assert_eq!((texture.width, texture.height), (4096, 4096));
    let uvs = mesh.uvs.as_ref().unwrap();
    assert_eq!(uvs.len(), mesh.positions.len());
    // The file has 8194 positions and 8368 texture coordinates: seams split some vertices.
    assert!(mesh.positions.len() >= 8368, "{}", mesh.positions.len());
    assert_eq!(mesh.triangles.len(), 16384);
    // YCB banana: about 178 × 109 × 37 mm.
    let e = sorted_extents_mm(&mesh);
    for (got, want) in e.iter().zip([37.0, 109.0, 178.0]) {
        assert!((got - want).abs() < 3.0, "extents {e:?}");
    }
    // A banana is yellow: on average red and green well above blue.
    let n = mesh.positions.len() as f64;
    let mean = (0..mesh.positions.len()).fold([0.0; 3], |mut acc, i| {
        let c = mesh.vertex_color(i);
        (0..3).for_each(|k| acc[k] += f64::from(c[k]) / n);
        acc
    });
    assert!(
        mean[0] > mean[2] + 40.0 && mean[1] > mean[2] + 40.0,
        "mean colour {mean:?}"
    );
}

#[test]
fn ycb_can_with_a_missing_texture_is_an_error_or_read_as_a_shape() {
    let Some(assets) = shared_asset("") else {
        return;
    };
    let path = assets.join("ycbv/models/005_tomato_soup_can/textured.obj");
    // Its MTL names texture_map.png, which this copy of the model does not ship.
    let err = load_mesh(&path, LengthUnit::Metres)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("textured.mtl") && err.contains("texture_map.png"),
        "{err}"
    );
    assert!(err.contains("map_Kd"), "{err}");

    let red = [190, 30, 30];
    let options = MeshOptions {
        fallback_color: Some(red),
        ..MeshOptions::geometry_only(LengthUnit::Metres)
    };
    let mesh = load_mesh_with(&path, &options).unwrap();
    assert!(mesh.texture.is_none() && mesh.uvs.is_none());
    assert!(mesh.colors.as_ref().unwrap().iter().all(|c| *c == red));
    // Untextured: vertices are not split by texture coordinates.
    assert_eq!(mesh.positions.len(), 8178);
    // YCB tomato soup can: 66 mm across, 101 mm tall.
    let e = sorted_extents_mm(&mesh);
    for (got, want) in e.iter().zip([66.0, 66.0, 101.0]) {
        assert!((got - want).abs() < 3.0, "extents {e:?}");
    }
}

#[test]
fn ycb16k_scans_load_with_their_textures() {
    let Some(dir) = shared_asset("ycb16k") else {
        return;
    };
    for name in ["005_tomato_soup_can", "011_banana"] {
        let mesh = load_mesh(dir.join(name).join("textured.obj"), LengthUnit::Metres).unwrap();
        let texture = mesh.texture.as_ref().expect("the scans are textured");
        assert_eq!((texture.width, texture.height), (1024, 1024), "{name}");
        assert_eq!(mesh.triangles.len(), 16384, "{name}");
        let uvs = mesh.uvs.as_ref().unwrap();
        assert!(
            uvs.iter().flatten().all(|c| (0.0..=1.0).contains(c)),
            "{name}"
        );
    }
}

#[derive(serde::Deserialize)]
struct InfoRecord {
    diameter: f64,
    min_x: f64,
    min_y: f64,
    min_z: f64,
    size_x: f64,
    size_y: f64,
    size_z: f64,
}

fn check_against_models_info(ply: &str, info: &str, with_colors: bool) {
    let (Some(ply_path), Some(info_path)) = (shared_asset(ply), shared_asset(info)) else {
        return;
    };
    let mesh = load_mesh(ply_path, LengthUnit::Millimetres).unwrap();
    assert_eq!(mesh.colors.is_some(), with_colors);
    let text = std::fs::read_to_string(info_path).unwrap();
    let infos: std::collections::HashMap<String, InfoRecord> = serde_json::from_str(&text).unwrap();
    let want = &infos["1"];
    let bbox = mesh.aabb();
    let (min, size) = (bbox.min * 1000.0, bbox.size() * 1000.0);
    for (got, want) in [
        (min.x, want.min_x),
        (min.y, want.min_y),
        (min.z, want.min_z),
        (size.x, want.size_x),
        (size.y, want.size_y),
        (size.z, want.size_z),
    ] {
        assert!((got - want).abs() < 0.1, "{ply}: {got} mm vs {want} mm");
    }
    let diameter = mesh.diameter() * 1000.0;
    assert!(
        (diameter / want.diameter - 1.0).abs() < 0.01,
        "{diameter} vs {}",
        want.diameter
    );
}

#[test]
fn lmo_ascii_ply_matches_models_info() {
    let Some(assets) = shared_asset("") else {
        return;
    };
    check_against_models_info(
        "lmo/models/obj_000001.ply",
        "lmo/models/models_info.json",
        true,
    );
    let mesh = load_mesh(
        assets.join("lmo/models/obj_000001.ply"),
        LengthUnit::Millimetres,
    )
    .unwrap();
    assert_eq!((mesh.positions.len(), mesh.triangles.len()), (5841, 11678));
    // First vertex of the file: -23.0565 17.4191 -6.756, colour 148 57 57.
    assert!((mesh.positions[0] - Point3::new(-0.0230565, 0.0174191, -0.006756)).norm() < 1e-9);
    assert_eq!(mesh.colors.as_ref().unwrap()[0], [148, 57, 57]);
}

#[test]
fn lmo_binary_ply_matches_models_info() {
    check_against_models_info(
        "lmo/models_eval/obj_000001.ply",
        "lmo/models_eval/models_info.json",
        false,
    );
}

#[test]
fn truncated_ply_names_the_file_and_the_element() {
    let Some(assets) = shared_asset("") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    for source in [
        "lmo/models/obj_000001.ply",
        "lmo/models_eval/obj_000001.ply",
    ] {
        let bytes = std::fs::read(assets.join(source)).unwrap();
        let cut = dir.path().join("cut.ply");
        std::fs::write(&cut, &bytes[..bytes.len() * 2 / 3]).unwrap();
        let err = load_mesh(&cut, LengthUnit::Millimetres)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("cut.ply") && err.contains("face["),
            "{source}: {err}"
        );
        assert!(err.contains("truncated"), "{err}");
        std::fs::write(&cut, &bytes[..100]).unwrap();
        let err = load_mesh(&cut, LengthUnit::Millimetres)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("header") && err.contains("end_header"),
            "{err}"
        );
    }
}

#[test]
fn missing_file_and_unknown_extension_are_errors() {
    let err = load_mesh("/no/such/mesh.ply", LengthUnit::Metres)
        .unwrap_err()
        .to_string();
    assert!(err.contains("/no/such/mesh.ply"), "{err}");
    let err = load_mesh("/no/such/mesh.stl", LengthUnit::Metres)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("mesh.stl") && err.contains("extension"),
        "{err}"
    );
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn obj_bad_index_names_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let obj = write(
        dir.path(),
        "bad.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n",
    );
    let err = load_mesh(&obj, LengthUnit::Metres).unwrap_err().to_string();
    assert!(
        err.contains("bad.obj") && err.contains("line 5") && err.contains("index 4"),
        "{err}"
    );
    let obj = write(
        dir.path(),
        "zero.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
    );
    assert!(load_mesh(&obj, LengthUnit::Metres)
        .unwrap_err()
        .to_string()
        .contains("line 4"));
    let obj = write(dir.path(), "nan.obj", "v 0 0 nan\n");
    assert!(load_mesh(&obj, LengthUnit::Metres)
        .unwrap_err()
        .to_string()
        .contains("line 1"));
}

/// A unit square in the z = 0 plane as one quad, textured with a 2×2 image whose texels
/// are red (top left), green (top right), blue (bottom left), white (bottom right).
fn textured_square(dir: &Path, map_kd: &str) -> PathBuf {
    let png = dir.join("tex.png");
    let image =
        image::RgbImage::from_raw(2, 2, vec![255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255])
            .unwrap();
    image.save(&png).unwrap();
    write(
        dir,
        "square.mtl",
        &format!("newmtl skin\nKd 0.5 0.5 0.5\nmap_Kd {map_kd}\n"),
    );
    // Corners at UV texel centres; negative indices and the v/vt/vn form.
    write(
        dir,
        "square.obj",
        "mtllib square.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
         vt 0.25 0.25\nvt 0.75 0.25\nvt 0.75 0.75\nvt 0.25 0.75\nvn 0 0 1\n\
         usemtl skin\nf -4/-4/-1 -3/-3/-1 -2/-2/-1 -1/-1/-1\n",
    )
}

#[test]
fn obj_polygon_with_texture_and_negative_indices() {
    let dir = tempfile::tempdir().unwrap();
    let obj = textured_square(dir.path(), "tex.png");
    let mesh = load_mesh(&obj, LengthUnit::Millimetres).unwrap();
    assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    assert_eq!(mesh.positions[2], Point3::new(0.001, 0.001, 0.0));
    let colors: Vec<_> = (0..4).map(|i| mesh.vertex_color(i)).collect();
    assert_eq!(
        colors,
        vec![[0, 0, 255], [255, 255, 255], [0, 255, 0], [255, 0, 0]]
    );
}

#[test]
fn obj_missing_texture_is_an_error_naming_the_mtl_and_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let obj = textured_square(dir.path(), "gone.png");
    let err = load_mesh(&obj, LengthUnit::Metres).unwrap_err().to_string();
    assert!(
        err.contains("square.mtl") && err.contains("gone.png") && err.contains("map_Kd"),
        "{err}"
    );
    // Read as a shape, the materials are not consulted: the caller's colour.
    let options = MeshOptions {
        fallback_color: Some([1, 2, 3]),
        ..MeshOptions::geometry_only(LengthUnit::Metres)
    };
    let mesh = load_mesh_with(&obj, &options).unwrap();
    assert_eq!(mesh.colors.unwrap(), vec![[1, 2, 3]; 4]);
    // A missing MTL is an error too, naming it.
    std::fs::remove_file(dir.path().join("square.mtl")).unwrap();
    let err = load_mesh(&obj, LengthUnit::Metres).unwrap_err().to_string();
    assert!(err.contains("square.mtl"), "{err}");
}

#[test]
fn obj_bad_texture_coordinates_are_errors_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    textured_square(dir.path(), "tex.png");
    let cases = [
        // Not a number.
        ("vt 0.25 nan", "line 6"),
        // A face corner naming a texture coordinate that does not exist.
        ("vt 0.25 0.25\nf 1/9 2/1 3/1", "vt index 9"),
        // Corrupt: tiling a texture a million times.
        ("vt 0.25 1e6", "vt 1"),
    ];
    for (extra, expected) in cases {
        let text = format!(
            "mtllib square.mtl\nusemtl skin\nv 0 0 0\nv 1 0 0\nv 1 1 0\n{extra}\nf 1/1 2/1 3/1\n"
        );
        let obj = write(dir.path(), "bad.obj", &text);
        let err = load_mesh(&obj, LengthUnit::Metres).unwrap_err().to_string();
        assert!(
            err.contains("bad.obj") && err.contains(expected),
            "{extra}: {err}"
        );
    }
}

#[test]
fn obj_vertices_split_per_texture_coordinate() {
    let dir = tempfile::tempdir().unwrap();
    textured_square(dir.path(), "tex.png");
    write(dir.path(), "seam.mtl", "newmtl m\nmap_Kd tex.png\n");
    // Two triangles share the edge 1–3 but give vertex 3 two different UVs.
    let obj = write(
        dir.path(),
        "seam.obj",
        "mtllib seam.mtl\nusemtl m\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n\
         vt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 0.5\nvt 1 1\n\
         f 1/1 2/2 3/3\nf 2/2 4/5 3/4\n",
    );
    let mesh = load_mesh(&obj, LengthUnit::Metres).unwrap();
    assert_eq!(mesh.positions.len(), 5);
    assert_eq!(mesh.positions[2], mesh.positions[4]);
    assert_eq!(mesh.uvs.as_ref().unwrap()[4], [0.5, 0.5]);
    assert_eq!(mesh.triangles, vec![[0, 1, 2], [1, 3, 4]]);
}

#[test]
fn ascii_ply_with_polygons_float_colours_and_uint_indices() {
    let dir = tempfile::tempdir().unwrap();
    let ply = write(
        dir.path(),
        "quad.ply",
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n\
         property double z\nproperty float red\nproperty float green\nproperty float blue\n\
         element face 1\nproperty list int uint vertex_index\nend_header\n\
         0 0 0 1 0 0\n1 0 0 0 1 0\n1 1 0 0 0 1\n0 1 0 1 1 1\n4 0 1 2 3\n",
    );
    let mesh = load_mesh(&ply, LengthUnit::Metres).unwrap();
    assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    assert_eq!(mesh.colors.as_ref().unwrap()[3], [255, 255, 255]);
    assert!((mesh.surface_area() - 1.0).abs() < 1e-12);
}

#[test]
fn ply_round_trip_in_millimetres() {
    let dir = tempfile::tempdir().unwrap();
    let mut cube = unit_cube();
    cube.positions
        .iter_mut()
        .for_each(|p| *p = Point3::from(p.coords * 0.05 - nalgebra::Vector3::repeat(0.02)));
    cube.colors = Some((0..8).map(|i| [i * 30, 255 - i * 30, 7]).collect());
    let path = dir.path().join("cube.ply");
    write_ply(&path, &cube, LengthUnit::Millimetres).unwrap();
    let back = load_mesh(&path, LengthUnit::Millimetres).unwrap();
    assert_eq!(back.triangles, cube.triangles);
    assert_eq!(back.colors, cube.colors);
    for (a, b) in back.positions.iter().zip(&cube.positions) {
        // float32 in mm: well below a micrometre at these sizes.
        assert!((a - b).norm() < 1e-8, "{a} vs {b}");
    }
    assert!((back.volume() - 0.05f64.powi(3)).abs() < 1e-12);
}

#[test]
fn ply_writer_bakes_texture_to_vertex_colours() {
    let dir = tempfile::tempdir().unwrap();
    let obj = textured_square(dir.path(), "tex.png");
    let mesh = load_mesh(&obj, LengthUnit::Metres).unwrap();
    let ply = dir.path().join("baked.ply");
    write_ply(&ply, &mesh, LengthUnit::Millimetres).unwrap();
    let back = load_mesh(&ply, LengthUnit::Millimetres).unwrap();
    assert!(back.texture.is_none());
    let want: Vec<_> = (0..4).map(|i| mesh.vertex_color(i)).collect();
    assert_eq!(back.colors.unwrap(), want);
}

/// The unit cube [0, 1]³ with outward-facing triangles.
fn unit_cube() -> densegrasp_core::Mesh {
    densegrasp_core::Mesh::cuboid(
        nalgebra::Point3::new(0.5, 0.5, 0.5),
        nalgebra::Vector3::repeat(1.0),
        [200, 10, 10],
    )
}
