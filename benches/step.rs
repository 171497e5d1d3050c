//! The paper's coupled turnout passage
//! (`scenarios/paper_turnout_diverging_80kmh_coupled.json`, 2227 DOFs): one
//! time step of the whole system against its floor, the track's linear
//! restoring force `K u + C u̇` in one pass over its sparse matrices, both
//! with the vehicle 2.5 s into the run (in the turnout's switch panel).
//! One thread; no recording (the run's recording is its own cost, see
//! docs/performance.md).
//!
//! `cargo bench --bench step`

use std::path::Path;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use trackdyn::sim::discrete_track::DiscreteTrackModel;
use trackdyn::sim::{build, run};
use trackdyn::solver::integrator::{Dynamics, State, Zhai};

/// Where the step is timed: 2.5 s after the start at s = 12 m, 80 km/h.
const STEPS_BEFORE: u64 = 25_000;

fn benches(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios/paper_turnout_diverging_80kmh_coupled.json");
    let loaded = trackdyn::scenario::load(&path).unwrap();
    let mut setup = build::build(&loaded).unwrap();
    let start = run::prepare(&mut setup).unwrap();
    let dt = setup.run.time_step_s.get();
    let system = &mut setup.system;
    let mut state = State::new(start.equilibrium.x, start.equilibrium.v);
    let mut zhai = Zhai::new(dt, system.mass_diagonal());
    for k in 0..STEPS_BEFORE {
        zhai.step(system, k as f64 * dt, &mut state).unwrap();
    }
    let t_s = STEPS_BEFORE as f64 * dt;
    let nv = system.vehicle.dof_count();
    // A copy of the track for the floor (the step borrows the system).
    let mut track: DiscreteTrackModel = system
        .track_as::<DiscreteTrackModel>()
        .expect("a discrete track")
        .clone();
    let mut out =
        vec![0.0; track.lateral_offset() + track.lateral.as_ref().map_or(0, |l| l.dof_count())];

    let mut g = c.benchmark_group("turnout_coupled");
    g.sample_size(30);
    g.warm_up_time(std::time::Duration::from_secs(1));
    g.measurement_time(std::time::Duration::from_secs(3));
    // The product the step runs (sleeper by sleeper, four at a time) and
    // the same sums row by row over the sparse matrices.
    g.bench_function("floor_k_u_plus_c_v", |b| {
        b.iter(|| track.restoring_force(&state.x[nv..], &state.v[nv..], &mut out))
    });
    g.bench_function("floor_k_u_plus_c_v_by_rows", |b| {
        b.iter(|| track.restoring_force_by_rows(&state.x[nv..], &state.v[nv..], &mut out))
    });
    g.bench_function("step", |b| {
        b.iter_batched_ref(
            || state.clone(),
            |s| zhai.step(system, t_s, s).unwrap(),
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

criterion_group!(step, benches);
criterion_main!(step);
