//! Helpers shared by the CLI tests: a scratch directory per test and a runner of the built
//! `footwork` binary.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh, empty directory for one test (removed when dropped).
pub struct Scratch(pub PathBuf);

impl Scratch {
    /// Creates `<tmp>/footwork-cli-test-<test>-<pid>`, empty.
    pub fn new(test: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("footwork-cli-test-{test}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }

    /// A path inside the directory.
    pub fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    /// Writes a file inside the directory and returns its path.
    pub fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.path(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    /// Names in the scratch directory (to see that nothing was left behind).
    pub fn entries(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .collect();
        v.sort();
        v
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs `footwork` with `args` in `cwd`.
pub fn footwork(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_footwork"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the footwork binary runs")
}

/// A valid one-character scenario to break in one place.
pub const VALID: &str = r#"schema_version = 1
name = "probe"
duration_s = 1.0
dt_s = 0.01

[[characters]]
name = "walker"
mass_kg = 70.0
leg_rest_length_m = 1.0
friction_coefficient = 0.8
pull_bias_enabled = true
[characters.leg.impulse]
restitution = 0.0
knee_bias_rate_per_s = 5.0

[[characters.commands]]
path = { waypoints_xz_m = [[0.0, 1.0]], speed_mps = 1.0 }
"#;
