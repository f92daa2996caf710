//! Small fixed-size linear algebra: 3-vectors and 3×3 matrices for frames, forces and inertia.

mod mat3;
mod vec3;

pub use mat3::Mat3;
pub use vec3::Vec3;
