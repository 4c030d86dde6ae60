//! A Slurm controller through its command-line clients (`sbatch`,
//! `scontrol`, `scancel`): submit a batch script, read the state of a job
//! and of each of its array tasks, wait for them (bounded), cancel. Used by
//! the sweep benchmark and tests against a real cluster
//! (`scripts/slurm-up.sh` starts a one-node one).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use thiserror::Error;

#[derive(Debug, Error)]
pub enum SlurmError {
    #[error("{command}: could not run it: {source}")]
    Spawn {
        command: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{command} failed ({status}): {stderr}")]
    Failed {
        command: String,
        status: String,
        stderr: String,
    },
    #[error("job {job} not finished after {waited:?}; its tasks: {tasks}")]
    Timeout {
        job: String,
        waited: Duration,
        tasks: String,
    },
    #[error("{command}: unexpected output \"{output}\"")]
    Output { command: String, output: String },
}

/// The clients, pointed at one cluster's `slurm.conf` (or the default one).
#[derive(Debug, Clone)]
pub struct Slurm {
    conf: Option<PathBuf>,
}

/// One job or array task as `scontrol show job` reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    pub job_id: String,
    /// The array index (or a pending range such as `0-3`); `None` for a plain job.
    pub array_task: Option<String>,
    pub state: String,
    pub reason: String,
    pub exit_code: String,
}

/// Job states after which a job never runs again (unless requeued by hand).
const FINAL_STATES: [&str; 10] = [
    "COMPLETED",
    "FAILED",
    "CANCELLED",
    "TIMEOUT",
    "NODE_FAIL",
    "PREEMPTED",
    "OUT_OF_MEMORY",
    "DEADLINE",
    "BOOT_FAIL",
    "SPECIAL_EXIT",
];

impl Task {
    pub fn finished(&self) -> bool {
        FINAL_STATES.contains(&self.state.as_str())
    }
}

impl Slurm {
    /// `conf`: the `SLURM_CONF` for the clients (`None`: their default).
    pub fn new(conf: Option<PathBuf>) -> Slurm {
        Slurm { conf }
    }

    /// The clients configured by `$SLURM_CONF`, as a shell would run them.
    pub fn from_env() -> Slurm {
        Slurm::new(std::env::var_os("SLURM_CONF").map(PathBuf::from))
    }

    pub fn conf(&self) -> Option<&Path> {
        self.conf.as_deref()
    }

    fn run(&self, program: &str, args: &[&str]) -> Result<String, SlurmError> {
        let command = format!("{program} {}", args.join(" "));
        let mut c = Command::new(program);
        c.args(args);
        if let Some(conf) = &self.conf {
            c.env("SLURM_CONF", conf);
        }
        let out = c.output().map_err(|source| SlurmError::Spawn {
            command: command.clone(),
            source,
        })?;
        if !out.status.success() {
            return Err(SlurmError::Failed {
                command,
                status: out.status.to_string(),
                stderr: String::from_utf8_lossy(&out.stderr).trim().to_string(),
            });
        }
        Ok(String::from_utf8_lossy(&out.stdout).into_owned())
    }

    /// `sbatch --parsable OPTIONS... SCRIPT ARGS...`; the job id.
    pub fn submit(
        &self,
        options: &[String],
        script: &Path,
        args: &[String],
    ) -> Result<String, SlurmError> {
        let mut a: Vec<&str> = vec!["--parsable"];
        a.extend(options.iter().map(String::as_str));
        let script = script.to_string_lossy();
        a.push(&script);
        a.extend(args.iter().map(String::as_str));
        let out = self.run("sbatch", &a)?;
        let id = out.trim().split(';').next().unwrap_or("").to_string();
        if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
            return Err(SlurmError::Output {
                command: "sbatch".into(),
                output: out.trim().into(),
            });
        }
        Ok(id)
    }

    /// The job, or each task of an array job.
    pub fn tasks(&self, job: &str) -> Result<Vec<Task>, SlurmError> {
        let out = self.run("scontrol", &["show", "job", "-o", job])?;
        Ok(out
            .lines()
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                let field = |k: &str| {
                    l.split_whitespace()
                        .find_map(|w| w.strip_prefix(k)?.strip_prefix('='))
                        .unwrap_or("")
                        .to_string()
                };
                Task {
                    job_id: field("JobId"),
                    array_task: Some(field("ArrayTaskId")).filter(|s| !s.is_empty()),
                    state: field("JobState"),
                    reason: field("Reason"),
                    exit_code: field("ExitCode"),
                }
            })
            .collect())
    }

    /// Polls until every task of `job` is finished, at most `timeout`.
    pub fn wait(&self, job: &str, timeout: Duration) -> Result<Vec<Task>, SlurmError> {
        let start = Instant::now();
        loop {
            let tasks = self.tasks(job)?;
            if !tasks.is_empty() && tasks.iter().all(Task::finished) {
                return Ok(tasks);
            }
            if start.elapsed() > timeout {
                return Err(SlurmError::Timeout {
                    job: job.into(),
                    waited: start.elapsed(),
                    tasks: describe(&tasks),
                });
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// `scancel JOB` (an array task as `JOB_INDEX`).
    pub fn cancel(&self, job: &str) -> Result<(), SlurmError> {
        self.run("scancel", &[job]).map(|_| ())
    }
}

/// `task 0 COMPLETED, task 1 RUNNING, ...`
pub fn describe(tasks: &[Task]) -> String {
    tasks
        .iter()
        .map(|t| match &t.array_task {
            Some(i) => format!("task {i} {} ({})", t.state, t.reason),
            None => format!("job {} {} ({})", t.job_id, t.state, t.reason),
        })
        .collect::<Vec<_>>()
        .join(", ")
}
