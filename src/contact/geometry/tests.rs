//! The contact search and its table against hand values and each other.

use super::*;
use crate::contact::profile::{rail_60e1, s1002};

fn s1002_on_60e1() -> ContactGeometry {
    let rail = rail_60e1().inclined((1.0f64 / 40.0).atan());
    ContactGeometry::plain_track(
        s1002(),
        rail,
        STANDARD_GAUGE_M,
        WheelsetDimensions::standard(0.46),
    )
}

#[test]
fn centred_wheelset_is_symmetric() {
    let g = s1002_on_60e1();
    let k = g.kinematic(0.0, 0.0).unwrap();
    assert!(k.roll_rad.abs() < 1e-9, "roll {}", k.roll_rad);
    let (l, r) = (k.left.main().unwrap(), k.right.main().unwrap());
    assert!((l.track_y_m + r.track_y_m).abs() < 1e-7);
    assert!((l.contact_angle_rad - r.contact_angle_rad).abs() < 1e-7);
    assert!(k.rolling_radius_difference_m().abs() < 1e-9);
}

#[test]
fn mirrored_displacement_mirrors_contact() {
    let g = s1002_on_60e1();
    let a = g.kinematic(0.004, 0.0).unwrap();
    let b = g.kinematic(-0.004, 0.0).unwrap();
    assert!((a.roll_rad + b.roll_rad).abs() < 1e-8);
    assert!((a.rolling_radius_difference_m() + b.rolling_radius_difference_m()).abs() < 1e-8);
    // Moving left puts the left wheel on a larger radius.
    assert!(a.rolling_radius_difference_m() > 0.0);
    let (al, br) = (a.left.main().unwrap(), b.right.main().unwrap());
    assert!((al.wheel_y_m - br.wheel_y_m).abs() < 1e-6);
    assert!((al.contact_angle_rad - br.contact_angle_rad).abs() < 1e-6);
}

#[test]
fn table_lookup_matches_direct_search() {
    let g = s1002_on_60e1();
    let grid = TableGrid {
        lateral_min_m: -0.0075,
        lateral_max_m: 0.0075,
        ..TableGrid::default()
    };
    let t = g.table(grid).unwrap();
    let rail = RailDisplacement {
        lateral_m: 0.0002,
        vertical_m: -2e-5,
    };
    // Off-grid poses on the tread and close to the flange-root jump
    // (about 5 mm).
    // Off-grid poses across the table, through the tread–flange-root and
    // flange jumps: the kinematic pose pressed 30 µm down and rolled by
    // 10 µrad, penetrations as an elastic contact sees them.
    let sweep: Vec<WheelsetPose> = (-19..=19)
        .map(|k| {
            let y = k as f64 * 3.7e-4 + 1.3e-5;
            let kin = g.kinematic(y - rail.lateral_m, 0.0).unwrap();
            WheelsetPose {
                lateral_m: y,
                vertical_m: kin.vertical_m + rail.vertical_m - 3e-5,
                roll_rad: kin.roll_rad + 1e-5,
            }
        })
        .collect();
    let mut worst = [[0.0f64; 4]; 2];
    for (pose, side) in sweep
        .iter()
        .flat_map(|&pose| [(pose, Side::Left), (pose, Side::Right)])
    {
        let a = t.lookup(side, &pose, &rail, 1e-4);
        let b = g.wheel_contacts(side, pose, rail, 1e-4);
        assert!(!a.out_of_table);
        assert_eq!(
            a.points().len(),
            b.points().len(),
            "{:?} {:?}",
            a.points(),
            b.points()
        );
        for (pa, pb) in a.points().iter().zip(b.points()) {
            let ctx = format!("{side:?} {pose:?}: table {pa:?} direct {pb:?}");
            let err = [
                (pa.vertical_gap_m - pb.vertical_gap_m).abs(),
                (pa.rolling_radius_m - pb.rolling_radius_m).abs(),
                (pa.track_y_m - pb.track_y_m).abs(),
                (pa.contact_angle_rad - pb.contact_angle_rad).abs(),
            ];
            // Where the flange root (concave, R ≈ 16 mm) meets the R13
            // gauge corner (0.2 < δ < 0.8 rad, lateral 5–6.3 mm) the
            // contact is nearly conformal and the rigid point slides
            // several mm per mm of motion: a 0.1 mm grid cannot follow
            // it, and the bounds there are the measured errors with a
            // margin (this test prints them). Elsewhere: interpolation
            // error O(h²) of a smooth function.
            let conformal = (0.2..0.8).contains(&pb.contact_angle_rad);
            let zone = conformal as usize;
            for (w, e) in worst[zone].iter_mut().zip(err) {
                *w = w.max(e);
            }
            let tol = if conformal {
                [3e-6, 4e-4, 1e-3, 0.06]
            } else {
                [0.3e-6, 2e-5, 2e-4, 2e-3]
            };
            for q in 0..4 {
                assert!(
                    err[q] < tol[q],
                    "quantity {q} (gap, radius, position, angle), {ctx}"
                );
            }
        }
    }
    println!("table vs direct, largest errors (gap m, rolling radius m, position m, angle rad): tread and flange {:?}, flange root {:?}", worst[0], worst[1]);
}

#[test]
fn bad_table_grids_are_input_errors() {
    let g = s1002_on_60e1();
    for grid in [
        TableGrid {
            lateral_step_m: 0.0,
            ..TableGrid::default()
        },
        TableGrid {
            lateral_min_m: 0.01,
            lateral_max_m: -0.01,
            ..TableGrid::default()
        },
        TableGrid {
            roll_step_rad: f64::NAN,
            ..TableGrid::default()
        },
        TableGrid {
            lateral_step_m: 1e-9,
            ..TableGrid::default()
        },
    ] {
        assert!(g.table(grid).is_err(), "{grid:?}");
    }
}

#[test]
fn two_rail_pieces_give_two_points() {
    // A second, lower rail head 30 mm further out (as a wing rail beside a
    // crossing nose; the heads overlap, which is not physical but
    // exercises the search over several pieces): the tread touches the
    // first, the second gives its own minimum with its larger gap.
    let rail = rail_60e1();
    let plain = RailSide::plain(rail.clone(), STANDARD_GAUGE_M);
    let mut side = plain.clone();
    side.pieces.push(RailPiece {
        kind: RailPieceKind::Wing,
        profile: rail,
        lateral_offset_m: plain.pieces[0].lateral_offset_m + 0.030,
        vertical_offset_m: plain.pieces[0].vertical_offset_m - 0.001,
    });
    let g = ContactGeometry::new(
        s1002(),
        side.clone(),
        side,
        WheelsetDimensions::standard(0.46),
    );
    let w = g.wheel_contacts(
        Side::Left,
        WheelsetPose::default(),
        RailDisplacement::default(),
        0.01,
    );
    let pieces: Vec<usize> = w.points().iter().map(|p| p.rail_piece).collect();
    assert!(
        pieces.contains(&0) && pieces.contains(&1),
        "{:?}",
        w.points()
    );
    let second = w.points().iter().find(|p| p.rail_piece == 1).unwrap();
    assert!(second.gap_offset_m > 0.0005, "{second:?}");
}

/// The plain track's right side, mirrored from its left side
/// (`ContactTable` by `ContactGeometry::table`), is the right side searched
/// node by node at the same (symmetric) poses, bit for bit: the mirror is
/// the same arithmetic with the signs flipped, not an approximation.
#[test]
fn mirrored_right_side_is_the_searched_one_bit_for_bit() {
    let g = s1002_on_60e1();
    let grid = TableGrid {
        lateral_min_m: -0.012,
        lateral_max_m: 0.012,
        lateral_step_m: 4.0e-4,
        roll_max_rad: 0.015,
        roll_step_rad: 1.5e-3,
    };
    assert!(grid.mirror_symmetric());
    let table = g.table(grid).unwrap();
    let searched = g.table_rows(grid, Side::Right, true, 0..grid.lateral_count());
    let left = g.table_rows(grid, Side::Left, true, 0..grid.lateral_count());
    assert_eq!(table.right.len(), searched.len());
    let mut points = 0;
    for k in 0..searched.len() {
        let (m, s) = (table.right.node(k), searched.node(k));
        assert_eq!(m.contacts(), s.contacts(), "node {k}");
        assert_eq!(m.gap_gradient, s.gap_gradient, "node {k}");
        assert_eq!(
            table.left.node(k).contacts(),
            left.node(k).contacts(),
            "left node {k}"
        );
        points += s.points.len();
    }
    // Tread and flange: more than one point at many nodes.
    assert!(points > searched.len(), "{points} points");
}

/// The direct search as it was before the wheel's samples were computed
/// once per roll (`Option` gaps, the wheel point at each sample), kept as
/// the reference of the test below.
fn search_reference(g: &ContactGeometry, side: Side, pose: &WheelsetPose) -> WheelContacts {
    let mut cands = Vec::new();
    for (k, piece) in g.rail_side(side).pieces.iter().enumerate() {
        let (r0, b) = (
            g.dims.nominal_rolling_radius_m,
            g.dims.taping_line_offset_m(),
        );
        let (sp, cp) = pose.roll_rad.sin_cos();
        let mut prev: [Option<f64>; 2] = [None, None];
        for (i, &(u, zw)) in g.samples_m.iter().enumerate() {
            let yl = side.sign() * (b + u);
            let zl = zw - r0;
            let y = pose.lateral_m + cp * yl - sp * zl;
            let z = r0 + pose.vertical_m + sp * yl + cp * zl;
            let ur = side.sign() * y - piece.lateral_offset_m;
            let g2 = piece
                .profile
                .height_m(ur)
                .map(|zr| z - zr - piece.vertical_offset_m);
            if let (Some(g0), Some(g1), Some(g2)) = (prev[0], prev[1], g2) {
                if g1 < g0 && g1 <= g2 {
                    let a = g.samples_m[i - 2].0;
                    cands.extend(g.refine(side, pose, k, a, u));
                }
            }
            prev = [prev[1], g2];
        }
    }
    WheelContacts::from_candidates(&mut cands, TABLE_GAP_WINDOW_M)
}

/// The table's search with each roll's wheel samples computed once is the
/// direct search as it was at each node's pose, bit for bit.
#[test]
fn table_rows_are_the_direct_search_bit_for_bit() {
    let g = s1002_on_60e1();
    let grid = TableGrid {
        lateral_min_m: -0.011,
        lateral_max_m: 0.009,
        lateral_step_m: 5.0e-4,
        roll_max_rad: 0.012,
        roll_step_rad: 2.0e-3,
    };
    for side in [Side::Left, Side::Right] {
        let t = g.table_side(grid, side).unwrap();
        let n_roll = grid.roll_count();
        for k in 0..t.nodes.len() {
            let node = t.nodes.node(k);
            let (i, j) = (k / n_roll, k % n_roll);
            let pose = WheelsetPose {
                lateral_m: grid.lateral_min_m + i as f64 * grid.lateral_step_m,
                vertical_m: 0.0,
                roll_rad: -grid.roll_max_rad + j as f64 * grid.roll_step_rad,
            };
            assert_eq!(
                node.contacts(),
                search_reference(&g, side, &pose),
                "{side:?} {k}"
            );
            assert_eq!(
                node.contacts(),
                g.search(side, &pose, TABLE_GAP_WINDOW_M),
                "{side:?} {k}"
            );
        }
    }
}

#[test]
fn each_last_minimum_starts_the_one_seed_nearest_it_on_its_piece() {
    let point = |rail_piece: usize, wheel_y_m: f64| ContactPoint {
        rail_piece,
        wheel_y_m,
        ..ContactPoint::default()
    };
    let mut last = LastMinima::default();
    // Nothing kept yet: every seed starts from itself.
    let seeds = [point(0, 0.0100), point(0, 0.0112), point(1, 0.0100)];
    assert!((0..3).all(|i| last.start_for(&seeds, i).is_none()));
    last.keep(&[point(0, 0.0104), point(1, 0.0300)]);
    // 0.0104 is nearer the first seed (0.4 mm) than the second (0.8 mm):
    // the first starts there, the second from itself (a minimum newborn
    // beside the kept one keeps its own descent).
    assert_eq!(last.start_for(&seeds, 0), Some(0.0104));
    assert_eq!(last.start_for(&seeds, 1), None);
    // The third seed's nearest kept minimum, 0.0104, is on another piece,
    // and the one on its piece is 20 mm away, beyond the table's 3 mm
    // matching distance.
    assert_eq!(last.start_for(&seeds, 2), None);
    // A kept minimum the seed's piece has, within 3 mm, nearest to it.
    let seeds = [point(1, 0.0280)];
    assert_eq!(last.start_for(&seeds, 0), Some(0.0300));
    // At equal distances (1/1024 m either side of 1/128 m, exact in
    // binary) the lower index takes it.
    last.keep(&[point(0, 0.0078125)]);
    let seeds = [point(0, 0.0068359375), point(0, 0.0087890625)];
    assert_eq!(last.start_for(&seeds, 0), Some(0.0078125));
    assert_eq!(last.start_for(&seeds, 1), None);
}
