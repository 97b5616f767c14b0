//! Bounded work and loud failures: every run ends (whatever its record interval), the
//! spec's step and sample caps are refused in `Model::new` with the field, the limit and
//! the value, a cancel token or a time budget stops `simulate` and `run_batch` without a
//! partial result (and changes nothing when it does not fire), and a non-finite batch
//! value flags its row with its own status code.

use std::sync::mpsc;
use std::thread;
use std::time::{Duration, Instant};

use crashrecon_core::batch::{run_batch, run_batch_with, status_code};
use crashrecon_core::error::Error;
use crashrecon_core::results::Status;
use crashrecon_core::{simulate, simulate_with, Budget, CancelToken, Model, ScenarioSpec, StopReason};
use proptest::prelude::*;
use serde_json::{json, Value};

fn car(x: f64, y: f64, heading: f64, speed: f64) -> Value {
    json!({
        "name": "car", "mass": 1500.0, "yaw_inertia": 2400.0,
        "cg_to_front_axle": 1.2, "wheelbase": 2.7, "track_front": 1.5, "track_rear": 1.5,
        "outline": {"rectangle": {"length": 4.5, "width": 1.8, "front_overhang": 0.9}},
        "initial": {"x": x, "y": y, "heading": heading, "speed": speed},
        "inputs": {"brake": [{"at": [0.0], "value": [0.5]}]}
    })
}

/// Two cars, an explicit impulse at t = 0, contact detection on (the bench scenario's kind).
fn two_cars(options: Value) -> Value {
    json!({
        "vehicles": [car(-2.3, 0.0, 0.0, 15.0), car(0.9, 1.0, 120f64.to_radians(), 8.0)],
        "road": {"mu": 0.8},
        "impacts": [{"vehicle": 0, "partner": {"vehicle": 1}, "time": 0.0, "point": [0.0, 0.1],
                     "plane_angle": 120f64.to_radians(), "restitution": 0.1, "friction": 0.5}],
        "options": options
    })
}

fn model(spec: &Value) -> Result<Model, crashrecon_core::ModelError> {
    Model::new(serde_json::from_value::<ScenarioSpec>(spec.clone()).unwrap())
}

/// Run `f` on a thread; fail (instead of hanging the test run) if it takes over `limit`.
fn within<T: Send + 'static>(limit: Duration, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(limit).unwrap_or_else(|_| panic!("did not finish within {limit:?}"))
}

#[test]
fn record_interval_below_clock_resolution_still_ends() {
    // the old catch-up loop (`next_record += interval` until past `time`) never ended for
    // these: 1e-300 and 5e-324 add nothing to a time of order 1 s
    for interval in [1e-300, 5e-324, 1e-9] {
        let spec = two_cars(json!({"t_max": 2.0, "record_interval": interval}));
        let r = within(Duration::from_secs(20), move || simulate(&model(&spec).unwrap()));
        // an interval shorter than the step records every step (plus the initial state)
        assert_eq!(r.history.time.len() as u64, r.steps + 1, "interval {interval}");
        assert!(r.end_time <= 2.0 + 1e-9);
    }
}

#[test]
fn record_interval_records_on_its_multiples() {
    let spec = two_cars(json!({"t_max": 1.0, "record_interval": 0.05, "dt": 0.002}));
    let r = simulate(&model(&spec).unwrap());
    let t = &r.history.time;
    // every sample but the last (the end state) lies on a multiple of the interval
    for (k, &ti) in t[..t.len() - 1].iter().enumerate() {
        assert!((ti - 0.05 * k as f64).abs() < 1e-9, "sample {k} at {ti}");
    }
}

#[test]
fn step_count_above_the_cap_is_refused_with_field_limit_and_value() {
    // 512 s at 2^-16 s: 2^25 = 3.3554432e7 steps > 1e7
    let e = model(&two_cars(json!({"t_max": 512.0, "dt": 1.0 / 65536.0, "record": false}))).unwrap_err();
    assert_eq!(e.field, "options.t_max");
    assert!(e.message.contains("<= 1e7 steps") && e.message.contains("got 3.3554432e7"), "{}", e.message);
}

#[test]
fn recorded_samples_above_the_cap_are_refused_only_when_recording() {
    // 200 s recorded every 1e-4 s step: 2e6 samples > 1e6
    let opts = json!({"t_max": 200.0, "dt": 1e-4, "record_interval": 0.0});
    let e = model(&two_cars(opts)).unwrap_err();
    assert_eq!(e.field, "options.record_interval");
    assert!(e.message.contains("<= 1e6 recorded samples") && e.message.contains("got 2e6"), "{}", e.message);
    // the same run without histories is within the step cap
    assert!(model(&two_cars(json!({"t_max": 200.0, "dt": 1e-4, "record": false}))).is_ok());
    // a tiny interval counts as one sample per step
    let e = model(&two_cars(json!({"t_max": 200.0, "dt": 1e-4, "record_interval": 1e-300}))).unwrap_err();
    assert_eq!(e.field, "options.record_interval");
}

#[test]
fn unfired_budget_leaves_the_result_bit_identical() {
    let m = model(&two_cars(json!({"t_max": 10.0}))).unwrap();
    let plain = serde_json::to_string(&simulate(&m)).unwrap();
    let tok = CancelToken::new();
    let budget = Budget::new(Some(tok), Some(Duration::from_secs(3600)));
    let budgeted = serde_json::to_string(&simulate_with(&m, &budget).unwrap()).unwrap();
    assert_eq!(plain, budgeted);
}

#[test]
fn cancelled_token_stops_simulate_before_and_during_the_run() {
    let m = model(&two_cars(json!({"t_max": 10.0}))).unwrap();
    let tok = CancelToken::new();
    tok.cancel();
    let e = simulate_with(&m, &Budget::new(Some(tok), None)).unwrap_err();
    assert_eq!(e.reason, StopReason::Cancelled);

    // a 500 s rolling run (2.5e6 steps at 2e-4 s) cancelled from another thread after 50 ms
    let spec = json!({"vehicles": [car(0.0, 0.0, 0.0, 20.0)], "road": {"mu": 0.8},
                      "options": {"t_max": 500.0, "dt": 2e-4, "record": false, "rest_speed": 1e-6}});
    let mut spec = spec;
    spec["vehicles"][0]["inputs"] = json!({});
    let tok = CancelToken::new();
    let t = tok.clone();
    thread::spawn(move || {
        thread::sleep(Duration::from_millis(50));
        t.cancel();
    });
    let started = Instant::now();
    let e = within(Duration::from_secs(30), move || {
        let m = model(&spec).unwrap();
        simulate_with(&m, &Budget::new(Some(tok), None)).map(|r| r.steps)
    })
    .unwrap_err();
    assert_eq!(e.reason, StopReason::Cancelled);
    assert!(started.elapsed() < Duration::from_secs(10));
}

#[test]
fn time_budget_stops_simulate_with_reason_time_budget() {
    let mut spec = json!({"vehicles": [car(0.0, 0.0, 0.0, 20.0)], "road": {"mu": 0.8},
                          "options": {"t_max": 500.0, "dt": 2e-4, "record": false}});
    spec["vehicles"][0]["inputs"] = json!({});
    let m = model(&spec).unwrap();
    let e = within(Duration::from_secs(30), move || {
        simulate_with(&m, &Budget::new(None, Some(Duration::from_millis(20)))).map(|r| r.steps)
    })
    .unwrap_err();
    assert_eq!(e.reason, StopReason::TimeBudget);
    assert_eq!(e.to_string(), "time budget of 0.02 s exceeded");
}

#[test]
fn batch_is_stopped_by_its_budget_and_unchanged_when_not() {
    let base = two_cars(json!({"t_max": 10.0}));
    let paths = vec!["vehicles[0].initial.speed".to_string(), "road.mu".to_string()];
    let values: Vec<f64> = (0..40).flat_map(|i| [10.0 + 0.25 * i as f64, 0.6 + 0.005 * i as f64]).collect();
    let plain = run_batch(&base, &paths, &values, Some(2)).unwrap();
    let budget = Budget::new(Some(CancelToken::new()), Some(Duration::from_secs(3600)));
    let budgeted = run_batch_with(&base, &paths, &values, Some(2), &budget).unwrap();
    assert_eq!(format!("{plain:?}"), format!("{budgeted:?}"));

    let tok = CancelToken::new();
    tok.cancel();
    match run_batch_with(&base, &paths, &values, Some(2), &Budget::new(Some(tok), None)) {
        Err(Error::Interrupted(e)) => assert_eq!(e.reason, StopReason::Cancelled),
        other => panic!("expected an interruption, got {other:?}"),
    }
    let many: Vec<f64> = values.iter().cycle().take(values.len() * 50).copied().collect();
    let budget = Budget::new(None, Some(Duration::from_millis(5)));
    match run_batch_with(&base, &paths, &many, Some(2), &budget) {
        Err(Error::Interrupted(e)) => assert_eq!(e.reason, StopReason::TimeBudget),
        other => panic!("expected an interruption, got {:?}", other.map(|s| s.n)),
    }
}

#[test]
fn non_finite_batch_values_flag_their_row_naming_the_path() {
    // `initial.course` is optional: NaN used to be written as null and read as its default
    let base = two_cars(json!({"t_max": 5.0}));
    let paths = vec!["vehicles[0].initial.course".to_string(), "vehicles[1].initial.speed".to_string()];
    let values = [0.1, 8.0, f64::NAN, 8.0, 0.1, f64::INFINITY, f64::NEG_INFINITY, f64::NAN];
    let s = run_batch(&base, &paths, &values, Some(1)).unwrap();
    assert_eq!(s.status, vec![status_code::AT_REST, 5, 5, 5]);
    assert_eq!(status_code::NON_FINITE_INPUT, 5);
    assert_eq!(s.error[1].as_deref(), Some("vehicles[0].initial.course: must be finite, got NaN"));
    assert_eq!(s.error[2].as_deref(), Some("vehicles[1].initial.speed: must be finite, got inf"));
    assert_eq!(s.error[3].as_deref(), Some("vehicles[0].initial.course: must be finite, got -inf"));
    assert!(s.rest_pose[3 * 2 * 1..].iter().all(|x| x.is_nan()));
    assert!(s.final_velocity[3 * 2 * 1..].iter().all(|x| x.is_nan()));
    // the valid row ran to rest: its final velocity is zero
    assert!(s.final_velocity[..3 * 2].iter().all(|&x| x == 0.0), "{:?}", &s.final_velocity[..6]);
}

/// A value that is finite, or NaN / +inf / −inf about one time in three.
fn maybe_non_finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => 0.3..1.2f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn every_row_with_a_non_finite_value_is_flagged(
        rows in prop::collection::vec(prop::collection::vec(maybe_non_finite(), 4), 1..12),
    ) {
        let base = two_cars(json!({"t_max": 3.0}));
        let paths: Vec<String> = ["road.mu", "vehicles[0].initial.course", "impacts[0].friction",
                                  "vehicles[1].initial.yaw_rate"].iter().map(|s| s.to_string()).collect();
        let values: Vec<f64> = rows.iter().flatten().copied().collect();
        let s = run_batch(&base, &paths, &values, Some(2)).unwrap();
        for (i, row) in rows.iter().enumerate() {
            match row.iter().position(|v| !v.is_finite()) {
                Some(j) => {
                    prop_assert_eq!(s.status[i], status_code::NON_FINITE_INPUT);
                    let msg = s.error[i].as_deref().unwrap();
                    prop_assert!(msg.starts_with(&format!("{}: must be finite", paths[j])), "{}", msg);
                }
                None => prop_assert!(s.status[i] != status_code::NON_FINITE_INPUT),
            }
        }
    }
}

#[test]
fn run_ends_at_its_step_cap_even_with_a_long_t_max() {
    // the longest run the caps allow ends by its time limit, with steps <= max_steps
    let mut spec = json!({"vehicles": [car(0.0, 0.0, 0.0, 20.0)], "road": {"mu": 0.8},
                          "options": {"t_max": 100.0, "dt": 0.05, "record": true, "record_interval": 0.0,
                                      "rest_speed": 1e-9, "rest_yaw_rate": 1e-9}});
    spec["vehicles"][0]["inputs"] = json!({});
    let m = model(&spec).unwrap();
    let r = simulate(&m);
    assert!(r.steps <= m.options.max_steps());
    assert!(matches!(r.status, Status::TimeLimit | Status::AtRest));
}

#[test]
fn huge_masses_end_the_run_without_a_panic() {
    // found by the fuzzer: inf − inf in the load transfer made f64::clamp panic (NaN
    // bounds); the non-finite value now reaches the step's check and ends the run
    for mass in [1e300, f64::MAX] {
        let mut spec = two_cars(json!({"t_max": 2.0}));
        spec["vehicles"][0]["mass"] = json!(mass);
        spec["vehicles"][0]["yaw_inertia"] = json!(mass);
        if let Ok(m) = model(&spec) {
            let r = simulate(&m);
            assert!(r.steps <= m.options.max_steps());
        }
    }
}
