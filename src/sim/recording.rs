//! The recording of a run: turns each [`Sample`] into the messages of
//! docs/recording-contract.md (`/vehicle/<body>`, `/contact/wheelset_<i>/<side>`,
//! `/moving_mass/wheelset_<i>`) and writes them through an [`McapRecorder`].

use std::io::{Seek, Write};

use crate::contact::geometry::RailPieceKind;
use crate::record::schemas::{
    BeamSection, BodyState, ContactPoint, MovingMassTrack, RailArray, RailPiece, Sleeper,
    SleeperArray, SleeperState, TrackLayout, WheelRailContact,
};
use crate::record::{sim_time_ns, timestamp, McapRecorder, RecordError, Topic};
use crate::vehicle::slot;

use super::replay::{
    RailNode, ReplayInput, ReplayRecorder, ReplaySettings, SleeperPose, TrackView,
};
use super::run::{Observer, Sample};
use super::track_model::{SleeperInfo, SleeperLayout, SleeperSample, UnitSample};
use super::vehicle_on_track::VehicleOnTrack;
use crate::contact::wheel_rail::WheelForces;

/// Writes the samples of a run into a recording.
pub struct RunRecorder<'r, W: Write + Seek> {
    recorder: &'r mut McapRecorder<W>,
    bodies: Vec<Topic<BodyState>>,
    contacts: Vec<[Topic<WheelRailContact>; 2]>,
    moving_mass: Vec<Topic<MovingMassTrack>>,
    track: Option<TrackTopics>,
    replay: Option<ReplayRecorder>,
    /// Scratch: the travelling units' states of a sample.
    units: Vec<UnitSample>,
    /// Scratch: the sleepers and rail nodes the 3D replay draws.
    view: (Vec<SleeperPose>, Vec<RailNode>),
    /// Scratch: a wheel's `/contact/...` message, refilled at each wheel
    /// and sample so that its points keep their allocation (the same
    /// message, the same bytes).
    contact_msg: WheelRailContact,
}

/// The topics of a track with sleepers of its own.
struct TrackTopics {
    layout: SleeperLayout,
    layout_topic: Topic<TrackLayout>,
    layout_written: bool,
    sleepers: Topic<SleeperArray>,
    rails: Topic<RailArray>,
    /// The listed sleepers (0-based index) and their topics.
    sleeper: Vec<(usize, Topic<SleeperState>)>,
    /// Scratch: the sleepers' states of a sample.
    states: Vec<SleeperSample>,
    /// The sleepers (0-based) `states` are of, when not all: a travelling
    /// window's.
    window: Option<std::ops::Range<usize>>,
    /// Scratch: the sample's `/track/sleepers` and `/track/rails`
    /// messages, refilled at each sample so that their arrays keep their
    /// allocations (the same messages, the same bytes).
    sleeper_msg: SleeperArray,
    rail_msg: RailArray,
}

impl TrackTopics {
    /// The first sleeper (0-based) of the sample's states.
    fn first(&self) -> usize {
        self.window.as_ref().map_or(0, |w| w.start)
    }

    /// The layout of the sleepers of the sample's states.
    fn sampled(&self) -> &[SleeperInfo] {
        let first = self.first();
        &self.layout.sleepers[first..first + self.states.len()]
    }
}

impl<'r, W: Write + Seek> RunRecorder<'r, W> {
    /// Registers the topics of the parts `system`'s track has; its
    /// sleepers listed in `sleepers` (0-based) get a topic of their own.
    pub fn new(
        recorder: &'r mut McapRecorder<W>,
        system: &VehicleOnTrack,
        sleepers: &[usize],
    ) -> Result<Self, RecordError> {
        let mut bodies = Vec::new();
        for body in system.vehicle.bodies() {
            let name = body.name;
            bodies.push(recorder.add_topic::<BodyState>(&format!("/vehicle/{name}"))?);
        }
        let parts = system.track.parts();
        let mut contacts = Vec::new();
        let mut moving_mass = Vec::new();
        for i in 1..=system.vehicle.wheelsets().len() {
            contacts.push([
                recorder.add_topic::<WheelRailContact>(&format!("/contact/wheelset_{i}/left"))?,
                recorder.add_topic::<WheelRailContact>(&format!("/contact/wheelset_{i}/right"))?,
            ]);
            if parts.travelling_units {
                moving_mass.push(
                    recorder.add_topic::<MovingMassTrack>(&format!("/moving_mass/wheelset_{i}"))?,
                );
            }
        }
        let track = match parts.sleepers {
            None => None,
            Some(layout) => {
                let mut sleeper = Vec::new();
                for &i in sleepers {
                    let topic = format!("/track/sleeper/{:03}", i + 1);
                    sleeper.push((i, recorder.add_topic::<SleeperState>(&topic)?));
                }
                Some(TrackTopics {
                    layout,
                    layout_topic: recorder.add_topic::<TrackLayout>("/track/layout")?,
                    layout_written: false,
                    sleepers: recorder.add_topic::<SleeperArray>("/track/sleepers")?,
                    rails: recorder.add_topic::<RailArray>("/track/rails")?,
                    sleeper,
                    states: Vec::new(),
                    window: None,
                    sleeper_msg: SleeperArray::default(),
                    rail_msg: RailArray::default(),
                })
            }
        };
        Ok(Self {
            recorder,
            bodies,
            contacts,
            moving_mass,
            track,
            replay: None,
            units: Vec::new(),
            view: (Vec::new(), Vec::new()),
            contact_msg: WheelRailContact::default(),
        })
    }

    /// Also writes the 3D replay topics `/tf`, `/scene`, `/events` and
    /// `/robot_description`.
    pub fn with_replay(mut self, settings: ReplaySettings) -> Result<Self, RecordError> {
        self.replay = Some(ReplayRecorder::new(self.recorder, settings)?);
        Ok(self)
    }

    fn write_all(&mut self, s: &Sample<'_>) -> Result<(), RecordError> {
        let t_ns = sim_time_ns(s.t_s)?;
        let ts = Some(timestamp(t_ns));
        let sys = s.system;
        let vehicle = &sys.vehicle;
        for b in 0..vehicle.bodies().len() {
            let get = |q: &[f64], sl: usize| vehicle.dof(b, sl).map_or(0.0, |d| q[d]);
            let msg = BodyState {
                timestamp: ts,
                s_m: s.s_m + vehicle.bodies()[b].x_offset_m,
                x_m: get(s.x, slot::X),
                y_m: get(s.x, slot::Y),
                z_m: get(s.x, slot::Z),
                roll_rad: get(s.x, slot::ROLL),
                pitch_rad: get(s.x, slot::PITCH),
                yaw_rad: get(s.x, slot::YAW),
                vx_m_s: get(s.v, slot::X),
                vy_m_s: get(s.v, slot::Y),
                vz_m_s: get(s.v, slot::Z),
                roll_rate_rad_s: get(s.v, slot::ROLL),
                pitch_rate_rad_s: get(s.v, slot::PITCH),
                yaw_rate_rad_s: get(s.v, slot::YAW),
                ax_m_s2: get(s.a, slot::X),
                ay_m_s2: get(s.a, slot::Y),
                az_m_s2: get(s.a, slot::Z),
                roll_acc_rad_s2: get(s.a, slot::ROLL),
                pitch_acc_rad_s2: get(s.a, slot::PITCH),
                yaw_acc_rad_s2: get(s.a, slot::YAW),
            };
            self.recorder.write(&self.bodies[b], t_ns, &msg)?;
        }
        let o = sys.track_offset();
        let (x_t, v_t, a_t) = (&s.x[o..], &s.v[o..], &s.a[o..]);
        if !self.moving_mass.is_empty() {
            sys.track.unit_samples(x_t, &mut self.units);
        }
        for i in 0..vehicle.wheelsets().len() {
            let s_w = sys.wheelset_s_m(i, s.s_m);
            for k in 0..2 {
                fill_contact_message(&mut self.contact_msg, &sys.wheels[i][k], s_w, ts);
                self.recorder
                    .write(&self.contacts[i][k], t_ns, &self.contact_msg)?;
            }
            let (Some(topic), Some(u)) = (self.moving_mass.get(i), self.units.get(i)) else {
                continue;
            };
            let msg = MovingMassTrack {
                timestamp: ts,
                s_m: s_w,
                railpad_left_n: u.railpad_n[0],
                railpad_right_n: u.railpad_n[1],
                ballast_left_n: u.ballast_n[0],
                ballast_right_n: u.ballast_n[1],
                lateral_wall_n: u.lateral_wall_n,
                rail_left_z_m: u.rail_z_m[0],
                rail_right_z_m: u.rail_z_m[1],
                sleeper_z_m: u.sleeper_z_m,
                sleeper_y_m: u.sleeper_y_m,
            };
            self.recorder.write(topic, t_ns, &msg)?;
        }
        if let Some(topics) = &mut self.track {
            sys.track.sleeper_samples(x_t, v_t, a_t, &mut topics.states);
            topics.window = sys.track.sleeper_window();
            write_track(self.recorder, topics, t_ns, ts)?;
        }
        if let Some(replay) = &mut self.replay {
            // A track with sleepers shows them and its rails as they
            // deflect; a travelling track has none of its own to show.
            let (sleepers, rail_nodes) = &mut self.view;
            sleepers.clear();
            rail_nodes.clear();
            if let Some(topics) = &self.track {
                track_view(topics, sleepers, rail_nodes);
            }
            let input = ReplayInput {
                t_s: s.t_s,
                s_m: s.s_m,
                vehicle,
                x: s.x,
                alignment: &sys.alignment,
                wheels: &sys.wheels,
                track: self.track.as_ref().map(|_| TrackView {
                    sleepers,
                    rail_nodes,
                }),
            };
            replay.write(self.recorder, &input)?;
        }
        Ok(())
    }
}

/// The sleepers and rail nodes of a sample as the 3D replay draws them,
/// appended to `sleepers` and `rails`.
fn track_view(topics: &TrackTopics, sleepers: &mut Vec<SleeperPose>, rails: &mut Vec<RailNode>) {
    for (sleeper, st) in topics.sampled().iter().zip(&topics.states) {
        sleepers.push(SleeperPose {
            s_m: sleeper.s_m,
            length_m: sleeper.length_m,
            z_m: st.z_m,
            roll_rad: st.roll_rad,
        });
        rails.push(RailNode {
            s_m: sleeper.s_m,
            z_m: st.rail_z_m,
        });
    }
}

/// The messages of a track with sleepers, of one sample.
fn write_track<W: Write + Seek>(
    recorder: &mut McapRecorder<W>,
    topics: &mut TrackTopics,
    t_ns: u64,
    ts: Option<prost_types::Timestamp>,
) -> Result<(), RecordError> {
    let layout = &topics.layout;
    if !topics.layout_written {
        recorder.write(&topics.layout_topic, t_ns, &layout_message(layout, ts))?;
        topics.layout_written = true;
    }
    let lateral = layout.lateral;
    let first = topics.first();
    let mut msg = std::mem::take(&mut topics.sleeper_msg);
    clear_sleeper_array(&mut msg);
    msg.timestamp = ts;
    // State `i` of the sample is of sleeper `first + i` (0-based).
    let state = |i: usize| {
        let st = &topics.states[i];
        SleeperState {
            timestamp: ts,
            id: (first + i) as u32 + 1,
            s_m: layout.sleepers[first + i].s_m,
            railpad_left_n: st.railpad_n[0],
            railpad_right_n: st.railpad_n[1],
            ballast_left_n: st.ballast_n[0],
            ballast_middle_n: st.ballast_n[1],
            ballast_right_n: st.ballast_n[2],
            z_m: st.z_m,
            vz_m_s: st.vz_m_s,
            az_m_s2: st.az_m_s2,
            roll_rad: st.roll_rad,
            y_m: st.y_m,
            railpad_lateral_left_n: st.railpad_lateral_n[0],
            railpad_lateral_right_n: st.railpad_lateral_n[1],
        }
    };
    let n = topics.states.len();
    for i in 0..n {
        let st = state(i);
        msg.railpad_left_n.push(st.railpad_left_n);
        msg.railpad_right_n.push(st.railpad_right_n);
        msg.ballast_left_n.push(st.ballast_left_n);
        msg.ballast_middle_n.push(st.ballast_middle_n);
        msg.ballast_right_n.push(st.ballast_right_n);
        msg.z_m.push(st.z_m);
        msg.vz_m_s.push(st.vz_m_s);
        msg.az_m_s2.push(st.az_m_s2);
        msg.roll_rad.push(st.roll_rad);
        if lateral {
            msg.y_m.push(st.y_m);
            msg.railpad_lateral_left_n.push(st.railpad_lateral_left_n);
            msg.railpad_lateral_right_n.push(st.railpad_lateral_right_n);
        }
        if topics.window.is_some() {
            msg.id.push(st.id);
        }
    }
    let written = recorder.write(&topics.sleepers, t_ns, &msg);
    topics.sleeper_msg = msg;
    written?;
    // A listed sleeper outside a travelling window is not a DOF then:
    // its topic has messages while it is in the window.
    for (i, topic) in &topics.sleeper {
        if let Some(k) = i.checked_sub(first).filter(|&k| k < n) {
            recorder.write(topic, t_ns, &state(k))?;
        }
    }
    let mut rails = std::mem::take(&mut topics.rail_msg);
    let RailArray {
        timestamp,
        s_m,
        left_z_m,
        left_pitch_rad,
        right_z_m,
        right_pitch_rad,
        left_y_m,
        right_y_m,
        left_roll_rad,
        right_roll_rad,
    } = &mut rails;
    *timestamp = ts;
    let states = &topics.states;
    let fill = |v: &mut Vec<f64>, pick: &dyn Fn(&SleeperSample) -> f64| {
        v.clear();
        v.extend(states.iter().map(pick));
    };
    s_m.clear();
    s_m.extend(topics.sampled().iter().map(|sl| sl.s_m));
    fill(left_z_m, &|st| st.rail_z_m[0]);
    fill(left_pitch_rad, &|st| st.rail_pitch_rad[0]);
    fill(right_z_m, &|st| st.rail_z_m[1]);
    fill(right_pitch_rad, &|st| st.rail_pitch_rad[1]);
    left_y_m.clear();
    right_y_m.clear();
    left_roll_rad.clear();
    right_roll_rad.clear();
    if lateral {
        fill(left_y_m, &|st| st.rail_y_m[0]);
        fill(right_y_m, &|st| st.rail_y_m[1]);
        fill(left_roll_rad, &|st| st.rail_roll_rad[0]);
        fill(right_roll_rad, &|st| st.rail_roll_rad[1]);
    }
    let written = recorder.write(&topics.rails, t_ns, &rails);
    topics.rail_msg = rails;
    written
}

/// Empties every array of `msg` (keeping their allocations) and its
/// timestamp. The pattern names every field, so that a field added to the
/// schema cannot be left holding the previous sample's values.
fn clear_sleeper_array(msg: &mut SleeperArray) {
    let SleeperArray {
        timestamp,
        railpad_left_n,
        railpad_right_n,
        ballast_left_n,
        ballast_middle_n,
        ballast_right_n,
        z_m,
        vz_m_s,
        az_m_s2,
        roll_rad,
        y_m,
        railpad_lateral_left_n,
        railpad_lateral_right_n,
        id,
    } = msg;
    *timestamp = None;
    for v in [
        railpad_left_n,
        railpad_right_n,
        ballast_left_n,
        ballast_middle_n,
        ballast_right_n,
        z_m,
        vz_m_s,
        az_m_s2,
        roll_rad,
        y_m,
        railpad_lateral_left_n,
        railpad_lateral_right_n,
    ] {
        v.clear();
    }
    id.clear();
}

/// `/track/layout`: every sleeper and the beam sections (runs of elements of
/// equal vertical bending stiffness).
fn layout_message(layout: &SleeperLayout, ts: Option<prost_types::Timestamp>) -> TrackLayout {
    let sleepers = layout
        .sleepers
        .iter()
        .enumerate()
        .map(|(i, sl)| Sleeper {
            id: i as u32 + 1,
            s_m: sl.s_m,
            turnout_number: sl.turnout_number,
            panel: sl.panel.clone(),
            mass_kg: sl.mass_kg,
            length_m: sl.length_m,
            rail_seat_left_y_m: sl.rail_seat_y_m[0],
            rail_seat_right_y_m: sl.rail_seat_y_m[1],
            void_m: sl.support.void_m,
            ballast_stiffness_factor: unless_one(sl.support.ballast_stiffness_factor),
            ballast_damping_factor: unless_one(sl.support.ballast_damping_factor),
            railpad_left_stiffness_factor: unless_one(sl.support.railpad_stiffness_factor[0]),
            railpad_right_stiffness_factor: unless_one(sl.support.railpad_stiffness_factor[1]),
            railpad_left_damping_factor: unless_one(sl.support.railpad_damping_factor[0]),
            railpad_right_damping_factor: unless_one(sl.support.railpad_damping_factor[1]),
            ballast_knee_deflection_m: sl.ballast_bilinear.map(|b| b.knee_deflection_m),
            ballast_stiffness_factor_beyond_knee: sl
                .ballast_bilinear
                .map(|b| b.stiffness_factor_beyond),
        })
        .collect();
    let sections = layout
        .sections
        .iter()
        .map(|sec| BeamSection {
            first_element: sec.first_element,
            last_element: sec.last_element,
            s_start_m: sec.s_start_m,
            s_end_m: sec.s_end_m,
            bending_stiffness_left_n_m2: sec.bending_stiffness_n_m2[0],
            bending_stiffness_right_n_m2: sec.bending_stiffness_n_m2[1],
        })
        .collect();
    TrackLayout {
        timestamp: ts,
        sleepers,
        sections,
    }
}

/// A support factor as recorded: absent where it is 1 (the nominal support,
/// so that a track without changes records as before).
fn unless_one(factor: f64) -> Option<f64> {
    (factor != 1.0).then_some(factor)
}

/// The recording's name of a rail piece.
fn rail_piece(kind: RailPieceKind) -> RailPiece {
    match kind {
        RailPieceKind::Plain => RailPiece::Plain,
        RailPieceKind::Stock => RailPiece::Stock,
        RailPieceKind::Switch => RailPiece::Switch,
        RailPieceKind::Wing => RailPiece::Wing,
        RailPieceKind::Nose => RailPiece::Nose,
    }
}

/// The message of one wheel: totals and each contact point.
/// A wheel's `/contact/...` message of a sample, written over `msg` (its
/// points' vector kept, so that no sample allocates one).
fn fill_contact_message(
    msg: &mut WheelRailContact,
    w: &WheelForces,
    s_m: f64,
    ts: Option<prost_types::Timestamp>,
) {
    let q = w.vertical_force_n();
    let y = w.lateral_force_n();
    let mut points = std::mem::take(&mut msg.points);
    points.clear();
    points.extend(w.points[..w.count].iter().map(|p| ContactPoint {
        rail_piece: rail_piece(p.rail_piece_kind) as i32,
        normal_force_n: p.normal_force_n,
        longitudinal_creep_force_n: p.longitudinal_creep_force_n,
        lateral_creep_force_n: p.lateral_creep_force_n,
        spin_moment_n_m: p.spin_moment_nm,
        longitudinal_creepage: p.creepage_longitudinal,
        lateral_creepage: p.creepage_lateral,
        spin_creepage_1_per_m: p.creepage_spin_1_per_m,
        contact_angle_rad: p.contact_angle_rad,
        rolling_radius_m: p.rolling_radius_m,
        wheel_contact_y_m: p.wheel_y_m,
        rail_contact_y_m: p.rail_y_m,
        ellipse_a_m: p.semi_axis_a_m,
        ellipse_b_m: p.semi_axis_b_m,
        max_pressure_pa: p.max_pressure_pa,
        penetration_m: p.penetration_m,
        frictional_power_w: p.frictional_power_w,
        wear_number_n: wear_number(p),
        rcf_damage_index: crate::contact::damage::burstow_rcf_damage(wear_number(p)),
    }));
    *msg = WheelRailContact {
        timestamp: ts,
        s_m,
        vertical_force_n: q,
        lateral_force_n: y,
        longitudinal_force_n: w.on_rail_n[0],
        y_over_q: if q > 0.0 { y / q } else { 0.0 },
        rail_vertical_irregularity_m: w.rail_irregularity_m[0],
        rail_lateral_irregularity_m: w.rail_irregularity_m[1],
        points,
    };
}

/// A point's wear number Tγ [N].
fn wear_number(p: &crate::contact::wheel_rail::PointResult) -> f64 {
    crate::contact::damage::wear_number_n(
        p.longitudinal_creep_force_n,
        p.lateral_creep_force_n,
        p.creepage_longitudinal,
        p.creepage_lateral,
    )
}

impl<W: Write + Seek> Observer for RunRecorder<'_, W> {
    fn sample(&mut self, sample: &Sample<'_>) -> Result<(), String> {
        self.write_all(sample).map_err(|e| with_causes(&e))
    }
}

/// An error and its chain of causes on one line (the operating system's
/// reason for a failed write, such as a full disk, sits at the end).
fn with_causes(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        let part = c.to_string();
        if !text.contains(&part) {
            text.push_str(": ");
            text.push_str(&part);
        }
        cause = c.source();
    }
    text
}
