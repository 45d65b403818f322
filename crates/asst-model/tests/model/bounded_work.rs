//! Bounded work per advance: an interval that spans more root-search cells than
//! `MAX_CELLS_PER_ADVANCE` is refused before any work, with the longest step that would do, and
//! leaves the tool as it was; one just inside the bound runs; the paper's 5 s in one call is far
//! inside it.

use crate::common::{constant_inputs, paper_params, table2_by_hand};
use asst_model::*;

#[test]
fn an_interval_past_the_cell_bound_is_refused_before_any_work() {
    let p = table2_by_hand();
    // Held loads below the activation torque (T_e = r_i 8e4 + 2e3 < T_a = 5.5e3 N m): no event,
    // so the whole interval is one scan of cells.
    let inputs = constant_inputs(0.0, std::f64::consts::PI, 8e4, 2e3);
    let mut tool = Tool::new(p, 0.0, inputs).unwrap();
    // The cell is 1/16 of the free period 2 pi / omega_n (no harmonic input).
    let cell = std::f64::consts::TAU / tool.derived().omega_n / 16.0;
    let longest = SolveError::longest_step(cell);
    assert!(longest > 1e4, "Table 2 allows steps of {longest} s");
    let before = tool.memory();
    match tool.advance_to(1.01 * longest) {
        Err(e @ SolveError::StepTooLong { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("use steps of at most"), "{msg}");
        }
        other => panic!("expected StepTooLong, got {other:?}"),
    }
    assert_eq!(tool.memory(), before, "a refused advance changes nothing");
    tool.advance_to(0.99 * longest).unwrap();
    assert_eq!(tool.time(), 0.99 * longest);
    assert_eq!(tool.state(), ToolState::NonActivated);
}

#[test]
fn the_paper_scenario_in_one_call_is_inside_the_bound() {
    for name in ["figure7", "figure9"] {
        let loading = HarmonicLoading::paper();
        let mut tool = Tool::new(paper_params(name), 0.0, loading.inputs_at(0.0)).unwrap();
        tool.advance_to(5.0).unwrap();
        assert!(tool.counts().activations >= 1, "{name}");
    }
}
