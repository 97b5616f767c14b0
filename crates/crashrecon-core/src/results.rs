//! What a simulation returns: outcome per vehicle, impacts, the event log and (optionally)
//! recorded time histories. All values SI, world frame unless a name says `_b` (body).

use serde::{Deserialize, Serialize};

use crate::spec::Partner;

/// How a simulation ended.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Every vehicle came to rest.
    AtRest,
    /// `t_max` was reached with a vehicle still moving.
    TimeLimit,
    /// A non-finite value appeared; the run stopped at the last finite state.
    NumericalFailure,
}

/// Final outcome of one vehicle.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct VehicleOutcome {
    /// Final pose [X, Y, ψ] (m, m, rad; ψ unwrapped, so it counts full turns).
    pub rest_pose: [f64; 3],
    /// Whether the vehicle was at rest when the run ended.
    pub at_rest: bool,
    /// Time of coming to rest, s.
    pub rest_time: Option<f64>,
    /// Length of the CG path from t = 0, m.
    pub path_length: f64,
    /// Final CG velocity [V_X, V_Y] and yaw rate (m/s, m/s, rad/s).
    pub final_velocity: [f64; 3],
}

/// Whether the impulse reached a common velocity at the impulse point.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ImpactKind {
    /// Common velocity at the impulse point at the end of compression.
    Full,
    /// Tangential impulse limited by inter-body friction, |T| = μN.
    Sliding,
    /// Bodies were separating at the impulse point: no impulse.
    Separating,
}

/// One body's share of an impact.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ImpactBody {
    /// Vehicle index.
    pub vehicle: usize,
    /// Pose [X, Y, ψ] at the impulse.
    pub pose: [f64; 3],
    /// CG velocity and yaw rate before [V_X, V_Y, r].
    pub velocity_before: [f64; 3],
    /// CG velocity and yaw rate after [V_X, V_Y, r].
    pub velocity_after: [f64; 3],
    /// Δv of the CG, world frame, m/s.
    pub delta_v: [f64; 2],
    /// |Δv|, m/s.
    pub delta_v_magnitude: f64,
    /// Δr (yaw rate change), rad/s.
    pub delta_yaw_rate: f64,
    /// Principal direction of force: direction the force comes from, measured clockwise
    /// from the body's forward axis, degrees in [0, 360).
    pub pdof_deg: f64,
    /// PDOF as a clock direction, 1..=12 (12 = straight ahead).
    pub pdof_clock: u8,
    /// This body's share of the dissipated energy, J.
    pub deformation_energy: f64,
    /// Energy-equivalent speed sqrt(2 E_def / m), m/s.
    pub ees: f64,
}

/// One impulse exchange.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ImpactRecord {
    /// Time of the impulse, s.
    pub time: f64,
    /// Body 1 (vehicle index).
    pub vehicle: usize,
    /// Body 2.
    pub partner: Partner,
    /// `true` when found by contact detection, `false` when placed explicitly.
    pub automatic: bool,
    /// Impulse point, world, m.
    pub point: [f64; 2],
    /// Contact-plane unit normal, world, pointing from body 2 towards body 1.
    pub normal: [f64; 2],
    /// Impulse on body 1, world, N·s (body 2 receives the opposite).
    pub impulse: [f64; 2],
    /// Full or sliding.
    pub kind: ImpactKind,
    /// Relative normal velocity at the impulse point before, m/s (negative = approaching).
    pub normal_velocity_before: f64,
    /// Relative normal velocity at the impulse point after, m/s.
    pub normal_velocity_after: f64,
    /// Kinetic energy dissipated, J (≥ 0).
    pub energy_dissipated: f64,
    /// Brach's critical impulse ratio μ₀ (P_t/P_n that ends the tangential relative velocity
    /// at zero, with this impact's ε; tangent t = ẑ × normal); `None` without an impulse.
    pub critical_impulse_ratio: Option<f64>,
    /// The impulse ratio μ = P_t/P_n exchanged, same frame; `None` without an impulse.
    pub impulse_ratio: Option<f64>,
    /// μ/μ₀: 1 = the tangential relative velocity just reached zero, < 1 a sideswipe, > 1
    /// reversed (Kudlich–Slibar full impacts: 1 + ε without t–n coupling); `None` without
    /// an impulse or tangential velocity.
    pub impulse_ratio_fraction: Option<f64>,
    /// `true` when the impulse ratio stayed below its critical value (μ/μ₀ < 1): the bodies
    /// still slide past each other after the impulse (Brach's sideswipe); `false` for a
    /// full impact.
    pub sideswipe: bool,
    /// Guards that fired (see `collision::kudlich_slibar`).
    pub flags: Vec<String>,
    /// Body 1 and, for vehicle–vehicle impacts, body 2.
    pub bodies: Vec<ImpactBody>,
    /// The force pulse of an impact solved by the stiffness model (`stiffness.rs`); absent
    /// for the impulse laws.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pulse: Option<ImpactPulse>,
}

/// The force pulse of a stiffness impact (`stiffness.rs`). Times are from the impact time;
/// per-vehicle lists follow the order of [`ImpactRecord::bodies`] (body 1, then body 2 when
/// it is a vehicle).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ImpactPulse {
    /// Sample times from the impact, s (every `stiffness::PULSE_SAMPLE_INTERVAL_S`, and the
    /// end of the contact).
    pub time_s: Vec<f64>,
    /// Total normal contact force at each sample, N (≥ 0).
    pub normal_force_n: Vec<f64>,
    /// Per vehicle, its CG Δv since the impact began at each sample, world [X, Y], m/s.
    pub delta_v_w: Vec<Vec<[f64; 2]>>,
    /// Time from the impact to the end of the last sub-step with a contact force, s.
    pub duration_s: f64,
    /// Time from the impact to the largest mutual crush, s.
    pub time_of_max_crush_s: f64,
    /// Largest mutual crush δ (both faces together) at any station, m.
    pub max_crush_m: f64,
    /// Per vehicle, the residual crush at each station C1..CN, m: C1 at the end of the
    /// damage width at −w/2 along the impact's plane tangent (`plane_angle`), CN at +w/2.
    pub residual_crush_m: Vec<Vec<f64>>,
    /// Per vehicle, the net crush work on its face (absorbed minus returned), J.
    pub crush_energy_j: Vec<f64>,
    /// Work of inter-body friction, J (≥ 0 up to round-off). The crush energies and this sum
    /// to the kinetic energy lost.
    pub friction_work_j: f64,
    /// Sub-steps integrated.
    pub substeps: u64,
    /// The contact was still loaded at `stiffness::MAX_CONTACT_DURATION_S` and was cut there.
    pub capped: bool,
}

/// Contact that persisted after an impulse while the outlines overlapped, resolved every
/// integration step by plastic impulses inside the friction cone (not impulse events).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SustainedContact {
    /// Body 1 (vehicle index).
    pub vehicle: usize,
    /// Body 2.
    pub partner: Partner,
    /// Time of the impulse this contact follows, s.
    pub after_impulse_at: f64,
    /// First step with a contact impulse, s.
    pub start: f64,
    /// Last step with a contact impulse, s.
    pub end: f64,
    /// Steps with a contact impulse.
    pub steps: u32,
    /// Sum of the contact impulses on body 1, world, N·s.
    pub impulse: [f64; 2],
    /// Kinetic energy taken out by the normal components, J (≥ 0).
    pub normal_work: f64,
    /// Kinetic energy taken out by the tangential (friction) components, J (≥ 0 up to
    /// round-off).
    pub friction_work: f64,
}

/// What happened.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum EventKind {
    /// Outlines started to overlap.
    FirstContact {
        /// Vehicle index.
        vehicle: usize,
        /// The other body.
        partner: Partner,
    },
    /// An impulse was exchanged (index into `impacts`).
    Impulse {
        /// Index into `SimResult::impacts`.
        impact: usize,
    },
    /// Outlines stopped overlapping.
    Separation {
        /// Vehicle index.
        vehicle: usize,
        /// The other body.
        partner: Partner,
    },
    /// A braked wheel locked.
    WheelLock {
        /// Vehicle index.
        vehicle: usize,
        /// Wheel index (0 FL, 1 FR, 2 RL, 3 RR).
        wheel: usize,
    },
    /// A locked wheel rolls again.
    WheelUnlock {
        /// Vehicle index.
        vehicle: usize,
        /// Wheel index.
        wheel: usize,
    },
    /// A vehicle came to rest.
    Rest {
        /// Vehicle index.
        vehicle: usize,
    },
    /// Something the caller should know (non-finite value, guard, limit).
    Diagnostic {
        /// Vehicle concerned, if any.
        vehicle: Option<usize>,
        /// Human-readable message.
        message: String,
    },
}

/// A time-stamped event.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Event {
    /// Time, s.
    pub time: f64,
    /// What happened.
    #[serde(flatten)]
    pub kind: EventKind,
}

/// Recorded channels of one vehicle; every vector has one entry per recorded time.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct VehicleHistory {
    /// CG X, m.
    pub x: Vec<f64>,
    /// CG Y, m.
    pub y: Vec<f64>,
    /// Heading ψ (unwrapped), rad.
    pub heading: Vec<f64>,
    /// CG velocity X, m/s.
    pub velocity_x: Vec<f64>,
    /// CG velocity Y, m/s.
    pub velocity_y: Vec<f64>,
    /// Yaw rate, rad/s.
    pub yaw_rate: Vec<f64>,
    /// Wheel loads F_z (FL, FR, RL, RR), N.
    pub wheel_load: Vec<[f64; 4]>,
    /// Longitudinal tire force (tire frame, + forward), N.
    pub wheel_force_long: Vec<[f64; 4]>,
    /// Lateral tire force (tire frame, + left), N.
    pub wheel_force_lat: Vec<[f64; 4]>,
    /// Slip angle, rad.
    pub slip_angle: Vec<[f64; 4]>,
    /// Wheel sliding (locked, or saturated at μF_z).
    pub sliding: Vec<[bool; 4]>,
    /// Wheel locked by braking.
    pub locked: Vec<[bool; 4]>,
    /// Front road-wheel steer angle δ (the driver's command), rad.
    pub steer: Vec<f64>,
    /// Steer angle of each wheel (FL, FR, RL, RR) after the steering geometry, rad.
    pub wheel_steer: Vec<[f64; 4]>,
    /// Wheel spin rate Ω (FL, FR, RL, RR), rad/s (TMeasy wheels; 0 for linear tires).
    pub wheel_spin: Vec<[f64; 4]>,
    /// Roll angle φ (ISO 8855: + right side down), rad (3D vehicles; empty otherwise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub roll: Vec<f64>,
    /// Pitch angle θ (ISO 8855: + nose down), rad (3D vehicles; empty otherwise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pitch: Vec<f64>,
    /// CG height z, world, m (3D vehicles; empty otherwise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub heave: Vec<f64>,
    /// Spring travel from the static position, + compression (FL, FR, RL, RR), m (3D
    /// vehicles; empty otherwise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub suspension_travel: Vec<[f64; 4]>,
}

/// Recorded time histories.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct History {
    /// Recording times, s.
    pub time: Vec<f64>,
    /// One entry per vehicle.
    pub vehicles: Vec<VehicleHistory>,
}

/// Everything a simulation produces.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SimResult {
    /// How the run ended.
    pub status: Status,
    /// Simulated time at the end, s.
    pub end_time: f64,
    /// Number of integration steps taken.
    pub steps: u64,
    /// Per vehicle.
    pub vehicles: Vec<VehicleOutcome>,
    /// Impulse exchanges in time order.
    pub impacts: Vec<ImpactRecord>,
    /// Sustained contacts, by the time of the impulse they follow.
    #[serde(default)]
    pub contacts: Vec<SustainedContact>,
    /// Event log sorted by time.
    pub events: Vec<Event>,
    /// Recorded histories (empty when recording is off).
    #[serde(skip)]
    pub history: History,
}
