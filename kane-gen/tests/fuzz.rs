//! The fuzz harness: token mutations of the shipped model blocks (a token deleted,
//! duplicated or swapped, a number replaced by an edge value, deep nesting, long
//! chains, huge orders and exponents) passed straight to the expansion, each in a
//! thread with a normal 8 MiB stack, in a worker process with a 4 GiB address-space
//! limit. The parent process restarts a worker that crashes (a stack overflow, an
//! allocation failure) or hangs, and counts every outcome. Every case must end in an
//! expansion or a compile error, in bounded time and memory: 0 panics, 0 overflows, 0
//! out-of-memory, 0 cases over 2 s.
//!
//! `cargo test -p kane-gen --test fuzz` runs a short campaign (CI);
//! `KANE_FUZZ_CASES=100000 cargo test --release -p kane-gen --test fuzz -- --nocapture`
//! the full one (`KANE_FUZZ_SEED` picks another sequence).

#[path = "../benches/support/inputs.rs"]
mod inputs;

use proc_macro2::{Delimiter, Group, Ident, Literal, Punct, Spacing, Span, TokenStream, TokenTree};
use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Cases of the short campaign.
const CI_CASES: u64 = 1200;

/// A case over this is counted as too slow.
const BUDGET: Duration = Duration::from_secs(2);

/// A worker silent for this long is killed (the case counts as a hang).
const HANG: Duration = Duration::from_secs(20);

/// xorshift64*: a fixed, platform-independent sequence.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// A token tree as a mutable tree.
#[derive(Clone)]
enum Tok {
    Leaf(TokenTree),
    Group(Delimiter, Vec<Tok>),
}

fn tree(ts: TokenStream) -> Vec<Tok> {
    ts.into_iter()
        .map(|t| match t {
            TokenTree::Group(g) => Tok::Group(g.delimiter(), tree(g.stream())),
            other => Tok::Leaf(other),
        })
        .collect()
}

fn stream(toks: &[Tok]) -> TokenStream {
    toks.iter()
        .map(|t| match t {
            Tok::Leaf(l) => l.clone(),
            Tok::Group(d, inner) => TokenTree::Group(Group::new(*d, stream(inner))),
        })
        .collect()
}

/// Every list of tokens in the tree (the top level and each group's contents), as
/// paths of indices.
/// Lists nested deeper than this are not collected: the expansion refuses nesting
/// beyond 64 before it reads a token, and collecting every path of a 10 000-deep
/// nesting (made by an earlier mutation) would cost the harness memory quadratic in
/// the depth.
const MAX_LIST_DEPTH: usize = 80;

fn lists(toks: &[Tok], path: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
    out.push(path.clone());
    if path.len() >= MAX_LIST_DEPTH {
        return;
    }
    for (i, t) in toks.iter().enumerate() {
        if let Tok::Group(_, inner) = t {
            path.push(i);
            lists(inner, path, out);
            path.pop();
        }
    }
}

fn list_at<'a>(toks: &'a mut Vec<Tok>, path: &[usize]) -> &'a mut Vec<Tok> {
    let mut cur = toks;
    for &i in path {
        cur = match &mut cur[i] {
            Tok::Group(_, inner) => inner,
            Tok::Leaf(_) => unreachable!("paths lead to groups"),
        };
    }
    cur
}

fn punct(c: char) -> Tok {
    Tok::Leaf(TokenTree::Punct(Punct::new(c, Spacing::Alone)))
}

fn ident(s: &str) -> Tok {
    Tok::Leaf(TokenTree::Ident(Ident::new(s, Span::call_site())))
}

fn number(text: &str) -> Tok {
    Tok::Leaf(TokenTree::Literal(
        text.parse::<Literal>()
            .unwrap_or_else(|_| Literal::u32_unsuffixed(1)),
    ))
}

/// Edge values for numbers.
const NUMBERS: &[&str] = &[
    "0",
    "1",
    "2",
    "1000",
    "10000",
    "2147483647",
    "2147483648",
    "4294967295",
    "4294967296",
    "18446744073709551615",
    "0.0",
    "1e308",
    "1e-308",
    "0.000000000000000000001",
    "123456789012345678901234567890123456789012345678901234567890",
];

/// Tokens in a tree.
fn size(t: &Tok) -> usize {
    let mut n = 0;
    let mut stack = vec![t];
    while let Some(t) = stack.pop() {
        n += 1;
        if let Tok::Group(_, inner) = t {
            stack.extend(inner.iter());
        }
    }
    n
}

/// `depth` levels of one kind of nesting around `inner` (copies of `inner` bounded to
/// about 200 000 tokens in all, so the harness's own input stays small).
fn nest(rng: &mut Rng, inner: Tok, depth: usize) -> Vec<Tok> {
    match rng.below(5) {
        0 => {
            let mut t = inner;
            for _ in 0..depth {
                t = Tok::Group(Delimiter::Parenthesis, vec![t]);
            }
            vec![t]
        }
        1 => {
            let mut v: Vec<Tok> = (0..depth).map(|_| punct('-')).collect();
            v.push(inner);
            v
        }
        2 => {
            let mut t = inner;
            for _ in 0..depth {
                t = Tok::Group(Delimiter::Parenthesis, vec![t]);
                let f = ["sin", "cos", "sqrt", "abs", "exp"][depth % 5];
                t = Tok::Group(Delimiter::None, vec![ident(f), t]);
            }
            vec![t]
        }
        3 => {
            // A long sum.
            let depth = depth.min(200_000 / size(&inner).max(1));
            let mut v = vec![inner.clone()];
            for _ in 0..depth {
                v.push(punct('+'));
                v.push(inner.clone());
            }
            vec![Tok::Group(Delimiter::Parenthesis, v)]
        }
        _ => {
            // A power.
            let n = NUMBERS[rng.below(NUMBERS.len())];
            vec![
                ident("pow"),
                Tok::Group(Delimiter::Parenthesis, vec![inner, punct(','), number(n)]),
            ]
        }
    }
}

/// Replace one number literal (or insert one) by an edge value: the model usually
/// still parses, so these cases reach lowering, derivation and emission.
fn renumber(rng: &mut Rng, toks: &mut Vec<Tok>) {
    let mut all = Vec::new();
    lists(toks, &mut Vec::new(), &mut all);
    let mut with_numbers: Vec<(Vec<usize>, usize)> = Vec::new();
    for path in all {
        let list = list_at(toks, &path);
        for (j, t) in list.iter().enumerate() {
            if matches!(t, Tok::Leaf(TokenTree::Literal(l)) if !l.to_string().starts_with('"')) {
                with_numbers.push((path.clone(), j));
            }
        }
    }
    if with_numbers.is_empty() {
        return mutate(rng, toks);
    }
    let (path, j) = with_numbers.swap_remove(rng.below(with_numbers.len()));
    let n = NUMBERS[rng.below(NUMBERS.len())];
    list_at(toks, &path)[j] = number(n);
}

/// A random list of the tree, by a random walk from the top (every list of the
/// original blocks is reachable; deep nesting made by earlier mutations is not walked
/// whole, so the harness stays linear in the input).
fn random_path(rng: &mut Rng, toks: &[Tok]) -> Vec<usize> {
    let mut path = Vec::new();
    let mut cur = toks;
    loop {
        let groups: Vec<usize> = cur
            .iter()
            .enumerate()
            .filter(|(_, t)| matches!(t, Tok::Group(..)))
            .map(|(i, _)| i)
            .collect();
        if groups.is_empty() || rng.below(4) == 0 || path.len() > 40 {
            return path;
        }
        let i = groups[rng.below(groups.len())];
        path.push(i);
        cur = match &cur[i] {
            Tok::Group(_, inner) => inner,
            Tok::Leaf(_) => return path,
        };
    }
}

/// One mutation somewhere in the tree.
fn mutate(rng: &mut Rng, toks: &mut Vec<Tok>) {
    let path = random_path(rng, toks);
    let list = list_at(toks, &path);
    if list.is_empty() {
        list.push(ident("x"));
        return;
    }
    let i = rng.below(list.len());
    match rng.below(9) {
        0 => {
            list.remove(i);
        }
        1 => {
            let t = list[i].clone();
            list.insert(i, t);
        }
        2 if i + 1 < list.len() => list.swap(i, i + 1),
        3 => {
            let n = NUMBERS[rng.below(NUMBERS.len())];
            if let Some(j) = (i..list.len())
                .chain(0..i)
                .find(|&j| matches!(&list[j], Tok::Leaf(TokenTree::Literal(_))))
            {
                list[j] = number(n);
            } else {
                list.insert(i, number(n));
            }
        }
        4 | 5 => {
            let depth = [3, 50, 300, 1000, 3000, 5000, 10000][rng.below(7)];
            let inner = list[i].clone();
            let nested = nest(rng, inner, depth);
            list.splice(i..=i, nested);
        }
        6 => {
            let words = [
                "small", "include", "let", "frame", "point", "force", "speed", "time", "crate",
                "as", "at", "N", "O", "t", "V", "select", "pos", "pow", "model", "pub",
            ];
            list.insert(i, ident(words[rng.below(words.len())]));
        }
        7 => {
            let p = [
                ';', ',', ':', '=', '*', '+', '-', '/', '^', '<', '>', '.', '@', '#', '|',
            ];
            list.insert(i, punct(p[rng.below(p.len())]));
        }
        _ => {
            let d = [Delimiter::Parenthesis, Delimiter::Brace, Delimiter::Bracket][rng.below(3)];
            let t = list.remove(i);
            list.insert(i, Tok::Group(d, vec![t]));
        }
    }
}

/// The input of case `k`.
fn case(blocks: &[inputs::Block], seed: u64, k: u64) -> TokenStream {
    let mut rng = Rng(seed ^ k.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    for _ in 0..4 {
        rng.next();
    }
    let b = &blocks[rng.below(blocks.len())];
    let mut toks = tree(inputs::input(blocks, &b.name));
    let semantic = rng.below(5) < 2;
    for _ in 0..1 + rng.below(3) {
        if semantic {
            renumber(&mut rng, &mut toks);
        } else {
            mutate(&mut rng, &mut toks);
        }
    }
    stream(&toks)
}

/// The worker: runs cases `from..to` and reports each on stdout.
#[test]
fn fuzz_worker() {
    let Ok(range) = std::env::var("KANE_FUZZ_WORKER") else {
        return;
    };
    let (from, to) = range.split_once("..").expect("a range from..to");
    let (from, to): (u64, u64) = (
        from.parse().expect("a number"),
        to.parse().expect("a number"),
    );
    let seed = seed();
    let out = std::io::stdout();
    for k in from..to {
        // The input is made (and printed) on a thread with a large stack, so that the
        // harness's own recursion on deep nesting never counts against the expansion;
        // the expansion parses the text on a thread with a normal 8 MiB stack.
        let text = std::thread::Builder::new()
            .stack_size(256 << 20)
            .spawn(move || case(&inputs::blocks(), seed, k).to_string())
            .expect("a thread")
            .join()
            .expect("the harness makes its input");
        {
            let mut o = out.lock();
            let _ = writeln!(o, "start {k}");
            let _ = o.flush();
        }
        // Lexing the text is the compiler's work, not the expansion's: only the
        // expansion is timed.
        let handle = std::thread::Builder::new()
            .stack_size(8 << 20)
            .spawn(move || {
                let Ok(input) = text.parse::<TokenStream>() else {
                    return (true, Duration::ZERO);
                };
                let start = Instant::now();
                let text = kane_gen::expand(input).to_string();
                (text.contains("compile_error"), start.elapsed())
            })
            .expect("a thread");
        let (outcome, took) = match handle.join() {
            Ok((true, t)) => ("error", t),
            Ok((false, t)) => ("expanded", t),
            Err(_) => ("panic", Duration::ZERO),
        };
        let ms = took.as_millis();
        let mut o = out.lock();
        let _ = writeln!(o, "done {k} {outcome} {ms}");
        let _ = o.flush();
    }
}

fn seed() -> u64 {
    std::env::var("KANE_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5eed_2026)
}

/// The counts of a campaign.
#[derive(Default, Debug)]
struct Counts {
    expanded: u64,
    errors: u64,
    panics: u64,
    overflows: u64,
    out_of_memory: u64,
    other_crashes: u64,
    hangs: u64,
    over_budget: u64,
    slowest_ms: u128,
    slowest_case: u64,
}

/// Run cases `from..to` in workers, restarting after crashes and hangs.
fn campaign(from: u64, to: u64) -> (Counts, Vec<String>) {
    let exe = std::env::current_exe().expect("the test binary");
    let mut counts = Counts::default();
    let mut notes = Vec::new();
    let mut next = from;
    while next < to {
        // The address-space limit is set by the shell (no unsafe code here).
        let mut child = Command::new("sh")
            .arg("-c")
            .arg("ulimit -v 4194304 2>/dev/null; exec \"$0\" \"$@\"")
            .arg(&exe)
            .args(["fuzz_worker", "--exact", "--nocapture", "--test-threads=1"])
            .env("KANE_FUZZ_WORKER", format!("{next}..{to}"))
            .env("KANE_FUZZ_SEED", seed().to_string())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("a worker");
        let stdout = child.stdout.take().expect("piped");
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        let mut current: Option<u64> = None;
        let mut finished = false;
        loop {
            match rx.recv_timeout(HANG) {
                Ok(line) => {
                    let parts: Vec<&str> = line.split_whitespace().collect();
                    match parts.as_slice() {
                        ["start", k] => current = k.parse().ok(),
                        ["done", k, outcome, ms] => {
                            let k: u64 = k.parse().unwrap_or(0);
                            let ms: u128 = ms.parse().unwrap_or(0);
                            match *outcome {
                                "expanded" => counts.expanded += 1,
                                "error" => counts.errors += 1,
                                _ => {
                                    counts.panics += 1;
                                    notes.push(format!("case {k}: a panic escaped"));
                                }
                            }
                            if ms > BUDGET.as_millis() {
                                counts.over_budget += 1;
                                notes.push(format!("case {k}: {ms} ms"));
                            }
                            if ms > counts.slowest_ms {
                                counts.slowest_ms = ms;
                                counts.slowest_case = k;
                            }
                            current = None;
                            next = k + 1;
                        }
                        _ => {}
                    }
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    let _ = child.kill();
                    let _ = child.wait();
                    let k = current.unwrap_or(next);
                    counts.hangs += 1;
                    counts.over_budget += 1;
                    notes.push(format!("case {k}: no answer in {HANG:?}"));
                    next = k + 1;
                    break;
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    finished = true;
                    break;
                }
            }
        }
        if finished {
            let mut err = String::new();
            if let Some(mut e) = child.stderr.take() {
                use std::io::Read;
                let _ = e.read_to_string(&mut err);
            }
            let status = child.wait().expect("a status");
            if let Some(k) = current {
                // The worker died in the middle of case k.
                if err.contains("overflowed its stack") {
                    counts.overflows += 1;
                } else if err.contains("memory allocation") || err.contains("out of memory") {
                    counts.out_of_memory += 1;
                } else {
                    counts.other_crashes += 1;
                }
                notes.push(format!(
                    "case {k}: the worker died ({status}): {}",
                    err.lines()
                        .rev()
                        .find(|l| !l.trim().is_empty())
                        .unwrap_or("")
                ));
                next = k + 1;
            } else if next < to {
                panic!("the worker stopped at case {next} without a crash: {status}\n{err}");
            }
        }
    }
    (counts, notes)
}

/// `KANE_FUZZ_SHOW=k` prints case `k`'s input and what its expansion gives.
#[test]
fn show_a_case() {
    let Some(k) = std::env::var("KANE_FUZZ_SHOW")
        .ok()
        .and_then(|s| s.parse().ok())
    else {
        return;
    };
    let text = std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(move || case(&inputs::blocks(), seed(), k).to_string())
        .expect("a thread")
        .join()
        .expect("the input");
    eprintln!("case {k}:\n{text:.4000}");
    let input = text.parse().expect("tokens");
    let start = Instant::now();
    let out = kane_gen::expand(input).to_string();
    eprintln!("{:?}: {out:.2000}", start.elapsed());
}

#[test]
fn every_mutated_model_ends_in_an_expansion_or_an_error_in_bounded_time() {
    if std::env::var("KANE_FUZZ_WORKER").is_ok() || std::env::var("KANE_FUZZ_SHOW").is_ok() {
        return;
    }
    let cases: u64 = std::env::var("KANE_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(CI_CASES);
    let start = Instant::now();
    let (counts, notes) = campaign(0, cases);
    eprintln!(
        "fuzz: {cases} cases (seed {}) in {:.1} s: {counts:?}",
        seed(),
        start.elapsed().as_secs_f64()
    );
    for n in notes.iter().take(40) {
        eprintln!("  {n}");
    }
    assert_eq!(
        counts.expanded + counts.errors + counts.panics,
        cases - counts.hangs - counts.overflows - counts.out_of_memory - counts.other_crashes
    );
    assert!(
        counts.panics == 0
            && counts.overflows == 0
            && counts.out_of_memory == 0
            && counts.other_crashes == 0
            && counts.over_budget == 0,
        "{counts:?}\n{}",
        notes.join("\n")
    );
}
