//! The convenience driver: owns the state, runs the step pipeline, records histories and
//! the event log, and decides when the run ends.
//!
//! Every run ends: at rest, at `t_max`, on a non-finite state, or at the latest after
//! [`Options::max_steps`](crate::model::Options::max_steps) steps (a backstop with a
//! diagnostic); [`Simulation::run_with`] also stops when its [`Budget`] says so.

use crate::budget::{Budget, CHECK_EVERY_STEPS};
use crate::collision::ImpactParams;
use crate::contact::{self, ContactScratch, Pair, PairPhase};
use crate::error::Interrupted;
use crate::model::{ImpactModel, Model};
use crate::results::{Event, EventKind, History, ImpactRecord, SimResult, Status, VehicleHistory, VehicleOutcome};
use crate::spec::Partner;
use crate::state::State;
use crate::step::{self, Workspace};

/// A running simulation of one model.
#[derive(Debug, Clone)]
pub struct Simulation<'m> {
    model: &'m Model,
    state: State,
    ws: Workspace,
    pairs: Vec<Pair>,
    scratch: ContactScratch,
    next_explicit: usize,
    impacts: Vec<ImpactRecord>,
    events: Vec<Event>,
    rest_time: Vec<Option<f64>>,
    history: History,
    next_record: f64,
    steps: u64,
    max_steps: u64,
    status: Option<Status>,
    came_to_rest: Vec<usize>,
}

impl<'m> Simulation<'m> {
    /// Start at the model's initial state (t = 0).
    pub fn new(model: &'m Model) -> Self {
        Self::from_state(model, State::initial(model))
    }

    /// Start from a given state of this model (a restart, or a perturbed state in a test);
    /// explicit impacts whose time has passed are not applied again.
    ///
    /// # Panics
    /// If `state` has not one entry per vehicle of `model`.
    pub fn from_state(model: &'m Model, state: State) -> Self {
        let n = model.vehicles.len();
        assert_eq!(state.vehicles.len(), n, "one vehicle state per model vehicle");
        let skip = model.impacts.iter().take_while(|im| im.time < state.time).count();
        let mut sim = Simulation {
            model,
            state,
            ws: Workspace::new(model),
            pairs: contact::pairs(model),
            scratch: ContactScratch::default(),
            next_explicit: skip,
            impacts: Vec::new(),
            events: Vec::new(),
            rest_time: vec![None; n],
            history: History {
                time: Vec::new(),
                vehicles: vec![VehicleHistory::default(); n],
            },
            next_record: 0.0,
            steps: 0,
            max_steps: model.options.max_steps(),
            status: None,
            came_to_rest: Vec::new(),
        };
        // derived values of the initial state, so the first record is complete
        step::kinematics(model, &sim.state, &mut sim.ws);
        sim.evaluate();
        sim.record();
        sim.apply_explicit_impacts();
        step::carry_impulses(model, &mut sim.state);
        sim
    }

    /// The current state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The derived values of the last step.
    pub fn workspace(&self) -> &Workspace {
        &self.ws
    }

    /// The impacts so far, in time order.
    pub fn impacts(&self) -> &[ImpactRecord] {
        &self.impacts
    }

    /// The end status, once the run has ended.
    pub fn status(&self) -> Option<Status> {
        self.status
    }

    /// Inputs, wheel loads and tire forces of the current state (whose kinematics stage
    /// has already run: after integration, or in `new`).
    fn evaluate(&mut self) {
        let (m, s, ws) = (self.model, &self.state, &mut self.ws);
        step::inputs(m, s, ws);
        step::wheel_loads(m, s, ws);
        step::tire_forces(m, s, ws);
    }

    /// Advance one time step. Returns `false` once the run has ended.
    pub fn step(&mut self) -> bool {
        if self.status.is_some() {
            return false;
        }
        let m = self.model;
        let dt = m.options.dt;

        // forces of the current state, then integrate
        self.evaluate();
        self.log_wheel_transitions();
        let non_finite = step::integrate(m, &mut self.state, &self.ws);
        self.state.time += dt;
        self.steps += 1;

        // kinematics of the new poses, used by contact detection and the next step's forces
        step::kinematics(m, &self.state, &mut self.ws);
        if let Some(i) = non_finite {
            // the vehicle stays at its last finite values (integrate did not commit them)
            return self.stop_numerical_failure(i);
        }

        // impacts after the bodies moved
        let impacts_before = self.impacts.len();
        contact::detect(
            m,
            &mut self.state,
            &self.ws,
            &mut self.pairs,
            &mut self.scratch,
            &mut self.impacts,
            &mut self.events,
        );
        self.apply_explicit_impacts();
        step::carry_impulses(m, &mut self.state);
        for rec in &self.impacts[impacts_before..] {
            self.state.vehicles[rec.vehicle].impacted = true;
            if let Partner::Vehicle(j) = rec.partner {
                self.state.vehicles[j].impacted = true;
            }
        }

        // rest detection
        self.came_to_rest.clear();
        step::rest(m, &mut self.state, &self.ws, &mut self.came_to_rest);
        for &i in &self.came_to_rest {
            self.rest_time[i] = Some(self.state.time);
            self.events.push(Event {
                time: self.state.time,
                kind: EventKind::Rest { vehicle: i },
            });
        }
        for (i, vs) in self.state.vehicles.iter().enumerate() {
            if !vs.at_rest {
                self.rest_time[i] = None;
            }
        }

        // backstop: a non-finite value from any other stage ends the run too
        if let Some(i) = self.state.vehicles.iter().position(|v| !v.is_finite()) {
            return self.stop_numerical_failure(i);
        }

        self.record();
        if self.all_done() {
            self.status = Some(Status::AtRest);
        } else if self.state.time >= m.options.t_max - 0.5 * dt {
            self.status = Some(Status::TimeLimit);
        } else if self.steps >= self.max_steps {
            // backstop: the time test above fires first unless the clock stopped advancing
            self.events.push(Event {
                time: self.state.time,
                kind: EventKind::Diagnostic {
                    vehicle: None,
                    message: format!("step limit of {} steps reached before t_max; run stopped", self.max_steps),
                },
            });
            self.status = Some(Status::TimeLimit);
        }
        if self.status.is_some() {
            self.force_record();
            return false;
        }
        true
    }

    /// End the run: vehicle `i` got a non-finite value.
    fn stop_numerical_failure(&mut self, i: usize) -> bool {
        self.events.push(Event {
            time: self.state.time,
            kind: EventKind::Diagnostic {
                vehicle: Some(i),
                message: "non-finite state; run stopped at the last finite state".to_string(),
            },
        });
        self.status = Some(Status::NumericalFailure);
        false
    }

    /// Every vehicle at rest, no explicit impact pending, no pair engaging, and no input
    /// still to come that could set a vehicle moving.
    fn all_done(&self) -> bool {
        self.state.vehicles.iter().all(|v| v.at_rest)
            && self.next_explicit >= self.model.impacts.len()
            && self.pairs.iter().all(|p| !matches!(p.phase, PairPhase::Engaging { .. }))
            && !self.model.vehicles.iter().any(|v| v.inputs.may_start_after(self.state.time, self.model.sloped()))
    }

    /// Exchange explicit impulses whose time has come.
    fn apply_explicit_impacts(&mut self) {
        let m = self.model;
        let half_dt = 0.5 * m.options.dt;
        while let Some(im) = m.impacts.get(self.next_explicit) {
            if im.time > self.state.time + half_dt {
                break;
            }
            self.next_explicit += 1;
            let rec = match &im.model {
                ImpactModel::Impulse => {
                    let params = ImpactParams {
                        restitution: im.restitution,
                        friction: im.friction,
                        impulse_ratio: im.impulse_ratio,
                    };
                    contact::exchange_impulse(
                        m,
                        &mut self.state,
                        im.vehicle,
                        im.partner,
                        im.point,
                        im.plane_tangent,
                        params,
                        false,
                    )
                }
                ImpactModel::Stiffness(stiffness) => contact::exchange_stiffness(m, &mut self.state, im, stiffness),
            };
            contact::push_impact(rec, &mut self.impacts, &mut self.events);
            let (a, b) = (im.vehicle, im.partner);
            let t = self.state.time;
            for pair in &mut self.pairs {
                if pair.vehicle == a && pair.partner == b
                    || matches!(b, Partner::Vehicle(j) if pair.vehicle == j && pair.partner == Partner::Vehicle(a))
                {
                    pair.phase = PairPhase::Separating { since: t, area: None, face: None };
                    pair.sustaining = false;
                    pair.impulses += 1;
                }
            }
        }
    }

    /// Wheel lock / unlock events (comparing this step's tire state with the last one).
    fn log_wheel_transitions(&mut self) {
        let t = self.state.time;
        for (i, (vs, w)) in self.state.vehicles.iter().zip(&self.ws.vehicles).enumerate() {
            if vs.at_rest {
                continue;
            }
            for (k, wheel) in w.wheels.iter().enumerate() {
                let now = wheel.force.locked;
                if now != vs.locked[k] {
                    let kind = if now {
                        EventKind::WheelLock { vehicle: i, wheel: k }
                    } else {
                        EventKind::WheelUnlock { vehicle: i, wheel: k }
                    };
                    self.events.push(Event { time: t, kind });
                }
            }
        }
    }

    fn record(&mut self) {
        let o = &self.model.options;
        if !o.record || self.state.time + 1e-9 < self.next_record {
            return;
        }
        self.force_record();
        // next sample: the first multiple of the interval after this time, from the sample
        // index (never by repeated addition, which stalls once the interval is below the
        // clock's resolution); an interval no longer than the step records every step
        if o.record_interval > o.dt {
            let index = ((self.state.time + 1e-9) / o.record_interval).floor() + 1.0;
            self.next_record = index * o.record_interval;
        }
    }

    fn force_record(&mut self) {
        if !self.model.options.record || self.history.time.last() == Some(&self.state.time) {
            return;
        }
        self.history.time.push(self.state.time);
        let model = self.model;
        for (((veh, vs), w), h) in model.vehicles.iter().zip(&self.state.vehicles).zip(&self.ws.vehicles).zip(&mut self.history.vehicles) {
            h.x.push(vs.position_w.x);
            h.y.push(vs.position_w.y);
            h.heading.push(vs.heading);
            h.velocity_x.push(vs.velocity_w.x);
            h.velocity_y.push(vs.velocity_w.y);
            h.yaw_rate.push(vs.yaw_rate);
            h.wheel_load.push(w.wheels.map(|x| x.load));
            h.wheel_force_long.push(w.wheels.map(|x| x.force.long));
            h.wheel_force_lat.push(w.wheels.map(|x| x.force.lat));
            h.slip_angle.push(w.wheels.map(|x| x.force.slip_angle));
            let moving = !vs.at_rest;
            h.sliding.push(w.wheels.map(|x| moving && x.force.sliding));
            h.locked.push(w.wheels.map(|x| moving && x.force.locked));
            h.steer.push(w.command.steer);
            h.wheel_steer.push(w.wheels.map(|x| x.steer));
            h.wheel_spin.push(vs.spin);
            // 3D vehicles: the body's roll, pitch, CG height and spring travels
            if !model.any_3d {
                continue;
            }
            if let (Some(b3), Some(s3)) = (&veh.body3d, &vs.body3d) {
                let (roll, pitch) = b3.roll_pitch(s3);
                h.roll.push(roll);
                h.pitch.push(pitch);
                h.heave.push(s3.body.position_w.z);
                h.suspension_travel.push(w.w3.as_ref().map_or([f64::NAN; 4], |w3| w3.travel));
            }
        }
    }

    /// Run to the end and return the result.
    pub fn run(self) -> SimResult {
        match self.run_with(&Budget::unlimited()) {
            Ok(r) => r,
            Err(_) => unreachable!("an unlimited budget never interrupts"),
        }
    }

    /// Run to the end, checking `budget` before the first step and every
    /// [`CHECK_EVERY_STEPS`] steps; a stopped run returns no result.
    pub fn run_with(mut self, budget: &Budget) -> Result<SimResult, Interrupted> {
        budget.check()?;
        loop {
            for _ in 0..CHECK_EVERY_STEPS {
                if !self.step() {
                    return Ok(self.finish());
                }
            }
            budget.check()?;
        }
    }

    /// Collect the result (the run need not have ended).
    pub fn finish(mut self) -> SimResult {
        // stable sort keeps causal order within a time instant
        self.events.sort_by(|a, b| a.time.total_cmp(&b.time));
        let vehicles = self
            .state
            .vehicles
            .iter()
            .zip(&self.rest_time)
            .map(|(vs, rt)| VehicleOutcome {
                rest_pose: [vs.position_w.x, vs.position_w.y, vs.heading],
                at_rest: vs.at_rest,
                rest_time: *rt,
                path_length: vs.distance,
                final_velocity: [vs.velocity_w.x, vs.velocity_w.y, vs.yaw_rate],
            })
            .collect();
        SimResult {
            status: self.status.unwrap_or(Status::TimeLimit),
            end_time: self.state.time,
            steps: self.steps,
            vehicles,
            impacts: self.impacts,
            contacts: contact::sustained_contacts(&self.pairs),
            events: self.events,
            history: self.history,
        }
    }
}

/// Simulate a model from t = 0 to rest (or `t_max`).
pub fn simulate(model: &Model) -> SimResult {
    Simulation::new(model).run()
}

/// [`simulate`], stopped early (with no result) when `budget` says so.
pub fn simulate_with(model: &Model, budget: &Budget) -> Result<SimResult, Interrupted> {
    Simulation::new(model).run_with(budget)
}
