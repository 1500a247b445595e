//! The RRL export: `<stem>.data` (comma-separated, no header, class last), `<stem>.info` (one
//! `name discrete|continuous` line per column, then `LABEL_POS -1`) and `<stem>.features.tsv`
//! (column → sanitised name → feature), as RRL's `read_csv` and `read_info` read them.
//!
//! Columns are named by their 1-based position, as in the reference's and RRL's own datasets,
//! so a learned literal reads `7_obj0_on_table_north` and the features table maps it back.

use std::fmt::Write as _;

use crate::cpg::export::{number, sanitised_names, Column, ExportError, ExportFile, Kind, Table};

pub(super) fn files(table: &Table<'_>, stem: &str) -> Result<(Vec<ExportFile>, Vec<String>), ExportError> {
    // RRL fills a missing continuous value with the column's mean, which would invent values
    // for rows of tasks that do not have the feature at all; such numbers are left out.
    let (kept, left_out): (Vec<&Column>, Vec<&Column>) =
        table.columns.iter().partition(|column| column.kind == Kind::Binary || column.present == table.rows.len());
    let names = sanitised_names(&kept, |_| None)?;

    let mut data = String::new();
    for labelled in &table.rows {
        for (column, name) in kept.iter().zip(&names) {
            match column.kind {
                Kind::Binary if labelled.holds(column) => data.push_str(name),
                Kind::Binary => {
                    data.push_str("inv_");
                    data.push_str(name);
                }
                Kind::Number => data.push_str(&labelled.number(column).map(number).unwrap_or_default()),
            }
            data.push(',');
        }
        data.push_str(if labelled.positive { "positive" } else { "negative" });
        data.push('\n');
    }

    let mut info = String::new();
    let mut features = String::from("column\tname\tfeature\tkind\n");
    for (position, (column, name)) in kept.iter().zip(&names).enumerate() {
        let kind = match column.kind {
            Kind::Binary => "discrete",
            Kind::Number => "continuous",
        };
        let _ = writeln!(info, "{} {kind}", position + 1);
        let _ = writeln!(features, "{}\t{name}\t{}\t{kind}", position + 1, one_line(&column.name));
    }
    info.push_str("class discrete\nLABEL_POS -1\n");
    for column in &left_out {
        let _ = writeln!(features, "# left out (a number some rows lack): {}", one_line(&column.name));
    }

    let files = vec![
        ExportFile { name: format!("{stem}.data"), text: data },
        ExportFile { name: format!("{stem}.info"), text: info },
        ExportFile { name: format!("{stem}.features.tsv"), text: features },
    ];
    Ok((files, left_out.iter().map(|column| column.name.clone()).collect()))
}

/// A feature name on one line of a TSV file: control characters (tabs, line breaks), which no
/// generated name has, become spaces.
fn one_line(name: &str) -> String {
    name.chars().map(|c| if c.is_control() { ' ' } else { c }).collect()
}
