//! The run loop's derivative kernels (`plant/kernel.rs`): the hydraulic quarter car's plain
//! kernel, chosen when friction, stops, a damper table, valve limits and valve asymmetry are all
//! off, and the linear quarter car's, chosen for a strut without stops or damper table, give the
//! plant's own derivative and outputs bit for bit — at ordinary states, at the supply pressure
//! and the laminar band, at signed zeros and at non-finite values — and any of those elements
//! switched on sends the run to the full model's kernel, which is the plant's own methods bit
//! for bit too.

use nalgebra::SVector;
use susp_core::plant::params::{ALLEYNE_HEDRICK, HASHEMIPOUR_2014, PASSENGER_CAR, Preset};
use susp_core::plant::{
    DamperTable, HydraulicQuarterCar, Kernel, KernelUser, Outputs, Plant, QuarterCar, RoadSample,
    Stops, TyreContact,
};

type State = SVector<f64, 6>;

fn plant(preset: &Preset, contact: TyreContact) -> HydraulicQuarterCar {
    let mut car = preset.car;
    car.suspension.contact = contact;
    HydraulicQuarterCar {
        car,
        hyd: preset.hydraulic,
    }
}

/// States, commands and roads that reach every branch of the model: both spool directions and
/// x_v = ±0, the load pressure inside the laminar band around P_s, at ±P_s and past it, a tyre
/// in contact and one in flight, large travels, and NaN and ±∞ entries.
fn points(ps: f64) -> Vec<(State, f64, RoadSample)> {
    let specials = [0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    let mut out = Vec::new();
    let pressures = [
        0.0,
        1e6,
        -3e6,
        ps,
        -ps,
        ps - 50.0,
        ps + 3e4,
        2.0 * ps,
        -1.5 * ps,
    ];
    let spools = [0.0, -0.0, 4e-4, -4e-4, 2e-2, -1e-9];
    let bodies = [
        (0.0, 0.0, 0.0, 0.0),
        (0.05, 0.3, -0.02, -1.2),
        (-0.3, -2.0, 0.4, 5.0),
    ];
    for (i, &(zs, vs, zu, vu)) in bodies.iter().enumerate() {
        for (j, &p_l) in pressures.iter().enumerate() {
            for (k, &x_v) in spools.iter().enumerate() {
                let u = [5e-4, -5e-4, 0.0, 3e-2][(i + j + k) % 4];
                let road = RoadSample {
                    height: [0.0, 0.01, -0.05][(j + k) % 3],
                    velocity: [0.0, 0.2, -0.7][(i + k) % 3],
                };
                out.push((State::from([zs, vs, zu, vu, p_l, x_v]), u, road));
            }
        }
    }
    // One special value in each state, the command and the road in turn.
    let base = out[7];
    for s in specials {
        for i in 0..6 {
            let mut p = base;
            p.0[i] = s;
            out.push(p);
        }
        out.push((base.0, s, base.2));
        out.push((
            base.0,
            base.1,
            RoadSample {
                height: s,
                ..base.2
            },
        ));
        out.push((
            base.0,
            base.1,
            RoadSample {
                velocity: s,
                ..base.2
            },
        ));
    }
    out
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Every field of the outputs as bits (a NaN equals the same NaN).
fn output_bits(y: &Outputs) -> Vec<u64> {
    let mut v = vec![
        y.sprung_accel,
        y.sprung_velocity,
        y.pitch_accel,
        y.roll_accel,
    ];
    for c in &y.corners {
        v.extend([
            c.susp_travel,
            c.susp_velocity,
            c.tyre_deflection,
            c.tyre_force,
            c.static_load,
            c.actuator_force,
            c.stop_force,
            c.wheel_accel,
        ]);
    }
    let mut b = bits(&v);
    b.push(y.n_corners as u64);
    assert_eq!(y.semi_active, None);
    b.extend(
        y.valve
            .map(|v| u64::from(v.supply_exceeded) << 1 | u64::from(v.spool_saturated)),
    );
    b
}

/// What the kernel of the last lane computes at every point, and the kernel's type.
struct Probe<const N: usize>(Vec<(SVector<f64, N>, f64, RoadSample)>);

type Evaluated = (String, Vec<(Vec<u64>, Vec<u64>, Vec<u64>)>);

impl<const N: usize, P, const L: usize> KernelUser<N, P, L> for Probe<N>
where
    P: Plant<N, Input = f64, Road = RoadSample>,
{
    type Output = Evaluated;
    fn run<K: Kernel<N, P>>(self, kernels: [K; L]) -> Evaluated {
        let k = &kernels[L - 1];
        let values = self
            .0
            .iter()
            .map(|(x, u, r)| {
                let (dx, y) = k.derivative_outputs(x, u, r);
                (
                    bits(k.derivative(x, u, r).as_slice()),
                    bits(dx.as_slice()),
                    output_bits(&y),
                )
            })
            .collect();
        (core::any::type_name::<K>().to_string(), values)
    }
}

fn own_methods<const N: usize, P: Plant<N, Input = f64, Road = RoadSample>>(
    p: &P,
    pts: &[(SVector<f64, N>, f64, RoadSample)],
) -> Evaluated {
    let values = pts
        .iter()
        .map(|(x, u, r)| {
            let d = bits(p.derivative(x, u, r).as_slice());
            (d.clone(), d, output_bits(&p.outputs(x, u, r)))
        })
        .collect();
    ("own".to_string(), values)
}

/// The kernel `kind` of `P` named `name`, specialised (`true`) or not.
fn is_kernel(kind: &str, name: &str, specialised: bool) -> bool {
    kind.contains(name) && kind.ends_with(if specialised { "true>" } else { "false>" })
}

/// The points' first four states (the mechanics) with the command read as a force, N.
fn car_points(ps: f64) -> Vec<(SVector<f64, 4>, f64, RoadSample)> {
    points(ps)
        .into_iter()
        .map(|(x, u, r)| (x.fixed_rows::<4>(0).into_owned(), 1e6 * u, r))
        .collect()
}

#[test]
fn the_plain_kernel_is_the_plant_bit_for_bit() {
    for preset in [&ALLEYNE_HEDRICK, &HASHEMIPOUR_2014, &PASSENGER_CAR] {
        for contact in [TyreContact::Bilateral, TyreContact::Unilateral] {
            let p = plant(preset, contact);
            assert!(p.plain(), "{} is the papers' model", preset.name);
            let pts = points(p.hyd.ps);
            let (kind, got) = HydraulicQuarterCar::with_kernels([&p], Probe(pts.clone()));
            assert!(
                is_kernel(&kind, "HydraulicKernel", true),
                "{} runs on {kind}",
                preset.name
            );
            let (_, want) = own_methods(&p, &pts);
            for (i, (g, w)) in got.iter().zip(&want).enumerate() {
                assert_eq!(g, w, "{} {contact:?} at {:?}", preset.name, pts[i]);
            }
        }
    }
}

/// Switches one element of the model on.
type SwitchOn = fn(&mut HydraulicQuarterCar, &DamperTable);

#[test]
fn any_element_switched_on_runs_on_the_full_model() {
    let base = plant(&ALLEYNE_HEDRICK, TyreContact::Unilateral);
    let table = DamperTable::new(&[-1.0, 0.0, 1.0], &[-1500.0, 0.0, 900.0]).expect("valid");
    let variants: [(&str, SwitchOn); 9] = [
        ("coulomb friction", |p, _| p.hyd.friction.coulomb = 30.0),
        ("viscous friction", |p, _| p.hyd.friction.viscous = 50.0),
        ("bump stop", |p, _| {
            p.car.suspension.stops = Stops {
                bump_clearance: 0.05,
                ..Stops::NONE
            }
        }),
        ("rebound stop", |p, _| {
            p.car.suspension.stops = Stops {
                rebound_clearance: 0.08,
                ..Stops::NONE
            }
        }),
        ("damper table", |p, t| p.car.suspension.damper = Some(*t)),
        ("spool stroke", |p, _| p.hyd.valve.spool_max = 1e-3),
        ("command limit", |p, _| p.hyd.valve.command_max = 1e-3),
        ("asymmetric valve", |p, _| p.hyd.gamma_neg *= 0.9),
        ("signed zero beta", |p, _| {
            p.hyd.beta = 0.0;
            p.hyd.beta_neg = -0.0;
        }),
    ];
    let pts = points(base.hyd.ps);
    for (name, switch_on) in variants {
        let mut p = base;
        switch_on(&mut p, &table);
        assert!(!p.plain(), "{name}");
        let (kind, got) = HydraulicQuarterCar::with_kernels([&base, &p], Probe(pts.clone()));
        assert!(is_kernel(&kind, "HydraulicKernel", false), "{name}: {kind}");
        assert_eq!(got, own_methods(&p, &pts).1, "{name}");
    }
}

#[test]
fn the_linear_quarter_cars_kernel_is_the_plant_bit_for_bit_with_or_without_stops_and_table() {
    let table = DamperTable::new(&[-1.0, 0.0, 1.0], &[-1500.0, 0.0, 900.0]).expect("valid");
    let pts = car_points(ALLEYNE_HEDRICK.hydraulic.ps);
    for preset in [&ALLEYNE_HEDRICK, &HASHEMIPOUR_2014, &PASSENGER_CAR] {
        for contact in [TyreContact::Bilateral, TyreContact::Unilateral] {
            let linear = QuarterCar {
                p: plant(preset, contact).car,
            };
            let mut stops = linear;
            stops.p.suspension.stops = Stops {
                bump_clearance: 0.05,
                ..Stops::NONE
            };
            let mut damper = linear;
            damper.p.suspension.damper = Some(table);
            for (car, specialised) in [(linear, true), (stops, false), (damper, false)] {
                let (kind, got) = QuarterCar::with_kernels([&linear, &car], Probe(pts.clone()));
                assert!(
                    is_kernel(&kind, "QuarterCarKernel", specialised),
                    "{} runs on {kind}",
                    preset.name
                );
                assert_eq!(
                    got,
                    own_methods(&car, &pts).1,
                    "{} {contact:?}",
                    preset.name
                );
            }
        }
    }
}
