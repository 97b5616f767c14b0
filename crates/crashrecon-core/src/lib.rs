//! crashrecon-core: planar vehicle dynamics and Kudlich–Slibar impacts.
//!
//! The engine follows the fixed-model / changing-state split: a [`spec::ScenarioSpec`]
//! (plain data, SI units) is validated once into an immutable [`Model`]; a
//! [`Simulation`] owns the changing [`State`] and steps it through a short pipeline of
//! named stages (see `step.rs`). [`batch`] runs many variants of one scenario in parallel.
//!
//! # Example
//!
//! A car braking with locked wheels from 20 m/s on a road with μ = 0.8, from its JSON
//! spec (the form the Python package hands the engine) to rest:
//!
//! ```
//! use crashrecon_core::results::Status;
//! use crashrecon_core::{simulate, Model, ScenarioSpec, G};
//!
//! let spec: ScenarioSpec = serde_json::from_str(
//!     r#"{
//!         "vehicles": [{
//!             "name": "car", "mass": 1500.0, "cg_to_front_axle": 1.2, "wheelbase": 2.7,
//!             "track_front": 1.5, "track_rear": 1.5,
//!             "outline": {"rectangle": {"length": 4.5, "width": 1.8, "front_overhang": 0.9}},
//!             "initial": {"x": 0.0, "y": 0.0, "heading": 0.0, "speed": 20.0},
//!             "inputs": {"brake": [{"at": [0.0], "value": [1.0]}]}
//!         }],
//!         "road": {"mu": 0.8},
//!         "options": {"record": false}
//!     }"#,
//! )?;
//! // the constructor validates every physical invariant once
//! let model = Model::new(spec)?;
//! let result = simulate(&model);
//!
//! assert_eq!(result.status, Status::AtRest);
//! // skid distance v²/(2μg) ≈ 25.5 m, straight ahead
//! let car = &result.vehicles[0];
//! let expected = 20.0_f64.powi(2) / (2.0 * 0.8 * G);
//! assert!((car.path_length - expected).abs() < 0.01 * expected);
//! assert!(car.rest_pose[1].abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod spec;
pub mod results;
pub mod error;
pub mod model;
pub mod geometry;
pub mod inputs;
pub mod driver;
pub mod steering;
pub mod body3d;
pub mod terrain;
pub mod vehicle3d;
pub mod tire;
pub mod loads;
pub mod collision;
pub mod stiffness;
pub mod contact;
pub mod state;
pub mod step;
pub mod simulation;
pub mod batch;
pub mod budget;

pub use budget::{Budget, CancelToken};
pub use error::{Interrupted, ModelError, StopReason};
pub use model::Model;
pub use results::SimResult;
pub use simulation::{simulate, simulate_with, Simulation};
pub use spec::ScenarioSpec;
pub use state::State;

/// Engine version (the crate version).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Provenance of this build, recorded by `build.rs`; `"unknown"` where it could not be
/// found (no git checkout of this repository, e.g. a build from an sdist).
pub mod build_info {
    /// Git commit of the checkout the core was built from (40 hex digits).
    pub const GIT_COMMIT: &str = env!("CRASHRECON_GIT_COMMIT");
    /// `"true"` if tracked files differed from that commit at build time, else `"false"`.
    pub const GIT_DIRTY: &str = env!("CRASHRECON_GIT_DIRTY");
    /// Cargo profile (`"release"` or `"debug"`).
    pub const PROFILE: &str = env!("CRASHRECON_BUILD_PROFILE");
    /// Optimisation level (`"3"` in release).
    pub const OPT_LEVEL: &str = env!("CRASHRECON_OPT_LEVEL");
    /// `rustc --version` of the compiler.
    pub const RUSTC_VERSION: &str = env!("CRASHRECON_RUSTC_VERSION");
    /// Target triple.
    pub const TARGET: &str = env!("CRASHRECON_TARGET");
}

/// Standard gravity, m/s².
pub const G: f64 = 9.81;

/// `x` clamped to `[lo, hi]`, or NaN where a bound is NaN or `lo > hi` (`f64::clamp` panics
/// there): in the step a non-finite value must reach the non-finite check, which ends the
/// run with a diagnostic, instead of aborting it (found by the fuzzer: a huge mass made the
/// load transfer inf − inf).
#[inline]
pub(crate) fn clamp_or_nan(x: f64, lo: f64, hi: f64) -> f64 {
    if lo <= hi {
        x.clamp(lo, hi)
    } else {
        f64::NAN
    }
}
