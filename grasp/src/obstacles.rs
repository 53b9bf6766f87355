//! The scene as parry shapes around one target, and the hand's queries against them:
//! static overlap, first contact along a straight motion, clearance.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::query::{self, ShapeCastOptions};
use parry3d_f64::shape::{Ball, Compound, Cuboid, Shape, SharedShape, TriMesh};
use serde::Serialize;

/// What a hand part ran into.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum ObstacleKind {
    /// The support table's box.
    Table,
    /// The object to be grasped (e.g. the palm reaching too deep).
    Target,
    /// Another object, by id.
    Object(u32),
    /// An observed point that belongs to neither the table nor the target.
    Cloud,
}

/// One shape of the hand at its pose in the world.
pub type HandPart = (SharedShape, Isometry3<f64>);

/// Which obstacles a query considers besides the other objects and the cloud.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Include {
    pub table: bool,
    pub target: bool,
}

impl Include {
    pub const EVERYTHING: Self = Self {
        table: true,
        target: true,
    };
    /// The fingers are meant to touch the target.
    pub const ALL_BUT_TARGET: Self = Self {
        table: true,
        target: false,
    };
    /// The lift carries the target away from the table it stood on.
    pub const OTHERS: Self = Self {
        table: false,
        target: false,
    };
    /// Everything a table-only check (`table_clearance`) left out.
    pub const ALL_BUT_TABLE: Self = Self {
        table: false,
        target: true,
    };
}

pub struct SceneObstacles<'a> {
    table: (Cuboid, Isometry3<f64>),
    target: (&'a TriMesh, Isometry3<f64>),
    /// The other objects' shapes: their convex hulls serve, and cost less than meshes.
    others: Vec<(u32, &'a dyn Shape, Isometry3<f64>)>,
    cloud: Option<Compound>,
}

impl<'a> SceneObstacles<'a> {
    /// `cloud` must already exclude the table's and the target's points.
    pub fn new(
        table: (Cuboid, Isometry3<f64>),
        target: (&'a TriMesh, Isometry3<f64>),
        others: Vec<(u32, &'a dyn Shape, Isometry3<f64>)>,
        cloud: &[Point3<f64>],
        point_radius: f64,
    ) -> Self {
        let cloud = (!cloud.is_empty() && point_radius > 0.0).then(|| {
            let ball = SharedShape::new(Ball::new(point_radius));
            Compound::new(
                cloud
                    .iter()
                    .map(|p| (Isometry3::translation(p.x, p.y, p.z), ball.clone()))
                    .collect(),
            )
        });
        Self {
            table,
            target,
            others,
            cloud,
        }
    }

    fn each(
        &self,
        include: Include,
    ) -> impl Iterator<Item = (ObstacleKind, &dyn Shape, &Isometry3<f64>)> {
        let table = include.table.then_some((
            ObstacleKind::Table,
            &self.table.0 as &dyn Shape,
            &self.table.1,
        ));
        let target = include.target.then_some((
            ObstacleKind::Target,
            self.target.0 as &dyn Shape,
            &self.target.1,
        ));
        let others = self
            .others
            .iter()
            .map(|(id, shape, pose)| (ObstacleKind::Object(*id), *shape, pose));
        let cloud = self
            .cloud
            .as_ref()
            .map(|c| (ObstacleKind::Cloud, c as &dyn Shape, &*IDENTITY));
        table.into_iter().chain(target).chain(others).chain(cloud)
    }

    /// The first obstacle any part overlaps, with the parts where they are.
    pub fn overlap(&self, parts: &[HandPart], include: Include) -> Option<ObstacleKind> {
        self.each(include).find_map(|(what, shape, pose)| {
            parts
                .iter()
                .any(|(part, part_pose)| {
                    query::intersection_test(part_pose, part.as_ref(), pose, shape).unwrap_or(true)
                })
                .then_some(what)
        })
    }

    /// The fraction of `motion` the parts translate before they meet the table (0: already
    /// touching), if they do.
    pub fn table_hit(&self, parts: &[HandPart], motion: &Vector3<f64>) -> Option<f64> {
        let (table, table_pose) = &self.table;
        first_contact(parts, motion, table, table_pose)
    }

    /// Smallest distance from the parts to the table, capped at `cap`: an upper bound of
    /// `clearance` that costs a fraction of it.
    pub fn table_clearance(&self, parts: &[HandPart], cap: f64) -> f64 {
        let (table, table_pose) = &self.table;
        parts.iter().fold(cap, |best, (part, part_pose)| {
            let d = query::distance(part_pose, part.as_ref(), table_pose, table).unwrap_or(0.0);
            best.min(d)
        })
    }

    /// The earliest obstacle met while the parts translate by `motion`, with the fraction
    /// of the motion done at first contact (0 = already touching at the start).
    pub fn first_hit(
        &self,
        parts: &[HandPart],
        motion: &Vector3<f64>,
        include: Include,
    ) -> Option<(ObstacleKind, f64)> {
        let mut first: Option<(ObstacleKind, f64)> = None;
        for (what, shape, pose) in self.each(include) {
            if let Some(toi) = first_contact(parts, motion, shape, pose) {
                if first.is_none_or(|(_, t)| toi < t) {
                    first = Some((what, toi));
                }
            }
        }
        first
    }

    /// Whether the parts, translating by `motion`, meet the target placed at `target_pose`
    /// instead of its estimate (a pose sample of the robust quality).
    pub fn hits_target_at(
        &self,
        parts: &[HandPart],
        motion: &Vector3<f64>,
        target_pose: &Isometry3<f64>,
    ) -> bool {
        first_contact(parts, motion, self.target.0, target_pose).is_some()
    }

    /// Smallest distance from the parts to any obstacle but the target, capped at `cap`.
    pub fn clearance(&self, parts: &[HandPart], cap: f64) -> f64 {
        let mut best = cap;
        for (_, shape, pose) in self.each(Include::ALL_BUT_TARGET) {
            for (part, part_pose) in parts {
                let d = query::distance(part_pose, part.as_ref(), pose, shape).unwrap_or(0.0);
                best = best.min(d);
            }
        }
        best
    }
}

/// The fraction of `motion` after which any part first touches `shape` at `pose`.
fn first_contact(
    parts: &[HandPart],
    motion: &Vector3<f64>,
    shape: &dyn Shape,
    pose: &Isometry3<f64>,
) -> Option<f64> {
    let options = ShapeCastOptions {
        max_time_of_impact: 1.0,
        target_distance: 0.0,
        stop_at_penetration: true,
        compute_impact_geometry_on_penetration: false,
    };
    let still = Vector3::zeros();
    parts
        .iter()
        .filter_map(|(part, part_pose)| {
            match query::cast_shapes(
                part_pose,
                motion,
                part.as_ref(),
                pose,
                &still,
                shape,
                options,
            ) {
                Ok(Some(h)) => Some(h.time_of_impact),
                Ok(None) => None,
                // An unsupported pair counts as a hit at the start: never pass unchecked.
                Err(_) => Some(0.0),
            }
        })
        .min_by(f64::total_cmp)
}

static IDENTITY: std::sync::LazyLock<Isometry3<f64>> =
    std::sync::LazyLock::new(Isometry3::identity);

#[cfg(test)]
mod tests {
    use super::*;

    fn cube_mesh(half: f64) -> TriMesh {
        let c = Cuboid::new(Vector3::repeat(half));
        let (v, i) = c.to_trimesh();
        TriMesh::new(v, i).unwrap()
    }

    #[test]
    fn overlap_sweep_and_clearance_agree_with_the_geometry() {
        let table = (
            Cuboid::new(Vector3::new(1.0, 1.0, 0.01)),
            Isometry3::translation(0.0, 0.0, -0.01),
        );
        let target = cube_mesh(0.02);
        let other = cube_mesh(0.02);
        let scene = SceneObstacles::new(
            table,
            (&target, Isometry3::translation(0.0, 0.0, 0.02)),
            vec![(
                9,
                &other as &dyn Shape,
                Isometry3::translation(0.3, 0.0, 0.02),
            )],
            &[Point3::new(-0.3, 0.0, 0.05)],
            0.005,
        );
        let probe = |x: f64, z: f64| -> Vec<HandPart> {
            vec![(
                SharedShape::new(Ball::new(0.01)),
                Isometry3::translation(x, 0.0, z),
            )]
        };
        assert_eq!(scene.overlap(&probe(0.0, 0.2), Include::EVERYTHING), None);
        assert_eq!(
            scene.overlap(&probe(0.0, 0.005), Include::EVERYTHING),
            Some(ObstacleKind::Table)
        );
        assert_eq!(
            scene.overlap(&probe(0.0, 0.04), Include::EVERYTHING),
            Some(ObstacleKind::Target)
        );
        assert_eq!(
            scene.overlap(&probe(0.0, 0.04), Include::ALL_BUT_TARGET),
            None
        );
        // Moving down from 0.2 towards the other cube: meets its top (z = 0.04) after
        // 0.2 − 0.04 − 0.01 = 0.15 of a 0.3 m motion.
        let (what, toi) = scene
            .first_hit(
                &probe(0.3, 0.2),
                &Vector3::new(0.0, 0.0, -0.3),
                Include::ALL_BUT_TARGET,
            )
            .unwrap();
        assert_eq!(what, ObstacleKind::Object(9));
        assert!((toi - 0.5).abs() < 1e-6, "{toi}");
        let (what, _) = scene
            .first_hit(
                &probe(-0.3, 0.2),
                &Vector3::new(0.0, 0.0, -0.15),
                Include::ALL_BUT_TARGET,
            )
            .unwrap();
        assert_eq!(what, ObstacleKind::Cloud);
        // Ball at height 0.1 above the table top, far from everything else.
        let d = scene.clearance(&probe(-0.6, 0.11), 1.0);
        assert!((d - 0.1).abs() < 1e-6, "{d}");
        // The table-only queries see the table and nothing else, and bound the clearance.
        assert_eq!(scene.table_clearance(&probe(0.6, 0.005), 1.0), 0.0);
        assert!(scene.table_clearance(&probe(0.0, 0.04), 1.0) > 0.0);
        assert_eq!(
            scene.overlap(&probe(0.6, 0.005), Include::ALL_BUT_TABLE),
            None
        );
        // 2 cm above the other cube's top, 6 cm above the table.
        let above_other = probe(0.3, 0.07);
        let to_table = scene.table_clearance(&above_other, 1.0);
        assert!((to_table - 0.06).abs() < 1e-6, "{to_table}");
        let overall = scene.clearance(&above_other, 1.0);
        assert!((overall - 0.02).abs() < 1e-6, "{overall}");
        assert_eq!(scene.table_clearance(&above_other, 0.05), 0.05);
    }
}
