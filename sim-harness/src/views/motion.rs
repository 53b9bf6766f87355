//! An attempt's motion in time: the robot's joint trajectory, straight in joint space between
//! keyframes, and each object's poses, interpolated between its keyframes (one keyframe: it
//! stays put). What the animations and the 3D recording play.

use nalgebra::Isometry3;
use robot_model::JointConfig;

use super::stage::{Posed, Role};

/// One object's poses over time.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    /// Its catalog id.
    pub obj_id: u32,
    /// The colour it is drawn in.
    pub role: Role,
    /// (time in seconds, model → world), times increasing; at least one.
    pub keys: Vec<(f64, Isometry3<f64>)>,
}

/// The robot's and the objects' motion over one attempt, from time 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// (time in seconds, joint values), times increasing; at least one.
    pub robot: Vec<(f64, JointConfig)>,
    /// Every object on the table.
    pub objects: Vec<Track>,
}

impl Motion {
    /// Seconds from the first keyframe to the last.
    pub fn duration(&self) -> f64 {
        let robot = self.robot.last().map_or(0.0, |k| k.0);
        self.objects
            .iter()
            .filter_map(|t| t.keys.last().map(|k| k.0))
            .fold(robot, f64::max)
    }

    /// The times of the frames shown at `fps` frames per second: 0, 1/fps, … up to and
    /// including the first one at or after the end.
    pub fn frame_times(&self, fps: u32) -> Vec<f64> {
        let n = (self.duration() * f64::from(fps) - 1e-9).ceil().max(0.0) as usize;
        (0..=n).map(|k| k as f64 / f64::from(fps)).collect()
    }

    /// The joint values at time `t` (held before the first and after the last keyframe).
    pub fn joints_at(&self, t: f64) -> JointConfig {
        let (a, b, s) = bracket(&self.robot, t);
        interpolate(a, b, s)
    }

    /// Every object's pose at time `t`.
    pub fn objects_at(&self, t: f64) -> Vec<Posed> {
        self.objects
            .iter()
            .map(|track| {
                let (a, b, s) = bracket(&track.keys, t);
                Posed {
                    obj_id: track.obj_id,
                    // Exactly the keyframe where one is held (slerp rounds).
                    pose: if s > 0.0 { a.lerp_slerp(b, s) } else { *a },
                    role: track.role,
                }
            })
            .collect()
    }
}

/// The configuration `s` of the way from `a` to `b`, straight in joint space.
pub fn interpolate(a: &JointConfig, b: &JointConfig, s: f64) -> JointConfig {
    let mut q = a.clone();
    for j in a.values.keys().chain(b.values.keys()) {
        q.set(j, a.get(j) + s * (b.get(j) - a.get(j)));
    }
    q
}

/// The keyframes around `t` and the share of the way from the first to the second.
fn bracket<T>(keys: &[(f64, T)], t: f64) -> (&T, &T, f64) {
    let after = keys.partition_point(|k| k.0 <= t);
    match (after.checked_sub(1).map(|i| &keys[i]), keys.get(after)) {
        (Some(a), Some(b)) => (&a.1, &b.1, (t - a.0) / (b.0 - a.0)),
        (Some(a), None) => (&a.1, &a.1, 0.0),
        (None, Some(b)) => (&b.1, &b.1, 0.0),
        (None, None) => unreachable!("a motion has at least one keyframe per track"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    fn motion() -> Motion {
        let q = |v: f64| JointConfig::new().with("arm_lift_joint", v);
        Motion {
            robot: vec![(0.0, q(0.0)), (2.0, q(0.2)), (2.5, q(0.2))],
            objects: vec![Track {
                obj_id: 3,
                role: Role::Target,
                keys: vec![
                    (1.0, Isometry3::translation(0.0, 0.0, 0.0)),
                    (
                        3.0,
                        Isometry3::from_parts(
                            Translation3::new(0.0, 0.0, 0.2),
                            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.0),
                        ),
                    ),
                ],
            }],
        }
    }

    #[test]
    fn samples_interpolate_between_keyframes_and_hold_outside() {
        let m = motion();
        assert_eq!(m.duration(), 3.0);
        assert!((m.joints_at(1.0).get("arm_lift_joint") - 0.1).abs() < 1e-12);
        assert_eq!(m.joints_at(-1.0).get("arm_lift_joint"), 0.0);
        assert_eq!(m.joints_at(9.0).get("arm_lift_joint"), 0.2);
        let at = |t| m.objects_at(t)[0].pose;
        assert_eq!(at(0.5), at(1.0), "held before its first keyframe");
        let mid = at(2.0);
        assert!((mid.translation.z - 0.1).abs() < 1e-12);
        assert!((mid.rotation.angle() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn frame_times_cover_the_duration_at_the_rate() {
        let m = motion();
        let times = m.frame_times(10);
        assert_eq!(times.len(), 31, "3 s at 10 fps and the first frame");
        assert!(times.windows(2).all(|w| (w[1] - w[0] - 0.1).abs() < 1e-12));
        assert_eq!(*times.last().unwrap(), 3.0);
    }
}
