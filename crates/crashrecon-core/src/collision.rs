//! Kudlich–Slibar planar impulse: an instantaneous point impulse between two rigid bodies
//! with restitution and inter-body friction, as in PC-Crash and Virtual CRASH.
//!
//! # References
//! - W. Steffan, A. Moser, *The Collision and Trajectory Models of PC-CRASH*, SAE 960886,
//!   1996 (momentum-based, restitution instead of crush stiffness, inter-vehicle friction).
//! - H. Kudlich, *Beitrag zur Mechanik des Kraftfahrzeug-Verkehrsunfalls*, Dissertation,
//!   TU Wien, 1966.
//! - A. Slibar, impacts of free and guided bodies applied to vehicle collisions, *Archiv für
//!   Unfallforschung*, 1966.
//! - `docs/methods.md` §1.2 (compliance matrix K), §1.3 (algorithm steps 1–6 and guards), §7.
//!
//! # Model
//! With u = v₁c − v₂c the relative velocity of the impulse point and n the contact-plane
//! normal (from body 2 towards body 1), the impulse P on body 1 changes u by Δu = K P.
//! A *full* impact ends compression with a common velocity at the impulse point,
//! P_c = −K⁻¹u, and adds restitution: P = (1 + ε) P_c, so u′ = −ε u. If that needs more
//! tangential impulse than friction allows (|P_c,t| > μ P_c,n) the impact is *sliding*:
//! P = λ (n + μ t̂) with λ fixed by normal restitution u′·n = −ε u·n.
//!
//! # Known differences
//! - Brach's planar impact mechanics uses a critical impulse ratio μ₀ for which the
//!   tangential relative velocity ends at u′_t = 0; here a full impact gives u′_t = −ε u_t
//!   (`docs/methods.md` §7.1).
//! - The sliding direction t̂ is the sign of the sticking tangential impulse P_c,t, not
//!   −u_t; the two agree when K has no t–n coupling (§7.3).
//! - Planar only: no vertical impulse component, yaw inertia only (PC-Crash is 3D).
//! - The impulse direction is constant through the impact, so Newton and Poisson
//!   restitution coincide; Stronge's energetic restitution is not modelled.
//!
//! # Parameters
//! | symbol | field | meaning | unit |
//! | --- | --- | --- | --- |
//! | 1/m | [`ImpactBody::inv_mass`] | inverse mass (0 = fixed) | 1/kg |
//! | 1/I | [`ImpactBody::inv_inertia`] | inverse yaw inertia about the CG (0 = fixed) | 1/(kg·m²) |
//! | e | [`ImpactParams::restitution`] | coefficient of restitution ε, clamped to [0, 1] | – |
//! | mu | [`ImpactParams::friction`] | inter-body friction μ, negative clamped to 0 | – |

use crate::geometry::Vec2;
use crate::results::ImpactKind;

/// One body at the instant of the impulse. A fixed object has inv_mass = inv_inertia = 0
/// and zero velocity.
#[derive(Debug, Clone, Copy)]
pub struct ImpactBody {
    /// Inverse mass 1/m, 1/kg (0 for a fixed object).
    pub inv_mass: f64,
    /// Inverse yaw inertia about the CG 1/I_z, 1/(kg·m²) (0 for a fixed object).
    pub inv_inertia: f64,
    /// CG position, world, m.
    pub cg: Vec2,
    /// CG velocity, world, m/s.
    pub velocity: Vec2,
    /// Yaw rate, rad/s (counter-clockwise positive).
    pub yaw_rate: f64,
}

/// Impact coefficients.
#[derive(Debug, Clone, Copy)]
pub struct ImpactParams {
    /// Coefficient of restitution ε (u′ = −ε u for a full impact); used clamped to [0, 1].
    pub restitution: f64,
    /// Inter-body friction coefficient μ (|P_t| ≤ μ P_n); negative values are used as 0.
    pub friction: f64,
    /// Brach's impulse ratio as a fraction f of its critical value μ₀ (see [`brach_pim`]):
    /// when set, the impulse is P_t = f μ₀ P_n with normal restitution and `friction` is
    /// not used; f is clamped to [0, 1].
    pub impulse_ratio: Option<f64>,
}

/// Guards of [`kudlich_slibar`] that fired.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ImpactFlags {
    /// The sticking impulse would have needed P_c·n ≤ 0; handled as a sliding impact.
    pub pulling_normal: bool,
    /// n·K·d ≤ 0 on the friction cone; μ was reduced to make it positive.
    pub friction_reduced: bool,
    /// A frictionless normal impulse was used (K singular, or μ could not be reduced).
    pub frictionless_fallback: bool,
    /// The sliding impulse would have created energy; replaced by a frictionless impulse.
    pub energy_gain_rejected: bool,
    /// Non-finite or degenerate input (e.g. both bodies fixed, zero normal): no impulse.
    pub degenerate: bool,
}

impl ImpactFlags {
    /// Names of the flags that are set, in declaration order, e.g. `["pulling_normal"]`.
    pub fn names(&self) -> Vec<String> {
        [
            (self.pulling_normal, "pulling_normal"),
            (self.friction_reduced, "friction_reduced"),
            (self.frictionless_fallback, "frictionless_fallback"),
            (self.energy_gain_rejected, "energy_gain_rejected"),
            (self.degenerate, "degenerate"),
        ]
        .iter()
        .filter(|(set, _)| *set)
        .map(|(_, name)| name.to_string())
        .collect()
    }

    /// Whether any guard fired.
    pub fn any(&self) -> bool {
        *self != ImpactFlags::default()
    }
}

/// Result of one impulse exchange.
#[derive(Debug, Clone, Copy)]
pub struct ImpulseSolution {
    /// Impulse on body 1, world, N·s (body 2 gets −impulse).
    pub impulse: Vec2,
    /// Full, sliding, or separating (no impulse; also used for degenerate input).
    pub kind: ImpactKind,
    /// Guards that fired.
    pub flags: ImpactFlags,
    /// Relative normal velocity u·n at the impulse point before, m/s (< 0 approaching).
    pub normal_velocity_before: f64,
    /// Relative normal velocity u′·n after, m/s.
    pub normal_velocity_after: f64,
    /// Kinetic energy dissipated E_d = −P·(u + u′)/2, J (≥ 0).
    pub energy_dissipated: f64,
    /// Change of body 1's CG velocity, world, m/s.
    pub dv1: Vec2,
    /// Change of body 1's yaw rate, rad/s.
    pub dw1: f64,
    /// Change of body 2's CG velocity, world, m/s.
    pub dv2: Vec2,
    /// Change of body 2's yaw rate, rad/s.
    pub dw2: f64,
    /// Brach's critical impulse ratio μ₀ of this impact (with its ε): the ratio P_t/P_n that
    /// ends the tangential relative velocity at zero, in the frame (t = ẑ × n, n); `None`
    /// without an impulse.
    pub critical_impulse_ratio: Option<f64>,
    /// The impulse ratio μ = P_t/P_n of the impulse exchanged; `None` without an impulse.
    pub impulse_ratio: Option<f64>,
}

impl ImpulseSolution {
    /// μ/μ₀: 1 where the tangential relative velocity just reaches zero, below 1 for a
    /// sideswipe (the bodies still slide past each other), above 1 where it reverses (the
    /// Kudlich–Slibar full impact gives 1 + ε without t–n coupling). `None` without an
    /// impulse or where μ₀ = 0 (no tangential relative velocity to stop).
    pub fn impulse_ratio_fraction(&self) -> Option<f64> {
        let (mu, mu0) = (self.impulse_ratio?, self.critical_impulse_ratio?);
        let f = mu / mu0;
        (mu0.abs() > 1e-12 && f.is_finite()).then_some(f)
    }

    /// Whether the impulse ratio stayed below its critical value (μ/μ₀ < 1): a sideswipe in
    /// the sense of Brach, Brach & Pongetti (SAE 2014-01-0469).
    pub fn sideswipe(&self) -> bool {
        self.impulse_ratio_fraction().is_some_and(|f| f < 1.0 - 1e-9)
    }
}

/// The contact frame of an impact and the bodies' compliance in it, shared by both impulse
/// laws: unit normal n, tangent t = ẑ × n, lever arms r_k from each CG to the impulse point,
/// relative point velocity u = (v₁ + ω₁ ẑ×r₁) − (v₂ + ω₂ ẑ×r₂) with components (u_t, u_n), and
/// the compliance matrix K in (t, n), Δu = K P (docs/methods.md §1.2).
struct ContactFrame {
    n: Vec2,
    t: Vec2,
    r1: Vec2,
    r2: Vec2,
    u: Vec2,
    ut: f64,
    un: f64,
    ktt: f64,
    knn: f64,
    ktn: f64,
}

/// [`ContactFrame`] of two bodies at `point` with contact normal `normal` (any length), or the
/// no-impulse solution for degenerate input: non-finite values, negative inverse masses, a
/// zero normal, or no normal compliance (both bodies fixed, or no way to move the point
/// along n).
fn contact_frame(b1: &ImpactBody, b2: &ImpactBody, point: Vec2, normal: Vec2) -> Result<ContactFrame, ImpulseSolution> {
    let body_ok = |b: &ImpactBody| {
        b.inv_mass.is_finite()
            && b.inv_inertia.is_finite()
            && b.inv_mass >= 0.0
            && b.inv_inertia >= 0.0
            && b.cg.is_finite()
            && b.velocity.is_finite()
            && b.yaw_rate.is_finite()
    };
    let len = normal.norm();
    if !(body_ok(b1) && body_ok(b2) && point.is_finite() && len.is_finite() && len > 1e-12) {
        return Err(no_impulse(0.0, degenerate_flags()));
    }
    let n = normal * (1.0 / len);
    let t = n.perp();
    let (r1, r2) = (point - b1.cg, point - b2.cg);
    let u = point_velocity(b1, r1) - point_velocity(b2, r2);
    let (ut, un) = (u.dot(t), u.dot(n));
    if !(ut.is_finite() && un.is_finite()) {
        return Err(no_impulse(0.0, degenerate_flags()));
    }
    // lever-arm components d_kt = r_k·t, d_kn = r_k·n
    let (d1t, d1n) = (r1.dot(t), r1.dot(n));
    let (d2t, d2n) = (r2.dot(t), r2.dot(n));
    let (i1, i2) = (b1.inv_inertia, b2.inv_inertia);
    let im = b1.inv_mass + b2.inv_mass;
    // K_tt = 1/m1 + 1/m2 + d1n²/I1 + d2n²/I2
    let ktt = im + i1 * d1n * d1n + i2 * d2n * d2n;
    // K_nn = 1/m1 + 1/m2 + d1t²/I1 + d2t²/I2
    let knn = im + i1 * d1t * d1t + i2 * d2t * d2t;
    // K_tn = −(d1t d1n / I1 + d2t d2n / I2)
    let ktn = -(i1 * d1t * d1n + i2 * d2t * d2n);
    if !(knn > 0.0 && ktt.is_finite() && knn.is_finite() && ktn.is_finite()) {
        return Err(no_impulse(un, degenerate_flags()));
    }
    Ok(ContactFrame { n, t, r1, r2, u, ut, un, ktt, knn, ktn })
}

/// Brach's critical impulse ratio μ₀ = (K_nn u_t − (1+ε) K_tn u_n) / ((1+ε) K_tt u_n − K_tn u_t)
/// for compliance entries K_tt, K_nn, K_tn and relative velocity (u_t, u_n): the ratio P_t/P_n
/// with u′_n = −ε u_n for which u′_t = u_t + K_tt P_t + K_tn P_n = 0.
fn critical_ratio(ktt: f64, knn: f64, ktn: f64, ut: f64, un: f64, e: f64) -> f64 {
    (knn * ut - (1.0 + e) * ktn * un) / ((1.0 + e) * ktt * un - ktn * ut)
}

/// Brach's critical impulse ratio μ₀ of two bodies at `point` with contact normal `normal`
/// and restitution ε (see [`ImpulseSolution::critical_impulse_ratio`]); `None` for
/// degenerate input or where it is not finite. Used by the stiffness model to fill the same
/// record fields as the impulse laws.
pub(crate) fn critical_impulse_ratio(b1: &ImpactBody, b2: &ImpactBody, point: Vec2, normal: Vec2, e: f64) -> Option<f64> {
    let f = contact_frame(b1, b2, point, normal).ok()?;
    let mu0 = critical_ratio(f.ktt, f.knn, f.ktn, f.ut, f.un, e);
    mu0.is_finite().then_some(mu0)
}

/// The impulse of an impact by the law its parameters select: Brach's impulse ratio
/// ([`brach_pim`]) when `params.impulse_ratio` is set, otherwise Kudlich–Slibar
/// ([`kudlich_slibar`]).
pub fn impulse(b1: &ImpactBody, b2: &ImpactBody, point: Vec2, normal: Vec2, params: ImpactParams) -> ImpulseSolution {
    match params.impulse_ratio {
        Some(fraction) => brach_pim(b1, b2, point, normal, params.restitution, fraction),
        None => kudlich_slibar(b1, b2, point, normal, params),
    }
}

/// Brach's planar impact mechanics (R.M. Brach, SAE 830468, 1983; Brach & Brach, *Vehicle
/// Accident Analysis and Reconstruction Methods*, SAE 2011): a point impulse fixed by the
/// normal restitution ε (u′_n = −ε u_n) and the impulse ratio μ = P_t/P_n, given here as a
/// fraction f of the critical ratio μ₀ ([`ImpulseSolution::critical_impulse_ratio`]), so
/// that f = 1 ends the tangential relative velocity at zero and f < 1 is a sideswipe:
/// P_n = −(1+ε) u_n / (K_nn + μ K_tn), P_t = μ P_n, μ = f μ₀.
///
/// Guards as [`kudlich_slibar`]: no impulse while separating or for degenerate input; a
/// frictionless normal impulse (`frictionless_fallback`) where K_nn + μ K_tn ≤ 0, and
/// (`energy_gain_rejected`) where the impulse would create energy. ε and f are clamped
/// to [0, 1].
///
/// ```
/// use crashrecon_core::collision::{brach_pim, ImpactBody};
/// use crashrecon_core::geometry::Vec2;
/// // a car sliding along a wall (x = 2) at 10 m/s while hitting it at 5 m/s
/// let car = ImpactBody { inv_mass: 1.0 / 1500.0, inv_inertia: 0.0, cg: Vec2::ZERO,
///                        velocity: Vec2::new(5.0, 10.0), yaw_rate: 0.0 };
/// let wall = ImpactBody { inv_mass: 0.0, inv_inertia: 0.0, cg: Vec2::new(3.0, 0.0),
///                         velocity: Vec2::ZERO, yaw_rate: 0.0 };
/// let sol = brach_pim(&car, &wall, Vec2::new(2.0, 0.0), Vec2::new(-1.0, 0.0), 0.2, 0.5);
/// // u′_n = −ε u_n and half the tangential velocity is taken out
/// assert!((car.velocity.x + sol.dv1.x - (-1.0)).abs() < 1e-12);
/// assert!((car.velocity.y + sol.dv1.y - 5.0).abs() < 1e-12);
/// assert!(sol.sideswipe());
/// ```
pub fn brach_pim(b1: &ImpactBody, b2: &ImpactBody, point: Vec2, normal: Vec2, e: f64, fraction: f64) -> ImpulseSolution {
    if !(e.is_finite() && fraction.is_finite()) {
        return no_impulse(0.0, degenerate_flags());
    }
    let ContactFrame { n, t, r1, r2, u, ut, un, ktt, knn, ktn } = match contact_frame(b1, b2, point, normal) {
        Ok(frame) => frame,
        Err(none) => return none,
    };
    let e = e.clamp(0.0, 1.0);
    let f = fraction.clamp(0.0, 1.0);
    if un >= 0.0 {
        return no_impulse(un, ImpactFlags::default());
    }
    let mut flags = ImpactFlags::default();
    let mu0 = critical_ratio(ktt, knn, ktn, ut, un, e);
    let mut mu = if mu0.is_finite() { f * mu0 } else { 0.0 };
    // P_n = −(1+ε) u_n / (K_nn + μ K_tn)
    let mut den = knn + mu * ktn;
    if den.is_nan() || den <= 0.0 {
        flags.frictionless_fallback = true;
        mu = 0.0;
        den = knn;
    }
    let pn = -(1.0 + e) * un / den;
    let mut p = t * (mu * pn) + n * pn;
    let mut out = apply(b1, b2, r1, r2, u, p);
    if out.energy < -ENERGY_REL_TOL * p.norm() * (u.norm() + out.u_after.norm()) {
        flags.energy_gain_rejected = true;
        mu = 0.0;
        p = n * (-(1.0 + e) * un / knn);
        out = apply(b1, b2, r1, r2, u, p);
    }
    let finite = p.is_finite() && out.dv1.is_finite() && out.dv2.is_finite() && out.dw1.is_finite()
        && out.dw2.is_finite() && out.u_after.is_finite() && out.energy.is_finite();
    if !finite {
        return no_impulse(un, degenerate_flags());
    }
    let full = (mu - mu0).abs() <= 1e-9 * mu0.abs().max(1e-300) || mu0 == 0.0;
    ImpulseSolution {
        impulse: p,
        kind: if full { ImpactKind::Full } else { ImpactKind::Sliding },
        flags,
        normal_velocity_before: un,
        normal_velocity_after: out.u_after.dot(n),
        energy_dissipated: out.energy.max(0.0),
        dv1: out.dv1,
        dw1: out.dw1,
        dv2: out.dv2,
        dw2: out.dw2,
        critical_impulse_ratio: mu0.is_finite().then_some(mu0),
        impulse_ratio: Some(mu),
    }
}

/// Relative tolerance of the energy check (E_d below −tol·|P|·(|u| + |u′|) is a gain).
const ENERGY_REL_TOL: f64 = 1e-12;

/// Kudlich–Slibar impulse between body 1 and body 2 at `point` (world, m) with contact-plane
/// `normal` (world, unit; pointing from body 2 towards body 1; a non-unit vector is
/// normalised).
///
/// Steps (`docs/methods.md` §1.3): relative velocity u of the impulse point; no impulse if
/// u·n ≥ 0; sticking impulse P_c = −K⁻¹u; full impact P = (1 + ε)P_c if
/// |P_c,t| ≤ μ P_c,n, otherwise sliding P = λ(n + μ t̂) with normal restitution; energy
/// check. Guards, each recorded in [`ImpulseSolution::flags`]:
/// - u·n ≥ 0 → [`ImpactKind::Separating`], zero impulse;
/// - P_c,n ≤ 0 → sliding, `pulling_normal`;
/// - n·K·d ≤ 0 → μ reduced to half the value where n·K·d vanishes (`friction_reduced`),
///   or a frictionless normal impulse (`frictionless_fallback`; also used when K is
///   singular). With t̂ from the sticking impulse n·K·d > 0 holds in exact arithmetic, so
///   this guard only protects against round-off;
/// - E_d < 0 → frictionless normal impulse, `energy_gain_rejected`;
/// - non-finite or degenerate input (negative or non-finite inverse mass/inertia, zero
///   normal, both bodies fixed) → zero impulse, `Separating`, `degenerate`.
///
/// Never panics and never returns NaN; normal restitution u′·n = −ε u·n holds for every
/// non-zero impulse.
///
/// ```
/// use crashrecon_core::collision::{kudlich_slibar, ImpactBody, ImpactParams};
/// use crashrecon_core::geometry::Vec2;
/// // 1500 kg car at 15 m/s head-on into a fixed wall 2 m ahead of its CG
/// let car = ImpactBody { inv_mass: 1.0 / 1500.0, inv_inertia: 1.0 / 2500.0, cg: Vec2::ZERO,
///                        velocity: Vec2::new(15.0, 0.0), yaw_rate: 0.0 };
/// let wall = ImpactBody { inv_mass: 0.0, inv_inertia: 0.0, cg: Vec2::new(2.0, 0.0),
///                         velocity: Vec2::ZERO, yaw_rate: 0.0 };
/// let sol = kudlich_slibar(&car, &wall, Vec2::new(2.0, 0.0), Vec2::new(-1.0, 0.0),
///                          ImpactParams { restitution: 0.1, friction: 0.5, impulse_ratio: None });
/// assert!((car.velocity.x + sol.dv1.x - (-1.5)).abs() < 1e-12);
/// ```
pub fn kudlich_slibar(
    b1: &ImpactBody,
    b2: &ImpactBody,
    point: Vec2,
    normal: Vec2,
    params: ImpactParams,
) -> ImpulseSolution {
    solve(b1, b2, point, normal, params, TangentRule::StickingImpulse)
}

/// How a sliding impact picks the friction direction t̂ (`docs/methods.md` §7.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(not(test), allow(dead_code))]
enum TangentRule {
    /// Sign of the sticking tangential impulse P_c,t (the engine's rule).
    StickingImpulse,
    /// Opposite to the initial tangential slip, −sign(u_t); only exercised by the tests,
    /// since with it the n·K·d and energy guards can be reached.
    OpposeSlip,
}

/// [`kudlich_slibar`] with a choice of sliding direction.
fn solve(
    b1: &ImpactBody,
    b2: &ImpactBody,
    point: Vec2,
    normal: Vec2,
    params: ImpactParams,
    rule: TangentRule,
) -> ImpulseSolution {
    if !(params.restitution.is_finite() && params.friction.is_finite()) {
        return no_impulse(0.0, degenerate_flags());
    }
    let ContactFrame { n, t, r1, r2, u, ut, un, ktt, knn, ktn } = match contact_frame(b1, b2, point, normal) {
        Ok(frame) => frame,
        Err(none) => return none,
    };
    let e = params.restitution.clamp(0.0, 1.0);
    let mu = params.friction.max(0.0);

    // separating or resting contact: no impulse
    if un >= 0.0 {
        return no_impulse(un, ImpactFlags::default());
    }

    let mut flags = ImpactFlags::default();
    // frictionless normal impulse: λ = −(1+ε) u·n / K_nn
    let frictionless = (0.0, -(1.0 + e) * un / knn);

    let det = ktt * knn - ktn * ktn;
    let (mut kind, (pt, pn)) = if det <= 1e-12 * ktt * knn {
        // singular K: the sticking impulse is not unique
        flags.frictionless_fallback = true;
        (ImpactKind::Sliding, frictionless)
    } else {
        // sticking (compression) impulse P_c = −K⁻¹ u
        let pct = -(knn * ut - ktn * un) / det;
        let pcn = -(ktt * un - ktn * ut) / det;
        if pcn > 0.0 && pct.abs() <= mu * pcn {
            // full impact: P = (1 + ε) P_c
            (ImpactKind::Full, ((1.0 + e) * pct, (1.0 + e) * pcn))
        } else {
            // sliding impact on the friction cone
            if pcn <= 0.0 {
                flags.pulling_normal = true;
            }
            // friction direction from the sticking tangential impulse (−u_t if it vanishes)
            let (first, second) = match rule {
                TangentRule::StickingImpulse => (pct, -ut),
                TangentRule::OpposeSlip => (-ut, pct),
            };
            // s = ±1 (0 only if both vanish; the final finiteness guard covers NaN)
            let s = [first, second]
                .into_iter()
                .find(|x| *x != 0.0)
                .map_or(0.0, f64::signum);
            (
                ImpactKind::Sliding,
                sliding_impulse(knn, ktn, un, e, mu, s, &mut flags),
            )
        }
    };

    // apply the impulse and check its energy
    let mut p = t * pt + n * pn;
    let mut out = apply(b1, b2, r1, r2, u, p);
    if out.energy < -ENERGY_REL_TOL * p.norm() * (u.norm() + out.u_after.norm()) {
        // sliding impulse would create energy: frictionless normal impulse instead
        flags.energy_gain_rejected = true;
        kind = ImpactKind::Sliding;
        p = t * frictionless.0 + n * frictionless.1;
        out = apply(b1, b2, r1, r2, u, p);
    }

    // final guard against overflow in extreme input
    let finite = p.is_finite()
        && out.dv1.is_finite()
        && out.dv2.is_finite()
        && out.dw1.is_finite()
        && out.dw2.is_finite()
        && out.u_after.is_finite()
        && out.energy.is_finite();
    if !finite {
        return no_impulse(un, degenerate_flags());
    }

    // Brach's critical ratio of this impact and the ratio exchanged (P_t / P_n)
    let mu0 = critical_ratio(ktt, knn, ktn, ut, un, e);
    let (pt_done, pn_done) = (p.dot(t), p.dot(n));
    ImpulseSolution {
        impulse: p,
        kind,
        flags,
        normal_velocity_before: un,
        normal_velocity_after: out.u_after.dot(n),
        // round-off can leave −0 … −tol: report 0
        energy_dissipated: out.energy.max(0.0),
        dv1: out.dv1,
        dw1: out.dw1,
        dv2: out.dv2,
        dw2: out.dw2,
        critical_impulse_ratio: mu0.is_finite().then_some(mu0),
        impulse_ratio: (pn_done > 0.0).then(|| pt_done / pn_done).filter(|m| m.is_finite()),
    }
}

/// Sliding impulse (P_t, P_n) = λ (μ s, 1) in the (t, n) basis with normal restitution;
/// `s` = ±1 is the friction direction along t. Reduces μ when n·K·d ≤ 0.
fn sliding_impulse(
    knn: f64,
    ktn: f64,
    un: f64,
    e: f64,
    mu: f64,
    s: f64,
    flags: &mut ImpactFlags,
) -> (f64, f64) {
    // n·K·d with d = n + μ s t: K_nn + μ s K_tn
    let mut mu_eff = mu;
    let mut den = knn + mu_eff * s * ktn;
    if den.is_nan() || den <= 0.0 {
        // den(μ') is linear and equals K_nn > 0 at μ' = 0: take half the zero crossing
        let mu_zero = knn / (-s * ktn);
        mu_eff = 0.5 * mu_zero;
        den = knn + mu_eff * s * ktn;
        if mu_eff.is_finite() && mu_eff > 0.0 && den > 0.0 {
            flags.friction_reduced = true;
        } else {
            flags.frictionless_fallback = true;
            mu_eff = 0.0;
            den = knn;
        }
    }
    // λ = −(1+ε) u·n / (n·K·d)
    let lambda = -(1.0 + e) * un / den;
    (lambda * mu_eff * s, lambda)
}

/// Velocity changes, post-impact relative velocity and dissipated energy of impulse `p`.
struct Applied {
    dv1: Vec2,
    dw1: f64,
    dv2: Vec2,
    dw2: f64,
    u_after: Vec2,
    energy: f64,
}

fn apply(b1: &ImpactBody, b2: &ImpactBody, r1: Vec2, r2: Vec2, u: Vec2, p: Vec2) -> Applied {
    // dv1 = P / m1, dω1 = (r1 × P) / I1
    let dv1 = p * b1.inv_mass;
    let dw1 = b1.inv_inertia * r1.cross(p);
    // dv2 = −P / m2, dω2 = −(r2 × P) / I2
    let dv2 = -(p * b2.inv_mass);
    let dw2 = -(b2.inv_inertia * r2.cross(p));
    // u′ = u + (dv1 + dω1 ẑ×r1) − (dv2 + dω2 ẑ×r2)
    let u_after = u + (dv1 + r1.perp() * dw1) - (dv2 + r2.perp() * dw2);
    // E_d = −P·(u + u′)/2
    let energy = -0.5 * p.dot(u + u_after);
    Applied {
        dv1,
        dw1,
        dv2,
        dw2,
        u_after,
        energy,
    }
}

/// Velocity of the body point at lever arm `r`: v + ω ẑ × r.
#[inline]
fn point_velocity(b: &ImpactBody, r: Vec2) -> Vec2 {
    b.velocity + r.perp() * b.yaw_rate
}

pub(crate) fn degenerate_flags() -> ImpactFlags {
    ImpactFlags {
        degenerate: true,
        ..ImpactFlags::default()
    }
}

/// Zero impulse with normal velocity `un` before and after.
pub(crate) fn no_impulse(un: f64, flags: ImpactFlags) -> ImpulseSolution {
    ImpulseSolution {
        impulse: Vec2::ZERO,
        kind: ImpactKind::Separating,
        flags,
        normal_velocity_before: un,
        normal_velocity_after: un,
        energy_dissipated: 0.0,
        dv1: Vec2::ZERO,
        dw1: 0.0,
        dv2: Vec2::ZERO,
        dw2: 0.0,
        critical_impulse_ratio: None,
        impulse_ratio: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    /// Free body from mass (kg), yaw inertia (kg·m²), CG, velocity and yaw rate.
    fn body(m: f64, iz: f64, cg: Vec2, vel: Vec2, w: f64) -> ImpactBody {
        ImpactBody {
            inv_mass: 1.0 / m,
            inv_inertia: 1.0 / iz,
            cg,
            velocity: vel,
            yaw_rate: w,
        }
    }

    fn fixed(cg: Vec2) -> ImpactBody {
        ImpactBody {
            inv_mass: 0.0,
            inv_inertia: 0.0,
            cg,
            velocity: Vec2::ZERO,
            yaw_rate: 0.0,
        }
    }

    fn params(e: f64, mu: f64) -> ImpactParams {
        ImpactParams {
            restitution: e,
            friction: mu,
            impulse_ratio: None,
        }
    }

    /// Body after applying its share of the solution.
    fn after(b: &ImpactBody, dv: Vec2, dw: f64) -> ImpactBody {
        ImpactBody {
            velocity: b.velocity + dv,
            yaw_rate: b.yaw_rate + dw,
            ..*b
        }
    }

    /// Relative velocity of the impulse point, body 1 minus body 2.
    fn rel_velocity(b1: &ImpactBody, b2: &ImpactBody, p: Vec2) -> Vec2 {
        let pv = |b: &ImpactBody| b.velocity + (p - b.cg).perp() * b.yaw_rate;
        pv(b1) - pv(b2)
    }

    /// Kinetic energy of a free body (fixed bodies carry none).
    fn kinetic(b: &ImpactBody) -> f64 {
        let lin = if b.inv_mass > 0.0 {
            0.5 * b.velocity.norm2() / b.inv_mass
        } else {
            0.0
        };
        let rot = if b.inv_inertia > 0.0 {
            0.5 * b.yaw_rate * b.yaw_rate / b.inv_inertia
        } else {
            0.0
        };
        lin + rot
    }

    /// World-frame K built column by column from rigid-body response to unit impulses.
    fn compliance_world(b1: &ImpactBody, b2: &ImpactBody, p: Vec2) -> [[f64; 2]; 2] {
        let col = |imp: Vec2| {
            let (r1, r2) = (p - b1.cg, p - b2.cg);
            let du1 = imp * b1.inv_mass + r1.perp() * (b1.inv_inertia * r1.cross(imp));
            let du2 = -(imp * b2.inv_mass) - r2.perp() * (b2.inv_inertia * r2.cross(imp));
            du1 - du2
        };
        let (c0, c1) = (col(v(1.0, 0.0)), col(v(0.0, 1.0)));
        [[c0.x, c1.x], [c0.y, c1.y]]
    }

    /// Two cars in an oblique, eccentric impact.
    fn oblique_pair() -> (ImpactBody, ImpactBody, Vec2, Vec2) {
        let b1 = body(1450.0, 2300.0, v(0.0, 0.0), v(17.0, 1.5), 0.2);
        let b2 = body(1900.0, 3600.0, v(3.6, -1.9), v(-2.0, 9.0), -0.1);
        let point = v(2.1, -0.4);
        // sticking needs μ ≈ 0.52 here: sliding below, full above
        let normal = Vec2::from_angle(2.27);
        (b1, b2, point, normal)
    }

    #[test]
    fn impulse_conserves_linear_momentum() {
        let (b1, b2, point, normal) = oblique_pair();
        for (e, mu) in [(0.0, 0.0), (0.2, 0.1), (0.5, 0.6), (1.0, 1.5)] {
            let sol = kudlich_slibar(&b1, &b2, point, normal, params(e, mu));
            assert_ne!(sol.kind, ImpactKind::Separating);
            let m1 = 1.0 / b1.inv_mass;
            let m2 = 1.0 / b2.inv_mass;
            // m1 Δv1 + m2 Δv2 = 0, and m1 Δv1 = P
            let dp = sol.dv1 * m1 + sol.dv2 * m2;
            assert!(
                dp.norm() <= 1e-12 * sol.impulse.norm(),
                "e={e} mu={mu} dp={dp:?}"
            );
            assert!((sol.dv1 * m1 - sol.impulse).norm() <= 1e-12 * sol.impulse.norm());
        }
    }

    #[test]
    fn impulse_conserves_each_body_angular_momentum_about_impulse_point() {
        let (b1, b2, point, normal) = oblique_pair();
        // L = m (cg − p) × v + I ω about the impulse point p
        let ang = |b: &ImpactBody| {
            (b.cg - point).cross(b.velocity) / b.inv_mass + b.yaw_rate / b.inv_inertia
        };
        let scale = |b: &ImpactBody| {
            ((b.cg - point).norm() * b.velocity.norm()) / b.inv_mass
                + b.yaw_rate.abs() / b.inv_inertia
        };
        for (e, mu) in [(0.0, 0.0), (0.2, 0.1), (0.5, 0.6), (1.0, 1.5)] {
            let sol = kudlich_slibar(&b1, &b2, point, normal, params(e, mu));
            let (a1, a2) = (after(&b1, sol.dv1, sol.dw1), after(&b2, sol.dv2, sol.dw2));
            let tol1 = 1e-12 * (scale(&b1) + scale(&a1));
            let tol2 = 1e-12 * (scale(&b2) + scale(&a2));
            assert!(
                (ang(&a1) - ang(&b1)).abs() <= tol1,
                "body 1: {} vs {}",
                ang(&a1),
                ang(&b1)
            );
            assert!(
                (ang(&a2) - ang(&b2)).abs() <= tol2,
                "body 2: {} vs {}",
                ang(&a2),
                ang(&b2)
            );
        }
    }

    #[test]
    fn dissipated_energy_is_never_negative() {
        // sweep normal direction, restitution and friction over one eccentric pair; the
        // kinetic energies before and after are computed from the bodies themselves
        let (b1, b2, point, _) = oblique_pair();
        let mut impacts = 0;
        for k in 0..72 {
            let normal = Vec2::from_angle(k as f64 * 5f64.to_radians());
            for e in [0.0, 0.3, 0.7, 1.0] {
                for mu in [0.0, 0.2, 0.5, 1.0, 1.5] {
                    let sol = kudlich_slibar(&b1, &b2, point, normal, params(e, mu));
                    let t0 = kinetic(&b1) + kinetic(&b2);
                    let t1 = kinetic(&after(&b1, sol.dv1, sol.dw1))
                        + kinetic(&after(&b2, sol.dv2, sol.dw2));
                    assert!(sol.energy_dissipated >= 0.0);
                    assert!(t1 <= t0 * (1.0 + 1e-12), "energy gained: {t0} → {t1}");
                    assert!((t0 - t1 - sol.energy_dissipated).abs() <= 1e-9 * t0);
                    impacts += (sol.kind != ImpactKind::Separating) as usize;
                }
            }
        }
        assert!(impacts > 500);
    }

    #[test]
    fn full_impact_relative_velocity_ends_at_minus_e_times_start() {
        let (b1, b2, point, normal) = oblique_pair();
        let u = rel_velocity(&b1, &b2, point);
        for e in [0.0, 0.15, 0.6, 1.0] {
            let sol = kudlich_slibar(&b1, &b2, point, normal, params(e, 10.0));
            assert_eq!(sol.kind, ImpactKind::Full);
            assert!(!sol.flags.any());
            let u1 = rel_velocity(
                &after(&b1, sol.dv1, sol.dw1),
                &after(&b2, sol.dv2, sol.dw2),
                point,
            );
            // u′ = −ε u in both the normal and the tangential component
            let (t, n) = (normal.perp(), normal);
            assert!((u1.dot(n) + e * u.dot(n)).abs() <= 1e-12 * u.norm());
            assert!((u1.dot(t) + e * u.dot(t)).abs() <= 1e-12 * u.norm());
            assert!(
                (sol.normal_velocity_after + e * sol.normal_velocity_before).abs()
                    <= 1e-12 * u.norm()
            );
        }
    }

    #[test]
    fn sliding_impact_respects_friction_cone() {
        let (b1, b2, point, normal) = oblique_pair();
        let (t, n) = (normal.perp(), normal);
        for mu in [0.0, 0.05, 0.1, 0.2] {
            for e in [0.0, 0.3, 1.0] {
                let sol = kudlich_slibar(&b1, &b2, point, normal, params(e, mu));
                assert_eq!(sol.kind, ImpactKind::Sliding, "mu={mu}");
                let (pt, pn) = (sol.impulse.dot(t), sol.impulse.dot(n));
                assert!(pn > 0.0);
                // |T| = μ N on the cone boundary
                assert!(pt.abs() <= mu * pn + 1e-12 * pn);
                assert!((pt.abs() - mu * pn).abs() <= 1e-12 * pn);
            }
        }
    }

    #[test]
    fn sliding_impact_normal_restitution() {
        let (b1, b2, point, normal) = oblique_pair();
        let un = rel_velocity(&b1, &b2, point).dot(normal);
        assert!(un < 0.0);
        for e in [0.0, 0.1, 0.5, 1.0] {
            let sol = kudlich_slibar(&b1, &b2, point, normal, params(e, 0.1));
            assert_eq!(sol.kind, ImpactKind::Sliding);
            // u′·n = −ε u·n
            let u1 = rel_velocity(
                &after(&b1, sol.dv1, sol.dw1),
                &after(&b2, sol.dv2, sol.dw2),
                point,
            );
            assert!((u1.dot(normal) + e * un).abs() <= 1e-12 * un.abs());
            assert!((sol.normal_velocity_before - un).abs() <= 1e-12 * un.abs());
            assert!((sol.normal_velocity_after - u1.dot(normal)).abs() <= 1e-12 * un.abs());
        }
    }

    #[test]
    fn central_collinear_impact_matches_closed_form_delta_v() {
        // rear-end along x, impulse point on the line of centres
        let (m1, m2, v10, v20) = (1800.0, 1200.0, 22.0, 8.0);
        let b1 = body(m1, 3000.0, v(0.0, 0.0), v(v10, 0.0), 0.0);
        let b2 = body(m2, 1900.0, v(4.3, 0.0), v(v20, 0.0), 0.0);
        for e in [0.0, 0.1, 0.4, 1.0] {
            let sol = kudlich_slibar(&b1, &b2, v(2.2, 0.0), v(-1.0, 0.0), params(e, 0.5));
            assert_eq!(sol.kind, ImpactKind::Full);
            // ΔV1 = (V10 − V20)(1 + ε) / (1 + m1/m2), ΔV2 = −ΔV1 m1/m2
            let dv1 = (v10 - v20) * (1.0 + e) / (1.0 + m1 / m2);
            assert!(
                (sol.dv1.x + dv1).abs() <= 1e-12 * dv1,
                "e={e}: {} vs {}",
                sol.dv1.x,
                -dv1
            );
            assert!((sol.dv2.x - dv1 * m1 / m2).abs() <= 1e-12 * dv1);
            assert!(sol.dv1.y == 0.0 && sol.dv2.y == 0.0);
            assert!(sol.dw1.abs() <= 1e-15 && sol.dw2.abs() <= 1e-15);
        }
    }

    #[test]
    fn wall_impact_infinite_mass() {
        let car = body(1500.0, 2500.0, v(0.0, 0.0), v(15.0, 0.0), 0.0);
        let wall = fixed(v(2.0, 0.0));
        for e in [0.0, 0.1, 0.5, 1.0] {
            let sol = kudlich_slibar(&car, &wall, v(2.0, 0.0), v(-1.0, 0.0), params(e, 0.5));
            assert_eq!(sol.kind, ImpactKind::Full);
            // v′ = −ε v, no yaw, wall unaffected
            assert!((car.velocity.x + sol.dv1.x + e * 15.0).abs() <= 1e-12);
            assert_eq!(sol.dv1.y, 0.0);
            assert!(sol.dw1.abs() <= 1e-15);
            assert_eq!((sol.dv2, sol.dw2), (Vec2::ZERO, 0.0));
            // all kinetic energy but ε² of it is dissipated
            let t0 = 0.5 * 1500.0 * 15.0 * 15.0;
            assert!((sol.energy_dissipated - (1.0 - e * e) * t0).abs() <= 1e-9 * t0);
        }
        // an offset hit left of the CG turns the car left (counter-clockwise)
        let sol = kudlich_slibar(&car, &wall, v(2.0, 0.8), v(-1.0, 0.0), params(0.1, 0.5));
        assert!(sol.dw1 > 0.0);
        assert_eq!((sol.dv2, sol.dw2), (Vec2::ZERO, 0.0));
    }

    #[test]
    fn separating_bodies_get_no_impulse() {
        let (b1, b2, point, normal) = oblique_pair();
        // flip the normal: the same motion is now separating
        let sol = kudlich_slibar(&b1, &b2, point, -normal, params(0.3, 0.5));
        assert_eq!(sol.kind, ImpactKind::Separating);
        assert!(!sol.flags.any());
        assert_eq!(sol.impulse, Vec2::ZERO);
        assert_eq!(
            (sol.dv1, sol.dw1, sol.dv2, sol.dw2),
            (Vec2::ZERO, 0.0, Vec2::ZERO, 0.0)
        );
        assert_eq!(sol.energy_dissipated, 0.0);
        assert!(sol.normal_velocity_before > 0.0);
        assert_eq!(sol.normal_velocity_after, sol.normal_velocity_before);
        // resting contact (u·n = 0) gets no impulse either
        let a = body(1000.0, 1500.0, v(0.0, 0.0), v(5.0, 0.0), 0.0);
        let b = body(1000.0, 1500.0, v(0.0, 2.0), v(0.0, 0.0), 0.0);
        let sol = kudlich_slibar(&a, &b, v(0.0, 1.0), v(0.0, -1.0), params(0.3, 0.5));
        assert_eq!(sol.kind, ImpactKind::Separating);
        assert_eq!(sol.impulse, Vec2::ZERO);
    }

    #[test]
    fn full_impact_energy_matches_closed_form() {
        let (b1, b2, point, normal) = oblique_pair();
        let u = rel_velocity(&b1, &b2, point);
        // uᵀ K⁻¹ u with K from the rigid-body response to unit impulses
        let k = compliance_world(&b1, &b2, point);
        let det = k[0][0] * k[1][1] - k[0][1] * k[1][0];
        let kinv_u = v(
            (k[1][1] * u.x - k[0][1] * u.y) / det,
            (-k[1][0] * u.x + k[0][0] * u.y) / det,
        );
        let ukinvu = u.dot(kinv_u);
        for e in [0.0, 0.2, 0.5, 0.9, 1.0] {
            let sol = kudlich_slibar(&b1, &b2, point, normal, params(e, 10.0));
            assert_eq!(sol.kind, ImpactKind::Full);
            // E_d = ½ (1 − ε²) uᵀ K⁻¹ u
            let expected = 0.5 * (1.0 - e * e) * ukinvu;
            assert!(
                (sol.energy_dissipated - expected).abs() <= 1e-9 * ukinvu,
                "e={e}"
            );
            // and P = −(1 + ε) K⁻¹ u
            assert!((sol.impulse + kinv_u * (1.0 + e)).norm() <= 1e-12 * kinv_u.norm());
        }
    }

    /// Body 1 hits a fixed wall with strong t–n coupling of the lever arm
    /// (K_tn = −4e-3, K_tt = K_nn = 5e-3 in the (t, n) frame with n = +x).
    fn coupled_wall_case(velocity: Vec2) -> (ImpactBody, ImpactBody, Vec2, Vec2) {
        let b1 = body(1000.0, 1000.0, v(0.0, 0.0), velocity, 0.0);
        (b1, fixed(v(3.0, 2.0)), v(2.0, 2.0), v(1.0, 0.0))
    }

    #[test]
    fn pulling_normal_sticking_solution_becomes_sliding() {
        // u_t = 5, u_n = −1: sticking would need P_c·n < 0
        let (b1, wall, point, normal) = coupled_wall_case(v(-1.0, 5.0));
        let sol = kudlich_slibar(&b1, &wall, point, normal, params(0.2, 1.0));
        assert_eq!(sol.kind, ImpactKind::Sliding);
        assert!(sol.flags.pulling_normal);
        assert_eq!(sol.flags.names(), vec!["pulling_normal".to_string()]);
        let (pt, pn) = (sol.impulse.dot(normal.perp()), sol.impulse.dot(normal));
        assert!(pn > 0.0 && (pt.abs() - 1.0 * pn).abs() <= 1e-12 * pn);
        assert!((sol.normal_velocity_after - 0.2).abs() <= 1e-12);
        let t1 = kinetic(&after(&b1, sol.dv1, sol.dw1));
        assert!(t1 < kinetic(&b1));
        assert!(sol.energy_dissipated > 0.0);
    }

    #[test]
    fn friction_reduction_guard_keeps_normal_compliance_positive() {
        // unreachable through kudlich_slibar (t̂ from the sticking impulse gives n·K·d > 0);
        // exercise it with an adverse friction direction s = +1 and K_tn < 0
        let (knn, ktn, un, e) = (5e-3, -4e-3, -1.0, 0.2);
        let mut flags = ImpactFlags::default();
        let (pt, pn) = sliding_impulse(knn, ktn, un, e, 1.5, 1.0, &mut flags);
        assert!(flags.friction_reduced && !flags.frictionless_fallback);
        // μ reduced to half of K_nn / |K_tn| = 0.625
        assert!((pt / pn - 0.625).abs() <= 1e-12);
        // normal restitution still holds: (K P)_n = −(1 + ε) u_n
        assert!((ktn * pt + knn * pn + (1.0 + e) * un).abs() <= 1e-12);
        // no coupling to reduce: frictionless fallback
        let mut flags = ImpactFlags::default();
        let (pt, pn) = sliding_impulse(knn, 0.0, un, e, 1.5, 1.0, &mut flags);
        assert!(!flags.friction_reduced && !flags.frictionless_fallback && pt > 0.0 && pn > 0.0);
    }

    #[test]
    fn energy_gain_is_rejected_with_frictionless_impulse() {
        // u_t = 0.5, u_n = −1, ε = 1: friction opposing the initial slip (−u_t rule, §7.3)
        // would create energy; the engine's rule (sticking-impulse sign) does not
        let (b1, wall, point, normal) = coupled_wall_case(v(-1.0, 0.5));
        let p = params(1.0, 0.3);
        let bad = solve(&b1, &wall, point, normal, p, TangentRule::OpposeSlip);
        assert!(bad.flags.energy_gain_rejected);
        assert_eq!(bad.kind, ImpactKind::Sliding);
        // frictionless normal impulse, elastic: u′·n = +1, nothing dissipated
        assert!(bad.impulse.dot(normal.perp()).abs() <= 1e-12 * bad.impulse.norm());
        assert!((bad.normal_velocity_after - 1.0).abs() <= 1e-12);
        assert!(bad.energy_dissipated.abs() <= 1e-9);
        let t1 = kinetic(&after(&b1, bad.dv1, bad.dw1));
        assert!(t1 <= kinetic(&b1) * (1.0 + 1e-12));
        // same impact with the engine's rule: plain sliding, dissipative
        let good = kudlich_slibar(&b1, &wall, point, normal, p);
        assert_eq!(good.kind, ImpactKind::Sliding);
        assert!(!good.flags.any());
        assert!(good.energy_dissipated > 0.0);
    }

    #[test]
    fn degenerate_input_gives_zero_impulse_and_flag() {
        let (b1, b2, point, normal) = oblique_pair();
        let p = params(0.2, 0.5);
        let nan_body = ImpactBody {
            velocity: v(f64::NAN, 0.0),
            ..b1
        };
        let neg_body = ImpactBody {
            inv_mass: -1.0,
            ..b1
        };
        let cases = [
            kudlich_slibar(&fixed(b1.cg), &fixed(b2.cg), point, normal, p),
            kudlich_slibar(&b1, &b2, point, Vec2::ZERO, p),
            kudlich_slibar(&nan_body, &b2, point, normal, p),
            kudlich_slibar(&neg_body, &b2, point, normal, p),
            kudlich_slibar(&b1, &b2, v(f64::INFINITY, 0.0), normal, p),
            kudlich_slibar(&b1, &b2, point, normal, params(f64::NAN, 0.5)),
        ];
        for sol in cases {
            assert!(sol.flags.degenerate);
            assert_eq!(sol.kind, ImpactKind::Separating);
            assert_eq!(sol.impulse, Vec2::ZERO);
            assert_eq!(
                (sol.dv1, sol.dw1, sol.dv2, sol.dw2),
                (Vec2::ZERO, 0.0, Vec2::ZERO, 0.0)
            );
            assert!(
                sol.normal_velocity_before.is_finite() && sol.normal_velocity_after.is_finite()
            );
            assert_eq!(sol.energy_dissipated, 0.0);
        }
        // fixed pair moving towards each other is still degenerate, not an impulse
        let moving = ImpactBody {
            velocity: v(10.0, 0.0),
            ..fixed(v(0.0, 0.0))
        };
        let sol = kudlich_slibar(&moving, &fixed(v(2.0, 0.0)), v(1.0, 0.0), v(-1.0, 0.0), p);
        assert!(sol.flags.degenerate && sol.impulse == Vec2::ZERO);
    }

    #[test]
    fn non_unit_normal_is_normalised_and_coefficients_clamped() {
        let (b1, b2, point, normal) = oblique_pair();
        let a = kudlich_slibar(&b1, &b2, point, normal, params(0.3, 0.4));
        let b = kudlich_slibar(&b1, &b2, point, normal * 7.5, params(0.3, 0.4));
        assert!((a.impulse - b.impulse).norm() <= 1e-12 * a.impulse.norm());
        let c = kudlich_slibar(&b1, &b2, point, normal, params(1.7, -0.2));
        let d = kudlich_slibar(&b1, &b2, point, normal, params(1.0, 0.0));
        assert_eq!(c.impulse, d.impulse);
    }

    #[test]
    fn impulse_is_galilean_and_rotation_invariant() {
        let (b1, b2, point, normal) = oblique_pair();
        let p = params(0.25, 0.3);
        let base = kudlich_slibar(&b1, &b2, point, normal, p);
        // common velocity added to both bodies changes nothing
        let w = v(-13.0, 4.0);
        let shifted = |b: &ImpactBody| ImpactBody {
            velocity: b.velocity + w,
            ..*b
        };
        let g = kudlich_slibar(&shifted(&b1), &shifted(&b2), point, normal, p);
        assert!((g.impulse - base.impulse).norm() <= 1e-11 * base.impulse.norm());
        // rotating the whole scene rotates the impulse
        let (s, c) = 1.1f64.sin_cos();
        let rot = |b: &ImpactBody| ImpactBody {
            cg: b.cg.rotate_sc(s, c),
            velocity: b.velocity.rotate_sc(s, c),
            ..*b
        };
        let r = kudlich_slibar(
            &rot(&b1),
            &rot(&b2),
            point.rotate_sc(s, c),
            normal.rotate_sc(s, c),
            p,
        );
        assert_eq!(r.kind, base.kind);
        assert!((r.impulse - base.impulse.rotate_sc(s, c)).norm() <= 1e-11 * base.impulse.norm());
        assert!((r.dw1 - base.dw1).abs() <= 1e-11 * base.dw1.abs().max(1e-3));
    }

    #[test]
    fn flag_names_list_set_flags_in_order() {
        assert!(ImpactFlags::default().names().is_empty());
        let all = ImpactFlags {
            pulling_normal: true,
            friction_reduced: true,
            frictionless_fallback: true,
            energy_gain_rejected: true,
            degenerate: true,
        };
        assert_eq!(
            all.names(),
            [
                "pulling_normal",
                "friction_reduced",
                "frictionless_fallback",
                "energy_gain_rejected",
                "degenerate"
            ]
        );
    }

    // ---- property tests ------------------------------------------------------------

    fn arb_body() -> impl Strategy<Value = ImpactBody> {
        // mass, radius of gyration, CG, velocity, yaw rate
        (
            500.0..40000.0f64,
            0.3..2.5f64,
            -3.0..3.0f64,
            -3.0..3.0f64,
            -40.0..40.0f64,
            -40.0..40.0f64,
            -3.0..3.0f64,
        )
            .prop_map(|(m, k, x, y, vx, vy, w)| body(m, m * k * k, v(x, y), v(vx, vy), w))
    }

    /// Physical invariants every solution must satisfy.
    fn check_invariants(
        b1: &ImpactBody,
        b2: &ImpactBody,
        point: Vec2,
        normal: Vec2,
        e: f64,
        mu: f64,
        rule: TangentRule,
    ) {
        let sol = solve(b1, b2, point, normal, params(e, mu), rule);
        let (a1, a2) = (after(b1, sol.dv1, sol.dw1), after(b2, sol.dv2, sol.dw2));
        // no NaN anywhere
        for x in [
            sol.impulse.x,
            sol.impulse.y,
            sol.dv1.x,
            sol.dv1.y,
            sol.dw1,
            sol.dv2.x,
            sol.dv2.y,
            sol.dw2,
            sol.normal_velocity_before,
            sol.normal_velocity_after,
            sol.energy_dissipated,
        ] {
            assert!(x.is_finite());
        }
        assert!(!sol.flags.degenerate);
        // energy: E_d ≥ 0 and equal to the kinetic energy actually lost
        let (t0, t1) = (kinetic(b1) + kinetic(b2), kinetic(&a1) + kinetic(&a2));
        assert!(sol.energy_dissipated >= 0.0);
        assert!(t1 <= t0 + 1e-12 * t0 + 1e-9, "energy gain {t0} → {t1}");
        assert!((t0 - t1 - sol.energy_dissipated).abs() <= 1e-9 * t0 + 1e-9);
        // linear momentum (fixed bodies absorb the impulse)
        let m = |b: &ImpactBody| {
            if b.inv_mass > 0.0 {
                1.0 / b.inv_mass
            } else {
                0.0
            }
        };
        if b2.inv_mass > 0.0 {
            let dp = sol.dv1 * m(b1) + sol.dv2 * m(b2);
            assert!(dp.norm() <= 1e-12 * sol.impulse.norm() + 1e-12);
        }
        // friction cone
        let n = normal * (1.0 / normal.norm());
        let (pt, pn) = (sol.impulse.dot(n.perp()), sol.impulse.dot(n));
        assert!(pt.abs() <= mu * pn + 1e-9 * sol.impulse.norm() + 1e-12);
        // no interpenetration afterwards, and normal restitution when an impulse acts
        let un0 = rel_velocity(b1, b2, point).dot(n);
        let un1 = rel_velocity(&a1, &a2, point).dot(n);
        let scale = rel_velocity(b1, b2, point).norm() + 1.0;
        assert!(un1 >= -1e-9 * scale);
        if sol.kind != ImpactKind::Separating {
            assert!((un1 + e * un0).abs() <= 1e-9 * scale);
        } else {
            assert_eq!(sol.impulse, Vec2::ZERO);
        }
        // the engine's rule never needs the n·K·d or energy guards
        if rule == TangentRule::StickingImpulse {
            assert!(
                !sol.flags.friction_reduced
                    && !sol.flags.energy_gain_rejected
                    && !sol.flags.frictionless_fallback
            );
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4000))]

        #[test]
        fn random_vehicle_impacts_satisfy_invariants(
            b1 in arb_body(), b2 in arb_body(),
            px in -3.0..3.0f64, py in -3.0..3.0f64, angle in 0.0..std::f64::consts::TAU,
            e in 0.0..=1.0f64, mu in 0.0..=1.5f64,
        ) {
            check_invariants(&b1, &b2, v(px, py), Vec2::from_angle(angle), e, mu, TangentRule::StickingImpulse);
        }

        #[test]
        fn random_fixed_object_impacts_satisfy_invariants(
            b1 in arb_body(), wx in -3.0..3.0f64, wy in -3.0..3.0f64,
            px in -3.0..3.0f64, py in -3.0..3.0f64, angle in 0.0..std::f64::consts::TAU,
            e in 0.0..=1.0f64, mu in 0.0..=1.5f64,
        ) {
            check_invariants(&b1, &fixed(v(wx, wy)), v(px, py), Vec2::from_angle(angle), e, mu, TangentRule::StickingImpulse);
        }

        #[test]
        fn guards_keep_opposing_slip_rule_physical(
            b1 in arb_body(), b2 in arb_body(),
            px in -3.0..3.0f64, py in -3.0..3.0f64, angle in 0.0..std::f64::consts::TAU,
            e in 0.0..=1.0f64, mu in 0.0..=1.5f64,
        ) {
            check_invariants(&b1, &b2, v(px, py), Vec2::from_angle(angle), e, mu, TangentRule::OpposeSlip);
        }
    }
    #[test]
    fn brach_critical_impulse_ratio_ends_tangential_slip_and_keeps_normal_restitution() {
        let (b1, b2, p, n) = oblique_pair();
        for e in [0.0, 0.15, 0.4] {
            let sol = brach_pim(&b1, &b2, p, n, e, 1.0);
            let (u, u2) = (rel_velocity(&b1, &b2, p), rel_velocity(&after(&b1, sol.dv1, sol.dw1), &after(&b2, sol.dv2, sol.dw2), p));
            let t = n.perp();
            // u′_t = 0 at μ = μ₀, u′_n = −ε u_n
            assert!(u2.dot(t).abs() < 1e-9 * u.norm(), "e {e}: u′_t {}", u2.dot(t));
            assert!((u2.dot(n) + e * u.dot(n)).abs() < 1e-9 * u.norm());
            assert_eq!(sol.kind, ImpactKind::Full);
            assert!(!sol.sideswipe());
            assert!((sol.impulse_ratio_fraction().unwrap() - 1.0).abs() < 1e-9);
            // the impulse ratio exchanged is P_t / P_n in (t, n)
            let ratio = sol.impulse.dot(t) / sol.impulse.dot(n);
            assert!((sol.impulse_ratio.unwrap() - ratio).abs() < 1e-12);
        }
    }

    #[test]
    fn brach_impulse_ratio_below_critical_is_a_sideswipe_that_keeps_part_of_the_slip() {
        let (b1, b2, p, n) = oblique_pair();
        let t = n.perp();
        let u_t = rel_velocity(&b1, &b2, p).dot(t);
        let mut last = 0.0;
        for f in [0.0, 0.3, 0.7, 0.95] {
            let sol = brach_pim(&b1, &b2, p, n, 0.1, f);
            let u2 = rel_velocity(&after(&b1, sol.dv1, sol.dw1), &after(&b2, sol.dv2, sol.dw2), p).dot(t);
            // the slip keeps its sign and shrinks as f grows
            assert!(u2 * u_t > 0.0, "f {f}");
            assert!(f == 0.0 || u2.abs() < last, "f {f}");
            last = u2.abs();
            assert!(sol.sideswipe(), "f {f}");
            assert_eq!(sol.kind, ImpactKind::Sliding);
            if f > 0.0 {
                assert!((sol.impulse_ratio_fraction().unwrap() - f).abs() < 1e-12);
            }
            assert!(sol.energy_dissipated >= 0.0);
        }
    }

    #[test]
    fn kudlich_slibar_records_its_impulse_ratio_against_brach_critical_value() {
        // no t–n coupling (impulse through both CGs): a full impact reverses the slip to
        // −ε u_t, so μ/μ₀ = 1 + ε; a sliding one stays below 1 (a sideswipe)
        let b1 = body(1500.0, 2400.0, v(0.0, 0.0), v(10.0, 3.0), 0.0);
        let b2 = body(1500.0, 2400.0, v(4.0, 0.0), v(0.0, 0.0), 0.0);
        let (p, n) = (v(2.0, 0.0), v(-1.0, 0.0));
        let full = kudlich_slibar(&b1, &b2, p, n, params(0.2, 1.0));
        assert_eq!(full.kind, ImpactKind::Full);
        assert!((full.impulse_ratio_fraction().unwrap() - 1.2).abs() < 1e-9);
        assert!(!full.sideswipe());
        let sliding = kudlich_slibar(&b1, &b2, p, n, params(0.2, 0.05));
        assert_eq!(sliding.kind, ImpactKind::Sliding);
        assert!(sliding.sideswipe());
        assert!((sliding.impulse_ratio.unwrap().abs() - 0.05).abs() < 1e-12);
        // the parameter selects the law
        let by_ratio = impulse(&b1, &b2, p, n, ImpactParams { impulse_ratio: Some(0.5), ..params(0.2, 0.1) });
        assert!((by_ratio.impulse_ratio_fraction().unwrap() - 0.5).abs() < 1e-12);
    }
}
