//! Force-based impact: CRASH3 linear crush stiffness (A, B) over a line contact, integrated
//! through the contact in sub-steps, as the alternative to the instantaneous impulse of
//! `collision.rs` for an explicit impact (`impacts[i].model: stiffness`).
//!
//! # References
//! - K. L. Campbell, *Energy basis for collision severity*, SAE 740565, 1974 (force per unit
//!   width linear in crush).
//! - R. R. McHenry, *The Algorithms of CRASH*; NHTSA, *CRASH3 User's Guide and Technical
//!   Manual*, DOT HS 805 732, 1981 (the A, B coefficients, crush profile C1..C6).
//! - `docs/methods.md` §1.5 (this model: equations, series rule, unloading rule).
//!
//! # Model
//! The contact is a segment of width w on the contact plane, centred at the impact point,
//! along the plane tangent, cut into N equal pieces; station i sits at the centre of piece i.
//! Poses are held fixed through the contact (as for an impulse); the velocities change.
//! The mutual approach at a station is δᵢ = ∫ −u_n,i dt, u_n,i the normal relative velocity
//! of body 1 with respect to body 2 there (n from body 2 towards body 1).
//!
//! - **Loading** (δ at or above its maximum so far): force per unit width p = A + B·c on each
//!   face; in series the same p acts on both faces and c₁ + c₂ = δ. A face crushes only
//!   where p exceeds its A: c_k(p) = max(0, (p − A_k)/B_k). So p(δ) = A_lo + B_lo δ up to the
//!   knee δ_k = (A_hi − A_lo)/B_lo (the face with the lower A alone crushes), then
//!   p = A_hi + B_s (δ − δ_k) with B_s = B₁B₂/(B₁ + B₂). A rigid obstacle does not crush:
//!   p = A₁ + B₁ δ. p = 0 for δ ≤ 0.
//! - **Unloading** (δ below its maximum δ_max): a straight line from (δ_max, p_max) with
//!   slope k_u = p_max² / (2 ε² E), E = ∫₀^δ_max p dδ the energy per width absorbed on
//!   loading, so the elastic energy returned p_max²/(2 k_u) is ε² E; p = max(0,
//!   p_max − k_u (δ_max − δ)). ε = 0: p = 0 at once. Reloading below δ_max follows the same
//!   line. Residual crush δ_res = δ_max − p_max / k_u (≥ 0), split between the faces in
//!   proportion to their crush at δ_max (the unloading also takes Δδ in that proportion).
//! - **Friction** at each station: Coulomb, |f_t| ≤ μ f_n, against the tangential relative
//!   velocity at the start of the sub-step; the tangential force is also capped at the one
//!   that would just stop the station's sliding within the sub-step, shared equally among
//!   the stations in contact, so friction cannot reverse the sliding.
//! - **Integration**: the trapezoidal rule on the velocities V and approaches δ,
//!   V′ = V + h M⁻¹ Σ Gᵢᵀ (fᵢ(δ) + fᵢ(δ′))/2, δ′ = δ − h (u_n(V) + u_n(V′))/2, solved by a
//!   few fixed-point passes. The kinetic energy lost in a sub-step is then exactly
//!   Σ f̄ᵢ Δδᵢ − Σ P_t,i ū_t,i (crush work + friction work) whatever the passes converged
//!   to, so the crush energies and friction work add up to the energy lost to round-off.
//! - **End**: when every station has unloaded to p = 0 and no station approaches, or at
//!   [`MAX_CONTACT_DURATION_S`] (the pulse says `capped`).
//!
//! # Known differences
//! - The crush profile stations are the centres of N equal pieces of the damage width, not
//!   the CRASH3 points C1..C6 that include both ends.
//! - CRASH3's residual-crush energy includes the threshold G = A²/(2B) (no residual crush
//!   below it); here p jumps to A at first touch and the crush is the dynamic one.
//! - Positions are frozen: no change of the contact geometry, no secondary contact as the
//!   bodies rotate; detected (automatic) impacts stay with the impulse laws.
//!
//! # Parameters
//! | symbol | field | meaning | unit |
//! | --- | --- | --- | --- |
//! | w | [`StiffnessModel::width_m`] | damage width | m |
//! | N | [`StiffnessModel::stations`] | stations across the width | – |
//! | h | [`StiffnessModel::substep_s`] | integration sub-step | s |
//! | A | [`CrushFace::a_n_per_m`] | force per width at zero crush | N/m |
//! | B | [`CrushFace::b_n_per_m2`] | force per width per crush | N/m² |
//! | ε | `restitution` of the impact | energy returned = ε² × absorbed, per station | – |
//! | μ | `friction` of the impact | inter-body friction | – |

use crate::collision::{self, ImpactBody, ImpactFlags, ImpulseSolution};
use crate::geometry::Vec2;
use crate::results::{ImpactKind, ImpactPulse};

/// Stations across the damage width by default (as the six points C1..C6 of CRASH3).
pub const DEFAULT_STATIONS: usize = 6;
/// Default integration sub-step, s.
pub const DEFAULT_SUBSTEP_S: f64 = 1.0e-4;
/// Most stations a contact may have.
pub const MAX_STATIONS: usize = 50;
/// Largest sub-step, s.
pub const MAX_SUBSTEP_S: f64 = 0.01;
/// Smallest sub-step, s: at most 10⁶ sub-steps over [`MAX_CONTACT_DURATION_S`].
pub const MIN_SUBSTEP_S: f64 = 5.0e-7;
/// Longest contact integrated, s; a contact still loaded then ends with `capped`.
pub const MAX_CONTACT_DURATION_S: f64 = 0.5;
/// Interval of the recorded pulse samples, s (every sub-step if the sub-step is longer).
pub const PULSE_SAMPLE_INTERVAL_S: f64 = 1.0e-3;
/// Fixed-point passes of the trapezoidal sub-step.
const IMPLICIT_PASSES: usize = 4;

/// CRASH3 linear crush stiffness of one vehicle face: p = A + B·c.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrushFace {
    /// A: force per unit width at zero crush, N/m (≥ 0).
    pub a_n_per_m: f64,
    /// B: force per unit width per metre of crush, N/m² (> 0).
    pub b_n_per_m2: f64,
}

/// The fixed model of one stiffness impact (validated in `model.rs`).
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessModel {
    /// Damage width w, m.
    pub width_m: f64,
    /// Stations N across the width.
    pub stations: usize,
    /// Sub-step h, s.
    pub substep_s: f64,
    /// Body 1's struck face.
    pub face1: CrushFace,
    /// Body 2's struck face; `None` for a rigid obstacle.
    pub face2: Option<CrushFace>,
}

/// The contact line of an impact: centre point, station axis and contact normal.
#[derive(Debug, Clone, Copy)]
pub struct ContactLine {
    /// Impact point (centre of the damage width), world, m.
    pub point: Vec2,
    /// Unit tangent of the contact plane (the spec's `plane_angle`): stations run from
    /// −w/2 to +w/2 along it, so C1 is at the −tangent end.
    pub tangent: Vec2,
    /// Unit normal from body 2 towards body 1.
    pub normal: Vec2,
}

/// What a stiffness impact produced: the net effect in the form of an impulse solution
/// (so the impact record is filled as for the impulse laws) and the pulse.
#[derive(Debug, Clone)]
pub struct StiffnessSolution {
    /// Net impulse, velocity changes, energy, impulse ratios.
    pub solution: ImpulseSolution,
    /// Force and Δv histories, crush, energies.
    pub pulse: ImpactPulse,
}

impl StiffnessModel {
    /// The two faces ordered by A (lower first), or `None` for a rigid partner.
    fn ordered_faces(&self) -> Option<(CrushFace, CrushFace, bool)> {
        let f2 = self.face2?;
        // (lower-A face, higher-A face, whether the lower-A face is body 1's)
        Some(if self.face1.a_n_per_m <= f2.a_n_per_m { (self.face1, f2, true) } else { (f2, self.face1, false) })
    }

    /// Loading pressure p(δ) at mutual crush δ, N/m (0 for δ ≤ 0).
    pub fn loading_pressure(&self, delta_m: f64) -> f64 {
        if delta_m <= 0.0 {
            return 0.0;
        }
        match self.ordered_faces() {
            // p = A₁ + B₁ δ
            None => self.face1.a_n_per_m + self.face1.b_n_per_m2 * delta_m,
            Some((lo, hi, _)) => {
                // knee δ_k = (A_hi − A_lo) / B_lo, where the stiffer-threshold face starts to crush
                let knee = (hi.a_n_per_m - lo.a_n_per_m) / lo.b_n_per_m2;
                if delta_m <= knee {
                    lo.a_n_per_m + lo.b_n_per_m2 * delta_m
                } else {
                    // B_s = B₁B₂ / (B₁ + B₂)
                    let b_series = lo.b_n_per_m2 * hi.b_n_per_m2 / (lo.b_n_per_m2 + hi.b_n_per_m2);
                    hi.a_n_per_m + b_series * (delta_m - knee)
                }
            }
        }
    }

    /// Energy per unit width absorbed on loading from 0 to δ, ∫₀^δ p dδ, J/m.
    pub fn loading_energy(&self, delta_m: f64) -> f64 {
        if delta_m <= 0.0 {
            return 0.0;
        }
        // ∫ (A + B x) dx = A δ + B δ²/2
        let linear = |a: f64, b: f64, d: f64| a * d + 0.5 * b * d * d;
        match self.ordered_faces() {
            None => linear(self.face1.a_n_per_m, self.face1.b_n_per_m2, delta_m),
            Some((lo, hi, _)) => {
                let knee = (hi.a_n_per_m - lo.a_n_per_m) / lo.b_n_per_m2;
                if delta_m <= knee {
                    linear(lo.a_n_per_m, lo.b_n_per_m2, delta_m)
                } else {
                    let b_series = lo.b_n_per_m2 * hi.b_n_per_m2 / (lo.b_n_per_m2 + hi.b_n_per_m2);
                    linear(lo.a_n_per_m, lo.b_n_per_m2, knee) + linear(hi.a_n_per_m, b_series, delta_m - knee)
                }
            }
        }
    }

    /// Each face's crush [c₁, c₂] on the loading curve at mutual crush δ > 0 (c₁ + c₂ = δ).
    fn loading_crush(&self, delta_m: f64) -> [f64; 2] {
        match self.ordered_faces() {
            None => [delta_m, 0.0],
            Some((_, hi, lo_is_body1)) => {
                // c_hi = max(0, (p − A_hi) / B_hi), c_lo = δ − c_hi
                let p = self.loading_pressure(delta_m);
                let c_hi = ((p - hi.a_n_per_m) / hi.b_n_per_m2).max(0.0);
                let c_lo = delta_m - c_hi;
                if lo_is_body1 {
                    [c_lo, c_hi]
                } else {
                    [c_hi, c_lo]
                }
            }
        }
    }

    /// Shares [s₁, s₂] (sum 1) in which the faces take a change of δ below δ_max: their
    /// crush at δ_max over δ_max, or the initial loading slope before any crush.
    fn unloading_shares(&self, delta_max_m: f64) -> [f64; 2] {
        if delta_max_m > 0.0 {
            let c = self.loading_crush(delta_max_m);
            return [c[0] / delta_max_m, c[1] / delta_max_m];
        }
        match self.ordered_faces() {
            None => [1.0, 0.0],
            Some((lo, hi, lo_is_body1)) => {
                // equal A: both crush from the start, c_lo/δ = B_hi/(B_lo + B_hi)
                let s_lo = if hi.a_n_per_m > lo.a_n_per_m {
                    1.0
                } else {
                    hi.b_n_per_m2 / (lo.b_n_per_m2 + hi.b_n_per_m2)
                };
                if lo_is_body1 {
                    [s_lo, 1.0 - s_lo]
                } else {
                    [1.0 - s_lo, s_lo]
                }
            }
        }
    }

    /// Each face's crush [c₁, c₂] at mutual crush δ with maximum so far δ_max (c₁ + c₂ = δ).
    fn face_crush(&self, delta_m: f64, delta_max_m: f64) -> [f64; 2] {
        if delta_m >= delta_max_m && delta_m > 0.0 {
            return self.loading_crush(delta_m);
        }
        let at_max = if delta_max_m > 0.0 { self.loading_crush(delta_max_m) } else { [0.0, 0.0] };
        let s = self.unloading_shares(delta_max_m);
        let back = delta_max_m - delta_m;
        [at_max[0] - s[0] * back, at_max[1] - s[1] * back]
    }

    /// Unloading slope k_u = p_max² / (2 ε² E) from δ_max, N/m²; infinite for ε = 0.
    fn unloading_slope(&self, delta_max_m: f64, restitution: f64) -> f64 {
        let p_max = self.loading_pressure(delta_max_m);
        let absorbed = self.loading_energy(delta_max_m);
        let k = p_max * p_max / (2.0 * restitution * restitution * absorbed);
        if k.is_nan() {
            f64::INFINITY
        } else {
            k
        }
    }

    /// Pressure p at mutual crush δ with maximum so far δ_max, N/m: the loading curve at or
    /// above δ_max, the unloading line below it.
    pub fn pressure(&self, delta_m: f64, delta_max_m: f64, restitution: f64) -> f64 {
        if delta_m <= 0.0 {
            return 0.0;
        }
        if delta_m >= delta_max_m {
            return self.loading_pressure(delta_m);
        }
        if restitution <= 0.0 {
            return 0.0;
        }
        // p = max(0, p_max − k_u (δ_max − δ))
        let p_max = self.loading_pressure(delta_max_m);
        let k_u = self.unloading_slope(delta_max_m, restitution);
        (p_max - k_u * (delta_max_m - delta_m)).max(0.0)
    }

    /// Residual crush δ_max − p_max / k_u (≥ 0) after unloading from δ_max, m.
    pub fn residual_crush(&self, delta_max_m: f64, restitution: f64) -> f64 {
        if delta_max_m <= 0.0 {
            return 0.0;
        }
        let p_max = self.loading_pressure(delta_max_m);
        let k_u = self.unloading_slope(delta_max_m, restitution);
        (delta_max_m - p_max / k_u).max(0.0)
    }
}

/// One station of the contact line: fixed geometry and its changing crush state.
#[derive(Debug, Clone, Copy)]
struct Station {
    /// Lever arm from body 1's CG to the station, m.
    arm1: Vec2,
    /// Lever arm from body 2's CG (or the obstacle's centroid), m.
    arm2: Vec2,
    /// Tangential compliance at the station, Δu_t = K_tt P_t, 1/kg.
    k_tt: f64,
    /// Mutual approach δ, m.
    delta_m: f64,
    /// Largest δ so far, m.
    delta_max_m: f64,
    /// Normal force at the current δ, N.
    force_n: f64,
}

/// Velocities of both bodies during the contact.
#[derive(Debug, Clone, Copy)]
struct Velocities {
    v1: Vec2,
    w1: f64,
    v2: Vec2,
    w2: f64,
}

impl Velocities {
    /// Relative velocity of body 1 w.r.t. body 2 at a station, world, m/s.
    fn relative(&self, s: &Station) -> Vec2 {
        (self.v1 + s.arm1.perp() * self.w1) - (self.v2 + s.arm2.perp() * self.w2)
    }
}

/// The forces of one sub-step at every station (normal along n, tangential along t).
#[derive(Debug, Clone, Default)]
struct StepForces {
    normal_n: Vec<f64>,
    tangent_n: Vec<f64>,
    /// Friction at the cone limit (sliding) at this station.
    limited: Vec<bool>,
}

/// Kinetic energy of a body with inverse mass and inertia (fixed parts contribute 0), J.
fn kinetic_energy(b: &ImpactBody, v: Vec2, w: f64) -> f64 {
    let translation = if b.inv_mass > 0.0 { 0.5 * v.norm2() / b.inv_mass } else { 0.0 };
    let rotation = if b.inv_inertia > 0.0 { 0.5 * w * w / b.inv_inertia } else { 0.0 };
    translation + rotation
}

/// Velocities after the station forces act for `h` seconds.
fn apply_forces([b1, b2]: [&ImpactBody; 2], start: &Velocities, stations: &[Station], f: &StepForces, n: Vec2, t: Vec2, h: f64) -> Velocities {
    let mut out = *start;
    for (s, (&fn_, &ft)) in stations.iter().zip(f.normal_n.iter().zip(&f.tangent_n)) {
        // impulse on body 1 P = (f_n n + f_t t) h; body 2 gets −P
        let p = (n * fn_ + t * ft) * h;
        out.v1 += p * b1.inv_mass;
        out.w1 += b1.inv_inertia * s.arm1.cross(p);
        out.v2 -= p * b2.inv_mass;
        out.w2 -= b2.inv_inertia * s.arm2.cross(p);
    }
    out
}

/// Friction force at a station, N: Coulomb |f_t| ≤ μ f_n against the tangential velocity
/// u_t, capped at the force that would stop the sliding in one sub-step when `active`
/// stations share it. Returns (force, at the cone limit); a sticking force below 10⁻⁹ f_n
/// (round-off of a head-on contact) does not count as sliding.
fn friction_force(u_t: f64, k_tt: f64, active: usize, mu: f64, normal_n: f64, h: f64) -> (f64, bool) {
    if active == 0 || normal_n <= 0.0 {
        return (0.0, false);
    }
    // f_stick = −u_t / (K_tt N_active h)
    let stick = -u_t / (k_tt * active as f64 * h);
    let limit_n = mu * normal_n;
    if stick.abs() > limit_n {
        (limit_n.copysign(stick), stick.abs() > 1e-9 * normal_n)
    } else {
        (stick, false)
    }
}

/// Integrate a stiffness impact between body 1 and body 2 on `line` with restitution ε and
/// friction μ (both as validated; ε clamped to [0, 1], μ to ≥ 0). Never panics; degenerate
/// input gives no impulse with the `degenerate` flag.
pub fn solve(model: &StiffnessModel, b1: &ImpactBody, b2: &ImpactBody, line: ContactLine, restitution: f64, friction: f64) -> StiffnessSolution {
    let n_stations = model.stations.max(1);
    let h = model.substep_s;
    let e = if restitution.is_finite() { restitution.clamp(0.0, 1.0) } else { 0.0 };
    let mu = if friction.is_finite() { friction.max(0.0) } else { 0.0 };
    let (n, axis) = (line.normal, line.tangent);
    // friction frame as in collision.rs: t = ẑ × n
    let t = n.perp();
    let vehicles = if b2.inv_mass > 0.0 { 2 } else { 1 };
    let start = Velocities { v1: b1.velocity, w1: b1.yaw_rate, v2: b2.velocity, w2: b2.yaw_rate };
    let u_before = start.relative(&station(b1, b2, line.point, n));
    let inputs_ok = [b1.inv_mass, b1.inv_inertia, b2.inv_mass, b2.inv_inertia].iter().all(|x| x.is_finite() && *x >= 0.0)
        && b1.velocity.is_finite() && b2.velocity.is_finite() && b1.cg.is_finite() && b2.cg.is_finite()
        && b1.yaw_rate.is_finite() && b2.yaw_rate.is_finite() && line.point.is_finite() && n.is_finite()
        && axis.is_finite() && h > 0.0 && h.is_finite() && model.width_m > 0.0;

    // stations at the centres of N equal pieces of the width, C1 at the −tangent end
    let piece_m = model.width_m / n_stations as f64;
    let mut stations: Vec<Station> = (0..n_stations)
        .map(|j| {
            let s = -0.5 * model.width_m + (j as f64 + 0.5) * piece_m;
            station(b1, b2, line.point + axis * s, n)
        })
        .collect();
    let mut pulse = ImpactPulse::empty(vehicles, n_stations);
    let approaching = stations.iter().any(|s| start.relative(s).dot(n) < 0.0);
    if !inputs_ok || !approaching {
        let flags = if inputs_ok { ImpactFlags::default() } else { collision::degenerate_flags() };
        return StiffnessSolution { solution: collision::no_impulse(u_before.dot(n), flags), pulse };
    }

    let max_steps = (MAX_CONTACT_DURATION_S / h).ceil() as u64;
    let sample_every = ((PULSE_SAMPLE_INTERVAL_S / h).round() as u64).max(1);
    let mut vel = start;
    let mut crush = vec![[0.0_f64; 2]; n_stations];
    let mut crush_energy_j = [0.0_f64; 2];
    let mut friction_work_j = 0.0;
    let mut impulse = Vec2::ZERO;
    let mut forces = StepForces {
        normal_n: vec![0.0; n_stations],
        tangent_n: vec![0.0; n_stations],
        limited: vec![false; n_stations],
    };
    let mut delta_end = vec![0.0_f64; n_stations];
    let (mut peak_force_n, mut sliding_at_peak) = (0.0_f64, false);
    let (mut max_crush_m, mut time_of_max_s, mut last_loaded_s) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut steps = 0_u64;
    pulse.push_sample(0.0, 0.0, &start, &start, vehicles);

    loop {
        if steps >= max_steps {
            pulse.capped = true;
            break;
        }
        let u0: Vec<Vec2> = stations.iter().map(|s| vel.relative(s)).collect();

        // predictor: δ′ from the velocities at the start of the sub-step
        for ((d, s), u) in delta_end.iter_mut().zip(&stations).zip(&u0) {
            *d = s.delta_m - h * u.dot(n);
        }
        // trapezoidal passes: forces from δ and δ′, velocities, δ′ from the mean velocity
        let mut next = vel;
        for _ in 0..IMPLICIT_PASSES {
            for (i, s) in stations.iter().enumerate() {
                let d = delta_end[i];
                // f̄ = (f(δ) + f(δ′)) / 2, f = p w / N
                let f_end = model.pressure(d, s.delta_max_m.max(d), e) * piece_m;
                forces.normal_n[i] = 0.5 * (s.force_n + f_end);
            }
            let active = forces.normal_n.iter().filter(|&&f| f > 0.0).count();
            for (i, s) in stations.iter().enumerate() {
                let (ft, limited) = friction_force(u0[i].dot(t), s.k_tt, active, mu, forces.normal_n[i], h);
                forces.tangent_n[i] = ft;
                forces.limited[i] = limited;
            }
            next = apply_forces([b1, b2], &vel, &stations, &forces, n, t, h);
            for (i, s) in stations.iter().enumerate() {
                // δ′ = δ − h (u_n + u′_n) / 2
                let u_mean = 0.5 * (u0[i] + next.relative(s));
                delta_end[i] = s.delta_m - h * u_mean.dot(n);
            }
        }

        // commit: work per face, friction work, impulse, station state
        let mut total_force_n = 0.0;
        let mut separating = true;
        for (i, s) in stations.iter_mut().enumerate() {
            let u_mean = 0.5 * (u0[i] + next.relative(s));
            let d = delta_end[i];
            let d_max = s.delta_max_m.max(d);
            let c_new = model.face_crush(d, d_max);
            // crush work f̄ Δc_k on each face (Σ_k Δc_k = Δδ)
            for k in 0..2 {
                crush_energy_j[k] += forces.normal_n[i] * (c_new[k] - crush[i][k]);
            }
            // friction work −P_t ū_t
            friction_work_j -= forces.tangent_n[i] * h * u_mean.dot(t);
            impulse += (n * forces.normal_n[i] + t * forces.tangent_n[i]) * h;
            crush[i] = c_new;
            s.delta_m = d;
            s.delta_max_m = d_max;
            s.force_n = model.pressure(d, d_max, e) * piece_m;
            total_force_n += s.force_n;
            separating &= s.force_n == 0.0 && next.relative(s).dot(n) >= 0.0;
        }
        vel = next;
        steps += 1;
        let time_s = steps as f64 * h;

        // bookkeeping: peak force (of the sub-step's mean forces f̄) and whether the contact
        // slid there, maximum crush, samples
        let step_force_n: f64 = forces.normal_n.iter().sum();
        if step_force_n > peak_force_n {
            peak_force_n = step_force_n;
            let sliding_n: f64 = forces.normal_n.iter().zip(&forces.limited).filter(|(_, &l)| l).map(|(f, _)| f).sum();
            sliding_at_peak = sliding_n > 0.5 * step_force_n;
        }
        if step_force_n > 0.0 || total_force_n > 0.0 {
            last_loaded_s = time_s;
        }
        let deepest = stations.iter().map(|s| s.delta_m).fold(f64::NEG_INFINITY, f64::max);
        if deepest > max_crush_m {
            max_crush_m = deepest;
            time_of_max_s = time_s;
        }
        if steps.is_multiple_of(sample_every) || separating {
            pulse.push_sample(time_s, total_force_n, &start, &vel, vehicles);
        }
        if separating {
            break;
        }
    }

    // residual crush per face, split as the unloading shares at δ_max
    for (j, s) in stations.iter().enumerate() {
        let residual = model.residual_crush(s.delta_max_m, e);
        let shares = model.unloading_shares(s.delta_max_m);
        for (profile, share) in pulse.residual_crush_m.iter_mut().zip(shares) {
            profile[j] = residual * share;
        }
    }
    pulse.duration_s = last_loaded_s;
    pulse.time_of_max_crush_s = time_of_max_s;
    pulse.max_crush_m = max_crush_m;
    pulse.crush_energy_j = crush_energy_j[..vehicles].to_vec();
    pulse.friction_work_j = friction_work_j;
    pulse.substeps = steps;

    let solution = net_solution(b1, b2, line, &start, &vel, impulse, sliding_at_peak);
    if !solution.impulse.is_finite() {
        return StiffnessSolution {
            solution: collision::no_impulse(u_before.dot(n), collision::degenerate_flags()),
            pulse: ImpactPulse::empty(vehicles, n_stations),
        };
    }
    StiffnessSolution { solution, pulse }
}

/// A station at `position` with its lever arms and tangential compliance.
fn station(b1: &ImpactBody, b2: &ImpactBody, position: Vec2, n: Vec2) -> Station {
    let (arm1, arm2) = (position - b1.cg, position - b2.cg);
    // K_tt = 1/m₁ + 1/m₂ + d₁n²/I₁ + d₂n²/I₂, d_kn = r_k·n
    let k_tt = b1.inv_mass + b2.inv_mass + b1.inv_inertia * arm1.dot(n).powi(2) + b2.inv_inertia * arm2.dot(n).powi(2);
    Station { arm1, arm2, k_tt, delta_m: 0.0, delta_max_m: 0.0, force_n: 0.0 }
}

/// The contact's net effect as an [`ImpulseSolution`]: impulse, Δv, energy lost, normal
/// velocities and impulse ratios at the impact point.
fn net_solution(b1: &ImpactBody, b2: &ImpactBody, line: ContactLine, start: &Velocities, end: &Velocities, impulse: Vec2, sliding: bool) -> ImpulseSolution {
    let n = line.normal;
    let centre = station(b1, b2, line.point, n);
    let (u_before, u_after) = (start.relative(&centre), end.relative(&centre));
    // E_d = T − T′
    let energy = kinetic_energy(b1, start.v1, start.w1) + kinetic_energy(b2, start.v2, start.w2)
        - kinetic_energy(b1, end.v1, end.w1)
        - kinetic_energy(b2, end.v2, end.w2);
    let (un, un_after) = (u_before.dot(n), u_after.dot(n));
    let pn = impulse.dot(n);
    let exchanged = pn > 0.0;
    // kinematic restitution at the impact point, for Brach's μ₀
    let e_kin = if un < 0.0 { (-un_after / un).clamp(0.0, 1.0) } else { 0.0 };
    ImpulseSolution {
        impulse,
        kind: match (exchanged, sliding) {
            (false, _) => ImpactKind::Separating,
            (true, true) => ImpactKind::Sliding,
            (true, false) => ImpactKind::Full,
        },
        flags: ImpactFlags::default(),
        normal_velocity_before: un,
        normal_velocity_after: un_after,
        energy_dissipated: energy.max(0.0),
        dv1: end.v1 - start.v1,
        dw1: end.w1 - start.w1,
        dv2: end.v2 - start.v2,
        dw2: end.w2 - start.w2,
        critical_impulse_ratio: if exchanged { collision::critical_impulse_ratio(b1, b2, line.point, n, e_kin) } else { None },
        impulse_ratio: exchanged.then(|| impulse.dot(n.perp()) / pn),
    }
}

impl ImpactPulse {
    /// A pulse with no samples for `vehicles` bodies and `stations` stations.
    fn empty(vehicles: usize, stations: usize) -> Self {
        ImpactPulse {
            time_s: Vec::new(),
            normal_force_n: Vec::new(),
            delta_v_w: vec![Vec::new(); vehicles],
            duration_s: 0.0,
            time_of_max_crush_s: 0.0,
            max_crush_m: 0.0,
            residual_crush_m: vec![vec![0.0; stations]; vehicles],
            crush_energy_j: vec![0.0; vehicles],
            friction_work_j: 0.0,
            substeps: 0,
            capped: false,
        }
    }

    /// Record one sample: time from the impact, total normal force, Δv of each body.
    fn push_sample(&mut self, time_s: f64, force_n: f64, start: &Velocities, now: &Velocities, vehicles: usize) {
        self.time_s.push(time_s);
        self.normal_force_n.push(force_n);
        self.delta_v_w[0].push((now.v1 - start.v1).to_array());
        if vehicles > 1 {
            self.delta_v_w[1].push((now.v2 - start.v2).to_array());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(f1: (f64, f64), f2: Option<(f64, f64)>) -> StiffnessModel {
        let face = |(a, b): (f64, f64)| CrushFace { a_n_per_m: a, b_n_per_m2: b };
        StiffnessModel { width_m: 1.5, stations: 6, substep_s: 1e-4, face1: face(f1), face2: f2.map(face) }
    }

    #[test]
    fn series_pressure_is_equal_on_both_faces() {
        let m = model((40_000.0, 300_000.0), Some((80_000.0, 900_000.0)));
        for &d in &[0.01, 0.1, 0.13, 0.2, 0.6] {
            let p = m.loading_pressure(d);
            let c = m.loading_crush(d);
            assert!((c[0] + c[1] - d).abs() < 1e-12);
            assert!(c[0] >= 0.0 && c[1] >= 0.0);
            // a face that crushes carries p = A + B c
            assert!((40_000.0 + 300_000.0 * c[0] - p).abs() < 1e-6 * p);
            if c[1] > 0.0 {
                assert!((80_000.0 + 900_000.0 * c[1] - p).abs() < 1e-6 * p);
            } else {
                assert!(p <= 80_000.0 + 1e-9);
            }
        }
    }

    #[test]
    fn loading_energy_is_the_integral_of_pressure() {
        let m = model((40_000.0, 300_000.0), Some((80_000.0, 900_000.0)));
        let d = 0.5;
        let n = 200_000;
        let numeric: f64 = (0..n).map(|i| m.loading_pressure((i as f64 + 0.5) * d / n as f64) * d / n as f64).sum();
        assert!((numeric - m.loading_energy(d)).abs() < 1e-6 * numeric);
    }

    #[test]
    fn unloading_returns_eps_squared_of_the_absorbed_energy() {
        let m = model((40_000.0, 300_000.0), None);
        let (d_max, e) = (0.4, 0.3);
        let res = m.residual_crush(d_max, e);
        let returned = 0.5 * m.loading_pressure(d_max) * (d_max - res);
        assert!((returned - e * e * m.loading_energy(d_max)).abs() < 1e-9 * returned);
        assert_eq!(m.pressure(0.39, d_max, 0.0), 0.0);
        assert_eq!(m.residual_crush(d_max, 0.0), d_max);
    }
}
