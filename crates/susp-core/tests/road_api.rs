//! `engine::sample_road` (the road behind Python's `susp.road`): times outside the road's domain
//! are refused, the work of a filtered-noise road is bounded, the progress hook can stop it, and
//! the samples do not depend on the order of the times.

use susp_core::SimError;
use susp_core::engine::{self, Hooks, MAX_ROAD_GRID_VALUES, RoadError};

fn spec(keys: &str) -> susp_core::scenario::RoadSpec {
    let table: toml::Table = keys.parse().expect("test TOML");
    engine::road_from_table(&table, None).expect("valid road")
}

const NOISE: &str = "kind = \"iso8608\"\nclass = \"C\"\nspeed = 20.0\nmethod = \"filtered-noise\"";

#[test]
fn non_finite_negative_and_far_times_are_refused() {
    let sine = spec("kind = \"sine\"\namplitude = 0.01\nfrequency = 1.0");
    for bad in [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        1e30,
        1.000001e6,
        -1.0,
    ] {
        let err = engine::sample_road(&sine, &[0.0, bad], &mut Hooks::default()).unwrap_err();
        match err {
            RoadError::Time { index, max, .. } => assert_eq!((index, max), (1, 1e6)),
            other => panic!("{bad}: {other}"),
        }
        let msg = err.to_string();
        assert!(msg.contains("t[1]") && msg.contains("[0, 1e6] s"), "{msg}");
    }
    let (h, v) = engine::sample_road(&sine, &[0.0, 1e6], &mut Hooks::default()).unwrap();
    assert!(h.iter().chain(&v).all(|x| x.is_finite()));
}

#[test]
fn filtered_noise_work_is_bounded() {
    let fine = spec(&format!("{NOISE}\ndx = 1e-3"));
    // 1e6 s * 20 m/s / 1e-3 m = 2e10 grid values.
    match engine::sample_road(&fine, &[1e6], &mut Hooks::default()) {
        Err(RoadError::TooMuchWork { values, max, .. }) => {
            assert!(values > max && max == MAX_ROAD_GRID_VALUES)
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_progress_hook_stops_a_long_filtered_noise_road() {
    let noise = spec(NOISE);
    let mut calls = 0;
    let mut stop = |_: f64| {
        calls += 1;
        calls < 3
    };
    let mut hooks = Hooks {
        progress: Some(&mut stop),
    };
    // 1e9 grid values uninterrupted; the hook is asked every few million.
    match engine::sample_road(&noise, &[1e6], &mut hooks) {
        Err(RoadError::Simulation(SimError::Interrupted { time })) => {
            assert!(
                time > 0.0 && time < 2e4,
                "stopped long before 1e6 s: {time}"
            )
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(calls, 3);
}

#[test]
fn samples_do_not_depend_on_the_order_of_the_times() {
    let noise = spec(NOISE);
    let t = [400.0, 0.0, 3.0, 399.99, 1.5];
    let (h, v) = engine::sample_road(&noise, &t, &mut Hooks::default()).unwrap();
    for (i, &s) in t.iter().enumerate() {
        let (h1, v1) = engine::sample_road(&noise, &[s], &mut Hooks::default()).unwrap();
        assert_eq!((h1[0], v1[0]), (h[i], v[i]), "t = {s}");
    }
}
