//! A coupled system loaded from an SSP: its FMUs opened once, every connection, parameter value
//! and declared derivative resolved to value references and checked against the FMUs'
//! descriptions, so that a run meets no name it cannot place.

use std::path::Path;

use crate::description::{Causality, Description, Type};
use crate::fmu::Fmu;
use crate::ssp::{Ssp, Value};

/// One component: its name in the SSP, its FMU and the values the SSP binds to it.
pub struct Component {
    pub name: String,
    pub fmu: Fmu,
    /// (variable position, value) from the SSP's parameter set, in its order.
    pub start: Vec<(usize, Value)>,
}

impl Component {
    pub fn description(&self) -> &Description {
        &self.fmu.description
    }
}

/// A connection resolved: variable positions in the two components' descriptions.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Link {
    pub src: usize,
    pub out: usize,
    pub dst: usize,
    pub inp: usize,
    pub ty: Type,
    /// The positions of the outputs of `src` that are the first, second, ... time derivatives of
    /// `out` (the SSP's declarations), for an input that takes derivatives.
    pub derivatives: Vec<usize>,
}

/// A value for one variable of one component, checked: `--set component.name=VALUE`.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    pub component: usize,
    pub var: usize,
    pub value: Value,
}

/// The system, ready to run any number of times.
pub struct System {
    pub name: String,
    pub components: Vec<Component>,
    /// In the order of the SSP.
    pub links: Vec<Link>,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

impl System {
    /// Reads the SSP at `path`, opens its FMUs and resolves every name in it.
    pub fn load(path: &Path) -> Result<Self, String> {
        let ssp = Ssp::open(path)?;
        let at = |e: String| format!("{}: {e}", path.display());
        let mut components = Vec::with_capacity(ssp.components.len());
        for c in &ssp.components {
            let bytes = ssp
                .file(&c.source)
                .map_err(|_| at(format!("component '{}': the archive has no {}", c.name, c.source)))?;
            let fmu = Fmu::open(&format!("component '{}' ({})", c.name, c.source), &bytes).map_err(at)?;
            let mut start = Vec::new();
            for (name, value) in &c.parameters {
                let d = &fmu.description;
                let var = d
                    .position(name)
                    .ok_or_else(|| at(format!("component '{}' has no variable {name} (parameter set)", c.name)))?;
                check_value(&c.name, d, var, *value).map_err(at)?;
                start.push((var, *value));
            }
            components.push(Component {
                name: c.name.clone(),
                fmu,
                start,
            });
        }
        let mut system = Self {
            name: ssp.name.clone(),
            components,
            links: Vec::new(),
            start_time: ssp.start_time.unwrap_or(0.0),
            stop_time: ssp.stop_time,
        };
        for k in &ssp.connections {
            let link = system.link(k).map_err(at)?;
            if let Some(other) = system.links.iter().find(|l| l.dst == link.dst && l.inp == link.inp) {
                return Err(at(format!(
                    "{} is connected twice (from {} and from {})",
                    system.label(link.dst, link.inp),
                    system.label(other.src, other.out),
                    system.label(link.src, link.out)
                )));
            }
            system.links.push(link);
        }
        // (component, of, output): output is the time derivative of of.
        let mut declared = Vec::with_capacity(ssp.derivatives.len());
        for d in &ssp.derivatives {
            let c = system.component(&d.element).map_err(at)?;
            let desc = system.components[c].description();
            let output = |name: &str| {
                desc.position(name)
                    .filter(|&i| desc.variables[i].causality == Causality::Output && desc.variables[i].ty == Type::Real)
                    .ok_or_else(|| {
                        at(format!(
                            "the derivative annotation names {}.{name}, which is no Real output",
                            d.element
                        ))
                    })
            };
            declared.push((c, output(&d.of)?, output(&d.output)?));
        }
        // Each link takes the chain of derivatives of its output: first, second, ...
        for l in &mut system.links {
            let mut x = l.out;
            while let Some(&(_, _, d)) = declared.iter().find(|&&(c, of, _)| c == l.src && of == x) {
                if d == l.out || l.derivatives.contains(&d) {
                    return Err(at(format!(
                        "the derivative annotation makes a circle at {}",
                        system_label(&system.components, l.src, d)
                    )));
                }
                l.derivatives.push(d);
                x = d;
            }
        }
        Ok(system)
    }

    /// The index of the component called `name`, or an error listing those there are.
    pub fn component(&self, name: &str) -> Result<usize, String> {
        self.components.iter().position(|c| c.name == name).ok_or_else(|| {
            let names: Vec<&str> = self.components.iter().map(|c| c.name.as_str()).collect();
            format!("no component '{name}' (the system has {})", names.join(", "))
        })
    }

    /// `component.variable`.
    pub fn label(&self, component: usize, var: usize) -> String {
        system_label(&self.components, component, var)
    }

    fn link(&self, k: &crate::ssp::Connection) -> Result<Link, String> {
        let src = self.component(&k.start_element)?;
        let dst = self.component(&k.end_element)?;
        let var = |c: usize, name: &str| {
            self.components[c].description().position(name).ok_or_else(|| {
                format!(
                    "the connection names {}.{name}, which does not exist",
                    self.components[c].name
                )
            })
        };
        let (out, inp) = (var(src, &k.start_connector)?, var(dst, &k.end_connector)?);
        let (o, i) = (
            &self.components[src].description().variables[out],
            &self.components[dst].description().variables[inp],
        );
        if !matches!(
            o.causality,
            Causality::Output | Causality::Parameter | Causality::CalculatedParameter
        ) {
            return Err(format!(
                "the connection starts at {}, which is no output",
                self.label(src, out)
            ));
        }
        if i.causality != Causality::Input {
            return Err(format!(
                "the connection ends at {}, which is no input",
                self.label(dst, inp)
            ));
        }
        if o.ty != i.ty || !matches!(o.ty, Type::Real | Type::Integer | Type::Boolean) {
            return Err(format!(
                "the connection from {} ({}) to {} ({}): the types must be the same Real, Integer or Boolean",
                self.label(src, out),
                o.ty.name(),
                self.label(dst, inp),
                i.ty.name()
            ));
        }
        Ok(Link {
            src,
            out,
            dst,
            inp,
            ty: o.ty,
            derivatives: Vec::new(),
        })
    }

    /// The link that feeds input `var` of `component`, if any.
    pub fn feeding(&self, component: usize, var: usize) -> Option<&Link> {
        self.links.iter().find(|l| l.dst == component && l.inp == var)
    }

    /// Parses and checks `component.name=VALUE`: the component and the variable exist, the
    /// variable is a parameter or an input that no connection feeds, the value fits its type.
    pub fn setting(&self, text: &str) -> Result<Setting, String> {
        let (name, value) = text
            .split_once('=')
            .ok_or_else(|| format!("--set '{text}' is not of the form component.name=VALUE"))?;
        let (comp, var) = name
            .trim()
            .split_once('.')
            .ok_or_else(|| format!("--set '{text}': name the component, as in tool.P=4e4"))?;
        let c = self.component(comp).map_err(|e| format!("--set {name}: {e}"))?;
        let d = self.components[c].description();
        let settable = |i: usize| d.variables[i].settable() && self.feeding(c, i).is_none();
        let Some(v) = d.position(var) else {
            let names: Vec<&str> = (0..d.variables.len())
                .filter(|&i| settable(i))
                .map(|i| d.variables[i].name.as_str())
                .collect();
            return Err(format!(
                "--set {name}: {comp} has no variable {var} (it takes {})",
                names.join(", ")
            ));
        };
        if !d.variables[v].settable() {
            return Err(format!(
                "--set {name}: {name} is no parameter or input: it cannot be set"
            ));
        }
        if let Some(l) = self.feeding(c, v) {
            return Err(format!(
                "--set {name}: {name} is fed by {}: set what feeds it instead",
                self.label(l.src, l.out)
            ));
        }
        let text_value = value.trim();
        let x: f64 = text_value
            .parse()
            .ok()
            .filter(|x: &f64| x.is_finite())
            .ok_or_else(|| format!("--set {name}: '{text_value}' is not a finite number"))?;
        let value = match d.variables[v].ty {
            Type::Real => Value::Real(x),
            Type::Integer if x.fract() == 0.0 && x.abs() <= i32::MAX as f64 => Value::Integer(x as i32),
            Type::Boolean if x == 0.0 || x == 1.0 => Value::Boolean(x == 1.0),
            ty => return Err(format!("--set {name}: '{text_value}' is no {} value", ty.name())),
        };
        Ok(Setting {
            component: c,
            var: v,
            value,
        })
    }

    /// The settable variables of every component (`component.name`), for a listing.
    pub fn settable(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (c, comp) in self.components.iter().enumerate() {
            for (i, v) in comp.description().variables.iter().enumerate() {
                if v.settable() && self.feeding(c, i).is_none() {
                    out.push(format!("{}.{}", comp.name, v.name));
                }
            }
        }
        out
    }
}

fn system_label(components: &[Component], component: usize, var: usize) -> String {
    let c = &components[component];
    format!("{}.{}", c.name, c.description().variables[var].name)
}

/// A value of the SSP's parameter set must fit its variable.
fn check_value(component: &str, d: &Description, var: usize, value: Value) -> Result<(), String> {
    let v = &d.variables[var];
    if !v.settable() {
        return Err(format!(
            "component '{component}': the parameter set gives {}, which cannot be set",
            v.name
        ));
    }
    let fits = matches!(
        (v.ty, value),
        (Type::Real, Value::Real(_)) | (Type::Integer, Value::Integer(_)) | (Type::Boolean, Value::Boolean(_))
    );
    if !fits {
        return Err(format!(
            "component '{component}': the parameter set gives {} a value of another type than {}",
            v.name,
            v.ty.name()
        ));
    }
    Ok(())
}
