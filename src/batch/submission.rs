//! Reading a class folder without trusting it: each subfolder is one submission; only
//! regular shader files inside it, within the size limit, are copied to a private staging
//! folder, and graders read only the copies. Symlinks and anything that leaves the
//! submission's folder are refused without being opened.

use std::io::Read;
use std::path::{Path, PathBuf};

use crate::frontend::Stage;

/// What happened to one entry of a submission's folder.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct FileNote {
    pub file: String,
    pub note: String,
}

/// A submission, its accepted files staged.
#[derive(Clone, Debug)]
pub struct Submission {
    /// The folder's name, as shown in exports; bytes that are not UTF-8 are written as
    /// `\xFC`, so that two names never look alike.
    pub name: String,
    /// A name safe for file paths, unique in the class.
    pub id: String,
    pub staged: PathBuf,
    pub accepted: Vec<String>,
    pub notes: Vec<FileNote>,
    /// Why the folder is not graded at all (a symbolic link, unreadable); every task of
    /// it gets a row that says so.
    pub refused: Option<String>,
}

/// A folder name for people: valid UTF-8 as it is, other bytes as `\xNN`.
pub fn shown_name(name: &std::ffi::OsStr) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        let mut shown = String::new();
        let mut bytes = name.as_bytes();
        loop {
            match std::str::from_utf8(bytes) {
                Ok(valid) => {
                    shown.push_str(valid);
                    return shown;
                }
                Err(error) => {
                    let (valid, rest) = bytes.split_at(error.valid_up_to());
                    shown.push_str(std::str::from_utf8(valid).expect("checked"));
                    let bad = error.error_len().unwrap_or(rest.len()).max(1);
                    for byte in &rest[..bad] {
                        shown.push_str(&format!("\\x{byte:02X}"));
                    }
                    bytes = &rest[bad..];
                }
            }
        }
    }
    #[cfg(not(unix))]
    {
        name.to_string_lossy().into_owned()
    }
}

/// Turns any folder name into a file-name-safe id.
pub fn safe_id(name: &str) -> String {
    let id: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let id = id.trim_start_matches('.').to_owned();
    if id.is_empty() {
        "_".to_owned()
    } else {
        id
    }
}

/// A warning about a class folder that may not be what the teacher meant: one with no
/// submission folders, or one with shader files at its top level (one student's folder
/// given as the class). None when it looks like a class, or cannot be read (the batch
/// then says so itself).
pub fn class_warning(class: &Path) -> Option<String> {
    let entries: Vec<_> = std::fs::read_dir(class)
        .ok()?
        .filter_map(Result::ok)
        .collect();
    let mut shaders: Vec<String> = entries
        .iter()
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".glsl"))
        .collect();
    shaders.sort();
    let folders = entries
        .iter()
        .filter(|e| e.file_type().is_ok_and(|t| t.is_dir() || t.is_symlink()))
        .count();
    if !shaders.is_empty() {
        let shown = shaders
            .iter()
            .take(3)
            .cloned()
            .collect::<Vec<_>>()
            .join(", ");
        let more = if shaders.len() > 3 { ", ..." } else { "" };
        return Some(format!(
            "the class folder {} has shader files at its top level ({shown}{more}): it looks like one submission; `grade batch` grades each subfolder as a submission (grade one student's folder with `grade TASK --shaders DIR`)",
            class.display()
        ));
    }
    (folders == 0).then(|| {
        format!(
            "the class folder {} holds no submission folders: nothing to grade",
            class.display()
        )
    })
}

/// Lists the submissions of `class` (sorted by name) and stages their files under
/// `staging`. Nothing outside a submission's own folder is ever opened.
/// `skip` is a folder inside the class not to take for a submission (the batch's own
/// output folder).
pub fn discover(
    class: &Path,
    staging: &Path,
    max_file_bytes: u64,
    skip: Option<&Path>,
) -> Result<Vec<Submission>, super::BatchError> {
    let mut entries: Vec<_> = std::fs::read_dir(class)
        .map_err(|source| super::BatchError::Class {
            path: class.display().to_string(),
            source,
        })?
        .filter_map(Result::ok)
        .collect();
    entries.sort_by_key(|e| e.file_name());
    let skip = skip.and_then(|s| s.canonicalize().ok());
    let mut submissions = Vec::new();
    let mut used_ids = std::collections::BTreeSet::new();
    for entry in entries {
        let Ok(metadata) = std::fs::symlink_metadata(entry.path()) else {
            continue;
        };
        let link = metadata.file_type().is_symlink();
        // Files beside the submissions (a README, a zip) are not submissions.
        if !metadata.is_dir() && !link {
            continue;
        }
        if skip.is_some() && entry.path().canonicalize().ok() == skip {
            continue;
        }
        let name = shown_name(&entry.file_name());
        let mut id = safe_id(&name);
        while !used_ids.insert(id.clone()) {
            id.push('_');
        }
        let staged = staging.join(&id);
        std::fs::create_dir_all(&staged).map_err(|source| super::BatchError::Write {
            path: staged.display().to_string(),
            source,
        })?;
        let mut submission = Submission {
            name,
            id,
            staged,
            accepted: Vec::new(),
            notes: Vec::new(),
            refused: None,
        };
        if link {
            // A symlinked submission folder could point anywhere: it is never read.
            submission.refused = Some("refused: the submission folder is a symbolic link".into());
        } else if let Err(error) = stage_files(&entry.path(), &mut submission, max_file_bytes) {
            submission.refused = Some(format!(
                "the submission folder {} cannot be read: {error}",
                entry.path().display()
            ));
        } else if submission.accepted.is_empty() {
            stage_one_folder_down(&entry.path(), &mut submission, max_file_bytes)?;
        }
        submissions.push(submission);
    }
    Ok(submissions)
}

/// A submission zipped as a folder has its shaders one folder down: where the top level
/// has none and exactly one folder, that folder's shaders are taken, with a note.
fn stage_one_folder_down(
    folder: &Path,
    submission: &mut Submission,
    max_file_bytes: u64,
) -> Result<(), super::BatchError> {
    let folders: Vec<PathBuf> = std::fs::read_dir(folder)
        .map(|entries| {
            entries
                .filter_map(Result::ok)
                .filter(|e| std::fs::symlink_metadata(e.path()).is_ok_and(|m| m.is_dir()))
                .map(|e| e.path())
                .collect()
        })
        .unwrap_or_default();
    let [inner] = folders.as_slice() else {
        return Ok(());
    };
    let before = submission.notes.len();
    if let Err(error) = stage_files(inner, submission, max_file_bytes) {
        submission.notes.truncate(before);
        submission.notes.push(FileNote {
            file: shown_name(inner.file_name().unwrap_or_default()),
            note: format!("ignored: cannot be read ({error})"),
        });
        return Ok(());
    }
    if !submission.accepted.is_empty() {
        let name = shown_name(inner.file_name().unwrap_or_default());
        submission.notes.push(FileNote {
            file: format!("{name}/"),
            note: format!(
                "the shaders were found one folder down, in `{name}/` (zipped as a folder?); they were graded from there"
            ),
        });
    }
    Ok(())
}

impl Submission {
    /// Takes a staged file whose name differs from `wanted` only in letter case as
    /// `wanted` (Windows and macOS keep such names apart from the lab's), with a note.
    pub fn match_case(&mut self, wanted: &str) {
        if self.accepted.iter().any(|a| a == wanted) {
            return;
        }
        let Some(found) = self
            .accepted
            .iter()
            .find(|a| a.eq_ignore_ascii_case(wanted))
            .cloned()
        else {
            return;
        };
        if std::fs::copy(self.staged.join(&found), self.staged.join(wanted)).is_ok() {
            self.accepted.push(wanted.to_owned());
            self.notes.push(FileNote {
                file: found.clone(),
                note: format!("graded as `{wanted}`: the names differ only in letter case; name it `{wanted}`"),
            });
        }
    }
}

fn stage_files(
    folder: &Path,
    submission: &mut Submission,
    max_file_bytes: u64,
) -> std::io::Result<()> {
    let mut files: Vec<_> = std::fs::read_dir(folder)?.filter_map(Result::ok).collect();
    files.sort_by_key(|e| e.file_name());
    for file in files {
        let raw_name = file.file_name();
        let shown = raw_name.to_string_lossy().into_owned();
        let mut note = |text: &str| {
            submission.notes.push(FileNote {
                file: shown.clone(),
                note: text.to_owned(),
            })
        };
        let Some(name) = raw_name.to_str() else {
            note("ignored: the file name is not UTF-8");
            continue;
        };
        let Ok(metadata) = std::fs::symlink_metadata(file.path()) else {
            note("ignored: cannot be inspected");
            continue;
        };
        if metadata.file_type().is_symlink() {
            note("refused: a symbolic link (never followed or read)");
            continue;
        }
        if metadata.is_dir() {
            note("ignored: a folder (shaders are read from the submission's top level)");
            continue;
        }
        if !metadata.is_file() {
            note("ignored: not a regular file");
            continue;
        }
        // `Reflection_Fragment.glsl` is still a shader; `match_case` takes it by its name.
        if Stage::from_path(Path::new(&name.to_ascii_lowercase())).is_none() {
            note("ignored: not a shader file (its name names no stage)");
            continue;
        }
        if metadata.len() > max_file_bytes {
            note(&format!(
                "refused: {} bytes, over the {max_file_bytes}-byte limit for a shader",
                metadata.len()
            ));
            continue;
        }
        // Read at most the limit (the file may grow between the check and the read), and
        // copy, so that graders never touch the student's folder.
        let mut bytes = Vec::new();
        let opened = open_no_follow(&file.path());
        match opened.and_then(|f| f.take(max_file_bytes + 1).read_to_end(&mut bytes)) {
            Ok(_) if bytes.len() as u64 > max_file_bytes => {
                note("refused: grew over the size limit while being read");
                continue;
            }
            Ok(_) => {}
            Err(error) => {
                note(&format!("ignored: cannot be read ({error})"));
                continue;
            }
        }
        let copy = submission.staged.join(name);
        std::fs::write(&copy, &bytes).map_err(|error| {
            std::io::Error::new(
                error.kind(),
                format!("cannot write the staging copy {}: {error}", copy.display()),
            )
        })?;
        submission.accepted.push(name.to_owned());
    }
    Ok(())
}

/// Opens a file refusing to follow a symlink swapped in after the check.
fn open_no_follow(path: &Path) -> std::io::Result<std::fs::File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NOFOLLOW);
    }
    options.open(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_safe_and_never_empty() {
        assert_eq!(safe_id("Jan Novák"), "Jan_Nov_k");
        assert_eq!(safe_id("../../etc"), "_.._etc");
        assert_eq!(safe_id("..."), "_");
        assert_eq!(safe_id("ok-name_1"), "ok-name_1");
    }
}
