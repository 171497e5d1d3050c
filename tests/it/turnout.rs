//! The 60E1-760-1:15 turnout (`scenarios/turnouts/60E1-760-1-15.json`):
//! its geometry against closed-form plan geometry, its sleepers, beam
//! sections and rail cross sections, contact on every rail head present,
//! and the errors of bad turnout files.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::Instant;

use trackdyn::contact::along_track::RailsAlongTrack;
use trackdyn::contact::fastsim::{FastsimGrid, TractionBound};
use trackdyn::contact::geometry::{RailPieceKind, Side, WheelsetDimensions};
use trackdyn::contact::hertz::{CombinedMaterial, NormalModel};
use trackdyn::contact::profile::s1002;
use trackdyn::contact::tangential::{FastsimEvaluation, FlexibilityModel, TangentialModel};
use trackdyn::contact::wheel_rail::{
    HertzCache, RailMotion, WheelForces, WheelRailModel, WheelsetMotion,
};
use trackdyn::sim::build::GAP_THRESHOLD_M;
use trackdyn::track::discrete::{LEFT, RIGHT};
use trackdyn::track::turnout::{Panel, TurnoutModel, TURNOUT_TABLE_GRID};

/// The paper's geometry (Lau & Hoff, Section 3.3): R 760 m, 1:15, gauge
/// 1435 mm; rail seats 0.7535 m from the centreline (paper_straight_track.json).
const R: f64 = 760.0;
const GAUGE: f64 = 1.435;
const SEAT: f64 = 0.7535;
/// Static wheel load of the Manchester Benchmark vehicle (README, weight share).
const WHEEL_LOAD_N: f64 = 54546.0;

fn file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/turnouts/60E1-760-1-15.json")
}

fn model() -> &'static TurnoutModel {
    static MODEL: OnceLock<TurnoutModel> = OnceLock::new();
    MODEL.get_or_init(|| TurnoutModel::load(&file()).unwrap())
}

fn contact() -> &'static WheelRailModel {
    static CONTACT: OnceLock<WheelRailModel> = OnceLock::new();
    CONTACT.get_or_init(|| {
        let start = Instant::now();
        let m = TurnoutModel::load(&file()).unwrap();
        let rails = m
            .contact(
                &s1002(),
                WheelsetDimensions::standard(0.46),
                TURNOUT_TABLE_GRID,
            )
            .unwrap();
        eprintln!(
            "turnout set-up (file, model, {} stations, {} contact tables): {:?}",
            rails.station_count(),
            rails.distinct_count(),
            start.elapsed()
        );
        wheel_rail(rails)
    })
}

/// The contact model `trackdyn run` builds (src/sim/build.rs), friction 0.4.
fn wheel_rail(rails: RailsAlongTrack) -> WheelRailModel {
    WheelRailModel {
        rails,
        material: CombinedMaterial::steel(),
        normal: NormalModel::Hertz,
        tangential: TangentialModel {
            friction: 0.4,
            bound: TractionBound::default(),
            flexibility: FlexibilityModel::Kalker,
            grid: FastsimGrid::strips(16, 16),
            evaluation: FastsimEvaluation::Direct,
        },
        gap_threshold_m: GAP_THRESHOLD_M,
        nominal_radius_m: 0.46,
    }
}

#[test]
fn the_crossing_point_and_the_turnout_angle_follow_from_r_760() {
    let m = model();
    let g = m.geometry;
    // TCP: the route's left gauge line (radius R + G/2 about the curve's
    // centre) meets the through route's right gauge line Y = −G/2:
    // (R + G/2) cos φ − R = −G/2, so cos φ = 1 − G / (R + G/2).
    let phi = (1.0 - GAUGE / (R + 0.5 * GAUGE)).acos();
    let x_tcp = R * phi;
    assert!((g.tcp_s_m - m.toe_s_m - x_tcp).abs() < 1e-6, "{g:?}");
    // About 47 m after the toe (the paper, Section 5: the crossing panel
    // starts at around 47 m).
    assert!((46.0..47.5).contains(&x_tcp), "{x_tcp}");
    assert!((g.tcp_angle_rad - phi).abs() < 1e-9);
    // There the local crossing angle is 1:16.3 ...
    assert!(
        (1.0 / phi.tan() - 16.26).abs() < 0.05,
        "1:{}",
        1.0 / phi.tan()
    );
    // ... and the curve reaches the turnout angle 1:15 at R atan(1/15):
    // the crossing lies in the curve.
    let alpha = (1.0f64 / 15.0).atan();
    assert!((g.exit_angle_rad.tan() - 1.0 / 15.0).abs() < 1e-12);
    assert!((g.curve_end_s_m - m.toe_s_m - R * alpha).abs() < 1e-9);
    assert!(g.curve_end_s_m > g.tcp_s_m);
    // A curve tangential at the toe cannot cross at 1:15: its offset at
    // that heading exceeds the gauge.
    assert!(R * (1.0 - alpha.cos()) > GAUGE);
    // The alignment: 60 m straight, the curve to the right, a straight to 120 m.
    let total: f64 = m.alignment.iter().map(|a| a.length_m.get()).sum();
    assert!((total - 120.0).abs() < 1e-9, "{total}");
    assert!((m.alignment[0].length_m.get() - 60.0).abs() < 1e-12);
    assert_eq!(m.alignment[1].radius_m.unwrap().get(), R);
    assert!((m.alignment[1].length_m.get() - R * alpha).abs() < 1e-9);
    assert_eq!(m.alignment.len(), 3);
}

#[test]
fn about_a_hundred_turnout_sleepers_two_hundred_in_all_numbered_by_panel() {
    let m = model();
    let sl = &m.sleepers;
    // About 200 sleepers over 120 m, about 100 in the turnout (docs/model.md).
    assert!((195..=205).contains(&sl.len()), "{}", sl.len());
    let turnout: Vec<_> = sl.iter().filter(|s| s.turnout_number > 0).collect();
    assert!((95..=105).contains(&turnout.len()), "{}", turnout.len());
    for (i, s) in sl.iter().enumerate() {
        assert_eq!(s.number, i + 1);
    }
    for (k, s) in turnout.iter().enumerate() {
        assert_eq!(s.turnout_number, k + 1);
        assert!(s.support.s_m > m.toe_s_m);
    }
    assert!(sl.last().unwrap().support.s_m < m.length_m);
    // The approach: plain sleepers every 0.6 m (Table 1) before the toe.
    let approach: Vec<_> = sl.iter().filter(|s| s.panel == Panel::Approach).collect();
    assert_eq!(approach.len(), 100);
    for w in approach.windows(2) {
        assert!((w[1].support.s_m - w[0].support.s_m - 0.6).abs() < 1e-9);
        assert_eq!(w[0].turnout_number, 0);
        assert_eq!(w[0].support.sleeper_mass_kg, 380.0);
    }
    // Panels in order, and the paper's numbers (Figures 10 and 12): switch
    // panel sleepers 1-20, crossing panel from 70, ordinary sleepers from 93.
    let panel_of = |n: usize| turnout[n - 1].panel;
    assert_eq!(panel_of(1), Panel::Switch);
    assert_eq!(panel_of(20), Panel::Switch);
    assert_eq!(panel_of(21), Panel::Closure);
    assert_eq!(panel_of(69), Panel::Closure);
    assert_eq!(panel_of(70), Panel::Crossing);
    assert_eq!(panel_of(92), Panel::Crossing);
    assert_eq!(panel_of(93), Panel::Exit);
    assert!(sl.windows(2).all(|w| w[0].panel <= w[1].panel));
    // The TCP lies in the crossing panel.
    let tcp = m.geometry.tcp_s_m;
    let near = sl
        .iter()
        .min_by(|a, b| {
            (a.support.s_m - tcp)
                .abs()
                .total_cmp(&(b.support.s_m - tcp).abs())
        })
        .unwrap();
    assert_eq!(near.panel, Panel::Crossing);
}

#[test]
fn rail_seats_are_where_the_diverging_rails_cross_each_bearer() {
    let m = model();
    let mut previous_mid = f64::INFINITY;
    for s in m.sleepers.iter().filter(|s| s.turnout_number > 0) {
        let x = s.support.s_m - m.toe_s_m;
        let [yl, yr] = s.support.rail_seat_y_m;
        if s.panel == Panel::Exit {
            // Ordinary sleepers across the diverging route.
            assert_eq!([yl, yr], [SEAT, -SEAT]);
            continue;
        }
        // The bearer is perpendicular to the through route at X = R sin(x/R)
        // (x on the curve); a rail at offset e from the route's centreline
        // (radius R + e) crosses it at Y = −R + sqrt((R + e)² − X²), the
        // route's offset to the right of the through route. After the
        // curve's end (heading α) the rails run straight on.
        let alpha = (1.0f64 / 15.0).atan();
        let curve = R * alpha;
        let xt = if x <= curve {
            R * (x / R).sin()
        } else {
            R * alpha.sin() + (x - curve) * alpha.cos()
        };
        let y_at = |e: f64| {
            if xt <= (R + e) * alpha.sin() {
                -R + ((R + e).powi(2) - xt * xt).sqrt()
            } else {
                let d = (xt - (R + e) * alpha.sin()) / alpha.cos();
                -R + (R + e) * alpha.cos() - d * alpha.sin()
            }
        };
        let (y_left, y_right) = (y_at(SEAT), y_at(-SEAT));
        // The bearer is centred between the outer rails: the through route's
        // left rail (Y = +0.7535) and the diverging route's right rail.
        let centre = 0.5 * (SEAT + y_right);
        assert!(
            (yl - (y_left - centre)).abs() < 1e-6,
            "sleeper {}: {yl} {}",
            s.number,
            y_left - centre
        );
        assert!(
            (yr - (y_right - centre)).abs() < 1e-6,
            "sleeper {}",
            s.number
        );
        // Relative to the sleeper the rails move rightwards, by half the
        // route's offset (the offset of its left rail from the through
        // route's; the bearer grows to the right with it).
        let offset = SEAT - y_left;
        let mid = 0.5 * (yl + yr);
        assert!((mid + 0.5 * offset).abs() < 1e-6, "sleeper {}", s.number);
        assert!(mid <= previous_mid + 1e-12, "sleeper {}", s.number);
        previous_mid = mid;
        // The outer ballast springs lie 350 mm from the bearer's ends (the
        // paper, Section 3.2) and the seats within the bearer.
        let half = 0.5 * s.support.sleeper_length_m;
        assert!((s.support.ballast[0].y_m - (half - 0.35)).abs() < 1e-12);
        assert!(yl < half && yr > -half);
        // At least the plain overhang less half a length step (rounding).
        assert!(half - yl.abs().max(yr.abs()) >= 0.5465 - 0.05 - 1e-9);
    }
    // At the crossing the rails have moved a gauge and more to the right.
    let last = m
        .sleepers
        .iter()
        .rfind(|s| s.panel == Panel::Crossing)
        .unwrap();
    assert!(last.support.rail_seat_y_m[LEFT] < 0.0);
    assert!(last.support.rail_seat_y_m[RIGHT] < -1.5);
}

#[test]
fn bearers_grow_in_length_mass_and_inertia_towards_the_crossing() {
    let m = model();
    let bearers: Vec<_> = m
        .sleepers
        .iter()
        .filter(|s| s.turnout_number > 0 && s.panel != Panel::Exit)
        .collect();
    let first = bearers[0];
    // At the toe a bearer is a plain sleeper (2.6 m, 380 kg, Table 1).
    assert!((first.support.sleeper_length_m - 2.6).abs() < 1e-9);
    assert!((first.support.sleeper_mass_kg - 380.0).abs() < 0.1);
    for w in bearers.windows(2) {
        let (a, b) = (&w[0].support, &w[1].support);
        assert!(b.sleeper_length_m >= a.sleeper_length_m);
        assert!(b.sleeper_mass_kg >= a.sleeper_mass_kg);
        assert!(b.sleeper_roll_inertia_kg_m2 >= a.sleeper_roll_inertia_kg_m2);
    }
    let last = bearers.last().unwrap();
    // The crossing's bearers carry both tracks: over 4 m.
    assert!(last.support.sleeper_length_m > 4.0, "{:?}", last.support);
    assert!(last.support.sleeper_mass_kg > 1.5 * 380.0);
    // Mass per length of the plain sleeper (380 kg / 2.6 m), inertia as a bar.
    let ratio = last.support.sleeper_length_m / 2.6;
    assert!((last.support.sleeper_mass_kg - 146.15 * last.support.sleeper_length_m).abs() < 1e-9);
    assert!(
        (last.support.sleeper_roll_inertia_kg_m2 - 155.09 * ratio.powi(3) * (146.15 * 2.6 / 380.0))
            .abs()
            < 1e-6
    );
    // Rail masses carry half of each adjacent bay at the bay's mass per
    // length: 60 kg/m (Table 1) but on the crossing's left rail, 180 kg/m
    // (the turnout file: three 60E1 sections side by side), so 36 kg and
    // 108 kg at 0.6 m spacing.
    let (mut plain, mut crossing) = (0, 0);
    for (i, s) in m
        .sleepers
        .iter()
        .enumerate()
        .skip(1)
        .take(m.sleepers.len() - 2)
    {
        let bay = |a: usize, b: usize| m.sleepers[b].support.s_m - m.sleepers[a].support.s_m;
        for rail in [LEFT, RIGHT] {
            let want = 0.5 * bay(i - 1, i) * m.elements[i - 1].mass_per_length_kg_per_m[rail]
                + 0.5 * bay(i, i + 1) * m.elements[i].mass_per_length_kg_per_m[rail];
            assert!((s.support.rail_mass_kg[rail] - want).abs() < 1e-9, "{s:?}");
        }
        let left = s.support.rail_mass_kg[LEFT];
        if (left - 36.0).abs() < 0.1 {
            plain += 1;
        } else if (left - 108.0).abs() < 0.5 {
            crossing += 1;
            assert!((s.support.rail_pitch_inertia_kg_m2[LEFT] / 1.25 - left / 36.0).abs() < 0.02);
        }
    }
    assert!(
        plain > 150 && crossing > 15,
        "{plain} plain, {crossing} crossing rail masses"
    );
}

#[test]
fn beam_sections_are_stiffer_in_the_crossing_and_have_lateral_stiffness() {
    let m = model();
    assert_eq!(m.elements.len(), m.sleepers.len() - 1);
    let by_name = |name: &str| m.sections.iter().find(|s| s.name == name).unwrap();
    let (switch, closure, crossing) = (
        by_name("switch panel"),
        by_name("closure panel"),
        by_name("crossing panel"),
    );
    let approach = by_name("approach");
    // Table 1's 6.11e6 N m² and 60E1's lateral 512 cm⁴ at 210 GPa (EN 13674-1).
    assert_eq!(approach.bending.vertical_n_m2, [6.11e6; 2]);
    assert!((approach.bending.lateral_n_m2[LEFT] - 210e9 * 512e-8).abs() < 1.0);
    assert_eq!(closure.bending.vertical_n_m2, [6.11e6; 2]);
    // Crossing stiffer than the closure rails, the switch rail less stiff
    // (the paper, Section 5, Figure 10).
    assert!(crossing.bending.vertical_n_m2[LEFT] > 2.0 * closure.bending.vertical_n_m2[LEFT]);
    assert!(crossing.bending.lateral_n_m2[LEFT] > closure.bending.lateral_n_m2[LEFT]);
    assert!(switch.bending.vertical_n_m2[LEFT] < closure.bending.vertical_n_m2[LEFT]);
    // The sections tile the elements in order; the crossing panel holds the TCP.
    let mut next = 0;
    for sec in &m.sections {
        assert_eq!(sec.first_element, next);
        next = sec.last_element + 1;
        for e in &m.elements[sec.first_element..=sec.last_element] {
            assert_eq!(*e, sec.bending);
        }
    }
    assert_eq!(next, m.elements.len());
    assert!(crossing.s_start_m < m.geometry.tcp_s_m && m.geometry.tcp_s_m < crossing.s_end_m);
    // The discrete track takes the model.
    let track = m.discrete_track().unwrap();
    assert_eq!(track.sleeper_count(), m.sleepers.len());
    for s in &m.sleepers {
        assert!(s.lateral.ballast.stiffness_n_per_m > 0.0);
        assert!(s.lateral.railpad[RIGHT].stiffness_n_per_m > 0.0);
    }
}

#[test]
fn about_thirty_rail_cross_sections_with_the_pieces_of_each_panel() {
    let m = model();
    let st = &m.stations;
    // The paper, Section 3.3: 30 rail cross sections along the turnout;
    // here 61, closer where a wheel changes rails (every 5 cm through the
    // crossing's transfer, where the peak wheel load then changes by 3 %
    // when the spacing halves; the turnout file's notes).
    assert!((25..=70).contains(&st.len()), "{}", st.len());
    assert!(st.windows(2).all(|w| w[1].s_m > w[0].s_m));
    let kinds =
        |k: usize| -> Vec<RailPieceKind> { st[k].left.pieces.iter().map(|p| p.kind).collect() };
    let at = |s: f64| st.iter().position(|x| (x.s_m - s).abs() < 1e-6).unwrap();
    // Switch panel: stock and switch rail under the left wheel.
    let k = at(m.toe_s_m + 4.5);
    assert_eq!(kinds(k), vec![RailPieceKind::Stock, RailPieceKind::Switch]);
    // The right side of the turnout is plain (uninclined) rail.
    assert_eq!(st[k].right.pieces.len(), 1);
    assert_eq!(st[k].right.pieces[0].kind, RailPieceKind::Plain);
    // Crossing: wing rail and nose after the TCP.
    let after = st
        .iter()
        .position(|x| x.s_m > m.geometry.tcp_s_m + 1.0)
        .unwrap();
    assert_eq!(kinds(after), vec![RailPieceKind::Wing, RailPieceKind::Nose]);
    // Stations with the same rails share one contact table.
    let rails = &contact().rails;
    assert!(rails.distinct_count() < rails.station_count());
    let plain: Vec<_> = st
        .iter()
        .enumerate()
        .filter(|(_, x)| x.key_left == "plain none" && x.key_right == "plain none")
        .map(|(i, _)| rails.station_contact_index(i))
        .collect();
    assert!(plain.len() >= 2 && plain.iter().all(|&k| k == plain[0]));
}

/// The left wheel of a wheelset centred on the route at `s_m`, pressed down
/// until it carries `load_n`: its forces and the axle's vertical position.
fn left_wheel_under_load(s_m: f64, load_n: f64) -> (WheelForces, f64) {
    let model = contact();
    let mut cache = HertzCache::default();
    let mut q = |z: f64| {
        let motion = WheelsetMotion {
            z_m: z,
            ..WheelsetMotion::default()
        };
        model
            .wheel_forces(
                Side::Left,
                s_m,
                &motion,
                &RailMotion::default(),
                22.2,
                0.0,
                &mut cache,
                None,
            )
            .unwrap()
    };
    let (mut hi, mut lo) = (0.005, -0.03);
    for _ in 0..60 {
        let mid = 0.5 * (hi + lo);
        if q(mid).vertical_force_n() > load_n {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let z = 0.5 * (hi + lo);
    (q(z), z)
}

fn share(w: &WheelForces, kind: RailPieceKind) -> f64 {
    let total: f64 = w.points[..w.count].iter().map(|p| p.normal_force_n).sum();
    w.points[..w.count]
        .iter()
        .filter(|p| p.rail_piece_kind == kind)
        .map(|p| p.normal_force_n)
        .sum::<f64>()
        / total
}

#[test]
fn in_the_switch_the_wheel_runs_on_the_stock_rail_then_on_the_switch_rail() {
    let m = model();
    // Near the toe the switch rail's head is narrow and low: the stock rail
    // carries the wheel.
    for x in [0.5, 2.0, 4.0] {
        let (w, _) = left_wheel_under_load(m.toe_s_m + x, WHEEL_LOAD_N);
        assert!((w.vertical_force_n() - WHEEL_LOAD_N).abs() < 1.0);
        assert!(
            share(&w, RailPieceKind::Stock) > 0.99,
            "x = {x}: {:?}",
            &w.points[..w.count]
        );
    }
    // Where its head is fully grown it carries the wheel alone.
    for x in [11.0, 13.0] {
        let (w, _) = left_wheel_under_load(m.toe_s_m + x, WHEEL_LOAD_N);
        assert!(
            share(&w, RailPieceKind::Switch) > 0.99,
            "x = {x}: {:?}",
            &w.points[..w.count]
        );
    }
    // In between the load changes from one to the other, shared over a
    // short length, the axle rising continuously onto the switch rail.
    let steps = along(m.toe_s_m + 6.0, m.toe_s_m + 10.0, RailPieceKind::Switch);
    check_transfer(&steps, RailPieceKind::Stock, RailPieceKind::Switch, 2.0);
    // The right wheel stays on its plain rail.
    let model_right = contact();
    let w = model_right
        .wheel_forces(
            Side::Right,
            m.toe_s_m + 8.0,
            &WheelsetMotion {
                z_m: -2e-4,
                ..WheelsetMotion::default()
            },
            &RailMotion::default(),
            22.2,
            0.0,
            &mut HertzCache::default(),
            None,
        )
        .unwrap();
    assert!(
        w.count > 0
            && w.points[..w.count]
                .iter()
                .all(|p| p.rail_piece_kind == RailPieceKind::Plain)
    );
}

#[test]
fn in_the_crossing_the_wheel_changes_from_the_wing_rail_to_the_nose_over_a_short_length() {
    let m = model();
    let tcp = m.geometry.tcp_s_m;
    let steps = along(tcp - 0.5, tcp + 2.5, RailPieceKind::Nose);
    check_transfer(&steps, RailPieceKind::Wing, RailPieceKind::Nose, 1.0);
}

/// The largest departure of the axle's height from `level` along `steps`
/// and the largest change between two neighbouring steps (5 mm) [m].
fn departure_and_step(steps: &[(f64, f64, f64, RailPieceKind)], level: f64) -> (f64, f64) {
    let departure = steps
        .iter()
        .map(|s| (s.2 - level).abs())
        .fold(0.0, f64::max);
    let step = steps
        .windows(2)
        .map(|w| (w[1].2 - w[0].2).abs())
        .fold(0.0, f64::max);
    (departure, step)
}

#[test]
fn on_the_raised_wing_rail_the_design_wheel_rolls_level_onto_the_nose() {
    // The turnout file raises the wing rail by the centred S1002 wheel's
    // loss of height on it (its contact moves out to smaller radii as the
    // wing rail leaves the route at 1:16): that wheel, carrying the static
    // load, keeps its plain-rail height within 0.1 mm from before the
    // knuckle to the nose (here within some 0.03 mm; unraised, it dips by
    // 2.8 mm, the turnout file's notes), without a step.
    let m = model();
    let tcp = m.geometry.tcp_s_m;
    let steps = along(tcp - 0.8, tcp + 1.0, RailPieceKind::Nose);
    let (departure, step) = departure_and_step(&steps, steps[0].2);
    eprintln!("crossing: axle height departs by {departure:.2e} m, steps by {step:.2e} m in 5 mm");
    assert!(departure < 1e-4 && step < 2e-5, "{departure} m, {step} m");
    assert_eq!(steps.last().unwrap().3, RailPieceKind::Nose);
}

#[test]
fn the_planed_switch_rail_lifts_the_design_wheel_off_the_stock_rail_gently() {
    // The centred wheel sinks a little on the stock rail as it leaves the
    // route (its contact moves to smaller radii), then the switch rail,
    // planed on a slope and rounded where it reaches the running level,
    // lifts it back by about a millimetre over a metre: the axle's height
    // changes by less than 0.02 mm in 5 mm (a slope below 4 mm/m) and ends
    // at the plain rail's height.
    let m = model();
    let steps = along(m.toe_s_m + 6.0, m.toe_s_m + 10.0, RailPieceKind::Switch);
    let (_, plain_z) = left_wheel_under_load(m.toe_s_m + 20.0, WHEEL_LOAD_N);
    let (_, step) = departure_and_step(&steps, plain_z);
    let end = steps.last().unwrap();
    eprintln!(
        "switch: axle height steps by {step:.2e} m in 5 mm, ends at {:.2e} m against {plain_z:.2e} m",
        end.2
    );
    assert!(step < 2e-5, "{step} m");
    assert!(
        (end.2 - plain_z).abs() < 1e-6,
        "{} m, plain {plain_z} m",
        end.2
    );
}

/// Along `from..to` every 5 mm: the position, the share of `kind` in the
/// left wheel's load, the axle's height and the piece carrying most.
fn along(from: f64, to: f64, kind: RailPieceKind) -> Vec<(f64, f64, f64, RailPieceKind)> {
    let n = ((to - from) / 0.005).round() as usize;
    (0..=n)
        .map(|k| {
            let s = from + 0.005 * k as f64;
            let (w, z) = left_wheel_under_load(s, WHEEL_LOAD_N);
            let main = w.points[..w.count]
                .iter()
                .max_by(|a, b| a.normal_force_n.total_cmp(&b.normal_force_n))
                .unwrap()
                .rail_piece_kind;
            (s, share(&w, kind), z, main)
        })
        .collect()
}

/// The load goes from rail piece `from` to `to` once, shared between them
/// over a short length (less than `max_shared_m`), the axle's height
/// continuous and no steeper than the rails' geometry (between cross
/// sections the rail surfaces are interpolated: the nose rises at about
/// 13–20 mm/m, so at most 0.2 mm in 5 mm) and its dip at most millimetres.
fn check_transfer(
    steps: &[(f64, f64, f64, RailPieceKind)],
    from: RailPieceKind,
    to: RailPieceKind,
    max_shared_m: f64,
) {
    let report: Vec<String> = steps
        .iter()
        .step_by(10)
        .map(|(s, f, z, main)| format!("{s:.2} m: share {f:.3} axle {:.3} mm {main:?}", z * 1e3))
        .collect();
    eprintln!("{from:?} to {to:?}:\n{}", report.join("\n"));
    let first = steps.first().unwrap();
    let last = steps.last().unwrap();
    assert!(first.1 < 0.01 && first.3 == from, "{first:?}");
    assert!(last.1 > 0.99 && last.3 == to, "{last:?}");
    let changes = steps.windows(2).filter(|w| w[0].3 != w[1].3).count();
    assert_eq!(changes, 1, "{report:?}");
    // The share passes through every value between 0 and 1 (the forces are
    // blended continuously in s): bisection finds where it is 5 % and 95 %.
    let k = steps.iter().position(|st| st.1 > 0.95).unwrap();
    let j = steps[..k].iter().rposition(|st| st.1 < 0.05).unwrap();
    let at = |target: f64| {
        let (mut a, mut b) = (steps[j].0, steps[k].0);
        for _ in 0..50 {
            let mid = 0.5 * (a + b);
            let (w, _) = left_wheel_under_load(mid, WHEEL_LOAD_N);
            if share(&w, to) < target {
                a = mid;
            } else {
                b = mid;
            }
        }
        let (w, _) = left_wheel_under_load(0.5 * (a + b), WHEEL_LOAD_N);
        (0.5 * (a + b), share(&w, to))
    };
    let (s5, f5) = at(0.05);
    let (s95, f95) = at(0.95);
    let (s50, f50) = at(0.5);
    eprintln!("{to:?} carries 5 % at {s5:.4} m, 50 % at {s50:.4} m, 95 % at {s95:.4} m");
    for (f, target) in [(f5, 0.05), (f50, 0.5), (f95, 0.95)] {
        assert!(
            (f - target).abs() < 0.02,
            "share {f} where {target} was sought"
        );
    }
    let length = s95 - s5;
    assert!(
        length > 0.0 && length < max_shared_m,
        "shared over {length} m"
    );
    let worst_step = steps
        .windows(2)
        .map(|w| (w[1].2 - w[0].2).abs())
        .fold(0.0, f64::max);
    eprintln!("largest step of the axle height in 5 mm: {worst_step} m");
    assert!(worst_step < 2e-4, "axle height step {worst_step} m");
    let dip = steps.iter().map(|s| first.2 - s.2).fold(0.0, f64::max);
    assert!(dip < 0.004, "dip {dip} m");
}

fn write_bad(name: &str, edit: impl Fn(&mut serde_json::Value)) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(file()).unwrap()).unwrap();
    edit(&mut v);
    let path = dir.path().join(name);
    std::fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    (dir, path)
}

#[test]
fn bad_turnout_files_give_one_line_naming_the_file_and_the_field() {
    let (_d, p) = write_bad("unknown.json", |v| {
        v["bearers"]["colour"] = "grey".into();
    });
    let e = TurnoutModel::load(&p).unwrap_err().message;
    assert!(
        e.contains("unknown.json") && e.contains("bearers") && e.contains("colour"),
        "{e}"
    );
    assert!(!e.contains('\n'));

    let (_d, p) = write_bad("negative.json", |v| {
        v["geometry"]["radius_m"] = (-760.0).into();
    });
    let e = TurnoutModel::load(&p).unwrap_err().message;
    assert!(
        e.contains("negative.json") && e.contains("geometry.radius_m = -760: must be > 0"),
        "{e}"
    );

    let (_d, p) = write_bad("section.json", |v| {
        v["sections"][1]["from_m"] = 13.0.into();
    });
    let e = TurnoutModel::load(&p).unwrap_err().message;
    assert!(
        e.contains("section.json") && e.contains("sections[1].from_m = 13"),
        "{e}"
    );

    let (_d, p) = write_bad("missing_field.json", |v| {
        v["crossing"].as_object_mut().unwrap().remove("wing_drop_m");
    });
    let e = TurnoutModel::load(&p).unwrap_err().message;
    assert!(e.contains("crossing") && e.contains("wing_drop_m"), "{e}");

    let missing = Path::new("scenarios/turnouts/no-such-turnout.json");
    let e = TurnoutModel::load(missing).unwrap_err().message;
    assert!(
        e.contains("no-such-turnout.json") && e.contains("cannot read"),
        "{e}"
    );
}

#[test]
fn the_schema_file_is_the_codes_and_the_turnout_file_conforms() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let stored = std::fs::read_to_string(root.join("schemas/turnout.schema.json")).unwrap();
    assert_eq!(
        stored,
        trackdyn::scenario::turnout::json_schema_text(),
        "schemas/turnout.schema.json is stale"
    );
    let schema: serde_json::Value = serde_json::from_str(&stored).unwrap();
    let validator = jsonschema::validator_for(&schema).unwrap();
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(file()).unwrap()).unwrap();
    assert!(validator.is_valid(&doc));
    let mut bad = doc.clone();
    bad["geometry"]["radius_m"] = (-1.0).into();
    assert!(!validator.is_valid(&bad));
}

#[test]
fn both_wheels_find_contact_all_along_the_model() {
    // Every half metre from the approach's inclined rail to the model's end,
    // across the lateral range of flange contact and rolled both ways, each
    // wheel pressed down to the static wheel load: the contact is evaluated
    // (no Hertz failure on the cut heads' edges), within the table, and the
    // wheel finds a rail head.
    let m = model();
    let model = contact();
    let mut cache = HertzCache::default();
    let mut s = m.toe_s_m - 8.0;
    while s < m.length_m - 1.0 {
        for (y, roll) in [-0.008, -0.004, 0.0, 0.004, 0.008]
            .into_iter()
            .flat_map(|y| [(y, -0.01), (y, 0.0), (y, 0.01)])
        {
            for side in [Side::Left, Side::Right] {
                let mut q = |z: f64| {
                    let motion = WheelsetMotion {
                        y_m: y,
                        z_m: z,
                        roll_rad: roll,
                        ..WheelsetMotion::default()
                    };
                    model
                        .wheel_forces(
                            side,
                            s,
                            &motion,
                            &RailMotion::default(),
                            22.2,
                            0.0,
                            &mut cache,
                            None,
                        )
                        .unwrap_or_else(|e| {
                            panic!("s = {s}, y = {y}, roll = {roll}, {side:?}: {e}")
                        })
                };
                // A roll of 10 mrad moves a wheel up or down by 7.5 mm.
                let (mut hi, mut lo) = (0.02, -0.03);
                for _ in 0..40 {
                    let mid = 0.5 * (hi + lo);
                    if q(mid).vertical_force_n() > WHEEL_LOAD_N {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let w = q(0.5 * (hi + lo));
                assert!(
                    (w.vertical_force_n() - WHEEL_LOAD_N).abs() < 0.01 * WHEEL_LOAD_N,
                    "s = {s}, y = {y}, roll = {roll}, {side:?}: {w:?}"
                );
                assert!(!w.out_of_table, "s = {s}, y = {y}, roll = {roll}, {side:?}");
            }
        }
        s += 0.5;
    }
}

/// Issue 21: the turnout's contact search leaves out a seed whose way
/// downhill leads into the basin of a minimum another seed of its head
/// found (`along_track::seed_search`: `g'` sampled at most 0.25 mm apart
/// on the way, every sample pointing downhill to that minimum). It must
/// find every point that can carry load the search descending every seed
/// finds: here on both wheels over the turnout's stations every 0.25 m (on
/// and between them), the wheelset's lateral displacement from -8 to 8 mm
/// by 0.5 mm and its roll at 0, ±3 and ±8 mrad, every point of that search
/// within `GAP_THRESHOLD_M` of the wheel's smallest gap (the candidates
/// for contact) is found, the same minimum (within 1 µm, the minima's
/// tolerance, its gap within 1e-12 m), and no other. The one exception
/// allowed: a twin minimum closer to a found one than the descent's step
/// (0.25 mm), which the search descending every seed does not resolve
/// either: measured on 2026-12-18, at s = 57.75 m, lateral ±8 mm, roll ∓8
/// mrad, two flange minima 21 µm apart, 47 nm apart in depth, which that
/// search found only because two seeds' Newton steps crossed, each landing
/// on the twin beyond the other's; the only such cases (the left wheel
/// and, mirrored, the right) among the 76,560 searches. A point missed a millimetre or more from every point found
/// (a newborn flange or tread lobe) fails.
#[test]
fn the_seeds_walk_into_known_minima_loses_no_point() {
    use trackdyn::contact::along_track::{Blend, BlendedPoint, SeedDescent, MAX_BLENDED_POINTS};
    use trackdyn::contact::geometry::{
        ContactPoint, RailDisplacement, WheelsetPose, SEED_CAPACITY,
    };
    let rails = &contact().rails;
    let st = rails.stations_s_m();
    let (first, last) = (st[0] - 0.5, st[st.len() - 1] + 0.5);
    let (mut calls, mut points, mut shared_heads, mut twins) = (0usize, 0usize, 0usize, 0usize);
    let mut s_m = first;
    while s_m <= last {
        let (a, b, w) = match rails.at(s_m) {
            Blend::One(k) => (k, k, 0.0),
            Blend::Two(a, b, w) => (a, b, w),
        };
        for side in [Side::Left, Side::Right] {
            for i in -16..=16 {
                for roll_mrad in [-8.0, -3.0, 0.0, 3.0, 8.0] {
                    let pose = WheelsetPose {
                        lateral_m: 0.0005 * f64::from(i),
                        vertical_m: 0.0,
                        roll_rad: 1e-3 * roll_mrad,
                    };
                    let rail = RailDisplacement::default();
                    let mut seeds_a = [ContactPoint::default(); SEED_CAPACITY];
                    let mut seeds_b = [ContactPoint::default(); SEED_CAPACITY];
                    let (na, _) = rails
                        .contact(a)
                        .table
                        .seeds(side, &pose, &rail, &mut seeds_a);
                    let (nb, _) = if b != a {
                        rails
                            .contact(b)
                            .table
                            .seeds(side, &pose, &rail, &mut seeds_b)
                    } else {
                        (0, false)
                    };
                    let seeds = [&seeds_a[..na], &seeds_b[..nb]];
                    let mut new = [BlendedPoint::default(); MAX_BLENDED_POINTS];
                    let mut all = [BlendedPoint::default(); MAX_BLENDED_POINTS];
                    let (walked, every) = (SeedDescent::SkipKnownBasins, SeedDescent::Every);
                    let n = rails.blend_points(a, b, w, side, &pose, 0.0, seeds, &mut new, walked);
                    let m = rails.blend_points(a, b, w, side, &pose, 0.0, seeds, &mut all, every);
                    let (new, all) = (&new[..n], &all[..m]);
                    let at = format!(
                        "s {s_m:.2} m, {side:?}, lateral {:.1} mm, roll {roll_mrad} mrad",
                        0.5 * f64::from(i)
                    );
                    let smallest = all.iter().map(|q| q.gap_m).fold(f64::INFINITY, f64::min);
                    let same = |p: &BlendedPoint, q: &BlendedPoint| {
                        p.pieces == q.pieces && (p.point.wheel_y_m - q.point.wheel_y_m).abs() < 1e-6
                    };
                    for q in all.iter().filter(|q| q.gap_m <= smallest + GAP_THRESHOLD_M) {
                        if let Some(p) = new.iter().find(|p| same(p, q)) {
                            assert!(
                                (p.gap_m - q.gap_m).abs() < 1e-10,
                                "{at}: {:?} {:?}",
                                (p.gap_m, p.point.wheel_y_m),
                                (q.gap_m, q.point.wheel_y_m)
                            );
                            continue;
                        }
                        let twin = new.iter().any(|p| {
                            p.pieces == q.pieces
                                && (p.point.wheel_y_m - q.point.wheel_y_m).abs() < 2.5e-4
                                && (p.gap_m - q.gap_m).abs() < 1e-6
                        });
                        assert!(
                            twin,
                            "{at}: the point at {:.4} mm (gap {:.4} mm) missed; found {:?}",
                            q.point.wheel_y_m * 1e3,
                            q.gap_m * 1e3,
                            new.iter()
                                .map(|p| (p.pieces, p.point.wheel_y_m, p.gap_m))
                                .collect::<Vec<_>>()
                        );
                        twins += 1;
                    }
                    for p in new {
                        assert!(
                            all.iter().any(|q| same(p, q)),
                            "{at}: {p:?} is no point of every seed's search"
                        );
                    }
                    calls += 1;
                    points += m;
                    shared_heads += all
                        .windows(2)
                        .filter(|x| x[0].pieces == x[1].pieces)
                        .count();
                }
            }
        }
        s_m += 0.25;
    }
    eprintln!(
        "{calls} searches, {points} points, {shared_heads} pairs of points on one head, {twins} twins within the step"
    );
    // Searches with several points on one head (where seeds fall into a
    // basin another seed descended) are there to be checked.
    assert!(
        calls > 70_000 && shared_heads > 3_000,
        "{calls} {shared_heads}"
    );
    assert!(twins <= 4, "{twins} twins within the step unresolved");
}
