//! The hydrostatics commands: buoyancy tables of a hull or a mesh, cross-checks between any
//! two of quadrature, mesh and CAD, and the floating equilibrium.

use super::Layout;
use crate::tables::{self, crosscheck, mesh};
use hydrosim::hydrostatics::Displacement;
use std::path::{Path, PathBuf};

fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "input".into())
}

/// `hydrofit buoyancy` of a hull: the quadrature table, its plots, optionally its mesh.
pub(super) fn buoyancy(
    hull: Option<&Path>,
    output: Option<PathBuf>,
    report_grid: bool,
    plots: Option<&Path>,
    stl_out: Option<&Path>,
) -> crate::Result<()> {
    let h = tables::read_hull(hull)?;
    let (z, t) = if report_grid {
        tables::report_axes()
    } else {
        tables::default_axes(&h)
    };
    let table = hydrosim::table::BuoyancyTable::compute(&h, z, t);
    let json = output.unwrap_or_else(|| {
        Layout::default().tables().join(format!(
            "buoyancy-{}{}.json",
            h.name,
            if report_grid { "-report-grid" } else { "" }
        ))
    });
    let csv = json.with_extension("csv");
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
    let name = table.name();
    crate::report::buoyancy_plots::heat_maps(
        table,
        &p.join(format!("buoyancy-{name}-heatmap.png")),
    )?;
    crate::report::buoyancy_plots::curves(table, &p.join(format!("buoyancy-{name}-curves.png")))?;
    println!("  plots in {}", p.display());
    Ok(())
}

/// What `hydrofit buoyancy --stl` was asked for besides the mesh.
pub(super) struct MeshTableOptions {
    /// Output JSON.
    pub output: Option<PathBuf>,
    /// The report's grid instead of the default.
    pub report_grid: bool,
    /// Heel axis: start, end, step (degrees).
    pub heel_deg: Option<Vec<f64>>,
    /// Threads (default: all cores).
    pub threads: Option<usize>,
    /// Plot folder.
    pub plots: Option<PathBuf>,
}

/// `hydrofit buoyancy --stl`: check the mesh, sweep the table, write it (and the upright
/// slice for the simulator).
pub(super) fn buoyancy_mesh(path: &Path, o: MeshTableOptions) -> crate::Result<()> {
    let body = mesh::load(path)?;
    let (z, t) = if o.report_grid {
        tables::report_axes()
    } else {
        let rb = (body.bounding_radius() * 1000.0).ceil() / 1000.0;
        (
            hydrosim::table::GridAxis::new(-rb, rb, 0.001),
            hydrosim::table::GridAxis::new(-90.0, 90.0, 1.0),
        )
    };
    let heel = match o.heel_deg.as_deref() {
        None => mesh::table::upright(),
        Some(&[a, b, step]) if step > 0.0 && b >= a && a.is_finite() && b.is_finite() => {
            hydrosim::table::GridAxis::new(a, b, step)
        }
        Some(v) => {
            return Err(crate::Error::invalid(
                path,
                None,
                format!(
                "--heel-deg: expected START END STEP with STEP > 0 and END >= START, found {v:?}"
            ),
            ))
        }
    };
    let threads = o.threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let t0 = std::time::Instant::now();
    let table =
        mesh::table::MeshTable::compute(&body.mesh, body.source.clone(), z, t, heel, threads);
    let secs = t0.elapsed().as_secs_f64();
    let json = o.output.unwrap_or_else(|| {
        Layout::default().tables().join(format!(
            "buoyancy-{}{}.json",
            stem(path),
            if o.report_grid { "-report-grid" } else { "" }
        ))
    });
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
pub(super) fn crosscheck(
    hull: Option<&Path>,
    cad: Option<&Path>,
    stl: Option<&Path>,
    output: Option<PathBuf>,
    tol: (f64, f64),
) -> crate::Result<()> {
    let (report, input) = match (cad, stl) {
        (Some(c), Some(s)) => {
            if let Some(h) = hull {
                return Err(crate::Error::invalid(
                    h,
                    None,
                    "give two of --hull, --stl and --cad, not all three",
                ));
            }
            let body = mesh::load(s)?;
            (
                crosscheck::against_cad(crosscheck::Computed::Mesh(&body), c, tol)?,
                c,
            )
        }
        (Some(c), None) => {
            let h = tables::read_hull(hull)?;
            (
                crosscheck::against_cad(crosscheck::Computed::Quadrature(&h), c, tol)?,
                c,
            )
        }
        (None, Some(s)) => {
            let h = tables::read_hull(hull)?;
            (crosscheck::against_mesh(&h, &mesh::load(s)?, tol), s)
        }
        (None, None) => {
            return Err(crate::Error::invalid(
                ".",
                None,
                "give --cad FILE or --stl FILE (or both)",
            ));
        }
    };
    let out = output.unwrap_or_else(|| {
        Layout::default()
            .crosscheck()
            .join(format!("{}.csv", stem(input)))
    });
    crate::io::write_atomic(&out, report.csv().as_bytes())?;
    crate::report::buoyancy_plots::crosscheck(&report, &out.with_extension("png"))?;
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
pub(super) fn equilibrium(
    hull: Option<&Path>,
    stl: Option<&Path>,
    mass: f64,
    cog: [f64; 2],
    density: f64,
) -> crate::Result<()> {
    let [cog_x, cog_z] = cog;
    let (body, name, input): (Box<dyn Displacement>, String, &Path) = match stl {
        Some(s) => (Box::new(mesh::load(s)?), s.display().to_string(), s),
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
