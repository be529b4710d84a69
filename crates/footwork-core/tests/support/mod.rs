//! Helpers shared by the integration tests. Each test file is its own crate and compiles
//! the whole module but calls only some of it, hence `dead_code` is allowed here.
#![allow(dead_code)]

pub mod gait_metrics;
pub mod scenes;
pub mod transitions;

/// The mean and the (population) standard deviation of `xs`.
pub fn mean_and_sd(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let m = xs.iter().sum::<f64>() / n;
    (
        m,
        (xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n).sqrt(),
    )
}
