//! A driver that follows a target speed: a longitudinal controller that drives or brakes,
//! on the tire model's limits, so that the vehicle's forward speed follows a recorded
//! series (an event data recorder's pre-crash speeds, issue 19).
//!
//! Commercial tools call this an adaptive or speed-following driver; the law here is the
//! textbook one of a cruise controller with feed-forward (Rajamani, *Vehicle Dynamics and
//! Control*, 2nd ed., Springer 2012, §5.3: the upper controller commands an acceleration,
//! the lower one realises it with throttle or brake). With the target speed v*(x) over the
//! vehicle's sequence axis x (time or travelled distance) and the forward CG speed u:
//!
//!   a_d = dv*/dt + (v* − u) / τ                      demanded acceleration
//!   dv*/dt = dv*/dx          (x = time)   or   u · dv*/dx   (x = distance)
//!   F = m (a_d − g_x) + f_r W                         net tire force before rolling resistance
//!   F ≥ 0:  drive force min(F, F_max),   brake 0
//!   F < 0:  drive 0,   brake factor k_b = −F / (μ W), clamped to [0, 1]
//!
//! with g_x the grade's gravity along the heading, W = m g cos θ the weight normal to the
//! road (for a 3D vehicle on a terrain grid: the grid's slope under the CG, `step::inputs`), f_r the rolling resistance and μ the road friction under the CG (times the mean
//! friction scale of the wheels). The brake factor is the fraction of the available
//! friction every wheel is asked for (the linear and TMeasy tires' `brake` input), so a
//! demand beyond the road's friction saturates at k_b = 1: a wheel locks unless the vehicle
//! has ABS, and the vehicle decelerates no faster than the road allows. The drive force is
//! shared by the driven wheels and limited there by the tire's friction. τ is the time
//! constant of the speed error: with a constant target and no saturation the error decays
//! as e^(−t/τ), and with the feed-forward a ramp is followed with no steady lag.

use crate::geometry::Vec2;
use crate::inputs::Sequence;
use crate::spec::SequenceAxis;

/// A validated speed-following driver of one vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedFollower {
    /// Target forward speed v*, m/s, over the vehicle's sequence axis.
    pub target: Sequence,
    /// Time constant τ of the speed error, s (> 0).
    pub time_constant_s: f64,
    /// Largest drive force the driver asks, N (`f64::INFINITY`: only the tires limit it).
    pub max_drive_force_n: f64,
}

/// The vehicle and road values the controller reads at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowInput {
    /// Sequence abscissa: time, s, or travelled distance, m.
    pub x: f64,
    /// Which of the two `x` is.
    pub over: SequenceAxis,
    /// Forward CG speed u (body x), m/s.
    pub forward_speed_mps: f64,
    /// Mass m, kg.
    pub mass_kg: f64,
    /// Gravity along the road plane projected on the heading, g_x, m/s².
    pub grade_accel_mps2: f64,
    /// Weight normal to the road, W = m g cos θ, N.
    pub weight_n: f64,
    /// Road friction under the vehicle, μ.
    pub mu: f64,
    /// Rolling resistance coefficient f_r.
    pub rolling_resistance: f64,
}

/// What the controller commands: a drive force and one brake factor for every wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowCommand {
    /// Total drive force at the driven wheels, N (≥ 0).
    pub drive_force_n: f64,
    /// Brake factor of every wheel, 0..1.
    pub brake: f64,
}

impl SpeedFollower {
    /// The command at one instant (see the module's equations).
    pub fn command(&self, inp: &FollowInput) -> FollowCommand {
        let target = self.target.eval(inp.x);
        let slope = self.target.slope(inp.x);
        // dv*/dt: the sequence's slope, times u where the axis is distance
        let feed_forward = match inp.over {
            SequenceAxis::Time => slope,
            SequenceAxis::Distance => slope * inp.forward_speed_mps,
        };
        let demand = feed_forward + (target - inp.forward_speed_mps) / self.time_constant_s;
        // net longitudinal tire force before rolling resistance
        let force = inp.mass_kg * (demand - inp.grade_accel_mps2) + inp.rolling_resistance * inp.weight_n;
        if force >= 0.0 {
            FollowCommand {
                drive_force_n: force.min(self.max_drive_force_n),
                brake: 0.0,
            }
        } else {
            let available = inp.mu * inp.weight_n;
            let brake = if available > 0.0 { (-force / available).min(1.0) } else { 1.0 };
            FollowCommand {
                drive_force_n: 0.0,
                // NaN (a corrupted state) is no brake: the step's finite check ends the run
                brake: if brake.is_nan() { 0.0 } else { brake },
            }
        }
    }
}

/// Gravity along the heading (unit vector (cos ψ, sin ψ)) of a road gravity vector, m/s².
pub fn along_heading(gravity_w: Vec2, sin: f64, cos: f64) -> f64 {
    gravity_w.x * cos + gravity_w.y * sin
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(x: f64, u: f64) -> FollowInput {
        FollowInput {
            x,
            over: SequenceAxis::Time,
            forward_speed_mps: u,
            mass_kg: 1500.0,
            grade_accel_mps2: 0.0,
            weight_n: 1500.0 * crate::G,
            mu: 0.8,
            rolling_resistance: 0.0,
        }
    }

    fn follower(at: Vec<f64>, value: Vec<f64>) -> SpeedFollower {
        SpeedFollower {
            target: Sequence::new(at, value),
            time_constant_s: 0.5,
            max_drive_force_n: f64::INFINITY,
        }
    }

    #[test]
    fn on_target_speed_with_no_resistance_the_driver_neither_drives_nor_brakes() {
        let c = follower(vec![0.0], vec![20.0]).command(&input(1.0, 20.0));
        assert_eq!(c.drive_force_n, 0.0);
        assert_eq!(c.brake, 0.0);
    }

    #[test]
    fn a_falling_target_is_met_by_the_brake_factor_that_gives_its_deceleration() {
        // v* falls at 4 m/s²: k_b = m·4 / (μ m g) = 4 / (0.8 g)
        let c = follower(vec![0.0, 5.0], vec![30.0, 10.0]).command(&input(2.0, 22.0));
        assert_eq!(c.drive_force_n, 0.0);
        assert!((c.brake - 4.0 / (0.8 * crate::G)).abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn a_demand_beyond_the_road_friction_saturates_the_brake_at_one() {
        let c = follower(vec![0.0, 1.0], vec![30.0, 0.0]).command(&input(0.5, 15.0));
        assert_eq!(c.brake, 1.0);
    }

    #[test]
    fn the_drive_force_is_capped_and_pays_for_rolling_resistance_and_grade() {
        let mut inp = input(1.0, 20.0);
        inp.rolling_resistance = 0.015;
        inp.grade_accel_mps2 = -0.2; // uphill
        let f = follower(vec![0.0], vec![20.0]);
        let c = f.command(&inp);
        let expected = 1500.0 * 0.2 + 0.015 * 1500.0 * crate::G;
        assert!((c.drive_force_n - expected).abs() < 1e-9, "{c:?}");
        let capped = SpeedFollower { max_drive_force_n: 100.0, ..f }.command(&inp);
        assert_eq!(capped.drive_force_n, 100.0);
    }
}
