//! The control socket: a Unix domain socket (mode 0600) served by one
//! thread outside the loop, one request per line, one answer line per
//! request (socat-compatible: `socat - UNIX-CONNECT:live.sock`); and the
//! watched parameter file, served by the same thread.
//!
//! ```text
//! set NAME=VALUE | set NAME VALUE
//!   -> applied NAME old=OLD new=NEW cycle=C time=T
//!   -> refused NAME value=VALUE cycle=C time=T: REASON
//!   -> not_applied NAME value=VALUE cycle=C time=T: REASON
//! get NAME   -> value NAME=VALUE
//! list       -> tunable NAME TYPE [MIN, MAX] value=VALUE ... then `end`
//! ```
//!
//! `cycle` is the loop cycle whose doStep first ran with the new value (it
//! is applied right before that doStep) or, for a refusal, the cycle
//! running when it was refused; `time` is that cycle's session time. Every
//! change, applied or refused, is also a row of the parameter log (CSV)
//! and an entry of the summary.
//!
//! The parameter file (`control.parameter_file`) is a TOML table of
//! `NAME = value` pairs, looked at every 100 ms (modification time, size,
//! inode, so an editor's write-and-rename is seen). When the run starts,
//! every entry whose value differs from the controller's is asked for; on
//! every change of the file, every entry whose value differs from the
//! file's previous version. Its changes go through the same checks, queue
//! and records as the socket's (`source` "file"); a file that does not
//! parse is a refusal record naming the file, and nothing of it is applied.

use std::collections::HashMap;
use std::io::{ErrorKind, Read, Write};
use std::os::fd::AsRawFd;
use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::os::unix::net::{UnixListener, UnixStream};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender, TryRecvError, TrySendError};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Instant;

use serde::Serialize;

use super::{LoopSide, Outcome, SetAnswer, SetRequest, Tunables};

/// Longest request line (bytes).
const MAX_LINE: usize = 4096;
/// Clients connected at once.
const MAX_CLIENTS: usize = 16;
/// Changes queued for the loop at once.
const QUEUE: usize = 64;
/// The "client" of the parameter file's changes (socket clients count from 2).
const FILE_CLIENT: u64 = 0;
/// How often the parameter file is looked at.
const FILE_POLL: std::time::Duration = std::time::Duration::from_millis(100);

fn source(client: u64) -> String {
    if client == FILE_CLIENT {
        "file"
    } else {
        "socket"
    }
    .into()
}

#[derive(Debug, thiserror::Error)]
pub enum LiveError {
    #[error("control socket {path}: {source}")]
    Bind {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("control socket {path}: another adapter is listening there")]
    InUse { path: PathBuf },
    #[error("control socket {path}: the path exists and is not a socket (not removed)")]
    NotASocket { path: PathBuf },
    #[error("parameter log {path}: {source}")]
    EventLog {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("parameter file {path}: {reason}")]
    ParameterFile { path: PathBuf, reason: String },
    #[error("cannot start the control socket thread: {0}")]
    Thread(std::io::Error),
}

/// One change as the parameter log and the summary record it.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ChangeRecord {
    /// The cycle whose doStep first ran with it (applied), or the cycle
    /// running when it was refused.
    pub cycle: u64,
    /// That cycle's session time (s).
    pub time: f64,
    pub name: String,
    /// The value as the client wrote it.
    pub requested: String,
    /// The value before (null when the name is not a parameter).
    pub old: f64,
    /// The value after, read back from the FMU (the old one when refused).
    pub new: f64,
    /// "applied", "refused" or "not_applied".
    pub outcome: String,
    pub reason: String,
    /// The cycle running when the request arrived.
    pub received_cycle: u64,
    /// From the request's arrival to the loop's answer (ms).
    pub latency_ms: f64,
    /// "socket" or "file" (the parameter file).
    pub source: String,
}

impl ChangeRecord {
    fn answer_line(&self) -> String {
        match self.outcome.as_str() {
            "applied" => format!(
                "applied {} old={} new={} cycle={} time={}",
                self.name, self.old, self.new, self.cycle, self.time
            ),
            o => format!(
                "{o} {} value={} cycle={} time={}: {}",
                self.name, self.requested, self.cycle, self.time, self.reason
            ),
        }
    }
}

/// Where the server listens and logs.
#[derive(Debug, Clone)]
pub struct ServerOptions {
    /// The control socket (None: only the parameter file).
    pub socket: Option<PathBuf>,
    /// The watched parameter file.
    pub parameter_file: Option<PathBuf>,
    /// The parameter log (CSV); None: only the summary records changes.
    pub events: Option<PathBuf>,
    pub period_s: f64,
    pub max_per_cycle: usize,
}

/// The running server; `finish` stops it and returns every change.
pub struct ControlServer {
    pub socket: Option<PathBuf>,
    shutdown: Arc<AtomicBool>,
    thread: Option<JoinHandle<Vec<ChangeRecord>>>,
}

impl ControlServer {
    /// Binds the socket (a stale one left by a killed adapter is removed,
    /// a live one or another file is an error), creates the parameter
    /// log, and starts the thread. `current` holds the controller's
    /// parameter values as opened (`get`, and the old value of a refusal).
    pub fn start(
        o: &ServerOptions,
        current: HashMap<String, f64>,
    ) -> Result<(ControlServer, LoopSide), LiveError> {
        let file = match &o.parameter_file {
            Some(p) => Some(WatchedFile::open(p)?),
            None => None,
        };
        let listener = match &o.socket {
            Some(p) => Some(bind(p)?),
            None => None,
        };
        let events = match &o.events {
            Some(p) => Some(EventLog::create(p)?),
            None => None,
        };
        let (req_tx, req_rx) = sync_channel(QUEUE);
        // Room for every queued request's answer and the ones in flight.
        let (ans_tx, ans_rx) = sync_channel(2 * QUEUE);
        let cycle = Arc::new(AtomicU64::new(0));
        let shutdown = Arc::new(AtomicBool::new(false));
        let mut state = Serving {
            listener,
            clients: Vec::new(),
            next_client: 1,
            tunables: Tunables::new(),
            current,
            requests: req_tx,
            answers: ans_rx,
            pending: HashMap::new(),
            next_id: 1,
            cycle: cycle.clone(),
            period: o.period_s,
            events,
            records: Vec::new(),
            file: None,
        };
        state.file = file;
        let stop = shutdown.clone();
        let socket = o.socket.clone();
        let thread = std::thread::Builder::new()
            .name("hw_adapter-control".into())
            .spawn(move || {
                state.serve(&stop);
                if let Some(p) = socket {
                    let _ = std::fs::remove_file(p);
                }
                state.records
            })
            .map_err(LiveError::Thread)?;
        Ok((
            ControlServer {
                socket: o.socket.clone(),
                shutdown,
                thread: Some(thread),
            },
            LoopSide {
                requests: req_rx,
                answers: ans_tx,
                cycle,
                max_per_cycle: o.max_per_cycle,
                answers_dropped: 0,
            },
        ))
    }

    /// Stops the server (after the loop has ended and dropped its side:
    /// the answers already queued are still delivered; a change the loop
    /// never took is answered `not_applied`), removes the socket and
    /// returns every change in order.
    pub fn finish(mut self) -> Vec<ChangeRecord> {
        self.shutdown.store(true, Ordering::Release);
        self.thread
            .take()
            .and_then(|t| t.join().ok())
            .unwrap_or_default()
    }
}

impl Drop for ControlServer {
    fn drop(&mut self) {
        self.shutdown.store(true, Ordering::Release);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn bind(path: &Path) -> Result<UnixListener, LiveError> {
    if let Ok(meta) = std::fs::symlink_metadata(path) {
        if !meta.file_type().is_socket() {
            return Err(LiveError::NotASocket { path: path.into() });
        }
        if UnixStream::connect(path).is_ok() {
            return Err(LiveError::InUse { path: path.into() });
        }
        // Left by an adapter that was killed: nobody listens.
        let _ = std::fs::remove_file(path);
    }
    let err = |source| LiveError::Bind {
        path: path.into(),
        source,
    };
    let listener = UnixListener::bind(path).map_err(err)?;
    // Only the user running the adapter may change its parameters.
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o600)).map_err(err)?;
    listener.set_nonblocking(true).map_err(err)?;
    Ok(listener)
}

/// The parameter log: one CSV row per change, flushed at once (changes are
/// rare; a row must survive a kill of the adapter).
struct EventLog {
    file: std::fs::File,
    path: PathBuf,
    failed: bool,
}

impl EventLog {
    const HEADER: &'static str =
        "cycle,time,name,requested,old,new,outcome,reason,received_cycle,latency_ms,source";

    fn create(path: &Path) -> Result<EventLog, LiveError> {
        let err = |source| LiveError::EventLog {
            path: path.into(),
            source,
        };
        let mut file = std::fs::File::create(path).map_err(err)?;
        writeln!(file, "{}", EventLog::HEADER).map_err(err)?;
        Ok(EventLog {
            file,
            path: path.into(),
            failed: false,
        })
    }

    fn write(&mut self, r: &ChangeRecord) {
        if self.failed {
            return;
        }
        let line = format!(
            "{},{},{},{},{},{},{},{},{},{},{}\n",
            r.cycle,
            r.time,
            csv_text(&r.name),
            csv_text(&r.requested),
            r.old,
            r.new,
            r.outcome,
            csv_text(&r.reason),
            r.received_cycle,
            r.latency_ms,
            r.source
        );
        if let Err(e) = self.file.write_all(line.as_bytes()) {
            // The summary still lists every change.
            eprintln!(
                "hw_adapter: warning: parameter log {}: {e}; changes are recorded in the summary only",
                self.path.display()
            );
            self.failed = true;
        }
    }
}

/// A CSV field: quoted when it holds a comma, quote or line break.
fn csv_text(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

struct Client {
    id: u64,
    stream: UnixStream,
    input: Vec<u8>,
    output: Vec<u8>,
    closed: bool,
}

struct Pending {
    client: u64,
    name: &'static str,
    requested: String,
    received: Instant,
    received_cycle: u64,
}

struct Serving {
    listener: Option<UnixListener>,
    clients: Vec<Client>,
    next_client: u64,
    tunables: Tunables,
    current: HashMap<String, f64>,
    requests: SyncSender<SetRequest>,
    answers: Receiver<SetAnswer>,
    pending: HashMap<u64, Pending>,
    next_id: u64,
    cycle: Arc<AtomicU64>,
    period: f64,
    events: Option<EventLog>,
    records: Vec<ChangeRecord>,
    file: Option<WatchedFile>,
}

impl Serving {
    fn serve(&mut self, stop: &AtomicBool) {
        loop {
            let stopping = stop.load(Ordering::Acquire);
            self.accept();
            self.read_clients();
            self.watch_file();
            self.collect_answers(stopping);
            self.flush_clients();
            self.clients.retain(|c| !c.closed || !c.output.is_empty());
            if stopping {
                self.flush_clients();
                return;
            }
            self.wait();
        }
    }

    /// Sleeps until a client has something or, while changes are in
    /// flight, at most 1 ms (the loop's answers are polled).
    fn wait(&self) {
        let mut fds: Vec<libc::pollfd> = self
            .listener
            .iter()
            .map(|l| libc::pollfd {
                fd: l.as_raw_fd(),
                events: libc::POLLIN,
                revents: 0,
            })
            .collect();
        for c in &self.clients {
            let mut events = libc::POLLIN;
            if !c.output.is_empty() {
                events |= libc::POLLOUT;
            }
            fds.push(libc::pollfd {
                fd: c.stream.as_raw_fd(),
                events,
                revents: 0,
            });
        }
        let timeout = if self.pending.is_empty() { 20 } else { 1 };
        // SAFETY: fds is a valid array of fds.len() pollfd structs for the
        // duration of the call; the descriptors stay open meanwhile.
        unsafe { libc::poll(fds.as_mut_ptr(), fds.len() as libc::nfds_t, timeout) };
    }

    fn accept(&mut self) {
        let Some(listener) = &self.listener else {
            return;
        };
        loop {
            match listener.accept() {
                Ok((mut stream, _)) => {
                    if self.clients.len() >= MAX_CLIENTS || stream.set_nonblocking(true).is_err() {
                        let _ = stream.write_all(b"error: too many clients\n");
                        continue;
                    }
                    self.next_client += 1;
                    self.clients.push(Client {
                        id: self.next_client,
                        stream,
                        input: Vec::new(),
                        output: Vec::new(),
                        closed: false,
                    });
                }
                Err(e) if e.kind() == ErrorKind::WouldBlock => return,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(_) => return,
            }
        }
    }

    fn read_clients(&mut self) {
        let mut buf = [0u8; 1024];
        for i in 0..self.clients.len() {
            loop {
                let c = &mut self.clients[i];
                if c.closed {
                    break;
                }
                match c.stream.read(&mut buf) {
                    Ok(0) => c.closed = true,
                    Ok(n) => c.input.extend_from_slice(&buf[..n]),
                    Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                    Err(e) if e.kind() == ErrorKind::Interrupted => {}
                    Err(_) => c.closed = true,
                }
            }
            while let Some(end) = self.clients[i].input.iter().position(|&b| b == b'\n') {
                let line: Vec<u8> = self.clients[i].input.drain(..=end).collect();
                let line = String::from_utf8_lossy(&line).trim().to_string();
                if !line.is_empty() {
                    let id = self.clients[i].id;
                    self.handle(id, &line);
                }
            }
            let c = &mut self.clients[i];
            if c.input.len() > MAX_LINE {
                c.input.clear();
                c.output
                    .extend_from_slice(b"error: request line too long, connection closed\n");
                c.closed = true;
            }
        }
    }

    /// Queues an answer line for the client (gone clients get nothing).
    fn reply(&mut self, client: u64, line: &str) {
        if let Some(c) = self.clients.iter_mut().find(|c| c.id == client) {
            c.output.extend_from_slice(line.as_bytes());
            c.output.push(b'\n');
        }
    }

    fn handle(&mut self, client: u64, line: &str) {
        let (command, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
        let rest = rest.trim();
        match command {
            "set" => {
                let (name, value) = match rest.split_once('=') {
                    Some((n, v)) => (n.trim(), v.trim()),
                    None => rest
                        .split_once(char::is_whitespace)
                        .map_or((rest, ""), |(n, v)| (n.trim(), v.trim())),
                };
                if name.is_empty() || value.is_empty() {
                    self.reply(client, "error: usage: set NAME=VALUE");
                    return;
                }
                self.set(client, name, value);
            }
            "get" => {
                let line = match self.current.get(rest) {
                    Some(v) => format!("value {rest}={v}"),
                    None => format!("error: `{rest}`: not a parameter of the controller"),
                };
                self.reply(client, &line);
            }
            "list" => {
                for d in self.tunables.describe() {
                    let name = d.split(' ').next().unwrap_or_default();
                    let value = self.current.get(name).copied().unwrap_or(f64::NAN);
                    self.reply(client, &format!("tunable {d} value={value}"));
                }
                self.reply(client, "end");
            }
            _ => self.reply(
                client,
                &format!("error: unknown command `{command}` (set NAME=VALUE, get NAME, list)"),
            ),
        }
    }

    fn now(&self) -> (u64, f64) {
        let c = self.cycle.load(Ordering::Relaxed);
        (c, c as f64 * self.period)
    }

    fn set(&mut self, client: u64, name: &str, value: &str) {
        let received = Instant::now();
        let (cycle, time) = self.now();
        let refuse = |me: &mut Serving, reason: String| {
            let r = ChangeRecord {
                cycle,
                time,
                name: name.to_string(),
                requested: value.to_string(),
                old: me.current.get(name).copied().unwrap_or(f64::NAN),
                new: me.current.get(name).copied().unwrap_or(f64::NAN),
                outcome: "refused".into(),
                reason,
                received_cycle: cycle,
                latency_ms: received.elapsed().as_secs_f64() * 1e3,
                source: source(client),
            };
            me.record(client, r);
        };
        let change = match self.tunables.check(name, value) {
            Ok(c) => c,
            Err(e) => return refuse(self, e.to_string()),
        };
        let id = self.next_id;
        self.next_id += 1;
        let req = SetRequest {
            id,
            change,
            received_cycle: cycle,
        };
        match self.requests.try_send(req) {
            Ok(()) => {
                self.pending.insert(
                    id,
                    Pending {
                        client,
                        name: change.name,
                        requested: value.to_string(),
                        received,
                        received_cycle: cycle,
                    },
                );
            }
            Err(TrySendError::Full(_)) => refuse(
                self,
                format!("{QUEUE} changes are already waiting for the loop; try again"),
            ),
            Err(TrySendError::Disconnected(_)) => {
                refuse(self, "the loop has ended".into());
            }
        }
    }

    fn collect_answers(&mut self, stopping: bool) {
        loop {
            match self.answers.try_recv() {
                Ok(a) => self.answered(a),
                Err(TryRecvError::Empty) if !stopping => return,
                Err(TryRecvError::Empty | TryRecvError::Disconnected) => break,
            }
        }
        // The loop has ended: what it never took is answered here.
        let (cycle, time) = self.now();
        let mut left: Vec<(u64, Pending)> = self.pending.drain().collect();
        left.sort_by_key(|(id, _)| *id);
        for (_, p) in left {
            let old = self.current.get(p.name).copied().unwrap_or(f64::NAN);
            let r = ChangeRecord {
                cycle,
                time,
                name: p.name.to_string(),
                requested: p.requested,
                old,
                new: old,
                outcome: "not_applied".into(),
                reason: "the run ended before the change was applied".into(),
                received_cycle: p.received_cycle,
                latency_ms: p.received.elapsed().as_secs_f64() * 1e3,
                source: source(p.client),
            };
            self.record(p.client, r);
        }
    }

    fn answered(&mut self, a: SetAnswer) {
        let Some(p) = self.pending.remove(&a.request.id) else {
            return;
        };
        let name = a.request.change.name;
        let (old, new, outcome, reason) = match a.outcome {
            Outcome::Applied { old, new } => {
                self.current.insert(name.to_string(), new);
                (old, new, "applied", String::new())
            }
            Outcome::Refused { old, reason } => (old, old, "refused", reason.to_string()),
            Outcome::NotApplied { reason } => {
                let v = self.current.get(name).copied().unwrap_or(f64::NAN);
                (v, v, "not_applied", reason.to_string())
            }
        };
        let r = ChangeRecord {
            cycle: a.cycle,
            time: a.time,
            name: name.to_string(),
            requested: p.requested,
            old,
            new,
            outcome: outcome.into(),
            reason,
            received_cycle: a.request.received_cycle,
            latency_ms: p.received.elapsed().as_secs_f64() * 1e3,
            source: source(p.client),
        };
        self.record(p.client, r);
    }

    fn record(&mut self, client: u64, mut r: ChangeRecord) {
        // One answer line, one CSV row: a multi-line message (a TOML parse
        // error) is put on one line.
        for text in [&mut r.reason, &mut r.requested] {
            if text.contains(['\n', '\r']) {
                *text = text.split_whitespace().collect::<Vec<_>>().join(" ");
            }
        }
        self.reply(client, &r.answer_line());
        if let Some(e) = self.events.as_mut() {
            e.write(&r);
        }
        self.records.push(r);
    }

    /// Asks for what changed in the parameter file (at the first look:
    /// what differs from the controller's values).
    fn watch_file(&mut self) {
        let Some(file) = self.file.as_mut() else {
            return;
        };
        let first = file.last.is_none();
        let path = file.path.display().to_string();
        let entries = match file.look() {
            None => return,
            Some(Ok(e)) => e,
            Some(Err(reason)) => {
                let (cycle, time) = self.now();
                let r = ChangeRecord {
                    cycle,
                    time,
                    name: "parameter_file".into(),
                    requested: path,
                    old: f64::NAN,
                    new: f64::NAN,
                    outcome: "refused".into(),
                    reason: format!("{reason}; nothing of this version is applied"),
                    received_cycle: cycle,
                    latency_ms: 0.0,
                    source: source(FILE_CLIENT),
                };
                eprintln!(
                    "hw_adapter: warning: parameter file {}: {}",
                    r.requested, r.reason
                );
                return self.record(FILE_CLIENT, r);
            }
        };
        for (name, text) in entries {
            if first {
                let same = match (self.tunables.check(&name, &text), self.current.get(&name)) {
                    (Ok(c), Some(v)) => c.value == *v,
                    _ => false,
                };
                if same {
                    continue;
                }
            }
            self.set(FILE_CLIENT, &name, &text);
        }
    }

    fn flush_clients(&mut self) {
        for c in &mut self.clients {
            while !c.output.is_empty() {
                match c.stream.write(&c.output) {
                    Ok(0) => {
                        c.output.clear();
                        c.closed = true;
                    }
                    Ok(n) => {
                        c.output.drain(..n);
                    }
                    Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                    Err(e) if e.kind() == ErrorKind::Interrupted => {}
                    Err(_) => {
                        c.output.clear();
                        c.closed = true;
                    }
                }
            }
        }
    }
}

/// The watched parameter file and its last version.
struct WatchedFile {
    path: PathBuf,
    /// Modification time (ns), size and inode of the version last read.
    stamp: Option<(i128, u64, u64)>,
    /// Its entries as text (None before the first look).
    last: Option<HashMap<String, String>>,
    next_look: Instant,
}

impl WatchedFile {
    /// The file must exist and parse when the run starts (a typo in its
    /// name or its syntax stops the start, before anything is energised).
    fn open(path: &Path) -> Result<WatchedFile, LiveError> {
        let err = |reason: String| LiveError::ParameterFile {
            path: path.into(),
            reason,
        };
        let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
        parse_entries(&text).map_err(err)?;
        Ok(WatchedFile {
            path: path.into(),
            stamp: None,
            last: None,
            next_look: Instant::now(),
        })
    }

    fn stamp(&self) -> Option<(i128, u64, u64)> {
        use std::os::unix::fs::MetadataExt;
        let m = std::fs::metadata(&self.path).ok()?;
        let mtime = i128::from(m.mtime()) * 1_000_000_000 + i128::from(m.mtime_nsec());
        Some((mtime, m.size(), m.ino()))
    }

    /// None: not time to look, or unchanged. Some(Ok): the entries that
    /// differ from the previous version (all of them at the first look),
    /// by name. Some(Err): this version does not parse.
    fn look(&mut self) -> Option<Result<Vec<(String, String)>, String>> {
        let now = Instant::now();
        if now < self.next_look {
            return None;
        }
        self.next_look = now + FILE_POLL;
        let stamp = self.stamp();
        if stamp.is_none() || stamp == self.stamp {
            return None;
        }
        self.stamp = stamp;
        let text = match std::fs::read_to_string(&self.path) {
            Ok(t) => t,
            Err(e) => return Some(Err(e.to_string())),
        };
        let entries = match parse_entries(&text) {
            Ok(e) => e,
            Err(reason) => return Some(Err(reason)),
        };
        let previous = self.last.take().unwrap_or_default();
        let changed = entries
            .iter()
            .filter(|(n, v)| previous.get(n) != Some(v))
            .cloned()
            .collect();
        self.last = Some(entries.into_iter().collect());
        Some(Ok(changed))
    }
}

/// `NAME = value` pairs of a TOML table, values as the socket's text.
fn parse_entries(text: &str) -> Result<Vec<(String, String)>, String> {
    let table: toml::Table = text.parse().map_err(|e: toml::de::Error| e.to_string())?;
    table
        .into_iter()
        .map(|(name, v)| {
            let text = match &v {
                toml::Value::Float(x) => x.to_string(),
                toml::Value::Integer(i) => i.to_string(),
                toml::Value::Boolean(b) => b.to_string(),
                toml::Value::String(s) => s.clone(),
                other => {
                    return Err(format!(
                        "`{name}`: a {}, expected a number, a boolean or a word",
                        other.type_str()
                    ))
                }
            };
            Ok((name, text))
        })
        .collect()
}
