//! The BOP results CSV (ARCHITECTURE.md, Contracts): `scene_id,im_id,obj_id,score,R,t,time`, R nine numbers
//! row-major, t in millimetres, both space-separated; `time` is seconds for the whole image.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::Isometry3;

use densegrasp_core::write_atomic;
use densegrasp_core::{isometry_from_rt, rotation_row_major};
use densegrasp_core::{DataError, Result};

pub const HEADER: &str = "scene_id,im_id,obj_id,score,R,t,time";

/// One row of the BOP results CSV: an estimated pose of one object in one image.
#[derive(Clone, Debug, PartialEq)]
pub struct BopResult {
    /// BOP scene id (the six-digit scene folder's number).
    pub scene_id: u32,
    /// Image id within the scene.
    pub im_id: u32,
    /// BOP object id of the estimated object.
    pub obj_id: u32,
    /// Confidence of the estimate; higher is more confident.
    pub score: f64,
    /// Metres inside; millimetres in the file.
    pub pose: Isometry3<f64>,
    /// Seconds spent on the whole image (the `time` column; BOP expects one value per image).
    pub time_s: f64,
}

fn join(values: impl IntoIterator<Item = f64>) -> String {
    values
        .into_iter()
        .map(|v| format!("{v}"))
        .collect::<Vec<_>>()
        .join(" ")
}

pub fn format_bop_results(rows: &[BopResult]) -> String {
    let mut out = String::from(HEADER);
    out.push('\n');
    for r in rows {
        let t = r.pose.translation.vector * 1000.0;
        // Writing to a String cannot fail.
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{}",
            r.scene_id,
            r.im_id,
            r.obj_id,
            r.score,
            join(rotation_row_major(&r.pose)),
            join(t.iter().copied()),
            r.time_s
        );
    }
    out
}

/// Writes `rows` as a results CSV (header, then one line per row; t in mm) atomically.
pub fn write_bop_results(path: &Path, rows: &[BopResult]) -> Result<()> {
    write_atomic(path, format_bop_results(rows).as_bytes())
}

/// Parses results CSV text; `path` names the file in errors.
pub fn parse_bop_results(path: &Path, text: &str) -> Result<Vec<BopResult>> {
    let mut lines = text.lines();
    if lines.next().map(str::trim) != Some(HEADER) {
        return Err(DataError::format(
            path,
            "header",
            format!("expected `{HEADER}`"),
        ));
    }
    lines
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, line)| {
            let row = i + 2;
            let field = |name: &str| format!("line {row}.{name}");
            let cols: Vec<&str> = line.split(',').collect();
            if cols.len() != 7 {
                return Err(DataError::format(
                    path,
                    field("columns"),
                    format!("{} columns, 7 expected", cols.len()),
                ));
            }
            let num = |c: usize, name: &str| -> Result<f64> {
                cols[c].trim().parse().map_err(|_| {
                    DataError::format(path, field(name), format!("`{}` is not a number", cols[c]))
                })
            };
            let id = |c: usize, name: &str| -> Result<u32> {
                cols[c].trim().parse().map_err(|_| {
                    DataError::format(path, field(name), format!("`{}` is not an id", cols[c]))
                })
            };
            let numbers = |c: usize, name: &str, n: usize| -> Result<Vec<f64>> {
                let v: std::result::Result<Vec<f64>, _> =
                    cols[c].split_whitespace().map(str::parse).collect();
                match v {
                    Ok(v) if v.len() == n && v.iter().all(|x| x.is_finite()) => Ok(v),
                    _ => Err(DataError::format(
                        path,
                        field(name),
                        format!("expected {n} finite numbers"),
                    )),
                }
            };
            let r = numbers(4, "R", 9)?;
            let t = numbers(5, "t", 3)?;
            let mut r9 = [0.0; 9];
            r9.copy_from_slice(&r);
            let pose = isometry_from_rt(&r9, [t[0] / 1000.0, t[1] / 1000.0, t[2] / 1000.0])
                .map_err(|m| DataError::format(path, field("R"), m))?;
            let score = num(3, "score")?;
            if !score.is_finite() {
                return Err(DataError::format(
                    path,
                    field("score"),
                    format!("{score} is not finite"),
                ));
            }
            let time_s = num(6, "time")?;
            if !(time_s.is_finite() && time_s >= 0.0) && time_s != -1.0 {
                return Err(DataError::format(
                    path,
                    field("time"),
                    format!("{time_s} is neither seconds ≥ 0 nor BOP's -1 (not measured)"),
                ));
            }
            Ok(BopResult {
                scene_id: id(0, "scene_id")?,
                im_id: id(1, "im_id")?,
                obj_id: id(2, "obj_id")?,
                score,
                pose,
                time_s,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn round_trip_keeps_poses_and_writes_millimetres() {
        let pose = Isometry3::new(Vector3::new(0.1, -0.02, 0.75), Vector3::new(0.3, -0.2, 1.1));
        let rows = vec![
            BopResult {
                scene_id: 48,
                im_id: 1,
                obj_id: 5,
                score: 0.9,
                pose,
                time_s: 0.061,
            },
            BopResult {
                scene_id: 48,
                im_id: 1,
                obj_id: 6,
                score: 0.4,
                pose: Isometry3::identity(),
                time_s: 0.061,
            },
        ];
        let text = format_bop_results(&rows);
        assert!(text.starts_with("scene_id,im_id,obj_id,score,R,t,time\n48,1,5,0.9,"));
        let t_mm: Vec<f64> = text
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .nth(5)
            .unwrap()
            .split(' ')
            .map(|v| v.parse().unwrap())
            .collect();
        assert!((t_mm[0] - 100.0).abs() < 1e-9 && (t_mm[2] - 750.0).abs() < 1e-9);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("results.csv");
        write_bop_results(&path, &rows).unwrap();
        let back = parse_bop_results(&path, &std::fs::read_to_string(&path).unwrap()).unwrap();
        assert_eq!(back.len(), 2);
        assert!(
            (back[0].pose.to_homogeneous() - pose.to_homogeneous())
                .abs()
                .max()
                < 1e-12
        );
        assert_eq!(
            (back[1].obj_id, back[1].score, back[1].time_s),
            (6, 0.4, 0.061)
        );
    }

    #[test]
    fn bad_rows_name_line_and_field() {
        let path = Path::new("results.csv");
        let err = parse_bop_results(
            path,
            "scene_id,im_id,obj_id,score,R,t,time\n1,2,3,0.5,1 0 0 0 1 0 0 0,0 0 1,0.1\n",
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("results.csv") && err.contains("line 2.R"),
            "{err}"
        );
        let row = |r: &str| format!("{HEADER}\n48,1,5,0.9,{r},0 0 700,0.05\n");
        for bad_r in [
            "-1 0 0 0 -1 0 0 0 -1",
            "0 0 0 0 0 0 0 0 0",
            "2 0 0 0 2 0 0 0 2",
        ] {
            let err = parse_bop_results(path, &row(bad_r))
                .unwrap_err()
                .to_string();
            assert!(
                err.contains("line 2.R") && err.contains("not a rotation"),
                "{err}"
            );
        }
        assert!(parse_bop_results(path, &row("1 0 0 0 1 0 0 0 1")).is_ok());
        assert!(parse_bop_results(path, "bad header\n")
            .unwrap_err()
            .to_string()
            .contains("header"));
    }
}
