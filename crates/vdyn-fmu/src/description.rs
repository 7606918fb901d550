//! modelDescription.xml for FMI 2.0 (the standard's `fmi2ModelDescription.xsd`, §2.2): the
//! interfaces offered, the unit definitions, the default experiment, the variables of a
//! [`Layout`] and the model structure.

use crate::layout::{Layout, MODEL_IDENTIFIER, Role};
use crate::units::{Unit, lookup};
use std::fmt::Write;

/// Which FMI interfaces an FMU offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Interfaces {
    /// Model Exchange.
    pub model_exchange: bool,
    /// Co-Simulation.
    pub co_simulation: bool,
}

/// What modelDescription.xml says about the FMU besides its variables.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// `modelName`.
    pub model_name: String,
    /// `description`.
    pub description: String,
    /// The interfaces.
    pub interfaces: Interfaces,
    /// The number of event indicators (Model Exchange).
    pub event_indicators: usize,
    /// `DefaultExperiment/@stepSize` [s]: the communication step a host uses unless told.
    pub step_size: f64,
    /// `DefaultExperiment/@stopTime` [s].
    pub stop_time: f64,
}

/// `text` with the five XML special characters escaped, for attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\t' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// A GUID-shaped digest of `text` (FNV-1a, 128 bits): the same description gives the same
/// `guid`, a changed one another.
pub fn digest_guid(text: &str) -> String {
    let mut h: u128 = 0x6c62272e07bb014262b821756295c58d;
    for b in text.bytes() {
        h ^= u128::from(b);
        h = h.wrapping_mul(0x0000000001000000000000000000013B);
    }
    let hex = format!("{h:032x}");
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}

fn unit_element(u: &Unit) -> String {
    let mut attrs = String::new();
    for (name, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
        if e != 0 {
            let _ = write!(attrs, " {name}=\"{e}\"");
        }
    }
    format!("    <Unit name=\"{}\">\n      <BaseUnit{attrs}/>\n    </Unit>\n", escape(u.name))
}

/// modelDescription.xml of `layout` with `header`.
///
/// # Errors
///
/// A variable whose unit has no definition (see [`crate::units`]).
pub fn model_description(layout: &Layout, header: &Header) -> Result<String, String> {
    let mut units: Vec<Unit> = Vec::new();
    for v in &layout.variables {
        let u = lookup(v.unit)
            .ok_or_else(|| format!("variable `{}`: unit `{}` has no FMI definition", v.name, v.unit))?;
        if !units.contains(&u) {
            units.push(u);
        }
    }
    let mut body = String::new();
    let i = &header.interfaces;
    if i.model_exchange {
        let _ = writeln!(
            body,
            "  <ModelExchange modelIdentifier=\"{MODEL_IDENTIFIER}\" needsExecutionTool=\"false\" completedIntegratorStepNotNeeded=\"true\" canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"false\" canSerializeFMUstate=\"false\" providesDirectionalDerivative=\"false\"/>"
        );
    }
    if i.co_simulation {
        let _ = writeln!(
            body,
            "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" needsExecutionTool=\"false\" canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"false\" canSerializeFMUstate=\"false\" providesDirectionalDerivative=\"false\"/>"
        );
    }
    body.push_str("  <UnitDefinitions>\n");
    for u in &units {
        body.push_str(&unit_element(u));
    }
    body.push_str("  </UnitDefinitions>\n");
    // The categories the library's messages carry (`ffi.rs`).
    body.push_str(
        "  <LogCategories>\n    <Category name=\"logStatusError\" description=\"Errors: a call that failed, and why\"/>\n    <Category name=\"logAll\" description=\"Every message\"/>\n  </LogCategories>\n",
    );
    let _ = writeln!(
        body,
        "  <DefaultExperiment startTime=\"0\" stopTime=\"{}\" stepSize=\"{}\"/>",
        header.stop_time, header.step_size
    );
    body.push_str("  <ModelVariables>\n");
    // 1-based index of each state's variable, for the derivatives' `derivative` attribute.
    let index_of = |role: Role| layout.variables.iter().position(|v| v.role == role).map(|p| p + 1);
    let (mut outputs, mut derivatives, mut initial) = (Vec::new(), Vec::new(), Vec::new());
    for (k, v) in layout.variables.iter().enumerate() {
        let index = k + 1;
        let unit = lookup(v.unit).map_or("1", |u| u.name);
        let (causality, variability, init, extra) = match v.role {
            Role::State(_) | Role::Output(_) => {
                outputs.push(index);
                initial.push(index);
                ("output", "continuous", Some("calculated"), String::new())
            }
            Role::Derivative(i) => {
                derivatives.push(index);
                initial.push(index);
                let of = index_of(Role::State(i)).ok_or("a derivative without its state")?;
                ("local", "continuous", Some("calculated"), format!(" derivative=\"{of}\""))
            }
            Role::Input(_) => ("input", "continuous", None, String::new()),
            Role::Init(_) | Role::Parameter(_) => ("parameter", "fixed", Some("exact"), String::new()),
        };
        let start = v.start.map(|s| format!(" start=\"{s}\"")).unwrap_or_default();
        let init = init.map(|i| format!(" initial=\"{i}\"")).unwrap_or_default();
        let _ = write!(
            body,
            "    <!-- {index} -->\n    <ScalarVariable name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{causality}\" variability=\"{variability}\"{init}>\n      <Real unit=\"{}\"{extra}{start}/>\n    </ScalarVariable>\n",
            escape(&v.name),
            v.vr,
            escape(&v.description),
            escape(unit),
        );
    }
    body.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    for (tag, list) in [("Outputs", &outputs), ("Derivatives", &derivatives), ("InitialUnknowns", &initial)] {
        if list.is_empty() {
            continue;
        }
        let _ = writeln!(body, "    <{tag}>");
        for index in list {
            let _ = writeln!(body, "      <Unknown index=\"{index}\"/>");
        }
        let _ = writeln!(body, "    </{tag}>");
    }
    body.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    let guid = digest_guid(&body);
    let head = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{guid}\" description=\"{}\" author=\"vdyn\" generationTool=\"vdyn {}\" variableNamingConvention=\"flat\" numberOfEventIndicators=\"{}\">\n",
        escape(&header.model_name),
        escape(&header.description),
        env!("CARGO_PKG_VERSION"),
        header.event_indicators,
    );
    Ok(head + &body)
}

#[cfg(test)]
mod tests {
    use super::*;
    use vdyn::Vehicle;
    use vdyn::models::ModelKind;

    fn describe(kind: ModelKind, both: bool) -> String {
        let layout = Layout::new(kind, &Vehicle::preset("bmw-320i").unwrap()).unwrap();
        let header = Header {
            model_name: format!("vdyn {kind} <bmw-320i> & co"),
            description: "test".into(),
            interfaces: Interfaces { model_exchange: both, co_simulation: true },
            event_indicators: 7,
            step_size: 0.001,
            stop_time: 10.0,
        };
        model_description(&layout, &header).unwrap()
    }

    #[test]
    fn the_description_is_well_formed_and_consistent() {
        for kind in [ModelKind::St, ModelKind::Mb] {
            let text = describe(kind, true);
            let doc = roxmltree::Document::parse(&text).unwrap();
            let root = doc.root_element();
            assert_eq!(root.attribute("fmiVersion"), Some("2.0"));
            assert_eq!(root.attribute("modelName"), Some(format!("vdyn {kind} <bmw-320i> & co").as_str()));
            let vars: Vec<_> = root.descendants().filter(|n| n.has_tag_name("ScalarVariable")).collect();
            let units: Vec<_> = root
                .descendants()
                .filter(|n| n.has_tag_name("Unit"))
                .map(|n| n.attribute("name").unwrap().to_string())
                .collect();
            let mut vrs: Vec<_> = vars.iter().map(|v| v.attribute("valueReference").unwrap()).collect();
            vrs.sort_unstable();
            vrs.dedup();
            assert_eq!(vrs.len(), vars.len());
            let n_states = kind.info().states.len();
            let mut derivatives = 0;
            for v in &vars {
                let real = v.children().find(|c| c.has_tag_name("Real")).unwrap();
                assert!(
                    units.contains(&real.attribute("unit").unwrap().to_string()),
                    "{:?}",
                    v.attribute("name")
                );
                if let Some(of) = real.attribute("derivative") {
                    derivatives += 1;
                    let state = vars[of.parse::<usize>().unwrap() - 1];
                    assert_eq!(
                        v.attribute("name").unwrap(),
                        format!("der({})", state.attribute("name").unwrap())
                    );
                }
                let causality = v.attribute("causality").unwrap();
                assert_eq!(real.attribute("start").is_some(), matches!(causality, "input" | "parameter"));
            }
            assert_eq!(derivatives, n_states);
            let mass = vars.iter().find(|v| v.attribute("name") == Some("mass")).unwrap();
            let real = mass.children().find(|c| c.has_tag_name("Real")).unwrap();
            assert_eq!(
                (real.attribute("unit"), real.attribute("start")),
                (Some("kg"), Some("1093.2952334674046"))
            );
            let kg = root
                .descendants()
                .find(|n| n.has_tag_name("Unit") && n.attribute("name") == Some("N/m"))
                .unwrap();
            let base = kg.first_element_child().unwrap();
            assert_eq!(
                (base.attribute("kg"), base.attribute("s"), base.attribute("m")),
                (Some("1"), Some("-2"), None)
            );
            assert!(root.children().any(|n| n.has_tag_name("ModelExchange")));
            // The categories ffi.rs logs with are declared.
            let categories: Vec<_> = root
                .descendants()
                .filter(|n| n.has_tag_name("Category"))
                .filter_map(|n| n.attribute("name"))
                .collect();
            assert_eq!(categories, ["logStatusError", "logAll"]);
        }
        assert!(!describe(ModelKind::St, false).contains("<ModelExchange"));
    }

    #[test]
    fn the_guid_follows_the_content() {
        assert_eq!(describe(ModelKind::St, true), describe(ModelKind::St, true));
        let guid = |t: &str| t.split("guid=\"").nth(1).unwrap()[..38].to_string();
        assert_ne!(guid(&describe(ModelKind::St, true)), guid(&describe(ModelKind::Mb, true)));
        assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}
