//! The documentation holds what it quotes. In README.md and docs/*.md:
//!
//! - every relative link resolves: its file or folder exists in the repository, and an
//!   `#anchor` names a heading of the target page (GitHub's slugs);
//! - every `ship-cosim` command quoted in a fenced code block or in inline code
//!   (`ship-cosim run ...`, `cargo run --release -- run ...`, `target/release/ship-cosim ...`)
//!   parses with the command line's own clap definitions, `ship_cosim::cli::Cli`;
//! - every repository path quoted in code (a command's arguments, an inline `crates/cosim`)
//!   exists;
//! - the front page stays a front page, and its results table is the one of the experiments
//!   chapter.
//!
//! Nothing is skipped silently: each test counts what it checked, prints the counts, and
//! requires a plausible number of them, so that a parser that stopped finding links or
//! commands fails instead of passing on nothing.

use clap::error::ErrorKind;
use clap::{CommandFactory, Parser};
use ship_cosim::cli::Cli;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Component, Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The chapters the README links to, one per subject.
const CHAPTERS: &[&str] = &[
    "docs/fmus.md",
    "docs/master.md",
    "docs/experiments.md",
    "docs/speed.md",
    "docs/robustness.md",
    "docs/identification.md",
    "docs/layout.md",
    "docs/python.md",
    "docs/studio.md",
];

/// Top-level folders whose contents the build writes: paths under them are not checked.
const GENERATED: &[&str] = &["out", "target", ".venv", ".git"];

/// Paths the chapters describe that parallel branches add. Each entry is removed once its path
/// exists here (the test says so), so the list cannot outlive its reason.
const PENDING: &[&str] = &[];

/// The longest the README may grow before it is a wall again.
const FRONT_PAGE_LINES: usize = 250;

// ---------------------------------------------------------------------------------------------
// Reading the pages

/// Where a line of a page is.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Prose,
    /// The ``` or ~~~ line that opens or closes a fenced block.
    Fence,
    /// Inside a fenced block.
    Code,
}

struct Page {
    /// Relative to the repository, with `/`.
    name: String,
    lines: Vec<(Kind, String)>,
}

impl Page {
    fn read(name: &str) -> Page {
        let text = std::fs::read_to_string(Path::new(ROOT).join(name))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut lines = Vec::new();
        // The open fence: its character and length.
        let mut open: Option<(char, usize)> = None;
        for line in text.lines() {
            let trimmed = line.trim_start();
            let fence = ['`', '~'].into_iter().find_map(|c| {
                let n = trimmed.chars().take_while(|&x| x == c).count();
                // A backtick fence's info string has no backtick: "```a``` b" is inline code.
                let inline = c == '`' && trimmed[n..].contains('`');
                (n >= 3 && !inline).then_some((c, n))
            });
            let kind = match (open, fence) {
                (None, Some(f)) => {
                    open = Some(f);
                    Kind::Fence
                }
                (Some((c, n)), Some((c2, n2)))
                    if c == c2 && n2 >= n && trimmed.trim_end().len() == n2 =>
                {
                    open = None;
                    Kind::Fence
                }
                (Some(_), _) => Kind::Code,
                (None, None) => Kind::Prose,
            };
            lines.push((kind, line.to_string()));
        }
        assert!(open.is_none(), "{name}: a fenced code block is not closed");
        Page {
            name: name.to_string(),
            lines,
        }
    }

    fn dir(&self) -> PathBuf {
        Path::new(&self.name)
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()
    }

    /// The prose lines with their numbers (from 1).
    fn prose(&self) -> impl Iterator<Item = (usize, &str)> {
        self.lines
            .iter()
            .enumerate()
            .filter(|(_, (kind, _))| *kind == Kind::Prose)
            .map(|(i, (_, line))| (i + 1, line.as_str()))
    }

    /// The logical lines of the fenced blocks (a line ending in `\` continues on the next),
    /// each with the number of its first line.
    fn code(&self) -> Vec<(usize, String)> {
        let mut out = Vec::new();
        let mut pending: Option<(usize, String)> = None;
        for (i, (kind, line)) in self.lines.iter().enumerate() {
            if *kind != Kind::Code {
                if let Some(p) = pending.take() {
                    out.push(p);
                }
                continue;
            }
            let (start, mut joined) = pending.take().unwrap_or((i + 1, String::new()));
            let body = line.trim_end();
            match body.strip_suffix('\\') {
                Some(head) => {
                    joined.push_str(head);
                    joined.push(' ');
                    pending = Some((start, joined));
                }
                None => {
                    joined.push_str(body);
                    out.push((start, joined));
                }
            }
        }
        out.extend(pending);
        out
    }

    /// GitHub's anchors of the page's headings.
    fn anchors(&self) -> BTreeSet<String> {
        let mut seen: BTreeMap<String, usize> = BTreeMap::new();
        let mut anchors = BTreeSet::new();
        for (_, line) in self.prose() {
            let Some(text) = heading(line) else { continue };
            let slug = slug(&text);
            let n = seen.entry(slug.clone()).or_insert(0);
            anchors.insert(if *n == 0 {
                slug.clone()
            } else {
                format!("{slug}-{n}")
            });
            *n += 1;
        }
        anchors
    }
}

fn pages() -> Vec<Page> {
    let mut names = vec!["README.md".to_string()];
    let mut chapters: Vec<String> = std::fs::read_dir(Path::new(ROOT).join("docs"))
        .expect("docs/ exists")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    chapters.sort();
    names.extend(chapters);
    names.iter().map(|n| Page::read(n)).collect()
}

/// An ATX heading's text as GitHub renders it (code, emphasis and link syntax removed).
fn heading(line: &str) -> Option<String> {
    let indent = line.len() - line.trim_start_matches(' ').len();
    let rest = &line[indent..];
    let level = rest.chars().take_while(|&c| c == '#').count();
    if indent > 3 || level == 0 || level > 6 {
        return None;
    }
    let rest = &rest[level..];
    if !(rest.is_empty() || rest.starts_with(' ')) {
        return None;
    }
    let mut text = rest.trim();
    // An optional closing sequence of #s.
    let closed = text.trim_end_matches('#');
    if closed.is_empty() || closed.ends_with(' ') {
        text = closed.trim_end();
    }
    let (outside, spans) = split_code(text);
    // Put the code back, without its backticks.
    let mut rendered = String::new();
    let mut spans = spans.into_iter();
    for c in outside.chars() {
        if c == CODE {
            rendered.push_str(&spans.next().expect("one span per mark"));
        } else {
            rendered.push(c);
        }
    }
    // [text](target) -> text
    let mut plain = String::new();
    let mut rest = rendered.as_str();
    while let Some(open) = rest.find('[') {
        match rest[open..].find("](") {
            Some(mid) => match rest[open + mid..].find(')') {
                Some(close) => {
                    plain.push_str(&rest[..open]);
                    plain.push_str(&rest[open + 1..open + mid]);
                    rest = &rest[open + mid + close + 1..];
                }
                None => break,
            },
            None => break,
        }
    }
    plain.push_str(rest);
    Some(plain.replace('*', ""))
}

/// GitHub's slug of a heading: lower case; letters, digits, `-` and `_` kept, spaces become
/// `-`, everything else goes.
fn slug(text: &str) -> String {
    text.to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            '-' | '_' => Some(c),
            c if c.is_alphanumeric() => Some(c),
            _ => None,
        })
        .collect()
}

/// Stands for an inline code span in the text outside code.
const CODE: char = '\u{1}';

/// A prose line split into its text outside inline code (each span replaced by [`CODE`]) and
/// the spans' contents (as GitHub shows them: one space stripped from each end if both have
/// one, `\|` of a table cell read as `|`).
fn split_code(line: &str) -> (String, Vec<String>) {
    let mut outside = String::new();
    let mut spans = Vec::new();
    let bytes = line.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'\\' && i + 1 < bytes.len() && bytes[i + 1] == b'`' {
            outside.push('`');
            i += 2;
            continue;
        }
        if bytes[i] != b'`' {
            let c = line[i..].chars().next().expect("in the line");
            outside.push(c);
            i += c.len_utf8();
            continue;
        }
        let n = bytes[i..].iter().take_while(|&&b| b == b'`').count();
        // The closing run: exactly n backticks.
        let mut j = i + n;
        let mut close = None;
        while j < bytes.len() {
            if bytes[j] == b'`' {
                let m = bytes[j..].iter().take_while(|&&b| b == b'`').count();
                if m == n {
                    close = Some(j);
                    break;
                }
                j += m;
            } else {
                j += 1;
            }
        }
        match close {
            Some(j) => {
                let mut content = &line[i + n..j];
                if content.len() >= 2 && content.starts_with(' ') && content.ends_with(' ') {
                    content = &content[1..content.len() - 1];
                }
                spans.push(content.replace("\\|", "|"));
                outside.push(CODE);
                i = j + n;
            }
            None => {
                outside.push_str(&line[i..i + n]);
                i += n;
            }
        }
    }
    (outside, spans)
}

// ---------------------------------------------------------------------------------------------
// Links

/// The link targets of a prose line's text outside code: inline links and images
/// `[text](target "title")`, reference definitions `[label]: target`, and HTML `href`/`src`.
fn link_targets(outside: &str) -> Vec<String> {
    let mut targets = Vec::new();
    let mut rest = outside;
    while let Some(i) = rest.find("](") {
        let after = &rest[i + 2..];
        let end = after.find(')').unwrap_or(after.len());
        let inner = after[..end].trim();
        let target = inner.split_whitespace().next().unwrap_or("");
        targets.push(
            target
                .trim_start_matches('<')
                .trim_end_matches('>')
                .to_string(),
        );
        rest = &after[end..];
    }
    let trimmed = outside.trim_start();
    if let (true, Some(close)) = (trimmed.starts_with('['), trimmed.find("]:")) {
        if !trimmed[..close].contains("](") {
            let target = trimmed[close + 2..].split_whitespace().next().unwrap_or("");
            targets.push(target.to_string());
        }
    }
    for attribute in ["href=\"", "src=\""] {
        let mut rest = outside;
        while let Some(i) = rest.find(attribute) {
            let after = &rest[i + attribute.len()..];
            let end = after.find('"').unwrap_or(after.len());
            targets.push(after[..end].to_string());
            rest = &after[end..];
        }
    }
    targets
}

/// `dir/target` with `.` and `..` resolved, or None if it leaves the repository.
fn normalise(dir: &Path, target: &str) -> Option<PathBuf> {
    let mut parts: Vec<String> = Vec::new();
    for component in dir.join(target).components() {
        match component {
            Component::Normal(part) => parts.push(part.to_string_lossy().into_owned()),
            Component::CurDir => {}
            Component::ParentDir => {
                parts.pop()?;
            }
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    Some(parts.iter().collect())
}

fn is_external(target: &str) -> bool {
    ["http://", "https://", "mailto:", "ftp://"]
        .iter()
        .any(|scheme| target.starts_with(scheme))
}

#[test]
fn every_relative_link_resolves() {
    let pages = pages();
    let anchors: BTreeMap<String, BTreeSet<String>> = pages
        .iter()
        .map(|p| (p.name.clone(), p.anchors()))
        .collect();
    let (mut files, mut with_anchor, mut external) = (0, 0, 0);
    let mut failures = Vec::new();
    for page in &pages {
        for (number, line) in page.prose() {
            let (outside, _) = split_code(line);
            for target in link_targets(&outside) {
                let at = format!("{}:{number}: link `{target}`", page.name);
                if is_external(&target) {
                    external += 1;
                    continue;
                }
                if target.is_empty() || target.starts_with('/') {
                    failures.push(format!("{at}: not a relative link"));
                    continue;
                }
                let (path, anchor) = match target.split_once('#') {
                    Some((path, anchor)) => (path, Some(anchor)),
                    None => (target.as_str(), None),
                };
                let resolved = if path.is_empty() {
                    Some(PathBuf::from(&page.name))
                } else {
                    normalise(&page.dir(), path)
                };
                let Some(resolved) = resolved else {
                    failures.push(format!("{at}: leaves the repository"));
                    continue;
                };
                if !Path::new(ROOT).join(&resolved).exists() {
                    failures.push(format!("{at}: {} does not exist", resolved.display()));
                    continue;
                }
                files += 1;
                let Some(anchor) = anchor else { continue };
                with_anchor += 1;
                let key = resolved.to_string_lossy().replace('\\', "/");
                let target_anchors = match anchors.get(&key) {
                    Some(a) => a.clone(),
                    None if key.ends_with(".md") => Page::read(&key).anchors(),
                    None => {
                        failures.push(format!("{at}: an anchor into a file that is not Markdown"));
                        continue;
                    }
                };
                if !target_anchors.contains(anchor) {
                    failures.push(format!(
                        "{at}: {key} has no heading with the anchor #{anchor} (it has: {})",
                        target_anchors
                            .iter()
                            .cloned()
                            .collect::<Vec<_>>()
                            .join(", ")
                    ));
                }
            }
        }
    }
    println!(
        "links: {files} relative links resolved ({with_anchor} with an anchor), \
         {external} external links not fetched, in {} pages",
        pages.len()
    );
    assert!(
        failures.is_empty(),
        "broken links:\n{}",
        failures.join("\n")
    );
    assert!(
        files >= 100 && with_anchor >= 30,
        "only {files} relative links ({with_anchor} with anchors) found: is the parser still \
         finding them?"
    );
}

#[test]
fn the_readme_links_to_every_chapter() {
    let readme = Page::read("README.md");
    let mut linked = BTreeSet::new();
    for (_, line) in readme.prose() {
        for target in link_targets(&split_code(line).0) {
            let path = target.split('#').next().unwrap_or("").to_string();
            linked.insert(path);
        }
    }
    let missing: Vec<_> = CHAPTERS.iter().filter(|c| !linked.contains(**c)).collect();
    assert!(missing.is_empty(), "the README links to no {missing:?}");
    let on_disk: BTreeSet<String> = pages()
        .into_iter()
        .map(|p| p.name)
        .filter(|n| n.starts_with("docs/"))
        .collect();
    let listed: BTreeSet<String> = CHAPTERS.iter().map(|c| c.to_string()).collect();
    assert_eq!(
        on_disk, listed,
        "docs/ holds a chapter the README does not list"
    );
}

// ---------------------------------------------------------------------------------------------
// Commands

/// What a quoted command line invokes.
enum Invocation {
    /// `ship-cosim` with these arguments.
    Cli(Vec<String>),
    /// `cargo run` of something else: another package, or an example.
    OtherCargoRun,
}

/// The invocations in one shell command line (split at `&&`, `||`, `;`, `|`, `&`).
fn invocations(tokens: &[String]) -> Vec<Invocation> {
    let mut found = Vec::new();
    for segment in tokens.split(|t| ["&&", "||", ";", "|", "&"].contains(&t.as_str())) {
        // Leading environment assignments: NAME=value.
        let words: Vec<&String> = segment
            .iter()
            .skip_while(|t| {
                t.split_once('=').is_some_and(|(name, _)| {
                    !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                })
            })
            .collect();
        let Some(program) = words.first() else {
            continue;
        };
        let rest: Vec<String> = words[1..].iter().map(|s| s.to_string()).collect();
        if program.as_str() == "ship-cosim" || program.ends_with("/ship-cosim") {
            found.push(Invocation::Cli(without_redirections(&rest)));
        } else if program.as_str() == "cargo" && rest.first().map(String::as_str) == Some("run") {
            found.push(cargo_run(&rest[1..]));
        }
    }
    found
}

/// `cargo run OPTIONS [-- ARGS]`: the CLI if it runs the root package's binary.
fn cargo_run(args: &[String]) -> Invocation {
    let (options, program_args) = match args.iter().position(|a| a == "--") {
        Some(i) => (&args[..i], &args[i + 1..]),
        None => (args, &[][..]),
    };
    let mut i = 0;
    while i < options.len() {
        let option = options[i].as_str();
        let (name, inline) = match option.split_once('=') {
            Some((n, v)) => (n, Some(v.to_string())),
            None => (option, None),
        };
        let takes_value = [
            "-p",
            "--package",
            "--bin",
            "--example",
            "--features",
            "-F",
            "--profile",
            "--target",
            "-j",
            "--jobs",
            "--manifest-path",
            "--target-dir",
        ]
        .contains(&name);
        let value = match (&inline, takes_value) {
            (Some(v), _) => Some(v.clone()),
            (None, true) => {
                i += 1;
                options.get(i).cloned()
            }
            (None, false) => None,
        };
        match (name, value.as_deref()) {
            ("--example", _) => return Invocation::OtherCargoRun,
            ("-p" | "--package" | "--bin", Some(v)) if v != "ship-cosim" => {
                return Invocation::OtherCargoRun;
            }
            _ => {}
        }
        i += 1;
    }
    Invocation::Cli(without_redirections(program_args))
}

/// The arguments without shell redirections (`> file`, `2>&1`, `<file`).
fn without_redirections(args: &[String]) -> Vec<String> {
    let mut kept = Vec::new();
    let mut skip_next = false;
    for arg in args {
        if skip_next {
            skip_next = false;
            continue;
        }
        let operator = arg.trim_start_matches(|c: char| c.is_ascii_digit());
        if operator.starts_with('>') || operator.starts_with('<') {
            // `>` alone takes the next word; `>file` and `2>&1` are whole.
            skip_next =
                operator.trim_start_matches(['>', '<', '&']).is_empty() && !operator.contains('&');
            continue;
        }
        kept.push(arg.clone());
    }
    kept
}

/// Whether `args` are only (nested) subcommand names of the CLI, as in "the options of
/// `ship-cosim run`": a reference to a command, not a command line.
fn names_a_subcommand(args: &[String]) -> bool {
    let mut command = Cli::command();
    for arg in args {
        match command.find_subcommand(arg) {
            Some(sub) => command = sub.clone(),
            None => return false,
        }
    }
    !args.is_empty()
}

/// Where a command was quoted.
enum Quote {
    Fenced,
    Inline,
}

#[derive(Default)]
struct Commands {
    /// Each command seen, with where and how it was taken: printed, so that what the test did
    /// not parse is in plain sight.
    log: Vec<String>,
    parsed: usize,
    subcommand_references: usize,
    name_mentions: usize,
    other_cargo_runs: usize,
    paths_checked: usize,
    failures: Vec<String>,
}

impl Commands {
    /// Checks one quoted command line.
    fn check(&mut self, at: &str, text: &str, quote: Quote) {
        if !(text.contains("ship-cosim") || text.contains("cargo")) {
            return;
        }
        let Some(tokens) = shlex::split(text) else {
            self.failures.push(format!(
                "{at}: `{text}`: cannot split it as a shell command line"
            ));
            return;
        };
        for invocation in invocations(&tokens) {
            let args = match invocation {
                Invocation::OtherCargoRun => {
                    self.other_cargo_runs += 1;
                    self.log.push(format!("  not the CLI  {at}: {text}"));
                    continue;
                }
                Invocation::Cli(args) => args,
            };
            if args.is_empty() && matches!(quote, Quote::Inline) {
                // The program's name in a sentence: `ship-cosim`.
                self.name_mentions += 1;
                self.log.push(format!("  name         {at}: {text}"));
                continue;
            }
            let argv = std::iter::once("ship-cosim".to_string()).chain(args.iter().cloned());
            match parse(argv) {
                Ok(()) => {
                    self.parsed += 1;
                    self.log.push(format!(
                        "  parsed       {at}: ship-cosim {}",
                        args.join(" ")
                    ));
                    self.paths_checked += check_paths(at, &args, &mut self.failures);
                }
                Err(_) if matches!(quote, Quote::Inline) && names_a_subcommand(&args) => {
                    self.subcommand_references += 1;
                    self.log.push(format!(
                        "  subcommand   {at}: ship-cosim {}",
                        args.join(" ")
                    ));
                }
                Err(e) => self.failures.push(format!(
                    "{at}: `ship-cosim {}` does not parse:\n{}",
                    args.join(" "),
                    e.render().to_string().trim_end()
                )),
            }
        }
    }
}

/// `Cli::try_parse_from`, with the help and version "errors" counted as parsing.
fn parse(argv: impl Iterator<Item = String>) -> Result<(), clap::Error> {
    match Cli::try_parse_from(argv) {
        Ok(_) => Ok(()),
        Err(e) if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) => Ok(()),
        Err(e) => Err(e),
    }
}

#[test]
fn every_quoted_ship_cosim_command_parses() {
    let mut commands = Commands::default();
    let mut unchecked = Vec::new();
    for page in pages() {
        for (number, line) in page.code() {
            let at = format!("{}:{number}", page.name);
            commands.check(&at, &line, Quote::Fenced);
        }
        for (number, line) in page.prose() {
            let at = format!("{}:{number}", page.name);
            let (outside, spans) = split_code(line);
            for span in spans {
                commands.check(&at, &span, Quote::Inline);
            }
            // A command outside code (an indented block, plain text) would not be checked.
            let words: Vec<&str> = outside.split_whitespace().collect();
            let raw = words.windows(2).any(|w| {
                let cli = (w[0] == "ship-cosim" || w[0].ends_with("/ship-cosim"))
                    && Cli::command().find_subcommand(w[1]).is_some();
                cli || (w[0] == "cargo" && w[1] == "run")
            });
            if raw {
                unchecked.push(format!("{at}: a command outside code: {line}"));
            }
        }
    }
    println!("{}", commands.log.join("\n"));
    println!(
        "commands: {} ship-cosim command lines parsed ({} repository paths in them exist), \
         {} references to a subcommand, {} mentions of the name, {} `cargo run` of other \
         packages or examples",
        commands.parsed,
        commands.paths_checked,
        commands.subcommand_references,
        commands.name_mentions,
        commands.other_cargo_runs
    );
    let mut failures = commands.failures;
    failures.extend(unchecked);
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    assert!(
        commands.parsed >= 15 && commands.paths_checked >= 6,
        "only {} commands ({} paths) found: is the parser still finding them?",
        commands.parsed,
        commands.paths_checked
    );
}

// ---------------------------------------------------------------------------------------------
// Paths quoted in code

/// The top-level entries of the repository that are sources (not what the build writes).
fn source_roots() -> BTreeSet<String> {
    std::fs::read_dir(ROOT)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !GENERATED.contains(&n.as_str()))
        .collect()
}

/// Whether `word` is a path into the repository's sources: relative, and starting with one of
/// its top-level folders or files followed by `/`.
fn repository_path<'a>(word: &'a str, roots: &BTreeSet<String>) -> Option<&'a str> {
    let first = word.split('/').next()?;
    (word.contains('/') && roots.contains(first)).then_some(word)
}

/// Placeholders and patterns stand for many paths, not one.
fn is_pattern(path: &str) -> bool {
    path.contains(['<', '>', '{', '}', '*', '[', ']']) || path.contains("...")
}

/// Requires the repository paths among a parsed command's arguments to exist; returns how many
/// it checked.
fn check_paths(at: &str, args: &[String], failures: &mut Vec<String>) -> usize {
    let roots = source_roots();
    let mut checked = 0;
    for arg in args {
        let value = arg.split_once('=').map_or(arg.as_str(), |(_, v)| v);
        for word in value.split(',') {
            if let Some(path) = repository_path(word, &roots) {
                checked += 1;
                if !Path::new(ROOT).join(path).exists() {
                    failures.push(format!(
                        "{at}: the command names {path}, which does not exist"
                    ));
                }
            }
        }
    }
    checked
}

#[test]
fn every_repository_path_quoted_in_code_exists() {
    let roots = source_roots();
    let (mut checked, mut patterns, mut pending) = (0, 0, 0);
    let mut failures = Vec::new();
    let mut check = |at: &str, word: &str, failures: &mut Vec<String>| {
        let word = word.trim_matches(|c: char| matches!(c, ',' | ';' | ':' | '(' | ')' | '"'));
        let Some(path) = repository_path(word, &roots) else {
            return;
        };
        if is_pattern(path) {
            patterns += 1;
            return;
        }
        let path = path.trim_end_matches('/');
        if PENDING.contains(&path) {
            pending += 1;
            if Path::new(ROOT).join(path).exists() {
                failures.push(format!(
                    "{at}: {path} now exists: remove it from PENDING in tests/docs.rs"
                ));
            }
            return;
        }
        checked += 1;
        if !Path::new(ROOT).join(path).exists() {
            failures.push(format!("{at}: `{path}` does not exist"));
        }
    };
    for page in pages() {
        for (number, line) in page.prose() {
            let at = format!("{}:{number}", page.name);
            for span in split_code(line).1 {
                for word in span.split_whitespace() {
                    check(&at, word, &mut failures);
                }
            }
        }
        for (number, line) in page.code() {
            let at = format!("{}:{number}", page.name);
            // Shell words where the line splits as shell, else plain words.
            let words = shlex::split(&line)
                .unwrap_or_else(|| line.split_whitespace().map(String::from).collect());
            for word in words {
                check(&at, &word, &mut failures);
            }
        }
    }
    println!(
        "paths: {checked} repository paths quoted in code exist, {patterns} patterns \
         (placeholders) not resolved, {pending} paths of parallel branches"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(
        checked >= 70,
        "only {checked} paths found: is the parser still finding them?"
    );
}

// ---------------------------------------------------------------------------------------------
// The front page

#[test]
fn the_readme_stays_a_front_page() {
    let readme = Page::read("README.md");
    assert!(
        readme.lines.len() <= FRONT_PAGE_LINES,
        "README.md has {} lines, more than {FRONT_PAGE_LINES}: move the details into a chapter \
         of docs/",
        readme.lines.len()
    );
    // Its results table is the experiments chapter's, row for row.
    let table = |page: &Page, after: &str| -> Vec<String> {
        let start = page
            .lines
            .iter()
            .position(|(_, l)| l.trim() == after)
            .unwrap_or_else(|| panic!("{}: no line `{after}`", page.name));
        page.lines[start..]
            .iter()
            .map(|(_, l)| l.trim())
            .skip_while(|l| !l.starts_with("| run |"))
            .take_while(|l| l.starts_with('|'))
            .map(String::from)
            .collect()
    };
    let front = table(&readme, "## Results");
    let chapter = table(
        &Page::read("docs/experiments.md"),
        "## The paper's experiments through the FMUs",
    );
    assert!(front.len() >= 6, "no results table on the front page");
    assert_eq!(
        front, chapter,
        "the results table of README.md differs from the one of docs/experiments.md"
    );
}
