//! Diagnostic codes of the driver (E04xx): file discovery and domain lookup.

use crate::diag::{Code, Severity};

/// A problem or rule file names a domain that none of the searched places declares.
pub static UNKNOWN_DOMAIN: Code = Code {
    code: "E0401",
    name: "unknown-domain",
    severity: Severity::Error,
    summary: "a problem or rule file names a domain that cannot be found",
    why: "A problem or rule file is checked against the domain it names in its header. The \
          domain is looked up in the file given with `--domain`, then among the loaded files, \
          the `.irsd` files and a `domain.pddl` in the same folder, then in `domains/*/*.irsd` \
          below the current directory and below each ancestor of the file's folder. Without its \
          domain nothing in the file can be resolved, so the file is not checked further.",
    example: "rules starter for servng\n\nrule many: use tray\n  when count(o: item) >= 2",
    fix: "rules starter for serving\n\nrule many: use tray\n  when count(o: item) >= 2",
};

/// A file is not valid UTF-8.
pub static INVALID_UTF8: Code = Code {
    code: "E0402",
    name: "invalid-utf8",
    severity: Severity::Error,
    summary: "a source file is not valid UTF-8 text",
    why: "Domain, problem and rule files are UTF-8 text. A file with a byte sequence that is not \
          UTF-8 (a binary file, or text saved in another encoding) cannot be parsed; it is \
          skipped and the position of the first invalid sequence is reported.",
    example: "domain serving  # followed by the byte 0xff",
    fix: "domain serving  # the same text, saved as UTF-8",
};

/// A problem or rule file names a different domain than the one given with `--domain`.
pub static DOMAIN_MISMATCH: Code = Code {
    code: "E0403",
    name: "domain-mismatch",
    severity: Severity::Error,
    summary: "a file names a different domain than the one given with `--domain` or as DOMAIN",
    why: "With `--domain PATH` every problem and rule file is checked against that domain, and \
          `irsc plan`, `validate` and `cpg` use the domain file given as their DOMAIN argument. \
          A file whose header names another domain would only produce a cascade of misleading \
          resolution errors, so it is reported once and not checked further.",
    example: "# irsc check --domain domains/serving/domain.irsd rules/pouring.irs\nrules pouring for pouring",
    fix: "# irsc check --domain domains/pouring/domain.irsd rules/pouring.irs\nrules pouring for pouring",
};

/// Two loaded domain files declare the same domain name.
pub static DUPLICATE_DOMAIN: Code = Code {
    code: "E0404",
    name: "duplicate-domain",
    severity: Severity::Error,
    summary: "two loaded domain files declare the same domain name",
    why: "Problem and rule files find their domain by name, so the name must identify one \
          domain file. The first file in path order is used; the other one is not checked.",
    example: "# a/domain.irsd\ndomain serving\n\n# b/domain.irsd\ndomain serving",
    fix: "# a/domain.irsd\ndomain serving\n\n# b/domain.irsd\ndomain serving_variant",
};

/// A file is larger than irsc reads.
pub static FILE_TOO_LARGE: Code = Code {
    code: "E0405",
    name: "file-too-large",
    severity: Severity::Error,
    summary: "a source file is larger than the 20 MiB irsc reads",
    why: "Every input is read, checked and accepted or rejected in time roughly linear in its \
          size; the size itself is bounded so that no input (a log file named by mistake, a \
          link to `/dev/zero`) can take unbounded time or memory. At most 20 MiB of a file are \
          read: a larger file is skipped and the other files are still checked.",
    example: "# irsc check huge.irsd   (a 30 MB file)",
    fix: "# split the file: one domain per file, a family's members in several problem files",
};

/// A directory where a command expects a file.
pub static NOT_A_FILE: Code = Code {
    code: "E0406",
    name: "not-a-file",
    severity: Severity::Error,
    summary: "a directory was given where a file is expected",
    why: "`irsc check` and `irsc fmt` walk directories, but a command's DOMAIN and PROBLEM \
          arguments and `--domain` name one file each: walking a folder there would pick \
          whichever files it holds. This is a usage error (exit status 2).",
    example: "irsc plan domains/serving domains/serving/serving.irsp",
    fix: "irsc plan domains/serving/domain.irsd domains/serving/serving.irsp",
};

/// A problem file where the domain argument is expected, and a domain file after it.
pub static ARGUMENTS_SWAPPED: Code = Code {
    code: "E0407",
    name: "arguments-swapped",
    severity: Severity::Error,
    summary: "the domain and problem arguments are in the wrong order",
    why: "`irsc plan`, `irsc validate`, `irsc cpg` and `irsc pddl export` take the domain \
          first and then the problem. Given the other way round the command would read each \
          file as the other's argument; it stops with a usage error (exit status 2) instead.",
    example: "irsc plan domains/serving/serving.irsp domains/serving/domain.irsd",
    fix: "irsc plan domains/serving/domain.irsd domains/serving/serving.irsp",
};

/// A file or folder could not be read.
pub static CANNOT_READ: Code = Code {
    code: "E0410",
    name: "cannot-read",
    severity: Severity::Error,
    summary: "a file or folder could not be read",
    why: "A missing path, a file without read permission or a device that fails cannot be \
          checked; the command stops with an IO error (exit status 2) and names the path and \
          the operating system's reason, rather than checking the other files as if the path \
          had not been given.",
    example: "irsc check domains/servng/domain.irsd",
    fix: "irsc check domains/serving/domain.irsd",
};

/// A file could not be written.
pub static CANNOT_WRITE: Code = Code {
    code: "E0411",
    name: "cannot-write",
    severity: Severity::Error,
    summary: "a file could not be written",
    why: "Outputs are written atomically (a temporary file renamed over the target), so a \
          failed write leaves the old file as it was; the command stops with an IO error (exit \
          status 2) naming the path and the operating system's reason (a full disk, a folder \
          without write permission).",
    example: "irsc fmt --write /read-only/rules.irs",
    fix: "# make the folder writable, or free space on the disk",
};

/// A command line that is not a valid call.
pub static USAGE: Code = Code {
    code: "E0412",
    name: "usage-error",
    severity: Severity::Error,
    summary: "the command line is not a valid call of `irsc`",
    why: "An unknown flag or subcommand, a missing argument, a value of the wrong form or a \
          combination of options that contradict each other cannot be run as asked; the \
          command stops before any work with exit status 2, and the help line or `irsc \
          COMMAND --help` shows the accepted forms.",
    example: "irsc check --frobnicate rules/serving.irs",
    fix: "irsc check rules/serving.irs",
};

/// A file given by name whose extension irsc does not read.
pub static NOT_A_SOURCE: Code = Code {
    code: "E0413",
    name: "not-a-source-file",
    severity: Severity::Error,
    summary: "a file given by name is not a domain, problem or rule file",
    why: "irsc reads files by their extension: `.irsd` domains, `.irsp` problems, `.irs` rule \
          files and `.pddl` PDDL domains and problems. Another file named explicitly is more \
          likely a mistake than something to skip, so it is a usage error (exit status 2); in \
          a folder such files are skipped.",
    example: "irsc check notes.txt",
    fix: "irsc check rules/serving.irs",
};

/// A folder with nothing in it to check.
pub static NO_FILES: Code = Code {
    code: "W0414",
    name: "no-files-to-check",
    severity: Severity::Warning,
    summary: "a folder holds no domain, problem or rule file",
    why: "`irsc check DIR` walks the folder for `.irsd`, `.irsp` and `.irs` files; a folder \
          without any (a typo in the path, files not yet written, only `.pddl` files, which \
          folders are not searched for) would otherwise pass with `checked 0 files` as if it \
          had been checked.",
    example: "irsc check empty/",
    fix: "irsc check domains/serving/",
};

/// An internal error: a bug in irsc.
pub static INTERNAL: Code = Code {
    code: "E0415",
    name: "internal-error",
    severity: Severity::Error,
    summary: "irsc failed in a way that is a bug in irsc",
    why: "An invariant of irsc did not hold (a formatter that would change a file's meaning, a \
          found plan the validator rejects, output that cannot be serialised). The command stops \
          with exit status 2 and writes nothing; please report the command line and its inputs.",
    example: "# internal error: formatting `rules.irs` would change its meaning",
    fix: "# report the command line and the input files",
};

/// Every code this stage can report.
pub static ALL: &[&Code] = &[
    &UNKNOWN_DOMAIN,
    &INVALID_UTF8,
    &DOMAIN_MISMATCH,
    &DUPLICATE_DOMAIN,
    &FILE_TOO_LARGE,
    &NOT_A_FILE,
    &ARGUMENTS_SWAPPED,
    &CANNOT_READ,
    &CANNOT_WRITE,
    &USAGE,
    &NOT_A_SOURCE,
    &NO_FILES,
    &INTERNAL,
];

/// `E0406 not-a-file:`, the start of a usage error's message.
pub fn label(code: &Code) -> String {
    format!("{} {}:", code.code, code.name)
}
