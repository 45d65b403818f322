//! The scenarios of Section 4: the paper's loading (Section 4.1) with Table 2 and one parameter
//! changed at a time (Sections 4.2 and 4.3).

use crate::inputs::HarmonicLoading;
use crate::params::Params;

/// A named scenario of Section 4.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    pub name: &'static str,
    pub description: &'static str,
    pub params: Params,
    pub loading: HarmonicLoading,
    /// End time \[s\]; the paper shows 0 to 5 s.
    pub t_end: f64,
}

const fn with(name: &'static str, description: &'static str, params: Params) -> Scenario {
    Scenario {
        name,
        description,
        params,
        loading: HarmonicLoading::paper(),
        t_end: 5.0,
    }
}

const fn table2_with_p(p: f64) -> Params {
    let mut params = Params::table2();
    params.P = p;
    params
}

const fn table2_with_k_b(k_b: f64) -> Params {
    let mut params = Params::table2();
    params.K_b = k_b;
    params
}

/// Figure 7, Figure 8 (a, b, c) and Figure 9.
pub const SCENARIOS: [Scenario; 5] = [
    with(
        "figure7",
        "Typical periodic response: Table 2 (Section 4.1)",
        Params::table2(),
    ),
    with("figure8a", "Pre-load P = 0.5e5 N (Section 4.2)", table2_with_p(0.5e5)),
    with(
        "figure8b",
        "Pre-load P = 1e5 N, the benchmark (Section 4.2)",
        table2_with_p(1e5),
    ),
    with("figure8c", "Pre-load P = 1.25e5 N (Section 4.2)", table2_with_p(1.25e5)),
    with(
        "figure9",
        "Spring stiffness K_b = 9.5e6 N/m (Section 4.3)",
        table2_with_k_b(9.5e6),
    ),
];

/// The scenario of that name.
pub fn scenario(name: &str) -> Option<Scenario> {
    SCENARIOS.iter().copied().find(|s| s.name == name)
}
