//! Every file knit3d reads or writes goes through here, before any parser sees a byte.
//!
//! Reading ([`read`], [`read_text`]): only regular files (a directory, a FIFO, a device such as
//! `/dev/zero` is refused at once, naming the file), never more than a cap, each input read
//! once. Any failure is bad input ([`Error::Input`], exit status 2) naming the file.
//!
//! Writing ([`write`], [`refuse_inputs`], [`stdout`]): a regular file is replaced atomically by a
//! temporary file created exclusively (unpredictable name, `O_EXCL`, never through a planted
//! link) beside it and renamed over it; a symbolic link is written through to the file it
//! names, never replaced; a character device (`/dev/null`, a terminal) is written straight
//! to; a FIFO, a socket, a block device or a directory is refused. Temporary files of a run that
//! was killed mid-save are recognisable by name and removed by the next save beside them.

use std::borrow::Cow;
use std::io::{Read, Write};
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

use crate::{Error, Result};

/// The largest project file read: 500,000 stitches (`generate`'s limit) take about 50 MB.
pub const MAX_PROJECT_BYTES: u64 = 128 << 20;
/// The largest progress file read (a few ranges per patch; 16 MB is thousands of times that).
pub const MAX_PROGRESS_BYTES: u64 = 16 << 20;
/// The largest seam file read (hand-written: a few kilobytes).
pub const MAX_SEAMS_BYTES: u64 = 16 << 20;

/// Marks our temporary files: `.NAME.knit3d-tmp.RANDOM` beside `NAME`.
const TMP_MARK: &str = ".knit3d-tmp.";
/// A temporary file older than this is left over from a killed run (a save takes milliseconds).
const STALE_AFTER: Duration = Duration::from_secs(60);

/// What kind of thing is at a path, for messages.
fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        "a directory"
    } else if t.is_fifo() {
        "a FIFO (named pipe)"
    } else if t.is_socket() {
        "a socket"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_symlink() {
        "a symbolic link"
    } else {
        "a file"
    }
}

/// Reads the regular file at `path` (links followed), at most `limit` bytes. `what` names the
/// kind of file for messages ("OBJ", "seam", "project").
pub fn read(path: &Path, limit: u64, what: &str) -> Result<Vec<u8>> {
    let bad = |message: String| Error::input(path, message);
    let meta = std::fs::metadata(path).map_err(|e| bad(read_error(&e)))?;
    // Checked before opening: opening a FIFO blocks until a writer comes.
    if !meta.file_type().is_file() {
        return Err(bad(format!(
            "is {}, not a{} {what} file",
            kind_of(&meta),
            an(what)
        )));
    }
    let too_big = || {
        bad(format!(
            "too large for a{} {what} file (over {} MB)",
            an(what),
            limit >> 20
        ))
    };
    if meta.len() > limit {
        return Err(too_big());
    }
    let file = std::fs::File::open(path).map_err(|e| bad(read_error(&e)))?;
    // The path may have been swapped between the two looks: check what was opened.
    let opened = file.metadata().map_err(|e| bad(read_error(&e)))?;
    if !opened.file_type().is_file() {
        return Err(bad(format!(
            "is {}, not a{} {what} file",
            kind_of(&opened),
            an(what)
        )));
    }
    let mut bytes = Vec::with_capacity(opened.len().min(limit) as usize);
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| bad(read_error(&e)))?;
    if bytes.len() as u64 > limit {
        return Err(too_big());
    }
    Ok(bytes)
}

/// [`read`], as UTF-8 text without a byte-order mark and with `\r\n` line ends as `\n`.
pub fn read_text(path: &Path, limit: u64, what: &str) -> Result<String> {
    let bytes = read(path, limit, what)?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let line = e.as_bytes()[..e.utf8_error().valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        Error::input_at(
            path,
            line,
            format!("not a{} {what} file (not UTF-8 text)", an(what)),
        )
    })?;
    Ok(text_lines(text))
}

/// Drops a byte-order mark and turns `\r\n` (and lone `\r`) line ends into `\n`.
pub fn text_lines(text: String) -> String {
    let text = match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    };
    if text.contains('\r') {
        text.replace("\r\n", "\n").replace('\r', "\n")
    } else {
        text
    }
}

fn an(what: &str) -> &'static str {
    match what.chars().next() {
        Some('A' | 'E' | 'I' | 'O' | 'U' | 'a' | 'e' | 'i' | 'o' | 'u') => "n",
        _ => "",
    }
}

fn read_error(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "cannot be read (permission denied)".into(),
        _ => format!("cannot be read ({e})"),
    }
}

/// Refuses to write `output` when it is one of `inputs` (the same file by device and inode,
/// whatever the spelling of the path, links included).
pub fn refuse_inputs(output: &Path, inputs: &[&Path]) -> Result<()> {
    let Ok(out) = std::fs::metadata(output) else {
        return Ok(()); // nothing there yet: it cannot be an input
    };
    for input in inputs {
        if let Ok(inp) = std::fs::metadata(input)
            && inp.dev() == out.dev()
            && inp.ino() == out.ino()
        {
            return Err(Error::Usage(format!(
                "{}: is the input {}: refusing to write over it (choose another -o)",
                output.display(),
                input.display()
            )));
        }
    }
    Ok(())
}

/// Writes `bytes` to `path` so that a crash at any moment leaves either the old or the new
/// file (see the module's documentation for links, devices and FIFOs).
pub fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    let target = match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => path.to_path_buf(),
        Err(e) => return Err(Error::io(path, e)),
        Ok(meta) if meta.file_type().is_symlink() => match std::fs::canonicalize(path) {
            Ok(real) => {
                // Write through to what the link names, checked like any output path.
                let real_meta = std::fs::symlink_metadata(&real).map_err(|e| Error::io(path, e))?;
                if !real_meta.file_type().is_file() {
                    return write_special(path, &real_meta, bytes);
                }
                real
            }
            Err(_) => {
                return Err(Error::input(
                    path,
                    "is a symbolic link to a missing file: refusing to write through it",
                ));
            }
        },
        Ok(meta) if !meta.file_type().is_file() => return write_special(path, &meta, bytes),
        Ok(_) => path.to_path_buf(),
    };
    let dir = target.parent().filter(|d| !d.as_os_str().is_empty());
    if dir.is_some_and(|d| !d.is_dir()) {
        return Err(Error::input(
            path,
            "cannot be written: its directory does not exist",
        ));
    }
    replace(&target, bytes).map_err(|e| Error::io(path, e))
}

/// A character device is written straight to; anything else that is not a file is refused.
fn write_special(path: &Path, meta: &std::fs::Metadata, bytes: &[u8]) -> Result<()> {
    if meta.file_type().is_char_device() {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| Error::io(path, e))?;
        return f
            .write_all(bytes)
            .and_then(|()| f.flush())
            .map_err(|e| Error::io(path, e));
    }
    Err(Error::input(
        path,
        format!("is {}, not a file: refusing to write to it", kind_of(meta)),
    ))
}

/// The temporary file beside `target`, then a rename over it.
fn replace(target: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "knit3d".into());
    let prefix = format!(".{name}{TMP_MARK}");
    remove_stale(&dir, &prefix);
    // Keep the permissions of the file being replaced; a new file is rw-r--r--.
    let mode = std::fs::metadata(target)
        .map(|m| m.permissions().mode() & 0o7777)
        .unwrap_or(0o644);
    let mut tmp = tempfile::Builder::new()
        .prefix(&prefix)
        .rand_bytes(8)
        .tempfile_in(&dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.as_file()
        .set_permissions(std::fs::Permissions::from_mode(mode))?;
    tmp.persist(target).map_err(|e| e.error)?;
    Ok(())
}

/// Removes our temporary files in `dir` starting with `prefix` and older than [`STALE_AFTER`]
/// (left by a run killed mid-save; a save in progress elsewhere is younger).
fn remove_stale(dir: &Path, prefix: &str) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let now = SystemTime::now();
    for entry in entries.flatten() {
        let name = entry.file_name();
        if !name.to_string_lossy().starts_with(prefix) {
            continue;
        }
        let Ok(meta) = entry.metadata() else { continue };
        let old = meta
            .modified()
            .ok()
            .and_then(|m| now.duration_since(m).ok())
            .is_some_and(|age| age > STALE_AFTER);
        if meta.file_type().is_file() && old {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Writes `text` to standard output; a closed pipe or a full disk is an error, not a panic.
pub fn stdout(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| Error::io("standard output", e))
}

/// A name from a file (a patch, a colour, a material) made safe to show: control characters
/// (escape sequences, carriage returns, bells) become `\u{..}` escapes, so a name can never
/// move the cursor, clear the screen or break a table, an SVG or a Markdown line.
pub fn printable(name: &str) -> Cow<'_, str> {
    if !name.chars().any(char::is_control) {
        return Cow::Borrowed(name);
    }
    Cow::Owned(
        name.chars()
            .map(|c| {
                if c.is_control() {
                    format!("\\u{{{:x}}}", c as u32)
                } else {
                    c.to_string()
                }
            })
            .collect(),
    )
}

/// The longest name (of a patch, a yarn) a project may hold, in characters.
pub const MAX_NAME: usize = 200;

/// Why a name read from a file cannot be used, if it cannot: empty, too long, or holding
/// control characters (which could drive the terminal; see [`crate::files::printable`]).
pub fn name_problem(name: &str) -> Option<String> {
    if name.trim().is_empty() {
        Some("the name is empty".into())
    } else if name.chars().count() > MAX_NAME {
        Some(format!("the name is longer than {MAX_NAME} characters"))
    } else if name.chars().any(char::is_control) {
        Some(format!(
            "the name {:?} holds control characters",
            printable(name)
        ))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh directory, removed when dropped (derefs to its path through `TempDir::path`).
    fn dir(name: &str) -> tempfile::TempDir {
        tempfile::Builder::new()
            .prefix(&format!("knit3d-files-{name}-"))
            .tempdir()
            .unwrap()
    }

    #[test]
    fn devices_and_directories_are_refused_at_once_naming_the_file() {
        for (path, says) in [
            ("/dev/zero", "a character device"),
            ("/dev/null", "a character device"),
            ("/tmp", "a directory"),
        ] {
            let e = read(Path::new(path), 1 << 20, "OBJ").unwrap_err();
            assert_eq!(e.exit_code(), 2);
            let text = e.to_string();
            assert!(text.starts_with(&format!("{path}: is {says}")), "{text}");
        }
        let e = read(Path::new("/no/such/file.obj"), 10, "OBJ").unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("no such file"));
    }

    #[test]
    fn a_fifo_is_refused_without_waiting_for_a_writer() {
        let tmp = dir("fifo");
        let d = tmp.path();
        let fifo = d.join("model.obj");
        let ok = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .is_ok_and(|s| s.success());
        if !ok {
            eprintln!("skipped: mkfifo not available");
            return;
        }
        let e = read(&fifo, 10, "OBJ").unwrap_err();
        assert!(e.to_string().contains("a FIFO"), "{e}");
        let e = write(&fifo, b"x").unwrap_err();
        assert!(e.to_string().contains("a FIFO"), "{e}");
        assert!(
            std::fs::symlink_metadata(&fifo)
                .unwrap()
                .file_type()
                .is_fifo()
        );
    }

    #[test]
    fn size_cap() {
        let tmp = dir("cap");
        let d = tmp.path();
        let f = d.join("big.ron");
        std::fs::write(&f, vec![b' '; 2048]).unwrap();
        assert!(read(&f, 4096, "project").is_ok());
        let e = read(&f, 1024, "project").unwrap_err();
        assert!(e.to_string().contains("too large"), "{e}");
    }

    #[test]
    fn text_without_bom_and_crs() {
        let tmp = dir("bom");
        let d = tmp.path();
        let f = d.join("s.ron");
        std::fs::write(&f, "\u{feff}(\r\n seams: [],\r\n)\r\n").unwrap();
        assert_eq!(read_text(&f, 100, "seam").unwrap(), "(\n seams: [],\n)\n");
        std::fs::write(&f, b"ok\n\xff\xfe").unwrap();
        let e = read_text(&f, 100, "seam").unwrap_err();
        assert!(
            e.to_string().starts_with(&format!("{}:2:", f.display())),
            "{e}"
        );
    }

    #[test]
    fn write_replaces_a_file_and_keeps_its_mode() {
        let tmp = dir("replace");
        let d = tmp.path();
        let f = d.join("p.knit.ron");
        std::fs::write(&f, "old").unwrap();
        std::fs::set_permissions(&f, std::fs::Permissions::from_mode(0o640)).unwrap();
        write(&f, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "new");
        let mode = std::fs::metadata(&f).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
        // Only the file itself is left: no temporary files.
        assert_eq!(std::fs::read_dir(d).unwrap().count(), 1);
    }

    #[test]
    fn write_goes_through_a_link_and_keeps_it() {
        let tmp = dir("link");
        let d = tmp.path();
        let real = d.join("real.knit.ron");
        let link = d.join("link.knit.ron");
        std::fs::write(&real, "old").unwrap();
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&real).unwrap(), "new");
        // A link to nothing is refused, and stays a link.
        let dangling = d.join("dangling.knit.ron");
        std::os::unix::fs::symlink(d.join("nothing"), &dangling).unwrap();
        assert_eq!(write(&dangling, b"x").unwrap_err().exit_code(), 2);
        assert!(!d.join("nothing").exists());
    }

    #[test]
    fn devices_are_written_through_and_a_full_one_is_an_error() {
        write(Path::new("/dev/null"), b"anything").unwrap();
        if Path::new("/dev/full").exists() {
            let e = write(Path::new("/dev/full"), b"anything").unwrap_err();
            assert_eq!(e.exit_code(), 1);
            assert!(e.to_string().starts_with("/dev/full: "), "{e}");
        }
        assert!(Path::new("/dev/null").exists());
    }

    #[test]
    fn stale_temporary_files_are_removed_by_the_next_save() {
        let tmp = dir("stale");
        let d = tmp.path();
        let f = d.join("p.knit.ron");
        let stale = d.join(".p.knit.ron.knit3d-tmp.AbCdEfGh");
        let fresh = d.join(".p.knit.ron.knit3d-tmp.12345678");
        let other = d.join(".q.knit.ron.knit3d-tmp.AbCdEfGh");
        for p in [&stale, &fresh, &other] {
            std::fs::write(p, "half a save").unwrap();
        }
        let long_ago = SystemTime::now() - Duration::from_secs(3600);
        for p in [&stale, &other] {
            std::fs::File::options()
                .write(true)
                .open(p)
                .unwrap()
                .set_modified(long_ago)
                .unwrap();
        }
        write(&f, b"new").unwrap();
        assert!(!stale.exists(), "a killed run's temporary file is removed");
        assert!(fresh.exists(), "a save in progress elsewhere is left alone");
        assert!(
            other.exists(),
            "another file's temporary files are left alone"
        );
    }

    #[test]
    fn an_output_that_is_an_input_is_refused() {
        let tmp = dir("inputs");
        let d = tmp.path();
        let model = d.join("m.obj");
        std::fs::write(&model, "v 0 0 0").unwrap();
        let link = d.join("link.obj");
        std::os::unix::fs::symlink(&model, &link).unwrap();
        let spelled = d.join(".").join("m.obj");
        for out in [&model, &link, &spelled] {
            let e = refuse_inputs(out, &[Path::new("/nonexistent"), &model]).unwrap_err();
            assert_eq!(e.exit_code(), 2);
            assert!(e.to_string().contains("refusing to write over it"), "{e}");
        }
        refuse_inputs(&d.join("new.knit.ron"), &[&model]).unwrap();
    }

    #[test]
    fn control_characters_are_escaped() {
        assert_eq!(printable("left ear"), "left ear");
        assert_eq!(
            printable("ear\x1b[2J\r\n\x07"),
            "ear\\u{1b}[2J\\u{d}\\u{a}\\u{7}"
        );
        assert!(matches!(printable("ok"), Cow::Borrowed(_)));
    }
}
