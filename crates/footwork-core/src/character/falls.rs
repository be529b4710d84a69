//! Stage 9, contacts and falls: lift-off of over-extended stance legs, landing of feet in
//! flight, and the fall test (what follows a fall is `fall/`).

use glam::DVec3;

use super::state::{FootContact, FootstepKind, GaitPhase, Side};
use super::{Character, StepContext, StepOutput};

impl Character {
    /// Stage 9: lift-off of over-extended legs, landing of feet in flight, falls.
    pub(super) fn detect_contacts_and_falls(&mut self, ctx: &StepContext, out: &mut StepOutput) {
        let l = self.params.leg_rest_length_m;
        let rot = self.state.body.orientation;
        // Stance legs pulled past their length leave the ground: with the other leg still
        // carrying the body the foot starts a swing, with no leg carrying it the body flies.
        let over: [bool; 2] = Side::BOTH.map(|side| {
            let f = &self.state.feet[side.index()];
            // The trailing foot of a double support (in stance, its step begun) and a running
            // stance leg push off on the toe: they reach farther by the heel's rise.
            let on_toe = self.running()
                || matches!(self.state.phase, GaitPhase::Stepping { swing } if swing == side);
            // So may a walking single support's stance leg by its heel's rise late in the
            // stance (`Character::heel_rise_rate`), also once the rise has ended.
            let past = |reach: f64| f.leg_length_m > reach * 1.01;
            f.contact == FootContact::Stance
                && past(l)
                && if on_toe {
                    past(self.toe_reach_m())
                } else {
                    !self.heel_may_stay_risen(side) || past(self.heel_rise_reach_m())
                }
        });
        // A foot that leaves the ground this step does not land again in this step's landing
        // test below (it stands where it lifted: every step would lift and land it again).
        let mut lifted = [false; 2];
        // No side over (nearly every step): no loop, whose set-up the compiler hoists.
        let sides_over: &[Side] = if over[0] || over[1] { &Side::BOTH } else { &[] };
        for &side in sides_over {
            if !over[side.index()] {
                continue;
            }
            let other = self.state.feet[side.other().index()];
            let other_holds = other.contact == FootContact::Stance && !over[side.other().index()];
            if other_holds {
                self.lift_off(ctx, side, out);
                continue;
            }
            let hip = self.hip(side);
            let f = &mut self.state.feet[side.index()];
            f.contact = FootContact::Flight;
            f.slipping = false;
            // A foot in the air passes no impulse (the last stance step's is not kept).
            f.impulse_n_s = DVec3::ZERO;
            let d = f.pos_world - hip;
            let d = if d.length() > l {
                d * (l / d.length())
            } else {
                d
            };
            f.flight_offset_body = rot.inverse() * d;
            // Where it left the ground (its swing, once the other foot lands, starts there).
            f.swing_start = f.pos_world;
            f.swing_time_s = 0.0;
            out.push_footstep(ctx, side, FootstepKind::LiftOff, f);
            lifted[side.index()] = true;
        }
        let (_, n_stance) = self.stance_sides();
        if n_stance == 0 && self.state.phase != GaitPhase::Flight {
            // Both feet off: the whole body is ballistic; a swinging foot freezes in pose.
            for side in Side::BOTH {
                let hip = self.hip(side);
                let f = &mut self.state.feet[side.index()];
                if f.contact == FootContact::Swing {
                    f.contact = FootContact::Flight;
                    f.flight_offset_body = rot.inverse() * (f.pos_world - hip);
                }
            }
            self.state.phase = GaitPhase::Flight;
        }
        // Landing from flight: a foot lands when it would reach the surface during the next
        // step (falling at the body's speed), on the surface under it, while the hip comes
        // toward it (a leg lengthening past its rest length takes no load: the foot left
        // behind a body thrown forward stays up, rather than landing a step ahead and
        // lifting again, a stance foot skating along). Its leg is then at most one step's
        // fall longer than its length in flight, never shorter: a foot found below the
        // surface and lifted onto it would compress the leg at once (a spring leg's bounce
        // gained that energy at every landing).
        if self.state.phase == GaitPhase::Flight {
            let mut landed = [false; 2];
            let fall_next_m = (-self.state.body.vel.y).max(0.0) * ctx.dt_s;
            for side in Side::BOTH {
                let f = self.state.feet[side.index()];
                if f.contact != FootContact::Flight || lifted[side.index()] {
                    continue;
                }
                let s = ctx.surface.at(f.pos_world.x, f.pos_world.z);
                let hip = self.hip(side);
                let approaching = self.state.body.vel.dot(hip - f.pos_world) <= 0.0;
                if approaching && f.pos_world.y - fall_next_m <= s.height_m {
                    self.touch_down(ctx, side, f.pos_world, out);
                    landed[side.index()] = true;
                }
            }
            match landed {
                [true, true] => self.state.phase = GaitPhase::Standing,
                [true, false] | [false, true] => {
                    let other = if landed[0] { Side::Right } else { Side::Left };
                    let f = &mut self.state.feet[other.index()];
                    f.contact = FootContact::Swing;
                    // A foot that was swinging when the flight began goes on with its swing. A
                    // foot that left the ground in this flight (a stance leg overstretched)
                    // starts a swing where it is: restarted part-way, the arc would jump
                    // toward the foothold in one step. One in the air since the flight began
                    // (thrown or dropped) is taken as half-way through a swing, so it comes
                    // down soon.
                    if f.swing_time_s == 0.0 {
                        let start = f.swing_start;
                        let left_ground = start.y - ctx.surface.height(start.x, start.z) <= 0.01;
                        f.swing_start = f.pos_world;
                        if !left_ground {
                            f.swing_time_s = 0.5 * self.params.swing_duration_s;
                        }
                    }
                    self.state.phase = GaitPhase::Stepping { swing: other };
                }
                _ => {}
            }
        }
        // Falls: CoM too low over the surface, body tilted over, or dropping freely.
        let b = &self.state.body;
        // Height over what carries it: the stance feet, or the surface below in the air.
        let (sides, n) = self.stance_sides();
        let ground = if n > 0 {
            (0..n)
                .map(|i| self.state.feet[sides[i].index()].pos_world.y)
                .fold(f64::NEG_INFINITY, f64::max)
        } else {
            ctx.surface.at(b.pos.x, b.pos.z).height_m
        };
        let up = self.cache.body_frame.rotation.y_axis;
        let too_low = b.pos.y - ground < self.params.fall_height_fraction * l;
        let tilted = self.params.oriented_body && up.y < self.model.fall_tilt_cos;
        let dropping = b.vel.y < -6.0;
        if too_low || tilted || dropping {
            // The first fall's time stays the run's result after a get-up and more falls.
            self.state.fall_time_s.get_or_insert(ctx.time_s + ctx.dt_s);
            self.begin_fall(ctx);
        }
    }
}
