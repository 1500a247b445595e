//! Diagnostic codes of output files (E09xx): the one rule every command that writes files
//! follows (docs/reference/cli.md, "Outputs").

use crate::diag::{Code, Severity};

pub static IS_DIRECTORY: Code = Code {
    code: "E0901",
    name: "output-is-directory",
    severity: Severity::Error,
    summary: "`-o FILE` names a directory",
    why: "`-o FILE` always names one file. Writing into a directory that happens to be there, or \
          replacing it, would put the output somewhere the command line does not say; `--force` \
          replaces files, never directories.",
    example: "# irsc cpg merge a.jsonl b.jsonl -o data/",
    fix: "# irsc cpg merge a.jsonl b.jsonl -o data/merged.jsonl",
};

pub static EXISTS: Code = Code {
    code: "E0902",
    name: "output-exists",
    severity: Severity::Error,
    summary: "the output file exists and neither `--force` nor `--resume` was given",
    why: "An output file may hold hours of work (a dataset, a plan someone checked). It is replaced \
          only when the command line says so with `--force`, or continued with `--resume` where \
          the command can continue it.",
    example: "# irsc cpg domain.irsd serving.irsp -o serving.jsonl   (serving.jsonl exists)",
    fix: "# irsc cpg domain.irsd serving.irsp -o serving.jsonl --resume",
};

pub static NOT_A_DIRECTORY: Code = Code {
    code: "E0903",
    name: "output-dir-is-file",
    severity: Severity::Error,
    summary: "`--out-dir DIR` names a file",
    why: "`--out-dir DIR` names the folder a command writes several files into. A file of that \
          name is not replaced by a folder: it may be the output of another command.",
    example: "# irsc pddl export domain.irsd --out-dir domain.pddl",
    fix: "# irsc pddl export domain.irsd --out-dir pddl",
};

pub static SEVERAL_FILES: Code = Code {
    code: "E0904",
    name: "output-several-files",
    severity: Severity::Error,
    summary: "`-o FILE` given to a command that writes several files",
    why: "`-o FILE` names one file, so a command that writes several (RRL's `.data`/`.info`, a \
          knowledge graph's splits, a PDDL domain with its problems) takes the folder to write \
          them into with `--out-dir DIR` instead. Making a directory named like a file \
          (`-o data.csv` as a folder) surprised every reader.",
    example: "# irsc cpg export serving.jsonl --to rrl -o serving.data",
    fix: "# irsc cpg export serving.jsonl --to rrl --out-dir rrl",
};

pub static IN_USE: Code = Code {
    code: "E0905",
    name: "output-in-use",
    severity: Severity::Error,
    summary: "another run is writing the output file",
    why: "Two runs appending to one dataset file interleave their rows: the file ends with \
          duplicated rows, and every reader of it is misled. A run holds an advisory lock on its \
          output for as long as it writes; a second run on the same file is refused and told \
          which run holds it. The lock dies with the process that holds it, so a killed run \
          never blocks the next one.",
    example: "# irsc cpg domain.irsd serving.irsp -o serving.jsonl   (twice at the same time)",
    fix: "# wait for the other run, or give this one another output file (or a --shard of its own)",
};

pub static ALL: &[&Code] = &[&IS_DIRECTORY, &EXISTS, &NOT_A_DIRECTORY, &SEVERAL_FILES, &IN_USE];
