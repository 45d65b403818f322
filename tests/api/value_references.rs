//! No value reference of the ASST ever moves and none is reused: a user's stored references,
//! saved FMU states and SSP bindings keep their meaning. tests/value_references/ASST.txt holds
//! every released one (`fmi2::variables::check_released`); a new variable is added to it with
//! `UPDATE_VALUE_REFERENCES=1 cargo test --test api value_references`, which only ever appends.

#[test]
fn every_released_value_reference_keeps_its_variable() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/value_references/ASST.txt");
    let list = std::fs::read_to_string(path).unwrap();
    let new = fmi2::variables::check_released(&list, &asst::VARIABLES).unwrap_or_else(|e| panic!("{path}: {e}"));
    if new.is_empty() {
        return;
    }
    assert!(
        std::env::var_os("UPDATE_VALUE_REFERENCES").is_some(),
        "new variables {new:?}: add them with UPDATE_VALUE_REFERENCES=1 cargo test --test api value_references"
    );
    let lines: String = new.iter().map(|(vr, name)| format!("{vr} {name}\n")).collect();
    std::fs::write(path, list + &lines).unwrap();
}

#[test]
fn a_moved_or_dropped_reference_is_refused() {
    let vars = &asst::VARIABLES;
    assert!(fmi2::variables::check_released("114 omega_t_start\n", vars).is_ok());
    let moved = fmi2::variables::check_released("109 omega_t_start\n", vars).unwrap_err();
    assert!(moved.contains("was omega_t_start, now it is friction_model"), "{moved}");
    let gone = fmi2::variables::check_released("999 old\n", vars).unwrap_err();
    assert!(gone.contains("999 (old) is gone"), "{gone}");
}

#[test]
fn the_variables_page_is_the_table() {
    let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/variables/ASST.md"));
    let text = fmi2::docs::variables_markdown(&asst::MODEL_INFO);
    fmi2::docs::check_generated(path, &text, "UPDATE_DOCS").unwrap();
}
