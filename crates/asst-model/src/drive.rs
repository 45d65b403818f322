//! The driving loop that every user of the model shares: the command line (`asst run`), the
//! tests' helpers and the benches. Outputs every `dt`, the time kept as `i * dt` (never
//! accumulated): `advance_to(t)`, then the inputs re-anchored at t with `loading.inputs_at(t)`,
//! without impulse. For a loading known in closed form (the paper's: constant plus harmonic,
//! exact at any anchor) the re-anchoring changes nothing but rounding.

use crate::inputs::Loading;
use crate::tool::{SolveError, Tool};

/// Steps `tool` to t = i dt for i = 1..=n under `loading`, calling `visit` after each step with
/// the tool at t and its new inputs. The tool starts wherever it is (usually at rest at t = 0,
/// made with `Tool::new(params, 0.0, loading.inputs_at(0.0))`).
#[inline]
pub fn drive<L: Loading + ?Sized>(
    tool: &mut Tool,
    loading: &L,
    dt: f64,
    n: u64,
    mut visit: impl FnMut(&mut Tool),
) -> Result<(), SolveError> {
    for i in 1..=n {
        let t = i as f64 * dt;
        tool.advance_to(t)?;
        tool.set_inputs(loading.inputs_at(t), false)?;
        visit(tool);
    }
    Ok(())
}
