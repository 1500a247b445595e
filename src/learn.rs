//! Rule learning: rows of the counterfactual dataset become a typed model of rules, which the
//! compiler half writes as a `.irs` file the decision interprets exactly as the model predicts.
//!
//! ```text
//!  rows (cpg::store) ─► table (rule-condition columns, labels) ─► learner (rrl, carl, …) ─► model
//!                                                                    model ─► .irs (printer)
//! ```
//!
//! [`table::Table`] is what every learner reads and [`model::Model`] what every learner returns:
//! a learner knows neither rows nor rule syntax, and the emitted file knows no learner.

pub mod carl;
pub mod codes;
pub mod emit;
pub mod model;
pub mod ors;
pub mod pool;
pub mod rrl;
pub mod split;
pub mod table;

/// A learner's progress after an epoch: `epoch` of `epochs` (from 1), its training loss (RRL's
/// mean over the epoch's batches; CARL calls each Adam step an epoch). One type, so that the
/// command's progress bar serves every learner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Epoch {
    pub epoch: usize,
    pub epochs: usize,
    pub loss: f64,
}
