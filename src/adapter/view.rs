//! What reads show of the ASST's held tool: the values of the output table, computed once per
//! state of the tool (a read is an index into them), and the step's check of them.

use crate::table::{INT_OUTPUTS, Means, REAL_OUTPUTS};
use asst_model::{Outputs, Tool};

/// What reads show of the readable tool: the values of the output table, and what the step and
/// the end of initialization check or keep of its outputs.
#[derive(Clone, Debug)]
pub(super) struct View {
    pub(super) reals: [f64; REAL_OUTPUTS.len()],
    pub(super) ints: [i32; INT_OUTPUTS.len()],
    /// T_top and F_top averaged over the last step (or at the start, before the first step), and
    /// the stops' and the slopes' shares of them.
    pub(super) means: Means,
    /// T_top and F_top now.
    pub(super) loads: [f64; 2],
    /// The model's rates of T_top and F_top, checked with the table's values.
    pub(super) rates: [f64; 2],
}

impl Default for View {
    fn default() -> Self {
        Self {
            reals: [0.0; REAL_OUTPUTS.len()],
            ints: [0; INT_OUTPUTS.len()],
            means: [0.0; 6],
            loads: [0.0; 2],
            rates: [0.0; 2],
        }
    }
}

impl View {
    /// Becomes the view of `tool`, in place, with the means over the last step that `means`
    /// gives from its outputs (`None` before the first step: the loads at the start).
    pub(super) fn show(&mut self, tool: &Tool, means: impl FnOnce(&Outputs) -> Option<Means>) {
        let out = &tool.outputs();
        self.loads = [out.T_top, out.F_top];
        self.rates = [out.T_top_rate, out.F_top_rate];
        self.means = means(out).unwrap_or(super::at_start(self.loads));
        for (r, value) in REAL_OUTPUTS.iter().zip(&mut self.reals) {
            *value = (r.get)(out, &self.means);
        }
        let counts = tool.counts();
        for (r, value) in INT_OUTPUTS.iter().zip(&mut self.ints) {
            *value = i32::try_from((r.get)(out.state, &counts)).unwrap_or(i32::MAX);
        }
    }

    /// The first value of the table or of the rates of T_top and F_top that is not finite, with
    /// its name and a prime for a rate.
    pub(super) fn not_finite(&self) -> Option<(&'static str, &'static str, f64)> {
        let rates = self.rates;
        // v - v is 0 for a finite v and NaN otherwise: one sum tests them all.
        #[allow(clippy::eq_op)]
        let sum: f64 = self.reals.iter().chain(&rates).map(|v| v - v).sum();
        if sum == 0.0 {
            return None;
        }
        let values = REAL_OUTPUTS.iter().zip(self.reals).map(|(r, v)| (r.var.name, "", v));
        values
            .chain([("T_top", "'", rates[0]), ("F_top", "'", rates[1])])
            .find(|(_, _, v)| !v.is_finite())
    }
}
