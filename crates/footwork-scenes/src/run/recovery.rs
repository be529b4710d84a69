//! Push recovery: every push a character receives, scheduled or random, and how long after
//! it the character stood still again (when told to stand) or walked at its commanded
//! velocity again (when walking).

use std::collections::VecDeque;

use footwork_core::glam::DVec3;
use footwork_core::{Character, Command, GaitPhase, Push};

use super::{
    horizontal, PushRecord, STILL_SPEED_MPS, WALK_RECOVERY_TOLERANCE_MPS, WALK_RECOVERY_WINDOW_S,
};

/// One push and whether its recovery is settled (recovered, or the character fell).
struct PendingPush {
    record: PushRecord,
    done: bool,
}

/// The pushes of one character and what its recovery test needs from step to step.
pub(super) struct PushRecovery {
    /// Every push so far, scheduled ones from the start, random ones as they are seen.
    pushes: Vec<PendingPush>,
    /// The character's total delivered push impulse after the previous step, N s.
    prev_push_delivered: DVec3,
    /// The horizontal velocity of the last `window_len` steps, m/s.
    velocity_window: VecDeque<DVec3>,
    /// Steps in [`WALK_RECOVERY_WINDOW_S`].
    window_len: usize,
}

impl PushRecovery {
    /// The recovery tracking of a character whose scheduled pushes are `scheduled`, in a world
    /// stepped every `dt_s`.
    pub(super) fn new(scheduled: &[Push], dt_s: f64) -> Self {
        let window_len = ((WALK_RECOVERY_WINDOW_S / dt_s).round() as usize).max(1);
        let pushes = scheduled
            .iter()
            .map(|p| {
                let j = p.force_n * p.duration_s;
                PendingPush {
                    record: PushRecord {
                        source: "scheduled",
                        start_s: p.start_s,
                        end_s: p.start_s + p.duration_s,
                        impulse_n_s: j.to_array(),
                        impulse_magnitude_n_s: j.length(),
                        recovery_time_s: None,
                    },
                    done: false,
                }
            })
            .collect();
        Self {
            pushes,
            prev_push_delivered: DVec3::ZERO,
            velocity_window: VecDeque::with_capacity(window_len + 1),
            window_len,
        }
    }

    /// Takes in the step from `t0` to `t1` (s): records a random push when the character
    /// received impulse that no scheduled push accounts for, then settles every push the
    /// character has recovered from (or fallen after).
    pub(super) fn after_step(
        &mut self,
        ch: &Character,
        scheduled: &[Push],
        t0: f64,
        t1: f64,
        dt_s: f64,
    ) {
        let s = &ch.state;
        // Random pushes show as delivered impulse that no scheduled push accounts for.
        let delivered = s.push_impulse_delivered_n_s - self.prev_push_delivered;
        self.prev_push_delivered = s.push_impulse_delivered_n_s;
        let scheduled: DVec3 = scheduled.iter().map(|p| p.impulse_in(t0, t1)).sum();
        let random = delivered - scheduled;
        if random.length() > 1e-9 {
            self.pushes.push(PendingPush {
                record: PushRecord {
                    source: "random",
                    start_s: t0,
                    end_s: t1,
                    impulse_n_s: random.to_array(),
                    impulse_magnitude_n_s: random.length(),
                    recovery_time_s: None,
                },
                done: false,
            });
        }

        // Recovered: standing still when told to stand, else the window's mean velocity
        // within tolerance of the commanded one.
        let v = horizontal(s.body.vel);
        let speed = v.length();
        self.velocity_window.push_back(v);
        if self.velocity_window.len() > self.window_len {
            self.velocity_window.pop_front();
        }
        let fallen = ch.fallen();
        let standing = stands(&ch.command, s.goal_reached);
        let recovered = if fallen {
            false
        } else if standing {
            s.phase == GaitPhase::Standing && speed < STILL_SPEED_MPS
        } else {
            let mean: DVec3 = self.velocity_window.iter().copied().sum::<DVec3>()
                / self.velocity_window.len() as f64;
            self.velocity_window.len() >= self.window_len
                && (mean - horizontal(s.desired_velocity_mps)).length()
                    < WALK_RECOVERY_TOLERANCE_MPS
        };

        // Settle the pushes that ended.
        for p in self.pushes.iter_mut().filter(|p| !p.done) {
            if fallen {
                p.done = true;
            } else if t1 >= p.record.end_s - 1e-9 && recovered {
                // Walking recovery needs a full window after the push ended.
                let window_ok =
                    standing || t1 - p.record.end_s >= WALK_RECOVERY_WINDOW_S - 0.5 * dt_s;
                if window_ok {
                    p.record.recovery_time_s = Some((t1 - p.record.end_s).max(0.0));
                    p.done = true;
                }
            }
        }
    }

    /// Every push in time order, with its recovery time (`None`: not recovered from).
    pub(super) fn finish(self) -> Vec<PushRecord> {
        let mut pushes: Vec<PushRecord> = self.pushes.into_iter().map(|p| p.record).collect();
        pushes.sort_by(|a, b| a.start_s.total_cmp(&b.start_s));
        pushes
    }
}

/// Whether a command asks the character to stand (so recovery means standing still).
fn stands(command: &Command, goal_reached: bool) -> bool {
    match command {
        Command::Stand | Command::Face { .. } => true,
        Command::Path { .. } => goal_reached,
        Command::Velocity { velocity_mps } => horizontal(*velocity_mps).length() < 1e-9,
    }
}
