//! Diagnostic codes of dataset files (E06xx): the JSON lines `irsc cpg` writes and `export` and
//! `merge` read.

use crate::diag::{Code, Severity};

pub static INVALID_ROW: Code = Code {
    code: "E0601",
    name: "dataset-invalid-row",
    severity: Severity::Error,
    summary: "a line of a dataset file is not a dataset row",
    why: "Every line of a dataset file is one JSON object with the fields docs/reference/dataset.md \
          lists, as `irsc cpg` writes them. A line that is not JSON, or lacks a field, or has a \
          field of the wrong kind, cannot be exported or merged; guessing what it meant would put \
          a wrong row into the data a rule learner trusts.",
    example: "{\"id\": \"serving/n=1,goal_at=counter,tray_at=counter\", \"label\": 1}",
    fix: "# regenerate the file, or the rows, with irsc cpg",
};

pub static TORN_ROW: Code = Code {
    code: "E0602",
    name: "dataset-torn-row",
    severity: Severity::Error,
    summary: "a dataset file ends in the middle of a row",
    why: "`irsc cpg` appends each row as one line ending in a newline. A last line without its \
          newline is what a run killed while writing leaves behind: the row may be cut short, so \
          it is not read. `irsc cpg --resume` with the same arguments removes the torn line and \
          computes the row again.",
    example: "{\"id\": \"serving/n=1,goal_at=counter,tray_at=counter\", \"seq\": 0, \"ta",
    fix: "# irsc cpg DOMAIN FAMILY... -o FILE.jsonl --resume",
};

pub static CONFLICTING_ROWS: Code = Code {
    code: "E0603",
    name: "dataset-conflicting-rows",
    severity: Severity::Error,
    summary: "two dataset rows have the same id but different contents",
    why: "A row's id names its scenario, and generation is deterministic, so two rows with one id \
          are either copies (kept once) or come from runs with different inputs, seeds or effort \
          kinds. Merging those would mix datasets silently.",
    example: "# shard 1 of a run with --seed 0 and shard 2 of a run with --seed 1",
    fix: "# merge the shards of one run: the same DOMAIN, FAMILY files and options in every shard",
};

pub static UNSUPPORTED_VERSION: Code = Code {
    code: "E0604",
    name: "dataset-unsupported-version",
    severity: Severity::Error,
    summary: "a dataset row has a schema version this irsc does not know",
    why: "The meaning of a row's fields is fixed per schema version (docs/reference/dataset.md). \
          A row from a newer irsc may use fields differently, and a row from an older one lacks \
          fields this version needs (version 2 added `budget_memory`), so neither is read as if \
          it were the version this irsc writes.",
    example: "{\"id\": \"serving/n=1,goal_at=counter,tray_at=counter\", \"version\": 99, ...}",
    fix: "# read the file with the irsc that wrote it, or regenerate it",
};

pub static DUPLICATE_ROW: Code = Code {
    code: "E0605",
    name: "dataset-duplicate-row",
    severity: Severity::Error,
    summary: "a dataset file has two rows with one id",
    why: "A dataset file holds one row per scenario. Two rows with one id in one file, identical \
          or not, are what two runs writing into the same file leave behind; a learner reading \
          both would count that scenario twice. `irsc cpg export`, `irsc cpg merge` and \
          `irsc cpg --resume` refuse the file rather than pick one of the rows.",
    example: "{\"id\": \"serving/n=1,goal_at=counter,tray_at=counter\", ...}\n{\"id\": \"serving/n=1,goal_at=counter,tray_at=counter\", ...}",
    fix: "# regenerate the file with one run: irsc cpg DOMAIN FAMILY... -o FILE.jsonl --force",
};

/// A scenario whose effort, ITE or a distance is not a finite number.
pub static NOT_FINITE: Code = Code {
    code: "E0606",
    name: "effort-not-finite",
    severity: Severity::Error,
    summary: "a scenario's effort or a distance is not a finite number",
    why: "A row holds efforts, the ITE and the label computed from them; JSON cannot hold an \
          infinite value or NaN, and a label from one would be meaningless. A scene coordinate \
          or size so large that distances overflow gives one; `irsc cpg` stops at that \
          scenario (exit status 1) with the rows before it kept for `--resume`.",
    example: "body tray at (1e308, 0, 0) size (0.4, 0.3, 0.02)",
    fix: "body tray at (1.0, 0, 0) size (0.4, 0.3, 0.02)",
};

pub static ALL: &[&Code] =
    &[&INVALID_ROW, &TORN_ROW, &CONFLICTING_ROWS, &UNSUPPORTED_VERSION, &DUPLICATE_ROW, &NOT_FINITE];
