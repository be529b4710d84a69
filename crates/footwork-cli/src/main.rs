//! `footwork`: run the stepping scenarios and write what they show.
//!
//! - `footwork list`: the built-in scenarios.
//! - `footwork run NAME|FILE [--out DIR]`: one scenario into DIR (summary.json, trajectory.csv,
//!   animation.bvh, animation.glb, report.html, plots/).
//! - `footwork demo [--out DIR]`: every built-in into DIR with an index.html.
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
    },
    /// Run every built-in scenario into one directory with an index.html.
    Demo {
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Sweep push impulses x directions from standing and from walking.
    Sweep(sweep::SweepArgs),
    /// Measure the cost of a character step (footwork-bench's report).
    Bench(BenchArgs),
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
        println!("{}", report.to_json());
    } else {
        println!("{report}");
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
        CommandLine::Run { scenario, out } => footwork_cli::run_command(&scenario, out),
        CommandLine::Demo { out } => footwork_cli::demo(&out),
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
