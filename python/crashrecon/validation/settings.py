"""Every rule and setting of the RICSAC validation, in one place.

The same values are used for every test; nothing here is chosen per test. Each value says
where it comes from. Changing one changes the committed report (``docs/validation/``), so
regenerate it with ``crashrecon validate ricsac -o docs/validation`` in the same commit.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

__all__ = ["DEFAULT", "BlindSettings", "ForwardRules", "ImpulseRules", "LimitSettings", "PosteriorSettings", "Settings", "SpeedFitSettings"]


@dataclass(frozen=True)
class ImpulseRules:
    """Tables 2, 4 and 5: the impulse step with the tire forces until separation."""

    #: Time from the impulse exchange to separation, s. The impulse is exchanged at maximum
    #: engagement; the engine's default penetration time is 0.05 s (PC-Crash 45–60 ms, SAE
    #: 960886) and a RICSAC-type contact lasts about 0.1 s (CRASH-97 figure caption, McHenry &
    #: McHenry SAE 970949: impact at 0.100 s, separation at 0.208 s), so the measured
    #: separation state is compared with the engine state this long after the impulse.
    separation_delay: float = 0.05


@dataclass(frozen=True)
class ForwardRules:
    """Table 3a (and the defaults of every engine run): one rule for every test."""

    #: Tire–road friction: ASTM E274 skid number 87 (Day 2004, all four tests) = 100 × the
    #: locked-wheel friction at 40 mph, i.e. μ = 0.87.
    road_mu: float = 0.87
    #: Restitution ε: the engine default; Brach 1987 Table 1 fits e = 0–0.42 to these tests
    #: (median 0.07), Virtual CRASH (Scurlock, Table 2) 0.08–0.21.
    restitution: float = 0.1
    #: Inter-vehicle friction μ: high enough not to cap the impulse, since every RICSAC
    #: vehicle-to-vehicle test reached the critical impulse ratio (Brach et al. SAE
    #: 2014-01-0469); Virtual CRASH fitted 0.65–1.0 (Scurlock, Table 2).
    friction: float = 1.0
    #: Post-impact rolling resistance of every wheel (the only post-impact drag; no braking
    #: or steering, as in the tests: Day 2004). Fitted once to the rest positions of all four
    #: tests (one value for every vehicle; see ``drag_fit_grid``) — reported as fitted.
    #: ``None``: fit it; a number: use it.
    post_impact_rolling_resistance: float | None = None
    #: Grid searched for the common post-impact rolling resistance (dimensionless).
    drag_fit_grid: tuple[float, ...] = tuple(round(0.01 * k, 2) for k in range(1, 31))
    #: Secondary impacts between the outlines after the first impulse (the engine's
    #: automatic contact, PC-Crash's procedure), with the same ε and μ.
    secondary_contact: bool = True
    #: Simulation limit, s (every vehicle has come to rest long before).
    t_max: float = 20.0


@dataclass(frozen=True)
class SpeedFitSettings:
    """Table 4: impact speeds from the separation velocities and pre-impact headings."""

    #: Bounds of the fitted impact speeds, m/s (the same for every test).
    speed_bounds: tuple[float, float] = (0.0, 40.0)
    #: Bounds of the fitted restitution and inter-vehicle friction.
    restitution_bounds: tuple[float, float] = (0.0, 0.5)
    friction_bounds: tuple[float, float] = (0.1, 1.2)
    #: Start points of the multi-start least-squares search: speeds (m/s) × ε × μ.
    start_speeds: tuple[float, ...] = (5.0, 12.0, 20.0)
    start_restitution: float = 0.1
    start_friction: float = 0.8
    #: Sample first (issue 18): the least-squares search also starts from the best
    #: ``sample_starts`` of ``sample_size`` seeded uniform samples of the whole box. A full
    #: impulse is flat in μ above its critical value, so a start on that plateau kept μ at its
    #: start value (0.8 in four tests of the first Table 4).
    sample_size: int = 1024
    sample_starts: int = 2
    sample_seed: int = 20261225
    #: Bound of the impulse-point offset from the crush-centroid rule point (Table 2), m,
    #: each axis, fitted with the speeds so that the yaw rates place the impulse line: the
    #: same ±0.3 m as the blind search (``BlindSettings.point_offset_bound``, docs/methods.md
    #: §4.3). 0 keeps the rule point.
    point_offset_bound: float = 0.3
    #: Uncertainty of the inputs, used for the 95 % intervals of both methods (first-order
    #: propagation): separation velocity components, separation yaw rates, pre-impact
    #: headings. Our estimates, of the order of the momentum floor of Table 1.
    sigma_velocity: float = 0.3
    sigma_yaw_rate: float = 0.3
    sigma_heading_deg: float = 2.0


@dataclass(frozen=True)
class BlindSettings:
    """Tables 3a (fitted) and 3b: the reconstruction optimizer's free parameters and bounds,
    the same for every test."""

    #: Impact speeds of the moving vehicles, m/s (3b only). The search starts from
    #: ``start_speed`` and the momentum (COLM) windows of the rest evidence.
    speed_bounds: tuple[float, float] = (0.5, 30.0)
    start_speed: float = 10.0
    #: Restitution and inter-vehicle friction of the first impulse (docs/methods.md §4.3).
    restitution_bounds: tuple[float, float] = (0.0, 0.4)
    friction_bounds: tuple[float, float] = (0.3, 1.2)
    #: Impulse-point offset from the crush-centroid point, m, each axis (docs/methods.md §4.3).
    point_offset_bound: float = 0.3
    #: Post-impact front-wheel steer of each vehicle (wheel damage), rad: ±5° (docs/methods.md
    #: §5.3; Virtual CRASH needed −2.7° on RICSAC 6, Scurlock).
    steer_bound: float = math.radians(5.0)
    #: Post-impact rolling resistance of each vehicle.
    rolling_resistance_bounds: tuple[float, float] = (0.01, 0.3)
    #: Table 3a (fitted, with lock-ups) only: brake factor (0 rolling ... 1 locked) of each
    #: wheel the damage can jam (``scenario.damage_wheels``), as Day fitted SIMON's wheel
    #: lock-ups to the test data. Not freed in 3b or 3c: with the speeds unknown as well, the
    #: extra freedom leaves the speeds still less determined.
    damage_wheel_brake: tuple[float, float] = (0.0, 1.0)
    #: 3b: prior SD of each post-impact rolling resistance around its leave-one-out mean (the
    #: median of the values fitted in 3a, speeds as measured, on the other tests). Our
    #: choice, of the order of the spread of those fitted values.
    drag_prior_sd: float = 0.05
    #: Optimizer budget (CMA-ES simulations), restarts, seed, threads (results do not
    #: depend on the thread count).
    budget: int = 3000
    restarts: int = 2
    #: 3b and 3e (speeds unknown too): the optimizer runs once from each of this many seeds
    #: (``seed``, ``seed`` + 1, ...) and the fit with the lowest objective is kept — a
    #: multi-start decided by the objective alone. With one seed the search ended far from
    #: the best fit on some tests (RICSAC 6: J 4.4e-4 against 0.3–0.4e-4 from other seeds).
    blind_starts: int = 3
    #: While a fit misses the rest poses, restarts continue up to this many times the budget
    #: (the library default is 12; 4 keeps the suite within minutes: on these tests the
    #: misses come from the model and the data, not from the search).
    extend: float = 4.0
    seed: int = 20261212
    threads: int | None = None
    #: Searches run at once on threads (the starts of a blind fit, the fits of 3a, the points
    #: of a profile). The results do not depend on it: each search draws from its own seeded
    #: generators (``optimize.py``); it only fills the cores while one search's
    #: Python side runs between simulation batches.
    parallel_searches: int = 2


@dataclass(frozen=True)
class LimitSettings:
    """Tables 3c, 3d and 3f (``limits.py``): what limits Table 3b. The free parameters and
    bounds are those of :class:`BlindSettings`; only the search effort differs."""

    #: 3c: impact speeds held at these multiples of the measured speeds (measured ratio kept).
    profile_factors: tuple[float, ...] = tuple(round(0.5 + 0.1 * k, 1) for k in range(11))
    #: 3c and 3d: optimizer budget per fit (CMA-ES simulations) and restarts, no extension.
    #: At 1500 / 1 the 3c fit at k = 1 reproduces the δ_T of Table 3a (fitted, budget 3000
    #: extended) to 0.05 percentage points on all four tests.
    profile_budget: int = 1500
    profile_restarts: int = 1
    runout_budget: int = 1500
    #: 3f: the search "misses" a twin's exact fit (δ_T = 0 at k = 1) when it reports a fit at
    #: another speed factor better than its fit at k = 1 by more than this δ_T (0.5
    #: percentage point; exact ties, as on a flat profile, do not count).
    twin_search_margin: float = 0.005
    #: 3g (the needle): around each twin's exact fit, ``needle_samples`` seeded uniform
    #: samples in boxes of ± each fraction of every free parameter's search range (speeds as
    #: measured), and each parameter alone moved by ± ``needle_oat_fraction`` of its range.
    needle_fractions: tuple[float, ...] = (0.005, 0.01, 0.025, 0.05, 0.1)
    needle_samples: int = 200
    needle_oat_fraction: float = 0.01
    needle_threshold: float = 0.02
    needle_seed: int = 20261225


@dataclass(frozen=True)
class PosteriorSettings:
    """Table 7 (``posterior.py``): the priors and the sampler of the posterior blind
    reconstruction, one set for every test and both levels. Each prior says where it comes
    from; where it is our choice it says so."""

    #: Restitution ε, uniform. Brach's impulse-model fits of RICSAC 1–12 (Brach 1987, in the
    #: data files) lie in 0–0.42 (RICSAC 10: 0.42); the prior spans them with a margin.
    restitution: tuple[float, float] = (0.0, 0.5)
    #: Inter-vehicle friction μ, uniform. Brach's fitted impulse ratios |μ| of RICSAC 1–12 lie
    #: in 0.03–0.97 and a sliding impulse needs μ ≥ |T/N|; the bounds of Table 4.
    friction: tuple[float, float] = (0.1, 1.2)
    #: Impulse point: uniform within ± this of the crush-centroid rule point per axis, m (the
    #: crush region's extent; ``BlindSettings.point_offset_bound``).
    point_offset: float = 0.3
    #: Impact speed of each moving vehicle, uniform, m/s: the search bounds of Tables 3b and
    #: 4 (flat, so that the interval is what the evidence says).
    trajectory_speed: tuple[float, float] = (0.5, 30.0)
    impulse_speed: tuple[float, float] = (0.5, 40.0)
    #: Impulse level: pre-impact headings, normal around the measured one, SD in degrees
    #: (``SpeedFitSettings.sigma_heading_deg``).
    heading_sd_deg: float = 2.0
    #: Trajectory level: road friction, truncated normal around the ASTM skid number 87
    #: (Day 2004), SD and bounds our choice (a locked ASTM test tire at 64 km/h against the
    #: test cars' tires).
    road_mu_sd: float = 0.05
    road_mu_bounds: tuple[float, float] = (0.7, 1.0)
    # Post-impact drag and steer are as in 3b (``BlindSettings``: rolling resistance truncated
    # normal, SD ``drag_prior_sd``, around the leave-one-out median of 3a's fitted values;
    # steer uniform within ± ``steer_bound``).

    #: Likelihood floors of the rest-pose misfit (per axis, m; heading, degrees), used only
    #: where the leave-one-out misfit of the other tests is smaller. Our choice: the scale
    #: of a site survey of rest positions.
    rest_floor_m: float = 0.1
    rest_floor_deg: float = 1.0
    #: Sequential Monte Carlo (``crashrecon.sensitivity.smc``): particles per test and seed.
    particles_trajectory: int = 400
    particles_impulse: int = 1000
    seed: int = 20261225
    #: Coverage on synthetic twins (in the style of Davis, SAE 2014-01-0467), the same
    #: settings as the real tests: per test this many twins whose evidence is the model's own
    #: at the measured speeds (the fits at the measured speeds: Table 3a fitted, and the
    #: impulse level's fit of ε, μ and the point) plus noise drawn from the likelihood.
    twins_trajectory: int = 1
    twins_impulse: int = 3


@dataclass(frozen=True)
class Settings:
    """All settings of one validation run."""

    impulse: ImpulseRules = field(default_factory=ImpulseRules)
    forward: ForwardRules = field(default_factory=ForwardRules)
    speed_fit: SpeedFitSettings = field(default_factory=SpeedFitSettings)
    blind: BlindSettings = field(default_factory=BlindSettings)
    limits: LimitSettings = field(default_factory=LimitSettings)
    posterior: PosteriorSettings = field(default_factory=PosteriorSettings)

    def as_dict(self) -> dict[str, Any]:
        """Plain dict for the JSON report."""
        return asdict(self)


DEFAULT = Settings()
