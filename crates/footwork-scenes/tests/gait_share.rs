//! `CharacterMetrics::gait_share`: the share of a run's steps in each gait follows the
//! commanded speeds (standing, then walking at 1 m/s, then running at 3 m/s once the command
//! governor's bounded acceleration has brought the speed to the walk-run transition).

use footwork_scenes::{parse, run, NoObserver};

const SCENARIO: &str = r#"
schema_version = 1
name = "stand_walk_run"
description = "Stand 0.5 s, walk at 1 m/s for 1 s, then command 3 m/s for 2.5 s."
duration_s = 4.0
dt_s = 0.01
output_stride = 10

[[characters]]
name = "a"
[[characters.commands]]
stand = {}
[[characters.commands]]
at_s = 0.5
velocity = { velocity_mps = [0.0, 0.0, 1.0] }
[[characters.commands]]
at_s = 1.5
velocity = { velocity_mps = [0.0, 0.0, 3.0] }

[[characters]]
name = "b"
start = { position_xz_m = [3.0, 0.0] }
[[characters.commands]]
stand = {}
"#;

#[test]
fn gait_shares_follow_the_commanded_speed_and_add_up_to_one() {
    let scenario = parse(SCENARIO, "stand_walk_run.toml").unwrap_or_else(|e| panic!("{e}"));
    let report = run(&scenario, &mut NoObserver).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.error, None);
    let a = report.characters[0].gait_share;
    // 400 steps: 50 standing; from 1.5 s the governed speed jumps to the free-change speed
    // (Froude 0.22) and rises at 0.1 g to the walk-run transition (Froude 0.5), 0.76 s for
    // the 1 m leg under 9.8 m/s^2, so it runs from 2.26 s: 176 steps walking, 174 running
    // (two steps either way at each switch).
    let g = footwork_core::GRAVITY_MPS2;
    let run_from_s = 1.5 + ((0.5 * g).sqrt() - (0.22 * g).sqrt()) / (0.1 * g);
    let step = 2.0 / 400.0 + 1e-12;
    assert!((a.standing - 0.125).abs() <= step, "{a:?}");
    assert!(
        (a.walking - (run_from_s - 0.5) / 4.0).abs() <= step,
        "{a:?} {run_from_s}"
    );
    assert!(
        (a.running - (4.0 - run_from_s) / 4.0).abs() <= step,
        "{a:?} {run_from_s}"
    );
    assert!(
        (a.standing + a.walking + a.running - 1.0).abs() < 1e-12,
        "{a:?}"
    );
    let b = report.characters[1].gait_share;
    assert_eq!((b.standing, b.walking, b.running), (1.0, 0.0, 0.0));
}
