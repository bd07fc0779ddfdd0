//! The core's integration tests, as modules of one test binary: one link instead of one a
//! file keeps the test build of a fresh clone within its time (`cargo test -p susp-core --test
//! integration <module>` runs one file's tests). `reproduce_alleyne_hedrick.rs` stays a binary
//! of its own, since its report names its command.

mod common;

mod accuracy;
mod bump_stops;
mod compose;
mod corner_actuator;
mod corner_model;
mod damper_table;
mod finite_roads;
mod force_tracking;
mod full_car;
mod harmonic_spline;
mod hashemipour;
mod hinf;
mod hydraulic;
mod hydraulic_seam;
mod integrators;
mod iso8608;
mod kernels;
mod layout;
mod linear;
mod metrics;
mod model_inversion;
mod mpc;
mod mpc_corners;
mod mpc_inner;
mod mpc_solvers;
mod mr_damper;
mod parallel_track;
mod quarter_car;
mod quarter_car_actuator;
mod riccati;
mod road_api;
mod road_kinds;
mod road_profile;
mod run_estimate;
mod scenario_errors;
mod semi_active;
mod stored_designs;
mod studies;
mod study_samples;
mod sweep;
mod tyre_contact;
mod wk;
mod zhang_2007;
