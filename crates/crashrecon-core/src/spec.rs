//! The scenario specification: what a caller hands the engine.
//!
//! These are plain serde structs in SI units (m, s, kg, N, rad) and ISO 8855 frames
//! (world X/Y horizontal, yaw counter-clockwise from +X; body x forward, y left). They carry
//! no invariants: [`crate::Model::new`] checks every physical condition and turns a spec
//! into the immutable [`crate::Model`]. The JSON form of this struct is the contract between
//! the Python package and the core; `docs/engine-spec.md` documents it field by field.

use serde::{Deserialize, Serialize};

/// A whole scenario: vehicles, fixed objects, road, impacts and options.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// Vehicles, in the order results are reported.
    pub vehicles: Vec<VehicleSpec>,
    /// Fixed objects (walls, poles) of infinite mass.
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec>,
    /// Road surface.
    #[serde(default)]
    pub road: RoadSpec,
    /// Explicitly placed impacts.
    #[serde(default)]
    pub impacts: Vec<ImpactSpec>,
    /// Automatic contact detection between outlines.
    #[serde(default)]
    pub contact: ContactSpec,
    /// Integration and stopping options.
    #[serde(default)]
    pub options: OptionsSpec,
    /// Terrain heights under 3D vehicles (`None`: the road plane, with its grade). Planar
    /// vehicles ignore it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub terrain: Option<TerrainSpec>,
}

/// Which vehicle model a vehicle uses.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
pub enum VehicleModelKind {
    /// Planar 4-wheel model with quasi-static loads (`step.rs`, `loads.rs`).
    #[default]
    #[serde(rename = "planar")]
    Planar,
    /// 6-DOF body on four suspension corners on the terrain (`vehicle3d.rs`).
    #[serde(rename = "3d")]
    ThreeD,
}

impl VehicleModelKind {
    /// The default (planar), left out when writing a spec.
    pub fn is_default(&self) -> bool {
        *self == VehicleModelKind::Planar
    }
}

/// One axle's suspension of the 3D model, per wheel (`vehicle3d.rs`). `None` values are
/// estimated as that module documents.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct AxleSuspensionSpec {
    /// Spring rate at the wheel (wheel rate), N/m.
    #[serde(default)]
    pub spring_rate: Option<f64>,
    /// Damping at the wheel, N·s/m.
    #[serde(default)]
    pub damping: Option<f64>,
    /// Tire vertical stiffness, N/m (in series with the spring).
    #[serde(default)]
    pub tire_rate: Option<f64>,
    /// Spring compression from the static position to the bump stop, m.
    #[serde(default)]
    pub bump_travel: Option<f64>,
    /// Bump-stop rate beyond `bump_travel`, N/m.
    #[serde(default)]
    pub bump_rate: Option<f64>,
    /// Anti-roll bar rate at the wheels, N/m (force k (s_left − s_right) on each side).
    #[serde(default)]
    pub anti_roll_rate: f64,
    /// Roll-centre height above the ground at static ride, m: where the corner's forces
    /// act on the body (0: at the ground).
    #[serde(default)]
    pub roll_centre_height: f64,
}

/// Parameters of the 3D vehicle model (`model: 3d`); every value has an estimate.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Body3dSpec {
    /// Roll moment of inertia about the CG, kg·m².
    #[serde(default)]
    pub roll_inertia: Option<f64>,
    /// Pitch moment of inertia about the CG, kg·m².
    #[serde(default)]
    pub pitch_inertia: Option<f64>,
    /// Front axle suspension.
    #[serde(default)]
    pub front: AxleSuspensionSpec,
    /// Rear axle suspension.
    #[serde(default)]
    pub rear: AxleSuspensionSpec,
    /// Height of the roof above the ground at static ride, m.
    #[serde(default)]
    pub body_height: Option<f64>,
    /// Height of the floor (underbody) above the ground at static ride, m.
    #[serde(default)]
    pub ground_clearance: Option<f64>,
    /// Friction coefficient of the body sliding on the ground.
    #[serde(default)]
    pub body_friction: Option<f64>,
}

/// Terrain under 3D vehicles.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum TerrainSpec {
    /// A regular height grid, bilinear between its nodes (`terrain.rs`).
    Grid(HeightGridSpec),
}

/// A regular grid of heights: `heights[j][i]` is the height at
/// (origin_x + i·spacing_x, origin_y + j·spacing_y).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HeightGridSpec {
    /// World position of node [0][0], m.
    pub origin: [f64; 2],
    /// Node spacing along X and Y, m.
    pub spacing: [f64; 2],
    /// Heights, rows along Y, each row along X, m.
    pub heights: Vec<Vec<f64>>,
}

/// One vehicle: its fixed properties, its initial state and its driver inputs.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Display name.
    #[serde(default)]
    pub name: String,
    /// Total mass, kg.
    pub mass: f64,
    /// Yaw moment of inertia about the CG, kg·m². `None`: estimated as m·a·b (see `inertia`).
    #[serde(default)]
    pub yaw_inertia: Option<f64>,
    /// Longitudinal distance CG → front axle (a), m.
    pub cg_to_front_axle: f64,
    /// Wheelbase L = a + b, m.
    pub wheelbase: f64,
    /// Front track width, m.
    pub track_front: f64,
    /// Rear track width, m.
    pub track_rear: f64,
    /// CG height above the road, m.
    #[serde(default = "default_cg_height")]
    pub cg_height: f64,
    /// Body outline used for contact detection and drawing.
    pub outline: OutlineSpec,
    /// Tire parameters: one entry for all four wheels, two (front axle, rear axle), or four
    /// (FL, FR, RL, RR).
    #[serde(default = "default_tires")]
    pub tires: Vec<TireSpec>,
    /// Rolling-resistance coefficient f_r (force = f_r · F_z on rolling wheels).
    #[serde(default = "default_rolling_resistance")]
    pub rolling_resistance: f64,
    /// Share of the roll moment carried by the front axle (0..1). `None`: static front
    /// axle load share b/L.
    #[serde(default)]
    pub roll_moment_front_share: Option<f64>,
    /// Which axle the drive force acts on.
    #[serde(default)]
    pub driven_axle: DrivenAxle,
    /// Steering ratio (steering-wheel angle / road-wheel angle), used by `steering_wheel`.
    #[serde(default)]
    pub steer_ratio: Option<f64>,
    /// Steering geometry: Ackermann share and the steering-wheel → road-wheel table.
    #[serde(default)]
    pub steering: SteeringSpec,
    /// How a braked, rolling wheel shares the friction circle (see `tire/linear.rs`).
    #[serde(default)]
    pub brake_model: BrakeModel,
    /// Fraction of the brake demand ABS always keeps (PC-Crash: 0.1).
    #[serde(default = "default_abs_min_fraction")]
    pub abs_min_fraction: f64,
    /// Relative crush stiffness used to split dissipated energy into EES values
    /// (`None`: proportional to mass).
    #[serde(default)]
    pub crush_stiffness: Option<f64>,
    /// Initial state at t = 0.
    pub initial: InitialStateSpec,
    /// Driver inputs (sequences).
    #[serde(default)]
    pub inputs: InputsSpec,
    /// Vehicle model: planar (default) or 3d.
    #[serde(default, skip_serializing_if = "VehicleModelKind::is_default")]
    pub model: VehicleModelKind,
    /// Parameters of the 3D model (used when `model` is 3d).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body3d: Option<Body3dSpec>,
}

/// Body outline in the body frame.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum OutlineSpec {
    /// Rectangle from overall length, width and front overhang (front bumper ahead of the
    /// front axle), m.
    Rectangle {
        /// Overall length, m.
        length: f64,
        /// Overall width, m.
        width: f64,
        /// Front bumper to front axle, m.
        front_overhang: f64,
    },
    /// Convex polygon, body-frame vertices (x forward, y left) in m, any winding.
    Polygon(Vec<[f64; 2]>),
}

/// Steering geometry of a vehicle (see `steering.rs`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct SteeringSpec {
    /// Ackermann share, 0 (parallel steer, the default) … 1 (full Ackermann).
    #[serde(default)]
    pub ackermann: f64,
    /// Non-linear steering-wheel → road-wheel map used by `inputs.steering_wheel`
    /// (instead of `steer_ratio`).
    #[serde(default)]
    pub map: Option<SteeringMapSpec>,
}

/// A steering-wheel → road-wheel table, piecewise linear, held at its ends outside.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SteeringMapSpec {
    /// Steering-wheel angles, rad, strictly increasing.
    pub steering_wheel: Vec<f64>,
    /// Road-wheel angles δ at those steering-wheel angles, rad.
    pub road_wheel: Vec<f64>,
}

/// Which tire model a wheel uses.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum TireModelKind {
    /// Linear tire with saturation at α_max (`tire/linear.rs`).
    #[default]
    Linear,
    /// TMeasy (`tire/tmeasy.rs`); needs the `tmeasy` parameters.
    Tmeasy,
}

/// One direction (longitudinal or lateral) of the TMeasy characteristic, each value at the
/// nominal load F_zN and at 2 F_zN.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TmEasyCurveSpec {
    /// Initial slope dF⁰, N per unit slip.
    pub slope: [f64; 2],
    /// Maximum force F^M, N.
    pub peak_force: [f64; 2],
    /// Slip s^M at the maximum force.
    pub peak_slip: [f64; 2],
    /// Sliding force F^S, N.
    pub sliding_force: [f64; 2],
    /// Slip s^S from which the force is the sliding force.
    pub sliding_slip: [f64; 2],
}

/// First-order dynamic tire force of TMeasy (tire deflection with stiffness and damping).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TmEasyDynamicsSpec {
    /// Tire stiffness [c_x, c_y], N/m.
    pub stiffness: [f64; 2],
    /// Tire damping [d_x, d_y], N·s/m.
    #[serde(default)]
    pub damping: [f64; 2],
}

/// TMeasy tire parameters (SI).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TmEasySpec {
    /// Nominal load F_zN, N.
    pub nominal_load: f64,
    /// Longitudinal characteristic.
    pub long: TmEasyCurveSpec,
    /// Lateral characteristic.
    pub lat: TmEasyCurveSpec,
    /// Dynamic rolling radius r_D, m.
    pub rolling_radius: f64,
    /// Spin inertia of the wheel (with what turns with it), kg·m².
    pub spin_inertia: f64,
    /// Road μ at which the forces were measured; F^M and F^S scale with μ / reference_mu.
    #[serde(default = "one")]
    pub reference_mu: f64,
    /// Regularising velocity v_N in the slip denominators, m/s.
    #[serde(default = "default_slip_velocity")]
    pub slip_velocity: f64,
    /// First-order dynamic tire force (`None`: the steady-state force acts at once).
    #[serde(default)]
    pub dynamics: Option<TmEasyDynamicsSpec>,
}

/// Tire parameters of one wheel: the linear tire with saturation (default) or TMeasy.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TireSpec {
    /// Tire model.
    #[serde(default)]
    pub model: TireModelKind,
    /// TMeasy parameters (`model: tmeasy` only).
    #[serde(default)]
    pub tmeasy: Option<TmEasySpec>,
    /// Slip angle at which the lateral force saturates at μF_z, rad.
    #[serde(default)]
    pub alpha_max: Option<f64>,
    /// Cornering stiffness, N/rad (alternative to `alpha_max`; α_max = μF_z,static / C).
    #[serde(default)]
    pub cornering_stiffness: Option<f64>,
    /// Multiplier on the road μ for this tire.
    #[serde(default = "one")]
    pub friction_scale: f64,
}

/// How a braked wheel without ABS shares the friction circle with the lateral force.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum BrakeModel {
    /// The brake force k_b·μF_z has priority and the lateral force gets what the circle
    /// leaves; the wheel locks only at k_b ≥ 1. Rest positions vary continuously with k_b.
    #[default]
    BrakingPriority,
    /// The lateral force from the slip angle has priority; the wheel locks as soon as the
    /// brake demand exceeds what the circle leaves after it (any braking while the lateral
    /// force is saturated locks the wheel).
    LateralPriority,
}

/// Which wheels carry the drive force.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum DrivenAxle {
    /// Front wheels.
    Front,
    /// Rear wheels.
    #[default]
    Rear,
    /// All four wheels.
    All,
}

/// Initial state of a vehicle (world frame).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InitialStateSpec {
    /// CG position X, m.
    pub x: f64,
    /// CG position Y, m.
    pub y: f64,
    /// Heading ψ (body x-axis from world +X, counter-clockwise), rad.
    pub heading: f64,
    /// CG speed, m/s (≥ 0).
    #[serde(default)]
    pub speed: f64,
    /// Direction of the CG velocity from world +X, rad. `None`: equal to `heading`.
    #[serde(default)]
    pub course: Option<f64>,
    /// Yaw rate, rad/s (counter-clockwise positive).
    #[serde(default)]
    pub yaw_rate: f64,
}

/// A piecewise-linear sequence: value at given abscissae, held constant outside.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct SequenceSpec {
    /// Abscissae (s or m, see `InputsSpec::over`), strictly increasing.
    pub at: Vec<f64>,
    /// Values at the abscissae.
    pub value: Vec<f64>,
}

/// What sequence abscissae measure.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum SequenceAxis {
    /// Simulation time, s.
    #[default]
    Time,
    /// Distance travelled by the CG since t = 0, m.
    Distance,
}

/// Driver inputs of one vehicle. Absent sequences are zero.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct InputsSpec {
    /// Abscissa of every sequence of this vehicle.
    #[serde(default)]
    pub over: SequenceAxis,
    /// Road-wheel steer angle of the front wheels, rad (+ = left).
    #[serde(default)]
    pub steer: Option<SequenceSpec>,
    /// Steering-wheel angle, rad (+ = left); divided by `steer_ratio`. Exclusive with `steer`.
    #[serde(default)]
    pub steering_wheel: Option<SequenceSpec>,
    /// Brake factor per wheel (fraction of available friction, 1 = locked): one sequence
    /// for all wheels or four (FL, FR, RL, RR).
    #[serde(default)]
    pub brake: Vec<SequenceSpec>,
    /// Anti-lock braking.
    #[serde(default)]
    pub abs: bool,
    /// Total drive force at the driven wheels, N (negative values are treated as 0).
    #[serde(default)]
    pub drive_force: Option<SequenceSpec>,
    /// A driver that follows a target speed (`driver.rs`) up to the vehicle's first
    /// impulse; `brake` and `drive_force` act only after it.
    #[serde(default)]
    pub follow_speed: Option<FollowSpeedSpec>,
}

/// A driver that follows a target forward speed with drive force and brakes.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FollowSpeedSpec {
    /// Target forward speed, m/s, over the vehicle's sequence axis (`InputsSpec::over`).
    pub target: SequenceSpec,
    /// Time constant of the speed error, s.
    #[serde(default = "default_follow_time_constant")]
    pub time_constant: f64,
    /// Largest drive force the driver asks, N (`None`: only the tires limit it).
    #[serde(default)]
    pub max_drive_force: Option<f64>,
}

/// A fixed object of infinite mass: convex polygon in the world frame.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Display name.
    #[serde(default)]
    pub name: String,
    /// Convex polygon vertices (world frame), m.
    pub polygon: Vec<[f64; 2]>,
}

/// Road surface.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RoadSpec {
    /// Base tire–road friction coefficient μ.
    #[serde(default = "default_mu")]
    pub mu: f64,
    /// Zones with their own μ; where zones overlap the later one wins.
    #[serde(default)]
    pub friction_zones: Vec<FrictionZoneSpec>,
    /// Uniform grade.
    #[serde(default)]
    pub grade: Option<GradeSpec>,
}

/// A polygon (world frame, any simple polygon) with its own μ.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FrictionZoneSpec {
    /// Display name.
    #[serde(default)]
    pub name: String,
    /// Vertices, m.
    pub polygon: Vec<[f64; 2]>,
    /// Friction coefficient inside.
    pub mu: f64,
}

/// A uniform road grade.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GradeSpec {
    /// Inclination of the road plane, rad (|angle| < π/4).
    pub angle: f64,
    /// Direction of steepest descent (downhill) from world +X, rad.
    pub downhill_direction: f64,
}

/// The other party of an impact.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Partner {
    /// Another vehicle, by index.
    Vehicle(usize),
    /// A fixed obstacle, by index.
    Obstacle(usize),
}

/// An explicitly placed impact.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ImpactSpec {
    /// Index of body 1 (a vehicle).
    pub vehicle: usize,
    /// Body 2.
    pub partner: Partner,
    /// Time of the impulse exchange, s.
    #[serde(default)]
    pub time: f64,
    /// Impulse point (world frame at `time`), m.
    pub point: [f64; 2],
    /// Direction of the contact plane (its tangent) from world +X, rad. The normal is
    /// oriented towards body 1 automatically.
    pub plane_angle: f64,
    /// Coefficient of restitution ε (0..1).
    #[serde(default = "default_restitution")]
    pub restitution: f64,
    /// Inter-vehicle friction μ (≥ 0).
    #[serde(default = "default_inter_friction")]
    pub friction: f64,
    /// Brach's impulse ratio as a fraction of its critical value μ₀ (0..1; 1 = the
    /// tangential relative velocity ends at zero, < 1 a sideswipe). When set, the impulse
    /// follows Brach's planar impact mechanics and `friction` is not used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impulse_ratio: Option<f64>,
    /// Impact model: the instantaneous impulse (default; absent from the JSON when default)
    /// or the force-based crush stiffness model (needs `stiffness`).
    #[serde(default, skip_serializing_if = "ImpactModelKind::is_default")]
    pub model: ImpactModelKind,
    /// Crush stiffness parameters (`model: stiffness` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<StiffnessSpec>,
}

/// Which model resolves an explicit impact.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum ImpactModelKind {
    /// Instantaneous impulse (`collision.rs`): Kudlich–Slibar, or Brach's law when
    /// `impulse_ratio` is set.
    #[default]
    KudlichSlibar,
    /// CRASH3 linear crush stiffness integrated through the contact (`stiffness.rs`).
    Stiffness,
}

impl ImpactModelKind {
    /// Whether this is the default model (then it is left out of the JSON).
    pub fn is_default(&self) -> bool {
        *self == ImpactModelKind::default()
    }
}

/// Parameters of the crush stiffness model of one impact (`stiffness.rs`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StiffnessSpec {
    /// Damage width w over which the faces act, m (> 0), centred at the impact point along
    /// the contact plane.
    pub width: f64,
    /// Stations N across the width (1..=50).
    #[serde(default = "default_stiffness_stations")]
    pub stations: usize,
    /// Integration sub-step, s (5e-7 ..= 0.01).
    #[serde(default = "default_stiffness_substep")]
    pub substep: f64,
    /// CRASH3 coefficients of the struck faces: `[body 1's, body 2's]` for a vehicle partner,
    /// `[body 1's]` for an obstacle (rigid).
    pub faces: Vec<CrushFaceSpec>,
}

/// CRASH3 linear crush stiffness of one face: force per unit width A + B·C.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CrushFaceSpec {
    /// A, N/m (≥ 0).
    pub a: f64,
    /// B, N/m² (> 0).
    pub b: f64,
}

/// Automatic contact detection.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// Check outlines for overlap every step.
    #[serde(default = "yes")]
    pub enabled: bool,
    /// Time from first contact to maximum engagement (impulse exchange), s. PC-Crash: 45–60 ms.
    #[serde(default = "default_penetration_time")]
    pub penetration_time: f64,
    /// ε used for detected impacts.
    #[serde(default = "default_restitution")]
    pub restitution: f64,
    /// Inter-body friction μ used for detected impacts.
    #[serde(default = "default_inter_friction")]
    pub friction: f64,
    /// Brach's impulse ratio as a fraction of μ₀ for detected impacts (0..1); replaces
    /// `friction` when set (see [`ImpactSpec::impulse_ratio`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impulse_ratio: Option<f64>,
    /// Impulse point offset added to the default impulse point (the overlap centroid; on a
    /// rigid obstacle's face, projected onto it), world frame, m.
    #[serde(default)]
    pub point_offset: [f64; 2],
    /// Fixed contact-plane angle (rad, world) instead of the one from the overlap geometry.
    #[serde(default)]
    pub plane_angle: Option<f64>,
    /// Where a secondary impulse acts while the outlines still overlap after an impulse
    /// (with `sustained: secondary_impulses`).
    #[serde(default)]
    pub secondary_point: SecondaryPoint,
    /// How contact that persists after an impulse is resolved.
    #[serde(default)]
    pub sustained: SustainedMode,
}

/// How contact that persists after an impulse (outlines still overlapping) is resolved.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum SustainedMode {
    /// Every integration step, by plastic (ε = 0) impulses inside the friction cone at up to
    /// two points of the struck face (the ends of the overlap along it), where the bodies
    /// approach; reported per contact (`SimResult::contacts`), not as impulse events.
    #[default]
    PerStep,
    /// Secondary impulse events, one every penetration time while the bodies approach
    /// (PC-Crash's procedure; see [`SecondaryPoint`]).
    SecondaryImpulses,
}

/// Where a secondary impulse acts while two outlines still overlap after an impulse.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum SecondaryPoint {
    /// The overlap centroid, while it approaches (PC-Crash's procedure, SAE 960886).
    #[default]
    Centroid,
    /// The point of the overlap (its vertices and centroid) that approaches fastest, again
    /// until no point of the overlap approaches (at most [`crate::contact::SECONDARY_PASSES`]
    /// times per check): a body swinging flat against another (a side slap) is stopped at
    /// its leading corner, not only where the centroid moves.
    FastestApproach,
}

/// Integration and stopping options.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OptionsSpec {
    /// Time step, s.
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Maximum simulated time, s.
    #[serde(default = "default_t_max")]
    pub t_max: f64,
    /// Recording interval of the time histories, s (0: every step).
    #[serde(default = "default_record_interval")]
    pub record_interval: f64,
    /// Rest threshold on CG speed, m/s.
    #[serde(default = "default_rest_speed")]
    pub rest_speed: f64,
    /// Rest threshold on yaw rate, rad/s.
    #[serde(default = "default_rest_yaw_rate")]
    pub rest_yaw_rate: f64,
    /// Record time histories (off for batch runs).
    #[serde(default = "yes")]
    pub record: bool,
}

fn one() -> f64 {
    1.0
}
fn yes() -> bool {
    true
}
fn default_cg_height() -> f64 {
    0.55
}
fn default_rolling_resistance() -> f64 {
    0.01
}
fn default_abs_min_fraction() -> f64 {
    0.1
}
fn default_mu() -> f64 {
    0.8
}
fn default_restitution() -> f64 {
    0.1
}
fn default_inter_friction() -> f64 {
    0.5
}
fn default_stiffness_stations() -> usize {
    crate::stiffness::DEFAULT_STATIONS
}
fn default_stiffness_substep() -> f64 {
    crate::stiffness::DEFAULT_SUBSTEP_S
}
fn default_penetration_time() -> f64 {
    0.05
}
/// Default time step, s (chosen by the convergence test `integrator_converges`).
pub const DEFAULT_DT: f64 = 0.002;
fn default_follow_time_constant() -> f64 {
    0.5
}
fn default_dt() -> f64 {
    DEFAULT_DT
}
fn default_t_max() -> f64 {
    20.0
}
fn default_record_interval() -> f64 {
    0.01
}
fn default_rest_speed() -> f64 {
    0.02
}
fn default_rest_yaw_rate() -> f64 {
    0.01
}
fn default_slip_velocity() -> f64 {
    crate::tire::tmeasy::DEFAULT_SLIP_VELOCITY
}
fn default_tires() -> Vec<TireSpec> {
    vec![TireSpec::default()]
}

impl Default for TireSpec {
    fn default() -> Self {
        TireSpec {
            model: TireModelKind::Linear,
            tmeasy: None,
            alpha_max: None,
            cornering_stiffness: None,
            friction_scale: 1.0,
        }
    }
}

/// Default α_max when neither α_max nor cornering stiffness is given, rad (10°).
///
/// Assumption: typical passenger-car normalised cornering stiffness C/F_z ≈ 8–12 rad⁻¹
/// (docs/methods.md §2.3) with μ ≈ 0.8–1.0 gives saturation at 5–12°; 10° is the middle.
pub const DEFAULT_ALPHA_MAX: f64 = 10.0 * std::f64::consts::PI / 180.0;

impl Default for RoadSpec {
    fn default() -> Self {
        RoadSpec {
            mu: default_mu(),
            friction_zones: Vec::new(),
            grade: None,
        }
    }
}

impl Default for ContactSpec {
    fn default() -> Self {
        ContactSpec {
            enabled: true,
            penetration_time: default_penetration_time(),
            restitution: default_restitution(),
            friction: default_inter_friction(),
            impulse_ratio: None,
            point_offset: [0.0, 0.0],
            plane_angle: None,
            secondary_point: SecondaryPoint::default(),
            sustained: SustainedMode::default(),
        }
    }
}

impl Default for OptionsSpec {
    fn default() -> Self {
        OptionsSpec {
            dt: default_dt(),
            t_max: default_t_max(),
            record_interval: default_record_interval(),
            rest_speed: default_rest_speed(),
            rest_yaw_rate: default_rest_yaw_rate(),
            record: true,
        }
    }
}
