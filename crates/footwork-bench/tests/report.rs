//! The `footwork bench` report runs end to end, its benchmark characters really walk (a
//! fallen character is cheap to step and would make a figure too good), and its JSON and
//! table name every figure. No timing is asserted.

use footwork_bench::{
    run, scenes, BenchOptions, FIG_CORE_IMPULSE, FIG_CORE_POINT_MASS, FIG_CORE_SPRING,
    FIG_POSE_IMPULSE,
};

#[test]
fn quick_report_has_every_figure_and_nobody_falls() {
    let opts = BenchOptions {
        characters: 70,
        seconds_per_figure: 0.02,
        threads: Some(2),
        bridge_planks: vec![10, 30],
    };
    let report = run(&opts);
    for name in [
        FIG_CORE_IMPULSE,
        FIG_CORE_SPRING,
        FIG_POSE_IMPULSE,
        FIG_CORE_POINT_MASS,
    ] {
        for threads in [1, 2] {
            let f = report.figure(name, threads).expect("figure measured");
            assert!(f.world_steps > 0 && f.elapsed_s > 0.0);
            assert!(f.ns_per_character_step().is_finite());
        }
    }
    assert_eq!(report.bridge.len(), 2);
    for f in report.figures.iter().chain(&report.bridge) {
        assert_eq!(
            f.fallen, 0,
            "{} ({} characters): a walker fell",
            f.name, f.characters
        );
    }
    let table = report.to_string();
    assert!(table.contains(FIG_POSE_IMPULSE) && table.contains("30 planks"));
    let json = report.to_json();
    assert!(json.starts_with("{\"machine\":") && json.contains("\"fallen\":0"));
}

#[test]
fn benchmark_walkers_keep_walking_for_a_whole_stretch() {
    // Every timed stretch is RESTART_EVERY_STEPS steps from the warmed-up snapshot.
    let mut w = scenes::warmed_up(scenes::walking_crowd(9, scenes::Legs::Impulse));
    let z0: Vec<f64> = w.characters().iter().map(|c| c.state.body.pos.z).collect();
    w.step_n(footwork_bench::RESTART_EVERY_STEPS).unwrap();
    let secs = footwork_bench::RESTART_EVERY_STEPS as f64 * w.dt_s();
    for (c, z0) in w.characters().iter().zip(z0) {
        assert!(!c.fallen());
        let speed = (c.state.body.pos.z - z0) / secs;
        assert!(
            speed > 0.8 * scenes::WALK_SPEED_MPS,
            "mean speed {speed} m/s"
        );
    }
    let mut b = scenes::bridge_walk(10);
    b.step_n(scenes::BRIDGE_TIMED_STEPS).unwrap();
    let c = b.character(0).unwrap();
    assert!(!c.fallen());
    assert!(
        c.state
            .feet
            .iter()
            .any(|f| matches!(f.support, footwork_core::SupportBody::Plank(_))),
        "the crosser is on the planks at the end of the timed stretch"
    );
}
