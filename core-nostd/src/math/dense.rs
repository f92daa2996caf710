//! Dense linear algebra on fixed-size arrays: `[[S; N]; N]` matrices, solved in place over an
//! active leading block of size n ≤ N (so one buffer serves problems of several sizes).

use crate::Scalar;

/// Solves A x = b for the leading n×n block of `a` by Gaussian elimination with partial
/// pivoting. `a` and `b` are overwritten; on success `b[..n]` holds x. Returns `false` when a
/// pivot is smaller than `S::EPSILON` times the largest entry (singular to working precision)
/// or not finite, or when n > N.
pub fn solve_in_place<S: Scalar, const N: usize>(a: &mut [[S; N]; N], b: &mut [S; N], n: usize) -> bool {
    if n > N {
        return false;
    }
    let mut scale = S::ZERO;
    for row in a.iter().take(n) {
        for v in row.iter().take(n) {
            scale = scale.max(v.abs());
        }
    }
    if !(scale > S::ZERO) || !scale.is_finite() {
        return false;
    }
    let tiny = scale * S::EPSILON;
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if a[i][k].abs() > a[p][k].abs() {
                p = i;
            }
        }
        if !(a[p][k].abs() > tiny) {
            return false;
        }
        a.swap(k, p);
        b.swap(k, p);
        let inv = S::ONE / a[k][k];
        for i in k + 1..n {
            let f = a[i][k] * inv;
            if f != S::ZERO {
                for j in k..n {
                    let akj = a[k][j];
                    a[i][j] -= f * akj;
                }
                let bk = b[k];
                b[i] -= f * bk;
            }
        }
    }
    for k in (0..n).rev() {
        let mut s = b[k];
        for j in k + 1..n {
            s -= a[k][j] * b[j];
        }
        b[k] = s / a[k][k];
    }
    b.iter().take(n).all(|v| v.is_finite())
}

/// C = A B for square N×N matrices.
pub fn mat_mul<S: Scalar, const N: usize>(a: &[[S; N]; N], b: &[[S; N]; N]) -> [[S; N]; N] {
    let mut c = [[S::ZERO; N]; N];
    for i in 0..N {
        for k in 0..N {
            let aik = a[i][k];
            if aik != S::ZERO {
                for j in 0..N {
                    c[i][j] += aik * b[k][j];
                }
            }
        }
    }
    c
}
