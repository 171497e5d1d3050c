//! Compressed sparse column matrices assembled from triplets.

use std::collections::BTreeMap;

mod cells;
pub use cells::{CellLayout, CellPair};

/// Accumulates matrix entries; repeated positions are summed.
#[derive(Debug, Clone, Default)]
pub struct TripletBuilder {
    n: usize,
    entries: BTreeMap<(usize, usize), f64>,
}

impl TripletBuilder {
    /// An empty `n × n` matrix.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            entries: BTreeMap::new(),
        }
    }

    /// Adds `value` at (`row`, `col`).
    pub fn add(&mut self, row: usize, col: usize, value: f64) {
        assert!(row < self.n && col < self.n, "entry outside the matrix");
        // Ordered by column then row: the CSC order.
        *self.entries.entry((col, row)).or_insert(0.0) += value;
    }

    /// Adds the symmetric coupling of a spring of stiffness `k` between the
    /// displacement combinations `a·u` and `b·u`: `k (a−b)(a−b)ᵀ`, given as
    /// `(dof, weight)` pairs.
    pub fn add_spring(&mut self, k: f64, dofs: &[(usize, f64)]) {
        for &(i, wi) in dofs {
            for &(j, wj) in dofs {
                self.add(i, j, k * wi * wj);
            }
        }
    }

    /// Adds a dense element matrix `ke` over the global DOFs `dofs`.
    pub fn add_element<const N: usize>(&mut self, ke: &[[f64; N]; N], dofs: &[usize; N]) {
        for (a, &da) in dofs.iter().enumerate() {
            for (b, &db) in dofs.iter().enumerate() {
                self.add(da, db, ke[a][b]);
            }
        }
    }

    /// The compressed matrix.
    pub fn build(&self) -> Csc {
        let mut col_ptr = vec![0usize; self.n + 1];
        let mut row_idx = Vec::with_capacity(self.entries.len());
        let mut values = Vec::with_capacity(self.entries.len());
        for (&(col, row), &v) in &self.entries {
            col_ptr[col + 1] += 1;
            row_idx.push(row);
            values.push(v);
        }
        for c in 0..self.n {
            col_ptr[c + 1] += col_ptr[c];
        }
        Csc {
            n: self.n,
            col_ptr,
            row_idx,
            values,
        }
    }
}

/// A square sparse matrix in compressed sparse column form, rows sorted in
/// each column.
#[derive(Debug, Clone, PartialEq)]
pub struct Csc {
    /// Order of the matrix.
    pub n: usize,
    /// Start of each column in `row_idx` / `values` (length `n + 1`).
    pub col_ptr: Vec<usize>,
    /// Row of each stored entry.
    pub row_idx: Vec<usize>,
    /// Value of each stored entry.
    pub values: Vec<f64>,
}

impl Csc {
    /// The entry at (`row`, `col`), zero where none is stored.
    pub fn get(&self, row: usize, col: usize) -> f64 {
        let range = self.col_ptr[col]..self.col_ptr[col + 1];
        match self.row_idx[range.clone()].binary_search(&row) {
            Ok(k) => self.values[range.start + k],
            Err(_) => 0.0,
        }
    }

    /// `y = A x`.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        for (col, &xc) in x.iter().enumerate().take(self.n) {
            for k in self.col_ptr[col]..self.col_ptr[col + 1] {
                y[self.row_idx[k]] += self.values[k] * xc;
            }
        }
    }

    /// The diagonal.
    pub fn diagonal(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.get(i, i)).collect()
    }

    /// Whether every stored entry off the diagonal is zero.
    pub fn is_diagonal(&self) -> bool {
        (0..self.n).all(|col| {
            (self.col_ptr[col]..self.col_ptr[col + 1])
                .all(|k| self.row_idx[k] == col || self.values[k] == 0.0)
        })
    }

    /// Whether the matrix equals its transpose to `relative` of its largest entry.
    pub fn is_symmetric(&self, relative: f64) -> bool {
        let scale = self.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        (0..self.n).all(|col| {
            (self.col_ptr[col]..self.col_ptr[col + 1]).all(|k| {
                let row = self.row_idx[k];
                (self.values[k] - self.get(col, row)).abs() <= relative * scale
            })
        })
    }

    /// `y = A x` for a symmetric `A`, row by row: column `i` holds row `i`,
    /// so each `y_i` is one gathered dot product, written once (faster than
    /// the scattering [`Self::mul_vec`] in a time-step loop).
    pub fn mul_vec_symmetric(&self, x: &[f64], y: &mut [f64]) {
        for (i, yi) in y.iter_mut().enumerate().take(self.n) {
            let range = self.col_ptr[i]..self.col_ptr[i + 1];
            *yi = self.row_idx[range.clone()]
                .iter()
                .zip(&self.values[range])
                .map(|(&r, &a)| a * x[r])
                .sum();
        }
    }

    /// The stored entries of column `col`, `(row, value)`, by row.
    pub fn column(&self, col: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let range = self.col_ptr[col]..self.col_ptr[col + 1];
        self.row_idx[range.clone()]
            .iter()
            .copied()
            .zip(self.values[range].iter().copied())
    }

    /// Every stored entry, `(row, col, value)`, column by column.
    pub fn entries(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        (0..self.n).flat_map(move |col| self.column(col).map(move |(row, v)| (row, col, v)))
    }

    /// Solves `A x = b` in place by a sparse LU with partial pivoting (faer);
    /// `None` if `A` is singular or the solution is not finite. To solve
    /// many matrices of one pattern, [`LuSolver`] keeps the analysis.
    pub fn solve(&self, b: &mut [f64]) -> Option<()> {
        LuSolver::default().solve(self, b)
    }

    /// `u · (A v)`.
    pub fn quadratic_form(&self, u: &[f64], v: &[f64]) -> f64 {
        let mut sum = 0.0;
        for (col, &vc) in v.iter().enumerate().take(self.n) {
            for k in self.col_ptr[col]..self.col_ptr[col + 1] {
                sum += u[self.row_idx[k]] * self.values[k] * vc;
            }
        }
        sum
    }
}

/// Two symmetric matrices on the union of their patterns, for the restoring
/// force `K u + C u̇` of a linear structure in one pass: each row's column
/// indices are read once for both products.
#[derive(Debug, Clone, PartialEq)]
pub struct SymmetricPair {
    row_ptr: Vec<usize>,
    col_idx: Vec<u32>,
    a: Vec<f64>,
    b: Vec<f64>,
}

impl SymmetricPair {
    /// `a` and `b`, both symmetric and of the same order.
    pub fn new(a: &Csc, b: &Csc) -> Self {
        assert_eq!(a.n, b.n, "matrices of one order");
        let mut pattern = TripletBuilder::new(a.n);
        for m in [a, b] {
            for col in 0..m.n {
                for k in m.col_ptr[col]..m.col_ptr[col + 1] {
                    pattern.add(m.row_idx[k], col, 0.0);
                }
            }
        }
        let p = pattern.build();
        assert!(u32::try_from(p.n).is_ok(), "column indices fit in u32");
        let mut out = Self {
            row_ptr: p.col_ptr.clone(),
            col_idx: p.row_idx.iter().map(|&r| r as u32).collect(),
            a: Vec::with_capacity(p.values.len()),
            b: Vec::with_capacity(p.values.len()),
        };
        // Symmetry: column `i` of the CSC pattern is row `i`.
        for i in 0..p.n {
            for k in p.col_ptr[i]..p.col_ptr[i + 1] {
                out.a.push(a.get(p.row_idx[k], i));
                out.b.push(b.get(p.row_idx[k], i));
            }
        }
        // `mul_add` reads `x` and `z` unchecked at these indices.
        assert!(out.col_idx.iter().all(|&j| (j as usize) < p.n));
        assert_eq!(*out.row_ptr.last().unwrap(), out.col_idx.len());
        out
    }

    /// `y = A x + B z`. Each `y_i` is the sum over row `i`'s entries in
    /// column order, from 0, of `a x_j + b z_j`: the order, and so every
    /// bit, is that of the plain loop over the slices.
    pub fn mul_add(&self, x: &[f64], z: &[f64], y: &mut [f64]) {
        let n = self.row_ptr.len() - 1;
        assert!(
            x.len() >= n && z.len() >= n && y.len() >= n,
            "vectors of the matrices' order"
        );
        let (cols, a, b) = (&self.col_idx[..], &self.a[..], &self.b[..]);
        assert!(a.len() == cols.len() && b.len() == cols.len());
        for (i, yi) in y[..n].iter_mut().enumerate() {
            let (start, end) = (self.row_ptr[i], self.row_ptr[i + 1]);
            assert!(start <= end && end <= cols.len());
            let mut sum = 0.0;
            for k in start..end {
                // SAFETY: `k < end <= cols.len() == a.len() == b.len()`
                // (asserted above), and every column index is below `n`
                // (`new` builds them from an `n × n` pattern and checks it),
                // with `x` and `z` at least `n` long (asserted). The
                // unchecked reads take the bounds checks out of the hot
                // loop of every time step (the step's floor; about 1.5× in
                // this loop); the arithmetic is unchanged.
                unsafe {
                    let j = *cols.get_unchecked(k) as usize;
                    sum += *a.get_unchecked(k) * *x.get_unchecked(j)
                        + *b.get_unchecked(k) * *z.get_unchecked(j);
                }
            }
            *yi = sum;
        }
    }
}

/// Sparse LU solves of matrices that share a sparsity pattern (the
/// Jacobians of a Newton iteration): the symbolic analysis (ordering and
/// elimination structure, which depend on the pattern only) is made once and
/// reused while the pattern stays; only the numeric factorisation is redone.
#[derive(Debug, Clone, Default)]
pub struct LuSolver {
    /// The analysed pattern (`col_ptr`, `row_idx`) and its analysis.
    analysed: Option<(
        Vec<usize>,
        Vec<usize>,
        faer::sparse::linalg::solvers::SymbolicLu<usize>,
    )>,
    symbolic_analyses: usize,
}

impl LuSolver {
    /// Solves `a x = b` in place, as [`Csc::solve`].
    pub fn solve(&mut self, a: &Csc, b: &mut [f64]) -> Option<()> {
        use faer::linalg::solvers::Solve;
        use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
        use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
        let pattern = SymbolicSparseColMatRef::new_checked(a.n, a.n, &a.col_ptr, None, &a.row_idx);
        let same = matches!(&self.analysed, Some((c, r, _)) if *c == a.col_ptr && *r == a.row_idx);
        if !same {
            self.analysed = None;
            let symbolic = SymbolicLu::try_new(pattern).ok()?;
            self.symbolic_analyses += 1;
            self.analysed = Some((a.col_ptr.clone(), a.row_idx.clone(), symbolic));
        }
        let symbolic = self.analysed.as_ref().map(|(_, _, s)| s.clone())?;
        let lu =
            Lu::try_new_with_symbolic(symbolic, SparseColMatRef::new(pattern, &a.values)).ok()?;
        let mut rhs = faer::Mat::<f64>::from_fn(a.n, 1, |i, _| b[i]);
        lu.solve_in_place(rhs.as_mut());
        for (i, bi) in b.iter_mut().enumerate() {
            *bi = rhs[(i, 0)];
        }
        b.iter().all(|x| x.is_finite()).then_some(())
    }

    /// Symbolic analyses made so far (one per distinct pattern in a row).
    pub fn symbolic_analyses(&self) -> usize {
        self.symbolic_analyses
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two matrices of one pattern: one analysis, and the answers a fresh
    /// solve gives, bit for bit; a new pattern is analysed anew.
    #[test]
    fn lu_solver_keeps_the_analysis_of_a_pattern() {
        let matrix = |d: f64, extra: bool| {
            let mut b = TripletBuilder::new(3);
            b.add(0, 0, 4.0 * d);
            b.add(1, 1, 3.0);
            b.add(2, 2, 2.0 + d);
            b.add(0, 1, 1.0);
            b.add(1, 0, 1.0);
            if extra {
                b.add(2, 0, 0.5);
            }
            b.build()
        };
        let mut lu = LuSolver::default();
        for d in [1.0, 2.0] {
            let a = matrix(d, false);
            let (mut kept, mut fresh) = (vec![1.0, 2.0, 3.0], vec![1.0, 2.0, 3.0]);
            lu.solve(&a, &mut kept).unwrap();
            a.solve(&mut fresh).unwrap();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&kept), bits(&fresh));
            // A x = b holds.
            let mut r = vec![0.0; 3];
            a.mul_vec(&kept, &mut r);
            for (ri, bi) in r.iter().zip([1.0, 2.0, 3.0]) {
                assert!((ri - bi).abs() < 1e-12, "{r:?}");
            }
        }
        assert_eq!(lu.symbolic_analyses(), 1);
        lu.solve(&matrix(1.0, true), &mut [1.0, 2.0, 3.0]).unwrap();
        assert_eq!(lu.symbolic_analyses(), 2);
    }

    #[test]
    fn entries_come_column_by_column() {
        let mut b = TripletBuilder::new(3);
        b.add(2, 0, 1.0);
        b.add(0, 2, 2.0);
        b.add(0, 0, 3.0);
        b.add(2, 0, 4.0);
        let a = b.build();
        let all: Vec<_> = a.entries().collect();
        assert_eq!(all, [(0, 0, 3.0), (2, 0, 5.0), (0, 2, 2.0)]);
        assert_eq!(a.column(1).count(), 0);
        assert_eq!(a.column(2).collect::<Vec<_>>(), [(0, 2.0)]);
    }

    #[test]
    fn triplets_sum_and_compress() {
        let mut b = TripletBuilder::new(3);
        b.add(0, 0, 1.0);
        b.add(2, 1, 4.0);
        b.add(0, 0, 2.0);
        b.add_spring(10.0, &[(1, 1.0), (2, -1.0)]);
        let a = b.build();
        assert_eq!(a.get(0, 0), 3.0);
        assert_eq!(a.get(2, 1), -6.0);
        assert_eq!(a.get(1, 2), -10.0);
        assert_eq!(a.get(1, 1), 10.0);
        assert_eq!(a.get(1, 0), 0.0);
        let mut y = vec![0.0; 3];
        a.mul_vec(&[1.0, 2.0, 3.0], &mut y);
        assert_eq!(y, vec![3.0, 20.0 - 30.0, -12.0 + 30.0]);
    }

    #[test]
    fn symmetric_product_and_solve() {
        let mut b = TripletBuilder::new(3);
        b.add(0, 0, 4.0);
        b.add_spring(2.0, &[(0, 1.0), (1, -1.0)]);
        b.add_spring(3.0, &[(1, 1.0), (2, -1.0)]);
        b.add(2, 2, 1.0);
        let a = b.build();
        let x = [1.0, -2.0, 0.5];
        let (mut y1, mut y2) = (vec![0.0; 3], vec![0.0; 3]);
        a.mul_vec(&x, &mut y1);
        a.mul_vec_symmetric(&x, &mut y2);
        assert_eq!(y1, y2);
        let mut rhs = y1.clone();
        a.solve(&mut rhs).unwrap();
        for (got, want) in rhs.iter().zip(x) {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
        let pair = SymmetricPair::new(&a, &a);
        let mut y3 = vec![0.0; 3];
        pair.mul_add(&x, &x, &mut y3);
        for (p, q) in y3.iter().zip(&y2) {
            assert!((p - 2.0 * q).abs() < 1e-12);
        }
        let mut singular = TripletBuilder::new(2);
        singular.add_spring(1.0, &[(0, 1.0), (1, -1.0)]);
        assert!(singular.build().solve(&mut [1.0, 0.0]).is_none());
    }
}
