//! Small fixed-size linear algebra: 3-vectors and 3×3 matrices for frames, forces and inertia;
//! dense N×N solves for trim and linearization; a complex type for modal analysis.

mod complex;
pub mod dense;
pub mod eigen;
mod mat3;
pub mod power;
mod power_tables;
pub mod trig_f32;
mod vec3;

pub use complex::Complex;
pub use mat3::Mat3;
pub use vec3::Vec3;

/// `a[i][j]`, or the default (zero) out of range: indexing that needs no bounds-check panic
/// (the core's no-panic proof; every caller's indices are in range).
#[inline(always)]
pub(crate) fn at<T: Copy + Default, const R: usize, const C: usize>(a: &[[T; C]; R], i: usize, j: usize) -> T {
    a.get(i).and_then(|r| r.get(j)).copied().unwrap_or_default()
}

/// `&mut a[i][j]`, or `None` out of range.
#[inline(always)]
pub(crate) fn at_mut<T, const R: usize, const C: usize>(a: &mut [[T; C]; R], i: usize, j: usize) -> Option<&mut T> {
    a.get_mut(i).and_then(|r| r.get_mut(j))
}

/// Swaps elements `i` and `j` of `a` (nothing when either is out of range).
#[inline(always)]
pub(crate) fn swap<T>(a: &mut [T], i: usize, j: usize) {
    let (lo, hi) = (i.min(j), i.max(j));
    if let Some((first, rest)) = a.get_mut(lo..=hi).and_then(|s| s.split_first_mut()) {
        if let Some(last) = rest.last_mut() {
            core::mem::swap(first, last);
        }
    }
}
