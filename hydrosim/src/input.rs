//! Input files opened as regular files and without blocking. A path that is a FIFO, a
//! folder, a socket, a device or a symbolic link to nothing is refused by what it is before
//! anything opens it (a FIFO opened for reading waits for a writer, forever when there is
//! none), the open itself does not wait (`O_NONBLOCK`, which regular files ignore), and the
//! file opened is checked again, so a path swapped in between is refused too. Every reader
//! of both crates opens its files through here.

use std::fs::File;
use std::io::{Error, ErrorKind, Read};
use std::path::Path;

/// What a path that is not a regular file is, in words (`a FIFO`, `a folder`, ...).
fn kind(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_socket() {
            return "a socket";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
    }
    if t.is_dir() {
        "a folder"
    } else if t.is_symlink() {
        "a symbolic link"
    } else {
        "not a regular file"
    }
}

/// The error for a path that is not a regular file: what it is and what was expected.
fn not_regular(what: &str) -> Error {
    Error::new(
        ErrorKind::InvalidInput,
        format!("{what}, expected a regular file"),
    )
}

/// Refuse `path` unless it is a regular file (after following symbolic links), naming what
/// it is; a symbolic link to nothing is named as one.
pub fn check_regular(path: &Path) -> std::io::Result<()> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => Ok(()),
        Ok(m) => Err(not_regular(kind(m.file_type()))),
        Err(e) if e.kind() == ErrorKind::NotFound => match std::fs::symlink_metadata(path) {
            Ok(_) => Err(not_regular("a symbolic link to nothing")),
            Err(_) => Err(e),
        },
        Err(e) => Err(e),
    }
}

/// Open `path` for reading: a regular file only, never waiting on a FIFO (see the module).
pub fn open(path: &Path) -> std::io::Result<File> {
    check_regular(path)?;
    let mut o = std::fs::OpenOptions::new();
    o.read(true);
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::OpenOptionsExt;
        /// `O_NONBLOCK` on Linux.
        const O_NONBLOCK: i32 = 0o4000;
        o.custom_flags(O_NONBLOCK);
    }
    let f = o.open(path)?;
    let m = f.metadata()?;
    if !m.is_file() {
        return Err(not_regular(kind(m.file_type())));
    }
    Ok(f)
}

/// The bytes of the regular file `path` (see [`open`]).
pub fn read(path: &Path) -> std::io::Result<Vec<u8>> {
    let mut f = open(path)?;
    let mut bytes = Vec::with_capacity(f.metadata().map_or(0, |m| m.len() as usize));
    f.read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// The UTF-8 text of the regular file `path` (see [`open`]).
pub fn read_to_string(path: &Path) -> std::io::Result<String> {
    String::from_utf8(read(path)?).map_err(|_| {
        Error::new(
            ErrorKind::InvalidData,
            "not UTF-8 text, expected a text file",
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_a_dangling_link_and_a_missing_file_are_refused_by_what_they_are() {
        let dir = std::env::temp_dir().join(format!("hydrosim-input-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("ok.txt"), "x").unwrap();
        assert_eq!(read_to_string(&dir.join("ok.txt")).unwrap(), "x");
        let e = read(&dir.join("sub")).unwrap_err().to_string();
        assert_eq!(e, "a folder, expected a regular file");
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(dir.join("gone"), dir.join("dangling")).unwrap();
            let e = read(&dir.join("dangling")).unwrap_err().to_string();
            assert_eq!(e, "a symbolic link to nothing, expected a regular file");
            let e = read(Path::new("/dev/null")).unwrap_err().to_string();
            assert_eq!(e, "a character device, expected a regular file");
        }
        assert_eq!(
            read(&dir.join("missing")).unwrap_err().kind(),
            ErrorKind::NotFound
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
