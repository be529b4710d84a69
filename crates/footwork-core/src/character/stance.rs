//! Stage 5, stance control: the ankle's horizontal force (the centre of pressure kept inside
//! the support) and the bounded upright torque, with their reactions on plank supports.

use glam::{DQuat, DVec2, DVec3};

use super::context::record_plank_impulse;
use super::controller::StanceTargets;
use super::integrate::ControlRotation;
use super::shared::{xz, Desired};
use super::state::{Gait, Side};
use super::supports::Supports;
use super::{Character, StepContext, StepOutput};
use crate::planner::{pendulum_frequency_squared, MIN_PENDULUM_HEIGHT_M};
use crate::support::clamp_to_sole;

impl Character {
    /// Stage 5: the ankle's horizontal force (centre of pressure inside the support) and
    /// the bounded upright torque, with their reactions on the supports. Returns the ankle
    /// impulse per stance foot for the friction test.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn apply_stance_controls(
        &mut self,
        ctx: &StepContext,
        (sides, n): ([Side; 2], usize),
        targets: StanceTargets,
        v_cmd: Desired,
        heading_target: f64,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) -> [DVec3; 2] {
        let load = targets.ankle_load_body_weights;
        match n {
            1 => {
                self.stance_controls_on([sides[0]], ctx, load, v_cmd, heading_target, supports, out)
            }
            2 => self.stance_controls_on(sides, ctx, load, v_cmd, heading_target, supports, out),
            _ => [DVec3::ZERO; 2],
        }
    }

    /// [`Self::apply_stance_controls`] on the `N` stance feet `sides` (the count a constant,
    /// so one foot's arithmetic stays in registers).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(super) fn stance_controls_on<const N: usize>(
        &mut self,
        sides: [Side; N],
        ctx: &StepContext,
        load_share: f64,
        v_cmd: Desired,
        heading_target: f64,
        supports: &mut Supports,
        out: &mut StepOutput,
    ) -> [DVec3; 2] {
        let mut ankle = [DVec3::ZERO; 2];
        let n = N;
        let m = self.params.mass_kg;
        let h = self.height_above_feet(&sides);
        let omega_sq = pendulum_frequency_squared(ctx.g, h);
        let x = xz(self.state.body.pos);
        let v = xz(self.state.body.vel);
        let share = if n == 2 { 0.5 } else { 1.0 };
        // Where the legs' own force acts from: the mean contact point.
        let contact = (0..n)
            .map(|i| xz(self.state.feet[sides[i].index()].pos_world))
            .sum::<DVec2>()
            * share;
        // With no command the ankle brings the body to rest over the feet: standing, and a
        // stop's steps on one foot (but for the hard recovery steps after a shove, which keep
        // the walking law).
        let stopping = !Gait::is_moving(v_cmd.speed) && (n == 2 || self.state.brace_left_s <= 0.0);
        let p_des = if stopping {
            // Capture-point feedback toward the middle of the feet (on one foot, its ankle:
            // a stop's step then ends with the body over it, and the next closes the feet).
            let omega = omega_sq.sqrt();
            let xi = x + v / omega;
            let k = STANDING_CAPTURE_GAIN_PER_S;
            contact + (xi - contact) * (1.0 + k / omega)
        } else {
            // Walking: shift the centre of pressure to steer the speed toward the command.
            // On one foot along the command only: the sideways sway of walking is left to the
            // footholds. (1/omega^2 = h/g.)
            let k_v = ANKLE_SPEED_GAIN_PER_S;
            let c = xz(v_cmd.dir);
            // One foot walking: the sole rolls from heel to toe under the body, the centre
            // of pressure following the CoM over a share of the sole's length, so the body
            // pivots about a point that moves with it rather than about the ankle (a
            // smaller swing of the speed within the step, as a person's foot gives).
            let roll = if n == 1 && Gait::is_moving(v_cmd.speed) && self.on_a_level_step(sides[0]) {
                let hl = 0.5 * self.params.foot_length_m;
                c * ((x - contact).dot(c).clamp(-hl, hl) * FOOT_ROLL_SHARE)
            } else {
                DVec2::ZERO
            };
            // In double support the hull of both soles is wide enough to steer the sideways
            // velocity too (a slow walk's long double support would otherwise let the body
            // drift off the command between footholds).
            let err = xz(v_cmd.vel) - v;
            let err = if n == 2 { err } else { c * err.dot(c) };
            contact + roll - err * (k_v * h.max(MIN_PENDULUM_HEIGHT_M) * ctx.inv_g)
        };
        // The centre of pressure stays inside the support: one sole, or the hull of both.
        let p = if n == 1 {
            let f = &self.state.feet[sides[0].index()];
            let (half_length, half_width) = (
                0.5 * self.params.foot_length_m,
                0.5 * self.params.foot_width_m,
            );
            clamp_to_sole(
                p_des,
                xz(f.pos_world),
                self.cache.toe_dir_xz(sides[0], f.yaw_rad),
                half_length,
                half_width,
            )
        } else {
            // Two feet (N is 2 here).
            self.double_support_polygon([sides[0], sides[N - 1]])
                .clamp(p_des)
        };
        // The pendulum's ankle force `m g / h` per metre of offset is for a leg carrying the
        // body weight; a running stance leg carries the virtual spring's load, which rises
        // from nothing at the landing (with the walking figure the foot would slide at
        // touchdown), so there the force follows the load the stance plans (`load_share`, of the
        // controller's `StanceTargets`).
        let force = (contact - p) * (m * omega_sq * load_share);
        let mut impulse = DVec3::new(force.x, 0.0, force.y) * ctx.dt_s;
        let mut dv = (contact - p) * (omega_sq * load_share * ctx.dt_s);
        // On and near stairs faster than the (governed) command: the stance feet brake the
        // body, so each riser's drop is taken out over the stance rather than turned into
        // speed down the flight (and a climb keeps to its pace). Not while braced after a
        // shove, whose hard recovery steps take their own losses.
        if self.cache.timing.near_stairs && self.state.brace_left_s <= 0.0 {
            // Under a stop, the whole speed is over the command.
            let (c, speed_mps) = if Gait::is_moving(v_cmd.speed) {
                (xz(v_cmd.dir), v_cmd.speed)
            } else {
                (v.normalize_or_zero(), 0.0)
            };
            let over_mps = v.dot(c) - speed_mps;
            if over_mps > 0.0 {
                let brake_mps2 = (STAIRS_BRAKE_GAIN_PER_S * over_mps).min(STAIRS_BRAKE_MAX_MPS2);
                let b = c * (-brake_mps2 * ctx.dt_s);
                dv += b;
                impulse += DVec3::new(b.x, 0.0, b.y) * m;
            }
        }
        self.apply_control_velocity_change(DVec3::new(dv.x, 0.0, dv.y));
        for i in 0..n {
            ankle[sides[i].index()] = impulse * share;
        }
        // Upright torque toward level with the commanded heading, bounded.
        if self.params.oriented_body {
            let b = &self.state.body;
            let target = self.heading_frame_field(heading_target, |h| h.quat);
            // Orientation error as 2 sin(angle/2) times the axis: the rotation vector for
            // small errors, monotonic up to half a turn, and no trigonometry.
            let q_err = yaw_times_inverse(target, b.orientation);
            let q_err = if q_err.w < 0.0 { -q_err } else { q_err };
            let err = DVec3::new(q_err.x, q_err.y, q_err.z) * 2.0;
            let accel = err * self.params.upright_stiffness_per_s2
                - b.ang_vel * self.params.upright_damping_per_s;
            let max = self.params.max_upright_torque_nm;
            let frame = &self.cache.body_frame;
            let i_max = frame.inertia_body.max_element();
            // |I a| <= I_max |a|: when that bound is under the cap the torque is not clamped,
            // and its impulse I a dt changes w by a dt exactly (I^-1 I = 1): no inertia
            // products. Otherwise the torque I a is clamped to the cap.
            let unclamped = i_max * i_max * accel.length_squared() <= max * max;
            let l = if unclamped {
                self.apply_control_rotation(ControlRotation::Rate {
                    dw_rps: accel * ctx.dt_s,
                });
                None
            } else {
                let mut torque = frame.apply_inertia(accel);
                let torque_sq = torque.length_squared();
                if torque_sq > max * max {
                    torque *= max / torque_sq.sqrt();
                }
                let l = torque * ctx.dt_s;
                self.apply_control_rotation(ControlRotation::Impulse { l_n_m_s: l });
                Some(l)
            };
            // The reaction (only a plank feels it), I a dt when it was not clamped.
            let l = || l.unwrap_or_else(|| self.cache.body_frame.apply_inertia(accel) * ctx.dt_s);
            for side in &sides {
                let foot = self.state.feet[side.index()].contact_view();
                if let Some(k) = supports.slot(foot.support, ctx) {
                    let l = l();
                    supports.body_mut(k).apply_angular_impulse(-l / n as f64);
                    record_plank_impulse(
                        out,
                        supports.ids[k],
                        DVec3::ZERO,
                        foot.pos_world,
                        -l / n as f64,
                    );
                }
            }
        }
        // The ankle's reaction on plank supports.
        for i in 0..n {
            let foot = self.state.feet[sides[i].index()].contact_view();
            let a = ankle[sides[i].index()];
            if let Some(k) = supports.slot(foot.support, ctx) {
                supports.body_mut(k).apply_impulse_at(-a, foot.pos_world);
                record_plank_impulse(out, supports.ids[k], -a, foot.pos_world, DVec3::ZERO);
            }
        }
        ankle
    }
}

/// Share of the CoM's offset from the ankle (within the sole's half length) that the centre
/// of pressure follows in single support while walking (the foot's heel-to-toe roll).
const FOOT_ROLL_SHARE: f64 = 0.5;

/// Gain of the ankle's capture-point feedback standing and stopping, 1/s
/// (`p = c + (xi - c)(1 + k / omega)`).
const STANDING_CAPTURE_GAIN_PER_S: f64 = 4.0;

/// Gain of the ankle's speed control while walking, 1/s.
const ANKLE_SPEED_GAIN_PER_S: f64 = 1.5;

/// Deceleration per m/s of speed over the command of the stance feet's brake on and near
/// stairs, 1/s.
const STAIRS_BRAKE_GAIN_PER_S: f64 = 7.0;

/// The largest deceleration of the stairs' brake, m/s^2 (0.6 g: 0.06 m/s per 10 ms frame,
/// well inside issue 24's 0.2 m/s per frame).
const STAIRS_BRAKE_MAX_MPS2: f64 = 6.0;

/// `yaw q^-1` for a rotation `yaw` about +Y alone (its x and z are zero, as
/// [`quat_from_heading`] makes them) and a unit quaternion `q`: the Hamilton product with
/// the products of those zeros left out, which are exact zeros in the full product, so the
/// result is the full product's (but for the sign of an exactly zero component).
#[inline]
fn yaw_times_inverse(yaw: DQuat, q: DQuat) -> DQuat {
    debug_assert!(yaw.x == 0.0 && yaw.z == 0.0, "not a yaw rotation: {yaw}");
    let (ty, tw) = (yaw.y, yaw.w);
    DQuat::from_xyzw(
        -(tw * q.x + ty * q.z),
        ty * q.w - tw * q.y,
        ty * q.x - tw * q.z,
        tw * q.w + ty * q.y,
    )
}
