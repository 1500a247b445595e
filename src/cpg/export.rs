//! Dataset exports (being written).

use crate::cpg::row::Row;

pub enum Format {
    Csv,
    Rrl,
    Kg,
}
pub struct ExportFile {
    pub name: String,
    pub text: String,
}
pub struct Exported {
    pub files: Vec<ExportFile>,
    pub rows: usize,
    pub skipped: usize,
}
#[derive(Debug)]
pub struct ExportError;
impl std::fmt::Display for ExportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("exports are not written yet")
    }
}
pub fn export(_rows: &[Row], _format: Format, _stem: &str, _seed: u64) -> Result<Exported, ExportError> {
    Err(ExportError)
}
