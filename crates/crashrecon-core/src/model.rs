//! The immutable model: vehicles, obstacles, road, impacts and options, validated once.
//!
//! [`Model::new`] is the core's gate for physical invariants. Every error names the spec
//! field (`vehicles[1].mass`) and the violated condition with the value given. Nothing in
//! the simulation step changes a `Model`.

use crate::error::ModelError;
use crate::geometry::{self, Vec2};
use crate::driver::SpeedFollower;
use crate::inputs::{Sequence, VehicleInputs};
use crate::spec::{
    BrakeModel, DrivenAxle, ImpactModelKind, ImpactSpec, OutlineSpec, Partner, ScenarioSpec, SecondaryPoint,
    SequenceSpec, StiffnessSpec, TireModelKind, VehicleModelKind, VehicleSpec, DEFAULT_ALPHA_MAX,
};
use crate::stiffness::{
    CrushFace, StiffnessModel, MAX_CONTACT_DURATION_S, MAX_STATIONS, MAX_SUBSTEP_S, MIN_SUBSTEP_S,
};
use crate::steering::{Steering, SteeringMap};
use crate::tire::{TireModel, TmEasy};
use crate::terrain::Terrain;
use crate::vehicle3d::{Body3d, Chassis};
use crate::G;

/// Wheel indices: front-left, front-right, rear-left, rear-right.
pub const WHEEL_NAMES: [&str; 4] = ["FL", "FR", "RL", "RR"];

/// Most vertices an outline or obstacle polygon may have.
pub const MAX_POLYGON_VERTICES: usize = 32;

/// One wheel's fixed properties.
#[derive(Debug, Clone, PartialEq)]
pub struct Wheel {
    /// Contact-patch position in the body frame, m.
    pub position_b: Vec2,
    /// Steered by the front road-wheel angle.
    pub steered: bool,
    /// Receives a share of the drive force.
    pub driven: bool,
    /// Slip angle of lateral saturation, rad (linear tire).
    pub alpha_max: f64,
    /// Multiplier on the road μ.
    pub friction_scale: f64,
    /// Tire model.
    pub tire: TireModel,
}

/// One vehicle's fixed properties, initial state and inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Display name.
    pub name: String,
    /// Mass, kg.
    pub mass: f64,
    /// Yaw inertia about the CG, kg·m².
    pub yaw_inertia: f64,
    /// Whether `yaw_inertia` was estimated (m·a·b) rather than given.
    pub yaw_inertia_estimated: bool,
    /// CG → front axle, m.
    pub a: f64,
    /// CG → rear axle, m.
    pub b: f64,
    /// Front track, m.
    pub track_front: f64,
    /// Rear track, m.
    pub track_rear: f64,
    /// CG height, m.
    pub cg_height: f64,
    /// Body outline, body frame, counter-clockwise, convex.
    pub outline_b: Vec<Vec2>,
    /// Largest distance of an outline vertex from the CG, m.
    pub bounding_radius: f64,
    /// FL, FR, RL, RR.
    pub wheels: [Wheel; 4],
    /// Steering geometry of the front wheels.
    pub steering: Steering,
    /// Whether any wheel has a spin state (a TMeasy tire).
    pub has_wheel_spin: bool,
    /// Rolling-resistance coefficient.
    pub rolling_resistance: f64,
    /// Share of the roll moment on the front axle.
    pub roll_front_share: f64,
    /// Friction-circle sharing of braked wheels without ABS.
    pub brake_model: BrakeModel,
    /// Fraction of the brake demand ABS keeps.
    pub abs_min_fraction: f64,
    /// Relative crush stiffness for the EES split.
    pub crush_stiffness: f64,
    /// Initial CG position, world, m.
    pub initial_position_w: Vec2,
    /// Initial heading, rad.
    pub initial_heading: f64,
    /// Initial CG velocity, world, m/s.
    pub initial_velocity_w: Vec2,
    /// Initial yaw rate, rad/s.
    pub initial_yaw_rate: f64,
    /// Driver inputs.
    pub inputs: VehicleInputs,
    /// The 3D model's properties (`model: 3d`); `None` for the planar model.
    pub body3d: Option<Box<Body3d>>,
}

impl Vehicle {
    /// Wheelbase a + b, m.
    pub fn wheelbase(&self) -> f64 {
        self.a + self.b
    }
}

/// A fixed object of infinite mass.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Display name.
    pub name: String,
    /// World polygon, counter-clockwise, convex.
    pub polygon: Vec<Vec2>,
    /// Area centroid, m.
    pub centroid: Vec2,
    /// Bounding radius about the centroid, m.
    pub bounding_radius: f64,
}

/// A friction zone.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionZone {
    /// Display name.
    pub name: String,
    /// World polygon.
    pub polygon: Vec<Vec2>,
    /// Axis-aligned bounds [min_x, min_y, max_x, max_y] for a quick reject.
    pub bounds: [f64; 4],
    /// μ inside.
    pub mu: f64,
}

/// The road surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Road {
    /// Base μ.
    pub mu: f64,
    /// Zones, later ones win.
    pub zones: Vec<FrictionZone>,
    /// cos of the grade angle (scales normal loads).
    pub grade_cos: f64,
    /// In-plane gravity acceleration g·sinθ along the downhill direction, world, m/s².
    pub gravity_w: Vec2,
}

impl Road {
    /// Friction coefficient at a world point.
    #[inline]
    pub fn mu_at(&self, p: Vec2) -> f64 {
        for z in self.zones.iter().rev() {
            let [x0, y0, x1, y1] = z.bounds;
            if p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1 && geometry::point_in_polygon(p, &z.polygon) {
                return z.mu;
            }
        }
        self.mu
    }
}

/// An explicit impact, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct ExplicitImpact {
    /// Body 1.
    pub vehicle: usize,
    /// Body 2.
    pub partner: Partner,
    /// Time, s.
    pub time: f64,
    /// Impulse point, world, m.
    pub point: Vec2,
    /// Unit tangent of the contact plane, world.
    pub plane_tangent: Vec2,
    /// ε.
    pub restitution: f64,
    /// Inter-body μ.
    pub friction: f64,
    /// Brach's impulse ratio as a fraction of μ₀ (replaces μ when set).
    pub impulse_ratio: Option<f64>,
    /// How the impact is resolved.
    pub model: ImpactModel,
}

/// The model of an explicit impact, validated.
#[derive(Debug, Clone, PartialEq)]
pub enum ImpactModel {
    /// Instantaneous impulse (`collision::impulse`: Kudlich–Slibar or Brach).
    Impulse,
    /// CRASH3 crush stiffness integrated through the contact (`stiffness::solve`).
    Stiffness(StiffnessModel),
}

/// Automatic contact options, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactOptions {
    /// Detection on.
    pub enabled: bool,
    /// First contact → impulse, s.
    pub penetration_time: f64,
    /// ε.
    pub restitution: f64,
    /// μ.
    pub friction: f64,
    /// Brach's impulse ratio as a fraction of μ₀ (replaces μ when set).
    pub impulse_ratio: Option<f64>,
    /// Offset added to the default impulse point, m.
    pub point_offset: Vec2,
    /// Fixed plane tangent (world) instead of the overlap geometry.
    pub plane_tangent: Option<Vec2>,
    /// Where secondary impulses act.
    pub secondary_point: SecondaryPoint,
    /// How persisting contact is resolved.
    pub sustained: crate::spec::SustainedMode,
}

/// Integration options, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Time step, s.
    pub dt: f64,
    /// Maximum time, s.
    pub t_max: f64,
    /// Recording interval, s.
    pub record_interval: f64,
    /// Rest speed threshold, m/s.
    pub rest_speed: f64,
    /// Rest yaw-rate threshold, rad/s.
    pub rest_yaw_rate: f64,
    /// Record histories.
    pub record: bool,
}

/// Most integration steps of one run (`t_max / dt`); [`Model::new`] refuses more.
pub const MAX_STEPS: f64 = 1.0e7;

/// Most recorded history samples of one run (`t_max / max(record_interval, dt)`, when
/// recording); [`Model::new`] refuses more.
pub const MAX_RECORDED_SAMPLES: f64 = 1.0e6;

impl Options {
    /// Steps after which a run ends at the latest: `t_max / dt` rounded up, plus one (the
    /// time-limit test fires on the time; this count is the backstop).
    pub fn max_steps(&self) -> u64 {
        (self.t_max / self.dt).ceil() as u64 + 1
    }

    /// History samples a recording run takes at most, besides the first and the last: an
    /// interval shorter than the step records every step.
    pub fn recorded_samples(&self) -> f64 {
        self.t_max / self.record_interval.max(self.dt)
    }
}

/// The validated, immutable model.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Vehicles.
    pub vehicles: Vec<Vehicle>,
    /// Fixed obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Road.
    pub road: Road,
    /// Explicit impacts sorted by time.
    pub impacts: Vec<ExplicitImpact>,
    /// Automatic contact.
    pub contact: ContactOptions,
    /// Options.
    pub options: Options,
    /// Terrain under 3D vehicles (the road plane unless the spec gives one).
    pub terrain: Terrain,
    /// Whether any vehicle uses the 3D model (planar-only runs skip the 3D stages' checks).
    pub any_3d: bool,
}

impl Model {
    /// Whether the ground is not level everywhere (a road grade, or a terrain grid).
    pub fn sloped(&self) -> bool {
        self.road.gravity_w != Vec2::ZERO || matches!(self.terrain, Terrain::Grid(_))
    }
}

// ---- validation helpers -------------------------------------------------------------------

fn finite(field: &str, v: f64) -> Result<f64, ModelError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ModelError::new(field, format!("must be finite, got {v}")))
    }
}

fn positive(field: &str, v: f64) -> Result<f64, ModelError> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(ModelError::new(field, format!("must be > 0, got {v}")))
    }
}

fn non_negative(field: &str, v: f64) -> Result<f64, ModelError> {
    finite(field, v)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(ModelError::new(field, format!("must be >= 0, got {v}")))
    }
}

fn in_range(field: &str, v: f64, lo: f64, hi: f64) -> Result<f64, ModelError> {
    finite(field, v)?;
    if v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(ModelError::new(field, format!("must be in [{lo}, {hi}], got {v}")))
    }
}

fn polygon(field: &str, pts: &[[f64; 2]], convex: bool) -> Result<Vec<Vec2>, ModelError> {
    if pts.len() < 3 {
        return Err(ModelError::new(field, format!("needs at least 3 vertices, got {}", pts.len())));
    }
    if pts.len() > MAX_POLYGON_VERTICES {
        return Err(ModelError::new(
            field,
            format!("at most {MAX_POLYGON_VERTICES} vertices, got {}", pts.len()),
        ));
    }
    let mut poly = Vec::with_capacity(pts.len());
    for (i, p) in pts.iter().enumerate() {
        finite(&format!("{field}[{i}][0]"), p[0])?;
        finite(&format!("{field}[{i}][1]"), p[1])?;
        poly.push(Vec2::from(*p));
    }
    let (area, _) = geometry::polygon_area_centroid(&poly);
    if area.abs() < 1e-9 {
        return Err(ModelError::new(field, "must enclose a non-zero area"));
    }
    if convex && !geometry::is_convex(&poly) {
        return Err(ModelError::new(field, "must be a convex polygon"));
    }
    geometry::make_ccw(&mut poly);
    Ok(poly)
}

fn sequence(field: &str, s: &SequenceSpec) -> Result<Sequence, ModelError> {
    if s.at.is_empty() {
        return Err(ModelError::new(format!("{field}.at"), "needs at least one point"));
    }
    if s.at.len() != s.value.len() {
        return Err(ModelError::new(
            format!("{field}.value"),
            format!("must have as many entries as `at` ({}), got {}", s.at.len(), s.value.len()),
        ));
    }
    for (i, (&a, &v)) in s.at.iter().zip(&s.value).enumerate() {
        finite(&format!("{field}.at[{i}]"), a)?;
        finite(&format!("{field}.value[{i}]"), v)?;
        if i > 0 && a <= s.at[i - 1] {
            return Err(ModelError::new(
                format!("{field}.at[{i}]"),
                format!("must be strictly increasing, got {a} after {}", s.at[i - 1]),
            ));
        }
    }
    Ok(Sequence::new(s.at.clone(), s.value.clone()))
}

fn partner_ok(field: &str, p: Partner, vehicle: usize, n_veh: usize, n_obs: usize) -> Result<(), ModelError> {
    match p {
        Partner::Vehicle(j) if j >= n_veh => Err(ModelError::new(
            field,
            format!("vehicle index must be < {n_veh}, got {j}"),
        )),
        Partner::Vehicle(j) if j == vehicle => {
            Err(ModelError::new(field, format!("a vehicle cannot collide with itself ({j})")))
        }
        Partner::Obstacle(j) if j >= n_obs => Err(ModelError::new(
            field,
            format!("obstacle index must be < {n_obs}, got {j}"),
        )),
        _ => Ok(()),
    }
}

impl Model {
    /// Validate a spec and build the model.
    pub fn new(spec: ScenarioSpec) -> Result<Model, ModelError> {
        Self::from_spec(&spec)
    }

    /// Validate a spec (borrowed) and build the model.
    pub fn from_spec(spec: &ScenarioSpec) -> Result<Model, ModelError> {
        if spec.vehicles.is_empty() {
            return Err(ModelError::new("vehicles", "needs at least one vehicle"));
        }
        let road = build_road(spec)?;
        let vehicles = spec
            .vehicles
            .iter()
            .enumerate()
            .map(|(i, v)| build_vehicle(&format!("vehicles[{i}]"), v, road.mu))
            .collect::<Result<Vec<_>, _>>()?;
        let obstacles = spec
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let poly = polygon(&format!("obstacles[{i}].polygon"), &o.polygon, true)?;
                let (_, centroid) = geometry::polygon_area_centroid(&poly);
                Ok(Obstacle {
                    name: o.name.clone(),
                    bounding_radius: geometry::bounding_radius(&poly, centroid),
                    polygon: poly,
                    centroid,
                })
            })
            .collect::<Result<Vec<_>, ModelError>>()?;

        let o = &spec.options;
        let options = Options {
            dt: in_range("options.dt", o.dt, 1e-5, 0.05)?,
            t_max: positive("options.t_max", o.t_max)?,
            record_interval: non_negative("options.record_interval", o.record_interval)?,
            rest_speed: positive("options.rest_speed", o.rest_speed)?,
            rest_yaw_rate: positive("options.rest_yaw_rate", o.rest_yaw_rate)?,
            record: o.record,
        };
        // bounded work: the step count and the recorded samples are capped, so every run's
        // cost is known from its spec before it starts
        let steps = options.t_max / options.dt;
        if steps > MAX_STEPS {
            return Err(ModelError::new(
                "options.t_max",
                format!("t_max / dt must be <= {MAX_STEPS:e} steps, got {steps:e} (t_max = {} s, dt = {} s)", options.t_max, options.dt),
            ));
        }
        let samples = options.recorded_samples();
        if options.record && samples > MAX_RECORDED_SAMPLES {
            return Err(ModelError::new(
                "options.record_interval",
                format!(
                    "t_max / max(record_interval, dt) must be <= {MAX_RECORDED_SAMPLES:e} recorded samples, got {samples:e} (record_interval = {} s)",
                    options.record_interval
                ),
            ));
        }

        let c = &spec.contact;
        let contact = ContactOptions {
            enabled: c.enabled,
            penetration_time: in_range("contact.penetration_time", c.penetration_time, 0.0, 0.5)?,
            restitution: in_range("contact.restitution", c.restitution, 0.0, 1.0)?,
            friction: in_range("contact.friction", c.friction, 0.0, 5.0)?,
            impulse_ratio: match c.impulse_ratio {
                Some(f) => Some(in_range("contact.impulse_ratio", f, 0.0, 1.0)?),
                None => None,
            },
            point_offset: Vec2::new(
                finite("contact.point_offset[0]", c.point_offset[0])?,
                finite("contact.point_offset[1]", c.point_offset[1])?,
            ),
            plane_tangent: match c.plane_angle {
                Some(a) => Some(Vec2::from_angle(finite("contact.plane_angle", a)?)),
                None => None,
            },
            secondary_point: c.secondary_point,
            sustained: c.sustained,
        };

        let mut impacts = Vec::with_capacity(spec.impacts.len());
        for (i, im) in spec.impacts.iter().enumerate() {
            let f = format!("impacts[{i}]");
            if im.vehicle >= vehicles.len() {
                return Err(ModelError::new(
                    format!("{f}.vehicle"),
                    format!("vehicle index must be < {}, got {}", vehicles.len(), im.vehicle),
                ));
            }
            partner_ok(&format!("{f}.partner"), im.partner, im.vehicle, vehicles.len(), obstacles.len())?;
            impacts.push(ExplicitImpact {
                vehicle: im.vehicle,
                partner: im.partner,
                time: in_range(&format!("{f}.time"), im.time, 0.0, options.t_max)?,
                point: Vec2::new(
                    finite(&format!("{f}.point[0]"), im.point[0])?,
                    finite(&format!("{f}.point[1]"), im.point[1])?,
                ),
                plane_tangent: Vec2::from_angle(finite(&format!("{f}.plane_angle"), im.plane_angle)?),
                restitution: in_range(&format!("{f}.restitution"), im.restitution, 0.0, 1.0)?,
                friction: in_range(&format!("{f}.friction"), im.friction, 0.0, 5.0)?,
                impulse_ratio: match im.impulse_ratio {
                    Some(r) => Some(in_range(&format!("{f}.impulse_ratio"), r, 0.0, 1.0)?),
                    None => None,
                },
                model: impact_model(&f, im)?,
            });
        }
        // stable sort keeps the given order for equal times
        impacts.sort_by(|a, b| a.time.total_cmp(&b.time));

        let terrain = match &spec.terrain {
            Some(t) => Terrain::from_spec("terrain", t)?,
            None => Terrain::road_plane(road.gravity_w, road.grade_cos),
        };
        Ok(Model {
            any_3d: vehicles.iter().any(|v| v.body3d.is_some()),
            vehicles,
            obstacles,
            road,
            impacts,
            contact,
            options,
            terrain,
        })
    }
}

/// The model of explicit impact `im` (field path `f`): the impulse laws, or the stiffness
/// model with its parameters checked.
fn impact_model(f: &str, im: &ImpactSpec) -> Result<ImpactModel, ModelError> {
    match (im.model, &im.stiffness) {
        (ImpactModelKind::KudlichSlibar, None) => Ok(ImpactModel::Impulse),
        (ImpactModelKind::KudlichSlibar, Some(_)) => Err(ModelError::new(
            format!("{f}.stiffness"),
            "is only used with \"model\": \"stiffness\"",
        )),
        (ImpactModelKind::Stiffness, None) => Err(ModelError::new(
            format!("{f}.stiffness"),
            "is required with \"model\": \"stiffness\"",
        )),
        (ImpactModelKind::Stiffness, Some(st)) => {
            if im.impulse_ratio.is_some() {
                return Err(ModelError::new(
                    format!("{f}.impulse_ratio"),
                    "is not used by \"model\": \"stiffness\" (it takes `friction`); remove it",
                ));
            }
            stiffness_model(&format!("{f}.stiffness"), st, im.partner).map(ImpactModel::Stiffness)
        }
    }
}

/// Validate a stiffness block (field path `f`) against the impact's partner.
fn stiffness_model(f: &str, st: &StiffnessSpec, partner: Partner) -> Result<StiffnessModel, ModelError> {
    let width_m = positive(&format!("{f}.width"), st.width)?;
    if !(1..=MAX_STATIONS).contains(&st.stations) {
        return Err(ModelError::new(
            format!("{f}.stations"),
            format!("must be in [1, {MAX_STATIONS}], got {}", st.stations),
        ));
    }
    let substep_s = positive(&format!("{f}.substep"), st.substep)?;
    if substep_s > MAX_SUBSTEP_S {
        return Err(ModelError::new(
            format!("{f}.substep"),
            format!("must be <= {MAX_SUBSTEP_S} s, got {substep_s}"),
        ));
    }
    if substep_s < MIN_SUBSTEP_S {
        return Err(ModelError::new(
            format!("{f}.substep"),
            format!(
                "must be >= {MIN_SUBSTEP_S:e} s (at most 1e6 sub-steps over the {MAX_CONTACT_DURATION_S} s contact cap), got {substep_s:e}"
            ),
        ));
    }
    let (needed, what) = match partner {
        Partner::Vehicle(_) => (2, "2 entries (body 1's face, body 2's face) for a vehicle partner"),
        Partner::Obstacle(_) => (1, "1 entry (body 1's face; the obstacle is rigid) for an obstacle partner"),
    };
    if st.faces.len() != needed {
        return Err(ModelError::new(format!("{f}.faces"), format!("needs {what}, got {}", st.faces.len())));
    }
    let faces = st
        .faces
        .iter()
        .enumerate()
        .map(|(k, face)| {
            Ok(CrushFace {
                a_n_per_m: non_negative(&format!("{f}.faces[{k}].a"), face.a)?,
                b_n_per_m2: positive(&format!("{f}.faces[{k}].b"), face.b)?,
            })
        })
        .collect::<Result<Vec<_>, ModelError>>()?;
    Ok(StiffnessModel {
        width_m,
        stations: st.stations,
        substep_s,
        face1: faces[0],
        face2: faces.get(1).copied(),
    })
}

fn build_road(spec: &ScenarioSpec) -> Result<Road, ModelError> {
    let r = &spec.road;
    let mu = in_range("road.mu", r.mu, 0.01, 3.0)?;
    let mut zones = Vec::with_capacity(r.friction_zones.len());
    for (i, z) in r.friction_zones.iter().enumerate() {
        let f = format!("road.friction_zones[{i}]");
        let poly = polygon(&format!("{f}.polygon"), &z.polygon, false)?;
        let mut bounds = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
        for p in &poly {
            bounds = [bounds[0].min(p.x), bounds[1].min(p.y), bounds[2].max(p.x), bounds[3].max(p.y)];
        }
        zones.push(FrictionZone {
            name: z.name.clone(),
            polygon: poly,
            bounds,
            mu: in_range(&format!("{f}.mu"), z.mu, 0.01, 3.0)?,
        });
    }
    let (grade_cos, gravity_w) = match &r.grade {
        None => (1.0, Vec2::ZERO),
        Some(g) => {
            let angle = in_range("road.grade.angle", g.angle, -std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_4)?;
            let dir = Vec2::from_angle(finite("road.grade.downhill_direction", g.downhill_direction)?);
            // in-plane gravity: g sinθ along the downhill direction
            (angle.cos(), dir * (G * angle.sin()))
        }
    };
    Ok(Road {
        mu,
        zones,
        grade_cos,
        gravity_w,
    })
}

fn build_vehicle(f: &str, v: &VehicleSpec, road_mu: f64) -> Result<Vehicle, ModelError> {
    let mass = in_range(&format!("{f}.mass"), v.mass, 1.0, 1.0e5)?;
    let wheelbase = in_range(&format!("{f}.wheelbase"), v.wheelbase, 0.3, 20.0)?;
    let a = positive(&format!("{f}.cg_to_front_axle"), v.cg_to_front_axle)?;
    if a >= wheelbase {
        return Err(ModelError::new(
            format!("{f}.cg_to_front_axle"),
            format!("must be < wheelbase ({wheelbase}), got {a}"),
        ));
    }
    let b = wheelbase - a;
    let track_front = in_range(&format!("{f}.track_front"), v.track_front, 0.3, 5.0)?;
    let track_rear = in_range(&format!("{f}.track_rear"), v.track_rear, 0.3, 5.0)?;
    let cg_height = in_range(&format!("{f}.cg_height"), v.cg_height, 0.0, 5.0)?;

    // yaw inertia: given, or I_z ≈ m·a·b (dynamic index 1; docs/methods.md §2.6, an estimate)
    let (yaw_inertia, yaw_inertia_estimated) = match v.yaw_inertia {
        Some(iz) => (positive(&format!("{f}.yaw_inertia"), iz)?, false),
        None => (mass * a * b, true),
    };

    let outline_b = match &v.outline {
        OutlineSpec::Rectangle {
            length,
            width,
            front_overhang,
        } => {
            let length = positive(&format!("{f}.outline.rectangle.length"), *length)?;
            let width = positive(&format!("{f}.outline.rectangle.width"), *width)?;
            let overhang = non_negative(&format!("{f}.outline.rectangle.front_overhang"), *front_overhang)?;
            if overhang + wheelbase > length {
                return Err(ModelError::new(
                    format!("{f}.outline.rectangle.length"),
                    format!("must be >= front_overhang + wheelbase ({}), got {length}", overhang + wheelbase),
                ));
            }
            let front = a + overhang;
            let rear = front - length;
            let hw = 0.5 * width;
            vec![
                Vec2::new(front, -hw),
                Vec2::new(front, hw),
                Vec2::new(rear, hw),
                Vec2::new(rear, -hw),
            ]
        }
        OutlineSpec::Polygon(pts) => polygon(&format!("{f}.outline.polygon"), pts, true)?,
    };
    // the outline must contain the CG (contact geometry assumes it)
    if !geometry::point_in_polygon(Vec2::ZERO, &outline_b) {
        return Err(ModelError::new(format!("{f}.outline"), "must contain the CG (body origin)"));
    }
    let bounding_radius = geometry::bounding_radius(&outline_b, Vec2::ZERO);

    // tires: one entry for all wheels, one per axle, or four
    let (tires, tire_index): (Vec<_>, [usize; 4]) = match v.tires.len() {
        1 => (vec![v.tires[0].clone(); 4], [0; 4]),
        2 => (
            vec![v.tires[0].clone(), v.tires[0].clone(), v.tires[1].clone(), v.tires[1].clone()],
            [0, 0, 1, 1],
        ),
        4 => (v.tires.clone(), [0, 1, 2, 3]),
        n => {
            return Err(ModelError::new(format!("{f}.tires"), format!("needs 1, 2 or 4 entries, got {n}")));
        }
    };
    let driven = match v.driven_axle {
        DrivenAxle::Front => [true, true, false, false],
        DrivenAxle::Rear => [false, false, true, true],
        DrivenAxle::All => [true; 4],
    };
    let positions = [
        Vec2::new(a, 0.5 * track_front),
        Vec2::new(a, -0.5 * track_front),
        Vec2::new(-b, 0.5 * track_rear),
        Vec2::new(-b, -0.5 * track_rear),
    ];
    let static_axle_load = [mass * G * b / wheelbase * 0.5, mass * G * a / wheelbase * 0.5];
    let mut wheels = Vec::with_capacity(4);
    for (i, t) in tires.iter().enumerate() {
        let tf = format!("{f}.tires[{}]", tire_index[i]);
        let friction_scale = in_range(&format!("{tf}.friction_scale"), t.friction_scale, 0.0, 3.0)?;
        let alpha_max = match (t.alpha_max, t.cornering_stiffness) {
            (Some(_), Some(_)) => {
                return Err(ModelError::new(tf, "give alpha_max or cornering_stiffness, not both"));
            }
            (Some(am), None) => in_range(&format!("{tf}.alpha_max"), am, 1e-3, 1.0)?,
            (None, Some(c)) => {
                let c = positive(&format!("{tf}.cornering_stiffness"), c)?;
                // C = μ F_z,static / α_max  ⇒  α_max = μ F_z,static / C
                let am = road_mu * friction_scale.max(1e-6) * static_axle_load[i / 2] / c;
                in_range(&format!("{tf}.cornering_stiffness"), am, 1e-3, 1.0).map_err(|_| {
                    ModelError::new(
                        format!("{tf}.cornering_stiffness"),
                        format!("gives alpha_max = {am:.4} rad, outside [0.001, 1]; got {c}"),
                    )
                })?
            }
            (None, None) => DEFAULT_ALPHA_MAX,
        };
        let tire = match (t.model, &t.tmeasy) {
            (TireModelKind::Linear, None) => TireModel::Linear,
            (TireModelKind::Linear, Some(_)) => {
                return Err(ModelError::new(format!("{tf}.tmeasy"), "is only used with model: tmeasy"));
            }
            (TireModelKind::Tmeasy, None) => {
                return Err(ModelError::new(format!("{tf}.tmeasy"), "is required with model: tmeasy"));
            }
            (TireModelKind::Tmeasy, Some(p)) => {
                if t.alpha_max.is_some() || t.cornering_stiffness.is_some() {
                    return Err(ModelError::new(
                        tf,
                        "alpha_max and cornering_stiffness belong to the linear tire, not to model: tmeasy",
                    ));
                }
                TireModel::TmEasy(Box::new(TmEasy::from_spec(&format!("{tf}.tmeasy"), p)?))
            }
        };
        wheels.push(Wheel {
            position_b: positions[i],
            steered: i < 2,
            driven: driven[i],
            alpha_max,
            friction_scale,
            tire,
        });
    }
    let wheels: [Wheel; 4] = wheels.try_into().expect("four wheels built above");

    let roll_front_share = match v.roll_moment_front_share {
        Some(s) => in_range(&format!("{f}.roll_moment_front_share"), s, 0.0, 1.0)?,
        None => b / wheelbase,
    };
    let crush_stiffness = match v.crush_stiffness {
        Some(k) => positive(&format!("{f}.crush_stiffness"), k)?,
        None => mass,
    };

    // initial state
    let init = &v.initial;
    let fi = format!("{f}.initial");
    let x = finite(&format!("{fi}.x"), init.x)?;
    let y = finite(&format!("{fi}.y"), init.y)?;
    let heading = finite(&format!("{fi}.heading"), init.heading)?;
    let speed = in_range(&format!("{fi}.speed"), init.speed, 0.0, 150.0)?;
    let course = match init.course {
        Some(c) => finite(&format!("{fi}.course"), c)?,
        None => heading,
    };
    let yaw_rate = in_range(&format!("{fi}.yaw_rate"), init.yaw_rate, -20.0, 20.0)?;

    // steering geometry
    let fs = format!("{f}.steering");
    let steering = Steering {
        ackermann: in_range(&format!("{fs}.ackermann"), v.steering.ackermann, 0.0, 1.0)?,
        ..Steering::parallel(wheelbase, track_front)
    };
    let steer_map = match &v.steering.map {
        None => None,
        Some(m) => {
            if v.steer_ratio.is_some() {
                return Err(ModelError::new(
                    format!("{fs}.map"),
                    "give steer_ratio or steering.map for the steering wheel, not both",
                ));
            }
            let table = sequence(
                &format!("{fs}.map"),
                &SequenceSpec {
                    at: m.steering_wheel.clone(),
                    value: m.road_wheel.clone(),
                },
            )
            .map_err(|e| ModelError::new(e.field.replace(".map.at", ".map.steering_wheel").replace(".map.value", ".map.road_wheel"), e.message))?;
            table.check_abs_max(&format!("{fs}.map.road_wheel"), 1.0)?;
            Some(SteeringMap::new(table))
        }
    };

    // the 3D model
    let body3d = match (v.model, &v.body3d) {
        (VehicleModelKind::Planar, Some(_)) => {
            return Err(ModelError::new(format!("{f}.body3d"), "is only used with model: 3d"));
        }
        (VehicleModelKind::Planar, None) => None,
        (VehicleModelKind::ThreeD, spec3d) => {
            let chassis = Chassis {
                mass,
                yaw_inertia,
                a,
                b,
                cg_height,
                wheels_b: positions,
                outline_b: &outline_b,
            };
            Some(Box::new(Body3d::new(f, &chassis, &spec3d.clone().unwrap_or_default())?))
        }
    };

    // inputs
    let inp = &v.inputs;
    let fin = format!("{f}.inputs");
    let steer = match (&inp.steer, &inp.steering_wheel) {
        (Some(_), Some(_)) => {
            return Err(ModelError::new(fin, "give steer or steering_wheel, not both"));
        }
        (Some(s), None) => Some(sequence(&format!("{fin}.steer"), s)?),
        // the table maps the steering-wheel angle each step
        (None, Some(s)) if steer_map.is_some() => Some(sequence(&format!("{fin}.steering_wheel"), s)?),
        (None, Some(s)) => {
            let ratio = match v.steer_ratio {
                Some(r) => in_range(&format!("{f}.steer_ratio"), r, 1.0, 50.0)?,
                None => {
                    return Err(ModelError::new(
                        format!("{f}.steer_ratio"),
                        "is required when inputs.steering_wheel is given (or give steering.map)",
                    ));
                }
            };
            // road-wheel angle δ = δ_sw / steer ratio
            let seq = sequence(&format!("{fin}.steering_wheel"), s)?;
            Some(seq.scaled(1.0 / ratio))
        }
        (None, None) => None,
    };
    // a steering-wheel sequence through a table: the table bounds δ
    let steer_map = if inp.steering_wheel.is_some() { steer_map } else { None };
    if let Some(s) = &steer {
        if steer_map.is_none() {
            s.check_abs_max(&format!("{fin}.steer"), 1.0)?;
        }
    }
    let brake = match inp.brake.len() {
        0 => [None, None, None, None],
        1 => {
            let s = sequence(&format!("{fin}.brake[0]"), &inp.brake[0])?;
            [Some(s.clone()), Some(s.clone()), Some(s.clone()), Some(s)]
        }
        4 => {
            let mut out: [Option<Sequence>; 4] = [None, None, None, None];
            for (i, s) in inp.brake.iter().enumerate() {
                out[i] = Some(sequence(&format!("{fin}.brake[{i}]"), s)?);
            }
            out
        }
        n => {
            return Err(ModelError::new(format!("{fin}.brake"), format!("needs 0, 1 or 4 sequences, got {n}")));
        }
    };
    let drive_force = match &inp.drive_force {
        Some(s) => Some(sequence(&format!("{fin}.drive_force"), s)?),
        None => None,
    };
    let follow_speed = match &inp.follow_speed {
        None => None,
        Some(fs) => {
            let ff = format!("{fin}.follow_speed");
            let target = sequence(&format!("{ff}.target"), &fs.target)?;
            for (i, &v) in fs.target.value.iter().enumerate() {
                in_range(&format!("{ff}.target.value[{i}]"), v, 0.0, 150.0)?;
            }
            Some(SpeedFollower {
                target,
                time_constant_s: in_range(&format!("{ff}.time_constant"), fs.time_constant, 0.01, 60.0)?,
                max_drive_force_n: match fs.max_drive_force {
                    Some(f) => positive(&format!("{ff}.max_drive_force"), f)?,
                    None => f64::INFINITY,
                },
            })
        }
    };

    Ok(Vehicle {
        name: v.name.clone(),
        mass,
        yaw_inertia,
        yaw_inertia_estimated,
        a,
        b,
        track_front,
        track_rear,
        cg_height,
        outline_b,
        bounding_radius,
        has_wheel_spin: wheels.iter().any(|w| matches!(w.tire, TireModel::TmEasy(_))),
        wheels,
        steering,
        rolling_resistance: in_range(&format!("{f}.rolling_resistance"), v.rolling_resistance, 0.0, 0.5)?,
        roll_front_share,
        brake_model: v.brake_model,
        abs_min_fraction: in_range(&format!("{f}.abs_min_fraction"), v.abs_min_fraction, 0.0, 1.0)?,
        crush_stiffness,
        initial_position_w: Vec2::new(x, y),
        initial_heading: heading,
        initial_velocity_w: Vec2::from_angle(course) * speed,
        initial_yaw_rate: yaw_rate,
        inputs: VehicleInputs {
            over: inp.over,
            steer,
            steer_map,
            brake,
            abs: inp.abs,
            drive_force,
            follow_speed,
        },
        body3d,
    })
}

