//! Wheel and rail cross-section profiles.
//!
//! # Profile coordinates
//!
//! A profile is a curve `z(u)` in its own cross-section frame, in metres:
//!
//! - `u` lateral, positive towards the **field side** (away from the track
//!   centre), for wheels and rails alike, so one profile serves the left and
//!   the right side (the geometry mirrors it for the right side);
//! - `z` vertical, positive **up**.
//!
//! A wheel profile has its origin at the taping line (the nominal rolling
//! circle, 70 mm from the flange back for S1002); `z` is the height of the tread
//! surface above that point, so the rolling radius at `u` is `r0 − z(u)`.
//! A rail profile has its origin at the top of the rail head centre line
//! before any inclination is applied.
//!
//! SIMPACK `.prw`/`.prr` files and CSV files are in millimetres with `z`
//! positive **downwards** (the SIMPACK convention); they are converted on
//! reading.
//!
//! # Published definitions
//!
//! - S1002 (EN 13715, formerly UIC 510-2 annex): eight sections in the
//!   standard's coordinate `S` (mm, positive towards the field side, origin at
//!   the taping line) and `F(S)` (mm, positive downwards): a field-side cone
//!   (A), the tread polynomial (B, degree 8), the flange-root polynomial (C,
//!   degree 7), the arcs D (R13), F (R20), G (R12, the flange tip) and H
//!   (R20.5, the flange back), and the straight flange flank E.
//! - 60E1 (EN 13674-1): a symmetric head of crown radius R300 over 20.456 mm,
//!   R80 out to 52.053 mm, R13 gauge corners, flanks inclined 1:20 and the head
//!   underside 1:2.75 (meeting the centre line 51 mm below the top) with an R3
//!   fillet where the flank ends. Head width 72 mm.

use std::fs;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};

use crate::error::InputError;

/// Whether a profile is a wheel or a rail (decides the named profiles and the
/// meaning of the origin).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileKind {
    /// A wheel profile: origin at the taping line.
    Wheel,
    /// A rail profile: origin at the top of the head centre line.
    Rail,
}

/// A cross-section profile `z(u)` with its local slope and curvature.
///
/// Points are strictly increasing in `u`. Slopes and curvatures come from a
/// local least-squares quadratic fitted over ±[`FIT_HALF_WIDTH_M`] of arc
/// length, so measured profiles with small noise still give usable curvatures
/// for Hertz, and analytic profiles give their exact radii.
#[derive(Debug, Clone)]
pub struct Profile {
    /// `"S1002"`, `"60E1"` or the file the profile was read from.
    pub name: String,
    // The arrays are shared between clones (a turnout's cross sections
    // clone their rails' profiles thousands of times while they are built).
    u_m: std::sync::Arc<[f64]>,
    z_m: std::sync::Arc<[f64]>,
    /// Tangent angle `atan(dz/du)` at each point (rad).
    slope_rad: std::sync::Arc<[f64]>,
    /// The height's interpolant on each interval `[u_i, u_{i+1})`, in one
    /// record so that an evaluation (the hot path of every contact
    /// evaluation) reads one cache line and needs no trigonometry.
    cubics: std::sync::Arc<[Cubic]>,
    /// Signed curvature of the curve `z(u)`, `z'' / (1 + z'²)^1.5` (1/m):
    /// positive where the curve bends upwards (concave seen from above).
    curvature_per_m: std::sync::Arc<[f64]>,
    /// The fitted shape's derivatives at each point, `[z', z'']`: `tan θ`
    /// and `κ (1 + z'²)^1.5`, computed once here for the contact searches
    /// ([`Self::derivatives_at_walking`]), which took a tangent and a square
    /// root at each of their evaluations.
    derivatives: std::sync::Arc<[[f64; 2]]>,
    /// What [`Self::shape_at_walking`] reads of interval `i` besides its
    /// cubic, in one record: the differences it interpolates with, each
    /// the same subtraction as on the arrays above, done once.
    shape: std::sync::Arc<[ShapeInterval]>,
    /// Index of the search for a point's interval (the hot path of every
    /// contact evaluation; a binary search over all points cost a quarter of
    /// a moving-mass run).
    buckets: Buckets,
}

/// `z(u) = c0 + c1 t + c2 t² + c3 t³` with `t = (u − u0) / h` on one
/// interval: the cubic Hermite interpolant of the points' heights and fitted
/// slopes (error O(h⁴) on smooth parts), or the chord where a slope exceeds
/// [`STEEP_SLOPE`] (a cubic would overshoot on a near-vertical flank).
#[derive(Debug, Clone, Copy)]
struct Cubic {
    u0_m: f64,
    inverse_h_per_m: f64,
    c: [f64; 4],
}

impl Cubic {
    fn new(u: [f64; 2], z: [f64; 2], slope_tan: [f64; 2]) -> Self {
        let h = u[1] - u[0];
        let dz = z[1] - z[0];
        let c = if slope_tan[0].abs() > STEEP_SLOPE || slope_tan[1].abs() > STEEP_SLOPE {
            [z[0], dz, 0.0, 0.0]
        } else {
            let (m0, m1) = (h * slope_tan[0], h * slope_tan[1]);
            [z[0], m0, 3.0 * dz - 2.0 * m0 - m1, -2.0 * dz + m0 + m1]
        };
        Self {
            u0_m: u[0],
            inverse_h_per_m: 1.0 / h,
            c,
        }
    }

    #[inline]
    fn eval(&self, u_m: f64) -> f64 {
        let t = (u_m - self.u0_m) * self.inverse_h_per_m;
        let c = &self.c;
        ((c[3] * t + c[2]) * t + c[1]) * t + c[0]
    }
}

/// Interval `[u_i, u_{i+1})` of a profile as [`Profile::shape_at_walking`]
/// interpolates its slope and curvature: `u_{i+1} − u_i`, and the value at
/// `u_i` and its change to `u_{i+1}` of each.
#[derive(Debug, Clone, Copy)]
struct ShapeInterval {
    du_m: f64,
    slope_rad: f64,
    slope_change_rad: f64,
    curvature_per_m: f64,
    curvature_change_per_m: f64,
}

/// Most points [`Profile::interval_walking`] walks before it looks the
/// interval up in the buckets.
const MAX_WALK: usize = 4;

/// Uniform buckets over `u`: `count[k]` is the number of points with
/// `u_i <= b_k = u_0 + k h`, so the points at or left of any `u` in
/// `[b_k, b_{k+1})` number `count[k]` plus those of
/// `u_m[count[k]..count[k + 1]]` at or left of `u`: a search over a few
/// points, and exactly the full search's answer.
#[derive(Debug, Clone)]
struct Buckets {
    u0_m: f64,
    inverse_width_per_m: f64,
    count: std::sync::Arc<[u32]>,
}

impl Buckets {
    /// Twice as many buckets as points: most buckets then hold 0–2 points.
    fn new(u_m: &[f64]) -> Self {
        let n = u_m.len();
        let buckets = 2 * n;
        let (u0, u1) = (u_m[0], u_m[n - 1]);
        let width = (u1 - u0) / buckets as f64;
        let count: Vec<u32> = (0..=buckets)
            .map(|k| u_m.partition_point(|&x| x <= u0 + k as f64 * width) as u32)
            .collect();
        Self {
            u0_m: u0,
            inverse_width_per_m: 1.0 / width,
            count: count.into(),
        }
    }

    /// The number of points `u_i <= u` (as `u_m.partition_point(|x| x <= u)`).
    #[inline]
    fn points_at_or_left_of(&self, u_m: &[f64], u: f64) -> usize {
        let last = self.count.len() - 1;
        let k = (u - self.u0_m) * self.inverse_width_per_m;
        // NaN (which no point is at or left of) and the ends: full search.
        if k.is_nan() || k < 0.0 || k >= last as f64 {
            return u_m.partition_point(|&x| x <= u);
        }
        // Truncation is the floor here (k ≥ 0). The product may round `u`
        // into a neighbouring bucket: starting two points early and scanning
        // forward gives the exact count all the same (the points before are
        // below the bucket's lower boundary, far more than rounding below u).
        let mut c = (self.count[k as usize] as usize).saturating_sub(2);
        while c < u_m.len() && u_m[c] <= u {
            c += 1;
        }
        c
    }
}

/// Half-width in arc length of the local fit that gives slope and curvature.
/// 1 mm: wide enough to average measurement noise of a few µm, narrow enough
/// to resolve the 13 mm gauge-corner radius of the rail.
pub const FIT_HALF_WIDTH_M: f64 = 1.0e-3;

/// Sampling step of generated profiles along their arc length (m).
pub(super) const GENERATED_STEP_M: f64 = 1.0e-4;

/// Slope above which interpolation between two points is linear rather than
/// cubic: on near-vertical flanks a cubic in `u` would overshoot.
const STEEP_SLOPE: f64 = 3.0;

impl Profile {
    /// A profile from points `(u, z)` in metres (frame as in the module docs).
    ///
    /// `source` names the origin of the data for error messages. The points
    /// must be finite and strictly increasing in `u` (or strictly decreasing,
    /// then they are reversed); at least 5 are needed.
    pub fn from_points(
        name: impl Into<String>,
        points: &[(f64, f64)],
        source: &str,
    ) -> Result<Self, InputError> {
        let name = name.into();
        if points.len() < 5 {
            return Err(InputError::new(format!(
                "{source}: profile has {} points, at least 5 are needed",
                points.len()
            )));
        }
        if let Some(i) = points
            .iter()
            .position(|(u, z)| !u.is_finite() || !z.is_finite())
        {
            return Err(InputError::new(format!(
                "{source}: point {} is not finite",
                i + 1
            )));
        }
        let mut pts = points.to_vec();
        if pts[1].0 < pts[0].0 {
            pts.reverse();
        }
        if let Some(i) = pts.windows(2).position(|w| w[1].0 <= w[0].0) {
            return Err(InputError::new(format!(
                "{source}: lateral coordinate not strictly monotonic at point {} ({} mm after {} mm)",
                i + 2,
                pts[i + 1].0 * 1e3,
                pts[i].0 * 1e3
            )));
        }
        let u_m: Vec<f64> = pts.iter().map(|p| p.0).collect();
        let z_m: Vec<f64> = pts.iter().map(|p| p.1).collect();
        let (slope_rad, curvature_per_m) = local_fit(&u_m, &z_m);
        let slope_tan: Vec<f64> = slope_rad.iter().map(|a| a.tan()).collect();
        let cubics: Vec<Cubic> = (0..u_m.len() - 1)
            .map(|i| {
                Cubic::new(
                    [u_m[i], u_m[i + 1]],
                    [z_m[i], z_m[i + 1]],
                    [slope_tan[i], slope_tan[i + 1]],
                )
            })
            .collect();
        let derivatives: Vec<[f64; 2]> = slope_tan
            .iter()
            .zip(&curvature_per_m)
            .map(|(&t, &kappa)| {
                let q = 1.0 + t * t;
                [t, kappa * q * q.sqrt()]
            })
            .collect();
        let shape: Vec<ShapeInterval> = (0..u_m.len() - 1)
            .map(|i| ShapeInterval {
                du_m: u_m[i + 1] - u_m[i],
                slope_rad: slope_rad[i],
                slope_change_rad: slope_rad[i + 1] - slope_rad[i],
                curvature_per_m: curvature_per_m[i],
                curvature_change_per_m: curvature_per_m[i + 1] - curvature_per_m[i],
            })
            .collect();
        let buckets = Buckets::new(&u_m);
        Ok(Self {
            name,
            buckets,
            shape: shape.into(),
            u_m: u_m.into(),
            z_m: z_m.into(),
            slope_rad: slope_rad.into(),
            cubics: cubics.into(),
            curvature_per_m: curvature_per_m.into(),
            derivatives: derivatives.into(),
        })
    }

    /// Named profile (`"S1002"` for wheels, `"60E1"` or `"UIC60"` for rails,
    /// case-insensitive) or a profile file (`.prw`, `.prr`, `.csv`).
    pub fn named_or_file(spec: &str, kind: ProfileKind) -> Result<Self, InputError> {
        match (kind, spec.to_ascii_uppercase().as_str()) {
            (ProfileKind::Wheel, "S1002") => Ok(s1002()),
            (ProfileKind::Rail, "60E1" | "UIC60") => Ok(rail_60e1()),
            _ => Self::read(Path::new(spec)),
        }
    }

    /// Reads a SIMPACK `.prw`/`.prr` profile or a two-column CSV (`.csv`,
    /// `.txt`) in millimetres, `z` positive downwards.
    pub fn read(path: &Path) -> Result<Self, InputError> {
        let shown = path.display().to_string();
        let text = fs::read_to_string(path)
            .map_err(|e| InputError::new(format!("{shown}: cannot read profile: {e}")))?;
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "prw" | "prr" => parse_simpack(&text, &shown),
            "csv" | "txt" => parse_csv(&text, &shown),
            _ => Err(InputError::new(format!(
                "{shown}: unknown profile format (expected .prw, .prr, .csv or a name: S1002, 60E1)"
            ))),
        }
    }

    /// This profile rotated by a rail inclination `1:n` (`inclination_rad` =
    /// atan(1/n)), the head canted towards the track centre (the gauge side,
    /// negative `u`), about the profile origin. An input error if the rotated
    /// profile is no longer a function of `u` (a flank turned past vertical).
    pub fn try_inclined(&self, inclination_rad: f64) -> Result<Self, InputError> {
        let (s, c) = inclination_rad.sin_cos();
        // Canting towards the gauge side moves the top of the rail towards −u:
        // a counter-clockwise rotation in the (u, z) plane.
        let pts: Vec<(f64, f64)> = self
            .u_m
            .iter()
            .zip(self.z_m.iter())
            .map(|(&u, &z)| (u * c - z * s, u * s + z * c))
            .collect();
        let name = if inclination_rad != 0.0 {
            format!(
                "{} inclined 1:{:.0}",
                self.name,
                1.0 / inclination_rad.tan()
            )
        } else {
            self.name.clone()
        };
        let source = format!("{} at inclination {inclination_rad} rad", self.name);
        Profile::from_points(name, &pts, &source)
    }

    /// [`Self::try_inclined`] for the generated rail profiles, whose 1:20
    /// flanks stay monotonic for any inclination below 1:20.
    ///
    /// # Panics
    /// If the inclined profile is not monotonic in `u`; use
    /// [`Self::try_inclined`] for profiles from files.
    pub fn inclined(&self, inclination_rad: f64) -> Self {
        self.try_inclined(inclination_rad)
            .expect("inclination keeps the profile monotonic")
    }

    /// Profile points `(u, z)` (m).
    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.u_m.iter().copied().zip(self.z_m.iter().copied())
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.u_m.len()
    }

    /// Whether the profile has no points (never true for a constructed one).
    pub fn is_empty(&self) -> bool {
        self.u_m.is_empty()
    }

    /// Whether `other` is a clone of this profile (its arrays shared, not
    /// copied): then every evaluation of the two gives the same values, bit
    /// for bit. A turnout's stock and wing rails are clones of one rail.
    pub fn shares_points(&self, other: &Profile) -> bool {
        use std::sync::Arc;
        Arc::ptr_eq(&self.u_m, &other.u_m)
            && Arc::ptr_eq(&self.z_m, &other.z_m)
            && Arc::ptr_eq(&self.slope_rad, &other.slope_rad)
            && Arc::ptr_eq(&self.cubics, &other.cubics)
            && Arc::ptr_eq(&self.curvature_per_m, &other.curvature_per_m)
            && Arc::ptr_eq(&self.derivatives, &other.derivatives)
            && Arc::ptr_eq(&self.shape, &other.shape)
    }

    /// Lateral extent `(u_min, u_max)` (m).
    pub fn lateral_range_m(&self) -> (f64, f64) {
        (self.u_m[0], self.u_m[self.u_m.len() - 1])
    }

    /// Highest point `(u, z)` of the profile (m).
    pub fn top_m(&self) -> (f64, f64) {
        self.points().fold(
            (0.0, f64::NEG_INFINITY),
            |a, p| if p.1 > a.1 { p } else { a },
        )
    }

    /// The interval index `i` with `u_i <= u < u_{i+1}`, clamped to the ends.
    fn interval(&self, u_m: f64) -> usize {
        let n = self.u_m.len();
        let i = self.buckets.points_at_or_left_of(&self.u_m, u_m);
        i.clamp(1, n - 1) - 1
    }

    /// Height `z(u)` (m); `None` outside the profile's lateral range.
    pub fn height_m(&self, u_m: f64) -> Option<f64> {
        let (lo, hi) = self.lateral_range_m();
        if !(lo..=hi).contains(&u_m) {
            return None;
        }
        Some(self.cubics[self.interval(u_m)].eval(u_m))
    }

    /// [`Self::height_m`] for a sweep of nearby `u` (a contact search's
    /// samples along the wheel): `cursor` holds the number of points at or
    /// left of the previous `u` ([`usize::MAX`] before the first), and the
    /// count for this `u` is found by walking from there, a step or two
    /// instead of a bucket lookup. The count, and so the height, is the one
    /// [`Self::height_m`] finds, bit for bit.
    #[inline]
    pub fn height_m_walking(&self, u_m: f64, cursor: &mut usize) -> Option<f64> {
        let (lo, hi) = self.lateral_range_m();
        if !(lo..=hi).contains(&u_m) {
            return None;
        }
        Some(self.cubics[self.interval_walking(u_m, cursor)].eval(u_m))
    }

    /// [`Self::height_m_walking`] for a sweep of increasing `u` (the
    /// direct search's samples along the wheel map to increasing rail
    /// coordinates): from a `cursor` at or left of `u` the count is found by
    /// walking forward only, however far, without [`MAX_WALK`]'s bound and
    /// its bucket lookup; any other cursor takes [`Self::height_m_walking`].
    /// The count, and so the height, is the one [`Self::height_m`] finds,
    /// bit for bit.
    #[inline]
    pub fn height_m_ascending(&self, u_m: f64, cursor: &mut usize) -> Option<f64> {
        let u = &self.u_m;
        let n = u.len();
        let c = *cursor;
        if c == 0 || c > n || u[c - 1] > u_m {
            return self.height_m_walking(u_m, cursor);
        }
        if u_m > u[n - 1] {
            return None;
        }
        let mut c = c;
        while c < n && u[c] <= u_m {
            c += 1;
        }
        *cursor = c;
        Some(self.cubics[c.clamp(1, n - 1) - 1].eval(u_m))
    }

    /// [`Self::height_m`] at each of `u_m` into `out` (NaN where it is
    /// `None`: outside the lateral range, or `u` NaN), for a sweep of
    /// abscissae that mostly increase (the direct search's samples along
    /// the wheel): each interval is walked from the previous one's, in
    /// either direction, the first looked up in the buckets. The count of
    /// points at or left of `u`, and so the interval and the height, is the
    /// one [`Self::height_m`] finds, bit for bit. One tight loop over the
    /// sweep, without the per-call checks of [`Self::height_m_ascending`]:
    /// the contact tables' search spends most of its time here.
    pub fn heights_into(&self, u_m: &[f64], out: &mut [f64]) {
        assert_eq!(u_m.len(), out.len(), "a height for each abscissa");
        let u = &self.u_m[..];
        let n = u.len();
        let cubics = &self.cubics[..n - 1];
        let (lo, hi) = (u[0], u[n - 1]);
        // The count of points at or left of the previous in-range
        // abscissa; `usize::MAX` before the first.
        let mut c = usize::MAX;
        for (&x, o) in u_m.iter().zip(out.iter_mut()) {
            if !(x >= lo && x <= hi) {
                *o = f64::NAN;
                continue;
            }
            if c == usize::MAX {
                c = self.buckets.points_at_or_left_of(u, x);
            } else {
                // `1 <= c <= n` here (x ≥ u[0]); the count is right when
                // `u[c − 1] <= x < u[c]` (or `c == n`).
                while c < n && u[c] <= x {
                    c += 1;
                }
                while u[c - 1] > x {
                    c -= 1;
                }
            }
            *o = cubics[c.clamp(1, n - 1) - 1].eval(x);
        }
    }

    /// [`Self::interval`] found by walking from `cursor` (the number of
    /// points at or left of the previous `u`, [`usize::MAX`] before the
    /// first), which it updates: the same interval, in a step or two for a
    /// `u` near the previous one. A `u` more than [`MAX_WALK`] points away
    /// (a search's jump of millimetres: the patch's curvature fit, a new
    /// seed) is looked up in the buckets instead, which cost about as much
    /// as a walk of a few points.
    #[inline]
    fn interval_walking(&self, u_m: f64, cursor: &mut usize) -> usize {
        let u = &self.u_m;
        let n = u.len();
        let mut c = *cursor;
        let mut found = false;
        if c <= n {
            // The count `c` is right when `u[c - 1] <= u_m < u[c]`.
            for _ in 0..=MAX_WALK {
                if c < n && u[c] <= u_m {
                    c += 1;
                } else if c > 0 && u[c - 1] > u_m {
                    c -= 1;
                } else {
                    found = true;
                    break;
                }
            }
        }
        if !found {
            c = self.buckets.points_at_or_left_of(u, u_m);
        }
        *cursor = c;
        c.clamp(1, n - 1) - 1
    }

    /// Height, tangent angle and curvature at `u`, `[z (m), atan(dz/du)
    /// (rad), curvature (1/m)]`: [`Self::height_m`], [`Self::slope_rad`] and
    /// [`Self::curvature_per_m`] with one search for the interval; `None`
    /// outside the lateral range.
    pub fn shape_at(&self, u_m: f64) -> Option<[f64; 3]> {
        let mut cursor = usize::MAX;
        self.shape_at_walking(u_m, &mut cursor)
    }

    /// [`Self::shape_at`] for a sequence of nearby `u` (a search's steps
    /// along the profile), the interval found by walking from the
    /// previous one's (`cursor`, as in [`Self::height_m_walking`]): the
    /// same interval, and so the same values bit for bit, without the
    /// bucket lookup. The slope and curvature are interpolated as
    /// [`Self::slope_rad`] does, `v_i + t (v_{i+1} − v_i)` with `t = (u −
    /// u_i) / (u_{i+1} − u_i)`, from the interval's [`ShapeInterval`] (the
    /// same differences, computed once: the same bits, from one record
    /// instead of three arrays).
    #[inline]
    pub fn shape_at_walking(&self, u_m: f64, cursor: &mut usize) -> Option<[f64; 3]> {
        let (lo, hi) = self.lateral_range_m();
        if !(lo..=hi).contains(&u_m) {
            return None;
        }
        let i = self.interval_walking(u_m, cursor);
        let cubic = &self.cubics[i];
        let shape = &self.shape[i];
        // `cubic.u0_m` is `u_i` (`Cubic::new`).
        let t = ((u_m - cubic.u0_m) / shape.du_m).clamp(0.0, 1.0);
        Some([
            cubic.eval(u_m),
            shape.slope_rad + t * shape.slope_change_rad,
            shape.curvature_per_m + t * shape.curvature_change_per_m,
        ])
    }

    /// Height and the fitted shape's first two derivatives at `u`, `[z (m),
    /// z', z'' (1/m)]`: the interpolant's height ([`Self::height_m`], the
    /// same bits) and, interpolated linearly between the points, `z' = tan θ`
    /// and `z'' = κ (1 + z'²)^1.5` of the local fits at the points (the
    /// tangent and curvature of [`Self::shape_at`], turned into derivatives
    /// at the points rather than at each `u`: no trigonometry here). The
    /// turnout's blended heads' gap derivatives
    /// (`along_track::BlendedHead::gap_derivatives`; plain track's,
    /// `ContactGeometry::gap_derivatives`, take `tan` of [`Self::shape_at`]'s
    /// angle); the interval walked from `cursor` as in
    /// [`Self::height_m_walking`]. `None` outside the lateral range.
    #[inline]
    pub fn derivatives_at_walking(&self, u_m: f64, cursor: &mut usize) -> Option<[f64; 3]> {
        let (lo, hi) = self.lateral_range_m();
        if !(lo..=hi).contains(&u_m) {
            return None;
        }
        let i = self.interval_walking(u_m, cursor);
        let cubic = &self.cubics[i];
        let t = ((u_m - cubic.u0_m) * cubic.inverse_h_per_m).clamp(0.0, 1.0);
        let (a, b) = (self.derivatives[i], self.derivatives[i + 1]);
        Some([
            cubic.eval(u_m),
            a[0] + t * (b[0] - a[0]),
            a[1] + t * (b[1] - a[1]),
        ])
    }

    /// Tangent angle `atan(dz/du)` at `u` (rad), interpolated between points.
    pub fn slope_rad(&self, u_m: f64) -> f64 {
        self.lerp(&self.slope_rad, u_m)
    }

    /// Signed curvature of `z(u)` at `u` (1/m) (positive bending upwards).
    pub fn curvature_per_m(&self, u_m: f64) -> f64 {
        self.lerp(&self.curvature_per_m, u_m)
    }

    fn lerp(&self, v: &[f64], u_m: f64) -> f64 {
        let i = self.interval(u_m);
        let t = ((u_m - self.u_m[i]) / (self.u_m[i + 1] - self.u_m[i])).clamp(0.0, 1.0);
        v[i] + t * (v[i + 1] - v[i])
    }
}

/// Slope angle and curvature at every point from a quadratic fitted by least
/// squares in a frame aligned with the local chord.
fn local_fit(u: &[f64], z: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = u.len();
    let mut arc = vec![0.0; n];
    for i in 1..n {
        arc[i] = arc[i - 1] + (u[i] - u[i - 1]).hypot(z[i] - z[i - 1]);
    }
    let mut slope = vec![0.0; n];
    let mut curv = vec![0.0; n];
    for i in 0..n {
        let mut lo = i;
        while lo > 0 && (arc[i] - arc[lo - 1] <= FIT_HALF_WIDTH_M || i - lo < 2) {
            lo -= 1;
        }
        let mut hi = i;
        while hi + 1 < n && (arc[hi + 1] - arc[i] <= FIT_HALF_WIDTH_M || hi - i < 2) {
            hi += 1;
        }
        let chord = (z[hi] - z[lo]).atan2(u[hi] - u[lo]);
        let (s, c) = chord.sin_cos();
        // Normal equations of η = a + b ξ + c2 ξ² in the chord frame centred at i.
        let mut m = [[0.0f64; 3]; 3];
        let mut r = [0.0f64; 3];
        for j in lo..=hi {
            let du = u[j] - u[i];
            let dz = z[j] - z[i];
            let xi = du * c + dz * s;
            let eta = -du * s + dz * c;
            let basis = [1.0, xi, xi * xi];
            for a in 0..3 {
                for b in 0..3 {
                    m[a][b] += basis[a] * basis[b];
                }
                r[a] += basis[a] * eta;
            }
        }
        // The normal matrix is symmetric, so nalgebra's column-major reading
        // of the rows is the matrix itself.
        let solution = Matrix3::from(m).lu().solve(&Vector3::from(r));
        let (b, c2) = match solution {
            Some(x) if x.iter().all(|v| v.is_finite()) => (x[1], x[2]),
            _ => (0.0, 0.0),
        };
        slope[i] = chord + b.atan();
        curv[i] = 2.0 * c2 / (1.0 + b * b).powf(1.5);
    }
    (slope, curv)
}

mod read;
mod standard;

use read::{parse_csv, parse_simpack};
pub use standard::{rail_60e1, s1002, s1002_f_mm};

#[cfg(test)]
mod tests;
