//! Frame rotations: orthonormal, mutually inverse, consistent with each other.

use dasmat_core::frames::{
    airspeed_angles, body_velocity, dcm_body_to_airpath, dcm_body_to_stability, euler_rates, EulerAngles, Quaternion,
};
use dasmat_core::math::{Mat3, Vec3};

fn max_dev_from_identity(m: &Mat3<f64>) -> f64 {
    let i = Mat3::<f64>::identity();
    (0..3)
        .flat_map(|r| (0..3).map(move |c| (r, c)))
        .map(|(r, c)| (m.m[r][c] - i.m[r][c]).abs())
        .fold(0.0, f64::max)
}

/// A spread of angles including the awkward ones (negative, > π/2 for heading, near limits).
fn angles() -> Vec<(f64, f64, f64)> {
    let mut v = vec![];
    for psi in [-3.0, -1.2, 0.0, 0.7, 2.9] {
        for theta in [-1.5, -0.4, 0.0, 0.3, 1.4] {
            for phi in [-3.1, -0.8, 0.0, 0.5, 2.0] {
                v.push((psi, theta, phi));
            }
        }
    }
    v
}

#[test]
fn euler_dcm_is_orthonormal_and_its_transpose_inverts_it() {
    for (psi, theta, phi) in angles() {
        let c = EulerAngles::new(psi, theta, phi).dcm_earth_to_body();
        assert!(max_dev_from_identity(&c.mul_mat(&c.transpose())) < 1e-15);
        assert!((c.determinant() - 1.0).abs() < 1e-15);
        let v = Vec3::new(1.0, -2.0, 3.0);
        let back = c.tmul_vec(c.mul_vec(v));
        assert!((back - v).norm() < 1e-14);
        // Euler angles round-trip.
        let e = EulerAngles::from_dcm(&c);
        let c2 = e.dcm_earth_to_body();
        assert!(max_dev_from_identity(&c2.mul_mat(&c.transpose())) < 1e-13);
    }
}

#[test]
fn quaternion_gives_the_same_rotation() {
    for (psi, theta, phi) in angles() {
        let e = EulerAngles::new(psi, theta, phi);
        let q = Quaternion::from_euler(&e);
        let n = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
        assert!((n - 1.0).abs() < 1e-15);
        assert!(max_dev_from_identity(&q.dcm_earth_to_body().mul_mat(&e.dcm_earth_to_body().transpose())) < 1e-14);
    }
}

#[test]
fn stability_and_airpath_axes() {
    for alpha in [-0.5, 0.0, 0.2, 1.0] {
        for beta in [-0.4, 0.0, 0.1] {
            let cs = dcm_body_to_stability(alpha);
            let ca = dcm_body_to_airpath(alpha, beta);
            assert!(max_dev_from_identity(&cs.mul_mat(&cs.transpose())) < 1e-15);
            assert!(max_dev_from_identity(&ca.mul_mat(&ca.transpose())) < 1e-15);
            // The air velocity lies along the air-path x axis.
            let vb = body_velocity(50.0, alpha, beta);
            let va = ca.mul_vec(vb);
            assert!((va.x - 50.0).abs() < 1e-12 && va.y.abs() < 1e-12 && va.z.abs() < 1e-12);
            // In stability axes it has no z component.
            assert!(cs.mul_vec(vb).z.abs() < 1e-12);
            let (v, a, b) = airspeed_angles(vb);
            assert!((v - 50.0).abs() < 1e-12 && (a - alpha).abs() < 1e-14 && (b - beta).abs() < 1e-14);
        }
    }
}

#[test]
fn euler_rates_match_the_dcm_derivative() {
    // Ċ_be = −[ω×] C_be: check by a central difference of C along the Euler rates.
    let e = EulerAngles::new(0.4, 0.2, -0.3);
    let (p, q, r): (f64, f64, f64) = (0.1, -0.05, 0.2);
    let (psid, thd, phid) = euler_rates(&e.trig(), p, q, r);
    let h = 1e-6;
    let cp = EulerAngles::new(e.psi + h * psid, e.theta + h * thd, e.phi + h * phid).dcm_earth_to_body();
    let cm = EulerAngles::new(e.psi - h * psid, e.theta - h * thd, e.phi - h * phid).dcm_earth_to_body();
    let c = e.dcm_earth_to_body();
    let w = Mat3::from_rows([[0.0, -r, q], [r, 0.0, -p], [-q, p, 0.0]]);
    let expect = w.mul_mat(&c);
    for i in 0..3 {
        for j in 0..3 {
            let d = (cp.m[i][j] - cm.m[i][j]) / (2.0 * h);
            assert!(
                (d + expect.m[i][j]).abs() < 1e-8,
                "({i},{j}) {d} vs {}",
                -expect.m[i][j]
            );
        }
    }
}

#[test]
fn inverse_of_singular_matrix_is_none() {
    let m = Mat3::from_rows([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]]);
    assert!(m.inverse().is_none());
    let m = Mat3::from_rows([[5.0, 0.0, -1.0], [0.0, 7.0, 0.0], [-1.0, 0.0, 11.0]]);
    assert!(max_dev_from_identity(&m.mul_mat(&m.inverse().unwrap())) < 1e-15);
}
