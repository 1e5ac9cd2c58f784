//! `modelDescription.xml`, written from the variable table, and the GUID derived from its content.

use std::fmt::Write;

use super::structure::{self, N_EVENT_INDICATORS, N_STATES};
use super::variables::{
    Causality, EnumType, Slot, Type, Variable, LOG_CATEGORIES, UNITS, VARIABLES,
};

pub const MODEL_NAME: &str = "TankerSlosh";
pub const MODEL_IDENTIFIER: &str = "TankerSlosh";
/// DefaultExperiment (INTERFACES.md): start 0 s, stop 60 s, step 0.01 s.
pub const DEFAULT_START_TIME: f64 = 0.0;
pub const DEFAULT_STOP_TIME: f64 = 60.0;
pub const DEFAULT_STEP_SIZE: f64 = 0.01;

/// Capability flags of the `CoSimulation` element, in the order written.
pub const CO_SIMULATION_FLAGS: [(&str, &str); 10] = [
    ("needsExecutionTool", "false"),
    ("canHandleVariableCommunicationStepSize", "true"),
    ("canInterpolateInputs", "false"),
    ("maxOutputDerivativeOrder", "0"),
    ("canRunAsynchronuously", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canNotUseMemoryManagementFunctions", "true"),
    ("canGetAndSetFMUstate", "true"),
    ("canSerializeFMUstate", "true"),
    ("providesDirectionalDerivative", "true"),
];

/// Capability flags of the `ModelExchange` element, in the order written (the same binary serves
/// both interfaces).
pub const MODEL_EXCHANGE_FLAGS: [(&str, &str); 7] = [
    ("needsExecutionTool", "false"),
    ("completedIntegratorStepNotNeeded", "true"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canNotUseMemoryManagementFunctions", "true"),
    ("canGetAndSetFMUstate", "true"),
    ("canSerializeFMUstate", "true"),
    ("providesDirectionalDerivative", "true"),
];

pub use crate::fmu::xml::{escape, fnv1a_128, real, value_text};

fn type_element(v: &Variable) -> String {
    let mut e = format!("<{}", v.ty.element());
    if let Type::Enumeration(t) = v.ty {
        let _ = write!(e, " declaredType=\"{}\"", t.name());
    }
    if let Some(u) = v.unit {
        let _ = write!(e, " unit=\"{}\"", escape(u));
    }
    if let Some(m) = v.min {
        let _ = write!(e, " min=\"{}\"", real(m));
    }
    if let Some(m) = v.max {
        let _ = write!(e, " max=\"{}\"", real(m));
    }
    if let Some(s) = v.start() {
        let _ = write!(e, " start=\"{}\"", value_text(s));
    }
    if let Slot::Derivative(i) = v.slot {
        let _ = write!(e, " derivative=\"{}\"", structure::state_variable(i).vr + 1);
    }
    e.push_str("/>");
    e
}

/// The model description with the given `guid` attribute.
fn render(guid: &str) -> String {
    let mut x = String::with_capacity(16 * 1024);
    let _ = writeln!(x, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    let _ = writeln!(x, "<fmiModelDescription");
    let _ = writeln!(x, "  fmiVersion=\"2.0\"");
    let _ = writeln!(x, "  modelName=\"{MODEL_NAME}\"");
    let _ = writeln!(x, "  guid=\"{guid}\"");
    let _ = writeln!(x, "  description=\"Rollover physics of a partially filled tank truck: yaw-roll-slosh vehicle with a trammel-pendulum liquid\"");
    let _ = writeln!(
        x,
        "  generationTool=\"tanker-slosh {}\"",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(x, "  variableNamingConvention=\"structured\"");
    let _ = writeln!(x, "  numberOfEventIndicators=\"{N_EVENT_INDICATORS}\">");
    let _ = write!(
        x,
        "  <ModelExchange\n    modelIdentifier=\"{MODEL_IDENTIFIER}\""
    );
    for (k, v) in MODEL_EXCHANGE_FLAGS {
        let _ = write!(x, "\n    {k}=\"{v}\"");
    }
    let _ = writeln!(x, "/>");
    let _ = write!(
        x,
        "  <CoSimulation\n    modelIdentifier=\"{MODEL_IDENTIFIER}\""
    );
    for (k, v) in CO_SIMULATION_FLAGS {
        let _ = write!(x, "\n    {k}=\"{v}\"");
    }
    let _ = writeln!(x, "/>");

    let _ = writeln!(x, "  <UnitDefinitions>");
    for u in UNITS {
        let _ = write!(x, "    <Unit name=\"{}\"><BaseUnit", escape(u.name));
        for (k, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
            if e != 0 {
                let _ = write!(x, " {k}=\"{e}\"");
            }
        }
        let _ = writeln!(x, "/></Unit>");
    }
    let _ = writeln!(x, "  </UnitDefinitions>");

    let _ = writeln!(x, "  <TypeDefinitions>");
    for t in EnumType::ALL {
        let _ = writeln!(x, "    <SimpleType name=\"{}\">", t.name());
        let _ = writeln!(x, "      <Enumeration>");
        for it in t.items() {
            let _ = write!(
                x,
                "        <Item name=\"{}\" value=\"{}\"",
                escape(it.name),
                it.value
            );
            if let Some(d) = it.description {
                let _ = write!(x, " description=\"{}\"", escape(d));
            }
            let _ = writeln!(x, "/>");
        }
        let _ = writeln!(x, "      </Enumeration>");
        let _ = writeln!(x, "    </SimpleType>");
    }
    let _ = writeln!(x, "  </TypeDefinitions>");

    let _ = writeln!(x, "  <LogCategories>");
    for (name, d) in LOG_CATEGORIES {
        let _ = writeln!(
            x,
            "    <Category name=\"{name}\" description=\"{}\"/>",
            escape(d)
        );
    }
    let _ = writeln!(x, "  </LogCategories>");

    let _ = writeln!(
        x,
        "  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>",
        DEFAULT_START_TIME, DEFAULT_STOP_TIME, DEFAULT_STEP_SIZE
    );

    let _ = writeln!(x, "  <ModelVariables>");
    for v in VARIABLES {
        let _ = writeln!(x, "    <!-- index {} -->", v.vr + 1);
        let _ = write!(
            x,
            "    <ScalarVariable\n      name=\"{}\"\n      valueReference=\"{}\"\n      description=\"{}\"\n      causality=\"{}\"\n      variability=\"{}\"",
            escape(v.name),
            v.vr,
            escape(v.description),
            v.causality.name(),
            v.variability.name()
        );
        if let Some(i) = v.initial {
            let _ = write!(x, "\n      initial=\"{}\"", i.name());
        }
        let _ = writeln!(x, ">");
        let _ = writeln!(x, "      {}", type_element(v));
        let _ = writeln!(x, "    </ScalarVariable>");
    }
    let _ = writeln!(x, "  </ModelVariables>");

    let _ = writeln!(x, "  <ModelStructure>");
    let _ = writeln!(x, "    <Outputs>");
    for v in VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        unknown(&mut x, v, structure::output_dependencies(v));
    }
    let _ = writeln!(x, "    </Outputs>");
    let _ = writeln!(x, "    <Derivatives>");
    for i in 0..N_STATES {
        unknown(
            &mut x,
            structure::derivative_variable(i),
            Some(structure::derivative_dependencies(i)),
        );
    }
    let _ = writeln!(x, "    </Derivatives>");
    let _ = writeln!(x, "    <InitialUnknowns>");
    for v in structure::initial_unknowns() {
        unknown(&mut x, v, structure::initial_dependencies(v));
    }
    let _ = writeln!(x, "    </InitialUnknowns>");
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

/// One `<Unknown>` of `ModelStructure`; without `dependencies` when they are not known (then it
/// depends on every known).
fn unknown(x: &mut String, v: &Variable, deps: Option<Vec<structure::Known>>) {
    let _ = write!(x, "      <Unknown index=\"{}\"", v.vr + 1);
    if let Some(d) = deps {
        let ix: Vec<String> = structure::indices(&d)
            .iter()
            .map(|i| i.to_string())
            .collect();
        let _ = write!(x, " dependencies=\"{}\"", ix.join(" "));
    }
    let _ = writeln!(x, "/>");
}

/// The GUID: FNV-1a 128 of the model description written with an empty guid, as `{8-4-4-4-12}`.
pub fn guid() -> String {
    guid_str().to_owned()
}

/// [`guid`] without an allocation. Rendering the description takes most of fmi2Instantiate's
/// time, so it is done once per process; the text is kept in the static itself, not on the heap,
/// so that nothing is left behind when a host unloads the FMU.
pub fn guid_str() -> &'static str {
    static GUID: std::sync::OnceLock<[u8; 38]> = std::sync::OnceLock::new();
    let bytes = GUID.get_or_init(|| crate::fmu::xml::guid_text(fnv1a_128(render("").as_bytes())));
    std::str::from_utf8(bytes).expect("the GUID is ASCII")
}

/// The complete `modelDescription.xml`.
pub fn model_description() -> String {
    render(guid_str())
}
