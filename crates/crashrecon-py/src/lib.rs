//! Thin PyO3 facade over crashrecon-core: JSON spec in, JSON + numpy arrays out.
//! See `docs/engine-api.md` for the documented shapes.

use std::time::Duration;

use crashrecon_core::error::Error as CoreError;
use crashrecon_core::{batch as core_batch, results::History, Budget, Interrupted, Model, ModelError, ScenarioSpec};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

create_exception!(_core, CoreModelError, PyValueError, "An invalid engine model (field, message).");
create_exception!(_core, CoreCancelled, PyException, "An engine call stopped by its cancel token or time budget (reason).");

/// A cancellation flag shared with running engine calls: `cancel()` from any thread stops
/// every `simulate` / `batch` watching it within a few hundred steps.
#[pyclass(name = "CancelToken", frozen)]
struct PyCancelToken {
    inner: crashrecon_core::CancelToken,
}

#[pymethods]
impl PyCancelToken {
    #[new]
    fn new() -> Self {
        PyCancelToken {
            inner: crashrecon_core::CancelToken::new(),
        }
    }

    /// Ask every call watching this token to stop.
    fn cancel(&self) {
        self.inner.cancel();
    }

    /// Whether `cancel()` was called.
    #[getter]
    fn cancelled(&self) -> bool {
        self.inner.is_cancelled()
    }

    fn __repr__(&self) -> String {
        format!("CancelToken(cancelled={})", self.inner.is_cancelled())
    }
}

/// The budget of one call: the token (if any) and a deadline `time_budget_s` from now.
fn budget(cancel: Option<&Bound<'_, PyCancelToken>>, time_budget_s: Option<f64>) -> PyResult<Budget> {
    let limit = match time_budget_s {
        None => None,
        Some(s) => Some(Duration::try_from_secs_f64(s).map_err(|_| {
            model_err(ModelError::new("time_budget_s", format!("must be a finite number >= 0, got {s}")))
        })?),
    };
    Ok(Budget::new(cancel.map(|c| c.get().inner.clone()), limit))
}

/// Map an interruption into `CoreCancelled` carrying `reason` ("cancelled" | "time_budget").
fn interrupted_err(e: Interrupted) -> PyErr {
    Python::attach(|py| {
        let err = CoreCancelled::new_err(e.to_string());
        let _ = err.value(py).setattr("reason", e.reason.as_str());
        err
    })
}

/// Map a core error into the one Python exception type, carrying `field` and `message`.
fn model_err(e: ModelError) -> PyErr {
    Python::attach(|py| {
        let err = CoreModelError::new_err(e.to_string());
        let value = err.value(py);
        let _ = value.setattr("field", e.field.clone());
        let _ = value.setattr("message", e.message.clone());
        err
    })
}

fn parse_spec(spec_json: &str) -> PyResult<(serde_json::Value, ScenarioSpec)> {
    let value: serde_json::Value =
        serde_json::from_str(spec_json).map_err(|e| model_err(ModelError::new("spec", e.to_string())))?;
    let spec: ScenarioSpec =
        serde_json::from_value(value.clone()).map_err(|e| model_err(ModelError::new("spec", e.to_string())))?;
    Ok((value, spec))
}

/// Engine version.
#[pyfunction]
fn version() -> &'static str {
    crashrecon_core::VERSION
}

/// Provenance of the compiled core: engine version, git commit and dirty flag of the build
/// ("unknown" outside a checkout), cargo profile, opt level, rustc version, target.
#[pyfunction]
fn build_info(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    use crashrecon_core::build_info as b;
    let d = PyDict::new(py);
    d.set_item("engine_version", crashrecon_core::VERSION)?;
    d.set_item("git_commit", b::GIT_COMMIT)?;
    // None when unknown, so no reader takes "unknown" for clean
    let dirty = match b::GIT_DIRTY {
        "true" => Some(true),
        "false" => Some(false),
        _ => None,
    };
    d.set_item("git_dirty", dirty)?;
    d.set_item("build_profile", b::PROFILE)?;
    d.set_item("opt_level", b::OPT_LEVEL)?;
    d.set_item("rustc", b::RUSTC_VERSION)?;
    d.set_item("target", b::TARGET)?;
    Ok(d)
}

/// Validate a spec; raise ModelError naming the field if it is invalid.
#[pyfunction]
fn validate(spec_json: &str) -> PyResult<()> {
    let (_, spec) = parse_spec(spec_json)?;
    Model::new(spec).map(|_| ()).map_err(model_err)
}

/// Geometry of the validated model as JSON (outlines, wheel positions, derived values).
#[pyfunction]
fn geometry(spec_json: &str) -> PyResult<String> {
    let (_, spec) = parse_spec(spec_json)?;
    let model = Model::new(spec).map_err(model_err)?;
    let vehicles: Vec<serde_json::Value> = model
        .vehicles
        .iter()
        .map(|v| {
            serde_json::json!({
                "name": v.name,
                "outline_b": v.outline_b.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
                "wheels_b": v.wheels.iter().map(|w| [w.position_b.x, w.position_b.y]).collect::<Vec<_>>(),
                "yaw_inertia": v.yaw_inertia,
                "yaw_inertia_estimated": v.yaw_inertia_estimated,
                "alpha_max": v.wheels.iter().map(|w| w.alpha_max).collect::<Vec<_>>(),
                "roll_moment_front_share": v.roll_front_share,
                "mass": v.mass,
                "model": if v.body3d.is_some() { "3d" } else { "planar" },
                "body3d": v.body3d.as_ref().map(|b| serde_json::json!({
                    "roll_inertia": b.mass.inertia_b.x,
                    "pitch_inertia": b.mass.inertia_b.y,
                    "spring_rate": b.corners.iter().map(|c| c.spring_rate).collect::<Vec<_>>(),
                    "series_rate": b.corners.iter().map(|c| c.rate).collect::<Vec<_>>(),
                    "damping": b.corners.iter().map(|c| c.damping).collect::<Vec<_>>(),
                    "static_load": b.corners.iter().map(|c| c.static_load).collect::<Vec<_>>(),
                    "anti_roll_rate": b.anti_roll_rate,
                    "body_friction": b.body_friction,
                    "body_box_b": [b.body_points_b[0].x, b.body_points_b[0].y, b.body_points_b[0].z,
                                   b.body_points_b[6].x, b.body_points_b[6].y, b.body_points_b[6].z],
                })),
            })
        })
        .collect();
    Ok(serde_json::json!({ "vehicles": vehicles }).to_string())
}

fn history_dict<'py>(py: Python<'py>, h: &History) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let t = h.time.len();
    let v = h.vehicles.len();
    d.set_item("time", PyArray1::from_slice(py, &h.time))?;
    let mut pose = Vec::with_capacity(v * t * 3);
    let mut vel = Vec::with_capacity(v * t * 3);
    let mut steer: Vec<f64> = Vec::with_capacity(v * t);
    for vh in &h.vehicles {
        for k in 0..t {
            pose.extend([vh.x[k], vh.y[k], vh.heading[k]]);
            vel.extend([vh.velocity_x[k], vh.velocity_y[k], vh.yaw_rate[k]]);
        }
        steer.extend(&vh.steer);
    }
    d.set_item("pose", PyArray1::from_vec(py, pose).reshape([v, t, 3])?)?;
    d.set_item("velocity", PyArray1::from_vec(py, vel).reshape([v, t, 3])?)?;
    d.set_item("steer", PyArray1::from_vec(py, steer).reshape([v, t])?)?;
    let wheel = |f: &dyn Fn(&crashrecon_core::results::VehicleHistory) -> &Vec<[f64; 4]>| {
        let mut out: Vec<f64> = Vec::with_capacity(v * t * 4);
        for vh in &h.vehicles {
            out.extend(f(vh).iter().flatten());
        }
        out
    };
    d.set_item("wheel_load", PyArray1::from_vec(py, wheel(&|x| &x.wheel_load)).reshape([v, t, 4])?)?;
    d.set_item("wheel_force_long", PyArray1::from_vec(py, wheel(&|x| &x.wheel_force_long)).reshape([v, t, 4])?)?;
    d.set_item("wheel_force_lat", PyArray1::from_vec(py, wheel(&|x| &x.wheel_force_lat)).reshape([v, t, 4])?)?;
    d.set_item("slip_angle", PyArray1::from_vec(py, wheel(&|x| &x.slip_angle)).reshape([v, t, 4])?)?;
    d.set_item("wheel_steer", PyArray1::from_vec(py, wheel(&|x| &x.wheel_steer)).reshape([v, t, 4])?)?;
    d.set_item("wheel_spin", PyArray1::from_vec(py, wheel(&|x| &x.wheel_spin)).reshape([v, t, 4])?)?;
    // 3D vehicles: roll, pitch, CG height and spring travels (NaN rows for planar vehicles);
    // the keys are there only when some vehicle is 3D
    if h.vehicles.iter().any(|vh| !vh.heave.is_empty()) {
        let series = |f: &dyn Fn(&crashrecon_core::results::VehicleHistory) -> &Vec<f64>| {
            let mut out: Vec<f64> = Vec::with_capacity(v * t);
            for vh in &h.vehicles {
                let s = f(vh);
                if s.len() == t { out.extend(s) } else { out.extend(std::iter::repeat_n(f64::NAN, t)) }
            }
            out
        };
        d.set_item("roll", PyArray1::from_vec(py, series(&|x| &x.roll)).reshape([v, t])?)?;
        d.set_item("pitch", PyArray1::from_vec(py, series(&|x| &x.pitch)).reshape([v, t])?)?;
        d.set_item("heave", PyArray1::from_vec(py, series(&|x| &x.heave)).reshape([v, t])?)?;
        let mut travel: Vec<f64> = Vec::with_capacity(v * t * 4);
        for vh in &h.vehicles {
            if vh.suspension_travel.len() == t {
                travel.extend(vh.suspension_travel.iter().flatten());
            } else {
                travel.extend(std::iter::repeat_n(f64::NAN, 4 * t));
            }
        }
        d.set_item("suspension_travel", PyArray1::from_vec(py, travel).reshape([v, t, 4])?)?;
    }
    let flags = |f: &dyn Fn(&crashrecon_core::results::VehicleHistory) -> &Vec<[bool; 4]>| {
        let mut out: Vec<bool> = Vec::with_capacity(v * t * 4);
        for vh in &h.vehicles {
            out.extend(f(vh).iter().flatten());
        }
        out
    };
    d.set_item("sliding", PyArray1::from_vec(py, flags(&|x| &x.sliding)).reshape([v, t, 4])?)?;
    d.set_item("locked", PyArray1::from_vec(py, flags(&|x| &x.locked)).reshape([v, t, 4])?)?;
    Ok(d)
}

/// Simulate; returns (result JSON, history dict of numpy arrays). The GIL is released
/// while the engine runs; `cancel` / `time_budget_s` stop it (raising `Cancelled`).
#[pyfunction]
#[pyo3(signature = (spec_json, cancel=None, time_budget_s=None))]
fn simulate<'py>(
    py: Python<'py>,
    spec_json: &str,
    cancel: Option<&Bound<'py, PyCancelToken>>,
    time_budget_s: Option<f64>,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    let budget = budget(cancel, time_budget_s)?;
    let (_, spec) = parse_spec(spec_json)?;
    let model = Model::new(spec).map_err(model_err)?;
    let result = py
        .detach(|| crashrecon_core::simulate_with(&model, &budget))
        .map_err(interrupted_err)?;
    let json = serde_json::to_string(&result).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let hist = history_dict(py, &result.history)?;
    Ok((json, hist))
}

/// Run N parameter sets against a base spec in parallel; returns summary arrays.
/// `cancel` / `time_budget_s` stop it (raising `Cancelled`, no partial summary).
#[pyfunction]
#[pyo3(signature = (spec_json, paths, values, threads=None, cancel=None, time_budget_s=None))]
fn batch<'py>(
    py: Python<'py>,
    spec_json: &str,
    paths: Vec<String>,
    values: PyReadonlyArray2<'py, f64>,
    threads: Option<usize>,
    cancel: Option<&Bound<'py, PyCancelToken>>,
    time_budget_s: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let budget = budget(cancel, time_budget_s)?;
    let (base, _) = parse_spec(spec_json)?;
    let arr = values.as_array();
    let shape = arr.shape().to_vec();
    if shape[1] != paths.len() {
        return Err(model_err(ModelError::new(
            "values",
            format!("must have {} columns (one per path), got {}", paths.len(), shape[1]),
        )));
    }
    let flat: Vec<f64> = arr.iter().copied().collect();
    let s = py
        .detach(|| core_batch::run_batch_with(&base, &paths, &flat, threads, &budget))
        .map_err(|e| match e {
            CoreError::Model(e) => model_err(e),
            CoreError::Interrupted(e) => interrupted_err(e),
        })?;
    let (n, v, k) = (s.n, s.vehicles, s.max_impacts);
    let d = PyDict::new(py);
    d.set_item("status", PyArray1::from_vec(py, s.status))?;
    d.set_item("rest_pose", PyArray1::from_vec(py, s.rest_pose).reshape([n, v, 3])?)?;
    d.set_item("rest_time", PyArray1::from_vec(py, s.rest_time).reshape([n, v])?)?;
    d.set_item("path_length", PyArray1::from_vec(py, s.path_length).reshape([n, v])?)?;
    d.set_item("final_velocity", PyArray1::from_vec(py, s.final_velocity).reshape([n, v, 3])?)?;
    d.set_item("impact_count", PyArray1::from_vec(py, s.impact_count))?;
    d.set_item("impact_time", PyArray1::from_vec(py, s.impact_time).reshape([n, k])?)?;
    d.set_item("delta_v", PyArray1::from_vec(py, s.delta_v).reshape([n, k, 2])?)?;
    d.set_item("energy", PyArray1::from_vec(py, s.energy).reshape([n, k])?)?;
    d.set_item("impact_kind", PyArray1::from_vec(py, s.impact_kind).reshape([n, k])?)?;
    d.set_item("error", s.error)?;
    Ok(d)
}

/// The compiled engine module `crashrecon._core`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_function(wrap_pyfunction!(build_info, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(geometry, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(batch, m)?)?;
    m.add("ModelError", m.py().get_type::<CoreModelError>())?;
    m.add("Cancelled", m.py().get_type::<CoreCancelled>())?;
    m.add_class::<PyCancelToken>()?;
    let codes = PyDict::new(m.py());
    for (name, code) in core_batch::status_code::ALL {
        codes.set_item(name, code)?;
    }
    m.add("STATUS_CODES", codes)?;
    m.add("MAX_STEPS", crashrecon_core::model::MAX_STEPS)?;
    m.add("MAX_RECORDED_SAMPLES", crashrecon_core::model::MAX_RECORDED_SAMPLES)?;
    // the crush stiffness model's limits and defaults (the case schema states the same)
    m.add("STIFFNESS_DEFAULT_STATIONS", crashrecon_core::stiffness::DEFAULT_STATIONS)?;
    m.add("STIFFNESS_MAX_STATIONS", crashrecon_core::stiffness::MAX_STATIONS)?;
    m.add("STIFFNESS_DEFAULT_SUBSTEP_S", crashrecon_core::stiffness::DEFAULT_SUBSTEP_S)?;
    m.add("STIFFNESS_MIN_SUBSTEP_S", crashrecon_core::stiffness::MIN_SUBSTEP_S)?;
    m.add("STIFFNESS_MAX_SUBSTEP_S", crashrecon_core::stiffness::MAX_SUBSTEP_S)?;
    // the gravity the engine integrates with: Python imports it, never re-types it
    m.add("G", crashrecon_core::G)?;
    m.add("TERRAIN_MAX_GRID_NODES_PER_SIDE", crashrecon_core::terrain::MAX_GRID_NODES_PER_SIDE)?;
    // the 3D model's estimates where a case gives no value (the case schema's texts state them)
    {
        use crashrecon_core::vehicle3d as v3;
        let d = PyDict::new(m.py());
        d.set_item("roll_inertia_share", v3::ROLL_INERTIA_SHARE)?;
        d.set_item("pitch_inertia_share", v3::PITCH_INERTIA_SHARE)?;
        d.set_item("ride_frequency_hz", v3::DEFAULT_RIDE_FREQUENCY_HZ)?;
        d.set_item("damping_ratio", v3::DEFAULT_DAMPING_RATIO)?;
        d.set_item("tire_rate_n_per_m", v3::DEFAULT_TIRE_RATE)?;
        d.set_item("bump_travel_m", v3::DEFAULT_BUMP_TRAVEL)?;
        d.set_item("bump_rate_factor", v3::BUMP_RATE_FACTOR)?;
        d.set_item("body_height_m", v3::DEFAULT_BODY_HEIGHT)?;
        d.set_item("ground_clearance_m", v3::DEFAULT_GROUND_CLEARANCE)?;
        d.set_item("body_friction", v3::DEFAULT_BODY_FRICTION)?;
        m.add("VEHICLE3D_DEFAULTS", d)?;
    }
    Ok(())
}
