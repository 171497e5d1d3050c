//! The contact search: the direct search over the wheel's samples (for the
//! table's nodes and the kinematic solution) and the search from seeds
//! near the minima (the table's points at a run's pose), both ending at the
//! gap's minima on the profiles themselves.

use super::*;

/// Working arrays of the direct search ([`ContactGeometry::search_rolled_with`]),
/// one per sample of the wheel.
#[derive(Debug, Default)]
pub(super) struct SearchScratch {
    rail_u_m: Vec<f64>,
    gap_m: Vec<f64>,
}

/// The minimum of a gap along the wheel nearest to `u0` downhill: `f(u)` is
/// the gap and its first two derivatives (`None` off the profiles).
/// Newton's steps on `g' = 0` where the gap is convex, else steps downhill;
/// no step longer than the direct search's sampling step
/// ([`SEARCH_STEP_M`]), finer than any minimum is wide, so that none is
/// stepped over, until a sign change of `g'` brackets a minimum; inside the
/// bracket a Newton step that leaves it is replaced by bisection. The
/// result is the place of a true local minimum (`g'` changes from negative
/// to positive there) within [`MINIMUM_TOLERANCE_M`]; `None` when the
/// descent leaves the profiles or does not converge. The gap there is not
/// evaluated: the caller evaluates the point's properties at the place
/// anyway ([`ContactGeometry::point_at`], `None` off the profiles), so the
/// last step, shorter than the tolerance, is taken without an evaluation
/// of its own (on the straight moving-mass run the search's instructions
/// 94 → 77 million, the same places). Counted there (2026-12-18, before
/// that last evaluation was saved): 7.3 evaluations from a table's seed,
/// 3.3 from the wheel's last minimum.
pub fn gap_minimum(mut f: impl FnMut(f64) -> Option<[f64; 3]>, u0: f64) -> Option<f64> {
    const MAX_ITERATIONS: usize = 100;
    let (mut u, mut d) = (u0, f(u0)?);
    // g' < 0 at `lo`, > 0 at `hi`.
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for _ in 0..MAX_ITERATIONS {
        if d[1] < 0.0 {
            lo = u;
        } else if d[1] > 0.0 {
            hi = u;
        } else {
            return (d[2] >= 0.0).then_some(u);
        }
        let bracketed = lo.is_finite() && hi.is_finite();
        if bracketed && hi - lo <= MINIMUM_TOLERANCE_M {
            return Some(u);
        }
        let downhill = -d[1].signum();
        let newton = -d[1] / d[2];
        let mut step = if d[2] > 0.0 && newton.abs() <= SEARCH_STEP_M {
            newton
        } else {
            downhill * SEARCH_STEP_M
        };
        if bracketed && !(lo < u + step && u + step < hi) {
            step = 0.5 * (lo + hi) - u;
        }
        if step.abs() <= MINIMUM_TOLERANCE_M {
            return Some(u + step);
        }
        (u, d) = step_on_profiles(&mut f, u, step)?;
    }
    None
}

/// The place `u + step` and `f` there, the step halved while it leaves
/// the profiles (`f` is `None`) and is longer than
/// [`MINIMUM_TOLERANCE_M`]; `None` when no such step is left.
fn step_on_profiles(
    f: &mut impl FnMut(f64) -> Option<[f64; 3]>,
    u: f64,
    mut step: f64,
) -> Option<(f64, [f64; 3])> {
    while step.abs() > MINIMUM_TOLERANCE_M {
        if let Some(e) = f(u + step) {
            return Some((u + step, e));
        }
        step *= 0.5;
    }
    None
}

/// A profile's `z'` and `z''` from its fitted tangent angle and curvature
/// ([`crate::contact::profile::Profile::shape_at`]): `z' = tan θ`, `z'' =
/// κ (1 + z'²)^(3/2)`, the power as a product with a square root (`powf`
/// was a sixth of a moving-mass run).
#[inline]
pub(crate) fn height_derivatives(slope_rad: f64, curvature_per_m: f64) -> (f64, f64) {
    let t = slope_rad.tan();
    let q = 1.0 + t * t;
    (t, curvature_per_m * q * q.sqrt())
}

/// [`gap_minimum`] for the turnout's blended heads, whose `g'` and `g''` are
/// those of [`crate::contact::profile::Profile::derivatives_at_walking`]:
/// the minimum of a gap along the wheel nearest to `u0` downhill: `f(u)` is
/// the gap and its first two derivatives (`None` off the profiles).
/// Newton's steps on `g' = 0` where the gap is convex, else steps downhill;
/// no step longer than the direct search's sampling step
/// ([`SEARCH_STEP_M`]), finer than any minimum is wide, so that none is
/// stepped over, until a sign change of `g'` brackets a minimum; inside the
/// bracket, steps of false position on `g'` (the Illinois variant: the
/// end kept twice has its `g'` halved), bisection where one would leave
/// it. Not Newton's there: the fitted shapes' `g'` and `g''` are each
/// interpolated linearly between the profiles' points
/// ([`crate::contact::profile::Profile::derivatives_at_walking`]), so
/// `g''` is not the slope of `g'` and Newton's steps overshoot by some
/// tens of per cent, converging only linearly: on the trailing turnout's
/// approach (s = 113.1 m) they crossed the minimum a hundred times and the
/// search gave up. `g'` is piecewise linear, and false position on it
/// lands within an interval in a step or two. The result is a true local
/// minimum (`g'` changes from negative to positive there) placed within
/// [`MINIMUM_TOLERANCE_M`], with its gap; `None` when the descent leaves
/// the profiles or does not converge. Counted on the coupled paper
/// turnout's approach (2026-12-18, before its last evaluation was saved,
/// one fewer now): 4–5 evaluations from a seed 0.05 mm from its minimum,
/// 7 from 0.27 mm, 10–12 from 1.4–1.8 mm (the steps of at most
/// [`SEARCH_STEP_M`]), 2.4 on average from the previous step's minimum.
pub fn fitted_gap_minimum(
    mut f: impl FnMut(f64) -> Option<[f64; 3]>,
    u0: f64,
) -> Option<(f64, f64)> {
    let d0 = f(u0)?;
    fitted_gap_minimum_from(f, u0, d0)
}

/// [`fitted_gap_minimum`] with `d0 = f(u0)` evaluated already (a caller that
/// looked at the slope there before deciding to descend).
pub fn fitted_gap_minimum_from(
    mut f: impl FnMut(f64) -> Option<[f64; 3]>,
    u0: f64,
    d0: [f64; 3],
) -> Option<(f64, f64)> {
    const MAX_ITERATIONS: usize = 100;
    let (mut u, mut d) = (u0, d0);
    // g' < 0 at `lo`, > 0 at `hi` (the values kept for false position).
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut slope_lo, mut slope_hi) = (0.0, 0.0);
    // Which end the previous step moved (-1 lo, 1 hi).
    let mut moved = 0;
    for _ in 0..MAX_ITERATIONS {
        if d[1] < 0.0 {
            if moved == -1 {
                slope_hi *= 0.5;
            }
            (lo, slope_lo, moved) = (u, d[1], -1);
        } else if d[1] > 0.0 {
            if moved == 1 {
                slope_lo *= 0.5;
            }
            (hi, slope_hi, moved) = (u, d[1], 1);
        } else {
            return (d[2] >= 0.0).then_some((u, d[0]));
        }
        let bracketed = lo.is_finite() && hi.is_finite();
        if bracketed && hi - lo <= MINIMUM_TOLERANCE_M {
            // A minimum of the fitted shapes' gap whose fitted curvature is
            // convex there (as where `g'` is exactly zero): the lerped `g''`
            // can be negative where the lerped `g'` turns upwards, a place
            // no Hertz patch fits (its curvature sum across is negative).
            return (d[2] >= 0.0).then_some((u, d[0]));
        }
        let mut step = if bracketed {
            let x = lo - slope_lo * (hi - lo) / (slope_hi - slope_lo);
            if lo < x && x < hi {
                x - u
            } else {
                0.5 * (lo + hi) - u
            }
        } else {
            let newton = -d[1] / d[2];
            if d[2] > 0.0 && newton.abs() <= SEARCH_STEP_M {
                newton
            } else {
                -d[1].signum() * SEARCH_STEP_M
            }
        };
        if bracketed && !(lo < u + step && u + step < hi) {
            step = 0.5 * (lo + hi) - u;
        }
        if step.abs() <= MINIMUM_TOLERANCE_M {
            // `u` is within the tolerance of the minimum: its place and gap
            // (the gap at `u + step` differs by `g' step`, under 1e-17 m),
            // without evaluating there (a descent from the minimum's own
            // neighbourhood took two evaluations, now one).
            return (d[2] >= 0.0).then_some((u, d[0]));
        }
        (u, d) = step_on_profiles(&mut f, u, step)?;
    }
    None
}

/// The saddle of a gap between two of its minima `u_a < u_b` along the
/// wheel ([`gap_minimum`]'s, of the same `f`: the gap and its first two
/// derivatives, `None` off the profiles): the gap at the highest maximum
/// between them, where `g'` changes from positive to negative, the other
/// kind of place where the fitted tangents are parallel. `g'` is taken
/// positive just after `u_a` and negative just before `u_b` (minima) and
/// sampled at `samples − 1` points between; each sign change from positive
/// to negative is refined (Newton's steps on `g' = 0` inside the bracket,
/// bisection where one leaves it) to within [`MINIMUM_TOLERANCE_M`]. A
/// minimum that dies meets its maximum: the two places coincide, and the
/// saddle goes to the minimum's gap, continuously. `+∞` where `f` is
/// undefined between the two.
pub fn gap_ridge(
    f: impl FnMut(f64) -> Option<[f64; 3]>,
    u_a: f64,
    u_b: f64,
    samples: usize,
) -> f64 {
    gap_ridge_sampled(f, u_a, u_b, samples, None)
}

/// The `k`-th of `samples` equal intervals' ends from `u_a` to `u_b`,
/// `u_a + (u_b − u_a) k / samples`: the places the searches between two
/// points sample ([`gap_ridge_sampled`] and the turnout's search for the
/// minima between its points, whose slopes the saddle search takes: one
/// expression, so the same places to the bit).
#[inline]
pub fn sample_place(u_a: f64, u_b: f64, k: usize, samples: usize) -> f64 {
    u_a + (u_b - u_a) * k as f64 / samples as f64
}

/// [`gap_ridge`] with `g'` at its `samples − 1` places between `u_a` and
/// `u_b` (`u_a + (u_b − u_a) k / samples`, `k = 1 … samples − 1`) already
/// taken, `slopes[k − 1]` (`None`: taken here): the turnout's search for
/// the minima between two points samples the same places first
/// (`along_track::HeadSamples`). The same result, bit for bit, as
/// [`gap_ridge`] evaluating `f` there, when the slopes are `f`'s.
pub fn gap_ridge_sampled(
    mut f: impl FnMut(f64) -> Option<[f64; 3]>,
    u_a: f64,
    u_b: f64,
    samples: usize,
    slopes: Option<&[f64]>,
) -> f64 {
    const MAX_ITERATIONS: usize = 60;
    let at = |k: usize| sample_place(u_a, u_b, k, samples);
    let mut ridge = f64::NEG_INFINITY;
    // The bracket's left end, where g' > 0 (just after the minimum `u_a`).
    let mut rising = Some(u_a);
    for k in 1..=samples {
        let (u, slope) = if k == samples {
            (u_b, -1.0)
        } else {
            let u = at(k);
            match slopes {
                Some(s) => (u, s[k - 1]),
                None => match f(u) {
                    Some(d) => (u, d[1]),
                    None => return f64::INFINITY,
                },
            }
        };
        if slope > 0.0 {
            rising = Some(u);
            continue;
        }
        let Some(mut lo) = rising.take() else {
            continue;
        };
        // A maximum in (lo, u]: g' > 0 at `lo`, ≤ 0 at `hi`.
        let mut hi = u;
        let mut x = 0.5 * (lo + hi);
        let mut gap = f64::NEG_INFINITY;
        for _ in 0..MAX_ITERATIONS {
            let Some(d) = f(x) else {
                return f64::INFINITY;
            };
            gap = d[0];
            if d[1] > 0.0 {
                lo = x;
            } else {
                hi = x;
            }
            if hi - lo <= MINIMUM_TOLERANCE_M || d[1] == 0.0 {
                break;
            }
            let step = -d[1] / d[2];
            if d[2] < 0.0 && lo < x + step && x + step < hi {
                // Within the tolerance of the maximum: its gap is this one's
                // to `g' step`, under 1e-15 m.
                if step.abs() <= MINIMUM_TOLERANCE_M {
                    break;
                }
                x += step;
            } else {
                x = 0.5 * (lo + hi);
            }
        }
        ridge = ridge.max(gap);
    }
    ridge
}

/// The minimum of `f` on `[a, b]` by golden-section search: the middle of
/// the bracket after `iterations` steps, each shrinking it by 0.618.
pub(crate) fn golden_section_minimum(
    f: impl Fn(f64) -> f64,
    a: f64,
    b: f64,
    iterations: usize,
) -> f64 {
    let inv_phi = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (a, b);
    let mut c = b - inv_phi * (b - a);
    let mut d = a + inv_phi * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..iterations {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - inv_phi * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + inv_phi * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}

impl ContactGeometry {
    /// All contact points of a wheel in the given pose (rail displacement
    /// already subtracted from the pose) within `gap_window_m` of the smallest
    /// gap.
    pub(super) fn search(
        &self,
        side: Side,
        pose: &WheelsetPose,
        gap_window_m: f64,
    ) -> WheelContacts {
        let samples = self.rolled_samples(side, pose.roll_rad, pose.vertical_m);
        self.search_rolled(side, pose, &samples, gap_window_m)
    }

    /// The wheel's samples at one roll and vertical displacement: for each
    /// sample `u`, `[u, cos φ y_l, sin φ z_l, r0 + z + sin φ y_l + cos φ
    /// z_l]`, the terms of [`Self::wheel_point_of_height`] that do not
    /// depend on the lateral displacement, computed once for a column of
    /// table nodes (one roll, every lateral displacement).
    pub(super) fn rolled_samples(
        &self,
        side: Side,
        roll_rad: f64,
        vertical_m: f64,
    ) -> Vec<[f64; 4]> {
        let (r0, b) = (
            self.dims.nominal_rolling_radius_m,
            self.dims.taping_line_offset_m(),
        );
        let (sp, cp) = roll_rad.sin_cos();
        self.samples_m
            .iter()
            .map(|&(u, zw)| {
                let yl = side.sign() * (b + u);
                let zl = zw - r0;
                [u, cp * yl, sp * zl, r0 + vertical_m + sp * yl + cp * zl]
            })
            .collect()
    }

    /// [`Self::search`] with the wheel's samples at the pose's roll and
    /// vertical displacement ([`Self::rolled_samples`]): the gap at every
    /// sample, and each of its local minima refined. The wheel point is
    /// `wheel_point_of_height`'s, `y = (lateral + cos φ y_l) − sin φ z_l`
    /// summed in the same order, so the gaps are the same bits.
    pub(super) fn search_rolled(
        &self,
        side: Side,
        pose: &WheelsetPose,
        samples: &[[f64; 4]],
        gap_window_m: f64,
    ) -> WheelContacts {
        self.search_rolled_with(
            side,
            pose,
            samples,
            gap_window_m,
            &mut SearchScratch::default(),
        )
    }

    /// [`Self::search_rolled`] with its working arrays in `scratch` (a
    /// table's rows reuse one). Per rail piece: the rail coordinate of
    /// every sample, their heights in one sweep
    /// ([`Profile::heights_into`]), the gaps, then the sampled gap's local
    /// minima, each refined. The arithmetic of each gap is the one sample
    /// by sample of before (`((lateral + cos φ y_l) − sin φ z_l)`, the rail
    /// height of the same interval, NaN off the profiles), so the minima
    /// and the points are the same bits.
    pub(super) fn search_rolled_with(
        &self,
        side: Side,
        pose: &WheelsetPose,
        samples: &[[f64; 4]],
        gap_window_m: f64,
        scratch: &mut SearchScratch,
    ) -> WheelContacts {
        const CAP: usize = 16;
        let mut cands = [ContactPoint::default(); CAP];
        let mut n = 0;
        let lateral = pose.lateral_m;
        let sign = side.sign();
        let m = samples.len();
        scratch.rail_u_m.resize(m, 0.0);
        scratch.gap_m.resize(m, 0.0);
        for k in 0..self.rail_side(side).pieces.len() {
            let piece = &self.rail_side(side).pieces[k];
            for (ur, s) in scratch.rail_u_m.iter_mut().zip(samples) {
                let y = lateral + s[1] - s[2];
                *ur = sign * y - piece.lateral_offset_m;
            }
            // The samples whose rail coordinate is on the rail's profile:
            // where the coordinates increase along the wheel (they do,
            // unless the roll tips a steep flange back), the contiguous run
            // between the profile's ends; the samples outside it have no
            // gap (NaN before), so no minimum is left out. Otherwise all.
            let ur = &scratch.rail_u_m[..];
            let (lo, hi) = piece.profile.lateral_range_m();
            let (first, end) = if ur.windows(2).all(|w| w[0] <= w[1]) {
                (
                    ur.partition_point(|&x| x < lo),
                    ur.partition_point(|&x| x <= hi),
                )
            } else {
                (0, m)
            };
            if end < first + 3 {
                continue;
            }
            let gaps = &mut scratch.gap_m[first..end];
            piece.profile.heights_into(&ur[first..end], gaps);
            for (g, s) in gaps.iter_mut().zip(&samples[first..end]) {
                // NaN off the profiles (NaN − x is NaN): every comparison
                // with it is false, so a triple with a sample off the rail
                // is no minimum.
                *g = s[3] - *g - piece.vertical_offset_m;
            }
            for (i, w) in gaps.windows(3).enumerate() {
                if w[1] < w[0] && w[1] <= w[2] && n < CAP {
                    let (a, b) = (samples[first + i][0], samples[first + i + 2][0]);
                    if let Some(p) = self.refine(side, pose, k, a, b) {
                        cands[n] = p;
                        n += 1;
                    }
                }
            }
        }
        WheelContacts::from_candidates(&mut cands[..n], gap_window_m)
    }

    /// Golden-section search for the gap minimum on `[a, b]` and the point's
    /// properties there.
    pub(super) fn refine(
        &self,
        side: Side,
        pose: &WheelsetPose,
        k: usize,
        a: f64,
        b: f64,
    ) -> Option<ContactPoint> {
        // The roll's sine and cosine once, and the profiles' intervals
        // walked from one evaluation to the next: the gaps of
        // the height lookups' bit for bit, for less.
        let rolled = RolledPose::of(pose);
        let cursors = std::cell::Cell::new([usize::MAX; 2]);
        let f = |u: f64| {
            let mut c = cursors.get();
            let g = self.gap_walking(side, &rolled, k, u, &mut c);
            cursors.set(c);
            g.unwrap_or(f64::INFINITY)
        };
        // 30 iterations shrink the 0.5 mm bracket to 0.3 nm.
        let u = golden_section_minimum(f, a, b, 30);
        self.point_at(side, &rolled, k, u)
    }

    /// The vertical gap of wheel point `u` over rail piece `k` (the wheel
    /// point as [`Self::wheel_point_rolled`], the same arithmetic), the
    /// profiles' intervals walked from `cursors`
    /// ([`Profile::height_m_walking`]).
    fn gap_walking(
        &self,
        side: Side,
        pose: &RolledPose,
        k: usize,
        u: f64,
        cursors: &mut [usize; 2],
    ) -> Option<f64> {
        let piece = &self.rail_side(side).pieces[k];
        let zw = self.wheel.height_m_walking(u, &mut cursors[0])?;
        let (y, z) = self.wheel_point_of_height(side, pose, u, zw);
        let ur = side.sign() * y - piece.lateral_offset_m;
        let zr = piece.profile.height_m_walking(ur, &mut cursors[1])? + piece.vertical_offset_m;
        Some(z - zr)
    }

    /// The contact point quantities of wheel point `u` over rail piece `k`
    /// (a minimum of the gap, where the two profiles are parallel): the
    /// rail's slope is the contact angle, the wheel's radius and both
    /// profiles' curvatures there.
    pub(super) fn point_at(
        &self,
        side: Side,
        pose: &RolledPose,
        k: usize,
        u: f64,
    ) -> Option<ContactPoint> {
        let piece = &self.rail_side(side).pieces[k];
        // As `wheel_point_rolled`, with the wheel's shape looked up once.
        let [zw, wheel_slope, wheel_curvature] = self.wheel.shape_at(u)?;
        let r0 = self.dims.nominal_rolling_radius_m;
        let (y, z) = self.wheel_point_of_height(side, pose, u, zw);
        let ur = side.sign() * y - piece.lateral_offset_m;
        let [zr, rail_slope, rail_curvature] = piece.profile.shape_at(ur)?;
        let gap = z - (zr + piece.vertical_offset_m);
        let r = r0 - zw;
        Some(ContactPoint {
            rail_piece: k,
            wheel_y_m: u,
            rail_y_m: ur,
            track_y_m: y,
            contact_angle_rad: rail_slope,
            rolling_radius_m: r,
            vertical_gap_m: gap,
            gap_offset_m: 0.0,
            wheel_rolling_curvature_per_m: wheel_slope.cos() / r,
            // The wheel's material is above its surface: it is convex towards
            // the rail where z_w bends upwards. The rail's is below.
            wheel_lateral_curvature_per_m: wheel_curvature,
            rail_lateral_curvature_per_m: -rail_curvature,
        })
    }

    /// Vertical gap `g` of wheel point `u` over rail piece `k` and the
    /// derivatives `dg/du`, `d²g/du²` along the wheel profile of the gap of
    /// the profiles' fitted shapes ([`Profile::shape_at`]: the tangents and
    /// curvatures of the local fits over ±[`crate::contact::profile::FIT_HALF_WIDTH_M`]).
    /// A zero of this `dg/du` is where the two profiles' fitted tangents are
    /// parallel, the contact condition at the resolution the profiles are
    /// given at; the cubic interpolant's own slope ripples by some 1e-5
    /// between the points and would make twin minima a tenth of a
    /// millimetre apart where the gap is flat (a nearly conformal tread),
    /// each taking half the penetration. With the wheel point `(y, z)` in
    /// the track frame, `y' = s cos φ − sin φ z_w'`, `z' = s sin φ + cos φ
    /// z_w'`, the rail coordinate `u_r = s y − offset` (so `u_r' = s y'`,
    /// `u_r'' = −s sin φ z_w''`): `g' = z' − z_r' u_r'` and `g'' = cos φ
    /// z_w'' − z_r'' u_r'² − z_r' u_r''`, with `z'' = κ (1 + z'²)^1.5`.
    /// `cursors` are the wheel's and the rail's profile intervals of the
    /// previous evaluation ([`Profile::shape_at_walking`]).
    pub(crate) fn gap_derivatives(
        &self,
        side: Side,
        pose: &RolledPose,
        k: usize,
        u: f64,
        cursors: &mut [usize; 2],
    ) -> Option<[f64; 3]> {
        let piece = self.rail_side(side).pieces.get(k)?;
        let [zw, slope_w, kappa_w] = self.wheel.shape_at_walking(u, &mut cursors[0])?;
        let s = side.sign();
        let (sp, cp) = (pose.sin_roll, pose.cos_roll);
        let (y, z) = self.wheel_point_of_height(side, pose, u, zw);
        let ur = s * y - piece.lateral_offset_m;
        let [zr, slope_r, kappa_r] = piece.profile.shape_at_walking(ur, &mut cursors[1])?;
        let (dzw, ddzw) = height_derivatives(slope_w, kappa_w);
        let (dzr, ddzr) = height_derivatives(slope_r, kappa_r);
        let dur = s * (cp * s - sp * dzw);
        let ddur = -s * sp * ddzw;
        let dz = sp * s + cp * dzw;
        Some([
            z - zr - piece.vertical_offset_m,
            dz - dzr * dur,
            cp * ddzw - ddzr * dur * dur - dzr * ddur,
        ])
    }

    /// The contact points of one wheel at `pose` (relative to its rail, the
    /// rail undisplaced) from seeds near them (e.g. a table's points): each
    /// seed is moved along the wheel to the minimum of the gap over its rail
    /// piece on the profiles themselves ([`gap_minimum`]); seeds that reach
    /// the same minimum give one point; the points within `gap_threshold_m`
    /// of the smallest gap are kept ([`WheelContacts`]), with their
    /// properties evaluated at the minimum as the direct search does. The
    /// points are then the exact minima of the gap near the seeds, so they
    /// are continuous in the pose wherever the minima are.
    ///
    /// `last` holds the minima this wheel's previous search ended at (its
    /// last call), and takes this call's. A seed whose nearest last
    /// minimum is on its rail piece, within [`MATCH_DISTANCE_M`] (the
    /// table's own "one point"), and has no nearer seed, descends from that
    /// minimum instead of from itself: between two calls the minimum moves
    /// by micrometres where the seed, a bilinear mean of the cell's nodes'
    /// points, lies up to millimetres from it ([`gap_minimum`]'s counts). Each last minimum starts one seed at most, and a seed
    /// without one (a minimum newborn at the pose) starts from itself, so
    /// every seed still has its descent. The minimum is the same to within
    /// [`MINIMUM_TOLERANCE_M`] as the seed's own descent finds, unless
    /// another minimum lies between the seed and the last one (then each
    /// start finds a true minimum, the nearer one downhill). Should the
    /// warm descent leave the profiles, the seed's own is taken.
    pub fn contacts_from_seeds(
        &self,
        side: Side,
        pose: &WheelsetPose,
        seeds: &[ContactPoint],
        gap_threshold_m: f64,
        last: &mut LastMinima,
    ) -> WheelContacts {
        let rolled = RolledPose::of(pose);
        let mut found = [ContactPoint::default(); SEED_CAPACITY];
        let mut n = 0;
        for (i, seed) in seeds.iter().enumerate() {
            let k = seed.rail_piece;
            // The intervals of the wheel's and the rail's profile, walked
            // from one step of the search to the next.
            let mut cursors = [usize::MAX; 2];
            let mut descend = |u0: f64| {
                gap_minimum(
                    |u| self.gap_derivatives(side, &rolled, k, u, &mut cursors),
                    u0,
                )
            };
            let warm = last.start_for(seeds, i).and_then(&mut descend);
            let Some(u) = warm.or_else(|| descend(seed.wheel_y_m)) else {
                continue;
            };
            let same = found[..n]
                .iter()
                .any(|q| q.rail_piece == k && (q.wheel_y_m - u).abs() <= SAME_MINIMUM_M);
            if same || n == SEED_CAPACITY {
                continue;
            }
            if let Some(p) = self.point_at(side, &rolled, k, u) {
                found[n] = p;
                n += 1;
            }
        }
        last.keep(&found[..n]);
        WheelContacts::from_candidates(&mut found[..n], gap_threshold_m)
    }
}

/// The minima of the gap one wheel's last search from seeds ended at
/// ([`ContactGeometry::contacts_from_seeds`]): their rail pieces and wheel
/// positions [m], the starts of its next search.
#[derive(Debug, Clone, Copy, Default)]
pub struct LastMinima {
    minima: [(usize, f64); SEED_CAPACITY],
    count: usize,
}

impl LastMinima {
    /// Where seed `i` of `seeds` descends from instead of its own place:
    /// the last minimum nearest to it, when that is on its rail piece,
    /// within [`MATCH_DISTANCE_M`], and no other seed on the piece is nearer
    /// to that minimum (the lower index first at equal distances), so that
    /// each last minimum starts one seed at most.
    pub(super) fn start_for(&self, seeds: &[ContactPoint], i: usize) -> Option<f64> {
        let seed = &seeds[i];
        let (piece, m) = self.minima[..self.count].iter().copied().min_by(|a, b| {
            (a.1 - seed.wheel_y_m)
                .abs()
                .total_cmp(&(b.1 - seed.wheel_y_m).abs())
        })?;
        let d = (m - seed.wheel_y_m).abs();
        if piece != seed.rail_piece || d >= MATCH_DISTANCE_M {
            return None;
        }
        let nearer = seeds.iter().enumerate().any(|(j, o)| {
            let e = (o.wheel_y_m - m).abs();
            j != i && o.rail_piece == piece && (e < d || (e == d && j < i))
        });
        (!nearer).then_some(m)
    }

    /// Keeps the minima `found` for the next search.
    pub(super) fn keep(&mut self, found: &[ContactPoint]) {
        for (slot, p) in self.minima.iter_mut().zip(found) {
            *slot = (p.rail_piece, p.wheel_y_m);
        }
        self.count = found.len().min(SEED_CAPACITY);
    }
}
