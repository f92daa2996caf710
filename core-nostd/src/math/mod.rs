//! Small fixed-size linear algebra: 3-vectors and 3×3 matrices for frames, forces and inertia;
//! dense N×N solves for trim and linearization; a complex type for modal analysis.

mod complex;
pub mod dense;
pub mod eigen;
mod mat3;
mod vec3;

pub use complex::Complex;
pub use mat3::Mat3;
pub use vec3::Vec3;
