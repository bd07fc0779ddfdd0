//! The quarter car as a one-corner model: the one sky-hook law on every corner model against the
//! body-corner velocities of the papers' kinematics, and the corner mechanics every model now
//! shares against the equations of motion written out by hand.

use nalgebra::SVector;
use susp_core::control::{Context, Controller, Skyhook};
use susp_core::plant::full_car::IFAC_2008;
use susp_core::plant::half_car::IFAC_2008_HALF;
use susp_core::plant::params::ALLEYNE_HEDRICK;
use susp_core::plant::{CornerModel, FullCar, HalfCar, Plant, QuarterCar, RoadSample};

/// The command and `/control` signals of `law` at state `x` on a flat road.
fn command<const N: usize, P: Plant<N>, L: Controller<N, P>>(
    plant: &P,
    law: &mut L,
    x: &SVector<f64, N>,
) -> (P::Input, Vec<&'static str>, Vec<f64>) {
    let road = P::Road::default();
    let u0 = P::Input::default();
    let y = plant.outputs(x, &u0, &road);
    let cx = Context {
        t: 0.0,
        dt: 1e-3,
        x,
        y: &y,
        road: &road,
    };
    let u = law.update(&cx).expect("sky-hook has no failure");
    let names = law.signals().iter().map(|s| s.name).collect();
    let mut values = vec![0.0; law.signals().len()];
    law.signal_values(&mut values);
    (u, names, values)
}

#[test]
fn skyhook_on_the_quarter_car_is_minus_c_sky_times_the_body_velocity() {
    let car = QuarterCar {
        p: ALLEYNE_HEDRICK.car,
    };
    let x = SVector::from([0.01, -0.37, 0.002, 0.9]);
    let (u, names, values) = command(&car, &mut Skyhook::new(3000.0, car), &x);
    assert_eq!(u, -3000.0 * -0.37);
    assert_eq!(names, ["f_des"]);
    assert_eq!(values, [u]);
}

#[test]
fn skyhook_on_the_full_car_is_minus_c_sky_times_each_body_corner_velocity() {
    let car = FullCar::new(IFAC_2008);
    let (th, thd, ph, phd, zd) = (0.03_f64, -0.4_f64, -0.02_f64, 0.7_f64, 0.25);
    let mut x = SVector::<f64, 14>::zeros();
    (x[1], x[2], x[3], x[4], x[5]) = (zd, th, thd, ph, phd);
    let c = 2500.0;
    let (u, names, values) = command(&car, &mut Skyhook::new(c, car), &x);
    // IFAC 2008: z_si' = z' + x_i θ' cos θ + y_i φ' cos φ, x_i = (a, a, −b, −b), y_i = (d, −c, d, −c).
    let p = IFAC_2008;
    let xs = [p.a, p.a, -p.b, -p.b];
    let ys = [p.d, -p.c, p.d, -p.c];
    for i in 0..4 {
        let v = zd + xs[i] * thd * th.cos() + ys[i] * phd * ph.cos();
        assert!(
            (u[i] + c * v).abs() <= 1e-12 * c,
            "corner {i}: {} vs {}",
            u[i],
            -c * v
        );
    }
    assert_eq!(names, ["f_des_1", "f_des_2", "f_des_3", "f_des_4"]);
    assert_eq!(values, u);
}

#[test]
fn skyhook_on_the_half_car_uses_the_pitch_plane_corners() {
    let car = HalfCar::new(IFAC_2008_HALF);
    let (th, thd, zd) = (-0.05_f64, 0.6_f64, -0.1);
    let mut x = SVector::<f64, 8>::zeros();
    (x[1], x[2], x[3]) = (zd, th, thd);
    let (u, names, _) = command(&car, &mut Skyhook::new(1000.0, car), &x);
    let p = IFAC_2008_HALF;
    for (i, arm) in [p.a, -p.b].into_iter().enumerate() {
        let v = zd + arm * thd * th.cos();
        assert!((u[i] + 1000.0 * v).abs() <= 1e-9, "corner {i}");
    }
    assert_eq!(names, ["f_des_1", "f_des_2"]);
}

#[test]
fn the_quarter_cars_corner_view_is_its_sprung_and_unsprung_mass() {
    let car = QuarterCar {
        p: ALLEYNE_HEDRICK.car,
    };
    let x = SVector::from([0.01, -0.2, 0.003, 0.5]);
    let m = car.motion(&x);
    assert_eq!((m.zs, m.vs, m.zu, m.vu), ([0.01], [-0.2], [0.003], [0.5]));
    assert_eq!(car.heave(&x), (0.01, -0.2));
    assert_eq!(car.body_mass(), ALLEYNE_HEDRICK.car.ms);
}

#[test]
fn the_shared_corner_gives_the_quarter_cars_equations_of_motion() {
    // m_s z_s'' = −k_s r − b_s r' + F,  m_u z_u'' = k_s r + b_s r' − k_t δ − b_t δ' − F
    // (bilateral tyre, no stops: the papers' linear model), with a tyre damping b_t ≠ 0.
    let mut p = ALLEYNE_HEDRICK.car;
    p.bt = 250.0;
    p.suspension = susp_core::plant::Suspension::LINEAR;
    let car = QuarterCar { p };
    let x = SVector::from([0.012, -0.31, -0.004, 0.77]);
    let road = RoadSample {
        height: 0.003,
        velocity: -0.2,
    };
    let f = 420.0;
    let (r, rd) = (x[0] - x[2], x[1] - x[3]);
    let (d, dd) = (x[2] - road.height, x[3] - road.velocity);
    let a_s = (-p.ks * r - p.bs * rd + f) / p.ms;
    let a_u = (p.ks * r + p.bs * rd - p.kt * d - p.bt * dd - f) / p.mu;
    let dx = car.derivative(&x, &f, &road);
    assert!(
        (dx[1] - a_s).abs() <= 1e-12 * a_s.abs().max(1.0),
        "{} vs {a_s}",
        dx[1]
    );
    assert!(
        (dx[3] - a_u).abs() <= 1e-12 * a_u.abs().max(1.0),
        "{} vs {a_u}",
        dx[3]
    );
    let y = car.outputs(&x, &f, &road);
    let c = y.corners[0];
    assert_eq!((y.sprung_accel, c.wheel_accel), (dx[1], dx[3]));
    assert!((c.tyre_force - (p.kt * d + p.bt * dd)).abs() <= 1e-9);
    assert_eq!(
        (c.susp_travel, c.tyre_deflection, c.actuator_force),
        (r, d, f)
    );
}
