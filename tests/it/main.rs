//! The integration tests: one binary (a link instead of one per file), one
//! module per subject. Run one subject with `cargo test --release --test it
//! SUBJECT::`, e.g. `cargo test --release --test it turnout_convergence::`.

mod shipped;
mod util;

#[path = "../common/sample_recording.rs"]
mod sample;

mod calibrate;
mod cli;
mod cli_contact;
mod cli_contact_case;
mod cli_creep;
mod compare_recordings;
mod contact_case;
mod contact_mbench;
mod coupled_run;
mod dipped_joint;
mod exact_table_runs;
mod first_hour;
mod foxglove_layout;
mod hanging_sleepers;
mod interrupts_and_outputs;
mod irregular_seeds;
mod klingel;
mod moving_mass_run;
mod paper_track;
mod paper_turnout;
mod rail_velocity;
mod real_track;
mod recording;
mod recording_damage;
mod recover;
mod replay_scene;
mod routes;
mod run_limits;
mod run_scenarios;
mod scenario_files;
mod scenario_fuzz;
mod shipped_recordings;
mod static_equilibrium;
mod studies;
mod turnout;
mod turnout_convergence;
mod uk_crossing;
mod validate_equals_run;
mod vehicle_topologies;
mod window;
