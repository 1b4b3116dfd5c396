//! Hydrostatics against closed forms and the report's float.

use hydrosim::hull::{Hull, Piece};
use hydrosim::hydrostatics::{equilibrium, submerged, total_volume};
use hydrosim::suboff::{suboff_hull, suboff_radius_ft};
use hydrosim::table::{BuoyancyTable, GridAxis};
use std::f64::consts::PI;

const L: f64 = 1.2;
const R: f64 = 0.06875;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn level_hull_matches_circular_segment_times_length() {
    let h = Hull::default();
    for z0 in [-0.06, -0.03, 0.0, 0.01, 0.057, 0.068] {
        // Wet part below the waterline: body z > -z0.
        let hh = -z0;
        let area = R * R * (hh / R).acos() - hh * (R * R - hh * hh).sqrt();
        let sz = 2.0 / 3.0 * (R * R - hh * hh).powf(1.5);
        for theta in [0.0, 1e-10, -1e-10] {
            let b = submerged(&h, z0, theta);
            assert!(
                rel(b.volume, area * L) < 1e-12,
                "z0 {z0} theta {theta}: {} vs {}",
                b.volume,
                area * L
            );
            assert!(rel(b.zb, sz / area) < 1e-12);
            // A small tilt moves the centre by dA/dh theta L^2 / (12 A), dA/dh = -2 sqrt(r^2 - h^2).
            let expect = -2.0 * (R * R - hh * hh).sqrt() * theta * L * L / (12.0 * area);
            assert!(
                (b.xb - expect).abs() < 1e-12 + 1e-6 * expect.abs(),
                "{} vs {expect}",
                b.xb
            );
        }
    }
}

#[test]
fn vertical_hull_matches_disc_times_submerged_length() {
    let h = Hull::default();
    for z0 in [-0.5, -0.2, 0.0, 0.3, 0.59] {
        for theta in [
            90f64.to_radians(),
            (-90f64).to_radians(),
            90f64.to_radians() - 1e-10,
        ] {
            // Nose up (theta = +90): wet for x < z0 (depth z0 - x > 0).
            let wet_len = (z0 + 0.5 * L).clamp(0.0, L);
            let b = submerged(&h, z0, theta);
            assert!(
                rel(b.volume, PI * R * R * wet_len) < 1e-12,
                "z0 {z0}: {}",
                b.volume
            );
            let xc = if theta > 0.0 {
                -0.5 * L + 0.5 * wet_len
            } else {
                0.5 * L - 0.5 * wet_len
            };
            assert!((b.xb - xc).abs() < 1e-12, "{} vs {xc}", b.xb);
            assert!(b.zb.abs() < 1e-9);
        }
    }
}

#[test]
fn fully_submerged_and_emerged_saturate() {
    let h = Hull::default();
    let v = PI * R * R * L;
    for theta in [-1.2, -0.3, 0.0, 0.4, 1.5] {
        let b = submerged(&h, 0.7, theta);
        assert!(rel(b.volume, v) < 1e-12 && b.xb.abs() < 1e-12 && b.zb.abs() < 1e-12);
        assert_eq!(submerged(&h, -0.7, theta).volume, 0.0);
    }
    assert!(rel(total_volume(&h), v) < 1e-12);
}

#[test]
fn an_inclined_cylinder_matches_an_independent_brute_force_integration() {
    // Midpoint rule over a fine grid of the cross-section and length: independent of the
    // segment formulas and the breakpoints.
    let h = Hull::default();
    for &(z0, deg) in &[(0.02, 3.0), (0.0, 30.0), (0.1, 60.0), (-0.05, 8.0)] {
        let th = f64::to_radians(deg);
        let b = submerged(&h, z0, th);
        let (nx, ny) = (1200, 300);
        let (mut v, mut mx, mut mz) = (0.0, 0.0, 0.0);
        let dx = L / nx as f64;
        let dy = 2.0 * R / ny as f64;
        for i in 0..nx {
            let x = -0.5 * L + (i as f64 + 0.5) * dx;
            for j in 0..ny {
                let y = -R + (j as f64 + 0.5) * dy;
                for k in 0..ny {
                    let z = -R + (k as f64 + 0.5) * dy;
                    if y * y + z * z <= R * R && z0 - x * th.sin() + z * th.cos() > 0.0 {
                        let dv = dx * dy * dy;
                        v += dv;
                        mx += x * dv;
                        mz += z * dv;
                    }
                }
            }
        }
        assert!(rel(b.volume, v) < 3e-3, "{z0} {deg}: {} vs {v}", b.volume);
        assert!((b.xb - mx / v).abs() < 2e-3);
        assert!((b.zb - mz / v).abs() < 1e-3);
    }
}

#[test]
fn volume_and_centre_are_continuous_in_theta_and_depth() {
    let h = Hull::default();
    for z0 in [-0.3, -0.02, 0.0, 0.03, 0.3] {
        let mut prev = submerged(&h, z0, -PI / 2.0);
        for k in 1..=18000 {
            let th = -PI / 2.0 + PI * k as f64 / 18000.0;
            let b = submerged(&h, z0, th);
            assert!((b.volume - prev.volume).abs() < 2e-5, "z0 {z0} theta {th}");
            if b.volume > 1e-6 && prev.volume > 1e-6 {
                assert!(
                    (b.xb - prev.xb).abs() < 2e-3 && (b.zb - prev.zb).abs() < 2e-3,
                    "z0 {z0} theta {th}"
                );
            }
            prev = b;
        }
    }
    let th = 0.4;
    let mut prev = submerged(&h, -0.7, th);
    for k in 1..=14000 {
        let z0 = -0.7 + 1.4 * k as f64 / 14000.0;
        let b = submerged(&h, z0, th);
        assert!(b.volume >= prev.volume && b.volume - prev.volume < 1e-4);
        prev = b;
    }
}

#[test]
fn domes_and_cones_match_their_closed_form_volumes() {
    // Hemisphere nose + cylinder + cone tail: total volume in closed form.
    let h = Hull {
        name: "domed".into(),
        pieces: vec![
            Piece::Cone {
                x0: -0.6,
                x1: -0.5,
                r0: 0.03,
                r1: R,
            },
            Piece::Cylinder {
                x0: -0.5,
                x1: 0.5,
                r: R,
            },
            Piece::Dome {
                x0: 0.5,
                x1: 0.5 + R,
                r: R,
                fore: true,
            },
        ],
    };
    h.validate().unwrap();
    let cone = PI * 0.1 / 3.0 * (0.03f64.powi(2) + 0.03 * R + R * R);
    let v = cone + PI * R * R * 1.0 + 2.0 / 3.0 * PI * R.powi(3);
    assert!(
        rel(total_volume(&h), v) < 1e-12,
        "{} vs {v}",
        total_volume(&h)
    );
    // Vertical nose down (depth of body x is z0 + x) with CO 0.5 m above the surface:
    // exactly the hemisphere is under water.
    let b = submerged(&h, -0.5, -PI / 2.0);
    assert!(
        rel(b.volume, 2.0 / 3.0 * PI * R.powi(3)) < 1e-9,
        "{}",
        b.volume
    );
    // Its centroid is 3/8 R from the base.
    assert!((b.xb - (0.5 + 3.0 / 8.0 * R)).abs() < 1e-9, "{}", b.xb);
}

#[test]
fn the_reports_robot_floats_level_at_57_mm() {
    // 17.5 kg in seawater, CoG below the axis: level, CO 0.057 m below the surface
    // (the report's figures 42 and 43).
    let h = Hull::default();
    let e = equilibrium(&h, 1025.0, 17.5, [0.0, 0.02]).unwrap();
    assert!(e.theta.abs() < 1e-6, "theta {}", e.theta);
    assert!((e.z0 - 0.057).abs() < 1e-3, "z0 {}", e.z0);
    assert!(rel(e.buoyancy.volume * 1025.0, 17.5) < 1e-9);
}

#[test]
fn the_table_interpolates_and_uses_symmetry_correctly() {
    let h = Hull::default();
    let t = BuoyancyTable::compute(
        &h,
        GridAxis::new(-0.1, 0.1, 0.001),
        GridAxis::new(-90.0, 90.0, 1.0),
    );
    assert!(t.method.contains("mirrored"));
    // Vertical, nose up, between depth nodes: the wet length is L/2 + z0, so the volume is
    // pi R^2 (L/2 + z0), linear in depth, which bilinear interpolation reproduces exactly.
    let up = f64::to_radians(90.0);
    for z0 in [0.0305, -0.0417, 0.0992] {
        let v = t.lookup(z0, up).volume;
        let exact = PI * R * R * (0.5 * L + z0);
        assert!(rel(v, exact) < 1e-9, "z0 {z0}: {v} against {exact}");
    }
    // Level, between depth nodes: the linear interpolation of the circular segment's closed
    // form at the two neighbouring nodes, and within the interpolation error of the closed
    // form itself (second difference over 8 of a 1 mm step).
    let level = |z0: f64| {
        let hh = -z0;
        L * (R * R * (hh / R).acos() - hh * (R * R - hh * hh).sqrt())
    };
    let z0 = 0.0305;
    let between = 0.5 * (level(0.030) + level(0.031));
    let v = t.lookup(z0, 0.0).volume;
    assert!(rel(v, between) < 1e-9, "{v} against {between}");
    let curvature = (level(0.031) - 2.0 * level(0.0305) + level(0.030)).abs() * 4.0;
    assert!((v - level(z0)).abs() <= 1.1 * curvature / 8.0);
    // Mirror symmetry of the fore-aft symmetric hull, which the table uses to halve its
    // work: at -theta the volume and z_B are those at +theta and x_B flips.
    for (z0, deg) in [(0.05, 30.0), (-0.02, 45.5), (0.0, 89.0)] {
        let a = t.lookup(z0, f64::to_radians(deg));
        let b = t.lookup(z0, f64::to_radians(-deg));
        assert!(rel(a.volume, b.volume) < 1e-12 && (a.xb + b.xb).abs() < 1e-12);
        assert!((a.zb - b.zb).abs() < 1e-12);
    }
    // Saturation outside the grid.
    assert_eq!(t.lookup(5.0, 0.0), t.lookup(0.1, 0.0));
}

#[test]
fn equilibrium_refuses_a_hull_that_sinks_and_a_mass_with_no_stable_trim() {
    use hydrosim::hydrostatics::EquilibriumError;
    let h = Hull::default();
    // 30 kg in seawater needs 30 / 1025 m^3; the cylinder displaces pi r^2 L at most.
    let total = std::f64::consts::PI * 0.06875_f64.powi(2) * 1.2;
    match equilibrium(&h, 1025.0, 30.0, [0.0, 0.02]) {
        Err(EquilibriumError::Sinks {
            mass,
            needed,
            total: t,
        }) => {
            assert_eq!(mass, 30.0);
            assert!((needed - 30.0 / 1025.0).abs() < 1e-15);
            assert!((t - total).abs() < 1e-9 * total, "{t} against {total}");
        }
        other => panic!("expected Sinks, got {other:?}"),
    }
    // A centre of gravity 5 m forward of CO, far beyond the 0.6 m nose: the buoyancy is
    // behind it at every pitch short of vertical, so the hull hangs nose down and there is
    // no pitch in (-90, 90) degrees where the righting offset falls through zero.
    let e = equilibrium(&h, 1025.0, 10.0, [5.0, 0.0]).unwrap_err();
    assert_eq!(e, EquilibriumError::NoStablePitch);
}

/// The report's cylinder as a table of offsets at `n` stations of radius `f(x)`.
fn offsets_hull(n: usize, f: impl Fn(f64) -> f64, half_length: f64) -> Hull {
    let x: Vec<f64> = (0..n)
        .map(|k| -half_length + 2.0 * half_length * k as f64 / (n - 1) as f64)
        .collect();
    let r = x.iter().map(|&v| f(v)).collect();
    Hull {
        name: "offsets".into(),
        pieces: vec![Piece::Offsets { x, r, file: None }],
    }
}

#[test]
fn a_cylinder_and_a_cone_given_as_offsets_equal_their_pieces() {
    let offsets = offsets_hull(7, |_| R, 0.5 * L);
    offsets.validate().unwrap();
    let cylinder = Hull::default();
    // A cone from r = 0.02 m aft to R fore: linear offsets, which the monotone cubic keeps
    // linear.
    let cone = Hull {
        name: "cone".into(),
        pieces: vec![Piece::Cone {
            x0: -0.6,
            x1: 0.6,
            r0: 0.02,
            r1: R,
        }],
    };
    let cone_offsets = offsets_hull(5, |x| 0.02 + (R - 0.02) * (x + 0.6) / 1.2, 0.6);
    for (a, b) in [(&cylinder, &offsets), (&cone, &cone_offsets)] {
        for (z0, deg) in [
            (0.03, 0.0),
            (0.01, 3.0),
            (-0.2, 40.0),
            (0.1, -89.0),
            (0.2, 90.0),
        ] {
            let (p, q) = (
                submerged(a, z0, f64::to_radians(deg)),
                submerged(b, z0, f64::to_radians(deg)),
            );
            assert!(
                rel(q.volume, p.volume) < 1e-12,
                "z0 {z0} deg {deg}: {q:?} vs {p:?}"
            );
            assert!((q.xb - p.xb).abs() < 1e-12 && (q.zb - p.zb).abs() < 1e-12);
        }
    }
}

#[test]
fn offsets_of_a_spheroid_give_its_closed_form_volume_and_centre() {
    // A prolate spheroid of semi-axes 0.6 and R sampled at 121 stations: V = 4/3 pi a b^2,
    // centred on CO; the monotone cubic's error is largest at the tips (where r ~ sqrt).
    let a = 0.6;
    let h = offsets_hull(121, |x| R * (1.0 - (x / a).powi(2)).max(0.0).sqrt(), a);
    let exact = 4.0 / 3.0 * PI * a * R * R;
    let full = submerged(&h, 1.0, 0.0);
    assert!(
        rel(full.volume, exact) < 2e-4,
        "{} against {exact}",
        full.volume
    );
    assert!(full.xb.abs() < 1e-12 && full.zb.abs() < 1e-12);
    // Half submerged, level: half the volume, with its centroid 3 b / 8 below the axis (as
    // for a hemisphere: int 2/3 r^3 dx over half of 4/3 pi a b^2).
    let half = submerged(&h, 0.0, 0.0);
    assert!(rel(half.volume, 0.5 * exact) < 2e-4);
    assert!(rel(half.zb, 3.0 * R / 8.0) < 2e-4, "z_B {}", half.zb);
}

#[test]
fn broken_offsets_are_refused_with_the_piece_named() {
    for (x, r, what) in [
        (
            vec![0.0, 1.0, 2.0],
            vec![0.1, 0.1],
            "one radius per station",
        ),
        (vec![0.0], vec![0.1], "at least two stations"),
        (
            vec![0.0, 1.0, 1.0],
            vec![0.1, 0.1, 0.1],
            "strictly increasing",
        ),
        (
            vec![0.0, 1.0],
            vec![0.1, -0.1],
            "radii must be finite and >= 0",
        ),
    ] {
        let h = Hull {
            name: "bad".into(),
            pieces: vec![Piece::Offsets { x, r, file: None }],
        };
        let e = h.validate().unwrap_err().message;
        assert!(e.starts_with("piece 1:") && e.contains(what), "{e}");
    }
}

#[test]
fn wetted_surfaces_match_closed_forms() {
    // Cylinder with flat ends: 2 pi R L + 2 pi R^2. Sphere: 4 pi a^2. Spheroid offsets of
    // semi-axes a > b: 2 pi b^2 (1 + a / (b e) asin e), e = sqrt(1 - b^2 / a^2).
    let cyl = Hull::default().wetted_surface();
    let exact = 2.0 * PI * R * L + 2.0 * PI * R * R;
    assert!(rel(cyl, exact) < 1e-12, "{cyl} against {exact}");
    let a = 0.3;
    let sphere = Hull {
        name: "sphere".into(),
        pieces: vec![
            Piece::Dome {
                x0: -a,
                x1: 0.0,
                r: a,
                fore: false,
            },
            Piece::Dome {
                x0: 0.0,
                x1: a,
                r: a,
                fore: true,
            },
        ],
    };
    assert!(rel(sphere.wetted_surface(), 4.0 * PI * a * a) < 1e-7);
    let (a, b) = (0.6, R);
    let e = (1.0 - (b / a).powi(2)).sqrt();
    let spheroid = 2.0 * PI * b * b * (1.0 + a / (b * e) * e.asin());
    let h = offsets_hull(241, |x| b * (1.0 - (x / a).powi(2)).max(0.0).sqrt(), a);
    assert!(
        rel(h.wetted_surface(), spheroid) < 1e-3,
        "{}",
        h.wetted_surface()
    );
}

#[test]
fn the_darpa_suboff_bare_hull_as_offsets_has_its_published_wetted_surface() {
    // Offsets as the report's program prints them: every 0.01 ft over the first 0.5 ft and
    // over the cap, every 0.1 ft between (plus the section ends), nose forward in body x.
    const FT: f64 = 0.3048;
    let (len_ft, x_cap) = (14.291667, 13.979167);
    let mut st: Vec<f64> = (0..50).map(|k| 0.01 * k as f64).collect();
    st.extend((5..140).map(|k| 0.1 * k as f64));
    st.extend([3.333333, 10.645833, x_cap]);
    st.extend((0..32).map(|k| x_cap + 0.01 * k as f64));
    st.push(len_ft);
    st.sort_by(f64::total_cmp);
    st.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let hull = suboff_hull("suboff-aff1", &st);
    let mid = 0.5 * len_ft * FT;
    // Published: L = 4.356 m, D = 0.508 m (Groves et al. 1989), and the wetted surface
    // S = 5.988 m^2 by which the towing-tank resistance is made a coefficient (Liu and
    // Huang, "Summary of DARPA Suboff experimental program data", CRDKNSWC/HD-1298-11,
    // 1998). 4 significant figures: within half a unit of the last, 0.0005 m^2.
    let s = hull.wetted_surface();
    println!("SUBOFF bare hull from {} offsets: S = {s:.5} m^2", st.len());
    assert!((s - 5.988).abs() <= 0.0005, "{s}");
    // The volume and centre of buoyancy against an independent integration of the
    // equations themselves (20-point Gauss on 4,000 cells, the bow cell refined).
    let n = 4000;
    let (mut v, mut m) = (0.0, 0.0);
    let gl = hydrosim::quadrature::gauss_legendre(20);
    for c in 0..n {
        let (a, b) = (
            len_ft * c as f64 / n as f64,
            len_ft * (c + 1) as f64 / n as f64,
        );
        for (t, w) in &gl {
            // r ~ x^(1/2.1) at the nose: x = a + (b - a) u^3 smooths it in the first cell.
            let (xs, jac) = if c == 0 {
                let u = 0.5 * (t + 1.0);
                (a + (b - a) * u.powi(3), 1.5 * (b - a) * u * u)
            } else {
                (0.5 * (a + b) + 0.5 * (b - a) * t, 0.5 * (b - a))
            };
            let area = PI * (suboff_radius_ft(xs) * FT).powi(2);
            v += w * jac * FT * area;
            m += w * jac * FT * area * (mid - xs * FT);
        }
    }
    let vol = total_volume(&hull);
    let full = submerged(&hull, 10.0, 0.0);
    println!(
        "volume {vol:.6} m^3 (equations {v:.6}), x_B {:.5} m (equations {:.5})",
        full.xb,
        m / v
    );
    assert!(rel(vol, v) < 2e-5, "{vol} vs {v}");
    assert!((full.xb - m / v).abs() < 1e-4, "{} vs {}", full.xb, m / v);
    assert!(full.zb.abs() < 1e-12);
}

#[test]
fn a_table_of_an_offsets_hull_is_the_direct_quadrature_on_any_thread_count() {
    // The SUBOFF bare hull at 25 stations, an asymmetric body (no mirroring), over depths
    // from dry to wet and pitches -90 to 90 degrees: the table's per-attitude sweep with its
    // crossing samples and its stations' wet integrals gives what `submerged` gives pose by
    // pose to rounding (the wet integrals are summed before they are added), and the same
    // bits on 1 and 3 threads.
    let st: Vec<f64> = (0..25).map(|k| 14.291667 * k as f64 / 24.0).collect();
    let hull = suboff_hull("suboff-25", &st);
    assert!(!hull.is_fore_aft_symmetric());
    let z = hydrosim::table::GridAxis::new(-2.3, 2.3, 0.05);
    let t = hydrosim::table::GridAxis::new(-90.0, 90.0, 7.5);
    let one = hydrosim::table::BuoyancyTable::compute_threads(&hull, z, t, 1);
    let three = hydrosim::table::BuoyancyTable::compute_threads(&hull, z, t, 3);
    assert_eq!(one, three);
    let mut partly = 0;
    for i in 0..z.n {
        for j in 0..t.n {
            let b = submerged(&hull, z.at(i), t.at(j).to_radians());
            let k = i * t.n + j;
            let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-13 * scale;
            assert!(
                close(one.volume[k], b.volume, total_volume(&hull))
                    && close(one.xb[k], b.xb, 2.2)
                    && close(one.zb[k], b.zb, 0.26),
                "z0 {} theta {}: {:?} against {b:?}",
                z.at(i),
                t.at(j),
                (one.volume[k], one.xb[k], one.zb[k])
            );
            if b.volume > 0.0 && b.volume < 0.999 * total_volume(&hull) {
                partly += 1;
            }
        }
    }
    assert!(partly > 500, "{partly} partly wet poses");
}
