//! The hydrostatics commands: buoyancy tables of a hull or a mesh, cross-checks between any
//! two of quadrature, mesh and CAD, and the floating equilibrium.

use super::layout::{file_name_of, Layout};
use super::values;
use crate::tables::grid::{self, AxisUse, GridOptions};
use crate::tables::{self, crosscheck, mesh};
use hydrosim::hydrostatics::Displacement;
use std::path::{Path, PathBuf};

fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "input".into())
}

/// `hydrofit buoyancy` of a hull: the quadrature table, its plots, optionally its mesh.
pub(super) fn buoyancy(a: &BuoyancyArgs) -> crate::Result<()> {
    let (hull, output, report_grid) = (a.hull.as_deref(), a.output.clone(), a.report_grid);
    let (plots, stl_out) = (a.plots.as_deref(), a.write_stl.as_deref());
    let h = tables::read_hull(hull)?;
    let input = hull.unwrap_or(Path::new("the report's cylinder"));
    let (z, t) = table_axes(a, input, || tables::default_axes(&h))?;
    let threads = a.threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let cost = "at the cap about 16 s and 1.9 GB at peak";
    grid::check_poses(&z, &t, 1, GridOptions::DepthPitch, cost)
        .map_err(|m| crate::Error::invalid(input, None, m))?;
    let json = output.unwrap_or_else(|| {
        Layout::default().tables().join(format!(
            "buoyancy-{}{}.json",
            file_name_of(&h.name),
            if report_grid { "-report-grid" } else { "" }
        ))
    });
    let csv = json.with_extension("csv");
    let mut outs = vec![json.as_path(), csv.as_path()];
    outs.extend(stl_out);
    crate::io::plan_outputs(&outs)?;
    let table = hydrosim::table::BuoyancyTable::compute_threads(&h, z, t, threads);
    tables::write_table(&table, &json, Some(&csv))?;
    println!(
        "buoyancy table of {}: depth {}, pitch {}; {}",
        h.name,
        z.describe("m"),
        t.describe("deg"),
        table.method
    );
    println!(
        "  hull volume {:.6e} m^3, wetted surface {:.6e} m^2\n  {}\n  {}",
        hydrosim::hydrostatics::total_volume(&h),
        h.wetted_surface(),
        json.display(),
        csv.display()
    );
    if let Some(p) = plots {
        plots_of(&table, p)?;
    }
    if let Some(s) = stl_out {
        let mesh = tables::stl::mesh_hull(&h, 256, 32);
        tables::stl::write_binary(&mesh, s, &format!("hydrofit mesh of hull {}", h.name))?;
        println!("  mesh: {} ({} facets)", s.display(), mesh.len());
    }
    Ok(())
}

fn plots_of(table: &hydrosim::table::BuoyancyTable, p: &Path) -> crate::Result<()> {
    let name = file_name_of(&table.name());
    crate::report::buoyancy_plots::heat_maps(
        table,
        &p.join(format!("buoyancy-{name}-heatmap.png")),
    )?;
    crate::report::buoyancy_plots::curves(table, &p.join(format!("buoyancy-{name}-curves.png")))?;
    println!("  plots in {}", p.display());
    Ok(())
}

/// The depth and pitch axes of a table: the report's grid, the user's `--depth-m` and
/// `--pitch-deg` (each in place of the default's axis), or the default that fits the body.
fn table_axes(
    a: &BuoyancyArgs,
    input: &Path,
    default: impl FnOnce() -> (hydrosim::table::GridAxis, hydrosim::table::GridAxis),
) -> crate::Result<(hydrosim::table::GridAxis, hydrosim::table::GridAxis)> {
    if a.report_grid {
        return Ok(tables::report_axes());
    }
    let (mut z, mut t) = default();
    let bad = |m: String| crate::Error::invalid(input, None, m);
    if let Some(v) = &a.depth_m {
        z = grid::user_axis("depth-m", v, "m", 1e5, AxisUse::Interpolated).map_err(bad)?;
    }
    if let Some(v) = &a.pitch_deg {
        t = grid::user_axis("pitch-deg", v, "degrees", 180.0, AxisUse::Interpolated)
            .map_err(bad)?;
    }
    Ok((z, t))
}

/// The heel axis of a mesh table from `--heel-deg START END STEP` (upright when absent).
fn heel_axis(heel_deg: Option<&[f64]>, path: &Path) -> crate::Result<hydrosim::table::GridAxis> {
    match heel_deg {
        None => Ok(mesh::table::upright()),
        Some(v) => grid::user_axis("heel-deg", v, "degrees", 180.0, AxisUse::Listed)
            .map_err(|m| crate::Error::invalid(path, None, m)),
    }
}

/// `hydrofit buoyancy --stl`: check the mesh, sweep the table, write it (and the upright
/// slice for the simulator).
pub(super) fn buoyancy_mesh(path: &Path, o: &BuoyancyArgs) -> crate::Result<()> {
    let mut body = super::mesh_check::load_mesh(path)?;
    if o.z_up {
        // Turned 180 degrees about x: volume, area and reach are unchanged.
        body.mesh
            .vertices
            .iter_mut()
            .for_each(|v| *v = [v[0], -v[1], -v[2]]);
    }
    let (z, t) = table_axes(o, path, || {
        (
            grid::fitted_depth_axis(body.bounding_radius()),
            grid::default_pitch_axis(),
        )
    })?;
    let heel = heel_axis(o.heel_deg.as_deref(), path)?;
    grid::check_poses(
        &z,
        &t,
        heel.n,
        GridOptions::DepthPitchHeel,
        "at the cap about 45 s and 4.7 GB at peak",
    )
    .map_err(|m| crate::Error::invalid(path, None, m))?;
    let threads = o.threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let json = o.output.clone().unwrap_or_else(|| {
        Layout::default().tables().join(format!(
            "buoyancy-{}{}.json",
            stem(path),
            if o.report_grid { "-report-grid" } else { "" }
        ))
    });
    let [a, b, c] = mesh::table::MeshTable::output_paths(&json);
    crate::io::plan_outputs(&[&a, &b, &c])?;
    let t0 = std::time::Instant::now();
    let table =
        mesh::table::MeshTable::compute(&body.mesh, body.source.clone(), z, t, heel, threads);
    let secs = t0.elapsed().as_secs_f64();
    let upright = table.write(&json)?;
    let s = &body.summary;
    println!(
        "mesh {}: {} facets, {} vertices, closed and outward; volume {:.6e} m^3, surface {:.6e} m^2",
        path.display(),
        s.facets,
        s.vertices,
        s.volume,
        s.surface_area
    );
    println!(
        "buoyancy table: depth {}, pitch {}, heel {}: {} poses in {:.2} s on {} threads\n  {}\n  {}",
        z.describe("m"),
        t.describe("deg"),
        heel.describe("deg"),
        z.n * t.n * heel.n,
        secs,
        threads,
        json.display(),
        json.with_extension("csv").display()
    );
    if let Some(u) = &upright {
        println!("  zero-heel table for hydrosim: {}", u.display());
        if let (Some(p), Some(t)) = (&o.plots, table.upright_table()) {
            plots_of(&t, p)?;
        }
    }
    Ok(())
}

/// `hydrofit crosscheck`: any two of quadrature (`hull`), mesh (`stl`) and CAD (`cad`).
pub(super) fn crosscheck(a: &CrosscheckArgs) -> crate::Result<()> {
    let (hull, cad, stl) = (a.hull.as_deref(), a.cad.as_deref(), a.stl.as_deref());
    let output = a.output.clone();
    let tol = crosscheck::Tolerance {
        volume_rel: a.tol_volume,
        position_m: a.tol_position,
    };
    // The outputs are known from the arguments: checked against each other and the inputs
    // before any work (`-o cc.png` would be the plot's path too).
    let Some(input) = cad.or(stl) else {
        return Err(crate::Error::invalid(
            ".",
            None,
            "give --cad FILE or --stl FILE (or both)",
        ));
    };
    let out = output.unwrap_or_else(|| {
        Layout::default()
            .crosscheck()
            .join(format!("{}.csv", stem(input)))
    });
    let png = out.with_extension("png");
    crate::io::plan_outputs(&[&out, &png])?;
    let report = match (cad, stl) {
        (Some(c), Some(s)) => {
            if let Some(h) = hull {
                return Err(crate::Error::invalid(
                    h,
                    None,
                    "give two of --hull, --stl and --cad, not all three",
                ));
            }
            let body = super::mesh_check::load_mesh(s)?;
            crosscheck::against_cad(crosscheck::Computed::Mesh(&body), c, tol)?
        }
        (Some(c), None) => {
            let h = tables::read_hull(hull)?;
            crosscheck::against_cad(crosscheck::Computed::Quadrature(&h), c, tol)?
        }
        // Without --cad the input is the mesh.
        (None, _) => {
            let h = tables::read_hull(hull)?;
            crosscheck::against_mesh(&h, &super::mesh_check::load_mesh(input)?, tol)
        }
    };
    crate::io::write_atomic(&out, report.csv().as_bytes())?;
    crate::report::buoyancy_plots::crosscheck(&report, &png)?;
    println!("{}", report.summary());
    for p in report.failures() {
        println!(
            "  beyond tolerance{}: z0 {} m, pitch {} deg: volume {} vs {}, x_B {} vs {}, z_B {} vs {}",
            if p.line > 0 { format!(" (line {})", p.line) } else { String::new() },
            p.z0,
            p.theta_deg,
            p.computed.volume,
            p.reference.volume,
            p.computed.xb,
            p.reference.xb,
            p.computed.zb,
            p.reference.zb
        );
    }
    println!("errors per pose: {} (and .png)", out.display());
    let f = report.failures().len();
    if f > 0 {
        return Err(crate::Error::new(
            input,
            None,
            crate::ErrorKind::CheckFailed(format!("{f} poses beyond tolerance")),
        ));
    }
    Ok(())
}

/// `hydrofit equilibrium`: floating depth and trim of a hull (quadrature) or a mesh
/// (clipping) of `mass` (kg) with its centre of gravity at `cog` = (x, z) m (body frame).
pub(super) fn equilibrium(a: &EquilibriumArgs) -> crate::Result<()> {
    let (hull, stl, mass, density) = (a.hull.as_deref(), a.stl.as_deref(), a.mass, a.density);
    let (cog_x, cog_z) = (a.cog_x, a.cog_z);
    let cog = [cog_x, cog_z];
    let (body, name, input): (Box<dyn Displacement>, String, &Path) = match stl {
        Some(s) => (
            Box::new(super::mesh_check::load_mesh(s)?),
            s.display().to_string(),
            s,
        ),
        None => {
            let h = tables::read_hull(hull)?;
            let name = h.name.clone();
            (Box::new(h), name, hull.unwrap_or(Path::new("hull")))
        }
    };
    let e = hydrosim::hydrostatics::equilibrium(body.as_ref(), density, mass, cog)
        .map_err(|e| crate::Error::invalid(input, None, e.to_string()))?;
    println!(
        "{name} of {mass} kg (CoG x {cog_x} m, z {cog_z} m) in water of {density} kg/m^3 floats with CO {:.4} m below the surface, pitch {:.3} deg; displaced volume {:.6} m^3, centre of buoyancy x {:.4} m, z {:.4} m",
        e.z0,
        e.theta.to_degrees(),
        e.buoyancy.volume,
        e.buoyancy.xb,
        e.buoyancy.zb
    );
    Ok(())
}

/// Arguments of `hydrofit buoyancy`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct BuoyancyArgs {
    /// Hull TOML (default: the report's cylinder).
    #[arg(long, conflicts_with = "stl")]
    pub hull: Option<PathBuf>,
    /// A closed, outward-oriented STL mesh of the body (body frame, CO origin, z down; ASCII
    /// or binary), checked before use.
    #[arg(long)]
    pub stl: Option<PathBuf>,
    /// The mesh file's z points up (most ship and CAD files): it is turned 180 degrees about
    /// x into the body frame (z down) before the table is made.
    #[arg(long, requires = "stl")]
    pub z_up: bool,
    /// Heel axis for a mesh: start, end and step in degrees (default: heel 0 only).
    #[arg(long, num_args = 3, value_names = ["START", "END", "STEP"], allow_hyphen_values = true, requires = "stl")]
    pub heel_deg: Option<Vec<f64>>,
    /// Depth axis of CO below the surface: start, end and step in m (default: fully
    /// emerged to fully submerged at a step giving at least 1000 intervals, 1 mm for the
    /// report's robot).
    #[arg(long, num_args = 3, value_names = ["START", "END", "STEP"], allow_hyphen_values = true, conflicts_with = "report_grid")]
    pub depth_m: Option<Vec<f64>>,
    /// Pitch axis: start, end and step in degrees (default -90 to 90 at 1).
    #[arg(long, num_args = 3, value_names = ["START", "END", "STEP"], allow_hyphen_values = true, conflicts_with = "report_grid")]
    pub pitch_deg: Option<Vec<f64>>,
    /// Threads for the table, hull or mesh (default: all cores; the numbers do not depend
    /// on it).
    #[arg(long, value_parser = super::values::threads)]
    pub threads: Option<usize>,
    /// Output JSON (default: reports/tables/buoyancy-<hull or mesh>.json; the CSV goes
    /// beside it, and for a mesh the simulator's zero-heel table as <stem>-upright.json).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// The report's grid (depth 0 to 6 m at 1 mm, pitch 0 to 90 at 1 degree) instead of
    /// the default (fully emerged to fully submerged, pitch -90 to 90).
    #[arg(long)]
    pub report_grid: bool,
    /// Write heat maps and curves (PNG) into this folder.
    #[arg(long)]
    pub plots: Option<PathBuf>,
    /// Also write a binary STL mesh of the hull here.
    #[arg(long, conflicts_with = "stl")]
    pub write_stl: Option<PathBuf>,
}

impl BuoyancyArgs {
    /// The table of a mesh (`--stl`) or of a hull.
    pub fn run(self) -> crate::Result<()> {
        match &self.stl {
            Some(mesh) => buoyancy_mesh(mesh, &self),
            None => buoyancy(&self),
        }
    }
}

/// Arguments of `hydrofit crosscheck`.
#[derive(Debug, Clone, clap::Args)]
pub struct CrosscheckArgs {
    /// Hull TOML for the quadrature (default: the report's cylinder).
    #[arg(long)]
    pub hull: Option<PathBuf>,
    /// CAD CSV: z0_m,theta_deg,volume_m3,xb_m,zb_m (other columns ignored).
    #[arg(long, required_unless_present = "stl")]
    pub cad: Option<PathBuf>,
    /// STL mesh of the body in the body frame (ASCII or binary).
    #[arg(long)]
    pub stl: Option<PathBuf>,
    /// Output CSV of the per-pose errors (default: reports/crosscheck/<input>.csv; a PNG
    /// goes beside it).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Tolerance on the volume, relative (default 1e-3 for CAD, 1e-3 of the hull volume
    /// for a mesh).
    #[arg(long, default_value_t = 1e-3, value_parser = values::positive)]
    pub tol_volume: f64,
    /// Tolerance on the centre of buoyancy, m.
    #[arg(long, default_value_t = 1e-3, value_parser = values::positive)]
    pub tol_position: f64,
}

impl CrosscheckArgs {
    /// Compare the two given sources, exit code 1 past tolerance.
    pub fn run(self) -> crate::Result<()> {
        crosscheck(&self)
    }
}

/// Arguments of `hydrofit equilibrium`.
#[derive(Debug, Clone, clap::Args)]
pub struct EquilibriumArgs {
    /// Hull TOML (default: the report's cylinder).
    #[arg(long, conflicts_with = "stl")]
    pub hull: Option<PathBuf>,
    /// A closed STL mesh of the body instead of a hull.
    #[arg(long)]
    pub stl: Option<PathBuf>,
    /// Mass, kg.
    #[arg(long, default_value_t = 17.5, value_parser = values::positive)]
    pub mass: f64,
    /// Centre of gravity, body x, m.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = values::body_offset)]
    pub cog_x: f64,
    /// Centre of gravity, body z (down), m.
    #[arg(long, default_value_t = 0.02, allow_hyphen_values = true, value_parser = values::body_offset)]
    pub cog_z: f64,
    /// Water density, kg/m^3.
    #[arg(long, default_value_t = 1025.0, value_parser = values::density)]
    pub density: f64,
}

impl EquilibriumArgs {
    /// Print the floating depth and trim.
    pub fn run(self) -> crate::Result<()> {
        equilibrium(&self)
    }
}
