use super::*;
use crate::contact::geometry::{gap_ridge, gap_ridge_sampled, STANDARD_GAUGE_M};
use crate::contact::profile::{rail_60e1, s1002};

/// A left side with one plain 60E1 head moved outwards by `shift_m`
/// and up by `raise_m`.
fn side(shift_m: f64, raise_m: f64) -> RailSide {
    let mut side = RailSide::plain(rail_60e1(), STANDARD_GAUGE_M);
    side.pieces[0].lateral_offset_m += shift_m;
    side.pieces[0].vertical_offset_m += raise_m;
    side
}

fn geometry(left: RailSide) -> ContactGeometry {
    ContactGeometry::new(
        s1002(),
        left,
        RailSide::plain(rail_60e1(), STANDARD_GAUGE_M),
        WheelsetDimensions::standard(0.46),
    )
}

#[test]
fn a_head_that_only_moves_is_the_same_head_moved() {
    // Two stations of one head 10 mm apart laterally and 2 mm vertically
    // (a stock rail, a wing rail): halfway, the blend is the head at
    // the mean position, not two half heads side by side.
    let (a, b) = (geometry(side(0.0, 0.0)), geometry(side(0.010, 0.002)));
    let mid = geometry(side(0.005, 0.001));
    let pose = WheelsetPose {
        lateral_m: 0.002,
        vertical_m: -1e-4,
        roll_rad: 1e-3,
    };
    let head = BlendedHead::new(
        [&a, &b],
        Side::Left,
        &RolledPose::of(&pose),
        [Some(0), Some(0)],
        0.5,
    )
    .unwrap();
    for k in 0..=60 {
        let u = -0.03 + 0.001 * k as f64;
        let want = mid.vertical_gap_at(Side::Left, pose, 0, u).map(|g| g.0);
        let got = head.gap_m(u);
        match (got, want) {
            (Some(g), Some(w)) => assert!((g - w).abs() < 1e-12, "u {u}: {g} against {w}"),
            (g, w) => assert_eq!(g.is_some(), w.is_some(), "u {u}"),
        }
    }
}

#[test]
fn a_head_one_station_lacks_rises_into_reach_continuously() {
    // A nose at the second station only: at the first it lies
    // ABSENT_HEAD_DROP_M below, in between its weight's share of that.
    let g = geometry(side(0.0, 0.0));
    let pose = WheelsetPose::default();
    let u = -0.015;
    let present = g.vertical_gap_at(Side::Left, pose, 0, u).unwrap().0;
    for w in [0.0, 0.25, 0.5, 1.0] {
        let head = BlendedHead::new(
            [&g, &g],
            Side::Left,
            &RolledPose::of(&pose),
            [None, Some(0)],
            w,
        )
        .unwrap();
        let want = present + (1.0 - w) * ABSENT_HEAD_DROP_M;
        assert!((head.gap_m(u).unwrap() - want).abs() < 1e-12, "w {w}");
    }
    assert!(BlendedHead::new(
        [&g, &g],
        Side::Left,
        &RolledPose::of(&pose),
        [None, None],
        0.5
    )
    .is_none());
}

#[test]
fn the_gap_derivatives_are_the_blended_fitted_shapes() {
    // A head that only moves between two stations: its gap and its
    // derivatives along the wheel are those of plain track with the head at
    // the blended position (`ContactGeometry::gap_derivatives`, to the
    // interpolation between the points), the gap the same bits as `gap_m`; and `g'` is the slope of the gap to the
    // profiles' resolution (their tangents fitted over ±1 mm against the
    // interpolant's chord over 0.2 mm).
    let (a, b) = (geometry(side(0.0, 0.0)), geometry(side(0.010, 0.002)));
    let mid = geometry(side(0.003, 0.0006));
    let pose = WheelsetPose {
        lateral_m: 0.002,
        vertical_m: -1e-4,
        roll_rad: 1e-3,
    };
    let rolled = RolledPose::of(&pose);
    let head = BlendedHead::new([&a, &b], Side::Left, &rolled, [Some(0), Some(0)], 0.3).unwrap();
    let (mut checked, mut close) = (0, 0);
    for k in 0..=50 {
        let u = -0.03 + 0.001 * k as f64;
        let Some(d) = head.gap_derivatives(u) else {
            continue;
        };
        assert_eq!(d[0].to_bits(), head.gap_m(u).unwrap().to_bits(), "u {u}");
        let want = mid
            .gap_derivatives(Side::Left, &rolled, 0, u, &mut [usize::MAX; 2])
            .unwrap();
        for i in 0..3 {
            // The gap the same; `z'` and `z''` interpolated between the
            // profiles' points (`Profile::derivatives_at_walking`) where
            // plain track interpolates the tangent's angle and the
            // curvature and takes `tan` of them: they differ by the square
            // of the angle's change over a 0.1 mm interval, some 1e-4 of
            // `g'` and 1e-3 of `g''` on the flange here at most.
            let tol = [1e-9, 2e-4, 5e-3][i] * (1.0 + want[i].abs());
            assert!(
                (d[i] - want[i]).abs() < tol,
                "u {u}, d{i}: {} against {}",
                d[i],
                want[i]
            );
        }
        let h = 1e-4;
        let chord = (head.gap_m(u + h).unwrap() - head.gap_m(u - h).unwrap()) / (2.0 * h);
        // Within a millimetre of a curvature jump (S1002's flange root at
        // −22 mm, 60E1's R300/R80 joints) the ±1 mm fit rounds the jump off,
        // by up to Δκ h / 8 ≈ 1e-2 (Δκ 77 1/m to the 13 mm radius).
        assert!(
            (d[1] - chord).abs() < 1.5e-2,
            "u {u}: g' {} against the chord's {chord}",
            d[1]
        );
        if (d[1] - chord).abs() < 1e-4 {
            close += 1;
        }
        checked += 1;
    }
    assert!(checked > 40, "{checked} wheel points on the head");
    // On the tread, away from the joints (two thirds of the points here),
    // within 1e-4: the fit's rounding of a slowly changing curvature.
    assert!(close * 3 >= checked * 2, "{close} of {checked} within 1e-4");
}

#[test]
fn the_local_minimum_is_found_from_near_and_far_seeds() {
    // A parabola (a tread's gap) and a V with rounded bottom (a flange's).
    let u0 = 0.0123;
    let parabola = |u: f64| Some(-1e-4 + 2.0 * (u - u0) * (u - u0));
    let flange = |u: f64| Some(-1e-4 + 0.5 * ((u - u0).powi(2) + 1e-8).sqrt());
    for seed in [u0 + 1e-5, u0 - 3e-4, u0 + 4e-3] {
        for f in [&parabola as &dyn Fn(f64) -> Option<f64>, &flange] {
            let (u, g) = local_minimum(&f, seed).unwrap();
            assert!((u - u0).abs() < 2e-6, "seed {seed}: {u}");
            assert!(g - f(u0).unwrap() < 1e-9, "seed {seed}: {g}");
        }
    }
    assert!(local_minimum(&|_| None, 0.0).is_none());
}

#[test]
fn the_curvature_across_the_patch_is_the_surfaces_relative_curvature() {
    // A centred wheel on the uninclined plain head touches it 10 mm
    // to the gauge side of the taping line, on 60E1's R80 part, where
    // the curvatures change slowly: the gap's parabola over ±4 mm gives
    // their sum there (here within 4 %).
    let g = geometry(side(0.0, 0.0));
    let pose = WheelsetPose::default();
    let head = BlendedHead::new(
        [&g, &g],
        Side::Left,
        &RolledPose::of(&pose),
        [Some(0), None],
        0.0,
    )
    .unwrap();
    let (u, _) = fitted_gap_minimum(|u| head.gap_derivatives(u), -0.015).unwrap();
    let p = head.point(u).unwrap();
    let piece = &g.rail_side(Side::Left).pieces[0];
    let pointwise = g.wheel().curvature_per_m(u) - piece.profile.curvature_per_m(p.rail_y_m);
    let (_, across) = p.curvature_sums_per_m();
    assert!(
        across > 0.0 && (across / pointwise - 1.0).abs() < 0.1,
        "across {across} 1/m, at the point {pointwise} 1/m"
    );
}

/// The normal force of the one point `blend_points` finds from a tread seed
/// at `lateral_m` (the rest of the pose fixed), by Hertz from its gap, its
/// contact angle and its curvature sums, steel on steel.
fn tread_normal_force_n(rails: &RailsAlongTrack, lateral_m: f64) -> (f64, ContactPoint) {
    // Issue 19: the pose of a twin minimum (below).
    let pose = WheelsetPose {
        lateral_m,
        vertical_m: 6.827717331e-4,
        roll_rad: -3.0e-4,
    };
    let seed = ContactPoint {
        wheel_y_m: -0.0178,
        ..ContactPoint::default()
    };
    let mut out = [BlendedPoint::default(); MAX_BLENDED_POINTS];
    let n = rails.blend_points(
        0,
        0,
        0.0,
        Side::Left,
        &pose,
        0.0,
        [&[seed], &[]],
        &mut out,
        SeedDescent::SkipKnownBasins,
    );
    assert_eq!(n, 1, "one tread point at {lateral_m} m");
    let p = out[0].point;
    let (a, b) = p.curvature_sums_per_m();
    let e_star = crate::contact::hertz::CombinedMaterial::steel().contact_modulus_pa;
    let hertz = crate::contact::hertz::HertzGeometry::new(a, b, e_star).unwrap();
    (
        hertz.normal_force_n(-out[0].gap_m * p.contact_angle_rad.cos()),
        p,
    )
}

/// The plain rail side's surface with a table of 3 × 3 nodes (±1 mm, ±1
/// mrad): enough seeds for the searches these tests drive.
fn plain_rails_on_a_small_grid() -> RailsAlongTrack {
    let grid = TableGrid {
        lateral_min_m: -1e-3,
        lateral_max_m: 1e-3,
        lateral_step_m: 1e-3,
        roll_max_rad: 1e-3,
        roll_step_rad: 1e-3,
    };
    RailsAlongTrack::plain_from(geometry(side(0.0, 0.0)), grid, &search_side).unwrap()
}

/// Issue 19: the FASTSIM variant of the voided crossing found no static
/// equilibrium because a tread point's normal force jumped by 51 N in the
/// pose. S1002 on the turnout's uninclined 60E1: the cubic interpolant's gap
/// ripples at the profiles' 0.1 mm point spacing, and where the gap is flat
/// (a tread on the crown, here about 63 kN) that makes twin minima 10–20 µm
/// apart, which of them the descent reaches changing with the pose. The
/// search descended the interpolant's gap (the turnout's `local_minimum`
/// before), so the point jumped between the twins and its force with it:
/// at this pose (found by a scan of lateral displacement and roll) from
/// wheel_y −18.2628 to −18.2819 mm and by 67 N, 62 830 → 62 897 N, across
/// a lateral step of 1e-12 m. The minimum of the fitted shapes
/// (tangents parallel) is one: the force across the same step changes by
/// its slope in the pose, about 2e8 N/m here (0.1 mm of lateral
/// displacement moves this force by some 20 kN at a fixed height), so by
/// well under 0.01 N.
#[test]
fn the_tread_force_is_continuous_across_the_interpolants_twin_minima() {
    let rails = plain_rails_on_a_small_grid();
    let (y0, dy) = (3.9416917035e-3, 1e-12);
    let (n0, p0) = tread_normal_force_n(&rails, y0);
    let (n1, p1) = tread_normal_force_n(&rails, y0 + dy);
    assert!(n0 > 6.0e4 && n0 < 8.0e4, "a tread load: {n0} N");
    assert!(
        (n1 - n0).abs() < 0.01,
        "normal force {n0} N at {y0} m, {n1} N at {} m; the point at wheel_y {} and {} m",
        y0 + dy,
        p0.wheel_y_m,
        p1.wheel_y_m
    );
    assert!((p1.wheel_y_m - p0.wheel_y_m).abs() < 1e-8);
    // The slope in the pose over 1 µm, the smooth change the bound allows
    // for: some 200 N.
    let (n2, _) = tread_normal_force_n(&rails, y0 + 1e-6);
    assert!((n2 - n0).abs() < 500.0, "{n0} -> {n2} N over 1 µm");
}

#[test]
fn a_head_whose_stations_share_one_profile_takes_it_once_with_the_same_bits() {
    // A stock rail that only moves between two stations: the stations'
    // heads clones of one profile (its arrays shared) are evaluated once
    // (`BlendedHead::one_profile`); the values are those of two separate
    // copies of it, bit for bit.
    let shared = side(0.0, 0.0);
    let mut moved = shared.clone();
    moved.pieces[0].lateral_offset_m += 0.010;
    moved.pieces[0].vertical_offset_m += 0.002;
    assert!(shared.pieces[0]
        .profile
        .shares_points(&moved.pieces[0].profile));
    let (a, b) = (geometry(shared), geometry(moved));
    // The same head from a profile built anew for the second station.
    let (c, d) = (geometry(side(0.0, 0.0)), geometry(side(0.010, 0.002)));
    assert!(!c.rail_side(Side::Left).pieces[0]
        .profile
        .shares_points(&d.rail_side(Side::Left).pieces[0].profile));
    let pose = WheelsetPose {
        lateral_m: 0.002,
        vertical_m: -1e-4,
        roll_rad: 1e-3,
    };
    let rolled = RolledPose::of(&pose);
    let pieces = [Some(0), Some(0)];
    let once = BlendedHead::new([&a, &b], Side::Left, &rolled, pieces, 0.3).unwrap();
    let twice = BlendedHead::new([&c, &d], Side::Left, &rolled, pieces, 0.3).unwrap();
    assert!(once.one_profile && !twice.one_profile);
    let mut defined = 0;
    for k in 0..=700 {
        let u = -0.035 + 1e-4 * k as f64;
        let bits = |x: Option<[f64; 3]>| x.map(|d| d.map(f64::to_bits));
        assert_eq!(
            bits(once.gap_derivatives(u)),
            bits(twice.gap_derivatives(u)),
            "u {u}"
        );
        assert_eq!(
            once.gap_m(u).map(f64::to_bits),
            twice.gap_m(u).map(f64::to_bits),
            "u {u}"
        );
        defined += usize::from(once.gap_m(u).is_some());
    }
    assert!(defined > 500, "{defined} wheel points on the head");
}

#[test]
fn the_saddle_from_the_between_searchs_samples_is_the_saddle_searched_afresh() {
    // `gap_ridge_sampled` with `g'` already taken at its samples (the
    // turnout's search between two points, `HeadSamples`) gives the bits
    // of `gap_ridge` sampling them itself, between places on the flange
    // and the tread of one blended head.
    let (a, b) = (geometry(side(0.0, 0.0)), geometry(side(0.010, 0.002)));
    let pose = WheelsetPose {
        lateral_m: 0.004,
        vertical_m: -1e-4,
        roll_rad: 1e-3,
    };
    let rolled = RolledPose::of(&pose);
    let head = BlendedHead::new([&a, &b], Side::Left, &rolled, [Some(0), Some(0)], 0.4).unwrap();
    let f = |u: f64| head.gap_derivatives(u);
    let mut pairs = 0;
    for (ua, ub) in [
        (-0.03, -0.005),
        (-0.02, 0.0),
        (-0.012, -0.011),
        (-0.025, 0.01),
    ] {
        let samples: Vec<f64> = (1..BETWEEN_SAMPLES)
            .map(|k| {
                let u = ua + (ub - ua) * k as f64 / BETWEEN_SAMPLES as f64;
                f(u).unwrap()[1]
            })
            .collect();
        let fresh = gap_ridge(f, ua, ub, BETWEEN_SAMPLES);
        let shared = gap_ridge_sampled(f, ua, ub, BETWEEN_SAMPLES, Some(&samples));
        assert_eq!(fresh.to_bits(), shared.to_bits(), "{ua}..{ub}");
        pairs += usize::from(fresh.is_finite());
    }
    assert!(pairs >= 3, "{pairs} saddles found");
}

#[test]
fn blend_points_keeps_the_slopes_it_sampled_between_two_points() {
    // Each point's `samples` are `g'` at the evenly spaced places between
    // it and the next point on its head, the same bits as evaluating them
    // again, so that the saddle search can take them.
    let rails = plain_rails_on_a_small_grid();
    // Seeds across the tread and the flange of the one head, at laterals
    // from the tread to the flange contact.
    let seeds: Vec<ContactPoint> = (0..8)
        .map(|k| ContactPoint {
            wheel_y_m: -0.030 + 0.004 * k as f64,
            ..ContactPoint::default()
        })
        .collect();
    let geom = rails.contact(0).geometry.clone();
    let mut checked = 0;
    for i in 0..=12 {
        let pose = WheelsetPose {
            lateral_m: 0.0005 * i as f64,
            vertical_m: 0.0,
            roll_rad: 0.0,
        };
        let mut out = [BlendedPoint::default(); MAX_BLENDED_POINTS];
        let n = rails.blend_points(
            0,
            0,
            0.0,
            Side::Left,
            &pose,
            0.0,
            [&seeds[..], &[]],
            &mut out,
            SeedDescent::SkipKnownBasins,
        );
        let head = BlendedHead::new(
            [&geom, &geom],
            Side::Left,
            &RolledPose::of(&pose),
            [Some(0), None],
            0.0,
        )
        .unwrap();
        for q in &out[..n] {
            let Some(s) = q.samples else {
                continue;
            };
            let ua = q.point.wheel_y_m;
            assert!(out[..n].iter().any(|r| r.point.wheel_y_m == s.to_m));
            let slopes = s.slopes.expect("the samples on the head");
            for (k, &slope) in (1..BETWEEN_SAMPLES).zip(&slopes) {
                let u = ua + (s.to_m - ua) * k as f64 / BETWEEN_SAMPLES as f64;
                assert_eq!(
                    slope.to_bits(),
                    head.gap_derivatives(u).unwrap()[1].to_bits()
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 1, "a point with its samples to the next");
}
