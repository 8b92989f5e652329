//! The `grade` command. Only this binary prints; the library returns values and typed errors.
//!
//! Exit codes: 0 passed (or valid), 1 failed (or invalid), 2 could not grade.

use std::ffi::OsString;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use shadergrade::batch::{Answer, JobLine, WorkerJob};
use shadergrade::frontend::{self, FrontendError, InputLimits};
use shadergrade::grading::outcome::ProblemKind;
use shadergrade::grading::{Expected, Grader, GraderData, Status, TaskResult, TaskSpec};
use shadergrade::render::BackendChoice;
use shadergrade::report;

mod watch;

#[derive(Parser)]
#[command(
    name = "grade",
    version,
    about = "Grade the lab's shaders: validate them, render them headless, compare them with the reference.",
    after_help = "Grade one task with `grade TASK` (for example `grade task1`); `grade list` shows the tasks."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Validate shader files: the lab's OpenGL GLSL, checked by naga, errors on your own lines.
    Validate {
        /// Shader files; the stage comes from the name (`*_vertex.glsl`, `*.frag`, ...).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print the GLSL handed to naga after the rewrite (for debugging the grader).
        #[arg(long)]
        show_generated: bool,
        /// How diagnostics are printed.
        #[arg(long, value_enum, default_value_t = MessageFormat::Human)]
        message_format: MessageFormat,
    },
    /// List the tasks, their files and points.
    List(DataArgs),
    /// Grade every task.
    All(GradeArgs),
    /// Regrade a task on every save of its files; the HTML report reloads itself.
    Watch {
        /// The task to watch.
        task: String,
        #[command(flatten)]
        args: GradeArgs,
    },
    /// (Teachers) Re-render the goldens from the reference solutions and show what changed.
    Bless {
        #[command(flatten)]
        common: CommonArgs,
        /// Bless only these tasks (all when none are named).
        tasks: Vec<String>,
        /// The reference solutions.
        #[arg(long, default_value = "reference_shaders")]
        reference: PathBuf,
        /// The fidelity corpus (TASK/cases.toml): its seeded bugs with a hint are rendered
        /// beside the goldens as the task's known mistakes (default: tests/fidelity/ next to
        /// the grader's data).
        #[arg(long)]
        corpus: Option<PathBuf>,
    },
    /// Time the five cube-map update methods (a benchmark, not a test).
    Bench(BenchArgs),
    /// (Teachers) Grade a folder of submissions, one subfolder each; exit 0 when the batch completed.
    Batch(BatchArgs),
    /// (Teachers) Write the students' kit (skeletons, framework shaders, goldens, no
    /// solutions), a Gradescope autograder bundle, or a PrairieLearn external grader.
    Kit {
        /// The students' kit folder to create.
        #[arg(required_unless_present_any = ["gradescope", "prairielearn"])]
        out: Option<PathBuf>,
        /// Write a Gradescope autograder bundle (zip) here.
        #[arg(long)]
        gradescope: Option<PathBuf>,
        /// Write a PrairieLearn external grader (Dockerfile, entrypoint.sh) into this folder.
        #[arg(long)]
        prairielearn: Option<PathBuf>,
        #[command(flatten)]
        data: DataArgs,
    },
    /// Measure the speed/accuracy trade: the fidelity corpus at several cube sizes and tolerance presets.
    Study(StudyArgs),
    /// (Internal) Grade one submission-task for `grade batch`, in a process of its own.
    #[command(hide = true)]
    Worker(WorkerArgs),
    #[command(external_subcommand)]
    Task(Vec<OsString>),
}

#[derive(Args, Clone)]
struct BenchArgs {
    #[command(flatten)]
    common: CommonArgs,
    /// Triangles in the scene (six spheres); repeat for several scenes.
    #[arg(long = "triangles", default_values_t = [6_000u32, 120_000, 1_000_000])]
    triangles: Vec<u32>,
    /// Cube face size; repeat for several sizes.
    #[arg(long = "size", default_values_t = [256u32])]
    sizes: Vec<u32>,
    /// Samples per pixel (1 or 4); repeat for both.
    #[arg(long = "samples", default_values_t = [1u32])]
    samples: Vec<u32>,
    /// Timed runs per measurement, after one warm-up run.
    #[arg(long, default_value_t = 5)]
    runs: u32,
    /// Only these methods (six_passes, and each task's `bench` name: gs_18_vertices,
    /// gs_invocations, instancing_gs, instancing_vs_layer).
    #[arg(long = "method")]
    methods: Vec<String>,
    /// The shaders to time (default: the reference solutions).
    #[arg(long, default_value = "reference_shaders")]
    shaders: PathBuf,
    /// Also time each stage of every update (vertex, geometry, compaction, raster), each
    /// submitted on its own, after the timed runs: where the time goes.
    #[arg(long)]
    stages: bool,
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// Where the plot goes.
    #[arg(long, default_value = "grade-out/bench.png")]
    plot: PathBuf,
    /// Write the scene of the one `--triangles` count to this folder (mesh, texture,
    /// matrices) instead of timing, for the like-for-like native-GL peer
    /// (`docs/native_lab_peer.py`).
    #[arg(long, value_name = "DIR")]
    export_scene: Option<PathBuf>,
    /// Then run the like-for-like native-GL peer (`docs/native_lab_peer.py`, Python with
    /// moderngl) on the same scene and faces, and compare each method with it.
    #[arg(long)]
    against_native: bool,
}

#[derive(Args, Clone)]
struct BatchArgs {
    /// The class folder: one subfolder per submission.
    submissions: PathBuf,
    /// Where results, reports and exports go.
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    common: CommonArgs,
    /// Only these tasks (comma-separated; default: all).
    #[arg(long, value_delimiter = ',')]
    tasks: Vec<String>,
    /// Submission-tasks graded at once.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
    /// Seconds one submission-task may take before it is cut off.
    #[arg(long, default_value_t = 60)]
    timeout: u64,
    /// Address-space bound of each grading process, in MiB.
    #[arg(long, default_value_t = 8192)]
    memory_mb: u64,
    /// Continue a batch that was killed: keep the results already in OUT/results.jsonl.
    #[arg(long)]
    resume: bool,
    /// Points per task and per image (see src/batch/rubric.rs; default: the task files' points, split equally).
    #[arg(long)]
    rubric: Option<PathBuf>,
    /// Render the expected images from these reference solutions (default: reference_shaders/, else the goldens).
    #[arg(long, conflicts_with = "goldens")]
    reference: Option<PathBuf>,
    /// Use the committed goldens even where reference solutions exist.
    #[arg(long)]
    goldens: bool,
}

#[derive(Args, Clone)]
struct StudyArgs {
    #[command(flatten)]
    common: CommonArgs,
    /// Cube face sizes to try.
    #[arg(long, value_delimiter = ',', default_values_t = [64u32, 128, 256, 512, 1024])]
    sizes: Vec<u32>,
    /// Samples per pixel to try (1 and 4 are what WebGPU offers).
    #[arg(long, value_delimiter = ',', default_values_t = [1u32, 4])]
    samples: Vec<u32>,
    /// Tolerance presets to try: strict (thresholds x0.5), default, lenient (x2).
    #[arg(long, value_delimiter = ',', default_values_t = ["strict".to_string(), "default".to_string(), "lenient".to_string()])]
    presets: Vec<String>,
    /// Keep the rows of the study's JSON (next to --out) from an earlier run, grade only the
    /// settings it lacks, and write one table of both.
    #[arg(long)]
    resume: bool,
    /// Only these tasks (comma-separated; default: every task with a corpus).
    #[arg(long, value_delimiter = ',')]
    tasks: Vec<String>,
    /// The corpus: TASK/cases.toml and a folder per case.
    #[arg(long, default_value = "tests/fidelity")]
    corpus: PathBuf,
    #[arg(long, default_value = "reference_shaders")]
    reference: PathBuf,
    /// Where the Markdown table goes.
    #[arg(long, default_value = "grade-out/study.md")]
    out: PathBuf,
    #[arg(long, default_value = "grade-out/study.png")]
    plot: PathBuf,
}

#[derive(Args, Clone)]
struct WorkerArgs {
    /// The expected images (one subfolder per task).
    #[arg(long)]
    expected: PathBuf,
    #[arg(long)]
    rubric: Option<PathBuf>,
    #[command(flatten)]
    common: CommonArgs,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Format {
    Text,
    Json,
}

#[derive(Args, Clone)]
struct DataArgs {
    /// The grader's data folder (tasks, scenes, framework shaders, goldens).
    #[arg(long, env = "SHADERGRADE_DATA")]
    data: Option<PathBuf>,
}

#[derive(Args, Clone)]
struct CommonArgs {
    #[command(flatten)]
    data: DataArgs,
    /// The wgpu backend: vulkan, gl, metal, dx12 (default: WGPU_BACKEND, else the first that works).
    #[arg(long, default_value = "auto")]
    backend: BackendChoice,
}

#[derive(Args, Clone)]
struct GradeArgs {
    #[command(flatten)]
    common: CommonArgs,
    /// The folder with your shaders.
    #[arg(long, default_value = "student_shaders")]
    shaders: PathBuf,
    /// Where the report goes (default: grade-out/TASK).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Render the expected images from these reference solutions (default:
    /// reference_shaders/ next to the grader's data, when it exists).
    #[arg(long, conflicts_with = "goldens")]
    reference: Option<PathBuf>,
    /// Compare against the committed golden images even where reference solutions exist.
    #[arg(long)]
    goldens: bool,
    /// Print the report as JSON instead of the summary.
    #[arg(long)]
    json: bool,
    /// Also print every image's numbers, every note and the timings.
    #[arg(short, long)]
    verbose: bool,
    /// How diagnostics and verdicts are printed.
    #[arg(long, value_enum, default_value_t = MessageFormat::Human)]
    message_format: MessageFormat,
}

/// How the terminal output is written (cargo's `--message-format`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum MessageFormat {
    /// Errors drawn on the student's lines, verdicts in words.
    Human,
    /// `FILE:LINE:COL: error: MESSAGE` per diagnostic (VS Code's `$gcc` problem matcher,
    /// vim's quickfix), a line per verdict.
    Short,
    /// One JSON object per line: each diagnostic, then each verdict.
    Json,
}

#[derive(Parser)]
#[command(name = "grade TASK")]
struct TaskCli {
    #[command(flatten)]
    args: GradeArgs,
}

/// What a run ended with, mapped to the exit code.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
enum Outcome {
    Passed = 0,
    Failed = 1,
    CouldNotGrade = 2,
}

/// Keeps freed memory in the process instead of handing it back to the kernel at once.
/// Mesa's CPU drivers (lavapipe, llvmpipe) allocate and free vertex and binning buffers of
/// tens of megabytes for every draw; with glibc's defaults each one is a fresh `mmap`, and
/// zero-filling its pages on first touch took 29 % of the six-pass update's time
/// (`perf record -e cpu-clock` on `grade bench --method six_passes`, docs/performance.md).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn keep_freed_memory() {
    // SAFETY: mallopt only changes glibc's allocation thresholds; it is called before any
    // other thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 256 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 512 << 20);
        libc::mallopt(libc::M_TOP_PAD, 16 << 20);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn keep_freed_memory() {}

/// Mesa's Vulkan device-selection layer (an implicit layer) asks Wayland for the default
/// GPU, and libwayland prints `error: XDG_RUNTIME_DIR is invalid or not set in the
/// environment.` twice where there is no desktop session (a headless run, CI, ssh). wgpu
/// picks the adapter itself, so there the layer is turned off, unless the user set it.
fn quiet_headless_vulkan() {
    let session = std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|dir| Path::new(&dir).is_dir());
    if !session && std::env::var_os("NODEVICE_SELECT").is_none() {
        std::env::set_var("NODEVICE_SELECT", "1");
    }
}

fn main() -> ExitCode {
    keep_freed_memory();
    // Before any thread exists: setting the environment is not thread-safe.
    quiet_headless_vulkan();
    let cli = Cli::parse();
    match run(cli) {
        Ok(outcome) => ExitCode::from(outcome as u8),
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::from(Outcome::CouldNotGrade as u8)
        }
    }
}

fn color() -> bool {
    std::io::stdout().is_terminal() && std::env::var_os("NO_COLOR").is_none()
}

fn run(cli: Cli) -> Result<Outcome> {
    match cli.command {
        Command::Validate {
            files,
            show_generated,
            message_format,
        } => Ok(validate(&files, show_generated, message_format)),
        Command::List(args) => list(&args),
        Command::All(args) => {
            let data = GraderData::locate(args.common.data.data.as_deref())?;
            let tasks = data.tasks()?;
            grade_tasks(&data, &tasks, &args)
        }
        Command::Bless {
            common,
            tasks,
            reference,
            corpus,
        } => bless(&common, &tasks, &reference, corpus.as_deref()),
        Command::Bench(args) => bench(&args),
        Command::Batch(args) => batch(&args),
        Command::Worker(args) => worker(&args),
        Command::Study(args) => study(&args),
        Command::Kit {
            out,
            gradescope,
            prairielearn,
            data,
        } => kit(
            out.as_deref(),
            gradescope.as_deref(),
            prairielearn.as_deref(),
            &data,
        ),
        Command::Watch { task, args } => {
            let data = GraderData::locate(args.common.data.data.as_deref())?;
            let task = data.task(&task)?;
            watch::run(&data, &task, &args)
        }
        Command::Task(words) => {
            let name = words[0].to_string_lossy().into_owned();
            let mut argv = vec![OsString::from(format!("grade {name}"))];
            argv.extend(words.into_iter().skip(1));
            let parsed = TaskCli::try_parse_from(argv).unwrap_or_else(|e| e.exit());
            let data = GraderData::locate(parsed.args.common.data.data.as_deref())?;
            let task = data.task(&name)?;
            grade_tasks(&data, &[task], &parsed.args)
        }
    }
}

fn list(args: &DataArgs) -> Result<Outcome> {
    let data = GraderData::locate(args.data.as_deref())?;
    for task in data.tasks()? {
        println!(
            "{:<14} {:>5.1} points  {}",
            task.name, task.points, task.title
        );
        println!("{:<14} files: {}", "", task.student_files().join(", "));
    }
    Ok(Outcome::Passed)
}

fn expected_for(data: &GraderData, args: &GradeArgs) -> Expected {
    if args.goldens {
        return Expected::Goldens;
    }
    match args
        .reference
        .clone()
        .or_else(|| data.default_reference_dir())
    {
        Some(dir) => Expected::Reference(dir),
        None => Expected::Goldens,
    }
}

/// What the terminal says of a graded task, in the message format asked for.
fn said(result: &TaskResult, page: &Path, args: &GradeArgs) -> String {
    let detail = if args.verbose {
        report::terminal::Detail::Verbose
    } else {
        report::terminal::Detail::Short
    };
    match args.message_format {
        MessageFormat::Human => report::terminal::summary(result, Some(page), color(), detail),
        MessageFormat::Short => report::terminal::short(result),
        MessageFormat::Json => report::terminal::json_messages(result),
    }
}

/// The HTML report's template.
fn report_template(data: &GraderData) -> Result<String> {
    let path = data.template("report.html");
    std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read the report template {}", path.display()))
}

fn grade_tasks(data: &GraderData, tasks: &[TaskSpec], args: &GradeArgs) -> Result<Outcome> {
    let grader =
        Grader::new(args.common.backend, data.clone()).context("cannot open a GPU device")?;
    let expected = expected_for(data, args);
    let template = report_template(data)?;
    let mut outcome = Outcome::Passed;
    let mut results: Vec<TaskResult> = Vec::new();
    for task in tasks {
        let mut result = grader.grade(task, &args.shaders, &expected);
        let dir = match &args.out {
            Some(out) if tasks.len() == 1 => out.clone(),
            Some(out) => out.join(&task.name),
            None => Path::new("grade-out").join(&task.name),
        };
        let page = report::write_task_report(&mut result, &dir, &template, report::Pictures::All)?;
        if !args.json {
            print!("{}", said(&result, &page, args));
        }
        outcome = outcome.max(match result.status {
            Status::Passed => Outcome::Passed,
            Status::Failed => Outcome::Failed,
            Status::Error => Outcome::CouldNotGrade,
        });
        results.push(result);
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&results)?);
    } else if tasks.len() > 1 && args.message_format == MessageFormat::Human {
        let points: f32 = results.iter().map(|r| r.points).sum();
        let max: f32 = results.iter().map(|r| r.max_points).sum();
        let passed = results
            .iter()
            .filter(|r| r.status == Status::Passed)
            .count();
        println!(
            "{passed} of {} tasks passed, {points:.1} of {max:.1} points",
            results.len()
        );
        let skeletons = results
            .iter()
            .all(|r| r.problems.iter().any(|p| p.kind == ProblemKind::Skeleton));
        if skeletons && data.default_reference_dir().is_some() {
            println!("Every task is still the lab's skeleton. To see a passing run: grade all --shaders reference_shaders");
        }
    }
    Ok(outcome)
}

fn bless(
    common: &CommonArgs,
    names: &[String],
    reference: &Path,
    corpus: Option<&Path>,
) -> Result<Outcome> {
    let data = GraderData::locate(common.data.data.as_deref())?;
    let tasks: Vec<TaskSpec> = if names.is_empty() {
        data.tasks()?
    } else {
        names
            .iter()
            .map(|n| data.task(n))
            .collect::<Result<_, _>>()?
    };
    let grader = Grader::new(common.backend, data.clone()).context("cannot open a GPU device")?;
    println!("rendering goldens on {}", grader.gpu.adapter);
    let mut outcome = Outcome::Passed;
    for task in &tasks {
        match grader.bless(task, reference) {
            Ok(changes) => {
                for (image, change) in changes {
                    match change {
                        None => println!("{:<14} {image:<12} new", task.name),
                        Some(error) if error <= 1.0 / 65535.0 => {
                            println!("{:<14} {image:<12} unchanged", task.name)
                        }
                        // The comparison reports a golden of another size as an infinite
                        // difference.
                        Some(error) if error.is_infinite() => println!(
                            "{:<14} {image:<12} changed size (the task's render settings changed)",
                            task.name
                        ),
                        Some(error) => println!(
                            "{:<14} {image:<12} changed, largest difference {error:.4}",
                            task.name
                        ),
                    }
                }
            }
            Err(problem) => {
                println!("{:<14} could not render: {}", task.name, problem.message);
                outcome = Outcome::CouldNotGrade;
                continue;
            }
        }
        let Some(corpus) = corpus
            .map(Path::to_path_buf)
            .or_else(|| grader.data.default_corpus_dir())
        else {
            continue;
        };
        let blessed = shadergrade::grading::mistakes::bless(
            &grader,
            task,
            reference,
            &corpus.join(&task.name),
            &grader.goldens_root(),
            true,
        )?;
        for mistake in blessed {
            match mistake.outcome {
                Ok(images) => println!(
                    "{:<14} mistake {} changes {images} images",
                    task.name, mistake.name
                ),
                Err(why) => println!("{:<14} mistake {} left out: {why}", task.name, mistake.name),
            }
        }
    }
    Ok(outcome)
}

fn bench(args: &BenchArgs) -> Result<Outcome> {
    use shadergrade::render::target::SAMPLE_COUNTS;
    if let Some(n) = args.samples.iter().find(|n| !SAMPLE_COUNTS.contains(n)) {
        anyhow::bail!("--samples {n}: WebGPU draws with 1 or 4 samples per pixel");
    }
    if let Some(dir) = &args.export_scene {
        let [triangles] = args.triangles[..] else {
            anyhow::bail!("--export-scene writes one scene: give exactly one --triangles");
        };
        shadergrade::bench::export_scene(triangles, dir)?;
        println!(
            "the scene of --triangles {triangles} written to {}",
            dir.display()
        );
        return Ok(Outcome::Passed);
    }
    if args.against_native
        && (args.triangles.len() != 1 || args.sizes.len() != 1 || args.samples != [1])
    {
        anyhow::bail!(
            "--against-native compares one scene: give one --triangles and one --size, at one sample"
        );
    }
    let data = GraderData::locate(args.common.data.data.as_deref())?;
    let gpu =
        shadergrade::render::Gpu::open(args.common.backend).context("cannot open a GPU device")?;
    let mut config = shadergrade::bench::BenchConfig {
        triangles: args.triangles.clone(),
        sizes: args.sizes.clone(),
        samples: args.samples.clone(),
        runs: args.runs.max(1),
        stages: args.stages,
        ..Default::default()
    };
    if !args.methods.is_empty() {
        config.methods = args.methods.clone();
    }
    let text = matches!(args.format, Format::Text);
    if text {
        eprintln!(
            "timing on {} ({} runs after a warm-up; backend {})",
            gpu.adapter, config.runs, gpu.adapter.chosen
        );
    }
    let mut report = shadergrade::bench::run(&gpu, &data, &args.shaders, &config, &mut |run| {
        if text {
            eprintln!(
                "  {:<22} {:>9} triangles {:>5}px  median {:8.2} ms",
                run.method, run.triangles, run.size, run.median_ms
            );
        }
    })?;
    if args.against_native {
        if text {
            eprintln!("the native peer on the same scene ({} runs)", config.runs);
        }
        let scene = (args.triangles[0], args.sizes[0], config.runs);
        let native = shadergrade::bench::native::run(&data, &args.shaders, scene)?;
        for run in &mut report.runs {
            run.native_median_ms = native.get(&run.method).copied();
        }
    }
    if let Some(parent) = args.plot.parent() {
        std::fs::create_dir_all(parent)?;
    }
    let labelled = shadergrade::bench::plot::write(&report, &args.plot)
        .map_err(|e| anyhow::anyhow!("cannot draw the plot: {e}"))?;
    match args.format {
        Format::Text => {
            print!("{}", report.table());
            println!(
                "plot: {}{}",
                args.plot.display(),
                if labelled {
                    ""
                } else {
                    " (no font found: drawn without labels)"
                }
            );
        }
        Format::Json => println!("{}", serde_json::to_string_pretty(&report)?),
    }
    Ok(Outcome::Passed)
}

fn load_rubric(path: Option<&Path>) -> Result<shadergrade::batch::rubric::Rubric> {
    Ok(match path {
        Some(path) => shadergrade::batch::rubric::Rubric::load(path)?,
        None => Default::default(),
    })
}

fn batch(args: &BatchArgs) -> Result<Outcome> {
    use shadergrade::batch::{self, BatchConfig, Progress};
    let data = GraderData::locate(args.common.data.data.as_deref())?;
    let all = data.tasks()?;
    let tasks: Vec<TaskSpec> = if args.tasks.is_empty() {
        all
    } else {
        args.tasks
            .iter()
            .map(|n| data.task(n))
            .collect::<Result<_, _>>()?
    };
    let rubric = load_rubric(args.rubric.as_deref())?;
    if let Some(warning) = shadergrade::batch::submission::class_warning(&args.submissions) {
        eprintln!("warning: {warning}");
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create the output folder {}", args.out.display()))?;
    let out = args
        .out
        .canonicalize()
        .with_context(|| format!("cannot find the output folder {}", args.out.display()))?;
    // The expected images, once for the whole class: rendered from the reference where
    // there is one, else the committed goldens.
    let reference = if args.goldens {
        None
    } else {
        args.reference
            .clone()
            .or_else(|| data.default_reference_dir())
    };
    // The workers render the expected images from the reference into the batch's own
    // folder before they grade (see `batch::run`); without a reference, the goldens.
    let expected = match &reference {
        Some(_) => out.join(".work").join("expected"),
        None => data.root.join("goldens"),
    };
    let mut worker_args = vec![
        "--data".to_owned(),
        data.root.display().to_string(),
        "--backend".to_owned(),
        args.common.backend.to_string(),
    ];
    if let Some(rubric) = &args.rubric {
        worker_args.push("--rubric".into());
        worker_args.push(rubric.canonicalize()?.display().to_string());
    }
    let config = BatchConfig {
        class: args.submissions.clone(),
        out: out.clone(),
        tasks,
        jobs: args.jobs.max(1),
        timeout: std::time::Duration::from_secs(args.timeout.max(1)),
        memory_mb: args.memory_mb,
        resume: args.resume,
        worker: std::env::current_exe()?,
        worker_args,
        expected,
        mistakes_over: reference.clone().or_else(|| data.default_reference_dir()),
        reference,
        rubric,
        max_file_bytes: InputLimits::default().max_file_bytes as u64,
        class_template: std::fs::read_to_string(data.template("class.html"))?,
    };
    // A bar on a terminal; nothing in CI or when the output is not a terminal.
    let interactive = std::io::stderr().is_terminal() && std::env::var_os("CI").is_none();
    let bar = indicatif::ProgressBar::hidden();
    if interactive {
        bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
    }
    let records = batch::run(&config, &mut |event| match event {
        Progress::Started { total, skipped } => {
            bar.set_length(total as u64);
            bar.set_position(skipped as u64);
        }
        Progress::Finished(record) => {
            bar.inc(1);
            bar.set_message(format!("{} {}", record.submission, record.task));
        }
        Progress::Warning(warning) => bar.suspend(|| eprintln!("warning: {warning}")),
    })?;
    bar.finish_and_clear();
    let submissions: std::collections::BTreeSet<&str> =
        records.iter().map(|r| r.id.as_str()).collect();
    println!(
        "graded {} submission-tasks of {} submissions into {}",
        records.len(),
        submissions.len(),
        out.display()
    );
    println!("grades: {}", out.join("grades.csv").display());
    println!("overview: {}", out.join("index.html").display());
    Ok(Outcome::Passed)
}

/// `grade worker`: grades the jobs `grade batch` sends, one JSON line each on standard
/// input, answering on standard output after each (`batch::worker::Answer`); the device,
/// scenes and framework pipelines are built once for all of them.
fn worker(args: &WorkerArgs) -> Result<Outcome> {
    use std::io::BufRead;
    let data = GraderData::locate(args.common.data.data.as_deref())?;
    let rubric = load_rubric(args.rubric.as_deref())?;
    let mut grader =
        Grader::new(args.common.backend, data.clone()).context("cannot open a GPU device")?;
    // Workers grade side by side: a method timed here would be timed against the others.
    grader.time_methods = false;
    let template = std::fs::read_to_string(data.template("report.html"))?;
    let expected = Expected::GoldensIn(args.expected.clone());
    // The task files, read once for every job.
    let tasks: std::collections::BTreeMap<String, TaskSpec> = data
        .tasks()?
        .into_iter()
        .map(|task| (task.name.clone(), task))
        .collect();
    let task = |name: &str| -> Result<TaskSpec> {
        match tasks.get(name) {
            Some(task) => Ok(task.clone()),
            None => Ok(data.task(name)?),
        }
    };
    for line in std::io::stdin().lock().lines() {
        let job: WorkerJob = serde_json::from_str(&line?)?;
        let spec = task(job.task())?;
        let answer = match &job {
            WorkerJob::Prepare { reference, .. } => {
                prepare_task(&grader, &rubric.apply(&spec), reference, &args.expected)
            }
            WorkerJob::KnownMistakes { reference, .. } => {
                match grader.prepare_known_mistakes(&rubric.apply(&spec), reference, &expected) {
                    Ok(true) => Answer::Done,
                    Ok(false) => Answer::Failed(stale_goldens(&spec, reference)),
                    Err(error) => Answer::Failed(error.to_string()),
                }
            }
            WorkerJob::Grade(job) => {
                grade_job(&grader, (&spec, &rubric, &template), job, &expected)?;
                Answer::Done
            }
        };
        println!("{}", answer.line());
    }
    Ok(Outcome::Passed)
}

/// A worker's preparation of a task: its expected images rendered from the reference into
/// `expected`.
fn prepare_task(grader: &Grader, task: &TaskSpec, reference: &Path, expected: &Path) -> Answer {
    match grader.bless_into(task, reference, expected) {
        Ok(_) => Answer::Done,
        Err(problem) => {
            let file = problem.file.as_deref().unwrap_or("");
            Answer::Failed(format!(
                "{}: {}",
                reference.join(file).display(),
                problem.message
            ))
        }
    }
}

/// A worker's grading of one job: the report, then the record, renamed into place.
fn grade_job(
    grader: &Grader,
    (task, rubric, template): (&TaskSpec, &shadergrade::batch::rubric::Rubric, &str),
    job: &JobLine,
    expected: &Expected,
) -> Result<()> {
    let started = std::time::Instant::now();
    let mut result = grader.grade(&rubric.apply(task), &job.shaders, expected);
    report::write_task_report(
        &mut result,
        &job.report,
        template,
        report::Pictures::Failures,
    )?;
    let record = shadergrade::batch::record_from_result(
        (&job.submission, &job.id),
        &result,
        task,
        rubric,
        None,
        started.elapsed().as_secs_f64(),
    );
    let temporary = job.result.with_extension("partial");
    std::fs::write(&temporary, serde_json::to_string(&record)?)?;
    std::fs::rename(&temporary, &job.result)?;
    Ok(())
}

fn kit(
    out: Option<&Path>,
    gradescope: Option<&Path>,
    prairielearn: Option<&Path>,
    data: &DataArgs,
) -> Result<Outcome> {
    use shadergrade::batch::kit;
    let data = GraderData::locate(data.data.as_deref())?;
    let binary = std::env::current_exe()?;
    let kept = known_mistakes_for_kit(&data)?;
    if let Some(out) = out {
        kit::students(&data, out, &kept)?;
        println!("students' kit written to {} (skeletons, framework shaders, goldens; no reference solutions)", out.display());
    }
    if let Some(zip) = gradescope {
        kit::gradescope(&data, &binary, zip, &kept)?;
        println!("Gradescope autograder bundle written to {}", zip.display());
    }
    if let Some(folder) = prairielearn {
        kit::prairielearn(&data, &binary, folder, &kept)?;
        println!(
            "PrairieLearn external grader written to {}",
            folder.display()
        );
    }
    Ok(Outcome::Passed)
}

/// The known mistakes a kit carries beside its goldens: rendered where they are missing or
/// stale (with the reference solutions and the corpus at hand), and only the goldens' own.
fn known_mistakes_for_kit(data: &GraderData) -> Result<shadergrade::batch::kit::KeptMistakes> {
    use shadergrade::grading::mistakes;
    let (Some(reference), Some(_)) = (data.default_reference_dir(), data.default_corpus_dir())
    else {
        eprintln!("warning: no reference solutions or fidelity corpus beside {}: the kit carries the known mistakes already rendered, if any", data.root.display());
        return Ok(None);
    };
    let mut kept = std::collections::BTreeMap::new();
    let grader =
        Grader::new(Default::default(), data.clone()).context("cannot open a GPU device")?;
    for task in data.tasks()? {
        // Without them the kit still grades: it only names no mistake.
        let unnamed = match grader.prepare_known_mistakes(&task, &reference, &Expected::Goldens) {
            Ok(true) => None,
            Ok(false) => Some(stale_goldens(&task, &reference)),
            Err(error) => Some(error.to_string()),
        };
        if let Some(why) = unnamed {
            eprintln!(
                "warning: {}: {why}; the kit names no known mistake",
                task.name
            );
        }
        let goldens = grader
            .load_goldens(&task)
            .map_err(|p| anyhow::anyhow!("{}: {}", task.name, p.message))?;
        kept.insert(task.name.clone(), mistakes::fingerprint(&goldens));
    }
    Ok(Some(kept))
}

/// Why no known mistake goes beside goldens the reference does not pass against.
fn stale_goldens(task: &TaskSpec, reference: &Path) -> String {
    format!(
        "the reference in {} does not pass against the goldens (run `grade bless {}`)",
        reference.display(),
        task.name
    )
}

fn study(args: &StudyArgs) -> Result<Outcome> {
    use shadergrade::render::target::SAMPLE_COUNTS;
    use shadergrade::study;
    if let Some(n) = args.samples.iter().find(|n| !SAMPLE_COUNTS.contains(n)) {
        anyhow::bail!("--samples {n}: WebGPU draws with 1 or 4 samples per pixel");
    }
    let data = GraderData::locate(args.common.data.data.as_deref())?;
    let tasks: Vec<TaskSpec> = if args.tasks.is_empty() {
        data.tasks()?
    } else {
        args.tasks
            .iter()
            .map(|n| data.task(n))
            .collect::<Result<_, _>>()?
    };
    let presets: Vec<(&str, f32)> = args
        .presets
        .iter()
        .map(|name| {
            study::PRESETS
                .iter()
                .find(|(preset, _)| preset == name)
                .copied()
                .ok_or_else(|| {
                    anyhow::anyhow!("--presets {name}: the presets are strict, default, lenient")
                })
        })
        .collect::<Result<_>>()?;
    let json = args.out.with_extension("json");
    let done: Vec<study::StudyRow> = if args.resume && json.is_file() {
        serde_json::from_str(&std::fs::read_to_string(&json)?)
            .with_context(|| format!("cannot read the earlier study {}", json.display()))?
    } else {
        Vec::new()
    };
    let mut grader =
        Grader::new(args.common.backend, data.clone()).context("cannot open a GPU device")?;
    // The study measures verdicts at other settings, whose known mistakes no one reads.
    grader.name_mistakes = false;
    eprintln!("study on {}", grader.gpu.adapter);
    if let Some(parent) = args.out.parent() {
        std::fs::create_dir_all(parent)?;
    }
    let mut finished = done.clone();
    let rows = study::run(
        &grader,
        &tasks,
        &args.corpus,
        &args.reference,
        &study::StudyGrid {
            sizes: &args.sizes,
            samples: &args.samples,
            presets: &presets,
        },
        done,
        &mut |row| {
            // The study so far, after every row: a long run that stops can be resumed.
            finished.push(row.clone());
            if let Ok(text) = serde_json::to_string_pretty(&finished) {
                let _ = std::fs::write(&json, text);
            }
            eprintln!(
            "  {:<13} {:>5} x{} {:<8} bugs caught {}/{}, false failures {}/{}, {:.1} ms per grading",
            row.task, row.cube_size, row.samples, row.preset, row.bugs_caught, row.bugs, row.false_failures, row.correct, row.ms_per_grading
        );
        },
    );
    let table = study::table(&rows);
    std::fs::write(
        &args.out,
        format!(
            "Study on {}\n\nAll tasks together:\n\n{}\nPer task:\n\n{table}",
            grader.gpu.adapter,
            study::summary(&rows)
        ),
    )?;
    std::fs::write(&json, serde_json::to_string_pretty(&rows)?)?;
    if let Some(parent) = args.plot.parent() {
        std::fs::create_dir_all(parent)?;
    }
    study::plot(&rows, &args.plot).map_err(|e| anyhow::anyhow!("cannot draw the plot: {e}"))?;
    print!("{table}");
    println!(
        "table: {} · plot: {}",
        args.out.display(),
        args.plot.display()
    );
    Ok(Outcome::Passed)
}

/// One file's validation in each message format.
struct Validated {
    outcome: Outcome,
    human: String,
    short: String,
    diagnostics: Vec<serde_json::Value>,
    /// An error on no line (an unknown stage, a time limit, the grader's own).
    error: Option<String>,
}

fn validated(path: &Path, limits: &InputLimits, show_generated: bool) -> Validated {
    let shown = path.display();
    let failed = |outcome, human: String, error: &dyn std::fmt::Display| Validated {
        outcome,
        human,
        short: format!("{shown}: error: {error}\n"),
        diagnostics: Vec::new(),
        error: Some(error.to_string()),
    };
    match frontend::validate_file(path, limits) {
        Ok(compiled) => {
            let generated = if show_generated {
                format!("{}\n", compiled.generated.text)
            } else {
                String::new()
            };
            Validated {
                outcome: Outcome::Passed,
                human: format!("{shown}: valid {} shader\n{generated}", compiled.stage),
                short: String::new(),
                diagnostics: Vec::new(),
                error: None,
            }
        }
        Err(FrontendError::Invalid(diagnostics) | FrontendError::Unlinked(diagnostics)) => {
            Validated {
                outcome: Outcome::Failed,
                human: format!("{shown}: invalid\n{}", diagnostics.render(color())),
                short: diagnostics.render_short(),
                diagnostics: diagnostics.to_json(),
                error: None,
            }
        }
        Err(error @ (FrontendError::UnknownStage { .. } | FrontendError::TimedOut { .. })) => {
            let human = format!("{shown}: invalid\nerror: {error}\n");
            failed(Outcome::Failed, human, &error)
        }
        Err(error) => {
            let human = format!("{shown}: could not be validated\nerror: {error}\n");
            failed(Outcome::CouldNotGrade, human, &error)
        }
    }
}

fn validate(files: &[PathBuf], show_generated: bool, format: MessageFormat) -> Outcome {
    let limits = InputLimits::default();
    let mut outcome = Outcome::Passed;
    for path in files {
        let said = validated(path, &limits, show_generated);
        match format {
            MessageFormat::Human => print!("{}", said.human),
            MessageFormat::Short => print!("{}", said.short),
            MessageFormat::Json => {
                for diagnostic in &said.diagnostics {
                    println!("{diagnostic}");
                }
                let valid = said.outcome == Outcome::Passed;
                let verdict = serde_json::json!({
                    "reason": "validated", "file": path, "valid": valid, "error": said.error,
                });
                println!("{verdict}");
            }
        }
        outcome = outcome.max(said.outcome);
    }
    outcome
}
