//! Bad URDFs give typed errors that name the file and the offending element.

mod common;

use std::path::Path;

use robot_model::{PackageMap, RobotModel, RobotModelError};

fn load(body: &str) -> Result<RobotModel, RobotModelError> {
    let text = format!("<?xml version=\"1.0\"?><robot name=\"t\">{body}</robot>");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    // Without the shared meshes the package still resolves (to no file), so the errors stay.
    let packages = common::official_packages()
        .unwrap_or_else(|| PackageMap::new().with("hsrb_meshes", "/nonexistent/hsrb_meshes"));
    RobotModel::from_urdf_str(&text, Path::new("bad.urdf"), dir, &packages)
}

fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
    )
}

fn message(result: Result<RobotModel, RobotModelError>) -> String {
    match result {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_good_two_link_robot_loads() {
    let robot = load(&format!(
        r#"<link name="a"/><link name="b"/>{}"#,
        joint("j", "revolute", "a", "b")
    ))
    .unwrap();
    assert_eq!(robot.link_names().collect::<Vec<_>>(), ["a", "b"]);
}

#[test]
fn missing_link() {
    let m = message(load(&format!(
        r#"<link name="a"/>{}"#,
        joint("j", "revolute", "a", "ghost")
    )));
    assert!(
        m.contains("bad.urdf") && m.contains("`j`") && m.contains("child") && m.contains("ghost"),
        "{m}"
    );
}

#[test]
fn cycles() {
    let m = message(load(&format!(
        r#"<link name="a"/><link name="b"/>{}{}"#,
        joint("ab", "fixed", "a", "b"),
        joint("ba", "fixed", "b", "a")
    )));
    assert!(m.contains("cycle"), "{m}");
    // A root elsewhere does not hide the loop.
    let m = message(load(&format!(
        r#"<link name="r"/><link name="a"/><link name="b"/>{}{}"#,
        joint("ab", "fixed", "a", "b"),
        joint("ba", "fixed", "b", "a")
    )));
    assert!(m.contains("cycle"), "{m}");
}

#[test]
fn several_parents_and_roots() {
    let m = message(load(&format!(
        r#"<link name="a"/><link name="b"/><link name="c"/>{}{}"#,
        joint("ac", "fixed", "a", "c"),
        joint("bc", "fixed", "b", "c")
    )));
    assert!(
        m.contains("more than one joint") && m.contains("`c`"),
        "{m}"
    );
    let m = message(load(r#"<link name="a"/><link name="b"/>"#));
    assert!(m.contains("2 root links"), "{m}");
}

#[test]
fn unknown_and_unsupported_joint_types() {
    let m = message(load(&format!(
        r#"<link name="a"/><link name="b"/>{}"#,
        joint("j", "banana", "a", "b")
    )));
    assert!(m.contains("bad.urdf") && m.contains("banana"), "{m}");
    let m = message(load(&format!(
        r#"<link name="a"/><link name="b"/>{}"#,
        joint("j", "floating", "a", "b")
    )));
    assert!(
        m.contains("`j`") && m.contains("floating") && m.contains("not supported"),
        "{m}"
    );
}

#[test]
fn mimic_of_an_unknown_joint() {
    let mimic = r#"<joint name="m" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="nobody"/></joint>"#;
    let m = message(load(&format!(r#"<link name="a"/><link name="b"/>{mimic}"#)));
    assert!(m.contains("`m`") && m.contains("nobody"), "{m}");
}

#[test]
fn meshes_that_do_not_load() {
    let with_mesh = |file: &str| {
        format!(
            r#"<link name="a"><collision><geometry><mesh filename="{file}"/></geometry></collision></link>"#
        )
    };
    let m = message(load(&with_mesh("package://hsrb_meshes/meshes/none.stl")));
    assert!(m.contains("link `a`") && m.contains("none.stl"), "{m}");
    let m = message(load(&with_mesh("package://other_pkg/x.stl")));
    assert!(m.contains("other_pkg"), "{m}");
    // The crate's own Cargo.toml is not an STL.
    let m = message(load(&with_mesh("Cargo.toml")));
    assert!(m.contains("only STL"), "{m}");
    let m = message(load(&with_mesh("urdf/hsrb.urdf.stl")));
    assert!(m.contains("hsrb.urdf.stl"), "{m}");
    // A real mesh loads as its convex hull.
    if common::official_packages().is_some() {
        load(&with_mesh("package://hsrb_meshes/meshes/hand_v0/palm.stl")).unwrap();
    }
}

#[test]
fn bad_fields() {
    let m = message(load(
        r#"<link name="a"><collision><geometry><box size="0.1 -0.2 0.1"/></geometry></collision></link>"#,
    ));
    assert!(m.contains("link `a`") && m.contains("box y"), "{m}");
    let inverted = r#"<joint name="j" type="prismatic"><parent link="a"/><child link="b"/><limit lower="1" upper="-1" effort="1" velocity="1"/></joint>"#;
    let m = message(load(&format!(
        r#"<link name="a"/><link name="b"/>{inverted}"#
    )));
    assert!(m.contains("`j`") && m.contains("limit"), "{m}");
    let m = message(RobotModel::from_urdf(
        Path::new("/nonexistent/robot.urdf"),
        &PackageMap::new(),
    ));
    assert!(m.contains("/nonexistent/robot.urdf"), "{m}");
}
