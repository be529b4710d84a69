//! The command schedule: each character's timed commands, handed to the world as their times
//! come. One type for every host that steps a scenario (the scenes runner, the browser build,
//! the C library and the Python package), so that all of them steer a scenario's characters at
//! the same steps and reach the same bits.
//!
//! ```
//! let scene = footwork_scenes::builtin("walk_path").unwrap().build().unwrap();
//! let mut world = scene.world.clone();
//! let mut schedule = footwork_scenes::CommandSchedule::from_scene(&scene);
//! for _ in 0..100 {
//!     schedule.apply_due(&mut world).unwrap();
//!     world.step().unwrap();
//! }
//! ```

use footwork_core::{Command, SimError, World};

use crate::scene::{Scene, TimedCommand};

/// How close to the last waypoint a path command counts as arrived when the scenario (or the
/// host) gives no `goal_radius_m`, m.
pub const DEFAULT_GOAL_RADIUS_M: f64 = 0.3;

/// One character's timed commands and how far through them the world is.
#[derive(Debug, Clone, PartialEq)]
struct CharacterSchedule {
    /// The commands in time order.
    commands: Vec<TimedCommand>,
    /// Index of the next command not yet handed to the world.
    next: usize,
    /// Set when the host steers the character itself: the remaining commands are passed over.
    host_steers: bool,
}

/// The timed commands of every character of a world, by world id.
///
/// A command is due at the start of the step that begins at time `t` when its `at_s <= t +
/// dt / 2` (the half step absorbs the rounding of `at_s` to the step grid). The commands at or
/// before time 0 are in force when the schedule is made (a [`Scene`] sets them as it is
/// built), so the schedule starts after them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CommandSchedule {
    characters: Vec<CharacterSchedule>,
}

impl CommandSchedule {
    /// A schedule from each character's commands, in world id order (index `id` holds the
    /// commands of character `id`; a character past the end has none).
    pub fn new(per_character: Vec<Vec<TimedCommand>>) -> Self {
        let characters = per_character
            .into_iter()
            .map(|commands| CharacterSchedule {
                next: commands.iter().take_while(|t| t.at_s <= 0.0).count(),
                commands,
                host_steers: false,
            })
            .collect();
        Self { characters }
    }

    /// The schedule of a scene's characters (their `commands`, placed by their world ids).
    pub fn from_scene(scene: &Scene) -> Self {
        let mut per_character = vec![Vec::new(); scene.world.character_count()];
        for c in &scene.characters {
            if let Some(slot) = per_character.get_mut(c.id) {
                slot.clone_from(&c.commands);
            }
        }
        Self::new(per_character)
    }

    /// Hands the world every command due at the start of its next step, in character order.
    /// On an error (a command the world refuses; a scene's commands were all accepted when it
    /// was built) the commands before it have been set and the failing one is passed over.
    pub fn apply_due(&mut self, world: &mut World) -> Result<(), SimError> {
        let due_by = world.time_s() + 0.5 * world.dt_s();
        for (id, c) in self.characters.iter_mut().enumerate() {
            while let Some(timed) = c.commands.get(c.next) {
                if timed.at_s > due_by {
                    break;
                }
                c.next += 1;
                if !c.host_steers {
                    world.set_command(id, timed.command.clone())?;
                }
            }
        }
        Ok(())
    }

    /// From now on the host steers character `id`: its remaining scheduled commands are passed
    /// over (they still advance with time, so they do not come due later). No effect for an id
    /// the schedule does not know.
    pub fn hand_to_host(&mut self, id: usize) {
        if let Some(c) = self.characters.get_mut(id) {
            c.host_steers = true;
        }
    }

    /// Drops character `id`'s commands: the world removed it (`World::remove_character`), so
    /// the characters after it move down one id, and their commands with them. No effect for
    /// an id the schedule does not know.
    pub fn remove_character(&mut self, id: usize) {
        if id < self.characters.len() {
            self.characters.remove(id);
        }
    }

    /// Whether the host steers character `id` (see [`CommandSchedule::hand_to_host`]).
    pub fn host_steers(&self, id: usize) -> bool {
        self.characters.get(id).is_some_and(|c| c.host_steers)
    }

    /// The timed commands of character `id` (empty for an id the schedule does not know).
    pub fn commands(&self, id: usize) -> &[TimedCommand] {
        self.characters.get(id).map_or(&[], |c| &c.commands)
    }

    /// A path command to the ground point (`x`, `z`) at `speed_mps`, arriving within
    /// [`DEFAULT_GOAL_RADIUS_M`]: what a host's "walk there" means. The waypoint's height is
    /// the surface's at (`x`, `z`).
    pub fn walk_to(world: &World, x: f64, z: f64, speed_mps: f64) -> Command {
        let (y, _) = world.surface(x, z);
        Command::Path {
            waypoints: vec![footwork_core::glam::DVec3::new(x, y, z)],
            speed_mps,
            goal_radius_m: DEFAULT_GOAL_RADIUS_M,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use footwork_core::glam::DVec3;

    fn walk(at_s: f64, vx: f64) -> TimedCommand {
        TimedCommand {
            at_s,
            command: Command::Velocity {
                velocity_mps: DVec3::new(vx, 0.0, 0.0),
            },
        }
    }

    fn one_walker() -> World {
        let scene = crate::builtin("stand").unwrap().build().unwrap();
        scene.world
    }

    #[test]
    fn a_command_comes_due_within_half_a_step_of_its_time() {
        let mut world = one_walker();
        let dt = world.dt_s();
        // Due at 0.1 s: on the step grid of dt = 0.01 s it is set at the start of step 10.
        let mut schedule = CommandSchedule::new(vec![vec![walk(0.0, 0.0), walk(0.1, 1.0)]]);
        let mut set_at = None;
        for step in 0..20 {
            schedule.apply_due(&mut world).unwrap();
            if set_at.is_none() && world.character(0).unwrap().command != Command::Stand {
                set_at = Some(step);
            }
            world.step().unwrap();
        }
        assert_eq!(set_at, Some((0.1 / dt).round() as usize));
    }

    #[test]
    fn commands_at_time_zero_are_taken_as_already_set() {
        let schedule = CommandSchedule::new(vec![vec![walk(0.0, 1.0), walk(1.0, 0.5)]]);
        let mut world = one_walker();
        let mut s = schedule.clone();
        s.apply_due(&mut world).unwrap();
        // The t = 0 walk is not re-applied: the world keeps the command it was built with.
        assert_eq!(world.character(0).unwrap().command, Command::Stand);
        assert_eq!(schedule.commands(0).len(), 2);
    }

    #[test]
    fn a_host_steered_character_keeps_the_hosts_command() {
        let mut world = one_walker();
        let mut schedule = CommandSchedule::new(vec![vec![walk(0.05, 1.0)]]);
        schedule.hand_to_host(0);
        assert!(schedule.host_steers(0));
        for _ in 0..10 {
            schedule.apply_due(&mut world).unwrap();
            world.step().unwrap();
        }
        assert_eq!(world.character(0).unwrap().command, Command::Stand);
        // Unknown ids are ignored.
        schedule.hand_to_host(7);
        assert!(!schedule.host_steers(7));
        assert!(schedule.commands(7).is_empty());
    }

    #[test]
    fn a_refused_command_is_reported() {
        let mut world = one_walker();
        let mut schedule = CommandSchedule::new(vec![vec![walk(0.004, f64::NAN)]]);
        assert!(schedule.apply_due(&mut world).is_err());
    }
}
