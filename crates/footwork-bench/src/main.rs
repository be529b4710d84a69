//! `footwork-bench`: the benchmark report of [`footwork_bench::run`] as a standalone binary
//! (the CLI wires the same function as `footwork bench`).
//!
//! Usage: `footwork-bench [--characters N] [--seconds S] [--threads T] [--quick] [--json]`

use std::process::ExitCode;

use footwork_bench::{run, BenchOptions};

fn usage() -> &'static str {
    "usage: footwork-bench [--characters N] [--seconds S] [--threads T] [--planks A,B,..] [--quick] [--json]"
}

fn parse(args: &[String]) -> Result<(BenchOptions, bool), String> {
    let mut opts = BenchOptions::default();
    let mut json = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{name} needs a value"))
        };
        match a.as_str() {
            "--characters" => {
                opts.characters = value(a)?
                    .parse()
                    .map_err(|e| format!("--characters: {e}"))?
            }
            "--seconds" => {
                let s: f64 = value(a)?.parse().map_err(|e| format!("--seconds: {e}"))?;
                if !(s.is_finite() && s > 0.0 && s <= 600.0) {
                    return Err("--seconds must be in (0, 600]".into());
                }
                opts.seconds_per_figure = s;
            }
            "--threads" => {
                let t: usize = value(a)?.parse().map_err(|e| format!("--threads: {e}"))?;
                if t == 0 {
                    return Err("--threads must be at least 1".into());
                }
                opts.threads = Some(t);
            }
            "--planks" => {
                opts.bridge_planks = value(a)?
                    .split(',')
                    .map(|p| {
                        p.trim()
                            .parse::<usize>()
                            .map_err(|e| format!("--planks: {e}"))
                    })
                    .collect::<Result<_, _>>()?;
                if opts.bridge_planks.contains(&0) {
                    return Err("--planks: plank counts must be at least 1".into());
                }
            }
            "--quick" => {
                let q = BenchOptions::quick();
                opts.characters = q.characters;
                opts.seconds_per_figure = q.seconds_per_figure;
                opts.bridge_planks = q.bridge_planks;
            }
            "--json" => json = true,
            "-h" | "--help" => return Err(String::new()),
            other => return Err(format!("unknown argument {other}")),
        }
    }
    if opts.characters == 0 {
        return Err("--characters must be at least 1".into());
    }
    Ok((opts, json))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match parse(&args) {
        Ok((opts, json)) => {
            let report = run(&opts);
            if json {
                println!("{}", report.to_json());
            } else {
                print!("{report}");
            }
            ExitCode::SUCCESS
        }
        Err(e) if e.is_empty() => {
            println!("{}", usage());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}\n{}", usage());
            ExitCode::from(2)
        }
    }
}
