//! Engine benchmark (not a test): a two-vehicle 60° front-to-side impact run from impact to
//! rest at default settings, and a batch of its variants.
//!
//! Run with `cargo run --release -p crashrecon-core --example bench`. Prints the machine,
//! ns per vehicle-step, simulations per second on one thread, the cost of building a model
//! from JSON, and batch throughput on one thread and on all cores with the speed-up. Every
//! figure is the median of several repetitions; the spread (min–max) is printed beside it.
//! A vehicle-step is one vehicle advanced by one time step: ns per vehicle-step is the wall
//! time of `simulate` (model built beforehand) over steps × vehicles, so it includes
//! contact detection, impulses, rest detection and the run's own allocations.
//!
//! Scenario (RICSAC-like): car 1 (1500 kg, 15 m/s, heading 0°) strikes the left side of
//! car 2 (1300 kg, 8 m/s, heading 120°); explicit impulse at t = 0, automatic contact
//! detection on so that secondary contacts are checked every step; afterwards driver 1
//! brakes (k_b = 0.8 from 0.3 s) and car 2 drags a damaged, locked rear-left wheel with
//! light braking on the others. Default dt, recording off.

use std::hint::black_box;
use std::time::Instant;

use crashrecon_core::batch::{run_batch, BatchSummary, ParamPath};
use crashrecon_core::results::Status;
use crashrecon_core::{simulate, Model, ScenarioSpec};
use serde::Deserialize;
use serde_json::{json, Value};

/// Repetitions of every single-thread measurement (the median is reported).
const REPS: usize = 9;
/// Repetitions of every batch measurement.
const BATCH_REPS: usize = 7;
/// Samples per batch.
const BATCH_SAMPLES: usize = 2400;

fn car(name: &str, mass: f64, iz: f64, x: f64, y: f64, heading_deg: f64, speed: f64) -> Value {
    json!({
        "name": name, "mass": mass, "yaw_inertia": iz,
        "cg_to_front_axle": 1.2, "wheelbase": 2.7, "track_front": 1.5, "track_rear": 1.5,
        "cg_height": 0.55,
        "outline": {"rectangle": {"length": 4.5, "width": 1.8, "front_overhang": 0.9}},
        "tires": [{"alpha_max": 0.15}],
        "rolling_resistance": 0.012,
        "initial": {"x": x, "y": y, "heading": heading_deg.to_radians(), "speed": speed}
    })
}

/// The benchmark scenario in its JSON form (what the Python side hands the engine).
fn scenario() -> Value {
    let mut c1 = car("striking", 1500.0, 2400.0, -2.3, 0.0, 0.0, 15.0);
    c1["inputs"] = json!({"brake": [{"at": [0.0, 0.3], "value": [0.0, 0.8]}]});
    let mut c2 = car("struck", 1300.0, 2100.0, 0.9, 1.0, 120.0, 8.0);
    c2["inputs"] = json!({"brake": [{"at": [0.0], "value": [0.3]}, {"at": [0.0], "value": [0.3]},
                                    {"at": [0.0], "value": [1.0]}, {"at": [0.0], "value": [0.3]}]});
    json!({
        "vehicles": [c1, c2],
        "road": {"mu": 0.8},
        "contact": {"enabled": true, "penetration_time": 0.05},
        "impacts": [{"vehicle": 0, "partner": {"vehicle": 1}, "time": 0.0, "point": [0.0, 0.1],
                     "plane_angle": 120f64.to_radians(), "restitution": 0.1, "friction": 0.5}],
        "options": {"record": false}
    })
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn spread(v: &[f64]) -> (f64, f64) {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo, hi)
}

/// Time `f` `inner` times per repetition; returns seconds per call of each repetition.
fn time_reps(reps: usize, inner: usize, mut f: impl FnMut()) -> Vec<f64> {
    // warm-up
    for _ in 0..inner.min(50) {
        f();
    }
    (0..reps)
        .map(|_| {
            let t0 = Instant::now();
            for _ in 0..inner {
                f();
            }
            t0.elapsed().as_secs_f64() / inner as f64
        })
        .collect()
}

fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".to_string())
}

fn main() {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let load_start = load_average();
    println!("crashrecon-core {} benchmark", crashrecon_core::VERSION);
    println!("machine: {} — {} logical cores available", cpu_model(), cores);

    let base = scenario();
    let spec: ScenarioSpec = serde_json::from_value(base.clone()).expect("valid scenario");
    let model = Model::new(spec).expect("valid model");
    let probe = simulate(&model);
    assert_eq!(
        probe.status,
        Status::AtRest,
        "benchmark scenario must end at rest"
    );
    let n_veh = model.vehicles.len();
    let vehicle_steps = probe.steps as f64 * n_veh as f64;
    println!(
        "scenario: 2 vehicles, 60° front-to-side, dt = {} ms, impact to rest in {:.3} s = {} steps, {} impulse(s), contact detection on",
        model.options.dt * 1e3,
        probe.end_time,
        probe.steps,
        probe.impacts.len()
    );
    for (i, v) in probe.vehicles.iter().enumerate() {
        println!(
            "  vehicle {i}: rest at t = {:.3} s, pose ({:.3} m, {:.3} m, {:.1}°), path {:.3} m",
            v.rest_time.unwrap_or(f64::NAN),
            v.rest_pose[0],
            v.rest_pose[1],
            v.rest_pose[2].to_degrees(),
            v.path_length
        );
    }
    println!();

    // ---- single thread: simulate a prebuilt model ----------------------------------------
    let inner = 200;
    let sim = time_reps(REPS, inner, || {
        black_box(simulate(black_box(&model)));
    });
    let sim_med = median(sim.clone());
    let (lo, hi) = spread(&sim);
    println!("single thread, model built once (median of {REPS} × {inner} runs):");
    println!(
        "  ns per vehicle-step        {:8.1}   (range {:.1}–{:.1}; target ≤ 150)",
        sim_med * 1e9 / vehicle_steps,
        lo * 1e9 / vehicle_steps,
        hi * 1e9 / vehicle_steps
    );
    println!(
        "  simulations per second     {:8.0}   (range {:.0}–{:.0}; target ≥ 1000 per core)",
        1.0 / sim_med,
        1.0 / hi,
        1.0 / lo
    );
    println!("  µs per simulation          {:8.1}", sim_med * 1e6);
    println!();

    // ---- per-sample setup of a batch row: JSON → spec → model -------------------------
    let deep_copy = time_reps(REPS, inner, || {
        let s: ScenarioSpec = serde_json::from_value(black_box(&base).clone()).unwrap();
        black_box(Model::new(s).unwrap());
    });
    let speed_path = ParamPath::parse("vehicles[0].initial.speed").unwrap();
    let mut work = base.clone();
    let working_copy = time_reps(REPS, inner, || {
        speed_path.set(&mut work, black_box(15.0)).unwrap();
        let s = ScenarioSpec::deserialize(&work).unwrap();
        black_box(Model::new(s).unwrap());
    });
    let typed_spec: ScenarioSpec = serde_json::from_value(base.clone()).unwrap();
    let validate = time_reps(REPS, inner, || {
        black_box(Model::from_spec(black_box(&typed_spec)).unwrap());
    });
    println!("per-sample setup of a batch row, single thread (median of {REPS} × {inner}):");
    println!(
        "  deep copy of base JSON + from_value + Model::new   {:6.2} µs",
        median(deep_copy) * 1e6
    );
    println!(
        "  set paths in working copy + deserialize + Model::new {:4.2} µs  (run_batch now)",
        median(working_copy) * 1e6
    );
    println!(
        "    of which Model::new (validation)                 {:6.2} µs",
        median(validate) * 1e6
    );
    println!();

    // ---- batch: varied speeds, ε and plane angle -----------------------------------------
    let paths: Vec<String> = [
        "vehicles[0].initial.speed",
        "vehicles[1].initial.speed",
        "impacts[0].restitution",
        "impacts[0].plane_angle",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let mut values = Vec::with_capacity(BATCH_SAMPLES * paths.len());
    for i in 0..BATCH_SAMPLES {
        // deterministic low-discrepancy spread over the ranges
        let u = |k: f64| ((i as f64 + 0.5) * k).fract();
        values.push(11.0 + 8.0 * u(0.618_033_988_7));
        values.push(5.0 + 6.0 * u(0.414_213_562_4));
        values.push(0.05 + 0.2 * u(0.732_050_807_6));
        values.push((110.0 + 20.0 * u(0.236_067_977_5)).to_radians());
    }
    let reference = run_batch(&base, &paths, &values, Some(1)).expect("valid batch");
    assert!(
        reference.status.iter().all(|&c| c == 0),
        "every batch sample must end at rest"
    );
    let mut identical = true;
    // 1 thread and all threads alternate, so that load from other processes on a shared
    // machine hits both alike; one untimed warm-up round
    let (mut one, mut all) = (Vec::new(), Vec::new());
    let (mut cpu_one, mut cpu_all) = (Vec::new(), Vec::new());
    for rep in 0..=BATCH_REPS {
        for (threads, out, cpu) in [(1, &mut one, &mut cpu_one), (cores, &mut all, &mut cpu_all)] {
            let c0 = process_cpu_seconds();
            let t0 = Instant::now();
            let s = run_batch(&base, &paths, &values, Some(threads)).expect("valid batch");
            let el = t0.elapsed().as_secs_f64();
            let c1 = process_cpu_seconds();
            identical &= same_bits(&s, &reference);
            if rep > 0 {
                out.push(el);
                cpu.push(c1 - c0);
            }
        }
    }
    let ratios: Vec<f64> = one.iter().zip(&all).map(|(a, b)| a / b).collect();
    let (m1, ma) = (median(one.clone()), median(all.clone()));
    let (lo1, hi1) = spread(&one);
    let (loa, hia) = spread(&all);
    println!(
        "batch::run_batch, {BATCH_SAMPLES} samples × 4 parameters (median of {BATCH_REPS}, interleaved):"
    );
    println!(
        "  1 thread   {:8.1} ms  {:6.0} simulations/s            (range {:.1}–{:.1} ms)",
        m1 * 1e3,
        BATCH_SAMPLES as f64 / m1,
        lo1 * 1e3,
        hi1 * 1e3
    );
    println!(
        "  {cores} threads  {:8.1} ms  {:6.0} simulations/s, {:.0}/core (range {:.1}–{:.1} ms)",
        ma * 1e3,
        BATCH_SAMPLES as f64 / ma,
        BATCH_SAMPLES as f64 / ma / cores as f64,
        loa * 1e3,
        hia * 1e3
    );
    println!(
        "  speed-up   {:8.2}×  (median of per-round ratios {:.2}×; best times {:.2}×; target ≥ 1.8× on 2 cores)",
        m1 / ma,
        median(ratios),
        lo1 / loa
    );
    // CPU time the process itself used: other processes on a shared machine lengthen the
    // wall time above but not this, so equal CPU time means no parallel overhead
    let (c1, ca) = (median(cpu_one), median(cpu_all));
    println!(
        "  CPU time   {:8.1} ms on 1 thread, {:.1} ms on {cores} threads ({:.2}× the work; wall-clock speed-up if the cores were free ≈ {:.2}×)",
        c1 * 1e3,
        ca * 1e3,
        ca / c1,
        cores as f64 * c1 / ca
    );
    println!("  rows bit-identical for 1 and {cores} threads: {identical}");
    println!(
        "load average (1 min) at start {load_start}, at end {}",
        load_average()
    );
}

/// Whether two batch summaries agree bit for bit (NaN padding included).
fn same_bits(a: &BatchSummary, b: &BatchSummary) -> bool {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    a.status == b.status
        && a.impact_count == b.impact_count
        && a.impact_kind == b.impact_kind
        && a.error == b.error
        && bits(&a.rest_pose) == bits(&b.rest_pose)
        && bits(&a.rest_time) == bits(&b.rest_time)
        && bits(&a.path_length) == bits(&b.path_length)
        && bits(&a.final_velocity) == bits(&b.final_velocity)
        && bits(&a.impact_time) == bits(&b.impact_time)
        && bits(&a.delta_v) == bits(&b.delta_v)
        && bits(&a.energy) == bits(&b.energy)
}

/// User + system CPU time of this process (all its threads) so far, s; 0 where
/// `/proc/self/stat` is unavailable. Resolution: one clock tick (10 ms).
fn process_cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            // fields after the parenthesised command name; utime and stime are fields 14, 15
            let rest = &s[s.rfind(')')? + 2..];
            let f: Vec<&str> = rest.split_whitespace().collect();
            let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
            // USER_HZ is 100 on Linux
            Some(ticks / 100.0)
        })
        .unwrap_or(0.0)
}

/// The 1-minute load average, as text ("?" where unavailable).
fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "?".to_string())
}
