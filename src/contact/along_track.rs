//! Rail cross sections along the track, with their contact tables.
//!
//! Plain track has one station. A turnout has about fifty (the paper's
//! Section 3.3 uses 30): at each station `s` a pair of rail sides, its
//! [`ContactGeometry`] and [`ContactTable`]. Between two stations
//! ([`Blend`]) the rail surface is the linear blend of theirs: each rail
//! head ([`RailId`]: a plain rail that continues as a stock rail is one
//! head) is placed at its interpolated lateral and vertical position and
//! its two profiles' heights are blended there ([`BlendedHead`]), the way
//! GENSYS-style codes interpolate rail sections. A head that one station
//! lacks (a nose before its tip) lies far below at that station and rises
//! into reach between the two. The wheel–rail model
//! ([`crate::contact::wheel_rail::WheelRailModel::wheel_forces`]) takes the
//! minima of the gap over these surfaces
//! ([`RailsAlongTrack::blend_points`], seeded by both stations' tables and
//! found on the profiles themselves), at a station too, so the forces are
//! continuous in `s` and in the wheelset's pose: a wheel changing from a
//! stock to a switch rail or from a wing rail to a nose shares its load
//! between them as the heads rise and fall, and a point that one station's
//! coarse table misses is still found from the other's. Before the first
//! and after the last station the end station holds.
//!
//! Stations whose rail sides are the same share everything; a side that
//! recurs (the plain rail opposite a switch or a crossing) shares its table
//! nodes, so the set-up computes each distinct side once, the sides in
//! parallel threads.

use std::cell::Cell;
use std::sync::Arc;

use crate::contact::geometry::{
    fitted_gap_minimum, fitted_gap_minimum_from, sample_place, ContactGeometry, ContactPoint,
    ContactTable, RailPiece, RailPieceKind, RailSide, RolledPose, Side, TableGrid, TableSide,
    WheelsetDimensions, WheelsetPose, SEARCH_STEP_M,
};
use crate::contact::profile::Profile;
use crate::InputError;

/// Where a build's table sides come from, `(index, geometry, grid,
/// side)`: searched ([`search_side`]), or read back from a stored table
/// (`sim::contact_tables`). The index numbers the sides a build asks for.
pub type SideSource<'a> =
    &'a (dyn Fn(usize, &ContactGeometry, TableGrid, Side) -> Result<TableSide, InputError> + Sync);

/// The table side searched on the profiles ([`ContactGeometry::table_side`]).
pub fn search_side(
    _index: usize,
    geometry: &ContactGeometry,
    grid: TableGrid,
    side: Side,
) -> Result<TableSide, InputError> {
    geometry.table_side(grid, side)
}

/// The contact model of one distinct cross section.
#[derive(Debug, Clone)]
pub struct StationContact {
    /// What the section is, e.g. `plain 1:40`, `switch 3.000 m`.
    pub name: String,
    /// The profiles: the direct gap evaluation.
    pub geometry: ContactGeometry,
    /// The lookup table over lateral displacement and roll.
    pub table: ContactTable,
    /// Which rail each head is, `[left, right]`, parallel to the rail
    /// sides' pieces ([`RailId`]).
    pub rail_ids: [Vec<RailId>; 2],
}

/// Which physical rail a head of a cross section is: between two stations
/// each head is blended with the head of the same id (a plain rail that
/// continues as a stock rail, a switch rail as the closure rail, the
/// closure rail as a wing rail, a nose as the rail after the crossing),
/// whatever its kind at either.
pub type RailId = u8;

/// A cross section to build: its position, a name, and per side a key
/// (equal keys promise equal rail sides) with the rail side.
#[derive(Debug, Clone)]
pub struct CrossSection {
    /// Position along the track [m].
    pub s_m: f64,
    /// Left rail side: key and heads.
    pub left: (String, RailSide),
    /// Right rail side: key and heads.
    pub right: (String, RailSide),
    /// Which rail each head is, `[left, right]`, parallel to the sides'
    /// pieces; equal keys promise equal ids too.
    pub rail_ids: [Vec<RailId>; 2],
}

/// Where a position lies among the stations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Blend {
    /// One station's contact holds.
    One(usize),
    /// Between two distinct stations: `(a, b, w)`, forces `(1 − w) F_a + w F_b`.
    Two(usize, usize, f64),
}

/// The rail cross sections along the track and their contact models.
#[derive(Debug, Clone)]
pub struct RailsAlongTrack {
    stations_s_m: Vec<f64>,
    /// Index into `distinct` of each station.
    station_contact: Vec<usize>,
    distinct: Vec<Arc<StationContact>>,
}

impl RailsAlongTrack {
    /// Plain track: one cross section everywhere.
    pub fn plain(geometry: ContactGeometry, table: ContactTable) -> Self {
        Self {
            stations_s_m: vec![0.0],
            station_contact: vec![0],
            distinct: vec![Arc::new(StationContact {
                name: "plain".into(),
                geometry,
                table,
                rail_ids: [vec![0], vec![0]],
            })],
        }
    }

    /// Plain track as [`Self::plain`], its table's sides from `sides`: on a
    /// grid the geometry mirrors ([`ContactGeometry::mirrors`], a plain
    /// track's on a symmetric grid) the left side alone (index 0), the
    /// right side mirrored from it ([`ContactGeometry::mirrored_side`]);
    /// otherwise both (indices 0, left, and 1, right), in two threads (one
    /// under a budget of one thread: [`crate::parallel`]).
    pub fn plain_from(
        geometry: ContactGeometry,
        grid: TableGrid,
        sides: SideSource<'_>,
    ) -> Result<Self, InputError> {
        if geometry.mirrors(grid) {
            let left = sides(0, &geometry, grid, Side::Left)?;
            let right = geometry.mirrored_side(&left)?;
            let table = ContactTable::from_sides(left, right)?;
            return Ok(Self::plain(geometry, table));
        }
        let (right, left) = crate::parallel::join(
            || sides(1, &geometry, grid, Side::Right),
            || sides(0, &geometry, grid, Side::Left),
        );
        let table = ContactTable::from_sides(left?, right?)?;
        Ok(Self::plain(geometry, table))
    }

    /// Builds the contact models of `sections` (in increasing `s`) for
    /// `wheel` on wheelsets of `dims`, tables over `grid`. Each distinct
    /// side is computed once, the distinct sides spread over the available
    /// cores.
    pub fn build(
        wheel: &Profile,
        dims: WheelsetDimensions,
        grid: TableGrid,
        sections: &[CrossSection],
    ) -> Result<Self, InputError> {
        Self::build_from(wheel, dims, grid, sections, &search_side)
    }

    /// [`Self::build`] with the table sides from `sides`: each distinct
    /// side asked for once, by its index (0, 1, ... in the order of the
    /// distinct sections, left before right), from several threads.
    pub fn build_from(
        wheel: &Profile,
        dims: WheelsetDimensions,
        grid: TableGrid,
        sections: &[CrossSection],
        sides: SideSource<'_>,
    ) -> Result<Self, InputError> {
        if sections.is_empty() {
            return Err(InputError::new("rail cross sections: none given"));
        }
        if let Some(k) = sections
            .windows(2)
            .position(|w| w[1].s_m.partial_cmp(&w[0].s_m) != Some(std::cmp::Ordering::Greater))
        {
            return Err(InputError::new(format!(
                "rail cross sections: station {} at s = {} m does not follow the previous one",
                k + 2,
                sections[k + 1].s_m
            )));
        }
        for (k, sec) in sections.iter().enumerate() {
            for (side, (_, rail)) in [&sec.left, &sec.right].into_iter().enumerate() {
                let ids = &sec.rail_ids[side];
                let unique = ids.iter().enumerate().all(|(i, a)| !ids[..i].contains(a));
                if ids.len() != rail.pieces.len() || !unique {
                    return Err(InputError::new(format!(
                        "rail cross sections: station {} at s = {} m: {} rail ids {:?} for {} heads (one distinct id per head)",
                        k + 1,
                        sec.s_m,
                        ["left", "right"][side],
                        ids,
                        rail.pieces.len()
                    )));
                }
            }
        }
        // Distinct sections (by their pair of keys) and distinct sides.
        let mut distinct_keys: Vec<(&str, &str)> = Vec::new();
        let mut station_contact = Vec::with_capacity(sections.len());
        for sec in sections {
            let key = (sec.left.0.as_str(), sec.right.0.as_str());
            let k = match distinct_keys.iter().position(|&d| d == key) {
                Some(k)
                    if sections[station_contact
                        .iter()
                        .position(|&c| c == k)
                        .expect("a station has it")]
                    .rail_ids
                        != sec.rail_ids =>
                {
                    return Err(InputError::new(format!(
                        "rail cross sections: the station at s = {} m has the keys of an earlier one ({}, {}) but other rail ids",
                        sec.s_m, key.0, key.1
                    )));
                }
                Some(k) => k,
                None => {
                    distinct_keys.push(key);
                    distinct_keys.len() - 1
                }
            };
            station_contact.push(k);
        }
        let first_of = |key: (&str, &str)| {
            sections
                .iter()
                .find(|s| (s.left.0.as_str(), s.right.0.as_str()) == key)
                .expect("a distinct key comes from a section")
        };
        let geometries: Vec<ContactGeometry> = distinct_keys
            .iter()
            .map(|&key| {
                let sec = first_of(key);
                ContactGeometry::new(wheel.clone(), sec.left.1.clone(), sec.right.1.clone(), dims)
            })
            .collect();
        // Side tasks: (side, key) → the first distinct section holding it.
        let mut tasks: Vec<(Side, &str, usize)> = Vec::new();
        for (k, &(l, r)) in distinct_keys.iter().enumerate() {
            for (side, key) in [(Side::Left, l), (Side::Right, r)] {
                if !tasks.iter().any(|t| t.0 == side && t.1 == key) {
                    tasks.push((side, key, k));
                }
            }
        }
        // The tasks taken in turn from one counter by each thread (the
        // sides differ in cost, up to their number of heads: two fixed
        // halves left one thread idle while the other finished its half);
        // each side's nodes are the same whichever thread computes them.
        // At most the calling thread's budget ([`crate::parallel`]): one
        // thread, this one, for a sweep's run.
        let threads = crate::parallel::max_threads().clamp(1, tasks.len());
        let next = std::sync::atomic::AtomicUsize::new(0);
        let work = || {
            let mut done = Vec::new();
            loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(&(side, _, k)) = tasks.get(i) else {
                    return done;
                };
                done.push((i, sides(i, &geometries[k], grid, side)));
            }
        };
        let mut results: Vec<Option<Result<TableSide, InputError>>> = vec![None; tasks.len()];
        std::thread::scope(|scope| {
            let handles: Vec<_> = (1..threads).map(|_| scope.spawn(work)).collect();
            let mine = work();
            let theirs = handles
                .into_iter()
                .flat_map(|h| h.join().expect("a table thread panicked"));
            for (i, r) in mine.into_iter().chain(theirs) {
                results[i] = Some(r);
            }
        });
        let mut sides = Vec::with_capacity(tasks.len());
        for r in results {
            sides.push(r.expect("every task ran")?);
        }
        let side_of = |side: Side, key: &str| {
            let i = tasks
                .iter()
                .position(|t| t.0 == side && t.1 == key)
                .expect("every side has a task");
            sides[i].clone()
        };
        let mut distinct = Vec::with_capacity(distinct_keys.len());
        for (&(l, r), geometry) in distinct_keys.iter().zip(geometries) {
            let rail_ids = first_of((l, r)).rail_ids.clone();
            let table = ContactTable::from_sides(side_of(Side::Left, l), side_of(Side::Right, r))?;
            let name = if l == r {
                l.to_owned()
            } else {
                format!("left {l}, right {r}")
            };
            distinct.push(Arc::new(StationContact {
                name,
                geometry,
                table,
                rail_ids,
            }));
        }
        Ok(Self {
            stations_s_m: sections.iter().map(|s| s.s_m).collect(),
            station_contact,
            distinct,
        })
    }

    /// Number of stations.
    pub fn station_count(&self) -> usize {
        self.stations_s_m.len()
    }

    /// Number of distinct cross sections (each with its own contact table).
    pub fn distinct_count(&self) -> usize {
        self.distinct.len()
    }

    /// Position of each station [m].
    pub fn stations_s_m(&self) -> &[f64] {
        &self.stations_s_m
    }

    /// The contact model of station `i` (0-based).
    pub fn station(&self, i: usize) -> &StationContact {
        &self.distinct[self.station_contact[i]]
    }

    /// The distinct cross section index of station `i`: stations with
    /// equal indices have the same rails.
    pub fn station_contact_index(&self, i: usize) -> usize {
        self.station_contact[i]
    }

    /// The distinct cross section `k` ([`Self::station_contact_index`]).
    pub fn contact(&self, k: usize) -> &StationContact {
        &self.distinct[k]
    }

    /// The stations that hold at `s_m`, as indices of distinct cross
    /// sections: one where `s_m` is at or beyond an end station, on a
    /// station, or between two stations with the same rails; else the two
    /// around it with the weight of the second.
    pub fn at(&self, s_m: f64) -> Blend {
        let n = self.stations_s_m.len();
        if n == 1 {
            return Blend::One(self.station_contact[0]);
        }
        let i = self.stations_s_m.partition_point(|&x| x <= s_m);
        if i == 0 {
            return Blend::One(self.station_contact[0]);
        }
        if i == n {
            return Blend::One(self.station_contact[n - 1]);
        }
        let (a, b) = (self.station_contact[i - 1], self.station_contact[i]);
        let (sa, sb) = (self.stations_s_m[i - 1], self.stations_s_m[i]);
        let w = (s_m - sa) / (sb - sa);
        if a == b || w <= 0.0 {
            Blend::One(a)
        } else {
            Blend::Two(a, b, w)
        }
    }
}

/// How far below the other station's surface a rail head lies at the
/// station that lacks it [m] (a nose before its tip, a stock rail beyond
/// the switch's last station, a head edge beyond a narrower cut): deeper
/// than any wheel reaches (the cut heads' vertical faces are 40 mm deep), so
/// the head rises continuously into reach between the two stations instead
/// of appearing at once.
pub const ABSENT_HEAD_DROP_M: f64 = 0.04;

/// Half-width of a contact patch across the track [m], over which the two
/// surfaces' relative lateral curvature is taken for Hertz: the curvature
/// of the parabola fitted to the gap at five points over `±h` around the
/// point, `h` this times the cosine of the contact angle. Hertz needs the curvatures over the patch, not at
/// one profile point: on the turnout's uninclined 60E1 the S1002 tread near
/// its taping line (radius about 0.3 m across) meets the R300 crown almost
/// conformally, where the rail's fitted curvature changes from R300 to R80
/// within a few millimetres; taken at the point, the sum across fell to
/// 0.1 1/m and a millimetre's move of the point doubled the force (a
/// 142 kN spike on the wing rail). A tread patch under 50–100 kN is some
/// 5 mm wide across (semi-axis b), a flange patch some 2 mm.
const PATCH_HALF_WIDTH_M: f64 = 4.0e-3;

/// The lateral curvature sum is kept at least this times the rolling one:
/// an ellipse about 13 times longer across than along, beyond which the
/// contact is conformal and Hertz's half-space no longer holds.
const MIN_CONFORMITY: f64 = 0.05;

/// One rail head on the blend of two stations with weight `w` of the
/// second: the two stations' profiles of the head placed at the blended
/// position (lateral and vertical offsets interpolated linearly) and their
/// heights blended there, `z = (1 − w) z_a + w z_b`. A head that only moves
/// between the stations (a stock rail at a growing spread, a wing rail
/// leaving the wheel) is thus the same head moved, not the average of two
/// heads side by side; a head that changes its shape (a switch rail growing
/// wider and higher) blends its shapes. Where one station has no surface
/// the other's holds, lowered by its weight of [`ABSENT_HEAD_DROP_M`].
///
/// A search evaluates the head at nearby wheel points one after the other:
/// each profile's interval is found by walking from the previous
/// evaluation's ([`Profile::height_m_walking`]), the same interval and so
/// the same values, bit for bit, as looking it up afresh.
#[derive(Debug, Clone)]
pub struct BlendedHead<'a> {
    geometry: &'a ContactGeometry,
    pieces: [Option<&'a RailPiece>; 2],
    w: f64,
    side: Side,
    pose: RolledPose,
    lateral_offset_m: f64,
    vertical_offset_m: f64,
    /// Both stations have the head, with the same profile
    /// ([`Profile::shares_points`]: a stock, wing or plain rail that only
    /// moves between them): the second's values are the first's, taken
    /// once and blended as before, `(1 − w) a + w a`, the same bits.
    one_profile: bool,
    /// The walks' places: the wheel's profile, then the two stations'
    /// heads' ([`Profile::height_m_walking`]'s cursor).
    cursors: [Cell<usize>; 3],
}

/// [`Profile::height_m_walking`] with its cursor in a [`Cell`].
fn height_walking(profile: &Profile, u_m: f64, cursor: &Cell<usize>) -> Option<f64> {
    let mut c = cursor.get();
    let z = profile.height_m_walking(u_m, &mut c);
    cursor.set(c);
    z
}

/// [`Profile::derivatives_at_walking`] with its cursor in a [`Cell`].
fn derivatives_walking(profile: &Profile, u_m: f64, cursor: &Cell<usize>) -> Option<[f64; 3]> {
    let mut c = cursor.get();
    let shape = profile.derivatives_at_walking(u_m, &mut c);
    cursor.set(c);
    shape
}

/// [`Profile::shape_at_walking`] with its cursor in a [`Cell`].
fn shape_walking(profile: &Profile, u_m: f64, cursor: &Cell<usize>) -> Option<[f64; 3]> {
    let mut c = cursor.get();
    let shape = profile.shape_at_walking(u_m, &mut c);
    cursor.set(c);
    shape
}

impl<'a> BlendedHead<'a> {
    /// The head with piece indices `pieces` at the two stations of `geom`
    /// (`None`: the station lacks it) for the wheel on `side` at `pose`
    /// relative to its rail; `None` when neither station has it.
    pub fn new(
        geom: [&'a ContactGeometry; 2],
        side: Side,
        pose: &RolledPose,
        pieces: [Option<usize>; 2],
        w: f64,
    ) -> Option<Self> {
        let piece = |k: usize| pieces[k].and_then(|p| geom[k].rail_side(side).pieces.get(p));
        let pieces = [piece(0), piece(1)];
        let lerp = |x: f64, y: f64| (1.0 - w) * x + w * y;
        let (lateral_offset_m, vertical_offset_m) = match pieces {
            [Some(a), Some(b)] => (
                lerp(a.lateral_offset_m, b.lateral_offset_m),
                lerp(a.vertical_offset_m, b.vertical_offset_m),
            ),
            [Some(p), None] | [None, Some(p)] => (p.lateral_offset_m, p.vertical_offset_m),
            [None, None] => return None,
        };
        let one_profile = match pieces {
            [Some(a), Some(b)] => a.profile.shares_points(&b.profile),
            _ => false,
        };
        Some(Self {
            geometry: geom[0],
            pieces,
            w,
            side,
            pose: *pose,
            lateral_offset_m,
            vertical_offset_m,
            one_profile,
            cursors: std::array::from_fn(|_| Cell::new(usize::MAX)),
        })
    }

    /// The blended head's height above its offset at profile coordinate `ur`
    /// and the weights of the stations that have a surface there.
    fn height(&self, ur: f64) -> Option<(f64, [f64; 2])> {
        let z = |k: usize| {
            self.pieces[k].and_then(|p| height_walking(&p.profile, ur, &self.cursors[1 + k]))
        };
        let w = self.w;
        if self.one_profile {
            return z(0).map(|a| ((1.0 - w) * a + w * a, [1.0 - w, w]));
        }
        match (z(0), z(1)) {
            (Some(a), Some(b)) => Some(((1.0 - w) * a + w * b, [1.0 - w, w])),
            (Some(a), None) => Some((a - w * ABSENT_HEAD_DROP_M, [1.0, 0.0])),
            (None, Some(b)) => Some((b - (1.0 - w) * ABSENT_HEAD_DROP_M, [0.0, 1.0])),
            (None, None) => None,
        }
    }

    /// The wheel point `u`'s track position `y`, its profile coordinate on
    /// the head, its vertical gap over it, the head's height there and the
    /// stations' weights.
    fn at(&self, u: f64) -> Option<(f64, f64, f64, f64, [f64; 2])> {
        // `ContactGeometry::wheel_point_rolled`, its wheel height walked.
        let zw = height_walking(self.geometry.wheel(), u, &self.cursors[0])?;
        let (y, z) = self
            .geometry
            .wheel_point_of_height(self.side, &self.pose, u, zw);
        let ur = self.side.sign() * y - self.lateral_offset_m;
        let (zr, weights) = self.height(ur)?;
        Some((y, ur, z - zr - self.vertical_offset_m, zr, weights))
    }

    /// Slope angle and curvature of station `k`'s head `p` at `ur`
    /// ([`Profile::slope_rad`], [`Profile::curvature_per_m`]), its interval
    /// walked.
    fn rail_shape(&self, k: usize, p: &RailPiece, ur: f64) -> [f64; 2] {
        match shape_walking(&p.profile, ur, &self.cursors[1 + k]) {
            Some([_, slope, curvature]) => [slope, curvature],
            // Off the profile: its end interval, as the lookups clamp.
            None => [p.profile.slope_rad(ur), p.profile.curvature_per_m(ur)],
        }
    }

    /// Vertical gap of wheel profile point `u` over the head [m]; `None`
    /// where it is over neither station's head.
    pub fn gap_m(&self, u: f64) -> Option<f64> {
        self.at(u).map(|x| x.2)
    }

    /// The gap at wheel profile point `u` ([`Self::gap_m`], the same bits)
    /// and its first two derivatives along the wheel, of the profiles'
    /// fitted shapes (their tangents and curvatures fitted over ±1 mm,
    /// [`Profile::shape_at`]), the blended head's the stations' blended as
    /// its heights are: [`ContactGeometry::gap_derivatives`] of plain track
    /// on the blended head. A zero of this `dg/du` is where the wheel's and
    /// the blended head's fitted tangents are parallel, the contact
    /// condition at the resolution the profiles are given at (0.1 mm
    /// points). The cubic interpolant's own gap is no guide there: between
    /// the points its slope ripples, and where the gap is flat (a tread on
    /// a crown of nearly its radius) that makes twin minima some 20 µm
    /// apart, the interpolant's minimum jumping from one to the other as
    /// the pose moves, and with it the patch's curvatures and so its force.
    pub fn gap_derivatives(&self, u: f64) -> Option<[f64; 3]> {
        let [zw, dzw, ddzw] = derivatives_walking(self.geometry.wheel(), u, &self.cursors[0])?;
        let (y, z) = self
            .geometry
            .wheel_point_of_height(self.side, &self.pose, u, zw);
        let s = self.side.sign();
        let ur = s * y - self.lateral_offset_m;
        let shape = |k: usize| {
            self.pieces[k].and_then(|p| derivatives_walking(&p.profile, ur, &self.cursors[1 + k]))
        };
        let w = self.w;
        // As `height`: the stations' heights blended, or one station's
        // lowered by the other's weight of the drop (its derivatives its own).
        let both = if self.one_profile {
            let a = shape(0)?;
            (Some(a), Some(a))
        } else {
            (shape(0), shape(1))
        };
        let [zr, dzr, ddzr] = match both {
            (Some(a), Some(b)) => std::array::from_fn(|i| (1.0 - w) * a[i] + w * b[i]),
            (Some(a), None) => [a[0] - w * ABSENT_HEAD_DROP_M, a[1], a[2]],
            (None, Some(b)) => [b[0] - (1.0 - w) * ABSENT_HEAD_DROP_M, b[1], b[2]],
            (None, None) => return None,
        };
        let (sp, cp) = (self.pose.sin_roll, self.pose.cos_roll);
        let dur = s * (cp * s - sp * dzw);
        let ddur = -s * sp * ddzw;
        let dz = sp * s + cp * dzw;
        Some([
            z - zr - self.vertical_offset_m,
            dz - dzr * dur,
            cp * ddzw - ddzr * dur * dur - dzr * ddur,
        ])
    }

    /// What a strip of a non-Hertzian patch needs at wheel profile point
    /// `u`: where it lies on the head, its gap, its contact angle and the
    /// wheel's curvature along the rolling direction (without the lateral
    /// curvatures [`Self::point`] fits).
    pub fn strip_at(&self, u: f64) -> Option<HeadStrip> {
        let (y, ur, gap, zr, weights) = self.at(u)?;
        let mut slope = 0.0;
        for (k, weight) in weights.into_iter().enumerate() {
            if let (Some(p), true) = (self.pieces[k], weight > 0.0) {
                slope += weight * self.rail_shape(k, p, ur)[0];
            }
        }
        let [zw, wheel_slope, _] = shape_walking(self.geometry.wheel(), u, &self.cursors[0])?;
        let r = self.geometry.dimensions().nominal_rolling_radius_m - zw;
        Some(HeadStrip {
            track_y_m: y,
            rail_y_m: ur,
            rail_z_m: zr,
            vertical_gap_m: gap,
            contact_angle_rad: slope,
            wheel_rolling_curvature_per_m: wheel_slope.cos() / r,
        })
    }

    /// The contact point quantities at wheel profile point `u`: the
    /// blended head's slope and curvature, the wheel's at `u`.
    pub fn point(&self, u: f64) -> Option<ContactPoint> {
        let (y, ur, gap, _, weights) = self.at(u)?;
        let (mut slope, mut curvature) = (0.0, 0.0);
        let mut first = None;
        for (k, weight) in weights.into_iter().enumerate() {
            if let (Some(p), true) = (self.pieces[k], weight > 0.0) {
                // One profile: the second station's shape is the first's.
                let [s, c] = match first {
                    Some(shape) if self.one_profile => shape,
                    _ => self.rail_shape(k, p, ur),
                };
                first = Some([s, c]);
                slope += weight * s;
                curvature += weight * c;
            }
        }
        let [zw, wheel_slope, wheel_lateral] =
            shape_walking(self.geometry.wheel(), u, &self.cursors[0])?;
        let r = self.geometry.dimensions().nominal_rolling_radius_m - zw;
        let rolling = wheel_slope.cos() / r;
        // The lateral curvature sum across the patch: from the gap's second
        // difference over the patch's half-width (projected on the wheel's
        // axis), floored where Hertz stops holding (see the constants).
        let d = 0.5 * PATCH_HALF_WIDTH_M * slope.cos();
        // Millimetres apart, tens of the profiles' points: looked up
        // afresh, not walked (the same values either way).
        let g = |k: f64| {
            self.cursors.iter().for_each(|c| c.set(usize::MAX));
            self.gap_m(u + k * d)
        };
        let across = match (g(-2.0), g(-1.0), g(1.0), g(2.0)) {
            // The least-squares parabola through five points.
            (Some(g2l), Some(g1l), Some(g1r), Some(g2r)) => {
                (2.0 * g2l - g1l - 2.0 * gap - g1r + 2.0 * g2r) / (7.0 * d * d)
                    * slope.cos().powi(3)
            }
            _ => wheel_lateral - curvature,
        };
        let across = across.max(MIN_CONFORMITY * rolling);
        Some(ContactPoint {
            rail_piece: 0,
            wheel_y_m: u,
            rail_y_m: ur,
            track_y_m: y,
            contact_angle_rad: slope,
            rolling_radius_m: r,
            vertical_gap_m: gap,
            gap_offset_m: 0.0,
            wheel_rolling_curvature_per_m: rolling,
            // As the direct search: the wheel convex where it bends
            // upwards; the rail's (below its surface) is what makes the
            // sum across the patch.
            wheel_lateral_curvature_per_m: wheel_lateral,
            rail_lateral_curvature_per_m: across - wheel_lateral,
        })
    }
}

/// A wheel point over a blended head ([`BlendedHead::strip_at`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadStrip {
    /// Lateral position in the track frame, relative to the rail (m).
    pub track_y_m: f64,
    /// Lateral position on the head's profile (m).
    pub rail_y_m: f64,
    /// The head's height there (m).
    pub rail_z_m: f64,
    /// Vertical gap (m); negative is interpenetration.
    pub vertical_gap_m: f64,
    /// Contact angle: the head's slope (rad).
    pub contact_angle_rad: f64,
    /// The wheel's curvature along the rolling direction, `cos γ / r` (1/m).
    pub wheel_rolling_curvature_per_m: f64,
}

/// A contact point on the blended surface of two stations.
#[derive(Debug, Clone, Copy, Default)]
pub struct BlendedPoint {
    /// Its gap over the blended surface [m] (a minimum along the wheel).
    pub gap_m: f64,
    /// The point on the blended head.
    pub point: ContactPoint,
    /// The kind of rail head (at the nearer station that has it).
    pub kind: RailPieceKind,
    /// The head's piece index at the first and the second station.
    pub pieces: [Option<usize>; 2],
    /// The fitted gap's slope sampled between this point and the next one
    /// on its head, where the search between them took it; the saddle
    /// search between the two takes the same samples from here
    /// ([`HeadSamples`]).
    pub samples: Option<HeadSamples>,
}

/// The fitted gap's slope `g'` ([`BlendedHead::gap_derivatives`]) at the
/// [`BETWEEN_SAMPLES`]` − 1` evenly spaced points strictly between a point
/// of a blended head at `u_a` and the next point on that head at `to_m`,
/// `u_a + (to_m − u_a) k / BETWEEN_SAMPLES`: the search for a minimum no
/// seed reached ([`RailsAlongTrack::blend_points`]) and the saddle search
/// between the two points
/// ([`crate::contact::geometry::gap_ridge_sampled`]) sample the same
/// places, so the one sweep serves both (the same values, bit for bit, as
/// evaluating them again: the evaluation depends on `u` alone).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadSamples {
    /// The next point's place on the wheel [m], the samples' far end.
    pub to_m: f64,
    /// `g'` at the samples; `None` where a sample was off the head.
    pub slopes: Option<[f64; BETWEEN_SAMPLES - 1]>,
}

/// Two seeds of the same head reached one minimum when their places on the
/// wheel are closer than this [m]: [`gap_minimum`] places a minimum within
/// a nanometre, and distinct minima of the fitted shapes' gap lie farther
/// apart than a micrometre (between two minima that close the gap rises by
/// their curvature times the square of the distance, under 1e-12 m). Every
/// other minimum is a point of its own, however shallow its basin: the
/// wheel–rail model shares the overlap of an interpenetration region among
/// its minima by their prominences over the saddles between them
/// (`region_depths`), continuously as a minimum is born or dies, but only
/// if no minimum is dropped while it still has a prominence. (Before, two
/// minima within 1 mm, or whose gap between rose less than 0.1 µm above
/// the higher, were one point, the deeper: on the trailing turnout's
/// approach (s = 113.09 m) the nearly conformal tread's two lobes, 0.2 µm
/// apart in depth, were merged and parted step by step, and the wheel's
/// force jumped by up to 17 kN.)
const SAME_MINIMUM_M: f64 = 1.0e-6;

/// Intervals of the fitted gap's slope sampled between two points of one
/// head when looking for a minimum between them that no seed reached
/// ([`RailsAlongTrack::blend_points`]), and when finding the saddle
/// between them (`wheel_rail`'s `region_ridge`, from the same samples:
/// [`HeadSamples`]).
pub const BETWEEN_SAMPLES: usize = 8;

/// Most points on one blended surface.
pub const MAX_BLENDED_POINTS: usize = 8;

impl RailsAlongTrack {
    /// The contact points of one wheel on the blend with weight `w` of the
    /// distinct cross sections `a` and `b` ([`Blend::Two`]; `a == b`: the
    /// one station): each seed (the table points of the two stations,
    /// `seeds[0]` of `a`, `seeds[1]` of `b`) is moved along the wheel to the
    /// nearest minimum of the gap over its head blended between the
    /// stations ([`BlendedHead`]), where the wheel's and the head's fitted
    /// tangents are parallel ([`BlendedHead::gap_derivatives`],
    /// [`gap_minimum`], the search of plain track); seeds that reach the
    /// same minimum give one point ([`SAME_MINIMUM_M`]). The rails are undisplaced in `relative` (the pose relative
    /// to the rail); `rail_lateral_m` is added to the points' track
    /// positions. Continuous in `w` and in the pose: a head that one station
    /// lacks rises into reach, a point changing its place on the wheel
    /// between the stations moves with the blend. Sorted by wheel position;
    /// returns the count.
    ///
    /// With [`SeedDescent::SkipKnownBasins`] (the runs' search) a seed whose
    /// way downhill leads into the basin of a minimum an earlier seed of its
    /// head found ([`seed_search`]) is not descended again: it would give
    /// that point. [`SeedDescent::Every`] descends every seed, the reference
    /// the walk is tested against.
    #[allow(clippy::too_many_arguments)]
    pub fn blend_points(
        &self,
        a: usize,
        b: usize,
        w: f64,
        side: Side,
        relative: &WheelsetPose,
        rail_lateral_m: f64,
        seeds: [&[ContactPoint]; 2],
        out: &mut [BlendedPoint; MAX_BLENDED_POINTS],
        descent: SeedDescent,
    ) -> usize {
        let walk = descent == SeedDescent::SkipKnownBasins;
        let (sa, sb) = (&self.distinct[a], &self.distinct[b]);
        let geom = [&sa.geometry, &sb.geometry];
        let si = match side {
            Side::Left => 0,
            Side::Right => 1,
        };
        let ids = [&sa.rail_ids[si], &sb.rail_ids[si]];
        let piece_of = |k: usize, id: RailId| ids[k].iter().position(|&x| x == id);
        let rolled = RolledPose::of(relative);
        let mut heads: [Option<BlendedHead>; MAX_BLENDED_POINTS] = std::array::from_fn(|_| None);
        let mut n = 0;
        for (slot, list) in seeds.iter().enumerate() {
            for seed in *list {
                let Some(&id) = ids[slot].get(seed.rail_piece) else {
                    continue;
                };
                // A seed of the second station equal to one of the first's
                // (the same head, the same place, bit for bit: a side the
                // two stations share has the same table nodes, so the same
                // seeds) takes the same search to the same minimum, one
                // point already.
                if slot == 1
                    && seeds[0].iter().any(|s| {
                        s.wheel_y_m.to_bits() == seed.wheel_y_m.to_bits()
                            && ids[0].get(s.rail_piece) == Some(&id)
                    })
                {
                    continue;
                }
                // One station (`a == b`): its surface alone.
                let pieces = [piece_of(0, id), piece_of(1, id).filter(|_| a != b)];
                let Some(head) = BlendedHead::new(geom, side, &rolled, pieces, w) else {
                    continue;
                };
                // The head's kind at the nearer station that has it (a
                // nose becomes the plain rail after the crossing).
                let order = if w < 0.5 { [0, 1] } else { [1, 0] };
                let Some(kind) = order.into_iter().find_map(|k| {
                    pieces[k].map(|piece| geom[k].rail_side(side).pieces[piece].kind)
                }) else {
                    continue;
                };
                let known = |f: &mut dyn FnMut(f64)| {
                    for q in out[..n].iter().filter(|q| walk && q.pieces == pieces) {
                        f(q.point.wheel_y_m);
                    }
                };
                let Some((u, g)) = seed_search(&head, seed.wheel_y_m, known) else {
                    continue;
                };
                // One minimum, one point.
                if out[..n]
                    .iter()
                    .any(|q| q.pieces == pieces && (q.point.wheel_y_m - u).abs() < SAME_MINIMUM_M)
                {
                    continue;
                }
                if n < MAX_BLENDED_POINTS {
                    out[n] = BlendedPoint {
                        gap_m: g,
                        point: ContactPoint::default(),
                        kind,
                        pieces,
                        samples: None,
                    };
                    out[n].point.wheel_y_m = u;
                    heads[n] = Some(head);
                    n += 1;
                }
            }
        }
        // The minima no seed reached between two it did on one head (the
        // flat basin of a nearly conformal tread lobe can hold two fitted
        // minima half a millimetre apart, the seeds all reaching one or the
        // other): where the fitted gap's slope turns from negative to
        // positive between two adjacent points. Without them a minimum that
        // holds a share of its region's overlap came and went with the
        // seeds (on the trailing turnout's approach at s = 113.09 m the
        // right wheel's force dropped by 17 kN for one step).
        let found = n;
        for i in 0..found {
            let (ui, pieces) = (out[i].point.wheel_y_m, out[i].pieces);
            // The next point on the same head along the wheel.
            let Some(j) = (0..found)
                .filter(|&j| out[j].pieces == pieces && out[j].point.wheel_y_m > ui)
                .min_by(|&a, &b| out[a].point.wheel_y_m.total_cmp(&out[b].point.wheel_y_m))
            else {
                continue;
            };
            let Some(head) = heads[i].clone() else {
                continue;
            };
            let uj = out[j].point.wheel_y_m;
            let mut falling = None;
            let mut slopes = Some([0.0; BETWEEN_SAMPLES - 1]);
            for k in 1..BETWEEN_SAMPLES {
                let u = sample_place(ui, uj, k, BETWEEN_SAMPLES);
                let Some(d) = head.gap_derivatives(u) else {
                    falling = None;
                    slopes = None;
                    continue;
                };
                if let Some(s) = slopes.as_mut() {
                    s[k - 1] = d[1];
                }
                if d[1] < 0.0 {
                    falling = Some(u);
                    continue;
                }
                let Some(from) = falling.take() else {
                    continue;
                };
                let Some((u, g)) = fitted_gap_minimum(|x| head.gap_derivatives(x), from) else {
                    continue;
                };
                let new = out[..n]
                    .iter()
                    .all(|q| q.pieces != pieces || (q.point.wheel_y_m - u).abs() >= SAME_MINIMUM_M);
                if new && n < MAX_BLENDED_POINTS {
                    out[n] = BlendedPoint {
                        gap_m: g,
                        point: ContactPoint {
                            wheel_y_m: u,
                            ..ContactPoint::default()
                        },
                        samples: None,
                        ..out[i]
                    };
                    heads[n] = Some(head.clone());
                    n += 1;
                }
            }
            out[i].samples = Some(HeadSamples { to_m: uj, slopes });
        }
        // Each point's geometry at its place on the blended head.
        let mut kept = 0;
        for k in 0..n {
            let q = out[k];
            let Some(point) = heads[k].as_ref().and_then(|h| h.point(q.point.wheel_y_m)) else {
                continue;
            };
            let rail_piece = q.pieces[0].or(q.pieces[1]).unwrap_or(0);
            out[kept] = BlendedPoint {
                point: ContactPoint {
                    rail_piece,
                    vertical_gap_m: q.gap_m,
                    track_y_m: point.track_y_m + rail_lateral_m,
                    ..point
                },
                ..q
            };
            kept += 1;
        }
        out[..kept].sort_by(|x, y| x.point.wheel_y_m.total_cmp(&y.point.wheel_y_m));
        kept
    }
}

/// Which seeds [`RailsAlongTrack::blend_points`] descends to their minima.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeedDescent {
    /// All but those whose way downhill leads into a minimum already found
    /// on their head ([`seed_search`]): the runs' search.
    SkipKnownBasins,
    /// Every seed: the search before the walk, its reference in tests.
    Every,
}

/// The minimum a seed at `u0` on `head` leads to ([`head_minimum`]), or
/// `None` where that is none or one already found: `known` calls its
/// argument with the places of the minima found on the head so far. From
/// `u0` the way downhill (`g'` at `u0`) is walked towards the nearest known
/// minimum that way, `g'` sampled at most [`SEARCH_STEP_M`] apart, the
/// descent's longest step (finer than any minimum is wide, so that none is
/// stepped over); where every sample still points towards it, the seed lies
/// in that minimum's basin (its descent would step the same way into the
/// same minimum, within [`SAME_MINIMUM_M`] of it, and be dropped as that
/// point). Otherwise (a sample turning uphill: a minimum on the way; no
/// known minimum downhill; off the head) the seed is descended
/// ([`head_minimum`], its first evaluation the walk's). On the coupled
/// paper turnout's approach a third seed a wheel, a table point of the
/// interpolant's tread lobes 1.4 to 1.8 mm from the one fitted minimum,
/// took 10 to 12 evaluations to arrive there; the walk takes 6 to 8, and a
/// seed 0.05 mm from a found minimum one.
fn seed_search(
    head: &BlendedHead,
    u0: f64,
    known: impl Fn(&mut dyn FnMut(f64)),
) -> Option<(f64, f64)> {
    let first = head.gap_derivatives(u0);
    if let Some(d) = first.filter(|d| d[1] != 0.0) {
        let dir = -d[1].signum();
        let mut nearest: Option<f64> = None;
        known(&mut |m| {
            if (m - u0) * dir > 0.0 && nearest.is_none_or(|x| (m - u0).abs() < (x - u0).abs()) {
                nearest = Some(m);
            }
        });
        if let Some(m) = nearest {
            let steps = ((m - u0).abs() / SEARCH_STEP_M).ceil().max(1.0) as usize;
            let h = (m - u0) / steps as f64;
            let downhill = (1..steps).all(|k| match head.gap_derivatives(u0 + h * k as f64) {
                Some(e) => e[1] * dir < 0.0,
                None => false,
            });
            if downhill {
                return None;
            }
        }
    }
    head_minimum(head, u0, first)
}

/// The contact point's place on `head` from a seed at `u0`, and its gap:
/// the minimum of the fitted shapes' gap, where the wheel's and the head's
/// fitted tangents are parallel ([`BlendedHead::gap_derivatives`],
/// [`gap_minimum`]); where that descent finds none (it gives none where it
/// runs off the head's profile or does not converge: the cut heads of a
/// switch rail end in a rounded edge of 0.2–3 mm radius, finer than the
/// ±1 mm fit), the interpolant's minimum nearest to the seed
/// ([`local_minimum`], the search before). Without that the point was lost
/// there: on the irregular paper turnout's switch rail (s = 63.99 m, the
/// left wheel) the wheel lost its contact for a step and landed at 82 kN.
/// `first` is the evaluation at `u0`, taken already ([`seed_search`]'s
/// walk).
fn head_minimum(head: &BlendedHead, u0: f64, first: Option<[f64; 3]>) -> Option<(f64, f64)> {
    first
        .and_then(|d0| fitted_gap_minimum_from(|u| head.gap_derivatives(u), u0, d0))
        .or_else(|| local_minimum(&|u| head.gap_m(u), u0))
}

/// The minimum of `f` (the interpolant's gap) nearest to `u0` along the
/// wheel, where the fitted shapes' search finds none on the head
/// ([`head_minimum`]): downhill in steps
/// growing from 0.05 mm up to 1 mm, then parabolic steps on a shrinking
/// bracket until one over ±0.05 mm has placed the vertex (the parabola
/// through the gap 0.05 mm either side puts it within a fraction of a
/// micrometre of the minimum, where the gap is exact to some 1e-10 m even
/// on a flange). A table point is usually that close already: four
/// evaluations. `None` when `f` is undefined at `u0`.
fn local_minimum(f: &impl Fn(f64) -> Option<f64>, u0: f64) -> Option<(f64, f64)> {
    const H_FINE: f64 = 5.0e-5;
    const H_MAX: f64 = 1.0e-3;
    const MAX_ITERATIONS: usize = 80;
    let g = |u: f64| f(u).unwrap_or(f64::INFINITY);
    let (mut u, mut fu) = (u0, f(u0)?);
    let mut h = H_FINE;
    for _ in 0..MAX_ITERATIONS {
        let (fl, fr) = (g(u - h), g(u + h));
        if fl < fu && fl <= fr {
            (u, fu) = (u - h, fl);
            h = (1.6 * h).min(H_MAX);
            continue;
        }
        if fr < fu {
            (u, fu) = (u + h, fr);
            h = (1.6 * h).min(H_MAX);
            continue;
        }
        // Bracketed: the parabola's vertex, within half a step.
        let curvature = fl - 2.0 * fu + fr;
        let du = if curvature > 0.0 && curvature.is_finite() {
            0.5 * h * (fl - fr) / curvature
        } else {
            0.0
        };
        if du != 0.0 {
            let fv = g(u + du);
            if fv < fu {
                (u, fu) = (u + du, fv);
            }
        }
        if h <= H_FINE {
            break;
        }
        h = (2.0 * du.abs()).min(0.5 * h).max(H_FINE);
    }
    Some((u, fu))
}

#[cfg(test)]
mod tests;
