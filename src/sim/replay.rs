//! The 3D replay topics of a run (docs/recording-contract.md): `/tf` (`foxglove.FrameTransforms`,
//! a frame per body under a fixed `world` frame), `/scene`
//! (`foxglove.SceneUpdate`: the track, and the vehicle's shapes attached to
//! the body frames) and `/events` (`foxglove.Log`: turnout panel entries,
//! Y/Q above Nadal's limit, loss and return of wheel–rail contact, solver
//! warnings) and, once at t = 0, `/robot_description` (ROS 2
//! `std_msgs/msg/String`: a URDF of the same shapes, for viewers that draw a
//! robot model but not `foxglove.SceneUpdate`, such as Rerun).
//!
//! Every `/scene` message carries the vehicle's entities as well as the
//! track's: a viewer that seeks rebuilds the scene from the last message of
//! each topic, so a vehicle sent only once would vanish after a seek.
//!
//! The URDF's links are named after the `/tf` frames (`world` and the body
//! frames), each joined to `world` by a floating joint, so that the frame
//! transforms of `/tf` move them; the track, undeflected, is the `world`
//! link's visuals. Foxglove reads the topic too but leaves it hidden unless
//! the user turns it on (it would draw the vehicle a second time).
//!
//! The input is plain data ([`ReplayInput`]), independent of the system's
//! type: the vehicle, its state vector, the alignment, the wheel forces and,
//! where the track model has them, the sleepers' and rail nodes' deflections.
//!
//! Frames: `world` has its origin and x axis at the track's start (`s = 0`),
//! z up. Each body's frame sits at its centre of gravity, x forward, y left,
//! z up, placed from its position `s` on the alignment's plan, the cant and
//! the body's own displacements and rotations. A wheelset's frame does not
//! turn with the wheels' spin (the shapes are round).
//!
//! Track deflections are millimetres on a 25 m vehicle: they are drawn
//! magnified by `track_deflection_scale`, body motions are not.

use std::io::{Seek, Write};

use crate::record::schemas::foxglove::{
    log::Level, Color, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms,
    KeyValuePair, LinePrimitive, Log, Point3, Pose, Quaternion, SceneEntity, SceneUpdate, Vector3,
};
use crate::record::{sim_time_ns, timestamp, McapRecorder, RecordError, Ros2StringTopic, Topic};
use crate::track::alignment::Alignment;
use crate::vehicle::{slot, BodyKind, Vehicle};

use crate::contact::wheel_rail::WheelForces;

mod shapes;
mod urdf;

pub use shapes::{track_entities, vehicle_entities};
pub use urdf::{robot_description, roll_pitch_yaw};

/// The fixed frame every body frame is a child of.
pub const WORLD_FRAME: &str = "world";

/// The topic of the URDF, the name ROS tools, Foxglove and Rerun look for.
pub const ROBOT_DESCRIPTION_TOPIC: &str = "/robot_description";

/// Flange angle used for Nadal's flange-climbing limit [rad]: 70°, the
/// flange flank of S1002 (EN 13715).
pub const NADAL_FLANGE_ANGLE_RAD: f64 = 70.0 * std::f64::consts::PI / 180.0;

/// Spacing of the nominal sleepers drawn for a track model without
/// sleepers of its own (the moving-mass track) [m].
pub const NOMINAL_SLEEPER_SPACING_M: f64 = 0.6;

/// Nadal's limit of Y/Q for flange climbing, `(tan γ − μ) / (1 + μ tan γ)`.
pub fn nadal_limit(flange_angle_rad: f64, friction: f64) -> f64 {
    let t = flange_angle_rad.tan();
    (t - friction) / (1.0 + friction * t)
}

/// A sleeper as the track model has it at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SleeperPose {
    /// Position along the route [m].
    pub s_m: f64,
    /// Length across the track [m].
    pub length_m: f64,
    /// Vertical displacement, positive up [m].
    pub z_m: f64,
    /// Roll [rad].
    pub roll_rad: f64,
}

/// A rail node (a rail mass) of both rails at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailNode {
    /// Position along the route [m].
    pub s_m: f64,
    /// Vertical displacement of the left and the right rail, positive up [m].
    pub z_m: [f64; 2],
}

/// Track data a discrete track model supplies; the moving-mass track has none.
#[derive(Debug, Clone, Copy)]
pub struct TrackView<'a> {
    /// The sleepers, in order along the route.
    pub sleepers: &'a [SleeperPose],
    /// The rail nodes, in order along the route.
    pub rail_nodes: &'a [RailNode],
}

/// One sample of a run as the replay topics need it.
#[derive(Debug, Clone, Copy)]
pub struct ReplayInput<'a> {
    /// Simulated time [s].
    pub t_s: f64,
    /// Carbody position along the route [m].
    pub s_m: f64,
    /// The vehicle (bodies, DOF lookup).
    pub vehicle: &'a Vehicle,
    /// The state vector (displacements).
    pub x: &'a [f64],
    /// The route.
    pub alignment: &'a Alignment,
    /// Forces of each wheelset's left and right wheel.
    pub wheels: &'a [[WheelForces; 2]],
    /// Sleeper and rail deflections, where the track model has them.
    pub track: Option<TrackView<'a>>,
}

/// A turnout panel (or any named stretch of track) whose entry is logged.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Its name (`switch`, `closure`, ...).
    pub name: String,
    /// Where it starts along the route [m].
    pub start_s_m: f64,
}

/// Settings of the replay topics.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplaySettings {
    /// Magnification of the track's deflections in `/scene`.
    pub track_deflection_scale: f64,
    /// How often the track's deflected shape is sent to `/scene` [Hz].
    pub scene_rate_hz: f64,
    /// Length of the track model drawn [m] (the alignment's length).
    pub model_length_m: f64,
    /// Lateral position of the rails' centre lines from the track centre [m].
    pub rail_offset_m: f64,
    /// Friction coefficient (for Nadal's limit).
    pub friction: f64,
    /// Panels whose entry by the leading wheelset is logged, in route order.
    pub panels: Vec<Panel>,
    /// Wheel radius (to draw the wheels) [m].
    pub wheel_radius_m: f64,
}

impl ReplaySettings {
    /// Nadal's Y/Q limit of these settings.
    pub fn nadal_limit(&self) -> f64 {
        nadal_limit(NADAL_FLANGE_ANGLE_RAD, self.friction)
    }
}

/// What the event detector remembers between samples.
#[derive(Debug, Clone, Copy, Default)]
struct WheelMemory {
    above_nadal: bool,
    peak_y_over_q: f64,
    lost_contact: bool,
    out_of_table: bool,
}

/// Writes `/tf`, `/scene`, `/events` and `/robot_description`.
pub struct ReplayRecorder {
    settings: ReplaySettings,
    tf: Topic<FrameTransforms>,
    /// Scratch: the sample's `/tf` message, refilled at each sample.
    tf_msg: FrameTransforms,
    scene: Topic<SceneUpdate>,
    events: Topic<Log>,
    robot_description: Ros2StringTopic,
    wheels: Vec<[WheelMemory; 2]>,
    next_panel: usize,
    next_scene_t_s: f64,
    samples: u64,
}

const SIDE_NAMES: [&str; 2] = ["left", "right"];

impl ReplayRecorder {
    /// Registers the four topics.
    pub fn new<W: Write + Seek>(
        recorder: &mut McapRecorder<W>,
        settings: ReplaySettings,
    ) -> Result<Self, RecordError> {
        Ok(Self {
            settings,
            tf: recorder.add_topic("/tf")?,
            tf_msg: FrameTransforms::default(),
            scene: recorder.add_topic("/scene")?,
            events: recorder.add_topic("/events")?,
            robot_description: recorder.add_ros2_string_topic(ROBOT_DESCRIPTION_TOPIC)?,
            wheels: Vec::new(),
            next_panel: 0,
            next_scene_t_s: 0.0,
            samples: 0,
        })
    }

    /// Writes a sample's messages.
    pub fn write<W: Write + Seek>(
        &mut self,
        recorder: &mut McapRecorder<W>,
        input: &ReplayInput<'_>,
    ) -> Result<(), RecordError> {
        let t_ns = sim_time_ns(input.t_s)?;
        frame_transforms_into(input, t_ns, &mut self.tf_msg);
        recorder.write(&self.tf, t_ns, &self.tf_msg)?;
        let first = self.samples == 0;
        if first {
            recorder.write_ros2_string(
                &self.robot_description,
                t_ns,
                &robot_description(&self.settings, input),
            )?;
        }
        let track_due = input.track.is_some() && input.t_s + 1e-12 >= self.next_scene_t_s;
        if first || track_due {
            let mut entities = vehicle_entities(&self.settings, input.vehicle, t_ns);
            entities.extend(track_entities(&self.settings, input, t_ns));
            recorder.write(
                &self.scene,
                t_ns,
                &SceneUpdate {
                    deletions: Vec::new(),
                    entities,
                },
            )?;
            if track_due {
                // Scheduled from the start so that the rate does not drift.
                let period = 1.0 / self.settings.scene_rate_hz;
                while self.next_scene_t_s <= input.t_s + 1e-12 {
                    self.next_scene_t_s += period;
                }
            }
        }
        for (level, name, message) in self.events(input) {
            recorder.write(
                &self.events,
                t_ns,
                &Log {
                    timestamp: Some(timestamp(t_ns)),
                    level: level as i32,
                    message,
                    name: name.to_owned(),
                    file: String::new(),
                    line: 0,
                },
            )?;
        }
        self.samples += 1;
        Ok(())
    }

    /// The events of this sample: edges only, so a wheel flanging for a
    /// second gives two entries, not a thousand.
    fn events(&mut self, input: &ReplayInput<'_>) -> Vec<(Level, &'static str, String)> {
        let mut out = Vec::new();
        let at = |s: f64| format!("t = {:.4} s, s = {:.3} m", input.t_s, s);
        if self.samples == 0 {
            out.push((
                Level::Info,
                "trackdyn.run",
                format!(
                    "run starts: carbody at s = {:.3} m; Nadal's Y/Q limit {:.3} (flange angle 70°, friction {})",
                    input.s_m,
                    self.settings.nadal_limit(),
                    self.settings.friction
                ),
            ));
        }
        let leading_s = input.s_m + input.vehicle.bodies()[input.vehicle.wheelsets()[0]].x_offset_m;
        while let Some(panel) = self.settings.panels.get(self.next_panel) {
            if leading_s < panel.start_s_m {
                break;
            }
            out.push((
                Level::Info,
                "trackdyn.track",
                format!(
                    "wheelset_1 enters the {} panel (starts at s = {:.3} m) at {}",
                    panel.name,
                    panel.start_s_m,
                    at(leading_s)
                ),
            ));
            self.next_panel += 1;
        }
        let limit = self.settings.nadal_limit();
        self.wheels
            .resize(input.wheels.len(), [WheelMemory::default(); 2]);
        for (i, &w) in input.vehicle.wheelsets().iter().enumerate() {
            let s_w = input.s_m + input.vehicle.bodies()[w].x_offset_m;
            for (k, side) in SIDE_NAMES.iter().enumerate() {
                let f = &input.wheels[i][k];
                let mem = &mut self.wheels[i][k];
                let q = f.vertical_force_n();
                let in_contact = f.count > 0 && q > 0.0;
                // Named only when an event is logged (most samples log none).
                let wheel = || format!("wheelset_{} {side} wheel", i + 1);
                if !in_contact && !mem.lost_contact {
                    out.push((
                        Level::Warning,
                        "trackdyn.contact",
                        format!("{} loses contact with the rail at {}", wheel(), at(s_w)),
                    ));
                } else if in_contact && mem.lost_contact {
                    out.push((
                        Level::Info,
                        "trackdyn.contact",
                        format!("{} is in contact again at {}", wheel(), at(s_w)),
                    ));
                }
                mem.lost_contact = !in_contact;
                // Flange climbing is a matter of the wheel pressed against
                // the rail's gauge face: Y towards the outside of the track
                // (+y for the left wheel, −y for the right one).
                let y_over_q = if in_contact {
                    let outward = if k == 0 { 1.0 } else { -1.0 };
                    outward * f.lateral_force_n() / q
                } else {
                    0.0
                };
                let above = y_over_q > limit;
                if above && !mem.above_nadal {
                    mem.peak_y_over_q = y_over_q;
                    out.push((
                        Level::Warning,
                        "trackdyn.contact",
                        format!(
                            "{}: Y/Q = {y_over_q:.3} above Nadal's limit {limit:.3} at {}",
                            wheel(),
                            at(s_w)
                        ),
                    ));
                } else if above {
                    mem.peak_y_over_q = mem.peak_y_over_q.max(y_over_q);
                } else if mem.above_nadal {
                    out.push((
                        Level::Info,
                        "trackdyn.contact",
                        format!(
                            "{}: Y/Q back below Nadal's limit at {} (peak {:.3})",
                            wheel(),
                            at(s_w),
                            mem.peak_y_over_q
                        ),
                    ));
                }
                mem.above_nadal = above;
                if f.out_of_table && !mem.out_of_table {
                    out.push((
                        Level::Warning,
                        "trackdyn.solver",
                        format!(
                            "{}: the wheelset left the contact table's lateral range at {}; contact held at the table's edge",
                            wheel(),
                            at(s_w)
                        ),
                    ));
                }
                mem.out_of_table = f.out_of_table;
            }
        }
        out
    }
}

/// The pose of a point of the track cross-section at `s_m`, lateral offset
/// `y_m` and height `z_m` in the track plane (rotated by the cant), with
/// extra roll, pitch and yaw of the object [m, rad] → world position and
/// (roll, pitch, yaw).
fn track_pose(
    alignment: &Alignment,
    s_m: f64,
    along_m: f64,
    y_m: f64,
    z_m: f64,
) -> ([f64; 3], f64, f64) {
    let [px, py, heading] = alignment.plan_position(s_m);
    let cant = alignment.at(s_m).cant_roll_rad;
    // The cant turns the cross-section about the centreline.
    let (yc, zc) = (
        y_m * cant.cos() - z_m * cant.sin(),
        y_m * cant.sin() + z_m * cant.cos(),
    );
    let (sh, ch) = heading.sin_cos();
    (
        [px + along_m * ch - yc * sh, py + along_m * sh + yc * ch, zc],
        heading,
        cant,
    )
}

/// Quaternion of yaw ψ, then pitch θ, then roll φ (z–y–x, intrinsic).
pub fn quaternion_zyx(roll: f64, pitch: f64, yaw: f64) -> Quaternion {
    let (sr, cr) = (0.5 * roll).sin_cos();
    let (sp, cp) = (0.5 * pitch).sin_cos();
    let (sy, cy) = (0.5 * yaw).sin_cos();
    Quaternion {
        w: cr * cp * cy + sr * sp * sy,
        x: sr * cp * cy - cr * sp * sy,
        y: cr * sp * cy + sr * cp * sy,
        z: cr * cp * sy - sr * sp * cy,
    }
}

fn pose(position: [f64; 3], orientation: Quaternion) -> Pose {
    Pose {
        position: Some(Vector3 {
            x: position[0],
            y: position[1],
            z: position[2],
        }),
        orientation: Some(orientation),
    }
}

fn identity() -> Quaternion {
    Quaternion {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    }
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Option<Color> {
    Some(Color { r, g, b, a })
}

/// A frame per body, child of [`WORLD_FRAME`].
pub fn frame_transforms(input: &ReplayInput<'_>, t_ns: u64) -> FrameTransforms {
    let mut tf = FrameTransforms::default();
    frame_transforms_into(input, t_ns, &mut tf);
    tf
}

/// [`frame_transforms`] written over `tf`: its transforms' vector and
/// frame names keep their allocations from one sample to the next (the
/// same message, the same bytes).
pub fn frame_transforms_into(input: &ReplayInput<'_>, t_ns: u64, tf: &mut FrameTransforms) {
    let vehicle = input.vehicle;
    let n = vehicle.bodies().len();
    tf.transforms.truncate(n);
    tf.transforms.resize_with(n, FrameTransform::default);
    for (b, out) in tf.transforms.iter_mut().enumerate() {
        {
            let body = &vehicle.bodies()[b];
            let q = |sl: usize| vehicle.dof(b, sl).map_or(0.0, |d| input.x[d]);
            // A wheelset's pitch slot is its spin perturbation, not drawn.
            let pitch = if vehicle.is_wheelset(b) {
                0.0
            } else {
                q(slot::PITCH)
            };
            let s_b = input.s_m + body.x_offset_m;
            let (position, heading, cant) = track_pose(
                input.alignment,
                s_b,
                q(slot::X),
                q(slot::Y),
                body.cg_height_m + q(slot::Z),
            );
            let mut parent_frame_id = std::mem::take(&mut out.parent_frame_id);
            parent_frame_id.clear();
            parent_frame_id.push_str(WORLD_FRAME);
            let mut child_frame_id = std::mem::take(&mut out.child_frame_id);
            child_frame_id.clear();
            child_frame_id.push_str(body.name);
            *out = FrameTransform {
                timestamp: Some(timestamp(t_ns)),
                parent_frame_id,
                child_frame_id,
                translation: Some(Vector3 {
                    x: position[0],
                    y: position[1],
                    z: position[2],
                }),
                rotation: Some(quaternion_zyx(
                    cant + q(slot::ROLL),
                    pitch,
                    heading + q(slot::YAW),
                )),
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nadal_limit_for_70_degrees() {
        // (tan 70° − 0.3) / (1 + 0.3 tan 70°) = (2.7475 − 0.3) / 1.8242 = 1.3416.
        assert!((nadal_limit(NADAL_FLANGE_ANGLE_RAD, 0.3) - 1.3416).abs() < 1e-4);
        // Frictionless: tan γ.
        assert!((nadal_limit(NADAL_FLANGE_ANGLE_RAD, 0.0) - 2.7475).abs() < 1e-4);
    }

    fn rotate(q: &Quaternion, v: [f64; 3]) -> [f64; 3] {
        // v' = q v q*, expanded.
        let (w, x, y, z) = (q.w, q.x, q.y, q.z);
        let m = [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ];
        [0, 1, 2].map(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
    }

    #[test]
    fn roll_pitch_yaw_inverts_quaternion_zyx() {
        for &(r, p, y) in &[
            (0.0, 0.0, 0.0),
            (0.3, -0.2, 2.0),
            (-1.2, 0.7, -3.0),
            (0.01, 0.0, 1.5),
        ] {
            let [r2, p2, y2] = roll_pitch_yaw(&quaternion_zyx(r, p, y));
            assert!((r - r2).abs() < 1e-12 && (p - p2).abs() < 1e-12 && (y - y2).abs() < 1e-12);
        }
    }

    #[test]
    fn quaternion_turns_axes_as_yaw_pitch_roll() {
        let close = |a: [f64; 3], b: [f64; 3]| a.iter().zip(b).all(|(p, q)| (p - q).abs() < 1e-12);
        // Yaw 90°: x → y.
        let q = quaternion_zyx(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        assert!(close(rotate(&q, [1.0, 0.0, 0.0]), [0.0, 1.0, 0.0]));
        // Roll 90° (right-hand about x): y (left) → z (up).
        let q = quaternion_zyx(std::f64::consts::FRAC_PI_2, 0.0, 0.0);
        assert!(close(rotate(&q, [0.0, 1.0, 0.0]), [0.0, 0.0, 1.0]));
        // Pitch 90° about y: z → x.
        let q = quaternion_zyx(0.0, std::f64::consts::FRAC_PI_2, 0.0);
        assert!(close(rotate(&q, [0.0, 0.0, 1.0]), [1.0, 0.0, 0.0]));
        // Unit length for any angles.
        let q = quaternion_zyx(0.3, -0.2, 2.0);
        assert!(((q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z) - 1.0).abs() < 1e-12);
    }
}
