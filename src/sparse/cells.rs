//! `y = A x + B z` for matrices whose DOFs come in cells (a track's DOFs
//! sleeper by sleeper), as a few dense diagonals of cells: the same sums as
//! [`SymmetricPair::mul_add`], bit for bit, [`LANES`] rows at a time.
//!
//! The DOFs form groups; group `g` numbers its DOFs `offset_g + width_g i +
//! c` for cell `i` and place `c` in the cell (a discrete track: six vertical
//! DOFs a sleeper, then seven lateral ones). A row's DOF is then a *role*
//! (its group and place) at a cell `i`, and each of its entries is a *term*:
//! a column's role at the cell `i + δ`. The rows of one role have the same
//! terms at every cell (a track's sleepers are coupled the same way to their
//! neighbours), so the product of one role is, for each term, a product of
//! two contiguous arrays along the cells: the matrices' values of the term
//! at each cell, and `x`'s values of the column's role, gathered once per
//! call into one array per role (`x` transposed, cell-major to role-major).
//! [`LANES`] cells at a time make as many independent sums in two AVX
//! registers.
//!
//! **The same bits.** Row `i`'s sum is accumulated from `+0.0` over its
//! terms in column order (the terms sorted by group, `δ`, place: that is
//! the column order at every cell), each term `a x_j + b z_j` as in
//! [`SymmetricPair::mul_add`]. A role's terms are the union over its cells,
//! so a row may have terms its matrices do not store: their values are
//! `0.0`, so they add `±0.0`, which changes no sum (a sum that starts at
//! `+0.0` is never `−0.0` in round-to-nearest, and `s + ±0.0 = s` for every
//! other `s`), with `x` finite. Cells before the first and after the last
//! read zeros from the gathered arrays' margins.

use super::SymmetricPair;

/// Cells computed at once: two AVX registers of `f64`.
const LANES: usize = 8;

/// How the DOFs of a matrix come in cells ([`CellPair`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CellLayout {
    /// Number of cells.
    pub cells: usize,
    /// The groups, in the DOFs' order: `(first DOF, DOFs a cell)`. Group
    /// `g` holds DOFs `first_g + width_g i + c`, `i < cells`, `c < width_g`;
    /// the groups follow each other and cover the matrix.
    pub groups: Vec<(usize, usize)>,
}

impl CellLayout {
    /// The role (index over all groups' places) and cell of `dof`, with
    /// the role's group.
    fn decode(&self, dof: usize) -> (usize, usize, usize) {
        let mut role0 = 0;
        for (g, &(first, width)) in self.groups.iter().enumerate() {
            if dof >= first && dof < first + width * self.cells {
                let (i, c) = ((dof - first) / width, (dof - first) % width);
                return (g, role0 + c, i);
            }
            role0 += width;
        }
        unreachable!("the groups cover the matrix (checked in CellPair::new)")
    }
}

/// One role's terms and values.
#[derive(Debug, Clone, PartialEq)]
struct Role {
    /// The role's group and place: its DOF at cell `i` is `first + width i`.
    first: usize,
    width: usize,
    /// Each term's start in the gathered arrays for cell 0 (the column's
    /// role's array, shifted by `δ`), in column order.
    terms: Vec<usize>,
    /// The terms' values, chunk by chunk of [`LANES`] cells, then term by
    /// term, then cell: `[chunk][term][lane]` (zero where not stored).
    a: Vec<f64>,
    b: Vec<f64>,
}

/// `y = A x + B z` of a [`SymmetricPair`] over a [`CellLayout`] (module
/// docs), with its scratch for the gathered `x` and `z`.
#[derive(Debug, Clone, PartialEq)]
pub struct CellPair {
    n: usize,
    cells: usize,
    chunks: usize,
    /// The widest coupling in cells, `max |δ|`: the gathered arrays'
    /// margin on each side.
    margin: usize,
    /// Length of one role's gathered array: the margins and the cells
    /// rounded up to whole chunks.
    stride: usize,
    /// The groups, `(first DOF, DOFs a cell)` ([`CellLayout::groups`]);
    /// group `g`'s roles are the `width_g` after the earlier groups'.
    groups: Vec<(usize, usize)>,
    roles: Vec<Role>,
    /// Scratch: `x` and `z` gathered, role by role (zeros in the margins).
    xs: Vec<f64>,
    zs: Vec<f64>,
}

impl CellPair {
    /// The product of `pair` over `layout`; `None` when the layout does not
    /// describe the matrices (the groups do not cover them) or the cells
    /// would store more than twice the matrices' entries (the pattern is
    /// not the same from cell to cell).
    pub fn new(pair: &SymmetricPair, layout: &CellLayout) -> Option<Self> {
        let n = pair.row_ptr.len() - 1;
        let cells = layout.cells;
        let mut next = 0;
        for &(first, width) in &layout.groups {
            if first != next || width == 0 {
                return None;
            }
            next = first + width * cells;
        }
        if next != n || cells == 0 {
            return None;
        }
        let roles_n: usize = layout.groups.iter().map(|g| g.1).sum();
        // Each role's terms: (column's group, δ, column's role), in column order.
        let mut keys: Vec<Vec<(usize, isize, usize)>> = vec![Vec::new(); roles_n];
        let mut margin = 0usize;
        for row in 0..n {
            let (_, r, i) = layout.decode(row);
            for k in pair.row_ptr[row]..pair.row_ptr[row + 1] {
                let (g, rc, ic) = layout.decode(pair.col_idx[k] as usize);
                let delta = ic as isize - i as isize;
                margin = margin.max(delta.unsigned_abs());
                keys[r].push((g, delta, rc));
            }
        }
        for k in &mut keys {
            k.sort_unstable();
            k.dedup();
        }
        let stored: usize = keys.iter().map(|k| k.len() * cells).sum();
        if stored > 2 * pair.col_idx.len() {
            return None;
        }
        let chunks = cells.div_ceil(LANES);
        let stride = chunks * LANES + 2 * margin;
        // Role `r`'s DOF at cell `i` is `first_r + width_r i`.
        let mut gather = Vec::with_capacity(roles_n);
        for &(first, width) in &layout.groups {
            for c in 0..width {
                gather.push((first + c, width));
            }
        }
        let mut roles: Vec<Role> = keys
            .iter()
            .enumerate()
            .map(|(r, terms)| Role {
                first: gather[r].0,
                width: gather[r].1,
                terms: terms
                    .iter()
                    .map(|&(_, d, rc)| (rc * stride + margin).wrapping_add_signed(d))
                    .collect(),
                a: vec![0.0; chunks * terms.len() * LANES],
                b: vec![0.0; chunks * terms.len() * LANES],
            })
            .collect();
        for row in 0..n {
            let (_, r, i) = layout.decode(row);
            for k in pair.row_ptr[row]..pair.row_ptr[row + 1] {
                let (g, rc, ic) = layout.decode(pair.col_idx[k] as usize);
                let key = (g, ic as isize - i as isize, rc);
                let t = keys[r]
                    .binary_search(&key)
                    .expect("every entry has its term");
                let role = &mut roles[r];
                let at = ((i / LANES) * keys[r].len() + t) * LANES + i % LANES;
                role.a[at] = pair.a[k];
                role.b[at] = pair.b[k];
            }
        }
        Some(Self {
            n,
            cells,
            chunks,
            margin,
            stride,
            groups: layout.groups.clone(),
            roles,
            xs: vec![0.0; roles_n * stride],
            zs: vec![0.0; roles_n * stride],
        })
    }

    /// Values it stores (terms × cells, both matrices counted once).
    pub fn stored(&self) -> usize {
        self.roles.iter().map(|r| r.terms.len() * self.cells).sum()
    }

    /// `y = A x + B z`, the same bits as [`SymmetricPair::mul_add`] for
    /// finite `x` and `z` (module docs).
    pub fn mul_add(&mut self, x: &[f64], z: &[f64], y: &mut [f64]) {
        let n = self.n;
        assert!(
            x.len() >= n && z.len() >= n && y.len() >= n,
            "vectors of the matrices' order"
        );
        // `x` and `z` gathered role by role: role `r0 + c`'s array holds
        // place `c` of each cell of the group whose roles start at `r0`.
        let (stride, margin, cells) = (self.stride, self.margin, self.cells);
        assert!(self.xs.len() == self.zs.len());
        let mut r0 = 0;
        for &(first, width) in &self.groups {
            assert!(first + width * cells <= n && (r0 + width) * stride <= self.xs.len());
            for c in 0..width {
                let dst = (r0 + c) * stride + margin;
                for i in 0..cells {
                    let src = first + c + width * i;
                    // SAFETY: `src < first + width * cells <= n <= x.len(),
                    // z.len()` and `dst + i < (r0 + width) * stride <=
                    // xs.len() == zs.len()` (asserted: `margin + cells <=
                    // stride`); the checked copy cost as much as the
                    // products' loop.
                    unsafe {
                        *self.xs.get_unchecked_mut(dst + i) = *x.get_unchecked(src);
                        *self.zs.get_unchecked_mut(dst + i) = *z.get_unchecked(src);
                    }
                }
            }
            r0 += width;
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX (checked just now).
            unsafe { self.products_avx(y) };
            return;
        }
        self.products(y);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn products_avx(&self, y: &mut [f64]) {
        assert!(y.len() >= self.n);
        self.products(y);
    }

    /// The roles' sums from the gathered arrays into `y`.
    #[inline(always)]
    fn products(&self, y: &mut [f64]) {
        assert!(y.len() >= self.n);
        let (xs, zs) = (&self.xs[..], &self.zs[..]);
        for role in &self.roles {
            let nt = role.terms.len();
            assert!(role.a.len() == self.chunks * nt * LANES && role.b.len() == role.a.len());
            for ch in 0..self.chunks {
                let mut acc = [0.0f64; LANES];
                let base = ch * LANES;
                let values = ch * nt * LANES;
                for (t, &start) in role.terms.iter().enumerate() {
                    let (s, v) = (start + base, values + t * LANES);
                    // SAFETY: `v + LANES <= chunks * nt * LANES` (asserted
                    // above) for `a` and `b`; a term's start is
                    // `role * stride + margin + δ` with `|δ| <= margin` and
                    // `base + LANES <= chunks * LANES`, so `s + LANES <=
                    // role * stride + stride <= xs.len() == zs.len()`. The
                    // unchecked reads keep each array's lanes whole vector
                    // loads; the arithmetic is the checked loop's.
                    let (a, b, x, z) = unsafe {
                        (
                            lanes(role.a.get_unchecked(v..v + LANES)),
                            lanes(role.b.get_unchecked(v..v + LANES)),
                            lanes(xs.get_unchecked(s..s + LANES)),
                            lanes(zs.get_unchecked(s..s + LANES)),
                        )
                    };
                    for l in 0..LANES {
                        acc[l] += a[l] * x[l] + b[l] * z[l];
                    }
                }
                if base + LANES <= self.cells {
                    for (l, &sum) in acc.iter().enumerate() {
                        // SAFETY: cell `base + l < cells`, so the role's
                        // DOF there is below `n <= y.len()` (asserted).
                        unsafe { *y.get_unchecked_mut(role.first + role.width * (base + l)) = sum };
                    }
                } else {
                    for (l, &sum) in acc.iter().enumerate() {
                        if base + l < self.cells {
                            y[role.first + role.width * (base + l)] = sum;
                        }
                    }
                }
            }
        }
    }
}

/// A slice of [`LANES`] values as an array (the length is known where it
/// is called, so the check folds away).
#[inline(always)]
fn lanes(s: &[f64]) -> &[f64; LANES] {
    s.try_into().expect("LANES values")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sparse::TripletBuilder;

    /// A chain of cells of two groups (widths 3 and 2) coupled to their
    /// neighbours and across the groups, with a few entries missing at some
    /// cells: the cell product is the pair's, bit for bit, on vectors of
    /// both signs, zeros and magnitudes far apart.
    #[test]
    fn the_cell_product_is_the_pairs_bit_for_bit() {
        let cells = 11;
        let (w0, w1) = (3, 2);
        let n = (w0 + w1) * cells;
        let dof = |g: usize, i: usize, c: usize| {
            if g == 0 {
                w0 * i + c
            } else {
                w0 * cells + w1 * i + c
            }
        };
        let mut random = crate::random::SplitMix64::new(0x9e37_79b9_7f4a_7c15);
        let mut rnd = || random.next_f64() - 0.5;
        let mut ka = TripletBuilder::new(n);
        let mut kb = TripletBuilder::new(n);
        for i in 0..cells {
            for (g, w) in [(0, w0), (1, w1)] {
                for c in 0..w {
                    let d = dof(g, i, c);
                    ka.add(d, d, 10.0 + rnd());
                    kb.add(d, d, 1.0 + rnd());
                    if i + 1 < cells && !(i == 4 && c == 1) {
                        for c2 in 0..w {
                            let e = dof(g, i + 1, c2);
                            let (p, q) = (rnd() * 1e3, rnd());
                            ka.add(d, e, p);
                            ka.add(e, d, p);
                            kb.add(d, e, q);
                            kb.add(e, d, q);
                        }
                    }
                }
            }
            // Across the groups at one cell.
            let (d, e) = (dof(0, i, 2), dof(1, i, 1));
            let p = rnd() * 1e-3;
            ka.add(d, e, p);
            ka.add(e, d, p);
        }
        let pair = SymmetricPair::new(&ka.build(), &kb.build());
        let layout = CellLayout {
            cells,
            groups: vec![(0, w0), (w0 * cells, w1)],
        };
        let mut cell = CellPair::new(&pair, &layout).expect("the layout fits");
        for trial in 0..50usize {
            let scale = 10f64.powi((trial % 7) as i32 - 3);
            let mut x: Vec<f64> = (0..n).map(|_| rnd() * scale).collect();
            let z: Vec<f64> = (0..n).map(|_| rnd()).collect();
            x[trial % n] = 0.0;
            x[(trial * 7) % n] = -0.0;
            let (mut want, mut got) = (vec![0.0; n], vec![1.0; n]);
            pair.mul_add(&x, &z, &mut want);
            cell.mul_add(&x, &z, &mut got);
            let bits = |v: &[f64]| v.iter().map(|q| q.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&got), bits(&want), "trial {trial}");
        }
    }

    /// A layout that does not cover the matrix, or whose cells would hold
    /// far more than the matrix stores, is refused.
    #[test]
    fn layouts_that_do_not_fit_are_refused() {
        let n = 8;
        let mut k = TripletBuilder::new(n);
        for d in 0..n {
            k.add(d, d, 1.0);
        }
        k.add(0, 7, 1.0);
        k.add(7, 0, 1.0);
        let pair = SymmetricPair::new(&k.build(), &k.build());
        let short = CellLayout {
            cells: 3,
            groups: vec![(0, 2)],
        };
        assert!(CellPair::new(&pair, &short).is_none());
        // Cells of one DOF: the corner entry makes every row's terms span
        // the whole chain.
        let wide = CellLayout {
            cells: 8,
            groups: vec![(0, 1)],
        };
        assert!(CellPair::new(&pair, &wide).is_none());
    }
}
