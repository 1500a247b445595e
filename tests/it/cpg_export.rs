//! Integration tests: dataset exports (`irs::cpg::export`) as CSV, RRL input and a CARL
//! knowledge graph, on rows built here: two serving members (one without `obj1` features),
//! a handover member, and a pouring member without a plan.

use std::collections::BTreeSet;

use irs::cpg::export::{entity, export, sanitise, ExportError, Exported, Format};
use irs::cpg::row::{EffortKind, Feature, Ordered, Row};
use irs::plan::chain::End;
use irs::plan::search::{Algorithm, Heuristic};

use crate::cli::{root, Sandbox};

fn bin(name: &str, value: bool) -> (String, Feature) {
    (name.to_string(), Feature::Binary(value))
}

fn num(name: &str, value: f64) -> (String, Feature) {
    (name.to_string(), Feature::Number(value))
}

fn row(id: &str, task: &str, features: Vec<(String, Feature)>, efforts: Option<(f64, f64)>) -> Row {
    let (problem, _) = id.split_once('/').unwrap_or((id, ""));
    let ite = efforts.map(|(without, with)| with - without);
    Row {
        id: id.to_string(),
        seq: 0,
        task: task.to_string(),
        problem: problem.to_string(),
        params: Ordered::default(),
        auxiliary: vec!["tray".to_string()],
        init: Vec::new(),
        goal: Vec::new(),
        features: Ordered(features),
        outcome_without: End::Found,
        outcome_with: if efforts.is_some() { End::Found } else { End::Budget },
        plan_without: Vec::new(),
        plan_with: Vec::new(),
        effort_without: efforts.map(|(without, _)| without),
        effort_with: efforts.map(|(_, with)| with),
        ite,
        label: ite.map(|ite| u8::from(ite < 0.0)),
        effort_kind: EffortKind::Reference,
        search: Algorithm::Bfs,
        heuristic: Heuristic::Blind,
        budget_nodes: None,
        budget_seconds: None,
        budget_memory: None,
        seed: 0,
        version: 1,
    }
}

/// Three labelled rows of two tasks and one row without a plan.
fn rows() -> Vec<Row> {
    vec![
        row(
            "serving/n=2,goal_at=dining",
            "serving",
            vec![
                bin("obj0 on kitchen_counter", true),
                bin("obj1 on kitchen_counter", true),
                bin("action_pick", true),
                num("count(o: item)", 2.0),
                num("distance(obj0, tray)", 1.25),
            ],
            Some((5.5, 4.25)),
        ),
        // A one-item member: no `obj1` feature, and no distance.
        row(
            "serving/n=1,goal_at=dining",
            "serving",
            vec![bin("obj0 on kitchen_counter", false), bin("action_pick", true), num("count(o: item)", 1.0)],
            Some((2.0, 3.0)),
        ),
        row(
            "handover/env=3",
            "handover",
            vec![
                bin("obj0 on kitchen_counter", true),
                bin("is_helper_exist", true),
                bin("action_pick", true),
                num("count(o: item)", 1.0),
            ],
            Some((4.0, 1.0)),
        ),
        row("pouring/env=0,jug_at=1", "pouring", vec![bin("action_pour", true), num("count(o: item)", 1.0)], None),
    ]
}

fn file<'a>(exported: &'a Exported, name: &str) -> &'a str {
    let names: Vec<&str> = exported.files.iter().map(|f| f.name.as_str()).collect();
    exported.files.iter().find(|f| f.name == name).unwrap_or_else(|| panic!("no `{name}` in {names:?}")).text.as_str()
}

fn lines(text: &str) -> Vec<&str> {
    text.lines().collect()
}

#[test]
fn csv_header_cells_and_quoting() {
    let exported = export(&rows(), Format::Csv, "serving", 0).unwrap();
    assert_eq!((exported.rows, exported.skipped), (3, 1));
    assert_eq!(exported.files.len(), 1);
    let expected = "\
id,task,obj0 on kitchen_counter,obj1 on kitchen_counter,action_pick,count(o: item),distance(obj0, tray),is_helper_exist,effort_without,effort_with,ite,label
\"serving/n=2,goal_at=dining\",serving,1,1,1,2,1.25,0,5.5,4.25,-1.25,1
\"serving/n=1,goal_at=dining\",serving,0,0,1,1,,0,2,3,1,0
handover/env=3,handover,1,0,1,1,,1,4,1,-3,1
";
    // The feature with a comma in its name is quoted in the header too.
    let expected = expected.replace("distance(obj0, tray)", "\"distance(obj0, tray)\"");
    assert_eq!(file(&exported, "serving.csv"), expected);
}

#[test]
fn csv_quotes_quotes_and_line_breaks() {
    let mut odd = rows();
    odd.truncate(1);
    odd[0].id = "p/say=\"hi\"".to_string();
    odd[0].task = "two\nlines".to_string();
    let text = export(&odd, Format::Csv, "odd", 0).unwrap().files.remove(0).text;
    let second = text.split_once('\n').unwrap().1;
    assert!(second.starts_with("\"p/say=\"\"hi\"\"\",\"two\nlines\",1,"), "{second}");
}

#[test]
fn csv_reads_into_python() {
    let dir = std::env::temp_dir().join(format!("irs-cpg-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("serving.csv");
    std::fs::write(&path, file(&export(&rows(), Format::Csv, "serving", 0).unwrap(), "serving.csv")).unwrap();
    // pandas when it is installed, else the standard library's csv module: both must see the
    // header's 12 columns, the ids with their commas, and an empty cell as missing.
    let script = r#"
import sys
path = sys.argv[1]
try:
    import pandas as pd
except ImportError:
    import csv
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    assert len(rows) == 4 and all(len(r) == 12 for r in rows), rows
    assert rows[1][0] == "serving/n=2,goal_at=dining", rows[1]
    assert rows[2][6] == "", rows[2]
    print("csv")
else:
    df = pd.read_csv(path)
    assert df.shape == (3, 12), df.shape
    assert df["id"][0] == "serving/n=2,goal_at=dining"
    assert pd.isna(df["distance(obj0, tray)"][1])
    assert df["is_helper_exist"].tolist() == [0, 0, 1]
    print("pandas")
"#;
    match std::process::Command::new("python3").arg("-c").arg(script).arg(&path).output() {
        Err(error) => eprintln!("note: python3 is not available ({error}); the CSV reading check is skipped"),
        Ok(output) => {
            assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
            let reader = String::from_utf8_lossy(&output.stdout);
            if reader.trim() != "pandas" {
                eprintln!("note: pandas is not installed; the CSV was checked with Python's csv module only");
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn rrl_files() {
    let exported = export(&rows(), Format::Rrl, "serving", 0).unwrap();
    let names: Vec<&str> = exported.files.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["serving.data", "serving.info", "serving.features.tsv"]);
    assert_eq!((exported.rows, exported.skipped), (3, 1));
    // The distance is missing in two rows: left out. The count every row has: continuous.
    assert_eq!(exported.left_out, ["distance(obj0, tray)"]);
    assert_eq!(
        file(&exported, "serving.data"),
        "\
obj0_on_kitchen_counter,obj1_on_kitchen_counter,action_pick,2,inv_is_helper_exist,positive
inv_obj0_on_kitchen_counter,inv_obj1_on_kitchen_counter,action_pick,1,inv_is_helper_exist,negative
obj0_on_kitchen_counter,inv_obj1_on_kitchen_counter,action_pick,1,is_helper_exist,positive
"
    );
    assert_eq!(
        file(&exported, "serving.info"),
        "1 discrete\n2 discrete\n3 discrete\n4 continuous\n5 discrete\nclass discrete\nLABEL_POS -1\n"
    );
    assert_eq!(
        file(&exported, "serving.features.tsv"),
        "\
column\tname\tfeature\tkind
1\tobj0_on_kitchen_counter\tobj0 on kitchen_counter\tdiscrete
2\tobj1_on_kitchen_counter\tobj1 on kitchen_counter\tdiscrete
3\taction_pick\taction_pick\tdiscrete
4\tcount_o_item\tcount(o: item)\tcontinuous
5\tis_helper_exist\tis_helper_exist\tdiscrete
# left out (a number some rows lack): distance(obj0, tray)
"
    );
}

#[test]
fn rrl_info_lines_split_into_two_tokens_and_data_has_no_commas_in_values() {
    let exported = export(&rows(), Format::Rrl, "serving", 0).unwrap();
    let info = lines(file(&exported, "serving.info"));
    assert!(info.iter().all(|line| line.split_whitespace().count() == 2), "{info:?}");
    let columns = info.len() - 1;
    for line in lines(file(&exported, "serving.data")) {
        assert_eq!(line.split(',').count(), columns, "{line}");
        assert!(!line.contains(' '), "{line}");
    }
}

#[test]
fn rrl_reads_into_pandas_as_rrl_does() {
    let dir = std::env::temp_dir().join(format!("irs-cpg-export-rrl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for exported in export(&rows(), Format::Rrl, "serving", 0).unwrap().files {
        std::fs::write(dir.join(&exported.name), exported.text).unwrap();
    }
    // RRL's reader: the `.data` file without a header, the columns named by the first token
    // of each `.info` line but the last, whose last token is the class column's position.
    let script = r##"
import sys, os
try:
    import pandas as pd
except ImportError:
    print("no pandas")
    sys.exit(0)
d = sys.argv[1]
info = [line.split() for line in open(os.path.join(d, "serving.info"))]
columns, label_pos = [t[0] for t in info[:-1]], int(info[-1][-1])
df = pd.read_csv(os.path.join(d, "serving.data"), header=None)
df.columns = columns
assert df.shape == (3, 6), df.shape
assert df.iloc[:, label_pos].tolist() == ["positive", "negative", "positive"]
kinds = dict(t for t in info[:-1])
assert df["4"].dtype.kind in "if" and kinds["4"] == "continuous"
assert set(df["1"]) == {"obj0_on_kitchen_counter", "inv_obj0_on_kitchen_counter"}
tsv = pd.read_csv(os.path.join(d, "serving.features.tsv"), sep="\t", comment="#")
assert tsv["column"].tolist() == [1, 2, 3, 4, 5]
assert tsv["feature"][3] == "count(o: item)"
print("pandas")
"##;
    match std::process::Command::new("python3").arg("-c").arg(script).arg(&dir).output() {
        Err(error) => eprintln!("note: python3 is not available ({error}); the RRL reading check is skipped"),
        Ok(output) => {
            assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
            if String::from_utf8_lossy(&output.stdout).trim() != "pandas" {
                eprintln!("note: pandas is not installed; the RRL reading check is skipped");
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sanitising() {
    assert_eq!(sanitise("init on(kitchen_counter, obj0)"), "init_on_kitchen_counter_obj0");
    assert_eq!(sanitise("count(o: item)"), "count_o_item");
    assert_eq!(sanitise("goal not on(a, b)"), "goal_not_on_a_b");
    assert_eq!(sanitise("distance(obj0, tray)"), "distance_obj0_tray");
    assert_eq!(sanitise("action_pick"), "action_pick");
    assert_eq!(sanitise("goal at pick-up.zone"), "goal_at_pick_up_zone");
    assert_eq!(entity("serving/n=3,goal_at=dining"), "serving/n=3,goal_at=dining");
    assert_eq!(entity("p/x=a b\tc"), "p/x=a_b_c");
}

#[test]
fn sanitised_collision_is_an_error() {
    let clash = vec![row("p/a=1", "p", vec![bin("init on(a, b)", true), bin("init on(a,b)", false)], Some((1.0, 2.0)))];
    for format in [Format::Rrl, Format::Kg] {
        let error = export(&clash, format, "p", 0).unwrap_err();
        assert_eq!(
            error,
            ExportError::NameCollision {
                first: "init on(a, b)".to_string(),
                second: "init on(a,b)".to_string(),
                sanitised: "init_on_a_b".to_string(),
            }
        );
        assert_eq!(error.to_string(), "features `init on(a, b)` and `init on(a,b)` both become `init_on_a_b`");
    }
    // The CSV keeps names as they are: no collision.
    assert!(export(&clash, Format::Csv, "p", 0).is_ok());
}

#[test]
fn other_errors() {
    let mixed = vec![
        row("p/a=1", "p", vec![bin("x", true)], Some((1.0, 2.0))),
        row("p/a=2", "p", vec![num("x", 1.0)], Some((1.0, 2.0))),
    ];
    let error = export(&mixed, Format::Csv, "p", 0).unwrap_err();
    assert_eq!(error.to_string(), "feature `x` is a number in some rows and true or false in others");

    let empty = vec![row("p/a=1", "p", vec![bin("()", true)], Some((1.0, 2.0)))];
    assert!(matches!(export(&empty, Format::Rrl, "p", 0), Err(ExportError::EmptyName { .. })));

    let reserved = vec![row("p/a=1", "p", vec![bin("label", true)], Some((1.0, 2.0)))];
    let error = export(&reserved, Format::Kg, "p", 0).unwrap_err();
    assert_eq!(error.to_string(), "feature `label` would be named `label`, the relation the graph gives the labels");
    let inverse = vec![row("p/a=1", "p", vec![bin("goal at inv box", true)], Some((1.0, 2.0)))];
    let error = export(&inverse, Format::Kg, "p", 0).unwrap_err();
    assert_eq!(
        error.to_string(),
        "feature `goal at inv box` would be named `goal_at_inv_box`, which CARL would read as an inverse relation"
    );
    assert!(export(&inverse, Format::Rrl, "p", 0).is_ok());

    let mut twice = rows();
    twice.truncate(1);
    twice.push(twice[0].clone());
    let error = export(&twice, Format::Kg, "p", 0).unwrap_err();
    assert_eq!(error.to_string(), "two rows have the id `serving/n=2,goal_at=dining`");

    let value = vec![row("positive", "p", vec![bin("x", true)], Some((2.0, 1.0)))];
    let error = export(&value, Format::Kg, "p", 0).unwrap_err();
    assert_eq!(error.to_string(), "row `positive` would be entity `positive`, which the graph uses for a value");

    let mut bad = rows();
    bad[0].label = Some(2);
    let error = export(&bad, Format::Csv, "p", 0).unwrap_err();
    assert_eq!(error.to_string(), "row `serving/n=2,goal_at=dining` has label `2`, not 0 or 1");
}

fn triples(text: &str) -> Vec<[&str; 3]> {
    text.lines()
        .map(|line| {
            let parts: Vec<&str> = line.split('\t').collect();
            assert_eq!(parts.len(), 3, "{line:?}");
            [parts[0], parts[1], parts[2]]
        })
        .collect()
}

#[test]
fn kg_entities_facts_and_labels() {
    let exported = export(&rows(), Format::Kg, "serving", 7).unwrap();
    let names: Vec<&str> = exported.files.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "facts.txt",
            "facts.txt.inv",
            "entities.txt",
            "relations.txt",
            "labels.txt",
            "train.txt",
            "valid.txt",
            "test.txt"
        ]
    );
    assert_eq!(exported.left_out, ["distance(obj0, tray)"]);
    let facts = triples(file(&exported, "facts.txt"));
    // One entity per scenario: the heads of the facts are the three labelled rows' ids.
    let heads: BTreeSet<&str> = facts.iter().map(|[h, _, _]| *h).collect();
    assert_eq!(heads, BTreeSet::from(["handover/env=3", "serving/n=1,goal_at=dining", "serving/n=2,goal_at=dining"]));
    // The label is held out of the facts.
    assert!(facts.iter().all(|[_, r, t]| *r != "label" && *t != "positive" && *t != "negative"));
    // Absent binary features are false; an absent count has no triple.
    assert!(facts.contains(&["serving/n=1,goal_at=dining", "obj1_on_kitchen_counter", "obj1_on_kitchen_counter=0"]));
    assert!(facts.contains(&["handover/env=3", "count_o_item", "count_o_item=1"]));
    assert!(facts.iter().all(|[_, r, _]| !r.starts_with("distance")));
    assert_eq!(facts.len(), 3 * 5);
    assert_eq!(
        file(&exported, "facts.txt").lines().next().unwrap(),
        "serving/n=2,goal_at=dining\tobj0_on_kitchen_counter\tobj0_on_kitchen_counter=1"
    );
    assert_eq!(
        lines(file(&exported, "facts.txt.inv"))[..2],
        [
            "serving/n=2,goal_at=dining\tobj0_on_kitchen_counter\tobj0_on_kitchen_counter=1",
            "obj0_on_kitchen_counter=1\tinv_obj0_on_kitchen_counter\tserving/n=2,goal_at=dining",
        ]
    );
    assert_eq!(
        file(&exported, "labels.txt"),
        "\
serving/n=2,goal_at=dining\tlabel\tpositive
serving/n=1,goal_at=dining\tlabel\tnegative
handover/env=3\tlabel\tpositive
"
    );
    assert_eq!(
        file(&exported, "relations.txt"),
        "action_pick\ncount_o_item\nis_helper_exist\nlabel\nobj0_on_kitchen_counter\nobj1_on_kitchen_counter\n"
    );
    let entities = lines(file(&exported, "entities.txt"));
    let mut sorted = entities.clone();
    sorted.sort_unstable();
    assert_eq!(entities, sorted);
    // Every entity of every triple is listed, and nothing else.
    let mut used: BTreeSet<&str> = BTreeSet::new();
    for name in ["facts.txt", "labels.txt"] {
        for [h, _, t] in triples(file(&exported, name)) {
            used.insert(h);
            used.insert(t);
        }
    }
    assert_eq!(entities.into_iter().collect::<BTreeSet<_>>(), used);
    assert!(!file(&exported, "entities.txt").contains(' '));
}

/// The splits of `rows` labelled rows exported with `seed`, as sets of label lines.
fn splits(rows: &[Row], seed: u64) -> (Vec<String>, [BTreeSet<String>; 3]) {
    let exported = export(rows, Format::Kg, "s", seed).unwrap();
    let set = |name| file(&exported, name).lines().map(str::to_string).collect::<BTreeSet<_>>();
    let labels = file(&exported, "labels.txt").lines().map(str::to_string).collect();
    (labels, [set("train.txt"), set("valid.txt"), set("test.txt")])
}

fn many(n: usize) -> Vec<Row> {
    (0..n)
        .map(|i| {
            let ite = if i % 3 == 0 { -1.0 } else { 1.0 };
            row(&format!("p/i={i}"), "p", vec![bin("f", i % 2 == 0)], Some((2.0, 2.0 + ite)))
        })
        .collect()
}

#[test]
fn kg_splits_are_disjoint_cover_the_labels_and_follow_the_seed() {
    let data = many(40);
    let (labels, [train, valid, test]) = splits(&data, 1);
    assert_eq!((train.len(), valid.len(), test.len()), (20, 10, 10));
    assert!(train.is_disjoint(&valid) && train.is_disjoint(&test) && valid.is_disjoint(&test));
    let all: BTreeSet<String> = train.iter().chain(&valid).chain(&test).cloned().collect();
    assert_eq!(all, labels.into_iter().collect::<BTreeSet<_>>());
    assert_eq!(splits(&data, 1).1, [train.clone(), valid.clone(), test.clone()]);
    assert_ne!(splits(&data, 2).1[0], train);
    // Small inputs: the halves round up, nothing is lost.
    for n in 0..6 {
        let (labels, parts) = splits(&many(n), 3);
        let sizes: Vec<usize> = parts.iter().map(BTreeSet::len).collect();
        assert_eq!(sizes.iter().sum::<usize>(), labels.len(), "{n}");
        assert_eq!(sizes[0], n.div_ceil(2), "{n}");
    }
}

#[test]
fn format_names() {
    for (name, format) in Format::NAMES.into_iter().zip([Format::Csv, Format::Rrl, Format::Kg]) {
        assert_eq!(name.parse::<Format>(), Ok(format));
    }
    assert_eq!(
        "json".parse::<Format>(),
        Err("unknown export format `json`; the formats are `csv`, `rrl` and `kg`".to_string())
    );
}

#[test]
fn exports_are_deterministic() {
    for format in [Format::Csv, Format::Rrl, Format::Kg] {
        assert_eq!(export(&rows(), format, "s", 5).unwrap(), export(&rows(), format, "s", 5).unwrap());
    }
}

#[test]
fn no_rows_gives_headers_and_empty_files() {
    let unlabelled = vec![rows().pop().unwrap()];
    for input in [Vec::new(), unlabelled] {
        let skipped = input.len();
        let csv = export(&input, Format::Csv, "s", 0).unwrap();
        assert_eq!((csv.rows, csv.skipped), (0, skipped));
        assert_eq!(file(&csv, "s.csv"), "id,task,effort_without,effort_with,ite,label\n");
        let rrl = export(&input, Format::Rrl, "s", 0).unwrap();
        assert_eq!(file(&rrl, "s.data"), "");
        assert_eq!(file(&rrl, "s.info"), "class discrete\nLABEL_POS -1\n");
        let kg = export(&input, Format::Kg, "s", 0).unwrap();
        assert!(kg.files.iter().all(|f| f.text.is_empty()), "{:?}", kg.files);
    }
}

/// `irsc cpg export` on a dataset `irsc cpg` generated (the bundled handover task, 15 members)
/// writes into the folder exactly the files the library returns, for every format.
#[test]
fn cli_exports_a_generated_dataset() {
    let sandbox = Sandbox::new("cpg-export");
    let domain = root().join("domains/handover/domain.irsd").display().to_string();
    let problem = root().join("domains/handover/handover.irsp").display().to_string();
    let out = sandbox.run(&["cpg", &domain, &problem, "-o", "handover.jsonl"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let rows: Vec<Row> = sandbox.read("handover.jsonl").lines().map(|line| Row::from_line(line).unwrap()).collect();
    assert_eq!(rows.len(), 15);
    for (name, format) in Format::NAMES.into_iter().zip([Format::Csv, Format::Rrl, Format::Kg]) {
        let out = sandbox.run(&["cpg", "export", "handover.jsonl", "--to", name, "--out-dir", name, "--seed", "3"]);
        assert_eq!(out.code, 0, "{}", out.stderr);
        assert!(out.stdout.contains("exported 15 rows"), "{}", out.stdout);
        let expected = export(&rows, format, "handover", 3).unwrap();
        let mut names: Vec<String> = expected.files.iter().map(|file| file.name.clone()).collect();
        names.sort();
        assert_eq!(sandbox.listing(name), names);
        for file in &expected.files {
            assert_eq!(sandbox.read(&format!("{name}/{}", file.name)), file.text, "{name}/{}", file.name);
        }
    }
    assert!(sandbox.read("csv/handover.csv").starts_with("id,task,obj0 on table_north,"));
    // `-o FILE` names the one file of a CSV export.
    let out = sandbox.run(&["cpg", "export", "handover.jsonl", "--to", "csv", "-o", "h.csv"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert_eq!(sandbox.read("h.csv"), sandbox.read("csv/handover.csv"));
    assert_eq!(sandbox.read("kg/labels.txt").lines().count(), 15);
}
