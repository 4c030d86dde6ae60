//! Shards on disk: `harness sweep status` names the present, missing,
//! duplicated and foreign runs; `merge` refuses a gap unless `--partial`;
//! `--resume` keeps a complete shard, refuses another sweep's file, and
//! reuses the finished runs of an interrupted shard's journal (dropping a
//! line cut mid-write), giving the same bytes. Run with `--release`.

mod support;

use std::path::{Path, PathBuf};

use support::{ok, run as harness, scratch, text};

fn spec(efforts: &str) -> String {
    format!(
        "name = \"shards-test\"\nstop_time = 4.0\nvariants = [\"conventional\", \"complemented\"]\n\
         [grid]\n\"controller.Omega_lim\" = [2.0, 3.0]\n\"leg.effort_scale\" = {efforts}\n"
    )
}

fn read(p: PathBuf) -> String {
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn status_merge_and_resume_over_shard_files() {
    let d = scratch("shards");
    std::fs::write(d.join("spec.toml"), spec("[0.8, 1.2]")).unwrap();
    std::fs::write(d.join("other.toml"), spec("[0.8, 1.3]")).unwrap();
    ok(
        harness(&["sweep", "spec.toml", "--out", "full", "--jobs", "2"], &d),
        "harness",
    );
    let full = read(d.join("full/rows.csv"));
    assert_eq!(full.lines().count(), 9);
    for i in [0, 1, 3] {
        let shard = format!("{i}/4");
        ok(
            harness(
                &["sweep", "spec.toml", "--out", "sh", "--shard", &shard],
                &d,
            ),
            "harness",
        );
    }
    ok(
        harness(
            &["sweep", "spec.toml", "--out", "ref", "--shard", "2/4"],
            &d,
        ),
        "harness",
    );

    // A gap: shard 2 (runs 2 and 6) is missing.
    let status = |d: &Path| harness(&["sweep", "status", "sh", "--spec", "spec.toml"], d);
    let o = status(&d);
    let t = text(&o);
    assert!(!o.status.success(), "{t}");
    assert!(
        t.contains("present: 6 of 8")
            && t.contains("missing: 2 (runs 2, 6)")
            && t.contains("missing shards (of 4): 2")
            && t.contains("duplicated: none"),
        "{t}"
    );
    let missing = |n: &str| {
        ok(
            harness(
                &[
                    "sweep",
                    "status",
                    "sh",
                    "--spec",
                    "spec.toml",
                    "--missing-shards",
                    n,
                ],
                &d,
            ),
            "harness",
        )
    };
    assert_eq!(missing("4"), "2\n");
    assert_eq!(missing("2"), "0\n");
    let shards = |list: &[usize]| -> Vec<String> {
        list.iter()
            .map(|i| format!("sh/shard-{i}-of-4.csv"))
            .collect()
    };
    let merge = |files: &[String], extra: &[&str]| {
        let mut a = vec!["sweep", "merge"];
        a.extend(files.iter().map(String::as_str));
        a.extend(["--spec", "spec.toml", "--out", "merged.csv"]);
        a.extend(extra);
        harness(&a, &d)
    };
    let o = merge(&shards(&[0, 1, 3]), &[]);
    assert!(
        !o.status.success()
            && text(&o).contains("2 of 8 runs missing: 2, 6; they belong to shard(s) 2 of 4"),
        "{}",
        text(&o)
    );
    assert!(!d.join("merged.csv").exists());
    let o = merge(&shards(&[0, 1, 3]), &["--partial"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("partial merge: 2 of 8 runs missing: 2, 6"));
    assert_eq!(read(d.join("merged.csv")).lines().count(), 7);

    // Duplicates: the same runs in a second split's file.
    std::fs::copy(d.join("sh/shard-0-of-4.csv"), d.join("sh/shard-0-of-2.csv")).unwrap();
    let t = text(&status(&d));
    assert!(t.contains("duplicated: 2") && t.contains("run 0: "), "{t}");
    std::fs::remove_file(d.join("sh/shard-0-of-2.csv")).unwrap();

    // Another sweep's shard under the right name is rejected, and not overwritten by --resume.
    ok(
        harness(
            &["sweep", "other.toml", "--out", "other", "--shard", "2/4"],
            &d,
        ),
        "harness",
    );
    std::fs::copy(
        d.join("other/shard-2-of-4.csv"),
        d.join("sh/shard-2-of-4.csv"),
    )
    .unwrap();
    let t = text(&status(&d));
    assert!(
        t.contains("rejected: ")
            && t.contains("leg.effort_scale = 1.3 here but 1.2 in the spec")
            && t.contains("missing: 2"),
        "{t}"
    );
    let o = harness(
        &[
            "sweep",
            "spec.toml",
            "--out",
            "sh",
            "--shard",
            "2/4",
            "--resume",
        ],
        &d,
    );
    assert!(!o.status.success(), "{}", text(&o));
    std::fs::remove_file(d.join("sh/shard-2-of-4.csv")).unwrap();

    // An interrupted shard: its journal holds one finished run and a line cut mid-write.
    let reference = read(d.join("ref/shard-2-of-4.csv"));
    let lines: Vec<&str> = reference.lines().collect();
    let journal = format!(
        "{}\n{}\n{}",
        lines[0],
        lines[1],
        &lines[2][..lines[2].len() / 2]
    );
    std::fs::write(d.join("sh/shard-2-of-4.csv.partial"), journal).unwrap();
    let t = text(&status(&d));
    assert!(
        t.contains(
            "running or interrupted (not counted): sh/shard-2-of-4.csv.partial (1 finished runs)"
        ) && t.contains("missing: 2"),
        "{t}"
    );
    let o = harness(
        &[
            "sweep",
            "spec.toml",
            "--out",
            "sh",
            "--shard",
            "2/4",
            "--resume",
        ],
        &d,
    );
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    assert!(
        t.contains("1 of 8 runs") && t.contains("(1 already in sh/shard-2-of-4.csv.partial)"),
        "{t}"
    );
    assert_eq!(read(d.join("sh/shard-2-of-4.csv")), reference);
    assert!(!d.join("sh/shard-2-of-4.csv.partial").exists());
    let t = ok(
        harness(
            &[
                "sweep",
                "spec.toml",
                "--out",
                "sh",
                "--shard",
                "2/4",
                "--resume",
            ],
            &d,
        ),
        "harness",
    );
    assert!(t.contains("complete (2 runs), nothing to run"), "{t}");

    // Complete: status succeeds, the merge equals the one-process sweep.
    let t = ok(status(&d), "harness");
    assert!(
        t.contains("present: 8 of 8") && t.contains("missing: none"),
        "{t}"
    );
    ok(merge(&shards(&[0, 1, 2, 3]), &[]), "harness");
    assert_eq!(read(d.join("merged.csv")), full);
    // Only whole files are left: no temporary files of the atomic writes.
    for e in std::fs::read_dir(d.join("sh")).unwrap().flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with('.') && !name.ends_with(".tmp"), "{name}");
    }
    let _ = std::fs::remove_dir_all(&d);
}
