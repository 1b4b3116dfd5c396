//! Mesh hydrostatics: the sweep against direct clipping, closed forms, the waterplane as the
//! volume's derivative, the quadrature on the plain cylinder, and broken meshes refused.

use hydrofit::tables::mesh::table::{upright, MeshTable};
use hydrofit::tables::mesh::{check, clip, sweep, Attitude, Mesh, MeshBuoyancy, MeshDefect, Pose};
use hydrofit::tables::stl::{self, Tri};
use hydrosim::hull::Hull;
use hydrosim::table::{BuoyancyTable, GridAxis, MeshSource};
use std::f64::consts::PI;

const L: f64 = 1.2;
const R: f64 = 0.06875;

/// A closed box, facets facing out.
pub fn cuboid(lo: [f64; 3], hi: [f64; 3]) -> Vec<Tri> {
    let c = |i: usize, j: usize, k: usize| {
        [
            if i == 0 { lo[0] } else { hi[0] },
            if j == 0 { lo[1] } else { hi[1] },
            if k == 0 { lo[2] } else { hi[2] },
        ]
    };
    // Each face as a quad counter-clockwise seen from outside (checked by its normal).
    let faces: [([[usize; 3]; 4], [f64; 3]); 6] = [
        (
            [[0, 0, 0], [0, 0, 1], [0, 1, 1], [0, 1, 0]],
            [-1.0, 0.0, 0.0],
        ),
        (
            [[1, 0, 0], [1, 1, 0], [1, 1, 1], [1, 0, 1]],
            [1.0, 0.0, 0.0],
        ),
        (
            [[0, 0, 0], [1, 0, 0], [1, 0, 1], [0, 0, 1]],
            [0.0, -1.0, 0.0],
        ),
        (
            [[0, 1, 0], [0, 1, 1], [1, 1, 1], [1, 1, 0]],
            [0.0, 1.0, 0.0],
        ),
        (
            [[0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0]],
            [0.0, 0.0, -1.0],
        ),
        (
            [[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]],
            [0.0, 0.0, 1.0],
        ),
    ];
    let mut out = Vec::new();
    for (q, outward) in faces {
        let v = q.map(|[i, j, k]| c(i, j, k));
        let e1 = [v[1][0] - v[0][0], v[1][1] - v[0][1], v[1][2] - v[0][2]];
        let e2 = [v[2][0] - v[0][0], v[2][1] - v[0][1], v[2][2] - v[0][2]];
        let n = hydrosim::frame::cross(e1, e2);
        assert!(n[0] * outward[0] + n[1] * outward[1] + n[2] * outward[2] > 0.0);
        out.push([v[0], v[1], v[2]]);
        out.push([v[0], v[2], v[3]]);
    }
    out
}

/// The report's cylinder (96-gon) with a rudder below and behind the tail, a dorsal fin and
/// a starboard fin; the appendages are separate closed shells 1 to 2 mm clear of the hull,
/// so the body is neither axisymmetric nor port/starboard symmetric.
pub fn appended() -> Vec<Tri> {
    let mut t = stl::mesh_hull(&Hull::default(), 96, 1);
    t.extend(cuboid([-0.70, -0.004, 0.0], [-0.61, 0.004, 0.12]));
    t.extend(cuboid([0.10, -0.005, -0.16], [0.25, 0.005, -0.0700]));
    t.extend(cuboid([-0.40, 0.0705, -0.003], [-0.30, 0.15, 0.003]));
    t
}

fn source(m: &Mesh) -> MeshSource {
    MeshSource {
        file: "test".into(),
        sha256: String::new(),
        facets: m.facets.len(),
        volume_m3: m.signed_volume(),
    }
}

/// Largest differences of the sweep from clipping over a column: volume relative to the
/// body's volume, centres relative to its bounding radius, the waterplane area relative to
/// the column's largest. Centres are compared where something is wet (1e-6 of the volume,
/// 1e-6 of the largest area), where they are defined.
fn column_error(m: &Mesh, theta: f64, phi: f64, z: &GridAxis) -> [f64; 4] {
    let vol = m.signed_volume();
    let rb = m.bounding_radius();
    let swept = sweep::column(m, &Attitude::new(theta, phi), z);
    let clipped: Vec<MeshBuoyancy> = (0..z.n)
        .map(|i| {
            clip::submerged(
                m,
                Pose {
                    z0: z.at(i),
                    theta,
                    phi,
                },
            )
        })
        .collect();
    let amax = clipped
        .iter()
        .map(|b| b.waterplane_area)
        .fold(1e-300, f64::max);
    let mut e = [0.0f64; 4];
    for (s, c) in swept.iter().zip(&clipped) {
        e[0] = e[0].max((s.volume - c.volume).abs() / vol);
        e[2] = e[2].max((s.waterplane_area - c.waterplane_area).abs() / amax);
        if c.volume > 1e-6 * vol {
            for k in 0..3 {
                e[1] = e[1].max((s.centre[k] - c.centre[k]).abs() / rb);
            }
        }
        if c.waterplane_area > 1e-6 * amax {
            for k in 0..3 {
                e[3] = e[3].max((s.flotation_centre[k] - c.flotation_centre[k]).abs() / rb);
            }
        }
    }
    e
}

#[test]
fn the_sweep_equals_direct_clipping_on_a_hull_with_appendages() {
    let m = Mesh::from_triangles(&appended());
    let summary = check(&m).expect("the appended hull is a sound mesh");
    assert_eq!(summary.facets, 4 * 96 + 3 * 12);
    let rb = m.bounding_radius();
    // An irregular depth step, so grid depths fall between vertex heights and on none.
    let z = GridAxis::new(-rb, rb, 0.00737);
    let mut worst = [0.0f64; 4];
    for theta_deg in [0.0, 7.5, -33.0, 61.0, 90.0, -90.0, 179.0] {
        for phi_deg in [0.0, 15.0, -50.0, 90.0, 171.0] {
            let e = column_error(&m, f64::to_radians(theta_deg), f64::to_radians(phi_deg), &z);
            for k in 0..4 {
                worst[k] = worst[k].max(e[k]);
            }
        }
    }
    println!("sweep vs clipping, worst relative: volume {:.2e}, centre of buoyancy {:.2e}, waterplane area {:.2e}, centre of flotation {:.2e}", worst[0], worst[1], worst[2], worst[3]);
    for (k, w) in worst.iter().enumerate() {
        assert!(*w < 1e-9, "quantity {k}: {w:e}");
    }
}

#[test]
fn a_prism_has_its_closed_form_volume_waterplane_and_centre_of_flotation() {
    let n = 64;
    let m = Mesh::from_triangles(&stl::mesh_hull(&Hull::default(), n, 1));
    check(&m).unwrap();
    let poly = 0.5 * n as f64 * R * R * (2.0 * PI / n as f64).sin();
    // Level, axis in the surface: the waterplane is the rectangle 2r x L through the axis
    // (the polygon has corners at angles 0 and pi), the wet part half the prism.
    let level = [
        clip::submerged(
            &m,
            Pose {
                z0: 0.0,
                theta: 0.0,
                phi: 0.0,
            },
        ),
        sweep::column(
            &m,
            &Attitude::new(0.0, 0.0),
            &GridAxis::new(-0.1, 0.0, 0.05),
        )[2],
    ];
    for b in level {
        assert!((b.waterplane_area - 2.0 * R * L).abs() < 1e-13, "{b:?}");
        assert!(
            (b.volume - 0.5 * poly * L).abs() < 1e-13 * poly * L,
            "{b:?}"
        );
        assert!(b.flotation_centre.iter().all(|c| c.abs() < 1e-13), "{b:?}");
    }
    // Nose up, vertical, CO 0.1 m down: wet from x = -0.6 to 0.1, the waterplane is the
    // polygon at body x = 0.1.
    let up = [
        clip::submerged(
            &m,
            Pose {
                z0: 0.1,
                theta: PI / 2.0,
                phi: 0.0,
            },
        ),
        sweep::column(
            &m,
            &Attitude::new(PI / 2.0, 0.0),
            &GridAxis::new(0.0, 0.1, 0.05),
        )[2],
    ];
    for b in up {
        assert!((b.waterplane_area - poly).abs() < 1e-13, "{b:?}");
        assert!((b.volume - 0.7 * poly).abs() < 1e-13, "{b:?}");
        assert!((b.flotation_centre[0] - 0.1).abs() < 1e-13, "{b:?}");
        assert!((b.centre[0] + 0.25).abs() < 1e-12, "{b:?}");
    }
}

#[test]
fn the_waterplane_area_and_its_moment_are_the_derivatives_of_the_volume_and_its_moment() {
    let m = Mesh::from_triangles(&appended());
    let h = 1e-6;
    for (z0, th, ph) in [(0.01, 0.2, 0.1), (-0.03, -0.5, 0.4), (0.05, 1.2, -0.3)] {
        let at = |z: f64| {
            clip::submerged(
                &m,
                Pose {
                    z0: z,
                    theta: th,
                    phi: ph,
                },
            )
        };
        let (lo, mid, hi) = (at(z0 - h), at(z0), at(z0 + h));
        let dv = (hi.volume - lo.volume) / (2.0 * h);
        assert!(
            (dv - mid.waterplane_area).abs() < 1e-6 * mid.waterplane_area,
            "dV/dz0 {dv} vs A_wp {}",
            mid.waterplane_area
        );
        // d(V x_B)/dz0 is the waterplane's first moment: A_wp x_F (body x).
        let mx = |b: &MeshBuoyancy| b.volume * b.centre[0];
        let dm = (mx(&hi) - mx(&lo)) / (2.0 * h);
        let expect = mid.waterplane_area * mid.flotation_centre[0];
        assert!(
            (dm - expect).abs() < 1e-6 * mid.waterplane_area * L,
            "{dm} vs {expect}"
        );
    }
}

#[test]
fn mesh_tables_match_the_quadrature_on_the_plain_cylinder_within_the_faceting_error() {
    let hull = Hull::default();
    let m = Mesh::from_triangles(&stl::mesh_hull(&hull, 256, 1));
    let (z, t) = (
        GridAxis::new(-0.6, 0.6, 0.05),
        GridAxis::new(-90.0, 90.0, 7.5),
    );
    let mt = MeshTable::compute(&m, source(&m), z, t, upright(), 2);
    let quad = BuoyancyTable::compute(&hull, z, t);
    let up = mt.upright_table().unwrap();
    assert_eq!(
        (up.volume.len(), up.z0, up.theta_deg),
        (quad.volume.len(), z, t)
    );
    let total = PI * R * R * L;
    let worst = up
        .volume
        .iter()
        .zip(&quad.volume)
        .map(|(a, b)| (a - b).abs() / total)
        .fold(0.0, f64::max);
    // The inscribed 256-gon loses 1 - sin(a)/a ~ a^2/6 of the section area, a = 2 pi / 256.
    let bound = (2.0 * PI / 256.0f64).powi(2) / 6.0;
    assert!(worst <= 1.05 * bound, "{worst:e} vs {bound:e}");
    assert!(
        worst > 0.2 * bound,
        "{worst:e}: the faceting error should show"
    );
    // Thread count does not change a bit.
    assert_eq!(MeshTable::compute(&m, source(&m), z, t, upright(), 1), mt);
}

pub fn reversed(t: Tri) -> Tri {
    [t[0], t[2], t[1]]
}

#[test]
fn broken_meshes_are_refused_naming_the_first_bad_facet() {
    let good = appended();
    let defect = |tris: &[Tri]| check(&Mesh::from_triangles(tris)).unwrap_err();

    let mut flipped = good.clone();
    flipped[16] = reversed(flipped[16]);
    assert_eq!(
        defect(&flipped),
        MeshDefect::Flipped {
            facet: 17,
            edges: 3
        }
    );

    let mut open = good.clone();
    open.remove(40);
    assert!(
        matches!(defect(&open), MeshDefect::Open { .. }),
        "{:?}",
        defect(&open)
    );

    let mut degenerate = good.clone();
    degenerate[4][2] = degenerate[4][0];
    assert!(
        matches!(defect(&degenerate), MeshDefect::Degenerate { facet: 5, .. }),
        "{:?}",
        defect(&degenerate)
    );
    let mut collinear = good.clone();
    let [a, b, _] = collinear[7];
    collinear[7][2] = [2.0 * b[0] - a[0], 2.0 * b[1] - a[1], 2.0 * b[2] - a[2]];
    assert!(matches!(
        defect(&collinear),
        MeshDefect::Degenerate { facet: 8, .. }
    ));

    // A fin box pushed into the hull: its facets cross the hull's.
    let mut crossing = stl::mesh_hull(&Hull::default(), 96, 1);
    let hull_facets = crossing.len();
    crossing.extend(cuboid([0.10, -0.005, -0.16], [0.25, 0.005, -0.05]));
    match defect(&crossing) {
        MeshDefect::SelfIntersecting {
            facet,
            other,
            bound_m3,
            volume_m3,
            ..
        } => {
            assert!(
                facet <= hull_facets && other > hull_facets,
                "{facet} {other}"
            );
            // Not a sliver: its effect on the volume is beyond 0.1 % of it.
            assert!(bound_m3 > 1e-3 * volume_m3, "{bound_m3} {volume_m3}");
        }
        d => panic!("{d:?}"),
    }

    let inside_out: Vec<Tri> = good.iter().map(|t| reversed(*t)).collect();
    assert!(matches!(defect(&inside_out), MeshDefect::InsideOut { volume } if volume < 0.0));
    assert_eq!(defect(&[]), MeshDefect::Empty);
}

#[test]
fn the_mesh_equilibrium_matches_the_quadrature_within_the_faceting() {
    use hydrosim::hydrostatics::{equilibrium, Displacement};
    let hull = Hull::default();
    let m = Mesh::from_triangles(&stl::mesh_hull(&hull, 256, 1));
    let body = hydrofit::tables::mesh::MeshBody::new(m, "cyl", String::new()).unwrap();
    for (mass, cog) in [(8.0, [0.0, 0.02]), (12.0, [0.05, 0.03])] {
        let (a, b) = (
            equilibrium(&body, 1025.0, mass, cog).unwrap(),
            equilibrium(&hull, 1025.0, mass, cog).unwrap(),
        );
        // The 256-gon's radius is short of r by up to r a^2 / 8 = 2e-5 m.
        assert!((a.z0 - b.z0).abs() < 5e-5, "{a:?} {b:?}");
        assert!((a.theta - b.theta).abs() < 1e-3, "{a:?} {b:?}");
        let v = body.submerged(a.z0, a.theta).volume;
        assert!((v - mass / 1025.0).abs() < 1e-12, "{v}");
    }
}

#[test]
fn meshes_of_extreme_size_are_checked_without_overflow() {
    // Two unit cubes 1e6 m apart: sound (the grid of the crossing test stays sparse).
    let mut t = cuboid([0.0; 3], [1.0; 3]);
    t.extend(cuboid([1e6, 0.0, 0.0], [1e6 + 1.0, 1.0, 1.0]));
    let s = check(&Mesh::from_triangles(&t)).unwrap();
    assert_eq!(s.facets, 24);
    // A cube 2e300 m across: its area overflows, and it is refused rather than trusted.
    let huge = cuboid([-1e300; 3], [1e300; 3]);
    assert!(check(&Mesh::from_triangles(&huge)).is_err());
}

/// The Wigley hull `y = +-(B/2) (1 - (2x/L)^2) (1 - (z/T)^2)` below the waterline (body z
/// down from the waterline, 0 to T), wall-sided up to a deck `f` above it, as a closed mesh
/// of `nx` stations and `nz` waterlines a side.
fn wigley(l: f64, b: f64, t: f64, f: f64, nx: usize, nz: usize) -> Mesh {
    let half = |x: f64, z: f64| {
        let u = 2.0 * x / l;
        let w = if z > 0.0 { 1.0 - (z / t).powi(2) } else { 1.0 };
        0.5 * b * (1.0 - u * u) * w
    };
    // Heights from the deck (z = -f) through the waterline (0) to the keel (t).
    let zs: Vec<f64> = std::iter::once(-f)
        .chain((0..=nz).map(|k| t * k as f64 / nz as f64))
        .collect();
    let xs: Vec<f64> = (0..=nx)
        .map(|i| -l / 2.0 + l * i as f64 / nx as f64)
        .collect();
    let p = |i: usize, k: usize, side: f64| [xs[i], side * half(xs[i], zs[k]), zs[k]];
    let mut tris: Vec<Tri> = Vec::new();
    for side in [1.0, -1.0] {
        for i in 0..nx {
            for k in 0..zs.len() - 1 {
                let (a, b2, c, d) = (
                    p(i, k, side),
                    p(i + 1, k, side),
                    p(i + 1, k + 1, side),
                    p(i, k + 1, side),
                );
                if side > 0.0 {
                    tris.push([a, b2, c]);
                    tris.push([a, c, d]);
                } else {
                    tris.push([a, c, b2]);
                    tris.push([a, d, c]);
                }
            }
        }
    }
    // The deck: strips between the two sides at z = -f.
    for i in 0..nx {
        let (a, b2, c, d) = (
            p(i, 0, -1.0),
            p(i + 1, 0, -1.0),
            p(i + 1, 0, 1.0),
            p(i, 0, 1.0),
        );
        tris.push([a, b2, c]);
        tris.push([a, c, d]);
    }
    let tris: Vec<Tri> = tris
        .into_iter()
        .filter(|t| {
            let n = hydrosim::frame::cross(
                [t[1][0] - t[0][0], t[1][1] - t[0][1], t[1][2] - t[0][2]],
                [t[2][0] - t[0][0], t[2][1] - t[0][1], t[2][2] - t[0][2]],
            );
            // Zero-area facets, and those in the centre plane (at the keel's ends the two
            // sides' facets coincide there).
            n.iter().any(|c| c.abs() > 0.0) && !t.iter().all(|p| p[1] == 0.0)
        })
        .collect();
    let mut m = Mesh::from_triangles(&tris);
    if m.signed_volume() < 0.0 {
        m.facets.iter_mut().for_each(|f| f.swap(1, 2));
    }
    m
}

/// The Wigley hull against its closed forms (within 0.1 %): `V = 4 L B T / 9`, `KB = 5 T /
/// 8`, `A_WP = 2 L B / 3`, `BM_T = 3 B^2 / (35 T)` (`I_T = 4 L B^3 / 105`), and its GZ
/// curve's initial slope `GM_0`.
#[test]
fn the_wigley_hull_has_its_closed_form_particulars_and_gz_slope() {
    use hydrofit::tables::mesh::particulars::{at_draught, Keel};
    use hydrofit::tables::mesh::stability::gz_curve;
    let (l, b, t, f) = (100.0, 10.0, 6.25, 4.0);
    let m = wigley(l, b, t, f, 400, 120);
    if let Err(e) = check(&m) {
        let f = match e {
            MeshDefect::NonManifold { facet, .. } => facet,
            _ => 0,
        };
        panic!("{e:?}: {:?}", m.triangle(f));
    }
    let p = at_draught(&m, t, 0.0, Keel::DeepestPoint);
    let close = |got: f64, expect: f64, what: &str| {
        assert!(
            (got - expect).abs() <= 1e-3 * expect.abs(),
            "{what}: {got} against {expect}"
        );
    };
    close(p.volume_m3, 4.0 * l * b * t / 9.0, "volume");
    close(p.kb_m, 5.0 * t / 8.0, "KB");
    close(p.waterplane_area_m2, 2.0 * l * b / 3.0, "waterplane area");
    close(p.bm_t_m, 3.0 * b * b / (35.0 * t), "BM_T");
    close(p.block_coefficient, 4.0 / 9.0, "C_B");
    let kg = 4.0;
    let gm0 = 5.0 * t / 8.0 + 3.0 * b * b / (35.0 * t) - kg;
    let g = [0.0, 0.0, t - kg];
    let curve = gz_curve(&m, p.volume_m3, g, &[0.0, 0.5f64.to_radians()], 0.0, true);
    close(
        curve[1].gz_m / 0.5f64.to_radians().sin(),
        gm0,
        "GZ slope at 0.5 degrees",
    );
}
