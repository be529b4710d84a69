//! `footwork`: run the stepping scenarios and write what they show.
//!
//! - `footwork list`: the built-in scenarios.
//! - `footwork run NAME|FILE [--out DIR]`: one scenario into DIR (summary.json, trajectory.csv,
//!   animation.glb, report.html, plots/; with `--bvh` one BVH per animated character).
//! - `footwork demo [--out DIR] [--character FILE [--bone-map FILE]]`: every built-in into
//!   DIR with an index.html (on the user's character, as `run --character`).
//! - `footwork sweep [--out DIR]`: push magnitudes x directions, standing and walking, on all
//!   cores; the largest impulse recovered per direction as a table and a polar plot.
//! - `footwork bench [--quick] [--json]`: the cost of a character step (footwork-bench).
//!
//! A thin front end: the commands live in the `footwork_cli` library (exit codes there).

#![warn(missing_docs)]

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use footwork_cli::{sweep, CliError};

/// Real-time physics-based biped stepping (Kenwright's impulse inverted pendulum).
#[derive(Debug, Parser)]
#[command(name = "footwork", version, about)]
struct Cli {
    #[command(subcommand)]
    command: CommandLine,
}

#[derive(Debug, Subcommand)]
enum CommandLine {
    /// List the built-in scenarios.
    List,
    /// Run one scenario (a built-in name or a TOML file) and write its outputs.
    Run {
        /// Built-in scenario name or path to a scenario TOML file.
        scenario: String,
        /// Output directory (default: out/NAME).
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        character: CharacterArgs,
        #[command(flatten)]
        export: ExportArgs,
    },
    /// Run every built-in scenario into one directory with an index.html.
    Demo {
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        #[command(flatten)]
        character: CharacterArgs,
        #[command(flatten)]
        export: ExportArgs,
    },
    /// Sweep push impulses x directions from standing and from walking.
    Sweep(sweep::SweepArgs),
    /// Measure the cost of a character step (footwork-bench's report).
    Bench(BenchArgs),
}

/// The user's own character of `footwork run` and `footwork demo`.
#[derive(Debug, Clone, clap::Args)]
struct CharacterArgs {
    /// Your own character: a skinned glTF (.glb, or .gltf with embedded buffers) or a
    /// BVH skeleton. The characters are sized from it, and the animated ones are also
    /// written on it (character.glb with one animation per character, and
    /// character-NAME.bvh).
    #[arg(long)]
    character: Option<PathBuf>,
    /// A bone map (TOML, a [bones] table of footwork joint = "rig bone") for a rig whose
    /// bone names no convention finds.
    #[arg(long, requires = "character")]
    bone_map: Option<PathBuf>,
}

impl CharacterArgs {
    /// `options` with the rig (if any) read, mapped and measured: before any run, so a bad
    /// one writes nothing.
    fn apply(
        &self,
        mut options: footwork_cli::RunOptions,
    ) -> Result<footwork_cli::RunOptions, CliError> {
        if let Some(path) = &self.character {
            let rig =
                footwork_output::character::CharacterRig::load(path, self.bone_map.as_deref())?;
            let m = rig.retargeter.measure();
            footwork_cli::say!(
                "character {}: {} bones ({}), leg rest length {:.3} m, hip half width {:.3} m, foot {:.3} m",
                path.display(),
                rig.retargeter.rig().bone_count(),
                rig.convention_name(),
                m.leg_rest_length_m(),
                m.hip_half_width_m(),
                m.foot_length_m()
            );
            options.character = Some(std::sync::Arc::new(rig));
        }
        Ok(options)
    }
}

/// Options of the animation files of `footwork run` and `footwork demo`.
#[derive(Debug, Clone, clap::Args)]
struct ExportArgs {
    /// Frame rate of animation.glb and the BVH files, resampled from the simulation
    /// (rotations by slerp, positions linearly), frames per second, in (0, 1000].
    #[arg(long, default_value_t = footwork_cli::DEFAULT_FPS)]
    fps: f64,
    /// Number of characters (the first ones) animated in animation.glb (and written as BVH
    /// with --bvh); every character is in trajectory.csv and summary.json either way.
    #[arg(long, default_value_t = footwork_cli::DEFAULT_ANIMATE)]
    animate: usize,
    /// Also write one BVH per animated character (animation-NAME.bvh).
    #[arg(long)]
    bvh: bool,
    /// Length unit of the BVH files.
    #[arg(long, value_enum, default_value_t = BvhUnits::M)]
    bvh_units: BvhUnits,
    /// Rest pose of the exported skeletons: arms straight out (what retargeting tools
    /// expect) or the skeleton's own, arms down.
    #[arg(long, value_enum, default_value_t = RestPoseArg::TPose)]
    rest_pose: RestPoseArg,
}

/// `--bvh-units`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum BvhUnits {
    /// Metres.
    M,
    /// Centimetres.
    Cm,
}

/// `--rest-pose`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum RestPoseArg {
    /// Arms out to the sides.
    TPose,
    /// The skeleton's own rest pose (arms down).
    AsIs,
}

impl ExportArgs {
    /// The run options these arguments choose, with a progress bar.
    fn run_options(&self) -> footwork_cli::RunOptions {
        let mut options = footwork_cli::RunOptions::default();
        options.progress = true;
        options.export = footwork_cli::ExportSettings {
            fps: self.fps,
            animate: self.animate,
            bvh: self.bvh,
            bvh_units: match self.bvh_units {
                BvhUnits::M => footwork_anim::LengthUnit::Metres,
                BvhUnits::Cm => footwork_anim::LengthUnit::Centimetres,
            },
            rest_pose: match self.rest_pose {
                RestPoseArg::TPose => footwork_anim::RestPose::TPose,
                RestPoseArg::AsIs => footwork_anim::RestPose::AsIs,
            },
        };
        options
    }
}

/// Options of `footwork bench` (see `footwork_bench::BenchOptions`).
#[derive(Debug, Clone, clap::Args)]
struct BenchArgs {
    /// Crowd size of the throughput figures.
    #[arg(long)]
    characters: Option<usize>,
    /// Wall-clock seconds spent timing each figure, in (0, 600].
    #[arg(long)]
    seconds: Option<f64>,
    /// Threads of the "all cores" figures (default: every core).
    #[arg(long)]
    threads: Option<usize>,
    /// Plank counts of the bridge figures, comma-separated.
    #[arg(long, value_delimiter = ',')]
    planks: Option<Vec<usize>>,
    /// A fast, small configuration (smoke runs).
    #[arg(long)]
    quick: bool,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

fn bench(a: &BenchArgs) -> Result<(), CliError> {
    let mut opts = if a.quick {
        footwork_bench::BenchOptions::quick()
    } else {
        footwork_bench::BenchOptions::default()
    };
    if let Some(n) = a.characters {
        if n == 0 {
            return Err(CliError::usage("--characters = 0: allowed at least 1"));
        }
        opts.characters = n;
    }
    if let Some(s) = a.seconds {
        if !(s.is_finite() && s > 0.0 && s <= 600.0) {
            return Err(CliError::usage(format!(
                "--seconds = {s}: allowed in (0, 600]"
            )));
        }
        opts.seconds_per_figure = s;
    }
    if let Some(t) = a.threads {
        if t == 0 {
            return Err(CliError::usage("--threads = 0: allowed at least 1"));
        }
        opts.threads = Some(t);
    }
    if let Some(p) = &a.planks {
        if p.is_empty() || p.contains(&0) {
            return Err(CliError::usage(
                "--planks: allowed plank counts of at least 1",
            ));
        }
        opts.bridge_planks = p.clone();
    }
    let report = footwork_bench::run(&opts);
    if a.json {
        footwork_cli::say!("{}", report.to_json());
    } else {
        footwork_cli::say!("{report}");
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version are not errors.
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        CommandLine::List => footwork_cli::list(),
        CommandLine::Run {
            scenario,
            out,
            character,
            export,
        } => character
            .apply(export.run_options())
            .and_then(|options| footwork_cli::run_command(&scenario, out, &options)),
        CommandLine::Demo {
            out,
            character,
            export,
        } => character
            .apply(export.run_options())
            .and_then(|options| footwork_cli::demo(&out, &options)),
        CommandLine::Sweep(args) => footwork_cli::sweep::sweep(&args),
        CommandLine::Bench(args) => bench(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
