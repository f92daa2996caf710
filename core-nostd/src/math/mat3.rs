use super::Vec3;
use crate::Scalar;
use core::ops::Mul;

/// A 3×3 matrix, row-major: `m[i][j]` is row i, column j.
///
/// Used for direction-cosine matrices (a vector in frame A times `C_ba` gives its components in
/// frame B) and for inertia tensors.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Mat3<S> {
    /// Rows of the matrix.
    pub m: [[S; 3]; 3],
}

impl<S: Scalar> Mat3<S> {
    /// The identity matrix.
    pub fn identity() -> Self {
        let (o, z) = (S::ONE, S::ZERO);
        Self {
            m: [[o, z, z], [z, o, z], [z, z, o]],
        }
    }
    /// A matrix from its rows.
    pub const fn from_rows(m: [[S; 3]; 3]) -> Self {
        Self { m }
    }
    /// The transpose Mᵀ (the inverse, for a rotation).
    #[inline]
    pub fn transpose(&self) -> Self {
        let m = &self.m;
        Self {
            m: [
                [m[0][0], m[1][0], m[2][0]],
                [m[0][1], m[1][1], m[2][1]],
                [m[0][2], m[1][2], m[2][2]],
            ],
        }
    }
    /// M v.
    #[inline(always)]
    pub fn mul_vec(&self, v: Vec3<S>) -> Vec3<S> {
        let m = &self.m;
        Vec3::new(
            m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z,
        )
    }
    /// Mᵀ v (the inverse rotation, for a direction-cosine matrix).
    #[inline(always)]
    pub fn tmul_vec(&self, v: Vec3<S>) -> Vec3<S> {
        let m = &self.m;
        Vec3::new(
            m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z,
            m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
            m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z,
        )
    }
    /// The matrix product A B.
    pub fn mul_mat(&self, b: &Self) -> Self {
        let mut r = [[S::ZERO; 3]; 3];
        for (i, row) in r.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = self.m[i][0] * b.m[0][j] + self.m[i][1] * b.m[1][j] + self.m[i][2] * b.m[2][j];
            }
        }
        Self { m: r }
    }
    /// det M.
    pub fn determinant(&self) -> S {
        let m = &self.m;
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    }
    /// M⁻¹ by the adjugate, or `None` when |det M| is not above `S::EPSILON` times the size of
    /// the entries (singular or not finite).
    pub fn inverse(&self) -> Option<Self> {
        let m = &self.m;
        let det = self.determinant();
        let mut scale = S::ZERO;
        for row in m {
            for x in row {
                scale = scale.max(x.abs());
            }
        }
        if !det.is_finite() || det.abs() <= S::EPSILON * scale * scale * scale {
            return None;
        }
        let inv_det = S::ONE / det;
        let c = |a: usize, b: usize, c: usize, d: usize| (m[a][b] * m[c][d] - m[a][d] * m[c][b]) * inv_det;
        Some(Self {
            m: [
                [c(1, 1, 2, 2), -c(0, 1, 2, 2), c(0, 1, 1, 2)],
                [-c(1, 0, 2, 2), c(0, 0, 2, 2), -c(0, 0, 1, 2)],
                [c(1, 0, 2, 1), -c(0, 0, 2, 1), c(0, 0, 1, 1)],
            ],
        })
    }
}

impl<S: Scalar> Mul<Vec3<S>> for Mat3<S> {
    type Output = Vec3<S>;
    #[inline(always)]
    fn mul(self, v: Vec3<S>) -> Vec3<S> {
        self.mul_vec(v)
    }
}
