//! From parsed TOML to a ready-to-step [`Scene`]: defaults filled in, every number checked,
//! and every error of the core mapped back to the line and column of the value that caused it.

use std::ops::Range;

use footwork_core::glam::{DVec2, DVec3};
use footwork_core::{
    BridgeParams, CharacterInit, CharacterParams, Command, DragBox, LegModel, Pull, Push,
    RandomPushes, Rope, Terrain, TerrainPiece, World, WorldParams, DEFAULT_DT_S, GRAVITY_MPS2,
};
use toml::Spanned;

use crate::error::ScenarioError;
use crate::located::{fmt_value, opt, vec3, written_key, Ctx, Spans};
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

    fn terrain(&self, spans: &mut Spans) -> Vec<TerrainPiece> {
        let mut pieces = Vec::new();
        let toml_pieces = &self.file.world.terrain;
        if toml_pieces.is_empty() {
            pieces.push(TerrainPiece::Flat { height_m: 0.0 });
        }
        for (i, p) in toml_pieces.iter().enumerate() {
            let core = |n: &str| format!("world.terrain[{i}].{n}");
            let reg =
                |spans: &mut Spans, kind: &str, names: &[&str], field: &str, span: Range<usize>| {
                    for n in names {
                        spans.add(
                            core(n),
                            format!("world.terrain[{i}].{kind}.{field}"),
                            span.clone(),
                        );
                    }
                };
            let xz = |v: &Xz| DVec2::from_array(*v.get_ref());
            let piece = match p {
                TerrainToml::Flat { height_m } => {
                    reg(spans, "flat", &["height_m"], "height_m", height_m.span());
                    TerrainPiece::Flat {
                        height_m: *height_m.get_ref(),
                    }
                }
                TerrainToml::Block {
                    min_xz_m,
                    max_xz_m,
                    top_m,
                } => {
                    reg(
                        spans,
                        "block",
                        &["min_x", "min_z"],
                        "min_xz_m",
                        min_xz_m.span(),
                    );
                    reg(
                        spans,
                        "block",
                        &["max_x", "max_z"],
                        "max_xz_m",
                        max_xz_m.span(),
                    );
                    reg(spans, "block", &["top_m"], "top_m", top_m.span());
                    TerrainPiece::Block {
                        min_xz: xz(min_xz_m),
                        max_xz: xz(max_xz_m),
                        top_m: *top_m.get_ref(),
                    }
                }
                TerrainToml::Ramp {
                    start_xz_m,
                    heading_rad,
                    angle_rad,
                    up_length_m,
                    top_length_m,
                    down_length_m,
                } => {
                    // The key as written (`ramp` or its alias `slope`), found before the
                    // first of the piece's values.
                    let first = [start_xz_m.span(), angle_rad.span(), up_length_m.span()]
                        .into_iter()
                        .chain(
                            [heading_rad, top_length_m, down_length_m]
                                .into_iter()
                                .flatten()
                                .map(|v| v.span()),
                        )
                        .map(|span| span.start)
                        .min()
                        .unwrap_or_default();
                    let k = written_key(&self.text, first, &["ramp", "slope"]);
                    reg(
                        spans,
                        k,
                        &["start_x", "start_z"],
                        "start_xz_m",
                        start_xz_m.span(),
                    );
                    reg(spans, k, &["angle_rad"], "angle_rad", angle_rad.span());
                    reg(
                        spans,
                        k,
                        &["up_length_m"],
                        "up_length_m",
                        up_length_m.span(),
                    );
                    let path = |n: &str| format!("world.terrain[{i}].{k}.{n}");
                    TerrainPiece::Ramp {
                        start_xz: xz(start_xz_m),
                        heading_rad: opt(
                            spans,
                            &core("heading_rad"),
                            &path("heading_rad"),
                            heading_rad,
                            0.0,
                        ),
                        angle_rad: *angle_rad.get_ref(),
                        up_length_m: *up_length_m.get_ref(),
                        top_length_m: opt(
                            spans,
                            &core("top_length_m"),
                            &path("top_length_m"),
                            top_length_m,
                            0.0,
                        ),
                        down_length_m: opt(
                            spans,
                            &core("down_length_m"),
                            &path("down_length_m"),
                            down_length_m,
                            0.0,
                        ),
                    }
                }
                TerrainToml::Stairs {
                    start_xz_m,
                    heading_rad,
                    rise_m,
                    run_m,
                    steps_up,
                    top_length_m,
                    steps_down,
                } => {
                    let k = "stairs";
                    reg(
                        spans,
                        k,
                        &["start_x", "start_z"],
                        "start_xz_m",
                        start_xz_m.span(),
                    );
                    reg(spans, k, &["rise_m"], "rise_m", rise_m.span());
                    reg(spans, k, &["run_m"], "run_m", run_m.span());
                    let counts = [
                        ("steps_up", Some(steps_up)),
                        ("steps_down", steps_down.as_ref()),
                    ];
                    for (name, count) in counts {
                        if let Some(c) = count {
                            spans.add_as_written(
                                core(name),
                                format!("world.terrain[{i}].{k}.{name}"),
                                c.span(),
                            );
                        }
                    }
                    let path = |n: &str| format!("world.terrain[{i}].{k}.{n}");
                    // Counts outside u32 are clamped to a value the core rejects, with the span.
                    let count = |v: i64| u32::try_from(v).unwrap_or(u32::MAX);
                    TerrainPiece::Stairs {
                        start_xz: xz(start_xz_m),
                        heading_rad: opt(
                            spans,
                            &core("heading_rad"),
                            &path("heading_rad"),
                            heading_rad,
                            0.0,
                        ),
                        rise_m: *rise_m.get_ref(),
                        run_m: *run_m.get_ref(),
                        steps_up: count(*steps_up.get_ref()),
                        top_length_m: opt(
                            spans,
                            &core("top_length_m"),
                            &path("top_length_m"),
                            top_length_m,
                            1.0,
                        ),
                        steps_down: steps_down.as_ref().map_or(0, |s| count(*s.get_ref())),
                    }
                }
                TerrainToml::Hills {
                    amplitude_m,
                    wavelength_m,
                    offset_m,
                } => {
                    let k = "hills";
                    reg(
                        spans,
                        k,
                        &["amplitude_m"],
                        "amplitude_m",
                        amplitude_m.span(),
                    );
                    reg(
                        spans,
                        k,
                        &["wavelength_m"],
                        "wavelength_m",
                        wavelength_m.span(),
                    );
                    let path = format!("world.terrain[{i}].{k}.offset_m");
                    TerrainPiece::Hills {
                        amplitude_m: *amplitude_m.get_ref(),
                        wavelength_m: *wavelength_m.get_ref(),
                        offset_m: opt(spans, &core("offset_m"), &path, offset_m, 0.0),
                    }
                }
                TerrainToml::Grid {
                    origin_xz_m,
                    cell_m,
                    nx,
                    nz,
                    heights_m,
                } => {
                    let k = "grid";
                    reg(
                        spans,
                        k,
                        &["origin_x", "origin_z"],
                        "origin_xz_m",
                        origin_xz_m.span(),
                    );
                    reg(spans, k, &["cell_m"], "cell_m", cell_m.span());
                    for (name, count) in [("nx", nx), ("nz", nz)] {
                        spans.add_as_written(
                            core(name),
                            format!("world.terrain[{i}].{k}.{name}"),
                            count.span(),
                        );
                    }
                    reg(spans, k, &["heights_m"], "heights_m", heights_m.span());
                    // A negative or huge count becomes 0, which the core rejects at its span.
                    let count = |v: i64| {
                        usize::try_from(v)
                            .ok()
                            .filter(|n| *n <= 1_000_000)
                            .unwrap_or(0)
                    };
                    TerrainPiece::Grid {
                        origin_xz: xz(origin_xz_m),
                        cell_m: *cell_m.get_ref(),
                        nx: count(*nx.get_ref()),
                        nz: count(*nz.get_ref()),
                        heights_m: heights_m.get_ref().clone(),
                    }
                }
            };
            pieces.push(piece);
        }
        pieces
    }

    fn bridge(&self, spans: &mut Spans) -> Option<BridgeParams> {
        let b = self.file.world.bridge.as_ref()?;
        let d = BridgeParams::default();
        let t = b.get_ref();
        let mut num = |name: &str, v: &OptNum, default: f64| {
            opt(
                spans,
                &format!("world.bridge.{name}"),
                &format!("world.bridge.{name}"),
                v,
                default,
            )
        };
        let heading_rad = num("heading_rad", &t.heading_rad, d.heading_rad);
        let deck_height_m = num("deck_height_m", &t.deck_height_m, d.deck_height_m);
        let plank_depth_m = num("plank_depth_m", &t.plank_depth_m, d.plank_depth_m);
        let gap_m = num("gap_m", &t.gap_m, d.gap_m);
        let width_m = num("width_m", &t.width_m, d.width_m);
        let thickness_m = num("thickness_m", &t.thickness_m, d.thickness_m);
        let plank_mass_kg = num("plank_mass_kg", &t.plank_mass_kg, d.plank_mass_kg);
        let linear_frequency_hz = num(
            "linear_frequency_hz",
            &t.linear_frequency_hz,
            d.linear_frequency_hz,
        );
        let linear_damping_ratio = num(
            "linear_damping_ratio",
            &t.linear_damping_ratio,
            d.linear_damping_ratio,
        );
        let angular_frequency_hz = num(
            "angular_frequency_hz",
            &t.angular_frequency_hz,
            d.angular_frequency_hz,
        );
        let angular_damping_ratio = num(
            "angular_damping_ratio",
            &t.angular_damping_ratio,
            d.angular_damping_ratio,
        );
        let design_load_kg = num("design_load_kg", &t.design_load_kg, d.design_load_kg);
        let start_xz = match &t.start_xz_m {
            Some(s) => {
                spans.add("world.bridge.start_x", "world.bridge.start_xz_m", s.span());
                spans.add("world.bridge.start_z", "world.bridge.start_xz_m", s.span());
                DVec2::from_array(*s.get_ref())
            }
            None => d.start_xz,
        };
        let plank_count = match &t.plank_count {
            Some(s) => {
                spans.add_as_written(
                    "world.bridge.plank_count",
                    "world.bridge.plank_count",
                    s.span(),
                );
                usize::try_from(*s.get_ref())
                    .ok()
                    .filter(|n| *n <= 1_000_000)
                    .unwrap_or(0)
            }
            None => d.plank_count,
        };
        Some(BridgeParams {
            start_xz,
            heading_rad,
            deck_height_m,
            plank_count,
            plank_depth_m,
            gap_m,
            width_m,
            thickness_m,
            plank_mass_kg,
            linear_frequency_hz,
            linear_damping_ratio,
            angular_frequency_hz,
            angular_damping_ratio,
            design_load_kg,
        })
    }

    fn boxes(&self, spans: &mut Spans) -> Vec<DragBox> {
        self.file
            .world
            .boxes
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let t = b.get_ref();
                let core = |n: &str| format!("world.boxes[{i}].{n}");
                let path = |n: &str| format!("world.boxes[{i}].{n}");
                spans.add(core("pos"), path("position_xz_m"), t.position_xz_m.span());
                spans.add(core("mass_kg"), path("mass_kg"), t.mass_kg.span());
                spans.add(
                    core("friction_coefficient"),
                    path("friction_coefficient"),
                    t.friction_coefficient.span(),
                );
                let [x, z] = *t.position_xz_m.get_ref();
                DragBox {
                    pos: DVec3::new(x, 0.0, z),
                    vel: DVec3::ZERO,
                    mass_kg: *t.mass_kg.get_ref(),
                    friction_coefficient: *t.friction_coefficient.get_ref(),
                    half_extents_m: vec3(
                        spans,
                        &core("half_extents_m"),
                        &path("half_extents_m"),
                        &t.half_extents_m,
                        DVec3::splat(0.25),
                    ),
                }
            })
            .collect()
    }

    fn character(
        &self,
        ctx: &Ctx,
        world: &mut World,
        i: usize,
        c: &CharacterToml,
        names: &[String],
        duration_s: f64,
    ) -> Result<SceneCharacter, ScenarioError> {
        let table = format!("characters[{i}]");
        let table_span = self.file.characters.span();
        let mut spans = Spans::new(table.clone(), table_span.clone());
        let p = |n: &str| format!("{table}.{n}");
        // The defaults follow the leg: a file that sets only the leg length gets a person
        // of that size (`CharacterParams::for_leg_length`).
        let leg_m = c
            .leg_rest_length_m
            .as_ref()
            .map_or(CharacterParams::DEFAULT_LEG_REST_LENGTH_M, |l| *l.get_ref());
        let d = CharacterParams::for_leg_length(leg_m);
        // The leg model the file names, at the defaults of this leg, then every parameter
        // the table gives by the core's parameter tables (a leg's by its `LEG_PARAMS` name);
        // the world validates them together when the character is added.
        let (leg_model, leg_given) = match c.leg.as_ref() {
            None => (d.leg_model, vec![]),
            Some(LegToml::Impulse {
                restitution,
                knee_bias_rate_per_s,
            }) => (
                LegModel::IMPULSE_DEFAULT.for_leg_length(leg_m),
                vec![
                    ("leg.impulse.restitution", restitution),
                    ("leg.impulse.knee_bias_rate_per_s", knee_bias_rate_per_s),
                ],
            ),
            Some(LegToml::SpringDamper {
                frequency_hz,
                damping_ratio,
            }) => (
                LegModel::SPRING_DEFAULT.for_leg_length(leg_m),
                vec![
                    ("leg.spring_damper.frequency_hz", frequency_hz),
                    ("leg.spring_damper.damping_ratio", damping_ratio),
                ],
            ),
        };
        let mut params = CharacterParams { leg_model, ..d };
        for (name, value, span) in c.given_params() {
            params.set_unchecked(name, value);
            spans.add(format!("character.{name}"), p(name), span);
        }
        for (name, value) in leg_given {
            let Some(v) = value else { continue };
            let spec =
                CharacterParams::spec(name).expect("the schema's leg keys are LEG_PARAMS rows");
            params.set_unchecked(name, *v.get_ref());
            spans.add(spec.error_field(), p(name), v.span());
        }
        let s = &c.start;
        let di = CharacterInit::default();
        let position_xz = match &s.position_xz_m {
            Some(v) => {
                spans.add("init.position_x", p("start.position_xz_m"), v.span());
                spans.add("init.position_z", p("start.position_xz_m"), v.span());
                DVec2::from_array(*v.get_ref())
            }
            None => di.position_xz,
        };
        let init = CharacterInit {
            position_xz,
            heading_rad: opt(
                &mut spans,
                "init.heading_rad",
                &p("start.heading_rad"),
                &s.heading_rad,
                di.heading_rad,
            ),
            leg_length_fraction: opt(
                &mut spans,
                "init.leg_length_fraction",
                &p("start.leg_length_fraction"),
                &s.leg_length_fraction,
                di.leg_length_fraction,
            ),
            drop_height_m: opt(
                &mut spans,
                "init.drop_height_m",
                &p("start.drop_height_m"),
                &s.drop_height_m,
                di.drop_height_m,
            ),
            velocity_mps: vec3(
                &mut spans,
                "init.velocity_mps",
                &p("start.velocity_mps"),
                &s.velocity_mps,
                di.velocity_mps,
            ),
            angular_velocity_rps: vec3(
                &mut spans,
                "init.angular_velocity_rps",
                &p("start.angular_velocity_rps"),
                &s.angular_velocity_rps,
                di.angular_velocity_rps,
            ),
        };
        let id = world
            .add_character(params, init)
            .map_err(|e| ctx.param(&spans, e))?;

        // Commands: each is checked by the world now, so a late one cannot fail mid-run.
        let mut commands = Vec::with_capacity(c.commands.len());
        let mut last_at = 0.0;
        for (k, entry) in c.commands.iter().enumerate() {
            let path = p(&format!("commands[{k}]"));
            let mut cspans = Spans::new(path.clone(), entry.span());
            let e = entry.get_ref();
            let at_s = match &e.at_s {
                Some(n) => ctx.range(n, &format!("{path}.at_s"), last_at, 1.0e7)?,
                None => last_at,
            };
            last_at = at_s;
            let given = [
                e.stand.is_some(),
                e.velocity.is_some(),
                e.path.is_some(),
                e.face.is_some(),
            ]
            .iter()
            .filter(|b| **b)
            .count();
            if given != 1 {
                return Err(ctx.invalid(
                    entry.span(),
                    &path,
                    format!("{given} commands"),
                    "exactly one of `stand`, `velocity`, `path`, `face`",
                ));
            }
            let command = if e.stand.is_some() {
                Command::Stand
            } else if let Some(v) = &e.velocity {
                cspans.add(
                    "command.velocity_mps",
                    format!("{path}.velocity.velocity_mps"),
                    v.velocity_mps.span(),
                );
                Command::Velocity {
                    velocity_mps: DVec3::from_array(*v.velocity_mps.get_ref()),
                }
            } else if let Some(pt) = &e.path {
                cspans.add(
                    "command.waypoints",
                    format!("{path}.path.waypoints_xz_m"),
                    pt.waypoints_xz_m.span(),
                );
                cspans.add(
                    "command.speed_mps",
                    format!("{path}.path.speed_mps"),
                    pt.speed_mps.span(),
                );
                Command::Path {
                    waypoints: pt
                        .waypoints_xz_m
                        .get_ref()
                        .iter()
                        .map(|[x, z]| DVec3::new(*x, 0.0, *z))
                        .collect(),
                    speed_mps: *pt.speed_mps.get_ref(),
                    goal_radius_m: opt(
                        &mut cspans,
                        "command.goal_radius_m",
                        &format!("{path}.path.goal_radius_m"),
                        &pt.goal_radius_m,
                        crate::DEFAULT_GOAL_RADIUS_M,
                    ),
                }
            } else if let Some(fc) = &e.face {
                cspans.add(
                    "command.heading_rad",
                    format!("{path}.face.heading_rad"),
                    fc.heading_rad.span(),
                );
                Command::Face {
                    heading_rad: *fc.heading_rad.get_ref(),
                }
            } else {
                Command::Stand
            };
            world
                .set_command(id, command.clone())
                .map_err(|e| ctx.sim(&cspans, e))?;
            commands.push(TimedCommand { at_s, command });
        }
        // The command in force at t = 0.
        let first = commands
            .iter()
            .take_while(|c| c.at_s <= 0.0)
            .last()
            .map_or(Command::Stand, |c| c.command.clone());
        world
            .set_command(id, first)
            .map_err(|e| ctx.sim(&spans, e))?;

        let mut pushes = Vec::with_capacity(c.pushes.len());
        for (k, entry) in c.pushes.iter().enumerate() {
            let path = p(&format!("pushes[{k}]"));
            let mut ps = Spans::new(path.clone(), entry.span());
            let t = entry.get_ref();
            ps.add("push.force_n", format!("{path}.force_n"), t.force_n.span());
            ps.add("push.start_s", format!("{path}.start_s"), t.start_s.span());
            ps.add(
                "push.duration_s",
                format!("{path}.duration_s"),
                t.duration_s.span(),
            );
            let push = Push {
                force_n: DVec3::from_array(*t.force_n.get_ref()),
                start_s: *t.start_s.get_ref(),
                duration_s: *t.duration_s.get_ref(),
                point_body_m: vec3(
                    &mut ps,
                    "push.point_body_m",
                    &format!("{path}.point_body_m"),
                    &t.point_body_m,
                    DVec3::ZERO,
                ),
            };
            world.add_push(id, push).map_err(|e| ctx.sim(&ps, e))?;
            pushes.push(push);
        }
        for (k, entry) in c.pulls.iter().enumerate() {
            let path = p(&format!("pulls[{k}]"));
            let mut ps = Spans::new(path.clone(), entry.span());
            let t = entry.get_ref();
            ps.add("pull.force_n", format!("{path}.force_n"), t.force_n.span());
            let pull = Pull {
                force_n: DVec3::from_array(*t.force_n.get_ref()),
                start_s: opt(
                    &mut ps,
                    "pull.start_s",
                    &format!("{path}.start_s"),
                    &t.start_s,
                    0.0,
                ),
                end_s: opt(
                    &mut ps,
                    "pull.end_s",
                    &format!("{path}.end_s"),
                    &t.end_s,
                    f64::INFINITY,
                ),
            };
            world.add_pull(id, pull).map_err(|e| ctx.sim(&ps, e))?;
        }
        if let Some(entry) = &c.random_pushes {
            let path = p("random_pushes");
            let mut ps = Spans::new(path.clone(), entry.span());
            let t = entry.get_ref();
            let seed = ctx.int(&t.seed, &format!("{path}.seed"), 0, i64::MAX)? as u64;
            let mut n = |name: &str, v: &Num| {
                ps.add(
                    format!("random_pushes.{name}"),
                    format!("{path}.{name}"),
                    v.span(),
                );
                *v.get_ref()
            };
            let rp = RandomPushes {
                seed,
                start_s: n("start_s", &t.start_s),
                end_s: n("end_s", &t.end_s),
                min_interval_s: n("min_interval_s", &t.min_interval_s),
                max_interval_s: n("max_interval_s", &t.max_interval_s),
                min_force_n: n("min_force_n", &t.min_force_n),
                max_force_n: n("max_force_n", &t.max_force_n),
            };
            world
                .set_random_pushes(id, rp)
                .map_err(|e| ctx.sim(&ps, e))?;
        }
        if let Some(entry) = &c.rope {
            let path = p("rope");
            let mut ps = Spans::new(path.clone(), entry.span());
            let t = entry.get_ref();
            let box_count = self.file.world.boxes.len() as i64;
            if box_count == 0 {
                return Err(ctx.invalid(
                    t.box_index.span(),
                    &format!("{path}.box_index"),
                    t.box_index.get_ref(),
                    "an index into world.boxes, but the world has no [[world.boxes]]",
                ));
            }
            let box_id =
                ctx.int(&t.box_index, &format!("{path}.box_index"), 0, box_count - 1)? as usize;
            ps.add(
                "rope.length_m",
                format!("{path}.length_m"),
                t.length_m.span(),
            );
            let rope = Rope {
                box_id,
                length_m: *t.length_m.get_ref(),
                stiffness_n_per_m: opt(
                    &mut ps,
                    "rope.stiffness_n_per_m",
                    &format!("{path}.stiffness_n_per_m"),
                    &t.stiffness_n_per_m,
                    2000.0,
                ),
                damping_n_s_per_m: opt(
                    &mut ps,
                    "rope.damping_n_s_per_m",
                    &format!("{path}.damping_n_s_per_m"),
                    &t.damping_n_s_per_m,
                    200.0,
                ),
            };
            world.attach_rope(id, rope).map_err(|e| ctx.sim(&ps, e))?;
        }
        let expectations = expectations(ctx, &p("expect"), &c.expect, names, i, duration_s)?;
        Ok(SceneCharacter {
            name: names[i].clone(),
            id,
            commands,
            pushes,
            expectations,
        })
    }
}

fn expectations(
    ctx: &Ctx,
    path: &str,
    e: &ExpectToml,
    names: &[String],
    index: usize,
    duration_s: f64,
) -> Result<Expectations, ScenarioError> {
    let count = |v: &Option<Spanned<i64>>, name: &str| {
        v.as_ref()
            .map(|n| {
                ctx.int(n, &format!("{path}.{name}"), 0, u32::MAX as i64)
                    .map(|v| v as u32)
            })
            .transpose()
    };
    let num = |v: &OptNum, name: &str, lo: f64, hi: f64| {
        v.as_ref()
            .map(|n| ctx.range(n, &format!("{path}.{name}"), lo, hi))
            .transpose()
    };
    let must_not_fall = e.must_not_fall.unwrap_or(false);
    let must_fall = e.must_fall.unwrap_or(false);
    if must_fall && must_not_fall {
        return Err(ctx.invalid(
            0..0,
            &format!("{path}.must_fall"),
            true,
            "not together with must_not_fall = true",
        ));
    }
    let cruise_speed = match &e.cruise_speed {
        Some(s) => {
            let t = s.get_ref();
            Some(SpeedTarget {
                target_mps: ctx.range(
                    &t.target_mps,
                    &format!("{path}.cruise_speed.target_mps"),
                    0.0,
                    20.0,
                )?,
                tolerance_mps: ctx.range(
                    &t.tolerance_mps,
                    &format!("{path}.cruise_speed.tolerance_mps"),
                    0.0,
                    20.0,
                )?,
            })
        }
        None => None,
    };
    let steadier_than = match &e.steadier_than {
        Some(name) => match names.iter().position(|n| n == name.get_ref()) {
            Some(k) if k != index => Some(k),
            _ => {
                let others: Vec<String> = names
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| *k != index)
                    .map(|(_, n)| format!("{n:?}"))
                    .collect();
                return Err(ctx.invalid(
                    name.span(),
                    &format!("{path}.steadier_than"),
                    format!("{:?}", name.get_ref()),
                    format!(
                        "the name of another character: {}",
                        if others.is_empty() {
                            "none".into()
                        } else {
                            others.join(", ")
                        }
                    ),
                ));
            }
        },
        None => None,
    };
    Ok(Expectations {
        must_not_fall,
        must_fall,
        reach_goal: e.reach_goal.unwrap_or(false),
        min_steps: count(&e.min_steps, "min_steps")?,
        max_steps: count(&e.max_steps, "max_steps")?,
        min_slips: count(&e.min_slips, "min_slips")?,
        max_slips: count(&e.max_slips, "max_slips")?,
        min_distance_m: num(&e.min_distance_m, "min_distance_m", 0.0, 1.0e5)?,
        max_distance_m: num(&e.max_distance_m, "max_distance_m", 0.0, 1.0e5)?,
        settle_s: num(&e.settle_s, "settle_s", 0.0, duration_s)?
            .unwrap_or(Expectations::default_settle_s(duration_s)),
        cruise_speed,
        max_speed_std_mps: num(&e.max_speed_std_mps, "max_speed_std_mps", 0.0, 20.0)?,
        max_step_speed_std_mps: num(
            &e.max_step_speed_std_mps,
            "max_step_speed_std_mps",
            0.0,
            20.0,
        )?,
        steadier_than,
        max_recovery_s: num(&e.max_recovery_s, "max_recovery_s", 0.0, 1.0e5)?,
        min_final_leg_length_fraction: num(
            &e.min_final_leg_length_fraction,
            "min_final_leg_length_fraction",
            0.0,
            1.5,
        )?,
        max_peak_leg_force_body_weights: num(
            &e.max_peak_leg_force_body_weights,
            "max_peak_leg_force_body_weights",
            0.0,
            1.0e3,
        )?,
    })
}
