//! Text helpers for the model descriptions of both FMI versions: XML escaping, numbers as written,
//! the elements both write alike (interface flags, units, enumeration types, log categories, the
//! default experiment), and the FNV-1a 128 hash that turns a description into its GUID or
//! instantiation token.

use std::fmt::Write;

use super::variables::{EnumType, Value, Variable, LOG_CATEGORIES, UNITS};

/// What a model description says of one of the library's two models (TankerSlosh, LiquidLoad):
/// both FMI versions write theirs from it.
pub struct Spec {
    pub identifier: &'static str,
    pub description: &'static str,
    pub variables: &'static [Variable],
    pub enum_types: &'static [EnumType],
    pub n_states: usize,
    /// TankerSlosh's wheel-lift indicators are written (LiquidLoad has none).
    pub event_indicators: bool,
    /// Model Exchange asks for step events at `CompletedIntegratorStep` (LiquidLoad: when its
    /// `valid` changes or a pendulum passes its bound; TankerSlosh: when `sliding` changes with
    /// magic_formula tyres, its other events located by indicators).
    pub step_events: bool,
    /// The value reference of continuous state `i`.
    pub state_vr: fn(usize) -> u32,
    /// The `der(...)` row of continuous state `i`.
    pub derivative: fn(usize) -> &'static Variable,
    /// The value references an output depends on (None: every known).
    pub output_dependencies: fn(&Variable) -> Option<Vec<u32>>,
    pub derivative_dependencies: fn(usize) -> Vec<u32>,
    pub initial_unknowns: fn() -> Vec<&'static Variable>,
    pub initial_dependencies: fn(&Variable) -> Option<Vec<u32>>,
}

/// TankerSlosh's model (`super::variables`, `super::structure`).
pub const TANKER_SLOSH: Spec = {
    use super::structure as s;
    Spec {
        identifier: MODEL_IDENTIFIER,
        description: DESCRIPTION,
        variables: super::variables::VARIABLES,
        enum_types: &EnumType::ALL,
        n_states: s::N_STATES,
        event_indicators: true,
        step_events: true,
        state_vr: |i| s::state_variable(i).vr,
        derivative: s::derivative_variable,
        output_dependencies: |v| s::output_dependencies(v).map(|d| s::value_references(&d)),
        derivative_dependencies: |i| s::value_references(&s::derivative_dependencies(i)),
        initial_unknowns: || s::initial_unknowns().collect(),
        initial_dependencies: |v| s::initial_dependencies(v).map(|d| s::value_references(&d)),
    }
};

/// LiquidLoad's model (`super::liquid_load`, docs/model.md section 10).
pub const LIQUID_LOAD: Spec = {
    use super::liquid_load::structure as s;
    Spec {
        identifier: super::liquid_load::MODEL_IDENTIFIER,
        description: super::liquid_load::DESCRIPTION,
        variables: super::liquid_load::variables::VARIABLES,
        enum_types: &EnumType::LIQUID_LOAD,
        n_states: super::liquid_load::N_STATES,
        event_indicators: false,
        step_events: true,
        state_vr: |i| s::state_variable(i).vr,
        derivative: s::derivative_variable,
        output_dependencies: s::output_dependencies,
        derivative_dependencies: s::derivative_dependencies,
        initial_unknowns: || s::initial_unknowns().collect(),
        initial_dependencies: s::initial_dependencies,
    }
};

pub const MODEL_NAME: &str = "TankerSlosh";
pub const MODEL_IDENTIFIER: &str = "TankerSlosh";
/// DefaultExperiment: start 0 s, stop 60 s, step 0.01 s (the defaults of `tanker simulate`).
pub const DEFAULT_START_TIME: f64 = 0.0;
pub const DEFAULT_STOP_TIME: f64 = 60.0;
pub const DEFAULT_STEP_SIZE: f64 = 0.01;
/// The `description` attribute of both model descriptions.
pub const DESCRIPTION: &str = "Rollover physics of a partially filled tank truck: yaw-roll-slosh vehicle with a trammel-pendulum liquid";

/// A face's `ModelExchange` flags `base` for the model `spec`: the completed-integrator-step flag
/// (FMI 2.0 `completedIntegratorStepNotNeeded`, FMI 3.0 `needsCompletedIntegratorStep`) as
/// `spec.step_events` requires.
pub fn model_exchange_flags(
    base: &[(&'static str, &'static str)],
    spec: &Spec,
) -> Vec<(&'static str, &'static str)> {
    base.iter()
        .map(|&(k, v)| match k {
            "completedIntegratorStepNotNeeded" if spec.step_events => (k, "false"),
            "needsCompletedIntegratorStep" if spec.step_events => (k, "true"),
            _ => (k, v),
        })
        .collect()
}

/// `<CoSimulation .../>` or `<ModelExchange .../>` with the model identifier and the flags.
pub fn interface(x: &mut String, spec: &Spec, element: &str, flags: &[(&str, &str)]) {
    let _ = write!(
        x,
        "  <{element}\n    modelIdentifier=\"{}\"",
        spec.identifier
    );
    for (k, v) in flags {
        let _ = write!(x, "\n    {k}=\"{v}\"");
    }
    let _ = writeln!(x, "/>");
}

/// `<UnitDefinitions>` from the table's units.
pub fn unit_definitions(x: &mut String) {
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
}

/// `<TypeDefinitions>` of the Enumeration types: FMI 2.0 wraps each in
/// `<SimpleType><Enumeration>`, FMI 3.0 writes `<EnumerationType>`.
pub fn type_definitions(x: &mut String, spec: &Spec, fmi3: bool) {
    let _ = writeln!(x, "  <TypeDefinitions>");
    let indent = if fmi3 { "      " } else { "        " };
    for t in spec.enum_types {
        if fmi3 {
            let _ = writeln!(x, "    <EnumerationType name=\"{}\">", t.name());
        } else {
            let _ = writeln!(x, "    <SimpleType name=\"{}\">", t.name());
            let _ = writeln!(x, "      <Enumeration>");
        }
        for it in t.items() {
            let _ = write!(
                x,
                "{indent}<Item name=\"{}\" value=\"{}\"",
                escape(it.name),
                it.value
            );
            if let Some(d) = it.description {
                let _ = write!(x, " description=\"{}\"", escape(d));
            }
            let _ = writeln!(x, "/>");
        }
        if fmi3 {
            let _ = writeln!(x, "    </EnumerationType>");
        } else {
            let _ = writeln!(x, "      </Enumeration>");
            let _ = writeln!(x, "    </SimpleType>");
        }
    }
    let _ = writeln!(x, "  </TypeDefinitions>");
}

/// `<LogCategories>` and `<DefaultExperiment>`.
pub fn log_categories_and_experiment(x: &mut String) {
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
}

/// XML attribute escaping.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}

/// A real number as written to XML: Rust's shortest round-trip form (`{:?}`), a valid xs:double.
pub fn real(v: f64) -> String {
    format!("{v:?}")
}

/// A `min` or `max` bound of variable `v` as written to XML: an integer for the integer types
/// (xs:int, as `Integer` / `Int32` / `Int64` and enumerations require), else [`real`].
pub fn bound(v: &Variable, b: f64) -> String {
    match v.ty {
        super::variables::Type::Real => real(b),
        _ => format!("{}", b as i64),
    }
}

/// A value as written to a `start` attribute.
pub fn value_text(v: Value) -> String {
    match v {
        Value::Real(x) => real(x),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
    }
}

/// FNV-1a, 128 bit.
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    let mut h = OFFSET;
    for b in bytes {
        h ^= *b as u128;
        h = h.wrapping_mul(PRIME);
    }
    h
}

/// A 128-bit hash as a GUID text, `{8-4-4-4-12}` (38 ASCII bytes).
pub fn guid_text(h: u128) -> [u8; 38] {
    let hex = format!("{h:032x}");
    let text = format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    );
    let mut b = [0u8; 38];
    b.copy_from_slice(text.as_bytes());
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    /// FNV-1a's published offset basis: the hash of no bytes is the offset itself, and one byte
    /// 'a' gives the value listed for FNV-1a 128 in the reference tables (draft-eastlake-fnv).
    #[test]
    fn fnv1a_128_reference_values() {
        assert_eq!(fnv1a_128(b""), 0x6c62272e07bb014262b821756295c58d);
        assert_eq!(fnv1a_128(b"a"), 0xd228cb696f1a8caf78912b704e4a8964);
    }
}
