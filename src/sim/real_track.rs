//! A scenario's real track for a run: its rails' irregularities
//! ([`crate::track::irregularity`]) built from `track.irregularities` and
//! `track.defects`, checked against the run before any work.

use std::path::Path;
use std::sync::Arc;

use crate::scenario::{LoadedScenario, Scenario};
use crate::track::irregularity::{Measured, RailIrregularity, Realisation, Spectrum};
use crate::InputError;

/// The track's length from `s = 0` [m]: the turnout model's, or the
/// alignment's.
pub fn track_length_m(sc: &Scenario) -> f64 {
    match &sc.turnout {
        Some(t) => t.placement.model_length_m.get(),
        None => sc.alignment.iter().map(|s| s.length_m.get()).sum(),
    }
}

/// The stretch of track the wheels pass in the scenario's run (with 1 m
/// either side), or the whole track without a run [m].
pub fn wheel_range_m(sc: &Scenario) -> (f64, f64) {
    let length = track_length_m(sc);
    match (&sc.run, &sc.vehicle) {
        (Some(run), Some(vehicle)) => {
            let reach = vehicle.reach_m();
            let start = run.start_s_m.get();
            let end = start + reach + run.speed_m_s.get() * run.duration_s.get();
            ((start - reach - 1.0).max(0.0), (end + 1.0).min(length))
        }
        _ => (0.0, length),
    }
}

/// The period of a spectrum's realisation on this track [m]: the track's
/// length, at least ten longest wavelengths (the realisation never repeats
/// along the track and does not depend on the run).
pub fn realisation_period_m(sc: &Scenario, max_wavelength_m: f64) -> f64 {
    track_length_m(sc).max(10.0 * max_wavelength_m)
}

/// The rails' irregularities of a scenario over `range_m`, or `None` for
/// ideal rails. A measured file that cannot be read, is malformed or does
/// not cover `range_m` is an input error naming the scenario, the field and
/// the file.
pub fn irregularity(
    loaded: &LoadedScenario,
    range_m: (f64, f64),
) -> Result<Option<RailIrregularity>, InputError> {
    let sc = &loaded.scenario;
    let spec = sc.track.irregularities();
    let defects = sc.track.defects().to_vec();
    if spec.is_none() && defects.is_empty() {
        return Ok(None);
    }
    let file = loaded.path.display().to_string();
    let base = loaded.path.parent().unwrap_or(Path::new(""));
    let mut realisation = None;
    let mut measured = None;
    let mut min_wavelength = 1.0;
    if let Some(spec) = spec {
        min_wavelength = spec.min_wavelength_m.get();
        if let (Some(kind), Some(seed)) = (spec.spectrum, spec.seed) {
            let max = spec.max_wavelength_m.get();
            let r = Realisation::new(
                Spectrum::of(kind),
                seed.get(),
                min_wavelength,
                max,
                realisation_period_m(sc, max),
            );
            realisation = Some((r, seed.get()));
        }
        if let Some(name) = &spec.file {
            let path = base.join(name);
            let shown = path.display();
            let at = |m: String| {
                InputError::new(format!(
                    "{file}: track.irregularities.file = \"{name}\": {shown}: {m}"
                ))
            };
            let text =
                std::fs::read_to_string(&path).map_err(|e| at(format!("cannot read: {e}")))?;
            let m = Measured::parse(&text).map_err(at)?;
            let (lo, hi) = m.range_m();
            if lo > range_m.0 || hi < range_m.1 {
                return Err(at(format!(
                    "covers s = {lo} to {hi} m: must cover {:.3} to {:.3} m, where the wheels run",
                    range_m.0, range_m.1
                )));
            }
            measured = Some(m);
        }
    }
    Ok(Some(RailIrregularity::new(
        realisation,
        min_wavelength,
        measured,
        defects,
        range_m.0,
        range_m.1,
    )))
}

/// The irregularities of a run's scenario, shared by its track model.
pub fn for_run(loaded: &LoadedScenario) -> Result<Option<Arc<RailIrregularity>>, InputError> {
    Ok(irregularity(loaded, wheel_range_m(&loaded.scenario))?.map(Arc::new))
}

/// The recording's `model` metadata entries of a scenario's irregularities:
/// spectrum, seed, wavelength band, file and defect count.
pub fn metadata_entries(sc: &Scenario) -> Vec<(&'static str, String)> {
    let mut out = Vec::new();
    if let Some(spec) = sc.track.irregularities() {
        if let Some(kind) = spec.spectrum {
            out.push(("irregularity_spectrum", kind.name().to_owned()));
            out.push((
                "irregularity_seed",
                spec.seed.map_or(String::new(), |s| s.get().to_string()),
            ));
            out.push((
                "irregularity_wavelengths_m",
                format!(
                    "{} to {}",
                    spec.min_wavelength_m.get(),
                    spec.max_wavelength_m.get()
                ),
            ));
            out.push((
                "irregularity_psd_convention",
                "one-sided S(Omega) in m^2/(rad/m), Omega = 2 pi / wavelength, variance = integral of S dOmega".to_owned(),
            ));
        }
        if let Some(f) = &spec.file {
            out.push(("irregularity_file", f.clone()));
        }
    }
    if !sc.track.defects().is_empty() {
        out.push(("rail_defects", sc.track.defects().len().to_string()));
    }
    out
}

/// The discrete `track` of a scenario with its sleepers' support changed
/// by `track.support_variation`, `track.sleeper_overrides` and
/// `track.ballast_bilinear` (unchanged without them). An override naming a
/// sleeper the track does not have is an input error naming the field.
pub fn with_support(
    loaded: &LoadedScenario,
    track: crate::track::discrete::DiscreteTrack,
) -> Result<crate::track::discrete::DiscreteTrack, InputError> {
    use crate::scenario::real_track::DefectRail;
    use crate::track::support::{Bilinear, SleeperSupport, Variation};
    let t = &loaded.scenario.track;
    let (overrides, variation, bilinear) = (
        t.sleeper_overrides(),
        t.support_variation(),
        t.ballast_bilinear(),
    );
    if overrides.is_empty() && variation.is_none() && bilinear.is_none() {
        return Ok(track);
    }
    let n = track.sleeper_count();
    let mut changes = match variation {
        Some(v) => Variation {
            ballast_stiffness_cv: v.ballast_stiffness_cv.get(),
            railpad_stiffness_cv: v.railpad_stiffness_cv.get(),
            seed: v.seed.get(),
        }
        .draw(n),
        None => vec![SleeperSupport::NOMINAL; n],
    };
    for (k, o) in overrides.iter().enumerate() {
        let seats: &[usize] = match o.rail_seat {
            DefectRail::Left => &[0],
            DefectRail::Right => &[1],
            DefectRail::Both => &[0, 1],
        };
        for (j, id) in o.ids.iter().enumerate() {
            let Some(ch) = changes.get_mut(id.get().wrapping_sub(1)) else {
                return Err(InputError::new(format!(
                    "{}: track.sleeper_overrides[{k}].ids[{j}] = {}: the track has sleepers 1 to {n} (ids as in /track/layout)",
                    loaded.path.display(),
                    id.get()
                )));
            };
            if let Some(v) = o.void_m {
                ch.void_m = v.get();
            }
            if let Some(f) = o.ballast_stiffness_factor {
                ch.ballast_stiffness_factor *= f.get();
            }
            if let Some(f) = o.ballast_damping_factor {
                ch.ballast_damping_factor *= f.get();
            }
            for &rail in seats {
                if let Some(f) = o.railpad_stiffness_factor {
                    ch.railpad_stiffness_factor[rail] *= f.get();
                }
                if let Some(f) = o.railpad_damping_factor {
                    ch.railpad_damping_factor[rail] *= f.get();
                }
            }
        }
    }
    let bilinear = bilinear.map(|b| Bilinear {
        knee_deflection_m: b.knee_deflection_m.get(),
        stiffness_factor_beyond: b.stiffness_factor_beyond.get(),
    });
    Ok(track.with_support(changes, bilinear))
}
