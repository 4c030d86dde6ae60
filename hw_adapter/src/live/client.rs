//! The client side of the control socket (`hw_adapter set`): one request
//! line out, its answer back (`list` answers until `end`).

use std::io::{BufRead, BufReader, Write};
use std::os::unix::net::UnixStream;
use std::path::Path;
use std::time::Duration;

/// How long an answer may take: a change waits for the next cycle, or a
/// few when many are queued.
const ANSWER_TIMEOUT: Duration = Duration::from_secs(5);

/// A connection to a running adapter's control socket.
pub struct Client {
    stream: UnixStream,
    reader: BufReader<UnixStream>,
}

impl Client {
    pub fn connect(socket: &Path) -> std::io::Result<Client> {
        let stream = UnixStream::connect(socket)?;
        stream.set_read_timeout(Some(ANSWER_TIMEOUT))?;
        let reader = BufReader::new(stream.try_clone()?);
        Ok(Client { stream, reader })
    }

    /// Sends one request line and returns its answer lines (one, or the
    /// lines of `list` without the closing `end`).
    pub fn request(&mut self, line: &str) -> std::io::Result<Vec<String>> {
        self.stream.write_all(line.trim_end().as_bytes())?;
        self.stream.write_all(b"\n")?;
        let many = line.trim() == "list";
        let mut out = Vec::new();
        loop {
            let mut answer = String::new();
            if self.reader.read_line(&mut answer)? == 0 {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::UnexpectedEof,
                    "the adapter closed the control socket",
                ));
            }
            let answer = answer.trim_end().to_string();
            if many && answer == "end" {
                return Ok(out);
            }
            out.push(answer);
            if !many {
                return Ok(out);
            }
        }
    }

    /// `set NAME=VALUE`: the answer line.
    pub fn set(&mut self, assignment: &str) -> std::io::Result<String> {
        let mut lines = self.request(&format!("set {assignment}"))?;
        Ok(lines.pop().unwrap_or_default())
    }
}
