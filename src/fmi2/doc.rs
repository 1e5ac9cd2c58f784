//! `documentation/index.html`, written from the variable table.

use std::fmt::Write;

use super::variables::{
    mode_description, mode_ignores, Causality, EnumType, Type, LOG_CATEGORIES, VARIABLES,
};
use super::xml::{
    escape, value_text, CO_SIMULATION_FLAGS, DEFAULT_START_TIME, DEFAULT_STEP_SIZE,
    DEFAULT_STOP_TIME, MODEL_NAME,
};
use crate::params::Mode;
use crate::tank::TankPreset;

/// The documentation page.
pub fn index_html() -> String {
    let mut h = String::with_capacity(32 * 1024);
    let guid = super::xml::guid_str();
    let _ = writeln!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">"
    );
    let _ = writeln!(h, "<title>{MODEL_NAME} FMU</title>");
    let _ = writeln!(
        h,
        "<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto;}}table{{border-collapse:collapse;}}\
         td,th{{border:1px solid #aaa;padding:2px 6px;text-align:left;vertical-align:top;}}code{{font-size:95%;}}</style>"
    );
    let _ = writeln!(h, "</head>\n<body>");
    let _ = writeln!(h, "<h1>{MODEL_NAME}: FMI 2.0 Co-Simulation FMU</h1>");
    let _ = writeln!(
        h,
        "<p>Rollover physics of a partially filled tank truck (tanker-slosh {}). GUID <code>{}</code>.</p>",
        env!("CARGO_PKG_VERSION"),
        escape(guid)
    );

    let _ = writeln!(h, "<h2>Modes</h2>\n<p>Parameter <code>mode</code> (fixed, Enumeration <code>Mode</code>).</p>");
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
            "<tr><td>{}</td><td><code>{}</code>{}</td><td>{}</td><td>{}</td></tr>",
            i + 1,
            m.name(),
            if *m == Mode::default() {
                " (default)"
            } else {
                ""
            },
            escape(mode_description(*m)),
            ign
        );
    }
    let _ = writeln!(h, "</table>");
    let _ = writeln!(
        h,
        "<p>An input that the mode does not use is accepted (and validated) but has no effect.</p>"
    );

    let _ = writeln!(h, "<h2>Enumerations</h2>");
    for t in EnumType::ALL {
        let items = t
            .items()
            .map(|it| format!("{} = <code>{}</code>", it.value, escape(it.name)))
            .collect::<Vec<_>>();
        let _ = writeln!(h, "<p><code>{}</code>: {}</p>", t.name(), items.join(", "));
    }

    let _ = writeln!(
        h,
        "<h2>Tanks</h2>\n<p>Parameter <code>tank</code> picks a paper tank by name (Table 1: equal area {} m<sup>2</sup>); \
         <code>custom</code> (the default) uses <code>tank_half_width</code> and <code>tank_half_height</code>, whose \
         defaults are T3's. A preset's axes override the two parameters, whatever order they are set in.</p>",
        TankPreset::AREA
    );
    let _ = writeln!(h, "<table>\n<tr><th>tank</th><th>a/b</th><th>a (half-width) [m]</th><th>b (half-height) [m]</th></tr>");
    for t in TankPreset::ALL {
        let s = t.section();
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td><td>{:.4}</td><td>{:.4}</td></tr>",
            t.name(),
            t.aspect_ratio(),
            s.a,
            s.b
        );
    }
    let _ = writeln!(h, "</table>");
    let _ = writeln!(
        h,
        "<p>Parameter <code>liquid</code>: <code>sloshing</code> (default) is the tank vehicle; <code>rigid</code> is the \
         paper's ordinary truck, the same mass rigid at the liquid's static centroid (no slosh degree of freedom).</p>"
    );

    let _ = writeln!(h, "<h2>Variables</h2>");
    let _ = writeln!(
        h,
        "<table>\n<tr><th>vr</th><th>name</th><th>causality</th><th>variability</th><th>type</th><th>unit</th>\
         <th>start (default)</th><th>min</th><th>max</th><th>description</th></tr>"
    );
    for v in VARIABLES {
        let ty = match v.ty {
            Type::Enumeration(t) => format!("Enumeration {}", t.name()),
            t => t.element().to_string(),
        };
        let start = match (v.start(), v.ty) {
            (Some(super::variables::Value::Integer(i)), Type::Enumeration(t)) => {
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
            v.min.map(super::xml::real).unwrap_or_default(),
            v.max.map(super::xml::real).unwrap_or_default(),
            escape(v.description)
        );
    }
    let _ = writeln!(h, "</table>");
    let tunable: Vec<_> = VARIABLES
        .iter()
        .filter(|v| {
            v.causality == Causality::Parameter
                && v.variability == super::variables::Variability::Tunable
        })
        .map(|v| format!("<code>{}</code>", v.name))
        .collect();
    let _ = writeln!(
        h,
        "<p>Parameters are fixed (settable before and during initialization) except the tunable {}, \
         which may also be set between steps.</p>",
        tunable.join(" and ")
    );

    let _ = writeln!(h, "<h2>Behaviour</h2>\n<ul>");
    for li in [
        "fmi2DoStep integrates from the current time to t + h with an internal embedded Runge-Kutta solver with \
         error control: the classical fourth-order method with a third-order estimate for steps of up to 5 ms, \
         Dormand-Prince 5(4) for longer ones (parameters solver.tolerance and solver.max_step); inputs are held \
         constant over the step. \
         The tolerance passed to fmi2SetupExperiment is ignored.",
        "currentCommunicationPoint must equal the FMU's time (within 1e-9 relative) and h must be finite and > 0.",
        "Bad values (NaN or infinite, fill outside [0, 1], non-positive dimensions or masses, unknown value \
         references, enumeration values out of range, fixed parameters after initialization, corrupt \
         serialized states) return fmi2Error with a message naming the variable, the value and the limit; \
         the model keeps its last good state, and a state saved before can be restored with fmi2SetFMUstate.",
        "A wheel lift (abs(load_transfer_ratio) >= 1 at a communication point) is logged once per event. \
         With stop_on_wheel_lift = true such a step returns fmi2Discard and fmi2GetBooleanStatus(fmi2Terminated) is true: \
         the simulation ends there, with a message saying so.",
        "The output valid is false while the model is outside its range of validity (a wheel lifted; roll angle above \
         0.15 rad, pendulum angle above 0.5 rad, axle slip angle above 0.07 rad); the first time each limit is passed \
         a warning gives the time and the reason. Results past that point are not physical.",
        "pendulum_angle is the trammel angle: the position of the sloshing mass on its elliptic path, not the \
         free-surface tilt; in a steady turn tan(theta) = (a/b) a_y / g while the surface tilts by atan(a_y / g). \
         In mode tank the tank does not roll, and load_transfer_ratio is the load transfer of a truck without \
         suspension roll.",
        "An FMU state serializes to a versioned, length- and CRC-32-checked byte vector without pointers; \
         it restores bit for bit in any instance of this FMU and is refused otherwise.",
    ] {
        let _ = writeln!(h, "<li>{}</li>", escape(li));
    }
    let _ = writeln!(h, "</ul>");

    let _ = writeln!(h, "<h2>Log categories</h2>\n<ul>");
    for (n, d) in LOG_CATEGORIES {
        let _ = writeln!(h, "<li><code>{n}</code>: {}</li>", escape(d));
    }
    let _ = writeln!(h, "</ul>\n<p>Errors are always reported through the logger, and so are warnings (status fmi2Warning, category logStatusWarning: values past a warning limit, the loss of validity, wheel lift, an extrapolated eq (39) fit, the early end of stop_on_wheel_lift) whatever the debug-logging setting; events (logEvents) when debug logging is on for their category. The limits are listed in docs/limits.md of the source.</p>");

    let _ = writeln!(h, "<h2>Capabilities</h2>\n<ul>");
    for (k, v) in CO_SIMULATION_FLAGS {
        let _ = writeln!(h, "<li><code>{k}</code> = {v}</li>");
    }
    let _ = writeln!(h, "</ul>\n<p>Default experiment: start {DEFAULT_START_TIME} s, stop {DEFAULT_STOP_TIME} s, step {DEFAULT_STEP_SIZE} s.</p>");
    let _ = writeln!(h, "</body>\n</html>");
    h
}
