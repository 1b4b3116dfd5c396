//! `hydrofit stability`: the GZ curve of a mesh or a hull at the displacement of an upright
//! condition, with free sinkage and trim, and the IS Code 2008 general criteria.

use super::particulars::{body, check_draught, keel};
use super::values;
use crate::tables::grid::{self, AxisUse};
use crate::tables::mesh::particulars::{self, Keel};
use crate::tables::mesh::stability::{self, GzPoint};
use crate::tables::mesh::Mesh;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The most heels a curve may have: each takes about 60 bisections of a clipping.
const MAX_HEELS: usize = 3601;

/// Arguments of `hydrofit stability`.
#[derive(Debug, Clone, clap::Args)]
pub struct StabilityArgs {
    /// Hull TOML (default: the report's cylinder), meshed finely.
    #[arg(long, conflicts_with = "stl")]
    pub hull: Option<PathBuf>,
    /// A closed STL mesh of the body (body frame, z down; see --z-up).
    #[arg(long)]
    pub stl: Option<PathBuf>,
    /// The mesh file's z points up: it is turned 180 degrees about x into the body frame.
    #[arg(long, requires = "stl")]
    pub z_up: bool,
    /// The keel line in the file's vertical coordinate, m (default: the deepest point).
    #[arg(long, allow_hyphen_values = true, value_parser = values::body_offset)]
    pub baseline_m: Option<f64>,
    /// Upright draught (keel below the surface), m.
    #[arg(long, value_parser = values::positive, required_unless_present = "displacement", conflicts_with = "displacement")]
    pub draught: Option<f64>,
    /// Displacement, kg (the upright draught is found).
    #[arg(long, value_parser = values::positive)]
    pub displacement: Option<f64>,
    /// Centre of gravity above the keel, m (on the centreline, above the upright centre of
    /// buoyancy).
    #[arg(long, value_parser = values::body_offset, allow_hyphen_values = true)]
    pub kg: f64,
    /// Upright trim (pitch, nose up positive), degrees.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub trim_deg: f64,
    /// Heels: start, end, step in degrees (default 0 90 1).
    #[arg(long, num_args = 3, value_names = ["START", "END", "STEP"], allow_hyphen_values = true)]
    pub heel_deg: Option<Vec<f64>>,
    /// Keep the upright trim at every heel instead of freeing it.
    #[arg(long)]
    pub fixed_trim: bool,
    /// Water density, kg/m^3.
    #[arg(long, default_value_t = 1025.0, value_parser = values::density)]
    pub density: f64,
    /// Output CSV of the curve (default: reports/hydrostatics/<body>-gz.csv); its PNG goes
    /// beside it.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// The body-frame z of the keel: the baseline, or the deepest point at the upright trim.
fn keel_z(mesh: &Mesh, keel: Keel, trim: f64) -> f64 {
    match keel {
        Keel::Baseline(z) => z,
        Keel::DeepestPoint => {
            let (s, c) = trim.sin_cos();
            let deepest = mesh
                .vertices
                .iter()
                .max_by(|a, b| (-s * a[0] + c * a[2]).total_cmp(&(-s * b[0] + c * b[2])));
            deepest.map_or(0.0, |p| p[2])
        }
    }
}

/// The curve's CSV.
pub(super) fn curve_csv(curve: &[GzPoint]) -> String {
    let mut s = String::from("heel_deg,gz_m,trim_deg,origin_depth_m\n");
    for p in curve {
        let _ = writeln!(
            s,
            "{},{},{},{}",
            (p.heel_rad.to_degrees() * 1e9).round() / 1e9,
            p.gz_m,
            p.trim_rad.to_degrees(),
            p.origin_depth_m
        );
    }
    s
}

impl StabilityArgs {
    /// The heels of the curve, rad.
    fn heels(&self, input: &Path) -> crate::Result<Vec<f64>> {
        let v = self
            .heel_deg
            .clone()
            .unwrap_or_else(|| vec![0.0, 90.0, 1.0]);
        let axis = grid::user_axis("heel-deg", &v, "degrees", 180.0, AxisUse::Listed)
            .map_err(|m| crate::Error::invalid(input, None, m))?;
        if axis.n > MAX_HEELS {
            return Err(crate::Error::invalid(
                input,
                None,
                format!("--heel-deg: {} heels, at most {MAX_HEELS}", axis.n),
            ));
        }
        Ok((0..axis.n).map(|k| axis.at(k).to_radians()).collect())
    }

    /// Print the upright condition, the curve's summary and the criteria; write the curve.
    pub fn run(self) -> crate::Result<()> {
        let input = self
            .stl
            .clone()
            .or(self.hull.clone())
            .unwrap_or_else(|| "hull".into());
        let heels = self.heels(&input)?;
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
        let out = self.output.clone().unwrap_or_else(|| {
            super::layout::Layout::default()
                .hydrostatics()
                .join(format!("{}-gz.csv", super::layout::file_name_of(&name)))
        });
        let png = out.with_extension("png");
        crate::io::plan_outputs(&[out.as_path(), png.as_path()])?;
        let (trim, rho, keel) = (
            self.trim_deg.to_radians(),
            self.density,
            keel(self.baseline_m, self.z_up),
        );
        let draught = match (self.draught, self.displacement) {
            (Some(t), _) => t,
            (None, kg) => {
                let kg = kg.unwrap_or(0.0);
                particulars::draught_for_volume(&mesh, kg / rho, trim, keel).ok_or_else(|| {
                    crate::Error::invalid(
                        &input,
                        None,
                        format!("--displacement {kg} kg: the whole body displaces less"),
                    )
                })?
            }
        };
        check_draught(&mesh, draught, trim, keel, &input)?;
        let p = particulars::at_draught(&mesh, draught, trim, keel);
        // G on the vertical through the upright centre of buoyancy, KG above the keel.
        let gz = keel_z(&mesh, keel, trim) - self.kg;
        let gx = (p.lcb_m - trim.sin() * gz) / trim.cos();
        let g = [gx, 0.0, gz];
        let curve = stability::gz_curve(&mesh, p.volume_m3, g, &heels, trim, !self.fixed_trim);
        crate::io::write_atomic(&out, curve_csv(&curve).as_bytes())?;
        let gm0 = p.stability(self.kg, rho).gm_t_m;
        let title = format!("GZ of {name} at KG {} m", self.kg);
        crate::report::stability_plots::gz(&curve, gm0, &title, &png)?;
        println!(
            "stability of {name}: displacement {:.6e} kg at draught {draught} m (V {:.6e} m^3), KG {} m, GM_0 {gm0:.4} m; {} heels from {} to {} degrees, {} trim\n  {}\n  {}",
            rho * p.volume_m3,
            p.volume_m3,
            self.kg,
            heels.len(),
            heels[0].to_degrees(),
            heels[heels.len() - 1].to_degrees(),
            if self.fixed_trim { "fixed" } else { "free" },
            out.display(),
            png.display()
        );
        if gm0 < 0.0 {
            println!("  unstable upright: GM_0 = {gm0:.4} m < 0 (G above the metacentre); the body lolls to the first heel where GZ turns positive");
        }
        print_criteria(&curve, gm0);
        Ok(())
    }
}

/// The largest GZ and the IS Code criteria, when the curve covers 0 to 40 degrees.
fn print_criteria(curve: &[GzPoint], gm0: f64) {
    if let Some(m) = curve.iter().max_by(|a, b| a.gz_m.total_cmp(&b.gz_m)) {
        println!(
            "  largest GZ {:.4} m at {:.2} degrees",
            m.gz_m,
            m.heel_rad.to_degrees()
        );
    }
    let covers = curve.first().is_some_and(|p| p.heel_rad.abs() < 1e-12)
        && curve
            .last()
            .is_some_and(|p| p.heel_rad >= 40f64.to_radians() - 1e-12);
    if !covers {
        println!("  IS Code 2008 criteria not evaluated: the curve must run from 0 to at least 40 degrees");
        return;
    }
    println!("  IS Code 2008, Part A 2.2 (the flooding angle taken beyond 40 degrees):");
    for c in stability::is_code_criteria(curve, gm0) {
        println!(
            "    {:<48} {:>10.4} {:<8} at least {:<6} {}",
            c.name,
            c.value,
            c.unit,
            c.limit,
            if c.passes() { "pass" } else { "FAIL" }
        );
    }
}
