//! The repository explains itself: its user-facing text (README files, `docs/`, rustdoc,
//! Python docstrings and stubs, `--help`, the examples) points at no file outside the
//! repository and at no file that does not exist; every relative Markdown link resolves;
//! every test that `docs/theory.md` cites exists; the README starts a newcomer with
//! `graspstab check` and keeps its set-up to two commands.

use std::fs;
use std::path::{Path, PathBuf};

/// The repository root (two levels above this crate).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .expect("the crate lives in crates/NAME")
        .to_path_buf()
}

/// Files under `dir` (recursively) whose names end with one of `exts`.
fn files_under(dir: &Path, exts: &[&str], out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files_under(&path, exts, out);
        } else if exts
            .iter()
            .any(|e| path.to_string_lossy().ends_with(&format!(".{e}")))
        {
            out.push(path);
        }
    }
}

/// Every user-facing text file: READMEs, docs/, crate sources (rustdoc, `--help`),
/// the Python package (docstrings, stubs), examples and scripts.
fn user_facing() -> Vec<PathBuf> {
    let root = root();
    let mut out = vec![root.join("README.md")];
    if root.join("CHANGELOG.md").exists() {
        out.push(root.join("CHANGELOG.md"));
    }
    files_under(&root.join("docs"), &["md"], &mut out);
    for krate in fs::read_dir(root.join("crates")).unwrap() {
        let krate = krate.unwrap().path();
        if krate.join("README.md").exists() {
            out.push(krate.join("README.md"));
        }
        files_under(&krate.join("src"), &["rs"], &mut out);
        files_under(&krate.join("python"), &["py", "pyi"], &mut out);
    }
    files_under(&root.join("src"), &["rs"], &mut out);
    files_under(
        &root.join("examples"),
        &["toml", "py", "rs", "md"],
        &mut out,
    );
    files_under(&root.join("scripts"), &["sh", "py"], &mut out);
    out
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn user_facing_text_points_at_no_file_outside_the_repository() {
    // The project's private reference material, and a page that never existed.
    let forbidden = [
        "shared/",
        "grasp-format.md",
        "theory-notes",
        "docs/grasp-format",
    ];
    let files = user_facing();
    assert!(files.len() > 100, "only {} files found", files.len());
    let mut found = Vec::new();
    for path in &files {
        for (n, line) in read(path).lines().enumerate() {
            for word in forbidden {
                if line.contains(word) {
                    found.push(format!("{}:{}: {word}: {line}", path.display(), n + 1));
                }
            }
        }
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

/// The targets of the inline links `[text](target)` of a Markdown text.
fn link_targets(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("](") {
        rest = &rest[i + 2..];
        if let Some(end) = rest.find(')') {
            out.push(rest[..end].to_owned());
        }
    }
    out
}

#[test]
fn every_relative_markdown_link_resolves() {
    let root = root();
    let mut markdown = vec![root.join("README.md")];
    files_under(&root.join("docs"), &["md"], &mut markdown);
    files_under(&root.join("crates"), &["md"], &mut markdown);
    markdown.retain(|p| !p.components().any(|c| c.as_os_str() == "target"));
    let mut broken = Vec::new();
    let mut checked = 0;
    for path in &markdown {
        for target in link_targets(&read(path)) {
            let file = target.split('#').next().unwrap();
            if file.is_empty() || file.contains("://") || file.starts_with("mailto:") {
                continue;
            }
            checked += 1;
            let resolved = path.parent().unwrap().join(file);
            if !resolved.exists() {
                broken.push(format!("{}: ({target})", path.display()));
            }
        }
    }
    assert!(checked >= 10, "only {checked} relative links checked");
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

#[test]
fn every_test_cited_by_the_theory_page_exists() {
    let root = root();
    let page = read(&root.join("docs/theory.md"));
    let tests = root.join("crates/graspstab-core/tests");
    let mut cited = 0;
    let mut missing = Vec::new();
    for (i, _) in page.match_indices("`core/") {
        let cite = &page[i + 6..];
        let cite = &cite[..cite.find('`').expect("a closing backquote")];
        if cite.is_empty() {
            continue; // the page's own explanation of the `core/` prefix
        }
        let (file, function) = cite.split_once("::").expect("file::function");
        let source = fs::read_to_string(tests.join(file)).unwrap_or_default();
        cited += 1;
        if !source.contains(&format!("fn {function}(")) {
            missing.push(cite.to_owned());
        }
    }
    assert!(cited >= 30, "only {cited} tests cited");
    assert!(missing.is_empty(), "cited but not found: {missing:?}");
}

#[test]
fn the_readme_set_up_is_two_commands_and_the_first_one_checks_an_example() {
    let readme = read(&root().join("README.md"));
    let setup = readme.split("## Set-up").nth(1).expect("a Set-up section");
    let block = setup
        .split("```sh\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .expect("a sh block");
    let commands: Vec<&str> = block.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(commands.len(), 2, "{commands:?}");
    assert!(
        commands[0].contains(" check examples/"),
        "the first command should be `graspstab check` on a shipped example: {}",
        commands[0]
    );
    let example = commands[0]
        .split_whitespace()
        .find(|w| w.starts_with("examples/"))
        .unwrap();
    assert!(root().join(example).exists(), "{example}");
    assert!(
        commands[1].starts_with("./scripts/test-all.sh"),
        "{}",
        commands[1]
    );
}
