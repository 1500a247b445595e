//! The CSV export: one table, a row per labelled scenario, RFC 4180 quoting.

use crate::cpg::export::{number, ExportFile, Kind, Table};

/// The fixed columns before the features.
const LEADING: [&str; 2] = ["id", "task"];
/// The fixed columns after the features.
const TRAILING: [&str; 4] = ["effort_without", "effort_with", "ite", "label"];

pub(super) fn files(table: &Table<'_>, stem: &str) -> Vec<ExportFile> {
    let mut text = String::new();
    let header = LEADING
        .iter()
        .copied()
        .chain(table.columns.iter().map(|column| column.name.as_str()))
        .chain(TRAILING.iter().copied());
    line(&mut text, header);
    for labelled in &table.rows {
        let row = labelled.row;
        let features = table.columns.iter().map(|column| match column.kind {
            Kind::Binary => String::from(if labelled.holds(column) { "1" } else { "0" }),
            Kind::Number => labelled.number(column).map(number).unwrap_or_default(),
        });
        let optional = |value: Option<f64>| value.map(number).unwrap_or_default();
        let cells: Vec<String> = [row.id.clone(), row.task.clone()]
            .into_iter()
            .chain(features)
            .chain([
                optional(row.effort_without),
                optional(row.effort_with),
                optional(row.ite),
                String::from(if labelled.positive { "1" } else { "0" }),
            ])
            .collect();
        line(&mut text, cells.iter().map(String::as_str));
    }
    vec![ExportFile { name: format!("{stem}.csv"), text }]
}

/// Appends one record, its fields separated by commas, ending in `\n`.
fn line<'a>(out: &mut String, fields: impl Iterator<Item = &'a str>) {
    for (position, value) in fields.enumerate() {
        if position > 0 {
            out.push(',');
        }
        field(out, value);
    }
    out.push('\n');
}

/// Appends one field, quoted (with quotes doubled) when it holds a comma, a quote or a line
/// break, as RFC 4180 asks; a field with leading or trailing spaces is quoted too, so that no
/// reader trims it.
fn field(out: &mut String, value: &str) {
    let quote = value.contains([',', '"', '\n', '\r']) || value.starts_with(' ') || value.ends_with(' ');
    if quote {
        out.push('"');
        out.push_str(&value.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(value);
    }
}
