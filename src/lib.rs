//! irs: Interpretable Responsibility Sharing for task-and-motion planning.
//!
//! The crate is a compiler and interpreter for three small languages (domains `.irsd`,
//! problems `.irsp`, rules `.irs`) plus the planner that uses them. Data flows one way:
//!
//! ```text
//!  source ─► syntax ─► AST ─► lower ─► Lowered ─┬─► check ─► diagnostics
//!                 │                             ├─► kg::build ─► kg::KnowledgeGraph
//!                 │                             └─► decide ─► plan ─► cpg (the counterfactual dataset)
//!                 └─► fmt ─► canonical text (re-parsed and compared before it is returned)
//! ```
//!
//! `Lowered` holds the typed IR ([`ir::Domain`], [`ir::RuleSet`]) and the problems' members
//! ([`model::Instance`]); nothing after `lower` reads the syntax tree for planning.
//!
//! The modules are layered, and a module uses only the layers below its own: at the bottom
//! `source` and [`model`] (ground atoms, instances, scene types, plan steps, which every stage
//! shares and none owns), then `diag` (depending on `source` only), the stages, and at the top
//! [`registry`] (every stage's diagnostic codes) and the binary's `cli`. docs/dev/architecture.md,
//! section "Layers", lists every module's layer; a test reads that list and every `crate::` path.
//!
//! Architecture invariants (docs/dev/architecture.md): parsing never panics and never fails
//! outright; every diagnostic has a stable code and a doc entry; the library does no terminal IO;
//! the same inputs give byte-identical outputs.

pub mod check;
pub mod cpg;
pub mod decide;
pub mod diag;
pub mod driver;
pub mod fmt;
pub mod geom;
pub mod hash;
pub mod ir;
pub mod kg;
pub mod learn;
pub mod lgp;
pub mod lower;
pub mod model;
pub mod motion;
pub mod numeric;
pub mod output;
pub mod pddl;
pub mod plan;
pub mod random;
pub mod registry;
pub mod source;
pub mod syntax;
