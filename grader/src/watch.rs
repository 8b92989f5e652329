//! `grade watch TASK`: the task regraded on every save of one of its files, in one grading
//! session, so the device, the framework's pipelines, the scenes and the expected images
//! stay warm; the report reloads itself in the browser when a new verdict lands.

use std::path::Path;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use notify::{EventKind, RecursiveMode, Watcher};
use shadergrade::grading::{Grader, GraderData, TaskSpec};
use shadergrade::report;

use crate::{expected_for, report_template, said, GradeArgs, Outcome};

/// An editor's save is a burst of events (a write, or a new file renamed over the old, a
/// change of mode): the task is regraded once the burst has been quiet this long.
const QUIET: Duration = Duration::from_millis(30);

/// Whether `event` touches one of `files` (by name: the folder is watched, not the files,
/// so that a save by rename, which replaces the file, is seen too).
fn touches(event: &notify::Event, files: &[&str]) -> bool {
    let changes = matches!(
        event.kind,
        EventKind::Create(_) | EventKind::Modify(_) | EventKind::Remove(_) | EventKind::Any
    );
    changes
        && event.paths.iter().any(|path| {
            path.file_name()
                .and_then(|name| name.to_str())
                .is_some_and(|name| files.contains(&name))
        })
}

pub fn run(data: &GraderData, task: &TaskSpec, args: &GradeArgs) -> Result<Outcome> {
    let grader =
        Grader::new(args.common.backend, data.clone()).context("cannot open a GPU device")?;
    let expected = expected_for(data, args);
    let template = report_template(data)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("grade-out").join(&task.name));
    let files = task.student_files();
    let (sender, events) = mpsc::channel();
    let mut watcher = notify::recommended_watcher(sender).context("cannot watch for saves")?;
    watcher
        .watch(&args.shaders, RecursiveMode::NonRecursive)
        .with_context(|| format!("cannot watch {}", args.shaders.display()))?;
    // A page left open from an earlier session must see this session's stamps as new.
    let session = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_millis() as u64);
    let mut stamp = session * 1000;
    let page = out.join("index.html");
    let mut grade = |why: String, since: Instant| -> Result<()> {
        stamp += 1;
        let mut result = grader.grade(task, &args.shaders, &expected);
        // The verdict first; the page (all its pictures) follows and reloads itself.
        println!("── {why} in {} ms", since.elapsed().as_millis());
        print!("{}", said(&result, &page, args));
        report::write_live_task_report(&mut result, &out, &template, stamp)?;
        println!(
            "watching {} for {} (Ctrl-C to stop)",
            args.shaders.display(),
            files.join(", ")
        );
        Ok(())
    };
    // What was graded last: a burst that leaves the files as they were (an editor's touch,
    // or the end of a burst that arrived while grading) is not graded again.
    let contents = || -> Vec<Option<Vec<u8>>> {
        files
            .iter()
            .map(|file| std::fs::read(args.shaders.join(file)).ok())
            .collect()
    };
    let mut graded = contents();
    grade("graded".to_owned(), Instant::now())?;
    loop {
        let event = events
            .recv()
            .context("the watch on the shaders' folder ended")?
            .context("cannot watch for saves")?;
        if !touches(&event, &files) {
            continue;
        }
        let since = Instant::now();
        while events.recv_timeout(QUIET).is_ok() {}
        let now = contents();
        if now == graded {
            continue;
        }
        graded = now;
        let saved = event
            .paths
            .iter()
            .filter_map(|p| p.file_name()?.to_str())
            .find(|name| files.contains(name))
            .unwrap_or_default()
            .to_owned();
        grade(format!("{saved} saved, regraded"), since)?;
    }
}
