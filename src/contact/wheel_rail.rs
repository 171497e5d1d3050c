//! Wheel–rail forces of one wheel: contact points from the geometry table,
//! normal forces from Hertz (or the paper's linear spring), creep forces from
//! FASTSIM, summed into the forces on the wheelset and on the rail.
//!
//! # Kinematics (track frame: x forward, y left, z up)
//!
//! A wheelset at lateral `y`, vertical `z`, roll `φ`, yaw `ψ` (relative to the
//! track frame that moves at speed `v` and yaws at `v κ`), spinning at
//! `v / r0 + β̇`. At a contact point at lateral position `y_c` (track frame),
//! `y_rel = y_c − y` from the wheelset centre, with rolling radius `r_c`, the
//! wheel's material velocity relative to the rail's is
//!
//! ```text
//! v_x = v (1 − κ y_c) − ψ̇ y_rel − (v / r0 + β̇) r_c
//! v_y = ẏ + φ̇ r_c − v ψ − ẏ_rail + ψ̇ x_rel
//! v_z = ż + φ̇ y_rel − ż_rail − (v / r0 + β̇) x_c
//! ```
//!
//! where `x_c` is the point's lead on the yawed wheel's contact locus and
//! `x_rel = x_c − y_rel sin ψ` its position along the track from the centre
//! ([`crate::contact::yaw`]; the yaw also brings a flange closer to its
//! rail by the locus's gap change).
//!
//! and the wheel's angular velocity `ω = (φ̇, v / r0 + β̇, ψ̇ + v κ)`. With the
//! contact normal into the wheel `n = (0, −s sin δ, cos δ)` (`s` = +1 left,
//! −1 right; δ positive leaning to the track centre) and the in-plane lateral
//! direction `t = (0, cos δ, s sin δ)`, the creepages in Kalker's convention
//! (slip of the wheel relative to the rail over the rolling speed) are
//! `ξ = v_x / v`, `η = (v · t) / v`, `φ = (ω · n) / v`. FASTSIM returns the
//! forces on the wheel along `x` and `t` and the spin moment about `n`.
//!
//! # Along the track
//!
//! The rails under a wheel are those of the cross section at the wheel's
//! position `s` ([`RailsAlongTrack`]): on plain track one section, whose
//! table gives seeds (the points of the four nodes around the pose) from
//! which the minima of the gap are found on the profiles; in a turnout the surface blended between the two
//! stations around `s` (see [`crate::contact::along_track`]), whose gap
//! minima are found from both stations' table points on the profiles
//! themselves. The Hertz solutions are cached per wheel for the station or
//! station pair in use, so plain track costs what it did before.

use crate::contact::along_track::{
    Blend, BlendedHead, BlendedPoint, HeadSamples, RailsAlongTrack, SeedDescent, StationContact,
    BETWEEN_SAMPLES, MAX_BLENDED_POINTS,
};
use crate::contact::fastsim::Creepages;
use crate::contact::fastsim_table::FastsimTable;
use crate::contact::geometry::{
    gap_ridge_sampled, sample_place, ContactGeometry, ContactPoint, LastMinima, RailDisplacement,
    RailPieceKind, RolledPose, Side, WheelsetPose, MAX_POINTS, SEED_CAPACITY,
};
use crate::contact::hertz::{CombinedMaterial, HertzGeometry, NormalModel};
use crate::contact::tangential::{creep_forces_of_patch, TangentialModel};
use crate::contact::yaw::{yaw_locus, YawLocus};
use nalgebra::Vector3;

/// The wheel–rail contact model of a simulation.
#[derive(Debug, Clone)]
pub struct WheelRailModel {
    /// The rail cross sections along the track, each with its contact table
    /// (its nodes' points seed the search) and its profiles (the contact
    /// points are the minima of the gap on them at the actual pose, so that
    /// they stay continuous when the table's set of local minima changes
    /// between grid nodes).
    pub rails: RailsAlongTrack,
    /// Elastic constants of wheel and rail.
    pub material: CombinedMaterial,
    /// Normal contact model.
    pub normal: NormalModel,
    /// Tangential contact model (friction, FASTSIM grid).
    pub tangential: TangentialModel,
    /// Points farther than this from the smallest gap are not in contact [m].
    pub gap_threshold_m: f64,
    /// Nominal rolling radius [m].
    pub nominal_radius_m: f64,
}

/// Motion of a wheelset relative to the track frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelsetMotion {
    /// Lateral displacement [m].
    pub y_m: f64,
    /// Vertical displacement [m].
    pub z_m: f64,
    /// Roll [rad].
    pub roll_rad: f64,
    /// Yaw relative to the track [rad].
    pub yaw_rad: f64,
    /// Lateral velocity [m/s].
    pub vy_m_s: f64,
    /// Vertical velocity [m/s].
    pub vz_m_s: f64,
    /// Roll rate [rad/s].
    pub roll_rate_rad_s: f64,
    /// Yaw rate relative to the track [rad/s].
    pub yaw_rate_rad_s: f64,
    /// Spin perturbation rate `β̇` [rad/s].
    pub spin_rate_rad_s: f64,
}

impl RailMotion {
    /// The rail head as the wheel meets it on irregular track: shifted by
    /// the irregularity `offsets` of rail `rail` (0 left, 1 right) at the
    /// wheel, which also moves under a wheel running at `speed_m_s` at the
    /// rate `v dr/ds`. Returns the shift `[vertical, lateral]` [m].
    pub fn shift_by(
        &mut self,
        offsets: &crate::contact::rail_offsets::RailOffsets,
        rail: usize,
        speed_m_s: f64,
    ) -> [f64; 2] {
        self.z_m += offsets.vertical_m[rail];
        self.y_m += offsets.lateral_m[rail];
        self.vz_m_s += speed_m_s * offsets.vertical_slope[rail];
        self.vy_m_s += speed_m_s * offsets.lateral_slope[rail];
        [offsets.vertical_m[rail], offsets.lateral_m[rail]]
    }
}

/// Motion of the rail under a wheel: of the top of its head on its
/// centreline (nominally [`RAIL_HEAD_CENTRE_Y_M`] from the track's
/// centreline), and the head's roll.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RailMotion {
    /// Lateral displacement [m].
    pub y_m: f64,
    /// Vertical displacement [m].
    pub z_m: f64,
    /// Lateral velocity [m/s].
    pub vy_m_s: f64,
    /// Vertical velocity [m/s].
    pub vz_m_s: f64,
    /// Roll of the rail about x (right-hand: positive tips the head to −y)
    /// [rad].
    pub roll_rad: f64,
    /// Its rate [rad/s].
    pub roll_rate_rad_s: f64,
}

impl RailMotion {
    /// Its displacement, as the contact geometry takes it.
    pub fn displacement(&self) -> RailDisplacement {
        RailDisplacement {
            lateral_m: self.y_m,
            vertical_m: self.z_m,
        }
    }
}

/// Lateral distance of a rail head's centreline from the track's
/// centreline [m]: half the 1435 mm gauge plus half 60E1's 72 mm head
/// (EN 13674-1). The rail's roll turns the head about this line's top
/// (for the contact geometry) and the rail's moment is taken about it.
pub const RAIL_HEAD_CENTRE_Y_M: f64 = 0.7175 + 0.036;

/// The Hertz solutions of one wheel's contact points from the last step,
/// by rail cross section and point slot: the ellipse is re-solved only when
/// the curvatures change, and then from the previous solution.
#[derive(Debug, Clone, Copy, Default)]
pub struct HertzCache {
    banks: [HertzBank; 2],
}

/// What one run's contact evaluations keep from step to step: every wheel's
/// Hertz solutions and, on plain track, the contact minima its last search
/// ended at; when FASTSIM is tabulated, the run's table. Both track models
/// own one.
#[derive(Debug, Clone)]
pub struct ContactMemory {
    hertz: Vec<[HertzCache; 2]>,
    creep_table: Option<FastsimTable>,
}

impl ContactMemory {
    /// Empty memory for runs of `model` with `wheelsets` wheelsets.
    pub fn new(model: &WheelRailModel, wheelsets: usize) -> Self {
        Self {
            hertz: vec![Default::default(); wheelsets],
            creep_table: model.tangential.new_table(),
        }
    }
}

/// The Hertz solutions of one cross section's points.
#[derive(Debug, Clone, Copy, Default)]
struct HertzBank {
    /// The distinct cross section the slots are of.
    section: Option<usize>,
    slots: [Option<(f64, f64, HertzGeometry)>; MAX_FORCE_POINTS],
    /// On plain track, the minima the wheel's last search on the section
    /// ended at, the starts of its next.
    last_minima: LastMinima,
}

impl HertzCache {
    /// The bank of cross section `section`, taking over the one not used by
    /// `other` (the other section of the same evaluation) if it has none.
    fn bank(&mut self, section: usize, other: Option<usize>) -> &mut HertzBank {
        let k = if self.banks[0].section == Some(section) {
            0
        } else if self.banks[1].section == Some(section) {
            1
        } else {
            let k = if other.is_some() && self.banks[0].section == other {
                1
            } else {
                0
            };
            self.banks[k] = HertzBank {
                section: Some(section),
                ..HertzBank::default()
            };
            k
        };
        &mut self.banks[k]
    }
}

impl HertzBank {
    fn get(
        &mut self,
        slot: usize,
        a: f64,
        b: f64,
        modulus: f64,
    ) -> Result<HertzGeometry, ContactError> {
        let entry = &mut self.slots[slot];
        match entry {
            Some((ca, cb, g)) if *ca == a && *cb == b => Ok(*g),
            Some((ca, cb, g)) => {
                g.update(a, b, modulus)
                    .map_err(|e| ContactError::Hertz(e.to_string()))?;
                (*ca, *cb) = (a, b);
                Ok(*g)
            }
            None => {
                let g = HertzGeometry::new(a, b, modulus)
                    .map_err(|e| ContactError::Hertz(e.to_string()))?;
                *entry = Some((a, b, g));
                Ok(g)
            }
        }
    }
}

/// A candidate contact point of one wheel.
#[derive(Debug, Clone, Copy, Default)]
struct Candidate {
    /// Its gap at the pose on the profiles [m].
    gap: f64,
    /// The point (its geometry interpolated for a point found at both
    /// stations of a blend).
    point: ContactPoint,
    /// The rail piece it lies on.
    kind: RailPieceKind,
    /// Its piece at the first and the second station of a blend.
    pieces: [Option<usize>; 2],
    /// The share of its force (1; kept for the recording's
    /// `section_weight`).
    weight: f64,
    /// On a turnout, the fitted gap's slope sampled between it and the
    /// next point on its head ([`BlendedPoint::samples`]).
    samples: Option<HeadSamples>,
}

/// Intervals of the fitted gap's slope sampled between two candidates when
/// finding the saddle between them ([`region_ridge`]): those of the
/// turnout's search for the minima between two points, whose samples it
/// takes ([`HeadSamples`]).
const REGION_SAMPLES: usize = BETWEEN_SAMPLES;

/// The saddle of the gap over the head `pieces` (blended with weight `w`
/// between the stations of `geometries`) between the wheel positions `u_a`
/// and `u_b` of two candidates on it: on a turnout (`fitted`), whose
/// points are the minima of the fitted shapes' gap
/// ([`crate::contact::geometry::fitted_gap_minimum`]), that gap's
/// ([`gap_ridge`] of [`BlendedHead::gap_derivatives`]); on plain track the
/// highest of `REGION_SAMPLES − 1` samples of the interpolant's gap between
/// them (as before; its points, `ContactGeometry::contacts_from_seeds`,
/// are left as they were). `+∞` where the head is not there. `samples`:
/// the fitted gap's slope already sampled from `u_a` (the turnout's search
/// between two points, [`HeadSamples`]), taken when they end at `u_b` (the
/// same places, so the same values).
#[allow(clippy::too_many_arguments)]
fn region_ridge(
    geometries: [&ContactGeometry; 2],
    side: Side,
    relative: &RolledPose,
    pieces: [Option<usize>; 2],
    w: f64,
    u_a: f64,
    u_b: f64,
    fitted: bool,
    samples: Option<HeadSamples>,
) -> f64 {
    let Some(head) = BlendedHead::new(geometries, side, relative, pieces, w) else {
        return f64::INFINITY;
    };
    if fitted {
        let slopes = match samples.filter(|s| s.to_m.to_bits() == u_b.to_bits()) {
            // A sample was off the head: `gap_ridge`'s `+∞`.
            Some(HeadSamples { slopes: None, .. }) => return f64::INFINITY,
            Some(HeadSamples {
                slopes: Some(s), ..
            }) => Some(s),
            None => None,
        };
        return gap_ridge_sampled(
            |u| head.gap_derivatives(u),
            u_a,
            u_b,
            REGION_SAMPLES,
            slopes.as_ref().map(|s| &s[..]),
        );
    }
    (1..REGION_SAMPLES).fold(f64::NEG_INFINITY, |m, k| {
        let u = sample_place(u_a, u_b, k, REGION_SAMPLES);
        m.max(head.gap_m(u).unwrap_or(f64::INFINITY))
    })
}

/// One contact point's result, for recording.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PointResult {
    /// Rail piece index in the rail side of its cross section.
    pub rail_piece: usize,
    /// What that rail piece is.
    pub rail_piece_kind: RailPieceKind,
    /// Weight of the point's force: 1 (between two cross sections a point
    /// lies on their blended surface and carries its whole force).
    pub section_weight: f64,
    /// Normal force [N].
    pub normal_force_n: f64,
    /// Longitudinal creep force on the rail [N].
    pub longitudinal_creep_force_n: f64,
    /// Lateral (in-plane) creep force on the rail [N].
    pub lateral_creep_force_n: f64,
    /// Spin moment on the rail [N m].
    pub spin_moment_nm: f64,
    /// Longitudinal creepage.
    pub creepage_longitudinal: f64,
    /// Lateral creepage.
    pub creepage_lateral: f64,
    /// Spin creepage [1/m].
    pub creepage_spin_1_per_m: f64,
    /// Contact angle [rad].
    pub contact_angle_rad: f64,
    /// Rolling radius [m].
    pub rolling_radius_m: f64,
    /// Lateral position on the wheel profile [m].
    pub wheel_y_m: f64,
    /// Lateral position on the rail profile [m].
    pub rail_y_m: f64,
    /// Semi-axis along the rolling direction [m].
    pub semi_axis_a_m: f64,
    /// Semi-axis across [m].
    pub semi_axis_b_m: f64,
    /// Maximum pressure [Pa].
    pub max_pressure_pa: f64,
    /// Normal penetration [m].
    pub penetration_m: f64,
    /// Frictional power [W].
    pub frictional_power_w: f64,
    /// Lateral position of the point from the wheelset centre, track frame
    /// [m] (the lever of the wheelset's roll).
    pub lateral_arm_m: f64,
    /// Kalker's linear lateral creep damping `G a b C22 / v` [N s/m]: an
    /// upper bound of the slope of the lateral creep force over the
    /// lateral slip velocity (FASTSIM saturates below it).
    pub lateral_creep_damping_n_s_per_m: f64,
    /// Kalker's linear longitudinal creep damping `G a b C11 / v` [N s/m],
    /// likewise an upper bound of FASTSIM's slope.
    pub longitudinal_creep_damping_n_s_per_m: f64,
}

/// Most contact points in one wheel's forces: two cross sections' worth.
pub const MAX_FORCE_POINTS: usize = 2 * MAX_POINTS;

/// The forces of one wheel. Its value is the points up to `count`; those
/// after (left from an earlier evaluation by [`WheelForces::clear`]) are
/// not part of it, and equality ignores them.
#[derive(Debug, Clone, Copy, Default)]
pub struct WheelForces {
    /// Force on the wheelset `[Fx, Fy, Fz]` and moment about its centre
    /// `[Mx, My, Mz]`, track frame [N, N m].
    pub on_wheelset: [f64; 6],
    /// Force of the wheel on the rail `[Fx, Fy, Fz]` [N] (docs/model.md, frames: `Y` is
    /// `[1]`, and `Q = −[2]` presses the rail down).
    pub on_rail_n: [f64; 3],
    /// Points in contact.
    pub count: usize,
    /// Their results (of both cross sections between two stations).
    pub points: [PointResult; MAX_FORCE_POINTS],
    /// The wheelset left the lateral range of the contact table.
    pub out_of_table: bool,
    /// Moment of the wheel's forces on the rail about the x axis through
    /// the top of the rail head's centreline (the point [`RailMotion`]
    /// describes), right-hand [N m]: the lateral force times the contact's
    /// depth below the top, the vertical force times its offset from the
    /// centreline. The track's rail roll takes it.
    pub on_rail_moment_n_m: f64,
    /// The rail head's geometry irregularity under the wheel, `[vertical
    /// (up), lateral (to +y)]` [m], zero on ideal track (set by the track
    /// model, which shifted the rail by it).
    pub rail_irregularity_m: [f64; 2],
}

impl PartialEq for WheelForces {
    fn eq(&self, other: &Self) -> bool {
        self.on_wheelset == other.on_wheelset
            && self.on_rail_n == other.on_rail_n
            && self.count == other.count
            && self.points[..self.count] == other.points[..other.count]
            && self.out_of_table == other.out_of_table
            && self.on_rail_moment_n_m == other.on_rail_moment_n_m
            && self.rail_irregularity_m == other.rail_irregularity_m
    }
}

impl WheelForces {
    /// Empties the record for a new evaluation: every field as
    /// [`WheelForces::default`] but `out_of_table`, the points after
    /// `count` (now 0) left as they are: rewriting the whole record, its
    /// 1.7 kB of points included, was a copy for every evaluation of every
    /// wheel.
    pub(crate) fn clear(&mut self, out_of_table: bool) {
        // Every field by name: a new field is a compile error here until it
        // is cleared too.
        let Self {
            on_wheelset,
            on_rail_n,
            count,
            points: _,
            out_of_table: out,
            on_rail_moment_n_m,
            rail_irregularity_m,
        } = self;
        *on_wheelset = [0.0; 6];
        *on_rail_n = [0.0; 3];
        *count = 0;
        *out = out_of_table;
        *on_rail_moment_n_m = 0.0;
        *rail_irregularity_m = [0.0; 2];
    }

    /// Vertical force `Q` pressing the rail down [N].
    pub fn vertical_force_n(&self) -> f64 {
        -self.on_rail_n[2]
    }

    /// Lateral force `Y` on the rail towards +y [N].
    pub fn lateral_force_n(&self) -> f64 {
        self.on_rail_n[1]
    }
}

/// Why a contact could not be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContactError {
    /// The curvatures at a contact point are outside Hertz's assumptions.
    #[error("Hertz contact impossible at this point: {0}")]
    Hertz(String),
    /// Kalker's coefficients could not be evaluated.
    #[error("creep coefficients: {0}")]
    Kalker(String),
}

/// The vertical gap [m] of the main point of `station`'s contact table for
/// the wheel on `side` at `pose` over a rail displaced by `rail_d` (`None`
/// where the table has no point): the static solve's starting points.
fn table_gap_m(
    station: &StationContact,
    side: Side,
    pose: &WheelsetPose,
    rail_d: &RailDisplacement,
) -> Option<f64> {
    station
        .table
        .lookup(side, pose, rail_d, 0.0)
        .main()
        .map(|p| p.vertical_gap_m)
}

impl WheelRailModel {
    /// The larger of the two wheels' smallest vertical gaps of a centred
    /// wheelset on undisplaced rails at the first cross section: how far a
    /// wheelset must be lowered from its nominal height to touch both rails.
    pub fn nominal_gap_m(&self) -> f64 {
        let station = self.rails.station(0);
        [Side::Left, Side::Right]
            .map(|side| {
                table_gap_m(
                    station,
                    side,
                    &WheelsetPose::default(),
                    &RailDisplacement::default(),
                )
                .unwrap_or(0.0)
            })
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The rail's roll φ about its head's top as the geometry takes it: the
    /// wheelset (its pose returned) rolled by −φ about that point over an
    /// unrolled rail, whose centre (the rail returned) moves laterally by
    /// r0 φ and vertically by y_head φ.
    fn geometric_frame(
        &self,
        side: Side,
        motion: &WheelsetMotion,
        rail: &RailMotion,
    ) -> (RailMotion, WheelsetPose) {
        let phi = rail.roll_rad;
        let geometric = RailMotion {
            y_m: rail.y_m - self.nominal_radius_m * phi,
            z_m: rail.z_m - side.sign() * RAIL_HEAD_CENTRE_Y_M * phi,
            ..*rail
        };
        let pose = WheelsetPose {
            lateral_m: motion.y_m,
            vertical_m: motion.z_m,
            roll_rad: motion.roll_rad - phi,
        };
        (geometric, pose)
    }

    /// The smallest vertical gap [m] (negative: an approach) of the wheel on
    /// `side` of a wheelset in `motion` over a rail in `rail` at `s_m`: the
    /// main point of the contact table of each station in use there, blended
    /// linearly between two stations, with the rail's roll as
    /// [`Self::wheel_forces`] takes it. An estimate for a static solve's
    /// starting point (the table's interpolated point, not the forces'
    /// search on the profiles); `None` where a table has no point.
    pub fn vertical_gap_estimate_m(
        &self,
        side: Side,
        s_m: f64,
        motion: &WheelsetMotion,
        rail: &RailMotion,
    ) -> Option<f64> {
        let (geometric, pose) = self.geometric_frame(side, motion, rail);
        let rail_d = geometric.displacement();
        let gap = |k: usize| table_gap_m(self.rails.contact(k), side, &pose, &rail_d);
        match self.rails.at(s_m) {
            Blend::One(k) => gap(k),
            Blend::Two(a, b, w) => Some((1.0 - w) * gap(a)? + w * gap(b)?),
        }
    }

    /// [`Self::wheel_forces`] of wheelset `wheelset` (0-based) with a run's
    /// memory, written into `out` (the time loop's record of the wheel,
    /// without the copies of a returned record of some 2 kB); on an error
    /// `out` holds what was evaluated so far.
    #[allow(clippy::too_many_arguments)]
    pub fn wheel_forces_in_run_into(
        &self,
        memory: &mut ContactMemory,
        wheelset: usize,
        side: Side,
        s_m: f64,
        motion: &WheelsetMotion,
        rail: &RailMotion,
        speed_m_s: f64,
        curvature_1_per_m: f64,
        out: &mut WheelForces,
    ) -> Result<(), ContactError> {
        self.wheel_forces_into(
            side,
            s_m,
            motion,
            rail,
            speed_m_s,
            curvature_1_per_m,
            &mut memory.hertz[wheelset][side as usize],
            memory.creep_table.as_mut(),
            out,
        )
    }

    /// Forces of the wheel on `side` of a wheelset at `s_m` along the track
    /// in `motion` over a rail in `rail`, at speed `speed_m_s` on track of
    /// curvature `curvature_1_per_m`. Between two rail cross sections their
    /// contact points interpolated linearly in `s` (module docs).
    #[allow(clippy::too_many_arguments)]
    pub fn wheel_forces(
        &self,
        side: Side,
        s_m: f64,
        motion: &WheelsetMotion,
        rail: &RailMotion,
        speed_m_s: f64,
        curvature_1_per_m: f64,
        cache: &mut HertzCache,
        table: Option<&mut FastsimTable>,
    ) -> Result<WheelForces, ContactError> {
        let mut out = WheelForces::default();
        self.wheel_forces_into(
            side,
            s_m,
            motion,
            rail,
            speed_m_s,
            curvature_1_per_m,
            cache,
            table,
            &mut out,
        )?;
        Ok(out)
    }

    /// [`Self::wheel_forces`] written into `out`; on an error `out` holds
    /// what was evaluated so far.
    #[allow(clippy::too_many_arguments)]
    pub fn wheel_forces_into(
        &self,
        side: Side,
        s_m: f64,
        motion: &WheelsetMotion,
        rail: &RailMotion,
        speed_m_s: f64,
        curvature_1_per_m: f64,
        cache: &mut HertzCache,
        table: Option<&mut FastsimTable>,
        out: &mut WheelForces,
    ) -> Result<(), ContactError> {
        let phi = rail.roll_rad;
        let (geometric, pose) = self.geometric_frame(side, motion, rail);
        let rail = &geometric;
        let rail_d = rail.displacement();
        let relative = WheelsetPose {
            lateral_m: motion.y_m - rail.y_m,
            vertical_m: motion.z_m - rail.z_m,
            roll_rad: motion.roll_rad - phi,
        };
        let mut cands = [Candidate::default(); MAX_FORCE_POINTS];
        if self.rails.station_count() == 1 {
            // Plain track: the table's points (on its fine default grid).
            let section = self.rails.contact(0);
            let bank = cache.bank(0, None);
            let (n, out_of_table) = self.station_candidates(
                section,
                0,
                side,
                &pose,
                &rail_d,
                &relative,
                &mut bank.last_minima,
                &mut cands,
            );
            return self.candidate_forces(
                &mut cands[..n],
                [section, section],
                0.0,
                out_of_table,
                side,
                motion,
                rail,
                speed_m_s,
                curvature_1_per_m,
                bank,
                table,
                out,
            );
        }
        // Along a turnout's cross sections: the minima of the gap over the
        // (blended) surface, found from the tables' points of the stations
        // in use (see `RailsAlongTrack::blend_points`), at a station too, so
        // that the forces are continuous through it.
        let (a, b, w) = match self.rails.at(s_m) {
            Blend::One(k) => (k, k, 0.0),
            Blend::Two(a, b, w) => (a, b, w),
        };
        let (sa, sb) = (self.rails.contact(a), self.rails.contact(b));
        // Seeds from all four nodes of each table cell, not the nearest
        // node's points (`ContactTable::lookup`): a second lobe of the
        // nearly conformal tread that one node of the cell has and the
        // nearest lacks would vanish where the nearest node changes, half-way
        // through the cell, with its share of the load (an isolated spike of
        // 72 -> 105 kN on the irregular turnout's approach, where the rail's
        // soft roll swings the relative roll through the roll cells' middle).
        let mut seeds_a = [ContactPoint::default(); SEED_CAPACITY];
        let mut seeds_b = [ContactPoint::default(); SEED_CAPACITY];
        let (na, out_a) = sa.table.seeds(side, &pose, &rail_d, &mut seeds_a);
        let (nb, out_b) = if b != a {
            sb.table.seeds(side, &pose, &rail_d, &mut seeds_b)
        } else {
            (0, false)
        };
        let mut blended = [BlendedPoint::default(); MAX_BLENDED_POINTS];
        let n = self.rails.blend_points(
            a,
            b,
            w,
            side,
            &relative,
            rail.y_m,
            [&seeds_a[..na], &seeds_b[..nb]],
            &mut blended,
            SeedDescent::SkipKnownBasins,
        );
        for (c, q) in cands.iter_mut().zip(&blended[..n]) {
            *c = Candidate {
                gap: q.gap_m,
                point: q.point,
                kind: q.kind,
                pieces: q.pieces,
                weight: 1.0,
                samples: q.samples,
            };
        }
        // A bank per station and per pair, apart from either station's own.
        let key = if a == b {
            a
        } else {
            usize::MAX - (a * (self.rails.distinct_count() + 1) + b)
        };
        self.candidate_forces(
            &mut cands[..n],
            [sa, sb],
            w,
            out_a || out_b,
            side,
            motion,
            rail,
            speed_m_s,
            curvature_1_per_m,
            cache.bank(key, None),
            table,
            out,
        )
    }

    /// The candidate points of one station at the pose: the minima of the
    /// gap on the profiles themselves, found from the points of the four
    /// table nodes around the pose ([`crate::contact::geometry::ContactTable::seeds`],
    /// [`crate::contact::geometry::ContactGeometry::contacts_from_seeds`]), so that they are
    /// continuous through the table's cells; `slot` 0 or 1 says which of a
    /// blend's two stations it is. Returns the count and whether the pose
    /// left the table. `last`: the minima of this wheel's previous search
    /// on the section, the starts of this one's.
    #[allow(clippy::too_many_arguments)]
    fn station_candidates(
        &self,
        section: &StationContact,
        slot: usize,
        side: Side,
        pose: &WheelsetPose,
        rail_d: &RailDisplacement,
        relative: &WheelsetPose,
        last: &mut LastMinima,
        out: &mut [Candidate],
    ) -> (usize, bool) {
        let mut seeds = [ContactPoint::default(); SEED_CAPACITY];
        let (n_seeds, out_of_table) = section.table.seeds(side, pose, rail_d, &mut seeds);
        let contacts = section.geometry.contacts_from_seeds(
            side,
            relative,
            &seeds[..n_seeds],
            self.gap_threshold_m,
            last,
        );
        let mut count = 0;
        for p in contacts.points() {
            let mut pieces = [None, None];
            pieces[slot] = Some(p.rail_piece);
            out[count] = Candidate {
                gap: p.vertical_gap_m,
                point: ContactPoint {
                    track_y_m: p.track_y_m + rail_d.lateral_m,
                    ..*p
                },
                kind: section
                    .geometry
                    .rail_side(side)
                    .pieces
                    .get(p.rail_piece)
                    .map_or(RailPieceKind::Plain, |piece| piece.kind),
                pieces,
                weight: 1.0,
                samples: None,
            };
            count += 1;
        }
        (count, out_of_table)
    }

    /// The forces of the candidate points (sorted by wheel position) of one
    /// station (`sections` twice, `w` 0) or of a blend of two (`sections[1]`
    /// with weight `w`): a point's gap over its head, blended between the
    /// two stations ([`crate::contact::along_track::BlendedHead`]); its
    /// force scaled by its weight.
    #[allow(clippy::too_many_arguments)]
    fn candidate_forces(
        &self,
        candidates: &mut [Candidate],
        sections: [&StationContact; 2],
        w: f64,
        out_of_table: bool,
        side: Side,
        motion: &WheelsetMotion,
        rail: &RailMotion,
        speed_m_s: f64,
        curvature_1_per_m: f64,
        cache: &mut HertzBank,
        mut table: Option<&mut FastsimTable>,
        out: &mut WheelForces,
    ) -> Result<(), ContactError> {
        let s = side.sign();
        let loci = yaw_loci(s, candidates, motion);
        out.clear(out_of_table);
        let v = speed_m_s;
        let omega_y = v / self.nominal_radius_m + motion.spin_rate_rad_s;
        let kinematics = WheelKinematics {
            sign: s,
            motion,
            rail,
            speed_m_s: v,
            curvature_1_per_m,
            nominal_radius_m: self.nominal_radius_m,
            omega: [
                motion.roll_rate_rad_s,
                omega_y,
                motion.yaw_rate_rad_s + v * curvature_1_per_m,
            ],
        };
        let relative = RolledPose::of(&WheelsetPose {
            lateral_m: motion.y_m - rail.y_m,
            vertical_m: motion.z_m - rail.z_m,
            roll_rad: motion.roll_rad - rail.roll_rad,
        });
        let geometries = [&sections[0].geometry, &sections[1].geometry];
        let fitted = self.rails.station_count() > 1;
        let ridge_at = |c: &Candidate, u_a: f64, u_b: f64| -> f64 {
            region_ridge(
                geometries, side, &relative, c.pieces, w, u_a, u_b, fitted, c.samples,
            )
        };
        if self.normal == NormalModel::KikPiotrowski {
            self.region_forces(
                candidates,
                &loci,
                geometries,
                side,
                &relative,
                w,
                &kinematics,
                out,
            )?;
            return Ok(());
        }
        let depth = region_depths(candidates, &loci, ridge_at);
        for (slot, c) in candidates.iter().enumerate() {
            let Some(point) = self.point_force(
                c,
                slot,
                &loci[slot],
                depth[slot],
                &kinematics,
                cache,
                table.as_deref_mut(),
            )?
            else {
                continue;
            };
            // A blended cross section's share (exactly 1 on plain track).
            out.add(c.weight, point);
        }
        Ok(())
    }
}

impl WheelForces {
    /// Adds a point's force and moment with weight `weight`, and its record.
    fn add(&mut self, weight: f64, point: PointForce) {
        for k in 0..3 {
            self.on_wheelset[k] += weight * point.force_n[k];
            self.on_rail_n[k] -= weight * point.force_n[k];
            self.on_wheelset[3 + k] += weight * point.moment_nm[k];
        }
        self.on_rail_moment_n_m += weight * point.rail_moment_nm;
        if self.count < MAX_FORCE_POINTS {
            self.points[self.count] = point.result;
            self.count += 1;
        }
    }
}

mod non_hertzian;
mod points;
use points::{region_depths, yaw_loci, PointForce, WheelKinematics};

#[cfg(test)]
mod tests;
