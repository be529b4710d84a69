//! `CharacterMetrics::gait_share`: the share of a run's steps in each gait follows the
//! commanded speeds (standing, then walking at 1 m/s, then running at 3 m/s).

use footwork_scenes::{parse, run, NoObserver};

const SCENARIO: &str = r#"
schema_version = 1
name = "stand_walk_run"
description = "Stand 0.5 s, walk at 1 m/s for 1 s, then command 3 m/s for 0.5 s."
duration_s = 2.0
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
    // 200 steps: 50 standing, 100 walking, 50 running (one step either way at each switch).
    let step = 1.0 / 200.0 + 1e-12;
    assert!((a.standing - 0.25).abs() <= step, "{a:?}");
    assert!((a.walking - 0.5).abs() <= step, "{a:?}");
    assert!((a.running - 0.25).abs() <= step, "{a:?}");
    assert!(
        (a.standing + a.walking + a.running - 1.0).abs() < 1e-12,
        "{a:?}"
    );
    let b = report.characters[1].gait_share;
    assert_eq!((b.standing, b.walking, b.running), (1.0, 0.0, 0.0));
}
