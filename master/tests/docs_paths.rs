//! Generated documents name files by paths relative to the repository,
//! never by a path of the machine they were made on: the checked-in
//! pages and the generator that writes docs/validation.md.

use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Absolute paths of a machine: `/work/...`, `/home/...`, `/root/...`, ...
fn machine_paths(text: &str) -> Vec<String> {
    const ROOTS: &[&str] = &["/work/", "/home/", "/root/", "/Users/", "/mnt/"];
    text.lines()
        .enumerate()
        .filter(|(_, l)| {
            ROOTS.iter().any(|r| {
                l.match_indices(r).any(|(i, _)| {
                    // Start of a path, not the middle of a relative one.
                    i == 0 || !l[..i].ends_with(|c: char| c.is_alphanumeric() || "._-/".contains(c))
                })
            })
        })
        .map(|(n, l)| format!("{}: {l}", n + 1))
        .collect()
}

#[test]
fn the_detector_finds_absolute_paths() {
    assert_eq!(machine_paths("see /work/shared/reference/data.md").len(), 1);
    assert_eq!(machine_paths("`/home/u/x.csv`").len(), 1);
    assert!(machine_paths("models/work/x and docs/home/y and shared/reference/data.md").is_empty());
}

#[test]
fn generated_documents_have_no_machine_paths() {
    let mut files = vec![repo().join("scripts/validation_page.py")];
    for e in std::fs::read_dir(repo().join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            files.push(p);
        }
    }
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let found = machine_paths(&text);
        assert!(found.is_empty(), "{}: {found:#?}", f.display());
    }
}
