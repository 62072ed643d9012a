//! Where `unsafe` lives, kept true: the `unsafe` keyword appears in exactly the files the README
//! names ("Where `unsafe` lives"), never in the plant or the controller, and every crate that has
//! it (or expands `export_fmu!`) denies `unsafe_op_in_unsafe_fn`, unsafe blocks without a
//! `// SAFETY:` comment and blocks with more than one unsafe operation.
//!
//! The scan covers every `.rs` file of the repository (the workspace, `fuzz/`, `build.rs`),
//! skipping build output and hidden directories. It counts the keyword as a token: comments,
//! doc comments and string literals that mention the word do not count.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The files with `unsafe`, as the README lists them (here sorted).
const UNSAFE_FILES: [&str; 5] = [
    "benches/batches.rs",
    "src/fmi/abi.rs",
    "src/fmi/abi3.rs",
    "src/fmi/logging.rs",
    "src/fmi/registry.rs",
];

/// Physics and control: plain Rust, no `unsafe` at all.
const SAFE_DIRS: [&str; 2] = ["src/plant", "src/control"];

/// The lint attributes every crate root with `unsafe` (or expanding `export_fmu!`) carries.
const LINTS: [&str; 3] = [
    "#![deny(unsafe_op_in_unsafe_fn)]",
    "#![deny(clippy::undocumented_unsafe_blocks)]",
    "#![deny(clippy::multiple_unsafe_ops_per_block)]",
];

const README_SECTION: &str = "**Where `unsafe` lives.**";

#[derive(Debug, PartialEq)]
enum Token {
    Ident(String),
    Punct(char),
}

/// The identifiers and punctuation of Rust source, without comments and literals (strings, raw
/// strings, byte and C strings, characters, numbers). Lifetimes keep their name as an identifier.
fn tokens(src: &str) -> Vec<Token> {
    let c: Vec<char> = src.chars().collect();
    let at = |i: usize| c.get(i).copied().unwrap_or('\0');
    let mut out = Vec::new();
    let mut i = 0;
    // Skips a quoted string whose opening quote is at `i`; returns the index after it.
    let quoted = |mut i: usize| {
        i += 1;
        while i < c.len() && c[i] != '"' {
            i += if c[i] == '\\' { 2 } else { 1 };
        }
        i + 1
    };
    // Skips a raw string whose hashes (or quote) start at `i`; returns the index after it.
    let raw = |mut i: usize| {
        let mut hashes = 0;
        while at(i) == '#' {
            hashes += 1;
            i += 1;
        }
        i += 1; // the opening quote
        loop {
            if i >= c.len() {
                return i;
            }
            if c[i] == '"' && (1..=hashes).all(|k| at(i + k) == '#') {
                return i + 1 + hashes;
            }
            i += 1;
        }
    };
    while i < c.len() {
        let ch = c[i];
        if ch == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            loop {
                if i >= c.len() {
                    break;
                }
                if c[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if ch == '"' {
            i = quoted(i);
        } else if ch == '\'' {
            if at(i + 1) == '\\' {
                // An escaped character literal ('\n', '\'', '\u{..}'): to its closing quote.
                i += 3;
                while i < c.len() && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
            } else if at(i + 2) == '\'' {
                i += 3; // 'x'
            } else {
                i += 1; // a lifetime: its name follows as an identifier
            }
        } else if ch.is_ascii_digit() {
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
        } else if ch.is_alphabetic() || ch == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            let word: String = c[start..i].iter().collect();
            match (word.as_str(), at(i)) {
                ("r" | "br" | "cr", '"' | '#')
                    if at(i) == '"' || matches!(at(i + 1), '#' | '"') =>
                {
                    i = raw(i)
                }
                ("b" | "c", '"') => i = quoted(i),
                ("b", '\'') => {
                    // A byte literal, b'x' or b'\n': treated as a character literal.
                    i += if at(i + 1) == '\\' { 4 } else { 3 };
                    while i < c.len() && c[i - 1] != '\'' {
                        i += 1;
                    }
                }
                _ => out.push(Token::Ident(word)),
            }
        } else {
            if !ch.is_whitespace() {
                out.push(Token::Punct(ch));
            }
            i += 1;
        }
    }
    out
}

/// How many `unsafe` blocks, functions, impls and other uses (e.g. `unsafe extern` blocks) a
/// source holds.
#[derive(Debug, Default, PartialEq)]
struct Uses {
    blocks: usize,
    fns: usize,
    impls: usize,
    other: usize,
}

impl Uses {
    fn total(&self) -> usize {
        self.blocks + self.fns + self.impls + self.other
    }
}

fn uses(src: &str) -> Uses {
    let t = tokens(src);
    let mut u = Uses::default();
    for (k, tok) in t.iter().enumerate() {
        if *tok != Token::Ident("unsafe".into()) {
            continue;
        }
        match t.get(k + 1) {
            Some(Token::Punct('{')) => u.blocks += 1,
            Some(Token::Ident(w)) if w == "fn" => u.fns += 1,
            Some(Token::Ident(w)) if w == "extern" && t.get(k + 2) != Some(&Token::Punct('{')) => {
                u.fns += 1
            }
            Some(Token::Ident(w)) if w == "impl" => u.impls += 1,
            _ => u.other += 1,
        }
    }
    u
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every `.rs` file under `dir`, skipping build output (`target`, `dist`, and any other cargo
/// target directory, which cargo marks with a `CACHEDIR.TAG`) and hidden directories.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            let build_output =
                name == "target" || name == "dist" || path.join("CACHEDIR.TAG").is_file();
            if !(name.starts_with('.') || build_output) {
                rust_files(&path, out);
            }
        } else if name.ends_with(".rs") {
            out.push(path);
        }
    }
}

fn relative(path: &Path) -> String {
    let rel = path.strip_prefix(root()).unwrap();
    rel.components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/")
}

/// Each file with `unsafe` and what it holds.
fn scan() -> BTreeMap<String, Uses> {
    let mut files = Vec::new();
    rust_files(&root(), &mut files);
    assert!(
        files.len() > 50,
        "the scan found only {} .rs files",
        files.len()
    );
    files
        .iter()
        .filter_map(|path| {
            let src = std::fs::read_to_string(path).unwrap();
            let u = uses(&src);
            (u.total() > 0).then(|| (relative(path), u))
        })
        .collect()
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

#[test]
fn unsafe_appears_only_in_the_listed_files() {
    let found = scan();
    for (file, u) in &found {
        println!(
            "{file}: {} unsafe blocks, {} unsafe fns, {} unsafe impls, {} other",
            u.blocks, u.fns, u.impls, u.other
        );
    }
    let found: Vec<&str> = found.keys().map(String::as_str).collect();
    assert_eq!(
        found, UNSAFE_FILES,
        "the files with `unsafe` are not the listed ones: move the code, or change this list \
         and the README's \"Where `unsafe` lives\" together"
    );
}

#[test]
fn plant_and_control_have_no_unsafe() {
    for dir in SAFE_DIRS {
        let mut files = Vec::new();
        rust_files(&root().join(dir), &mut files);
        assert!(!files.is_empty(), "{dir}: no source files");
        for path in files {
            let u = uses(&std::fs::read_to_string(&path).unwrap());
            assert_eq!(u.total(), 0, "{}: `unsafe` in {dir}", relative(&path));
        }
    }
}

#[test]
fn the_readme_names_exactly_these_files() {
    let readme = read("README.md");
    let start = readme
        .find(README_SECTION)
        .unwrap_or_else(|| panic!("README.md has no {README_SECTION} paragraph"));
    let section = &readme[start..];
    // The paragraph with its list, up to the next blank line.
    let end = section.find("\n\n").unwrap_or(section.len());
    let mut listed: Vec<&str> = section[..end]
        .lines()
        .filter_map(|l| l.strip_prefix("- `"))
        .filter_map(|l| l.split('`').next())
        .collect();
    listed.sort();
    assert_eq!(listed, UNSAFE_FILES, "README.md, {README_SECTION}");
}

/// The crate root whose lint attributes apply to `file`.
fn crate_root(file: &str) -> String {
    let top = ["benches/", "tests/", "examples/", "runner/examples/"];
    if let Some(dir) = top.iter().find(|d| file.starts_with(*d)) {
        let rest = &file[dir.len()..];
        assert!(
            !rest.contains('/'),
            "{file}: a module shared by several crates; list each crate root"
        );
        file.to_string()
    } else if file.starts_with("runner/src/") {
        "runner/src/lib.rs".into()
    } else if file.starts_with("src/") {
        "src/lib.rs".into()
    } else if let Some(rest) = file.strip_prefix("fmus/") {
        format!("fmus/{}/src/lib.rs", rest.split('/').next().unwrap())
    } else {
        panic!("{file}: which crate root?")
    }
}

#[test]
fn crates_with_unsafe_deny_the_lints() {
    let mut roots: Vec<String> = UNSAFE_FILES.iter().map(|f| crate_root(f)).collect();
    // The FMU crates expand export_fmu!, whose exports hold unsafe blocks.
    let fmus = std::fs::read_dir(root().join("fmus")).unwrap();
    for entry in fmus {
        let path = entry.unwrap().path();
        if path.join("src/lib.rs").is_file() {
            roots.push(relative(&path.join("src/lib.rs")));
        }
    }
    roots.sort();
    roots.dedup();
    assert!(roots.len() >= 6, "{roots:?}");
    for r in &roots {
        let src = read(r);
        for lint in LINTS {
            assert!(src.contains(lint), "{r} lacks {lint}");
        }
    }
    // Lints do not reach an external macro's code: the library expands export_fmu! in its own
    // unit tests so that its lints check the exports' unsafe blocks.
    let abi = read("src/fmi/abi.rs");
    assert!(
        abi.contains("#[cfg(test)]\nmod export_fmu_linted {"),
        "src/fmi/abi.rs no longer expands export_fmu! for the lints"
    );
    let abi3 = read("src/fmi/abi3.rs");
    assert!(
        abi3.contains("#[cfg(test)]\nmod export_fmu3_linted {"),
        "src/fmi/abi3.rs no longer expands export_fmu3! for the lints"
    );
}

#[test]
fn the_scan_sees_the_keyword_only_as_code() {
    let src = r##"
        // unsafe in a comment
        /* unsafe /* nested unsafe */ still a comment unsafe */
        /// unsafe in a doc comment
        fn f<'a>(x: &'a str) -> char {
            let _ = "unsafe \" unsafe";
            let _ = r#"unsafe " unsafe"#;
            let _ = b"unsafe";
            let _ = c"unsafe";
            let _ = br"unsafe";
            let _ = ('"', '\'', b'"', b'\'', 1u8, 0x_ff);
            let unsafe_name = 1;
            'x'
        }
        unsafe fn g() {}
        unsafe extern "C" fn h() {}
        unsafe impl Send for S {}
        fn k() { unsafe { g() } }
        unsafe extern "C" {}
    "##;
    assert_eq!(
        uses(src),
        Uses {
            blocks: 1,
            fns: 2,
            impls: 1,
            other: 1
        }
    );
}
