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

    /// The rotation-dependent quantities at the current orientation (see [`BodyFrame`]).
    #[inline]
    pub fn frame(&self) -> BodyFrame {
        BodyFrame::new(self.orientation, self.inv_inertia_body)
    }

    /// Inverse inertia tensor in the world frame, `R I_body^-1 R^T`, 1/(kg m^2).
    pub fn inv_inertia_world(&self) -> DMat3 {
        if self.inv_inertia_body == DVec3::ZERO {
            return DMat3::ZERO;
        }
        self.frame().inv_inertia_world
    }

    /// Inertia tensor in the world frame `R I_body R^T` (zero on axes with no inertia).
    pub fn inertia_world(&self) -> DMat3 {
        let f = self.frame();
        rotate_diagonal(&f.rotation, f.inertia_body)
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

    /// `I_world^-1 v` for a world vector `v`, 1/(kg m^2) times `v`.
    pub fn apply_inv_inertia(&self, v: DVec3) -> DVec3 {
        if self.inv_inertia_body == DVec3::ZERO {
            return DVec3::ZERO;
        }
        self.frame().inv_inertia_world * v
    }

    /// `I_world v` for a world vector `v` (zero on axes without inertia), kg m^2 times `v`.
    pub fn apply_inertia(&self, v: DVec3) -> DVec3 {
        if self.inv_inertia_body == DVec3::ZERO {
            return DVec3::ZERO;
        }
        self.frame().apply_inertia(v)
    }

    /// Applies impulse `p` (N s) at world point `at`: Eq 3 with the paper's typo fixed,
    /// `v += P / m`, `w += I^-1 (r x P)`.
    pub fn apply_impulse_at(&mut self, p: DVec3, at: DVec3) {
        if self.inv_mass == 0.0 {
            return;
        }
        let frame = self.frame();
        self.apply_impulse_at_in(p, at, &frame);
    }

    /// [`Self::apply_impulse_at`] with the body's [`BodyFrame`] already at hand (it must be
    /// the frame of the current orientation).
    #[inline]
    pub fn apply_impulse_at_in(&mut self, p: DVec3, at: DVec3, frame: &BodyFrame) {
        if self.inv_mass == 0.0 {
            return;
        }
        self.vel += p * self.inv_mass;
        self.ang_vel += frame.inv_inertia_world * (at - self.pos).cross(p);
    }

    /// Applies an angular impulse `l` (N m s).
    pub fn apply_angular_impulse(&mut self, l: DVec3) {
        if self.inv_mass == 0.0 {
            return;
        }
        let frame = self.frame();
        self.apply_angular_impulse_in(l, &frame);
    }

    /// [`Self::apply_angular_impulse`] with the body's current [`BodyFrame`] at hand.
    pub fn apply_angular_impulse_in(&mut self, l: DVec3, frame: &BodyFrame) {
        if self.inv_mass == 0.0 {
            return;
        }
        self.ang_vel += frame.inv_inertia_world * l;
    }

    /// Advances the orientation and, for a torque-free body, the angular velocity over `dt_s`,
    /// keeping the world angular momentum `L = I_world w` (this integrates the gyroscopic term
    /// `-w x (I w)` exactly in the sense that L is unchanged).
    pub fn integrate_rotation(&mut self, dt_s: f64) {
        let mut frame = self.frame();
        self.integrate_rotation_in(dt_s, &mut frame);
    }

    /// [`Self::integrate_rotation`] from the body's current [`BodyFrame`], which it then
    /// updates to the new orientation.
    #[inline(always)]
    pub fn integrate_rotation_in(&mut self, dt_s: f64, frame: &mut BodyFrame) {
        if self.inv_inertia_body == DVec3::ZERO {
            return;
        }
        let l_world = frame.apply_inertia(self.ang_vel);
        let gyro = gyroscopic_accel(frame, self.ang_vel, l_world);
        self.advance_rotation(dt_s, frame, l_world, gyro);
    }

    /// [`Self::integrate_rotation_in`] for a body whose world angular momentum `l_world`
    /// (kg m^2/s, `I_world w` of its angular velocity `w`) the caller carries, as a
    /// sub-stepped integrator does (the rotation step keeps `L`, its impulses add their
    /// moments to it), with the midpoint's gyroscopic term `gyro_accel` (rad/s^2, world;
    /// [`gyroscopic_accel`]) given by the caller: evaluated once at the start of a step's
    /// sub-steps and lagged over them, as [`Self::integrate_rotation_lagged`] lags it over
    /// a step's impulses (the term only carries `w` to the half sub-step, so the lag moves
    /// the orientation by `O(h dt |d(gyro)/dt|)`, and `L` is kept exactly).
    #[inline(always)]
    pub fn integrate_rotation_with_momentum(
        &mut self,
        dt_s: f64,
        frame: &mut BodyFrame,
        l_world: DVec3,
        gyro_accel: DVec3,
    ) {
        if self.inv_inertia_body == DVec3::ZERO {
            return;
        }
        self.advance_rotation(dt_s, frame, l_world, gyro_accel);
    }

    /// [`Self::integrate_rotation_in`] with the midpoint's gyroscopic term `gyro_accel`
    /// (rad/s^2, world; [`gyroscopic_accel`]) given as evaluated at the start of the step,
    /// before the step's impulses changed `w`: the rotation then does not wait on computing
    /// it from the new `w`. The term only carries `w` to the half step, so lagging it by one
    /// step's impulses `dw` moves the orientation by `O(dt^2 |dw|)`: still second order in
    /// smooth motion, and `L` is kept exactly as before. Returns the gyroscopic term at the
    /// new orientation and angular velocity, the next step's start (zero for a body without
    /// inertia).
    #[inline(always)]
    pub fn integrate_rotation_lagged(
        &mut self,
        dt_s: f64,
        frame: &mut BodyFrame,
        gyro_accel: DVec3,
    ) -> DVec3 {
        if self.inv_inertia_body == DVec3::ZERO {
            return DVec3::ZERO;
        }
        let l_world = frame.apply_inertia(self.ang_vel);
        self.advance_rotation(dt_s, frame, l_world, gyro_accel);
        gyroscopic_accel(frame, self.ang_vel, l_world)
    }

    /// The midpoint rotation step for angular momentum `l_world` (kg m^2/s, world) and
    /// gyroscopic term `gyro_accel` (rad/s^2, world).
    #[inline(always)]
    fn advance_rotation(
        &mut self,
        dt_s: f64,
        frame: &mut BodyFrame,
        l_world: DVec3,
        gyro_accel: DVec3,
    ) {
        let inv_i = self.inv_inertia_body;
        // Midpoint rule on the orientation: rotate by w at the half step. Torque-free,
        // d(I w)/dt = 0 gives dw/dt = -I^-1 (w x L), so w(t + dt/2) to first order, which
        // keeps the scheme second order.
        let w_mid = self.ang_vel + gyro_accel * (0.5 * dt_s);
        self.orientation = renormalize(quat_mul_balanced(
            quat_from_rotation_vector(w_mid * dt_s),
            self.orientation,
        ));
        // The new angular velocity carries the same world angular momentum.
        frame.inv_inertia_body = inv_i;
        frame.set_orientation(self.orientation);
        self.ang_vel = frame.inv_inertia_world * l_world;
    }

    /// True when every number of the state is finite.
    pub fn is_finite(&self) -> bool {
        self.pos.is_finite()
            && self.vel.is_finite()
            && self.orientation.is_finite()
            && self.ang_vel.is_finite()
    }
}

/// How far `|q|^2` may drift from 1 before [`renormalize`] scales it back: rounding adds
/// about 1e-16 per product, so this takes millions of steps, and a rotation matrix of such a
/// quaternion is orthonormal to 1e-12.
pub const UNIT_QUAT_TOLERANCE: f64 = 1e-12;

/// `q` scaled back to unit length once `|q|^2` has drifted from 1 by more than
/// [`UNIT_QUAT_TOLERANCE`] (before that, `q` itself: the step then does not wait on the
/// scaling). A product of unit quaternions is unit up to rounding, so one Newton step for
/// `1/sqrt(|q|^2)` (error below `|1 - |q|^2|^2`) replaces the square root and the division; a
/// quaternion farther from unit is normalized exactly.
pub fn renormalize(q: DQuat) -> DQuat {
    let n2 = q.length_squared();
    let drift = (n2 - 1.0).abs();
    if drift <= UNIT_QUAT_TOLERANCE {
        q
    } else if drift < 1e-6 {
        q * (1.5 - 0.5 * n2)
    } else {
        q.normalize()
    }
}

/// The torque-free angular acceleration of Euler's equations in the world frame,
/// `dw/dt = -I_world^-1 (w x L)` (rad/s^2), for angular velocity `ang_vel` (rad/s, world) and
/// angular momentum `l_world = I_world w` (kg m^2/s, world), with the inverse inertia of
/// `frame`: the gyroscopic term the midpoint rotation step evaluates.
#[inline]
pub fn gyroscopic_accel(frame: &BodyFrame, ang_vel: DVec3, l_world: DVec3) -> DVec3 {
    -(frame.inv_inertia_world * ang_vel.cross(l_world))
}

/// The Hamilton product `a b` (apply `b`, then `a`), each component's four products summed
/// as two pairs, `(p0 + p1) + (p2 - p3)`, rather than in a row: the same product as glam's
/// `a * b` up to rounding, one addition shorter in its chain of dependent operations.
#[inline]
pub fn quat_mul_balanced(a: DQuat, b: DQuat) -> DQuat {
    let (x0, y0, z0, w0) = (a.x, a.y, a.z, a.w);
    let (x1, y1, z1, w1) = (b.x, b.y, b.z, b.w);
    DQuat::from_xyzw(
        (w0 * x1 + x0 * w1) + (y0 * z1 - z0 * y1),
        (w0 * y1 - x0 * z1) + (y0 * w1 + z0 * x1),
        (w0 * z1 + x0 * y1) + (z0 * w1 - y0 * x1),
        (w0 * w1 - x0 * x1) - (y0 * y1 + z0 * z1),
    )
}

/// `R diag(d) R^T`: a body-frame diagonal tensor `d` in the world frame of rotation `r`.
/// With `u` and `w` the body's x and z axes in the world (the columns of the orthonormal
/// `R`, so `R R^T = 1`), it is `d_y 1 + (d_x - d_y) u u^T + (d_z - d_y) w w^T`: symmetric,
/// its six distinct entries from two axes rather than three (27 operations instead of 39).
fn rotate_diagonal(r: &DMat3, d: DVec3) -> DMat3 {
    let (u, w) = (r.x_axis, r.z_axis);
    let (au, bw) = (u * (d.x - d.y), w * (d.z - d.y));
    let m = |i: usize, j: usize| au[i] * u[j] + bw[i] * w[j];
    let (m00, m11, m22) = (d.y + m(0, 0), d.y + m(1, 1), d.y + m(2, 2));
    let (m01, m02, m12) = (m(0, 1), m(0, 2), m(1, 2));
    DMat3::from_cols(
        DVec3::new(m00, m01, m02),
        DVec3::new(m01, m11, m12),
        DVec3::new(m02, m12, m22),
    )
}

/// A world vector `v` in the body frame of rotation `r` (body -> world): `R^T v`.
fn to_body(r: &DMat3, v: DVec3) -> DVec3 {
    DVec3::new(r.x_axis.dot(v), r.y_axis.dot(v), r.z_axis.dot(v))
}

/// The rotation-dependent quantities of a body at one orientation. A step's impulses change
/// only velocities, so the character computes its body's frame once per orientation and
/// applies every impulse through it instead of rotating each vector by the quaternion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyFrame {
    /// The orientation this frame is of (body -> world).
    pub orientation: DQuat,
    /// The body's inverse principal inertia it was built with, 1/(kg m^2), body frame.
    pub inv_inertia_body: DVec3,
    /// Rotation matrix body -> world.
    pub rotation: DMat3,
    /// Inverse inertia tensor in the world frame, `R I_body^-1 R^T`, 1/(kg m^2).
    pub inv_inertia_world: DMat3,
    /// Principal moments of inertia in the body frame, kg m^2 (0 on axes without inertia).
    pub inertia_body: DVec3,
}

impl BodyFrame {
    /// The frame of orientation `orientation` (unit quaternion, body -> world) for a body of
    /// inverse principal inertia `inv_inertia_body` (1/(kg m^2), body frame).
    #[inline]
    pub fn new(orientation: DQuat, inv_inertia_body: DVec3) -> Self {
        let inv = |i: f64| if i > 0.0 { 1.0 / i } else { 0.0 };
        let inertia_body = DVec3::new(
            inv(inv_inertia_body.x),
            inv(inv_inertia_body.y),
            inv(inv_inertia_body.z),
        );
        Self::with_inertia(orientation, inv_inertia_body, inertia_body)
    }

    #[inline]
    fn with_inertia(orientation: DQuat, inv_inertia_body: DVec3, inertia_body: DVec3) -> Self {
        let r = DMat3::from_quat(orientation);
        Self {
            orientation,
            inv_inertia_body,
            rotation: r,
            inv_inertia_world: rotate_diagonal(&r, inv_inertia_body),
            inertia_body,
        }
    }

    /// Moves the frame to `orientation` (unit quaternion, body -> world), the inertia kept,
    /// in place.
    #[inline]
    pub fn set_orientation(&mut self, orientation: DQuat) {
        self.orientation = orientation;
        self.rotation = DMat3::from_quat(orientation);
        self.inv_inertia_world = rotate_diagonal(&self.rotation, self.inv_inertia_body);
    }

    /// Whether this is the frame of `body` as it is now (same orientation and inertia).
    pub fn is_frame_of(&self, body: &RigidBody) -> bool {
        self.orientation == body.orientation && self.inv_inertia_body == body.inv_inertia_body
    }

    /// `I_world v` for a world vector `v`, `R (I_body (R^T v))`, kg m^2 times `v`.
    pub fn apply_inertia(&self, v: DVec3) -> DVec3 {
        self.rotation * (self.inertia_body * to_body(&self.rotation, v))
    }
}

/// Quaternion of a rotation by the rotation vector `v` (axis times angle, rad), via `libm` so
/// the result is the same on every platform.
pub fn quat_from_rotation_vector(v: DVec3) -> DQuat {
    let angle_sq = v.length_squared();
    if angle_sq < 1e-24 {
        // sin(h)/angle = 1/2 and cos(h) = 1 to far below rounding (|q|^2 - 1 < 1e-24).
        return DQuat::from_xyzw(0.5 * v.x, 0.5 * v.y, 0.5 * v.z, 1.0);
    }
    if angle_sq < 0.05 * 0.05 {
        // Series of sin(h)/angle and cos(h), h = angle/2, for angles below 0.05 rad: the
        // first omitted terms are below 1e-13 here, and plain arithmetic (no square root,
        // no division) is as portable as libm and ten times cheaper.
        // In powers of a = angle^2, summed in parallel pairs (Estrin) so the rotation step
        // waits on three products rather than six:
        // sin(h)/angle = 1/2 - a/48 + a^2/3840, cos(h) = 1 - a/8 + a^2/384 - a^3/46080.
        let a = angle_sq;
        let a2 = a * a;
        let s_over_angle = (0.5 - a * (1.0 / 48.0)) + a2 * (1.0 / 3840.0);
        let c = (1.0 - a * 0.125) + a2 * (1.0 / 384.0 - a * (1.0 / 46080.0));
        return DQuat::from_xyzw(
            v.x * s_over_angle,
            v.y * s_over_angle,
            v.z * s_over_angle,
            c,
        );
    }
    let angle = angle_sq.sqrt();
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
    fn lagged_gyroscopic_term_follows_the_torque_free_rotation() {
        // With no impulse between steps the term the last step returned is the one at the
        // start of the next: the lagged integration is the plain one up to rounding.
        let mut plain = RigidBody::new(70.0, DVec3::new(4.0, 1.0, 4.5), DVec3::ZERO);
        plain.ang_vel = DVec3::new(1.0, 3.0, 0.5);
        let mut lagged = plain;
        let mut frame = lagged.frame();
        let mut gyro =
            gyroscopic_accel(&frame, lagged.ang_vel, frame.apply_inertia(lagged.ang_vel));
        let l0 = lagged.inertia_world() * lagged.ang_vel;
        for _ in 0..1000 {
            plain.integrate_rotation(0.01);
            gyro = lagged.integrate_rotation_lagged(0.01, &mut frame, gyro);
        }
        let l1 = lagged.inertia_world() * lagged.ang_vel;
        assert!((l1 - l0).length() / l0.length() < 1e-9);
        // The two differ by rounding only (the term from L and the new w, or from I w):
        // about 1e-16 a step, grown to 3e-11 (orientation) and 6e-11 rad/s over these 1000
        // steps of a tumbling body. A wrong or missing term would differ by 1e-3.
        let dq = (lagged.orientation - plain.orientation).length();
        let dw = (lagged.ang_vel - plain.ang_vel).length();
        assert!(dq < 1e-9 && dw < 1e-9, "{dq:e} {dw:e}");
    }

    #[test]
    fn a_spinning_body_stays_within_the_unit_tolerance() {
        // 100,000 steps of products of unit quaternions: the drift of |q|^2 stays within
        // the tolerance that renormalize allows (and far below what a frame would notice).
        let mut b = RigidBody::new(70.0, DVec3::new(4.0, 1.0, 4.5), DVec3::ZERO);
        b.ang_vel = DVec3::new(0.7, 2.0, -0.4);
        let mut worst = 0.0f64;
        for _ in 0..100_000 {
            b.integrate_rotation(0.01);
            worst = worst.max((b.orientation.length_squared() - 1.0).abs());
        }
        assert!(worst <= UNIT_QUAT_TOLERANCE, "drift {worst:e}");
    }

    #[test]
    fn renormalize_keeps_near_unit_and_rescales_beyond() {
        let q = DQuat::from_xyzw(0.1, 0.2, 0.3, (1.0f64 - 0.14).sqrt());
        let near = q * (1.0 + 0.25 * UNIT_QUAT_TOLERANCE);
        assert_eq!(renormalize(near), near);
        let off = q * (1.0 + 1e-9);
        assert!((renormalize(off).length_squared() - 1.0).abs() < 1e-15);
        let far = q * 2.0;
        assert!((renormalize(far).length_squared() - 1.0).abs() < 1e-15);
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
    fn balanced_product_is_the_hamilton_product() {
        let a = quat_from_rotation_vector(DVec3::new(0.3, -1.1, 0.4));
        let b = quat_from_rotation_vector(DVec3::new(-0.7, 0.2, 0.9));
        assert!((quat_mul_balanced(a, b) - a * b).length() < 1e-15);
        assert!((quat_mul_balanced(b, a) - b * a).length() < 1e-15);
    }

    #[test]
    fn rotation_vector_round_trips() {
        let v = DVec3::new(0.3, -1.2, 0.7);
        let back = rotation_vector_from_quat(quat_from_rotation_vector(v));
        assert!((back - v).length() < 1e-12);
    }
}
