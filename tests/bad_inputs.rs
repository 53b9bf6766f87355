//! The bad-input corpus: each case gives the CLI one broken file or value (configs, BOP
//! datasets, model folders, results CSVs, meshes, camera files, URDFs) and expects exit code 1,
//! a message naming the file and the field, no panic, no hang, and nothing left in the output
//! folder. Every group first runs its unbroken input, so a case fails for its one change.
#![allow(clippy::unwrap_used)] // a test fails loudly on what it unwraps

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const WORKSPACE: &str = env!("CARGO_MANIFEST_DIR");
/// A case still running after this long has hung.
const CASE_TIMEOUT: Duration = Duration::from_secs(120);

struct Case {
    name: String,
    args: Vec<OsString>,
    /// Substrings the error must hold: the file and the field (or value) at fault.
    expect: Vec<String>,
}

fn case(name: &str, args: &[&dyn AsRef<std::ffi::OsStr>], expect: &[&str]) -> Case {
    Case {
        name: name.to_string(),
        args: args.iter().map(|a| a.as_ref().to_os_string()).collect(),
        expect: expect.iter().map(|s| s.to_string()).collect(),
    }
}

struct Run {
    code: Option<i32>,
    stderr: String,
    hung: bool,
}

/// Runs the CLI with output into files (no pipe to fill), killed after `CASE_TIMEOUT`.
fn run(args: &[OsString], scratch: &Path) -> Run {
    let err_path = scratch.join("stderr.txt");
    let mut child = Command::new(env!("CARGO_BIN_EXE_densegrasp"))
        .args(args)
        .current_dir(WORKSPACE)
        .env("RUST_BACKTRACE", "0")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&err_path).unwrap())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let (code, hung) = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break (status.code(), false);
        }
        if start.elapsed() > CASE_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            break (None, true);
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let stderr = std::fs::read_to_string(&err_path).unwrap_or_default();
    std::fs::remove_file(&err_path).unwrap();
    Run { code, stderr, hung }
}

fn succeeds(args: &[&dyn AsRef<std::ffi::OsStr>], scratch: &Path) {
    let args: Vec<OsString> = args.iter().map(|a| a.as_ref().to_os_string()).collect();
    let r = run(&args, scratch);
    assert!(r.code == Some(0), "{args:?} should succeed: {}", r.stderr);
}

/// Runs every case; returns one line per broken promise.
fn check(cases: &[Case], scratch: &Path, out: &Path) -> Vec<String> {
    let mut failures = Vec::new();
    for c in cases {
        std::fs::create_dir_all(out).unwrap();
        let r = run(&c.args, scratch);
        let mut problems = Vec::new();
        if r.hung {
            problems.push("hung".to_string());
        } else if r.code != Some(1) {
            problems.push(format!("exit code {:?}", r.code));
        }
        if r.stderr.contains("panicked") {
            problems.push("panicked".into());
        }
        for e in &c.expect {
            if !r.stderr.contains(e.as_str()) {
                problems.push(format!("message lacks `{e}`"));
            }
        }
        let left: Vec<_> = std::fs::read_dir(out)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        if !left.is_empty() {
            problems.push(format!("left output {left:?}"));
        }
        if !problems.is_empty() {
            failures.push(format!(
                "{}: {} — stderr: {}",
                c.name,
                problems.join(", "),
                r.stderr.trim()
            ));
        }
        std::fs::remove_dir_all(out).unwrap();
    }
    failures
}

/// `text` with the one occurrence of `from` replaced (the test breaks if the file changes).
fn replaced(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    text.replacen(from, to, 1)
}

fn write(path: &Path, text: &str) -> PathBuf {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
    path.to_path_buf()
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

fn json_edit(path: &Path, edit: impl FnOnce(&mut serde_json::Value)) {
    let mut value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    edit(&mut value);
    std::fs::write(path, value.to_string()).unwrap();
}

fn workspace_file(path: &str) -> String {
    std::fs::read_to_string(Path::new(WORKSPACE).join(path)).unwrap()
}

/// OBJ text whose faces all take texture coordinate 1.
fn textured(obj: &str) -> String {
    obj.lines()
        .map(|l| match l.strip_prefix("f ") {
            Some(f) => {
                let corners: Vec<String> = f.split(' ').map(|i| format!("{i}/1")).collect();
                format!("f {}\n", corners.join(" "))
            }
            None => format!("{l}\n"),
        })
        .collect()
}

/// A 5 cm cube as OBJ text, coordinates scaled by `scale` (1 = metres).
fn cube_obj(scale: f64) -> String {
    let mut text = String::new();
    for i in 0..8 {
        let c = |bit: usize| if i & bit == 0 { -0.025 } else { 0.025 } * scale;
        text += &format!("v {} {} {}\n", c(1), c(2), c(4));
    }
    for f in [
        [1, 3, 4, 2],
        [5, 6, 8, 7],
        [1, 2, 6, 5],
        [3, 7, 8, 4],
        [1, 5, 7, 3],
        [2, 4, 8, 6],
    ] {
        text += &format!(
            "f {} {} {}\nf {} {} {}\n",
            f[0], f[1], f[2], f[0], f[2], f[3]
        );
    }
    text
}

#[test]
fn bad_inputs_fail_cleanly_naming_the_file_and_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path();
    let scratch = root.join("scratch");
    let out = root.join("out");
    std::fs::create_dir_all(&scratch).unwrap();
    let mut cases = Vec::new();

    // ---- synth configs: `synth --config BAD --scenes 1 --out OUT/data`
    let synth_yaml = workspace_file("configs/synth.yaml");
    let synth_ok = write(&root.join("synth/ok/synth.yaml"), &synth_yaml);
    let data = root.join("data");
    succeeds(
        &[
            &"synth",
            &"--config",
            &synth_ok,
            &"--out",
            &data,
            &"--scenes",
            &"2",
        ],
        &scratch,
    );
    let synth_out = out.join("data");
    let mut synth_case = |name: &str, text: String, expect: &[&str]| {
        let path = write(&root.join(format!("synth/{name}/synth.yaml")), &text);
        let mut expect = expect.to_vec();
        expect.push("synth.yaml");
        cases.push(case(
            &format!("synth config: {name}"),
            &[
                &"synth",
                &"--config",
                &path,
                &"--out",
                &synth_out,
                &"--scenes",
                &"2",
            ],
            &expect,
        ));
    };
    let s = &synth_yaml;
    synth_case(
        "huge width",
        replaced(s, "  width: 640", "  width: 4000000000"),
        &["camera.width"],
    );
    synth_case(
        "zero height",
        replaced(s, "  height: 480", "  height: 0"),
        &["camera.height"],
    );
    synth_case(
        "fx 1e308",
        replaced(s, "  fx: 537.4", "  fx: 1e308"),
        &["camera.fx"],
    );
    synth_case(
        "negative fy",
        replaced(s, "  fy: 537.4", "  fy: -537.4"),
        &["camera.fy"],
    );
    synth_case(
        "cx outside",
        replaced(s, "  cx: 319.5", "  cx: 5000"),
        &["camera.cx"],
    );
    synth_case(
        "zero depth scale",
        replaced(s, "depth_scale: 0.1 ", "depth_scale: 0.0 "),
        &["depth_scale"],
    );
    synth_case(
        "test fraction 1.5",
        replaced(s, "test_fraction: 0.1 ", "test_fraction: 1.5 "),
        &["test_fraction"],
    );
    synth_case(
        "no views",
        replaced(s, "views_per_scene: 3 ", "views_per_scene: 0 "),
        &["views_per_scene"],
    );
    synth_case(
        "seed text",
        replaced(s, "seed: 1 ", "seed: one "),
        &["seed"],
    );
    synth_case(
        "unknown field",
        format!("colour_space: srgb\n{s}"),
        &["colour_space"],
    );
    synth_case(
        "camera below the horizon",
        replaced(s, "tilt_deg: [35.0, 60.0]", "tilt_deg: [-10.0, 20.0]"),
        &["tilt_deg"],
    );
    synth_case(
        "objects range reversed",
        replaced(s, "objects_per_scene: [3, 5]", "objects_per_scene: [5, 3]"),
        &["objects_per_scene"],
    );
    synth_case(
        "flat table",
        replaced(s, "size: [0.8, 1.2]", "size: [0.0, 1.2]"),
        &["table.size"],
    );
    synth_case(
        "yaml syntax",
        replaced(s, "size: [0.8, 1.2]", "size: [0.8, 1.2"),
        &["synth.yaml"],
    );
    synth_case(
        "unknown unit",
        replaced(s, "objects: builtin", "objects: {dir: meshes, unit: cm}"),
        &["unit", "cm"],
    );

    let missing_objects = write(
        &root.join("synth/objects_missing/synth.yaml"),
        &replaced(
            s,
            "objects: builtin",
            "objects: {dir: /nonexistent/meshes, unit: m}",
        ),
    );
    cases.push(case(
        "synth config: objects folder missing",
        &[
            &"synth",
            &"--config",
            &missing_objects,
            &"--out",
            &synth_out,
            &"--scenes",
            &"2",
        ],
        &["objects.dir", "/nonexistent/meshes"],
    ));

    // ---- meshes: `synth --objects DIR` with one broken mesh in DIR
    let good_obj = cube_obj(1.0);
    let mut png = Vec::new();
    image::RgbImage::from_pixel(2, 2, image::Rgb([200, 30, 30]))
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    let mut mesh_case =
        |name: &str, file: &str, body: &[u8], extra: &[(&str, &[u8])], expect: &[&str]| {
            let mesh_dir = root.join(format!("meshes/{}", name.replace(' ', "_")));
            std::fs::create_dir_all(&mesh_dir).unwrap();
            std::fs::write(mesh_dir.join(file), body).unwrap();
            for (extra_file, bytes) in extra {
                std::fs::write(mesh_dir.join(extra_file), bytes).unwrap();
            }
            cases.push(case(
                &format!("mesh: {name}"),
                &[
                    &"synth",
                    &"--config",
                    &synth_ok,
                    &"--objects",
                    &mesh_dir,
                    &"--out",
                    &synth_out,
                    &"--scenes",
                    &"2",
                ],
                expect,
            ));
        };
    mesh_case(
        "millimetres",
        "box.obj",
        cube_obj(1000.0).as_bytes(),
        &[],
        &["box.obj", "millimetres?"],
    );
    mesh_case(
        "metres read as mm",
        "box.obj",
        cube_obj(0.001).as_bytes(),
        &[],
        &["box.obj", "metres read as millimetres"],
    );
    mesh_case(
        "nan vertex",
        "box.obj",
        replaced(&good_obj, "v -0.025 -0.025 -0.025", "v nan -0.025 -0.025").as_bytes(),
        &[],
        &["box.obj", "line 1"],
    );
    mesh_case(
        "face index out of range",
        "box.obj",
        format!("{good_obj}f 1 2 99\n").as_bytes(),
        &[],
        &["box.obj", "99"],
    );
    mesh_case("empty obj", "box.obj", b"", &[], &["box.obj"]);
    mesh_case(
        "missing mtl",
        "box.obj",
        format!("mtllib box.mtl\nusemtl skin\n{good_obj}").as_bytes(),
        &[],
        &["box.obj", "mtllib", "box.mtl"],
    );
    mesh_case(
        "missing texture",
        "box.obj",
        format!("mtllib box.mtl\nusemtl skin\nvt 0 0\n{good_obj}").as_bytes(),
        &[("box.mtl", b"newmtl skin\nmap_Kd absent.png\n")],
        &["box.mtl", "map_Kd", "absent.png"],
    );
    mesh_case(
        "wild uv",
        "box.obj",
        format!(
            "mtllib box.mtl\nusemtl skin\nvt 1e9 0\n{}",
            textured(&good_obj)
        )
        .as_bytes(),
        &[
            ("box.mtl", b"newmtl skin\nmap_Kd skin.png\n"),
            ("skin.png", &png),
        ],
        &["box.obj", "vt 1"],
    );
    mesh_case(
        "truncated ply",
        "box.ply",
        b"ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n",
        &[],
        &["box.ply"],
    );
    mesh_case(
        "ply garbage",
        "box.ply",
        b"ply\n\x00\x01\x02garbage",
        &[],
        &["box.ply"],
    );
    mesh_case(
        "masses file bad",
        "box.obj",
        good_obj.as_bytes(),
        &[("masses_kg.json", b"{\"box\": -1}")],
        &["masses_kg.json", "box"],
    );

    // ---- protocol configs: `protocol --config BAD --out OUT/protocol`
    let protocol_yaml = workspace_file("configs/protocol.yaml");
    let protocol_out = out.join("protocol");
    let mut protocol_case = |name: &str, text: String, expect: &[&str]| {
        let path = write(
            &root.join(format!("protocol/{}.yaml", name.replace(' ', "_"))),
            &text,
        );
        let mut expect = expect.to_vec();
        expect.push(".yaml");
        cases.push(case(
            &format!("protocol config: {name}"),
            &[&"protocol", &"--config", &path, &"--out", &protocol_out],
            &expect,
        ));
    };
    let p = &protocol_yaml;
    protocol_case(
        "no locations",
        replaced(p, "locations: 4 ", "locations: 0 "),
        &["locations"],
    );
    protocol_case(
        "unknown pose source",
        replaced(p, "poses: densefusion ", "poses: psychic "),
        &["poses", "psychic"],
    );
    protocol_case(
        "negative noise",
        replaced(p, "translation_sigma: 0.005", "translation_sigma: -0.005"),
        &["translation_sigma"],
    );
    protocol_case(
        "negative friction",
        replaced(p, "friction_mu: 0.5", "friction_mu: -0.5"),
        &["friction_mu"],
    );
    protocol_case(
        "models missing",
        replaced(p, "models: models/default ", "models: /nonexistent/model "),
        &["/nonexistent/model"],
    );
    protocol_case("unknown field", format!("speed: fast\n{p}"), &["speed"]);
    protocol_case(
        "unknown judge",
        replaced(p, "kind: physics ", "kind: dice "),
        &["kind", "dice"],
    );
    protocol_case(
        "zero cloud stride",
        replaced(p, "cloud_stride: 4 ", "cloud_stride: 0 "),
        &["cloud_stride"],
    );
    protocol_case(
        "sensor range reversed",
        replaced(p, "min_range: 0.35", "min_range: 5.0"),
        &["range"],
    );
    protocol_case(
        "grip force NaN",
        replaced(p, "max_grip_force: 30.0 ", "max_grip_force: .nan "),
        &["max_grip_force"],
    );
    // A mesh in millimetres names the mesh and its unit before any table is laid out.
    let mm_dir = root.join("meshes/protocol_mm");
    write(&mm_dir.join("box.obj"), &cube_obj(1000.0));
    cases.push(case(
        "protocol: objects in millimetres",
        &[
            &"protocol",
            &"--objects",
            &mm_dir,
            &"--poses",
            &"oracle",
            &"--out",
            &protocol_out,
        ],
        &["box.obj", "millimetres?"],
    ));
    cases.push(case(
        "protocol: lift height 1e9",
        &[
            &"protocol",
            &"--config",
            &write(
                &root.join("protocol/lift.yaml"),
                &format!("{p}planner:\n  candidates:\n    lift_height: 1.0e9\n"),
            ),
            &"--out",
            &protocol_out,
        ],
        &["lift_height", "lift.yaml"],
    ));

    // ---- BOP datasets: `eval --data BAD --json OUT/eval.json` (the built-in model)
    let eval_json = out.join("eval.json");
    succeeds(
        &[
            &"eval",
            &"--data",
            &data,
            &"--max-images",
            &"1",
            &"--masks",
            &"gt",
        ],
        &scratch,
    );
    let scene = "test/000000";
    let mut dataset_case = |name: &str, edit: &dyn Fn(&Path), expect: &[&str], extra: &[&str]| {
        let copy = root.join(format!("datasets/{}", name.replace(' ', "_")));
        copy_dir(&data, &copy);
        edit(&copy);
        let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> = vec![
            &"eval",
            &"--data",
            &copy,
            &"--json",
            &eval_json,
            &"--max-images",
            &"1",
        ];
        for e in extra {
            args.push(e);
        }
        cases.push(case(&format!("dataset: {name}"), &args, expect));
    };
    let gt = |d: &Path| d.join(scene).join("scene_gt.json");
    let gt_info = |d: &Path| d.join(scene).join("scene_gt_info.json");
    let scene_camera = |d: &Path| d.join(scene).join("scene_camera.json");
    dataset_case(
        "mirrored rotation",
        &|d| {
            json_edit(&gt(d), |v| {
                for x in v["0"][0]["cam_R_m2c"].as_array_mut().unwrap() {
                    *x = serde_json::json!(-x.as_f64().unwrap());
                }
            })
        },
        &["scene_gt.json", "0[0].cam_R_m2c", "det"],
        &[],
    );
    dataset_case(
        "scaled rotation",
        &|d| {
            json_edit(&gt(d), |v| {
                for x in v["0"][0]["cam_R_m2c"].as_array_mut().unwrap() {
                    *x = serde_json::json!(2.0 * x.as_f64().unwrap());
                }
            })
        },
        &["scene_gt.json", "0[0].cam_R_m2c"],
        &[],
    );
    dataset_case(
        "obj_id text",
        &|d| json_edit(&gt(d), |v| v["0"][0]["obj_id"] = serde_json::json!("five")),
        &["scene_gt.json", "obj_id"],
        &[],
    );
    dataset_case(
        "translation missing",
        &|d| {
            json_edit(&gt(d), |v| {
                v["0"][0].as_object_mut().unwrap().remove("cam_t_m2c");
            })
        },
        &["scene_gt.json", "cam_t_m2c"],
        &[],
    );
    dataset_case(
        "truncated gt",
        &|d| {
            let text = std::fs::read_to_string(gt(d)).unwrap();
            std::fs::write(gt(d), &text[..text.len() / 2]).unwrap();
        },
        &["scene_gt.json"],
        &[],
    );
    dataset_case(
        "negative visib_fract",
        &|d| {
            json_edit(&gt_info(d), |v| {
                v["0"][0]["visib_fract"] = serde_json::json!(-0.3)
            })
        },
        &["scene_gt_info.json", "0[0].visib_fract"],
        &[],
    );
    dataset_case(
        "visible pixels beyond the silhouette",
        &|d| {
            json_edit(&gt_info(d), |v| {
                v["0"][0]["px_count_visib"] = serde_json::json!(10_000_000)
            })
        },
        &["scene_gt_info.json", "px_count_visib"],
        &[],
    );
    dataset_case(
        "gt info entry missing",
        &|d| {
            json_edit(&gt_info(d), |v| {
                v["0"].as_array_mut().unwrap().pop();
            })
        },
        &["scene_gt_info.json", "visib_fract"],
        &[],
    );
    dataset_case(
        "scene camera missing",
        &|d| std::fs::remove_file(scene_camera(d)).unwrap(),
        &["scene_camera.json"],
        &[],
    );
    dataset_case(
        "cam_K short",
        &|d| {
            json_edit(&scene_camera(d), |v| {
                v["0"]["cam_K"].as_array_mut().unwrap().pop();
            })
        },
        &["scene_camera.json", "cam_K"],
        &[],
    );
    dataset_case(
        "scene depth scale zero",
        &|d| {
            json_edit(&scene_camera(d), |v| {
                v["0"]["depth_scale"] = serde_json::json!(0.0)
            })
        },
        &["scene_camera.json", "depth_scale"],
        &[],
    );
    dataset_case(
        "camera.json unknown field",
        &|d| {
            json_edit(&d.join("camera.json"), |v| {
                v["skew"] = serde_json::json!(0.0)
            })
        },
        &["camera.json", "skew"],
        &[],
    );
    dataset_case(
        "camera.json fx 1e308",
        &|d| {
            json_edit(&d.join("camera.json"), |v| {
                v["fx"] = serde_json::json!(1e308)
            })
        },
        &["camera.json", "camera.fx"],
        &[],
    );
    dataset_case(
        "depth png garbage",
        &|d| std::fs::write(d.join(scene).join("depth/000000.png"), b"not a png").unwrap(),
        &["depth/000000.png"],
        &[],
    );
    dataset_case(
        "depth png 8-bit",
        &|d| {
            image::GrayImage::new(640, 480)
                .save(d.join(scene).join("depth/000000.png"))
                .unwrap();
        },
        &["depth/000000.png"],
        &[],
    );
    dataset_case(
        "rgb wrong size",
        &|d| {
            image::RgbImage::new(320, 240)
                .save(d.join(scene).join("rgb/000000.png"))
                .unwrap();
        },
        &["rgb/000000.png", "320"],
        &[],
    );
    dataset_case(
        "rgb missing",
        &|d| std::fs::remove_file(d.join(scene).join("rgb/000000.png")).unwrap(),
        &["rgb/000000.png"],
        &[],
    );
    dataset_case(
        "visible mask missing",
        &|d| std::fs::remove_file(d.join(scene).join("mask_visib/000000_000000.png")).unwrap(),
        &["mask_visib/000000_000000.png"],
        &["--masks", "gt"],
    );
    dataset_case(
        "no such split",
        &|_| {},
        &["split", "nosuch", "test, train"],
        &["--split", "nosuch"],
    );

    // ---- results CSVs: `eval --data D --score BAD --json OUT/eval.json`
    let raw_gt: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(gt(&data)).unwrap()).unwrap();
    let first = &raw_gt["0"][0];
    let numbers = |key: &str, scale: f64| -> String {
        first[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| (x.as_f64().unwrap() * scale).to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    let header = "scene_id,im_id,obj_id,score,R,t,time";
    let row = |r: &str, t: &str| format!("{header}\n0,0,{},0.9,{r},{t},0.05\n", first["obj_id"]);
    let (r_ok, t_ok) = (numbers("cam_R_m2c", 1.0), numbers("cam_t_m2c", 1.0));
    let csv_ok = write(&root.join("results/ok.csv"), &row(&r_ok, &t_ok));
    succeeds(&[&"eval", &"--data", &data, &"--score", &csv_ok], &scratch);
    let mut csv_case = |name: &str, text: String, expect: &[&str]| {
        let path = write(
            &root.join(format!("results/{}.csv", name.replace(' ', "_"))),
            &text,
        );
        let mut expect = expect.to_vec();
        expect.push(".csv");
        cases.push(case(
            &format!("results: {name}"),
            &[
                &"eval", &"--data", &data, &"--score", &path, &"--json", &eval_json,
            ],
            &expect,
        ));
    };
    csv_case(
        "mirrored rotation",
        row(&numbers("cam_R_m2c", -1.0), &t_ok),
        &["line 2.R", "det"],
    );
    csv_case(
        "zero rotation",
        row(&["0"; 9].join(" "), &t_ok),
        &["line 2.R"],
    );
    csv_case(
        "doubled rotation",
        row(&numbers("cam_R_m2c", 2.0), &t_ok),
        &["line 2.R"],
    );
    csv_case(
        "eight rotation numbers",
        row(r_ok.rsplit_once(' ').unwrap().0, &t_ok),
        &["line 2.R"],
    );
    csv_case("two translation numbers", row(&r_ok, "1 2"), &["line 2.t"]);
    csv_case("nan translation", row(&r_ok, "nan 0 700"), &["line 2.t"]);
    csv_case(
        "six columns",
        format!("{header}\n0,0,5,0.9,{r_ok},{t_ok}\n"),
        &["line 2.columns"],
    );
    csv_case(
        "wrong header",
        replaced(&row(&r_ok, &t_ok), "scene_id,", "scene,"),
        &["header"],
    );
    csv_case(
        "negative scene id",
        replaced(&row(&r_ok, &t_ok), "\n0,0,", "\n-1,0,"),
        &["line 2.scene_id"],
    );
    csv_case(
        "score text",
        replaced(&row(&r_ok, &t_ok), ",0.9,", ",high,"),
        &["line 2.score"],
    );
    csv_case(
        "negative time",
        replaced(&row(&r_ok, &t_ok), ",0.05\n", ",-5\n"),
        &["line 2.time"],
    );
    cases.push(case(
        "results: file missing",
        &[
            &"eval",
            &"--data",
            &data,
            &"--score",
            &root.join("results/none.csv"),
        ],
        &["none.csv"],
    ));

    // ---- model folders: `eval --data D --models BAD --json OUT/eval.json`
    let models_ok = Path::new(WORKSPACE).join("models/default");
    let manifest_text = std::fs::read_to_string(models_ok.join("manifest.yaml")).unwrap();
    let mut model_case = |name: &str, edit: &dyn Fn(&Path), expect: &[&str]| {
        let copy = root.join(format!("models/{}", name.replace(' ', "_")));
        std::fs::create_dir_all(&copy).unwrap();
        for entry in std::fs::read_dir(&models_ok).unwrap() {
            let entry = entry.unwrap();
            let name = entry.file_name();
            if entry.file_type().unwrap().is_dir() {
                copy_dir(&entry.path(), &copy.join(&name));
            } else if name.to_string_lossy().ends_with(".onnx") {
                std::os::unix::fs::symlink(entry.path(), copy.join(&name)).unwrap();
            } else if name == "manifest.yaml" {
                std::fs::copy(entry.path(), copy.join(&name)).unwrap();
            }
        }
        edit(&copy);
        cases.push(case(
            &format!("model folder: {name}"),
            &[
                &"eval",
                &"--data",
                &data,
                &"--models",
                &copy,
                &"--json",
                &eval_json,
                &"--max-images",
                &"1",
            ],
            expect,
        ));
    };
    let manifest_edit = |from: &'static str, to: &'static str| {
        let text = replaced(&manifest_text, from, to);
        move |d: &Path| std::fs::write(d.join("manifest.yaml"), &text).unwrap()
    };
    model_case(
        "format version 2",
        &manifest_edit("format_version: 1\n", "format_version: 2\n"),
        &["manifest.yaml", "format_version"],
    );
    model_case(
        "unknown field",
        &|d| {
            std::fs::write(
                d.join("manifest.yaml"),
                format!("colour_order: bgr\n{manifest_text}"),
            )
            .unwrap();
        },
        &["manifest.yaml", "colour_order"],
    );
    model_case(
        "no points",
        &manifest_edit("\nnum_points: 500", "\nnum_points: 0"),
        &["manifest.yaml", "num_points"],
    );
    model_case(
        "refine iterations 1e6",
        &manifest_edit("\nrefine_iterations: 2", "\nrefine_iterations: 1000000"),
        &["manifest.yaml", "refine_iterations"],
    );
    model_case(
        "diameter zero",
        &|d| {
            let text = manifest_text.replacen("diameter: ", "diameter: 0.0 #", 1);
            std::fs::write(d.join("manifest.yaml"), text).unwrap();
        },
        &["manifest.yaml", "objects[0].diameter"],
    );
    model_case(
        "diameter in millimetres",
        &|d| {
            let text = manifest_text.replacen("diameter: ", "diameter: 150.0 #", 1);
            std::fs::write(d.join("manifest.yaml"), text).unwrap();
        },
        &["manifest.yaml", "objects[0].diameter", "millimetres?"],
    );
    model_case(
        "points in millimetres",
        &|d| {
            let points = d
                .join("points")
                .read_dir()
                .unwrap()
                .map(|e| e.unwrap().path())
                .min()
                .unwrap();
            let text: String = std::fs::read_to_string(&points)
                .unwrap()
                .lines()
                .map(|l| {
                    l.split_whitespace()
                        .map(|v| (v.parse::<f64>().unwrap() * 1000.0).to_string())
                        .collect::<Vec<_>>()
                        .join(" ")
                        + "\n"
                })
                .collect();
            std::fs::write(points, text).unwrap();
        },
        &["points", "millimetres?"],
    );
    model_case(
        "points file missing",
        &|d| {
            let points = d
                .join("points")
                .read_dir()
                .unwrap()
                .map(|e| e.unwrap().path())
                .min()
                .unwrap();
            std::fs::remove_file(points).unwrap();
        },
        &["points"],
    );
    model_case(
        "estimator missing",
        &|d| std::fs::remove_file(d.join("estimator.onnx")).unwrap(),
        &["estimator.onnx"],
    );
    model_case(
        "estimator garbage",
        &|d| {
            std::fs::remove_file(d.join("estimator.onnx")).unwrap();
            std::fs::write(d.join("estimator.onnx"), b"not an onnx file").unwrap();
        },
        &["estimator.onnx"],
    );
    model_case(
        "networks swapped",
        &|d| {
            std::fs::remove_file(d.join("refiner.onnx")).unwrap();
            std::os::unix::fs::symlink(models_ok.join("estimator.onnx"), d.join("refiner.onnx"))
                .unwrap();
        },
        &["refiner.onnx"],
    );
    cases.push(case(
        "flag: refine iterations 1e6",
        &[
            &"eval",
            &"--data",
            &data,
            &"--refine-iterations",
            &"1000000",
            &"--json",
            &eval_json,
        ],
        &["refine_iterations", "1000000"],
    ));
    cases.push(case(
        "flag: --json into a missing folder",
        &[
            &"eval",
            &"--data",
            &data,
            &"--json",
            &root.join("no/such/eval.json"),
        ],
        &["--json", "no/such"],
    ));

    // ---- camera files: `estimate --camera BAD --out OUT/estimate`
    let rgb = data.join(scene).join("rgb/000000.png");
    let depth = data.join(scene).join("depth/000000.png");
    let estimate_out = out.join("estimate");
    let scratch_out = root.join("estimate-ok");
    succeeds(
        &[
            &"estimate",
            &"--rgb",
            &rgb,
            &"--depth",
            &depth,
            &"--camera",
            &data.join("camera.json"),
            &"--out",
            &scratch_out,
        ],
        &scratch,
    );
    let camera_text = std::fs::read_to_string(data.join("camera.json")).unwrap();
    let mut camera_case = |name: &str, edit: &dyn Fn(&mut serde_json::Value), expect: &[&str]| {
        let mut value: serde_json::Value = serde_json::from_str(&camera_text).unwrap();
        edit(&mut value);
        let path = write(
            &root.join(format!("cameras/{}/camera.json", name.replace(' ', "_"))),
            &value.to_string(),
        );
        let mut expect = expect.to_vec();
        expect.push("camera.json");
        cases.push(case(
            &format!("camera: {name}"),
            &[
                &"estimate",
                &"--rgb",
                &rgb,
                &"--depth",
                &depth,
                &"--camera",
                &path,
                &"--out",
                &estimate_out,
            ],
            &expect,
        ));
    };
    camera_case(
        "fy missing",
        &|v| {
            v.as_object_mut().unwrap().remove("fy");
        },
        &["fy"],
    );
    camera_case(
        "fx negative",
        &|v| v["fx"] = serde_json::json!(-500.0),
        &["camera.fx"],
    );
    camera_case(
        "width zero",
        &|v| v["width"] = serde_json::json!(0),
        &["camera.width"],
    );
    camera_case(
        "size of another image",
        &|v| v["width"] = serde_json::json!(1280),
        &["1280"],
    );
    camera_case(
        "depth scale zero",
        &|v| v["depth_scale"] = serde_json::json!(0.0),
        &["depth_scale"],
    );
    camera_case(
        "unknown field",
        &|v| v["distortion"] = serde_json::json!([0.1, 0.0]),
        &["distortion"],
    );
    cases.push(case(
        "estimate: --out is a file",
        &[
            &"estimate",
            &"--rgb",
            &rgb,
            &"--depth",
            &depth,
            &"--camera",
            &data.join("camera.json"),
            &"--out",
            &data.join("camera.json"),
        ],
        &["--out", "camera.json"],
    ));

    // ---- URDFs: `robot --urdf BAD`
    succeeds(&[&"robot"], &scratch);
    let link = |name: &str| format!(r#"<link name="{name}"/>"#);
    let joint = |name: &str, kind: &str, parent: &str, child: &str, limit: &str| {
        format!(
            r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><axis xyz="0 0 1"/>{limit}</joint>"#
        )
    };
    let limit = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;
    let mut urdf_case = |name: &str, body: String, expect: &[&str]| {
        let path = write(
            &root.join(format!("urdf/{}.urdf", name.replace(' ', "_"))),
            &format!(r#"<?xml version="1.0"?><robot name="t">{body}</robot>"#),
        );
        let mut expect = expect.to_vec();
        expect.push(".urdf");
        cases.push(case(
            &format!("urdf: {name}"),
            &[&"robot", &"--urdf", &path],
            &expect,
        ));
    };
    urdf_case(
        "missing child link",
        format!(
            "{}{}",
            link("a"),
            joint("j", "revolute", "a", "ghost", limit)
        ),
        &["`j`", "ghost"],
    );
    urdf_case(
        "cycle",
        format!(
            "{}{}{}{}",
            link("a"),
            link("b"),
            joint("ab", "fixed", "a", "b", ""),
            joint("ba", "fixed", "b", "a", "")
        ),
        &["cycle"],
    );
    urdf_case(
        "limits reversed",
        format!(
            "{}{}{}",
            link("a"),
            link("b"),
            joint(
                "j",
                "revolute",
                "a",
                "b",
                r#"<limit lower="1" upper="-1" effort="1" velocity="1"/>"#
            )
        ),
        &["`j`", "limit"],
    );
    urdf_case(
        "unknown joint type",
        format!(
            "{}{}{}",
            link("a"),
            link("b"),
            joint("j", "spherical", "a", "b", limit)
        ),
        &["spherical"],
    );
    urdf_case(
        "mesh missing",
        r#"<link name="a"><collision><geometry><mesh filename="missing.stl"/></geometry></collision></link>"#.to_string(),
        &["missing.stl"],
    );
    urdf_case("not xml", "<link name=".to_string(), &[]);
    urdf_case(
        "planner joints missing",
        format!(
            "{}{}{}",
            link("a"),
            link("b"),
            joint("j", "revolute", "a", "b", limit)
        ),
        &["arm_lift_joint"],
    );
    let stl_dir = root.join("urdf/stl");
    std::fs::create_dir_all(&stl_dir).unwrap();
    std::fs::write(
        stl_dir.join("bad.stl"),
        b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n",
    )
    .unwrap();
    urdf_case(
        "stl broken",
        r#"<link name="a"><collision><geometry><mesh filename="stl/bad.stl"/></geometry></collision></link>"#.to_string(),
        &["bad.stl"],
    );
    cases.push(case(
        "urdf: file missing",
        &[&"robot", &"--urdf", &root.join("urdf/none.urdf")],
        &["none.urdf"],
    ));

    // ---- server configs: `serve --config BAD`
    let server_yaml = workspace_file("configs/server.yaml");
    let mut server_case = |name: &str, text: String, expect: &[&str]| {
        let path = write(
            &root.join(format!("server/{}.yaml", name.replace(' ', "_"))),
            &text,
        );
        let mut expect = expect.to_vec();
        expect.push(".yaml");
        cases.push(case(
            &format!("server config: {name}"),
            &[&"serve", &"--config", &path],
            &expect,
        ));
    };
    server_case(
        "busy policy unknown",
        replaced(&server_yaml, "busy_policy: reject", "busy_policy: shrug"),
        &["busy_policy", "shrug"],
    );
    server_case(
        "unknown field",
        format!("verbosity: 3\n{server_yaml}"),
        &["verbosity"],
    );
    server_case(
        "attempts above the maximum",
        replaced(&server_yaml, "default_attempts: 3", "default_attempts: 30"),
        &["default_attempts"],
    );
    server_case(
        "unknown world mode",
        replaced(&server_yaml, "mode: sim", "mode: dream"),
        &["mode", "dream"],
    );

    let failures = check(&cases, &scratch, &out);
    println!(
        "{} bad inputs, {} handled as promised",
        cases.len(),
        cases.len() - failures.len()
    );
    assert!(cases.len() >= 60, "the corpus has {} cases", cases.len());
    assert!(
        failures.is_empty(),
        "{} of {} cases broke a promise:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}
