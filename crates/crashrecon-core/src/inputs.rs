//! Driver inputs: piecewise-linear sequences over time or travelled distance.
//!
//! A sequence holds its first value before its first abscissa and its last value after
//! its last one (PC-Crash "sequences" keep the last action). Inputs are evaluated once per
//! step into a [`DriverCommand`].

use crate::driver::SpeedFollower;
use crate::spec::SequenceAxis;
use crate::steering::SteeringMap;

/// A validated piecewise-linear function y(x), x strictly increasing.
#[derive(Debug, Clone, PartialEq)]
pub struct Sequence {
    at: Vec<f64>,
    value: Vec<f64>,
}

impl Sequence {
    /// Build from validated abscissae and values (same length ≥ 1, `at` strictly increasing).
    pub(crate) fn new(at: Vec<f64>, value: Vec<f64>) -> Self {
        Sequence { at, value }
    }

    /// The same sequence with every value multiplied by `k`.
    pub(crate) fn scaled(&self, k: f64) -> Self {
        Sequence {
            at: self.at.clone(),
            value: self.value.iter().map(|v| v * k).collect(),
        }
    }

    /// Error unless every value satisfies |v| ≤ `max`.
    pub(crate) fn check_abs_max(&self, field: &str, max: f64) -> Result<(), crate::ModelError> {
        match self.value.iter().position(|v| v.abs() > max) {
            Some(i) => Err(crate::ModelError::new(
                format!("{field}.value[{i}]"),
                format!("must satisfy |value| <= {max}, got {}", self.value[i]),
            )),
            None => Ok(()),
        }
    }

    /// Abscissa of the last knot (the value is constant after it).
    pub fn last_at(&self) -> f64 {
        self.at[self.at.len() - 1]
    }

    /// A constant sequence.
    pub fn constant(v: f64) -> Self {
        Sequence {
            at: vec![0.0],
            value: vec![v],
        }
    }

    /// Value at abscissa `x` (linear interpolation, constant extrapolation).
    pub fn eval(&self, x: f64) -> f64 {
        let n = self.at.len();
        if n == 1 || x <= self.at[0] {
            return self.value[0];
        }
        if x >= self.at[n - 1] {
            return self.value[n - 1];
        }
        // first index with at[i] > x; 1 ≤ i ≤ n−1 here
        let i = self.at.partition_point(|&a| a <= x);
        let (x0, x1) = (self.at[i - 1], self.at[i]);
        let (y0, y1) = (self.value[i - 1], self.value[i]);
        // y = y0 + (y1 − y0)(x − x0)/(x1 − x0)
        y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    }

    /// Slope dy/dx at abscissa `x`: the slope of the segment holding `x` (the right one at
    /// a vertex), 0 outside the abscissae where the sequence is held constant.
    pub fn slope(&self, x: f64) -> f64 {
        let n = self.at.len();
        if n == 1 || x < self.at[0] || x >= self.at[n - 1] {
            return 0.0;
        }
        let i = self.at.partition_point(|&a| a <= x);
        (self.value[i] - self.value[i - 1]) / (self.at[i] - self.at[i - 1])
    }
}


/// Driver inputs of one vehicle, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleInputs {
    /// Abscissa of every sequence.
    pub over: SequenceAxis,
    /// Front road-wheel steer angle, rad (the steering-wheel angle when `steer_map` is set).
    pub steer: Option<Sequence>,
    /// Steering-wheel → road-wheel table applied to `steer` each step.
    pub steer_map: Option<SteeringMap>,
    /// Brake factor per wheel (FL, FR, RL, RR), 0..1.
    pub brake: [Option<Sequence>; 4],
    /// Anti-lock braking.
    pub abs: bool,
    /// Total drive force, N.
    pub drive_force: Option<Sequence>,
    /// A driver that follows a target speed: it sets the drive force and the brakes up to
    /// the vehicle's first impulse, after which `brake` and `drive_force` act.
    pub follow_speed: Option<SpeedFollower>,
}

/// What the driver commands at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DriverCommand {
    /// Front road-wheel steer angle, rad.
    pub steer: f64,
    /// Brake factor per wheel, clamped to 0..1.
    pub brake: [f64; 4],
    /// Total drive force, N (≥ 0).
    pub drive_force: f64,
}

impl VehicleInputs {
    /// Whether an input that can set a standing vehicle moving (the drive force, a speed
    /// target, and with `on_slope` the brakes, released on a grade) still changes after time
    /// `t`: a run whose vehicles are all at rest does not end before that (over distance
    /// such inputs cannot change while the vehicle stands).
    pub fn may_start_after(&self, t: f64, on_slope: bool) -> bool {
        if self.over != SequenceAxis::Time {
            return false;
        }
        let pending = |s: &Option<Sequence>| s.as_ref().is_some_and(|s| s.last_at() > t);
        pending(&self.drive_force)
            || (on_slope && self.brake.iter().any(pending))
            || self.follow_speed.as_ref().is_some_and(|f| f.target.last_at() > t)
    }

    /// Evaluate the command at time `t` after `distance` metres of CG travel.
    pub fn command(&self, t: f64, distance: f64) -> DriverCommand {
        let x = match self.over {
            SequenceAxis::Time => t,
            SequenceAxis::Distance => distance,
        };
        let eval = |s: &Option<Sequence>| s.as_ref().map_or(0.0, |s| s.eval(x));
        let mut brake = [0.0; 4];
        for (b, s) in brake.iter_mut().zip(&self.brake) {
            *b = eval(s).clamp(0.0, 1.0);
        }
        let steer = match &self.steer_map {
            Some(map) => map.road_wheel(eval(&self.steer)),
            None => eval(&self.steer),
        };
        DriverCommand {
            steer,
            brake,
            drive_force: eval(&self.drive_force).max(0.0),
        }
    }

    /// True when no sequence is given (the command is identically zero).
    pub fn is_idle(&self) -> bool {
        self.steer.is_none()
            && self.brake.iter().all(Option::is_none)
            && self.drive_force.is_none()
            && self.follow_speed.is_none()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sequence_interpolates_linearly_and_holds_ends() {
        let s = Sequence::new(vec![1.0, 3.0], vec![0.0, 1.0]);
        assert_eq!(s.eval(0.0), 0.0);
        assert_eq!(s.eval(1.0), 0.0);
        assert!((s.eval(2.0) - 0.5).abs() < 1e-15);
        assert_eq!(s.eval(3.0), 1.0);
        assert_eq!(s.eval(10.0), 1.0);
    }

    #[test]
    fn sequence_slope_is_the_segment_slope_and_zero_where_held() {
        let s = Sequence::new(vec![1.0, 3.0, 4.0], vec![0.0, 1.0, -1.0]);
        assert_eq!(s.slope(0.5), 0.0);
        assert_eq!(s.slope(1.0), 0.5);
        assert_eq!(s.slope(2.0), 0.5);
        assert_eq!(s.slope(3.0), -2.0);
        assert_eq!(s.slope(4.0), 0.0);
        assert_eq!(Sequence::constant(3.0).slope(1.0), 0.0);
    }

    #[test]
    fn brake_command_is_clamped_to_unit_interval() {
        let inputs = VehicleInputs {
            over: SequenceAxis::Time,
            steer: None,
            steer_map: None,
            brake: [
                Some(Sequence::constant(1.5)),
                Some(Sequence::constant(-0.2)),
                None,
                Some(Sequence::constant(0.4)),
            ],
            abs: false,
            drive_force: Some(Sequence::constant(-10.0)),
            follow_speed: None,
        };
        let c = inputs.command(0.0, 0.0);
        assert_eq!(c.brake, [1.0, 0.0, 0.0, 0.4]);
        assert_eq!(c.drive_force, 0.0);
    }
}
