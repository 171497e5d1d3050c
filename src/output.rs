//! Output files written atomically: into a temporary file beside the target,
//! renamed over the requested name only once complete, so an interrupted or
//! failed command never leaves a half-written file under that name.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

static OVERWRITE: AtomicBool = AtomicBool::new(false);

/// Allows replacing existing output files (the CLI's `--force`). Off by
/// default: an existing file is never overwritten.
pub fn allow_overwrite(allow: bool) {
    OVERWRITE.store(allow, Ordering::Relaxed);
}

/// Refuses an output that exists already unless overwriting is allowed.
pub fn check_target(path: &Path) -> io::Result<()> {
    if !OVERWRITE.load(Ordering::Relaxed) && path.exists() {
        return Err(io::Error::new(
            io::ErrorKind::AlreadyExists,
            "exists already (give --force to replace it)",
        ));
    }
    Ok(())
}

/// Gives the finished file `temporary` its name `target`. Without
/// overwriting allowed this refuses a `target` that exists, atomically: the
/// file is linked under its name (which fails if the name is taken, even by
/// a file that appeared since the checks before the work, such as another
/// run's output) and the temporary name removed. On a file system without
/// hard links it falls back to a check and a rename. On an error the
/// temporary file is left to the caller.
pub fn persist(temporary: &Path, target: &Path) -> io::Result<()> {
    if OVERWRITE.load(Ordering::Relaxed) {
        return fs::rename(temporary, target);
    }
    match fs::hard_link(temporary, target) {
        Ok(()) => fs::remove_file(temporary),
        Err(e) if e.kind() == io::ErrorKind::AlreadyExists => Err(io::Error::new(
            io::ErrorKind::AlreadyExists,
            "was written by another command while this one ran (give --force to replace it)",
        )),
        Err(_) => {
            check_target(target)?;
            fs::rename(temporary, target)
        }
    }
}

/// Checks an output before any work: its folder exists and can be written
/// to, and the file is absent (or overwriting is allowed). The error says
/// what is wrong, for a message that names the path as the user gave it.
pub fn check_output(path: &Path) -> Result<(), String> {
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !folder.is_dir() {
        return Err(format!("the folder {} does not exist", folder.display()));
    }
    if path.is_dir() {
        return Err("is a folder, not a file".into());
    }
    check_target(path).map_err(|e| e.to_string())?;
    // Writing is the only sure test of permission (read-only mounts, ACLs).
    let probe = folder.join(format!(".trackdyn-probe-{}", std::process::id()));
    match fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
    {
        Ok(_) => {
            let _ = fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => Err(format!(
            "cannot write in the folder {}: {e}",
            folder.display()
        )),
    }
}

/// The temporary name a file is written under before it is renamed to `path`.
pub fn temporary_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_owned());
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// The file a temporary name of [`temporary_path`] stands for, with the id
/// of the process that wrote it: `.run.mcap.tmp-4242` → (`run.mcap`, 4242).
pub fn temporary_target(temporary: &Path) -> Option<(PathBuf, u32)> {
    let name = temporary.file_name()?.to_str()?;
    let (target, pid) = name.strip_prefix('.')?.rsplit_once(".tmp-")?;
    let pid = pid.parse().ok()?;
    (!target.is_empty()).then(|| (temporary.with_file_name(target), pid))
}

/// The temporary files of `path` left by processes that are no longer
/// running: what a run killed by SIGKILL, the out-of-memory killer or a
/// power loss leaves. Where the system cannot say whether a process runs
/// (no `/proc`), every temporary file of `path` is listed.
pub fn leftovers(path: &Path) -> Vec<PathBuf> {
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let Ok(entries) = fs::read_dir(folder) else {
        return Vec::new();
    };
    let Some(name) = path.file_name() else {
        return Vec::new();
    };
    let knows_processes = Path::new("/proc/self/stat").exists();
    let mut found: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .map(|e| path.with_file_name(e.file_name()))
        .filter(|candidate| {
            temporary_target(candidate).is_some_and(|(target, pid)| {
                target.file_name() == Some(name)
                    && pid != std::process::id()
                    && !(knows_processes && runs(pid))
            })
        })
        .collect();
    found.sort();
    found
}

/// Whether process `pid` runs (Linux's `/proc`): a zombie, dead but not
/// yet reaped by its parent, does not.
fn runs(pid: u32) -> bool {
    fs::read_to_string(format!("/proc/{pid}/stat")).is_ok_and(|stat| {
        // `PID (COMMAND) STATE ...`; the command may hold spaces and parentheses.
        let state = stat.rsplit_once(')').map(|(_, rest)| rest.trim_start());
        !state.is_some_and(|s| s.starts_with('Z') || s.starts_with('X'))
    })
}

/// Writes `path` through `write`, via a temporary file renamed at the end.
/// On any error the temporary file is removed and `path` is left untouched.
pub fn write_atomic<F>(path: &Path, write: F) -> io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    check_target(path)?;
    let tmp = temporary_path(path);
    let result = (|| {
        let file = File::create(&tmp)?;
        let mut out = BufWriter::new(file);
        write(&mut out)?;
        let file = out.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        persist(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_write_leaves_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.json");
        let err = write_atomic(&target, |w| {
            w.write_all(b"{\"half\":")?;
            Err(io::Error::other("interrupted"))
        });
        assert!(err.is_err());
        assert!(!target.exists());
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn outputs_are_checked_for_folder_and_existence() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("no/such/folder/x.mcap");
        let e = check_output(&missing).unwrap_err();
        assert!(
            e.contains("does not exist") && e.contains("no/such/folder"),
            "{e}"
        );
        let there = dir.path().join("x.json");
        check_output(&there).unwrap();
        fs::write(&there, "{}").unwrap();
        assert!(check_output(&there).unwrap_err().contains("--force"));
        assert!(check_output(dir.path()).is_err());
        // The probe leaves nothing behind.
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    /// The race of two commands to one output: a file that appears under
    /// the name after the checks is neither replaced nor joined.
    #[test]
    fn a_target_that_appeared_meanwhile_is_kept() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.mcap");
        let temporary = temporary_path(&target);
        fs::write(&temporary, b"late").unwrap();
        fs::write(&target, b"first").unwrap();
        let e = persist(&temporary, &target).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::AlreadyExists);
        assert!(e.to_string().contains("--force"), "{e}");
        assert_eq!(fs::read(&target).unwrap(), b"first");
        assert_eq!(fs::read(&temporary).unwrap(), b"late");
        fs::remove_file(&target).unwrap();
        persist(&temporary, &target).unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"late");
        assert!(!temporary.exists());
    }

    #[test]
    fn a_temporary_name_says_its_file_and_process() {
        let target = Path::new("out/run.mcap");
        let temporary = temporary_path(target);
        assert_eq!(
            temporary_target(&temporary),
            Some((target.to_path_buf(), std::process::id()))
        );
        assert_eq!(temporary_target(Path::new("run.mcap")), None);
        assert_eq!(temporary_target(Path::new(".run.mcap.tmp-x")), None);
    }

    #[test]
    fn leftovers_are_the_temporaries_of_processes_gone() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("run.mcap");
        // A process id above Linux's largest (2^22) runs nowhere.
        let gone = dir.path().join(".run.mcap.tmp-4194999");
        for name in [
            ".run.mcap.tmp-4194999",
            ".other.mcap.tmp-4194999",
            "run.mcap",
        ] {
            fs::write(dir.path().join(name), b"").unwrap();
        }
        // This process's own temporary file is not a leftover.
        fs::write(temporary_path(&target), b"").unwrap();
        assert_eq!(leftovers(&target), [gone]);
        if Path::new("/proc/self/stat").exists() {
            assert!(runs(std::process::id()) && !runs(4_194_999));
        }
    }

    #[test]
    fn complete_write_renames() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.txt");
        write_atomic(&target, |w| w.write_all(b"done")).unwrap();
        assert_eq!(fs::read_to_string(&target).unwrap(), "done");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
