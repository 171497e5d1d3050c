//! Contact geometry of a wheelset on a pair of rail sides.
//!
//! # Frames and signs (docs/model.md, frames)
//!
//! Track frame: `y` lateral, positive to the **left** seen in the direction
//! of travel; `z` up. The wheelset pose is its lateral displacement `y`, its
//! vertical displacement `z` and its roll `φ` about the forward `x` axis
//! (right-hand rule: positive roll lifts the left wheel).
//!
//! At the zero pose the axle centre is `r0` (the nominal rolling radius) above
//! the rail reference level `z = 0`, and the taping lines of the two wheels
//! (the nominal rolling circles) are at `y = ±(b/2 + 70 mm)` with `b` the
//! flange-back distance, 1360 mm: ±0.750 m. A profile's lateral coordinate
//! `u` is positive towards the field side of its own wheel or rail (see
//! [`crate::contact::profile`]), so a point at `u` on the left side is at
//! `y = +(offset + u)` and on the right side at `y = −(offset + u)`.
//!
//! A **rail side** is a list of rail pieces (plain rail: one; later stock rail
//! and switch rail, or wing rail and crossing nose), each a profile with its
//! own lateral and vertical offset, so one cross section can hold several rail
//! heads. Every contact point says which piece it is on.
//!
//! # Contact points
//!
//! For one wheel the search samples the vertical gap between the wheel and
//! each rail piece along the wheel profile, finds **all** local minima, refines
//! each by golden-section search and keeps those within a gap threshold of the
//! smallest: tread and flange, or stock and switch rail, each become a point
//! with its own gap, so an elastic contact model gives each its own
//! penetration. At a minimum of the vertical gap the two profiles are parallel,
//! so the contact angle is the rail surface's inclination there:
//!
//! - `contact_angle_rad` δ is the angle of the contact normal from the
//!   vertical, **positive when the normal leans towards the track centre**, as
//!   in flange contact, on both wheels (a flange contact has δ ≈ +60…70°; a
//!   coned tread on an inclined rail a few hundredths of a radian);
//! - `rolling_radius_m` is the wheel radius at the point, `r0 − z_w(u)`;
//! - `wheel_y_m` and `rail_y_m` are the point's profile coordinates (from the
//!   taping line and from the rail piece's origin, positive to the field side);
//!   `track_y_m` its lateral position in the track frame;
//! - `vertical_gap_m` is the vertical distance between the surfaces there
//!   (negative: penetration); the normal penetration of a Hertz contact is
//!   `−gap · cos δ` ([`ContactPoint::normal_penetration_m`]);
//! - curvatures for Hertz, positive where the body is convex: the wheel's in
//!   the rolling direction `cos(δ_w) / r` (Meusnier's theorem on the surface of
//!   revolution, `δ_w` the profile's slope relative to the axle), the wheel's
//!   and rail's lateral ones from the profiles (an S1002 tread is slightly
//!   concave, so its lateral curvature is negative); the rail is straight
//!   along the track.
//!
//! # Tables
//!
//! [`ContactTable`] precomputes the points of each wheel over a grid of the
//! wheel's lateral displacement relative to its rail and the wheelset roll;
//! a vertical relative displacement only adds to every gap. Its lookup
//! interpolates bilinearly between grid nodes, matching points of the same
//! rail piece at nearby wheel positions (the gap with its analytic
//! gradient, second-order accurate), and does not allocate; it takes the
//! nearest node's set of points, which changes half a cell from a node.
//! For forces that are continuous through the cells, a run takes the
//! table's points of all four nodes of the cell as seeds
//! ([`ContactTable::seeds`]) and moves each to the minimum of the gap on
//! the profiles at the actual pose ([`ContactGeometry::contacts_from_seeds`],
//! [`gap_minimum`]; docs/model.md, "Contact points between the table's
//! nodes").
//!
//! # Use in a time simulation
//!
//! ```
//! use trackdyn::contact::geometry::*;
//! use trackdyn::contact::profile::{rail_60e1, s1002};
//!
//! let rail = rail_60e1().inclined((1.0f64 / 40.0).atan());
//! let geometry = ContactGeometry::plain_track(
//!     s1002(), rail, STANDARD_GAUGE_M, WheelsetDimensions::standard(0.46));
//! // Once, before the run (TableGrid::default() covers ±15 mm, ±15 mrad).
//! let grid = TableGrid { lateral_min_m: -0.002, lateral_max_m: 0.002, ..TableGrid::default() };
//! let table = geometry.table(grid).unwrap();
//! // Every step, for every wheel: pose of the wheelset, displacement of the
//! // rail under the wheel (from the track model).
//! let pose = WheelsetPose { lateral_m: 0.001, vertical_m: -2.0e-5, roll_rad: 5.0e-5 };
//! let rail_under_wheel = RailDisplacement { lateral_m: 0.0, vertical_m: -1.0e-5 };
//! let contacts = table.lookup(Side::Left, &pose, &rail_under_wheel, 1.0e-4);
//! for p in contacts.points() {
//!     let penetration_m = p.normal_penetration_m(); // for N = C·δ^1.5
//!     let (sum_x, sum_y) = p.curvature_sums_per_m(); // for the ellipse
//!     assert!(penetration_m >= 0.0 && sum_x > 0.0 && sum_y > 0.0);
//! }
//! ```

use std::sync::Arc;

use crate::contact::profile::Profile;

/// Most contact points reported per wheel.
pub const MAX_POINTS: usize = 4;

/// Track gauge of standard-gauge track (m).
pub const STANDARD_GAUGE_M: f64 = 1.435;

/// Depth below the top of the rail at which the gauge is measured (EN 13848-1)
/// (m).
pub const GAUGE_HEIGHT_M: f64 = 0.014;

/// Sampling step of the gap along the wheel profile before refinement (m):
/// finer than any gap minimum is wide (the narrowest, flange on gauge corner,
/// spans millimetres).
pub(crate) const SEARCH_STEP_M: f64 = 2.5e-4;

/// Two points at neighbouring table nodes are the same contact point when on
/// the same rail piece and this close on the wheel (m).
const MATCH_DISTANCE_M: f64 = 3.0e-3;

/// A table node keeps every gap minimum within this of the smallest (m), more
/// than any threshold a caller uses, so points do not vanish between nodes.
const TABLE_GAP_WINDOW_M: f64 = 5.0e-3;

/// Most seeds of one wheel's contact points: the points of the four nodes
/// of a table cell.
pub const SEED_CAPACITY: usize = 4 * MAX_POINTS;

/// A minimum of the gap along the wheel is placed to within this (m):
/// where the contact angle changes fastest (a flange on the 13 mm gauge
/// corner, about 80 1/m) the contact angle is then within 1e-7 rad of the
/// minimum's, a lateral force error under 0.01 N at 100 kN, and the gap
/// (stationary there) within 1e-16 m.
const MINIMUM_TOLERANCE_M: f64 = 1.0e-9;

/// Two seeds reach the same minimum when they end this close on the wheel
/// (m): each converged place is within [`MINIMUM_TOLERANCE_M`] of the
/// minimum, so two of the same minimum are within twice that; distinct
/// minima lie at least the profiles' point spacing (0.1 mm) apart.
const SAME_MINIMUM_M: f64 = 4.0 * MINIMUM_TOLERANCE_M;

/// Which wheel of the wheelset.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The wheel at positive `y`.
    Left,
    /// The wheel at negative `y`.
    Right,
}

impl Side {
    /// +1 for the left side, −1 for the right: `y = sign · (offset + u)`.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
}

/// Wheelset dimensions that place the wheel profiles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelsetDimensions {
    /// Distance between the flange backs of the two wheels (m) (1.360).
    pub flange_back_distance_m: f64,
    /// Lateral distance from the flange back to the taping line (m) (S1002:
    /// 0.070); the wheel profile's origin is at the taping line.
    pub taping_line_from_flange_back_m: f64,
    /// Rolling radius at the taping line (m) (e.g. 0.46).
    pub nominal_rolling_radius_m: f64,
}

impl WheelsetDimensions {
    /// Standard-gauge wheelset: flange backs 1360 mm apart, taping line 70 mm
    /// from the flange back.
    pub fn standard(nominal_rolling_radius_m: f64) -> Self {
        Self {
            flange_back_distance_m: 1.360,
            taping_line_from_flange_back_m: 0.070,
            nominal_rolling_radius_m,
        }
    }

    /// Lateral distance of each taping line from the wheelset centre (m).
    pub fn taping_line_offset_m(&self) -> f64 {
        0.5 * self.flange_back_distance_m + self.taping_line_from_flange_back_m
    }
}

/// What a rail head is, for the recording's contact points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RailPieceKind {
    /// Running rail of plain track (or a closure rail).
    #[default]
    Plain,
    /// Stock rail of a switch panel.
    Stock,
    /// Switch rail (switch blade) of a switch panel.
    Switch,
    /// Wing rail of a crossing.
    Wing,
    /// Crossing nose.
    Nose,
}

/// One rail head in a cross section.
#[derive(Debug, Clone)]
pub struct RailPiece {
    /// What the head is.
    pub kind: RailPieceKind,
    /// Rail profile (inclination already applied).
    pub profile: Profile,
    /// Lateral position of the profile origin from the track centre, positive
    /// outwards on either side (m).
    pub lateral_offset_m: f64,
    /// Height of the profile origin above the rail reference level (m).
    pub vertical_offset_m: f64,
}

/// The rail heads under one wheel.
#[derive(Debug, Clone)]
pub struct RailSide {
    /// The rail pieces; a contact point's `rail_piece` indexes this list.
    pub pieces: Vec<RailPiece>,
}

impl RailSide {
    /// A plain rail placed for the track gauge: its gauge point (the innermost
    /// point within [`GAUGE_HEIGHT_M`] below the top of the head) at
    /// `gauge_m / 2` from the track centre, its top at `z = 0`.
    pub fn plain(profile: Profile, gauge_m: f64) -> Self {
        let (_, z_top) = profile.top_m();
        let u_gauge = gauge_point_m(&profile, z_top - GAUGE_HEIGHT_M);
        Self {
            pieces: vec![RailPiece {
                kind: RailPieceKind::Plain,
                lateral_offset_m: 0.5 * gauge_m - u_gauge,
                vertical_offset_m: -z_top,
                profile,
            }],
        }
    }
}

/// The innermost `u` of the profile at or above height `z_m`.
fn gauge_point_m(p: &Profile, z_m: f64) -> f64 {
    let pts: Vec<(f64, f64)> = p.points().collect();
    let k = pts.iter().position(|q| q.1 >= z_m).unwrap_or(0);
    if k == 0 {
        return pts[0].0;
    }
    // Bisect the crossing on the interval before the first point above z.
    let (mut a, mut b) = (pts[k - 1].0, pts[k].0);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if p.height_m(m).unwrap_or(f64::NEG_INFINITY) >= z_m {
            b = m;
        } else {
            a = m;
        }
    }
    b
}

/// Wheelset position relative to the track.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelsetPose {
    /// Lateral displacement `y` (m), positive to the left.
    pub lateral_m: f64,
    /// Vertical displacement `z` of the axle centre from `r0` above the rail
    /// reference level (m), positive up.
    pub vertical_m: f64,
    /// Roll `φ` (rad), positive lifting the left wheel.
    pub roll_rad: f64,
}

/// A [`WheelsetPose`] with the sine and cosine of its roll.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RolledPose {
    /// Lateral displacement \[m\].
    pub lateral_m: f64,
    /// Vertical displacement \[m\].
    pub vertical_m: f64,
    /// `sin(roll)`.
    pub sin_roll: f64,
    /// `cos(roll)`.
    pub cos_roll: f64,
}

impl RolledPose {
    /// The pose with its roll's sine and cosine.
    pub fn of(pose: &WheelsetPose) -> Self {
        let (sin_roll, cos_roll) = pose.roll_rad.sin_cos();
        Self {
            lateral_m: pose.lateral_m,
            vertical_m: pose.vertical_m,
            sin_roll,
            cos_roll,
        }
    }
}

/// Displacement of a rail (all its pieces) from its nominal position, e.g.
/// from the flexible track under the wheel.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RailDisplacement {
    /// Lateral (m), positive to the left.
    pub lateral_m: f64,
    /// Vertical (m), positive up.
    pub vertical_m: f64,
}

/// One contact point of a wheel with a rail piece. Frames and signs: module
/// docs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactPoint {
    /// Index of the rail piece in its [`RailSide`].
    pub rail_piece: usize,
    /// Lateral position on the wheel profile, from the taping line, positive
    /// to the field side (m).
    pub wheel_y_m: f64,
    /// Lateral position on the rail profile, from the piece's origin, positive
    /// to the field side (m).
    pub rail_y_m: f64,
    /// Lateral position in the track frame (m).
    pub track_y_m: f64,
    /// Contact angle δ (rad), positive with the normal leaning to the track
    /// centre (flange contact).
    pub contact_angle_rad: f64,
    /// Rolling radius of the wheel at the point (m).
    pub rolling_radius_m: f64,
    /// Vertical gap between wheel and rail at the point (m); negative is
    /// penetration.
    pub vertical_gap_m: f64,
    /// This point's gap minus the smallest gap of the wheel (m) (≥ 0).
    pub gap_offset_m: f64,
    /// Wheel curvature in the rolling direction (1/m).
    pub wheel_rolling_curvature_per_m: f64,
    /// Wheel curvature across the track in the contact plane, convex positive
    /// (1/m).
    pub wheel_lateral_curvature_per_m: f64,
    /// Rail curvature across the track, convex positive (1/m); the rail's
    /// curvature along the track is zero (straight track).
    pub rail_lateral_curvature_per_m: f64,
}

impl ContactPoint {
    /// Penetration normal to the contact plane, `max(0, −gap) · cos δ` (m).
    pub fn normal_penetration_m(&self) -> f64 {
        (-self.vertical_gap_m).max(0.0) * self.contact_angle_rad.cos()
    }

    /// Sums of the principal curvatures of wheel and rail (1/m) in the
    /// rolling and the lateral direction, the `A + B` split Hertz needs:
    /// `(1/R_wx + 1/R_rx, 1/R_wy + 1/R_ry)` with the rail straight along the
    /// track. A non-positive lateral sum means conformal contact, beyond
    /// Hertz's assumptions.
    pub fn curvature_sums_per_m(&self) -> (f64, f64) {
        (
            self.wheel_rolling_curvature_per_m,
            self.wheel_lateral_curvature_per_m + self.rail_lateral_curvature_per_m,
        )
    }

    fn lerp_fields(acc: &mut ContactPoint, q: &ContactPoint, w: f64) {
        acc.wheel_y_m += w * q.wheel_y_m;
        acc.rail_y_m += w * q.rail_y_m;
        acc.track_y_m += w * q.track_y_m;
        acc.contact_angle_rad += w * q.contact_angle_rad;
        acc.rolling_radius_m += w * q.rolling_radius_m;
        acc.vertical_gap_m += w * q.vertical_gap_m;
        acc.wheel_rolling_curvature_per_m += w * q.wheel_rolling_curvature_per_m;
        acc.wheel_lateral_curvature_per_m += w * q.wheel_lateral_curvature_per_m;
        acc.rail_lateral_curvature_per_m += w * q.rail_lateral_curvature_per_m;
    }
}

/// The contact points of one wheel, sorted by `wheel_y_m`; fixed capacity so
/// that lookups do not allocate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelContacts {
    count: usize,
    points: [ContactPoint; MAX_POINTS],
    /// The pose was outside the table and was clamped to its edge.
    pub out_of_table: bool,
}

impl WheelContacts {
    /// The points.
    pub fn points(&self) -> &[ContactPoint] {
        &self.points[..self.count]
    }

    /// The point with the smallest gap (the one touching in rigid contact).
    pub fn main(&self) -> Option<&ContactPoint> {
        self.points()
            .iter()
            .min_by(|a, b| a.vertical_gap_m.total_cmp(&b.vertical_gap_m))
    }

    /// Keeps the points within `threshold_m` of the smallest gap, at most
    /// [`MAX_POINTS`] (those with the smallest gaps), sorted by wheel position,
    /// with their gap offsets set.
    fn from_candidates(cands: &mut [ContactPoint], threshold_m: f64) -> Self {
        cands.sort_by(|a, b| a.vertical_gap_m.total_cmp(&b.vertical_gap_m));
        let mut out = WheelContacts::default();
        let Some(first) = cands.first() else {
            return out;
        };
        let g0 = first.vertical_gap_m;
        for c in cands.iter() {
            if out.count == MAX_POINTS || c.vertical_gap_m - g0 > threshold_m {
                break;
            }
            let mut c = *c;
            c.gap_offset_m = c.vertical_gap_m - g0;
            out.points[out.count] = c;
            out.count += 1;
        }
        out.points[..out.count].sort_by(|a, b| a.wheel_y_m.total_cmp(&b.wheel_y_m));
        out
    }
}

/// Failure of the kinematic contact solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// The wheel has no gap minimum over its rail (wheel off the rail head).
    #[error(
        "no contact between the {side:?} wheel and its rail at lateral displacement {lateral_m} m"
    )]
    NoContact {
        /// Which wheel.
        side: Side,
        /// Wheelset lateral displacement (m).
        lateral_m: f64,
    },
    /// No roll within ±0.1 rad brings both wheels into contact.
    #[error(
        "no roll within ±0.1 rad puts both wheels in contact at lateral displacement {lateral_m} m"
    )]
    NoRollSolution {
        /// Wheelset lateral displacement (m).
        lateral_m: f64,
    },
}

/// Wheelset resting in rigid contact on both rails at a lateral displacement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KinematicContact {
    /// Lateral displacement (m).
    pub lateral_displacement_m: f64,
    /// Roll that puts both wheels in contact (rad).
    pub roll_rad: f64,
    /// Vertical displacement of the axle centre (m).
    pub vertical_m: f64,
    /// Points of the left wheel (the touching one has zero gap).
    pub left: WheelContacts,
    /// Points of the right wheel.
    pub right: WheelContacts,
}

impl KinematicContact {
    /// Rolling radius difference `r_left − r_right` of the touching points (m).
    pub fn rolling_radius_difference_m(&self) -> f64 {
        let r = |w: &WheelContacts| w.main().map_or(f64::NAN, |p| p.rolling_radius_m);
        r(&self.left) - r(&self.right)
    }
}

/// A wheel profile on two rail sides: the direct contact search.
#[derive(Debug, Clone)]
pub struct ContactGeometry {
    wheel: Profile,
    dims: WheelsetDimensions,
    left: RailSide,
    right: RailSide,
    /// Wheel profile coordinates of the coarse gap samples and the wheel
    /// heights there, fixed for the geometry.
    samples_m: Vec<(f64, f64)>,
    /// The two sides are mirror images (a plain track: one rail side for
    /// both), so a table's right side is its left side mirrored
    /// ([`Self::table`]).
    mirror_sides: bool,
}

impl ContactGeometry {
    /// Geometry of `wheel` (same profile on both wheels) on the given rail
    /// sides.
    pub fn new(wheel: Profile, left: RailSide, right: RailSide, dims: WheelsetDimensions) -> Self {
        let (lo, hi) = wheel.lateral_range_m();
        let n = ((hi - lo) / SEARCH_STEP_M).ceil() as usize;
        let samples_m = (0..=n)
            .filter_map(|i| {
                let u = lo + (hi - lo) * i as f64 / n as f64;
                wheel.height_m(u).map(|z| (u, z))
            })
            .collect();
        Self {
            wheel,
            dims,
            left,
            right,
            samples_m,
            mirror_sides: false,
        }
    }

    /// Plain track: the same rail profile (inclination applied) on both sides
    /// at the given gauge.
    pub fn plain_track(
        wheel: Profile,
        rail: Profile,
        gauge_m: f64,
        dims: WheelsetDimensions,
    ) -> Self {
        let side = RailSide::plain(rail, gauge_m);
        Self {
            mirror_sides: true,
            ..Self::new(wheel, side.clone(), side, dims)
        }
    }

    /// Wheelset dimensions.
    pub fn dimensions(&self) -> &WheelsetDimensions {
        &self.dims
    }

    /// The rail side under a wheel.
    pub fn rail_side(&self, side: Side) -> &RailSide {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }

    /// The wheel profile.
    pub fn wheel(&self) -> &Profile {
        &self.wheel
    }

    /// Track-frame position `(y, z)` of the wheel surface point at profile
    /// coordinate `u`, with the rail displacement subtracted (the pose
    /// relative to the rail, its roll's sine and cosine computed once);
    /// `None` outside the wheel profile.
    pub fn wheel_point_rolled(&self, side: Side, pose: &RolledPose, u: f64) -> Option<(f64, f64)> {
        let zw = self.wheel.height_m(u)?;
        Some(self.wheel_point_of_height(side, pose, u, zw))
    }

    /// [`Self::wheel_point_rolled`] with the wheel profile's height `zw` at
    /// `u` already looked up (the searches walk the profile's intervals).
    pub(super) fn wheel_point_of_height(
        &self,
        side: Side,
        pose: &RolledPose,
        u: f64,
        zw: f64,
    ) -> (f64, f64) {
        let r0 = self.dims.nominal_rolling_radius_m;
        let yl = side.sign() * (self.dims.taping_line_offset_m() + u);
        let zl = zw - r0;
        let (s, c) = (pose.sin_roll, pose.cos_roll);
        (
            pose.lateral_m + c * yl - s * zl,
            r0 + pose.vertical_m + s * yl + c * zl,
        )
    }

    /// Contact points of one wheel by direct search (no table): the wheelset
    /// in `pose`, its rail displaced by `rail`, points within
    /// `gap_threshold_m` of the smallest gap.
    pub fn wheel_contacts(
        &self,
        side: Side,
        pose: WheelsetPose,
        rail: RailDisplacement,
        gap_threshold_m: f64,
    ) -> WheelContacts {
        let rel = WheelsetPose {
            lateral_m: pose.lateral_m - rail.lateral_m,
            vertical_m: pose.vertical_m - rail.vertical_m,
            roll_rad: pose.roll_rad,
        };
        let mut w = self.search(side, &rel, gap_threshold_m);
        for p in &mut w.points[..w.count] {
            p.track_y_m += rail.lateral_m;
        }
        w
    }

    /// Vertical gap (m) and track-frame lateral position (m) of the wheel
    /// surface point at wheel profile coordinate `wheel_y_m` over rail piece
    /// `rail_piece`, the rails undisplaced; `None` where the point is not over
    /// the piece. An elastic model that needs the whole gap function (e.g. the
    /// interpenetration region of a non-Hertzian patch) samples this.
    pub fn vertical_gap_at(
        &self,
        side: Side,
        pose: WheelsetPose,
        rail_piece: usize,
        wheel_y_m: f64,
    ) -> Option<(f64, f64)> {
        self.vertical_gap_at_rolled(side, &RolledPose::of(&pose), rail_piece, wheel_y_m)
    }

    /// [`Self::vertical_gap_at`] at a pose whose roll's sine and cosine are
    /// computed once for the many gaps of one evaluation.
    pub fn vertical_gap_at_rolled(
        &self,
        side: Side,
        pose: &RolledPose,
        rail_piece: usize,
        wheel_y_m: f64,
    ) -> Option<(f64, f64)> {
        let piece = self.rail_side(side).pieces.get(rail_piece)?;
        let (y, z) = self.wheel_point_rolled(side, pose, wheel_y_m)?;
        let ur = side.sign() * y - piece.lateral_offset_m;
        let zr = piece.profile.height_m(ur)? + piece.vertical_offset_m;
        Some((z - zr, y))
    }

    /// Smallest gap of a wheel at `pose`.
    fn min_gap(&self, side: Side, pose: &WheelsetPose) -> Option<f64> {
        self.search(side, pose, 0.0)
            .main()
            .map(|p| p.vertical_gap_m)
    }

    /// Rigid kinematic contact at lateral displacement `lateral_m` on
    /// undisplaced rails: the roll and vertical position at which both wheels
    /// just touch. Points within `gap_threshold_m` of touching are reported
    /// too (e.g. a flange about to touch).
    pub fn kinematic(
        &self,
        lateral_m: f64,
        gap_threshold_m: f64,
    ) -> Result<KinematicContact, GeometryError> {
        let pose = |roll_rad| WheelsetPose {
            lateral_m,
            vertical_m: 0.0,
            roll_rad,
        };
        // Rolling to the left (φ > 0) lifts the left wheel and lowers the
        // right: f(φ) = g_left − g_right increases monotonically.
        let f = |phi: f64| -> Result<f64, GeometryError> {
            let gl = self
                .min_gap(Side::Left, &pose(phi))
                .ok_or(GeometryError::NoContact {
                    side: Side::Left,
                    lateral_m,
                })?;
            let gr = self
                .min_gap(Side::Right, &pose(phi))
                .ok_or(GeometryError::NoContact {
                    side: Side::Right,
                    lateral_m,
                })?;
            Ok(gl - gr)
        };
        // Bracket from ±5 mrad outwards: at large rolls a wheel sinks deep
        // into its rail and the gap loses its meaning.
        let mut half = 0.005;
        let (mut a, mut b, fa, fb) = loop {
            let (fa, fb) = (f(-half)?, f(half)?);
            if fa <= 0.0 && fb >= 0.0 {
                break (-half, half, fa, fb);
            }
            half *= 2.0;
            if half > 0.1 {
                return Err(GeometryError::NoRollSolution { lateral_m });
            }
        };
        // Regula falsi (Illinois) on a monotonic function: 1e-12 rad.
        let (mut fa, mut fb) = (fa, fb);
        let mut side = 0;
        let mut phi = 0.0;
        for _ in 0..100 {
            phi = (a * fb - b * fa) / (fb - fa);
            let fp = f(phi)?;
            if fp.abs() < 1e-13 || (b - a).abs() < 1e-12 {
                break;
            }
            if fp > 0.0 {
                b = phi;
                fb = fp;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            } else {
                a = phi;
                fa = fp;
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            }
        }
        let gl = self
            .min_gap(Side::Left, &pose(phi))
            .ok_or(GeometryError::NoContact {
                side: Side::Left,
                lateral_m,
            })?;
        let at = WheelsetPose {
            lateral_m,
            vertical_m: -gl,
            roll_rad: phi,
        };
        Ok(KinematicContact {
            lateral_displacement_m: lateral_m,
            roll_rad: phi,
            vertical_m: -gl,
            left: self.search(Side::Left, &at, gap_threshold_m),
            right: self.search(Side::Right, &at, gap_threshold_m),
        })
    }
}

mod search;
pub(crate) use search::golden_section_minimum;
pub use search::{
    fitted_gap_minimum, fitted_gap_minimum_from, gap_minimum, gap_ridge, gap_ridge_sampled,
    sample_place, LastMinima,
};

mod table;
pub use table::{ContactTable, TableGrid, TableSide};

#[cfg(test)]
mod tests;
