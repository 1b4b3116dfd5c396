//! Buoyancy-table benchmarks (plain harness, release build): the quadrature tables (one
//! thread) and the mesh tables of a 100,000-facet mesh (one and two threads):
//! `cargo bench --bench buoyancy` (`-- offsets`: the offsets hull against the cylinder only).

use hydrofit::tables;
use hydrosim::hull::Hull;
use hydrosim::table::BuoyancyTable;
use std::time::Instant;

fn main() {
    offsets_hull_table();
    // `cargo bench --bench buoyancy -- offsets`: the offsets hull's grid alone.
    if std::env::args().any(|a| a == "offsets") {
        return;
    }
    mesh_tables();
    let h = Hull::default();
    for (name, (z, t)) in [
        (
            "default table (1209 x 181 poses, symmetry halves the work)",
            tables::default_axes(&h),
        ),
        (
            "report grid 0-6 m x 0-90 deg (6001 x 91 = 546,091 poses)",
            tables::report_axes(),
        ),
    ] {
        let _ = BuoyancyTable::compute(&h, z, t);
        let reps = 5;
        let start = Instant::now();
        for _ in 0..reps {
            std::hint::black_box(BuoyancyTable::compute(&h, z, t));
        }
        let per = start.elapsed().as_secs_f64() / reps as f64;
        println!(
            "{name}: {:.1} ms per table, {:.0} ns per pose",
            per * 1e3,
            per * 1e9 / (z.n * t.n) as f64
        );
    }
    // Direct quadrature at one partly wet, inclined pose (the simulator's per-step cost).
    let n = 200_000;
    let start = Instant::now();
    let mut acc = 0.0;
    for k in 0..n {
        let b = hydrosim::hydrostatics::submerged(&h, 0.03 + 1e-9 * k as f64, 0.3);
        acc += b.volume;
    }
    std::hint::black_box(acc);
    println!(
        "one inclined partly wet pose: {:.0} ns",
        start.elapsed().as_secs_f64() * 1e9 / n as f64
    );
}

/// The report's grid (depth 0 to 6 m at 1 mm, pitch 0 to 90 degrees) for an offsets hull of
/// 25 stations (the SUBOFF body) and for the report's cylinder, in the same run.
fn offsets_hull_table() {
    let st: Vec<f64> = (0..25).map(|k| 14.291667 * k as f64 / 24.0).collect();
    let hull = hydrosim::suboff::suboff_hull("suboff-25", &st);
    let (z, t) = tables::report_axes();
    let time = |h: &Hull, threads: usize| {
        let t0 = Instant::now();
        std::hint::black_box(BuoyancyTable::compute_threads(h, z, t, threads));
        t0.elapsed().as_secs_f64()
    };
    let cylinder = time(&Hull::default(), 1);
    // Before: the direct quadrature at every pose (timed on 1,000 poses spread over the grid).
    let direct = per_pose_over_grid(z, t, |z0, theta| {
        hydrosim::hydrostatics::submerged(&hull, z0, theta).volume
    }) * (z.n * t.n) as f64;
    println!(
        "report grid, 25-station offsets hull, direct quadrature at every pose (before), 1 thread: {direct:.1} s (from 1,000 poses), {:.0}x the cylinder's {cylinder:.2} s",
        direct / cylinder
    );
    for threads in [1, 2] {
        let s = time(&hull, threads);
        println!(
            "report grid ({} poses), 25-station offsets hull (SUBOFF), {threads} thread(s): {s:.2} s, {:.1}x the cylinder's {cylinder:.2} s (1 thread)",
            z.n * t.n,
            s / cylinder
        );
    }
}

/// A faired robot hull (offsets: a round nose and tail on the report's cylinder) meshed with
/// 256 facets around and 197 rings along: 100,864 facets.
fn faired_mesh() -> hydrofit::tables::mesh::Mesh {
    use hydrosim::hull::Piece;
    let r0 = 0.06875;
    let x: Vec<f64> = (0..=48).map(|k| -0.6 + 0.025 * k as f64).collect();
    let r = x
        .iter()
        .map(|&x: &f64| {
            let e = ((x.abs() - 0.45) / 0.15).max(0.0);
            r0 * (1.0 - e * e).max(0.0).sqrt()
        })
        .collect();
    let hull = Hull {
        name: "faired".into(),
        pieces: vec![Piece::Offsets { x, r, file: None }],
    };
    hydrofit::tables::mesh::Mesh::from_triangles(&tables::stl::mesh_hull(&hull, 256, 197))
}

/// The report's grid from a 100,000-facet mesh: the sweep on 1 and 2 threads, against
/// clipping every facet at every pose (timed on a sample of poses and scaled).
fn mesh_tables() {
    use hydrofit::tables::mesh::{check, table};
    let mesh = faired_mesh();
    let t0 = Instant::now();
    let summary = match check(&mesh) {
        Ok(s) => s,
        Err(d) => panic!(
            "the bench mesh is unsound: {d} {:?} of {}",
            d.facet().map(|f| mesh.triangle(f - 1)),
            mesh.facets.len()
        ),
    };
    println!(
        "mesh checks (closed, oriented, degenerate, self-intersection, volume), {} facets: {:.0} ms",
        summary.facets,
        t0.elapsed().as_secs_f64() * 1e3
    );
    let (z, t) = tables::report_axes();
    let source = hydrosim::table::MeshSource {
        file: "bench".into(),
        sha256: String::new(),
        facets: summary.facets,
        volume_m3: summary.volume,
    };
    let mut sweep_2 = 0.0;
    for threads in [1, 2] {
        let t0 = Instant::now();
        let tab = table::MeshTable::compute(&mesh, source.clone(), z, t, table::upright(), threads);
        let s = t0.elapsed().as_secs_f64();
        std::hint::black_box(&tab);
        println!(
            "report grid ({} poses) from {} facets by the sweep, {threads} thread(s): {:.2} s",
            z.n * t.n,
            summary.facets,
            s
        );
        sweep_2 = s;
    }
    // Every pose partly wet: the default grid (fully emerged to fully submerged, +-90 deg).
    let rb = (mesh.bounding_radius() * 1000.0).ceil() / 1000.0;
    let (zd, td) = (
        hydrosim::table::GridAxis::new(-rb, rb, 0.001),
        hydrosim::table::GridAxis::new(-90.0, 90.0, 1.0),
    );
    let t0 = Instant::now();
    std::hint::black_box(table::MeshTable::compute(
        &mesh,
        source.clone(),
        zd,
        td,
        table::upright(),
        2,
    ));
    println!(
        "default grid ({} poses, nearly all cut by the surface) by the sweep, 2 threads: {:.2} s",
        zd.n * td.n,
        t0.elapsed().as_secs_f64()
    );
    direct_clipping(&mesh, z, t, sweep_2);
}

/// Direct clipping of `mesh` at 1,000 poses spread over the grid `z` x `t` (every 546th of
/// the report's grid), one thread, against the sweep's `sweep_2` seconds on two threads.
fn direct_clipping(
    mesh: &hydrofit::tables::mesh::Mesh,
    z: hydrosim::table::GridAxis,
    t: hydrosim::table::GridAxis,
    sweep_2: f64,
) {
    use hydrofit::tables::mesh::{clip, Pose};
    // Direct clipping: 1,000 poses spread over the grid (every 546th), one thread.
    let per_pose = per_pose_over_grid(z, t, |z0, theta| {
        clip::submerged(
            mesh,
            Pose {
                z0,
                theta,
                phi: 0.0,
            },
        )
        .volume
    });
    let whole = per_pose * (z.n * t.n) as f64;
    println!(
        "direct clipping: {:.2} ms per pose, so {:.0} s for the report grid on one thread ({:.0} s on two); the sweep on two threads is {:.0}x faster",
        per_pose * 1e3,
        whole,
        whole / 2.0,
        whole / 2.0 / sweep_2
    );
}

/// Seconds per pose of `volume(z0, theta)` (m, rad) timed on 1,000 poses spread evenly over
/// the grid `z` x `t`, one thread.
fn per_pose_over_grid(
    z: hydrosim::table::GridAxis,
    t: hydrosim::table::GridAxis,
    volume: impl Fn(f64, f64) -> f64,
) -> f64 {
    let n = 1000;
    let t0 = Instant::now();
    let mut acc = 0.0;
    for k in 0..n {
        let idx = k * (z.n * t.n / n);
        let (i, j) = (idx / t.n, idx % t.n);
        acc += volume(z.at(i), t.at(j).to_radians());
    }
    std::hint::black_box(acc);
    t0.elapsed().as_secs_f64() / n as f64
}
