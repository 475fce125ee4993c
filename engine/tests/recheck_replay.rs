//! Every verdict the engine gives on the shipped derivations, re-checked by the independent
//! re-checker (`versor_engine::recheck`), reading by reading: the de Bruijn criterion.

use std::time::Instant;

use versor_engine::check::Verdict;
use versor_engine::lower;
use versor_engine::recheck::oracle::{Division, Groebner};
use versor_engine::recheck::quad::Elem;
use versor_engine::recheck::{Claimed, Context};
use versor_engine::syntax::ast;
use versor_engine::{Limits, Replay, replay};

/// The expressions of the links the engine checked for statement `s`.
fn chain(s: &ast::Stmt) -> Option<&[ast::Expr]> {
    match &s.kind {
        ast::StmtKind::Claim(c) | ast::StmtKind::Let { chain: c, .. } => Some(c),
        ast::StmtKind::Erratum(e) => chain(&e.reading),
        _ => None,
    }
}

/// One verdict of the engine: statement, link, groupings, verdict (undecided ones are left out).
type Job = (usize, usize, Vec<usize>, Claimed);

/// Every verdict of a replay, reading by reading (readings in the engine's mixed-radix order).
fn verdicts(r: &Replay) -> Vec<Job> {
    let mut out = Vec::new();
    for (i, item) in r.items.iter().enumerate() {
        let Some(exprs) = chain(&r.file.stmts[i]) else { continue };
        assert_eq!(item.links.len(), exprs.len() - 1, "({:?}): every link was checked", item.label);
        for (w, link) in item.links.iter().enumerate() {
            let mut lens = Vec::new();
            lower::chains(&exprs[w], &mut lens);
            lower::chains(&exprs[w + 1], &mut lens);
            let verdicts: Vec<&Verdict> = if link.readings.is_empty() {
                vec![&link.verdict]
            } else {
                link.readings.iter().map(|(_, v)| v).collect()
            };
            for (n, verdict) in verdicts.into_iter().enumerate() {
                let mut rest = n;
                let picks: Vec<usize> = lens
                    .iter()
                    .map(|&k| {
                        let c = lower::catalan(k);
                        let p = rest % c;
                        rest /= c;
                        p
                    })
                    .collect();
                let claimed = match verdict {
                    Verdict::Holds => Claimed::Holds,
                    Verdict::HoldsUnder(labels) => Claimed::HoldsUnder(labels.clone()),
                    Verdict::Fails(f) => Claimed::Fails {
                        entry: f.entry_index,
                        point: f
                            .point
                            .iter()
                            .map(|(v, x)| {
                                (r.var_name(*v).to_string(), Elem { a: x.a.to_big(), b: x.b.to_big() })
                            })
                            .collect(),
                        radicand: f.full_point.iter().find_map(|x| x.d.as_ref()).map(|d| d.to_big()),
                    },
                    Verdict::Undecided(_) => continue,
                };
                out.push((i, w, picks, claimed));
            }
        }
    }
    out
}

/// Re-checks every verdict of a file, and that the opposite verdicts are refused; returns how
/// many verdicts were confirmed.
fn recheck_file(name: &str, source: &str) -> usize {
    let r = replay(name, source, &Limits::default());
    let ctx = Context::new(&r.file, &r.source).expect("context");
    let jobs = verdicts(&r);
    for (i, w, picks, claimed) in &jobs {
        let at = format!("{name} ({:?}) link {w} reading {picks:?}: {claimed:?}", r.items[*i].label);
        ctx.check_link(*i, *w, picks, claimed, &mut Groebner::default())
            .unwrap_or_else(|e| panic!("{at}: refused: {e}"));
        if matches!(claimed, Claimed::Holds | Claimed::HoldsUnder(_)) {
            let other = Claimed::Fails { entry: 0, point: Vec::new(), radicand: None };
            assert!(ctx.check_link(*i, *w, picks, &other, &mut Division::default()).is_err(), "{at}");
        }
        if matches!(claimed, Claimed::HoldsUnder(_) | Claimed::Fails { .. }) {
            assert!(
                ctx.check_link(*i, *w, picks, &Claimed::Holds, &mut Division::default()).is_err(),
                "{at}"
            );
        }
    }
    jobs.len()
}

#[test]
fn every_annex_verdict_is_confirmed_independently() {
    let n = recheck_file("annex-a.versor", versor_engine::ANNEX_A);
    assert!(n >= 45, "{n} verdicts confirmed");
    // The re-check alone (a fresh context, every verdict of every reading), after the replay.
    let r = replay("annex-a.versor", versor_engine::ANNEX_A, &Limits::default());
    let jobs = verdicts(&r);
    let start = Instant::now();
    let ctx = Context::new(&r.file, &r.source).unwrap();
    for (i, w, picks, claimed) in &jobs {
        ctx.check_link(*i, *w, picks, claimed, &mut Groebner::default()).unwrap();
    }
    eprintln!("re-checked {} annex verdicts in {:?}", jobs.len(), start.elapsed());
}

#[test]
fn every_shipped_derivation_and_example_is_confirmed() {
    let files: &[(&str, &str)] = &[
        ("axis-angle", include_str!("../derivations/conventions/axis-angle.versor")),
        ("euler-zyx", include_str!("../derivations/conventions/euler-zyx.versor")),
        ("axis-angle-angles", include_str!("../derivations/conventions/axis-angle-angles.versor")),
        ("euler-zyx-angles", include_str!("../derivations/conventions/euler-zyx-angles.versor")),
        ("angles", include_str!("../../docs/examples/angles.versor")),
        ("facts", include_str!("../derivations/conventions/facts.versor")),
        ("forms", include_str!("../derivations/conventions/forms.versor")),
        ("rotate-vector", include_str!("../derivations/conventions/rotate-vector.versor")),
        ("shepperd", include_str!("../derivations/conventions/shepperd.versor")),
        ("sola", include_str!("../derivations/conventions/sola.versor")),
        ("trawny", include_str!("../derivations/conventions/trawny.versor")),
        ("conventions", include_str!("../../docs/examples/conventions.versor")),
        ("notation", include_str!("../../docs/examples/notation.versor")),
        ("chains", include_str!("../../docs/examples/chains.versor")),
        ("flipped", include_str!("../../docs/examples/flipped.versor")),
        ("hypotheses", include_str!("../../docs/examples/hypotheses.versor")),
        ("ascii", include_str!("../../docs/examples/ascii.versor")),
        ("erratum", include_str!("../../docs/examples/erratum.versor")),
        ("derivatives", include_str!("../../docs/examples/derivatives.versor")),
    ];
    for (name, src) in files {
        let n = recheck_file(name, src);
        assert!(n > 0, "{name}: nothing re-checked");
    }
}
