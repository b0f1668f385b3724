//! Temporary names of files being written, and the removal of those a killed run left.
//!
//! A file `dir/NAME` is written as `dir/.NAME.tmp-HOST-PID` and renamed when complete. The
//! host and process id say who owns a temporary file: a run removes the ones whose owner is
//! on this host and no longer running (see [`remove_stale_temps`]); temporary files of live
//! processes, of other hosts (a farm writing to a shared disk) and any other file are left.

use std::io;
use std::path::{Path, PathBuf};

/// This machine's host name (`/proc/sys/kernel/hostname`, else `$HOSTNAME`, else `localhost`),
/// with `-` and `.` kept and anything else that could confuse a file name replaced by `_`.
fn host() -> &'static str {
    static HOST: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    HOST.get_or_init(|| {
        let raw = std::fs::read_to_string("/proc/sys/kernel/hostname")
            .ok()
            .or_else(|| std::env::var("HOSTNAME").ok())
            .unwrap_or_default();
        let clean: String = raw
            .trim()
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        if clean.is_empty() {
            "localhost".into()
        } else {
            clean
        }
    })
}

/// The temporary name `dir/.NAME.tmp-HOST-PID` of `path` for this process.
#[must_use]
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}-{}", host(), std::process::id()))
}

/// For a temporary file name `.NAME.tmp-HOST-PID`: `NAME` and the owner `(HOST, PID)`.
#[must_use]
pub fn temp_owner(file_name: &str) -> Option<(&str, (&str, u32))> {
    let rest = file_name.strip_prefix('.')?;
    let (target, owner) = rest.rsplit_once(".tmp-")?;
    let (host, pid) = owner.rsplit_once('-')?;
    if target.is_empty() || host.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some((target, (host, pid.parse().ok()?)))
}

/// True when process `pid` of this host may still be running (`/proc/PID` exists). Where
/// there is no `/proc` every process counts as alive, so nothing is removed.
fn alive(pid: u32) -> bool {
    if !Path::new("/proc/self").exists() {
        return true;
    }
    pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists()
}

/// Removes the temporary files in `dir` whose target name `is_ours` accepts and whose owner
/// is a process of this host that is no longer running. Returns the paths removed.
pub fn remove_stale_temps(dir: &Path, is_ours: &dyn Fn(&str) -> bool) -> io::Result<Vec<PathBuf>> {
    let mut removed = Vec::new();
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(removed),
        Err(e) => return Err(e),
    };
    for entry in entries {
        let entry = entry?;
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let Some((target, (h, pid))) = temp_owner(name) else {
            continue;
        };
        if h != host() || alive(pid) || !is_ours(target) {
            continue;
        }
        if entry.file_type()?.is_file() {
            std::fs::remove_file(entry.path())?;
            removed.push(entry.path());
        }
    }
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temp_names_say_their_target_and_owner() {
        let p = temp_path(Path::new("/x/frame_0001.png"));
        let name = p.file_name().unwrap().to_str().unwrap();
        let (target, (h, pid)) = temp_owner(name).unwrap();
        assert_eq!(
            (target, h, pid),
            ("frame_0001.png", host(), std::process::id())
        );
        assert_eq!(p.parent(), Some(Path::new("/x")));
        assert_eq!(
            temp_owner(".a.tmp-b.tmp-my-host-12"),
            Some(("a.tmp-b", ("my-host", 12)))
        );
        for bad in ["frame_0001.png", ".a.tmp-", ".a.tmp-host-x1", "..tmp-h-1"] {
            assert_eq!(temp_owner(bad), None, "{bad}");
        }
    }

    #[test]
    fn only_dead_owners_of_this_host_lose_their_files() {
        let dir = tempfile::tempdir().unwrap();
        // A process that has exited: its pid is not running (unless reused, which is rare
        // and only leaves a file behind).
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let me = std::process::id();
        let files = [
            (format!(".f1.png.tmp-{}-{dead}", host()), true),
            (format!(".f2.png.tmp-{}-{me}", host()), false), // alive
            (format!(".f3.png.tmp-otherhost-{dead}"), false), // another machine
            (format!(".notes.txt.tmp-{}-{dead}", host()), false), // not ours
            ("f4.png".to_string(), false),
        ];
        for (f, _) in &files {
            std::fs::write(dir.path().join(f), b"x").unwrap();
        }
        let removed = remove_stale_temps(dir.path(), &|t| t.ends_with(".png")).unwrap();
        for (f, gone) in &files {
            assert_eq!(!dir.path().join(f).exists(), *gone, "{f}");
        }
        assert_eq!(removed.len(), 1);
    }
}
