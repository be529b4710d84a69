//! From parsed TOML to a ready-to-step [`Scene`]: defaults filled in, every number checked,
//! and every error of the core mapped back to the line and column of the value that caused it.

mod character;
mod world_parts;

use footwork_core::{Command, Push, Terrain, World, WorldParams, DEFAULT_DT_S, GRAVITY_MPS2};

use crate::error::ScenarioError;
use crate::located::{fmt_value, opt, Ctx, Spans};
use crate::schema::*;

/// Longest accepted scenario, s of simulated time.
pub const MAX_DURATION_S: f64 = 3600.0;

/// A parsed and validated scenario: the TOML text, its display name and its schema value.
/// [`Scenario::build`] turns it into a [`Scene`] ready to step.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Short name (the file's `name`, or the source name).
    pub name: String,
    /// What the scenario shows.
    pub description: String,
    /// Display name of the text's origin (a path, or `builtin:NAME`), used in errors.
    pub source_name: String,
    /// The scenario text as parsed.
    pub text: String,
    /// The deserialized schema.
    pub file: ScenarioFile,
}

/// A command that takes over at `at_s`.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedCommand {
    /// Simulation time the command starts, s.
    pub at_s: f64,
    /// The command.
    pub command: Command,
}

/// The mean speed a character must cruise at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedTarget {
    /// Expected mean horizontal speed after the settle time, m/s.
    pub target_mps: f64,
    /// Allowed absolute deviation, m/s.
    pub tolerance_mps: f64,
}

/// What a run must show for one character. `None`/`false` means "not checked".
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Expectations {
    /// The character must not fall.
    pub must_not_fall: bool,
    /// The character must fall.
    pub must_fall: bool,
    /// The path's goal must be reached.
    pub reach_goal: bool,
    /// At least this many touchdowns.
    pub min_steps: Option<u32>,
    /// At most this many touchdowns.
    pub max_steps: Option<u32>,
    /// At least this many slips.
    pub min_slips: Option<u32>,
    /// At most this many slips.
    pub max_slips: Option<u32>,
    /// At least this net horizontal distance, m.
    pub min_distance_m: Option<f64>,
    /// At most this net horizontal distance, m.
    pub max_distance_m: Option<f64>,
    /// Speed statistics (cruise speed, speed spread) start after this time, s.
    pub settle_s: f64,
    /// Mean horizontal speed after `settle_s`.
    pub cruise_speed: Option<SpeedTarget>,
    /// Standard deviation of the horizontal speed after `settle_s` at most this, m/s.
    pub max_speed_std_mps: Option<f64>,
    /// Step-to-step speed standard deviation after `settle_s` at most this, m/s.
    pub max_step_speed_std_mps: Option<f64>,
    /// Index of a character whose step-to-step speed after `settle_s` must vary more than
    /// this one's.
    pub steadier_than: Option<usize>,
    /// Every push recovered within this time after it ends, s.
    pub max_recovery_s: Option<f64>,
    /// Both legs at least this fraction of rest length at the end.
    pub min_final_leg_length_fraction: Option<f64>,
    /// Peak leg force at most this, body weights.
    pub max_peak_leg_force_body_weights: Option<f64>,
}

impl Expectations {
    /// The settle time a scenario of `duration_s` (s) gets when it gives none: 2 s, or half a
    /// shorter run, s.
    pub fn default_settle_s(duration_s: f64) -> f64 {
        2.0f64.min(duration_s * 0.5)
    }

    /// Nothing checked, with the default settle time of a run of `duration_s` (s): what a
    /// `[[characters]]` table without `[characters.expect]` gets.
    pub fn unchecked(duration_s: f64) -> Self {
        Self {
            settle_s: Self::default_settle_s(duration_s),
            ..Self::default()
        }
    }
}

/// What a run must show about the shared world.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WorldExpectations {
    /// Some plank moves at least this far from rest, m.
    pub min_plank_displacement_m: Option<f64>,
    /// No plank moves farther than this from rest, m.
    pub max_plank_displacement_m: Option<f64>,
    /// Every box travels at least this far, m.
    pub min_box_travel_m: Option<f64>,
}

/// One character of a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneCharacter {
    /// Name, unique in the scene.
    pub name: String,
    /// Id in the scene's world.
    pub id: usize,
    /// Commands in time order; the first one with `at_s <= 0` is already set in the world.
    pub commands: Vec<TimedCommand>,
    /// The scheduled pushes (already added to the world), for recovery metrics.
    pub pushes: Vec<Push>,
    /// What the run must show.
    pub expectations: Expectations,
}

/// A world ready to step, with the characters' ids, the run length and the expectations.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Scenario name.
    pub name: String,
    /// What the scenario shows.
    pub description: String,
    /// The world, at time 0.
    pub world: World,
    /// The characters in world id order.
    pub characters: Vec<SceneCharacter>,
    /// Simulated time, s.
    pub duration_s: f64,
    /// A frame is recorded every this many steps.
    pub output_stride: u32,
    /// Expectations about planks and boxes.
    pub world_expectations: WorldExpectations,
}

impl Scene {
    /// Number of fixed steps to simulate: `duration_s / dt_s` rounded, at least one.
    pub fn step_count(&self) -> u64 {
        (self.duration_s / self.world.dt_s()).round().max(1.0) as u64
    }
}

impl Scenario {
    /// Builds the world with its characters, commands and disturbances. Every value has been
    /// checked by [`crate::parse`], but this re-checks and never panics.
    pub fn build(&self) -> Result<Scene, ScenarioError> {
        let ctx = Ctx {
            source_name: &self.source_name,
            text: &self.text,
        };
        let f = &self.file;
        ctx.int(&f.schema_version, "schema_version", 1, 1)?;
        let duration_s = ctx.range(&f.duration_s, "duration_s", 0.0, MAX_DURATION_S)?;
        if duration_s <= 0.0 {
            return Err(ctx.invalid(
                f.duration_s.span(),
                "duration_s",
                fmt_value(duration_s),
                format!("finite, in (0, {MAX_DURATION_S}]"),
            ));
        }
        let output_stride = match &f.output_stride {
            Some(s) => ctx.int(s, "output_stride", 1, 1_000_000)? as u32,
            None => 1,
        };
        let mut world_spans = Spans::new("world", 0..0);
        let dt_s = opt(
            &mut world_spans,
            "world.dt_s",
            "dt_s",
            &f.dt_s,
            DEFAULT_DT_S,
        );
        let gravity_mps2 = opt(
            &mut world_spans,
            "world.gravity_mps2",
            "world.gravity_mps2",
            &f.world.gravity_mps2,
            GRAVITY_MPS2,
        );
        let terrain = self.terrain(&mut world_spans);
        let bridge = self.bridge(&mut world_spans);
        let boxes = self.boxes(&mut world_spans);
        let world_params = WorldParams {
            dt_s,
            gravity_mps2,
            terrain: Terrain { pieces: terrain },
            bridge,
            boxes,
        };
        let mut world = World::new(world_params).map_err(|e| ctx.param(&world_spans, e))?;

        let characters = f.characters.get_ref();
        if characters.is_empty() {
            return Err(ctx.invalid(
                f.characters.span(),
                "characters",
                "[]",
                "at least one [[characters]] table",
            ));
        }
        let names: Vec<String> = characters
            .iter()
            .enumerate()
            .map(|(i, c)| c.name.clone().unwrap_or_else(|| format!("character {i}")))
            .collect();
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(ctx.invalid(
                    f.characters.span(),
                    &format!("characters[{i}].name"),
                    format!("{n:?}"),
                    "a name no other character has",
                ));
            }
        }
        let mut scene_characters = Vec::with_capacity(characters.len());
        for (i, c) in characters.iter().enumerate() {
            let sc = self.character(&ctx, &mut world, i, c, &names, duration_s)?;
            scene_characters.push(sc);
        }
        let e = &f.expect;
        let world_expectations = WorldExpectations {
            min_plank_displacement_m: e
                .min_plank_displacement_m
                .as_ref()
                .map(|n| ctx.range(n, "expect.min_plank_displacement_m", 0.0, 100.0))
                .transpose()?,
            max_plank_displacement_m: e
                .max_plank_displacement_m
                .as_ref()
                .map(|n| ctx.range(n, "expect.max_plank_displacement_m", 0.0, 100.0))
                .transpose()?,
            min_box_travel_m: e
                .min_box_travel_m
                .as_ref()
                .map(|n| ctx.range(n, "expect.min_box_travel_m", 0.0, 1.0e5))
                .transpose()?,
        };
        Ok(Scene {
            name: self.name.clone(),
            description: self.description.clone(),
            world,
            characters: scene_characters,
            duration_s,
            output_stride,
            world_expectations,
        })
    }
}
