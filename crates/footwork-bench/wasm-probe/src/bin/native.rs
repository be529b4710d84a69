//! The native side of the WASM comparison: the probe's functions timed the same way as
//! `bench/wasm_probe.mjs` times them in node. Prints one JSON line.
//!
//! Usage: `native N STEPS ROUNDS`

use std::time::Instant;

use footwork_wasm_probe::{probe_digest, probe_fallen, probe_init, probe_step};

fn main() {
    let args: Vec<u32> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("numbers: N STEPS ROUNDS"))
        .collect();
    let (n, steps, rounds) = (args[0], args[1], args[2]);
    let mut ns = Vec::new();
    let mut digest = 0;
    let mut fallen = 0;
    for _ in 0..rounds {
        probe_init(n);
        let t = Instant::now();
        assert_eq!(probe_step(steps), 1, "step failed");
        ns.push(t.elapsed().as_nanos() as f64 / (f64::from(steps) * f64::from(n)));
        digest = probe_digest();
        fallen = fallen.max(probe_fallen());
    }
    ns.sort_by(f64::total_cmp);
    println!(
        "{{\"side\":\"native\",\"characters\":{n},\"steps\":{steps},\"best_ns_per_char_step\":{},\"median_ns_per_char_step\":{},\"digest\":\"{digest:016x}\",\"fallen\":{fallen}}}",
        ns[0],
        ns[ns.len() / 2]
    );
}
