//! The rules a variable table must keep: those of FMI 2.0 (sorted unique references, start values
//! where required, dependencies on knowns), and that no released value reference ever moves.

use super::{Causality, Initial, Variable, find_by_name};

/// Checks the rules of FMI 2.0 that a table must keep (sorted unique vrs, start where required,
/// dependencies that name knowns). Returns the first violation.
pub fn check_table(vars: &[Variable]) -> Result<(), String> {
    for w in vars.windows(2) {
        if w[0].vr >= w[1].vr {
            return Err(format!("value references not strictly increasing at {}", w[1].name));
        }
    }
    for v in vars {
        if vars.iter().filter(|o| o.name == v.name).count() != 1 {
            return Err(format!("duplicate name {}", v.name));
        }
        let needs_start =
            v.causality == Causality::Input || matches!(v.initial, Some(Initial::Exact | Initial::Approx));
        if needs_start != v.start.is_some() {
            return Err(format!(
                "{}: start value present = {}, required = {needs_start}",
                v.name,
                v.start.is_some()
            ));
        }
        if v.causality == Causality::Input && v.initial.is_some() {
            return Err(format!("{}: an input has no initial attribute", v.name));
        }
        if let (Some(s), Some(lo)) = (v.start, v.min)
            && s < lo
        {
            return Err(format!("{}: start below min", v.name));
        }
        if let (Some(s), Some(hi)) = (v.start, v.max)
            && s > hi
        {
            return Err(format!("{}: start above max", v.name));
        }
        for d in v.output_deps {
            match find_by_name(vars, d) {
                Some(i) if vars[i].causality == Causality::Input => {}
                _ => return Err(format!("{}: output dependency {d} is not an input", v.name)),
            }
        }
        for d in v.initial_deps {
            match find_by_name(vars, d) {
                Some(i) if vars[i].is_initial_known() => {}
                _ => {
                    return Err(format!(
                        "{}: initial dependency {d} is not a known of initialization",
                        v.name
                    ));
                }
            }
        }
        if v.causality != Causality::Output && !v.output_deps.is_empty() {
            return Err(format!("{}: only outputs have output dependencies", v.name));
        }
        if !v.is_initial_unknown() && !v.initial_deps.is_empty() {
            return Err(format!("{}: only initial unknowns have initial dependencies", v.name));
        }
    }
    Ok(())
}

/// Checks a table against the list of its released value references (`VR NAME` lines): every one
/// must still be there with its name, and no released name may have moved. Returns the table's
/// variables that the list does not hold yet (to be appended when released), or the first
/// violation. A released value reference is never moved or reused, so that stored references,
/// saved FMU states and SSP bindings keep their meaning.
pub fn check_released(list: &str, vars: &[Variable]) -> Result<Vec<(u32, &'static str)>, String> {
    let mut released: Vec<(u32, &str)> = Vec::new();
    for line in list.lines().filter(|l| !l.trim().is_empty()) {
        let entry = line
            .split_once(' ')
            .and_then(|(vr, name)| Some((vr.trim().parse::<u32>().ok()?, name.trim())));
        let Some(entry) = entry else {
            return Err(format!("'{line}' is not a 'VALUE_REFERENCE NAME' line"));
        };
        released.push(entry);
    }
    for &(vr, name) in &released {
        match vars.iter().find(|v| v.vr == vr) {
            Some(v) if v.name == name => {}
            Some(v) => return Err(format!("value reference {vr} was {name}, now it is {}", v.name)),
            None => return Err(format!("value reference {vr} ({name}) is gone")),
        }
    }
    let new: Vec<(u32, &'static str)> = vars
        .iter()
        .filter(|v| !released.iter().any(|&(vr, _)| vr == v.vr))
        .map(|v| (v.vr, v.name))
        .collect();
    if let Some((vr, name)) = new.iter().find(|(_, n)| released.iter().any(|(_, r)| r == n)) {
        return Err(format!("{name} moved to value reference {vr}"));
    }
    Ok(new)
}
