//! The layouts as real cases write them: headers and first rows quoted from public
//! repositories (sources in `tests/fixtures/openfoam/README.md`).

use super::coefficients::{loads, References};
use super::*;

const ORG_V10: &str = "# Forces      \n\
# CofR        : (0.000000e+00 0.000000e+00 0.000000e+00)\n\
# Time        forces(pressure viscous)\tmoments(pressure viscous)\n\
0             \t((0.000000e+00 0.000000e+00 0.000000e+00) (3.991818e-05 -2.025640e-17 3.880751e-10)) ((0.000000e+00 0.000000e+00 0.000000e+00) (5.641710e-17 -8.969136e-07 6.272440e-16))\n\
0.012         \t((1.160902e-02 -1.942729e-08 2.955652e-03) (4.580194e-05 -7.183642e-11 -1.888380e-08)) ((-5.695347e-13 1.710613e-07 -1.772924e-12) (-3.320926e-13 -1.321962e-06 1.101303e-12))\n";

const ORG_V4_POROUS: &str = "# Forces     \n\
# CofR       : (0.000000e+00 0.000000e+00 0.000000e+00)  \n\
# Time       forces(pressure viscous porous) moment(pressure viscous porous)  \n\
1.000000e-03    ((0.000000e+00 -1.602836e-08 0.000000e+00) (-1.922779e+00 1.540206e-10 0.000000e+00) (0.000000e+00 0.000000e+00 0.000000e+00)) ((0.000000e+00 0.000000e+00 1.185805e-06) (0.000000e+00 0.000000e+00 1.922779e+00) (0.000000e+00 0.000000e+00 0.000000e+00))\n";

const ESI_FORCE: &str = "# Force       \n\
# CofR        : (2.929541e+00 0.000000e+00 2.000000e-01)\n\
#\n\
# Time        \ttotal_x total_y total_z\tpressure_x pressure_y pressure_z\tviscous_x viscous_y viscous_z\n\
0.01           -7.014619e+03 -5.073950e+01 -2.012555e+04 -6.997371e+03 -5.073912e+01 -2.012573e+04 -1.724741e+01 -3.804372e-04 1.836012e-01\n\
0.02           -1.086146e+02 1.187197e+00 3.792413e+02 -9.246492e+01 1.188043e+00 3.788848e+02 -1.614964e+01 -8.460178e-04 3.565016e-01\n";

const COEFF_V2006: &str = "# Force coefficients\n\
# dragDir     : (9.961949e-01 8.715319e-02 0.000000e+00)\n\
# sideDir     : (0.000000e+00 0.000000e+00 -1.000000e+00)\n\
# liftDir     : (-8.715319e-02 9.961949e-01 0.000000e+00)\n\
# rollAxis    : (9.961949e-01 8.715319e-02 0.000000e+00)\n\
# pitchAxis   : (0.000000e+00 0.000000e+00 -1.000000e+00)\n\
# yawAxis     : (-8.715319e-02 9.961949e-01 0.000000e+00)\n\
# magUInf     : 1.000000e+00\n\
# lRef        : 1.000000e+00\n\
# Aref        : 1.000000e+00\n\
# CofR        : (2.500000e-01 0.000000e+00 0.000000e+00)\n\
#\n\
# Time        \tCd            \tCs            \tCl            \tCmRoll        \tCmPitch       \tCmYaw         \tCd(f)         \tCd(r)         \tCs(f)         \tCs(r)         \tCl(f)         \tCl(r)         \n\
1             \t1.166478e+01\t-1.101286e-19\t2.778917e+01\t1.389459e+01\t-7.283788e+00\t-5.832392e+00\t1.972698e+01\t-8.062194e+00\t-5.832392e+00\t5.832392e+00\t6.610797e+00\t2.117837e+01\n";

const COEFF_V2312: &str = "# Force and moment coefficients\n\
# dragDir       : (1.00000000e+00 0.00000000e+00 0.00000000e+00)\n\
# sideDir       : (0.00000000e+00 1.00000000e+00 0.00000000e+00)\n\
# liftDir       : (0.00000000e+00 0.00000000e+00 1.00000000e+00)\n\
# rollAxis      : (1.00000000e+00 0.00000000e+00 0.00000000e+00)\n\
# pitchAxis     : (0.00000000e+00 1.00000000e+00 0.00000000e+00)\n\
# yawAxis       : (0.00000000e+00 0.00000000e+00 1.00000000e+00)\n\
# magUInf       : 4.00000000e+01\n\
# lRef          : 1.04400000e+00\n\
# Aref          : 2.88000000e-01\n\
# CofR          : (5.22000000e-01 0.00000000e+00 1.94000000e-01)\n\
#\n\
# Time          \tCd              \tCd(f)           \tCd(r)           \tCl              \tCl(f)           \tCl(r)           \tCmPitch         \tCmRoll          \tCmYaw           \tCs              \tCs(f)           \tCs(r)           \n\
1               \t1.69625707e-01\t8.48128537e-02\t8.48128537e-02\t5.63397639e-02\t6.53001400e-02\t-8.96037608e-03\t3.71302580e-02\t5.21191947e-22\t1.18337142e-20\t3.31243111e-20\t2.83958697e-20\t4.72844140e-21\n";

fn p() -> &'static Path {
    Path::new("forces.dat")
}

#[test]
fn the_foundation_layout_gives_its_parts_and_cofr() {
    let f = parse(ORG_V10, p()).unwrap();
    assert_eq!(
        f.layout,
        Layout::Grouped {
            parts: vec![LoadPart::Pressure, LoadPart::Viscous]
        }
    );
    assert_eq!(f.time, vec![0.0, 0.012]);
    assert_eq!(f.column("pressure_fx").unwrap()[1], 1.160902e-02);
    assert_eq!(f.column("viscous_fx").unwrap()[1], 4.580194e-05);
    assert_eq!(f.column("viscous_my").unwrap()[1], -1.321962e-06);
    assert_eq!(f.header.centre(), Some([0.0; 3]));
    let g = parse(ORG_V4_POROUS, p()).unwrap();
    assert_eq!(g.header.columns.len(), 18);
    assert_eq!(g.column("viscous_fx").unwrap()[0], -1.922779);
    assert_eq!(g.column("viscous_mz").unwrap()[0], 1.922779);
    assert_eq!(g.column("porous_mz").unwrap()[0], 0.0);
}

#[test]
fn the_esi_layout_has_its_total_first_and_it_is_pressure_plus_viscous() {
    let f = parse(ESI_FORCE, Path::new("force.dat")).unwrap();
    assert_eq!(
        f.layout,
        Layout::Columns {
            kind: LoadKind::Force,
            parts: vec![LoadPart::Pressure, LoadPart::Viscous]
        }
    );
    assert_eq!(f.column("total_fx").unwrap()[0], -7.014619e+03);
    for a in ["x", "y", "z"] {
        for r in 0..2 {
            let t = f.column(&format!("total_f{a}")).unwrap()[r];
            let s = f.column(&format!("pressure_f{a}")).unwrap()[r]
                + f.column(&format!("viscous_f{a}")).unwrap()[r];
            // Seven printed digits: the sum agrees to the print's last digit.
            assert!((t - s).abs() <= 2e-6 * t.abs().max(1.0), "{a} {r}: {t} {s}");
        }
    }
    let m = parse(
        &ESI_FORCE.replacen("# Force", "# Moment", 1),
        Path::new("moment.dat"),
    )
    .unwrap();
    assert!(matches!(
        m.layout,
        Layout::Columns {
            kind: LoadKind::Moment,
            ..
        }
    ));
    assert!(m.column("total_mx").is_some());
    let untitled = ESI_FORCE.replacen("# Force       \n", "", 1);
    let e = parse(&untitled, Path::new("force.dat"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("'# Force' or '# Moment'"), "{e}");
}

#[test]
fn both_coefficient_orders_give_the_same_named_coefficients() {
    let a = parse(COEFF_V2006, Path::new("coefficient.dat")).unwrap();
    let b = parse(COEFF_V2312, Path::new("coefficient.dat")).unwrap();
    assert_eq!(a.column("Cd").unwrap()[0], 1.166478e+01);
    assert_eq!(a.column("CmYaw").unwrap()[0], -5.832392);
    assert_eq!(b.column("Cd").unwrap()[0], 1.69625707e-01);
    assert_eq!(b.column("Cl").unwrap()[0], 5.63397639e-02);
    assert_eq!(b.column("CmPitch").unwrap()[0], 3.71302580e-02);
    // v2312: q A = 0.5 * 1000 * 40^2 * 0.288 N; axes along the CFD axes.
    let l = loads(&b, References::default(), 1000.0, p()).unwrap();
    let qa = 0.5 * 1000.0 * 1600.0 * 0.288;
    assert!((l[0].as_ref().unwrap()[0] - qa * 1.69625707e-01).abs() < 1e-9 * qa);
    assert!((l[2].as_ref().unwrap()[0] - qa * 5.63397639e-02).abs() < 1e-9 * qa);
    assert!((l[4].as_ref().unwrap()[0] - qa * 1.044 * 3.71302580e-02).abs() < 1e-9 * qa);
    // v2006 with drag 5 degrees off x: fx = q A (Cd cos - Cl sin).
    let l = loads(&a, References::default(), 1000.0, p()).unwrap();
    let fx = 500.0 * (1.166478e+01 * 9.961949e-01 - 2.778917e+01 * 8.715319e-02);
    assert!((l[0].as_ref().unwrap()[0] - fx).abs() < 1e-6 * fx.abs());
}

#[test]
fn reference_values_come_from_the_header_or_the_batch_and_are_refused_without_either() {
    let no_u = COEFF_V2312.replace("# magUInf       : 4.00000000e+01\n", "");
    let f = parse(&no_u, p()).unwrap();
    let e = loads(&f, References::default(), 1000.0, p())
        .unwrap_err()
        .to_string();
    assert!(e.contains("magUInf") && e.contains("mag_u_inf_mps"), "{e}");
    let refs = References {
        mag_u_inf_mps: Some(40.0),
        ..References::default()
    };
    let l = loads(&f, refs, 1000.0, p()).unwrap();
    assert!(
        (l[0].as_ref().unwrap()[0] - 0.5 * 1000.0 * 1600.0 * 0.288 * 1.69625707e-01).abs() < 1e-6
    );
}

#[test]
fn the_older_coefficients_give_only_what_they_determine() {
    let old = "# Force coefficients\n# liftDir     : (0 1 0)\n# dragDir     : (1 0 0)\n\
               # pitchAxis   : (0 0 1)\n# magUInf     : 2\n# lRef        : 1\n# Aref        : 0.5\n\
               # Time      Cm      Cd      Cl      Cl(f)   Cl(r)\n\
               10 0.01 0.3 -0.2 0.0 -0.2\n";
    let f = parse(old, p()).unwrap();
    let l = loads(&f, References::default(), 1000.0, p()).unwrap();
    let qa = 0.5 * 1000.0 * 4.0 * 0.5;
    assert_eq!(l[0].as_ref().unwrap()[0], qa * 0.3);
    assert_eq!(l[1].as_ref().unwrap()[0], qa * -0.2);
    assert!(l[2].is_none() && l[3].is_none() && l[4].is_none());
    assert_eq!(l[5].as_ref().unwrap()[0], qa * 0.01);
}

#[test]
fn rows_are_checked_and_a_truncated_last_row_is_dropped() {
    let truncated = format!("{ESI_FORCE}0.03 -2.4e+03 -3.8e+03");
    let f = parse(&truncated, p()).unwrap();
    assert_eq!(f.time.len(), 2);
    assert_eq!(f.truncated_line, Some(7));
    let mid = ESI_FORCE.replacen(" 1.836012e-01\n", "\n", 1);
    let e = parse(&mid, p()).unwrap_err().to_string();
    assert!(e.contains(":5") && e.contains("expected 10 numbers"), "{e}");
    let nan = ESI_FORCE.replacen("-5.073950e+01", "nan", 1);
    let e = parse(&nan, p()).unwrap_err().to_string();
    assert!(e.contains(":5") && e.to_lowercase().contains("nan"), "{e}");
    let unknown = "# Probe 0 (0.1 0 0)\n# Time p\n0 1\n";
    let e = parse(unknown, p()).unwrap_err().to_string();
    assert!(e.contains("# Time p") && e.contains(":2"), "{e}");
    // A restart appended to the same file: the later rows win.
    let again = format!("{ESI_FORCE}0.02 1 2 3 1 2 3 0 0 0\n0.03 1 2 3 1 2 3 0 0 0\n");
    let f = parse(&again, p()).unwrap();
    assert_eq!(f.time, vec![0.01, 0.02, 0.03]);
    assert_eq!(f.column("total_fx").unwrap()[1], 1.0);
    assert_eq!(f.duplicates_replaced, 1);
}
