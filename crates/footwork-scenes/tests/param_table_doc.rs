//! The parameter table of `scenarios/README.md` is the core's parameter table: a parameter
//! added to the core (`footwork_core::character_param_table!`) must be added to the docs by
//! pasting the table this test prints.

#[test]
fn the_readme_parameter_table_is_the_cores() {
    let readme = include_str!("../scenarios/README.md");
    let table = footwork_core::params::params_markdown_table();
    assert!(
        readme.contains(&table),
        "scenarios/README.md's parameter table differs from the core's; replace it with:\n{table}"
    );
}
