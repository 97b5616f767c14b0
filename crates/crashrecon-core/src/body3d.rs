//! The 6-DOF rigid body of the 3D vehicle model (`vehicle3d.rs`; design:
//! `docs/vehicle-3d.md`).
//!
//! State: CG position X_w, orientation q (unit quaternion, body → world), CG velocity V_w
//! and the angular momentum about the CG in the world frame L_w = R I_b ω_b (constant without
//! torque, so the torque-free body conserves it exactly). Principal body axes (x forward,
//! y left, z up, ISO 8855) with the inertia I_b = diag(I_x, I_y, I_z); a vehicle's small
//! product I_xz is neglected (an assumption to revisit with measured inertia tensors).
//!
//! Step of length dt with the world force F_w and torque M_w about the CG, constant over
//! the step:
//!   V' = V + F_w/m dt,          X' = X + V' dt                 (semi-implicit Euler),
//!   L' = L + M_w dt,            ω_b(q) = I_b⁻¹ Rᵀ(q) L',
//!   q_½ = q ⊗ exp(¼ ω_b(q) dt), q' = q ⊗ exp(½ ω_b(q_½) dt)    (midpoint on the rotation),
//! with exp(v) = (cos|v|, sin|v| v/|v|) the quaternion of the rotation by 2|v| about v, and q'
//! renormalised. Second order in the orientation; no Euler angles, so no gimbal lock at
//! ±90° pitch.

use std::ops::{Add, AddAssign, Mul, Neg, Sub};

/// A 3-vector (world or body frame, as the name of the variable says).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Vec3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

impl Vec3 {
    /// The zero vector.
    pub const ZERO: Vec3 = Vec3 { x: 0.0, y: 0.0, z: 0.0 };

    /// From components.
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Vec3 { x, y, z }
    }

    /// Dot product.
    #[inline]
    pub fn dot(self, o: Vec3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Cross product.
    #[inline]
    pub fn cross(self, o: Vec3) -> Vec3 {
        Vec3::new(self.y * o.z - self.z * o.y, self.z * o.x - self.x * o.z, self.x * o.y - self.y * o.x)
    }

    /// Euclidean norm.
    #[inline]
    pub fn norm(self) -> f64 {
        self.dot(self).sqrt()
    }

    /// All components finite.
    #[inline]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }

    /// Component-wise product (a diagonal matrix times a vector).
    #[inline]
    pub fn scale(self, d: Vec3) -> Vec3 {
        Vec3::new(self.x * d.x, self.y * d.y, self.z * d.z)
    }
}

impl Add for Vec3 {
    type Output = Vec3;
    fn add(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl AddAssign for Vec3 {
    fn add_assign(&mut self, o: Vec3) {
        *self = *self + o;
    }
}

impl Sub for Vec3 {
    type Output = Vec3;
    fn sub(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl Neg for Vec3 {
    type Output = Vec3;
    fn neg(self) -> Vec3 {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}

impl Mul<f64> for Vec3 {
    type Output = Vec3;
    fn mul(self, k: f64) -> Vec3 {
        Vec3::new(self.x * k, self.y * k, self.z * k)
    }
}

/// A unit quaternion (w, x, y, z): the rotation body → world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quat {
    /// Scalar part.
    pub w: f64,
    /// Vector part.
    pub v: Vec3,
}

impl Quat {
    /// No rotation.
    pub const IDENTITY: Quat = Quat { w: 1.0, v: Vec3::ZERO };

    /// The rotation by `angle` about the unit `axis`.
    pub fn from_axis_angle(axis: Vec3, angle: f64) -> Quat {
        let (s, c) = (0.5 * angle).sin_cos();
        Quat { w: c, v: axis * s }
    }

    /// Heading, pitch and roll as ISO 8855 yaw ψ, pitch θ, roll φ (z-y-x order).
    pub fn from_yaw_pitch_roll(yaw: f64, pitch: f64, roll: f64) -> Quat {
        let z = Quat::from_axis_angle(Vec3::new(0.0, 0.0, 1.0), yaw);
        let y = Quat::from_axis_angle(Vec3::new(0.0, 1.0, 0.0), pitch);
        let x = Quat::from_axis_angle(Vec3::new(1.0, 0.0, 0.0), roll);
        z.mul(y).mul(x)
    }

    /// exp(v): the rotation by 2|v| about v.
    #[inline]
    pub fn exp(v: Vec3) -> Quat {
        let n = v.norm();
        if n < 1e-12 {
            // sin n / n → 1
            return Quat { w: 1.0, v }.normalized();
        }
        let (s, c) = n.sin_cos();
        Quat { w: c, v: v * (s / n) }
    }

    /// Hamilton product self ⊗ o (apply o first, then self).
    #[inline]
    pub fn mul(self, o: Quat) -> Quat {
        Quat {
            w: self.w * o.w - self.v.dot(o.v),
            v: o.v * self.w + self.v * o.w + self.v.cross(o.v),
        }
    }

    /// Rotate a body-frame vector into the world frame.
    #[inline]
    pub fn rotate(self, b: Vec3) -> Vec3 {
        // v' = b + 2w (u × b) + 2 u × (u × b)
        let t = self.v.cross(b) * 2.0;
        b + t * self.w + self.v.cross(t)
    }

    /// Rotate a world-frame vector into the body frame.
    #[inline]
    pub fn unrotate(self, w: Vec3) -> Vec3 {
        Quat { w: self.w, v: -self.v }.rotate(w)
    }

    /// Norm √(w² + |v|²).
    pub fn norm(self) -> f64 {
        (self.w * self.w + self.v.dot(self.v)).sqrt()
    }

    /// The same rotation with unit norm.
    #[inline]
    pub fn normalized(self) -> Quat {
        let k = 1.0 / self.norm();
        Quat { w: self.w * k, v: self.v * k }
    }
}

/// Mass properties of a rigid body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Mass m, kg.
    pub mass: f64,
    /// Principal inertia about the CG (I_x roll, I_y pitch, I_z yaw), body frame, kg·m².
    pub inertia_b: Vec3,
}

/// The state of one rigid body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// CG position, world, m.
    pub position_w: Vec3,
    /// Orientation, body → world.
    pub orientation: Quat,
    /// CG velocity, world, m/s.
    pub velocity_w: Vec3,
    /// Angular momentum about the CG, world, kg·m²/s.
    pub momentum_w: Vec3,
}

impl RigidBody {
    /// Angular velocity in the body frame for the orientation `q`: ω_b = I⁻¹ Rᵀ(q) L_w.
    #[inline]
    fn omega_b(&self, q: Quat, mp: &MassProperties) -> Vec3 {
        let i = mp.inertia_b;
        q.unrotate(self.momentum_w).scale(Vec3::new(1.0 / i.x, 1.0 / i.y, 1.0 / i.z))
    }

    /// Angular velocity ω, body frame, rad/s.
    pub fn angular_velocity_b(&self, mp: &MassProperties) -> Vec3 {
        self.omega_b(self.orientation, mp)
    }

    /// Kinetic energy ½ m V² + ½ ω·L, J.
    pub fn kinetic_energy(&self, mp: &MassProperties) -> f64 {
        let w = self.angular_velocity_b(mp);
        0.5 * mp.mass * self.velocity_w.dot(self.velocity_w) + 0.5 * w.dot(w.scale(mp.inertia_b))
    }

    /// Advance by dt under the world force `force_w` and torque `torque_w` about the CG.
    pub fn step(&mut self, mp: &MassProperties, force_w: Vec3, torque_w: Vec3, dt: f64) {
        // V' = V + F/m dt, X' = X + V' dt: semi-implicit (symplectic) Euler, whose energy
        // stays bounded on the suspension's springs (the trapezoid X' = X + ½(V + V') dt
        // with forces of the old state grows an undamped oscillation by ½ω²dt² per step)
        let v_new = self.velocity_w + force_w * (dt / mp.mass);
        self.position_w += v_new * dt;
        self.velocity_w = v_new;
        // L' = L + M dt
        self.momentum_w += torque_w * dt;
        // midpoint on the rotation: q_½ = q ⊗ exp(¼ ω(q) dt), q' = q ⊗ exp(½ ω(q_½) dt)
        let q = self.orientation;
        let half = q.mul(Quat::exp(self.omega_b(q, mp) * (0.25 * dt))).normalized();
        self.orientation = q.mul(Quat::exp(self.omega_b(half, mp) * (0.5 * dt))).normalized();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sedan() -> MassProperties {
        // the LFDM Sedan's roll, pitch and yaw inertia (24dof vehicle.json: jx, jy, jz)
        MassProperties {
            mass: 1671.26,
            inertia_b: Vec3::new(296.868, 1119.47, 1242.33),
        }
    }

    fn at_rest() -> RigidBody {
        RigidBody {
            position_w: Vec3::ZERO,
            orientation: Quat::IDENTITY,
            velocity_w: Vec3::ZERO,
            momentum_w: Vec3::ZERO,
        }
    }

    #[test]
    fn free_fall_follows_the_semi_implicit_scheme_and_converges_to_half_g_t_squared() {
        let mp = sedan();
        let mut b = at_rest();
        let g = Vec3::new(0.0, 0.0, -9.81 * mp.mass);
        let dt = 0.002;
        for _ in 0..500 {
            b.step(&mp, g, Vec3::ZERO, dt);
        }
        // the scheme's exact discrete solution: z_n = −g dt² n(n+1)/2, i.e. ½ g t² + ½ g t dt
        let n = 500.0;
        assert!((b.position_w.z + 9.81 * dt * dt * n * (n + 1.0) / 2.0).abs() < 1e-9, "{:?}", b.position_w);
        assert!((b.position_w.z + 0.5 * 9.81).abs() <= 0.5 * 9.81 * dt + 1e-9);
        assert_eq!(b.orientation, Quat::IDENTITY);
    }

    #[test]
    fn torque_free_body_conserves_momentum_exactly_and_energy_closely() {
        let mp = sedan();
        let mut b = at_rest();
        b.orientation = Quat::from_yaw_pitch_roll(0.3, -0.2, 0.5);
        // a tumble about all three axes, mostly about the intermediate (pitch) axis
        b.momentum_w = b.orientation.rotate(Vec3::new(0.3, 2.0, 0.2).scale(mp.inertia_b));
        let (l0, e0) = (b.momentum_w, b.kinetic_energy(&mp));
        for _ in 0..5000 {
            b.step(&mp, Vec3::ZERO, Vec3::ZERO, 0.002);
            assert!((b.orientation.norm() - 1.0).abs() < 1e-12);
        }
        assert_eq!(b.momentum_w, l0);
        let e = b.kinetic_energy(&mp);
        assert!((e - e0).abs() < 2e-3 * e0, "energy {e0} → {e}");
    }

    #[test]
    fn steady_spin_about_a_principal_axis_rotates_at_its_rate_through_pitch_90_degrees() {
        let mp = sedan();
        let mut b = at_rest();
        // pitch at 1 rad/s for π/2 s: nose straight down, no gimbal lock
        b.momentum_w = Vec3::new(0.0, mp.inertia_b.y, 0.0);
        let n = 785;
        let dt = std::f64::consts::FRAC_PI_2 / n as f64;
        for _ in 0..n {
            b.step(&mp, Vec3::ZERO, Vec3::ZERO, dt);
        }
        // ISO 8855: positive pitch about +y turns the nose (body +x) down, towards world −z
        let nose = b.orientation.rotate(Vec3::new(1.0, 0.0, 0.0));
        assert!((nose - Vec3::new(0.0, 0.0, -1.0)).norm() < 1e-9, "{nose:?}");
        let w = b.angular_velocity_b(&mp);
        assert!((w - Vec3::new(0.0, 1.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn yaw_pitch_roll_quaternion_rotates_as_iso_8855() {
        let q = Quat::from_yaw_pitch_roll(std::f64::consts::FRAC_PI_2, 0.0, 0.0);
        // yaw 90°: body x points along world +Y
        assert!((q.rotate(Vec3::new(1.0, 0.0, 0.0)) - Vec3::new(0.0, 1.0, 0.0)).norm() < 1e-15);
        let q = Quat::from_yaw_pitch_roll(0.0, 0.0, 0.4);
        let v = Vec3::new(0.3, -1.0, 2.0);
        assert!((q.unrotate(q.rotate(v)) - v).norm() < 1e-15);
    }
}
