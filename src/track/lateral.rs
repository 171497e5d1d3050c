//! Lateral flexibility of the discrete track, which the paper's full-track
//! model lacks (track model 1 of docs/model.md, "an extension").
//!
//! Per rail the lateral bending of the rail: a chain of Hermite beam elements
//! in the horizontal plane between the same rail masses as the vertical
//! beams, with the lateral displacement `v` and the slope `ψ = ∂v/∂x` at each
//! node. Each rail mass sits on a lateral railpad spring–damper to its
//! sleeper, and each sleeper (lateral displacement `y`) on a lateral ballast
//! spring–damper to rigid ground. Each rail also rolls (rotates about its
//! own axis, `φ`, right-hand about +x): see [Rail roll](#rail-roll). The
//! lateral and vertical track are coupled only through the wheels and the
//! railpads' roll stiffness, which acts between the rail's roll and the
//! sleeper's (no sleeper yaw).
//!
//! DOFs are ordered sleeper by sleeper, `[v_L, ψ_L, v_R, ψ_R, y, φ_L, φ_R]`.
//!
//! # Rail roll
//!
//! The rail is a rigid cross section that translates and rolls about its
//! centroid's axis: `v` is the centroid's lateral displacement (so the mass
//! matrix stays diagonal, the explicit step needs it), `φ` the roll. A point
//! of the section `z` above the centroid moves laterally by `v − z φ` and one
//! `y` to the left of it vertically by `y φ` (right-hand rule). So:
//!
//! - the lateral railpad acts at the foot, `h_f` below the centroid, on
//!   `v + h_f φ − y_sleeper`;
//! - the railpad resists the roll relative to the sleeper's roll with
//!   `k_φ = k_v b² / 12` (and `c_φ = c_v b² / 12`): the vertical pad spread
//!   evenly over the foot's width `b` (a Winkler layer; the clips' share is
//!   left out);
//! - between two nodes the rail twists with its St Venant torsion stiffness
//!   `G J` (a linear element, `G J / L`; warping left out), and each node
//!   has the roll inertia of its rail mass about the centroid, `m I_p / A`
//!   (the section's polar moment over its area);
//! - a wheel's force enters through the head: its moment about the
//!   centroid's axis (the lateral force times the contact's height above
//!   the centroid, the vertical force times the contact's lateral offset
//!   from the rail's centreline) on the roll DOFs of the element's two
//!   nodes, linearly distributed as the torsion element interpolates `φ`.
//!
//! The bending–torsion coupling of the rail's asymmetric section (its shear
//! centre lies below the centroid) is left out.

use crate::sparse::TripletBuilder;
use crate::track::beam;
use crate::track::discrete::{SpringDamper, Support, TrackMatrices, LEFT, RIGHT};

/// Lateral DOFs per sleeper: two rail masses (v, ψ), the sleeper (y) and
/// the two rails' roll (φ).
pub const LATERAL_DOFS_PER_SLEEPER: usize = 7;

/// The rail's cross section as its roll sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailRollSection {
    /// St Venant torsion stiffness `G J` [N m²].
    pub torsion_stiffness_n_m2: f64,
    /// Polar moment of area about the centroid over the area, `I_p / A`
    /// (the roll inertia of a rail mass over the mass) [m²].
    pub polar_gyration_squared_m2: f64,
    /// Height of the centroid above the foot (the railpad) [m].
    pub centroid_above_foot_m: f64,
    /// Height of the top of the head above the centroid [m].
    pub head_top_above_centroid_m: f64,
    /// Width of the foot, over which the railpad spreads [m].
    pub foot_width_m: f64,
}

impl RailRollSection {
    /// 60E1. EN 13674-1 (2011), the 60E1 section's properties: area 76.70
    /// cm², I about the horizontal axis 3038.3 cm⁴, about the vertical axis
    /// 512.3 cm⁴, section moduli 375.5 cm³ (foot) and 333.6 cm³ (head), so
    /// the centroid lies 3038.3 / 375.5 = 80.9 mm above the foot and
    /// 3038.3 / 333.6 = 91.1 mm below the top (the height is 172 mm); foot
    /// width 150 mm. `I_p / A = (3038.3 + 512.3) / 76.70 cm²`. The torsion
    /// stiffness is the 60 kg/m rail's `G K = 1.9587e5 N m²` of Zhai's
    /// track model, as tabulated by Huo & Dai, "Formulation of a Linearized
    /// Model for Vehicle–Track Interactions", Shock and Vibration 2019,
    /// article 2015465, Table 2 (St Venant's J = 2.4e-6 m⁴ at G = 80.8 GPa;
    /// the head, web and foot as rectangles give 2.0e-6 m⁴ by Roark's
    /// formulas, `examples/rail_roll.rs`).
    pub const SIXTY_E1: Self = Self {
        torsion_stiffness_n_m2: 1.9587e5,
        polar_gyration_squared_m2: (3038.3 + 512.3) / 76.70 * 1e-4,
        centroid_above_foot_m: 0.0809,
        head_top_above_centroid_m: 0.0911,
        foot_width_m: 0.150,
    };

    /// The railpad's roll stiffness (or damping) from its vertical one,
    /// `k_v b² / 12` (module docs).
    pub fn pad_roll_of(&self, vertical: f64) -> f64 {
        vertical * self.foot_width_m * self.foot_width_m / 12.0
    }
}

/// The lateral supports of one sleeper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralSupport {
    /// Lateral railpad of each rail, `[left, right]`.
    pub railpad: [SpringDamper; 2],
    /// Lateral ballast resistance of the sleeper.
    pub ballast: SpringDamper,
}

/// The lateral track: masses from the vertical track's supports, lateral
/// stiffness per sleeper and per beam element.
#[derive(Debug, Clone, PartialEq)]
pub struct LateralTrack {
    s_m: Vec<f64>,
    rail_mass_kg: Vec<[f64; 2]>,
    rail_yaw_inertia_kg_m2: Vec<[f64; 2]>,
    sleeper_mass_kg: Vec<f64>,
    supports: Vec<LateralSupport>,
    element_bending_stiffness_n_m2: Vec<[f64; 2]>,
    /// The railpads' roll stiffness and damping, `[left, right]` by sleeper
    /// (from the vertical pads, [`RailRollSection::pad_roll_of`]).
    pad_roll: Vec<[SpringDamper; 2]>,
    /// The rail masses' roll inertia, `[left, right]` by sleeper [kg m²].
    rail_roll_inertia_kg_m2: Vec<[f64; 2]>,
    /// How each element's rails roll, `[left, right]` (their torsion; the
    /// nodes' pad roll and inertia from the elements beside them).
    element_roll: Vec<[RailRollSection; 2]>,
    /// The rails' heights (the same for every element).
    section: RailRollSection,
}

/// Why a lateral track cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LateralTrackError {
    /// Not one lateral support per sleeper, or not one stiffness per element.
    #[error("{sleepers} sleepers need {sleepers} lateral supports and {} lateral bending stiffnesses, got {supports} and {elements}", sleepers.saturating_sub(1))]
    Count {
        /// Sleepers of the vertical track.
        sleepers: usize,
        /// Lateral supports given.
        supports: usize,
        /// Element stiffnesses given.
        elements: usize,
    },
    /// A stiffness that must be positive is not.
    #[error("{what} {index}: lateral {field} = {value}: must be > 0")]
    NotPositive {
        /// "sleeper" or "element".
        what: &'static str,
        /// 1-based number.
        index: usize,
        /// The property.
        field: &'static str,
        /// Its value.
        value: f64,
    },
}

impl LateralTrack {
    /// The lateral track over the vertical track's `supports`: the rail masses
    /// move laterally with the mass they have vertically; their rotation about
    /// the vertical axis has the inertia of their pitch (both are a segment of
    /// rail turning about a transverse axis through its centre, dominated by
    /// its length: `m L² / 12`); the sleeper moves laterally with its mass.
    /// The rails roll with the cross section `section` (module docs).
    pub fn new(
        supports: &[Support],
        lateral: Vec<LateralSupport>,
        element_bending_stiffness_n_m2: Vec<[f64; 2]>,
        section: RailRollSection,
    ) -> Result<Self, LateralTrackError> {
        let n = supports.len();
        if lateral.len() != n || element_bending_stiffness_n_m2.len() + 1 != n {
            return Err(LateralTrackError::Count {
                sleepers: n,
                supports: lateral.len(),
                elements: element_bending_stiffness_n_m2.len(),
            });
        }
        for (i, l) in lateral.iter().enumerate() {
            for (field, value) in [
                ("railpad[left].stiffness", l.railpad[LEFT].stiffness_n_per_m),
                (
                    "railpad[right].stiffness",
                    l.railpad[RIGHT].stiffness_n_per_m,
                ),
                ("ballast.stiffness", l.ballast.stiffness_n_per_m),
            ] {
                if !(value > 0.0 && value.is_finite()) {
                    return Err(LateralTrackError::NotPositive {
                        what: "sleeper",
                        index: i + 1,
                        field,
                        value,
                    });
                }
            }
        }
        for (e, ei) in element_bending_stiffness_n_m2.iter().enumerate() {
            for &value in ei {
                if !(value > 0.0 && value.is_finite()) {
                    return Err(LateralTrackError::NotPositive {
                        what: "element",
                        index: e + 1,
                        field: "bending stiffness",
                        value,
                    });
                }
            }
        }
        let mut track = Self {
            s_m: supports.iter().map(|s| s.s_m).collect(),
            rail_mass_kg: supports.iter().map(|s| s.rail_mass_kg).collect(),
            rail_yaw_inertia_kg_m2: supports
                .iter()
                .map(|s| s.rail_pitch_inertia_kg_m2)
                .collect(),
            sleeper_mass_kg: supports.iter().map(|s| s.sleeper_mass_kg).collect(),
            supports: lateral,
            element_bending_stiffness_n_m2,
            pad_roll: Vec::new(),
            rail_roll_inertia_kg_m2: Vec::new(),
            element_roll: vec![[section; 2]; n.saturating_sub(1)],
            section,
        };
        track.roll_at_nodes(supports);
        Ok(track)
    }

    /// The same track with the rails of each element rolling as
    /// `element_roll` says, `[left, right]` (a turnout's cast crossing is
    /// stiffer in torsion and wider at the foot than a rail); the rails'
    /// heights stay those of the section it was built with. A node's pad
    /// roll (`k_v b² / 12`) and roll inertia (`m I_p / A`) take the mean of
    /// its two elements' `b²` and `I_p / A`, as its rail mass carries half
    /// of each bay.
    pub fn with_element_roll(
        mut self,
        supports: &[Support],
        element_roll: Vec<[RailRollSection; 2]>,
    ) -> Result<Self, LateralTrackError> {
        if element_roll.len() != self.element_roll.len() || supports.len() != self.s_m.len() {
            return Err(LateralTrackError::Count {
                sleepers: self.s_m.len(),
                supports: supports.len(),
                elements: element_roll.len(),
            });
        }
        for (e, roll) in element_roll.iter().enumerate() {
            for r in roll {
                for (field, value) in [
                    ("torsion stiffness", r.torsion_stiffness_n_m2),
                    ("polar gyration", r.polar_gyration_squared_m2),
                    ("foot width", r.foot_width_m),
                ] {
                    if !(value > 0.0 && value.is_finite()) {
                        return Err(LateralTrackError::NotPositive {
                            what: "element",
                            index: e + 1,
                            field,
                            value,
                        });
                    }
                }
            }
        }
        self.element_roll = element_roll;
        self.roll_at_nodes(supports);
        Ok(self)
    }

    /// The nodes' pad roll and roll inertia from their elements' sections.
    fn roll_at_nodes(&mut self, supports: &[Support]) {
        let n = supports.len();
        let mean_of = |i: usize, rail: usize, f: &dyn Fn(&RailRollSection) -> f64| {
            let mut sum = 0.0;
            let mut count = 0.0;
            for e in [i.checked_sub(1), (i + 1 < n).then_some(i)]
                .into_iter()
                .flatten()
            {
                sum += f(&self.element_roll[e][rail]);
                count += 1.0;
            }
            if count > 0.0 {
                sum / count
            } else {
                f(&self.section)
            }
        };
        let mut pad_roll = Vec::with_capacity(n);
        let mut inertia = Vec::with_capacity(n);
        for (i, s) in supports.iter().enumerate() {
            let b2_over_12 = [LEFT, RIGHT]
                .map(|rail| mean_of(i, rail, &|r: &RailRollSection| r.pad_roll_of(1.0)));
            let g2 = [LEFT, RIGHT]
                .map(|rail| mean_of(i, rail, &|r: &RailRollSection| r.polar_gyration_squared_m2));
            pad_roll.push([LEFT, RIGHT].map(|rail| {
                let p = s.railpad[rail];
                SpringDamper {
                    stiffness_n_per_m: b2_over_12[rail] * p.stiffness_n_per_m,
                    damping_n_s_per_m: b2_over_12[rail] * p.damping_n_s_per_m,
                }
            }));
            inertia.push([LEFT, RIGHT].map(|rail| s.rail_mass_kg[rail] * g2[rail]));
        }
        self.pad_roll = pad_roll;
        self.rail_roll_inertia_kg_m2 = inertia;
    }

    /// The sleepers `range` of this track as a track of their own (see
    /// [`crate::track::discrete::DiscreteTrack::sub_track`]).
    pub fn sub_track(&self, range: std::ops::Range<usize>) -> LateralTrack {
        LateralTrack {
            s_m: self.s_m[range.clone()].to_vec(),
            rail_mass_kg: self.rail_mass_kg[range.clone()].to_vec(),
            rail_yaw_inertia_kg_m2: self.rail_yaw_inertia_kg_m2[range.clone()].to_vec(),
            sleeper_mass_kg: self.sleeper_mass_kg[range.clone()].to_vec(),
            supports: self.supports[range.clone()].to_vec(),
            element_bending_stiffness_n_m2: self.element_bending_stiffness_n_m2
                [range.start..range.end - 1]
                .to_vec(),
            pad_roll: self.pad_roll[range.clone()].to_vec(),
            rail_roll_inertia_kg_m2: self.rail_roll_inertia_kg_m2[range.clone()].to_vec(),
            element_roll: self.element_roll[range.start..range.end - 1].to_vec(),
            section: self.section,
        }
    }

    /// Number of sleepers.
    pub fn sleeper_count(&self) -> usize {
        self.s_m.len()
    }

    /// Total number of lateral DOFs.
    pub fn dof_count(&self) -> usize {
        LATERAL_DOFS_PER_SLEEPER * self.s_m.len()
    }

    /// The lateral supports, by sleeper.
    pub fn supports(&self) -> &[LateralSupport] {
        &self.supports
    }

    /// Lateral bending stiffness of each element, `[left, right]`.
    pub fn element_bending_stiffness_n_m2(&self) -> &[[f64; 2]] {
        &self.element_bending_stiffness_n_m2
    }

    /// DOF of the lateral displacement of the rail mass of `rail` at sleeper `i`.
    pub fn rail_v(&self, rail: usize, i: usize) -> usize {
        LATERAL_DOFS_PER_SLEEPER * i + 2 * rail
    }

    /// DOF of the lateral slope of the rail mass of `rail` at sleeper `i`.
    pub fn rail_slope(&self, rail: usize, i: usize) -> usize {
        LATERAL_DOFS_PER_SLEEPER * i + 2 * rail + 1
    }

    /// DOF of the lateral displacement of sleeper `i`.
    pub fn sleeper_y(&self, i: usize) -> usize {
        LATERAL_DOFS_PER_SLEEPER * i + 4
    }

    /// DOF of the roll of the rail mass of `rail` at sleeper `i`.
    pub fn rail_roll(&self, rail: usize, i: usize) -> usize {
        LATERAL_DOFS_PER_SLEEPER * i + 5 + rail
    }

    /// The rails' cross section as their roll sees it.
    pub fn section(&self) -> &RailRollSection {
        &self.section
    }

    /// The railpads' roll stiffness and damping of sleeper `i`, `[left,
    /// right]` [N m/rad, N m s/rad]: they act between the rail's roll and the
    /// sleeper's, which is a DOF of the vertical track (the caller couples
    /// them, [`Self::assemble`] holds the rail's side only).
    pub fn pad_roll(&self, i: usize) -> [SpringDamper; 2] {
        self.pad_roll[i]
    }

    /// The DOF weights that give the roll of `rail` at `s_m`, and distribute
    /// a moment about the rail's axis there (linear, as the torsion element
    /// interpolates). `None` outside the first and last sleeper.
    pub fn rail_roll_weights(&self, rail: usize, s_m: f64) -> Option<[(usize, f64); 2]> {
        let (i, x_r, _) = element_at(&self.s_m, s_m)?;
        Some([
            (self.rail_roll(rail, i), 1.0 - x_r),
            (self.rail_roll(rail, i + 1), x_r),
        ])
    }

    /// [`Self::rail_point_weights`] and [`Self::rail_roll_weights`] of
    /// `rail` at `s_m` from one search for the element: the same values.
    pub fn rail_point_and_roll_weights(
        &self,
        rail: usize,
        s_m: f64,
    ) -> Option<(PointWeights, RollWeights)> {
        let (i, x_r, length) = element_at(&self.s_m, s_m)?;
        let w = beam::deflection_weights(x_r, length);
        Some((
            [
                (self.rail_v(rail, i), w[0]),
                (self.rail_slope(rail, i), w[1]),
                (self.rail_v(rail, i + 1), w[2]),
                (self.rail_slope(rail, i + 1), w[3]),
            ],
            [
                (self.rail_roll(rail, i), 1.0 - x_r),
                (self.rail_roll(rail, i + 1), x_r),
            ],
        ))
    }

    /// The DOF weights that give the lateral rail displacement of `rail` at
    /// `s_m`, and distribute a lateral point load there (the same Hermite
    /// functions as vertically). `None` outside the first and last sleeper.
    pub fn rail_point_weights(&self, rail: usize, s_m: f64) -> Option<[(usize, f64); 4]> {
        let (i, x_r, length) = element_at(&self.s_m, s_m)?;
        let w = beam::deflection_weights(x_r, length);
        Some([
            (self.rail_v(rail, i), w[0]),
            (self.rail_slope(rail, i), w[1]),
            (self.rail_v(rail, i + 1), w[2]),
            (self.rail_slope(rail, i + 1), w[3]),
        ])
    }

    /// Assembles the constant lateral mass, damping and stiffness matrices
    /// (the railpads' roll springs to a sleeper held still in roll; see
    /// [`Self::pad_roll`]).
    pub fn assemble(&self) -> TrackMatrices {
        self.assemble_without_ballast_of(&[])
    }

    /// The same, without the lateral ballast of the sleepers `unbonded`
    /// (those on a void, whose lateral ballast force follows their vertical
    /// contact and is evaluated outside the constant matrices).
    pub fn assemble_without_ballast_of(&self, unbonded: &[usize]) -> TrackMatrices {
        let n = self.dof_count();
        let mut m = TripletBuilder::new(n);
        let mut c = TripletBuilder::new(n);
        let mut k = TripletBuilder::new(n);
        for (i, sup) in self.supports.iter().enumerate() {
            let y = self.sleeper_y(i);
            m.add(y, y, self.sleeper_mass_kg[i]);
            for rail in [LEFT, RIGHT] {
                let (v, slope) = (self.rail_v(rail, i), self.rail_slope(rail, i));
                let roll = self.rail_roll(rail, i);
                m.add(v, v, self.rail_mass_kg[i][rail]);
                m.add(slope, slope, self.rail_yaw_inertia_kg_m2[i][rail]);
                m.add(roll, roll, self.rail_roll_inertia_kg_m2[i][rail]);
                // The lateral pad at the foot, below the centroid.
                let dofs = [
                    (v, 1.0),
                    (roll, self.section.centroid_above_foot_m),
                    (y, -1.0),
                ];
                k.add_spring(sup.railpad[rail].stiffness_n_per_m, &dofs);
                c.add_spring(sup.railpad[rail].damping_n_s_per_m, &dofs);
                let pad = &self.pad_roll[i][rail];
                k.add_spring(pad.stiffness_n_per_m, &[(roll, 1.0)]);
                c.add_spring(pad.damping_n_s_per_m, &[(roll, 1.0)]);
            }
            if !unbonded.contains(&i) {
                k.add_spring(sup.ballast.stiffness_n_per_m, &[(y, 1.0)]);
                c.add_spring(sup.ballast.damping_n_s_per_m, &[(y, 1.0)]);
            }
        }
        beam::add_rail_elements(
            &mut k,
            &self.element_bending_stiffness_n_m2,
            |i| self.s_m[i],
            |rail, i| [self.rail_v(rail, i), self.rail_slope(rail, i)],
        );
        for i in 0..self.s_m.len().saturating_sub(1) {
            let length_m = self.s_m[i + 1] - self.s_m[i];
            for rail in [LEFT, RIGHT] {
                k.add_spring(
                    self.element_roll[i][rail].torsion_stiffness_n_m2 / length_m,
                    &[
                        (self.rail_roll(rail, i), 1.0),
                        (self.rail_roll(rail, i + 1), -1.0),
                    ],
                );
            }
        }
        TrackMatrices {
            mass: m.build(),
            damping: c.build(),
            stiffness: k.build(),
        }
    }

    /// Lateral railpad forces of sleeper `i`, `[left, right]`: the force of
    /// the rail on the sleeper towards +y, from displacements `u` and
    /// velocities `v` (the rail's foot moves by `v + h_f φ`).
    pub fn railpad_forces_n(&self, i: usize, u: &[f64], v: &[f64]) -> [f64; 2] {
        let sup = &self.supports[i];
        let y = self.sleeper_y(i);
        let h = self.section.centroid_above_foot_m;
        [LEFT, RIGHT].map(|rail| {
            let (r, roll) = (self.rail_v(rail, i), self.rail_roll(rail, i));
            sup.railpad[rail].stiffness_n_per_m * (u[r] + h * u[roll] - u[y])
                + sup.railpad[rail].damping_n_s_per_m * (v[r] + h * v[roll] - v[y])
        })
    }
}

/// A rail point's four Hermite DOFs (track numbering) and their weights.
pub type PointWeights = [(usize, f64); 4];

/// A rail point's two roll DOFs and their linear weights.
pub type RollWeights = [(usize, f64); 2];

/// The element containing `s_m` of nodes at `nodes_s_m` (increasing): its
/// index, the relative position in it and its length.
pub fn element_at(nodes_s_m: &[f64], s_m: f64) -> Option<(usize, f64, f64)> {
    let (&first, &last) = (nodes_s_m.first()?, nodes_s_m.last()?);
    if nodes_s_m.len() < 2 || !(s_m >= first && s_m <= last) {
        return None;
    }
    let i = match nodes_s_m.binary_search_by(|x| x.total_cmp(&s_m)) {
        Ok(k) => k.min(nodes_s_m.len() - 2),
        Err(k) => k - 1,
    };
    let length = nodes_s_m[i + 1] - nodes_s_m[i];
    Some((i, (s_m - nodes_s_m[i]) / length, length))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::discrete::DiscreteTrack;

    /// A section whose roll is held by stiff torsion: the lateral beam of
    /// the tests written before the rail rolled.
    const NO_ROLL: RailRollSection = RailRollSection {
        torsion_stiffness_n_m2: 1e13,
        ..RailRollSection::SIXTY_E1
    };

    fn tracks(n: usize, ei: f64) -> (DiscreteTrack, LateralTrack) {
        tracks_with(n, ei, RailRollSection::SIXTY_E1)
    }

    fn tracks_with(n: usize, ei: f64, section: RailRollSection) -> (DiscreteTrack, LateralTrack) {
        let text = include_str!("../../scenarios/paper_straight_track.json");
        let mut sc = crate::scenario::parse(text).unwrap();
        let t = sc.track.discrete_mut().unwrap();
        t.sleeper_count = crate::scenario::CountAtLeast(n);
        let vertical = DiscreteTrack::from_scenario(t).unwrap();
        let sd = |k, c| SpringDamper {
            stiffness_n_per_m: k,
            damping_n_s_per_m: c,
        };
        let lateral = vec![
            LateralSupport {
                railpad: [sd(30e6, 5e4); 2],
                ballast: sd(20e6, 6e4),
            };
            n
        ];
        let lat = LateralTrack::new(vertical.supports(), lateral, vec![[ei, ei]; n - 1], section)
            .unwrap();
        (vertical, lat)
    }

    #[test]
    fn rigid_lateral_shift_loads_only_the_ballast() {
        let (_, lat) = tracks(6, 1.075e6);
        let mats = lat.assemble();
        assert!(mats.stiffness.is_symmetric(1e-14));
        assert!(mats.mass.is_diagonal());
        let mut u = vec![0.0; lat.dof_count()];
        for i in 0..6 {
            u[lat.rail_v(LEFT, i)] = 1.0;
            u[lat.rail_v(RIGHT, i)] = 1.0;
            u[lat.sleeper_y(i)] = 1.0;
        }
        let mut f = vec![0.0; u.len()];
        mats.stiffness.mul_vec(&u, &mut f);
        for i in 0..6 {
            assert!(f[lat.rail_v(LEFT, i)].abs() < 1e-6);
            assert!((f[lat.sleeper_y(i)] - 20e6).abs() < 1e-6);
        }
    }

    #[test]
    fn static_lateral_point_stiffness_matches_a_beam_on_elastic_foundation() {
        // A long rail, laterally soft beam on closely spaced pads in series
        // with the ballast: under a lateral point load far from the ends the
        // deflection approaches the continuous beam on an elastic foundation,
        // P β / (2 k_f) with β = (k_f / 4 EI)^¼ (Hetényi 1946). The pad and
        // ballast per sleeper in series carry both rails' ballast share, so
        // load both rails alike.
        // The roll is held (stiff torsion): the lateral beam alone.
        let ei = 1.075e6;
        let (_, lat) = tracks_with(120, ei, NO_ROLL);
        let mats = lat.assemble();
        let n = lat.dof_count();
        let s_load = lat.s_m[60] + 0.3;
        let mut f = vec![0.0; n];
        for rail in [LEFT, RIGHT] {
            for (d, w) in lat.rail_point_weights(rail, s_load).unwrap() {
                f[d] += w * 1e4;
            }
        }
        // Dense solve of K u = f (a small system).
        let k = nalgebra::DMatrix::from_fn(n, n, |i, j| mats.stiffness.get(i, j));
        let u = k.lu().solve(&nalgebra::DVector::from_vec(f)).unwrap();
        let w: f64 = lat
            .rail_point_weights(LEFT, s_load)
            .unwrap()
            .iter()
            .map(|&(d, x)| u[d] * x)
            .sum();
        // Per sleeper and rail: the pad in series with half the ballast.
        let (kp, kb) = (30e6, 0.5 * 20e6);
        let k_f = 1.0 / (1.0 / kp + 1.0 / kb) / 0.6;
        let beta = (k_f / (4.0 * ei)).powf(0.25);
        let expected = 1e4 * beta / (2.0 * k_f);
        assert!(
            (w / expected - 1.0).abs() < 0.05,
            "deflection {w:.4e} m, beam on elastic foundation {expected:.4e} m"
        );
    }

    #[test]
    fn counts_and_values_are_checked() {
        let (vertical, lat) = tracks(4, 1e6);
        let mut bad = lat.supports().to_vec();
        bad[2].ballast.stiffness_n_per_m = -1.0;
        assert!(matches!(
            LateralTrack::new(
                vertical.supports(),
                bad,
                vec![[1e6; 2]; 3],
                RailRollSection::SIXTY_E1
            ),
            Err(LateralTrackError::NotPositive { index: 3, .. })
        ));
        assert!(matches!(
            LateralTrack::new(
                vertical.supports(),
                lat.supports().to_vec(),
                vec![[1e6; 2]; 2],
                RailRollSection::SIXTY_E1
            ),
            Err(LateralTrackError::Count { .. })
        ));
    }

    /// The roll [rad] of a long rail's node under a lateral head load
    /// `y_n` [N] at 60E1's head, 0.0911 + 0.0809 m above the foot (its
    /// moment about the foot): a chain of torsion springs `G J / spacing`
    /// between nodes each on its pad's roll spring `k_v b² / 12`, whose
    /// loaded node turns by `M / √(k_φ (k_φ + 4 k_t))`.
    fn roll_under_a_head_load_by_hand(
        y_n: f64,
        pad_n_per_m: f64,
        base_m: f64,
        torsion_n_m2: f64,
        spacing_m: f64,
    ) -> f64 {
        let k_phi = pad_n_per_m * base_m * base_m / 12.0;
        let k_t = torsion_n_m2 / spacing_m;
        let moment = -y_n * (0.0911 + 0.0809);
        moment / (k_phi * (k_phi + 4.0 * k_t)).sqrt()
    }

    #[test]
    fn a_lateral_force_on_the_head_above_a_sleeper_rolls_the_rail_as_computed_by_hand() {
        // Y at the top of the head of the left rail above sleeper 21 of 41.
        // With the lateral bending made negligible (E I = 1 N m²), each
        // node's moment balance about the rail's foot, where the lateral pad
        // acts, is the chain of the pads' roll springs k_φ = k_v b²/12 and
        // the torsion springs G J / a between nodes: for a long chain the
        // roll at the loaded node is M / sqrt(k_φ (k_φ + 4 G J / a)), with
        // M = −Y (h_t + h_f) (right-hand roll; the chain's decay factor r
        // solves r + 1/r = 2 + k_φ a / G J; 20 nodes to either end leave
        // r^20 < 1e-10 of the end's effect).
        let section = RailRollSection::SIXTY_E1;
        let (vertical, lat) = tracks_with(41, 1.0, section);
        let i = 20;
        let y_n = 50e3;
        let mut f = vec![0.0; lat.dof_count()];
        f[lat.rail_v(LEFT, i)] = y_n;
        f[lat.rail_roll(LEFT, i)] = -section.head_top_above_centroid_m * y_n;
        lat.assemble().stiffness.solve(&mut f).unwrap();
        let roll = f[lat.rail_roll(LEFT, i)];
        let sup = &vertical.supports()[i];
        // The paper's Table 1 railpad, 300 MN/m, over the 150 mm foot.
        let k_v = sup.railpad[LEFT].stiffness_n_per_m;
        assert_eq!(k_v, 300e6);
        let spacing = vertical.supports()[i + 1].s_m - sup.s_m;
        let expected = roll_under_a_head_load_by_hand(y_n, k_v, 0.150, 1.9587e5, spacing);
        assert!(
            (roll / expected - 1.0).abs() < 1e-4,
            "roll {roll:.5e} rad, by hand {expected:.5e} rad"
        );
        // 8.4 mrad: the head's top moves 1.4 mm further than the foot.
        assert!((roll * 1e3 + 8.39).abs() < 0.01, "{roll}");
    }

    #[test]
    fn a_cast_crossings_block_rolls_as_its_own_section_computed_by_hand() {
        // The same load and chain with the left rail's elements 10 to 29 of
        // the shipped turnouts' cast crossing (three 60E1 sections side by
        // side: a 0.37 m base, I_p / A 126.96 cm², G J 3 x 1.9587e5 N m²):
        // the loaded node 20 and its neighbours take the block's pad roll,
        // inertia and torsion (its chain decays by 0.19 an element, so the
        // plain rail 10 elements away is felt by < 1e-7), the right rail
        // stays 60E1.
        let plain = RailRollSection::SIXTY_E1;
        let block = RailRollSection {
            torsion_stiffness_n_m2: 3.0 * 1.9587e5,
            polar_gyration_squared_m2: 126.96e-4,
            foot_width_m: 0.37,
            ..plain
        };
        let (vertical, lat) = tracks_with(41, 1.0, plain);
        let roll_of = (0..40)
            .map(|e| [if (10..30).contains(&e) { block } else { plain }, plain])
            .collect();
        let lat = lat.with_element_roll(vertical.supports(), roll_of).unwrap();
        let i = 20;
        let y_n = 50e3;
        let mut f = vec![0.0; lat.dof_count()];
        f[lat.rail_v(LEFT, i)] = y_n;
        f[lat.rail_roll(LEFT, i)] = -plain.head_top_above_centroid_m * y_n;
        let mats = lat.assemble();
        mats.stiffness.solve(&mut f).unwrap();
        let roll = f[lat.rail_roll(LEFT, i)];
        let sup = &vertical.supports()[i];
        let spacing = vertical.supports()[i + 1].s_m - sup.s_m;
        let expected = roll_under_a_head_load_by_hand(
            y_n,
            sup.railpad[LEFT].stiffness_n_per_m,
            0.37,
            3.0 * 1.9587e5,
            spacing,
        );
        assert!(
            (roll / expected - 1.0).abs() < 1e-4,
            "roll {roll:.5e} rad, by hand {expected:.5e} rad"
        );
        // 1.7 mrad, a fifth of the plain rail's 8.4 mrad.
        assert!((roll * 1e3 + 1.72).abs() < 0.01, "{roll}");
        // The block's nodes carry its roll inertia, the plain rail's theirs;
        // a node between the two the mean of I_p / A.
        let inertia = |i: usize| {
            mats.mass
                .get(lat.rail_roll(LEFT, i), lat.rail_roll(LEFT, i))
        };
        let m_rail = sup.rail_mass_kg[LEFT];
        assert!((inertia(20) / (m_rail * 126.96e-4) - 1.0).abs() < 1e-12);
        assert!((inertia(5) / (m_rail * plain.polar_gyration_squared_m2) - 1.0).abs() < 1e-12);
        let mean = 0.5 * (126.96e-4 + plain.polar_gyration_squared_m2);
        assert!((inertia(10) / (m_rail * mean) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_rolls_free_mode_of_a_pinned_span_matches_the_closed_form() {
        // The roll of one rail over a span of N = 60 elements held in roll
        // at both ends, the rail and sleepers held laterally: a uniform
        // torsion bar on an elastic roll foundation, the lateral pad's at
        // the foot included, `k_f = (k_φ + k_y h_f²) / a` per metre. Its
        // first mode (Timoshenko & Young, torsional vibration of a bar with
        // fixed ends, plus the foundation): ω² = ((π / L)² G J + k_f) / ρI_p,
        // ρI_p = m (I_p / A) / a. The lumped chain converges to it as
        // (π / N)² / 12 (3e-4 here, on the torsion part only).
        let section = RailRollSection::SIXTY_E1;
        let n = 61;
        let (vertical, lat) = tracks_with(n, 1.075e6, section);
        let mats = lat.assemble();
        let inner: Vec<usize> = (1..n - 1).map(|i| lat.rail_roll(LEFT, i)).collect();
        let m = inner.len();
        let sqrt_m: Vec<f64> = inner.iter().map(|&d| mats.mass.get(d, d).sqrt()).collect();
        let a = nalgebra::DMatrix::from_fn(m, m, |r, c| {
            mats.stiffness.get(inner[r], inner[c]) / (sqrt_m[r] * sqrt_m[c])
        });
        let lowest = a
            .clone()
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        let sup = &vertical.supports()[n / 2];
        let spacing = vertical.supports()[1].s_m - vertical.supports()[0].s_m;
        let span = (n - 1) as f64 * spacing;
        let k_phi = sup.railpad[LEFT].stiffness_n_per_m * 0.15 * 0.15 / 12.0;
        let k_f = (k_phi + 30e6 * 0.0809 * 0.0809) / spacing;
        let rho_ip = sup.rail_mass_kg[LEFT] * section.polar_gyration_squared_m2 / spacing;
        let pi_l = std::f64::consts::PI / span;
        let closed = (pi_l * pi_l * section.torsion_stiffness_n_m2 + k_f) / rho_ip;
        assert!(
            (lowest / closed - 1.0).abs() < 1e-4,
            "chain {:.2} Hz, closed form {:.2} Hz",
            lowest.sqrt() / std::f64::consts::TAU,
            closed.sqrt() / std::f64::consts::TAU
        );
        // Without the foundation the span's own torsional frequency, from
        // the same chain with the pads' share taken off the diagonal:
        // f = (1 / 2L) sqrt(G J / ρI_p).
        let bare = nalgebra::DMatrix::from_fn(m, m, |r, c| {
            a[(r, c)]
                - if r == c {
                    k_f * spacing / (sqrt_m[r] * sqrt_m[r])
                } else {
                    0.0
                }
        });
        let lowest_bare = bare
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        let f_bare = (section.torsion_stiffness_n_m2 / rho_ip).sqrt() / (2.0 * span);
        let f_chain = lowest_bare.sqrt() / std::f64::consts::TAU;
        assert!(
            (f_chain / f_bare - 1.0).abs() < 1e-3,
            "bare span {f_chain:.3} Hz, closed form {f_bare:.3} Hz"
        );
    }
}
