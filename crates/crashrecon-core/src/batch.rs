//! Batch runs: one base scenario, N parameter sets, summary arrays, in parallel.
//!
//! Parameters are addressed by dotted paths into the scenario's JSON form, e.g.
//! `vehicles[0].initial.speed`, `impacts[0].restitution`, `road.mu`,
//! `vehicles[1].inputs.brake[0].value[0]`. Missing object keys are created (so optional
//! fields such as `initial.course` can be set); array indices must exist; no path may lie
//! inside another. Each sample is built, validated and simulated on its own, so results do
//! not depend on the thread count or on the order in which samples run. An invalid or
//! failing sample is flagged in its row; the batch goes on. A non-finite value (NaN, ±inf)
//! flags its row [`status_code::NON_FINITE_INPUT`] before anything is built: it is never
//! read as a missing field. [`run_batch_with`] watches a [`Budget`] between rows and inside
//! each row's simulation; a stopped batch returns no partial summary.
//!
//! Cost per sample besides the simulation: the paths are written into a per-task working
//! copy of the base JSON (every sample overwrites the same leaves, so no deep copy of the
//! base per sample), the spec is deserialized from it by reference, and `Model::new`
//! validates it (a few µs in all, against hundreds of µs for an impact-to-rest run).

use rayon::prelude::*;
use serde::Deserialize;
use serde_json::Value;

use crate::budget::Budget;
use crate::error::{Error, Interrupted, ModelError};
use crate::model::Model;
use crate::results::{ImpactKind, Status};
use crate::simulation::simulate_with;
use crate::spec::{Partner, ScenarioSpec};

/// One step of a parameter path.
#[derive(Debug, Clone, PartialEq)]
enum Token {
    Key(String),
    Index(usize),
}

/// A parsed parameter path.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamPath {
    text: String,
    tokens: Vec<Token>,
}

impl ParamPath {
    /// Parse `a.b[2].c`.
    pub fn parse(text: &str) -> Result<ParamPath, ModelError> {
        let bad = |why: &str| ModelError::new(format!("paths[{text}]"), why.to_string());
        let mut tokens = Vec::new();
        for part in text.split('.') {
            let (key, mut rest) = match part.find('[') {
                Some(i) => (&part[..i], &part[i..]),
                None => (part, ""),
            };
            if key.is_empty() {
                return Err(bad("empty key in path"));
            }
            tokens.push(Token::Key(key.to_string()));
            while !rest.is_empty() {
                let close = rest.find(']').ok_or_else(|| bad("missing ']'"))?;
                let idx: usize = rest[1..close].parse().map_err(|_| bad("index must be a non-negative integer"))?;
                tokens.push(Token::Index(idx));
                rest = &rest[close + 1..];
                if !rest.is_empty() && !rest.starts_with('[') {
                    return Err(bad("unexpected text after ']'"));
                }
            }
        }
        Ok(ParamPath {
            text: text.to_string(),
            tokens,
        })
    }

    /// Whether this path equals `other` or lies inside it (`a.b[1]` inside `a.b`).
    fn lies_inside(&self, other: &ParamPath) -> bool {
        self.tokens.starts_with(&other.tokens)
    }

    /// Set the value at this path in `root`.
    pub fn set(&self, root: &mut Value, v: f64) -> Result<(), ModelError> {
        let err = |why: String| ModelError::new(self.text.clone(), why);
        let mut cur = root;
        for (k, tok) in self.tokens.iter().enumerate() {
            let last = k + 1 == self.tokens.len();
            cur = match tok {
                Token::Key(key) => {
                    let obj = cur.as_object_mut().ok_or_else(|| err(format!("`{key}` is not inside an object")))?;
                    if last {
                        obj.insert(key.clone(), Value::from(v));
                        return Ok(());
                    }
                    obj.entry(key.clone()).or_insert_with(|| Value::Object(Default::default()))
                }
                Token::Index(i) => {
                    let arr = cur.as_array_mut().ok_or_else(|| err(format!("[{i}] applied to a non-array")))?;
                    let len = arr.len();
                    let slot = arr.get_mut(*i).ok_or_else(|| err(format!("index {i} out of range (length {len})")))?;
                    if last {
                        *slot = Value::from(v);
                        return Ok(());
                    }
                    slot
                }
            };
        }
        Ok(())
    }
}

/// Status codes of the summary rows.
pub mod status_code {
    /// Every vehicle at rest.
    pub const AT_REST: i8 = 0;
    /// `t_max` reached.
    pub const TIME_LIMIT: i8 = 1;
    /// Non-finite value.
    pub const NUMERICAL_FAILURE: i8 = 2;
    /// The sample's model is invalid.
    pub const INVALID_MODEL: i8 = 3;
    // 4 is left to the Python execution layer ("execution failure": a chunk that could not
    // run at all, `crashrecon.sensitivity.execution`)
    /// A value of the sample is NaN or ±inf (its error names the path).
    pub const NON_FINITE_INPUT: i8 = 5;

    /// Every code with its name, in code order (the Python side exports these).
    pub const ALL: [(&str, i8); 5] = [
        ("AT_REST", AT_REST),
        ("TIME_LIMIT", TIME_LIMIT),
        ("NUMERICAL_FAILURE", NUMERICAL_FAILURE),
        ("INVALID_MODEL", INVALID_MODEL),
        ("NON_FINITE_INPUT", NON_FINITE_INPUT),
    ];
}

/// Summary of a batch, row-major arrays (N samples, V vehicles, K impacts at most).
#[derive(Debug, Clone, PartialEq)]
pub struct BatchSummary {
    /// Samples N.
    pub n: usize,
    /// Vehicles V.
    pub vehicles: usize,
    /// Impacts K (most in any sample).
    pub max_impacts: usize,
    /// (N,) status codes, see [`status_code`].
    pub status: Vec<i8>,
    /// (N, V, 3) final poses [X, Y, ψ].
    pub rest_pose: Vec<f64>,
    /// (N, V) rest time (NaN if not at rest).
    pub rest_time: Vec<f64>,
    /// (N, V) CG path length.
    pub path_length: Vec<f64>,
    /// (N, V, 3) final CG velocity [V_X, V_Y] and yaw rate (m/s, m/s, rad/s, world frame):
    /// zero at rest, the separation state when `t_max` ends the run just after an impact.
    pub final_velocity: Vec<f64>,
    /// (N,) impacts per sample.
    pub impact_count: Vec<u32>,
    /// (N, K) impact times (NaN padding).
    pub impact_time: Vec<f64>,
    /// (N, K, 2) |Δv| of body 1 and body 2 (NaN for a fixed object and padding).
    pub delta_v: Vec<f64>,
    /// (N, K) dissipated energy.
    pub energy: Vec<f64>,
    /// (N, K) 0 full, 1 sliding, 2 separating, −1 padding.
    pub impact_kind: Vec<i8>,
    /// (N,) error message of invalid samples.
    pub error: Vec<Option<String>>,
}

struct Row {
    status: i8,
    pose: Vec<[f64; 3]>,
    rest_time: Vec<f64>,
    path: Vec<f64>,
    velocity: Vec<[f64; 3]>,
    impacts: Vec<(f64, [f64; 2], f64, i8)>,
    error: Option<String>,
}

/// Build, validate and simulate one sample. `work` is a working copy of the base scenario
/// that earlier samples may have written: each sample sets every path, and no path lies
/// inside another, so after the writes `work` is the base with exactly this row's values.
/// `Err` only when `budget` stopped the sample.
fn run_one(work: &mut Value, paths: &[ParamPath], row: &[f64], n_veh: usize, budget: &Budget) -> Result<Row, Interrupted> {
    budget.check()?;
    let failed = |status: i8, msg: String| Row {
        status,
        pose: vec![[f64::NAN; 3]; n_veh],
        rest_time: vec![f64::NAN; n_veh],
        path: vec![f64::NAN; n_veh],
        velocity: vec![[f64::NAN; 3]; n_veh],
        impacts: Vec::new(),
        error: Some(msg),
    };
    // JSON has no NaN or inf: written into the spec they would read as null, i.e. as an
    // optional field's default, so they are flagged before any write
    if let Some((p, v)) = paths.iter().zip(row).find(|(_, v)| !v.is_finite()) {
        return Ok(failed(status_code::NON_FINITE_INPUT, format!("{}: must be finite, got {v}", p.text)));
    }
    for (p, &v) in paths.iter().zip(row) {
        if let Err(e) = p.set(work, v) {
            return Ok(failed(status_code::INVALID_MODEL, e.to_string()));
        }
    }
    let spec = match ScenarioSpec::deserialize(&*work) {
        Ok(s) => s,
        Err(e) => return Ok(failed(status_code::INVALID_MODEL, format!("spec: {e}"))),
    };
    let model = match Model::new(spec) {
        Ok(m) => m,
        Err(e) => return Ok(failed(status_code::INVALID_MODEL, e.to_string())),
    };
    let res = simulate_with(&model, budget)?;
    Ok(Row {
        status: match res.status {
            Status::AtRest => status_code::AT_REST,
            Status::TimeLimit => status_code::TIME_LIMIT,
            Status::NumericalFailure => status_code::NUMERICAL_FAILURE,
        },
        pose: res.vehicles.iter().map(|v| v.rest_pose).collect(),
        rest_time: res.vehicles.iter().map(|v| v.rest_time.unwrap_or(f64::NAN)).collect(),
        path: res.vehicles.iter().map(|v| v.path_length).collect(),
        velocity: res.vehicles.iter().map(|v| v.final_velocity).collect(),
        impacts: res
            .impacts
            .iter()
            .map(|im| {
                let dv1 = im.bodies.first().map_or(f64::NAN, |b| b.delta_v_magnitude);
                let dv2 = match im.partner {
                    Partner::Vehicle(_) => im.bodies.get(1).map_or(f64::NAN, |b| b.delta_v_magnitude),
                    Partner::Obstacle(_) => f64::NAN,
                };
                let kind = match im.kind {
                    ImpactKind::Full => 0,
                    ImpactKind::Sliding => 1,
                    ImpactKind::Separating => 2,
                };
                (im.time, [dv1, dv2], im.energy_dissipated, kind)
            })
            .collect(),
        error: None,
    })
}

/// Run `values` (row-major N × P, P = `paths.len()`) against the base scenario `base`
/// (its JSON form) on `threads` threads (`None`: all cores). Histories are never recorded.
pub fn run_batch(base: &Value, paths: &[String], values: &[f64], threads: Option<usize>) -> Result<BatchSummary, ModelError> {
    match run_batch_with(base, paths, values, threads, &Budget::unlimited()) {
        Ok(s) => Ok(s),
        Err(Error::Model(e)) => Err(e),
        Err(Error::Interrupted(_)) => unreachable!("an unlimited budget never interrupts"),
    }
}

/// [`run_batch`], stopped (with no summary) when `budget` says so: it is checked before
/// every row and every few hundred steps inside each row.
pub fn run_batch_with(
    base: &Value,
    paths: &[String],
    values: &[f64],
    threads: Option<usize>,
    budget: &Budget,
) -> Result<BatchSummary, Error> {
    budget.check()?;
    let p = paths.len();
    if p == 0 && !values.is_empty() {
        return Err(ModelError::new("values", "given without paths").into());
    }
    if p > 0 && !values.len().is_multiple_of(p) {
        return Err(ModelError::new(
            "values",
            format!("length {} is not a multiple of the number of paths {p}", values.len()),
        )
        .into());
    }
    let parsed = paths.iter().map(|s| ParamPath::parse(s)).collect::<Result<Vec<_>, _>>()?;
    // validate the base and the paths once, so a typo fails the batch rather than every row
    let mut base = base.clone();
    if let Some(opts) = base.as_object_mut() {
        let o = opts.entry("options").or_insert_with(|| Value::Object(Default::default()));
        if let Some(o) = o.as_object_mut() {
            o.insert("record".into(), Value::Bool(false));
        }
    }
    let base_spec: ScenarioSpec =
        serde_json::from_value(base.clone()).map_err(|e| ModelError::new("spec", e.to_string()))?;
    let n_veh = base_spec.vehicles.len();
    Model::new(base_spec)?;
    // samples share working copies of the base (see `run_one`): no path may lie inside
    // another, and together they must apply to the base
    for (i, a) in parsed.iter().enumerate() {
        for b in &parsed[..i] {
            if a != b && (a.lies_inside(b) || b.lies_inside(a)) {
                return Err(ModelError::new(
                    "paths",
                    format!("`{}` and `{}` overlap: no path may lie inside another", b.text, a.text),
                )
                .into());
            }
        }
    }
    let mut probe = base.clone();
    for path in &parsed {
        path.set(&mut probe, 0.0)?;
    }
    let n = values.len().checked_div(p).unwrap_or(0);

    // the first interrupted row stops the others (rayon's collect into a Result)
    let work = || -> Result<Vec<Row>, Interrupted> {
        (0..n)
            .into_par_iter()
            .map_init(
                || base.clone(),
                |copy, i| run_one(copy, &parsed, &values[i * p..(i + 1) * p], n_veh, budget),
            )
            .collect()
    };
    let rows = match threads {
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t.max(1))
            .build()
            .map_err(|e| ModelError::new("threads", e.to_string()))?
            .install(work),
        None => work(),
    }?;

    let k = rows.iter().map(|r| r.impacts.len()).max().unwrap_or(0);
    let mut s = BatchSummary {
        n,
        vehicles: n_veh,
        max_impacts: k,
        status: Vec::with_capacity(n),
        rest_pose: Vec::with_capacity(n * n_veh * 3),
        rest_time: Vec::with_capacity(n * n_veh),
        path_length: Vec::with_capacity(n * n_veh),
        final_velocity: Vec::with_capacity(n * n_veh * 3),
        impact_count: Vec::with_capacity(n),
        impact_time: vec![f64::NAN; n * k],
        delta_v: vec![f64::NAN; n * k * 2],
        energy: vec![f64::NAN; n * k],
        impact_kind: vec![-1; n * k],
        error: Vec::with_capacity(n),
    };
    for (i, r) in rows.into_iter().enumerate() {
        s.status.push(r.status);
        s.rest_pose.extend(r.pose.iter().flatten());
        s.rest_time.extend(&r.rest_time);
        s.path_length.extend(&r.path);
        s.final_velocity.extend(r.velocity.iter().flatten());
        s.impact_count.push(r.impacts.len() as u32);
        for (j, (t, dv, e, kind)) in r.impacts.into_iter().enumerate() {
            s.impact_time[i * k + j] = t;
            s.delta_v[(i * k + j) * 2] = dv[0];
            s.delta_v[(i * k + j) * 2 + 1] = dv[1];
            s.energy[i * k + j] = e;
            s.impact_kind[i * k + j] = kind;
        }
        s.error.push(r.error);
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_parser_accepts_keys_and_indices() {
        let p = ParamPath::parse("vehicles[1].inputs.brake[0].value[2]").unwrap();
        assert_eq!(p.tokens.len(), 7);
        assert!(ParamPath::parse("a..b").is_err());
        assert!(ParamPath::parse("a[x]").is_err());
        assert!(ParamPath::parse("a[1").is_err());
    }

    #[test]
    fn path_set_creates_missing_keys_and_rejects_bad_indices() {
        let mut v: Value = serde_json::json!({"vehicles": [{"initial": {"x": 0.0}}]});
        ParamPath::parse("vehicles[0].initial.course").unwrap().set(&mut v, 1.5).unwrap();
        assert_eq!(v["vehicles"][0]["initial"]["course"], 1.5);
        assert!(ParamPath::parse("vehicles[3].mass").unwrap().set(&mut v, 1.0).is_err());
    }
}
