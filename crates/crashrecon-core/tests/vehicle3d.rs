//! Tests of the 3D vehicle model (`model: 3d`, `src/vehicle3d.rs`), each named by the
//! physical claim it checks against a closed form or a physical expectation.

use crashrecon_core::body3d::{Quat, Vec3};
use crashrecon_core::results::{SimResult, Status};
use crashrecon_core::spec::ScenarioSpec;
use crashrecon_core::vehicle3d::Body3d;
use crashrecon_core::{simulate, Model, Simulation, State, G};
use serde_json::{json, Value};
use std::f64::consts::TAU;

const MASS: f64 = 1500.0;
const IZ: f64 = 2400.0;
const IX: f64 = 550.0;
const IY: f64 = 2200.0;

/// A symmetric car (a = b) with given suspension rates and no damping unless asked.
fn car3d(speed: f64, cg_height: f64, track: f64, spring: f64, damping: f64) -> Value {
    json!({
        "name": "car", "mass": MASS, "yaw_inertia": IZ,
        "cg_to_front_axle": 1.35, "wheelbase": 2.7, "track_front": track, "track_rear": track,
        "cg_height": cg_height,
        "outline": {"rectangle": {"length": 4.5, "width": track + 0.3, "front_overhang": 0.9}},
        "tires": [{"alpha_max": 0.15}],
        "rolling_resistance": 0.012,
        "initial": {"x": 0.0, "y": 0.0, "heading": 0.0, "speed": speed},
        "model": "3d",
        "body3d": {
            "roll_inertia": IX, "pitch_inertia": IY,
            "front": {"spring_rate": spring, "damping": damping, "tire_rate": 2.0e5},
            "rear": {"spring_rate": spring, "damping": damping, "tire_rate": 2.0e5}
        }
    })
}

fn scenario(vehicle: Value, mu: f64) -> Value {
    json!({"vehicles": [vehicle], "road": {"mu": mu}, "contact": {"enabled": false},
           "options": {"t_max": 10.0, "record_interval": 0.01}})
}

fn model(v: Value) -> Model {
    let spec: ScenarioSpec = serde_json::from_value(v).expect("valid spec json");
    Model::new(spec).expect("valid model")
}

fn run(v: Value) -> SimResult {
    simulate(&model(v))
}

fn body(model: &Model) -> &Body3d {
    model.vehicles[0].body3d.as_deref().expect("3D vehicle")
}

/// Corner series rate k = k_s k_t / (k_s + k_t).
fn series(spring: f64) -> f64 {
    spring * 2.0e5 / (spring + 2.0e5)
}

/// Times of upward zero crossings of x(t) − mean.
fn period(t: &[f64], x: &[f64]) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let mut ups = Vec::new();
    for k in 1..x.len() {
        let (a, b) = (x[k - 1] - mean, x[k] - mean);
        if a < 0.0 && b >= 0.0 {
            ups.push(t[k - 1] + (t[k] - t[k - 1]) * (-a) / (b - a));
        }
    }
    assert!(ups.len() >= 3, "too few oscillations: {}", ups.len());
    (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64
}

/// Step a perturbed state with frictionless tires and record (t, z, roll, pitch).
fn free_oscillation(perturb: impl Fn(&mut State)) -> (Model, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut c = car3d(0.0, 0.55, 1.5, 30_000.0, 0.0);
    c["tires"] = json!([{"alpha_max": 0.15, "friction_scale": 0.0}]);
    let m = model(scenario(c, 0.8));
    let mut state = State::initial(&m);
    perturb(&mut state);
    let (mut t, mut z, mut roll, mut pitch) = (vec![], vec![], vec![], vec![]);
    {
        let mut sim = Simulation::from_state(&m, state);
        for _ in 0..2000 {
            sim.step();
            let s3 = sim.state().vehicles[0].body3d.expect("3D state");
            let (r, p) = body(&m).roll_pitch(&s3);
            t.push(sim.state().time);
            z.push(s3.body.position_w.z);
            roll.push(r);
            pitch.push(p);
        }
    }
    (m, t, z, roll, pitch)
}

#[test]
fn a_3d_car_on_level_ground_carries_its_static_corner_loads_and_stays_at_its_ride_height() {
    let m = model(scenario(car3d(0.0, 0.55, 1.5, 30_000.0, 3000.0), 0.8));
    let mut sim = Simulation::new(&m);
    for _ in 0..10 {
        sim.step();
    }
    let loads: Vec<f64> = sim.workspace().vehicles[0].wheels.iter().map(|w| w.load).collect();
    let total: f64 = loads.iter().sum();
    assert!((total - MASS * G).abs() < 1e-6 * MASS * G, "sum of corner loads {total} vs m g {}", MASS * G);
    for l in &loads {
        assert!((l - MASS * G / 4.0).abs() < 1e-6 * MASS * G, "corner load {l}");
    }
    let z = sim.state().vehicles[0].body3d.unwrap().body.position_w.z;
    assert!((z - 0.55).abs() < 1e-6, "CG height {z}");
    assert!(sim.state().vehicles[0].at_rest);
    // static sag of the spring: F0 / k_s
    let c = &body(&m).corners[0];
    assert!((c.static_compression - MASS * G / 4.0 / 30_000.0).abs() < 1e-12);
}

#[test]
fn heave_oscillates_at_the_closed_form_frequency_of_the_four_corners() {
    let (_, t, z, _, _) = free_oscillation(|s| s.vehicles[0].body3d.as_mut().unwrap().body.position_w.z -= 0.02);
    let expected = TAU / (4.0 * series(30_000.0) / MASS).sqrt();
    let measured = period(&t, &z);
    assert!((measured - expected).abs() < 0.01 * expected, "heave period {measured} s vs {expected} s");
}

#[test]
fn roll_and_pitch_oscillate_at_their_closed_form_frequencies_with_the_gravity_term() {
    // about the CG with no tire side force: ω² = (K − m g h′)/I, K = Σ k t²/2 (roll) or
    // Σ 2 k x² (pitch), h′ the CG height above the corner points
    let (m, t, _, roll, _) = free_oscillation(|s| {
        let b = &mut s.vehicles[0].body3d.as_mut().unwrap().body;
        b.orientation = Quat::from_axis_angle(Vec3::new(1.0, 0.0, 0.0), 0.02).mul(b.orientation);
    });
    let k = series(30_000.0);
    let h = -body(&m).corners[0].point_b.z;
    let roll_expected = TAU / ((2.0 * k * 1.5 * 1.5 / 2.0 - MASS * G * h) / IX).sqrt();
    let roll_measured = period(&t, &roll);
    assert!((roll_measured - roll_expected).abs() < 0.02 * roll_expected, "roll period {roll_measured} vs {roll_expected}");

    let (_, t, _, _, pitch) = free_oscillation(|s| {
        let b = &mut s.vehicles[0].body3d.as_mut().unwrap().body;
        b.orientation = Quat::from_axis_angle(Vec3::new(0.0, 1.0, 0.0), 0.01).mul(b.orientation);
    });
    let pitch_expected = TAU / ((4.0 * k * 1.35 * 1.35 - MASS * G * h) / IY).sqrt();
    let pitch_measured = period(&t, &pitch);
    assert!((pitch_measured - pitch_expected).abs() < 0.02 * pitch_expected, "pitch period {pitch_measured} vs {pitch_expected}");
}

#[test]
fn mechanical_energy_never_grows_without_input() {
    // undamped springs, frictionless tires: energy is only exchanged (semi-implicit Euler
    // keeps it bounded); a heave, roll and pitch perturbation together
    let (m, _, _, _, _) = free_oscillation(|_| {});
    let mut state = State::initial(&m);
    {
        let b = &mut state.vehicles[0].body3d.as_mut().unwrap().body;
        b.position_w.z -= 0.03;
        b.orientation = Quat::from_yaw_pitch_roll(0.0, 0.015, 0.03).mul(b.orientation);
    }
    let b3 = body(&m);
    let e0 = b3.energy(&state.vehicles[0].body3d.unwrap(), &m.terrain);
    let e_static = b3.energy(&State::initial(&m).vehicles[0].body3d.unwrap(), &m.terrain);
    let oscillation = e0 - e_static;
    assert!(oscillation > 10.0, "{oscillation}");
    let mut sim = Simulation::from_state(&m, state);
    let mut worst: f64 = 0.0;
    for _ in 0..5000 {
        sim.step();
        let e = b3.energy(&sim.state().vehicles[0].body3d.unwrap(), &m.terrain);
        worst = worst.max(e - e0);
    }
    // bounded: never more than 2 % of the oscillation energy above the start, no drift
    assert!(worst < 0.02 * oscillation, "energy rose by {worst} J of {oscillation} J");

    // with damping and tire friction, a coasting, turning car only loses energy
    let mut c = car3d(15.0, 0.55, 1.5, 30_000.0, 2500.0);
    c["inputs"] = json!({"steer": {"at": [0.0, 0.5, 1.0], "value": [0.0, 0.0, 0.08]}});
    let m = model(scenario(c, 0.9));
    let b3 = body(&m);
    let mut sim = Simulation::new(&m);
    let mut last = b3.energy(&sim.state().vehicles[0].body3d.unwrap(), &m.terrain);
    let first = last;
    for _ in 0..2500 {
        sim.step();
        let e = b3.energy(&sim.state().vehicles[0].body3d.unwrap(), &m.terrain);
        assert!(e <= last + 1e-3 * first.max(1.0) * 1e-3, "energy grew from {last} to {e}");
        last = e;
    }
    assert!(last < first);
}

#[test]
fn steady_state_roll_angle_is_m_ay_h_over_roll_stiffness_minus_m_g_h() {
    // φ = m a_y h′ / (K_φ − m g h′), K_φ = Σ_axles k t²/2 with the anti-roll bars k_arb t²
    let spring = 30_000.0;
    let arb = 8_000.0;
    let mut c = car3d(15.0, 0.55, 1.5, spring, 3000.0);
    c["body3d"]["front"]["anti_roll_rate"] = json!(arb);
    c["inputs"] = json!({"steer": {"at": [0.0, 1.0], "value": [0.0, 0.06]},
                         "follow_speed": {"target": {"at": [0.0], "value": [15.0]}, "time_constant": 0.5}});
    let m = model(scenario(c, 0.9));
    let b3 = body(&m);
    let mut sim = Simulation::new(&m);
    for _ in 0..3000 {
        sim.step();
    }
    let vs = &sim.state().vehicles[0];
    let s3 = vs.body3d.unwrap();
    let (roll, _) = b3.roll_pitch(&s3);
    // lateral acceleration of the steady turn: V r (speed times yaw rate)
    let ay = vs.velocity_w.norm() * vs.yaw_rate;
    let h = -b3.corners[0].point_b.z;
    let k = series(spring);
    // the bar acts on the spring travel, k_arb (k/k_s)² in terms of the corner deflection
    let share = k / spring;
    let k_phi = 2.0 * k * 1.5 * 1.5 / 2.0 + arb * share * share * 1.5 * 1.5;
    let expected = MASS * ay * h / (k_phi - MASS * G * h);
    assert!(ay > 2.0, "a_y = {ay}");
    assert!(roll > 0.0, "a left turn rolls the car onto its right side: {roll}");
    assert!((roll - expected).abs() < 0.03 * expected, "roll {roll} rad vs closed form {expected} rad (a_y {ay})");
}

#[test]
fn low_speed_full_ackermann_turning_radius_of_a_3d_car_is_wheelbase_over_steer_within_1_percent() {
    let (l, delta): (f64, f64) = (2.7, 0.08);
    let mut c = car3d(1.5, 0.55, 1.5, 30_000.0, 3000.0);
    c["steering"] = json!({"ackermann": 1.0});
    c["inputs"] = json!({"steer": {"at": [0.0], "value": [delta]},
                         "follow_speed": {"target": {"at": [0.0], "value": [1.5]}, "time_constant": 0.5}});
    let mut s = scenario(c, 0.8);
    s["options"]["t_max"] = json!(30.0);
    let r = run(s);
    let h = &r.history.vehicles[0];
    // rear-axle centre, x = −b on the body axis
    let rear = |k: usize| (h.x[k] - 1.35 * h.heading[k].cos(), h.y[k] - 1.35 * h.heading[k].sin());
    let n = h.x.len();
    let pts = [rear(n / 3), rear(n / 2), rear(2 * n / 3)];
    let d = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).hypot(a.1 - b.1);
    let (a, b, cc) = (d(pts[0], pts[1]), d(pts[1], pts[2]), d(pts[2], pts[0]));
    let area2 = ((pts[1].0 - pts[0].0) * (pts[2].1 - pts[0].1) - (pts[2].0 - pts[0].0) * (pts[1].1 - pts[0].1)).abs();
    let radius = a * b * cc / (2.0 * area2);
    let expected = l / delta.tan();
    assert!((radius - expected).abs() < 0.01 * expected, "radius {radius} m vs L/tan δ {expected} m");
}

#[test]
fn a_braked_3d_car_parked_on_a_10_percent_grade_or_cross_slope_stays_put_and_an_unbraked_one_rolls_away() {
    let theta = 0.1_f64.atan();
    for (downhill, braked, should_move) in [(0.0, true, false), (std::f64::consts::FRAC_PI_2, false, false), (0.0, false, true)] {
        // the car faces +X; downhill along +X is a grade, along +Y a cross-slope
        let mut c = car3d(0.0, 0.55, 1.5, 30_000.0, 3000.0);
        if braked {
            c["inputs"] = json!({"brake": [{"at": [0.0], "value": [1.0]}]});
        }
        let mut s = scenario(c, 0.8);
        s["road"]["grade"] = json!({"angle": theta, "downhill_direction": downhill});
        s["options"]["t_max"] = json!(5.0);
        let r = run(s);
        let moved = r.vehicles[0].rest_pose[0].hypot(r.vehicles[0].rest_pose[1]);
        if should_move {
            assert!(moved > 1.0, "an unbraked car on a 10 % grade rolls: moved {moved} m");
        } else {
            // the CG shifts as the body settles on its springs across the slope (roll of
            // m g sinθ h′ / K_φ ≈ 0.014 rad, 8 mm at h′ = 0.55 m); the tires do not slide
            assert!(moved < 0.02, "downhill {downhill}, braked {braked}: moved {moved} m");
            assert_eq!(r.status, Status::AtRest);
        }
    }
}

/// A grid along X (4 rows along Y from −10 to 20 m) with heights h(x).
fn terrain_x(x0: f64, dx: f64, heights: &[f64]) -> Value {
    let row: Vec<f64> = heights.to_vec();
    json!({"grid": {"origin": [x0, -10.0], "spacing": [dx, 10.0], "heights": [row.clone(), row.clone(), row.clone(), row]}})
}

#[test]
fn a_kerb_strike_gives_the_body_an_upward_impulse() {
    // a 12 cm kerb, a 5 cm ramp at x = 10 m, crossed at 6 m/s
    let mut heights = vec![0.0; 401];
    for (i, h) in heights.iter_mut().enumerate() {
        if i as f64 * 0.05 - 5.0 >= 10.0 {
            *h = 0.12;
        }
    }
    let mut s = scenario(car3d(6.0, 0.55, 1.5, 30_000.0, 3000.0), 0.8);
    s["terrain"] = terrain_x(-5.0, 0.05, &heights);
    s["vehicles"][0]["initial"]["x"] = json!(5.0);
    let m = model(s);
    let mut sim = Simulation::new(&m);
    let mut vz_max: f64 = 0.0;
    let mut peak_front: f64 = 0.0;
    for _ in 0..1000 {
        sim.step();
        let vz = sim.state().vehicles[0].body3d.unwrap().body.velocity_w.z;
        vz_max = vz_max.max(vz);
        peak_front = peak_front.max(sim.workspace().vehicles[0].wheels[0].load);
    }
    let static_front = MASS * G / 4.0;
    assert!(peak_front > 2.0 * static_front, "front load peak {peak_front} N vs static {static_front} N");
    assert!(vz_max > 0.1, "upward CG speed from the strike {vz_max} m/s");
    // and the car ends on top of the kerb at its ride height
    let z = sim.state().vehicles[0].body3d.unwrap().body.position_w.z;
    assert!(sim.state().vehicles[0].position_w.x > 12.0 && (z - 0.67).abs() < 0.03, "x {}, z {z}", sim.state().vehicles[0].position_w.x);
}

#[test]
fn a_car_driven_off_a_2_m_embankment_lands_and_comes_to_rest_on_its_wheels() {
    // level to x = 10 m, a 2 m drop over 0.2 m, level below; brakes on from 2 s
    let heights: Vec<f64> = (0..101).map(|i| if (i as f64) * 0.2 - 5.0 <= 10.0 { 0.0 } else { -2.0 }).collect();
    let mut c = car3d(10.0, 0.55, 1.5, 30_000.0, 3000.0);
    c["inputs"] = json!({"brake": [{"at": [0.0, 2.0, 2.2], "value": [0.0, 0.0, 1.0]}]});
    let mut s = scenario(c, 0.8);
    s["terrain"] = terrain_x(-5.0, 0.2, &heights);
    s["options"]["t_max"] = json!(15.0);
    let m = model(s);
    let r = simulate(&m);
    assert_eq!(r.status, Status::AtRest);
    let h = &r.history.vehicles[0];
    let z_end = *h.heave.last().unwrap();
    assert!((z_end - (-2.0 + 0.55)).abs() < 0.03, "rest height {z_end}");
    assert!(h.roll.last().unwrap().abs() < 0.05 && h.pitch.last().unwrap().abs() < 0.05);
    let peak = h.wheel_load.iter().flat_map(|l| l.iter()).fold(0.0_f64, |a, &b| a.max(b));
    assert!(peak > 2.0 * MASS * G / 4.0, "landing load {peak} N");
    assert!(r.vehicles[0].rest_pose[0] > 15.0, "rest x {}", r.vehicles[0].rest_pose[0]);
}

/// Largest |roll| of a J-turn at 25 m/s on μ = 1 with a CG height and track, and the run.
fn j_turn(cg_height: f64, track: f64) -> (f64, SimResult) {
    let mut c = car3d(25.0, cg_height, track, 30_000.0, 3000.0);
    c["body3d"]["body_height"] = json!(cg_height + 0.8);
    // anti-roll bars for a roll gradient of a passenger car (about 5 °/g)
    c["body3d"]["front"]["anti_roll_rate"] = json!(20_000.0);
    c["body3d"]["rear"]["anti_roll_rate"] = json!(10_000.0);
    c["inputs"] = json!({"steer": {"at": [0.0, 0.3, 0.5], "value": [0.0, 0.0, 0.3]}});
    let mut s = scenario(c, 1.0);
    s["options"]["t_max"] = json!(20.0);
    let r = run(s);
    assert!(r.status != Status::NumericalFailure);
    (r.history.vehicles[0].roll.iter().fold(0.0_f64, |a, &b| a.max(b.abs())), r)
}

#[test]
fn a_j_turn_rolls_a_car_whose_static_stability_factor_is_below_mu_and_not_one_above() {
    // static stability factor t / 2h against the tires' μ = 1: 0.72 rolls over, 1.6 does not
    // (with this roll stiffness the J-turn's threshold lies between SSF 1.15 and 1.25: the
    // roll overshoot of the step steer tips cars somewhat above SSF = μ)
    let (high, rolled) = j_turn(0.9, 1.3);
    let (low, upright) = j_turn(0.5, 1.6);
    assert!(high > std::f64::consts::FRAC_PI_2, "SSF 0.72: max roll {high} rad");
    assert!(low < 0.2, "SSF 1.6: max roll {low} rad");
    // the rolled car tumbles to rest on its side or roof (body–ground contact), the other on its wheels
    assert_eq!(rolled.status, Status::AtRest);
    let last_roll = rolled.history.vehicles[0].roll.last().copied().unwrap();
    let (roll_end, pitch_end) = (last_roll.abs(), rolled.history.vehicles[0].pitch.last().unwrap().abs());
    assert!(roll_end > 1.2 || pitch_end > 1.2, "rolled car rests at roll {last_roll}, pitch {pitch_end}");
    // (the other, unbraked, spins out and rolls on upright)
    assert!(upright.history.vehicles[0].roll.last().unwrap().abs() < 0.05);
}

#[test]
fn two_3d_cars_in_a_t_bone_exchange_horizontal_momentum_and_come_to_rest() {
    // the struck car stands across the striking car's path; automatic contact on the footprints
    let mut striking = car3d(14.0, 0.55, 1.5, 30_000.0, 3000.0);
    striking["initial"] = json!({"x": -6.0, "y": 0.0, "heading": 0.0, "speed": 14.0});
    let mut struck = car3d(0.0, 0.55, 1.5, 30_000.0, 3000.0);
    struck["name"] = json!("struck");
    struck["initial"] = json!({"x": 0.0, "y": 0.0, "heading": std::f64::consts::FRAC_PI_2, "speed": 0.0});
    let s = json!({"vehicles": [striking, struck], "road": {"mu": 0.8}, "options": {"t_max": 10.0}});
    let m = model(s);
    let momentum = |sim: &Simulation| -> (f64, f64) {
        let v: Vec<_> = sim.state().vehicles.iter().map(|v| v.body3d.unwrap().body.velocity_w).collect();
        (MASS * (v[0].x + v[1].x), MASS * (v[0].y + v[1].y))
    };
    let mut sim = Simulation::new(&m);
    let mut checked = false;
    for _ in 0..5000 {
        let before = momentum(&sim);
        let n_before = sim.impacts().len();
        if !sim.step() {
            break;
        }
        if sim.impacts().len() > n_before && !checked {
            // over the impulse step the tires act for one step only: Σ m V changes by at most
            // their force × dt (≤ μ m g dt per car); the impulse itself conserves it
            let after = momentum(&sim);
            let tire_bound = 2.0 * 0.8 * MASS * G * 0.002 * 1.01;
            assert!((after.0 - before.0).abs() < tire_bound && (after.1 - before.1).abs() < tire_bound,
                "momentum {before:?} -> {after:?}");
            let v1 = sim.state().vehicles[1].body3d.unwrap().body.velocity_w;
            assert!(v1.x > 3.0, "the struck car is pushed along +X: {v1:?}");
            checked = true;
        }
    }
    assert!(checked, "no impact");
    assert_eq!(sim.status(), Some(Status::AtRest));
}

#[test]
fn a_speed_following_3d_car_holds_its_speed_up_a_terrain_slope_as_on_the_same_road_grade() {
    // a 6 % climb along +X, once as the road grade and once as a terrain grid: the driver's
    // feed-forward reads the ground's slope under the CG in both, so the speeds agree and the
    // car holds its target on the climb
    let theta = (0.06f64).atan();
    let follow = json!({"follow_speed": {"target": {"at": [0.0], "value": [15.0]}, "time_constant": 0.5}});
    let mut graded = scenario(car3d(15.0, 0.55, 1.5, 30_000.0, 3000.0), 0.9);
    graded["vehicles"][0]["inputs"] = follow.clone();
    graded["road"]["grade"] = json!({"angle": theta, "downhill_direction": std::f64::consts::PI});
    graded["options"]["t_max"] = json!(4.0);
    let mut gridded = scenario(car3d(15.0, 0.55, 1.5, 30_000.0, 3000.0), 0.9);
    gridded["vehicles"][0]["inputs"] = follow;
    let heights: Vec<f64> = (0..=20).map(|k| 0.06 * (-20.0 + 5.0 * k as f64)).collect();
    gridded["terrain"] = terrain_x(-20.0, 5.0, &heights);
    gridded["options"]["t_max"] = json!(4.0);
    let speed = |r: &SimResult| {
        let v = r.vehicles[0].final_velocity;
        v[0].hypot(v[1])
    };
    let (a, b) = (run(graded), run(gridded));
    assert!((speed(&a) - 15.0).abs() < 0.1, "on the road grade: {} m/s", speed(&a));
    assert!((speed(&b) - 15.0).abs() < 0.1, "on the terrain slope: {} m/s", speed(&b));
    assert!((speed(&a) - speed(&b)).abs() < 0.05, "{} vs {} m/s", speed(&a), speed(&b));
}
