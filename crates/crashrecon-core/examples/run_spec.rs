//! Run a scenario spec (JSON file) N times and print the ns per vehicle-step: a profiling
//! harness for any model, e.g. under cachegrind.
//!
//!   cargo run --release -p crashrecon-core --example run_spec -- spec.json 20

use crashrecon_core::{simulate, Model, ScenarioSpec};
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("usage: run_spec SPEC.json [RUNS]");
    let runs: usize = args.next().map_or(10, |n| n.parse().expect("RUNS must be a number"));
    let text = std::fs::read_to_string(&path).expect("readable spec file");
    let spec: ScenarioSpec = serde_json::from_str(&text).expect("a valid spec");
    let model = Model::new(spec).expect("a valid model");
    let mut times = Vec::with_capacity(runs);
    let mut steps = 0;
    for _ in 0..runs {
        let t0 = Instant::now();
        let r = simulate(&model);
        times.push(t0.elapsed().as_nanos() as f64);
        steps = r.steps;
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    let vehicle_steps = steps as f64 * model.vehicles.len() as f64;
    println!("{runs} runs of {steps} steps: median {:.3} ms, {:.0} ns per vehicle-step", median / 1e6, median / vehicle_steps);
}
