//! `documentation/index.html` of the FMI 3.0 FMU, written from the variable table.

use std::fmt::Write;

use super::xml::{
    description, element, instantiation_token, CO_SIMULATION_FLAGS, DEFAULT_START_TIME,
    DEFAULT_STEP_SIZE, DEFAULT_STOP_TIME, MODEL_NAME,
};
use crate::fmu::variables::{
    mode_description, mode_ignores, EnumType, Type, Value, LOG_CATEGORIES, VARIABLES,
};
use crate::fmu::xml::{escape, real, value_text};
use crate::params::Mode;

/// The documentation page.
pub fn index_html() -> String {
    let mut h = String::with_capacity(32 * 1024);
    let _ = writeln!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">"
    );
    let _ = writeln!(h, "<title>{MODEL_NAME} FMU (FMI 3.0)</title>");
    let _ = writeln!(
        h,
        "<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto;}}table{{border-collapse:collapse;}}\
         td,th{{border:1px solid #aaa;padding:2px 6px;text-align:left;vertical-align:top;}}code{{font-size:95%;}}</style>"
    );
    let _ = writeln!(h, "</head>\n<body>");
    let _ = writeln!(h, "<h1>{MODEL_NAME}: FMI 3.0 Co-Simulation FMU</h1>");
    let _ = writeln!(
        h,
        "<p>Rollover physics of a partially filled tank truck (tanker-slosh {}). Instantiation token <code>{}</code>. \
         The same model and variables as the FMI 2.0 FMU <code>TankerSlosh.fmu</code>.</p>",
        env!("CARGO_PKG_VERSION"),
        escape(instantiation_token())
    );

    let _ = writeln!(h, "<h2>Modes</h2>\n<p>Parameter <code>mode</code> (fixed, Enumeration <code>Mode</code>, accessed with fmi3GetInt64/fmi3SetInt64).</p>");
    let _ = writeln!(
        h,
        "<table>\n<tr><th>value</th><th>mode</th><th>meaning</th><th>ignored inputs</th></tr>"
    );
    for (i, m) in Mode::ALL.iter().enumerate() {
        let ign = mode_ignores(*m)
            .iter()
            .map(|s| format!("<code>{s}</code>"))
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td></tr>",
            i + 1,
            m.name(),
            escape(mode_description(*m)),
            ign
        );
    }
    let _ = writeln!(h, "</table>");

    let _ = writeln!(h, "<h2>Variables</h2>");
    let _ = writeln!(
        h,
        "<table>\n<tr><th>vr</th><th>name</th><th>causality</th><th>variability</th><th>type</th><th>unit</th>\
         <th>start</th><th>min</th><th>max</th><th>description</th></tr>"
    );
    for v in VARIABLES {
        let ty = match v.ty {
            Type::Enumeration(t) => format!("Enumeration {}", t.name()),
            t => element(t).to_string(),
        };
        let start = match (v.start(), v.ty) {
            (Some(Value::Integer(i)), Type::Enumeration(t)) => {
                let name = t.items().find(|it| it.value == i).map_or("?", |it| it.name);
                format!("{i} ({name})")
            }
            (Some(s), _) => value_text(s),
            (None, _) => "calculated".to_string(),
        };
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            v.vr,
            escape(v.name),
            v.causality.name(),
            v.variability.name(),
            ty,
            escape(v.unit.unwrap_or("")),
            escape(&start),
            v.min.map(real).unwrap_or_default(),
            v.max.map(real).unwrap_or_default(),
            description(v.description)
        );
    }
    let _ = writeln!(h, "</table>");
    let _ = writeln!(h, "<h2>Enumerations</h2>");
    for t in EnumType::ALL {
        let items = t
            .items()
            .map(|it| format!("{} = <code>{}</code>", it.value, escape(it.name)))
            .collect::<Vec<_>>();
        let _ = writeln!(h, "<p><code>{}</code>: {}</p>", t.name(), items.join(", "));
    }

    let _ = writeln!(h, "<h2>Behaviour</h2>\n<ul>");
    for li in [
        "fmi3InstantiateCoSimulation checks the instantiation token; resourcePath may be NULL (the FMU reads no \
         resources); eventModeUsed must be false (hasEventMode = false); earlyReturnAllowed is ignored: fmi3DoStep \
         always runs to the next communication point (earlyReturn = false).",
        "fmi3EnterInitializationMode takes the experiment (start time, stop time; the tolerance is ignored: the internal \
         solver uses solver.tolerance); fmi3ExitInitializationMode enters Step Mode.",
        "fmi3DoStep integrates from the current time to t + h with the core's embedded Runge-Kutta solver, inputs held \
         constant over the step; currentCommunicationPoint must equal the FMU's time (within 1e-9 relative) and h must \
         be finite and > 0.",
        "Bad values (NaN or infinite, fill outside [0, 1], non-positive dimensions or masses, unknown value references, \
         enumeration values out of range, fixed parameters after initialization, nValues other than \
         nValueReferences, corrupt serialized states) return fmi3Error with a message naming the variable, the value \
         and the limit; the model keeps its last good state.",
        "With stop_on_wheel_lift = true a step that reaches abs(load_transfer_ratio) >= 1 returns fmi3Discard with \
         terminateSimulation = true; then only reading values, fmi3Terminate and fmi3Reset are allowed.",
        "An FMU state serializes to the same versioned, length- and CRC-32-checked byte form as the FMI 2.0 FMU's, \
         stamped with this FMU's instantiation token (a state of the FMI 2.0 FMU is refused).",
    ] {
        let _ = writeln!(h, "<li>{}</li>", escape(li));
    }
    let _ = writeln!(h, "</ul>");

    let _ = writeln!(h, "<h2>Log categories</h2>\n<ul>");
    for (n, d) in LOG_CATEGORIES {
        let _ = writeln!(h, "<li><code>{n}</code>: {}</li>", escape(d));
    }
    let _ = writeln!(h, "</ul>");

    let _ = writeln!(h, "<h2>Capabilities</h2>\n<ul>");
    for (k, v) in CO_SIMULATION_FLAGS {
        let _ = writeln!(h, "<li><code>{k}</code> = {v}</li>");
    }
    let _ = writeln!(h, "</ul>\n<p>Default experiment: start {DEFAULT_START_TIME} s, stop {DEFAULT_STOP_TIME} s, step {DEFAULT_STEP_SIZE} s.</p>");
    let _ = writeln!(h, "</body>\n</html>");
    h
}
