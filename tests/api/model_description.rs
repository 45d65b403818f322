//! The committed modelDescription/modelDescription.xml is the one build.rs generates from the
//! variable table. Regenerate it with `UPDATE_MODEL_DESCRIPTION=1 cargo test --test api model_description`.

use asst::{GUID, VARIABLES};
use fmi2::variables::{Causality, check_table};

const COMMITTED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/modelDescription.xml");

#[test]
fn committed_copy_is_current() {
    let generated = asst::MODEL_DESCRIPTION;
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some() {
        std::fs::write(COMMITTED, generated).expect("write the committed copy");
    }
    let committed = std::fs::read_to_string(COMMITTED).unwrap_or_default();
    assert!(
        committed == generated,
        "{COMMITTED} is stale: run `UPDATE_MODEL_DESCRIPTION=1 cargo test --test api model_description` and commit it"
    );
}

#[test]
fn table_keeps_the_fmi_rules_and_the_agreed_names() {
    check_table(&VARIABLES).unwrap();
    let names = |c: Causality| -> Vec<&str> { VARIABLES.iter().filter(|v| v.causality == c).map(|v| v.name).collect() };
    assert_eq!(
        names(Causality::Input),
        [
            "Phi_t",
            "U_t",
            "W_b",
            "T_b",
            "dW_b_dPhi",
            "dW_b_domega",
            "dW_b_dU",
            "dW_b_dv",
            "dT_b_dPhi",
            "dT_b_domega",
            "dT_b_dU",
            "dT_b_dv",
            "Phi_b_rock",
            "omega_b_rock",
            "U_b_rock",
            "v_b_rock"
        ]
    );
    assert_eq!(
        names(Causality::Output),
        [
            "Phi_b",
            "U_b",
            "omega_b",
            "v_b",
            "dPhi",
            "dU",
            "T_e",
            "T_i",
            "T_top",
            "F_top",
            "T_top_mean",
            "F_top_mean",
            "T_top0",
            "F_top0",
            "J_tt",
            "J_tu",
            "J_ut",
            "J_uu",
            "W_top",
            "W_bit",
            "W_g",
            "dE_stored",
            "D_friction",
            "D_damper",
            "D_impact",
            "T_stops_mean",
            "F_stops_mean",
            "C_tt",
            "C_tu",
            "C_ut",
            "C_uu",
            "K_tt",
            "K_tu",
            "K_ut",
            "K_uu",
            "T_slopes_mean",
            "F_slopes_mean",
            "Phi_top",
            "omega_top",
            "U_top",
            "v_top",
            "state",
            "n_activations",
            "n_turns",
            "n_returns",
            "n_sticks",
            "n_stroke_ends",
            "n_bounces",
            "n_flanks"
        ]
    );
    assert_eq!(
        names(Causality::Parameter),
        [
            "M_b",
            "I_b",
            "K_b",
            "D_b",
            "theta",
            "P",
            "r_s",
            "mu",
            "g",
            "friction_model",
            "stroke",
            "e_stroke",
            "e_return",
            "energy",
            "omega_t_start",
            "v_t_start",
            "I_t",
            "M_t"
        ]
    );
    assert_eq!(
        names(Causality::CalculatedParameter),
        ["alpha", "r_i", "M_eq", "T_a", "r_c", "r_e"]
    );
    // The parameters start at Table 2 of the paper.
    let p = asst_model::Params::table2();
    for name in asst_model::Params::NAMES {
        let v = VARIABLES.iter().find(|v| v.name == name).unwrap();
        assert_eq!(v.start, p.get(name), "{name}");
    }
}

#[test]
fn guid_is_in_the_xml_and_follows_the_table() {
    assert!(asst::MODEL_DESCRIPTION.contains(&format!("guid=\"{GUID}\"")));
    // The GUID is a hash of the description: changing one description changes it.
    let mut info = asst::MODEL_INFO;
    let mut vars = VARIABLES;
    vars[0].description = "changed";
    let leaked: &'static [_] = Box::leak(Box::new(vars));
    info.variables = leaked;
    assert_ne!(fmi2::xml::guid(&info), GUID);
    assert_eq!(fmi2::xml::guid(&asst::MODEL_INFO), GUID);
}
