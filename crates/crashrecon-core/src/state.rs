//! The changing state: what integration advances. Everything else is derived per step
//! (see `step::Workspace`).

use crate::geometry::Vec2;
use crate::model::{Model, Vehicle};
use crate::tire::TireModel;
use crate::vehicle3d::Body3dState;

/// State of one vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleState {
    /// CG position, world, m.
    pub position_w: Vec2,
    /// Heading ψ, rad (unwrapped: counts full turns).
    pub heading: f64,
    /// CG velocity, world, m/s.
    pub velocity_w: Vec2,
    /// Yaw rate r, rad/s.
    pub yaw_rate: f64,
    /// Body-frame CG acceleration from tire forces in the previous step (load transfer), m/s².
    pub accel_b: Vec2,
    /// CG path length since t = 0, m.
    pub distance: f64,
    /// At rest: velocities are zero and the vehicle is not integrated.
    pub at_rest: bool,
    /// Wheel locked in the previous step (FL, FR, RL, RR).
    pub locked: [bool; 4],
    /// Wheel spin rate Ω, rad/s (+ rolling forward; TMeasy wheels, 0 for linear tires).
    pub spin: [f64; 4],
    /// Dynamic tire force [F_l, F_s] of the previous step, tire frame, N (TMeasy wheels with
    /// `dynamics`; 0 otherwise).
    pub tire_force: [[f64; 2]; 4],
    /// Has taken an impulse (a speed-following driver disengages at the first).
    pub impacted: bool,
    /// The 3D body (`model: 3d`); the planar fields above are its footprint.
    pub body3d: Option<Body3dState>,
}

impl VehicleState {
    /// Body-frame velocity (u, v) from the world velocity.
    #[inline]
    pub fn velocity_b(&self, sin: f64, cos: f64) -> Vec2 {
        self.velocity_w.unrotate_sc(sin, cos)
    }

    /// Put the vehicle at rest: planar velocities, acceleration, wheel spins and dynamic tire
    /// forces zero (a 3D body's velocities are zeroed by `vehicle3d.rs`).
    pub fn come_to_rest(&mut self) {
        self.velocity_w = Vec2::ZERO;
        self.yaw_rate = 0.0;
        self.accel_b = Vec2::ZERO;
        self.spin = [0.0; 4];
        self.tire_force = [[0.0; 2]; 4];
        self.at_rest = true;
    }

    /// All state values finite.
    pub fn is_finite(&self) -> bool {
        self.position_w.is_finite()
            && self.heading.is_finite()
            && self.velocity_w.is_finite()
            && self.yaw_rate.is_finite()
            && self.accel_b.is_finite()
            && self.distance.is_finite()
            && self.body3d.as_ref().is_none_or(|b| {
                let r = &b.body;
                r.position_w.is_finite() && r.velocity_w.is_finite() && r.momentum_w.is_finite() && r.orientation.norm().is_finite()
            })
    }
}

/// State of the whole scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Simulation time, s.
    pub time: f64,
    /// One entry per model vehicle.
    pub vehicles: Vec<VehicleState>,
}

impl State {
    /// The state at t = 0.
    pub fn initial(model: &Model) -> State {
        State {
            time: 0.0,
            vehicles: model
                .vehicles
                .iter()
                .map(|v| VehicleState {
                    position_w: v.initial_position_w,
                    heading: v.initial_heading,
                    velocity_w: v.initial_velocity_w,
                    yaw_rate: v.initial_yaw_rate,
                    accel_b: Vec2::ZERO,
                    distance: 0.0,
                    at_rest: false,
                    locked: [false; 4],
                    spin: initial_spin(v),
                    tire_force: [[0.0; 2]; 4],
                    impacted: false,
                    body3d: v.body3d.as_ref().map(|b| {
                        b.initial_state(&model.terrain, v.initial_position_w, v.initial_heading, v.initial_velocity_w, v.initial_yaw_rate)
                    }),
                })
                .collect(),
        }
    }
}

/// Spin rates of free rolling at the initial velocity: Ω = v_l / r_D per TMeasy wheel, v_l
/// the contact-point velocity along the wheel steered by the command at t = 0.
fn initial_spin(v: &Vehicle) -> [f64; 4] {
    let (s, c) = v.initial_heading.sin_cos();
    let vel_b = v.initial_velocity_w.unrotate_sc(s, c);
    let steer = v.steering.wheel_angles(v.inputs.command(0.0, 0.0).steer);
    let mut spin = [0.0; 4];
    for (k, wheel) in v.wheels.iter().enumerate() {
        if let TireModel::TmEasy(t) = &wheel.tire {
            let p = wheel.position_b;
            // v_c = (u − r y, v + r x); v_l = cosδ v_cx + sinδ v_cy
            let (vx, vy) = (vel_b.x - v.initial_yaw_rate * p.y, vel_b.y + v.initial_yaw_rate * p.x);
            let delta = if wheel.steered { steer[k] } else { 0.0 };
            spin[k] = (delta.cos() * vx + delta.sin() * vy) / t.rolling_radius;
        }
    }
    spin
}
