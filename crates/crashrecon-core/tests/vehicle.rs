//! Vehicle-model tests of the steering geometry and the tire models, each named by the
//! physical claim it checks.

use crashrecon_core::batch::run_batch;
use crashrecon_core::results::{SimResult, Status};
use crashrecon_core::spec::ScenarioSpec;
use crashrecon_core::{simulate, Model, G};
use serde_json::{json, Value};

fn car(x: f64, y: f64, heading: f64, speed: f64) -> Value {
    json!({
        "name": "car", "mass": 1500.0, "yaw_inertia": 2400.0,
        "cg_to_front_axle": 1.2, "wheelbase": 2.7, "track_front": 1.5, "track_rear": 1.5,
        "cg_height": 0.55,
        "outline": {"rectangle": {"length": 4.5, "width": 1.8, "front_overhang": 0.9}},
        "tires": [{"alpha_max": 0.15}],
        "rolling_resistance": 0.012,
        "initial": {"x": x, "y": y, "heading": heading, "speed": speed}
    })
}

fn model(v: Value) -> Result<Model, crashrecon_core::ModelError> {
    let spec: ScenarioSpec = serde_json::from_value(v).expect("valid spec json");
    Model::new(spec)
}

fn run(v: Value) -> SimResult {
    simulate(&model(v).expect("valid model"))
}

/// The Sedan TMeasy parameters of LFDM (`24dof/data/json/Sedan/tmeasy.json`, MIT licence).
fn sedan_tmeasy() -> Value {
    json!({
        "nominal_load": 8562.8266,
        "long": {"slope": [142057.4736, 221755.19702], "peak_force": [7575.3614, 12808.276],
                 "peak_slip": [0.12, 0.15], "sliding_force": [4657.9208, 8625.3352],
                 "sliding_slip": [0.9, 0.95]},
        "lat": {"slope": [56024.8623, 103723.224], "peak_force": [6615.0404, 12509.947],
                "peak_slip": [0.38786, 0.38786], "sliding_force": [6091.5092, 11443.875],
                "sliding_slip": [0.82534, 0.91309]},
        "rolling_radius": 0.3266,
        "spin_inertia": 4.0
    })
}

/// The Sedan's nominal-load values with forces proportional to the load (X_2N = 2 X_N,
/// slips unchanged): a tire whose force/load ratios do not depend on the load.
fn load_linear_tmeasy() -> Value {
    let mut t = sedan_tmeasy();
    for dir in ["long", "lat"] {
        for key in ["slope", "peak_force", "sliding_force"] {
            let xn = t[dir][key][0].as_f64().unwrap();
            t[dir][key] = json!([xn, 2.0 * xn]);
        }
        for key in ["peak_slip", "sliding_slip"] {
            let sn = t[dir][key][0].as_f64().unwrap();
            t[dir][key] = json!([sn, sn]);
        }
    }
    t
}

fn scenario(vehicles: Vec<Value>) -> Value {
    json!({"vehicles": vehicles, "road": {"mu": 0.8}, "contact": {"enabled": false}})
}

/// Circumradius of three points.
fn circumradius(p: [(f64, f64); 3]) -> f64 {
    let d = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).hypot(a.1 - b.1);
    let (a, b, c) = (d(p[0], p[1]), d(p[1], p[2]), d(p[2], p[0]));
    let area2 = ((p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[1].1 - p[0].1)).abs();
    a * b * c / (2.0 * area2)
}

#[test]
fn low_speed_full_ackermann_turning_radius_is_wheelbase_over_steer_within_1_percent() {
    // radius of the path of the rear-axle centre (x = −b on the body axis), at 1.5 m/s
    let (l, b, delta) = (2.7, 1.5, 0.08);
    for tire in [json!({"alpha_max": 0.15}), json!({"model": "tmeasy", "tmeasy": sedan_tmeasy()})] {
        let mut c = car(0.0, 0.0, 0.0, 1.5);
        c["tires"] = json!([tire]);
        c["rolling_resistance"] = json!(0.0);
        c["steering"] = json!({"ackermann": 1.0});
        c["inputs"] = json!({"steer": {"at": [0.0], "value": [delta]}});
        let mut s = scenario(vec![c]);
        s["options"] = json!({"t_max": 30.0, "record_interval": 0.05});
        let r = run(s);
        let h = &r.history.vehicles[0];
        let n = h.x.len();
        let rear = |k: usize| (h.x[k] - b * h.heading[k].cos(), h.y[k] - b * h.heading[k].sin());
        // three points of the last two thirds (the first metres are the entry transient)
        let radius = circumradius([rear(n / 3), rear(2 * n / 3), rear(n - 1)]);
        let expected = l / delta;
        assert!(
            (radius - expected).abs() / expected < 0.01,
            "{tire}: radius {radius:.3} m vs L/δ {expected:.3} m"
        );
        // the inner (left) front wheel steers more than the outer one, as recorded
        let w = h.wheel_steer[n - 1];
        assert!(w[0] > delta && delta > w[1] && w[1] > 0.0, "{w:?}");
        assert_eq!((w[2], w[3]), (0.0, 0.0));
    }
}

/// A steered, braked car and a car steered by the steering wheel, run to 12 s by the core
/// at 04d9b78 (before the steering geometry and the tire models existed): the bits of
/// every rest pose, path length and end time.
fn pre_ackermann_scenario(steering: Option<Value>) -> Value {
    let mut c1 = car(0.0, 0.0, 0.0, 18.0);
    c1["inputs"] = json!({"steer": {"at": [0.0, 0.5, 1.0, 1.5, 2.0], "value": [0.0, 0.08, -0.05, 0.12, 0.0]},
                          "brake": [{"at": [0.0, 1.0, 2.5], "value": [0.0, 0.3, 0.9]}]});
    let mut c2 = car(30.0, 4.0, 2.0, 6.0);
    c2["inputs"] = json!({"steering_wheel": {"at": [0.0, 1.0], "value": [0.0, -2.0]}});
    c2["steer_ratio"] = json!(16.0);
    if let Some(st) = steering {
        c1["steering"] = st.clone();
        c2["steering"] = st;
        c1["tires"] = json!([{"model": "linear", "alpha_max": 0.15}]);
    }
    json!({"vehicles": [c1, c2], "road": {"mu": 0.8}, "options": {"t_max": 12.0}})
}

#[test]
fn zero_ackermann_reproduces_parallel_steer_results_bit_for_bit() {
    // bits printed by the core at 04d9b78 for `pre_ackermann_scenario(None)`
    let expected_poses: [[u64; 3]; 2] = [
        [4631168776075758403, 4620050926397204367, 4600737157654323973],
        [4634006076801016126, 4629590314933055484, 13827534223361110479],
    ];
    let expected_paths = [4631314753175024344u64, 4633798299163142827];
    for steering in [None, Some(json!({"ackermann": 0.0})), Some(json!({}))] {
        let r = run(pre_ackermann_scenario(steering.clone()));
        assert_eq!(r.steps, 6000);
        assert_eq!(r.end_time.to_bits(), 4622945017495814525);
        for (k, v) in r.vehicles.iter().enumerate() {
            assert_eq!(v.rest_pose.map(f64::to_bits), expected_poses[k], "{steering:?} vehicle {k}");
            assert_eq!(v.path_length.to_bits(), expected_paths[k], "{steering:?} vehicle {k}");
        }
        // parallel: both front wheels at δ
        let h = &r.history.vehicles[0];
        for (st, w) in h.steer.iter().zip(&h.wheel_steer) {
            assert_eq!([w[0], w[1]], [*st, *st]);
        }
    }
    // and an Ackermann share does move the result
    let r = run(pre_ackermann_scenario(Some(json!({"ackermann": 1.0}))));
    assert_ne!(r.vehicles[0].rest_pose[0].to_bits(), expected_poses[0][0]);
}

#[test]
fn steering_wheel_table_gives_the_road_wheel_angle() {
    let mut c = car(0.0, 0.0, 0.0, 10.0);
    // progressive steering: 1/20 near the centre, 1/10 beyond ±2 rad
    c["steering"] = json!({"map": {"steering_wheel": [-6.0, -2.0, 0.0, 2.0, 6.0],
                                    "road_wheel": [-0.5, -0.1, 0.0, 0.1, 0.5]}});
    c["inputs"] = json!({"steering_wheel": {"at": [0.0, 1.0], "value": [0.0, 4.0]}});
    let mut s = scenario(vec![c.clone()]);
    s["options"] = json!({"t_max": 1.0, "record_interval": 0.0});
    let r = run(s.clone());
    let h = &r.history.vehicles[0];
    for (t, st) in r.history.time.iter().zip(&h.steer) {
        // the record at t holds the command of the step that ended at t
        let sw = 4.0 * (t - 0.002).clamp(0.0, 1.0);
        let expected = if sw <= 2.0 { sw / 20.0 } else { 0.1 + (sw - 2.0) * 0.1 };
        assert!((st - expected).abs() < 1e-12, "t {t}: {st} vs {expected}");
    }
    // a table and a ratio for the same wheel are ambiguous
    s["vehicles"][0]["steer_ratio"] = json!(16.0);
    let err = model(s).unwrap_err();
    assert_eq!(err.field, "vehicles[0].steering.map");
    // the Ackermann share is checked
    let mut bad = c;
    bad["steering"] = json!({"ackermann": 1.5});
    let err = model(scenario(vec![bad])).unwrap_err();
    assert_eq!(err.field, "vehicles[0].steering.ackermann");
}

/// Stopping distance of the straight braked car (1500 kg, a = 1.2 m, L = 2.7 m, h = 0.55 m).
fn braking_distance(tire: Value, mu: f64, brake: f64, abs: bool, v0: f64) -> f64 {
    let mut c = car(0.0, 0.0, 0.0, v0);
    c["tires"] = json!([tire]);
    c["rolling_resistance"] = json!(0.0);
    c["inputs"] = json!({"brake": [{"at": [0.0], "value": [brake]}], "abs": abs});
    let mut s = scenario(vec![c]);
    s["road"]["mu"] = json!(mu);
    s["options"] = json!({"record": false});
    let r = run(s);
    assert_eq!(r.status, Status::AtRest);
    let p = r.vehicles[0].rest_pose;
    assert!(p[1].abs() < 1e-6 && p[2].abs() < 1e-9, "straight: {p:?}");
    r.vehicles[0].path_length
}

#[test]
fn tmeasy_locked_wheel_stopping_distance_matches_v2_over_2_mu_g_and_the_linear_tire() {
    // load-proportional TMeasy: μ_S = F_xS/F_zN at any load
    let mu_s = 4657.9208 / 8562.8266;
    let v0: f64 = 20.0;
    let expected = v0 * v0 / (2.0 * mu_s * G);
    let tmeasy = json!({"model": "tmeasy", "tmeasy": load_linear_tmeasy()});
    let d_tmeasy = braking_distance(tmeasy, 1.0, 1.0, false, v0);
    assert!((d_tmeasy - expected).abs() / expected < 0.01, "TMeasy {d_tmeasy:.3} vs {expected:.3}");
    // the linear tire on a road of μ = μ_S stops in the same distance
    let d_linear = braking_distance(json!({"alpha_max": 0.15}), mu_s, 1.0, false, v0);
    assert!((d_linear - d_tmeasy).abs() / d_linear < 0.01, "linear {d_linear:.3} vs TMeasy {d_tmeasy:.3}");
    // road μ 0.5 with reference μ 1 halves the forces: twice the distance
    let d_wet = braking_distance(json!({"model": "tmeasy", "tmeasy": load_linear_tmeasy()}), 0.5, 1.0, false, v0);
    assert!((d_wet - 2.0 * expected).abs() / (2.0 * expected) < 0.01, "wet {d_wet:.3}");
}

/// μ_eff = k Σ X(F_z,i)/(m' g) of the Sedan law at the loads of the deceleration μ_eff g,
/// m' = m + 4Θ/r_D² where the brake also decelerates the spinning wheels (`rolling`).
fn sedan_effective_mu(force: [f64; 2], k: f64, rolling: bool) -> f64 {
    let (m, a, l, h, fzn) = (1500.0, 1.2, 2.7, 0.55, 8562.8266);
    let m_eff = if rolling { m + 4.0 * 4.0 / (0.3266 * 0.3266) } else { m };
    let b = l - a;
    let law = |fz: f64| {
        let q = fz / fzn;
        q * ((2.0 * force[0] - 0.5 * force[1]) - (force[0] - 0.5 * force[1]) * q)
    };
    let mut mu: f64 = 0.5;
    for _ in 0..50 {
        // axle loads under the deceleration μ g: F_zf = m g (b + μ h)/L
        let front = 0.5 * m * G * (b + mu * h) / l;
        let rear = 0.5 * m * G * (a - mu * h) / l;
        mu = k * 2.0 * (law(front) + law(rear)) / (m_eff * G);
    }
    mu
}

#[test]
fn tmeasy_sedan_stopping_distances_match_its_sliding_and_peak_friction() {
    let v0: f64 = 20.0;
    let sedan = || json!({"model": "tmeasy", "tmeasy": sedan_tmeasy()});
    // locked wheels slide at F_xS(F_z)
    let mu_s = sedan_effective_mu([4657.9208, 8625.3352], 1.0, false);
    let d = braking_distance(sedan(), 1.0, 1.0, false, v0);
    let expected = v0 * v0 / (2.0 * mu_s * G);
    assert!((d - expected).abs() / expected < 0.02, "locked {d:.3} vs {expected:.3} (μ_S {mu_s:.3})");
    // full braking with ABS holds the peak slip: F_xM(F_z)
    let mu_m = sedan_effective_mu([7575.3614, 12808.276], 1.0, false);
    let d_abs = braking_distance(sedan(), 1.0, 1.0, true, v0);
    let expected_abs = v0 * v0 / (2.0 * mu_m * G);
    assert!((d_abs - expected_abs).abs() / expected_abs < 0.03, "ABS {d_abs:.3} vs {expected_abs:.3} (μ_M {mu_m:.3})");
    assert!(d_abs < d);
    // a partly braked wheel keeps rolling: its brake torque k_b r_D F_xM(F_z) decelerates
    // the vehicle and the wheel's own spin inertia
    let d_half = braking_distance(sedan(), 1.0, 0.5, false, v0);
    let expected_half = v0 * v0 / (2.0 * sedan_effective_mu([7575.3614, 12808.276], 0.5, true) * G);
    assert!((d_half - expected_half).abs() / expected_half < 0.02, "k_b 0.5: {d_half:.3} vs {expected_half:.3}");
}

#[test]
fn tmeasy_runs_are_deterministic_and_independent_of_the_thread_count() {
    let mut tm = sedan_tmeasy();
    tm["dynamics"] = json!({"stiffness": [185004.42, 164448.37], "damping": [3700.0, 3488.0]});
    let mut c = car(0.0, 0.0, 0.0, 22.0);
    c["tires"] = json!([{"model": "tmeasy", "tmeasy": tm.clone()}, {"model": "tmeasy", "tmeasy": tm}]);
    c["steering"] = json!({"ackermann": 0.6});
    c["driven_axle"] = json!("front");
    c["inputs"] = json!({"steer": {"at": [0.0, 0.4, 1.0, 1.6], "value": [0.0, 0.1, -0.1, 0.0]},
                         "drive_force": {"at": [0.0, 1.0], "value": [1500.0, 0.0]},
                         "brake": [{"at": [1.2, 1.5], "value": [0.0, 1.0]}], "abs": true});
    let s = scenario(vec![c]);
    let a = run(s.clone());
    let b = run(s.clone());
    assert_eq!(a, b);
    assert_eq!(a.history, b.history);
    assert_eq!(a.status, Status::AtRest);
    let spin = &a.history.vehicles[0].wheel_spin;
    assert!(spin.iter().flatten().all(|w| w.is_finite()));
    assert!(spin[0].iter().all(|&w| (w - 22.0 / 0.3266).abs() < 1e-9), "{:?}", spin[0]);
    let paths = vec!["vehicles[0].initial.speed".to_string()];
    let values = [18.0, 20.0, 22.0, 24.0];
    let one = run_batch(&s, &paths, &values, Some(1)).unwrap();
    let two = run_batch(&s, &paths, &values, Some(2)).unwrap();
    assert!(one.status.iter().all(|&c| c == 0));
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&one.rest_pose), bits(&two.rest_pose));
    assert_eq!(bits(&one.rest_pose[6..9]), bits(&a.vehicles[0].rest_pose));
}

#[test]
fn tire_models_are_validated_with_the_field_named() {
    let with = |tire: Value| {
        let mut c = car(0.0, 0.0, 0.0, 10.0);
        c["tires"] = json!([tire]);
        model(scenario(vec![c]))
    };
    let err = with(json!({"model": "tmeasy"})).unwrap_err();
    assert_eq!(err.field, "vehicles[0].tires[0].tmeasy");
    let err = with(json!({"model": "linear", "tmeasy": sedan_tmeasy()})).unwrap_err();
    assert_eq!(err.field, "vehicles[0].tires[0].tmeasy");
    let mut bad = sedan_tmeasy();
    bad["lat"]["sliding_slip"][1] = json!(0.2);
    let err = with(json!({"model": "tmeasy", "tmeasy": bad})).unwrap_err();
    assert_eq!(err.field, "vehicles[0].tires[0].tmeasy.lat.sliding_slip[1]");
    assert!(err.message.contains("must be > peak_slip"), "{}", err.message);
    // per axle: two entries, front and rear
    let mut c = car(0.0, 0.0, 0.0, 10.0);
    c["tires"] = json!([{"alpha_max": 0.12}, {"alpha_max": 0.08}]);
    let m = model(scenario(vec![c])).unwrap();
    let am: Vec<f64> = m.vehicles[0].wheels.iter().map(|w| w.alpha_max).collect();
    assert_eq!(am, vec![0.12, 0.12, 0.08, 0.08]);
    let mut c = car(0.0, 0.0, 0.0, 10.0);
    c["tires"] = json!([{"alpha_max": 0.12}, {"alpha_max": 2.0}]);
    assert_eq!(model(scenario(vec![c])).unwrap_err().field, "vehicles[0].tires[1].alpha_max");
}

#[test]
fn a_car_standing_at_the_start_sets_off_when_its_speed_target_rises_later() {
    // target 0 until 2 s, then up to 10 m/s and back to 0 by 9 s: the run must not end at
    // rest at t = 0
    let mut c = car(0.0, 0.0, 0.0, 0.0);
    c["inputs"] = json!({"follow_speed": {"target": {"at": [0.0, 2.0, 4.0, 6.0, 9.0], "value": [0.0, 0.0, 10.0, 10.0, 0.0]}, "time_constant": 0.5}});
    let r = run(scenario(vec![c]));
    assert_eq!(r.status, Status::AtRest);
    assert!(r.vehicles[0].rest_pose[0] > 20.0, "moved {} m", r.vehicles[0].rest_pose[0]);
    // and one with a drive force from 1 s
    let mut c = car(0.0, 0.0, 0.0, 0.0);
    c["inputs"] = json!({"drive_force": {"at": [0.0, 1.0, 1.01, 2.0, 2.01], "value": [0.0, 0.0, 3000.0, 3000.0, 0.0]}});
    let r = run(scenario(vec![c]));
    assert!(r.vehicles[0].rest_pose[0] > 1.0, "moved {} m", r.vehicles[0].rest_pose[0]);
}
