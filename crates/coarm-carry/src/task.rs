//! The joint-space task J x = b of one arm's tool frame: the joint rates and
//! accelerations that produce a grasp's twist and acceleration (exact when square,
//! least norm when redundant, least squares when the arm has too few joints), the part
//! of a wrench no joint resists, and the Jacobian's smallest singular value (by
//! [`crate::singular`]).
//! Stack-only for arms of at most 6 joints.

use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Matrix6xX, Vector3, Vector6};

/// The indices of the task rows a mask keeps, and how many there are.
fn masked_rows(mask: &[bool; 6]) -> ([usize; 6], usize) {
    let mut rows = [0; 6];
    let mut k = 0;
    for r in (0..6).filter(|&r| mask[r]) {
        rows[k] = r;
        k += 1;
    }
    (rows, k)
}

/// The masked rows of J, packed at the top of a 6 × 6 matrix (zero elsewhere), and
/// their count k.
fn packed_rows(jac: &Matrix6xX<f64>, mask: &[bool; 6]) -> (Matrix6<f64>, usize) {
    let (rows, k) = masked_rows(mask);
    let mut a = Matrix6::zeros();
    for (packed, col) in a.column_iter_mut().zip(jac.as_slice().chunks_exact(6)) {
        let mut packed = packed;
        for (i, &r) in rows[..k].iter().enumerate() {
            packed[i] = col[r];
        }
    }
    (a, k)
}

/// `g` with ones on the diagonal from `size` on: a k × k system embedded in 6 × 6
/// whose padding solves to zero.
fn pad(mut g: Matrix6<f64>, size: usize) -> Matrix6<f64> {
    for i in size..6 {
        g[(i, i)] = 1.0;
    }
    g
}

/// The masked task rows of J (k × n, n ≤ 6), factored once for the velocity and the
/// acceleration: exact when square, least norm when redundant, least squares when the
/// arm has too few joints, damped by a vanishing δ when singular. Stack only.
enum TaskFactor {
    Square(SquareLu),
    Wrist(WristSplit),
    /// x = Aᵀ (A Aᵀ)⁻¹ b, A the packed rows.
    LeastNorm(Matrix6<f64>, nalgebra::Cholesky<f64, nalgebra::U6>),
    /// x = (Aᵀ A + δI)⁻¹ Aᵀ b.
    LeastSquares(Matrix6<f64>, nalgebra::Cholesky<f64, nalgebra::U6>),
}

impl TaskFactor {
    /// Factors the task rows `rows` (k of them) of `jac` (n ≤ 6 columns) into `self`: a
    /// square or split factor is written in place (no 300-byte move per sample).
    fn refactor(
        &mut self,
        jac: &Matrix6xX<f64>,
        mask: &[bool; 6],
        (rows, k): ([usize; 6], usize),
        wrist: Option<&Vector3<f64>>,
    ) {
        let n = jac.ncols();
        if let (Some(d), 6, 6) = (wrist, k, n) {
            if !matches!(self, TaskFactor::Wrist(_)) {
                *self = TaskFactor::Wrist(WristSplit::EMPTY);
            }
            let TaskFactor::Wrist(split) = self else {
                unreachable!("set just above")
            };
            if split.refactor(jac, d) {
                return;
            }
        }
        if k == n {
            let cols = jac.as_slice();
            if !matches!(self, TaskFactor::Square(_)) {
                *self = TaskFactor::Square(SquareLu::EMPTY);
            }
            let TaskFactor::Square(lu) = self else {
                unreachable!("set just above")
            };
            if lu.refactor(k, |i, j| cols[6 * j + rows[i]]) {
                return;
            }
        }
        let (a, _) = packed_rows(jac, mask);
        let damped = || {
            let g = a.transpose() * a;
            let damping = 1e-12 * (1.0 + g.trace());
            let g = pad(g + Matrix6::identity() * damping, n);
            TaskFactor::LeastSquares(
                a,
                g.cholesky()
                    .expect("damped Gram matrix is positive definite"),
            )
        };
        *self = if k == n {
            damped()
        } else if k < n {
            pad(a * a.transpose(), k)
                .cholesky()
                .map_or_else(damped, |c| TaskFactor::LeastNorm(a, c))
        } else {
            let g = pad(a.transpose() * a, n);
            g.cholesky()
                .map_or_else(damped, |c| TaskFactor::LeastSquares(a, c))
        };
    }

    /// x for the packed right-hand side `b`, into `x` (zero below the joints). Written in
    /// place, entry by entry: a solution stored in pairs and read back across them stalls.
    #[inline]
    fn solve(&self, b: &Vector6<f64>, x: &mut [f64; 6]) {
        match self {
            TaskFactor::Square(lu) => lu.solve(b, x),
            TaskFactor::Wrist(split) => split.solve(b, x),
            TaskFactor::LeastNorm(a, c) => *x = (a.transpose() * c.solve(b)).into(),
            TaskFactor::LeastSquares(a, c) => *x = c.solve(&(a.transpose() * b)).into(),
        }
    }
}

/// Linear velocity (m/s per rad/s) the wrist joints may give the wrist centre for the
/// task to be split there: rounding, far below [`crate::MOTION_TOLERANCE`].
const WRIST_TOLERANCE: f64 = 1e-12;

/// The full-pose task of a six-joint arm with a spherical wrist, at the wrist centre c
/// (Pieper 1968). With d = c − o the centre's offset from the tool origin o (world), the
/// twist of c is (v + ω × d, ω), and the Jacobian at c is block lower triangular,
/// [[A, 0], [C, D]]: the wrist axes pass through c and give it no velocity. So
/// x₁ = A⁻¹ (v + ω × d) and x₂ = D⁻¹ (ω − C x₁), two 3 × 3 systems in place of a 6 × 6
/// (with no chain of pivots: each inverse is its cofactors over the determinant).
struct WristSplit {
    d: Vector3<f64>,
    a_inv: Matrix3<f64>,
    c: Matrix3<f64>,
    d_inv: Matrix3<f64>,
}

impl WristSplit {
    /// Storage before the first factorisation.
    const EMPTY: WristSplit = WristSplit {
        d: Vector3::new(0.0, 0.0, 0.0),
        a_inv: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        c: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        d_inv: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// Overwrites `self` with the split of `jac` (6 × 6, at the tool origin) at the offset
    /// `d`; false (and `self` undefined) where the wrist joints move the point (it is not
    /// their centre) or a block is singular.
    fn refactor(&mut self, jac: &Matrix6xX<f64>, d: &Vector3<f64>) -> bool {
        let cols = jac.as_slice();
        let angular = |j: usize| Vector3::from_column_slice(&cols[6 * j + 3..6 * j + 6]);
        // Column j's velocity of the point c: v_j + ω_j × d.
        let at_centre =
            |j: usize| Vector3::from_column_slice(&cols[6 * j..6 * j + 3]) + angular(j).cross(d);
        if (3..6).any(|j| at_centre(j).amax() > WRIST_TOLERANCE) {
            return false;
        }
        let (Some(a_inv), Some(d_inv)) = (
            inverse_of_columns(&at_centre(0), &at_centre(1), &at_centre(2)),
            inverse_of_columns(&angular(3), &angular(4), &angular(5)),
        ) else {
            return false;
        };
        self.d = *d;
        self.a_inv = a_inv;
        self.c = Matrix3::from_columns(&[angular(0), angular(1), angular(2)]);
        self.d_inv = d_inv;
        true
    }

    fn solve(&self, b: &Vector6<f64>, x: &mut [f64; 6]) {
        let (v, w): (Vector3<f64>, Vector3<f64>) =
            (b.fixed_rows::<3>(0).into(), b.fixed_rows::<3>(3).into());
        let x1 = self.a_inv * (v + w.cross(&self.d));
        let x2 = self.d_inv * (w - self.c * x1);
        *x = [x1.x, x1.y, x1.z, x2.x, x2.y, x2.z];
    }
}

/// The inverse of the 3 × 3 matrix with columns a, b, c: the rows b × c, c × a and a × b
/// over the determinant a · (b × c) (its adjugate over its determinant; one division).
/// `None` if the determinant is zero or not finite.
fn inverse_of_columns(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    c: &Vector3<f64>,
) -> Option<Matrix3<f64>> {
    let (bc, ca, ab) = (b.cross(c), c.cross(a), a.cross(b));
    let det = a.dot(&bc);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    Some(Matrix3::from_rows(&[
        (bc * inv).transpose(),
        (ca * inv).transpose(),
        (ab * inv).transpose(),
    ]))
}

/// LU factors with partial pivoting (P A = L U, L unit lower) of the k × k block at the
/// top left of a 6 × 6 matrix, on the stack (Golub & Van Loan, *Matrix Computations*,
/// 4th ed., Algorithm 3.4.1); only the block is touched, so a 4-joint task costs a 4 × 4.
/// The block's rows are kept as arrays and the pivots as reciprocals: a solve multiplies.
/// Also the inverse iteration's solver of [`crate::singular`].
pub(crate) struct SquareLu {
    /// Row i of L \ U (L's unit diagonal left out; U's diagonal holds 1 / u_ii).
    lu: [[f64; 6]; 6],
    /// Row i of P A is row `perm[i]` of A.
    perm: [usize; 6],
    k: usize,
}

impl SquareLu {
    /// Storage before the first factorisation.
    const EMPTY: SquareLu = SquareLu {
        lu: [[0.0; 6]; 6],
        perm: [0, 1, 2, 3, 4, 5],
        k: 0,
    };

    /// `None` if a pivot is exactly zero (A singular), as `nalgebra::LU::is_invertible`.
    pub(crate) fn new(a: &Matrix6<f64>, k: usize) -> Option<Self> {
        let mut lu = Self::EMPTY;
        lu.refactor(k, |i, j| a[(i, j)]).then_some(lu)
    }

    /// Overwrites `self` with the factors of the k × k matrix with entries `entry(i, j)`;
    /// false (and `self` undefined) if singular.
    #[inline(always)]
    fn refactor(&mut self, k: usize, entry: impl Fn(usize, usize) -> f64) -> bool {
        // One instance per block size: its loops are unrolled, its indices checked at compile time.
        match k {
            6 => self.factor::<6>(entry),
            5 => self.factor::<5>(entry),
            4 => self.factor::<4>(entry),
            3 => self.factor::<3>(entry),
            2 => self.factor::<2>(entry),
            1 => self.factor::<1>(entry),
            _ => false,
        }
    }

    // Indices as in the algorithm's statement: rows r, c and columns j of one array.
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn factor<const K: usize>(&mut self, entry: impl Fn(usize, usize) -> f64) -> bool {
        self.k = K;
        let lu = &mut self.lu;
        for (i, row) in lu.iter_mut().enumerate().take(K) {
            for (j, x) in row.iter_mut().enumerate().take(K) {
                *x = entry(i, j);
            }
        }
        let perm = &mut self.perm;
        *perm = [0, 1, 2, 3, 4, 5];
        for c in 0..K {
            let (mut p, mut largest) = (c, lu[c][c].abs());
            for r in 0..K {
                if r > c && lu[r][c].abs() > largest {
                    (p, largest) = (r, lu[r][c].abs());
                }
            }
            if largest == 0.0 {
                return false;
            }
            if p != c {
                // Entry by entry: a whole-row swap of a dynamic index is a call to memcpy.
                for j in 0..K {
                    let t = lu[p][j];
                    lu[p][j] = lu[c][j];
                    lu[c][j] = t;
                }
                perm.swap(p, c);
            }
            let inv = 1.0 / lu[c][c];
            lu[c][c] = inv;
            let pivot = lu[c];
            // Constant bounds and a test on the index: the compiler unrolls and folds them.
            for r in 0..K {
                if r > c {
                    let f = lu[r][c] * inv;
                    lu[r][c] = f;
                    for j in 0..K {
                        if j > c {
                            lu[r][j] -= f * pivot[j];
                        }
                    }
                }
            }
        }
        true
    }

    /// x with A x = b on the block (zero below it).
    pub(crate) fn solve(&self, b: &Vector6<f64>, x: &mut [f64; 6]) {
        match self.k {
            6 => self.substitute::<6>(b, x),
            5 => self.substitute::<5>(b, x),
            4 => self.substitute::<4>(b, x),
            3 => self.substitute::<3>(b, x),
            2 => self.substitute::<2>(b, x),
            _ => self.substitute::<1>(b, x),
        }
    }

    #[allow(clippy::needless_range_loop)]
    fn substitute<const K: usize>(&self, b: &Vector6<f64>, out: &mut [f64; 6]) {
        let lu = &self.lu;
        let mut x = [0.0; 6];
        for i in 0..K {
            let mut v = b[self.perm[i]];
            for j in 0..K {
                if j < i {
                    v -= lu[i][j] * x[j];
                }
            }
            x[i] = v;
        }
        for i in (0..K).rev() {
            let mut v = x[i];
            for j in 0..K {
                if j > i {
                    v -= lu[i][j] * x[j];
                }
            }
            x[i] = v * lu[i][i];
        }
        *out = x;
    }
}

/// The task J x = rhs on the masked rows, factored once and solved for several
/// right-hand sides (the velocity, then the acceleration).
pub(crate) struct Task<'j> {
    jac: &'j Matrix6xX<f64>,
    mask: &'j [bool; 6],
    /// The masked rows and their count.
    rows: ([usize; 6], usize),
    /// `None` for more than 6 joints (the allocating path).
    factor: Option<&'j TaskFactor>,
}

/// Where a task's factors are kept from sample to sample (written over by [`Task::new`]).
pub(crate) struct TaskStorage(TaskFactor);

impl Default for TaskStorage {
    fn default() -> Self {
        TaskStorage(TaskFactor::Square(SquareLu::EMPTY))
    }
}

/// J's entries this small are zero: rounding in the kinematics of an axis that is exactly
/// along a world axis (dimensionless on the rotation rows, metres on the others).
const ZERO_ENTRY: f64 = 1e-15;

impl TaskStorage {
    /// The part of `w` no joint resists, as [`structural_part`], for the task last factored
    /// here on `mask`'s rows of `jac`. Where that task was square and invertible and J
    /// vanishes on the other rows (a SCARA with upright axes: no joint turns about a
    /// horizontal axis), it is w on those rows: Jᵀ s = J_taskᵀ s_task = 0 forces s_task = 0.
    pub(crate) fn structural_part(
        &self,
        jac: &Matrix6xX<f64>,
        mask: &[bool; 6],
        w: &Vector6<f64>,
    ) -> Vector6<f64> {
        let square = matches!(self.0, TaskFactor::Square(_) | TaskFactor::Wrist(_));
        let free = |r: usize| !mask[r];
        let vanish = jac.as_slice().chunks_exact(6).all(|col| {
            (0..6)
                .filter(|&r| free(r))
                .all(|r| col[r].abs() <= ZERO_ENTRY)
        });
        if !(square && vanish) {
            return structural_part(jac, w);
        }
        Vector6::from_fn(|r, _| if free(r) { w[r] } else { 0.0 })
    }
}

impl<'j> Task<'j> {
    /// The task of `jac` on the rows of `mask`, its factors written into `storage`.
    /// `wrist`: for an arm with a spherical wrist, its centre's offset from the tool
    /// origin (world axes), where a full-pose task splits in two ([`WristSplit`]).
    pub(crate) fn new(
        jac: &'j Matrix6xX<f64>,
        mask: &'j [bool; 6],
        wrist: Option<&Vector3<f64>>,
        storage: &'j mut TaskStorage,
    ) -> Self {
        let rows = masked_rows(mask);
        let factor = (jac.ncols() <= 6).then(|| {
            storage.0.refactor(jac, mask, rows, wrist);
            &storage.0
        });
        Task {
            jac,
            mask,
            rows,
            factor,
        }
    }

    /// x for `rhs`; returns the residual |J x − rhs| over all six rows, zero when the
    /// motion is feasible.
    pub(crate) fn solve(&self, rhs: &Vector6<f64>, x: &mut DVector<f64>) -> Residual {
        let Some(factor) = &self.factor else {
            return solve_task_redundant(self.jac, rhs, self.mask, x);
        };
        let packed;
        let b = match self.rows {
            (_, 6) => rhs,
            (rows, k) => {
                packed = Vector6::from_fn(|i, _| if i < k { rhs[rows[i]] } else { 0.0 });
                &packed
            }
        };
        // Six joints: solved in place (through a copy of a run-time length, a memcpy call).
        match <&mut [f64; 6]>::try_from(x.as_mut_slice()) {
            Ok(six) => factor.solve(b, six),
            Err(_) => {
                let mut six = [0.0; 6];
                factor.solve(b, &mut six);
                let n = x.len();
                x.as_mut_slice().copy_from_slice(&six[..n]);
            }
        }
        residual(self.jac, x.as_slice(), rhs)
    }
}

/// A residual |J x − rhs|, kept squared until it is read: a comparison needs no root.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Residual(f64);

impl Residual {
    /// Whether the residual is above `limit` (≥ 0).
    pub(crate) fn exceeds(self, limit: f64) -> bool {
        self.0 > limit * limit
    }

    pub(crate) fn value(self) -> f64 {
        self.0.sqrt()
    }
}

/// |J x − rhs|, J's columns accumulated in order (no temporary matrix).
fn residual(jac: &Matrix6xX<f64>, x: &[f64], rhs: &Vector6<f64>) -> Residual {
    let mut r = [0.0; 6];
    for (col, &xc) in jac.as_slice().chunks_exact(6).zip(x) {
        for (ri, &j) in r.iter_mut().zip(col) {
            *ri += j * xc;
        }
    }
    // Summed in pairs: three short chains of additions, not one of six.
    let e = |i: usize| (r[i] - rhs[i]) * (r[i] - rhs[i]);
    Residual((e(0) + e(1)) + (e(2) + e(3)) + (e(4) + e(5)))
}

/// [`Task::solve`] for more than 6 joints: the least-norm solution (allocates).
fn solve_task_redundant(
    jac: &Matrix6xX<f64>,
    rhs: &Vector6<f64>,
    mask: &[bool; 6],
    x: &mut DVector<f64>,
) -> Residual {
    let (rows, k) = masked_rows(mask);
    let a = DMatrix::from_fn(k, jac.ncols(), |i, j| jac[(rows[i], j)]);
    let b = DVector::from_iterator(k, rows[..k].iter().map(|&r| rhs[r]));
    // Least norm: x = Aᵀ (A Aᵀ + δI)⁻¹ b, δ vanishing (keeps a singular A solvable).
    let g = &a * a.transpose();
    let damping = 1e-12 * (1.0 + g.trace());
    let g = g + DMatrix::identity(k, k) * damping;
    let y = g
        .cholesky()
        .expect("damped Gram matrix is positive definite")
        .solve(&b);
    x.copy_from(&(a.transpose() * y));
    Residual((jac * &*x - rhs).norm_squared())
}

/// The part of `w` with no joint torque (Jᵀ w = 0): w − J (JᵀJ)⁺ Jᵀ w; zero for arms
/// of 6 joints or more, whose Jacobian spans every wrench unless singular.
#[allow(clippy::needless_range_loop)]
pub(crate) fn structural_part(jac: &Matrix6xX<f64>, w: &Vector6<f64>) -> Vector6<f64> {
    let n = jac.ncols().min(6);
    // J's first n columns, read in place.
    let column = |i: usize| -> &[f64] { &jac.as_slice()[6 * i..6 * i + 6] };
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    // Jᵀ w and JᵀJ on the n columns only, then y = (JᵀJ)⁻¹ Jᵀ w on the stack.
    let mut jt_w = [0.0; 6];
    let mut gram = [[0.0; 6]; 6];
    for i in 0..n {
        let ci = column(i);
        jt_w[i] = dot(ci, w.as_slice());
        for j in 0..=i {
            let g = dot(ci, column(j));
            gram[i][j] = g;
            gram[j][i] = g;
        }
    }
    let y = match n {
        1 => cholesky_solve::<1>(&gram, &jt_w),
        2 => cholesky_solve::<2>(&gram, &jt_w),
        3 => cholesky_solve::<3>(&gram, &jt_w),
        4 => cholesky_solve::<4>(&gram, &jt_w),
        5 => cholesky_solve::<5>(&gram, &jt_w),
        _ => cholesky_solve::<6>(&gram, &jt_w),
    }
    .unwrap_or_else(|| {
        let (a, _) = packed_rows(jac, &[true; 6]);
        a.transpose()
            .svd(true, true)
            .solve(w, 1e-12)
            .expect("SVD solves")
    });
    // w − J y, J y accumulated column by column.
    let mut jy = Vector6::zeros();
    for (i, &yi) in y.iter().enumerate().take(n) {
        for (s, &x) in jy.iter_mut().zip(column(i)) {
            *s += x * yi;
        }
    }
    w - jy
}

/// The Cholesky factor G = L Lᵀ of the K × K top-left block of a symmetric `g` (Golub &
/// Van Loan, *Matrix Computations*, 4th ed., Algorithm 4.2.1), with 1 / l_jj so that
/// substitutions multiply; `None` when a pivot is not positive (G not positive definite
/// to rounding), as `nalgebra::Cholesky::new`. Also the positive-definiteness test of
/// [`crate::singular`].
#[allow(clippy::needless_range_loop)]
pub(crate) fn cholesky_factor<const K: usize>(
    g: &[[f64; 6]; 6],
) -> Option<([[f64; 6]; 6], [f64; 6])> {
    let mut l = [[0.0; 6]; 6];
    let mut inv = [0.0; 6];
    for j in 0..K {
        let mut d = g[j][j];
        for k in 0..K {
            if k < j {
                d -= l[j][k] * l[j][k];
            }
        }
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let ljj = d.sqrt();
        inv[j] = 1.0 / ljj;
        l[j][j] = ljj;
        for i in 0..K {
            if i > j {
                let mut v = g[i][j];
                for k in 0..K {
                    if k < j {
                        v -= l[i][k] * l[j][k];
                    }
                }
                l[i][j] = v * inv[j];
            }
        }
    }
    Some((l, inv))
}

/// x with G x = b for the K × K top-left block of a symmetric `g`, by its Cholesky factor
/// ([`cholesky_factor`]), zero below the block; `None` when G is not positive definite
/// to rounding.
fn cholesky_solve<const K: usize>(g: &[[f64; 6]; 6], b: &[f64; 6]) -> Option<Vector6<f64>> {
    let (l, inv) = cholesky_factor::<K>(g)?;
    Some(cholesky_substitute::<K>(&l, &inv, b))
}

/// x with L Lᵀ x = b on the K × K block, from [`cholesky_factor`]'s factor; zero below it.
#[allow(clippy::needless_range_loop)]
pub(crate) fn cholesky_substitute<const K: usize>(
    l: &[[f64; 6]; 6],
    inv: &[f64; 6],
    b: &[f64; 6],
) -> Vector6<f64> {
    let mut x = [0.0; 6];
    for i in 0..K {
        let mut v = b[i];
        for k in 0..K {
            if k < i {
                v -= l[i][k] * x[k];
            }
        }
        x[i] = v * inv[i];
    }
    for i in (0..K).rev() {
        let mut v = x[i];
        for k in 0..K {
            if k > i {
                v -= l[k][i] * x[k];
            }
        }
        x[i] = v * inv[i];
    }
    Vector6::from(x)
}

/// Smallest singular value of the masked task Jacobian, one sample at a time.
pub(crate) use crate::singular::smallest_singular_value;

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use nalgebra::{DMatrix, Rotation3};

    /// A 6 × n matrix U Σ Vᵀ with orthonormal U, V and the given singular values.
    pub(crate) fn with_singular_values(sigma: &[f64], seed: f64) -> Matrix6xX<f64> {
        let n = sigma.len();
        let r1 = Rotation3::from_euler_angles(0.3 + seed, -1.1, 0.7).into_inner();
        let r2 = Rotation3::from_euler_angles(-0.4, 0.9 * seed, 2.1).into_inner();
        let mut u = Matrix6::zeros();
        u.fixed_view_mut::<3, 3>(0, 0).copy_from(&r1);
        u.fixed_view_mut::<3, 3>(3, 3).copy_from(&r2);
        let mut s = DMatrix::zeros(6, n);
        for (i, x) in sigma.iter().enumerate() {
            s[(i, i)] = *x;
        }
        let v = DMatrix::from_fn(n, n, |i, j| if (i + j) % n == 0 { 1.0 } else { 0.0 }); // a permutation
        let m = DMatrix::from_fn(6, 6, |i, j| u[(i, j)]) * s * v.transpose();
        Matrix6xX::from_fn(n, |i, j| m[(i, j)])
    }

    #[test]
    fn smallest_singular_value_matches_the_construction() {
        let j = with_singular_values(&[3.0, 2.0, 0.25, 1.5, 0.9, 1.1], 0.2);
        assert!((smallest_singular_value(&j, &[true; 6]) - 0.25).abs() < 1e-12);
        let j = with_singular_values(&[3.0, 0.07, 1.0, 2.0], 0.5);
        assert!((smallest_singular_value(&j, &[true; 6]) - 0.07).abs() < 1e-12);
    }

    #[test]
    fn square_tasks_are_solved_exactly_and_infeasible_rows_show_in_the_residual() {
        let j = with_singular_values(&[3.0, 2.0, 0.25, 1.5, 0.9, 1.1], 0.1);
        let x_true = DVector::from_vec(vec![0.3, -1.0, 0.2, 0.5, -0.7, 1.2]);
        let rhs = Vector6::from_iterator((&j * &x_true).iter().copied());
        let mut x = DVector::zeros(6);
        assert!(
            Task::new(&j, &[true; 6], None, &mut TaskStorage::default())
                .solve(&rhs, &mut x)
                .value()
                < 1e-12
        );
        assert!((x - x_true).norm() < 1e-12);
        // Four joints, four task rows: exact on the rows, residual = the other rows' misfit.
        let j4 = with_singular_values(&[3.0, 2.0, 0.5, 1.5], 0.3);
        let x_true = DVector::from_vec(vec![0.3, -1.0, 0.2, 0.5]);
        let mut rhs = Vector6::from_iterator((&j4 * &x_true).iter().copied());
        rhs[3] += 0.01;
        let mask = [true, true, true, false, false, true];
        let mut x = DVector::zeros(4);
        let residual = Task::new(&j4, &mask, None, &mut TaskStorage::default())
            .solve(&rhs, &mut x)
            .value();
        assert!((x - x_true).norm() < 1e-12);
        assert!((residual - 0.01).abs() < 1e-12);
    }

    /// The Jacobian at the tool origin `o` of six revolute joints on the axes (z_j, p_j),
    /// the last three through the wrist centre `c`: columns (z_j × (o − p_j), z_j).
    fn spherical_wrist(o: &Vector3<f64>, c: &Vector3<f64>, tilt: f64) -> Matrix6xX<f64> {
        let axes = [
            (Vector3::z(), Vector3::new(0.0, 0.0, 0.6)),
            (Vector3::new(0.1, 1.0, 0.0), Vector3::new(0.0, 0.2, 0.6)),
            (Vector3::new(0.0, 1.0, 0.2), Vector3::new(0.4, 0.15, 0.6)),
            (
                Vector3::new(0.3, 0.1, -1.0),
                *c + Vector3::new(0.3, 0.1, -1.0) * 0.2,
            ),
            (
                Vector3::new(0.0, 1.0, 0.1),
                *c - Vector3::new(0.0, 1.0, 0.1) * 0.05,
            ),
            (Vector3::new(0.2, -0.3, 1.0), *c + Vector3::x() * tilt),
        ];
        Matrix6xX::from_fn(6, |i, j| {
            let (z, p) = axes[j];
            let z = z.normalize();
            let v = z.cross(&(o - p));
            if i < 3 { v[i] } else { z[i - 3] }
        })
    }

    #[test]
    fn a_spherical_wrist_is_solved_at_its_centre_as_the_lu_solves_and_anything_else_by_the_lu() {
        let (o, c) = (Vector3::new(0.7, 0.2, 0.3), Vector3::new(0.62, 0.18, 0.4));
        let d = c - o;
        let rhs = Vector6::new(0.3, -1.0, 0.2, 0.5, -0.7, 1.2);
        let mut storage = TaskStorage::default();
        let mut x = DVector::zeros(6);
        let j = spherical_wrist(&o, &c, 0.0);
        // Split at the centre; with axis 6 a millimetre off it, or at the wrong point, not
        // split: all three solved as nalgebra's LU solves.
        let cases = [
            (j.clone(), d, true),
            (spherical_wrist(&o, &c, 1e-3), d, false),
            (j.clone(), d * 1.01, false),
        ];
        for (j, d, split) in cases {
            let residual = Task::new(&j, &[true; 6], Some(&d), &mut storage)
                .solve(&rhs, &mut x)
                .value();
            assert_eq!(matches!(storage.0, TaskFactor::Wrist(_)), split);
            assert!(split || matches!(storage.0, TaskFactor::Square(_)));
            let reference = DMatrix::from_fn(6, 6, |r, k| j[(r, k)])
                .lu()
                .solve(&DVector::from_column_slice(rhs.as_slice()))
                .unwrap();
            assert!((&x - reference).amax() < 1e-12 && residual < 1e-12);
        }
        // Axes 4 and 6 aligned (a wrist singularity): not split; the damped solve's
        // residual shows the twist the wrist cannot give.
        let mut singular = j.clone();
        let (z4, v4) = (
            singular.fixed_view::<3, 1>(3, 3).clone_owned(),
            singular.fixed_view::<3, 1>(0, 3).clone_owned(),
        );
        singular.fixed_view_mut::<3, 1>(3, 5).copy_from(&z4);
        singular.fixed_view_mut::<3, 1>(0, 5).copy_from(&v4);
        let residual = Task::new(&singular, &[true; 6], Some(&d), &mut storage)
            .solve(&rhs, &mut x)
            .value();
        assert!(!matches!(storage.0, TaskFactor::Wrist(_)));
        assert!(residual > 1e-3, "{residual}");
    }

    #[test]
    fn the_inverse_of_three_columns_is_nalgebra_s_and_none_when_singular() {
        let (a, b, c) = (
            Vector3::new(0.3, -1.0, 0.2),
            Vector3::new(0.5, 0.7, -1.2),
            Vector3::new(-0.1, 0.4, 0.9),
        );
        let m = Matrix3::from_columns(&[a, b, c]);
        let inv = inverse_of_columns(&a, &b, &c).unwrap();
        assert!((inv - m.try_inverse().unwrap()).amax() < 1e-14);
        assert!((inv * m - Matrix3::identity()).amax() < 1e-14);
        assert!(inverse_of_columns(&a, &b, &(a * 2.0 - b)).is_none_or(|i| i.amax() > 1e12));
        assert!(inverse_of_columns(&a, &b, &Vector3::zeros()).is_none());
    }

    #[test]
    fn the_square_lu_solves_as_nalgebra_s_and_sees_a_singular_block() {
        // A leading zero forces a row swap; k = 4 uses the top-left block only.
        let mut a =
            Matrix6::from_fn(|i, j| 1.0 / (i + j + 1) as f64 + 0.3 * ((7 * i + 3 * j) % 5) as f64);
        a[(0, 0)] = 0.0;
        let b = Vector6::new(0.3, -1.0, 0.2, 0.5, -0.7, 1.2);
        for k in [6, 4] {
            let mut x = [0.0; 6];
            SquareLu::new(&a, k).unwrap().solve(&b, &mut x);
            let x = Vector6::from(x);
            let block = a.fixed_view::<6, 6>(0, 0).clone_owned();
            let reference = pad(block, k);
            let mut rhs = b;
            for i in k..6 {
                rhs[i] = 0.0;
            }
            let mut full = reference;
            for i in 0..k {
                for j in k..6 {
                    full[(i, j)] = 0.0;
                    full[(j, i)] = 0.0;
                }
            }
            let expected = full.lu().solve(&rhs).unwrap();
            assert!((x - expected).amax() < 1e-12, "k = {k}");
        }
        let mut singular = a;
        singular.set_row(2, &a.row(1));
        assert!(SquareLu::new(&singular, 6).is_none());
    }

    #[test]
    fn the_stack_cholesky_solves_as_nalgebra_s_and_sees_an_indefinite_block() {
        let j4 = with_singular_values(&[3.0, 2.0, 0.5, 1.5], 0.3);
        let g4 = j4.transpose() * &j4;
        let mut g = [[0.0; 6]; 6];
        for (i, row) in g.iter_mut().enumerate().take(4) {
            for (j, x) in row.iter_mut().enumerate().take(4) {
                *x = g4[(i, j)];
            }
        }
        let b = [0.3, -1.0, 0.2, 0.5, 0.0, 0.0];
        let x = cholesky_solve::<4>(&g, &b).expect("positive definite");
        let expected = g4
            .cholesky()
            .unwrap()
            .solve(&DVector::from_column_slice(&b[..4]));
        for i in 0..4 {
            assert!((x[i] - expected[i]).abs() < 1e-12, "entry {i}");
        }
        assert_eq!(&x.as_slice()[4..], &[0.0, 0.0]);
        // Swap the sign of a diagonal entry: no longer positive definite.
        g[2][2] = -g[2][2];
        assert!(cholesky_solve::<4>(&g, &b).is_none());
    }

    #[test]
    fn where_j_vanishes_off_a_square_task_the_structure_carries_those_rows_of_the_wrench() {
        // A SCARA's Jacobian with upright axes: joints turn about z and slide along z, so
        // the rows of ωx and ωy are zero.
        let (mask, w) = (
            [true, true, true, false, false, true],
            Vector6::new(1.0, -2.0, 0.5, 3.0, -1.0, 0.2),
        );
        let scara = |q2: f64| {
            let (p1, p2) = (
                Vector3::zeros(),
                Vector3::new(0.4 * q2.cos(), 0.4 * q2.sin(), 0.0),
            );
            let o = p2 + Vector3::new(0.3, 0.1, -0.2);
            let z = Vector3::z();
            let rev = |p: Vector3<f64>| {
                let v = z.cross(&(o - p));
                [v.x, v.y, v.z, 0.0, 0.0, 1.0]
            };
            let cols = [rev(p1), rev(p2), [0.0, 0.0, 1.0, 0.0, 0.0, 0.0], rev(o)];
            Matrix6xX::from_fn(4, |i, j| cols[j][i])
        };
        let mut storage = TaskStorage::default();
        let j = scara(0.7);
        let _ = Task::new(&j, &mask, None, &mut storage);
        let fast = storage.structural_part(&j, &mask, &w);
        assert_eq!(fast, Vector6::new(0.0, 0.0, 0.0, 3.0, -1.0, 0.0));
        assert!((fast - structural_part(&j, &w)).amax() < 1e-12);
        // Tilted axes: the rows do not vanish, and the general projection answers.
        let tilt = Rotation3::from_euler_angles(0.1, 0.0, 0.0);
        let mut tilted = j.clone();
        for mut col in tilted.column_iter_mut() {
            let (v, a) = (tilt * col.fixed_rows::<3>(0), tilt * col.fixed_rows::<3>(3));
            col.fixed_rows_mut::<3>(0).copy_from(&v);
            col.fixed_rows_mut::<3>(3).copy_from(&a);
        }
        let _ = Task::new(&tilted, &mask, None, &mut storage);
        assert_eq!(
            storage.structural_part(&tilted, &mask, &w),
            structural_part(&tilted, &w)
        );
        // Two joints that move the tool alike (a singular task): the general projection,
        // which finds the larger null space.
        let mut singular = j.clone();
        let first = singular.column(0).clone_owned();
        singular.set_column(1, &first);
        let _ = Task::new(&singular, &mask, None, &mut storage);
        let s = storage.structural_part(&singular, &mask, &w);
        assert_eq!(s, structural_part(&singular, &w));
        assert!((singular.transpose() * s).amax() < 1e-12);
        assert!((s - Vector6::new(0.0, 0.0, 0.0, 3.0, -1.0, 0.0)).amax() > 1e-3);
    }

    #[test]
    fn the_structural_part_produces_no_torque_and_the_rest_is_in_the_range() {
        let j4 = with_singular_values(&[3.0, 2.0, 0.5, 1.5], 0.3);
        let w = Vector6::new(1.0, -2.0, 0.5, 3.0, -1.0, 0.2);
        let s = structural_part(&j4, &w);
        assert!((j4.transpose() * s).norm() < 1e-12, "Jᵀ s = 0");
        // w − s = J y for some y: it lies in the range of J.
        let (a, _) = packed_rows(&j4, &[true; 6]);
        let y = pad(a.transpose() * a, 4)
            .cholesky()
            .unwrap()
            .solve(&(a.transpose() * (w - s)));
        assert!((a * y - (w - s)).norm() < 1e-12);
    }
}
