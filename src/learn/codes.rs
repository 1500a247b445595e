//! Diagnostic codes of rule learning (E10xx): `irsc learn` and `irsc rules diff` failures that
//! concern the data or the task rather than a place in a file.

use crate::diag::{Code, Severity};

pub static TASK_NOT_FOUND: Code = Code {
    code: "E1001",
    name: "learn-task-not-found",
    severity: Severity::Error,
    summary: "the domain of a task in the dataset cannot be found",
    why: "A learnt rule file is checked against its task's domain and problems before it is \
          written, and rows are decided on their members: both need the task's files. They are \
          looked up beside the dataset (`domain.irsd` in the dataset's folder or an ancestor, or \
          `domains/TASK/domain.irsd` below one), then among the bundled tasks.",
    example: "# irsc learn /tmp/mine.jsonl --learner rrl -o mine.irs   (task `mine` has no domain nearby)",
    fix: "# keep the dataset in the task's folder: domains/mine/data/mine.jsonl beside domains/mine/domain.irsd",
};

pub static NO_LABELLED_ROWS: Code = Code {
    code: "E1002",
    name: "learn-no-labelled-rows",
    severity: Severity::Error,
    summary: "a task of the dataset has no labelled row to learn from (or the data no row at all)",
    why: "A row is labelled when both of its plans were found; a task whose rows all lack a \
          label (every plan unsolvable or out of budget), or data without any row (empty \
          files), gives a learner nothing to learn.",
    example: "# irsc learn unsolved.jsonl --learner rrl -o rules.irs",
    fix: "# regenerate the dataset with a larger budget: irsc cpg ... --budget-nodes 1000000",
};

pub static AUXILIARY_COUNT: Code = Code {
    code: "E1003",
    name: "learn-auxiliary-count",
    severity: Severity::Error,
    summary: "a task's domain does not declare exactly one auxiliary",
    why: "A dataset row's label says whether the auxiliary objects paid off together, so a \
          learnt rule decides one auxiliary declaration; with none there is nothing to decide, \
          with several the label does not say which one paid off.",
    example: "# irsc learn two_aux.jsonl --learner rrl -o rules.irs",
    fix: "# learn from a domain with one `auxiliary` declaration",
};

pub static ALL: &[&Code] = &[&TASK_NOT_FOUND, &NO_LABELLED_ROWS, &AUXILIARY_COUNT];
