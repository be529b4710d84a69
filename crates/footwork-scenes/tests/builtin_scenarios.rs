//! Every built-in scenario parses, runs to its end without diverging, and meets the
//! expectations it states. One test per scenario, named after it.

use footwork_scenes::{builtin, builtin_names, run, NoObserver};

fn runs_and_meets_its_expectations(name: &str) {
    let scenario = builtin(name).unwrap_or_else(|e| panic!("{e}"));
    let report = run(&scenario, &mut NoObserver).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.error, None, "{name}: the simulation stopped early");
    let failures: Vec<String> = report
        .failures()
        .map(|f| {
            format!(
                "{}{}: expected {}, got {}",
                f.character
                    .as_deref()
                    .map_or(String::new(), |c| format!("{c}: ")),
                f.name,
                f.expected,
                f.actual
            )
        })
        .collect();
    assert!(
        !report.expectations.is_empty(),
        "{name} states no expectation"
    );
    assert!(failures.is_empty(), "{name}:\n  {}", failures.join("\n  "));
}

macro_rules! builtin_tests {
    ($($name:ident),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                runs_and_meets_its_expectations(stringify!($name));
            }
        )*

        #[test]
        fn every_builtin_has_a_test() {
            let tested = [$(stringify!($name)),*];
            assert_eq!(builtin_names(), tested.to_vec());
        }
    };
}

builtin_tests!(
    stand,
    push_stand,
    walk_path,
    stairs,
    slope,
    terrain_path,
    bridge,
    pull_bias,
    drag_box,
    ice,
    bent_knee,
    leap_spin,
    walk_to_run,
    fall_and_get_up,
);
