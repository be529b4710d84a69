//! Rigid bodies: the character's body (point mass or oriented elongated body), bridge planks
//! and boxes. Plain data; the impulse maths is in [`crate::solver`].
//!
//! All vectors are in the world frame unless the name says `_body`.

use glam::{DMat3, DQuat, DVec3};

/// A rigid body's state and mass properties. Static bodies have zero inverse mass and inertia.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// Centre of mass, world frame, m.
    pub pos: DVec3,
    /// Linear velocity of the CoM, world frame, m/s.
    pub vel: DVec3,
    /// Orientation, body frame to world frame (unit quaternion).
    pub orientation: DQuat,
    /// Angular velocity, world frame, rad/s.
    pub ang_vel: DVec3,
    /// Inverse mass 1/m, 1/kg (0 for static).
    pub inv_mass: f64,
    /// Inverse principal moments of inertia in the body frame, 1/(kg m^2) (0 for none).
    pub inv_inertia_body: DVec3,
}

impl RigidBody {
    /// A static body (the ground): infinite mass, no rotation.
    pub const STATIC: RigidBody = RigidBody {
        pos: DVec3::ZERO,
        vel: DVec3::ZERO,
        orientation: DQuat::IDENTITY,
        ang_vel: DVec3::ZERO,
        inv_mass: 0.0,
        inv_inertia_body: DVec3::ZERO,
    };

    /// A body of `mass_kg` with body-frame principal inertia `inertia_body` (kg m^2; a zero
    /// component means that axis does not rotate, as for the point mass) at rest at `pos`.
    pub fn new(mass_kg: f64, inertia_body: DVec3, pos: DVec3) -> Self {
        let inv = |i: f64| if i > 0.0 { 1.0 / i } else { 0.0 };
        Self {
            pos,
            vel: DVec3::ZERO,
            orientation: DQuat::IDENTITY,
            ang_vel: DVec3::ZERO,
            inv_mass: 1.0 / mass_kg,
            inv_inertia_body: DVec3::new(
                inv(inertia_body.x),
                inv(inertia_body.y),
                inv(inertia_body.z),
            ),
        }
    }

    /// Mass, kg (infinite for static bodies).
    pub fn mass(&self) -> f64 {
        if self.inv_mass > 0.0 {
            1.0 / self.inv_mass
        } else {
            f64::INFINITY
        }
    }

    /// Rotation matrix body -> world.
    pub fn rotation(&self) -> DMat3 {
        DMat3::from_quat(self.orientation)
    }

    /// Inverse inertia tensor in the world frame, `R I_body^-1 R^T`, 1/(kg m^2).
    pub fn inv_inertia_world(&self) -> DMat3 {
        if self.inv_inertia_body == DVec3::ZERO {
            return DMat3::ZERO;
        }
        let r = self.rotation();
        r * DMat3::from_diagonal(self.inv_inertia_body) * r.transpose()
    }

    /// Inertia tensor in the world frame `R I_body R^T` (zero on axes with no inertia).
    pub fn inertia_world(&self) -> DMat3 {
        let inv = |i: f64| if i > 0.0 { 1.0 / i } else { 0.0 };
        let r = self.rotation();
        let ib = DVec3::new(
            inv(self.inv_inertia_body.x),
            inv(self.inv_inertia_body.y),
            inv(self.inv_inertia_body.z),
        );
        r * DMat3::from_diagonal(ib) * r.transpose()
    }

    /// Velocity of the material point at world position `p`, m/s: `v + w x (p - x)`.
    pub fn velocity_at(&self, p: DVec3) -> DVec3 {
        self.vel + self.ang_vel.cross(p - self.pos)
    }

    /// Linear momentum m v, kg m/s (zero for static bodies).
    pub fn linear_momentum(&self) -> DVec3 {
        if self.inv_mass > 0.0 {
            self.vel / self.inv_mass
        } else {
            DVec3::ZERO
        }
    }

    /// Angular momentum about the world origin, `x x m v + I w`, kg m^2/s.
    pub fn angular_momentum_about_origin(&self) -> DVec3 {
        self.pos.cross(self.linear_momentum()) + self.inertia_world() * self.ang_vel
    }

    /// Kinetic energy, J.
    pub fn kinetic_energy(&self) -> f64 {
        if self.inv_mass == 0.0 {
            return 0.0;
        }
        0.5 * self.vel.length_squared() / self.inv_mass
            + 0.5 * self.ang_vel.dot(self.inertia_world() * self.ang_vel)
    }

    /// `I_world^-1 v` for a world vector `v`, computed as `R (I_body^-1 (R^T v))` with
    /// quaternion rotations (cheaper than building the matrix), 1/(kg m^2) times `v`.
    pub fn apply_inv_inertia(&self, v: DVec3) -> DVec3 {
        if self.inv_inertia_body == DVec3::ZERO {
            return DVec3::ZERO;
        }
        self.orientation * (self.inv_inertia_body * (self.orientation.inverse() * v))
    }

    /// `I_world v` for a world vector `v` (zero on axes without inertia), kg m^2 times `v`.
    pub fn apply_inertia(&self, v: DVec3) -> DVec3 {
        if self.inv_inertia_body == DVec3::ZERO {
            return DVec3::ZERO;
        }
        let inv = |i: f64| if i > 0.0 { 1.0 / i } else { 0.0 };
        let ib = DVec3::new(
            inv(self.inv_inertia_body.x),
            inv(self.inv_inertia_body.y),
            inv(self.inv_inertia_body.z),
        );
        self.orientation * (ib * (self.orientation.inverse() * v))
    }

    /// Applies impulse `p` (N s) at world point `at`: Eq 3 with the paper's typo fixed,
    /// `v += P / m`, `w += I^-1 (r x P)`.
    pub fn apply_impulse_at(&mut self, p: DVec3, at: DVec3) {
        if self.inv_mass == 0.0 {
            return;
        }
        self.vel += p * self.inv_mass;
        self.ang_vel += self.apply_inv_inertia((at - self.pos).cross(p));
    }

    /// Applies an angular impulse `l` (N m s).
    pub fn apply_angular_impulse(&mut self, l: DVec3) {
        if self.inv_mass == 0.0 {
            return;
        }
        self.ang_vel += self.apply_inv_inertia(l);
    }

    /// Advances the orientation and, for a torque-free body, the angular velocity over `dt_s`,
    /// keeping the world angular momentum `L = I_world w` (this integrates the gyroscopic term
    /// `-w x (I w)` exactly in the sense that L is unchanged).
    pub fn integrate_rotation(&mut self, dt_s: f64) {
        if self.inv_inertia_body == DVec3::ZERO {
            return;
        }
        let l_world = self.apply_inertia(self.ang_vel);
        // Midpoint rule on the orientation: rotate by w at the half step.
        let half = quat_from_rotation_vector(self.ang_vel * (0.5 * dt_s)) * self.orientation;
        let mut mid = *self;
        mid.orientation = half.normalize();
        let w_mid = mid.apply_inv_inertia(l_world);
        self.orientation = (quat_from_rotation_vector(w_mid * dt_s) * self.orientation).normalize();
        self.ang_vel = self.apply_inv_inertia(l_world);
    }

    /// True when every number of the state is finite.
    pub fn is_finite(&self) -> bool {
        self.pos.is_finite()
            && self.vel.is_finite()
            && self.orientation.is_finite()
            && self.ang_vel.is_finite()
    }
}

/// Quaternion of a rotation by the rotation vector `v` (axis times angle, rad), via `libm` so
/// the result is the same on every platform.
pub fn quat_from_rotation_vector(v: DVec3) -> DQuat {
    let angle = v.length();
    if angle < 1e-12 {
        return DQuat::from_xyzw(0.5 * v.x, 0.5 * v.y, 0.5 * v.z, 1.0).normalize();
    }
    if angle < 0.05 {
        // Series of sin(h)/angle and cos(h), h = angle/2: the first omitted terms are below
        // 1e-13 here, and plain arithmetic is as portable as libm and ten times cheaper.
        let h2 = 0.25 * angle * angle;
        let s_over_angle = 0.5 * (1.0 - h2 / 6.0 * (1.0 - h2 / 20.0));
        let c = 1.0 - 0.5 * h2 * (1.0 - h2 / 12.0 * (1.0 - h2 / 30.0));
        return DQuat::from_xyzw(
            v.x * s_over_angle,
            v.y * s_over_angle,
            v.z * s_over_angle,
            c,
        );
    }
    let axis = v / angle;
    let (s, c) = (libm::sin(0.5 * angle), libm::cos(0.5 * angle));
    DQuat::from_xyzw(axis.x * s, axis.y * s, axis.z * s, c)
}

/// Rotation vector (axis times angle, rad) of a unit quaternion, with angle in [0, pi].
pub fn rotation_vector_from_quat(q: DQuat) -> DVec3 {
    let q = if q.w < 0.0 { -q } else { q };
    let v = DVec3::new(q.x, q.y, q.z);
    let s = v.length();
    if s < 1e-12 {
        return 2.0 * v;
    }
    let angle = 2.0 * libm::atan2(s, q.w);
    v * (angle / s)
}

/// Quaternion of a rotation by `heading_rad` about +Y.
pub fn quat_from_heading(heading_rad: f64) -> DQuat {
    quat_from_rotation_vector(DVec3::Y * heading_rad)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_free_spin_keeps_angular_momentum() {
        let mut b = RigidBody::new(70.0, DVec3::new(4.0, 1.0, 4.5), DVec3::ZERO);
        b.ang_vel = DVec3::new(1.0, 3.0, 0.5);
        let l0 = b.inertia_world() * b.ang_vel;
        for _ in 0..1000 {
            b.integrate_rotation(0.01);
        }
        let l1 = b.inertia_world() * b.ang_vel;
        assert!((l1 - l0).length() / l0.length() < 1e-9);
    }

    #[test]
    fn small_angle_series_matches_the_exact_rotation() {
        for angle in [1e-6, 1e-3, 0.01, 0.049] {
            let v = DVec3::new(0.6, -0.48, 0.64) * angle;
            let q = quat_from_rotation_vector(v);
            let axis = v / angle;
            let (s, c) = ((0.5 * angle).sin(), (0.5 * angle).cos());
            let exact = DQuat::from_xyzw(axis.x * s, axis.y * s, axis.z * s, c);
            assert!((q - exact).length() < 1e-14, "{angle}: {q} vs {exact}");
        }
    }

    #[test]
    fn rotation_vector_round_trips() {
        let v = DVec3::new(0.3, -1.2, 0.7);
        let back = rotation_vector_from_quat(quat_from_rotation_vector(v));
        assert!((back - v).length() < 1e-12);
    }
}
