//! Impacts: explicit impulses and automatic contact detection between body outlines.
//!
//! Automatic detection (PC-Crash's procedure, SAE 960886): outlines are checked for overlap
//! after every step. After first contact the bodies move on under their own dynamics until
//! maximum engagement — `penetration_time` after first contact (PC-Crash: 45–60 ms), or
//! earlier when the overlap area stops growing or vanishes — and the impulse is exchanged
//! there. The contact plane is the *struck face*: the edge, of either outline, along whose
//! outward normal the outlines overlap least at first contact
//! (`geometry::least_penetration_face`), followed as the bodies move; the impulse point
//! defaults to the overlap centroid, on a rigid obstacle's face projected onto it (plus
//! `point_offset`; see [`contact_frame`] for the rule and its sources); the plane is
//! overridable.
//! The penetration time counts from the first touch, interpolated inside the step of first
//! overlap (depth over approach speed), so the impulse time does not depend on the step.
//! After an impulse the pair is *separating*. Contact that persists while the outlines
//! overlap is resolved every step by plastic impulses inside the friction cone at up to two
//! points of the struck face (`sustained: per_step`, the default; reported per contact in
//! `SimResult::contacts`, not as impulse events), or, with `sustained: secondary_impulses`,
//! by a secondary impulse event whenever the bodies still approach another
//! `penetration_time` later (PC-Crash's procedure). When the outlines no longer overlap the
//! pair is apart again, and a new contact is a new (secondary) impact.
//!
//! Explicit impacts place the impulse at a given time, point and contact plane; the pair
//! is then *separating*, so detection does not exchange a second impulse at once.

use crate::collision::{self, ImpactBody as CollisionBody, ImpactParams};
use crate::geometry::{self, Vec2};
use crate::model::{ExplicitImpact, Model};
use crate::results::{Event, EventKind, ImpactBody, ImpactKind, ImpactRecord, SustainedContact};
use crate::stiffness::{self, ContactLine, StiffnessModel};
use crate::spec::{Partner, SecondaryPoint, SustainedMode};
use crate::state::State;
use crate::step::Workspace;

/// Approach speed at the secondary-impulse point above which bodies that still overlap
/// after an impulse exchange a secondary impulse, m/s. Slower approaches (bodies resting
/// against each other) would only add impulses of negligible Δv to the record — unless the
/// overlap has grown by [`CREEP_OVERLAP_GROWTH`] since the last impulse: then any approach
/// gets an impulse, so that a body creeping into another (a car rolling along a wall with
/// its heading a fraction of a degree into it) is stopped instead of sinking in.
pub const SECONDARY_APPROACH_SPEED: f64 = 0.05;

/// Relative growth of the overlap area since the last impulse above which any approach of
/// bodies still overlapping gets a secondary impulse (see [`SECONDARY_APPROACH_SPEED`]).
/// Without it a car rolling along a wall at 1 cm/s into it crept 0.9 m in over 100 s.
pub const CREEP_OVERLAP_GROWTH: f64 = 0.1;

/// Most impulses one pair may exchange before detection is switched off for it (the
/// bodies may then pass through each other; a diagnostic says so). A guard against
/// pathological input, not a model limit: the impulses of a pair are at least
/// `penetration_time` apart (up to [`SECONDARY_PASSES`] at one check), so a car scraping
/// along a barrier for T seconds exchanges about T / `penetration_time` of them — 60 for a
/// 3 s scrape at the default 0.05 s. (At 20, a car scraping along a wall went through it.)
pub const MAX_IMPULSES_PER_PAIR: u32 = 2000;

/// Phase of a pair of bodies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PairPhase {
    /// Outlines apart.
    Apart,
    /// In contact since `since`, approaching maximum engagement.
    Engaging {
        /// Time of first contact, s.
        since: f64,
        /// The struck face, chosen at first contact (see [`contact_frame`]); `None` only
        /// for degenerate outlines.
        face: Option<geometry::Face>,
        /// Overlap area at the previous step, m².
        last_area: f64,
        /// Impulse point (before `point_offset`) at the previous step.
        last_point: Vec2,
        /// Contact-plane normal (from body 2 towards body 1) at the previous step.
        last_normal: Vec2,
    },
    /// An impulse was exchanged at `since`; outlines may still overlap.
    Separating {
        /// Time of the last impulse, s.
        since: f64,
        /// Overlap area at the last impulse (or at the first check after an explicit
        /// impulse), m²; `None` until known.
        area: Option<f64>,
        /// The struck face of this contact; `None` after an explicit impulse until the
        /// first check that finds the outlines overlapping chooses one.
        face: Option<geometry::Face>,
    },
}

/// Contact plane and impulse point of an overlap against the struck face `face`: the plane
/// is the face's line at the current poses, its normal the face's outward normal when the
/// face is body 2's (pointing from body 2 towards body 1) and the reverse when it is body
/// 1's. The point is the overlap centroid, moved onto the face's line when the face is a
/// rigid obstacle's (`rigid_b` and the face is body 2's). Returns (point, normal); `None`
/// when the face is degenerate.
///
/// **Impulse point rule.** PC-Crash leaves the point to the user, who places it at maximum
/// engagement "taking the local stiffness of the bodies into account" (Steffan & Moser, SAE
/// 960886); Brach, Brach & Pongetti (SAE 2014-01-0469, fitted d₁, φ of 41 IIHS
/// small-overlap tests) and PIM generally put the impulse centre on the crush surface, in
/// the middle of the contact. The rigid outlines do not deform, so the crush surface is
/// estimated: between two vehicles it lies between their undeformed faces, and the overlap
/// centroid — midway through the overlap, where two faces of equal stiffness meet — is the
/// neutral choice (it keeps two like cars in a mirror-symmetric crash symmetric); against a
/// rigid obstacle's face nothing of the obstacle crushes, so the crush surface is that face
/// and the point is the centroid projected onto it.
pub fn contact_frame(face: geometry::Face, a: &[Vec2], b: &[Vec2], centroid: Vec2, rigid_b: bool) -> Option<(Vec2, Vec2)> {
    let d = face.direction(a, b)?;
    // outward normal of a counter-clockwise edge: the edge turned −90° (−ẑ × d)
    let outward = -d.perp();
    let normal = if face.of_b { outward } else { -outward };
    let point = if face.of_b && rigid_b { face.project(a, b, centroid)? } else { centroid };
    Some((point, normal))
}

/// A pair of bodies that may collide.
#[derive(Debug, Clone, PartialEq)]
pub struct Pair {
    /// Body 1 (vehicle index).
    pub vehicle: usize,
    /// Body 2.
    pub partner: Partner,
    /// Current phase.
    pub phase: PairPhase,
    /// Impulses exchanged so far.
    pub impulses: u32,
    /// Sustained contacts of this pair (with `sustained: per_step`).
    pub sustained: Vec<SustainedContact>,
    /// Whether the last entry of `sustained` belongs to the current contact.
    pub sustaining: bool,
}

/// All vehicle–vehicle and vehicle–obstacle pairs of a model.
pub fn pairs(model: &Model) -> Vec<Pair> {
    let n = model.vehicles.len();
    let mut out = Vec::new();
    for i in 0..n {
        for j in (i + 1)..n {
            out.push(Pair {
                vehicle: i,
                partner: Partner::Vehicle(j),
                phase: PairPhase::Apart,
                impulses: 0,
                sustained: Vec::new(),
                sustaining: false,
            });
        }
        for k in 0..model.obstacles.len() {
            out.push(Pair {
                vehicle: i,
                partner: Partner::Obstacle(k),
                phase: PairPhase::Apart,
                impulses: 0,
                sustained: Vec::new(),
                sustaining: false,
            });
        }
    }
    out
}

/// Outline of vehicle `i` in the world frame (counter-clockwise).
pub fn world_outline(model: &Model, state: &State, i: usize, out: &mut Vec<Vec2>) {
    let (s, c) = state.vehicles[i].heading.sin_cos();
    world_outline_sc(model, state, i, s, c, out);
}

/// [`world_outline`] with the heading given as (sin ψ, cos ψ).
fn world_outline_sc(model: &Model, state: &State, i: usize, s: f64, c: f64, out: &mut Vec<Vec2>) {
    let position = state.vehicles[i].position_w;
    out.clear();
    out.extend(model.vehicles[i].outline_b.iter().map(|p| position + p.rotate_sc(s, c)));
}

/// Mass properties, CG and velocity of a body for the impulse.
fn collision_body(model: &Model, state: &State, body: Partner) -> CollisionBody {
    match body {
        Partner::Vehicle(i) => {
            let v = &model.vehicles[i];
            let s = &state.vehicles[i];
            CollisionBody {
                inv_mass: 1.0 / v.mass,
                inv_inertia: 1.0 / v.yaw_inertia,
                cg: s.position_w,
                velocity: s.velocity_w,
                yaw_rate: s.yaw_rate,
            }
        }
        Partner::Obstacle(k) => CollisionBody {
            inv_mass: 0.0,
            inv_inertia: 0.0,
            cg: model.obstacles[k].centroid,
            velocity: Vec2::ZERO,
            yaw_rate: 0.0,
        },
    }
}

/// Relative velocity of body 1 w.r.t. body 2 at `point` (v₁ + ω₁ × r₁ − v₂ − ω₂ × r₂).
fn relative_velocity(b1: &CollisionBody, b2: &CollisionBody, point: Vec2) -> Vec2 {
    let v1 = b1.velocity + (point - b1.cg).perp() * b1.yaw_rate;
    let v2 = b2.velocity + (point - b2.cg).perp() * b2.yaw_rate;
    v1 - v2
}

/// Unit contact-plane normal from a tangent, oriented from body 2 towards body 1.
fn oriented_normal(tangent: Vec2, b1: &CollisionBody, b2: &CollisionBody, point: Vec2) -> Vec2 {
    let n = tangent.perp();
    let n = n * (1.0 / n.norm().max(1e-300));
    let mut towards = b1.cg - b2.cg;
    if towards.norm2() < 1e-12 {
        towards = b1.cg - point;
    }
    if n.dot(towards) >= 0.0 {
        n
    } else {
        -n
    }
}

/// PDOF of the force `force_w` acting on a body with heading ψ: the direction the force
/// comes from, clockwise from the body's forward axis, degrees in [0, 360), and the clock.
pub fn pdof(force_w: Vec2, heading: f64) -> (f64, u8) {
    let (s, c) = heading.sin_cos();
    let f_b = force_w.unrotate_sc(s, c);
    if f_b.norm2() == 0.0 {
        return (0.0, 12);
    }
    // direction of −F (where it comes from), counter-clockwise; PDOF is clockwise
    let ccw = (-f_b.y).atan2(-f_b.x).to_degrees();
    let deg = (-ccw).rem_euclid(360.0);
    let deg = if deg >= 360.0 { 0.0 } else { deg };
    let hour = ((deg / 30.0).round() as i64).rem_euclid(12) as u8;
    (deg, if hour == 0 { 12 } else { hour })
}

/// Exchange an impulse between `vehicle` and `partner` at `point` with contact-plane
/// tangent `tangent`, update the state and return the record.
#[allow(clippy::too_many_arguments)]
pub fn exchange_impulse(
    model: &Model,
    state: &mut State,
    vehicle: usize,
    partner: Partner,
    point: Vec2,
    tangent: Vec2,
    params: ImpactParams,
    automatic: bool,
) -> ImpactRecord {
    let b1 = collision_body(model, state, Partner::Vehicle(vehicle));
    let b2 = collision_body(model, state, partner);
    let normal = oriented_normal(tangent, &b1, &b2, point);
    exchange_impulse_along(model, state, vehicle, partner, point, normal, params, automatic)
}

/// [`exchange_impulse`] with the contact-plane normal given (unit, pointing from body 2
/// towards body 1) instead of oriented from the tangent by the CG positions.
#[allow(clippy::too_many_arguments)]
pub fn exchange_impulse_along(
    model: &Model,
    state: &mut State,
    vehicle: usize,
    partner: Partner,
    point: Vec2,
    normal: Vec2,
    params: ImpactParams,
    automatic: bool,
) -> ImpactRecord {
    let b1 = collision_body(model, state, Partner::Vehicle(vehicle));
    let b2 = collision_body(model, state, partner);
    let sol = collision::impulse(&b1, &b2, point, normal, params);
    let e1_share = stiffness_energy_share(model, vehicle, partner);
    let contact = Contact { vehicle, partner, point, normal, automatic };
    apply_solution(state, model, contact, &sol, e1_share)
}

/// Body 1's share of the dissipated energy by the vehicles' relative crush stiffness:
/// equal force, springs in series ⇒ E₁/E₂ = k₂/k₁ (1 against an obstacle).
fn stiffness_energy_share(model: &Model, vehicle: usize, partner: Partner) -> f64 {
    let k1 = model.vehicles[vehicle].crush_stiffness;
    match partner {
        Partner::Vehicle(j) => {
            let k2 = model.vehicles[j].crush_stiffness;
            k2 / (k1 + k2)
        }
        Partner::Obstacle(_) => 1.0,
    }
}

/// Exchange an explicit impact with the crush stiffness model (`stiffness.rs`): the
/// contact is integrated at the current poses and its net velocity change applied at once,
/// as an impulse would be; the record carries the pulse.
pub fn exchange_stiffness(model: &Model, state: &mut State, impact: &ExplicitImpact, stiffness: &StiffnessModel) -> ImpactRecord {
    let (vehicle, partner, point) = (impact.vehicle, impact.partner, impact.point);
    let b1 = collision_body(model, state, Partner::Vehicle(vehicle));
    let b2 = collision_body(model, state, partner);
    let normal = oriented_normal(impact.plane_tangent, &b1, &b2, point);
    let line = ContactLine { point, tangent: impact.plane_tangent, normal };
    let solved = stiffness::solve(stiffness, &b1, &b2, line, impact.restitution, impact.friction);
    // energy split by each face's own crush work; the stiffness rule when nothing crushed
    let crush = &solved.pulse.crush_energy_j;
    let crush_total: f64 = crush.iter().sum();
    let e1_share = if crush.len() > 1 && crush_total > 0.0 {
        (crush[0] / crush_total).clamp(0.0, 1.0)
    } else {
        stiffness_energy_share(model, vehicle, partner)
    };
    let contact = Contact { vehicle, partner, point, normal, automatic: false };
    let mut rec = apply_solution(state, model, contact, &solved.solution, e1_share);
    if solved.pulse.capped {
        rec.flags.push("contact_duration_capped".to_string());
    }
    rec.pulse = Some(solved.pulse);
    rec
}

/// Which bodies meet where, for [`apply_solution`].
#[derive(Debug, Clone, Copy)]
struct Contact {
    vehicle: usize,
    partner: Partner,
    point: Vec2,
    normal: Vec2,
    automatic: bool,
}

/// Apply an impact's velocity changes to the state and build its record, with body 1 taking
/// `e1_share` of the dissipated energy.
fn apply_solution(state: &mut State, model: &Model, contact: Contact, sol: &collision::ImpulseSolution, e1_share: f64) -> ImpactRecord {
    let Contact { vehicle, partner, point, normal, automatic } = contact;
    let mut bodies = Vec::with_capacity(2);
    let mut body_record = |state: &mut State, idx: usize, dv: Vec2, dw: f64, force_sign: f64, share: f64| {
        let vs = &mut state.vehicles[idx];
        let before = [vs.velocity_w.x, vs.velocity_w.y, vs.yaw_rate];
        vs.velocity_w += dv;
        vs.yaw_rate += dw;
        if sol.kind != ImpactKind::Separating {
            vs.at_rest = false;
        }
        let (pdof_deg, pdof_clock) = pdof(sol.impulse * force_sign, vs.heading);
        let mass = model.vehicles[idx].mass;
        let energy = sol.energy_dissipated * share;
        bodies.push(ImpactBody {
            vehicle: idx,
            pose: [vs.position_w.x, vs.position_w.y, vs.heading],
            velocity_before: before,
            velocity_after: [vs.velocity_w.x, vs.velocity_w.y, vs.yaw_rate],
            delta_v: dv.to_array(),
            delta_v_magnitude: dv.norm(),
            delta_yaw_rate: dw,
            pdof_deg,
            pdof_clock,
            deformation_energy: energy,
            // EES = √(2 E_def / m)
            ees: (2.0 * energy / mass).sqrt(),
        });
    };
    body_record(state, vehicle, sol.dv1, sol.dw1, 1.0, e1_share);
    if let Partner::Vehicle(j) = partner {
        body_record(state, j, sol.dv2, sol.dw2, -1.0, 1.0 - e1_share);
    }

    ImpactRecord {
        time: state.time,
        vehicle,
        partner,
        automatic,
        point: point.to_array(),
        normal: normal.to_array(),
        impulse: sol.impulse.to_array(),
        kind: sol.kind,
        normal_velocity_before: sol.normal_velocity_before,
        normal_velocity_after: sol.normal_velocity_after,
        energy_dissipated: sol.energy_dissipated,
        critical_impulse_ratio: sol.critical_impulse_ratio,
        impulse_ratio: sol.impulse_ratio,
        impulse_ratio_fraction: sol.impulse_ratio_fraction(),
        sideswipe: sol.sideswipe(),
        flags: sol.flags.names(),
        bodies,
        pulse: None,
    }
}

/// Reusable buffers for outline transforms.
#[derive(Debug, Default, Clone)]
pub struct ContactScratch {
    a: Vec<Vec2>,
    b: Vec<Vec2>,
}

/// World outline of body 2 of a pair into `out`.
fn partner_outline(model: &Model, state: &State, ws: &Workspace, p: Partner, out: &mut Vec<Vec2>) {
    match p {
        Partner::Vehicle(j) => {
            let w = &ws.vehicles[j];
            world_outline_sc(model, state, j, w.sin, w.cos, out);
        }
        Partner::Obstacle(k) => {
            out.clear();
            out.extend_from_slice(&model.obstacles[k].polygon);
        }
    }
}

/// Detect contacts after a step and exchange due impulses. Events and records are appended.
/// `ws` holds the kinematics (heading sines and cosines) of the current poses.
pub fn detect(
    model: &Model,
    state: &mut State,
    ws: &Workspace,
    pairs: &mut [Pair],
    scratch: &mut ContactScratch,
    impacts: &mut Vec<ImpactRecord>,
    events: &mut Vec<Event>,
) {
    let c = &model.contact;
    let t = state.time;
    let dt = model.options.dt;
    for pair in pairs.iter_mut() {
        // a pair is checked only while something of it moves or it is in contact
        let moving = !state.vehicles[pair.vehicle].at_rest
            || matches!(pair.partner, Partner::Vehicle(j) if !state.vehicles[j].at_rest);
        if !moving && pair.phase == PairPhase::Apart {
            continue;
        }
        if !c.enabled && !matches!(pair.phase, PairPhase::Separating { .. }) {
            continue;
        }
        // quick reject on bounding circles
        let p1 = state.vehicles[pair.vehicle].position_w;
        let r1 = model.vehicles[pair.vehicle].bounding_radius;
        let (p2, r2) = match pair.partner {
            Partner::Vehicle(j) => (state.vehicles[j].position_w, model.vehicles[j].bounding_radius),
            Partner::Obstacle(k) => (model.obstacles[k].centroid, model.obstacles[k].bounding_radius),
        };
        let overlap = if (p1 - p2).norm2() > (r1 + r2) * (r1 + r2) {
            None
        } else {
            let w = &ws.vehicles[pair.vehicle];
            world_outline_sc(model, state, pair.vehicle, w.sin, w.cos, &mut scratch.a);
            partner_outline(model, state, ws, pair.partner, &mut scratch.b);
            // separating axis: a cheap exact reject while the bodies are near but apart
            if geometry::convex_separated(&scratch.a, &scratch.b) {
                None
            } else {
                geometry::convex_overlap_summary(&scratch.a, &scratch.b)
            }
        };

        match (pair.phase, overlap) {
            (PairPhase::Apart, None) => {}
            (PairPhase::Apart, Some(ov)) => {
                events.push(Event {
                    time: t,
                    kind: EventKind::FirstContact {
                        vehicle: pair.vehicle,
                        partner: pair.partner,
                    },
                });
                // the struck face: least penetration while it is at most one step deep
                let least = geometry::least_penetration_face(&scratch.a, &scratch.b);
                let face = least.map(|f| f.0);
                let (point, normal) = frame(face, pair, scratch, &ov);
                // first touch inside the step: t − depth / approach speed (at most one step back)
                let approach = -approach_speed(model, state, pair, point, normal);
                let back = match least {
                    Some((_, depth)) if approach > 0.0 => (depth / approach).clamp(0.0, dt),
                    _ => 0.0,
                };
                pair.phase = PairPhase::Engaging {
                    since: t - back,
                    face,
                    last_area: ov.area,
                    last_point: point,
                    last_normal: normal,
                };
                if c.penetration_time < 0.5 * dt {
                    fire(model, state, pair, point, normal, ov.area, face, impacts, events);
                }
            }
            (PairPhase::Engaging { since, face, last_area, last_point, last_normal }, ov) => {
                match ov {
                    // maximum engagement: time elapsed, or the overlap stops growing
                    Some(ov) if t - since + 0.5 * dt >= c.penetration_time || ov.area < last_area => {
                        let (pt, n) = if ov.area < last_area {
                            (last_point, last_normal)
                        } else {
                            frame(face, pair, scratch, &ov)
                        };
                        fire(model, state, pair, pt, n, ov.area.max(last_area), face, impacts, events);
                    }
                    Some(ov) => {
                        let (point, normal) = frame(face, pair, scratch, &ov);
                        pair.phase = PairPhase::Engaging {
                            since,
                            face,
                            last_area: ov.area,
                            last_point: point,
                            last_normal: normal,
                        };
                    }
                    // contact lost before maximum engagement: exchange at the last overlap
                    None => {
                        fire(model, state, pair, last_point, last_normal, last_area, face, impacts, events);
                    }
                }
            }
            (PairPhase::Separating { .. }, None) => {
                pair.sustaining = false;
                events.push(Event {
                    time: t,
                    kind: EventKind::Separation {
                        vehicle: pair.vehicle,
                        partner: pair.partner,
                    },
                });
                pair.phase = PairPhase::Apart;
            }
            (PairPhase::Separating { since, area, face }, Some(ov)) => {
                // after an explicit impulse: the struck face at the first overlapping check
                let face = face.or_else(|| geometry::least_penetration_face(&scratch.a, &scratch.b).map(|f| f.0));
                pair.phase = PairPhase::Separating { since, area, face };
                if c.enabled && c.sustained == SustainedMode::PerStep {
                    sustain(model, state, pair, scratch, &ov, face, since);
                    continue;
                }
                if !c.enabled || t - since + 0.5 * dt < c.penetration_time {
                    continue;
                }
                let baseline = area.unwrap_or(ov.area);
                pair.phase = PairPhase::Separating { since, area: Some(baseline), face };
                // a faster approach, or any approach while the overlap deepens
                let threshold = if ov.area > baseline * (1.0 + CREEP_OVERLAP_GROWTH) {
                    0.0
                } else {
                    SECONDARY_APPROACH_SPEED
                };
                // secondary impact while still overlapping: only where the bodies approach
                let (point, normal) = frame(face, pair, scratch, &ov);
                match c.secondary_point {
                    SecondaryPoint::Centroid => {
                        if approach_speed(model, state, pair, point + c.point_offset, normal) < -threshold {
                            fire(model, state, pair, point, normal, ov.area, face, impacts, events);
                        }
                    }
                    SecondaryPoint::FastestApproach => {
                        secondary_fastest_approach(model, state, pair, scratch, normal, face, threshold, impacts, events);
                    }
                }
            }
        }
    }
}

/// Sequential plastic impulses per step while a contact persists after an impulse.
pub const SUSTAINED_PASSES: usize = 2;

/// [`SustainedMode::PerStep`]: resolve the persisting contact of `pair` for this step. The
/// manifold is up to two points on the line through the default impulse point parallel to
/// the struck face: the ends of the overlap polygon along the face (one point, the default
/// impulse point, when they coincide or there is no face). Where a point approaches (u·n < 0), a plastic impulse (ε = 0, inter-body μ, or
/// the impulse-ratio law) stops the approach; [`SUSTAINED_PASSES`] Gauss–Seidel passes over
/// the points. No event is recorded; the contact's duration, impulse and work accumulate
/// in `pair.sustained`. `since` is the time of the impulse this contact follows.
fn sustain(
    model: &Model,
    state: &mut State,
    pair: &mut Pair,
    scratch: &ContactScratch,
    ov: &geometry::OverlapSummary,
    face: Option<geometry::Face>,
    since: f64,
) {
    let c = &model.contact;
    let (centre, normal) = frame(face, pair, scratch, ov);
    // manifold: the overlap's extreme points along the face, on the line through the
    // default impulse point parallel to the face (the estimated crush surface, see
    // [`contact_frame`])
    let mut points = [centre; 2];
    let mut count = 1;
    if let Some(d) = face.and_then(|f| f.direction(&scratch.a, &scratch.b)) {
        if let Some((lo, hi)) = geometry::convex_overlap_extent(&scratch.a, &scratch.b, centre, d) {
            if hi - lo > 1e-6 && lo.is_finite() && hi.is_finite() {
                points = [centre + d * lo, centre + d * hi];
                count = 2;
            }
        }
    }
    let params = ImpactParams {
        restitution: 0.0,
        friction: c.friction,
        impulse_ratio: c.impulse_ratio,
    };
    let mut acted = false;
    let (mut impulse, mut normal_work, mut friction_work) = (Vec2::ZERO, 0.0, 0.0);
    for _ in 0..SUSTAINED_PASSES {
        for &p in &points[..count] {
            let point = p + c.point_offset;
            let n = effective_normal(model, state, pair, point, normal);
            let b1 = collision_body(model, state, Partner::Vehicle(pair.vehicle));
            let b2 = collision_body(model, state, pair.partner);
            let u = relative_velocity(&b1, &b2, point);
            if u.dot(n) >= 0.0 {
                continue;
            }
            let sol = collision::impulse(&b1, &b2, point, n, params);
            if sol.kind == ImpactKind::Separating {
                continue;
            }
            apply_to_state(state, pair, &sol);
            let b1 = collision_body(model, state, Partner::Vehicle(pair.vehicle));
            let b2 = collision_body(model, state, pair.partner);
            let u_after = relative_velocity(&b1, &b2, point);
            let t = n.perp();
            // work of each component: −P_k (u_k + u′_k) / 2
            normal_work += -0.5 * sol.impulse.dot(n) * (u.dot(n) + u_after.dot(n));
            friction_work += -0.5 * sol.impulse.dot(t) * (u.dot(t) + u_after.dot(t));
            impulse += sol.impulse;
            acted = true;
        }
    }
    if !acted {
        return;
    }
    let t = state.time;
    if !pair.sustaining {
        pair.sustaining = true;
        pair.sustained.push(SustainedContact {
            vehicle: pair.vehicle,
            partner: pair.partner,
            after_impulse_at: since,
            start: t,
            end: t,
            steps: 0,
            impulse: [0.0, 0.0],
            normal_work: 0.0,
            friction_work: 0.0,
        });
    }
    if let Some(rec) = pair.sustained.last_mut() {
        rec.end = t;
        rec.steps += 1;
        rec.impulse[0] += impulse.x;
        rec.impulse[1] += impulse.y;
        rec.normal_work += normal_work;
        rec.friction_work += friction_work;
    }
}

/// Add an impulse solution's velocity changes to the bodies of `pair`.
fn apply_to_state(state: &mut State, pair: &Pair, sol: &collision::ImpulseSolution) {
    let v = &mut state.vehicles[pair.vehicle];
    v.velocity_w += sol.dv1;
    v.yaw_rate += sol.dw1;
    v.at_rest = false;
    if let Partner::Vehicle(j) = pair.partner {
        let w = &mut state.vehicles[j];
        w.velocity_w += sol.dv2;
        w.yaw_rate += sol.dw2;
        w.at_rest = false;
    }
}

/// Every sustained contact of the run, by the time of the impulse it follows.
pub fn sustained_contacts(pairs: &[Pair]) -> Vec<SustainedContact> {
    let mut out: Vec<SustainedContact> = pairs.iter().flat_map(|p| p.sustained.iter().cloned()).collect();
    out.sort_by(|a, b| a.after_impulse_at.total_cmp(&b.after_impulse_at));
    out
}

/// Impulse point (before `point_offset`) and normal (from body 2 towards body 1) of the
/// overlap `ov` of the outlines in `scratch`: [`contact_frame`] on the struck face, or,
/// without a usable face, the overlap centroid and the plane of
/// [`geometry::convex_overlap`].
fn frame(face: Option<geometry::Face>, pair: &Pair, scratch: &ContactScratch, ov: &geometry::OverlapSummary) -> (Vec2, Vec2) {
    let rigid_b = matches!(pair.partner, Partner::Obstacle(_));
    face.and_then(|f| contact_frame(f, &scratch.a, &scratch.b, ov.centroid, rigid_b))
        .unwrap_or((ov.centroid, ov.plane_tangent.perp()))
}

/// The contact normal used at `point`: the fixed plane of the contact options (oriented by
/// the CG positions) when one is set, otherwise `normal`.
fn effective_normal(model: &Model, state: &State, pair: &Pair, point: Vec2, normal: Vec2) -> Vec2 {
    match model.contact.plane_tangent {
        Some(tangent) => {
            let b1 = collision_body(model, state, Partner::Vehicle(pair.vehicle));
            let b2 = collision_body(model, state, pair.partner);
            oriented_normal(tangent, &b1, &b2, point)
        }
        None => normal,
    }
}

/// Normal relative velocity (u·n, negative while approaching) of a pair at `point` with the
/// contact normal `normal` (or the fixed plane of the contact options).
fn approach_speed(model: &Model, state: &State, pair: &Pair, point: Vec2, normal: Vec2) -> f64 {
    let b1 = collision_body(model, state, Partner::Vehicle(pair.vehicle));
    let b2 = collision_body(model, state, pair.partner);
    let n = effective_normal(model, state, pair, point, normal);
    relative_velocity(&b1, &b2, point).dot(n)
}

/// Most impulses one secondary check of [`SecondaryPoint::FastestApproach`] exchanges.
pub const SECONDARY_PASSES: usize = 4;

/// [`SecondaryPoint::FastestApproach`]: while some point of the overlap (a vertex or the
/// centroid) approaches faster than `threshold` along `normal`, exchange an impulse at the
/// fastest one, up to [`SECONDARY_PASSES`] times. The pair's outlines are in `scratch`.
#[allow(clippy::too_many_arguments)]
fn secondary_fastest_approach(
    model: &Model,
    state: &mut State,
    pair: &mut Pair,
    scratch: &ContactScratch,
    normal: Vec2,
    face: Option<geometry::Face>,
    threshold: f64,
    impacts: &mut Vec<ImpactRecord>,
    events: &mut Vec<Event>,
) {
    let Some(ov) = geometry::convex_overlap(&scratch.a, &scratch.b) else {
        return;
    };
    let offset = model.contact.point_offset;
    for _ in 0..SECONDARY_PASSES {
        let fastest = ov
            .polygon
            .iter()
            .copied()
            .chain(std::iter::once(ov.centroid))
            .map(|p| (p, approach_speed(model, state, pair, p + offset, normal)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match fastest {
            Some((point, u_n)) if u_n < -threshold && pair.impulses < MAX_IMPULSES_PER_PAIR => {
                fire(model, state, pair, point, normal, ov.area, face, impacts, events);
            }
            _ => return,
        }
    }
}

/// Exchange an automatic impulse for `pair` at `point` (before `point_offset`) with contact
/// normal `normal` (from body 2 towards body 1); `area` is the overlap area there and
/// `face` the struck face of this contact.
#[allow(clippy::too_many_arguments)]
fn fire(
    model: &Model,
    state: &mut State,
    pair: &mut Pair,
    point: Vec2,
    normal: Vec2,
    area: f64,
    face: Option<geometry::Face>,
    impacts: &mut Vec<ImpactRecord>,
    events: &mut Vec<Event>,
) {
    let c = &model.contact;
    pair.phase = PairPhase::Separating { since: state.time, area: Some(area), face };
    pair.sustaining = false;
    if pair.impulses >= MAX_IMPULSES_PER_PAIR {
        return;
    }
    pair.impulses += 1;
    let point = point + c.point_offset;
    let normal = effective_normal(model, state, pair, point, normal);
    let params = ImpactParams {
        restitution: c.restitution,
        friction: c.friction,
        impulse_ratio: c.impulse_ratio,
    };
    let rec = exchange_impulse_along(model, state, pair.vehicle, pair.partner, point, normal, params, true);
    push_impact(rec, impacts, events);
    if pair.impulses == MAX_IMPULSES_PER_PAIR {
        events.push(Event {
            time: state.time,
            kind: EventKind::Diagnostic {
                vehicle: Some(pair.vehicle),
                message: format!(
                    "pair {} / {:?}: {MAX_IMPULSES_PER_PAIR} impulses exchanged, no further impulses for it",
                    pair.vehicle, pair.partner
                ),
            },
        });
    }
}

/// Append an impact record and its event.
pub fn push_impact(rec: ImpactRecord, impacts: &mut Vec<ImpactRecord>, events: &mut Vec<Event>) {
    events.push(Event {
        time: rec.time,
        kind: EventKind::Impulse { impact: impacts.len() },
    });
    if !rec.flags.is_empty() {
        events.push(Event {
            time: rec.time,
            kind: EventKind::Diagnostic {
                vehicle: Some(rec.vehicle),
                message: format!("impact {}: guards fired: {}", impacts.len(), rec.flags.join(", ")),
            },
        });
    }
    impacts.push(rec);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pdof_of_frontal_force_is_twelve_oclock() {
        // force pointing rearward on a vehicle heading +X
        let (deg, clock) = pdof(Vec2::new(-1.0, 0.0), 0.0);
        assert!(deg.abs() < 1e-12);
        assert_eq!(clock, 12);
    }

    #[test]
    fn pdof_of_right_side_force_is_three_oclock() {
        // force from the right side pushes towards +y (left)
        let (deg, clock) = pdof(Vec2::new(0.0, 1.0), 0.0);
        assert!((deg - 90.0).abs() < 1e-9);
        assert_eq!(clock, 3);
        // same in a vehicle heading +Y: body left is world −X
        let (deg, _) = pdof(Vec2::new(-1.0, 0.0), std::f64::consts::FRAC_PI_2);
        assert!((deg - 90.0).abs() < 1e-9);
    }
}
