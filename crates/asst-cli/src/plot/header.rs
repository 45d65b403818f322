//! The line of a plot's header that says the parameters beyond the paper and what their values
//! mean, for every plot of a run.

/// The header's line of the parameters beyond the paper, each with what its value means.
pub fn beyond_the_paper(p: &asst_model::Params) -> String {
    let friction = if p.friction_model == 1.0 {
        "1 (power screw)"
    } else {
        "0 (the paper's r_i)"
    };
    let stroke = if p.stroke == 0.0 {
        "0 (unlimited)".to_string()
    } else {
        format!("{} m", p.stroke)
    };
    let inertia = |v: f64, unit: &str| {
        if v == 0.0 {
            "0 (imposed top)".to_string()
        } else {
            format!("{v} {unit}")
        }
    };
    format!(
        "beyond the paper: friction_model = {friction}, stroke = {stroke}, e_stroke = {}, e_return = {}, energy = {}, \
         I_t = {}, M_t = {}",
        p.e_stroke,
        p.e_return,
        if p.energy == 1.0 { "1 (tallies on)" } else { "0" },
        inertia(p.I_t, "kg m²"),
        inertia(p.M_t, "kg")
    )
}
