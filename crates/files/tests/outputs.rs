//! The output policy through the crate's API: what each kind of path gets.

use std::io::Write;
use std::path::Path;
use twistcar_files::{read_input, write, write_if_changed, FileError, Output};

/// A new, empty directory named `twistcar-files-{name}-…`, removed when dropped.
fn scratch(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("twistcar-files-{name}-")).tempdir().unwrap()
}

/// The names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

#[test]
fn a_regular_file_is_replaced_whole_and_keeps_its_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let tmp = scratch("replace");
    let dir = tmp.path();
    let path = dir.join("out.csv");
    std::fs::write(&path, "old").unwrap();
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o640)).unwrap();
    write(&path, b"new contents").unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "new contents");
    assert_eq!(std::fs::metadata(&path).unwrap().permissions().mode() & 0o777, 0o640);
    assert_eq!(listing(dir), ["out.csv"]);
}

#[test]
fn a_device_is_written_in_place_and_stays_a_device() {
    use std::os::unix::fs::FileTypeExt;
    let null = Path::new("/dev/null");
    assert!(std::fs::metadata(null).unwrap().file_type().is_char_device());
    write(null, b"into the void").unwrap();
    assert!(std::fs::metadata(null).unwrap().file_type().is_char_device(), "/dev/null was replaced");
    assert!(std::fs::read_dir("/dev").unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .ends_with(".twistcar-tmp")));
}

#[test]
fn a_fifo_is_written_in_place_and_read_by_its_reader() {
    use std::os::unix::fs::FileTypeExt;
    let tmp = scratch("fifo");
    let dir = tmp.path();
    let fifo = dir.join("pipe");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    // With an input read (its identity compared with every output), the write must not open
    // the FIFO to compare it: that open blocked until a writer came, the writer being us.
    let input = dir.join("input.toml");
    std::fs::write(&input, "x").unwrap();
    read_input(&input, 10).unwrap();
    let (done, wrote) = std::sync::mpsc::channel();
    let writer = {
        let fifo = fifo.clone();
        std::thread::spawn(move || done.send(write(&fifo, b"through the pipe\n").map_err(|e| e.to_string())))
    };
    let result = wrote.recv_timeout(std::time::Duration::from_secs(20)).expect("the write to a FIFO blocked");
    result.unwrap();
    writer.join().unwrap().unwrap();
    assert_eq!(reader.join().unwrap(), "through the pipe\n");
    std::fs::remove_file(&input).unwrap();
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo(), "the FIFO was replaced");
    assert_eq!(listing(dir), ["pipe"]);
}

#[test]
fn an_input_of_this_process_is_never_an_output() {
    let tmp = scratch("input");
    let dir = tmp.path();
    let model = dir.join("model.toml");
    std::fs::write(&model, "name = \"m\"\n").unwrap();
    assert_eq!(read_input(&model, 1000).unwrap(), "name = \"m\"\n");
    // The same file under another spelling is refused too.
    let other_spelling = dir.join(".").join("model.toml");
    for path in [&model, &other_spelling] {
        let e = write(path, b"destroyed").unwrap_err();
        assert!(matches!(e, FileError::IsInput(_)), "{e}");
        assert!(e.to_string().contains("is one of this command's inputs"), "{e}");
    }
    assert_eq!(std::fs::read_to_string(&model).unwrap(), "name = \"m\"\n");
    assert_eq!(listing(dir), ["model.toml"]);
}

#[test]
fn an_uncommitted_output_changes_nothing_and_leaves_no_temporary() {
    let tmp = scratch("uncommitted");
    let dir = tmp.path();
    let path = dir.join("out.csv");
    std::fs::write(&path, "kept").unwrap();
    {
        let mut out = Output::create(&path).unwrap();
        out.write_all(b"half a result").unwrap();
        assert_eq!(listing(dir).len(), 2, "the temporary lies beside the target while written");
    }
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "kept");
    assert_eq!(listing(dir), ["out.csv"]);
}

#[test]
fn a_stale_temporary_of_a_dead_process_is_removed_by_the_next_write() {
    let tmp = scratch("stale");
    let dir = tmp.path();
    let path = dir.join("sw.csv");
    // No process has this id (above Linux's largest pid_max, 2^22).
    let stale = dir.join(".sw.csv.999999999-0.twistcar-tmp");
    let foreign = dir.join(".sw.csv.notes");
    std::fs::write(&stale, "left by a killed run").unwrap();
    std::fs::write(&foreign, "a user's file").unwrap();
    assert_eq!(twistcar_files::temporaries::stale(dir, "sw.csv"), vec![stale.clone()]);
    write(&path, b"rows").unwrap();
    assert!(!stale.exists());
    assert!(foreign.exists(), "only the temporaries' own names are removed");
}

#[test]
fn a_symbolic_link_stays_and_its_target_is_replaced() {
    let tmp = scratch("link");
    let dir = tmp.path();
    let target = dir.join("target.csv");
    let link = dir.join("link.csv");
    std::fs::write(&target, "old").unwrap();
    std::os::unix::fs::symlink(&target, &link).unwrap();
    write(&link, b"new").unwrap();
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
    let dangling = dir.join("dangling.csv");
    std::os::unix::fs::symlink(dir.join("missing"), &dangling).unwrap();
    assert!(matches!(write(&dangling, b"x").unwrap_err(), FileError::DanglingLink(_)));
    assert!(std::fs::symlink_metadata(&dangling).unwrap().file_type().is_symlink());
}

#[test]
fn a_directory_is_refused() {
    let tmp = scratch("directory");
    let dir = tmp.path();
    let e = write(dir, b"x").unwrap_err();
    assert!(matches!(e, FileError::IsDirectory(_)), "{e}");
}

#[test]
fn unchanged_content_is_not_rewritten() {
    let tmp = scratch("unchanged");
    let dir = tmp.path();
    let path = dir.join("module.rs");
    assert!(write_if_changed(&path, b"fn f() {}\n").unwrap());
    let before = std::fs::metadata(&path).unwrap().modified().unwrap();
    std::thread::sleep(std::time::Duration::from_millis(20));
    assert!(!write_if_changed(&path, b"fn f() {}\n").unwrap());
    assert_eq!(std::fs::metadata(&path).unwrap().modified().unwrap(), before);
    assert!(write_if_changed(&path, b"fn g() {}\n").unwrap());
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "fn g() {}\n");
}

#[test]
fn inputs_that_are_not_bounded_regular_files_are_refused_unread() {
    assert!(matches!(read_input(Path::new("/dev/zero"), 1 << 20).unwrap_err(), FileError::NotRegular(_)));
    let tmp = scratch("large");
    let dir = tmp.path();
    let big = dir.join("big.txt");
    std::fs::write(&big, vec![b'x'; 2000]).unwrap();
    assert!(matches!(read_input(&big, 1000).unwrap_err(), FileError::TooLarge { limit: 1000, .. }));
    // A /proc file reports size 0 and is still cut at the limit.
    if Path::new("/proc/self/environ").exists() {
        let r = read_input(Path::new("/proc/self/maps"), 10);
        assert!(matches!(r, Err(FileError::TooLarge { .. })), "{r:?}");
    }
}
