//! No value reference of BitRock ever moves and none is reused: a user's stored references, saved FMU
//! states and SSP bindings keep their meaning. tests/value_references.txt holds every released one
//! (`fmi2::variables::check_released`); a new variable is added to it with
//! `UPDATE_VALUE_REFERENCES=1 cargo test -p bitrock --test fmu value_references`, which only ever appends.

#[test]
fn every_released_value_reference_keeps_its_variable() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/value_references.txt");
    let list = std::fs::read_to_string(path).unwrap();
    let new = fmi2::variables::check_released(&list, &bitrock::VARIABLES).unwrap_or_else(|e| panic!("{path}: {e}"));
    if new.is_empty() {
        return;
    }
    assert!(
        std::env::var_os("UPDATE_VALUE_REFERENCES").is_some(),
        "new variables {new:?}: add them with UPDATE_VALUE_REFERENCES=1 cargo test -p bitrock --test fmu value_references"
    );
    let lines: String = new.iter().map(|(vr, name)| format!("{vr} {name}\n")).collect();
    std::fs::write(path, list + &lines).unwrap();
}

#[test]
fn the_variables_page_is_the_table() {
    let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/variables/BitRock.md"));
    let text = fmi2::docs::variables_markdown(&bitrock::MODEL_INFO);
    fmi2::docs::check_generated(path, &text, "UPDATE_DOCS").unwrap();
}
