//! The one variable table type of an FMU: what a model's `build.rs` writes into
//! modelDescription.xml (with this crate as a build-dependency) and what the layer dispatches
//! get/set calls by, so that the XML and the binary cannot drift apart; the model's capabilities;
//! the lookup of a value reference.

mod rules;
pub use rules::{check_released, check_table};

use param_table::Parameter;

/// The FMI 2.0 base type of a scalar variable. Only the types the layer dispatches are here.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
}

impl VarType {
    pub const fn xml(self) -> &'static str {
        match self {
            Self::Real => "Real",
            Self::Integer => "Integer",
        }
    }
}

/// FMI 2.0 causality (section 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
}

impl Causality {
    pub const fn xml(self) -> &'static str {
        match self {
            Self::Parameter => "parameter",
            Self::CalculatedParameter => "calculatedParameter",
            Self::Input => "input",
            Self::Output => "output",
            Self::Local => "local",
        }
    }
}

/// FMI 2.0 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub const fn xml(self) -> &'static str {
        match self {
            Self::Constant => "constant",
            Self::Fixed => "fixed",
            Self::Tunable => "tunable",
            Self::Discrete => "discrete",
            Self::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial` attribute; `None` in [`Variable::initial`] where the standard forbids it
/// (inputs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub const fn xml(self) -> &'static str {
        match self {
            Self::Exact => "exact",
            Self::Approx => "approx",
            Self::Calculated => "calculated",
        }
    }
}

/// One scalar variable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    /// Unique over all types, so that a reference of the wrong type is recognised as such.
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    /// A unit of the unit table, or "" for none.
    pub unit: &'static str,
    /// A type of the type table, or "" for none.
    pub declared_type: &'static str,
    pub description: &'static str,
    /// Start value (Integer variables: an integral value), required for inputs and exact
    /// parameters, forbidden for calculated ones.
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// For outputs: the inputs it depends on directly at a communication point (names).
    pub output_deps: &'static [&'static str],
    /// For initial unknowns: the inputs and exact parameters it depends on at initialization.
    pub initial_deps: &'static [&'static str],
}

impl Variable {
    /// An output or calculated parameter is an initial unknown (FMI 2.0 section 2.2.8).
    pub fn is_initial_unknown(&self) -> bool {
        match self.causality {
            Causality::Output => matches!(self.initial, Some(Initial::Approx | Initial::Calculated)),
            Causality::CalculatedParameter => true,
            _ => false,
        }
    }

    /// Known at initialization: inputs and variables with initial = exact.
    pub fn is_initial_known(&self) -> bool {
        self.causality == Causality::Input || self.initial == Some(Initial::Exact)
    }
}

const NO_NAMES: &[&str] = &[];

/// The constructors of a table's rows, in a const context: each kind sets what it has.
impl Variable {
    /// A Real local variable without start, range or dependencies: the base of the constructors.
    pub const REAL: Variable = Variable {
        name: "",
        vr: 0,
        ty: VarType::Real,
        causality: Causality::Local,
        variability: Variability::Continuous,
        initial: None,
        unit: "",
        declared_type: "",
        description: "",
        start: None,
        min: None,
        max: None,
        output_deps: NO_NAMES,
        initial_deps: NO_NAMES,
    };

    /// A continuous Real input with its start value.
    pub const fn input(
        vr: u32,
        name: &'static str,
        declared_type: &'static str,
        unit: &'static str,
        start: f64,
        description: &'static str,
    ) -> Self {
        Self {
            name,
            vr,
            causality: Causality::Input,
            unit,
            declared_type,
            description,
            start: Some(start),
            ..Self::REAL
        }
    }

    /// A continuous Real output, calculated, with the inputs it depends on at a communication
    /// point and the knowns it depends on at initialization.
    #[allow(clippy::too_many_arguments)]
    pub const fn output(
        vr: u32,
        name: &'static str,
        declared_type: &'static str,
        unit: &'static str,
        description: &'static str,
        output_deps: &'static [&'static str],
        initial_deps: &'static [&'static str],
    ) -> Self {
        Self {
            name,
            vr,
            causality: Causality::Output,
            initial: Some(Initial::Calculated),
            unit,
            declared_type,
            description,
            output_deps,
            initial_deps,
            ..Self::REAL
        }
    }

    /// A fixed Real parameter, exact, with its start value and range.
    #[allow(clippy::too_many_arguments)]
    pub const fn parameter(
        vr: u32,
        name: &'static str,
        declared_type: &'static str,
        unit: &'static str,
        start: f64,
        min: Option<f64>,
        max: Option<f64>,
        description: &'static str,
    ) -> Self {
        Self {
            name,
            vr,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            unit,
            declared_type,
            description,
            start: Some(start),
            min,
            max,
            ..Self::REAL
        }
    }

    /// A fixed calculated parameter with the knowns it depends on.
    pub const fn calculated(
        vr: u32,
        name: &'static str,
        declared_type: &'static str,
        unit: &'static str,
        description: &'static str,
        initial_deps: &'static [&'static str],
    ) -> Self {
        Self {
            name,
            vr,
            causality: Causality::CalculatedParameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Calculated),
            unit,
            declared_type,
            description,
            initial_deps,
            ..Self::REAL
        }
    }

    /// The same variable as an Integer: without a unit, and discrete if it was continuous.
    pub const fn integer(self) -> Self {
        Self {
            ty: VarType::Integer,
            unit: "",
            variability: match self.variability {
                Variability::Continuous => Variability::Discrete,
                v => v,
            },
            ..self
        }
    }
}

/// Equality of two strings in a const context.
pub const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The first of `types` with `unit`: the declared type a parameter of that unit takes.
pub const fn type_of_unit(types: &[SimpleType], unit: &str) -> &'static str {
    let mut i = 0;
    while i < types.len() {
        if same(types[i].unit, unit) {
            return types[i].name;
        }
        i += 1;
    }
    panic!("a unit has no declared type in the type table")
}

/// Whether `name` is one of `list`, in a const context.
pub const fn contains(list: &[&str], name: &str) -> bool {
    let mut i = 0;
    while i < list.len() {
        if same(list[i], name) {
            return true;
        }
        i += 1;
    }
    false
}

/// The FMU variables of a model's parameter declarations, with the value references `first_vr`,
/// `first_vr + 1`, ... in their order: an Integer parameter for those named in `integers` (a
/// model's selectors and counts, held as values that must be integral), else a Real one of the
/// first of `types` with its unit.
pub const fn parameters<const N: usize>(
    first_vr: u32,
    declared: &[Parameter; N],
    types: &[SimpleType],
    integers: &[&str],
) -> [Variable; N] {
    let mut vrs = [0; N];
    let mut k = 0;
    while k < N {
        vrs[k] = first_vr + k as u32;
        k += 1;
    }
    parameters_at(&vrs, declared, types, integers)
}

/// As [`parameters`], with the value reference of each declaration given: `vrs[k]` is that of
/// `declared[k]` (a model's later parameters take references that no variable had, so that none
/// ever moves).
pub const fn parameters_at<const N: usize>(
    vrs: &[u32; N],
    declared: &[Parameter; N],
    types: &[SimpleType],
    integers: &[&str],
) -> [Variable; N] {
    let mut out = [Variable::REAL; N];
    let mut k = 0;
    while k < N {
        let p = &declared[k];
        let vr = vrs[k];
        out[k] = if contains(integers, p.name) {
            Variable::parameter(vr, p.name, "", "", p.start, p.min, p.max, p.description).integer()
        } else {
            let ty = type_of_unit(types, p.unit);
            Variable::parameter(vr, p.name, ty, p.unit, p.start, p.min, p.max, p.description)
        };
        k += 1;
    }
    out
}

/// The variables of `sections`, one section after the other: a table from its parts, each
/// sorted by value reference and above the one before ([`check_table`] checks the whole).
pub const fn concat<const N: usize>(sections: &[&[Variable]]) -> [Variable; N] {
    let mut out = [Variable::REAL; N];
    let (mut s, mut k) = (0, 0);
    while s < sections.len() {
        let mut i = 0;
        while i < sections[s].len() {
            out[k] = sections[s][i];
            k += 1;
            i += 1;
        }
        s += 1;
    }
    assert!(k == N, "the sections do not hold N variables");
    out
}

/// The variables sorted by value reference, in a const context (a table assembled from sections
/// whose references interleave).
pub const fn sorted<const N: usize>(mut vars: [Variable; N]) -> [Variable; N] {
    let mut i = 1;
    while i < N {
        let mut j = i;
        while j > 0 && vars[j - 1].vr > vars[j].vr {
            let t = vars[j - 1];
            vars[j - 1] = vars[j];
            vars[j] = t;
            j -= 1;
        }
        i += 1;
    }
    vars
}

/// The names of the variables of `sections`, in their order (dependency lists).
pub const fn names<const N: usize>(sections: &[&[Variable]]) -> [&'static str; N] {
    let mut out = [""; N];
    let (mut s, mut k) = (0, 0);
    while s < sections.len() {
        let mut i = 0;
        while i < sections[s].len() {
            out[k] = sections[s][i].name;
            k += 1;
            i += 1;
        }
        s += 1;
    }
    assert!(k == N, "the sections do not hold N variables");
    out
}

/// A unit of the UnitDefinitions: name and the exponents of the SI base units
/// (kg, m, s, A, K, mol, cd, rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
}

/// A simple type of the TypeDefinitions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimpleType {
    pub name: &'static str,
    pub ty: VarType,
    pub quantity: &'static str,
    pub unit: &'static str,
    pub description: &'static str,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

impl SimpleType {
    /// A Real type without a range.
    pub const fn real(
        name: &'static str,
        quantity: &'static str,
        unit: &'static str,
        description: &'static str,
    ) -> Self {
        Self {
            name,
            ty: VarType::Real,
            quantity,
            unit,
            description,
            min: None,
            max: None,
        }
    }
}

/// The capabilities of a Co-Simulation FMU (the attributes of the CoSimulation element that the
/// model decides; the layer's own are fixed: no asynchronous steps, no directional derivatives,
/// no memory-management callbacks, any number of instances per process).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capabilities {
    /// canHandleVariableCommunicationStepSize.
    pub variable_step: bool,
    /// The highest order of input derivatives the model uses (fmi2SetRealInputDerivatives);
    /// canInterpolateInputs when > 0.
    pub max_input_derivative_order: u32,
    /// maxOutputDerivativeOrder (fmi2GetRealOutputDerivatives).
    pub max_output_derivative_order: u32,
    /// canGetAndSetFMUstate.
    pub get_and_set_state: bool,
    /// canSerializeFMUstate.
    pub serialize_state: bool,
}

/// Everything the XML says about a model besides its variables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub generation_tool: &'static str,
    pub default_start: f64,
    pub default_stop: f64,
    pub default_step: f64,
    /// What the FMU can do, as the CoSimulation element states it.
    pub capabilities: Capabilities,
    pub units: &'static [Unit],
    pub types: &'static [SimpleType],
    pub variables: &'static [Variable],
}

/// The log categories every FMU of this layer offers, with their descriptions.
pub const LOG_CATEGORIES: [(&str, &str); 6] = [
    (
        "logEvents",
        "Model events (switches of the model's state) with their exact time and kind",
    ),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    ("logStatusDiscard", "Calls that return fmi2Discard"),
    (
        "logStatusError",
        "Calls that return fmi2Error: illegal call sequences, bad arguments, failed steps",
    ),
    ("logStatusFatal", "Calls that return fmi2Fatal (internal faults)"),
    ("logAll", "Everything above, and a trace of every FMI call"),
];

/// The index of a variable of `vars` with value reference `vr` (the table is sorted by vr).
pub fn find(vars: &[Variable], vr: u32) -> Option<usize> {
    vars.binary_search_by_key(&vr, |v| v.vr).ok()
}

/// A direct lookup of value references below 4096 (the table's binary search above).
pub(crate) struct Lookup {
    /// Table index + 1 by value reference (0: none), for references below its length.
    by_vr: Vec<u16>,
}

impl Lookup {
    pub(crate) fn new(vars: &[Variable]) -> Self {
        let top = vars.iter().map(|v| v.vr).max().map_or(0, |m| m as usize + 1);
        if top > 4096 || vars.len() >= u16::MAX as usize {
            return Self { by_vr: Vec::new() };
        }
        let mut by_vr = vec![0u16; top];
        for (i, v) in vars.iter().enumerate() {
            by_vr[v.vr as usize] = i as u16 + 1;
        }
        Self { by_vr }
    }

    /// The variable of `vars` (the table this lookup was made from) with value reference `vr`,
    /// of type `ty`; where there is none, [`Lookup::why_not`] says what is wrong with `vr`.
    #[inline]
    pub(crate) fn find(&self, vars: &'static [Variable], vr: u32, ty: VarType) -> Option<&'static Variable> {
        self.variable(vars, vr).filter(|v| v.ty == ty)
    }

    /// The variable of `vars` with value reference `vr`, of any type.
    #[inline]
    fn variable(&self, vars: &'static [Variable], vr: u32) -> Option<&'static Variable> {
        let i = match self.by_vr.get(vr as usize) {
            Some(&i) => usize::from(i.checked_sub(1)?),
            None if self.by_vr.is_empty() => find(vars, vr)?,
            None => return None,
        };
        vars.get(i)
    }

    /// What is wrong with `vr` as a variable of type `ty` (where [`Lookup::find`] finds none),
    /// with the types called by `name`.
    #[cold]
    pub(crate) fn why_not(
        &self,
        vars: &'static [Variable],
        vr: u32,
        ty: VarType,
        name: impl Fn(VarType) -> &'static str,
    ) -> String {
        match self.variable(vars, vr) {
            None => format!("unknown value reference {vr}"),
            Some(v) => format!(
                "value reference {vr} is {} of type {}, not {}",
                v.name,
                name(v.ty),
                name(ty)
            ),
        }
    }
}

/// The index of the variable called `name`.
pub fn find_by_name(vars: &[Variable], name: &str) -> Option<usize> {
    vars.iter().position(|v| v.name == name)
}
