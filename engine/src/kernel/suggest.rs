//! "Did you mean": the closest of the accepted spellings by edit distance, for forms, layouts,
//! parameter names, claim labels and shipped derivations.

/// The edit distance between `a` and `b` in characters, a swap of two neighbours counting as one
/// edit (optimal string alignment): `unti` is one edit from `unit`.
pub(crate) fn distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let w = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * w];
    for i in 0..=a.len() {
        for j in 0..=b.len() {
            d[i * w + j] = if i == 0 || j == 0 {
                i + j
            } else {
                let mut best = (d[(i - 1) * w + j - 1] + usize::from(a[i - 1] != b[j - 1]))
                    .min(d[(i - 1) * w + j] + 1)
                    .min(d[i * w + j - 1] + 1);
                if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                    best = best.min(d[(i - 2) * w + j - 2] + 1);
                }
                best
            };
        }
    }
    d[a.len() * w + b.len()]
}

/// The candidates closest to `word` (at most a third of its length away, and at least one
/// edit for short words), best first and at most three: among equally distant ones, those with
/// the same letters (a swap) and then the same length come first, and then the candidates' order.
pub(crate) fn closest<'c>(word: &str, candidates: impl IntoIterator<Item = &'c str>) -> Vec<&'c str> {
    let lower = word.to_lowercase();
    let letters = |s: &str| {
        let mut v: Vec<char> = s.chars().collect();
        v.sort_unstable();
        v
    };
    let mine = letters(&lower);
    let allowed = (word.chars().count() / 3).max(1);
    let mut scored: Vec<((usize, bool, usize), &str)> = candidates
        .into_iter()
        .map(|c| {
            let c_lower = c.to_lowercase();
            let d = distance(&lower, &c_lower);
            ((d, letters(&c_lower) != mine, c_lower.chars().count().abs_diff(lower.chars().count())), c)
        })
        .filter(|((d, _, _), _)| *d <= allowed)
        .collect();
    scored.sort_by_key(|(k, _)| *k);
    let best = scored.first().map(|((d, _, _), _)| *d);
    scored.into_iter().filter(|((d, _, _), _)| Some(*d) == best).take(3).map(|(_, c)| c).collect()
}

/// `"; did you mean \"unit\"?"` (with `quote` around each candidate), or nothing.
pub(crate) fn did_you_mean<'c>(
    word: &str,
    candidates: impl IntoIterator<Item = &'c str>,
    quote: (&str, &str),
) -> String {
    let close = closest(word, candidates);
    if close.is_empty() {
        return String::new();
    }
    let shown: Vec<String> = close.iter().map(|c| format!("{}{c}{}", quote.0, quote.1)).collect();
    format!("; did you mean {}?", shown.join(" or "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(distance("unti", "unit"), 1);
        assert_eq!(distance("kitten", "sitting"), 3);
        assert_eq!(distance("", "abc"), 3);
        assert_eq!(distance("normalized", "normalised"), 1);
        assert_eq!(distance("q", "q"), 0);
    }

    #[test]
    fn suggestions() {
        let forms = ["homogeneous", "unit", "normalised", "normalized", "pivot", "select"];
        assert_eq!(closest("unti", forms), ["unit"]);
        assert_eq!(closest("homogenous", forms), ["homogeneous"]);
        assert_eq!(closest("orthonormal", forms), Vec::<&str>::new());
        assert_eq!(
            did_you_mean("A.83", ["A.8", "A.13", "A.38", "B.1"], ("(", ")")),
            "; did you mean (A.38) or (A.13) or (A.8)?"
        );
        assert_eq!(
            did_you_mean("colum-major", ["row-major", "column-major"], ("\"", "\"")),
            "; did you mean \"column-major\"?"
        );
    }
}
