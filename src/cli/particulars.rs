//! `hydrofit hydrostatics`: the particulars of a mesh or a hull at a draught or a
//! displacement, and the hydrostatic curves against draught.

use super::values;
use crate::tables::mesh::particulars::{self, Keel, Particulars};
use crate::tables::mesh::Mesh;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Facets around and rings along a hull meshed for its particulars: the 1440-gon's area is
/// 3.2e-6 below the circle's, well under a table's accuracy.
pub(super) const HULL_MESH: (usize, usize) = (1440, 200);

/// Arguments of `hydrofit hydrostatics`.
#[derive(Debug, Clone, clap::Args)]
pub struct HydrostaticsArgs {
    /// Hull TOML (default: the report's cylinder), meshed finely for the sums.
    #[arg(long, conflicts_with = "stl")]
    pub hull: Option<PathBuf>,
    /// A closed STL mesh of the body (body frame, z down; see --z-up), checked and repaired
    /// as `mesh-check` does.
    #[arg(long)]
    pub stl: Option<PathBuf>,
    /// The mesh file's z points up (most ship and CAD files): it is turned 180 degrees
    /// about x into the body frame.
    #[arg(long, requires = "stl")]
    pub z_up: bool,
    /// The keel line (baseline) in the file's vertical coordinate, m (z up with --z-up, else
    /// z down): draught and heights are measured from it (default: the body's deepest
    /// point; a ship's sonar dome or appendages may reach below its baseline).
    #[arg(long, allow_hyphen_values = true, value_parser = values::body_offset)]
    pub baseline_m: Option<f64>,
    /// Draught: depth of the keel (see --baseline-m) below the surface, m.
    #[arg(long, value_parser = values::positive, required_unless_present_any = ["displacement", "curves"], conflicts_with = "displacement")]
    pub draught: Option<f64>,
    /// Displacement, kg: the draught that displaces it is found.
    #[arg(long, value_parser = values::positive)]
    pub displacement: Option<f64>,
    /// Centre of gravity above the keel, m: adds GM_T, GM_L, and MCT.
    #[arg(long, value_parser = values::positive)]
    pub kg: Option<f64>,
    /// Trim (pitch, nose up positive), degrees.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub trim_deg: f64,
    /// Water density, kg/m^3.
    #[arg(long, default_value_t = 1025.0, value_parser = values::density)]
    pub density: f64,
    /// Hydrostatic curves: FIRST:LAST:N draughts (m), written as CSV to -o.
    #[arg(long, value_name = "T1:T2:N")]
    pub curves: Option<String>,
    /// Output CSV of the curves (default: reports/hydrostatics/<body>-curves.csv).
    #[arg(short, long, requires = "curves")]
    pub output: Option<PathBuf>,
}

/// The body: a checked mesh (turned when its z is up), or a hull meshed finely.
pub(super) fn body(
    stl: Option<&Path>,
    hull: Option<&Path>,
    z_up: bool,
) -> crate::Result<(Mesh, String)> {
    if let Some(p) = stl {
        let b = super::mesh_check::load_mesh(p)?;
        let mut m = b.mesh;
        if z_up {
            m.vertices
                .iter_mut()
                .for_each(|v| *v = [v[0], -v[1], -v[2]]);
        }
        return Ok((m, p.display().to_string()));
    }
    let h = crate::tables::read_hull(hull)?;
    let tris = crate::tables::stl::mesh_hull(&h, HULL_MESH.0, HULL_MESH.1);
    Ok((Mesh::from_triangles(&tris), h.name.clone()))
}

/// What the draught is measured from: the baseline given in the file's vertical coordinate
/// (`z_up`: up), else the deepest point.
pub(super) fn keel(baseline_m: Option<f64>, z_up: bool) -> Keel {
    match baseline_m {
        Some(z) if z_up => Keel::Baseline(-z),
        Some(z) => Keel::Baseline(z),
        None => Keel::DeepestPoint,
    }
}

/// Why draught `t` (m) cannot be floated at: the body is wholly dry or wholly under water
/// there (its extent from the keel, at the trim, is in the message).
pub(super) fn check_draught(
    mesh: &Mesh,
    t: f64,
    trim: f64,
    keel: Keel,
    input: &Path,
) -> crate::Result<()> {
    let (dry, wet) = particulars::draught_range(mesh, trim, keel);
    if t > dry && t < wet {
        return Ok(());
    }
    Err(crate::Error::invalid(
        input,
        None,
        format!(
            "draught {t} m: expected one within the body's extent, {:.6} to {:.6} m from the keel at this trim (beyond it the body is wholly dry or wholly under water)",
            dry.max(0.0),
            wet
        ),
    ))
}

/// `T1:T2:N`: N >= 2 draughts from T1 to T2 (0 < T1 < T2), at most 10,000.
fn parse_curves(s: &str, input: &Path) -> crate::Result<(f64, f64, usize)> {
    let parts: Vec<&str> = s.split(':').collect();
    let bad = || {
        crate::Error::invalid(
            input,
            None,
            format!("--curves: expected T1:T2:N with 0 < T1 < T2 (m) and N from 2 to 10000, found {s:?}"),
        )
    };
    let [a, b, n] = parts[..] else {
        return Err(bad());
    };
    let (a, b): (f64, f64) = (a.parse().map_err(|_| bad())?, b.parse().map_err(|_| bad())?);
    let n: usize = n.parse().map_err(|_| bad())?;
    if !(a.is_finite() && b.is_finite() && a > 0.0 && b > a && (2..=10_000).contains(&n)) {
        return Err(bad());
    }
    Ok((a, b, n))
}

/// `v` to 7 significant digits (at least 0 decimals), so that a robot's 0.01388206 m^3 and a
/// ship's 8386.465 m^3 print alike.
fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (6 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.decimals$}")
}

/// One printed particular: symbol, value, unit, definition.
type Row = (&'static str, f64, &'static str, &'static str);

/// The particulars of the hull's geometry, in print order.
fn geometry_rows(p: &Particulars, rho: f64) -> Vec<Row> {
    vec![
        ("T", p.draught_m, "m", "draught (keel below the surface)"),
        (
            "trim",
            p.trim_rad.to_degrees(),
            "deg",
            "pitch, nose up positive",
        ),
        ("V", p.volume_m3, "m^3", "displaced volume"),
        ("Delta", rho * p.volume_m3 / 1000.0, "t", "displacement"),
        ("L_wl", p.waterline_length_m, "m", "waterline length"),
        ("B_wl", p.waterline_beam_m, "m", "waterline beam"),
        ("S", p.wetted_surface_m2, "m^2", "wetted surface"),
        (
            "C_B",
            p.block_coefficient,
            "",
            "block coefficient V / (L_wl B_wl T)",
        ),
        (
            "C_M",
            p.midship_coefficient,
            "",
            "midship coefficient A_M / (B_wl T), A_M at mid L_wl",
        ),
        (
            "LCB",
            p.lcb_m,
            "m",
            "centre of buoyancy, x of the body's origin",
        ),
        ("KB", p.kb_m, "m", "centre of buoyancy above the keel"),
        ("A_WP", p.waterplane_area_m2, "m^2", "waterplane area"),
        (
            "LCF",
            p.lcf_m,
            "m",
            "centre of flotation, x of the body's origin",
        ),
        (
            "BM_T",
            p.bm_t_m,
            "m",
            "transverse metacentric radius I_T / V",
        ),
        (
            "BM_L",
            p.bm_l_m,
            "m",
            "longitudinal metacentric radius I_L / V",
        ),
    ]
}

/// The particulars as text, with their definitions and units.
fn describe(p: &Particulars, kg: Option<f64>, rho: f64) -> String {
    let st = p.stability(kg.unwrap_or(0.0), rho);
    let mut rows = geometry_rows(p, rho);
    rows.push((
        "TPC",
        st.tpc_t_per_cm,
        "t/cm",
        "tonnes per centimetre immersion",
    ));
    if let Some(kg) = kg {
        rows.extend([
            ("KG", kg, "m", "centre of gravity above the keel (given)"),
            (
                "GM_T",
                st.gm_t_m,
                "m",
                "transverse metacentric height KB + BM_T - KG",
            ),
            (
                "GM_L",
                st.gm_l_m,
                "m",
                "longitudinal metacentric height KB + BM_L - KG",
            ),
            (
                "MCT",
                st.mct_t_m_per_cm,
                "t m/cm",
                "moment to change trim 1 cm, Delta GM_L / (100 L_wl)",
            ),
        ]);
    }
    let mut s = String::new();
    for (name, v, unit, what) in rows {
        let _ = writeln!(s, "  {name:<8} {:>16} {unit:<8} {what}", significant(v));
    }
    s
}

/// The curves' CSV: one row per draught.
fn curves_csv(rows: &[Particulars], kg: Option<f64>, rho: f64) -> String {
    let mut s = String::from("draught_m,volume_m3,displacement_t,waterline_length_m,waterline_beam_m,wetted_surface_m2,block_coefficient,midship_coefficient,lcb_m,kb_m,waterplane_area_m2,lcf_m,bm_t_m,bm_l_m,tpc_t_per_cm,gm_t_m,gm_l_m,mct_t_m_per_cm\n");
    for p in rows {
        let st = p.stability(kg.unwrap_or(0.0), rho);
        let (gt, gl, mct) = match kg {
            Some(_) => (
                st.gm_t_m.to_string(),
                st.gm_l_m.to_string(),
                st.mct_t_m_per_cm.to_string(),
            ),
            None => (String::new(), String::new(), String::new()),
        };
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{gt},{gl},{mct}",
            p.draught_m,
            p.volume_m3,
            rho * p.volume_m3 / 1000.0,
            p.waterline_length_m,
            p.waterline_beam_m,
            p.wetted_surface_m2,
            p.block_coefficient,
            p.midship_coefficient,
            p.lcb_m,
            p.kb_m,
            p.waterplane_area_m2,
            p.lcf_m,
            p.bm_t_m,
            p.bm_l_m,
            st.tpc_t_per_cm
        );
    }
    s
}

impl HydrostaticsArgs {
    /// Print the particulars at the draught (or displacement); write the curves.
    pub fn run(self) -> crate::Result<()> {
        let input = self
            .stl
            .clone()
            .or(self.hull.clone())
            .unwrap_or_else(|| "hull".into());
        let curves = self
            .curves
            .as_deref()
            .map(|c| parse_curves(c, &input))
            .transpose()?;
        if !(-45.0..=45.0).contains(&self.trim_deg) {
            return Err(crate::Error::invalid(
                &input,
                None,
                format!(
                    "--trim-deg: expected -45 to 45 degrees, found {}",
                    self.trim_deg
                ),
            ));
        }
        let (mesh, name) = body(self.stl.as_deref(), self.hull.as_deref(), self.z_up)?;
        let trim = self.trim_deg.to_radians();
        let keel = keel(self.baseline_m, self.z_up);
        let rho = self.density;
        let out = curves.map(|_| {
            self.output.clone().unwrap_or_else(|| {
                super::layout::Layout::default()
                    .hydrostatics()
                    .join(format!("{}-curves.csv", super::layout::file_name_of(&name)))
            })
        });
        if let Some(o) = &out {
            crate::io::plan_outputs(&[o.as_path()])?;
        }
        let draught = match (self.draught, self.displacement) {
            (Some(t), _) => Some(t),
            (None, Some(kg)) => Some(particulars::draught_for_volume(&mesh, kg / rho, trim, keel).ok_or_else(|| {
                crate::Error::invalid(&input, None, format!("--displacement {kg} kg: the whole body displaces less ({:.6e} kg at {rho} kg/m^3)", rho * mesh.signed_volume()))
            })?),
            (None, None) => None,
        };
        for t in draught
            .iter()
            .chain(curves.iter().flat_map(|c| [&c.0, &c.1]))
        {
            check_draught(&mesh, *t, trim, keel, &input)?;
        }
        if let Some(t) = draught {
            let p = particulars::at_draught(&mesh, t, trim, keel);
            println!(
                "hydrostatics of {name} in water of {rho} kg/m^3:\n{}",
                describe(&p, self.kg, rho)
            );
        }
        if let (Some((a, b, n)), Some(o)) = (curves, out) {
            let rows: Vec<Particulars> = (0..n)
                .map(|k| {
                    particulars::at_draught(
                        &mesh,
                        a + (b - a) * k as f64 / (n - 1) as f64,
                        trim,
                        keel,
                    )
                })
                .collect();
            crate::io::write_atomic(&o, curves_csv(&rows, self.kg, rho).as_bytes())?;
            println!(
                "hydrostatic curves ({n} draughts from {a} to {b} m): {}",
                o.display()
            );
        }
        Ok(())
    }
}
