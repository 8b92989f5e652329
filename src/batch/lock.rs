//! One batch at a time on an output folder: two batches appending to one journal would
//! duplicate records, or grade one class with another's files. The lock is a file holding
//! the owner's process id and start time; a lock whose process is gone is taken over.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::BatchError;

/// The lock file of an output folder, removed when dropped.
#[derive(Debug)]
pub struct OutLock {
    path: PathBuf,
}

/// The owner a lock file names, when it can be read.
fn owner(path: &Path) -> Option<(u32, String)> {
    let text = std::fs::read_to_string(path).ok()?;
    let mut words = text.split_whitespace();
    let pid = words.next()?.parse().ok()?;
    Some((pid, words.collect::<Vec<_>>().join(" ")))
}

/// Whether a process with this id is running.
fn alive(pid: u32) -> bool {
    #[cfg(unix)]
    {
        // SAFETY: signal 0 checks for the process without sending anything.
        let result = unsafe { libc::kill(pid as libc::pid_t, 0) };
        result == 0 || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
    }
    #[cfg(not(unix))]
    {
        let _ = pid;
        true
    }
}

impl OutLock {
    /// Takes the lock of `out`, or says which batch holds it.
    pub fn acquire(out: &Path) -> Result<OutLock, BatchError> {
        let path = out.join(".lock");
        for _ in 0..2 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut file) => {
                    let started = std::time::SystemTime::now()
                        .duration_since(std::time::UNIX_EPOCH)
                        .map_or(0, |d| d.as_secs());
                    writeln!(
                        file,
                        "{} started-at-unix-seconds {started}",
                        std::process::id()
                    )
                    .map_err(|source| BatchError::Write {
                        path: path.display().to_string(),
                        source,
                    })?;
                    return Ok(OutLock { path });
                }
                Err(error) if error.kind() == std::io::ErrorKind::AlreadyExists => {
                    match owner(&path) {
                        Some((pid, since)) if alive(pid) => {
                            return Err(BatchError::Locked {
                                path: out.display().to_string(),
                                pid,
                                since,
                            })
                        }
                        // The batch that held it is gone (killed): take it over.
                        _ => {
                            let _ = std::fs::remove_file(&path);
                        }
                    }
                }
                Err(source) => {
                    return Err(BatchError::Write {
                        path: path.display().to_string(),
                        source,
                    })
                }
            }
        }
        Err(BatchError::Write {
            path: path.display().to_string(),
            source: std::io::Error::other("the lock file keeps coming back"),
        })
    }
}

impl Drop for OutLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}
