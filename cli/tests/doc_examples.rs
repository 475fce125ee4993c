//! Every command shown in README.md and docs/*.md produces the output shown.
//!
//! In a ```console block, a line `$ versor ARGS` is run with the real binary (from the workspace
//! root) and the lines up to the next `$` are its expected standard output; a line `...` matches
//! any number of lines.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root").to_path_buf()
}

/// (command arguments, expected lines) for every `$ versor …` in the console blocks of a file.
fn examples(markdown: &str) -> Vec<(Vec<String>, Vec<String>)> {
    let mut out = Vec::new();
    let mut in_console = false;
    let mut current: Option<(Vec<String>, Vec<String>)> = None;
    for line in markdown.lines() {
        if line.starts_with("```") {
            if in_console {
                out.extend(current.take());
            }
            in_console = line.trim() == "```console";
            continue;
        }
        if !in_console {
            continue;
        }
        if let Some(cmd) = line.strip_prefix("$ versor") {
            out.extend(current.take());
            let args = cmd.split_whitespace().map(|s| s.trim_matches('"').to_string()).collect();
            current = Some((args, Vec::new()));
        } else if let Some((_, expected)) = &mut current {
            expected.push(line.to_string());
        }
    }
    out
}

/// Matches `actual` against `expected`, where a `...` line stands for any run of lines.
fn matches(expected: &[String], actual: &[&str]) -> bool {
    match expected.split_first() {
        None => actual.iter().all(|l| l.trim().is_empty()),
        Some((e, rest)) if e == "..." => (0..=actual.len()).any(|k| matches(rest, &actual[k..])),
        Some((e, rest)) => actual
            .split_first()
            .is_some_and(|(a, arest)| a.trim_end() == e.trim_end() && matches(rest, arest)),
    }
}

fn check_file(rel: &str) -> usize {
    let text = std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"));
    let cases = examples(&text);
    for (args, expected) in &cases {
        let output = Command::new(env!("CARGO_BIN_EXE_versor"))
            .args(args)
            .current_dir(root())
            .output()
            .expect("the versor binary runs");
        let stdout = String::from_utf8_lossy(&output.stdout);
        let lines: Vec<&str> = stdout.lines().collect();
        assert!(
            matches(expected, &lines),
            "{rel}: `versor {}` printed\n{stdout}\nbut the document shows\n{}",
            args.join(" "),
            expected.join("\n")
        );
    }
    cases.len()
}

#[test]
fn readme_commands_print_what_the_readme_shows() {
    assert!(check_file("README.md") >= 4, "the README should show its commands");
}

#[test]
fn language_reference_commands_print_what_it_shows() {
    assert!(check_file("docs/language.md") >= 3);
}

#[test]
fn the_matcher_can_fail() {
    let exp = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    assert!(matches(&exp(&["a", "...", "d"]), &["a", "b", "c", "d"]));
    assert!(!matches(&exp(&["a", "...", "d"]), &["a", "b", "c"]));
    assert!(!matches(&exp(&["a", "b"]), &["a", "c"]));
}
