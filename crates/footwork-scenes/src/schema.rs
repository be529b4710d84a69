//! The TOML schema of a scenario file (`schema_version = 1`), as serde types.
//!
//! Every table rejects unknown fields. Numbers are kept with their position in the text
//! ([`Spanned`]) so that a value out of range is reported at its line and column. Units are in
//! the field names (`_m`, `_s`, `_kg`, `_n`, `_rad`, `_mps`, `_hz`...). Vectors are arrays:
//! `[x, y, z]` in the world frame (+Y up, +Z forward) or `[x, z]` on the ground. Angles are
//! radians (0 = +Z, pi/2 = +X), as in the core.

use serde::Deserialize;
use toml::Spanned;

/// A number with its place in the text.
pub type Num = Spanned<f64>;
/// An optional number with its place in the text.
pub type OptNum = Option<Spanned<f64>>;
/// A ground point `[x, z]`, m.
pub type Xz = Spanned<[f64; 2]>;
/// A world vector `[x, y, z]`.
pub type Vec3 = Spanned<[f64; 3]>;

/// A whole scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Must be 1.
    pub schema_version: Spanned<i64>,
    /// Short name (defaults to the source name).
    pub name: Option<String>,
    /// One or two sentences on what the scenario shows.
    pub description: Option<String>,
    /// Simulated time, s.
    pub duration_s: Num,
    /// Fixed time step, s (default 0.01, the paper's).
    pub dt_s: OptNum,
    /// Record a frame every this many steps (default 1).
    pub output_stride: Option<Spanned<i64>>,
    /// Terrain, bridge and boxes (default: flat ground at y = 0).
    #[serde(default)]
    pub world: WorldToml,
    /// The characters (at least one).
    pub characters: Spanned<Vec<CharacterToml>>,
    /// Expectations about the shared world (planks, boxes).
    #[serde(default)]
    pub expect: WorldExpectToml,
}

/// The `[world]` table.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldToml {
    /// Gravity magnitude, m/s^2 (default 9.8).
    pub gravity_mps2: OptNum,
    /// Terrain pieces; the height is the maximum over them. Empty: flat ground at y = 0.
    #[serde(default)]
    pub terrain: Vec<TerrainToml>,
    /// An optional bridge of sprung planks.
    pub bridge: Option<Spanned<BridgeToml>>,
    /// Boxes a character can drag on a rope.
    #[serde(default)]
    pub boxes: Vec<Spanned<BoxToml>>,
}

/// One terrain piece, written as `[[world.terrain]]` followed by one of `flat = {...}`,
/// `block = {...}`, `ramp = {...}` (alias `slope`), `stairs = {...}`, `hills = {...}`,
/// `grid = {...}`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum TerrainToml {
    /// An infinite horizontal plane.
    Flat {
        /// Height of the plane, m.
        height_m: Num,
    },
    /// A horizontal platform over a rectangle.
    Block {
        /// Minimum corner `[x, z]`, m.
        min_xz_m: Xz,
        /// Maximum corner `[x, z]`, m.
        max_xz_m: Xz,
        /// Height of the top, m.
        top_m: Num,
    },
    /// Up a slope, along a plateau, down again.
    #[serde(alias = "slope")]
    Ramp {
        /// Foot of the slope `[x, z]`, m.
        start_xz_m: Xz,
        /// Uphill heading, rad (default 0 = +Z).
        heading_rad: OptNum,
        /// Slope angle, rad.
        angle_rad: Num,
        /// Horizontal length going up, m.
        up_length_m: Num,
        /// Plateau length, m (default 0).
        top_length_m: OptNum,
        /// Horizontal length going down, m (default 0).
        down_length_m: OptNum,
    },
    /// A staircase up, a landing, and down.
    Stairs {
        /// Where the first riser stands `[x, z]`, m.
        start_xz_m: Xz,
        /// Climbing heading, rad (default 0 = +Z).
        heading_rad: OptNum,
        /// Step height, m.
        rise_m: Num,
        /// Tread depth, m.
        run_m: Num,
        /// Number of steps up.
        steps_up: Spanned<i64>,
        /// Landing length, m (default 1).
        top_length_m: OptNum,
        /// Number of steps down after the landing (default 0).
        steps_down: Option<Spanned<i64>>,
    },
    /// Smooth hills `amplitude sin(2 pi x / wavelength) sin(2 pi z / wavelength) + offset`.
    Hills {
        /// Peak height, m.
        amplitude_m: Num,
        /// Wavelength, m.
        wavelength_m: Num,
        /// Constant offset, m (default 0).
        offset_m: OptNum,
    },
    /// A bilinearly interpolated height grid.
    Grid {
        /// World `[x, z]` of the first sample, m.
        origin_xz_m: Xz,
        /// Sample spacing, m.
        cell_m: Num,
        /// Samples along x.
        nx: Spanned<i64>,
        /// Samples along z.
        nz: Spanned<i64>,
        /// Heights, row-major with x fastest, m.
        heights_m: Spanned<Vec<f64>>,
    },
}

/// The `[world.bridge]` table; every field defaults to the core's `BridgeParams::default()`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BridgeToml {
    /// Near edge of the first plank `[x, z]`, m.
    pub start_xz_m: Option<Xz>,
    /// Crossing heading, rad.
    pub heading_rad: OptNum,
    /// Plank tops at rest, m.
    pub deck_height_m: OptNum,
    /// Number of planks.
    pub plank_count: Option<Spanned<i64>>,
    /// Plank size along the crossing, m.
    pub plank_depth_m: OptNum,
    /// Gap between planks, m.
    pub gap_m: OptNum,
    /// Bridge width, m.
    pub width_m: OptNum,
    /// Plank thickness, m.
    pub thickness_m: OptNum,
    /// Mass of one plank, kg.
    pub plank_mass_kg: OptNum,
    /// Linear spring frequency with the design load on a plank, Hz.
    pub linear_frequency_hz: OptNum,
    /// Linear damping ratio.
    pub linear_damping_ratio: OptNum,
    /// Angular spring frequency of a plank alone, Hz.
    pub angular_frequency_hz: OptNum,
    /// Angular damping ratio.
    pub angular_damping_ratio: OptNum,
    /// Load the linear spring is tuned for, kg.
    pub design_load_kg: OptNum,
}

/// A `[[world.boxes]]` entry: a box sliding with Coulomb friction.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxToml {
    /// Ground point `[x, z]` under the box's centre, m.
    pub position_xz_m: Xz,
    /// Mass, kg.
    pub mass_kg: Num,
    /// Friction coefficient with the ground.
    pub friction_coefficient: Num,
    /// Half extents `[x, y, z]`, m (default 0.25 each).
    pub half_extents_m: Option<Vec3>,
}

/// Declares [`CharacterToml`] with one key per row of the core's parameter table
/// (`footwork_core::character_param_table!`), so that a parameter added to the core is a key
/// of the file without an edit here.
macro_rules! character_toml {
    ($( $kind:ident $name:ident = $default:expr, $unit:literal, $lo_kind:ident $lo:literal, $hi_kind:ident $hi:literal, $doc:literal; )*) => {
        /// A `[[characters]]` entry.
        ///
        /// Every scalar field of `footwork_core::CharacterParams` has a key here of the same
        /// name (the leg model is the `leg` table); each is optional and defaults to
        /// `CharacterParams::for_leg_length` of the character's leg (the listed defaults are
        /// those of a 1 m leg). The allowed ranges are the core's
        /// (`footwork_core::params::CHARACTER_PARAMS`); a value outside is reported at its line
        /// and column.
        #[derive(Debug, Clone, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct CharacterToml {
            /// Name, unique in the scenario (default `character N`).
            pub name: Option<String>,
            /// Leg model: `[characters.leg.impulse]` or `[characters.leg.spring_damper]`
            /// (default: impulse with e = 0 and knee bias 5 /s).
            pub leg: Option<LegToml>,
            $(
                #[doc = concat!($doc, " Unit: ", $unit, "; default ", stringify!($default), ".")]
                pub $name: character_toml!(@ty $kind),
            )*
            /// Initial conditions.
            #[serde(default)]
            pub start: StartToml,
            /// Commands in time order (default: stand).
            #[serde(default)]
            pub commands: Vec<Spanned<CommandToml>>,
            /// Scheduled pushes.
            #[serde(default)]
            pub pushes: Vec<Spanned<PushToml>>,
            /// Sustained pulls.
            #[serde(default)]
            pub pulls: Vec<Spanned<PullToml>>,
            /// Seeded random single-frame pushes.
            pub random_pushes: Option<Spanned<RandomPushesToml>>,
            /// A rope to one of the world's boxes.
            pub rope: Option<Spanned<RopeToml>>,
            /// What the run must show for this character.
            #[serde(default)]
            pub expect: ExpectToml,
            /// The user's rig this character is written on (a `.glb`, `.gltf` or `.bvh` path,
            /// relative to the scenario file): read by the `footwork` command, which sizes the
            /// character from it; the simulation itself does not read it.
            pub model: Option<Spanned<String>>,
            /// A bone map (TOML) for `model`, relative to the scenario file.
            pub bone_map: Option<Spanned<String>>,
        }

        impl CharacterToml {
            /// The parameters this table gives, in the core's table order: the core's name,
            /// the value (a flag as 0 or 1) and its place in the text.
            pub fn given_params(&self) -> Vec<(&'static str, f64, std::ops::Range<usize>)> {
                let mut given = Vec::new();
                $(
                    if let Some(v) = &self.$name {
                        given.push((stringify!($name), character_toml!(@num $kind *v.get_ref()), v.span()));
                    }
                )*
                given
            }
        }
    };
    (@ty number) => { OptNum };
    (@ty flag) => { Option<Spanned<bool>> };
    (@num number $v:expr) => { $v };
    (@num flag $v:expr) => { if $v { 1.0 } else { 0.0 } };
}

footwork_core::character_param_table!(character_toml);

/// Leg model.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum LegToml {
    /// The paper's rigid impulse leg (Eq 2-5).
    Impulse {
        /// Restitution e, [0, 1] (default 0).
        restitution: OptNum,
        /// Eq 5 knee bias rate, 1/s (default 5).
        knee_bias_rate_per_s: OptNum,
    },
    /// The spring-damper leg (Eq 1).
    SpringDamper {
        /// Natural frequency on one leg, Hz (default 3).
        frequency_hz: OptNum,
        /// Damping ratio (default 0.3).
        damping_ratio: OptNum,
    },
}

/// `[characters.start]`: initial conditions.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartToml {
    /// Ground point under the CoM `[x, z]`, m (default origin).
    pub position_xz_m: Option<Xz>,
    /// Heading, rad (default 0 = +Z).
    pub heading_rad: OptNum,
    /// Leg length as a fraction of rest (bent knees below 1), default 1.
    pub leg_length_fraction: OptNum,
    /// Feet above the ground at start, m (above 0: in flight).
    pub drop_height_m: OptNum,
    /// CoM velocity `[x, y, z]`, m/s.
    pub velocity_mps: Option<Vec3>,
    /// Angular velocity `[x, y, z]`, rad/s.
    pub angular_velocity_rps: Option<Vec3>,
}

/// A `[[characters.commands]]` entry: from `at_s` on, exactly one of `stand`, `velocity`,
/// `path`, `face`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommandToml {
    /// Time the command starts, s (default 0).
    pub at_s: OptNum,
    /// Stand balanced: `stand = {}`.
    pub stand: Option<StandToml>,
    /// Walk at a velocity.
    pub velocity: Option<VelocityToml>,
    /// Follow waypoints.
    pub path: Option<PathToml>,
    /// Turn on the spot.
    pub face: Option<FaceToml>,
}

/// `stand = {}`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StandToml {}

/// `velocity = { velocity_mps = [x, y, z] }` (y ignored).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VelocityToml {
    /// Desired horizontal velocity, m/s.
    pub velocity_mps: Vec3,
}

/// `path = { waypoints_xz_m = [[x, z], ...], speed_mps, goal_radius_m }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathToml {
    /// Waypoints on the ground, m.
    pub waypoints_xz_m: Spanned<Vec<[f64; 2]>>,
    /// Cruise speed, m/s.
    pub speed_mps: Num,
    /// Goal radius around the last waypoint, m (default 0.3).
    pub goal_radius_m: OptNum,
}

/// `face = { heading_rad }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaceToml {
    /// Heading to turn to, rad.
    pub heading_rad: Num,
}

/// A scheduled push.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PushToml {
    /// Force `[x, y, z]`, N.
    pub force_n: Vec3,
    /// Start, s.
    pub start_s: Num,
    /// Duration, s.
    pub duration_s: Num,
    /// Point in the body frame from the CoM, m (default the CoM).
    pub point_body_m: Option<Vec3>,
}

/// A sustained pull at the CoM.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PullToml {
    /// Force `[x, y, z]`, N.
    pub force_n: Vec3,
    /// Start, s (default 0).
    pub start_s: OptNum,
    /// End, s (default for ever: `inf`).
    pub end_s: OptNum,
}

/// Seeded random single-frame pushes.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomPushesToml {
    /// Generator seed.
    pub seed: Spanned<i64>,
    /// First possible push, s.
    pub start_s: Num,
    /// Last possible push, s.
    pub end_s: Num,
    /// Shortest interval, s.
    pub min_interval_s: Num,
    /// Longest interval, s.
    pub max_interval_s: Num,
    /// Smallest force, N (applied for one step).
    pub min_force_n: Num,
    /// Largest force, N.
    pub max_force_n: Num,
}

/// A rope from the CoM to a box.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RopeToml {
    /// Index of the box in `world.boxes`.
    pub box_index: Spanned<i64>,
    /// Rest length, m.
    pub length_m: Num,
    /// Stiffness, N/m (default 2000).
    pub stiffness_n_per_m: OptNum,
    /// Damping, N s/m (default 200).
    pub damping_n_s_per_m: OptNum,
}

/// `[characters.expect]`: what the run must show. Every field is optional.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExpectToml {
    /// The character must not fall.
    pub must_not_fall: Option<bool>,
    /// The character must fall.
    pub must_fall: Option<bool>,
    /// The path's goal must be reached.
    pub reach_goal: Option<bool>,
    /// At least this many touchdowns.
    pub min_steps: Option<Spanned<i64>>,
    /// At most this many touchdowns.
    pub max_steps: Option<Spanned<i64>>,
    /// At least this many slips.
    pub min_slips: Option<Spanned<i64>>,
    /// At most this many slips.
    pub max_slips: Option<Spanned<i64>>,
    /// At least this net horizontal distance, m.
    pub min_distance_m: OptNum,
    /// At most this net horizontal distance, m.
    pub max_distance_m: OptNum,
    /// Speed statistics start after this time, s (default 2).
    pub settle_s: OptNum,
    /// Mean horizontal speed after `settle_s` within a tolerance.
    pub cruise_speed: Option<Spanned<SpeedToml>>,
    /// Standard deviation of the horizontal speed after `settle_s` at most this, m/s.
    pub max_speed_std_mps: OptNum,
    /// Standard deviation over the steps after `settle_s` of the mean speed of each step at
    /// most this, m/s (step-to-step speeding up and slowing down).
    pub max_step_speed_std_mps: OptNum,
    /// The step-to-step speed after `settle_s` varies less than that of the named character.
    pub steadier_than: Option<Spanned<String>>,
    /// Every push is recovered from within this time after it ends, s.
    pub max_recovery_s: OptNum,
    /// At the end, both legs at least this fraction of their rest length (knees straight).
    pub min_final_leg_length_fraction: OptNum,
    /// At most this peak leg force, body weights.
    pub max_peak_leg_force_body_weights: OptNum,
}

/// `cruise_speed = { target_mps, tolerance_mps }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedToml {
    /// Expected mean speed, m/s.
    pub target_mps: Num,
    /// Allowed deviation, m/s.
    pub tolerance_mps: Num,
}

/// Top-level `[expect]`: about the shared world.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldExpectToml {
    /// Some plank must move at least this far from rest, m (the bridge visibly gives).
    pub min_plank_displacement_m: OptNum,
    /// No plank may move farther than this from rest, m.
    pub max_plank_displacement_m: OptNum,
    /// Every box must travel at least this far, m.
    pub min_box_travel_m: OptNum,
}
