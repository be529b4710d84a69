//! The gait controller's state and its transitions.
//!
//! The state the controller keeps from step to step is one enum, [`Controller`]: which
//! stages run the gait (the walking ones of gait.rs, or the stance-flight cycle of
//! running.rs). What the stages ask of it is [`GaitState`], the controller's state with the
//! support it is in (standing, walking in double or single support, running in stance or in
//! flight, or a drop's flight), derived in one place, [`GaitState::of`], from the controller
//! and the feet on the ground. [`Controller`] is written only by [`Character::transition`],
//! one named rule ([`Transition`]) at a time. Which stages run the gait each step is decided
//! here, by `Character::update_running_gait` (stage 4 asks it first); the rules fire in the
//! running stages it hands to (running.rs: a stance starts, the run hands over to walking)
//! and in its dispatch (the cycle interrupted).
//!
//! Falling, lying and getting up are states of their own ([`Controller::Falling`],
//! [`Controller::Lying`], [`Controller::GettingUp`]): while in one the gait stages do not
//! run, the step of `character/fall/` does (its progress is `CharacterState::fall`). The
//! fall test (falls.rs) enters them, the get-up's end leaves them, by rules of
//! [`Transition`].

use super::fall::{FallKind, GetUpStage, LyingPose};
use super::state::{CharacterState, FootContact, Gait, GaitPhase, RunCycle, Side};
use super::{Character, StepContext, StepOutput};

/// The gait controller's stored state: which stages run the gait.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Controller {
    /// The walking stages (gait.rs): standing in place, or walking, one foot always down.
    #[default]
    Walking,
    /// A running cycle is under way (running.rs): from the first running stance to the end
    /// of the stance at which the run hands the character back to walking. Its cycle's
    /// timing is `CharacterState::run`.
    Running,
    /// Recovery failed: the body falls (character/fall/topple.rs) until it comes to rest.
    Falling {
        /// Which way it falls.
        kind: FallKind,
    },
    /// At rest on the ground after a fall (character/fall/lying.rs).
    Lying {
        /// How it lies.
        pose: LyingPose,
    },
    /// Getting up (character/fall/get_up.rs), the character parameter `get_up` on.
    GettingUp {
        /// How it lay when it started.
        from: LyingPose,
        /// The stage under way.
        stage: GetUpStage,
    },
}

/// The support a walking controller is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum WalkSupport {
    /// Both feet carry the body: the double support that starts a step, its trailing foot
    /// `swing` pushing off.
    Double {
        /// The foot that lifts at the end of the double support.
        swing: Side,
    },
    /// One foot carries the body, the other swings.
    Single {
        /// The foot that carries the body.
        stance: Side,
    },
}

/// The part of the running cycle the character is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RunPhase {
    /// One foot carries the body on its virtual spring.
    Stance {
        /// The foot that carries the body.
        stance: Side,
    },
    /// No foot down between two stances.
    Flight,
}

/// The gait controller's state as the stages ask it: [`Controller`] with the support.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GaitState {
    /// Balancing in place on both feet (a step to recover balance is walking).
    Standing,
    /// Walking (or stepping to recover balance).
    Walking {
        /// Double or single support.
        support: WalkSupport,
    },
    /// Running.
    Running {
        /// Stance or flight.
        phase: RunPhase,
    },
    /// No foot down without a running cycle (a drop off a ledge, a foot lost): ballistic
    /// until the walking stages land a foot.
    Airborne,
    /// Falling ([`Controller::Falling`]).
    Falling {
        /// Which way.
        kind: FallKind,
    },
    /// Lying on the ground ([`Controller::Lying`]).
    Lying {
        /// How.
        pose: LyingPose,
    },
    /// Getting up ([`Controller::GettingUp`]; its progress is `CharacterState::fall.phase`).
    GettingUp {
        /// The stage under way.
        stage: GetUpStage,
    },
}

/// The walk-run change under way, as the stages ask it ([`Character::gait_change`]): derived
/// in one place from the controller and the gait the label asks for (the rule
/// [`Gait::for_command`]), so no stage compares the label with the controller itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum GaitChange {
    /// None: the controller runs the gait the label asks for.
    None,
    /// Into a run (the label running, the controller still walking): the last walking
    /// swing is aimed as a running foot and lands as from a flight, and the run starts on
    /// it (from standing or at a walking touchdown, at once).
    IntoRun,
    /// Out of a run (the label walking or standing, a running cycle under way): the stance
    /// plans no flight and, extended, hands the character over to walking.
    OutOfRun,
}

/// What the gait controller asks of this step's stance legs once stage 4 has run: stage 5
/// (the ankle) and stage 6 (the legs) apply it rather than ask the controller. While
/// walking the targets are the walking stages' own (Eq 5, the walking load cap).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct StanceTargets {
    /// The load a stance leg carries, in body weights, that the ankle's pendulum force is
    /// scaled by: 1 walking; the running virtual spring's planned load in a running stance.
    pub ankle_load_body_weights: f64,
    /// Whether the stance leg follows the running virtual spring (its rate as Eq 2's target
    /// for rigid legs, each leg's load capped at the running cap).
    pub running_stance: bool,
    /// Spring-damper legs in a running stance: the spring of the planned contact time,
    /// (stiffness N/m, damping N s/m); `None`: the leg's own.
    pub running_spring_gains: Option<(f64, f64)>,
}

/// The named rules by which [`Controller`] changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Transition {
    /// A running stance starts (from standing, walking or a flight) on the foot `stance`,
    /// with this cycle's timing.
    RunningStanceStarts {
        /// The foot that carries the running stance.
        stance: Side,
        /// The cycle's timing at the stance's touchdown.
        cycle: RunCycle,
    },
    /// The gait is no longer running and a stance ends with no flight planned (or, the body
    /// already at a walk under a stand command, at any point of the stance): the walking
    /// stages take over, landing the swing foot.
    RunHandsOverToWalking,
    /// The running cycle lost its feet (a fall into a drop's flight, a foot put down by
    /// another stage): the walking stages take over.
    RunInterrupted,
    /// The fall test fired (or a push knocked a getting-up character down): it falls.
    Falls {
        /// Which way.
        kind: FallKind,
    },
    /// The fall is over: it lies on the ground.
    ComesToRest {
        /// How it lies.
        pose: LyingPose,
    },
    /// A stage of getting up begins.
    GetsUp {
        /// How it lay.
        from: LyingPose,
        /// The stage.
        stage: GetUpStage,
    },
    /// The get-up is over: the walking stages' standing balance takes over.
    StandsUp,
}

impl Controller {
    /// Whether a running cycle is under way.
    #[inline(always)]
    pub fn is_running(self) -> bool {
        self == Controller::Running
    }
}

impl GaitState {
    /// The controller's state of character state `s`: its [`Controller`], its gait phase
    /// and the feet on the ground.
    pub fn of(s: &CharacterState) -> GaitState {
        let stance_of = |swing: Side| s.feet[swing.other().index()].contact == FootContact::Stance;
        match (s.controller, s.phase) {
            (Controller::Falling { kind }, _) => GaitState::Falling { kind },
            (Controller::Lying { pose }, _) => GaitState::Lying { pose },
            (Controller::GettingUp { stage, .. }, _) => GaitState::GettingUp { stage },
            (Controller::Running, GaitPhase::Flight) => GaitState::Running {
                phase: RunPhase::Flight,
            },
            (Controller::Running, GaitPhase::Stepping { swing }) => GaitState::Running {
                phase: RunPhase::Stance {
                    stance: swing.other(),
                },
            },
            (Controller::Running, GaitPhase::Standing)
            | (Controller::Walking, GaitPhase::Standing) => GaitState::Standing,
            (Controller::Walking, GaitPhase::Flight) => GaitState::Airborne,
            (Controller::Walking, GaitPhase::Stepping { swing }) => {
                let support = if s.feet[swing.index()].contact == FootContact::Stance {
                    WalkSupport::Double { swing }
                } else if stance_of(swing) {
                    WalkSupport::Single {
                        stance: swing.other(),
                    }
                } else {
                    return GaitState::Airborne;
                };
                GaitState::Walking { support }
            }
        }
    }
}

impl Character {
    /// The gait controller's state now.
    #[inline(always)]
    pub fn gait_state(&self) -> GaitState {
        GaitState::of(&self.state)
    }

    /// Whether a running cycle is under way (the running stages run the gait).
    #[inline(always)]
    pub(super) fn running(&self) -> bool {
        self.state.controller.is_running()
    }

    /// The rule of the gait label: [`Gait::for_command`] of the speed the step timing asks
    /// for and the speed the governor heads it to, with its Froude-number hysteresis
    /// between walking and running.
    #[inline(always)]
    pub(super) fn choose_gait(&mut self, ctx: &StepContext) {
        self.state.gait = Gait::for_command(
            self.state.gait,
            self.cache.timing.desired_speed_mps,
            self.state.governed.target_speed_mps,
            self.params.leg_rest_length_m,
            ctx.g,
        );
    }

    /// The walk-run change under way ([`GaitChange`]).
    #[inline(always)]
    pub(super) fn gait_change(&self) -> GaitChange {
        match (self.running(), self.state.gait == Gait::Running) {
            (false, true) => GaitChange::IntoRun,
            (true, false) => GaitChange::OutOfRun,
            _ => GaitChange::None,
        }
    }

    /// Whether a swing foot is aimed as a running one: while a running cycle is under way,
    /// and on the last walking swing before one ([`GaitChange::IntoRun`]), which lands as
    /// from a flight.
    #[inline(always)]
    pub(super) fn swings_for_running(&self) -> bool {
        self.running() || self.gait_change() == GaitChange::IntoRun
    }

    /// Stage 4's running part, the running controller's dispatch: starts a running cycle from standing when the gait becomes
    /// [`Gait::Running`], and while one is under way runs its stance, lift-off, flight and
    /// touchdown; after the gait stops being running, it hands the character back to the
    /// walking stages at the end of a stance. Returns whether it handled this step's gait.
    pub(super) fn update_running_gait(&mut self, ctx: &StepContext, out: &mut StepOutput) -> bool {
        if !self.running() {
            return self.gait_change() == GaitChange::IntoRun && self.start_running(ctx, out);
        }
        match self.state.phase {
            GaitPhase::Stepping { swing }
                if self.state.feet[swing.other().index()].contact == FootContact::Stance
                    && self.state.feet[swing.index()].contact == FootContact::Swing =>
            {
                self.continue_running_stance(ctx, swing.other(), out)
            }
            GaitPhase::Flight
                if self
                    .state
                    .feet
                    .iter()
                    .all(|f| f.contact == FootContact::Swing) =>
            {
                self.continue_running_flight(ctx, out);
                true
            }
            // Anything else (a fall into the ballistic flight of a drop, a foot put down by
            // another stage): the walking stages take over.
            _ => {
                self.transition(Transition::RunInterrupted);
                false
            }
        }
    }

    /// This step's [`StanceTargets`], from the controller and the running cycle as stage 4
    /// left them.
    pub(super) fn stance_targets(&self) -> StanceTargets {
        let running_stance = self.running();
        let running_spring_gains = if running_stance {
            self.running_spring_gains()
        } else {
            None
        };
        StanceTargets {
            ankle_load_body_weights: if running_stance {
                self.running_stance_load_body_weights()
            } else {
                1.0
            },
            running_stance,
            running_spring_gains,
        }
    }

    /// Applies one rule of the gait controller: the one place that writes
    /// `CharacterState::controller` (and starts or ends the running cycle with it).
    pub(super) fn transition(&mut self, rule: Transition) {
        match rule {
            Transition::RunningStanceStarts { stance, cycle } => {
                self.state.controller = Controller::Running;
                self.state.run = cycle;
                self.state.phase = GaitPhase::Stepping {
                    swing: stance.other(),
                };
            }
            Transition::RunHandsOverToWalking | Transition::RunInterrupted => {
                self.state.controller = Controller::Walking;
                self.state.run = RunCycle::default();
            }
            Transition::Falls { kind } => {
                self.state.controller = Controller::Falling { kind };
                self.state.run = RunCycle::default();
                self.state.fall.time_in_state_s = 0.0;
            }
            Transition::ComesToRest { pose } => {
                self.state.controller = Controller::Lying { pose };
                self.state.fall.time_in_state_s = 0.0;
            }
            Transition::GetsUp { from, stage } => {
                self.state.controller = Controller::GettingUp { from, stage };
                self.state.fall.time_in_state_s = 0.0;
            }
            Transition::StandsUp => {
                self.state.controller = Controller::Walking;
                self.state.phase = GaitPhase::Standing;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::{Controller, GaitState, RunPhase, Transition, WalkSupport};
    use crate::character::state::{FootContact, GaitPhase, RunCycle, Side};
    use crate::character::{CharacterInit, Command};
    use crate::params::CharacterParams;
    use crate::world::{World, WorldParams};

    /// `GaitState::of` of hand-made states: each gait phase and feet combination.
    #[test]
    fn the_gait_state_of_each_phase_and_feet() {
        let mut w = World::new(WorldParams::default()).unwrap();
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        let base = w.character(id).unwrap().state.clone();
        let of =
            |controller: Controller, phase: GaitPhase, left: FootContact, right: FootContact| {
                let mut s = base.clone();
                s.controller = controller;
                s.phase = phase;
                s.feet[Side::Left.index()].contact = left;
                s.feet[Side::Right.index()].contact = right;
                GaitState::of(&s)
            };
        use FootContact::{Stance, Swing};
        let left_swings = GaitPhase::Stepping { swing: Side::Left };
        let walk = Controller::Walking;
        let run = Controller::Running;
        assert_eq!(
            of(walk, GaitPhase::Standing, Stance, Stance),
            GaitState::Standing
        );
        assert_eq!(
            of(walk, left_swings, Stance, Stance),
            GaitState::Walking {
                support: WalkSupport::Double { swing: Side::Left }
            }
        );
        assert_eq!(
            of(walk, left_swings, Swing, Stance),
            GaitState::Walking {
                support: WalkSupport::Single {
                    stance: Side::Right
                }
            }
        );
        assert_eq!(of(walk, left_swings, Swing, Swing), GaitState::Airborne);
        assert_eq!(
            of(walk, GaitPhase::Flight, Swing, Swing),
            GaitState::Airborne
        );
        assert_eq!(
            of(run, left_swings, Swing, Stance),
            GaitState::Running {
                phase: RunPhase::Stance {
                    stance: Side::Right
                }
            }
        );
        assert_eq!(
            of(run, GaitPhase::Flight, Swing, Swing),
            GaitState::Running {
                phase: RunPhase::Flight
            }
        );
    }

    /// Each rule of `Character::transition` on a hand-made state.
    #[test]
    fn each_transition_rule_sets_the_controller_and_the_cycle() {
        let mut w = World::new(WorldParams::default()).unwrap();
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        let mut c = w.character(id).unwrap().clone();
        let cycle = RunCycle {
            stance_time_s: 0.0,
            contact_time_s: 0.25,
            touchdown_rate_mps: 0.3,
            extension: None,
        };
        c.transition(Transition::RunningStanceStarts {
            stance: Side::Right,
            cycle,
        });
        assert_eq!(c.state.controller, Controller::Running);
        assert_eq!(c.state.run, cycle);
        assert_eq!(c.state.phase, GaitPhase::Stepping { swing: Side::Left });
        for rule in [
            Transition::RunHandsOverToWalking,
            Transition::RunInterrupted,
        ] {
            let mut ended = c.clone();
            ended.transition(rule);
            assert_eq!(ended.state.controller, Controller::Walking, "{rule:?}");
            assert_eq!(ended.state.run, RunCycle::default(), "{rule:?}");
            // The rules end the cycle; the phase is the stages' (the walking touchdown).
            assert_eq!(ended.state.phase, c.state.phase, "{rule:?}");
        }
    }

    /// The controller's states in the order a walk, a run and a walk again visit them.
    #[test]
    fn a_walk_a_run_and_a_walk_visit_every_state_and_only_running_sets_the_controller() {
        let mut w = World::new(WorldParams::default()).unwrap();
        let id = w
            .add_character(CharacterParams::default(), CharacterInit::default())
            .unwrap();
        let along_z = |v: f64| Command::Velocity {
            velocity_mps: DVec3::new(0.0, 0.0, v),
        };
        assert_eq!(w.character(id).unwrap().gait_state(), GaitState::Standing);
        let mut seen = Vec::new();
        let mut changes = Vec::new();
        // 1 s of walking at 1.2 m/s, 3 s of running at 3 m/s (Froude 0.92 for the 1 m leg),
        // 3 s of walking again.
        for (speed, frames) in [(1.2, 100), (3.0, 300), (1.2, 300)] {
            w.set_command(id, along_z(speed)).unwrap();
            for _ in 0..frames {
                w.step().unwrap();
                let c = w.character(id).unwrap();
                let state = c.gait_state();
                let change = c.gait_change();
                if changes.last() != Some(&change) {
                    changes.push(change);
                }
                // The controller runs exactly in the running states.
                assert_eq!(
                    matches!(state, GaitState::Running { .. }),
                    c.state.controller == Controller::Running,
                    "{state:?} with {:?}",
                    c.state.controller
                );
                if seen.last() != Some(&state) {
                    seen.push(state);
                }
            }
        }
        let any = |f: &dyn Fn(&GaitState) -> bool| seen.iter().any(f);
        assert!(any(&|s| matches!(
            s,
            GaitState::Walking {
                support: WalkSupport::Double { .. }
            }
        )));
        assert!(any(&|s| matches!(
            s,
            GaitState::Walking {
                support: WalkSupport::Single { .. }
            }
        )));
        assert!(any(&|s| matches!(
            s,
            GaitState::Running {
                phase: RunPhase::Stance { .. }
            }
        )));
        assert!(any(&|s| matches!(
            s,
            GaitState::Running {
                phase: RunPhase::Flight
            }
        )));
        // The changes come in order: into the run (none when the label turns in a double
        // support: the run starts in the same step), running, out of it, walking.
        use super::GaitChange::{IntoRun, None as Steady, OutOfRun};
        assert!(
            changes == [Steady, IntoRun, Steady, OutOfRun, Steady]
                || changes == [Steady, OutOfRun, Steady],
            "{changes:?}"
        );
        // Walking at the end: the run handed the character back.
        assert!(
            matches!(seen.last(), Some(GaitState::Walking { .. })),
            "{seen:?}"
        );
        assert!(!w.character(id).unwrap().state.controller.is_running());
    }
}
