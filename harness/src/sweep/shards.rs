//! Shard files on disk: their names, atomic writes, the journal a running
//! shard streams its rows into, reading rows back checked against the spec,
//! the status of a folder of shards and the merge.
//!
//! A shard file `shard-I-of-N.csv` only ever appears whole: rows go first to
//! `shard-I-of-N.csv.partial` (one complete line per finished run, so a
//! killed or requeued task keeps what it computed), and the shard file is
//! written to a temporary name and renamed once every run is in. Nothing
//! reads a `.partial` file as a shard; `--resume` reuses its complete rows.

use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use super::{header, num, Row, Shard, SweepError, SweepSpec};

/// Suffix of the journal of a shard being computed.
pub const JOURNAL_SUFFIX: &str = ".partial";

/// The rows file of a whole sweep or of one shard.
pub fn rows_file_name(shard: Option<Shard>) -> String {
    match shard {
        Some(s) => format!("shard-{}-of-{}.csv", s.part, s.count),
        None => "rows.csv".into(),
    }
}

/// The shard a file name `shard-I-of-N.csv` stands for.
pub fn shard_of_file_name(name: &str) -> Option<Shard> {
    let rest = name.strip_prefix("shard-")?.strip_suffix(".csv")?;
    let (a, b) = rest.split_once("-of-")?;
    let (part, count) = (a.parse().ok()?, b.parse().ok()?);
    (part < count).then_some(Shard { part, count })
}

/// The journal beside a rows file.
pub fn journal_path(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(JOURNAL_SUFFIX);
    PathBuf::from(s)
}

fn io(path: &Path, e: std::io::Error) -> SweepError {
    SweepError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Writes `text` to `path` so that `path` is either its old content or all of
/// `text`: a temporary file in the same folder, flushed to disk, renamed.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), SweepError> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
    let name = path
        .file_name()
        .ok_or_else(|| io(path, std::io::Error::other("not a file path")))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".{}.tmp", std::process::id()));
    let tmp = dir.map_or_else(|| PathBuf::from(&tmp_name), |d| d.join(&tmp_name));
    let write = || -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)?;
        // The rename itself reaches the disk with the folder's metadata.
        if let Some(d) = dir {
            if let Ok(d) = std::fs::File::open(d) {
                let _ = d.sync_all();
            }
        }
        Ok(())
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(path, e)
    })
}

/// Parses one row line and checks it is run `index` of `spec` as the spec
/// defines it (variant, point and parameter values), with every column.
pub fn parse_row(spec: &SweepSpec, columns: usize, line: &str) -> Result<Row, String> {
    let fields: Vec<String> = line.split(',').map(String::from).collect();
    if fields.len() != columns {
        return Err(format!(
            "{} fields where the header has {columns}",
            fields.len()
        ));
    }
    let index: usize = fields[0]
        .parse()
        .map_err(|_| format!("run index \"{}\" is not a number", fields[0]))?;
    if index >= spec.runs() {
        return Err(format!(
            "run {index} is not in this sweep ({} runs)",
            spec.runs()
        ));
    }
    let (values, variant, point) = spec.run_point(index);
    if fields[1] != variant.label() || fields[2] != point.to_string() {
        return Err(format!(
            "run {index} is \"{},{}\" here but {},{point} in the spec",
            fields[1],
            fields[2],
            variant.label()
        ));
    }
    for ((name, v), f) in spec.parameter_names().iter().zip(&values).zip(&fields[3..]) {
        if *f != num(*v) {
            return Err(format!(
                "run {index}: {name} = {f} here but {} in the spec",
                num(*v)
            ));
        }
    }
    let lost = fields[3 + values.len()] == "1";
    Ok(Row {
        index,
        fields,
        wall_s: f64::NAN,
        variant,
        params: values,
        lost,
    })
}

/// The rows of a shard (or merged) file, every one checked against `spec`.
pub fn read_rows_file(spec: &SweepSpec, path: &Path) -> Result<Vec<Row>, SweepError> {
    let text = std::fs::read_to_string(path).map_err(|e| io(path, e))?;
    let bad = |line: usize, message: String| SweepError::Rows {
        path: path.to_path_buf(),
        line,
        message,
    };
    let expected = header(spec);
    let mut lines = text.lines();
    match lines.next() {
        Some(h) if h == expected => {}
        Some(_) => {
            return Err(bad(
                1,
                "the header is not this spec's (a file of another sweep?)".into(),
            ))
        }
        None => return Err(bad(1, "empty file".into())),
    }
    let columns = expected.split(',').count();
    lines
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(n, l)| parse_row(spec, columns, l).map_err(|m| bad(n + 2, m)))
        .collect()
}

/// Appends the rows of a shard as its runs finish, one whole line per run.
pub struct Journal {
    path: PathBuf,
    file: std::fs::File,
}

impl Journal {
    /// Starts the journal beside `rows_path`. With `resume`, the complete,
    /// valid rows of an earlier journal (runs of `wanted`) are returned and
    /// kept; anything else in it (a line cut by a kill, rows of another
    /// spec) is dropped.
    pub fn open(
        spec: &SweepSpec,
        rows_path: &Path,
        resume: bool,
        wanted: &dyn Fn(usize) -> bool,
    ) -> Result<(Journal, Vec<Row>), SweepError> {
        let path = journal_path(rows_path);
        let head = header(spec);
        let mut kept: BTreeMap<usize, Row> = BTreeMap::new();
        if resume {
            if let Ok(text) = std::fs::read_to_string(&path) {
                let columns = head.split(',').count();
                let mut lines = text.split_inclusive('\n');
                if lines.next().map(str::trim_end) == Some(head.as_str()) {
                    for l in lines {
                        // A line without its newline was cut mid-write.
                        let Some(l) = l.strip_suffix('\n') else {
                            break;
                        };
                        if let Ok(r) = parse_row(spec, columns, l) {
                            if wanted(r.index) {
                                kept.insert(r.index, r);
                            }
                        }
                    }
                }
            }
        }
        let mut text = head;
        text.push('\n');
        for r in kept.values() {
            text.push_str(&r.fields.join(","));
            text.push('\n');
        }
        write_atomic(&path, &text)?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(|e| io(&path, e))?;
        Ok((Journal { path, file }, kept.into_values().collect()))
    }

    /// Records a finished run (one write of the whole line).
    pub fn push(&mut self, row: &Row) -> Result<(), SweepError> {
        let mut line = row.fields.join(",");
        line.push('\n');
        self.file
            .write_all(line.as_bytes())
            .map_err(|e| io(&self.path, e))
    }

    /// The shard is written whole: the journal goes.
    pub fn remove(self) -> Result<(), SweepError> {
        std::fs::remove_file(&self.path).map_err(|e| io(&self.path, e))
    }
}

/// Which runs of a sweep a folder of shard files holds.
#[derive(Debug, Default)]
pub struct Status {
    pub runs: usize,
    /// Each shard file read, with its number of rows.
    pub files: Vec<(PathBuf, usize)>,
    /// Run index to the files holding it.
    pub present: BTreeMap<usize, Vec<PathBuf>>,
    pub missing: Vec<usize>,
    /// Files not counted, and why (another sweep's, malformed).
    pub rejected: Vec<(PathBuf, String)>,
    /// Journals of shards being computed or interrupted, with their complete rows (not counted).
    pub journals: Vec<(PathBuf, usize)>,
}

impl Status {
    pub fn duplicated(&self) -> Vec<(usize, &[PathBuf])> {
        self.present
            .iter()
            .filter(|(_, f)| f.len() > 1)
            .map(|(i, f)| (*i, f.as_slice()))
            .collect()
    }

    pub fn complete(&self) -> bool {
        self.missing.is_empty() && self.duplicated().is_empty() && self.rejected.is_empty()
    }

    /// The shards of an `count`-way split that hold a missing run.
    pub fn missing_shards(&self, count: usize) -> Vec<usize> {
        let mut s: Vec<usize> = self.missing.iter().map(|i| i % count).collect();
        s.sort_unstable();
        s.dedup();
        s
    }
}

/// Reads every `shard-I-of-N.csv` in `dir` against `spec`.
pub fn status(spec: &SweepSpec, dir: &Path) -> Result<Status, SweepError> {
    let mut names: Vec<(PathBuf, String)> = std::fs::read_dir(dir)
        .map_err(|e| io(dir, e))?
        .filter_map(|e| e.ok())
        .map(|e| (e.path(), e.file_name().to_string_lossy().into_owned()))
        .collect();
    names.sort();
    let mut st = Status {
        runs: spec.runs(),
        ..Status::default()
    };
    for (path, name) in names {
        if let Some(shard_name) = name.strip_suffix(JOURNAL_SUFFIX) {
            if shard_of_file_name(shard_name).is_some() {
                let text = std::fs::read_to_string(&path).unwrap_or_default();
                let rows = text
                    .split_inclusive('\n')
                    .skip(1)
                    .filter(|l| l.ends_with('\n') && !l.trim().is_empty())
                    .count();
                st.journals.push((path, rows));
            }
            continue;
        }
        if shard_of_file_name(&name).is_none() {
            continue;
        }
        match read_rows_file(spec, &path) {
            Ok(rows) => {
                for r in &rows {
                    st.present.entry(r.index).or_default().push(path.clone());
                }
                st.files.push((path, rows.len()));
            }
            Err(e) => st.rejected.push((path, e.to_string())),
        }
    }
    st.missing = (0..st.runs)
        .filter(|i| !st.present.contains_key(i))
        .collect();
    Ok(st)
}

/// `1, 5, 9-12, ...`: run indices as ranges, at most `max` ranges.
pub fn describe_runs(runs: &[usize], max: usize) -> String {
    let mut ranges: Vec<(usize, usize)> = Vec::new();
    for &i in runs {
        match ranges.last_mut() {
            Some((_, b)) if *b + 1 == i => *b = i,
            _ => ranges.push((i, i)),
        }
    }
    let mut parts: Vec<String> = ranges
        .iter()
        .take(max)
        .map(|&(a, b)| {
            if a == b {
                a.to_string()
            } else {
                format!("{a}-{b}")
            }
        })
        .collect();
    if ranges.len() > max {
        parts.push(format!("... ({} more ranges)", ranges.len() - max));
    }
    parts.join(", ")
}

/// What a merge put together.
#[derive(Debug)]
pub struct Merged {
    pub text: String,
    pub rows: usize,
    /// Runs of the spec absent from the merge (only with `partial`).
    pub missing: Vec<usize>,
}

/// Joins rows files: same header, no run twice, rows sorted by run index.
/// With `spec`, every row must be that spec's run and, unless `partial`,
/// every run must be present (the error names the missing ones). Without a
/// spec, completeness cannot be known, so only a `partial` merge is done.
pub fn merge(
    paths: &[PathBuf],
    spec: Option<&SweepSpec>,
    partial: bool,
) -> Result<Merged, SweepError> {
    if spec.is_none() && !partial {
        return Err(SweepError::Merge(
            "give the sweep's --spec to check that every run is there (or --partial to merge whatever the files hold)".into(),
        ));
    }
    let mut head: Option<String> = None;
    let mut rows: Vec<(usize, String, &Path)> = Vec::new();
    for p in paths {
        let text = std::fs::read_to_string(p).map_err(|e| io(p, e))?;
        let mut lines = text.lines();
        let h = lines
            .next()
            .ok_or_else(|| SweepError::Merge(format!("{} is empty", p.display())))?;
        match &head {
            None => head = Some(h.to_string()),
            Some(h0) if h0 != h => {
                return Err(SweepError::Merge(format!(
                    "{} has another header than {}",
                    p.display(),
                    paths[0].display()
                )))
            }
            _ => {}
        }
        if let Some(spec) = spec {
            for r in read_rows_file(spec, p)? {
                rows.push((r.index, r.fields.join(","), p));
            }
            continue;
        }
        for (n, l) in lines.enumerate() {
            if l.trim().is_empty() {
                continue;
            }
            let idx: usize = l
                .split(',')
                .next()
                .and_then(|f| f.parse().ok())
                .ok_or_else(|| SweepError::Rows {
                    path: p.clone(),
                    line: n + 2,
                    message: "no run index".into(),
                })?;
            rows.push((idx, l.to_string(), p));
        }
    }
    rows.sort_by_key(|r| r.0);
    for w in rows.windows(2) {
        if w[0].0 == w[1].0 {
            return Err(SweepError::Merge(format!(
                "run {} appears twice ({} and {})",
                w[0].0,
                w[0].2.display(),
                w[1].2.display()
            )));
        }
    }
    let mut missing = Vec::new();
    if let Some(spec) = spec {
        missing = (0..spec.runs())
            .filter(|i| rows.binary_search_by_key(i, |r| r.0).is_err())
            .collect();
        if !missing.is_empty() && !partial {
            let counts: Vec<usize> = paths
                .iter()
                .filter_map(|p| p.file_name()?.to_str().and_then(shard_of_file_name))
                .map(|s| s.count)
                .collect();
            let shards = match counts.first() {
                Some(&n) if counts.iter().all(|&c| c == n) => {
                    let st = Status {
                        missing: missing.clone(),
                        ..Status::default()
                    };
                    format!(
                        "; they belong to shard(s) {} of {n}",
                        st.missing_shards(n)
                            .iter()
                            .map(|s| s.to_string())
                            .collect::<Vec<_>>()
                            .join(",")
                    )
                }
                _ => String::new(),
            };
            return Err(SweepError::Incomplete {
                missing: missing.len(),
                total: spec.runs(),
                runs: format!("{}{shards}", describe_runs(&missing, 20)),
            });
        }
    }
    let head = match (spec, head) {
        (_, Some(h)) => h,
        (Some(spec), None) => header(spec),
        (None, None) => String::new(),
    };
    let mut text = head;
    text.push('\n');
    for (_, l, _) in &rows {
        text.push_str(l);
        text.push('\n');
    }
    Ok(Merged {
        text,
        rows: rows.len(),
        missing,
    })
}
