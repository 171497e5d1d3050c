//! The profile's point search (bucket and walking), inclination, the file
//! readers and the named profiles.

use super::standard::S1002_BOUNDS_MM;
use super::*;

/// The bucket search finds exactly the interval of a full binary search,
/// at the profile's points, between them, at the ends and outside.
#[test]
fn bucket_search_equals_the_full_search() {
    for p in [
        s1002(),
        rail_60e1(),
        rail_60e1().inclined((1.0f64 / 40.0).atan()),
    ] {
        let (lo, hi) = p.lateral_range_m();
        let mut probes: Vec<f64> = p.u_m.to_vec();
        probes.extend(p.u_m.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        probes.extend((0..=20_000).map(|i| lo - 1e-3 + (hi - lo + 2e-3) * i as f64 / 20_000.0));
        probes.extend([lo, hi, f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
        probes.extend(p.u_m.iter().map(|u| u.next_down()));
        for u in probes {
            let full = p.u_m.partition_point(|&x| x <= u);
            assert_eq!(
                p.buckets.points_at_or_left_of(&p.u_m, u),
                full,
                "{} at u = {u}",
                p.name
            );
        }
    }
}

/// The walking search gives the heights of the bucket search bit for
/// bit, sweeping either way at a contact search's step, jumping, and
/// stepping outside the profile and back.
#[test]
fn walking_search_equals_the_bucket_search() {
    let mut rng = crate::random::SplitMix64::new(7);
    for p in [s1002(), rail_60e1().inclined((1.0f64 / 40.0).atan())] {
        let (lo, hi) = p.lateral_range_m();
        let mut probes: Vec<f64> = (0..=2000)
            .map(|i| lo - 2e-3 + (hi - lo + 4e-3) * i as f64 / 2000.0)
            .collect();
        let back: Vec<f64> = probes.iter().rev().copied().collect();
        probes.extend(back);
        probes.extend((0..2000).map(|_| lo + (hi - lo) * rng.next_f64()));
        probes.extend(p.u_m.iter().flat_map(|&u| [u, u.next_down(), u.next_up()]));
        let mut cursor = usize::MAX;
        for u in probes {
            let walked = p.height_m_walking(u, &mut cursor).map(f64::to_bits);
            assert_eq!(
                walked,
                p.height_m(u).map(f64::to_bits),
                "{} at u = {u}",
                p.name
            );
        }
    }
}

/// The walking shape (height, slope, curvature from one interval search
/// and the interval's packed record) is [`Profile::height_m`],
/// [`Profile::slope_rad`] and [`Profile::curvature_per_m`] bit for bit,
/// at and between the points, swept either way, jumping, and outside.
#[test]
fn walking_shape_equals_the_separate_lookups() {
    let mut rng = crate::random::SplitMix64::new(11);
    for p in [s1002(), rail_60e1().inclined((1.0f64 / 40.0).atan())] {
        let (lo, hi) = p.lateral_range_m();
        let mut probes: Vec<f64> = (0..=2000)
            .map(|i| lo - 2e-3 + (hi - lo + 4e-3) * i as f64 / 2000.0)
            .collect();
        let back: Vec<f64> = probes.iter().rev().copied().collect();
        probes.extend(back);
        probes.extend((0..2000).map(|_| lo + (hi - lo) * rng.next_f64()));
        probes.extend(p.u_m.iter().flat_map(|&u| [u, u.next_down(), u.next_up()]));
        probes.extend([lo, hi, f64::NAN]);
        let mut cursor = usize::MAX;
        for u in probes {
            let walked = p
                .shape_at_walking(u, &mut cursor)
                .map(|v| v.map(f64::to_bits));
            let separate = p
                .height_m(u)
                .map(|z| [z, p.slope_rad(u), p.curvature_per_m(u)].map(f64::to_bits));
            assert_eq!(walked, separate, "{} at u = {u}", p.name);
        }
    }
}

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn s1002_flange_height_and_thickness() {
    let p = s1002();
    // Taping line at the origin.
    assert!(p.height_m(0.0).unwrap().abs() < 1e-9);
    // Flange tip 28 mm below the taping line (EN 13715 flange height Sh).
    let tip = p.points().fold(f64::INFINITY, |a, q| a.min(q.1));
    assert!((tip + 0.028).abs() < 1e-6, "flange tip {tip}");
    // Flange thickness Sd = 32.5 mm: from the flange back (u = −70 mm) to
    // the flange face 10 mm below the taping line.
    let face = bisect(|u| p.height_m(u).unwrap() + 0.010, -0.045, -0.035);
    assert!(
        (face + 0.070 - 0.0325).abs() < 1e-5,
        "Sd = {}",
        face + 0.070
    );
}

fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a);
    for _ in 0..80 {
        let m = 0.5 * (a + b);
        if (f(m) > 0.0) == (fa > 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[test]
fn s1002_sections_join_with_continuous_tangents() {
    for &s in &S1002_BOUNDS_MM[1..8] {
        let h = 1e-6;
        let left = (s1002_f_mm(s - h) - s1002_f_mm(s - 2.0 * h)) / h;
        let right = (s1002_f_mm(s + 2.0 * h) - s1002_f_mm(s + h)) / h;
        let jump = (s1002_f_mm(s + h) - s1002_f_mm(s - h)).abs();
        // 1 µm: the published coefficients are rounded (0.12 µm at S = −35).
        assert!(jump < 1e-3, "value jump {jump} mm at S = {s}");
        // Angles agree to 2 mrad (the standard's coefficients are rounded).
        let d = (left.atan() - right.atan()).abs();
        assert!(d < 2e-3, "tangent jump {d} rad at S = {s}");
    }
}

#[test]
fn s1002_flange_tip_radius_from_fit() {
    let p = s1002();
    // Section G is an R12 arc around the flange tip at S = −55 mm.
    let k = p.curvature_per_m(-0.055);
    assert!((k - 1.0 / 0.012).abs() < 0.5, "curvature {k}");
}

#[test]
fn rail_60e1_head_width_and_crown() {
    let p = rail_60e1();
    // Head width 72 mm where the R13 meets the 1:20 flank.
    let (lo, hi) = p.lateral_range_m();
    assert!((lo + hi).abs() < 1e-12, "head symmetric");
    let at = |z: f64| bisect(|u| p.height_m(u).unwrap() - z, 0.030, hi);
    let z_tangent = -0.0143;
    let w = 2.0 * at(z_tangent);
    assert!((w - 0.072).abs() < 2e-5, "head width {w}");
    // Crown R300 over the central 20 mm; R13 at the gauge corner.
    let k = p.curvature_per_m(0.0);
    assert!((k + 1.0 / 0.300).abs() < 0.01, "crown curvature {k}");
    let k13 = p.curvature_per_m(-0.031);
    assert!(
        (k13 + 1.0 / 0.013).abs() < 0.5,
        "gauge corner curvature {k13}"
    );
    let k80 = p.curvature_per_m(0.018);
    assert!((k80 + 1.0 / 0.080).abs() < 0.05, "R80 curvature {k80}");
    // Flank at 1:20.
    assert!((p.slope_rad(0.0368).tan() + 20.0).abs() < 0.5);
}

#[test]
fn inclination_cants_head_to_the_gauge_side() {
    let p = rail_60e1();
    let a = (1.0f64 / 40.0).atan();
    let q = p.inclined(a);
    // A 1:1 inclination turns the gauge-side flank past vertical.
    let e = p.try_inclined(std::f64::consts::FRAC_PI_4).unwrap_err();
    assert!(
        e.message.contains("not strictly monotonic"),
        "{}",
        e.message
    );
    // The R300 crown's top moves R·sin(α) = 7.5 mm to the field side.
    let (u_top, _) = q.top_m();
    assert!((u_top - 0.300 * a.sin()).abs() < 2e-4, "top at {u_top}");
    // Slope everywhere rotated by α.
    assert!((q.slope_rad(0.0) - (p.slope_rad(0.0) + a)).abs() < 1e-4);
}

#[test]
fn reads_simpack_points_units_and_mirror() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = String::from(
        "! comment\n header.begin\n  version = 1\n  type = 1\n header.end\n spline.begin\n  mirror.y = 1\n  units.len.f = +1.0e+03 ! mm\n  point.begin\n",
    );
    for i in 0..11 {
        let y = 10.0 - 2.0 * i as f64;
        text.push_str(&format!("{y:.6}\t{:.6}\n", 0.01 * y * y));
    }
    text.push_str("  point.end\n spline.end\n");
    let path = write(&dir, "w.prw", &text);
    let p = Profile::read(&path).unwrap();
    assert_eq!(p.len(), 11);
    // Mirrored in y, z turned upwards, metres.
    let (lo, hi) = p.lateral_range_m();
    assert!((lo + 0.010).abs() < 1e-12 && (hi - 0.010).abs() < 1e-12);
    assert!((p.height_m(0.010).unwrap() + 0.001).abs() < 1e-12);
    // z = −0.01 y² [mm] is a parabola of curvature −0.02 1/mm.
    assert!((p.curvature_per_m(0.0) + 20.0).abs() < 1e-6);
}

#[test]
fn reads_csv_with_header() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(
        &dir,
        "r.csv",
        "y_mm,z_mm\n-2,0.4\n-1,0.1\n0,0\n1,0.1\n2,0.4\n",
    );
    let p = Profile::read(&path).unwrap();
    assert_eq!(p.len(), 5);
    assert!((p.height_m(-0.002).unwrap() + 0.0004).abs() < 1e-12);
}

fn read_err(name: &str, text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = write(&dir, name, text);
    let e = Profile::read(&path).unwrap_err().message;
    assert!(e.contains(name), "message names the file: {e}");
    e
}

#[test]
fn bad_files_are_input_errors() {
    let e = Profile::read(Path::new("/nonexistent/x.prw")).unwrap_err();
    assert!(e.message.contains("/nonexistent/x.prw"));
    assert!(read_err("e.csv", "").contains("no profile points"));
    assert!(read_err("e.prw", "").contains("not a SIMPACK profile"));
    let e = read_err("n.csv", "y,z\n0,0\n1,0.1\n0.5,0.2\n3,0\n4,0\n");
    assert!(
        e.contains("line 4: lateral coordinate not strictly monotonic"),
        "{e}"
    );
    let e = read_err(
        "d.prw",
        "header.begin\nheader.end\nspline.begin\npoint.begin\n3 0\n2 0\n2 0\n1 0\n0 0\npoint.end\n",
    );
    assert!(
        e.contains("line 7: lateral coordinate not strictly monotonic"),
        "{e}"
    );
    let e = read_err("x.csv", "0,0\n1,0.1\n2,abc\n3,0\n4,0\n");
    assert!(e.contains("line 3") && e.contains("abc"), "{e}");
    let e = read_err("c.csv", "0,0,1\n");
    assert!(e.contains("line 1") && e.contains("2 columns"), "{e}");
    let e = read_err(
        "p.prr",
        "header.begin\nheader.end\nspline.begin\npoint.begin\n1 2\n3 x\npoint.end\n",
    );
    assert!(e.contains("line 6"), "{e}");
    // A CSV under a SIMPACK name is the wrong format.
    let e = read_err("w.prw", "y,z\n1,2\n");
    assert!(
        e.contains("line 1") && e.contains("not a SIMPACK profile line"),
        "{e}"
    );
    let e = read_err("f.dat", "1 2\n");
    assert!(e.contains("unknown profile format"), "{e}");
    let e = read_err("s.csv", "0,0\n1,0\n2,0\n");
    assert!(e.contains("at least 5"), "{e}");
}

#[test]
fn named_profiles() {
    assert_eq!(
        Profile::named_or_file("s1002", ProfileKind::Wheel)
            .unwrap()
            .name,
        "S1002"
    );
    assert_eq!(
        Profile::named_or_file("60E1", ProfileKind::Rail)
            .unwrap()
            .name,
        "60E1"
    );
    assert!(Profile::named_or_file("60E1", ProfileKind::Wheel).is_err());
}
