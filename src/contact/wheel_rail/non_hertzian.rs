//! Kik–Piotrowski patches in a run (`contact.normal_model =
//! "kik_piotrowski"`): one non-Hertzian patch per interpenetration region
//! of a wheel with one rail head, where Hertz gives each gap minimum its own
//! ellipse.
//!
//! A region is the candidates between which the surfaces overlap throughout
//! (as [`super::points::region_end`] groups them for Hertz's depths). Its
//! extent on the wheel is where the gap, with the yaw's gap change, is
//! negative: found by stepping outward from its outermost candidates and
//! bisecting. [`PATCH_STRIPS`] strips across it, each at its own contact
//! angle, give [`crate::contact::kik_piotrowski::solve_normal`] the gap it
//! needs; the patch's normal force acts along the strips' own normals, its
//! creep forces (FASTSIM on its strips,
//! [`crate::contact::kik_piotrowski::creep_forces`]) at its pressure
//! centre, with the creepages there.
//!
//! The same method is `trackdyn contact-case --normal kik-piotrowski`, which
//! docs/contact-validation.md compares with CONTACT on the switch-and-
//! crossing test bank.

use super::points::{
    rail_to_track, region_end, AssembledPatch, PointForce, PointMotion, WheelKinematics,
};
use super::*;
use crate::contact::along_track::{BlendedHead, HeadStrip};
use crate::contact::geometry::ContactGeometry;
use crate::contact::kalker::creep_coefficients;
use crate::contact::kik_piotrowski::{self, GapStrip, VIRTUAL_PENETRATION_FACTOR};

/// Strips across a region. 40 resolve the virtual patch (about three
/// quarters of the interpenetration's width) by some 30 strips: the
/// closed-form kernel near the first contact point keeps the force within
/// 1 % of the strips' converged value from about 20 (module tests of
/// `kik_piotrowski`).
pub const PATCH_STRIPS: usize = 40;

/// Steps outward from a region's outermost candidates to its edge [m],
/// then bisected.
const EDGE_STEP_M: f64 = 0.5e-3;

/// Farthest an edge is looked for beyond the outermost candidate [m]: a
/// conformal patch on a worn tread is some 30 mm wide.
const EDGE_REACH_M: f64 = 40e-3;

/// Bisections of an edge: 0.5 mm / 2¹⁶, below a micrometre.
const EDGE_BISECTIONS: usize = 16;

impl WheelRailModel {
    /// The Kik–Piotrowski patches of `candidates` (sorted by wheel
    /// position) over the blend with weight `w` of the heads in
    /// `geometries` for the wheel on `side` at `relative` (to its rail),
    /// one per interpenetration region, added to `out`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn region_forces(
        &self,
        candidates: &[Candidate],
        loci: &[YawLocus; MAX_FORCE_POINTS],
        geometries: [&ContactGeometry; 2],
        side: Side,
        relative: &RolledPose,
        w: f64,
        kin: &WheelKinematics<'_>,
        out: &mut WheelForces,
    ) -> Result<(), ContactError> {
        let fitted = self.rails.station_count() > 1;
        let ridge_at = |c: &Candidate, u_a: f64, u_b: f64| -> f64 {
            region_ridge(
                geometries, side, relative, c.pieces, w, u_a, u_b, fitted, c.samples,
            )
        };
        let mut saddles = [f64::NEG_INFINITY; MAX_FORCE_POINTS];
        let mut start = 0;
        while start < candidates.len() {
            let (end, _) = region_end(candidates, loci, &ridge_at, start, &mut saddles);
            let region = &candidates[start..end];
            let head = BlendedHead::new(geometries, side, relative, region[0].pieces, w);
            if let Some(head) = head {
                if let Some(force) = self.region_force(region, &loci[start..end], &head, kin)? {
                    out.add(region[0].weight, force);
                }
            }
            start = end;
        }
        Ok(())
    }

    /// The patch of one region (`None` without interpenetration).
    fn region_force(
        &self,
        region: &[Candidate],
        loci: &[YawLocus],
        head: &BlendedHead<'_>,
        kin: &WheelKinematics<'_>,
    ) -> Result<Option<PointForce>, ContactError> {
        if region.iter().all(|c| c.gap >= 0.0) {
            return Ok(None);
        }
        let yaw = YawAlong { region, loci };
        let gap = |u: f64| head.gap_m(u).map(|g| g + yaw.at(u).0);
        let (first, last) = (
            region[0].point.wheel_y_m,
            region[region.len() - 1].point.wheel_y_m,
        );
        let (Some(u_lo), Some(u_hi)) = (edge(&gap, first, -1.0), edge(&gap, last, 1.0)) else {
            return Ok(None);
        };
        if u_hi <= u_lo {
            return Ok(None);
        }
        // The strips' centres, and where they lie on the rail's profile.
        let du = (u_hi - u_lo) / PATCH_STRIPS as f64;
        let mut at = [None::<HeadStrip>; PATCH_STRIPS];
        for (k, a) in at.iter_mut().enumerate() {
            *a = head.strip_at(u_lo + (k as f64 + 0.5) * du);
        }
        let mut arc = [0.0f64; PATCH_STRIPS];
        for k in 1..PATCH_STRIPS {
            arc[k] = arc[k - 1]
                + match (at[k - 1], at[k]) {
                    (Some(a), Some(b)) => (b.rail_y_m - a.rail_y_m).hypot(b.rail_z_m - a.rail_z_m),
                    // Off the head between two strips: the wheel's step.
                    _ => du,
                };
        }
        let width = |k: usize| match k {
            0 => arc[1] - arc[0],
            k if k == PATCH_STRIPS - 1 => arc[k] - arc[k - 1],
            k => 0.5 * (arc[k + 1] - arc[k - 1]),
        };
        let strips: Vec<GapStrip> = (0..PATCH_STRIPS)
            .filter_map(|k| {
                let s = at[k]?;
                let (shift, lead) = yaw.at(u_lo + (k as f64 + 0.5) * du);
                Some(GapStrip {
                    y_m: arc[k],
                    width_m: width(k),
                    x_m: lead,
                    interpenetration_m: -(s.vertical_gap_m + shift) * s.contact_angle_rad.cos(),
                    curvature_x_per_m: s.wheel_rolling_curvature_per_m,
                })
            })
            .collect();
        let Some(patch) = kik_piotrowski::solve_normal(
            &strips,
            self.material.contact_modulus_pa,
            VIRTUAL_PENETRATION_FACTOR,
        ) else {
            return Ok(None);
        };
        // The pressure's resultant along each strip's own normal.
        let s = kin.sign;
        let mut resultant = [0.0, 0.0];
        for (strip, f) in patch.strips.iter().zip(patch.strip_forces_n()) {
            let k = arc
                .partition_point(|&a| a < strip.y_m)
                .min(PATCH_STRIPS - 1);
            if let Some(a) = at[k] {
                let (sin_d, cos_d) = a.contact_angle_rad.sin_cos();
                resultant[0] -= f * s * sin_d;
                resultant[1] += f * cos_d;
            }
        }
        // The reference point: the pressure centre.
        let k = arc
            .partition_point(|&a| a < patch.centre_y_m)
            .clamp(1, PATCH_STRIPS - 1);
        let frac = ((patch.centre_y_m - arc[k - 1]) / (arc[k] - arc[k - 1]).max(f64::MIN_POSITIVE))
            .clamp(0.0, 1.0);
        let u_centre = u_lo + (k as f64 - 0.5 + frac) * du;
        let Some(mut centre) = head.point(u_centre) else {
            return Ok(None);
        };
        let deepest = region
            .iter()
            .min_by(|a, b| a.gap.total_cmp(&b.gap))
            .unwrap_or(&region[0]);
        centre.rail_piece = deepest.point.rail_piece;
        centre.track_y_m += kin.rail.y_m;
        let motion = PointMotion::of(&centre, patch.centre_x_m, kin);
        // The strips' normals are the rail's own: turned by its roll.
        let resultant = rail_to_track(resultant, kin.rail.roll_rad);
        let creep = kik_piotrowski::creep_forces(
            &patch,
            (patch.centre_y_m, patch.centre_x_m),
            &self.material,
            &motion.creepages,
            &self.tangential,
        )
        .map_err(|e| ContactError::Kalker(e.to_string()))?;
        let (a, b) = (patch.equivalent_a_m, patch.equivalent_b_m);
        let coefficients = creep_coefficients(a / b, self.material.poisson_ratio)
            .map_err(|e| ContactError::Kalker(e.to_string()))?;
        Ok(Some(self.assemble(
            &AssembledPatch {
                candidate: deepest,
                point: &centre,
                normal_force_n: patch.normal_force_n,
                normal_resultant_n: resultant,
                semi_axes_m: (a, b),
                max_pressure_pa: patch.max_pressure_pa,
                penetration_m: patch.penetration_m,
                creep,
                coefficients,
            },
            &motion,
            region[0].weight,
            kin.speed_m_s,
        )))
    }
}

/// The yaw's gap change and lead along a region, interpolated in the wheel
/// position between its candidates' loci and held beyond its outermost.
struct YawAlong<'a> {
    region: &'a [Candidate],
    loci: &'a [YawLocus],
}

impl YawAlong<'_> {
    /// `(gap change, lead)` at wheel position `u` [m].
    fn at(&self, u: f64) -> (f64, f64) {
        let of = |k: usize| (self.loci[k].gap_change_m, self.loci[k].lead_m);
        let ys = |k: usize| self.region[k].point.wheel_y_m;
        let n = self.region.len();
        if n == 1 || u <= ys(0) {
            return of(0);
        }
        if u >= ys(n - 1) {
            return of(n - 1);
        }
        let k = (1..n).find(|&k| ys(k) >= u).unwrap_or(n - 1);
        let span = ys(k) - ys(k - 1);
        let t = if span > 0.0 {
            (u - ys(k - 1)) / span
        } else {
            0.0
        };
        let (a, b) = (of(k - 1), of(k));
        (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
    }
}

/// The edge of the interpenetration from `u0` (inside it) in `direction`
/// (±1): where `gap` crosses zero, or where the head ends; `None` when
/// `gap` is not negative at `u0`.
fn edge(gap: &impl Fn(f64) -> Option<f64>, u0: f64, direction: f64) -> Option<f64> {
    let g0 = gap(u0)?;
    if g0.is_nan() || g0 >= 0.0 {
        return None;
    }
    let mut inside = u0;
    let mut travelled = 0.0;
    let mut outside = loop {
        travelled += EDGE_STEP_M;
        let u = u0 + direction * travelled;
        match gap(u) {
            Some(g) if g < 0.0 && travelled < EDGE_REACH_M => inside = u,
            _ => break u,
        }
    };
    for _ in 0..EDGE_BISECTIONS {
        let mid = 0.5 * (inside + outside);
        match gap(mid) {
            Some(g) if g < 0.0 => inside = mid,
            _ => outside = mid,
        }
    }
    Some(inside)
}
