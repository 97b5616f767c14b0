//! The vehicle-dynamics step as a pipeline of named stages.
//!
//! inputs (sequences, speed follower) → wheel loads → tire forces → integrate → kinematics → rest, with contact
//! detection and impulses (`contact.rs`) between kinematics and rest, driven by
//! [`crate::Simulation::step`]. Kinematics runs on the new poses right after integration
//! (and once on the initial state), so contact detection and the next step's forces share
//! one evaluation of each heading's sine and cosine; impulses change velocities only. Each
//! stage takes the model and state read-only (except `integrate` and `rest`) and writes
//! derived values into the [`Workspace`].
//!
//! Equations (docs/methods.md §2.2): planar rigid body integrated in the world frame, forces
//! evaluated in the body frame,
//!   m dV/dt = R(ψ) ΣF_b + m g_road,   I_z dr/dt = Σ (x_i F_y,i − y_i F_x,i),
//! with R(ψ) the body→world rotation. Integration: explicit Euler on velocities (forces of
//! the current state), trapezoidal rule on positions and heading:
//!   V' = V + a dt,   X' = X + ½(V + V') dt,   ψ' = ψ + ½(r + r') dt,
//! which is exact for piecewise-constant accelerations (a straight skid) and first order
//! otherwise; `integrator_converges` in tests/engine.rs checks the default step.

use crate::driver::{self, FollowInput};
use crate::geometry::Vec2;
use crate::inputs::DriverCommand;
use crate::loads;
use crate::model::{Model, Vehicle};
use crate::state::{State, VehicleState};
use crate::tire::tmeasy::{self, SpinDrive, TmEasyInput};
use crate::tire::{self, TireForce, TireInput, TireModel};
use crate::spec::SequenceAxis;
use crate::terrain::Terrain;
use crate::vehicle3d::{self, Work3d};
use crate::G;

/// Per-wheel derived values of the current step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WheelWork {
    /// Normal load, N.
    pub load: f64,
    /// Tire-frame force and slip.
    pub force: TireForce,
    /// Steer angle, rad.
    pub steer: f64,
    /// Spin update terms (TMeasy wheels).
    pub spin: SpinDrive,
    /// Dynamic slip force [F_l, F_s] after this step (TMeasy wheels), N.
    pub slip_force: [f64; 2],
}

/// Per-vehicle derived values of the current step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VehicleWork {
    /// sin ψ of the current heading (set by [`kinematics`]).
    pub sin: f64,
    /// cos ψ of the current heading (set by [`kinematics`]).
    pub cos: f64,
    /// Driver command.
    pub command: DriverCommand,
    /// FL, FR, RL, RR.
    pub wheels: [WheelWork; 4],
    /// Sum of tire forces, body frame, N.
    pub force_b: Vec2,
    /// Yaw moment of tire forces about the CG, N·m.
    pub moment: f64,
    /// 3D model values (`vehicle3d.rs`; `None` for planar vehicles, whose work stays small).
    pub w3: Option<Box<Work3d>>,
}

/// Derived per-step values (no state).
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    /// One entry per vehicle.
    pub vehicles: Vec<VehicleWork>,
}

impl Workspace {
    /// A workspace sized for `model`.
    pub fn new(model: &Model) -> Self {
        Workspace {
            vehicles: model
                .vehicles
                .iter()
                .map(|v| VehicleWork {
                    w3: v.body3d.as_ref().map(|_| Box::default()),
                    ..VehicleWork::default()
                })
                .collect(),
        }
    }
}

/// Inputs: evaluate the driver commands: the sequences, and the speed follower of
/// `driver.rs` where a vehicle has one, which replaces the brake and drive sequences until
/// the vehicle's first impulse.
pub fn inputs(model: &Model, state: &State, ws: &mut Workspace) {
    for ((veh, vs), w) in model.vehicles.iter().zip(&state.vehicles).zip(&mut ws.vehicles) {
        w.command = veh.inputs.command(state.time, vs.distance);
        // the follower drives up to the vehicle's first impulse; the sequences act after it
        if let Some(follower) = veh.inputs.follow_speed.as_ref().filter(|_| !vs.impacted) {
            let mean_scale = veh.wheels.iter().map(|wh| wh.friction_scale).sum::<f64>() / 4.0;
            let mu = if model.road.zones.is_empty() { model.road.mu } else { model.road.mu_at(vs.position_w) };
            // the ground's slope under the CG: the road plane, or for a 3D vehicle on a terrain
            // grid the grid's normal there (in-plane gravity G (n_x, n_y), weight m G n_z)
            let (gravity_w, grade_cos) = match (&model.terrain, &veh.body3d) {
                (Terrain::Grid(_), Some(_)) => {
                    let n = model.terrain.at(vs.position_w.x, vs.position_w.y).normal;
                    (Vec2::new(G * n.x, G * n.y), n.z)
                }
                _ => (model.road.gravity_w, model.road.grade_cos),
            };
            let c = follower.command(&FollowInput {
                x: match veh.inputs.over {
                    SequenceAxis::Time => state.time,
                    SequenceAxis::Distance => vs.distance,
                },
                over: veh.inputs.over,
                forward_speed_mps: vs.velocity_b(w.sin, w.cos).x,
                mass_kg: veh.mass,
                grade_accel_mps2: driver::along_heading(gravity_w, w.sin, w.cos),
                weight_n: veh.mass * G * grade_cos,
                mu: mu * mean_scale,
                rolling_resistance: veh.rolling_resistance,
            });
            w.command.drive_force = c.drive_force_n;
            w.command.brake = [c.brake; 4];
        }
    }
}

/// Kinematics: heading sines and cosines of the current poses.
pub fn kinematics(_model: &Model, state: &State, ws: &mut Workspace) {
    for (vs, w) in state.vehicles.iter().zip(&mut ws.vehicles) {
        let (s, c) = vs.heading.sin_cos();
        w.sin = s;
        w.cos = c;
    }
}

/// Wheel loads: quasi-static loads from the previous step's accelerations.
pub fn wheel_loads(model: &Model, state: &State, ws: &mut Workspace) {
    for ((veh, vs), w) in model.vehicles.iter().zip(&state.vehicles).zip(&mut ws.vehicles) {
        if let Some(b3) = &veh.body3d {
            vehicle3d::stage_wheel_loads(model, b3, vs, w);
            continue;
        }
        let loads = loads::wheel_loads(veh, vs.accel_b, model.road.grade_cos);
        for (wheel, load) in w.wheels.iter_mut().zip(loads) {
            wheel.load = load;
        }
    }
}

/// Tire forces: per-wheel forces, their body-frame sum and yaw moment.
pub fn tire_forces(model: &Model, state: &State, ws: &mut Workspace) {
    let dt = model.options.dt;
    let zones = !model.road.zones.is_empty();
    let gain_per_load = 0.5 / (G * dt);
    for ((veh, vs), w) in model.vehicles.iter().zip(&state.vehicles).zip(&mut ws.vehicles) {
        if let Some(b3) = &veh.body3d {
            vehicle3d::stage_tire_forces(model, veh, b3, vs, w);
            continue;
        }
        w.force_b = Vec2::ZERO;
        w.moment = 0.0;
        if vs.at_rest {
            for wheel in &mut w.wheels {
                wheel.force = TireForce::default();
                wheel.steer = 0.0;
            }
            continue;
        }
        let vel_b = vs.velocity_b(w.sin, w.cos);
        let r = vs.yaw_rate;
        // straight ahead needs no trigonometry: sin(±0) = ±0 and cos 0 = 1 exactly
        let steer = w.command.steer;
        let (steer_s, steer_c) = if steer == 0.0 { (steer, 1.0) } else { steer.sin_cos() };
        // front wheel angles [FL, FR]: both δ for parallel steer, else the Ackermann geometry
        let parallel = veh.steering.is_parallel();
        let front = if parallel { [steer; 2] } else { veh.steering.front_angles(steer) };
        let n_driven = veh.wheels.iter().filter(|wh| wh.driven).count().max(1) as f64;
        for (i, (wheel, ww)) in veh.wheels.iter().zip(&mut w.wheels).enumerate() {
            let p = wheel.position_b;
            // contact-point velocity, body: v_c = (u − r y_i, v + r x_i)
            let vc = Vec2::new(vel_b.x - r * p.y, vel_b.y + r * p.x);
            // the steered wheels are FL (0) and FR (1)
            let delta = if wheel.steered { front[i & 1] } else { 0.0 };
            let (s, c) = if !wheel.steered {
                (0.0, 1.0)
            } else if parallel {
                (steer_s, steer_c)
            } else if delta == 0.0 {
                (delta, 1.0)
            } else {
                delta.sin_cos()
            };
            // tire frame: v_l = cosδ v_cx + sinδ v_cy, v_s = −sinδ v_cx + cosδ v_cy
            let v_long = c * vc.x + s * vc.y;
            let v_lat = -s * vc.x + c * vc.y;
            let mu_road = if zones {
                model.road.mu_at(vs.position_w + p.rotate_sc(w.sin, w.cos))
            } else {
                model.road.mu
            };
            let drive = if wheel.driven { w.command.drive_force / n_driven } else { 0.0 };
            let force = wheel_force(veh, i, vs, &w.command, ww, mu_road, v_long, v_lat, drive, gain_per_load, dt);
            ww.force = force;
            ww.steer = delta;
            // body frame: F_x = cosδ F_l − sinδ F_s, F_y = sinδ F_l + cosδ F_s
            let f = Vec2::new(c * force.long - s * force.lat, s * force.long + c * force.lat);
            w.force_b += f;
            // M_z = x_i F_y − y_i F_x
            w.moment += p.cross(f);
        }
    }
}

/// One wheel's tire force (tire frame) from its contact-point velocity (v_long, v_lat) in the
/// tire frame, its load `ww.load`, the road μ and its drive force; TMeasy wheels also leave
/// their spin-update terms and dynamic force in `ww`. Shared by the planar and 3D models.
#[inline]
#[allow(clippy::too_many_arguments)]
pub(crate) fn wheel_force(
    veh: &Vehicle,
    i: usize,
    vs: &VehicleState,
    command: &DriverCommand,
    ww: &mut WheelWork,
    mu_road: f64,
    v_long: f64,
    v_lat: f64,
    drive: f64,
    gain_per_load: f64,
    dt: f64,
) -> TireForce {
    let wheel = &veh.wheels[i];
    match &wheel.tire {
        TireModel::Linear => tire::linear_tire(&TireInput {
            load: ww.load,
            mu: mu_road * wheel.friction_scale,
            alpha_max: wheel.alpha_max,
            v_long,
            v_lat,
            brake: command.brake[i],
            drive,
            rolling_resistance: veh.rolling_resistance,
            abs: veh.inputs.abs,
            abs_min_fraction: veh.abs_min_fraction,
            brake_model: veh.brake_model,
            was_locked: vs.locked[i],
            // stop gain ½ m_w / dt with m_w = F_z / g
            stop_gain: ww.load * gain_per_load,
        }),
        TireModel::TmEasy(t) => {
            let out = t.evaluate(&TmEasyInput {
                load: ww.load,
                mu: mu_road * wheel.friction_scale,
                v_long,
                v_lat,
                spin: vs.spin[i],
                previous: vs.tire_force[i],
                brake: command.brake[i],
                drive,
                abs: veh.inputs.abs,
                rolling_resistance: veh.rolling_resistance,
                stop_gain: ww.load * gain_per_load,
                dt,
            });
            ww.spin = out.spin;
            ww.slip_force = out.slip_force;
            out.force
        }
    }
}

/// Integrate: advance velocities (explicit Euler) and poses (trapezoidal).
///
/// This is where a non-finite value would enter the state (forces of a corrupted model, an
/// overflow): a vehicle whose update is not finite keeps its last finite state, and the
/// first such vehicle is returned so that the caller can end the run with a diagnostic.
pub fn integrate(model: &Model, state: &mut State, ws: &Workspace) -> Option<usize> {
    let dt = model.options.dt;
    let mut non_finite = None;
    for (i, ((veh, vs), w)) in model.vehicles.iter().zip(&mut state.vehicles).zip(&ws.vehicles).enumerate() {
        if let Some(b3) = &veh.body3d {
            if !vehicle3d::stage_integrate(veh, b3, vs, w, dt) {
                non_finite.get_or_insert(i);
            }
            continue;
        }
        if vs.at_rest {
            vs.accel_b = Vec2::ZERO;
            continue;
        }
        // a_w = R(ψ) F_b / m + g_road
        let accel_w = w.force_b.rotate_sc(w.sin, w.cos) * (1.0 / veh.mass) + model.road.gravity_w;
        // dr/dt = M_z / I_z
        let yaw_accel = w.moment / veh.yaw_inertia;
        let v_new = vs.velocity_w + accel_w * dt;
        let r_new = vs.yaw_rate + yaw_accel * dt;
        let dx = (vs.velocity_w + v_new) * (0.5 * dt);
        let position = vs.position_w + dx;
        let heading = vs.heading + 0.5 * (vs.yaw_rate + r_new) * dt;
        let distance = vs.distance + dx.norm();
        let accel_b = w.force_b * (1.0 / veh.mass);
        // wheel spin (TMeasy): linearized backward Euler, see `tire/tmeasy.rs`
        let mut spin = vs.spin;
        if veh.has_wheel_spin {
            let (s, c) = heading.sin_cos();
            let vel_b = v_new.unrotate_sc(s, c);
            for (k, (wheel, ww)) in veh.wheels.iter().zip(&w.wheels).enumerate() {
                if let TireModel::TmEasy(t) = &wheel.tire {
                    // the new contact-point velocity along the wheel (same steer angle)
                    let p = wheel.position_b;
                    let (ds, dc) = ww.steer.sin_cos();
                    let v_long = dc * (vel_b.x - r_new * p.y) + ds * (vel_b.y + r_new * p.x);
                    let dv = v_long - ww.spin.v_long;
                    spin[k] = tmeasy::advance_spin(spin[k], dt, t.spin_inertia, t.rolling_radius, &ww.spin, dv);
                }
            }
        }
        // commit only a finite update
        let finite = v_new.is_finite()
            && r_new.is_finite()
            && position.is_finite()
            && heading.is_finite()
            && distance.is_finite()
            && accel_b.is_finite()
            && (!veh.has_wheel_spin || spin.iter().all(|w| w.is_finite()));
        if !finite {
            non_finite.get_or_insert(i);
            continue;
        }
        vs.position_w = position;
        vs.heading = heading;
        vs.velocity_w = v_new;
        vs.yaw_rate = r_new;
        vs.distance = distance;
        vs.accel_b = accel_b;
        for (l, wheel) in vs.locked.iter_mut().zip(&w.wheels) {
            *l = wheel.force.locked;
        }
        if veh.has_wheel_spin {
            vs.spin = spin;
            for (f, ww) in vs.tire_force.iter_mut().zip(&w.wheels) {
                *f = ww.slip_force;
            }
        }
    }
    non_finite
}

/// After contact detection and impulses: carry the footprint velocity changes of 3D
/// vehicles to their bodies (`vehicle3d.rs`).
pub fn carry_impulses(model: &Model, state: &mut State) {
    if !model.any_3d {
        return;
    }
    for (veh, vs) in model.vehicles.iter().zip(&mut state.vehicles) {
        if let Some(b3) = &veh.body3d {
            vehicle3d::stage_carry_impulses(b3, vs);
        }
    }
}

/// Whether the non-dissipative forces (drive, grade) can be held by the braked and rolling
/// wheels of a vehicle standing still: |F_along| ≤ Σ (k_b μ + f_r) F_z and
/// |F_across| ≤ Σ μ F_z.
pub fn can_hold_at_rest(model: &Model, vehicle: usize, command: &DriverCommand, sin: f64, cos: f64) -> bool {
    let veh = &model.vehicles[vehicle];
    let push_b = model.road.gravity_w.unrotate_sc(sin, cos) * veh.mass + Vec2::new(command.drive_force, 0.0);
    if push_b.x == 0.0 && push_b.y == 0.0 {
        return true;
    }
    let weight = veh.mass * G * model.road.grade_cos;
    let static_share = [veh.b, veh.b, veh.a, veh.a].map(|x| 0.5 * weight * x / veh.wheelbase());
    let mut hold_long = 0.0;
    let mut hold_lat = 0.0;
    for (i, wheel) in veh.wheels.iter().enumerate() {
        let mu = model.road.mu * wheel.friction_scale;
        hold_long += (command.brake[i] * mu + veh.rolling_resistance) * static_share[i];
        hold_lat += mu * static_share[i];
    }
    push_b.x.abs() <= hold_long && push_b.y.abs() <= hold_lat
}

/// Rest detection. A moving vehicle below both thresholds whose driving and
/// grade forces its wheels can hold is put at rest (velocities zeroed); a resting vehicle
/// whose forces can no longer be held starts moving. Returns the vehicles that came to rest.
pub fn rest(model: &Model, state: &mut State, ws: &Workspace, came_to_rest: &mut Vec<usize>) {
    let o = &model.options;
    for (i, (vs, w)) in state.vehicles.iter_mut().zip(&ws.vehicles).enumerate() {
        let veh = &model.vehicles[i];
        if let Some(b3) = &veh.body3d {
            if vehicle3d::stage_rest(model, veh, b3, vs, w) {
                came_to_rest.push(i);
            }
            continue;
        }
        let holdable = || can_hold_at_rest(model, i, &w.command, w.sin, w.cos);
        if vs.at_rest {
            vs.at_rest = holdable();
            continue;
        }
        // cheap speed thresholds first; the holding test only for a vehicle nearly stopped
        if vs.velocity_w.norm() < o.rest_speed && vs.yaw_rate.abs() < o.rest_yaw_rate && holdable() {
            vs.come_to_rest();
            came_to_rest.push(i);
        }
    }
}
