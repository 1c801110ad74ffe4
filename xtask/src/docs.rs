//! `documentation/index.html` of an FMU: the hand-written part from the FMU crate (what the
//! model is, equations, conventions) around tables generated from the model description, so
//! the documented interface is always the packed one.

use crate::reference::{Case, Figure};
use model_description::{ModelDescription, VariableValue};

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The start value with its display-unit equivalent, e.g. `0.0174533 rad (1 deg)`.
fn start_text(
    description: &ModelDescription,
    variable: &model_description::ScalarVariable,
) -> String {
    match &variable.value {
        VariableValue::Real(real) => {
            let Some(start) = real.start else {
                return String::new();
            };
            let unit = variable.unit(description).unwrap_or("");
            let display = variable.display_unit(description).and_then(|name| {
                description
                    .unit_definitions
                    .units
                    .iter()
                    .find(|u| u.name == unit)
                    .and_then(|u| u.display_units.iter().find(|d| d.name == name))
            });
            match display {
                Some(d) if start != 0.0 => format!(
                    "{start} {unit} ({:.6} {})",
                    d.factor * start + d.offset,
                    d.name
                )
                .replace(".000000 ", " "),
                _ => format!("{start} {unit}"),
            }
        }
        VariableValue::Integer(i) => i.start.map(|s| s.to_string()).unwrap_or_default(),
        VariableValue::Boolean(b) => b.start.map(|s| s.to_string()).unwrap_or_default(),
        VariableValue::String(s) => s.start.clone().unwrap_or_default(),
    }
}

fn range_text(variable: &model_description::ScalarVariable) -> String {
    let (min, max) = match &variable.value {
        VariableValue::Real(r) => (r.min.map(|v| v.to_string()), r.max.map(|v| v.to_string())),
        VariableValue::Integer(i) => (i.min.map(|v| v.to_string()), i.max.map(|v| v.to_string())),
        _ => (None, None),
    };
    match (min, max) {
        (None, None) => String::new(),
        (min, max) => format!(
            "[{}, {}]",
            min.unwrap_or_else(|| "-inf".into()),
            max.unwrap_or_else(|| "inf".into())
        ),
    }
}

pub fn index_html(
    description: &ModelDescription,
    fragment: &str,
    figures: &[Figure],
    cases: &[Case],
) -> String {
    let mut rows = String::new();
    for variable in &description.model_variables.variables {
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&variable.name),
            variable.value_reference,
            variable.kind(),
            variable.causality.as_str(),
            variable.variability.as_str(),
            escape(variable.unit(description).unwrap_or("")),
            escape(variable.display_unit(description).unwrap_or("")),
            escape(&start_text(description, variable)),
            escape(&range_text(variable)),
            escape(variable.description.as_deref().unwrap_or("")),
        ));
    }
    let mut figure_html = String::new();
    for figure in figures {
        figure_html.push_str(&format!(
            "<figure><img src=\"{}\" alt=\"{}\" style=\"max-width:100%\"><figcaption>{}</figcaption></figure>\n",
            escape(&figure.file),
            escape(&figure.caption),
            escape(&figure.caption)
        ));
    }
    let mut case_html = String::new();
    for case in cases {
        let starts: Vec<String> = case
            .start_values
            .iter()
            .map(|(n, v)| format!("{n} = {v}"))
            .collect();
        case_html.push_str(&format!(
            "<li><code>{}</code>: output interval {} s, stop time {} s{}{}.</li>\n",
            case.name,
            case.output_interval,
            case.stop_time,
            if case.input.is_some() {
                ", with input.csv"
            } else {
                ""
            },
            if starts.is_empty() {
                String::new()
            } else {
                format!(", start values {}", starts.join(", "))
            },
        ));
    }
    let identifier = description.model_identifier().unwrap_or_default();
    let categories: Vec<String> = description
        .log_categories
        .categories
        .iter()
        .map(|c| {
            format!(
                "<li><code>{}</code>: {}</li>",
                escape(&c.name),
                escape(c.description.as_deref().unwrap_or(""))
            )
        })
        .collect();
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{name} — FMI 2.0 Co-Simulation FMU</title>
<style>
body {{ font-family: sans-serif; max-width: 70em; margin: 2em auto; line-height: 1.45; color: #222; }}
table {{ border-collapse: collapse; font-size: 0.9em; }}
td, th {{ border: 1px solid #ccc; padding: 0.25em 0.5em; vertical-align: top; }}
th {{ background: #f0f0f0; }}
code {{ background: #f6f6f6; }}
</style>
</head>
<body>
<h1>{name}</h1>
<p>{description}</p>
<p>FMI 2.0 Co-Simulation, model identifier <code>{identifier}</code>, GUID <code>{guid}</code>, version {version}.
Binary: <code>binaries/linux64/{identifier}.so</code>.
Part of the fault-tolerant ship steering co-simulation kit, the reference implementation of
E. Omerdic, G. Roberts and Z. Vukic, <em>Reconfigurable control system for ship course-changing/keeping</em>, IFAC 2002.</p>
{fragment}
<h2>Variables</h2>
<p>All Real variables are in SI units (rad, rad/s, m, m/s, s); the display unit is what FMI tools show.</p>
<table>
<tr><th>name</th><th>vr</th><th>type</th><th>causality</th><th>variability</th><th>unit</th><th>display unit</th><th>start</th><th>range</th><th>description</th></tr>
{rows}</table>
<h2>Figures</h2>
{figure_html}
<h2>Capabilities and logging</h2>
<p>Variable communication step sizes up to 10<sup>5</sup> s per fmi2DoStep (a longer step is refused with
fmi2Error, so that an absurd step cannot run for ever); FMU state get/set and serialisation (a versioned, checksummed format; a corrupt or
foreign buffer is refused with fmi2Error); no directional derivatives, no input interpolation. Every call is checked
against the FMI 2.0 state machine, and every error status comes with a log message naming the function and variable.
Warnings and errors are always reported; the other categories follow <code>fmi2SetDebugLogging</code>:</p>
<ul>{categories}</ul>
<h2>Reference results</h2>
<p>In <code>extra/org.fmi-standard.fmi-ls-ref/</code>, computed by the plain Rust model (not by this binary):</p>
<ul>
{case_html}</ul>
</body>
</html>
"#,
        name = escape(&description.model_name),
        description = escape(description.description.as_deref().unwrap_or("")),
        guid = escape(&description.guid),
        version = escape(description.version.as_deref().unwrap_or("")),
        categories = categories.join(""),
    )
}
