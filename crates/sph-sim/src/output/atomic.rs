//! Atomic file replacement: write to a temporary file in the target's directory, flush and
//! `fsync` it, then rename it over the target.
//!
//! A reader (or a crashed run) therefore only ever sees either the old complete file or the new
//! complete file, never a half-written one. On any error the temporary file is removed and an
//! existing target is left untouched.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Distinguishes temporary files of concurrent writers within one process.
static TMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes a file atomically.
///
/// Missing parent directories of `path` are created. The closure `f` receives a buffered
/// writer onto a temporary file `.{filename}.tmp{pid}.{n}` in the same directory as `path`;
/// after `f` returns `Ok`, the buffer is flushed, the file is synced to disk and renamed over
/// `path` (replacing any existing file). If `f`, the flush, the sync or the rename fails, the
/// temporary file is removed, an existing file at `path` keeps its old content, and the error is
/// returned.
///
/// # Errors
///
/// Any I/O error from creating directories or files, from `f`, or from the rename. A `path`
/// without a file name (such as `/` or `..`) gives [`io::ErrorKind::InvalidInput`].
pub fn write_atomic<P, F>(path: P, f: F) -> io::Result<()>
where
    P: AsRef<Path>,
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let path = path.as_ref();
    let file_name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("cannot write {}: path has no file name", path.display()),
        )
    })?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&dir)?;

    let (tmp_path, file) = create_temp(&dir, &file_name.to_string_lossy())?;
    let result = write_and_sync(file, f).and_then(|()| fs::rename(&tmp_path, path));
    if let Err(e) = result {
        // Best effort: the original error is the one worth reporting.
        let _ = fs::remove_file(&tmp_path);
        return Err(e);
    }
    sync_dir(&dir);
    Ok(())
}

/// Writes `bytes` to `path` atomically (see [`write_atomic`]).
///
/// # Errors
///
/// As for [`write_atomic`].
pub fn write_atomic_bytes<P: AsRef<Path>>(path: P, bytes: &[u8]) -> io::Result<()> {
    write_atomic(path, |w| w.write_all(bytes))
}

/// Writes the string `s` to `path` atomically (see [`write_atomic`]).
///
/// # Errors
///
/// As for [`write_atomic`].
pub fn write_atomic_string<P: AsRef<Path>>(path: P, s: &str) -> io::Result<()> {
    write_atomic_bytes(path, s.as_bytes())
}

/// Creates a fresh temporary file next to the target; never reuses an existing name.
fn create_temp(dir: &Path, file_name: &str) -> io::Result<(PathBuf, File)> {
    let pid = std::process::id();
    loop {
        let n = TMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp_path = dir.join(format!(".{file_name}.tmp{pid}.{n}"));
        match OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp_path)
        {
            Ok(file) => return Ok((tmp_path, file)),
            // A stale file from an earlier process with the same id: try the next number.
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
}

/// Runs the user closure on a buffered writer, then flushes and syncs the file.
fn write_and_sync<F>(file: File, f: F) -> io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let mut writer = BufWriter::new(file);
    f(&mut writer)?;
    let file = writer.into_inner().map_err(|e| e.into_error())?;
    file.sync_all()
}

/// Syncs the directory so that the rename itself is durable. Best effort: not every platform
/// or file system supports opening or syncing directories, and the data is already safe.
fn sync_dir(dir: &Path) {
    #[cfg(unix)]
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    #[cfg(not(unix))]
    let _ = dir;
}

/// A fresh temporary path `.{name}.tmp{pid}.{n}.{ext}` beside `path`, for writers that want a
/// path rather than a stream (image encoders: the extension lets them pick the format). The
/// file is not created; [`sync_and_rename`] puts it in place.
///
/// # Errors
///
/// A `path` without a file name (`InvalidInput`).
pub fn temp_path_beside(path: &Path, ext: &str) -> io::Result<PathBuf> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| {
            io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("{} has no file name", path.display()),
            )
        })?
        .to_string_lossy()
        .into_owned();
    Ok(dir.join(format!(
        ".{name}.tmp{}.{}.{ext}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    )))
}

/// Syncs the complete temporary file `tmp` to disk and renames it over `path`.
///
/// # Errors
///
/// Any I/O error from the sync or the rename, with both paths named in its message.
pub fn sync_and_rename(tmp: &Path, path: &Path) -> io::Result<()> {
    let named = |what: String| move |e: io::Error| io::Error::new(e.kind(), format!("{what}: {e}"));
    File::open(tmp)
        .and_then(|f| f.sync_all())
        .map_err(named(format!("syncing {}", tmp.display())))?;
    fs::rename(tmp, path).map_err(named(format!(
        "renaming {} to {}",
        tmp.display(),
        path.display()
    )))
}

/// Removes the temporary files that a killed writer left in `dir` (names `.{name}.tmp{pid}.{n}`
/// of another process than this one, as [`temp_path_beside`] and [`write_atomic`] make them);
/// the number removed. A missing folder holds none.
pub fn remove_stale_temporaries(dir: &Path) -> usize {
    let Ok(entries) = fs::read_dir(dir) else {
        return 0;
    };
    let own = format!(".tmp{}.", std::process::id());
    let mut removed = 0;
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = name.strip_prefix('.') else {
            continue;
        };
        let Some(k) = rest.rfind(".tmp") else {
            continue;
        };
        let tail = &rest[k + 4..];
        let pid_digits = tail.chars().take_while(char::is_ascii_digit).count();
        let stale = pid_digits > 0
            && tail[pid_digits..].starts_with('.')
            && !rest[k..].starts_with(&own)
            && e.file_type().is_ok_and(|t| t.is_file());
        if stale && fs::remove_file(e.path()).is_ok() {
            removed += 1;
        }
    }
    removed
}

/// Writes `path` atomically: `write` fills a temporary file from [`temp_path_beside`], which is
/// then synced and renamed over `path`; on error the temporary file is removed. For writers
/// that want a path (image encoders), where [`write_atomic`] hands out a stream.
///
/// # Errors
///
/// A `path` without a file name, or any error of `write`, the sync or the rename (the caller
/// names `path` in its report).
pub fn write_atomic_via<E: From<io::Error>>(
    path: &Path,
    ext: &str,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E> {
    let tmp = temp_path_beside(path, ext)?;
    let result = write(&tmp).and_then(|()| Ok(sync_and_rename(&tmp, path)?));
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

#[doc(hidden)]
pub mod test_dir {
    //! A self-removing scratch directory for tests (of this crate and the crates above it).

    use std::path::{Path, PathBuf};
    use std::sync::atomic::{AtomicU64, Ordering};

    static COUNTER: AtomicU64 = AtomicU64::new(0);

    /// A unique directory under the system temp dir, removed on drop.
    pub struct TestDir(PathBuf);

    impl TestDir {
        /// Creates a new, empty directory whose name contains `tag`.
        pub fn new(tag: &str) -> Self {
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            let dir =
                std::env::temp_dir().join(format!("boomsph-test-{tag}-{}-{n}", std::process::id()));
            let _ = std::fs::remove_dir_all(&dir);
            std::fs::create_dir_all(&dir).unwrap();
            TestDir(dir)
        }

        /// The directory's path.
        pub fn path(&self) -> &Path {
            &self.0
        }
    }

    impl Drop for TestDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::test_dir::TestDir;
    use super::*;

    fn dir_entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn stale_temporaries_of_other_processes_are_removed() {
        let dir = TestDir::new("stale-tmp");
        let d = dir.path();
        for name in [
            ".a.csv.tmp999999.0",
            ".b.png.tmp123.4.png",
            "keep.csv",
            ".hidden",
            "x.tmp1.2",
        ] {
            fs::write(d.join(name), b"x").unwrap();
        }
        let own = format!(".c.csv.tmp{}.0", std::process::id());
        fs::write(d.join(&own), b"x").unwrap();
        assert_eq!(remove_stale_temporaries(d), 2);
        let mut left = dir_entries(d);
        left.sort();
        let mut want = vec![
            ".hidden".to_string(),
            "keep.csv".into(),
            "x.tmp1.2".into(),
            own,
        ];
        want.sort();
        assert_eq!(left, want);
        assert_eq!(remove_stale_temporaries(&d.join("missing")), 0);
    }

    #[test]
    fn writes_content_and_leaves_no_temp_file() {
        let dir = TestDir::new("atomic-ok");
        let path = dir.path().join("a.txt");
        write_atomic(&path, |w| {
            w.write_all(b"hello ")?;
            write!(w, "world {}", 42)
        })
        .unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "hello world 42");
        assert_eq!(dir_entries(dir.path()), vec!["a.txt".to_string()]);
    }

    #[test]
    fn replaces_existing_file() {
        let dir = TestDir::new("atomic-replace");
        let path = dir.path().join("b.txt");
        write_atomic_string(&path, "old content that is longer").unwrap();
        write_atomic_string(&path, "new").unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "new");
        assert_eq!(dir_entries(dir.path()), vec!["b.txt".to_string()]);
    }

    #[test]
    fn creates_parent_directories() {
        let dir = TestDir::new("atomic-mkdir");
        let path = dir.path().join("x").join("y").join("c.bin");
        write_atomic_bytes(&path, &[1, 2, 3]).unwrap();
        assert_eq!(fs::read(&path).unwrap(), vec![1, 2, 3]);
        assert_eq!(
            dir_entries(&dir.path().join("x/y")),
            vec!["c.bin".to_string()]
        );
    }

    #[test]
    fn failing_writer_keeps_old_file_and_removes_temp() {
        let dir = TestDir::new("atomic-fail");
        let path = dir.path().join("d.txt");
        write_atomic_string(&path, "old").unwrap();
        let err = write_atomic(&path, |w| {
            // Enough data to force the BufWriter to hit the temp file before failing.
            w.write_all(&vec![b'x'; 100_000])?;
            Err(io::Error::other("boom"))
        })
        .unwrap_err();
        assert_eq!(err.to_string(), "boom");
        assert_eq!(fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(dir_entries(dir.path()), vec!["d.txt".to_string()]);
    }

    #[test]
    fn failing_writer_without_old_file_leaves_nothing() {
        let dir = TestDir::new("atomic-fail-new");
        let path = dir.path().join("e.txt");
        assert!(write_atomic(&path, |_| Err(io::Error::other("nope"))).is_err());
        assert!(dir_entries(dir.path()).is_empty());
    }

    #[test]
    fn path_without_file_name_is_rejected() {
        let err = write_atomic_string("/", "x").unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
    }
}
