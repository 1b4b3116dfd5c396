//! The 6-DoF model of the report (chapter 4.a, after Fossen):
//! `(M_RB + M_A) nu_dot + C_RB(nu) nu + C_A(nu_r) nu_r = tau_damping + tau_restoring + tau_control`,
//! all in the body frame about CO. Coriolis matrices use the skew-symmetric parametrisation
//! `C(nu) = [[0, -S(M11 nu1 + M12 nu2)], [-S(M11 nu1 + M12 nu2), -S(M21 nu1 + M22 nu2)]]`
//! (Fossen, Theorem 3.2 and eq. 6.43), so `nu^T C(nu) nu = 0`.
//! Restoring forces act in the world vertical: weight `m g` at the centre of gravity and
//! buoyancy `rho g V` at the centre of buoyancy.

use crate::frame::{cross, Vec3};

/// A 6x6 matrix, row major.
pub type Mat6 = [[f64; 6]; 6];
/// A 3x3 matrix, row major.
pub type Mat3 = [[f64; 3]; 3];

/// Skew-symmetric matrix `S(a)` with `S(a) b = a x b`.
pub fn skew(a: Vec3) -> Mat3 {
    [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]]
}

/// Rigid-body inertia matrix about CO for mass `m` (kg), centre of gravity `r_g` (m) and
/// inertia tensor `i_o` about CO (kg m^2): `[[m I, -m S(r_g)], [m S(r_g), I_o]]`.
pub fn rigid_body_mass(m: f64, r_g: Vec3, i_o: Mat3) -> Mat6 {
    let s = skew(r_g);
    let mut out = [[0.0; 6]; 6];
    for i in 0..3 {
        out[i][i] = m;
        for j in 0..3 {
            out[i][3 + j] = -m * s[i][j];
            out[3 + i][j] = m * s[i][j];
            out[3 + i][3 + j] = i_o[i][j];
        }
    }
    out
}

/// `M nu`.
pub fn mat_vec(m: &Mat6, v: &[f64; 6]) -> [f64; 6] {
    std::array::from_fn(|i| (0..6).map(|j| m[i][j] * v[j]).sum())
}

/// The Coriolis-centripetal matrix of an inertia matrix `m` at velocity `nu`.
pub fn coriolis(m: &Mat6, nu: &[f64; 6]) -> Mat6 {
    let p = mat_vec(m, nu);
    let s1 = skew([p[0], p[1], p[2]]);
    let s2 = skew([p[3], p[4], p[5]]);
    let mut c = [[0.0; 6]; 6];
    for i in 0..3 {
        for j in 0..3 {
            c[i][3 + j] = -s1[i][j];
            c[3 + i][j] = -s1[i][j];
            c[3 + i][3 + j] = -s2[i][j];
        }
    }
    c
}

/// `C(nu) nu` without forming C: `[nu2 x p1, nu1 x p1 + nu2 x p2]`, `p = M nu`.
pub fn coriolis_force(m: &Mat6, nu: &[f64; 6]) -> [f64; 6] {
    let p = mat_vec(m, nu);
    let (p1, p2) = ([p[0], p[1], p[2]], [p[3], p[4], p[5]]);
    let (v1, v2) = ([nu[0], nu[1], nu[2]], [nu[3], nu[4], nu[5]]);
    let a = cross(v2, p1);
    let b = cross(v1, p1);
    let c = cross(v2, p2);
    [a[0], a[1], a[2], b[0] + c[0], b[1] + c[1], b[2] + c[2]]
}

/// Unit quaternion `[w, x, y, z]` (body to world) to rotation matrix.
pub fn rotation(q: &[f64; 4]) -> Mat3 {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let (w, x, y, z) = (q[0] / n, q[1] / n, q[2] / n, q[3] / n);
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// Quaternion of ZYX Euler angles (roll, pitch, yaw; rad).
pub fn quaternion_from_euler(roll: f64, pitch: f64, yaw: f64) -> [f64; 4] {
    let (sr, cr) = (0.5 * roll).sin_cos();
    let (sp, cp) = (0.5 * pitch).sin_cos();
    let (sy, cy) = (0.5 * yaw).sin_cos();
    [
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ]
}

/// ZYX Euler angles (roll, pitch, yaw; rad) of a rotation matrix.
pub fn euler(r: &Mat3) -> [f64; 3] {
    [
        r[2][1].atan2(r[2][2]),
        (-r[2][0]).clamp(-1.0, 1.0).asin(),
        r[1][0].atan2(r[0][0]),
    ]
}

/// `q_dot = 1/2 q (x) (0, omega) + k/2 (1 - |q|^2) q`: quaternion kinematics with the usual
/// normalising feedback (gain `k`, 1/s) that keeps the norm at 1 against round-off.
pub fn quaternion_rate(q: &[f64; 4], omega: Vec3, k: f64) -> [f64; 4] {
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    let (p, qq, r) = (omega[0], omega[1], omega[2]);
    let n2 = w * w + x * x + y * y + z * z;
    let g = 0.5 * k * (1.0 - n2);
    [
        0.5 * (-x * p - y * qq - z * r) + g * w,
        0.5 * (w * p + y * r - z * qq) + g * x,
        0.5 * (w * qq + z * p - x * r) + g * y,
        0.5 * (w * r + x * qq - y * p) + g * z,
    ]
}

/// `R^T v`.
pub fn transpose_mul(r: &Mat3, v: Vec3) -> Vec3 {
    std::array::from_fn(|i| r[0][i] * v[0] + r[1][i] * v[1] + r[2][i] * v[2])
}

/// `R v`.
pub fn mul(r: &Mat3, v: Vec3) -> Vec3 {
    std::array::from_fn(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
}

/// Force and moment about CO of a force `f` (body frame) acting at `r` (body frame).
pub fn wrench(f: Vec3, r: Vec3) -> [f64; 6] {
    let m = cross(r, f);
    [f[0], f[1], f[2], m[0], m[1], m[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coriolis_matrix_is_skew_and_matches_the_force_form() {
        let m = rigid_body_mass(
            17.5,
            [0.01, -0.002, 0.02],
            [[0.05, 0.001, 0.0], [0.001, 2.1, 0.0], [0.0, 0.0, 2.2]],
        );
        for nu in [
            [0.3, -0.2, 0.1, 0.05, -0.4, 0.2],
            [1.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        ] {
            let c = coriolis(&m, &nu);
            let cn = mat_vec(&c, &nu);
            let f = coriolis_force(&m, &nu);
            for i in 0..6 {
                assert!((cn[i] - f[i]).abs() < 1e-12);
                for j in 0..6 {
                    assert!((c[i][j] + c[j][i]).abs() < 1e-12);
                }
            }
            let e: f64 = (0..6).map(|i| nu[i] * cn[i]).sum();
            assert!(e.abs() < 1e-12, "nu^T C nu = {e}");
        }
    }

    #[test]
    fn quaternions_and_euler_angles_agree() {
        for (r, p, y) in [(0.1, -0.7, 2.0), (0.0, 1.2, -0.3), (-0.5, 0.2, 0.0)] {
            let q = quaternion_from_euler(r, p, y);
            let e = euler(&rotation(&q));
            assert!(
                (e[0] - r).abs() < 1e-12 && (e[1] - p).abs() < 1e-12 && (e[2] - y).abs() < 1e-12
            );
        }
        // Pitch up: the nose (body x) points up, i.e. to negative world z.
        let r = rotation(&quaternion_from_euler(0.0, 0.5, 0.0));
        assert!(r[2][0] < 0.0);
    }
}
