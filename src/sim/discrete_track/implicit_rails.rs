//! The implicit creep damping of the rails under the wheels (the module
//! docs of `discrete_track`): the lateral rail DOFs under the wheels are
//! advanced by the trapezoidal rule in one small dense solve per step.

use super::*;

/// Scratch and memory of the implicit creep damping (module docs).
#[derive(Debug, Clone, Default)]
pub(super) struct ImplicitRails {
    /// This step's DOFs (track numbering).
    dofs: Vec<usize>,
    /// The last step's.
    previous_dofs: Vec<usize>,
    /// Each track DOF's place in `dofs`, `usize::MAX` if not there.
    local: Vec<usize>,
    /// Per wheel: its damping `Σ c cos²δ` and its DOFs' places and weights.
    entries: Vec<(f64, [(usize, f64); 6])>,
    /// `C` over one block of `dofs`, row-major; the block's system matrix
    /// (then its factor); its right-hand side (then its new velocities).
    c: Vec<f64>,
    jacobian: Vec<f64>,
    rhs: Vec<f64>,
    /// Scratch of the solve: each row's first non-zero column.
    envelope: Vec<usize>,
    /// The blocks of `dofs` that C couples, `(first, one past the last)`.
    blocks: Vec<(usize, usize)>,
    /// The blocks' new velocities, in `dofs`' order.
    velocities: Vec<f64>,
    /// Scratch: one block's last-step velocities `v_n`, in its order.
    v_old: Vec<f64>,
    /// By track DOF: this step's `f_n`, the last step's (`f_n−1`) [N].
    force_n: Vec<f64>,
    previous_force_n: Vec<f64>,
}

impl ImplicitRails {
    /// Empty scratch for a track of `dof_count` DOFs.
    pub(super) fn new(dof_count: usize) -> Self {
        Self {
            local: vec![usize::MAX; dof_count],
            force_n: vec![0.0; dof_count],
            previous_force_n: vec![0.0; dof_count],
            ..Self::default()
        }
    }
}

/// Solves `A x = b` in place for the symmetric positive definite `A`
/// (`n × n`, row-major, overwritten by its Cholesky factor); `false` if `A`
/// is not positive definite. `first` is scratch.
///
/// The factorisation works within `A`'s envelope: row `i` of the factor is
/// zero left of row `i`'s first non-zero entry (`first[i]`), so the sums
/// start there and the entries outside are left as they are (zero). The
/// terms left out are products with an exact zero factor, `+0.0` (an entry
/// of `A` is a sum of products, never `-0.0`, and so is every partial sum
/// below), whose subtraction changes no sum: the factor is the full loop's,
/// bit for bit. `advance_rails` hands it one block of the wheels' rail DOFs
/// at a time (a wheel's 6 × 6 with the rails' roll), within which a wheel's
/// element may still leave zeros.
fn cholesky_solve(a: &mut [f64], b: &mut [f64], n: usize, first: &mut Vec<usize>) -> bool {
    // A wheel alone on its rail element makes a 6 × 6 block (its element's
    // four lateral DOFs and two rolls): that size compiled on its own, its
    // loops' bounds known (the same loops, so the same bits).
    if n == 6 {
        cholesky_solve_of_order(a, b, 6, first)
    } else {
        cholesky_solve_of_order(a, b, n, first)
    }
}

/// [`cholesky_solve`]'s loops, inlined into each of its calls.
#[inline(always)]
fn cholesky_solve_of_order(a: &mut [f64], b: &mut [f64], n: usize, first: &mut Vec<usize>) -> bool {
    let (a, b) = (&mut a[..n * n], &mut b[..n]);
    first.clear();
    first.extend((0..n).map(|i| (0..i).find(|&k| a[i * n + k] != 0.0).unwrap_or(i)));
    for j in 0..n {
        let fj = first[j];
        let mut d = a[j * n + j];
        for k in fj..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let fi = first[i];
            if fi > j {
                continue;
            }
            let mut s = a[i * n + j];
            for k in fi.max(fj)..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[k * n + i] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    true
}

/// The runs of local DOFs that the wheels' `entries` couple, `(first, one
/// past the last)`, in order, into `blocks`: no entry couples a block to
/// another. The entries come in the order their DOFs were numbered, so a
/// block only ever grows at its end or merges with the blocks before it.
fn coupled_blocks(entries: &[(f64, [(usize, f64); 6])], blocks: &mut Vec<(usize, usize)>) {
    blocks.clear();
    for (_, e) in entries {
        let lo = e.iter().map(|&(i, _)| i).min().unwrap_or(0);
        let hi = e.iter().map(|&(i, _)| i).max().unwrap_or(0) + 1;
        let (mut start, mut end) = (lo, hi);
        while let Some(&(a, b)) = blocks.last() {
            if b <= lo {
                break;
            }
            (start, end) = (start.min(a), end.max(b));
            blocks.pop();
        }
        blocks.push((start, end));
    }
}

impl DiscreteTrackModel {
    /// The implicit creep damping of the rails under the wheels (module
    /// docs): corrects their lateral velocities in `step`.
    pub(super) fn advance_rails(
        &mut self,
        context: &ImplicitContext<'_>,
        step: &mut ImplicitStep<'_>,
    ) {
        if !self.has_implicit_dofs() {
            return;
        }
        let o = context.track_offset;
        let (h, phi) = (step.step_s, step.phi);
        let r = &mut self.rails;
        // The DOFs: the lateral rail DOFs of every loaded wheel's element,
        // each once, and C over them.
        r.dofs.clear();
        r.c.clear();
        let add = |r: &mut ImplicitRails, d: usize| -> usize {
            if r.local[d] == usize::MAX {
                r.local[d] = r.dofs.len();
                r.dofs.push(d);
            }
            r.local[d]
        };
        let mut entries: [(usize, f64); 6] = [(0, 0.0); 6];
        r.entries.clear();
        for load in &self.loads {
            let Some(weights) = memo_weights(
                &self.weights_memo,
                &self.track,
                self.lateral.as_ref(),
                load.wheelset,
                rail_of(load.side),
                load.s_m,
            ) else {
                continue;
            };
            let wheel = &context.wheels[load.wheelset][load.side as usize];
            let c: f64 = wheel.points[..wheel.count]
                .iter()
                .filter(|p| p.normal_force_n > 0.0)
                .map(|p| p.lateral_creep_damping_n_s_per_m * p.contact_angle_rad.cos().powi(2))
                .sum();
            if c <= 0.0 {
                continue;
            }
            for (e, &(d, w)) in entries.iter_mut().zip(&weights.head_lateral()) {
                *e = (add(r, d), w);
            }
            r.entries.push((c, entries));
        }
        let n = r.dofs.len();
        // The wheels' DOFs make C block diagonal (a wheel's rail element
        // shares no DOF with another wheel's unless two wheels load one
        // element): each block, a run of `dofs` that no entry couples to
        // the rest, is solved on its own. Within a block the arithmetic is
        // the whole matrix's (the envelope solve skips the blocks' zeros as
        // exact `+0.0` terms), at a block's m² work instead of n².
        coupled_blocks(&r.entries, &mut r.blocks);
        let mut solved = true;
        // A block's entries are a run of `entries` that follows the last
        // block's (`coupled_blocks`: a block only grows at its end or
        // merges with the blocks before it), so each block takes the run
        // from where the last one ended instead of testing every entry.
        let mut next_entry = 0;
        for k in 0..r.blocks.len() {
            let (a, b) = r.blocks[k];
            let m = b - a;
            r.c.clear();
            r.c.resize(m * m, 0.0);
            let first_entry = next_entry;
            while next_entry < r.entries.len() && (a..b).contains(&r.entries[next_entry].1[0].0) {
                next_entry += 1;
            }
            for &(c, e) in &r.entries[first_entry..next_entry] {
                for &(i, wi) in &e {
                    let row = &mut r.c[(i - a) * m..(i - a + 1) * m];
                    for &(j, wj) in &e {
                        row[j - a] += c * wi * wj;
                    }
                }
            }
            // f_n = −C v_n on I; the system (M + h/2 C) v = M v_Zhai − h
            // (1 + φ) f_n + h φ f_n−1 + h/2 f_n.
            r.v_old.clear();
            r.v_old
                .extend(r.dofs[a..b].iter().map(|&d| step.v_old[o + d]));
            r.rhs.clear();
            for i in 0..m {
                let d = r.dofs[a + i];
                let f_n: f64 = -r.c[i * m..(i + 1) * m]
                    .iter()
                    .zip(&r.v_old)
                    .map(|(c, v)| c * v)
                    .sum::<f64>();
                r.rhs.push(
                    self.mass[d] * step.v[o + d] - h * (1.0 + phi) * f_n
                        + h * phi * r.previous_force_n[d]
                        + 0.5 * h * f_n,
                );
                r.force_n[d] = f_n;
            }
            r.jacobian.clear();
            r.jacobian.extend(r.c.iter().map(|c| 0.5 * h * c));
            for i in 0..m {
                r.jacobian[i * m + i] += self.mass[r.dofs[a + i]];
            }
            if cholesky_solve(&mut r.jacobian, &mut r.rhs, m, &mut r.envelope) {
                r.velocities.extend_from_slice(&r.rhs);
            } else {
                solved = false;
            }
        }
        assert_eq!(next_entry, r.entries.len(), "every entry in a block");
        // The DOFs that have left I: their f_n is nil.
        for &d in &r.previous_dofs {
            if r.local[d] == usize::MAX {
                step.v[o + d] += h * phi * r.previous_force_n[d] / self.mass[d];
            }
        }
        if solved {
            for i in 0..n {
                step.v[o + r.dofs[i]] = r.velocities[i];
            }
        }
        r.velocities.clear();
        // This step's f_n is the next step's f_n−1.
        for &d in &r.previous_dofs {
            r.previous_force_n[d] = 0.0;
        }
        for &d in &r.dofs {
            r.previous_force_n[d] = r.force_n[d];
            r.force_n[d] = 0.0;
            r.local[d] = usize::MAX;
        }
        std::mem::swap(&mut r.previous_dofs, &mut r.dofs);
    }

    /// The creep damping forces of the last step on the rails' lateral DOFs
    /// (track numbering), for a travelling window to carry over when it
    /// moves: `(DOF, force)`.
    pub fn rail_damping_memory(&self) -> Vec<(usize, f64)> {
        self.rails
            .previous_dofs
            .iter()
            .map(|&d| (d, self.rails.previous_force_n[d]))
            .collect()
    }

    /// Sets what [`Self::rail_damping_memory`] gave (DOFs renumbered by the
    /// caller; those beyond the track are dropped).
    pub fn set_rail_damping_memory(&mut self, memory: &[(usize, f64)]) {
        let r = &mut self.rails;
        for &d in &r.previous_dofs {
            r.previous_force_n[d] = 0.0;
        }
        r.previous_dofs.clear();
        for &(d, f) in memory {
            if d < r.previous_force_n.len() {
                r.previous_force_n[d] = f;
                r.previous_dofs.push(d);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{cholesky_solve, coupled_blocks};
    use crate::random::SplitMix64;

    /// The textbook loops over the whole matrix, as the solve was first
    /// written: the reference the envelope must match bit for bit.
    fn dense_cholesky_solve(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
        for j in 0..n {
            let mut d = a[j * n + j];
            for k in 0..j {
                d -= a[j * n + k] * a[j * n + k];
            }
            if d.is_nan() || d <= 0.0 {
                return false;
            }
            let d = d.sqrt();
            a[j * n + j] = d;
            for i in j + 1..n {
                let mut s = a[i * n + j];
                for k in 0..j {
                    s -= a[i * n + k] * a[j * n + k];
                }
                a[i * n + j] = s / d;
            }
        }
        for i in 0..n {
            let mut s = b[i];
            for k in 0..i {
                s -= a[i * n + k] * b[k];
            }
            b[i] = s / a[i * n + i];
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for k in i + 1..n {
                s -= a[k * n + i] * b[k];
            }
            b[i] = s / a[i * n + i];
        }
        true
    }

    /// Matrices as the rails make them (masses on the diagonal, each wheel's
    /// damping `c w wᵀ` over four DOFs, wheels sharing DOFs or not, DOFs in
    /// any order): the envelope's solve is the dense one's, bit for bit.
    /// Wheels on elements of their own are blocks of their own; a wheel
    /// sharing a DOF with earlier ones merges their blocks, and the blocks
    /// cover every DOF once.
    #[test]
    fn coupled_blocks_split_the_dofs_where_no_wheel_couples_them() {
        let wheel = |dofs: [usize; 6]| (1.0, dofs.map(|d| (d, 0.5)));
        let mut blocks = Vec::new();
        coupled_blocks(
            &[wheel([0, 1, 2, 3, 4, 5]), wheel([6, 7, 8, 9, 10, 11])],
            &mut blocks,
        );
        assert_eq!(blocks, [(0, 6), (6, 12)]);
        coupled_blocks(
            &[
                wheel([0, 1, 2, 3, 4, 5]),
                wheel([6, 7, 8, 9, 10, 11]),
                wheel([12, 13, 14, 15, 16, 17]),
                // Two wheels on one element: shares DOF 7 of the second.
                wheel([7, 18, 19, 20, 21, 22]),
            ],
            &mut blocks,
        );
        assert_eq!(blocks, [(0, 6), (6, 23)]);
        coupled_blocks(&[], &mut blocks);
        assert!(blocks.is_empty());
    }

    #[test]
    fn the_envelope_solve_is_the_dense_one_bit_for_bit() {
        let mut rng = SplitMix64::new(21);
        let mut first = Vec::new();
        for case in 0..200 {
            let n = 4 + rng.below(29);
            let mut a = vec![0.0; n * n];
            for _ in 0..1 + rng.below(8) {
                let dofs: Vec<usize> = (0..4).map(|_| rng.below(n)).collect();
                let w: Vec<f64> = (0..4).map(|_| rng.next_f64() - 0.5).collect();
                let c = 1e5 * rng.next_f64();
                for (&i, wi) in dofs.iter().zip(&w) {
                    for (&j, wj) in dofs.iter().zip(&w) {
                        a[i * n + j] += 0.5e-4 * c * wi * wj;
                    }
                }
            }
            for i in 0..n {
                a[i * n + i] += 10.0 + 100.0 * rng.next_f64();
            }
            let b: Vec<f64> = (0..n).map(|_| rng.next_f64() - 0.5).collect();
            let (mut a1, mut b1) = (a.clone(), b.clone());
            let (mut a2, mut b2) = (a, b);
            assert!(dense_cholesky_solve(&mut a1, &mut b1, n));
            assert!(cholesky_solve(&mut a2, &mut b2, n, &mut first));
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&b1), bits(&b2), "case {case}, n = {n}");
            for i in 0..n {
                for j in 0..=i {
                    assert_eq!(a1[i * n + j].to_bits(), a2[i * n + j].to_bits());
                }
            }
        }
    }
}
