//! `grade batch`: a class folder graded so that one submission cannot stop the class.
//!
//! Each (submission, task) runs in a child process of its own (`grade worker`) with a time
//! limit and a memory bound; a hang, a driver crash or a panic costs that task only. The
//! expected images are rendered once for the class, by the workers, before any grades.
//! Every result is appended to `results.jsonl` as soon as it exists, so a killed batch
//! loses nothing and `--resume` goes on from there; the exports are written atomically at
//! the end.

pub mod export;
pub mod kit;
pub mod lock;
pub mod rubric;
pub mod submission;
pub mod worker;

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::grading::{TaskResult, TaskSpec};
pub use submission::{FileNote, Submission};
pub use worker::{Answer, JobLine, WorkerJob};
use worker::{NoAnswer, Worker};

/// How a submission-task ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RecordStatus {
    Passed,
    Failed,
    /// A file the task needs is missing (or was refused).
    Missing,
    TimedOut,
    /// The worker died (a driver crash, a panic, the memory bound).
    Crashed,
    /// The grader could not grade (its own problem, not the student's).
    Error,
}

/// One image's outcome, for the long export and partial credit.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ImageRecord {
    pub name: String,
    pub passed: bool,
    pub points: f32,
    pub max_points: f32,
    pub max_abs_error: f32,
    pub mean_abs_error: f32,
    pub bad_share: f32,
    pub flip_mean: f32,
    pub nan_count: u64,
    pub reason: String,
}

impl RecordStatus {
    /// Whether the record is a verdict on the student's work (and not the machine's
    /// failure), so that `--resume` keeps it.
    pub fn is_verdict(self) -> bool {
        matches!(
            self,
            RecordStatus::Passed
                | RecordStatus::Failed
                | RecordStatus::Missing
                | RecordStatus::TimedOut
        )
    }
}

/// One line of `results.jsonl`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Record {
    pub submission: String,
    pub id: String,
    pub task: String,
    pub status: RecordStatus,
    pub points: f32,
    pub max_points: f32,
    pub reason: String,
    pub images: Vec<ImageRecord>,
    pub adapter: String,
    pub grader_version: String,
    /// The task's report, relative to the batch's output folder.
    pub report: Option<String>,
    pub seconds: f64,
}

#[derive(Clone, Debug)]
pub struct BatchConfig {
    pub class: PathBuf,
    pub out: PathBuf,
    pub tasks: Vec<TaskSpec>,
    pub jobs: usize,
    pub timeout: Duration,
    pub memory_mb: u64,
    pub resume: bool,
    /// The `grade` executable that runs `grade worker`.
    pub worker: PathBuf,
    /// Arguments every worker gets (data folder, backend).
    pub worker_args: Vec<String>,
    /// Where the expected images are (one subfolder per task).
    pub expected: PathBuf,
    /// The reference solutions the workers render the expected images from, into
    /// `expected`, before they grade; None where `expected` holds the goldens.
    pub reference: Option<PathBuf>,
    /// The reference solutions the workers render the known mistakes over, beside the
    /// expected images, before they grade: `reference`, or beside the goldens the
    /// checkout's reference solutions where there are; None: those already rendered.
    pub mistakes_over: Option<PathBuf>,
    pub rubric: rubric::Rubric,
    pub max_file_bytes: u64,
    /// The class overview's minijinja template.
    pub class_template: String,
}

#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    #[error("cannot read the class folder {path}")]
    Class {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("cannot write {path}")]
    Write {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{task}: the reference does not render: {message}")]
    Reference { task: String, message: String },
    #[error("another batch (process {pid}, {since}) is writing to {path}; wait for it, or choose another --out")]
    Locked {
        path: String,
        pid: u32,
        since: String,
    },
}

/// Progress, told to the caller (who may draw a bar).
pub enum Progress<'a> {
    Started {
        total: usize,
        skipped: usize,
    },
    Finished(&'a Record),
    /// Something the teacher should know that costs no point (a task's known mistakes
    /// that could not be prepared, say).
    Warning(&'a str),
}

/// Reads the records a previous run left, skipping a torn last line.
pub fn read_records(path: &Path) -> Vec<Record> {
    std::fs::read_to_string(path)
        .map(|text| {
            text.lines()
                .filter_map(|l| serde_json::from_str(l).ok())
                .collect()
        })
        .unwrap_or_default()
}

/// The record of a task whose files are not all there.
fn missing_record(
    submission: &Submission,
    task: &TaskSpec,
    missing: &[String],
    rubric: &rubric::Rubric,
) -> Record {
    let refused: Vec<String> = submission
        .notes
        .iter()
        .filter(|n| missing.contains(&n.file))
        .map(|n| format!("{}: {}", n.file, n.note))
        .collect();
    let reason = if refused.is_empty() {
        format!("missing: {}", missing.join(", "))
    } else {
        refused.join("; ")
    };
    Record {
        submission: submission.name.clone(),
        id: submission.id.clone(),
        task: task.name.clone(),
        status: RecordStatus::Missing,
        points: 0.0,
        max_points: rubric.task_points(task),
        reason,
        images: Vec::new(),
        adapter: String::new(),
        grader_version: env!("CARGO_PKG_VERSION").to_owned(),
        report: None,
        seconds: 0.0,
    }
}

/// Turns a worker's result into a record, with the rubric's points.
pub fn record_from_result(
    (submission, id): (&str, &str),
    result: &TaskResult,
    task: &TaskSpec,
    rubric: &rubric::Rubric,
    report: Option<String>,
    seconds: f64,
) -> Record {
    let status = match result.status {
        crate::grading::Status::Passed => RecordStatus::Passed,
        crate::grading::Status::Failed => RecordStatus::Failed,
        crate::grading::Status::Error => RecordStatus::Error,
    };
    let credited = crate::grading::outcome::images_earn_points(result.status, &result.problems);
    let image_points = rubric.image_points(task, result.images.iter().map(|i| i.name.as_str()));
    let images: Vec<ImageRecord> = result
        .images
        .iter()
        .zip(&image_points)
        .map(|(image, &max)| ImageRecord {
            name: image.name.clone(),
            passed: image.verdict.passed,
            points: if image.verdict.passed && credited {
                max
            } else {
                0.0
            },
            max_points: max,
            max_abs_error: image.stats.max_abs_error,
            mean_abs_error: image.stats.mean_abs_error,
            bad_share: image.stats.bad_share,
            flip_mean: image.stats.flip_mean,
            nan_count: image.stats.nan_count,
            reason: image.verdict.reason.clone(),
        })
        .collect();
    Record {
        submission: submission.to_owned(),
        id: id.to_owned(),
        task: task.name.clone(),
        status,
        points: images.iter().map(|i| i.points).fold(0.0, |a, b| a + b),
        max_points: rubric.task_points(task),
        reason: reason_with_hints(result),
        images,
        adapter: result.adapter.to_string(),
        grader_version: result.grader_version.clone(),
        report,
        seconds,
    }
}

/// A grading's summary, with the hints of the known mistakes its pictures are (what a
/// student reads on Gradescope or PrairieLearn).
fn reason_with_hints(result: &TaskResult) -> String {
    match crate::report::distinct_hints(result).as_slice() {
        [] => result.summary.clone(),
        [one] => format!(
            "{}. Your pictures are exactly those of a known mistake: {one}",
            result.summary
        ),
        several => format!(
            "{}. Your pictures are exactly those of {} known mistakes, which draw the same; one of them is yours: {}",
            result.summary,
            several.len(),
            several.join("; or ")
        ),
    }
}

struct Job {
    submission: Submission,
    task: TaskSpec,
}

/// Adds what staging noticed about the task's files (a name matched across letter case,
/// shaders found one folder down) to the record's reason, where the student reads it.
fn annotate(record: &mut Record, job: &Job) {
    let files = job.task.student_files();
    let notes: Vec<String> = job
        .submission
        .notes
        .iter()
        .filter(|n| {
            n.note.starts_with("graded as") && files.iter().any(|f| f.eq_ignore_ascii_case(&n.file))
                || n.note.starts_with("the shaders were found one folder down")
        })
        .map(|n| format!("note: {}: {}", n.file, n.note))
        .collect();
    if !notes.is_empty() {
        record.reason = format!("{} ({})", record.reason, notes.join("; "));
    }
}

/// Runs one job on `worker` (starting one if needed) and waits at most the time limit.
fn run_job(config: &BatchConfig, worker: &mut Option<Worker>, job: &Job) -> Record {
    let started = Instant::now();
    let report_rel = format!("reports/{}/{}", job.submission.id, job.task.name);
    let result_path = config
        .out
        .join(".work")
        .join(format!("{}--{}.json", job.submission.id, job.task.name));
    let _ = std::fs::remove_file(&result_path);
    let failed = |reason: String, status: RecordStatus| Record {
        submission: job.submission.name.clone(),
        id: job.submission.id.clone(),
        task: job.task.name.clone(),
        status,
        points: 0.0,
        max_points: config.rubric.task_points(&job.task),
        reason,
        images: Vec::new(),
        adapter: String::new(),
        grader_version: env!("CARGO_PKG_VERSION").to_owned(),
        report: None,
        seconds: started.elapsed().as_secs_f64(),
    };
    let line = WorkerJob::Grade(JobLine {
        task: job.task.name.clone(),
        shaders: job.submission.staged.clone(),
        report: config.out.join(&report_rel),
        result: result_path.clone(),
        submission: job.submission.name.clone(),
        id: job.submission.id.clone(),
    });
    match worker::ask(config, worker, &line, config.timeout) {
        Ok(_) => {}
        Err(NoAnswer::CannotStart(error)) => {
            return failed(
                format!("cannot start the grader: {error}"),
                RecordStatus::Error,
            )
        }
        Err(NoAnswer::TimedOut) => {
            return failed(
                format!(
                    "timed out after {} s (a shader that never finishes, e.g. an endless loop); the other tasks are graded",
                    config.timeout.as_secs()
                ),
                RecordStatus::TimedOut,
            );
        }
        Err(NoAnswer::Died(status)) => {
            return failed(
                format!("the grader process died while grading this task ({status}): a driver crash, a panic or the memory bound"),
                RecordStatus::Crashed,
            );
        }
    }
    // The worker writes its record itself; the parent adds the wall time and the report.
    match std::fs::read_to_string(&result_path)
        .ok()
        .and_then(|t| serde_json::from_str::<Record>(&t).ok())
    {
        Some(mut record) => {
            record.seconds = started.elapsed().as_secs_f64();
            record.report = Some(format!("{report_rel}/index.html"));
            record
        }
        None => failed(
            "the grader finished without a result".into(),
            RecordStatus::Error,
        ),
    }
}

/// Grades the class. Returns every record (earlier ones too, with `resume`).
pub fn run(
    config: &BatchConfig,
    progress: &mut (dyn FnMut(Progress<'_>) + Send),
) -> Result<Vec<Record>, BatchError> {
    let work = config.out.join(".work");
    std::fs::create_dir_all(&work).map_err(write_error(&work))?;
    let _lock = lock::OutLock::acquire(&config.out)?;
    let submissions = discover_submissions(config, &work.join("staging"))?;
    let (mut records, journal) = Journal::resume(config)?;
    let done: BTreeSet<(String, String)> = records
        .iter()
        .map(|r| (r.id.clone(), r.task.clone()))
        .collect();
    let (queue, immediate) = plan_jobs(config, &submissions, &done);
    progress(Progress::Started {
        total: submissions.len() * config.tasks.len(),
        skipped: done.len(),
    });
    for record in immediate {
        if !journal.append(&record) {
            break;
        }
        progress(Progress::Finished(&record));
        records.push(record);
    }
    let finished = grade_queue(config, queue, &journal, progress)?;
    if let Some(error) = journal.error.into_inner().expect("the error lock") {
        return Err(error);
    }
    records.extend(finished);
    let order: BTreeMap<&str, usize> = config
        .tasks
        .iter()
        .enumerate()
        .map(|(i, t)| (t.name.as_str(), i))
        .collect();
    records.sort_by(|a, b| {
        (&a.id, order.get(a.task.as_str())).cmp(&(&b.id, order.get(b.task.as_str())))
    });
    // The journal keeps every task a run graded; the exports and the totals cover the
    // tasks of this run only, so `total` and `max_total` count the same tasks.
    records.retain(|r| order.contains_key(r.task.as_str()));
    let notes: BTreeMap<String, (String, Vec<FileNote>)> = submissions
        .iter()
        .map(|s| (s.id.clone(), (s.name.clone(), s.notes.clone())))
        .collect();
    export::write_all(config, &records, &notes)?;
    Ok(records)
}

fn write_error(path: &Path) -> impl FnOnce(std::io::Error) -> BatchError {
    let path = path.display().to_string();
    move |source| BatchError::Write { path, source }
}

/// The class's submissions, staged under `staging`, with each task's file names matched
/// whatever their letter case.
fn discover_submissions(
    config: &BatchConfig,
    staging: &Path,
) -> Result<Vec<submission::Submission>, BatchError> {
    let _ = std::fs::remove_dir_all(staging);
    let mut submissions = submission::discover(
        &config.class,
        staging,
        config.max_file_bytes,
        Some(&config.out),
    )?;
    for submission in &mut submissions {
        for task in &config.tasks {
            for file in task.student_files() {
                submission.match_case(file);
            }
        }
    }
    Ok(submissions)
}

/// `results.jsonl`, appended to by every worker thread. A line that cannot be written
/// stops the batch: a grade only on screen is a grade lost. The first failure is kept.
struct Journal {
    path: PathBuf,
    file: Mutex<std::fs::File>,
    error: Mutex<Option<BatchError>>,
}

impl Journal {
    /// Opens the journal for this run, with the records kept from an earlier one.
    fn resume(config: &BatchConfig) -> Result<(Vec<Record>, Journal), BatchError> {
        let path = config.out.join("results.jsonl");
        // A resumed run keeps the verdicts on the students' work; a record that ended for
        // another reason (a crashed worker, an error of the grader's) is graded again.
        let records: Vec<Record> = if config.resume {
            read_records(&path)
                .into_iter()
                .filter(|r| r.status.is_verdict())
                .collect()
        } else {
            Vec::new()
        };
        // Start the journal anew with the records kept, so that a line torn by a kill does
        // not swallow the next one appended after it.
        let mut kept = String::new();
        for record in &records {
            kept.push_str(&serde_json::to_string(record).expect("records serialise"));
            kept.push('\n');
        }
        std::fs::write(&path, kept).map_err(write_error(&path))?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .create(true)
            .open(&path)
            .map_err(write_error(&path))?;
        let journal = Journal {
            path,
            file: Mutex::new(file),
            error: Mutex::new(None),
        };
        Ok((records, journal))
    }

    /// Appends one record; false (the error kept) where it could not be written.
    fn append(&self, record: &Record) -> bool {
        let mut file = self.file.lock().expect("the journal lock");
        // One line per record, flushed at once: a killed batch keeps every finished line.
        let written = writeln!(
            file,
            "{}",
            serde_json::to_string(record).expect("records serialise")
        )
        .and_then(|_| file.flush())
        .and_then(|_| file.sync_data());
        match written {
            Ok(()) => true,
            Err(source) => {
                let mut first = self.error.lock().expect("the error lock");
                first.get_or_insert(BatchError::Write {
                    path: self.path.display().to_string(),
                    source,
                });
                false
            }
        }
    }

    fn failed(&self) -> bool {
        self.error.lock().expect("the error lock").is_some()
    }
}

/// The jobs left to grade, and the records written without a worker (a refused folder, a
/// missing file).
fn plan_jobs(
    config: &BatchConfig,
    submissions: &[submission::Submission],
    done: &BTreeSet<(String, String)>,
) -> (VecDeque<Job>, Vec<Record>) {
    let mut queue = VecDeque::new();
    let mut immediate = Vec::new();
    for submission in submissions {
        for task in &config.tasks {
            if done.contains(&(submission.id.clone(), task.name.clone())) {
                continue;
            }
            if let Some(reason) = &submission.refused {
                let mut record = missing_record(submission, task, &[], &config.rubric);
                record.reason = reason.clone();
                immediate.push(record);
                continue;
            }
            let missing: Vec<String> = task
                .student_files()
                .iter()
                .filter(|f| !submission.accepted.iter().any(|a| a == *f))
                .map(|f| f.to_string())
                .collect();
            if missing.is_empty() {
                queue.push_back(Job {
                    submission: submission.clone(),
                    task: task.clone(),
                });
            } else {
                immediate.push(missing_record(submission, task, &missing, &config.rubric));
            }
        }
    }
    (queue, immediate)
}

/// Grades the queue on `config.jobs` threads, each with a worker process of its own;
/// returns the records in the order they finished. Where the expected images come from
/// the reference, the workers first render them, each a share of the tasks, then the known
/// mistakes beside them (beside the goldens too, where the reference is at hand), and none
/// grades before all are rendered.
fn grade_queue(
    config: &BatchConfig,
    queue: VecDeque<Job>,
    journal: &Journal,
    progress: &mut (dyn FnMut(Progress<'_>) + Send),
) -> Result<Vec<Record>, BatchError> {
    let progress = Mutex::new(progress);
    let tell = |event: Progress<'_>| (progress.lock().expect("the progress lock"))(event);
    // Each task to grade: its expected images from the reference, then its known mistakes,
    // in one worker, which renders the reference once for both.
    let preparations = config
        .tasks
        .iter()
        .filter(|task| queue.iter().any(|job| job.task.name == task.name))
        .map(|task| {
            let expected = config.reference.iter().map(|reference| WorkerJob::Prepare {
                task: task.name.clone(),
                reference: reference.clone(),
            });
            let mistakes = config
                .mistakes_over
                .iter()
                .map(|reference| WorkerJob::KnownMistakes {
                    task: task.name.clone(),
                    reference: reference.clone(),
                });
            expected.chain(mistakes).collect::<Vec<_>>()
        })
        .filter(|jobs| !jobs.is_empty())
        .collect();
    // Two scopes, so that a thread that panics while preparing cannot leave the others
    // waiting for it: the workers the first one started go on to grade in the second.
    let (workers, refused) = prepare_all(config, preparations, &tell);
    if let Some(error) = refused {
        workers.into_iter().flatten().for_each(Worker::close);
        return Err(error);
    }
    let queue = Mutex::new(queue);
    let finished: Mutex<Vec<Record>> = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for mut worker in workers {
            let (queue, finished, tell) = (&queue, &finished, &tell);
            scope.spawn(move || {
                while !journal.failed() {
                    let Some(job) = queue.lock().expect("the queue lock").pop_front() else {
                        break;
                    };
                    let record = grade_with_retry(config, &mut worker, &job);
                    if !journal.append(&record) {
                        break;
                    }
                    tell(Progress::Finished(&record));
                    finished.lock().expect("the results lock").push(record);
                }
                if let Some(worker) = worker {
                    worker.close();
                }
            });
        }
    });
    Ok(finished.into_inner().unwrap_or_default())
}

/// The preparations on `config.jobs` threads, each task's in order on one: its expected
/// images (a failure stops the batch), its known mistakes (a failure costs the hints,
/// never a point, and is a warning). Returns each thread's worker, still running.
fn prepare_all(
    config: &BatchConfig,
    preparations: Vec<Vec<WorkerJob>>,
    tell: &(dyn Fn(Progress<'_>) + Sync),
) -> (Vec<Option<Worker>>, Option<BatchError>) {
    let jobs = Mutex::new(VecDeque::from(preparations));
    let refused: Mutex<Option<BatchError>> = Mutex::new(None);
    let workers = std::thread::scope(|scope| {
        let threads: Vec<_> = (0..config.jobs.max(1))
            .map(|_| {
                scope.spawn(|| {
                    let mut worker: Option<Worker> = None;
                    let refusing = || refused.lock().expect("the refusal lock").is_some();
                    while !refusing() {
                        let next = jobs.lock().expect("the jobs lock").pop_front();
                        let Some(task_jobs) = next else { break };
                        for job in &task_jobs {
                            match prepare(config, &mut worker, job) {
                                Ok(None) => {}
                                Ok(Some(warning)) => tell(Progress::Warning(&warning)),
                                Err(error) => {
                                    *refused.lock().expect("the refusal lock") = Some(error);
                                    break;
                                }
                            }
                        }
                    }
                    worker
                })
            })
            .collect();
        threads
            .into_iter()
            .map(|thread| thread.join().expect("a preparing thread"))
            .collect()
    });
    (workers, refused.into_inner().expect("the refusal lock"))
}

/// A preparation may render a task's whole corpus of known mistakes: it gets a limit of
/// its own, not a student's.
const PREPARATION_TIMEOUT: Duration = Duration::from_secs(600);

/// One preparation by a worker; the expected images once more in a fresh worker where the
/// first died or timed out. Expected images that cannot be rendered stop the batch; known
/// mistakes that cannot be are a warning (returned).
fn prepare(
    config: &BatchConfig,
    worker: &mut Option<Worker>,
    job: &WorkerJob,
) -> Result<Option<String>, BatchError> {
    let expected = matches!(job, WorkerJob::Prepare { .. });
    let timeout = config.timeout.max(PREPARATION_TIMEOUT);
    let mut tries = Vec::new();
    // The hints are not worth a second wait.
    for _ in 0..if expected { 2 } else { 1 } {
        match worker::ask(config, worker, job, timeout) {
            Ok(Answer::Done) => return Ok(None),
            Ok(Answer::Failed(message)) => {
                tries.push(message);
                break;
            }
            Err(NoAnswer::CannotStart(error)) => {
                tries.push(format!("cannot start the grader: {error}"))
            }
            Err(NoAnswer::TimedOut) => {
                tries.push(format!("timed out after {} s", timeout.as_secs()))
            }
            Err(NoAnswer::Died(status)) => {
                tries.push(format!("the grader process died ({status})"))
            }
        }
    }
    let (task, message) = (job.task().to_owned(), tries.join("; then "));
    if expected {
        Err(BatchError::Reference { task, message })
    } else {
        Ok(Some(format!(
            "{task}: {message}; no known mistake is named"
        )))
    }
}

/// One job; where it ended for a reason that is not the student's doing (a worker killed
/// from outside, say), once more in a fresh worker.
fn grade_with_retry(config: &BatchConfig, worker: &mut Option<Worker>, job: &Job) -> Record {
    let mut record = run_job(config, worker, job);
    if !record.status.is_verdict() {
        if let Some(dead) = worker.take() {
            dead.stop();
        }
        let first = record.reason.clone();
        record = run_job(config, worker, job);
        if !record.status.is_verdict() {
            record.reason = format!("{} (and on the first try: {first})", record.reason);
        }
    }
    // After the retry too: a record graded on the second try keeps the folder's notes.
    annotate(&mut record, job);
    record
}
