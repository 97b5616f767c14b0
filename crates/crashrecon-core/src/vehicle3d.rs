//! The 3D vehicle model (`model: 3d`): a 6-DOF sprung body on four massless suspension
//! corners on the terrain, with body–ground contact for rollover. Design and what it leaves
//! out: `docs/vehicle-3d.md`.
//!
//! **Body.** `body3d::RigidBody` (world position, unit quaternion body → world, world
//! velocity, world angular momentum), principal inertia diag(I_x, I_y, I_z) about the CG.
//! Gravity (0, 0, −g) in the world frame; the road's grade enters through the terrain plane.
//!
//! **Corners** (FL, FR, RL, RR). Each corner acts on the body at a body-fixed point
//! q_i = (x_i, y_i, h_rc − h) above the wheel's contact patch at the axle's roll-centre
//! height h_rc (static ride; h is the CG height of the vehicle record). The corner is a
//! spring of rate k_s (the wheel rate) in series with the tire's vertical rate k_t,
//!   k = k_s k_t / (k_s + k_t),
//! of free length L_i = h_rc + d0_i, where d0_i = F0_i / k is the static deflection under the
//! static load F0 = m g b / 2L (front), m g a / 2L (rear). At the world point
//! q = X + R q_i, with the terrain height h_T and unit normal n below it, the deflection is
//! d = L_i − (q_z − h_T) n_z (the free length minus q's height above the tangent plane) and
//! its rate ḋ = −v_q·n (v_q = V + ω × (q − X)). The spring's share of the deflection is
//! s = d k / k_s (its travel from the static position s − s0 is reported). The normal load
//!   N = max(0, k d + c ṡ + k_bump max(0, s − s0 − travel) + k_arb (s − s_other))
//! (lift-off: N = 0 when the corner would pull). The corner has no mass (no wheel hop) and
//! no kinematics beyond its roll centre (no camber, no track change): all its forces act at
//! q, so the lateral tire forces reach the body at the roll-centre height and the roll
//! axis passes through the roll centres. Steady roll of this model is the textbook
//!   φ = m a_y h′ / (K_φ − m g h′),  K_φ = Σ_axles (k t²/2 + k_arb (k/k_s)² t²),
//! h′ = h − h_rc the CG height above the roll axis, checked in `tests/vehicle3d.rs`.
//!
//! **Tires.** The planar model's tire models (`tire/`) in the terrain's tangent plane at p:
//! the wheel direction R (cos δ, sin δ, 0) projected on the plane is e_l, e_s = n × e_l,
//! the velocity of q (the roll centre moves with the patch) gives v_l = v_q·e_l and
//! v_s = v_q·e_s, and the corner force F_l e_l + F_s e_s + N n acts at q.
//!
//! **Body–ground contact.** The body is the box of the outline's bounds × [ground
//! clearance, body height] (heights at static ride); its 8 corners and the midpoints of its
//! 4 long edges are checked against the terrain. A point at depth d > 0 gets
//! N = max(0, k_b d + c_b ḋ) with k_b = m g / (4 · 0.02 m) (four points carry the weight at
//! 2 cm) and c_b critical for a quarter of the mass, and regularised Coulomb friction
//! −μ_body N v_t / max(|v_t|, 0.1 m/s).
//!
//! **Integration.** `RigidBody::step`, semi-implicit Euler (velocities, then positions with
//! the new velocities; the rotation by the exponential map with the new angular momentum).
//!
//! **Footprint.** After each step the planar state (x, y, ψ, V_x, V_y, r) is set from the
//! body, so contact detection, impulses, rest poses and outputs work on the footprint as for
//! the planar model. An impulse changes the footprint's velocities; [`apply_footprint_impulses`]
//! carries the change to the body: ΔV = (ΔV_x, ΔV_y, 0) and a world angular-momentum change
//! about the vertical that gives the footprint's yaw-rate change (the impulse has no
//! vertical component, and its moment arms are taken in the ground plane).
//!
//! Estimates where the vehicle record has no value (each labelled in the case-file docs):
//! - roll and pitch inertia: I_x = 0.239 I_z, I_y = 0.901 I_z, the ratios of the Chrono /
//!   LFDM Sedan (`../shared/peers/lfdm/wheeled_vehicle_models/24dof/data/json/Sedan/vehicle.json`:
//!   jx 296.9, jy 1119.5, jz 1242.3 kg·m²);
//! - the ride rate from a ride frequency of 1.2 Hz per corner and a damping ratio of 0.3,
//!   inside the 1–1.5 Hz and 0.2–0.4 that Gillespie (Fundamentals of Vehicle Dynamics, SAE
//!   1992, ch. 5) gives for passenger cars;
//! - the tire's vertical rate 411 kN/m (the LFDM Sedan's `kt`, `tmeasy.json`);
//! - bump travel 0.08 m, bump-stop rate 10 k_s, body height 1.45 m, ground clearance
//!   0.15 m, body friction 0.5: assumptions, to be set from the vehicle and the scene.

use crate::body3d::{MassProperties, Quat, RigidBody, Vec3};
use crate::error::ModelError;
use crate::geometry::Vec2;
use crate::model::{Model, Vehicle};
use crate::spec::{AxleSuspensionSpec, Body3dSpec};
use crate::state::VehicleState;
use crate::step::{self, VehicleWork};
use crate::terrain::Terrain;
use crate::tire::tmeasy;
use crate::tire::{TireForce, TireModel};
use crate::G;

/// I_x / I_z of the estimate (the LFDM Sedan: 296.868 / 1242.33).
pub const ROLL_INERTIA_SHARE: f64 = 296.868 / 1242.33;
/// I_y / I_z of the estimate (the LFDM Sedan: 1119.47 / 1242.33).
pub const PITCH_INERTIA_SHARE: f64 = 1119.47 / 1242.33;
/// Ride frequency of the estimated suspension, Hz (Gillespie 1992: 1–1.5 Hz).
pub const DEFAULT_RIDE_FREQUENCY_HZ: f64 = 1.2;
/// Damping ratio of the estimated suspension (Gillespie 1992: 0.2–0.4).
pub const DEFAULT_DAMPING_RATIO: f64 = 0.3;
/// Tire vertical rate, N/m (LFDM Sedan `kt`).
pub const DEFAULT_TIRE_RATE: f64 = 411_121.0;
/// Spring travel from static to the bump stop, m (assumption).
pub const DEFAULT_BUMP_TRAVEL: f64 = 0.08;
/// Bump-stop rate as a multiple of the spring rate (assumption).
pub const BUMP_RATE_FACTOR: f64 = 10.0;
/// Roof height at static ride, m (assumption).
pub const DEFAULT_BODY_HEIGHT: f64 = 1.45;
/// Underbody height at static ride, m (assumption).
pub const DEFAULT_GROUND_CLEARANCE: f64 = 0.15;
/// Friction of the body sliding on the ground (assumption).
pub const DEFAULT_BODY_FRICTION: f64 = 0.5;
/// Depth at which four body points carry the weight, m.
pub const BODY_CONTACT_SINK: f64 = 0.02;
/// Slip speed below which body friction is proportional to the slip, m/s.
pub const BODY_SLIP_VELOCITY: f64 = 0.1;
/// A 3D vehicle comes to rest only when its acceleration is below this as well as its
/// speeds below the rest thresholds (so that it does not stop at the top of a bounce), m/s².
pub const REST_ACCELERATION: f64 = 0.5;
/// The same for the angular acceleration, rad/s².
pub const REST_ANGULAR_ACCELERATION: f64 = 0.5;

/// One suspension corner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corner {
    /// Body-fixed point where the corner acts: above the wheel's contact patch at the
    /// roll-centre height (static ride), m.
    pub point_b: Vec3,
    /// Height of that point above the ground at which the corner's deflection is zero
    /// (roll-centre height + static deflection), m.
    pub free_length: f64,
    /// Spring (wheel) rate k_s, N/m.
    pub spring_rate: f64,
    /// Series rate k = k_s k_t / (k_s + k_t), N/m.
    pub rate: f64,
    /// Damping c, N·s/m.
    pub damping: f64,
    /// Static spring compression s0, m.
    pub static_compression: f64,
    /// Spring travel to the bump stop, m.
    pub bump_travel: f64,
    /// Bump-stop rate, N/m.
    pub bump_rate: f64,
    /// Static load F0, N.
    pub static_load: f64,
}

/// The fixed 3D properties of one vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Body3d {
    /// Mass and principal inertia.
    pub mass: MassProperties,
    /// CG height at static ride, m.
    pub cg_height: f64,
    /// FL, FR, RL, RR.
    pub corners: [Corner; 4],
    /// Anti-roll bar rate per axle (front, rear), N/m.
    pub anti_roll_rate: [f64; 2],
    /// Body box points checked against the ground, body frame, m.
    pub body_points_b: [Vec3; 12],
    /// Body point rate, N/m.
    pub body_rate: f64,
    /// Body point damping, N·s/m.
    pub body_damping: f64,
    /// Body friction coefficient.
    pub body_friction: f64,
}

/// The changing 3D state of one vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body3dState {
    /// The rigid body.
    pub body: RigidBody,
    /// World acceleration of the CG in the last step, m/s².
    pub accel_w: Vec3,
    /// Magnitude of the change of the angular velocity in the last step over dt, rad/s².
    pub angular_accel: f64,
}

/// Per-step derived 3D values of one vehicle.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Work3d {
    /// Sum of corner, tire and body-contact forces, world, N (gravity excluded).
    pub force_w: Vec3,
    /// Their moment about the CG, world, N·m.
    pub torque_w: Vec3,
    /// Corner force points q (above the patches at the roll centres), world, m.
    pub point_w: [Vec3; 4],
    /// Terrain normals at the corners.
    pub normal_w: [Vec3; 4],
    /// Contact-point velocities, world, m/s.
    pub point_velocity_w: [Vec3; 4],
    /// Spring travel from the static position (+ compression), m.
    pub travel: [f64; 4],
    /// Total normal load of body points on the ground, N.
    pub body_load: f64,
    /// Each wheel's direction in the terrain's tangent plane (zero where undefined).
    pub wheel_dir_w: [Vec3; 4],
    /// World angular velocity of the state these values were computed from, rad/s.
    pub omega_w: Vec3,
}

fn positive(field: &str, v: f64) -> Result<f64, ModelError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ModelError::new(field, format!("must be > 0, got {v}")))
    }
}

fn non_negative(field: &str, v: f64) -> Result<f64, ModelError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(ModelError::new(field, format!("must be >= 0, got {v}")))
    }
}

/// Geometry of the vehicle the 3D model needs from the planar record.
pub struct Chassis<'a> {
    /// Mass, kg.
    pub mass: f64,
    /// Yaw inertia, kg·m².
    pub yaw_inertia: f64,
    /// CG → front axle, m.
    pub a: f64,
    /// CG → rear axle, m.
    pub b: f64,
    /// CG height, m.
    pub cg_height: f64,
    /// Wheel positions, body frame (FL, FR, RL, RR), m.
    pub wheels_b: [Vec2; 4],
    /// Outline, body frame.
    pub outline_b: &'a [Vec2],
}

impl Body3d {
    /// Validate the 3D parameters of vehicle `f` and fill in the estimates.
    pub fn new(f: &str, c: &Chassis<'_>, spec: &Body3dSpec) -> Result<Body3d, ModelError> {
        let m = c.mass;
        if c.cg_height <= 0.0 {
            return Err(ModelError::new(format!("{f}.cg_height"), format!("must be > 0 for the 3D model, got {}", c.cg_height)));
        }
        let iz = c.yaw_inertia;
        let ix = match spec.roll_inertia {
            Some(v) => positive(&format!("{f}.body3d.roll_inertia"), v)?,
            None => ROLL_INERTIA_SHARE * iz,
        };
        let iy = match spec.pitch_inertia {
            Some(v) => positive(&format!("{f}.body3d.pitch_inertia"), v)?,
            None => PITCH_INERTIA_SHARE * iz,
        };
        let l = c.a + c.b;
        let static_load = [c.b, c.b, c.a, c.a].map(|x| 0.5 * m * G * x / l);
        let axles = [("front", &spec.front), ("rear", &spec.rear)];
        let mut corners = [Corner {
            point_b: Vec3::ZERO,
            free_length: 0.0,
            spring_rate: 0.0,
            rate: 0.0,
            damping: 0.0,
            static_compression: 0.0,
            bump_travel: 0.0,
            bump_rate: 0.0,
            static_load: 0.0,
        }; 4];
        let mut anti_roll_rate = [0.0; 2];
        for (axle, (name, s)) in axles.iter().enumerate() {
            let field = |x: &str| format!("{f}.body3d.{name}.{x}");
            let corner_mass = static_load[2 * axle] / G;
            let (ks, kt, c_damp) = corner_rates(&field, s, corner_mass)?;
            let bump_travel = match s.bump_travel {
                Some(v) => positive(&field("bump_travel"), v)?,
                None => DEFAULT_BUMP_TRAVEL,
            };
            let bump_rate = match s.bump_rate {
                Some(v) => non_negative(&field("bump_rate"), v)?,
                None => BUMP_RATE_FACTOR * ks,
            };
            anti_roll_rate[axle] = non_negative(&field("anti_roll_rate"), s.anti_roll_rate)?;
            let roll_centre = non_negative(&field("roll_centre_height"), s.roll_centre_height)?;
            if roll_centre >= c.cg_height {
                return Err(ModelError::new(
                    field("roll_centre_height"),
                    format!("must be below the CG height ({}), got {roll_centre}", c.cg_height),
                ));
            }
            for side in 0..2 {
                let k = 2 * axle + side;
                let rate = ks * kt / (ks + kt);
                let f0 = static_load[k];
                let w = c.wheels_b[k];
                corners[k] = Corner {
                    point_b: Vec3::new(w.x, w.y, roll_centre - c.cg_height),
                    free_length: roll_centre + f0 / rate,
                    spring_rate: ks,
                    rate,
                    damping: c_damp,
                    static_compression: f0 / ks,
                    bump_travel,
                    bump_rate,
                    static_load: f0,
                };
            }
        }
        let top = match spec.body_height {
            Some(v) => positive(&format!("{f}.body3d.body_height"), v)?,
            None => DEFAULT_BODY_HEIGHT.max(c.cg_height + 0.1),
        };
        let floor = match spec.ground_clearance {
            Some(v) => non_negative(&format!("{f}.body3d.ground_clearance"), v)?,
            None => DEFAULT_GROUND_CLEARANCE.min(0.5 * c.cg_height),
        };
        if !(floor < c.cg_height && c.cg_height < top) {
            return Err(ModelError::new(
                format!("{f}.body3d"),
                format!(
                    "the CG height ({}) must lie between the ground clearance ({floor}) and the body height ({top})",
                    c.cg_height
                ),
            ));
        }
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for p in c.outline_b {
            (x0, x1, y0, y1) = (x0.min(p.x), x1.max(p.x), y0.min(p.y), y1.max(p.y));
        }
        let (zb, zt) = (floor - c.cg_height, top - c.cg_height);
        let xm = 0.5 * (x0 + x1);
        let body_points_b = [
            Vec3::new(x0, y0, zb),
            Vec3::new(x1, y0, zb),
            Vec3::new(x1, y1, zb),
            Vec3::new(x0, y1, zb),
            Vec3::new(x0, y0, zt),
            Vec3::new(x1, y0, zt),
            Vec3::new(x1, y1, zt),
            Vec3::new(x0, y1, zt),
            Vec3::new(xm, y0, zb),
            Vec3::new(xm, y1, zb),
            Vec3::new(xm, y0, zt),
            Vec3::new(xm, y1, zt),
        ];
        let body_rate = m * G / (4.0 * BODY_CONTACT_SINK);
        let body_friction = match spec.body_friction {
            Some(v) => non_negative(&format!("{f}.body3d.body_friction"), v)?,
            None => DEFAULT_BODY_FRICTION,
        };
        Ok(Body3d {
            mass: MassProperties { mass: m, inertia_b: Vec3::new(ix, iy, iz) },
            cg_height: c.cg_height,
            corners,
            anti_roll_rate,
            body_points_b,
            body_rate,
            body_damping: 2.0 * (body_rate * 0.25 * m).sqrt(),
            body_friction,
        })
    }

    /// The body at t = 0 standing on the terrain at the planar initial state: CG above the
    /// initial (x, y) at the static ride height from the terrain's tangent plane, body z
    /// along the terrain normal,
    /// heading ψ about the vertical, the planar velocity turned into the tangent plane at
    /// its speed, the yaw rate about the vertical.
    pub fn initial_state(&self, terrain: &Terrain, position: Vec2, heading: f64, velocity: Vec2, yaw_rate: f64) -> Body3dState {
        let tp = terrain.at(position.x, position.y);
        let n = tp.normal;
        let z = Vec3::new(0.0, 0.0, 1.0);
        let yaw = Quat::from_axis_angle(z, heading);
        let axis = z.cross(n);
        let s = axis.norm();
        let tilt = if s < 1e-12 { Quat::IDENTITY } else { Quat::from_axis_angle(axis * (1.0 / s), s.atan2(n.z)) };
        let q = tilt.mul(yaw).normalized();
        // the CG above (x, y), at the ride height h from the terrain's tangent plane there
        let ground = Vec3::new(position.x, position.y, tp.height);
        let speed = velocity.norm();
        let mut v = Vec3::new(velocity.x, velocity.y, -(n.x * velocity.x + n.y * velocity.y) / n.z);
        if speed > 0.0 {
            v = v * (speed / v.norm());
        }
        let omega_b = q.unrotate(Vec3::new(0.0, 0.0, yaw_rate));
        Body3dState {
            body: RigidBody {
                position_w: ground + Vec3::new(0.0, 0.0, self.cg_height / n.z),
                orientation: q,
                velocity_w: v,
                momentum_w: q.rotate(omega_b.scale(self.mass.inertia_b)),
            },
            accel_w: Vec3::ZERO,
            angular_accel: 0.0,
        }
    }

    /// Corner loads of the current pose: fills the contact points, normals, velocities and
    /// travels of `w3` and returns the normal loads N (FL, FR, RL, RR).
    pub fn corner_loads(&self, s: &Body3dState, terrain: &Terrain, w3: &mut Work3d) -> [f64; 4] {
        let b = &s.body;
        let omega_w = self.angular_velocity_w(s);
        // kept for the body contact and the integration of this step (same state)
        w3.omega_w = omega_w;
        let mut spring = [0.0; 4];
        let mut spring_rate = [0.0; 4];
        let mut elastic = [0.0; 4];
        for (k, c) in self.corners.iter().enumerate() {
            let arm = b.orientation.rotate(c.point_b);
            let p = b.position_w + arm;
            let tp = terrain.at(p.x, p.y);
            let vp = b.velocity_w + omega_w.cross(arm);
            w3.point_w[k] = p;
            w3.normal_w[k] = tp.normal;
            w3.point_velocity_w[k] = vp;
            // deflection: free length minus the point's height above the tangent plane
            let d = c.free_length - (p.z - tp.height) * tp.normal.z;
            if d > 0.0 {
                let share = c.rate / c.spring_rate;
                spring[k] = d * share;
                spring_rate[k] = -vp.dot(tp.normal) * share;
                elastic[k] = c.rate * d + c.bump_rate * (spring[k] - c.static_compression - c.bump_travel).max(0.0);
            }
            w3.travel[k] = spring[k] - c.static_compression;
        }
        let mut load = [0.0; 4];
        for (k, c) in self.corners.iter().enumerate() {
            if spring[k] == 0.0 {
                continue;
            }
            // anti-roll bar: + on the more compressed side of the axle
            let other = k ^ 1;
            let arb = self.anti_roll_rate[k / 2] * (spring[k] - spring[other]);
            load[k] = (elastic[k] + c.damping * spring_rate[k] + arb).max(0.0);
        }
        load
    }

    /// Body–ground contact: adds the forces of the box points on the terrain to `w3` (after
    /// `corner_loads` of the same state, which leaves its angular velocity in `w3`).
    pub fn body_contact(&self, s: &Body3dState, terrain: &Terrain, w3: &mut Work3d) {
        let b = &s.body;
        let omega_w = w3.omega_w;
        w3.body_load = 0.0;
        // on the road plane n·p = 0 a point is clear of the ground where n·X + (Rᵀn)·q ≥ 0:
        // one dot product per point before any rotation
        let plane = match terrain {
            Terrain::Plane { normal } => Some((normal.dot(b.position_w), b.orientation.unrotate(*normal))),
            Terrain::Grid(_) => None,
        };
        for q in &self.body_points_b {
            if let Some((height, normal_b)) = plane {
                if height + normal_b.dot(*q) >= 0.0 {
                    continue;
                }
            }
            let arm = b.orientation.rotate(*q);
            let p = b.position_w + arm;
            let tp = terrain.at(p.x, p.y);
            let d = (tp.height - p.z) * tp.normal.z;
            if d <= 0.0 {
                continue;
            }
            let vp = b.velocity_w + omega_w.cross(arm);
            let vn = vp.dot(tp.normal);
            let load = (self.body_rate * d - self.body_damping * vn).max(0.0);
            let vt = vp - tp.normal * vn;
            let friction = vt * (-self.body_friction * load / vt.norm().max(BODY_SLIP_VELOCITY));
            let f = tp.normal * load + friction;
            w3.force_w += f;
            w3.torque_w += arm.cross(f);
            w3.body_load += load;
        }
    }

    /// Advance the body by dt under the forces of `w3` (computed from this state, whose
    /// angular velocity `w3.omega_w` holds) and gravity; returns the new world angular velocity.
    pub fn integrate(&self, s: &mut Body3dState, w3: &Work3d, dt: f64) -> Vec3 {
        let m = self.mass.mass;
        let force = w3.force_w + Vec3::new(0.0, 0.0, -m * G);
        s.body.step(&self.mass, force, w3.torque_w, dt);
        s.accel_w = force * (1.0 / m);
        let omega = self.angular_velocity_w(s);
        s.angular_accel = (omega - w3.omega_w).norm() / dt;
        omega
    }

    /// World angular velocity ω, rad/s.
    pub fn angular_velocity_w(&self, s: &Body3dState) -> Vec3 {
        s.body.orientation.rotate(s.body.angular_velocity_b(&self.mass))
    }

    /// The footprint (planar) pose and velocities of the body; the heading is unwrapped
    /// from `previous_heading`.
    pub fn footprint(&self, s: &Body3dState, previous_heading: f64) -> Footprint {
        self.footprint_with(s, previous_heading, self.angular_velocity_w(s))
    }

    /// `footprint` with the state's world angular velocity already known.
    fn footprint_with(&self, s: &Body3dState, previous_heading: f64, omega_w: Vec3) -> Footprint {
        let b = &s.body;
        let ex = b.orientation.rotate(Vec3::new(1.0, 0.0, 0.0));
        let yaw = ex.y.atan2(ex.x);
        let mut turn = (yaw - previous_heading) % std::f64::consts::TAU;
        if turn > std::f64::consts::PI {
            turn -= std::f64::consts::TAU;
        } else if turn < -std::f64::consts::PI {
            turn += std::f64::consts::TAU;
        }
        Footprint {
            position_w: Vec2::new(b.position_w.x, b.position_w.y),
            heading: previous_heading + turn,
            velocity_w: Vec2::new(b.velocity_w.x, b.velocity_w.y),
            yaw_rate: omega_w.z,
        }
    }

    /// Carry a change of the footprint's velocities (an impulse) to the body.
    pub fn apply_footprint_change(&self, s: &mut Body3dState, dv: Vec2, dr: f64) {
        let b = &mut s.body;
        b.velocity_w += Vec3::new(dv.x, dv.y, 0.0);
        if dr != 0.0 {
            // ΔL about the vertical such that Δω_z = dr: Δω_w = R I⁻¹ Rᵀ ΔL, so
            // ΔL_z = dr / (R I⁻¹ Rᵀ)_zz
            let zb = b.orientation.unrotate(Vec3::new(0.0, 0.0, 1.0));
            let i = self.mass.inertia_b;
            let m_zz = zb.x * zb.x / i.x + zb.y * zb.y / i.y + zb.z * zb.z / i.z;
            b.momentum_w += Vec3::new(0.0, 0.0, dr / m_zz);
        }
    }

    /// Roll φ, pitch θ (ISO 8855: roll + right side down, pitch + nose down) of the z-y-x
    /// angles, rad.
    pub fn roll_pitch(&self, s: &Body3dState) -> (f64, f64) {
        let q = s.body.orientation;
        let (w, x, y, z) = (q.w, q.v.x, q.v.y, q.v.z);
        let roll = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
        let pitch = (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin();
        (roll, pitch)
    }

    /// Mechanical energy: kinetic + gravitational (m g z) + the elastic energy of corners and
    /// body points in contact, J (for the energy tests; the anti-roll bar's energy
    /// ½ k_arb (s_l − s_r)² is included).
    pub fn energy(&self, s: &Body3dState, terrain: &Terrain) -> f64 {
        let b = &s.body;
        let mut e = b.kinetic_energy(&self.mass) + self.mass.mass * G * b.position_w.z;
        let mut spring = [0.0; 4];
        for (k, c) in self.corners.iter().enumerate() {
            let p = b.position_w + b.orientation.rotate(c.point_b);
            let tp = terrain.at(p.x, p.y);
            let d = (c.free_length - (p.z - tp.height) * tp.normal.z).max(0.0);
            spring[k] = d * c.rate / c.spring_rate;
            let over = (spring[k] - c.static_compression - c.bump_travel).max(0.0);
            // the bump stop's force k_b (s − s_b) over ds = (k / k_s) dd
            e += 0.5 * c.rate * d * d + 0.5 * c.bump_rate * over * over * c.spring_rate / c.rate;
        }
        for axle in 0..2 {
            let ds = spring[2 * axle] - spring[2 * axle + 1];
            e += 0.5 * self.anti_roll_rate[axle] * ds * ds;
        }
        for q in &self.body_points_b {
            let p = b.position_w + b.orientation.rotate(*q);
            let tp = terrain.at(p.x, p.y);
            let d = ((tp.height - p.z) * tp.normal.z).max(0.0);
            e += 0.5 * self.body_rate * d * d;
        }
        e
    }
}

/// Footprint pose and velocities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footprint {
    /// CG X, Y, m.
    pub position_w: Vec2,
    /// Heading (unwrapped), rad.
    pub heading: f64,
    /// CG velocity X, Y, m/s.
    pub velocity_w: Vec2,
    /// Yaw rate about the world vertical, rad/s.
    pub yaw_rate: f64,
}

/// Spring rate, tire rate and damping of one axle's corners: given, or estimated from the
/// ride frequency f and damping ratio ζ of the corner mass m_c: ride rate
/// k = m_c (2π f)², k_s = k k_t / (k_t − k), c = 2 ζ √(k m_c).
fn corner_rates(field: &dyn Fn(&str) -> String, s: &AxleSuspensionSpec, corner_mass: f64) -> Result<(f64, f64, f64), ModelError> {
    let kt = match s.tire_rate {
        Some(v) => positive(&field("tire_rate"), v)?,
        None => DEFAULT_TIRE_RATE,
    };
    let ride = corner_mass * (std::f64::consts::TAU * DEFAULT_RIDE_FREQUENCY_HZ).powi(2);
    let ks = match s.spring_rate {
        Some(v) => positive(&field("spring_rate"), v)?,
        None if ride < kt => ride * kt / (kt - ride),
        None => {
            return Err(ModelError::new(
                field("spring_rate"),
                format!("cannot be estimated: the tire rate {kt} N/m is below the ride rate {ride:.0} N/m; give it"),
            ))
        }
    };
    let c = match s.damping {
        Some(v) => non_negative(&field("damping"), v)?,
        None => 2.0 * DEFAULT_DAMPING_RATIO * (ks * kt / (ks + kt) * corner_mass).sqrt(),
    };
    Ok((ks, kt, c))
}

// ---- the 3D model's stages (called by `step.rs` for vehicles with `body3d`) ----------------

/// Wheel-loads stage: the corner loads of the current pose.
pub(crate) fn stage_wheel_loads(model: &Model, b3: &Body3d, vs: &VehicleState, w: &mut VehicleWork) {
    // a 3D vehicle always has a 3D state (`State::initial`); a hand-built state without one
    // (`Simulation::from_state`) leaves the loads at zero rather than panic
    let (Some(s3), Some(w3)) = (vs.body3d.as_ref(), w.w3.as_deref_mut()) else {
        return;
    };
    let loads = b3.corner_loads(s3, &model.terrain, w3);
    for (wheel, load) in w.wheels.iter_mut().zip(loads) {
        wheel.load = load;
    }
}

/// Tire-forces stage: the tire forces in the terrain's tangent plane at each corner, the
/// corners' normal loads and the body–ground contact, summed into a world force and a
/// moment about the CG.
pub(crate) fn stage_tire_forces(model: &Model, veh: &Vehicle, b3: &Body3d, vs: &VehicleState, w: &mut VehicleWork) {
    w.force_b = Vec2::ZERO;
    w.moment = 0.0;
    let Some(w3) = w.w3.as_deref_mut() else {
        return;
    };
    w3.force_w = Vec3::ZERO;
    w3.torque_w = Vec3::ZERO;
    let Some(s3) = vs.body3d.as_ref().filter(|_| !vs.at_rest) else {
        for wheel in &mut w.wheels {
            wheel.force = TireForce::default();
            wheel.steer = 0.0;
        }
        return;
    };
    let dt = model.options.dt;
    let gain_per_load = 0.5 / (G * dt);
    let zones = !model.road.zones.is_empty();
    let steer = w.command.steer;
    let front = if veh.steering.is_parallel() { [steer; 2] } else { veh.steering.front_angles(steer) };
    let n_driven = veh.wheels.iter().filter(|wh| wh.driven).count().max(1) as f64;
    let q = s3.body.orientation;
    let cg = s3.body.position_w;
    for i in 0..4 {
        let wheel = &veh.wheels[i];
        let delta = if wheel.steered { front[i & 1] } else { 0.0 };
        let (n, p, vp) = (w3.normal_w[i], w3.point_w[i], w3.point_velocity_w[i]);
        // the wheel's direction in the terrain's tangent plane
        let (sd, cd) = delta.sin_cos();
        let e = q.rotate(Vec3::new(cd, sd, 0.0));
        let along = e - n * e.dot(n);
        let len = along.norm();
        let ww = &mut w.wheels[i];
        ww.steer = delta;
        if len < 1e-6 {
            // the wheel points along the normal (the car on its nose or tail): no tire force
            ww.force = TireForce::default();
            w3.wheel_dir_w[i] = Vec3::ZERO;
            continue;
        }
        let el = along * (1.0 / len);
        let es = n.cross(el);
        w3.wheel_dir_w[i] = el;
        let mu_road = if zones { model.road.mu_at(Vec2::new(p.x, p.y)) } else { model.road.mu };
        let drive = if wheel.driven { w.command.drive_force / n_driven } else { 0.0 };
        let force = step::wheel_force(veh, i, vs, &w.command, ww, mu_road, vp.dot(el), vp.dot(es), drive, gain_per_load, dt);
        ww.force = force;
        let f = n * ww.load + el * force.long + es * force.lat;
        w3.force_w += f;
        w3.torque_w += (p - cg).cross(f);
    }
    b3.body_contact(s3, &model.terrain, w3);
    // the planar summary of the footprint (body frame of the heading): horizontal force, yaw moment
    w.force_b = Vec2::new(w3.force_w.x, w3.force_w.y).unrotate_sc(w.sin, w.cos);
    w.moment = w3.torque_w.z;
}

/// Integrate stage: advance the body and the TMeasy wheel spins, and set the footprint.
/// Returns `false` (and commits nothing) when the update is not finite.
pub(crate) fn stage_integrate(veh: &Vehicle, b3: &Body3d, vs: &mut VehicleState, w: &VehicleWork, dt: f64) -> bool {
    let (Some(mut s3), Some(w3)) = (vs.body3d, w.w3.as_deref()) else {
        return true;
    };
    if vs.at_rest {
        return true;
    }
    let omega_w = b3.integrate(&mut s3, w3, dt);
    let fp = b3.footprint_with(&s3, vs.heading, omega_w);
    let mut spin = vs.spin;
    if veh.has_wheel_spin {
        for (k, (wheel, ww)) in veh.wheels.iter().zip(&w.wheels).enumerate() {
            if let TireModel::TmEasy(t) = &wheel.tire {
                // the new contact-point velocity along the wheel (same direction)
                let arm = s3.body.orientation.rotate(b3.corners[k].point_b);
                let v_long = (s3.body.velocity_w + omega_w.cross(arm)).dot(w3.wheel_dir_w[k]);
                let dv = v_long - ww.spin.v_long;
                spin[k] = tmeasy::advance_spin(spin[k], dt, t.spin_inertia, t.rolling_radius, &ww.spin, dv);
            }
        }
    }
    let body = &s3.body;
    let finite = body.position_w.is_finite()
        && body.velocity_w.is_finite()
        && body.momentum_w.is_finite()
        && body.orientation.norm().is_finite()
        && fp.heading.is_finite()
        && fp.yaw_rate.is_finite()
        && spin.iter().all(|x| x.is_finite());
    if !finite {
        return false;
    }
    let dx = fp.position_w - vs.position_w;
    vs.distance += dx.norm();
    vs.position_w = fp.position_w;
    vs.heading = fp.heading;
    vs.velocity_w = fp.velocity_w;
    vs.yaw_rate = fp.yaw_rate;
    vs.accel_b = Vec2::new(s3.accel_w.x, s3.accel_w.y).unrotate_sc(w.sin, w.cos);
    vs.body3d = Some(s3);
    for (l, wheel) in vs.locked.iter_mut().zip(&w.wheels) {
        *l = wheel.force.locked;
    }
    if veh.has_wheel_spin {
        vs.spin = spin;
        for (f, ww) in vs.tire_force.iter_mut().zip(&w.wheels) {
            *f = ww.slip_force;
        }
    }
    true
}

/// After contact: carry the impulses' change of the footprint's velocities to the body.
pub(crate) fn stage_carry_impulses(b3: &Body3d, vs: &mut VehicleState) {
    let heading = vs.heading;
    let (velocity, yaw_rate) = (vs.velocity_w, vs.yaw_rate);
    let Some(s3) = vs.body3d.as_mut() else {
        return;
    };
    let fp = b3.footprint(s3, heading);
    let dv = velocity - fp.velocity_w;
    let dr = yaw_rate - fp.yaw_rate;
    if dv.x != 0.0 || dv.y != 0.0 || dr != 0.0 {
        b3.apply_footprint_change(s3, dv, dr);
    }
}

/// Whether the tires (brakes, rolling resistance, side grip) and the body on the ground can
/// hold the vehicle against gravity's pull along the terrain and the drive force:
/// |F_along| ≤ Σ (k_b μ + f_r) N + μ_body N_body and |F_across| ≤ Σ μ N + μ_body N_body.
pub(crate) fn can_hold_at_rest(model: &Model, veh: &Vehicle, b3: &Body3d, vs: &VehicleState, w: &VehicleWork) -> bool {
    let (Some(s3), Some(w3)) = (vs.body3d.as_ref(), w.w3.as_deref()) else {
        return true;
    };
    let cg = s3.body.position_w;
    let n = model.terrain.at(cg.x, cg.y).normal;
    let weight = Vec3::new(0.0, 0.0, -b3.mass.mass * G);
    let pull = weight - n * weight.dot(n);
    let e = s3.body.orientation.rotate(Vec3::new(1.0, 0.0, 0.0));
    let along = e - n * e.dot(n);
    let (el, es) = if along.norm() < 1e-6 {
        return pull.norm() <= b3.body_friction * w3.body_load;
    } else {
        let el = along * (1.0 / along.norm());
        (el, n.cross(el))
    };
    let push_l = pull.dot(el) + w.command.drive_force;
    let push_s = pull.dot(es);
    let body = b3.body_friction * w3.body_load;
    let (mut hold_l, mut hold_s) = (body, body);
    for (i, (wheel, ww)) in veh.wheels.iter().zip(&w.wheels).enumerate() {
        let p = w3.point_w[i];
        let mu = model.road.mu_at(Vec2::new(p.x, p.y)) * wheel.friction_scale;
        hold_l += (w.command.brake[i] * mu + veh.rolling_resistance) * ww.load;
        hold_s += mu * ww.load;
    }
    push_l.abs() <= hold_l && push_s.abs() <= hold_s
}

/// Rest stage of a 3D vehicle; returns whether it came to rest this step.
pub(crate) fn stage_rest(model: &Model, veh: &Vehicle, b3: &Body3d, vs: &mut VehicleState, w: &VehicleWork) -> bool {
    let o = &model.options;
    if vs.at_rest {
        vs.at_rest = can_hold_at_rest(model, veh, b3, vs, w);
        return false;
    }
    let Some(s3) = vs.body3d.as_ref() else {
        return false;
    };
    let still = s3.body.velocity_w.norm() < o.rest_speed
        && b3.angular_velocity_w(s3).norm() < o.rest_yaw_rate
        && s3.accel_w.norm() < REST_ACCELERATION
        && s3.angular_accel < REST_ANGULAR_ACCELERATION;
    if !(still && can_hold_at_rest(model, veh, b3, vs, w)) {
        return false;
    }
    if let Some(s3) = vs.body3d.as_mut() {
        s3.body.velocity_w = Vec3::ZERO;
        s3.body.momentum_w = Vec3::ZERO;
        s3.accel_w = Vec3::ZERO;
        s3.angular_accel = 0.0;
    }
    vs.come_to_rest();
    true
}
