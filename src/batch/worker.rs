//! The `grade worker` processes a batch runs its jobs in, and what they are told: a line
//! of JSON per job on a worker's standard input, a line of answer per job on its output.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use super::BatchConfig;

/// One job as a worker reads it: a line of JSON on its standard input.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "job", rename_all = "snake_case")]
pub enum WorkerJob {
    /// Render a task's expected images from the reference solutions into the worker's
    /// `--expected` folder: once per task and class, before any grading, spread over the
    /// workers.
    Prepare { task: String, reference: PathBuf },
    /// Bring a task's known mistakes up to date beside the worker's `--expected` images (the
    /// batch's rendering of the reference, or the goldens) where they are missing or stale,
    /// after those images where the batch renders them.
    KnownMistakes { task: String, reference: PathBuf },
    /// Grade one submission's task.
    Grade(JobLine),
}

impl WorkerJob {
    /// The task the job is for.
    pub fn task(&self) -> &str {
        match self {
            WorkerJob::Prepare { task, .. } | WorkerJob::KnownMistakes { task, .. } => task,
            WorkerJob::Grade(job) => &job.task,
        }
    }
}

/// A grading job.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct JobLine {
    pub task: String,
    pub shaders: PathBuf,
    pub report: PathBuf,
    pub result: PathBuf,
    pub submission: String,
    pub id: String,
}

/// A worker's answer to a job: `done`, or `failed: ...` (a preparation that could not be
/// done; what that costs is the parent's to decide), on a line of its own after
/// [`ANSWER`], so that anything else a worker's libraries print on its output is never
/// taken for an answer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Answer {
    Done,
    Failed(String),
}

/// What begins every answer line.
const ANSWER: &str = "shadergrade-worker: ";

impl Answer {
    pub fn line(&self) -> String {
        match self {
            Answer::Done => format!("{ANSWER}done"),
            Answer::Failed(message) => format!("{ANSWER}failed: {}", one_line(message)),
        }
    }

    /// The answer on `line`; None for a line that is not one. The marker may come after
    /// text a library left on the line without ending it.
    fn parse(line: &str) -> Option<Answer> {
        let line = &line[line.find(ANSWER)? + ANSWER.len()..];
        Some(match line.strip_prefix("failed: ") {
            Some(message) => Answer::Failed(message.to_owned()),
            None => Answer::Done,
        })
    }
}

fn one_line(text: &str) -> String {
    text.replace(['\n', '\r'], " ")
}

/// Why a job got no answer.
#[derive(Debug)]
pub(super) enum NoAnswer {
    CannotStart(std::io::Error),
    TimedOut,
    /// The worker died; its exit status.
    Died(String),
}

/// A long-lived `grade worker`: it opens the device and builds the scenes and framework
/// pipelines once, then grades job after job. A job that runs past the time limit, or a
/// worker that dies, costs that job only: the worker is killed and a fresh one started.
pub(super) struct Worker {
    child: std::process::Child,
    input: std::process::ChildStdin,
    answers: std::sync::mpsc::Receiver<Answer>,
}

impl Worker {
    fn start(config: &BatchConfig) -> std::io::Result<Worker> {
        let mut command = Command::new(&config.worker);
        command
            .arg("worker")
            .arg("--expected")
            .arg(&config.expected)
            .args(&config.worker_args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null());
        bound_memory(&mut command, config.memory_mb);
        let mut child = command.spawn()?;
        let input = child.stdin.take().expect("stdin was piped");
        let output = child.stdout.take().expect("stdout was piped");
        let (sender, answers) = std::sync::mpsc::channel();
        // A reader thread turns the worker's answers into messages, so the parent can
        // wait for one with a time limit.
        std::thread::spawn(move || {
            use std::io::BufRead;
            for line in std::io::BufReader::new(output).lines() {
                let Ok(line) = line else { break };
                let Some(answer) = Answer::parse(&line) else {
                    continue;
                };
                if sender.send(answer).is_err() {
                    break;
                }
            }
        });
        Ok(Worker {
            child,
            input,
            answers,
        })
    }

    pub(super) fn stop(mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// Closing its input ends a worker; it is killed should it not notice.
    pub(super) fn close(self) {
        drop(self.input);
        let mut child = self.child;
        let deadline = Instant::now() + Duration::from_secs(5);
        while Instant::now() < deadline && matches!(child.try_wait(), Ok(None)) {
            std::thread::sleep(Duration::from_millis(10));
        }
        let _ = child.kill();
        let _ = child.wait();
    }
}

/// Sends `job` to the worker (started first where there is none) and waits for its answer
/// within `timeout`. A worker that timed out or died is gone afterwards.
pub(super) fn ask(
    config: &BatchConfig,
    worker: &mut Option<Worker>,
    job: &WorkerJob,
    timeout: Duration,
) -> Result<Answer, NoAnswer> {
    if worker.is_none() {
        *worker = Some(Worker::start(config).map_err(NoAnswer::CannotStart)?);
    }
    let running = worker.as_mut().expect("started above");
    let line = serde_json::to_string(job).expect("jobs serialise");
    let sent = writeln!(running.input, "{line}").and_then(|_| running.input.flush());
    let answer = match sent {
        Ok(()) => running.answers.recv_timeout(timeout),
        Err(_) => Err(std::sync::mpsc::RecvTimeoutError::Disconnected),
    };
    match answer {
        Ok(answer) => Ok(answer),
        Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
            worker.take().expect("started above").stop();
            Err(NoAnswer::TimedOut)
        }
        Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
            let mut dead = worker.take().expect("started above");
            let status = dead
                .child
                .wait()
                .map(|s| s.to_string())
                .unwrap_or_else(|e| e.to_string());
            dead.stop();
            Err(NoAnswer::Died(status))
        }
    }
}

/// Bounds the child's address space before it runs (Unix); elsewhere only the time limit
/// applies.
fn bound_memory(command: &mut Command, memory_mb: u64) {
    #[cfg(unix)]
    {
        use std::os::unix::process::CommandExt;
        let bytes = memory_mb.saturating_mul(1 << 20) as libc::rlim_t;
        // SAFETY: setrlimit is async-signal-safe, and nothing else runs between fork and exec.
        unsafe {
            command.pre_exec(move || {
                let limit = libc::rlimit {
                    rlim_cur: bytes,
                    rlim_max: bytes,
                };
                if libc::setrlimit(libc::RLIMIT_AS, &limit) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
    }
    #[cfg(not(unix))]
    {
        let _ = (command, memory_mb);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn answers_survive_their_line() {
        let failed = Answer::Failed("the reference solution does not build:\nline 3".into());
        assert_eq!(Answer::parse(&Answer::Done.line()), Some(Answer::Done));
        assert_eq!(
            Answer::parse(&failed.line()),
            Some(Answer::Failed(
                "the reference solution does not build: line 3".into()
            ))
        );
    }

    #[test]
    fn other_output_is_not_an_answer() {
        for line in [
            "done",
            "failed: x",
            "",
            "MESA: warning: done",
            "Mesa warning",
        ] {
            assert_eq!(Answer::parse(line), None, "{line}");
        }
        let after = format!("partial line{}", Answer::Done.line());
        assert_eq!(Answer::parse(&after), Some(Answer::Done));
    }

    #[test]
    fn a_grading_job_is_tagged_in_its_line() {
        let job = WorkerJob::Grade(JobLine {
            task: "task1".into(),
            shaders: "s".into(),
            report: "r".into(),
            result: "x".into(),
            submission: "Ada".into(),
            id: "ada".into(),
        });
        let line = serde_json::to_string(&job).unwrap();
        assert!(
            line.starts_with(r#"{"job":"grade","task":"task1""#),
            "{line}"
        );
        assert_eq!(serde_json::from_str::<WorkerJob>(&line).unwrap(), job);
    }
}
