//! The tangential contact model of a run: which flexibilities and how
//! FASTSIM is evaluated (directly, from its table, or Kalker's exact theory
//! from the shipped table), and the per-contact call that dispatches to
//! them. Apart from [`super::fastsim`] so that FASTSIM itself and the tables
//! built on it import it one way only.

use super::fastsim::{
    fastsim, CreepForces, Creepages, FastsimGrid, FastsimInput, Flexibilities, TractionBound,
};
use super::fastsim_table::FastsimTable;
use super::hertz::{CombinedMaterial, HertzPatch};
use super::kalker::{creep_coefficients, CreepCoefficients, KalkerError};
use super::kalker_exact_table::creep_forces_of_steel;

/// Which flexibilities FASTSIM uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FlexibilityModel {
    /// [`Flexibilities::kalker`] (Kalker 1982).
    #[default]
    Kalker,
    /// [`Flexibilities::blended`] (CONTACT's default).
    Blended,
}

/// How FASTSIM is evaluated at run time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FastsimEvaluation {
    /// FASTSIM on the grid for every contact.
    #[default]
    Direct,
    /// Interpolated in a table of FASTSIM on the grid
    /// ([`super::fastsim_table`]), nodes computed on demand.
    Table,
    /// Not FASTSIM: Kalker's exact theory interpolated in trackdyn's shipped
    /// table ([`super::kalker_exact_table`]), carried on by FASTSIM's trend
    /// beyond its axis ratios (continuously, see
    /// [`super::kalker_exact_table::creep_forces_of_steel`]); FASTSIM directly
    /// on the grid for a Poisson's ratio other than steel's.
    ExactTable,
    /// [`FastsimEvaluation::ExactTable`] with FASTSIM, where the exact table
    /// needs it, interpolated in its table as [`FastsimEvaluation::Table`]:
    /// beyond the exact table's axis ratios a contact takes two FASTSIM
    /// evaluations (the patch's and the edge ratio's), each on a 32 × 32
    /// grid some 30 times the exact table's lookup when direct.
    ExactTableOverFastsimTable,
}

/// Tangential settings of a simulation: friction, bound, flexibilities, grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentialModel {
    /// Coefficient of friction `μ` \[-\].
    pub friction: f64,
    /// Traction bound.
    pub bound: TractionBound,
    /// Flexibility model.
    pub flexibility: FlexibilityModel,
    /// FASTSIM grid.
    pub grid: FastsimGrid,
    /// Direct or tabulated.
    pub evaluation: FastsimEvaluation,
}

impl TangentialModel {
    /// The table a run of this model fills, if it evaluates FASTSIM by table.
    pub fn new_table(&self) -> Option<FastsimTable> {
        matches!(
            self.evaluation,
            FastsimEvaluation::Table | FastsimEvaluation::ExactTableOverFastsimTable
        )
        .then(|| FastsimTable::new(self.grid, self.bound))
    }
}

impl TangentialModel {
    /// FASTSIM's flexibilities of a patch of semi-axes `a_m` × `b_m` (a Hertz
    /// ellipse or a non-Hertzian patch's equivalent one) by this model's
    /// rule: Kalker's, or CONTACT's blended with the creepages and the
    /// traction bound μN.
    pub fn flexibilities(
        &self,
        a_m: f64,
        b_m: f64,
        shear_modulus_pa: f64,
        coefficients: &CreepCoefficients,
        creepages: &Creepages,
        normal_force_n: f64,
    ) -> Flexibilities {
        match self.flexibility {
            FlexibilityModel::Kalker => {
                Flexibilities::kalker(a_m, b_m, shear_modulus_pa, coefficients)
            }
            FlexibilityModel::Blended => Flexibilities::blended(
                a_m,
                b_m,
                shear_modulus_pa,
                coefficients,
                creepages,
                self.friction * normal_force_n,
            ),
        }
    }
}

/// Creep forces of a loaded Hertz patch: Kalker's coefficients for its axis
/// ratio, the flexibilities, then FASTSIM, from `table` when given (see
/// [`TangentialModel::new_table`]) or directly. This is the per-contact call
/// of a time step; it allocates nothing.
///
/// On a CPU with AVX the whole call (Kalker's coefficients, the exact
/// table's lookup) is compiled for AVX: the same operations in the same
/// order, so the same results to the bit (no operation is fused or
/// reordered; what AVX changes is the instructions' encoding and that
/// independent divisions run four to a vector), test
/// `creep_forces_with_avx_are_those_without_to_the_bit`.
pub fn creep_forces_of_patch(
    patch: &HertzPatch,
    material: &CombinedMaterial,
    creepages: &Creepages,
    model: &TangentialModel,
    table: Option<&mut FastsimTable>,
) -> Result<(CreepForces, CreepCoefficients), KalkerError> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU has AVX (checked just above).
        return unsafe { creep_forces_of_patch_avx(patch, material, creepages, model, table) };
    }
    creep_forces_of_patch_body(patch, material, creepages, model, table)
}

/// [`creep_forces_of_patch`] compiled for AVX.
///
/// # Safety
///
/// The CPU must have AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn creep_forces_of_patch_avx(
    patch: &HertzPatch,
    material: &CombinedMaterial,
    creepages: &Creepages,
    model: &TangentialModel,
    table: Option<&mut FastsimTable>,
) -> Result<(CreepForces, CreepCoefficients), KalkerError> {
    creep_forces_of_patch_body(patch, material, creepages, model, table)
}

/// The body of [`creep_forces_of_patch`], inlined into each of its two
/// compilations.
#[inline(always)]
fn creep_forces_of_patch_body(
    patch: &HertzPatch,
    material: &CombinedMaterial,
    creepages: &Creepages,
    model: &TangentialModel,
    mut table: Option<&mut FastsimTable>,
) -> Result<(CreepForces, CreepCoefficients), KalkerError> {
    let (a, b) = (patch.semi_axis_a_m, patch.semi_axis_b_m);
    let coefficients = creep_coefficients(a / b, material.poisson_ratio)?;
    let g = material.shear_modulus_pa;
    if matches!(
        model.evaluation,
        FastsimEvaluation::ExactTable | FastsimEvaluation::ExactTableOverFastsimTable
    ) {
        // Beyond the table's axis ratios FASTSIM carries it on (see
        // `creep_forces_of_steel`).
        let fastsim_at = |a_m: f64, b_m: f64, k: &CreepCoefficients, c: &Creepages| {
            let input = FastsimInput {
                semi_axis_a_m: a_m,
                semi_axis_b_m: b_m,
                normal_force_n: patch.normal_force_n,
                friction: model.friction,
                creepages: *c,
                flexibilities: model.flexibilities(a_m, b_m, g, k, c, patch.normal_force_n),
                bound: model.bound,
            };
            match table.as_deref_mut() {
                Some(t) => t.creep_forces(&input),
                None => fastsim(&input, &model.grid),
            }
        };
        if let Some(forces) = creep_forces_of_steel(
            a,
            b,
            patch.normal_force_n,
            model.friction,
            material,
            &coefficients,
            creepages,
            fastsim_at,
        ) {
            return Ok((forces, coefficients));
        }
    }
    let input = FastsimInput {
        semi_axis_a_m: a,
        semi_axis_b_m: b,
        normal_force_n: patch.normal_force_n,
        friction: model.friction,
        creepages: *creepages,
        flexibilities: model.flexibilities(a, b, g, &coefficients, creepages, patch.normal_force_n),
        bound: model.bound,
    };
    let forces = match table {
        Some(t) => t.creep_forces(&input),
        None => fastsim(&input, &model.grid),
    };
    Ok((forces, coefficients))
}

#[cfg(test)]
mod tests {
    use super::*;

    const CREEP: Creepages = Creepages {
        longitudinal: 0.0,
        lateral: -6.25e-4,
        spin_1_per_m: 0.625,
    };

    /// The per-contact entry point equals the pieces called by hand.
    #[test]
    fn patch_entry_point_matches_pieces() {
        let material = CombinedMaterial::steel();
        let geometry = crate::contact::hertz::HertzGeometry::new(
            1.0 / 0.46,
            1.0 / 0.3,
            material.contact_modulus_pa,
        )
        .unwrap();
        let patch = geometry.patch_from_force(6e4).unwrap();
        let model = TangentialModel {
            friction: 0.4,
            bound: TractionBound::Parabolic,
            flexibility: FlexibilityModel::Kalker,
            grid: FastsimGrid::default(),
            evaluation: FastsimEvaluation::Direct,
        };
        let (r, c) = creep_forces_of_patch(&patch, &material, &CREEP, &model, None).unwrap();
        let flex = Flexibilities::kalker(
            patch.semi_axis_a_m,
            patch.semi_axis_b_m,
            material.shear_modulus_pa,
            &c,
        );
        let by_hand = fastsim(
            &FastsimInput {
                semi_axis_a_m: patch.semi_axis_a_m,
                semi_axis_b_m: patch.semi_axis_b_m,
                normal_force_n: 6e4,
                friction: 0.4,
                creepages: CREEP,
                flexibilities: flex,
                bound: TractionBound::Parabolic,
            },
            &FastsimGrid::default(),
        );
        assert_eq!(r, by_hand);
    }

    /// FASTSIM from its table where the exact table needs FASTSIM (beyond
    /// its axis ratios) changes the forces there by the FASTSIM table's
    /// interpolation error only, and inside the exact table's axis ratios
    /// not at all (no FASTSIM is evaluated there).
    #[test]
    fn exact_table_over_fastsim_table_differs_by_the_tables_interpolation_only() {
        let material = CombinedMaterial::steel();
        let direct = TangentialModel {
            friction: 0.4,
            bound: TractionBound::Parabolic,
            flexibility: FlexibilityModel::Kalker,
            grid: FastsimGrid::strips(32, 32),
            evaluation: FastsimEvaluation::ExactTable,
        };
        let tabulated = TangentialModel {
            evaluation: FastsimEvaluation::ExactTableOverFastsimTable,
            ..direct
        };
        let mut table = tabulated.new_table().expect("a FASTSIM table");
        let mut worst = 0.0f64;
        // Curvature sum along the rolling direction a wheel's (1/0.46 m);
        // across it from a near-conformal patch's (b/a > 4) over a tread's
        // to a flange root's (b/a down to 0.02 in the turnout runs).
        for (curvature_b_per_m, inside) in [
            (0.1, false),
            (1.0 / 0.3, true),
            (60.0, false),
            (400.0, false),
        ] {
            let geometry = crate::contact::hertz::HertzGeometry::new(
                1.0 / 0.46,
                curvature_b_per_m,
                material.contact_modulus_pa,
            )
            .unwrap();
            let patch = geometry.patch_from_force(5e4).unwrap();
            let ratio = patch.semi_axis_b_m / patch.semi_axis_a_m;
            assert_eq!(
                inside,
                (0.25..=4.0).contains(&ratio),
                "b/a = {ratio} not where the case is meant to be"
            );
            for k in 0..40 {
                let f = k as f64 / 39.0;
                let creep = Creepages {
                    longitudinal: 2e-3 * (f - 0.5),
                    lateral: -4e-3 * (1.0 - f) * (f - 0.2),
                    spin_1_per_m: 1.5 * (f - 0.4),
                };
                let (d, _) =
                    creep_forces_of_patch(&patch, &material, &creep, &direct, None).unwrap();
                let (t, _) =
                    creep_forces_of_patch(&patch, &material, &creep, &tabulated, Some(&mut table))
                        .unwrap();
                if inside {
                    assert_eq!(d, t, "b/a = {ratio}");
                }
                let mu_n = 0.4 * patch.normal_force_n;
                let e = (d.longitudinal_force_n - t.longitudinal_force_n)
                    .hypot(d.lateral_force_n - t.lateral_force_n)
                    / mu_n;
                worst = worst.max(e);
            }
        }
        eprintln!("largest difference {:.3} % of muN", 100.0 * worst);
        // The FASTSIM table on 32 x 32 against FASTSIM on 32 x 32 errs by
        // a fraction of a per cent of μN (fastsim_table's tests); the swap
        // must cost well under the exact table's 2 % target.
        assert!(worst < 0.005, "{worst}");
    }

    /// The per-contact call compiled for AVX (what a run on an AVX CPU
    /// takes) gives what its body compiled without AVX gives, to the bit:
    /// every evaluation, Kalker's coefficients and the forces, over patches
    /// inside and beyond the exact table's axis ratios and creepages of
    /// both signs from well inside adhesion to full slip, and the
    /// degenerate inputs (no load, zero creepage).
    #[test]
    fn creep_forces_with_avx_are_those_without_to_the_bit() {
        let material = CombinedMaterial::steel();
        let mut random = crate::random::SplitMix64::new(41);
        let mut next = || random.next_f64();
        let base = TangentialModel {
            friction: 0.4,
            bound: TractionBound::Parabolic,
            flexibility: FlexibilityModel::Kalker,
            grid: FastsimGrid::strips(16, 16),
            evaluation: FastsimEvaluation::ExactTable,
        };
        let models = [
            base,
            TangentialModel {
                evaluation: FastsimEvaluation::ExactTableOverFastsimTable,
                ..base
            },
            TangentialModel {
                evaluation: FastsimEvaluation::Table,
                ..base
            },
            TangentialModel {
                evaluation: FastsimEvaluation::Direct,
                flexibility: FlexibilityModel::Blended,
                ..base
            },
        ];
        let mut tables: Vec<_> = models.iter().map(|m| m.new_table()).collect();
        let bits = |r: Result<(CreepForces, CreepCoefficients), KalkerError>| {
            r.map(|(f, k)| {
                (
                    [
                        f.longitudinal_force_n,
                        f.lateral_force_n,
                        f.spin_moment_nm,
                        f.slip_area_fraction,
                        f.frictional_power_per_speed_n,
                    ]
                    .map(f64::to_bits),
                    [k.c11, k.c22, k.c23, k.c33].map(f64::to_bits),
                )
            })
        };
        let mut compared = 0;
        for k in 0..3000 {
            // Curvatures across the rolling direction from a near-conformal
            // patch's to a flange root's: b/a from about 8 to 0.02.
            let curvature_b = (0.05f64.ln() + next() * (500.0f64 / 0.05).ln()).exp();
            let geometry = crate::contact::hertz::HertzGeometry::new(
                1.0 / 0.46,
                curvature_b,
                material.contact_modulus_pa,
            )
            .unwrap();
            let mut patch = geometry.patch_from_force(1e3 + 1.2e5 * next()).unwrap();
            if k % 100 == 0 {
                patch.normal_force_n = 0.0;
            }
            let scale = (1e-6f64.ln() + next() * 1e4f64.ln()).exp();
            let creep = if k % 50 == 1 {
                Creepages::default()
            } else {
                Creepages {
                    longitudinal: scale * (2.0 * next() - 1.0),
                    lateral: scale * (2.0 * next() - 1.0),
                    spin_1_per_m: 300.0 * scale * (2.0 * next() - 1.0),
                }
            };
            for (model, table) in models.iter().zip(tables.iter_mut()) {
                let with = creep_forces_of_patch(&patch, &material, &creep, model, table.as_mut());
                let without =
                    creep_forces_of_patch_body(&patch, &material, &creep, model, table.as_mut());
                assert_eq!(bits(with), bits(without), "{patch:?} {creep:?} {model:?}");
                compared += 1;
            }
        }
        assert!(compared > 10_000, "{compared}");
    }
}
