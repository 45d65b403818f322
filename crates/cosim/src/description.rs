//! What a master reads of an FMU's modelDescription.xml (FMI 2.0, section 2.2): its identity, the
//! Co-Simulation capabilities, the scalar variables and the direct dependencies of its outputs.

use roxmltree::{Document, Node};

/// The base type of a scalar variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

impl Type {
    pub fn name(self) -> &'static str {
        match self {
            Self::Real => "Real",
            Self::Integer => "Integer",
            Self::Boolean => "Boolean",
            Self::String => "String",
            Self::Enumeration => "Enumeration",
        }
    }
}

/// FMI 2.0 causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// One scalar variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    pub ty: Type,
    pub causality: Causality,
    /// `variability="constant"`: never set.
    pub constant: bool,
    pub unit: Option<String>,
    pub start: Option<String>,
}

impl Variable {
    /// A variable a master may set before initialization: a parameter (not a constant) or an input.
    pub fn settable(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input) && !self.constant
    }
}

/// The parts of modelDescription.xml a master needs.
#[derive(Clone, Debug)]
pub struct Description {
    pub model_name: String,
    pub guid: String,
    pub model_identifier: String,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_handle_variable_step: bool,
    /// In the order of the XML (index i + 1 is the `index` of ModelStructure).
    pub variables: Vec<Variable>,
    /// For each variable (by position), the positions of the variables it depends on directly
    /// when it is an output (ModelStructure/Outputs); `None` for a variable that is not listed.
    pub output_dependencies: Vec<Option<Vec<usize>>>,
}

impl Description {
    /// Parses the text of modelDescription.xml; the error says what is missing or wrong.
    pub fn parse(xml: &str) -> Result<Self, String> {
        let doc = Document::parse(xml).map_err(|e| format!("not well-formed XML: {e}"))?;
        let root = doc.root_element();
        if root.tag_name().name() != "fmiModelDescription" {
            return Err(format!(
                "the root element is <{}>, not <fmiModelDescription>",
                root.tag_name().name()
            ));
        }
        let version = root.attribute("fmiVersion").unwrap_or("");
        if version != "2.0" {
            return Err(format!("fmiVersion is '{version}': only FMI 2.0 is supported"));
        }
        let attr = |n: Node, a: &str| {
            n.attribute(a)
                .map(str::to_string)
                .ok_or(format!("<{}> has no {a}", n.tag_name().name()))
        };
        let cs = child(root, "CoSimulation")
            .ok_or("the FMU has no <CoSimulation>: only Co-Simulation FMUs can be coupled")?;
        let flag = |a: &str| cs.attribute(a).is_some_and(|v| v == "true" || v == "1");
        let types = declared_units(root);
        let mut variables = Vec::new();
        if let Some(list) = child(root, "ModelVariables") {
            for sv in list.children().filter(|n| n.has_tag_name("ScalarVariable")) {
                variables.push(variable(sv, &types)?);
            }
        }
        let mut output_dependencies = vec![None; variables.len()];
        if let Some(outputs) = child(root, "ModelStructure").and_then(|m| child(m, "Outputs")) {
            let inputs: Vec<usize> = (0..variables.len())
                .filter(|&i| variables[i].causality == Causality::Input)
                .collect();
            for u in outputs.children().filter(|n| n.has_tag_name("Unknown")) {
                let at = index(u.attribute("index").unwrap_or(""), variables.len())?;
                // Without a dependencies attribute an unknown depends on every known (section 2.2.8).
                let deps = match u.attribute("dependencies") {
                    None => inputs.clone(),
                    Some(text) => text
                        .split_whitespace()
                        .map(|t| index(t, variables.len()))
                        .collect::<Result<_, _>>()?,
                };
                output_dependencies[at] = Some(deps);
            }
        }
        Ok(Self {
            model_name: attr(root, "modelName")?,
            guid: attr(root, "guid")?,
            model_identifier: attr(cs, "modelIdentifier")?,
            can_interpolate_inputs: flag("canInterpolateInputs"),
            max_output_derivative_order: cs
                .attribute("maxOutputDerivativeOrder")
                .and_then(|v| v.parse().ok())
                .unwrap_or(0),
            can_handle_variable_step: flag("canHandleVariableCommunicationStepSize"),
            variables,
            output_dependencies,
        })
    }

    /// The position of the variable called `name`.
    pub fn position(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
    }
}

fn child<'a, 'i>(n: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    n.children().find(|c| c.has_tag_name(name))
}

/// A ModelStructure index (1-based) as a position.
fn index(text: &str, n: usize) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(i) if (1..=n).contains(&i) => Ok(i - 1),
        _ => Err(format!(
            "ModelStructure names the variable index '{text}', which does not exist (1..{n})"
        )),
    }
}

/// The unit of each declared type of the TypeDefinitions.
fn declared_units(root: Node) -> Vec<(String, String)> {
    let Some(defs) = child(root, "TypeDefinitions") else {
        return Vec::new();
    };
    defs.children()
        .filter(|n| n.has_tag_name("SimpleType"))
        .filter_map(|t| {
            let unit = t.children().find(|c| c.is_element())?.attribute("unit")?;
            Some((t.attribute("name")?.to_string(), unit.to_string()))
        })
        .collect()
}

fn variable(sv: Node, types: &[(String, String)]) -> Result<Variable, String> {
    let name = sv
        .attribute("name")
        .ok_or("a <ScalarVariable> has no name")?
        .to_string();
    let vr = sv
        .attribute("valueReference")
        .and_then(|v| v.parse().ok())
        .ok_or(format!("variable {name} has no valid valueReference"))?;
    let (ty, node) = sv
        .children()
        .filter(|c| c.is_element())
        .find_map(|c| {
            let ty = match c.tag_name().name() {
                "Real" => Type::Real,
                "Integer" => Type::Integer,
                "Boolean" => Type::Boolean,
                "String" => Type::String,
                "Enumeration" => Type::Enumeration,
                _ => return None,
            };
            Some((ty, c))
        })
        .ok_or(format!("variable {name} has no type element"))?;
    let causality = match sv.attribute("causality").unwrap_or("local") {
        "parameter" => Causality::Parameter,
        "calculatedParameter" => Causality::CalculatedParameter,
        "input" => Causality::Input,
        "output" => Causality::Output,
        "local" => Causality::Local,
        "independent" => Causality::Independent,
        other => {
            return Err(format!(
                "variable {name} has the causality '{other}', which FMI 2.0 does not know"
            ));
        }
    };
    let unit = node.attribute("unit").map(str::to_string).or_else(|| {
        let declared = node.attribute("declaredType")?;
        types.iter().find(|(t, _)| t == declared).map(|(_, u)| u.clone())
    });
    Ok(Variable {
        name,
        vr,
        ty,
        causality,
        constant: sv.attribute("variability") == Some("constant"),
        unit,
        start: node.attribute("start").map(str::to_string),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
  <CoSimulation modelIdentifier="M" canInterpolateInputs="true" maxOutputDerivativeOrder="1"/>
  <TypeDefinitions><SimpleType name="Moment"><Real unit="N.m"/></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="1" declaredType="Moment"/></ScalarVariable>
    <ScalarVariable name="v" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="5" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="z" valueReference="6" causality="output"><Integer/></ScalarVariable>
    <ScalarVariable name="k" valueReference="7" causality="parameter" variability="fixed"><Real start="2" unit="m"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="3" dependencies="1"/><Unknown index="4"/></Outputs></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn reads_variables_units_and_dependencies() {
        let d = Description::parse(XML).unwrap();
        assert_eq!((d.model_identifier.as_str(), d.guid.as_str()), ("M", "{g}"));
        assert!(d.can_interpolate_inputs && d.max_output_derivative_order == 1);
        assert_eq!(d.variables[0].unit.as_deref(), Some("N.m"), "the declared type's unit");
        assert_eq!(d.variables[4].unit.as_deref(), Some("m"));
        assert_eq!(d.variables[3].ty, Type::Integer);
        assert_eq!(d.output_dependencies[2], Some(vec![0]));
        // No dependencies attribute: every input.
        assert_eq!(d.output_dependencies[3], Some(vec![0, 1]));
        assert_eq!(d.output_dependencies[0], None);
    }

    #[test]
    fn refuses_what_it_cannot_couple() {
        let me = XML.replace(
            "<CoSimulation modelIdentifier=\"M\" canInterpolateInputs=\"true\" maxOutputDerivativeOrder=\"1\"/>",
            "",
        );
        assert!(Description::parse(&me).unwrap_err().contains("Co-Simulation"));
        assert!(
            Description::parse(&XML.replace("2.0", "3.0"))
                .unwrap_err()
                .contains("FMI 2.0")
        );
        assert!(
            Description::parse(&XML.replace("index=\"3\"", "index=\"9\""))
                .unwrap_err()
                .contains("'9'")
        );
        assert!(Description::parse("<a").unwrap_err().contains("XML"));
    }
}
