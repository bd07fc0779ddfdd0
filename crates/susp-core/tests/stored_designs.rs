//! The LQ design the parser keeps is the one the engine used to solve for itself from the
//! validated scenario (the nominal model, behind the simulated vehicle's corner actuators on a
//! multi-corner body, sampled at the law's rate), and a design of the wrong size is an error
//! of the run, not a panic.

use susp_core::control::LqModel;
use susp_core::engine::{self, Error, Hooks};
use susp_core::plant::{Actuated, FullCar, HalfCar, QuarterCar};
use susp_core::scenario::{BodyParams, ControllerKind, LqDesign, LqProblem, LqSpec, Scenario};

const FULL_CAR_LQR: &str = include_str!("../../../scenarios/mpc/full-car-bump-lqr.toml");
const INNER_MPC: &str = include_str!("../../../scenarios/mpc/bump-mpc-force-actuator.toml");

fn parse(text: &str) -> Scenario {
    Scenario::parse(text, None).unwrap()
}

/// The full (or half) car's LQR scenario, with lagging corner actuators when `lag`.
fn corners(half: bool, lag: bool) -> Scenario {
    let mut text = FULL_CAR_LQR.to_owned();
    if half {
        text = text
            .replace("\"full-car\"", "\"half-car\"")
            .replace("\"ifac-2008\"", "\"ifac-2008-half\"");
    }
    if lag {
        text = text.replace("[road]", "actuator_tau = 0.004\n\n[road]");
    }
    parse(&text)
}

/// The law's rate, Hz.
fn rate(scn: &Scenario) -> f64 {
    scn.controller.rate.unwrap_or(1.0 / scn.sim.dt)
}

#[test]
fn multi_corner_designs_are_the_actuated_nominal_models() {
    for (half, lag) in [(false, false), (false, true), (true, false), (true, true)] {
        let scn = corners(half, lag);
        let ControllerKind::Lq(LqSpec {
            law: LqDesign::Lqr {
                weights, design, ..
            },
            inner: None,
        }) = &*scn.controller.kind
        else {
            panic!("an lqr scenario");
        };
        let (act, period) = (scn.vehicle.actuator, 1.0 / rate(&scn));
        let same = match (scn.controller.nominal.body, lag) {
            (Some(BodyParams::Full(p)), false) => {
                let m = Actuated::new(FullCar::new(p), act);
                design.corners::<14, 4>()
                    == Some(&LqModel::linearised(&m, weights, period).unwrap())
            }
            (Some(BodyParams::Full(p)), true) => {
                let m = Actuated::new(FullCar::new(p), act);
                design.corners::<18, 4>()
                    == Some(&LqModel::linearised(&m, weights, period).unwrap())
            }
            (Some(BodyParams::Half(p)), false) => {
                let m = Actuated::new(HalfCar::new(p), act);
                design.corners::<8, 2>() == Some(&LqModel::linearised(&m, weights, period).unwrap())
            }
            (Some(BodyParams::Half(p)), true) => {
                let m = Actuated::new(HalfCar::new(p), act);
                design.corners::<10, 2>()
                    == Some(&LqModel::linearised(&m, weights, period).unwrap())
            }
            (None, _) => false,
        };
        assert!(same, "half {half}, lag {lag}");
        assert!(design.quarter().is_none());
    }
}

#[test]
fn inner_loop_design_is_sampled_at_the_engines_law_rate() {
    let scn = parse(INNER_MPC);
    let ControllerKind::Lq(LqSpec {
        law: LqDesign::Mpc { cfg, design },
        inner: Some((_, every)),
    }) = &*scn.controller.kind
    else {
        panic!("an mpc over an inner loop");
    };
    let law_rate = rate(&scn) / f64::from(*every);
    let car = QuarterCar {
        p: scn.controller.nominal.car,
    };
    let want = LqModel::linearised(&car, &cfg.weights, 1.0 / law_rate).unwrap();
    assert_eq!(design.quarter(), Some(&want));
}

#[test]
fn a_design_of_another_model_is_an_error_of_the_run() {
    let mut scn = corners(false, false);
    let quarter = parse(INNER_MPC);
    let ControllerKind::Lq(LqSpec {
        law: LqDesign::Mpc { design, .. },
        ..
    }) = &*quarter.controller.kind
    else {
        panic!("an mpc over an inner loop");
    };
    let wrong: LqProblem = design.clone();
    if let ControllerKind::Lq(LqSpec {
        law: LqDesign::Lqr { design, .. },
        ..
    }) = std::sync::Arc::make_mut(&mut scn.controller.kind)
    {
        *design = wrong;
    }
    let e = engine::run(&scn, &mut [], &mut Hooks::default()).unwrap_err();
    assert!(matches!(e, Error::Design("lqr")), "{e}");
}
