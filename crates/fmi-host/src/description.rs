//! What the host reads of an FMU's modelDescription.xml, with a small attribute scanner: the
//! GUID, the variables, the log categories and the Co-Simulation capabilities. Nothing here
//! comes from the workspace's own table: the host sees the FMU as an importer does.

#[derive(Clone, Debug)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    /// The type element: Real, Integer, Boolean, String or Enumeration.
    pub ty: String,
    pub causality: String,
    pub variability: String,
    /// As declared, or the default of FMI 2.0's table for the causality and variability.
    pub initial: String,
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: String,
}

#[derive(Clone, Debug)]
pub struct ModelDescription {
    pub guid: String,
    pub vars: Vec<Var>,
    pub log_categories: Vec<String>,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: i32,
    pub provides_directional_derivative: bool,
}

fn attr(tag: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let i = tag.find(&key)? + key.len();
    let j = tag[i..].find('"')? + i;
    Some(tag[i..j].to_string())
}

/// The opening tag that starts at `xml[i..]`.
fn tag_at(xml: &str, i: usize) -> &str {
    &xml[i..i + xml[i..].find('>').expect("tag end")]
}

/// FMI 2.0's default of `initial` for a causality and a variability (section 2.2.7, the table of
/// the combinations).
fn default_initial(causality: &str, variability: &str) -> String {
    match (causality, variability) {
        ("parameter", _) => "exact",
        ("calculatedParameter", _) => "calculated",
        ("output", "constant") | ("local", "constant") => "exact",
        ("input", _) | ("independent", _) => "",
        _ => "calculated",
    }
    .to_string()
}

impl ModelDescription {
    pub fn parse(xml: &str) -> ModelDescription {
        let head = tag_at(xml, xml.find("<fmiModelDescription").expect("fmiModelDescription"));
        let cs = tag_at(xml, xml.find("<CoSimulation").expect("CoSimulation"));
        let mut vars = Vec::new();
        let mut at = 0;
        while let Some(k) = xml[at..].find("<ScalarVariable") {
            let open = tag_at(xml, at + k);
            let body = at + k + open.len() + 1;
            let child = &xml[body + xml[body..].find('<').unwrap() + 1..];
            // The type element's tag, up to its '>' (a unit such as "rad/s" may hold a '/').
            let child = child[..child.find('>').unwrap()].trim_end_matches('/');
            let num = |key: &str| attr(child, key).and_then(|s| s.parse::<f64>().ok());
            let causality = attr(open, "causality").unwrap_or_else(|| "local".into());
            let variability = attr(open, "variability").unwrap_or_else(|| "continuous".into());
            let initial = attr(open, "initial").unwrap_or_else(|| default_initial(&causality, &variability));
            vars.push(Var {
                name: attr(open, "name").expect("name"),
                vr: attr(open, "valueReference").expect("valueReference").parse().unwrap(),
                ty: child.split_whitespace().next().unwrap().to_string(),
                causality,
                variability,
                initial,
                start: num("start"),
                min: num("min"),
                max: num("max"),
                description: attr(open, "description").unwrap_or_default(),
            });
            at = body;
        }
        let mut log_categories = Vec::new();
        if let Some(i) = xml.find("<LogCategories") {
            let end = i + xml[i..].find("</LogCategories>").unwrap();
            let mut at = i;
            while let Some(k) = xml[at..end].find("<Category ") {
                log_categories.push(attr(tag_at(xml, at + k), "name").expect("category name"));
                at += k + 1;
            }
        }
        let capability = |name: &str| attr(cs, name).as_deref() == Some("true");
        ModelDescription {
            guid: attr(head, "guid").expect("guid"),
            vars,
            log_categories,
            can_interpolate_inputs: capability("canInterpolateInputs"),
            max_output_derivative_order: attr(cs, "maxOutputDerivativeOrder").map_or(0, |s| s.parse().unwrap()),
            provides_directional_derivative: capability("providesDirectionalDerivative"),
        }
    }

    pub fn var(&self, name: &str) -> &Var {
        let found = self.vars.iter().find(|v| v.name == name);
        found.unwrap_or_else(|| panic!("no variable {name} in the XML"))
    }
    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).vr
    }
    pub fn by(&self, ty: &str, causality: &str) -> Vec<&Var> {
        let f = |v: &&Var| v.ty == ty && v.causality == causality;
        self.vars.iter().filter(f).collect()
    }
    /// The first variable of type `ty` and causality `causality`.
    pub fn first(&self, ty: &str, causality: &str) -> Var {
        let v = self.by(ty, causality).first().map(|v| (*v).clone());
        v.unwrap_or_else(|| panic!("no {ty} {causality} in the XML"))
    }
    /// A value reference that no variable of any type has.
    pub fn unused_vr(&self) -> u32 {
        self.vars.iter().map(|v| v.vr).max().unwrap() + 1000
    }
    /// Every Real output's and every Integer output's value reference, in the XML's order.
    pub fn output_vrs(&self) -> (Vec<u32>, Vec<u32>) {
        let vrs = |ty| self.by(ty, "output").iter().map(|v| v.vr).collect();
        (vrs("Real"), vrs("Integer"))
    }
}
