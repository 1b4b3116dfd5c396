//! Added mass of an axisymmetric hull by a potential-flow panel method (Hess and Smith's
//! source method for bodies of revolution).
//!
//! The meridian of the hull ([`mesh::panels`]) is cut into straight panels, each carrying a
//! ring source of constant strength per unit area. Two problems are solved, in unbounded
//! fluid:
//! - **axial** (mode 0): the hull moving along x at unit speed, `dphi/dn = n_x`; gives
//!   `m_A11`;
//! - **transverse** (mode 1, strength `sigma(s) cos theta`): the hull moving along y,
//!   `dphi/dn = n_r cos theta`, and turning about z, `dphi/dn = (x n_r - r n_x) cos theta`;
//!   gives `m_A22`, `m_A66` and the coupling `m_A26`. Heave and pitch follow by the hull's
//!   symmetry of revolution: `m_A33 = m_A22`, `m_A55 = m_A66`, `m_A35 = -m_A26`.
//!
//! The source strengths solve the normal-velocity condition at every panel's midpoint; the
//! influence of a ring panel uses the closed-form kernels of `kernel` (complete elliptic
//! integrals), integrated along the panel by Gauss-Legendre rules refined near the point, and
//! on the point's own panel by a rule that absorbs the logarithmic singularity, plus the
//! jump `sigma / 2` of the sheet. The added mass is `m_ij = -rho int_S phi_j n_i dS` (normal
//! out of the hull; for rotations `n_i` is `(r x n)_i`), about CO, body frame. Roll
//! (`m_A44`) and the surge couplings vanish for a body of revolution.
//!
//! [`added_mass`] solves at the requested panel count and at half of it, so that the
//! discretisation error is visible; see [`PanelAddedMass`].

pub(crate) mod kernel;
pub mod mesh;

use crate::hull::Hull;
use crate::numerics::{Lu, Singular};
use crate::quadrature::gauss_legendre;
use kernel::ring_integrals;
use mesh::Panel;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The default number of meridian panels: the report's cylinder is then within 0.02 % of its
/// value at four times as many panels in every term, and Lamb's spheroids within 0.1 %.
pub const DEFAULT_PANELS: usize = 400;

/// The fewest meridian panels the method accepts.
pub const MIN_PANELS: usize = 16;

/// The most meridian panels the method accepts: 4,000 panels and their half take about 45 s
/// and 0.5 GB on 2 cores (the dense influence matrices grow as the square of the count, so
/// 100,000 would need 80 GB); the default is already within 0.02 % of four times as many.
pub const MAX_PANELS: usize = 4000;

/// Why the panel method could not give an added mass.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PanelError {
    /// The hull has no surface (zero radius everywhere).
    #[error("the hull has no surface to put panels on")]
    NoSurface,
    /// Fewer panels than the method needs.
    #[error("at least 16 panels are needed, {0} were asked for")]
    TooFewPanels(usize),
    /// More panels than [`MAX_PANELS`], whose dense matrices would not fit in memory.
    #[error("at most {MAX_PANELS} panels are accepted (about 45 s and 0.5 GB; the matrices grow as the square), {0} were asked for")]
    TooManyPanels(usize),
    /// The influence matrix could not be factorised.
    #[error("the {mode} influence matrix is singular: {source}")]
    Singular {
        /// Which problem: "axial" or "transverse".
        mode: &'static str,
        /// The failed pivot.
        source: Singular,
    },
}

/// One solution of the panel method at one panel count.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PanelSolution {
    /// Number of meridian panels.
    pub panels: usize,
    /// `M_A` about CO, body frame, rows/columns u v w p q r (kg, kg m, kg m^2).
    pub matrix: [[f64; 6]; 6],
    /// `|m_A26 - m_A62|`, kg m: the two ways of computing the coupling differ by this much
    /// (Green's theorem makes them equal in the limit), a check on the solution.
    pub coupling_asymmetry: f64,
}

/// The panel method's added mass with its convergence in panel count.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PanelAddedMass {
    /// The solution at the requested panel count (the values to use).
    pub fine: PanelSolution,
    /// The solution at half the panel count.
    pub coarse: PanelSolution,
    /// Estimated discretisation error of each entry of `fine.matrix`: `|fine - coarse|`.
    /// This is the error itself where the method converges at first order in the panel size
    /// (curved hulls: flat panels with constant strength leave a curvature error of that
    /// order) and about three times it where it converges at second order (hulls of
    /// cylinders, cones and flat ends).
    pub error: [[f64; 6]; 6],
}

/// A panel count within [`MIN_PANELS`]..=[`MAX_PANELS`].
pub fn check_panels(panels: usize) -> Result<(), PanelError> {
    match panels {
        n if n < MIN_PANELS => Err(PanelError::TooFewPanels(n)),
        n if n > MAX_PANELS => Err(PanelError::TooManyPanels(n)),
        _ => Ok(()),
    }
}

/// Added mass of `hull` in fluid of `density` (kg/m^3) at about `panels` meridian panels and
/// at half as many.
pub fn added_mass(hull: &Hull, density: f64, panels: usize) -> Result<PanelAddedMass, PanelError> {
    check_panels(panels)?;
    let fine = solve(hull, density, panels)?;
    let coarse = solve(hull, density, panels / 2)?;
    let error = std::array::from_fn(|i| {
        std::array::from_fn(|j| (fine.matrix[i][j] - coarse.matrix[i][j]).abs())
    });
    Ok(PanelAddedMass {
        fine,
        coarse,
        error,
    })
}

/// The influence of one panel's unit source strength at a collocation point: potential and
/// normal velocity, for modes 0 and 1.
#[derive(Debug, Clone, Copy, Default)]
struct Influence {
    potential: [f64; 2],
    normal_velocity: [f64; 2],
}

/// A collocation point: position `(x, r)` and outward normal `(n_x, n_r)`.
#[derive(Debug, Clone, Copy)]
struct Collocation {
    at: [f64; 2],
    normal: [f64; 2],
}

impl Influence {
    /// Add the ring at `q` with meridian length weight `w` (m). `on_own_panel`: the point
    /// lies on the line of the panel, so the normal distance is zero exactly.
    fn add(&mut self, p: &Collocation, q: [f64; 2], w: f64, on_own_panel: bool) {
        let dx = p.at[0] - q[0];
        let ring = ring_integrals(dx, p.at[1], q[1]);
        let normal_distance = if on_own_panel {
            0.0
        } else {
            p.normal[0] * dx + p.normal[1] * (p.at[1] - q[1])
        };
        let f = w * q[1] / (4.0 * PI);
        for mode in 0..2 {
            self.potential[mode] -= f * ring.potential[mode];
            self.normal_velocity[mode] += f
                * (normal_distance * ring.inverse_cube[mode]
                    + p.normal[1] * q[1] * ring.radial[mode]);
        }
    }
}

/// Gauss-Legendre points on `[-1, 1]`: 2 and 4 points.
const GL2: [(f64, f64); 2] = [
    (-0.577_350_269_189_625_8, 1.0),
    (0.577_350_269_189_625_8, 1.0),
];
const GL4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

/// Integrate the panel's influence over `t` in `[t0, t1]` at a point off the panel: two
/// points where the piece is short against its distance, four where it is within 0.6 of it,
/// halving otherwise.
fn integrate_off_panel(
    p: &Collocation,
    panel: &Panel,
    (t0, t1): (f64, f64),
    depth: u32,
    acc: &mut Influence,
) {
    let len = panel.length() * (t1 - t0);
    let c = panel.at(0.5 * (t0 + t1));
    let d = (p.at[0] - c[0]).hypot(p.at[1] - c[1]);
    let rule: &[(f64, f64)] = if len <= 0.2 * d {
        &GL2
    } else if len <= 0.6 * d || depth >= 30 {
        &GL4
    } else {
        let mid = 0.5 * (t0 + t1);
        integrate_off_panel(p, panel, (t0, mid), depth + 1, acc);
        integrate_off_panel(p, panel, (mid, t1), depth + 1, acc);
        return;
    };
    for &(x, w) in rule {
        let t = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * x;
        acc.add(p, panel.at(t), 0.5 * len * w, false);
    }
}

/// Points `(u, weight)` on `[0, 1]` for an integrand with a logarithmic singularity at 0:
/// Gauss-Legendre in `v` with `u = v^2`.
fn log_rule() -> &'static [(f64, f64)] {
    static RULE: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
    RULE.get_or_init(|| {
        gauss_legendre(12)
            .into_iter()
            .map(|(x, w)| {
                let v = 0.5 * (x + 1.0);
                (v * v, w * v)
            })
            .collect()
    })
}

/// The influence of a panel on its own midpoint: each half by the logarithmic rule from the
/// midpoint outward, plus the jump of the source sheet, `sigma / 2` along the outward normal.
fn own_panel(p: &Collocation, panel: &Panel) -> Influence {
    let mut acc = Influence::default();
    let half = 0.5 * panel.length();
    for sign in [-1.0, 1.0] {
        for &(u, w) in log_rule() {
            acc.add(p, panel.at(0.5 + sign * 0.5 * u), half * w, true);
        }
    }
    acc.normal_velocity = acc.normal_velocity.map(|v| v + 0.5);
    acc
}

/// Row-major influence matrices: normal velocity and potential, modes 0 and 1.
struct Influences {
    normal_velocity: [Vec<f64>; 2],
    potential: [Vec<f64>; 2],
}

/// The influence of panel `j` at collocation point `i`.
fn influence(points: &[Collocation], panels: &[Panel], i: usize, j: usize) -> Influence {
    if i == j {
        own_panel(&points[i], &panels[j])
    } else {
        let mut acc = Influence::default();
        integrate_off_panel(&points[i], &panels[j], (0.0, 1.0), 0, &mut acc);
        acc
    }
}

/// The four influence matrices, rows shared out among the available cores (every entry is
/// computed on its own, so the result does not depend on how many there are).
fn influences(panels: &[Panel], points: &[Collocation]) -> Influences {
    let n = panels.len();
    let mut out = Influences {
        normal_velocity: [vec![0.0; n * n], vec![0.0; n * n]],
        potential: [vec![0.0; n * n], vec![0.0; n * n]],
    };
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get().min(8));
    let rows = n.div_ceil(threads).max(1);
    let [v0, v1] = &mut out.normal_velocity;
    let [p0, p1] = &mut out.potential;
    std::thread::scope(|scope| {
        let blocks = v0
            .chunks_mut(rows * n)
            .zip(v1.chunks_mut(rows * n))
            .zip(p0.chunks_mut(rows * n).zip(p1.chunks_mut(rows * n)));
        for (block, ((v0, v1), (p0, p1))) in blocks.enumerate() {
            scope.spawn(move || {
                for (k, i) in (block * rows..n).take(v0.len() / n).enumerate() {
                    for j in 0..n {
                        let inf = influence(points, panels, i, j);
                        v0[k * n + j] = inf.normal_velocity[0];
                        v1[k * n + j] = inf.normal_velocity[1];
                        p0[k * n + j] = inf.potential[0];
                        p1[k * n + j] = inf.potential[1];
                    }
                }
            });
        }
    });
    out
}

fn times(a: &[f64], x: &[f64]) -> Vec<f64> {
    a.chunks_exact(x.len())
        .map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum())
        .collect()
}

/// Solve both problems at about `panels` panels.
pub fn solve(hull: &Hull, density: f64, panels: usize) -> Result<PanelSolution, PanelError> {
    check_panels(panels.max(MIN_PANELS))?;
    let mesh = mesh::panels(hull, panels);
    if mesh.is_empty() {
        return Err(PanelError::NoSurface);
    }
    let points: Vec<Collocation> = mesh
        .iter()
        .map(|p| Collocation {
            at: p.midpoint(),
            normal: p.normal(),
        })
        .collect();
    let n = mesh.len();
    let inf = influences(&mesh, &points);
    let [a0, a1] = inf.normal_velocity;
    let axial = Lu::new(a0, n).map_err(|source| PanelError::Singular {
        mode: "axial",
        source,
    })?;
    let transverse = Lu::new(a1, n).map_err(|source| PanelError::Singular {
        mode: "transverse",
        source,
    })?;
    // Right-hand sides: surge n_x; sway n_r; yaw x n_r - r n_x (all per cos theta in mode 1).
    let surge_bc: Vec<f64> = points.iter().map(|c| c.normal[0]).collect();
    let sway_bc: Vec<f64> = points.iter().map(|c| c.normal[1]).collect();
    let yaw_bc: Vec<f64> = points
        .iter()
        .map(|c| c.at[0] * c.normal[1] - c.at[1] * c.normal[0])
        .collect();
    let mut sigma_surge = surge_bc.clone();
    axial.solve(&mut sigma_surge);
    let mut sigma_sway = sway_bc.clone();
    transverse.solve(&mut sigma_sway);
    let mut sigma_yaw = yaw_bc.clone();
    transverse.solve(&mut sigma_yaw);
    let phi_surge = times(&inf.potential[0], &sigma_surge);
    let phi_sway = times(&inf.potential[1], &sigma_sway);
    let phi_yaw = times(&inf.potential[1], &sigma_yaw);
    // -rho int phi n dS: 2 pi r ds around the axis in mode 0, pi r ds (cos^2) in mode 1.
    let integral = |phi: &[f64], bc: &[f64], around: f64| -> f64 {
        -density
            * mesh
                .iter()
                .zip(phi.iter().zip(bc))
                .map(|(panel, (f, b))| f * b * around * panel.midpoint()[1] * panel.length())
                .sum::<f64>()
    };
    let m11 = integral(&phi_surge, &surge_bc, 2.0 * PI);
    let m22 = integral(&phi_sway, &sway_bc, PI);
    let m66 = integral(&phi_yaw, &yaw_bc, PI);
    let m26 = integral(&phi_yaw, &sway_bc, PI);
    let m62 = integral(&phi_sway, &yaw_bc, PI);
    // Fore-aft symmetric about CO: the coupling vanishes exactly (what is left is rounding).
    let coupling = if hull.is_fore_aft_symmetric() {
        0.0
    } else {
        0.5 * (m26 + m62)
    };
    let mut m = [[0.0; 6]; 6];
    m[0][0] = m11;
    m[1][1] = m22;
    m[2][2] = m22;
    m[4][4] = m66;
    m[5][5] = m66;
    m[1][5] = coupling;
    m[5][1] = coupling;
    // `0 - c` rather than `-c`: no negative zero in the files of symmetric hulls.
    m[2][4] = 0.0 - coupling;
    m[4][2] = 0.0 - coupling;
    Ok(PanelSolution {
        panels: n,
        matrix: m,
        coupling_asymmetry: (m26 - m62).abs(),
    })
}

#[cfg(test)]
mod tests;
