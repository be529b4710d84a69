//! A run that keeps the time series of only some characters measures the same run.

use footwork_scenes::{builtin, run_scene, run_scene_tracing, NoObserver};

#[test]
fn tracing_fewer_characters_keeps_every_metric_and_expectation() {
    let scenario = builtin("push_stand").expect("push_stand is built in");
    let full = run_scene(scenario.build().unwrap(), &mut NoObserver);
    assert!(
        full.characters.len() >= 2,
        "push_stand has several characters"
    );
    let partial = run_scene_tracing(scenario.build().unwrap(), &mut NoObserver, 1);

    // The metrics, expectations and the traced character's series are the full run's.
    assert_eq!(partial.characters, full.characters);
    assert_eq!(partial.expectations, full.expectations);
    assert_eq!(partial.traces[0], full.traces[0]);
    assert!(!full.traces[1].time_s.is_empty());
    // The others keep no series, so memory does not grow with their frames.
    for t in &partial.traces[1..] {
        assert!(t.time_s.is_empty() && t.footprints.is_empty());
    }
}
