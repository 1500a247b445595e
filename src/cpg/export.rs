//! Dataset exports: a dataset's rows as a CSV table, as RRL's `.data`/`.info` pair, or as a
//! knowledge graph in CARL's layout (docs/reference/dataset.md, section "Exports").
//!
//! ```text
//!  rows ─► labelled rows (label None: skipped) ─► feature columns (union, first-seen order)
//!                                                  ├─► csv: one table
//!                                                  ├─► rrl: .data + .info + .features.tsv
//!                                                  └─► kg: facts + labels split train/valid/test
//! ```
//!
//! Every export is a pure function of the rows (and, for the graph's splits, the seed), so the
//! same input gives byte-identical files; the caller writes them.

mod csv;
mod kg;
mod rrl;

pub use crate::kg::dataset::entity;

use std::collections::BTreeMap;
use std::fmt;

use crate::cpg::row::{Feature, Row};

/// The formats `irsc cpg export --to` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// `<stem>.csv`: one table, a row per scenario.
    Csv,
    /// `<stem>.data`, `<stem>.info`, `<stem>.features.tsv`: RRL's input.
    Rrl,
    /// `facts.txt`, `facts.txt.inv`, `entities.txt`, `relations.txt`, `labels.txt`,
    /// `train.txt`, `valid.txt`, `test.txt`: CARL's input.
    Kg,
}

impl Format {
    /// The names `--to` takes, in the order of the variants.
    pub const NAMES: [&'static str; 3] = ["csv", "rrl", "kg"];
}

impl std::str::FromStr for Format {
    type Err = String;

    fn from_str(name: &str) -> Result<Format, String> {
        match name {
            "csv" => Ok(Format::Csv),
            "rrl" => Ok(Format::Rrl),
            "kg" => Ok(Format::Kg),
            _ => Err(format!("unknown export format `{name}`; the formats are `csv`, `rrl` and `kg`")),
        }
    }
}

/// One file of an export: its name inside the output directory and its whole text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExportFile {
    pub name: String,
    pub text: String,
}

/// What an export produced.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Exported {
    pub files: Vec<ExportFile>,
    /// The rows exported: those with a label.
    pub rows: usize,
    /// The rows without a label (no plan found on one side), which no export includes.
    pub skipped: usize,
    /// The features the format could not represent and left out, in column order (e.g. RRL's
    /// numbers some rows lack, the graph's distances); empty for CSV.
    pub left_out: Vec<String>,
}

/// Why rows could not be exported.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ExportError {
    /// One feature name holds a number in some rows and a fact in others.
    MixedKinds { feature: String },
    /// A feature's name is made of characters the format cannot keep only.
    EmptyName { feature: String },
    /// Two features' names become one name once sanitised.
    NameCollision { first: String, second: String, sanitised: String },
    /// A feature's sanitised name would be read as something else: `why` says what.
    ReservedName { feature: String, name: String, why: &'static str },
    /// Two rows become one entity of the graph.
    EntityCollision { first: String, second: String, entity: String },
    /// A row becomes the entity of a value (`positive`, `count_o_item=2`).
    ValueEntity { id: String, entity: String },
    /// A label other than 0 and 1.
    InvalidLabel { id: String, label: u8 },
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExportError::MixedKinds { feature } => {
                write!(f, "feature `{feature}` is a number in some rows and true or false in others")
            }
            ExportError::EmptyName { feature } => {
                write!(f, "feature `{feature}` has no letter or digit to name it by")
            }
            ExportError::NameCollision { first, second, sanitised } => {
                write!(f, "features `{first}` and `{second}` both become `{sanitised}`")
            }
            ExportError::ReservedName { feature, name, why } => {
                write!(f, "feature `{feature}` would be named `{name}`, {why}")
            }
            ExportError::EntityCollision { first, second, .. } if first == second => {
                write!(f, "two rows have the id `{first}`")
            }
            ExportError::EntityCollision { first, second, entity } => {
                write!(f, "`{first}` and `{second}` both become entity `{entity}`")
            }
            ExportError::ValueEntity { id, entity } => {
                write!(f, "row `{id}` would be entity `{entity}`, which the graph uses for a value")
            }
            ExportError::InvalidLabel { id, label } => write!(f, "row `{id}` has label `{label}`, not 0 or 1"),
        }
    }
}

impl std::error::Error for ExportError {}

/// Exports `rows` in `format`; `stem` names the CSV and RRL files (`serving` for
/// `serving.jsonl`), `seed` drives the graph's train/valid/test split.
pub fn export(rows: &[Row], format: Format, stem: &str, seed: u64) -> Result<Exported, ExportError> {
    let table = Table::new(rows)?;
    let skipped = rows.len() - table.rows.len();
    let (files, left_out) = match format {
        Format::Csv => (csv::files(&table, stem), Vec::new()),
        Format::Rrl => rrl::files(&table, stem)?,
        Format::Kg => kg::files(&table, seed)?,
    };
    Ok(Exported { files, rows: table.rows.len(), skipped, left_out })
}

/// Whether a feature column holds facts or numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Binary,
    Number,
}

/// A feature column: its name, kind and how many exported rows have it.
#[derive(Clone, Debug)]
struct Column {
    name: String,
    kind: Kind,
    present: usize,
}

/// A labelled row with its features looked up by name.
struct Labelled<'a> {
    row: &'a Row,
    positive: bool,
    features: BTreeMap<&'a str, Feature>,
}

impl Labelled<'_> {
    /// The row's value of a binary column: closed world, so a fact the row lacks is false.
    fn holds(&self, column: &Column) -> bool {
        matches!(self.features.get(column.name.as_str()), Some(Feature::Binary(true)))
    }

    /// The row's value of a numeric column, `None` when the row lacks it.
    fn number(&self, column: &Column) -> Option<f64> {
        match self.features.get(column.name.as_str()) {
            Some(Feature::Number(value)) => Some(*value),
            _ => None,
        }
    }
}

/// The labelled rows and the union of their feature columns, in first-seen order.
struct Table<'a> {
    rows: Vec<Labelled<'a>>,
    columns: Vec<Column>,
}

impl<'a> Table<'a> {
    fn new(rows: &'a [Row]) -> Result<Table<'a>, ExportError> {
        let mut labelled = Vec::new();
        let mut columns: Vec<Column> = Vec::new();
        let mut index: BTreeMap<&'a str, usize> = BTreeMap::new();
        for row in rows {
            let positive = match row.label {
                None => continue,
                Some(0) => false,
                Some(1) => true,
                Some(label) => return Err(ExportError::InvalidLabel { id: row.id.clone(), label }),
            };
            let mut features = BTreeMap::new();
            for (name, value) in row.features.iter() {
                // A name given twice in one row keeps its first value, as `Ordered::get` does.
                if features.contains_key(name) {
                    continue;
                }
                features.insert(name, *value);
                let kind = match value {
                    Feature::Binary(_) => Kind::Binary,
                    Feature::Number(_) => Kind::Number,
                };
                let position = *index.entry(name).or_insert_with(|| {
                    columns.push(Column { name: name.to_string(), kind, present: 0 });
                    columns.len() - 1
                });
                if let Some(column) = columns.get_mut(position) {
                    if column.kind != kind {
                        return Err(ExportError::MixedKinds { feature: name.to_string() });
                    }
                    column.present += 1;
                }
            }
            labelled.push(Labelled { row, positive, features });
        }
        Ok(Table { rows: labelled, columns })
    }
}

/// A feature name as RRL and CARL can read it: every character other than an ASCII letter or
/// digit becomes `_`, runs of `_` become one, and `_` at either end is dropped, so
/// `init on(kitchen_counter, obj0)` becomes `init_on_kitchen_counter_obj0`. RRL splits `.info`
/// lines at spaces and `.data` lines at commas; CARL joins a rule's relations with `|` and its
/// body to its head with `-`, and splits them there again, so none of these may stay.
pub fn sanitise(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for c in name.chars() {
        let c = if c.is_ascii_alphanumeric() { c } else { '_' };
        if c == '_' && (out.is_empty() || out.ends_with('_')) {
            continue;
        }
        out.push(c);
    }
    while out.ends_with('_') {
        out.pop();
    }
    out
}

/// Sanitises the names of `columns`, refusing empty names, names that collide with each other
/// and names `reserved` says why it refuses.
fn sanitised_names(
    columns: &[&Column],
    reserved: impl Fn(&str) -> Option<&'static str>,
) -> Result<Vec<String>, ExportError> {
    let mut seen: BTreeMap<String, &str> = BTreeMap::new();
    let mut names = Vec::with_capacity(columns.len());
    for column in columns {
        let name = sanitise(&column.name);
        if name.is_empty() {
            return Err(ExportError::EmptyName { feature: column.name.clone() });
        }
        if let Some(why) = reserved(&name) {
            return Err(ExportError::ReservedName { feature: column.name.clone(), name, why });
        }
        if let Some(first) = seen.insert(name.clone(), &column.name) {
            return Err(ExportError::NameCollision {
                first: first.to_string(),
                second: column.name.clone(),
                sanitised: name,
            });
        }
        names.push(name);
    }
    Ok(names)
}

/// A number as Rust's shortest text that reads back as the same `f64`.
fn number(value: f64) -> String {
    format!("{value}")
}
