//! The System Structure and Parameterization (SSP 1.0) of a coupled system: its SystemStructure.ssd
//! read from an `.ssp` archive (or a directory holding one): the components and the FMUs they
//! come from, the connections, the parameter values bound to each component, the default
//! experiment, and the derivatives this master may pass along a connection (a vendor annotation).
//!
//! What SSP 1.0 allows beyond this (systems inside systems, connectors of the system itself,
//! parameter mappings, signal dictionaries, units conversions) is refused by name rather than
//! ignored, so that a system is never run other than it says.

use std::io::Read;
use std::path::{Path, PathBuf};

use roxmltree::{Document, Node};

/// The `type` of the vendor annotation that declares known derivatives (see [`Derivative`]).
pub const ANNOTATION: &str = "org.asst-fmu.cosim";

/// A value of a parameter set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One component: an FMU and the values bound to its variables.
#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    pub name: String,
    /// The FMU's path inside the SSP (`resources/X.fmu`).
    pub source: String,
    /// (variable name, value), in the order of the parameter set.
    pub parameters: Vec<(String, Value)>,
}

/// A connection from an output of one component to an input of another.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Connection {
    pub start_element: String,
    pub start_connector: String,
    pub end_element: String,
    pub end_connector: String,
}

/// `output` of `element` is the time derivative of its output `of`: along a connection from `of`
/// to an input that takes derivatives, a Gauss-Seidel master passes it as the input's first
/// derivative (and the derivative of `output`, if declared, as the second).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Derivative {
    pub element: String,
    pub output: String,
    pub of: String,
}

/// A parsed SSP: its declarations and where its files come from.
#[derive(Debug)]
pub struct Ssp {
    pub name: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub derivatives: Vec<Derivative>,
    /// DefaultExperiment: (startTime, stopTime), where given.
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    source: Source,
}

#[derive(Debug)]
enum Source {
    Archive(PathBuf),
    Directory(PathBuf),
}

impl Ssp {
    /// Reads `path`: an `.ssp` archive, or a directory with SystemStructure.ssd in it.
    pub fn open(path: &Path) -> Result<Self, String> {
        let source = if path.is_dir() {
            Source::Directory(path.to_path_buf())
        } else if path.is_file() {
            Source::Archive(path.to_path_buf())
        } else {
            return Err(format!(
                "{}: no such SSP (a .ssp archive or a directory with SystemStructure.ssd)",
                path.display()
            ));
        };
        let ssd = read(&source, "SystemStructure.ssd")?;
        let text =
            String::from_utf8(ssd).map_err(|_| format!("{}: SystemStructure.ssd is not UTF-8", path.display()))?;
        let mut ssp = parse(&text, &source).map_err(|e| format!("{}: SystemStructure.ssd: {e}", path.display()))?;
        ssp.source = source;
        Ok(ssp)
    }

    /// The bytes of a file of the SSP (a component's FMU).
    pub fn file(&self, name: &str) -> Result<Vec<u8>, String> {
        read(&self.source, name)
    }

    /// Where the SSP was read from.
    pub fn path(&self) -> &Path {
        match &self.source {
            Source::Archive(p) | Source::Directory(p) => p,
        }
    }
}

fn read(source: &Source, name: &str) -> Result<Vec<u8>, String> {
    match source {
        Source::Directory(dir) => {
            let p = dir.join(name);
            std::fs::read(&p).map_err(|e| format!("{}: {e}", p.display()))
        }
        Source::Archive(path) => {
            let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
            let mut zip =
                zip::ZipArchive::new(file).map_err(|e| format!("{}: not an SSP archive: {e}", path.display()))?;
            let mut entry = zip
                .by_name(name)
                .map_err(|_| format!("{}: the archive has no {name}", path.display()))?;
            let mut bytes = Vec::with_capacity(entry.size() as usize);
            entry
                .read_to_end(&mut bytes)
                .map_err(|e| format!("{}: cannot read {name}: {e}", path.display()))?;
            Ok(bytes)
        }
    }
}

fn child<'a, 'i>(n: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    n.children().find(|c| c.has_tag_name(name))
}

fn children<'a, 'i>(n: Node<'a, 'i>, name: &'static str) -> impl Iterator<Item = Node<'a, 'i>> {
    n.children().filter(move |c| c.has_tag_name(name))
}

fn attr<'a>(n: Node<'a, '_>, name: &str) -> Result<&'a str, String> {
    n.attribute(name)
        .ok_or_else(|| format!("<{}> (line {}) has no {name}", n.tag_name().name(), line(n)))
}

fn line(n: Node) -> u32 {
    n.document().text_pos_at(n.range().start).row
}

fn number(n: Node, name: &str) -> Result<Option<f64>, String> {
    n.attribute(name)
        .map(|t| {
            t.trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
                format!(
                    "<{}> (line {}): {name} = '{t}' is not a finite number",
                    n.tag_name().name(),
                    line(n)
                )
            })
        })
        .transpose()
}

fn parse(text: &str, source: &Source) -> Result<Ssp, String> {
    let doc = Document::parse(text).map_err(|e| format!("not well-formed XML: {e}"))?;
    let root = doc.root_element();
    if root.tag_name().name() != "SystemStructureDescription" {
        return Err(format!(
            "the root element is <{}>, not <ssd:SystemStructureDescription>",
            root.tag_name().name()
        ));
    }
    let system = child(root, "System").ok_or("there is no <ssd:System>")?;
    if let Some(c) = child(system, "Connectors")
        && c.children().any(|n| n.is_element())
    {
        return Err("the system has connectors of its own, which this master does not support".into());
    }
    let mut components = Vec::new();
    if let Some(elements) = child(system, "Elements") {
        for e in elements.children().filter(|n| n.is_element()) {
            match e.tag_name().name() {
                "Component" => components.push(component(e, source)?),
                other => {
                    return Err(format!(
                        "<ssd:{other}> '{}' (line {}): only FMU components are supported",
                        e.attribute("name").unwrap_or("?"),
                        line(e)
                    ));
                }
            }
        }
    }
    if components.is_empty() {
        return Err("the system has no components".into());
    }
    for (i, c) in components.iter().enumerate() {
        if components[..i].iter().any(|o| o.name == c.name) {
            return Err(format!("two components are called '{}'", c.name));
        }
    }
    let mut connections = Vec::new();
    if let Some(list) = child(system, "Connections") {
        for c in children(list, "Connection") {
            if c.children().any(|n| {
                n.has_tag_name("LinearTransformation")
                    || n.has_tag_name("BooleanMappingTransformation")
                    || n.has_tag_name("IntegerMappingTransformation")
                    || n.has_tag_name("EnumerationMappingTransformation")
            }) {
                return Err(format!(
                    "the connection at line {}: transformations are not supported",
                    line(c)
                ));
            }
            connections.push(Connection {
                start_element: attr(c, "startElement")?.to_string(),
                start_connector: attr(c, "startConnector")?.to_string(),
                end_element: attr(c, "endElement")?.to_string(),
                end_connector: attr(c, "endConnector")?.to_string(),
            });
        }
    }
    let mut derivatives = Vec::new();
    if let Some(a) = child(system, "Annotations") {
        for ann in children(a, "Annotation").filter(|n| n.attribute("type") == Some(ANNOTATION)) {
            for d in ann.descendants().filter(|n| n.has_tag_name("Derivative")) {
                derivatives.push(Derivative {
                    element: attr(d, "element")?.to_string(),
                    output: attr(d, "output")?.to_string(),
                    of: attr(d, "of")?.to_string(),
                });
            }
        }
    }
    let experiment = child(root, "DefaultExperiment");
    Ok(Ssp {
        name: system.attribute("name").unwrap_or("system").to_string(),
        components,
        connections,
        derivatives,
        start_time: experiment.map(|e| number(e, "startTime")).transpose()?.flatten(),
        stop_time: experiment.map(|e| number(e, "stopTime")).transpose()?.flatten(),
        source: Source::Directory(PathBuf::new()),
    })
}

fn component(e: Node, source: &Source) -> Result<Component, String> {
    let name = attr(e, "name")?.to_string();
    let src = attr(e, "source")?.to_string();
    if let Some(ty) = e.attribute("type")
        && ty != "application/x-fmu-sharedlibrary"
    {
        return Err(format!(
            "component '{name}' is of type '{ty}': only FMUs (application/x-fmu-sharedlibrary) are supported"
        ));
    }
    let mut parameters = Vec::new();
    if let Some(bindings) = child(e, "ParameterBindings") {
        for b in children(bindings, "ParameterBinding") {
            if b.attribute("prefix").is_some_and(|p| !p.is_empty()) || child(b, "ParameterMapping").is_some() {
                return Err(format!(
                    "component '{name}': parameter prefixes and mappings are not supported"
                ));
            }
            let external;
            let set = match b.attribute("source") {
                Some(file) => {
                    let bytes = read(source, file)?;
                    let text = String::from_utf8(bytes).map_err(|_| format!("{file} is not UTF-8"))?;
                    external = text;
                    let doc = Document::parse(&external).map_err(|e| format!("{file}: not well-formed XML: {e}"))?;
                    parameter_values(doc.root_element(), &name)?
                }
                None => match child(b, "ParameterValues").and_then(|v| child(v, "ParameterSet")) {
                    Some(set) => parameter_values(set, &name)?,
                    None => Vec::new(),
                },
            };
            parameters.extend(set);
        }
    }
    Ok(Component {
        name,
        source: src,
        parameters,
    })
}

/// The (name, value) pairs of an ssv:ParameterSet.
fn parameter_values(set: Node, component: &str) -> Result<Vec<(String, Value)>, String> {
    let mut out = Vec::new();
    let Some(list) = child(set, "Parameters") else {
        return Ok(out);
    };
    for p in children(list, "Parameter") {
        let name = attr(p, "name")?.to_string();
        let v = p
            .children()
            .find(|n| n.is_element())
            .ok_or_else(|| format!("component '{component}', parameter {name}: no value"))?;
        let text = attr(v, "value")?;
        let bad = || {
            format!(
                "component '{component}', parameter {name}: '{text}' is not a valid {}",
                v.tag_name().name()
            )
        };
        let value = match v.tag_name().name() {
            "Real" => Value::Real(
                text.trim()
                    .parse()
                    .ok()
                    .filter(|x: &f64| x.is_finite())
                    .ok_or_else(bad)?,
            ),
            "Integer" => Value::Integer(text.trim().parse().map_err(|_| bad())?),
            "Boolean" => Value::Boolean(match text.trim() {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return Err(bad()),
            }),
            other => {
                return Err(format!(
                    "component '{component}', parameter {name}: values of type {other} are not supported"
                ));
            }
        };
        out.push((name, value));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SSD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="S">
  <ssd:System name="S">
    <ssd:Elements>
      <ssd:Component name="a" type="application/x-fmu-sharedlibrary" source="resources/A.fmu">
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
            <ssv:Parameter name="k"><ssv:Real value="2.5"/></ssv:Parameter>
            <ssv:Parameter name="n"><ssv:Integer value="3"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="b" type="application/x-fmu-sharedlibrary" source="resources/B.fmu"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>
    </ssd:Connections>
    <ssd:Annotations>
      <ssc:Annotation type="org.asst-fmu.cosim"><c:Derivatives xmlns:c="urn:x">
        <c:Derivative element="a" output="dy" of="y"/>
      </c:Derivatives></ssc:Annotation>
    </ssd:Annotations>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0.0" stopTime="60.0"/>
</ssd:SystemStructureDescription>"#;

    fn ssp(text: &str) -> Result<Ssp, String> {
        parse(text, &Source::Directory(PathBuf::new()))
    }

    #[test]
    fn reads_components_connections_parameters_and_derivatives() {
        let s = ssp(SSD).unwrap();
        assert_eq!(s.components.len(), 2);
        assert_eq!(
            s.components[0].parameters,
            vec![("k".into(), Value::Real(2.5)), ("n".into(), Value::Integer(3))]
        );
        assert_eq!(s.connections[0].end_connector, "u");
        assert_eq!(
            s.derivatives,
            vec![Derivative {
                element: "a".into(),
                output: "dy".into(),
                of: "y".into()
            }]
        );
        assert_eq!((s.start_time, s.stop_time), (Some(0.0), Some(60.0)));
    }

    #[test]
    fn refuses_what_it_would_run_otherwise() {
        let bad = |from: &str, to: &str, says: &str| {
            let e = ssp(&SSD.replace(from, to)).unwrap_err();
            assert!(e.contains(says), "{e}");
        };
        bad("value=\"2.5\"", "value=\"x\"", "'x' is not a valid Real");
        bad("name=\"b\"", "name=\"a\"", "two components are called 'a'");
        bad("startConnector=\"y\" ", "", "no startConnector");
        bad(
            "<ssd:ParameterBinding>",
            "<ssd:ParameterBinding prefix=\"p.\">",
            "prefixes",
        );
        bad("stopTime=\"60.0\"", "stopTime=\"inf\"", "not a finite number");
        bad(
            "<ssd:Component name=\"b\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/B.fmu\"/>",
            "<ssd:System name=\"inner\"/>",
            "only FMU components",
        );
        assert!(
            ssp("<x/>")
                .unwrap_err()
                .contains("not <ssd:SystemStructureDescription>")
        );
    }
}
