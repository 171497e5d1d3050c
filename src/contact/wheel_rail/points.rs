//! One wheel's contact points one by one: their loci under the wheelset's
//! yaw, their depths of interpenetration, and each point's creepages and
//! forces.

use super::*;
use crate::contact::fastsim::CreepForces;
use crate::contact::kalker::CreepCoefficients;

impl WheelRailModel {
    /// The force of one candidate point at its depth of interpenetration
    /// (`None` if it is not in contact): its creepages, its Hertz patch (or
    /// the paper's linear spring's) and the tangential model's creep forces,
    /// with its force and moment on the wheelset (unweighted) and its
    /// record (weighted).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn point_force(
        &self,
        c: &Candidate,
        slot: usize,
        locus: &YawLocus,
        depth_m: f64,
        kin: &WheelKinematics<'_>,
        cache: &mut HertzBank,
        table: Option<&mut FastsimTable>,
    ) -> Result<Option<PointForce>, ContactError> {
        let (p, weight) = (&c.point, c.weight);
        let penetration = depth_m * p.contact_angle_rad.cos();
        if penetration <= 0.0 {
            return Ok(None);
        }
        let at = PointMotion::of(p, locus.lead_m, kin);
        let (sum_x, sum_y) = p.curvature_sums_per_m();
        let hertz = cache.get(slot, sum_x, sum_y, self.material.contact_modulus_pa)?;
        let patch = match self.normal {
            NormalModel::Hertz => hertz.patch_from_penetration(penetration),
            NormalModel::Linear(spring) => {
                // Closing rate: the wheel moving against the normal.
                let rate = -(at.velocity[1] * at.normal[1] + at.velocity[2] * at.normal[2]);
                hertz.patch_from_force(spring.normal_force_n(penetration, rate))
            }
            // Solved per region (`non_hertzian`), not per point.
            NormalModel::KikPiotrowski => None,
        };
        let Some(patch) = patch else {
            return Ok(None);
        };
        let normal_force = patch.normal_force_n;
        let (creep, coefficients) = creep_forces_of_patch(
            &patch,
            &self.material,
            &at.creepages,
            &self.tangential,
            table,
        )
        .map_err(|e| ContactError::Kalker(e.to_string()))?;
        let n = at.normal;
        Ok(Some(self.assemble(
            &AssembledPatch {
                candidate: c,
                point: p,
                normal_force_n: normal_force,
                normal_resultant_n: [normal_force * n[1], normal_force * n[2]],
                semi_axes_m: (patch.semi_axis_a_m, patch.semi_axis_b_m),
                max_pressure_pa: patch.max_pressure_pa,
                penetration_m: penetration,
                creep,
                coefficients,
            },
            &at,
            weight,
            kin.speed_m_s,
        )))
    }

    /// A patch's force and moment on the wheelset and its record, from its
    /// normal force resultant `(Fy, Fz)`, its creep forces and where it
    /// lies (`at`).
    pub(super) fn assemble(
        &self,
        patch: &AssembledPatch<'_>,
        at: &PointMotion,
        weight: f64,
        v: f64,
    ) -> PointForce {
        let (p, creep, coefficients) = (patch.point, &patch.creep, &patch.coefficients);
        let (a, b) = patch.semi_axes_m;
        let (n, t) = (at.normal, at.tangent);
        let creepages = at.creepages;
        // Kalker's linear creep force over the slip velocity.
        let linear_damping = |coefficient: f64| {
            if v > 0.0 {
                weight * self.material.shear_modulus_pa * a * b * coefficient / v
            } else {
                0.0
            }
        };
        let f = [
            creep.longitudinal_force_n,
            patch.normal_resultant_n[0] + creep.lateral_force_n * t[1],
            patch.normal_resultant_n[1] + creep.lateral_force_n * t[2],
        ];
        let r = [at.x_rel_m, at.y_rel_m, -p.rolling_radius_m];
        let m: [f64; 3] = Vector3::from(r).cross(&Vector3::from(f)).into();
        let spin = creep.spin_moment_nm;
        let (e, z_c) = at.rail_arms_m;
        PointForce {
            force_n: f,
            moment_nm: [m[0] + spin * n[0], m[1] + spin * n[1], m[2] + spin * n[2]],
            // The force on the rail (−f) at the point, about the head's top.
            rail_moment_nm: -(e * f[2] - z_c * f[1]),
            result: PointResult {
                rail_piece: p.rail_piece,
                rail_piece_kind: patch.candidate.kind,
                section_weight: weight,
                normal_force_n: weight * patch.normal_force_n,
                longitudinal_creep_force_n: -weight * creep.longitudinal_force_n,
                lateral_creep_force_n: -weight * creep.lateral_force_n,
                spin_moment_nm: -weight * spin,
                creepage_longitudinal: creepages.longitudinal,
                creepage_lateral: creepages.lateral,
                creepage_spin_1_per_m: creepages.spin_1_per_m,
                contact_angle_rad: at.contact_angle_rad,
                rolling_radius_m: p.rolling_radius_m,
                wheel_y_m: p.wheel_y_m,
                rail_y_m: p.rail_y_m,
                semi_axis_a_m: a,
                semi_axis_b_m: b,
                max_pressure_pa: patch.max_pressure_pa,
                penetration_m: patch.penetration_m,
                frictional_power_w: weight * creep.frictional_power_per_speed_n * v,
                lateral_arm_m: at.y_rel_m,
                lateral_creep_damping_n_s_per_m: linear_damping(coefficients.c22),
                longitudinal_creep_damping_n_s_per_m: linear_damping(coefficients.c11),
            },
        }
    }
}

/// A patch's normal and tangential solution, for [`WheelRailModel::assemble`].
pub(super) struct AssembledPatch<'a> {
    pub(super) candidate: &'a Candidate,
    /// Its reference point (a Hertz patch's centre; a Kik–Piotrowski
    /// patch's pressure centre).
    pub(super) point: &'a ContactPoint,
    /// Its normal force [N].
    pub(super) normal_force_n: f64,
    /// The resultant of its normal pressure on the wheel, `(Fy, Fz)` [N]
    /// (a conformal patch curves round the profile, so not quite along the
    /// reference point's normal).
    pub(super) normal_resultant_n: [f64; 2],
    /// Its semi-axes (or its equivalent ellipse's) `(a, b)` [m].
    pub(super) semi_axes_m: (f64, f64),
    pub(super) max_pressure_pa: f64,
    /// Its normal penetration [m].
    pub(super) penetration_m: f64,
    pub(super) creep: CreepForces,
    pub(super) coefficients: CreepCoefficients,
}

/// Where a point lies relative to the wheelset, its contact frame and the
/// wheel's slip there (module docs, "Kinematics").
pub(super) struct PointMotion {
    /// Unit normal into the wheel, track frame.
    pub(super) normal: [f64; 3],
    /// In-plane lateral direction of the patch.
    pub(super) tangent: [f64; 3],
    /// The wheel's material velocity relative to the rail's [m/s].
    pub(super) velocity: [f64; 3],
    /// Along the track from the wheelset centre [m].
    pub(super) x_rel_m: f64,
    /// Across the track from the wheelset centre [m].
    pub(super) y_rel_m: f64,
    /// The contact angle in the track frame: the table's (the rail's own)
    /// plus the rail's roll, which turns the contact plane with the head
    /// [rad].
    pub(super) contact_angle_rad: f64,
    /// The point's offset `e` from the rail head's centreline and its
    /// height `z_c` above the head's top, `(e, z_c)` [m]: the rail's roll
    /// rate moves the rail's material there by `(−z_c φ̇, e φ̇)`, and the
    /// point's force acts on the rail with these arms.
    pub(super) rail_arms_m: (f64, f64),
    pub(super) creepages: Creepages,
}

impl PointMotion {
    /// At point `p`, `lead_m` ahead of the wheel's plane on its locus.
    pub(super) fn of(p: &ContactPoint, lead_m: f64, kin: &WheelKinematics<'_>) -> Self {
        let (s, motion, rail, v) = (kin.sign, kin.motion, kin.rail, kin.speed_m_s);
        let (curvature_1_per_m, omega) = (kin.curvature_1_per_m, kin.omega);
        let omega_y = omega[1];
        let delta = p.contact_angle_rad + s * rail.roll_rad;
        let (sin_d, cos_d) = delta.sin_cos();
        let n = [0.0, -s * sin_d, cos_d];
        let t = [0.0, cos_d, s * sin_d];
        let y_rel = p.track_y_m - motion.y_m;
        let r_c = p.rolling_radius_m;
        // Along the track from the wheelset centre: the wheel's plane
        // (yawed) and the point's lead on its locus.
        let lead = lead_m;
        let x_rel = lead - y_rel * motion.yaw_rad.sin();
        // The point's height above the rail head's top `z_c` and its offset
        // `e` from the head's centreline `head_y` (`rail` is the geometric
        // one of `wheel_forces`, whose top lies `head_y φ` below the rolled
        // rail's here): the rail's roll moves the point by `(−z_c φ̇, e φ̇)`.
        let head_y = s * RAIL_HEAD_CENTRE_Y_M;
        let z_c = motion.z_m - (rail.z_m + head_y * rail.roll_rad) + kin.nominal_radius_m - r_c
            + y_rel * motion.roll_rad;
        let e = p.track_y_m - head_y;
        let vel = [
            v * (1.0 - curvature_1_per_m * p.track_y_m)
                - motion.yaw_rate_rad_s * y_rel
                - omega_y * r_c,
            motion.vy_m_s + motion.roll_rate_rad_s * r_c
                - v * motion.yaw_rad
                - (rail.vy_m_s - z_c * rail.roll_rate_rad_s)
                + motion.yaw_rate_rad_s * x_rel,
            // At the leading point the tread rolls down onto the rail.
            motion.vz_m_s + motion.roll_rate_rad_s * y_rel
                - rail.vz_m_s
                - rail.roll_rate_rad_s * e
                - omega_y * lead,
        ];
        let creepages = if v > 0.0 {
            Creepages {
                longitudinal: vel[0] / v,
                lateral: (vel[1] * t[1] + vel[2] * t[2]) / v,
                spin_1_per_m: (omega[1] * n[1] + omega[2] * n[2]) / v,
            }
        } else {
            Creepages::default()
        };
        Self {
            normal: n,
            tangent: t,
            velocity: vel,
            x_rel_m: x_rel,
            y_rel_m: y_rel,
            contact_angle_rad: delta,
            rail_arms_m: (e, z_c),
            creepages,
        }
    }
}

/// A normal force resultant `(Fy, Fz)` found in the rail's own frame (the
/// table's contact angles) turned into the track frame by the rail's roll
/// `roll_rad` (right-hand about x).
pub(super) fn rail_to_track(resultant_n: [f64; 2], roll_rad: f64) -> [f64; 2] {
    let (sin_p, cos_p) = roll_rad.sin_cos();
    [
        resultant_n[0] * cos_p - resultant_n[1] * sin_p,
        resultant_n[0] * sin_p + resultant_n[1] * cos_p,
    ]
}

/// The wheel's motion that every one of its points shares.
pub(super) struct WheelKinematics<'a> {
    /// The side's sign (+1 left, −1 right).
    pub(super) sign: f64,
    pub(super) motion: &'a WheelsetMotion,
    pub(super) rail: &'a RailMotion,
    pub(super) speed_m_s: f64,
    pub(super) curvature_1_per_m: f64,
    /// The wheel's nominal rolling radius [m].
    pub(super) nominal_radius_m: f64,
    /// The wheel's angular velocity in the track frame [rad/s]; `[1]` is
    /// its spin about the axle, `v / r0 + β̇`.
    pub(super) omega: [f64; 3],
}

/// One point's force and moment on the wheelset (before its cross
/// section's weight) and its record.
pub(super) struct PointForce {
    /// `[Fx, Fy, Fz]` [N].
    pub(super) force_n: [f64; 3],
    /// About the wheelset centre, with the spin moment [N m].
    pub(super) moment_nm: [f64; 3],
    /// The point's force on the rail about the x axis through the top of
    /// the rail head's centreline, right-hand [N m].
    pub(super) rail_moment_nm: f64,
    pub(super) result: PointResult,
}

/// Each candidate's contact locus under the wheelset's yaw
/// (`crate::contact::yaw`): ahead of or behind the wheel's plane, and
/// closer to the rail on a flange (the gap change is added to its gap).
pub(super) fn yaw_loci(
    sign: f64,
    candidates: &mut [Candidate],
    motion: &WheelsetMotion,
) -> [YawLocus; MAX_FORCE_POINTS] {
    let mut loci = [YawLocus::default(); MAX_FORCE_POINTS];
    for (c, locus) in candidates.iter_mut().zip(loci.iter_mut()) {
        *locus = yaw_locus(
            sign,
            c.point.contact_angle_rad,
            c.point.rolling_radius_m,
            (c.point.track_y_m - motion.y_m).abs(),
            motion.yaw_rad,
        );
        c.gap += locus.gap_change_m;
    }
    loci
}

/// Each candidate's depth of interpenetration [m].
///
/// Candidates on the same rail piece between which the surfaces overlap
/// throughout form one interpenetration region (the nearly conformal
/// S1002/60E1 tread has two shallow minima in one). Counting each minimum
/// with its full depth would make a minimum born inside an overlapping
/// region enter at once with a deep penetration, and the force jump.
/// Instead the region's overlap is shared among its minima by their
/// prominences: split at its highest saddle `L`, each part's minima take
/// their depths below `L` (a part of one minimum `p_i = L − g_i`, a part of
/// several split again at its own highest saddle, the same way), and the
/// overlap above the saddle, `−L` (`T − L` below a part's own top `T`), is
/// added in proportion to those depths: for two minima `δ_i = p_i + (p_i /
/// Σp) (−L)`. This is continuous when a minimum is born or dies (it meets
/// the lower of its two saddles, below which it alone lies: its depth there
/// goes to zero, and every share of it with it), when two regions merge
/// (L = 0), when the deepest minimum changes and when two saddles change
/// their order (at equal saddles both splits share alike), provided the
/// saddles are those of the gap whose minima the candidates are.
/// `ridge_at(c, u_a, u_b)` is the saddle of the gap over candidate `c`'s
/// head between its place `u_a` and the next candidate's `u_b`: the
/// minima are those of the profiles' fitted shapes (where the fitted
/// tangents are parallel, [`crate::contact::geometry::gap_minimum`]), and
/// so is the saddle, the gap at the fitted shapes' maximum between them
/// ([`crate::contact::geometry::gap_ridge`]). (The highest sample of the
/// interpolant's gap between the two, the saddle before, is another gap's:
/// where a fitted minimum died the interpolant could still have a basin
/// there. With one level for a whole region, the highest saddle, a minimum
/// dying at a lower saddle of a region of three left with its load.)
pub(super) fn region_depths(
    candidates: &[Candidate],
    loci: &[YawLocus; MAX_FORCE_POINTS],
    ridge_at: impl Fn(&Candidate, f64, f64) -> f64,
) -> [f64; MAX_FORCE_POINTS] {
    let mut depth = [0.0f64; MAX_FORCE_POINTS];
    let mut saddles = [f64::NEG_INFINITY; MAX_FORCE_POINTS];
    let mut gaps = [0.0f64; MAX_FORCE_POINTS];
    let n = candidates.len();
    for (g, c) in gaps.iter_mut().zip(candidates) {
        *g = c.gap;
    }
    let mut start = 0;
    while start < n {
        let (end, _) = region_end(candidates, loci, &ridge_at, start, &mut saddles);
        shared_depths(
            &gaps[start..end],
            &saddles[start..end - 1],
            0.0,
            &mut depth[start..end],
        );
        start = end;
    }
    depth
}

/// The depths of the minima `gaps` of one region (or part of one) below
/// its top `top`, `saddles[k]` between minima `k` and `k + 1`
/// ([`region_depths`]).
fn shared_depths(gaps: &[f64], saddles: &[f64], top: f64, out: &mut [f64]) {
    let n = gaps.len();
    if n == 1 {
        out[0] = (top - gaps[0]).max(0.0);
        return;
    }
    let k = (0..n - 1).fold(0, |k, i| if saddles[i] > saddles[k] { i } else { k });
    let level = saddles[k].min(top);
    shared_depths(&gaps[..=k], &saddles[..k], level, &mut out[..=k]);
    shared_depths(&gaps[k + 1..], &saddles[k + 1..], level, &mut out[k + 1..]);
    let total: f64 = out.iter().sum();
    let above = top - level;
    for d in out.iter_mut() {
        let share = if total > 0.0 {
            *d / total
        } else {
            1.0 / n as f64
        };
        *d += share * above;
    }
}

/// The interpenetration region that starts at candidate `start`: the
/// candidate after its last, and the highest saddle of the gap between its
/// candidates (−∞ for a region of one); `saddles[k]` the saddle between
/// candidates `k` and `k + 1` of the region. `ridge_at` as in
/// [`region_depths`].
pub(super) fn region_end(
    candidates: &[Candidate],
    loci: &[YawLocus; MAX_FORCE_POINTS],
    ridge_at: &impl Fn(&Candidate, f64, f64) -> f64,
    start: usize,
    saddles: &mut [f64; MAX_FORCE_POINTS],
) -> (usize, f64) {
    let n = candidates.len();
    // Extend the region while the next candidate overlaps through.
    let mut end = start + 1;
    let mut saddle = f64::NEG_INFINITY;
    while end < n {
        let (ca, cb) = (&candidates[end - 1], &candidates[end]);
        let (ga, a) = (ca.gap, &ca.point);
        let (gb, b) = (cb.gap, &cb.point);
        if ga >= 0.0 || gb >= 0.0 || ca.pieces != cb.pieces {
            break;
        }
        // The yaw's gap change between the two, as at the points.
        let shift = 0.5 * (loci[end - 1].gap_change_m + loci[end].gap_change_m);
        let ridge = ga
            .max(gb)
            .max(ridge_at(ca, a.wheel_y_m, b.wheel_y_m) + shift);
        if ridge >= 0.0 {
            break;
        }
        saddles[end - 1] = ridge;
        saddle = saddle.max(ridge);
        end += 1;
    }
    (end, saddle)
}
