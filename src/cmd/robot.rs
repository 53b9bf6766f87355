//! `densegrasp robot`: loads a robot description (the built-in HSR-B unless `--urdf`), checks
//! that it has the joints the whole-body planner drives, and prints its links and movable
//! joints with their limits. A bad URDF is an error naming the file and the element.

use std::path::PathBuf;

use anyhow::bail;
use robot_model::{JointKind, PackageMap, RobotModel, WHOLE_BODY_JOINTS};

#[derive(clap::Args)]
pub struct Args {
    /// URDF file; the built-in HSR-B description when left out.
    #[arg(long)]
    pub urdf: Option<PathBuf>,
    /// `NAME=DIR`: `package://NAME/…` mesh paths resolve inside DIR (repeatable).
    #[arg(long = "package", value_name = "NAME=DIR", value_parser = parse_package)]
    pub packages: Vec<(String, PathBuf)>,
}

fn parse_package(text: &str) -> Result<(String, PathBuf), String> {
    match text.split_once('=') {
        Some((name, dir)) if !name.is_empty() && !dir.is_empty() => {
            Ok((name.to_string(), PathBuf::from(dir)))
        }
        _ => Err(format!("{text:?} is not NAME=DIR")),
    }
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let robot = match &args.urdf {
        None => RobotModel::hsrb(),
        Some(path) => {
            let packages = args
                .packages
                .iter()
                .fold(PackageMap::new(), |map, (name, dir)| map.with(name, dir));
            RobotModel::from_urdf(path, &packages)?
        }
    };
    let description = robot.description();
    let missing: Vec<&str> = WHOLE_BODY_JOINTS
        .iter()
        .copied()
        .filter(|name| description.joint_index(name).is_none())
        .collect();
    if !missing.is_empty() {
        bail!(
            "{}: joints {} are missing; the whole-body planner drives {}",
            description.file.display(),
            missing.join(", "),
            WHOLE_BODY_JOINTS.join(", ")
        );
    }
    println!(
        "{}: {} links (root `{}`), {} joints",
        description.file.display(),
        description.links.len(),
        description.links[description.root].name,
        description.joints.len()
    );
    for joint in &description.joints {
        let kind = match joint.kind {
            JointKind::Fixed => continue,
            JointKind::Revolute { .. } => "revolute",
            JointKind::Prismatic { .. } => "prismatic",
        };
        let limits = joint.limits.map_or("continuous".to_string(), |(lo, hi)| {
            format!("[{lo:.4}, {hi:.4}]")
        });
        let mimic = joint
            .mimic
            .map(|m| format!(", mimics {}", description.joints[m.joint].name))
            .unwrap_or_default();
        println!("  {:<28} {kind:<9} {limits}{mimic}", joint.name);
    }
    Ok(())
}
