//! `CharacterMetrics::gait_share`: the share of a run's steps in each gait follows the
//! commanded speeds (standing, then walking at 1 m/s, then running at 3 m/s from the
//! command on: a command that asks for a run runs at once).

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
    // 400 steps: 50 standing, 100 walking; the command of 1.5 s asks for a run (Froude 0.92
    // for the 1 m leg, above the walk-run transition's 0.5), so it runs from 1.5 s, its
    // governed speed rising in the run (`Gait::for_command`): 250 running (two steps either
    // way at each switch).
    let run_from_s = 1.5;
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
