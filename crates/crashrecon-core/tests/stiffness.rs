//! The crush stiffness impact model (`stiffness.rs`) through the engine: each test is named
//! by the physical claim it checks, against a closed form or a conservation law.

use std::f64::consts::{FRAC_PI_2, PI};

use crashrecon_core::results::{ImpactKind, ImpactRecord, SimResult};
use crashrecon_core::spec::ScenarioSpec;
use crashrecon_core::{simulate, Model};
use serde_json::{json, Value};

const MASS: f64 = 1500.0;
const YAW_INERTIA: f64 = 2400.0;
const WIDTH: f64 = 1.5;

fn car(x: f64, y: f64, heading: f64, speed: f64, mass: f64) -> Value {
    json!({
        "name": "car", "mass": mass, "yaw_inertia": YAW_INERTIA * mass / MASS,
        "cg_to_front_axle": 1.2, "wheelbase": 2.7, "track_front": 1.5, "track_rear": 1.5,
        "outline": {"rectangle": {"length": 4.5, "width": 1.8, "front_overhang": 0.9}},
        "initial": {"x": x, "y": y, "heading": heading, "speed": speed}
    })
}

/// A stiffness impact of body 1 on `partner` at `point` across a plane at `plane_angle`.
fn stiffness_impact(partner: Value, point: [f64; 2], plane_angle: f64, e: f64, mu: f64, faces: Value, substep: f64) -> Value {
    json!({
        "vehicle": 0, "partner": partner, "time": 0.0, "point": point, "plane_angle": plane_angle,
        "restitution": e, "friction": mu, "model": "stiffness",
        "stiffness": {"width": WIDTH, "stations": 6, "substep": substep, "faces": faces}
    })
}

fn scenario(vehicles: Vec<Value>, impact: Value) -> Value {
    json!({
        "vehicles": vehicles,
        "obstacles": [{"name": "wall", "polygon": [[2.25, -5.0], [2.55, -5.0], [2.55, 5.0], [2.25, 5.0]]}],
        "impacts": [impact],
        "contact": {"enabled": false},
        "options": {"t_max": 0.01, "record": false}
    })
}

fn run(v: Value) -> SimResult {
    let spec: ScenarioSpec = serde_json::from_value(v).expect("valid spec json");
    simulate(&Model::new(spec).expect("valid model"))
}

/// A car at 15 m/s head-on into the rigid wall at x = 2.25 (its front bumper).
fn wall_impact(speed: f64, a: f64, b: f64, e: f64, substep: f64) -> ImpactRecord {
    let impact = stiffness_impact(json!({"obstacle": 0}), [2.25, 0.0], FRAC_PI_2, e, 0.0, json!([{"a": a, "b": b}]), substep);
    let r = run(scenario(vec![car(0.0, 0.0, 0.0, speed, MASS)], impact));
    r.impacts[0].clone()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn rigid_wall_linear_spring_max_crush_and_time_match_closed_form() {
    let (v, b) = (15.0, 1.0e6);
    let im = wall_impact(v, 0.0, b, 0.0, 1e-5);
    let pulse = im.pulse.as_ref().expect("stiffness impact has a pulse");
    // m ẍ = −B w x: C = v √(m / (B w)), t_max = (π/2) √(m / (B w))
    let root = (MASS / (b * WIDTH)).sqrt();
    let (crush, t_max) = (v * root, 0.5 * PI * root);
    assert!(rel(pulse.max_crush_m, crush) < 0.01, "crush {} vs {crush}", pulse.max_crush_m);
    assert!(rel(pulse.time_of_max_crush_s, t_max) < 0.01, "t {} vs {t_max}", pulse.time_of_max_crush_s);
    // plastic: Δv = v, the whole crush stays
    let dv = im.bodies[0].delta_v;
    assert!(rel(-dv[0], v) < 0.01 && dv[1].abs() < 1e-9, "dv {dv:?}");
    assert!(pulse.residual_crush_m[0].iter().all(|&c| rel(c, crush) < 0.01));
    // record fields consistent: impulse = m Δv, the energy lost is the crush energy
    assert!(rel(im.impulse[0], MASS * dv[0]) < 1e-9);
    assert!(rel(im.energy_dissipated, 0.5 * MASS * v * v) < 0.01);
    assert!(rel(pulse.crush_energy_j[0], im.energy_dissipated) < 1e-6);
    assert_eq!(im.kind, ImpactKind::Full);
    assert!(!pulse.capped);
}

#[test]
fn rigid_wall_with_threshold_a_max_crush_matches_energy() {
    let (v, a, b) = (15.0, 60_000.0, 1.0e6);
    let im = wall_impact(v, a, b, 0.0, 1e-5);
    let pulse = im.pulse.as_ref().unwrap();
    // ½ m v² = w (A C + B C²/2) ⇒ C = (−A + √(A² + 2 B E/w)) / B
    let e_per_w = 0.5 * MASS * v * v / WIDTH;
    let crush = (-a + (a * a + 2.0 * b * e_per_w).sqrt()) / b;
    assert!(rel(pulse.max_crush_m, crush) < 0.01, "crush {} vs {crush}", pulse.max_crush_m);
    assert!(rel(-im.bodies[0].delta_v[0], v) < 0.01);
    // the peak force is (A + B C) w
    let peak = pulse.normal_force_n.iter().cloned().fold(0.0, f64::max);
    assert!(rel(peak, (a + b * crush) * WIDTH) < 0.01, "peak {peak}");
}

#[test]
fn restitution_sets_separation_to_approach_velocity_ratio() {
    for &a in &[0.0, 60_000.0] {
        let im = wall_impact(15.0, a, 1.0e6, 0.3, 1e-5);
        let ratio = -im.normal_velocity_after / im.normal_velocity_before;
        assert!(rel(ratio, 0.3) < 0.01, "A {a}: separation/approach {ratio}");
        let pulse = im.pulse.as_ref().unwrap();
        // the crush left is below the maximum, the returned energy ε² of the absorbed
        assert!(pulse.residual_crush_m[0][0] < pulse.max_crush_m);
        assert!(rel(im.energy_dissipated, (1.0 - 0.09) * 0.5 * MASS * 15.0 * 15.0) < 0.01);
        assert!(pulse.duration_s > pulse.time_of_max_crush_s);
    }
}

/// Car 1 (mass m1, 15 m/s) head-on into car 2 (mass m2, 10 m/s), bumpers meeting at x = 2.25.
fn head_on(m1: f64, m2: f64, faces: Value, e: f64) -> ImpactRecord {
    let impact = stiffness_impact(json!({"vehicle": 1}), [2.25, 0.0], FRAC_PI_2, e, 0.5, faces, 1e-5);
    let vehicles = vec![car(0.0, 0.0, 0.0, 15.0, m1), car(4.5, 0.0, PI, 10.0, m2)];
    run(scenario(vehicles, impact)).impacts[0].clone()
}

#[test]
fn head_on_vehicles_conserve_momentum_split_crush_in_series_and_account_energy() {
    let cases = [
        (1500.0, 1500.0, (0.0, 1.0e6), (0.0, 1.0e6), 0.0),
        (1500.0, 1100.0, (0.0, 1.0e6), (0.0, 2.5e6), 0.0),
        (1800.0, 1200.0, (50_000.0, 8.0e5), (90_000.0, 1.6e6), 0.2),
    ];
    for &(m1, m2, (a1, b1), (a2, b2), e) in &cases {
        let im = head_on(m1, m2, json!([{"a": a1, "b": b1}, {"a": a2, "b": b2}]), e);
        let pulse = im.pulse.as_ref().unwrap();
        let (dv1, dv2) = (im.bodies[0].delta_v, im.bodies[1].delta_v);
        // m1 Δv1 + m2 Δv2 = 0
        let p1 = m1 * dv1[0];
        assert!((p1 + m2 * dv2[0]).abs() < 1e-9 * p1.abs(), "momentum {p1} vs {}", m2 * dv2[0]);
        // series: the same p on both faces, A1 + B1 c1 = A2 + B2 c2 where both crush
        let (c1, c2) = (pulse.residual_crush_m[0][2], pulse.residual_crush_m[1][2]);
        if e == 0.0 {
            // A = 0: c1 / c2 = B2 / B1
            assert!(rel(c1 / c2, b2 / b1) < 1e-9, "c1/c2 {} vs {}", c1 / c2, b2 / b1);
            assert!(rel(c1 + c2, pulse.max_crush_m) < 1e-9);
        } else {
            let (at_max1, at_max2) = (c1 * pulse.max_crush_m / (c1 + c2), c2 * pulse.max_crush_m / (c1 + c2));
            assert!(rel(a1 + b1 * at_max1, a2 + b2 * at_max2) < 1e-9);
        }
        // crush energies (and friction work, zero head-on) add up to the energy lost
        let absorbed: f64 = pulse.crush_energy_j.iter().sum::<f64>() + pulse.friction_work_j;
        assert!(rel(absorbed, im.energy_dissipated) < 1e-6, "{absorbed} vs {}", im.energy_dissipated);
        // plastic: common velocity, energy lost ½ m* v_rel²
        if e == 0.0 {
            let m_star = m1 * m2 / (m1 + m2);
            assert!(rel(im.energy_dissipated, 0.5 * m_star * 25.0 * 25.0) < 0.01);
        }
        let shares = im.bodies[0].deformation_energy + im.bodies[1].deformation_energy;
        assert!(rel(shares, im.energy_dissipated) < 1e-12);
    }
}

/// An oblique, eccentric vehicle impact with friction and restitution.
fn oblique(substep: f64) -> ImpactRecord {
    let faces = json!([{"a": 40_000.0, "b": 9.0e5}, {"a": 30_000.0, "b": 6.0e5}]);
    let impact = stiffness_impact(json!({"vehicle": 1}), [2.25, 0.5], 1.2, 0.15, 0.4, faces, substep);
    let vehicles = vec![car(0.0, 0.0, 0.0, 16.0, 1500.0), car(3.4, 1.8, 2.2, 6.0, 1250.0)];
    run(scenario(vehicles, impact)).impacts[0].clone()
}

#[test]
fn halving_substep_changes_delta_v_below_0_1_percent() {
    let (coarse, fine) = (oblique(1e-4), oblique(5e-5));
    for k in 0..2 {
        let (a, b) = (coarse.bodies[k].delta_v, fine.bodies[k].delta_v);
        let diff = (a[0] - b[0]).hypot(a[1] - b[1]);
        let size = b[0].hypot(b[1]);
        assert!(diff < 1e-3 * size, "body {k}: {a:?} vs {b:?}");
        let (wa, wb) = (coarse.bodies[k].delta_yaw_rate, fine.bodies[k].delta_yaw_rate);
        assert!((wa - wb).abs() < 1e-3 * wb.abs(), "body {k}: yaw {wa} vs {wb}");
    }
    assert!(rel(coarse.energy_dissipated, fine.energy_dissipated) < 1e-3);
}

#[test]
fn eccentric_impact_yaws_with_moment_sign_and_conserves_angular_momentum() {
    // car 1 runs into the back of a stopped car 2, the contact centred 0.6 m left of both CGs
    let faces = json!([{"a": 40_000.0, "b": 1.0e6}, {"a": 40_000.0, "b": 1.0e6}]);
    for &mu in &[0.0, 0.5] {
        let impact = stiffness_impact(json!({"vehicle": 1}), [2.25, 0.6], FRAC_PI_2, 0.1, mu, faces.clone(), 1e-4);
        let vehicles = vec![car(0.0, 0.0, 0.0, 15.0, 1500.0), car(4.5, 0.0, 0.0, 0.0, 1300.0)];
        let im = run(scenario(vehicles, impact)).impacts[0].clone();
        let (b1, b2) = (&im.bodies[0], &im.bodies[1]);
        // force on car 1 −X at r = (2.25, 0.6): r × F = −0.6 F_x > 0 (left, counter-clockwise);
        // on car 2 +X at r = (−2.25, 0.6): clockwise
        assert!(b1.delta_yaw_rate > 0.05, "car 1 yaw {}", b1.delta_yaw_rate);
        assert!(b2.delta_yaw_rate < -0.05, "car 2 yaw {}", b2.delta_yaw_rate);
        // L_O = Σ m (X V_Y − Y V_X) + I r about the world origin
        let inertia = [YAW_INERTIA, YAW_INERTIA * 1300.0 / MASS];
        let masses = [1500.0, 1300.0];
        let moment = |v: fn(&crashrecon_core::results::ImpactBody) -> [f64; 3]| -> f64 {
            [b1, b2]
                .iter()
                .enumerate()
                .map(|(k, b)| {
                    let (p, s) = (b.pose, v(b));
                    masses[k] * (p[0] * s[1] - p[1] * s[0]) + inertia[k] * s[2]
                })
                .sum()
        };
        let (before, after) = (moment(|b| b.velocity_before), moment(|b| b.velocity_after));
        let scale = 1500.0 * 15.0 * 0.6;
        assert!((after - before).abs() < 1e-9 * scale, "L {before} -> {after}");
        // crush energies and friction work add up to the energy lost
        let pulse = im.pulse.as_ref().unwrap();
        assert!(pulse.crush_energy_j.iter().all(|&e| e > 0.0));
        let absorbed: f64 = pulse.crush_energy_j.iter().sum::<f64>() + pulse.friction_work_j;
        assert!(rel(absorbed, im.energy_dissipated) < 1e-6);
    }
}

fn error_of(impact_patch: impl Fn(&mut Value), partner: Value) -> String {
    let faces = match partner.get("obstacle") {
        Some(_) => json!([{"a": 40_000.0, "b": 1.0e6}]),
        None => json!([{"a": 40_000.0, "b": 1.0e6}, {"a": 40_000.0, "b": 1.0e6}]),
    };
    let mut impact = stiffness_impact(partner, [2.25, 0.0], FRAC_PI_2, 0.1, 0.5, faces, 1e-4);
    impact_patch(&mut impact);
    let vehicles = vec![car(0.0, 0.0, 0.0, 15.0, 1500.0), car(4.5, 0.0, PI, 10.0, 1500.0)];
    let spec: ScenarioSpec = serde_json::from_value(scenario(vehicles, impact)).expect("spec json");
    Model::new(spec).expect_err("invalid model").to_string()
}

/// A patch of a valid stiffness impact, its partner, and the error expected.
type InvalidCase = (Box<dyn Fn(&mut Value)>, Value, &'static str);

#[test]
fn invalid_stiffness_parameters_name_their_field() {
    let car2 = || json!({"vehicle": 1});
    let wall = || json!({"obstacle": 0});
    let cases: Vec<InvalidCase> = vec![
        (Box::new(|i| i["stiffness"]["faces"][0]["b"] = json!(-1.0)), car2(), "impacts[0].stiffness.faces[0].b: must be > 0, got -1"),
        (Box::new(|i| i["stiffness"]["faces"][1]["a"] = json!(-5.0)), car2(), "impacts[0].stiffness.faces[1].a: must be >= 0, got -5"),
        (Box::new(|i| i["stiffness"]["width"] = json!(0.0)), car2(), "impacts[0].stiffness.width: must be > 0, got 0"),
        (Box::new(|i| i["stiffness"]["stations"] = json!(0)), car2(), "impacts[0].stiffness.stations: must be in [1, 50], got 0"),
        (Box::new(|i| i["stiffness"]["stations"] = json!(51)), wall(), "impacts[0].stiffness.stations: must be in [1, 50], got 51"),
        (Box::new(|i| i["stiffness"]["substep"] = json!(0.02)), car2(), "impacts[0].stiffness.substep: must be <= 0.01 s, got 0.02"),
        (Box::new(|i| i["stiffness"]["substep"] = json!(0.0)), car2(), "impacts[0].stiffness.substep: must be > 0, got 0"),
        (
            Box::new(|i| i["stiffness"]["faces"] = json!([{"a": 1.0, "b": 1.0}])),
            car2(),
            "impacts[0].stiffness.faces: needs 2 entries (body 1's face, body 2's face) for a vehicle partner, got 1",
        ),
        (
            Box::new(|i| i["stiffness"]["faces"] = json!([{"a": 1.0, "b": 1.0}, {"a": 1.0, "b": 1.0}])),
            wall(),
            "impacts[0].stiffness.faces: needs 1 entry (body 1's face; the obstacle is rigid) for an obstacle partner, got 2",
        ),
        (
            Box::new(|i| {
                i.as_object_mut().unwrap().remove("stiffness");
            }),
            car2(),
            "impacts[0].stiffness: is required with \"model\": \"stiffness\"",
        ),
        (
            Box::new(|i| {
                i.as_object_mut().unwrap().remove("model");
            }),
            car2(),
            "impacts[0].stiffness: is only used with \"model\": \"stiffness\"",
        ),
        (
            Box::new(|i| i["impulse_ratio"] = json!(0.5)),
            car2(),
            "impacts[0].impulse_ratio: is not used by \"model\": \"stiffness\" (it takes `friction`); remove it",
        ),
    ];
    for (patch, partner, expected) in cases {
        assert_eq!(error_of(patch, partner), expected);
    }
    // an obstacle needs body 1's face only, and that is valid
    let impact = stiffness_impact(json!({"obstacle": 0}), [2.25, 0.0], FRAC_PI_2, 0.1, 0.5, json!([{"a": 0.0, "b": 1.0e6}]), 1e-4);
    let spec: ScenarioSpec = serde_json::from_value(scenario(vec![car(0.0, 0.0, 0.0, 15.0, 1500.0)], impact)).unwrap();
    assert!(Model::new(spec).is_ok());
}

#[test]
fn spec_without_model_serialises_as_before() {
    let text = r#"{"vehicle":0,"partner":{"obstacle":0},"time":0.0,"point":[2.25,0.0],"plane_angle":1.5707963267948966,"restitution":0.1,"friction":0.5}"#;
    let mut s = scenario(vec![car(0.0, 0.0, 0.0, 15.0, 1500.0)], serde_json::from_str(text).unwrap());
    let spec: ScenarioSpec = serde_json::from_value(s.clone()).unwrap();
    // the impact serialises byte for byte as it was read: no `model`, no `stiffness`
    assert_eq!(serde_json::to_string(&spec.impacts[0]).unwrap(), text);
    let again: ScenarioSpec = serde_json::from_str(&serde_json::to_string(&spec).unwrap()).unwrap();
    assert_eq!(again, spec);
    // the impulse record has no `pulse` key
    let r = simulate(&Model::new(spec).unwrap());
    let record = serde_json::to_value(&r.impacts[0]).unwrap();
    assert!(record.get("pulse").is_none(), "{record}");
    assert!(r.impacts[0].pulse.is_none());
    // a stiffness impact round-trips with its model and parameters
    s["impacts"][0] = stiffness_impact(json!({"obstacle": 0}), [2.25, 0.0], FRAC_PI_2, 0.1, 0.5, json!([{"a": 0.0, "b": 1.0e6}]), 1e-4);
    let spec: ScenarioSpec = serde_json::from_value(s.clone()).unwrap();
    assert_eq!(serde_json::to_value(&spec).unwrap()["impacts"], s["impacts"]);
    let r = simulate(&Model::new(spec).unwrap());
    assert!(serde_json::to_value(&r.impacts[0]).unwrap().get("pulse").is_some());
}
