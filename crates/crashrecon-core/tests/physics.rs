//! Engine-level physics tests: each is named by the physical claim it checks, against an
//! analytic result or a conservation law.

use crashrecon_core::batch::run_batch;
use crashrecon_core::results::{EventKind, ImpactKind, SimResult, Status};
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

fn run(v: Value) -> SimResult {
    let spec: ScenarioSpec = serde_json::from_value(v).expect("valid spec json");
    let model = Model::new(spec).expect("valid model");
    simulate(&model)
}

fn scenario(vehicles: Vec<Value>) -> Value {
    json!({"vehicles": vehicles, "road": {"mu": 0.8}, "contact": {"enabled": false}})
}

fn kinetic_energy(m: f64, iz: f64, vx: f64, vy: f64, r: f64) -> f64 {
    0.5 * m * (vx * vx + vy * vy) + 0.5 * iz * r * r
}

#[test]
fn skid_distance_matches_v2_over_2mug() {
    for &(v0, mu) in &[(10.0, 0.8), (20.0, 0.8), (27.0, 0.5)] {
        let mut c = car(0.0, 0.0, 0.3, v0);
        c["inputs"] = json!({"brake": [{"at": [0.0], "value": [1.0]}]});
        let mut s = scenario(vec![c]);
        s["road"]["mu"] = json!(mu);
        let r = run(s);
        assert_eq!(r.status, Status::AtRest);
        let d = r.vehicles[0].path_length;
        let expected = v0 * v0 / (2.0 * mu * G);
        assert!((d - expected).abs() / expected < 0.01, "v0 {v0}: {d} vs {expected}");
        // straight line along the heading
        let p = r.vehicles[0].rest_pose;
        assert!((p[1].atan2(p[0]) - 0.3).abs() < 1e-6);
    }
}

#[test]
fn free_rolling_decelerates_at_rolling_resistance_times_g() {
    let fr = 0.015;
    let v0 = 5.0;
    let mut c = car(0.0, 0.0, 0.0, v0);
    c["rolling_resistance"] = json!(fr);
    let mut s = scenario(vec![c]);
    s["options"] = json!({"t_max": 60.0});
    let r = run(s);
    assert_eq!(r.status, Status::AtRest);
    let expected = v0 * v0 / (2.0 * fr * G);
    let d = r.vehicles[0].path_length;
    assert!((d - expected).abs() / expected < 0.01, "{d} vs {expected}");
    let t_expected = v0 / (fr * G);
    assert!((r.vehicles[0].rest_time.unwrap() - t_expected).abs() / t_expected < 0.01);
}

#[test]
fn steady_state_cornering_matches_bicycle_model_yaw_rate() {
    // understeering car: rear tires stiffer (smaller α_max)
    let (m, a, l, mu) = (1500.0, 1.2, 2.7, 0.8);
    let (am_f, am_r) = (0.15, 0.10);
    let b = l - a;
    let delta = 0.01;
    let mut c = car(0.0, 0.0, 0.0, 15.0);
    c["tires"] = json!([{"alpha_max": am_f}, {"alpha_max": am_f}, {"alpha_max": am_r}, {"alpha_max": am_r}]);
    c["inputs"] = json!({"steer": {"at": [0.0], "value": [delta]}});
    c["rolling_resistance"] = json!(0.0);
    let mut s = scenario(vec![c]);
    s["options"] = json!({"t_max": 4.0, "record_interval": 0.01});
    let r = run(s);
    let h = &r.history.vehicles[0];
    let k = h.x.len() - 1;
    let u = h.velocity_x[k].hypot(h.velocity_y[k]);
    // axle cornering stiffness C = μ F_z,axle / α_max
    let c_f = mu * m * G * b / l / am_f;
    let c_r = mu * m * G * a / l / am_r;
    let k_us = m * (b / c_f - a / c_r) / l;
    let r_bicycle = u * delta / (l + k_us * u * u);
    let r_sim = h.yaw_rate[k];
    assert!(k_us > 0.0);
    assert!((r_sim - r_bicycle).abs() / r_bicycle < 0.02, "sim {r_sim} vs bicycle {r_bicycle}");
}

#[test]
fn cornering_saturates_at_mu_g() {
    let mu = 0.8;
    let mut c = car(0.0, 0.0, 0.0, 20.0);
    c["inputs"] = json!({"steer": {"at": [0.0, 0.5], "value": [0.0, 0.35]}});
    let mut s = scenario(vec![c]);
    s["options"] = json!({"t_max": 3.0, "record_interval": 0.0});
    let r = run(s);
    let h = &r.history.vehicles[0];
    let dt = r.history.time[1] - r.history.time[0];
    let mut peak: f64 = 0.0;
    for k in 1..h.x.len() {
        let ax = (h.velocity_x[k] - h.velocity_x[k - 1]) / dt;
        let ay = (h.velocity_y[k] - h.velocity_y[k - 1]) / dt;
        peak = peak.max(ax.hypot(ay));
    }
    assert!(peak <= mu * G * (1.0 + 1e-6), "peak {peak} > μg");
    assert!(peak > 0.9 * mu * G, "peak {peak} never reached μg");
}

fn two_car_impact(e: f64, mu_inter: f64, point: [f64; 2], plane_angle: f64) -> Value {
    // 60° front-to-side: car 1 heading +X hits the left side of car 2 heading 120°
    // post-impact drag: driver 1 brakes after 0.5 s, car 2 has a damaged, locked rear-left wheel
    let mut c1 = car(-2.3, 0.0, 0.0, 15.0);
    c1["inputs"] = json!({"brake": [{"at": [0.0, 0.5], "value": [0.0, 0.8]}]});
    let mut c2 = car(0.9, 1.0, 120f64.to_radians(), 8.0);
    c2["inputs"] = json!({"brake": [{"at": [0.0], "value": [0.0]}, {"at": [0.0], "value": [0.3]},
                                    {"at": [0.0], "value": [1.0]}, {"at": [0.0], "value": [0.3]}]});
    json!({
        "vehicles": [c1, c2],
        "road": {"mu": 0.8},
        "contact": {"enabled": true},
        "impacts": [{"vehicle": 0, "partner": {"vehicle": 1}, "time": 0.0, "point": point,
                     "plane_angle": plane_angle, "restitution": e, "friction": mu_inter}],
        "options": {"t_max": 60.0}
    })
}

#[test]
fn impact_conserves_linear_and_angular_momentum() {
    let r = run(two_car_impact(0.2, 0.6, [0.0, 0.1], 120f64.to_radians()));
    let im = &r.impacts[0];
    assert_eq!(im.bodies.len(), 2);
    let (m, iz) = (1500.0, 2400.0);
    let p = im.point;
    let mut before = [0.0; 2];
    let mut after = [0.0; 2];
    for b in &im.bodies {
        for k in 0..2 {
            before[k] += m * b.velocity_before[k];
            after[k] += m * b.velocity_after[k];
        }
        // each body's angular momentum about the impulse point: I r + m (ρ × v)
        let rho = [b.pose[0] - p[0], b.pose[1] - p[1]];
        let h = |v: &[f64; 3]| iz * v[2] + m * (rho[0] * v[1] - rho[1] * v[0]);
        let (h0, h1) = (h(&b.velocity_before), h(&b.velocity_after));
        assert!((h0 - h1).abs() <= 1e-9 * h0.abs().max(1.0), "{h0} vs {h1}");
    }
    for k in 0..2 {
        assert!((before[k] - after[k]).abs() <= 1e-9 * before[k].abs().max(1.0));
    }
    assert!(im.energy_dissipated >= 0.0);
}

#[test]
fn central_collinear_impact_matches_closed_form_delta_v() {
    // rear-end along X: ΔV₁ = (V₁₀ − V₂₀)(1+ε)/(1 + m₁/m₂)
    let (m1, m2, v1, v2, e) = (1500.0, 1000.0, 20.0, 5.0, 0.3);
    let mut c1 = car(0.0, 0.0, 0.0, v1);
    let mut c2 = car(4.5, 0.0, 0.0, v2);
    c1["mass"] = json!(m1);
    c2["mass"] = json!(m2);
    let s = json!({
        "vehicles": [c1, c2], "contact": {"enabled": false},
        "impacts": [{"vehicle": 0, "partner": {"vehicle": 1}, "point": [2.1, 0.0],
                     "plane_angle": std::f64::consts::FRAC_PI_2, "restitution": e, "friction": 0.5}],
        "options": {"t_max": 0.01}
    });
    let r = run(s);
    let im = &r.impacts[0];
    assert_eq!(im.kind, ImpactKind::Full);
    let dv1 = (v1 - v2) * (1.0 + e) / (1.0 + m1 / m2);
    let dv2 = dv1 * m1 / m2;
    assert!((im.bodies[0].delta_v_magnitude - dv1).abs() < 1e-9);
    assert!((im.bodies[1].delta_v_magnitude - dv2).abs() < 1e-9);
    assert!(im.bodies[0].delta_yaw_rate.abs() < 1e-12);
    // PDOF: car 1 struck from the front, car 2 from the rear
    assert_eq!(im.bodies[0].pdof_clock, 12);
    assert_eq!(im.bodies[1].pdof_clock, 6);
}

#[test]
fn vehicle_wall_impact_rebounds_with_restitution() {
    let e = 0.2;
    let c = car(0.0, 0.0, 0.0, 10.0);
    let s = json!({
        "vehicles": [c],
        "obstacles": [{"name": "wall", "polygon": [[5.0, -10.0], [6.0, -10.0], [6.0, 10.0], [5.0, 10.0]]}],
        "contact": {"enabled": true, "penetration_time": 0.05, "restitution": e, "friction": 0.5},
        "options": {"t_max": 60.0}
    });
    let r = run(s);
    assert!(!r.impacts.is_empty());
    let im = &r.impacts[0];
    assert!(im.automatic);
    let b = &im.bodies[0];
    // central frontal impact: u' = −ε u along X, no rotation
    assert!((b.velocity_after[0] + e * b.velocity_before[0]).abs() < 1e-6, "{:?}", b);
    assert!(b.velocity_after[2].abs() < 1e-6);
    assert_eq!(b.pdof_clock, 12);
    // the car ends in front of the wall, moving away, at rest
    assert_eq!(r.status, Status::AtRest);
    assert!(r.vehicles[0].rest_pose[0] < 5.0 - 2.1);
    // no second impulse pushed it through
    assert!(r.impacts.iter().all(|i| i.energy_dissipated >= 0.0));
}

#[test]
fn spinning_vehicle_slides_to_rest_with_monotonically_decreasing_energy() {
    let mut c = car(0.0, 0.0, 0.0, 15.0);
    c["initial"]["yaw_rate"] = json!(6.0);
    c["rolling_resistance"] = json!(0.01);
    let mut s = scenario(vec![c]);
    s["options"] = json!({"t_max": 60.0, "record_interval": 0.0});
    let r = run(s);
    assert_eq!(r.status, Status::AtRest);
    let h = &r.history.vehicles[0];
    let total_turn = (h.heading.last().unwrap() - h.heading[0]).abs();
    assert!(total_turn > std::f64::consts::TAU, "only turned {total_turn} rad");
    let e: Vec<f64> = (0..h.x.len())
        .map(|k| kinetic_energy(1500.0, 2400.0, h.velocity_x[k], h.velocity_y[k], h.yaw_rate[k]))
        .collect();
    for k in 1..e.len() {
        assert!(e[k] <= e[k - 1] * (1.0 + 1e-9) + 1e-9, "energy rose at sample {k}: {} -> {}", e[k - 1], e[k]);
    }
    assert_eq!(*e.last().unwrap(), 0.0);
}

#[test]
fn vehicle_at_rest_stays_at_rest_without_creep() {
    let mut c = car(0.0, 0.0, 0.0, 8.0);
    c["inputs"] = json!({"brake": [{"at": [0.0], "value": [0.6]}]});
    let mut s = scenario(vec![c]);
    // on a 3 % grade, braked: the brakes hold it
    s["road"]["grade"] = json!({"angle": 0.03, "downhill_direction": 0.0});
    s["options"] = json!({"t_max": 30.0});
    let r = run(s.clone());
    assert_eq!(r.status, Status::AtRest);
    let rest_t = r.vehicles[0].rest_time.unwrap();
    // decel = g((0.6 μ + f_r) cosθ − sinθ)
    let decel = G * ((0.6 * 0.8 + 0.012) * 0.03f64.cos() - 0.03f64.sin());
    let expected = 64.0 / (2.0 * decel);
    assert!((r.vehicles[0].path_length - expected).abs() / expected < 0.01);
    let rests = r.events.iter().filter(|e| matches!(e.kind, EventKind::Rest { .. })).count();
    assert_eq!(rests, 1, "rest event must be reported once (no chatter)");
    assert!(rest_t < 30.0);
    assert_eq!(r.vehicles[0].final_velocity, [0.0, 0.0, 0.0]);
}

#[test]
fn unbraked_vehicle_rolls_down_a_grade_it_cannot_hold() {
    let c = car(0.0, 0.0, 0.0, 0.0);
    let mut s = scenario(vec![c]);
    s["road"]["grade"] = json!({"angle": 0.05, "downhill_direction": 0.0});
    s["options"] = json!({"t_max": 2.0});
    let r = run(s);
    assert_eq!(r.status, Status::TimeLimit);
    // a = g (sinθ − f_r cosθ) along the downhill direction
    let expected = 0.5 * G * (0.05f64.sin() - 0.012 * 0.05f64.cos()) * 4.0;
    assert!((r.vehicles[0].rest_pose[0] - expected).abs() / expected < 0.01);
}

#[test]
fn friction_zone_sets_the_skid_distance() {
    let mut c = car(0.0, 0.0, 0.0, 15.0);
    c["inputs"] = json!({"brake": [{"at": [0.0], "value": [1.0]}]});
    let mut s = scenario(vec![c]);
    s["road"]["friction_zones"] = json!([{"name": "gravel", "polygon": [[-10.0, -10.0], [100.0, -10.0], [100.0, 10.0], [-10.0, 10.0]], "mu": 0.4}]);
    let r = run(s);
    let expected = 225.0 / (2.0 * 0.4 * G);
    assert!((r.vehicles[0].path_length - expected).abs() / expected < 0.01);
}

#[test]
fn braking_transfers_load_to_the_front_axle_and_keeps_total_weight() {
    let mut c = car(0.0, 0.0, 0.0, 20.0);
    c["inputs"] = json!({"brake": [{"at": [0.0], "value": [0.5]}]});
    let mut s = scenario(vec![c]);
    s["options"] = json!({"t_max": 1.0, "record_interval": 0.0});
    let r = run(s);
    let h = &r.history.vehicles[0];
    let k = h.x.len() / 2;
    let w = h.wheel_load[k];
    let total: f64 = w.iter().sum();
    assert!((total - 1500.0 * G).abs() < 1e-6);
    // static front axle load m g b/L, plus m a h / L with a = 0.5 μ g
    let static_front = 1500.0 * G * 1.5 / 2.7;
    let expected_front = static_front + 1500.0 * 0.5 * 0.8 * G * 0.55 / 2.7;
    assert!(((w[0] + w[1]) - expected_front).abs() / expected_front < 0.01);
}

#[test]
fn abs_keeps_the_vehicle_steerable_while_locked_wheels_do_not() {
    let mk = |abs: bool| {
        let mut c = car(0.0, 0.0, 0.0, 20.0);
        c["inputs"] = json!({"brake": [{"at": [0.0], "value": [1.0]}], "abs": abs,
                             "steer": {"at": [0.0, 0.3], "value": [0.0, 0.1]}});
        run(scenario(vec![c]))
    };
    let locked = mk(false);
    let abs = mk(true);
    assert!(locked.vehicles[0].rest_pose[1].abs() < 0.01, "locked car should go straight");
    assert!(abs.vehicles[0].rest_pose[1] > 1.0, "ABS car should turn left");
}

#[test]
fn automatic_t_bone_exchanges_one_impulse_at_maximum_engagement() {
    // car 1 heading +X into the left side of car 2 heading +Y (body left = world −X)
    let c1 = car(-8.0, 0.0, 0.0, 14.0);
    let c2 = car(0.0, -0.3, std::f64::consts::FRAC_PI_2, 0.0);
    let s = json!({"vehicles": [c1, c2], "contact": {"enabled": true, "penetration_time": 0.05},
                   "options": {"t_max": 60.0}});
    let r = run(s);
    assert!(!r.impacts.is_empty());
    let im = &r.impacts[0];
    assert!(im.automatic);
    // first contact → impulse after about the penetration time
    let contact_t = r
        .events
        .iter()
        .find(|e| matches!(e.kind, EventKind::FirstContact { .. }))
        .unwrap()
        .time;
    assert!(im.time - contact_t <= 0.05 + 1e-9);
    // contact plane from the overlap geometry is the side of car 2 (normal ≈ ±X)
    assert!(im.normal[0].abs() > 0.95, "normal {:?}", im.normal);
    // struck car: left-side impact (9 o'clock); striking car: frontal
    assert_eq!(im.bodies[1].pdof_clock, 9);
    assert_eq!(im.bodies[0].pdof_clock, 12);
    assert_eq!(r.status, Status::AtRest);
}

#[test]
fn integrator_converges_rest_positions_within_2_cm_at_quarter_step() {
    let mut base = two_car_impact(0.15, 0.5, [0.0, 0.1], 120f64.to_radians());
    let res = |dt: f64, base: &mut Value| {
        base["options"]["dt"] = json!(dt);
        run(base.clone())
    };
    let dt = crashrecon_core::spec::DEFAULT_DT;
    let coarse = res(dt, &mut base);
    let fine = res(dt / 4.0, &mut base);
    for (a, b) in coarse.vehicles.iter().zip(&fine.vehicles) {
        let d = (a.rest_pose[0] - b.rest_pose[0]).hypot(a.rest_pose[1] - b.rest_pose[1]);
        assert!(d < 0.02, "rest positions differ by {d} m");
        assert!((a.rest_pose[2] - b.rest_pose[2]).abs() < 0.5f64.to_radians());
    }
}

#[test]
fn reruns_are_bit_identical_and_batch_is_independent_of_thread_count() {
    let base = two_car_impact(0.1, 0.5, [0.0, 0.1], 120f64.to_radians());
    let a = run(base.clone());
    let b = run(base.clone());
    assert_eq!(a, b);
    let paths = vec!["vehicles[0].initial.speed".to_string(), "impacts[0].restitution".to_string()];
    let mut values = Vec::new();
    for i in 0..12 {
        values.push(10.0 + i as f64);
        values.push(0.05 * (i % 5) as f64);
    }
    let one = run_batch(&base, &paths, &values, Some(1)).unwrap();
    let two = run_batch(&base, &paths, &values, Some(2)).unwrap();
    // compare bit patterns (NaN padding compares equal this way)
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&one.rest_pose), bits(&two.rest_pose));
    assert_eq!(bits(&one.delta_v), bits(&two.delta_v));
    assert_eq!(one.status, two.status);
    // and a batch row equals the single run with the same parameters
    let mut single = base.clone();
    single["vehicles"][0]["initial"]["speed"] = json!(values[0]);
    single["impacts"][0]["restitution"] = json!(values[1]);
    let s = run(single);
    assert_eq!(one.rest_pose[0].to_bits(), s.vehicles[0].rest_pose[0].to_bits());
}

#[test]
fn batch_rows_do_not_depend_on_sample_order() {
    // samples reuse working copies of the base; a row must still see only its own values,
    // including a path that creates a key absent from the base (`initial.course`)
    let base = two_car_impact(0.1, 0.5, [0.0, 0.1], 120f64.to_radians());
    let paths = vec!["vehicles[1].initial.course".to_string(), "vehicles[0].initial.speed".to_string()];
    let rows: Vec<[f64; 2]> = (0..8).map(|i| [2.0 + 0.02 * i as f64, 12.0 + 0.5 * i as f64]).collect();
    let forward: Vec<f64> = rows.iter().flatten().copied().collect();
    let backward: Vec<f64> = rows.iter().rev().flatten().copied().collect();
    let a = run_batch(&base, &paths, &forward, Some(1)).unwrap();
    let b = run_batch(&base, &paths, &backward, Some(2)).unwrap();
    let n = rows.len();
    for i in 0..n {
        let (ra, rb) = (&a.rest_pose[i * 6..(i + 1) * 6], &b.rest_pose[(n - 1 - i) * 6..(n - i) * 6]);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(ra), bits(rb), "row {i}");
    }
    // and equals a single run of the same spec
    let mut single = base.clone();
    single["vehicles"][1]["initial"]["course"] = json!(rows[3][0]);
    single["vehicles"][0]["initial"]["speed"] = json!(rows[3][1]);
    let s = run(single);
    assert_eq!(a.rest_pose[3 * 6 + 3].to_bits(), s.vehicles[1].rest_pose[0].to_bits());
}

#[test]
fn batch_rejects_paths_that_lie_inside_one_another() {
    let base = two_car_impact(0.1, 0.5, [0.0, 0.1], 120f64.to_radians());
    let paths = vec!["vehicles[0].initial".to_string(), "vehicles[0].initial.speed".to_string()];
    let e = run_batch(&base, &paths, &[1.0, 2.0], Some(1)).unwrap_err();
    assert_eq!(e.field, "paths");
}

#[test]
fn batch_flags_an_invalid_sample_and_continues() {
    let base = two_car_impact(0.1, 0.5, [0.0, 0.1], 120f64.to_radians());
    let paths = vec!["vehicles[0].mass".to_string()];
    let out = run_batch(&base, &paths, &[1500.0, -3.0, 1600.0], Some(2)).unwrap();
    assert_eq!(out.status[1], 3);
    assert!(out.error[1].as_deref().unwrap().contains("vehicles[0].mass"));
    assert_eq!(out.status[0], 0);
    assert_eq!(out.status[2], 0);
}

#[test]
fn invalid_models_name_the_field_and_condition() {
    let mut c = car(0.0, 0.0, 0.0, 10.0);
    c["mass"] = json!(-1200.0);
    let spec: ScenarioSpec = serde_json::from_value(scenario(vec![c])).unwrap();
    let e = Model::new(spec).unwrap_err();
    assert_eq!(e.field, "vehicles[0].mass");
    assert!(e.message.contains("-1200"), "{e}");

    let mut c = car(0.0, 0.0, 0.0, 10.0);
    c["cg_to_front_axle"] = json!(3.0);
    let spec: ScenarioSpec = serde_json::from_value(scenario(vec![c])).unwrap();
    assert_eq!(Model::new(spec).unwrap_err().field, "vehicles[0].cg_to_front_axle");

    let s = json!({"vehicles": [car(0.0, 0.0, 0.0, 1.0)],
                   "impacts": [{"vehicle": 0, "partner": {"vehicle": 0}, "point": [0, 0], "plane_angle": 0}]});
    let spec: ScenarioSpec = serde_json::from_value(s).unwrap();
    assert_eq!(Model::new(spec).unwrap_err().field, "impacts[0].partner");
}

#[test]
fn run_out_of_a_sliding_vehicle_varies_continuously_with_brake_factor() {
    // a car sliding at 40° slip: with braking priority a light brake adds light drag; with
    // lateral priority any brake locks the saturated wheels (documented in tire/linear.rs)
    let run_out = |brake: f64, model: &str| {
        let mut c = car(0.0, 0.0, 0.0, 15.0);
        c["initial"]["course"] = json!(40f64.to_radians());
        c["brake_model"] = json!(model);
        c["inputs"] = json!({"brake": [{"at": [0.0], "value": [brake]}]});
        let mut s = scenario(vec![c]);
        s["options"] = json!({"t_max": 60.0});
        run(s).vehicles[0].path_length
    };
    // continuity at k_b → 0: a brake of 1e-4 changes the run-out by about its share of the
    // total drag (f_r = 0.012), not by a jump to lock-up
    let free = run_out(0.0, "braking_priority");
    let tiny = run_out(1e-4, "braking_priority");
    assert!((free - tiny).abs() < 0.02 * free, "braking priority: {free} m vs {tiny} m");
    let mut last = free;
    for k in 1..=10 {
        let d = run_out(0.02 * k as f64, "braking_priority");
        assert!(d <= last + 1e-9, "more brake, longer run-out: {last} -> {d}");
        last = d;
    }
    let free = run_out(0.0, "lateral_priority");
    let light = run_out(1e-4, "lateral_priority");
    assert!(light < 0.7 * free, "lateral priority: a light brake locks the sliding wheels");
}

#[test]
fn drive_force_accelerates_at_force_over_mass() {
    let mut c = car(0.0, 0.0, 0.0, 5.0);
    c["rolling_resistance"] = json!(0.0);
    c["inputs"] = json!({"drive_force": {"at": [0.0], "value": [3000.0]}});
    let mut s = scenario(vec![c]);
    s["options"] = json!({"t_max": 2.0});
    let r = run(s);
    // v = v0 + F/m t (2 N·kg⁻¹ · 2 s), well inside the rear-axle friction limit
    let v = r.vehicles[0].final_velocity[0];
    assert!((v - (5.0 + 2.0 * 2.0)).abs() < 1e-6, "{v}");
    assert_eq!(r.status, Status::TimeLimit);
}

#[test]
fn distance_sequence_brakes_after_the_given_travel() {
    let mut c = car(0.0, 0.0, 0.0, 15.0);
    c["rolling_resistance"] = json!(0.0);
    c["inputs"] = json!({"over": "distance", "brake": [{"at": [10.0, 10.001], "value": [0.0, 1.0]}]});
    let r = run(scenario(vec![c]));
    let expected = 10.0 + 225.0 / (2.0 * 0.8 * G);
    let d = r.vehicles[0].path_length;
    assert!((d - expected).abs() < 0.05, "{d} vs {expected}");
}

#[test]
fn steering_wheel_angle_is_divided_by_the_steer_ratio() {
    let with = |inputs: Value, ratio: Option<f64>| {
        let mut c = car(0.0, 0.0, 0.0, 15.0);
        c["inputs"] = inputs;
        if let Some(k) = ratio {
            c["steer_ratio"] = json!(k);
        }
        let mut s = scenario(vec![c]);
        s["options"] = json!({"t_max": 2.0});
        run(s).vehicles[0].rest_pose
    };
    let road = with(json!({"steer": {"at": [0.0], "value": [0.02]}}), None);
    let wheel = with(json!({"steering_wheel": {"at": [0.0], "value": [0.32]}}), Some(16.0));
    for k in 0..3 {
        assert!((road[k] - wheel[k]).abs() < 1e-12);
    }
    assert!(road[1] > 0.1, "a left steer turns left");
}

/// Deepest intrusion (m) of the outline of [`car`] beyond the wall face `y = face`, over
/// the recorded samples with time in `during`.
fn deepest_intrusion_beyond(r: &SimResult, face: f64, during: std::ops::RangeInclusive<f64>) -> f64 {
    let h = &r.history.vehicles[0];
    let corners = [(2.1, 0.9), (2.1, -0.9), (-2.4, 0.9), (-2.4, -0.9)];
    (0..h.x.len())
        .filter(|&k| during.contains(&r.history.time[k]))
        .flat_map(|k| {
            let (s, c) = h.heading[k].sin_cos();
            corners.iter().map(move |&(bx, by)| h.y[k] + s * bx + c * by - face)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn a_car_grazing_a_wall_slides_along_it_and_never_passes_through() {
    // A car grazes a wall (face y = 1.5 m) at 5–45°: after the first impulse the tires keep
    // pushing it into the wall while it slides along, so the contact persists and secondary
    // impulses hold it, one every penetration time, for seconds. However long the scrape
    // lasts, the intrusion stays within 0.25 m of the crush of the first impulse, with
    // either rule for the secondary impulse point (measured: at most 0.22 m with the
    // centroid rule, 20°, μ 0.8, where the car spins against the wall; 0.07 m at the
    // fastest-approaching point). Before the fix a car went through the wall after 20
    // impulses (11.9 m), and one creeping in at 1 cm/s sank 0.76 m.
    for mode in ["centroid", "fastest_approach"] {
        for angle_deg in [5.0_f64, 10.0, 20.0, 30.0, 45.0] {
            for friction in [0.3, 0.8] {
                let r = run(json!({
                    "vehicles": [car(0.0, 0.0, angle_deg.to_radians(), 15.0)],
                    "obstacles": [{"name": "wall", "polygon": [[-50.0, 1.5], [2000.0, 1.5], [2000.0, 3.0], [-50.0, 3.0]]}],
                    "contact": {"enabled": true, "penetration_time": 0.05, "restitution": 0.1, "friction": friction,
                                "secondary_point": mode},
                    "options": {"t_max": 300.0, "record_interval": 0.0}
                }));
                let case = format!("{mode}, {angle_deg}°, μ {friction}");
                assert_eq!(r.status, Status::AtRest, "{case}");
                let first = r.impacts.first().unwrap_or_else(|| panic!("{case}: no impact")).time;
                let at_first = deepest_intrusion_beyond(&r, 1.5, 0.0..=first);
                let later = deepest_intrusion_beyond(&r, 1.5, first + 0.051..=f64::INFINITY);
                assert!(later <= at_first + 0.25, "{case}: intrusion {at_first:.3} m at the first impulse, {later:.3} m later");
                assert!(r.impacts.iter().all(|i| i.energy_dissipated >= -1e-9), "{case}");
            }
        }
    }
}

/// Angle (degrees, 0…90) between the line of `normal` and the line of `axis`.
fn line_angle_deg(normal: [f64; 2], axis: [f64; 2]) -> f64 {
    let (n, a) = (normal[0].hypot(normal[1]), axis[0].hypot(axis[1]));
    let c = ((normal[0] * axis[0] + normal[1] * axis[1]) / (n * a)).abs().min(1.0);
    c.acos().to_degrees()
}

/// First automatic impact of a two-car run with inter-vehicle friction `friction`.
fn first_automatic_impact(c1: Value, c2: Value, friction: f64) -> (SimResult, crashrecon_core::results::ImpactRecord) {
    let r = run(json!({"vehicles": [c1, c2],
                       "contact": {"enabled": true, "penetration_time": 0.05, "restitution": 0.1, "friction": friction},
                       "options": {"t_max": 60.0}}));
    let im = r.impacts.first().expect("an automatic impact").clone();
    assert!(im.automatic);
    (r, im)
}

#[test]
fn inline_rear_end_contact_plane_is_the_rear_face_and_gives_no_lateral_delta_v() {
    // aligned cars, full and 50 % offset overlap: the struck face is the rear of car 2, so
    // the plane normal is along X whatever the friction, and the aligned crash stays
    // symmetric (the overlap diagonal tilted it 24°, with 0.8 m/s of spurious lateral Δv)
    for (offset, friction) in [(0.0, 0.3), (0.0, 0.45), (0.9, 0.3), (0.9, 0.8)] {
        let (_, im) = first_automatic_impact(car(-10.0, 0.0, 0.0, 20.0), car(0.0, offset, 0.0, 5.0), friction);
        let case = format!("offset {offset} m, μ {friction}");
        assert!(line_angle_deg(im.normal, [1.0, 0.0]) < 1.0, "{case}: normal {:?}", im.normal);
        if offset == 0.0 {
            for b in &im.bodies {
                assert!(b.delta_v[1].abs() < 1e-6 && b.delta_yaw_rate.abs() < 1e-6, "{case}: {b:?}");
            }
            assert_eq!(im.kind, ImpactKind::Full, "{case}");
        }
        // the impulse point lies midway between car 1's front and car 2's rear (the overlap
        // centroid: two faces of like stiffness meet in the middle)
        let (front, rear) = (im.bodies[0].pose[0] + 2.1, im.bodies[1].pose[0] - 2.4);
        let middle = 0.5 * (front + rear);
        assert!((im.point[0] - middle).abs() < 1e-9, "{case}: point {:?}, front {front}, rear {rear}", im.point);
    }
}

#[test]
fn two_like_cars_in_a_mirror_symmetric_offset_crash_yaw_alike() {
    // two identical cars head-on, left front corners overlapping by 25 % of the width, the
    // same speed: the crash is symmetric under a half turn about the contact's centre, so
    // both cars must leave with the same speed change and yaw rate (in their own frames).
    // Putting the impulse point on one car's undeformed face broke that symmetry (yaw
    // rates 263 and 112 °/s in the IIHS vehicle-to-vehicle runs).
    for friction in [0.3, 0.8] {
        let y_b = 0.9 - 0.25 * 1.8 + 0.9;
        let (_, im) = first_automatic_impact(car(-2.3, 0.0, 0.0, 15.0), car(2.3, y_b, std::f64::consts::PI, 15.0), friction);
        let (b1, b2) = (&im.bodies[0], &im.bodies[1]);
        let dv = |b: &crashrecon_core::results::ImpactBody| b.delta_v[0].hypot(b.delta_v[1]);
        assert!((dv(b1) - dv(b2)).abs() < 1e-9 * dv(b1), "μ {friction}: Δv {} vs {}", dv(b1), dv(b2));
        assert!((b1.delta_yaw_rate - b2.delta_yaw_rate).abs() < 1e-9 * b1.delta_yaw_rate.abs(),
                "μ {friction}: Δr {} vs {}", b1.delta_yaw_rate, b2.delta_yaw_rate);
        // and they turn towards the struck (left) side, counter-clockwise
        assert!(b1.delta_yaw_rate > 0.0, "μ {friction}: {}", b1.delta_yaw_rate);
    }
}

#[test]
fn t_bone_and_oblique_contact_planes_are_the_struck_side() {
    // car 1 into the left side of car 2 (heading +Y) at 90°, 60° and 30°: the plane is car
    // 2's side (normal ±X) within 1° (the overlap diagonal tilted it about 48° at 90°)
    for approach_deg in [90.0_f64, 60.0, 30.0] {
        // car 1's front centre aimed at car 2's left side, 0.5 m ahead of its CG
        let a = (90.0 - approach_deg).to_radians();
        let (aim_x, aim_y) = (-0.9, 0.2);
        let c1 = car(aim_x - 8.1 * a.cos(), aim_y - 8.1 * a.sin(), a, 14.0);
        let c2 = car(0.0, -0.3, std::f64::consts::FRAC_PI_2, 0.0);
        let (_, im) = first_automatic_impact(c1, c2, 0.5);
        let struck_heading = im.bodies[1].pose[2];
        let side = [struck_heading.cos(), struck_heading.sin()];
        assert!(
            (line_angle_deg(im.normal, side) - 90.0).abs() < 1.0,
            "{approach_deg}°: normal {:?}, struck heading {struck_heading}", im.normal
        );
        if approach_deg == 90.0 {
            assert_eq!(im.bodies[1].pdof_clock, 9);
        }
    }
}

#[test]
fn small_overlap_wall_contact_plane_is_the_wall_face_and_the_car_yaws_towards_the_struck_side() {
    // IIHS small-overlap geometry: 18 m/s into a flat rigid wall that covers 20–30 % of the
    // car's width on its left (driver) side. The plane is the wall face (normal −X) within
    // 1°, not the overlap diagonal; the car loses much of its forward speed and yaws
    // counter-clockwise (ISO), nose towards the struck side, as measured (Brach, Brach &
    // Pongetti, SAE 2014-01-0469: 60–245 °/s); the diagonal rule gave about −50 °/s.
    for overlap in [0.2_f64, 0.25, 0.3] {
        let y_edge = 0.9 - overlap * 1.8;
        let r = run(json!({
            "vehicles": [car(-3.0, 0.0, 0.0, 18.0)],
            "obstacles": [{"name": "wall", "polygon": [[0.0, y_edge], [1.0, y_edge], [1.0, 20.0], [0.0, 20.0]]}],
            "contact": {"enabled": true, "penetration_time": 0.05, "restitution": 0.1, "friction": 0.5},
            "options": {"t_max": 60.0}
        }));
        let im = r.impacts.first().expect("an impact");
        let b = &im.bodies[0];
        let case = format!("overlap {overlap}");
        assert!(line_angle_deg(im.normal, [1.0, 0.0]) < 1.0, "{case}: normal {:?}", im.normal);
        assert!(im.normal[0] < 0.0, "{case}");
        eprintln!("{case}: dv {:?} yaw rate after {:.1} deg/s, kind {:?}, mu/mu0 {:?}, impulses {}",
                  b.delta_v, b.velocity_after[2].to_degrees(), im.kind, im.impulse_ratio_fraction, r.impacts.len());
        assert!(b.velocity_after[2].to_degrees() > 30.0, "{case}: yaw rate {}", b.velocity_after[2].to_degrees());
        assert!(-b.delta_v[0] > 0.4 * 18.0, "{case}: Δv_x {}", b.delta_v[0]);
    }
}

/// Rest poses, first-impact Δv per body, impulse events and sustained contacts of one run.
type StepRun = (Vec<[f64; 3]>, Vec<f64>, usize, usize);

/// [`StepRun`] of `scenario` at time steps 2, 1 and 0.5 ms.
fn at_three_steps(scenario: &Value) -> Vec<StepRun> {
    [0.002, 0.001, 0.0005]
        .iter()
        .map(|dt| {
            let mut s = scenario.clone();
            for v in s["vehicles"].as_array_mut().unwrap() {
                v["inputs"] = json!({"brake": [{"at": [0.0, 0.8], "value": [0.0, 0.9]}]});
            }
            s["options"]["dt"] = json!(dt);
            s["options"]["record"] = json!(false);
            let r = run(s);
            assert_eq!(r.status, Status::AtRest, "dt {dt}: {:?} {:?}", r.vehicles, r.contacts);
            let dv = r.impacts[0].bodies.iter().map(|b| b.delta_v_magnitude).collect();
            (r.vehicles.iter().map(|v| v.rest_pose).collect(), dv, r.impacts.len(), r.contacts.len())
        })
        .collect()
}

#[test]
fn sustained_contact_results_converge_when_the_step_is_halved() {
    // T-bone (automatic contact) and a car scraping along a wall at 20°: with contact
    // resolved every step, rest poses move < 2 cm and Δv < 1 % from dt = 2 ms to 1 and 0.5 ms
    let tbone = json!({"vehicles": [car(-8.0, 0.0, 0.0, 14.0), car(0.0, -0.3, std::f64::consts::FRAC_PI_2, 4.0)],
                       "contact": {"enabled": true, "penetration_time": 0.05}, "options": {"t_max": 60.0}});
    let scrape = json!({"vehicles": [car(0.0, 0.0, 20f64.to_radians(), 15.0)],
                        "obstacles": [{"name": "wall", "polygon": [[-50.0, 1.5], [2000.0, 1.5], [2000.0, 3.0], [-50.0, 3.0]]}],
                        "contact": {"enabled": true, "penetration_time": 0.05, "restitution": 0.1, "friction": 0.5},
                        "options": {"t_max": 60.0}});
    for (name, s) in [("tbone", tbone), ("scrape", scrape)] {
        let runs = at_three_steps(&s);
        let (ref_pose, ref_dv, _, _) = &runs[0];
        for (k, (pose, dv, n_imp, n_con)) in runs.iter().enumerate() {
            let moved = pose.iter().zip(ref_pose).map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1])).fold(0.0, f64::max);
            let dv_rel = dv.iter().zip(ref_dv).map(|(a, b)| ((a - b) / b).abs()).fold(0.0, f64::max);
            let case = format!("{name}, run {k}: rest moved {moved:.4} m, Δv {:.3} %, {n_imp} impulses, {n_con} contacts", 100.0 * dv_rel);
            assert!(moved < 0.02 && dv_rel < 0.01, "{case}");
            // persisting contact is not a train of impulse events
            assert!(*n_imp <= 2 && *n_con >= 1, "{case}");
        }
    }
}

#[test]
fn sustained_contact_takes_energy_out_and_never_lets_the_car_sink_into_the_wall() {
    // the wall scrape of the convergence test at 5–45°, μ 0.3 and 0.8: the per-step
    // contact does negative work only, its impulse is the car's momentum change outside the
    // impulse events and tires, and the car never goes deeper than at the first impulse
    for angle_deg in [5.0_f64, 20.0, 45.0] {
        for friction in [0.3, 0.8] {
            let r = run(json!({
                "vehicles": [car(0.0, 0.0, angle_deg.to_radians(), 15.0)],
                "obstacles": [{"name": "wall", "polygon": [[-50.0, 1.5], [2000.0, 1.5], [2000.0, 3.0], [-50.0, 3.0]]}],
                "contact": {"enabled": true, "penetration_time": 0.05, "restitution": 0.1, "friction": friction},
                "options": {"t_max": 300.0, "record_interval": 0.0}
            }));
            let case = format!("{angle_deg}°, μ {friction}");
            assert_eq!(r.status, Status::AtRest, "{case}");
            assert!(r.impacts.len() <= 2, "{case}: {} impulse events", r.impacts.len());
            for c in &r.contacts {
                assert!(c.normal_work >= -1e-9 && c.friction_work >= -1e-6, "{case}: {c:?}");
                assert!(c.end >= c.start && c.steps >= 1, "{case}: {c:?}");
                // the wall pushes the car away from it (−Y) and, with friction, backwards
                assert!(c.impulse[1] <= 1e-9, "{case}: {c:?}");
            }
            let first = r.impacts[0].time;
            let at_first = deepest_intrusion_beyond(&r, 1.5, 0.0..=first);
            let later = deepest_intrusion_beyond(&r, 1.5, first + 0.002..=f64::INFINITY);
            assert!(later <= at_first + 0.01, "{case}: {at_first:.3} m at the first impulse, {later:.3} m later");
        }
    }
}

#[test]
fn a_block_pressed_against_a_wall_by_a_cross_slope_loses_speed_mu_g_sin_alpha_per_second() {
    // A car on a (nearly) frictionless road sloping towards a wall (face y = 1.5 m) at
    // angle α slides along the wall at 15 m/s: gravity presses it against the wall with
    // m g sin α, so wall friction μ takes μ g sin α of its speed per second (closed form:
    // v(t) = v₀ − μ g sin α t while it slides). The contact is resolved every step; its
    // summed impulse must equal the car's momentum change less the weight's share, its
    // friction work μ m g sin α times the distance slid, and the car must not sink in.
    let g = crashrecon_core::G;
    for alpha in [0.05_f64, 0.1] {
        for friction in [0.3, 0.8] {
            let mut c = car(0.0, 1.5 - 0.9 - 0.0005, 0.0, 15.0);
            c["rolling_resistance"] = json!(0.0);
            let r = run(json!({
                "vehicles": [c],
                "road": {"mu": 0.01, "grade": {"angle": alpha, "downhill_direction": std::f64::consts::FRAC_PI_2}},
                "obstacles": [{"name": "wall", "polygon": [[-50.0, 1.5], [2000.0, 1.5], [2000.0, 3.0], [-50.0, 3.0]]}],
                "contact": {"enabled": true, "penetration_time": 0.05, "restitution": 0.0, "friction": friction},
                "options": {"t_max": 3.0, "record_interval": 0.0}
            }));
            let case = format!("α {alpha}, μ {friction}");
            assert_eq!(r.impacts.len(), 1, "{case}");
            assert_eq!(r.contacts.len(), 1, "{case}");
            let con = &r.contacts[0];
            let h = &r.history.vehicles[0];
            let t = &r.history.time;
            let at = |time: f64| t.iter().position(|&s| s >= time - 1e-9).expect("recorded");
            let (a, b) = (at(con.after_impulse_at), at(con.end));
            let speed = |k: usize| h.velocity_x[k].hypot(h.velocity_y[k]);
            let duration = t[b] - t[a];
            let predicted = friction * g * alpha.sin() * duration;
            let lost = speed(a) - speed(b);
            assert!((lost / predicted - 1.0).abs() < 0.01, "{case}: lost {lost:.4} m/s, closed form {predicted:.4}");
            // momentum: m Δv = contact impulse + weight component (tires ≈ 0 on this road)
            let m = 1500.0;
            let px = m * (h.velocity_x[b] - h.velocity_x[a]);
            let py = m * (h.velocity_y[b] - h.velocity_y[a]) - m * g * alpha.sin() * duration;
            assert!((con.impulse[0] / px - 1.0).abs() < 0.01, "{case}: {:.1} vs {px:.1} N s", con.impulse[0]);
            assert!((con.impulse[1] / py - 1.0).abs() < 0.01, "{case}: {:.1} vs {py:.1} N s", con.impulse[1]);
            let slid = h.x[b] - h.x[a];
            let work = friction * m * g * alpha.sin() * slid;
            assert!((con.friction_work / work - 1.0).abs() < 0.01, "{case}: {:.0} vs {work:.0} J", con.friction_work);
            assert!(con.normal_work >= 0.0 && con.normal_work < 0.001 * con.friction_work, "{case}: {con:?}");
            // no penetration growth: the CG stays where the first impulse left it
            let y_after = h.y[a];
            let deepest = h.y[a..=b].iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            assert!(deepest - y_after < 0.005, "{case}: sank {:.4} m", deepest - y_after);
        }
    }
}
