//! Time integrators for `dy/dt = f(t, y)` on fixed-size states: fixed-step classic RK4 and
//! adaptive Dormand-Prince 5(4) with error control (local extrapolation).

/// One classic fourth-order Runge-Kutta step of size `h`.
pub fn rk4_step<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    h: f64,
) -> [f64; N] {
    let add = |a: &[f64; N], k: &[f64; N], s: f64| -> [f64; N] {
        std::array::from_fn(|i| a[i] + s * k[i])
    };
    let k1 = f(t, y);
    let k2 = f(t + 0.5 * h, &add(y, &k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &add(y, &k2, 0.5 * h));
    let k4 = f(t + h, &add(y, &k3, h));
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Integrate with RK4 from `t0` to `t1` in equal steps no longer than `h_max`.
pub fn rk4<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
    t0: f64,
    t1: f64,
    y0: [f64; N],
    h_max: f64,
) -> [f64; N] {
    let n = ((t1 - t0) / h_max).ceil().max(1.0) as usize;
    let h = (t1 - t0) / n as f64;
    let mut y = y0;
    for k in 0..n {
        y = rk4_step(f, t0 + k as f64 * h, &y, h);
    }
    y
}

// Dormand-Prince 5(4) tableau.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order weights (= last row of A, FSAL).
const B5: [f64; 7] = [A[6][0], A[6][1], A[6][2], A[6][3], A[6][4], A[6][5], 0.0];
/// Fourth-order embedded weights.
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// One Dormand-Prince step: the fifth-order solution and the error estimate (y5 - y4).
pub fn dp45_step<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    h: f64,
) -> ([f64; N], [f64; N]) {
    let mut k = [[0.0; N]; 7];
    k[0] = f(t, y);
    for s in 1..7 {
        let ys: [f64; N] =
            std::array::from_fn(|i| y[i] + h * (0..s).map(|j| A[s][j] * k[j][i]).sum::<f64>());
        k[s] = f(t + C[s] * h, &ys);
    }
    let y5: [f64; N] =
        std::array::from_fn(|i| y[i] + h * (0..7).map(|j| B5[j] * k[j][i]).sum::<f64>());
    let err: [f64; N] =
        std::array::from_fn(|i| h * (0..7).map(|j| (B5[j] - B4[j]) * k[j][i]).sum::<f64>());
    (y5, err)
}

/// Error-control settings of the adaptive integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step, s.
    pub h_max: f64,
    /// Smallest step before giving up, s.
    pub h_min: f64,
    /// The most steps (accepted and rejected) one call may try before giving up: what bounds
    /// the cost of a stiff or chattering system, whose steps would otherwise shrink towards
    /// `h_min` for as long as the interval lasts.
    pub max_steps: usize,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            rtol: 1e-6,
            atol: 1e-8,
            h_max: 0.1,
            h_min: 1e-10,
            max_steps: usize::MAX,
        }
    }
}

/// Why the adaptive integrator gave up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepFailure {
    /// It could not meet the tolerance above the smallest step.
    #[error("Dormand-Prince step fell below {h_min} s at t = {t} s")]
    TooSmall {
        /// Time, s.
        t: f64,
        /// The smallest step allowed, s.
        h_min: f64,
    },
    /// It tried its budget of steps ([`Tolerances::max_steps`]) before the interval's end.
    #[error("Dormand-Prince took its budget of {steps} steps by t = {t} s (a stiff or chattering system)")]
    Budget {
        /// Time reached, s.
        t: f64,
        /// The steps tried.
        steps: usize,
    },
}

/// Integrate adaptively from `t0` to exactly `t1`. `h` is the step to try first and returns
/// the step to try next. Also returns the number of steps tried (accepted and rejected),
/// at most `tol.max_steps`.
pub fn dp45<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
    t0: f64,
    t1: f64,
    y0: [f64; N],
    h: &mut f64,
    tol: &Tolerances,
) -> Result<([f64; N], usize), StepFailure> {
    let mut t = t0;
    let mut y = y0;
    let mut steps = 0;
    while t < t1 {
        if steps >= tol.max_steps {
            return Err(StepFailure::Budget { t, steps });
        }
        let remaining = t1 - t;
        let mut hs = h.min(tol.h_max).max(tol.h_min);
        let last = hs >= remaining;
        if last {
            hs = remaining;
        }
        let (y5, err) = dp45_step(f, t, &y, hs);
        steps += 1;
        let mut e2 = 0.0;
        for i in 0..N {
            let sc = tol.atol + tol.rtol * y[i].abs().max(y5[i].abs());
            e2 += (err[i] / sc).powi(2);
        }
        let e = (e2 / N as f64).sqrt();
        let factor = if e == 0.0 {
            5.0
        } else {
            (0.9 * e.powf(-0.2)).clamp(0.2, 5.0)
        };
        if e <= 1.0 {
            t = if last { t1 } else { t + hs };
            y = y5;
            if !last {
                *h = hs * factor;
            }
        } else {
            *h = hs * factor.min(1.0);
            if *h < tol.h_min {
                return Err(StepFailure::TooSmall {
                    t,
                    h_min: tol.h_min,
                });
            }
        }
    }
    Ok((y, steps))
}
