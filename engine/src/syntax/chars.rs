//! Characters that are not what they look like: control and invisible characters (never allowed
//! in a derivation, see [`forbidden`]) and letters of other scripts that look like Latin letters
//! ([`lookalike`], [`skeleton`]), so that what is checked is what a reader sees; and the
//! letters, primes, sub- and superscripts and vulgar fractions the lexer reads in names and
//! numbers ([`is_letter`], [`subscript_letter`], [`vulgar_fraction`]).

/// Control, bidirectional and invisible characters with their Unicode names, for messages. Every
/// character here is refused by the lexer, wherever it stands (also in comments, strings, prose
/// and `printed` lines), and escaped by the diagnostics renderer.
const NAMED: &[(char, &str)] = &[
    ('\u{0}', "NULL"),
    ('\u{7}', "BELL"),
    ('\u{8}', "BACKSPACE"),
    ('\u{b}', "LINE TABULATION"),
    ('\u{c}', "FORM FEED"),
    ('\u{d}', "CARRIAGE RETURN (not followed by a line feed)"),
    ('\u{1b}', "ESCAPE"),
    ('\u{7f}', "DELETE"),
    ('\u{85}', "NEXT LINE"),
    ('\u{ad}', "SOFT HYPHEN"),
    ('\u{61c}', "ARABIC LETTER MARK"),
    ('\u{180e}', "MONGOLIAN VOWEL SEPARATOR"),
    ('\u{200b}', "ZERO WIDTH SPACE"),
    ('\u{200c}', "ZERO WIDTH NON-JOINER"),
    ('\u{200d}', "ZERO WIDTH JOINER"),
    ('\u{200e}', "LEFT-TO-RIGHT MARK"),
    ('\u{200f}', "RIGHT-TO-LEFT MARK"),
    ('\u{2028}', "LINE SEPARATOR"),
    ('\u{2029}', "PARAGRAPH SEPARATOR"),
    ('\u{202a}', "LEFT-TO-RIGHT EMBEDDING"),
    ('\u{202b}', "RIGHT-TO-LEFT EMBEDDING"),
    ('\u{202c}', "POP DIRECTIONAL FORMATTING"),
    ('\u{202d}', "LEFT-TO-RIGHT OVERRIDE"),
    ('\u{202e}', "RIGHT-TO-LEFT OVERRIDE"),
    ('\u{2060}', "WORD JOINER"),
    ('\u{2061}', "FUNCTION APPLICATION"),
    ('\u{2062}', "INVISIBLE TIMES"),
    ('\u{2063}', "INVISIBLE SEPARATOR"),
    ('\u{2064}', "INVISIBLE PLUS"),
    ('\u{2066}', "LEFT-TO-RIGHT ISOLATE"),
    ('\u{2067}', "RIGHT-TO-LEFT ISOLATE"),
    ('\u{2068}', "FIRST STRONG ISOLATE"),
    ('\u{2069}', "POP DIRECTIONAL ISOLATE"),
    ('\u{feff}', "ZERO WIDTH NO-BREAK SPACE (byte-order mark)"),
];

/// A control or invisible character that may not appear anywhere in a derivation (tab, line feed
/// and a carriage return before a line feed are allowed; the caller checks the last). This is
/// [`crate::diag::must_escape`]: the renderer escapes exactly what the lexer refuses.
pub(crate) fn forbidden(c: char) -> bool {
    c != '\t' && c != '\n' && crate::diag::must_escape(c)
}

/// The message for a refused character: "control character U+202E RIGHT-TO-LEFT OVERRIDE is not
/// allowed".
pub(crate) fn forbidden_message(c: char) -> String {
    let kind = if c.is_control()
        || (0x202A..=0x202E).contains(&(c as u32))
        || (0x2066..=0x2069).contains(&(c as u32))
    {
        "control character"
    } else {
        "invisible character"
    };
    match NAMED.iter().find(|(k, _)| *k == c) {
        Some((_, name)) => format!("{kind} U+{:04X} {name} is not allowed", c as u32),
        None if c.is_control() => format!("{kind} U+{:04X} is not allowed", c as u32),
        None => format!("{kind} U+{:04X} (a format character) is not allowed", c as u32),
    }
}

/// A superscript letter (`ⁿ`, `ᵃ`, `ª` …; not `ᵀ`, the transpose): it prints as an exponent, but
/// would be read as a letter of a name (`xⁿ` one name, `2ⁿ` two times a name), so the lexer
/// refuses it.
pub(crate) fn superscript_letter(c: char) -> bool {
    matches!(
        c as u32,
        0xAA | 0xBA
            | 0x2B0..=0x2B8
            | 0x2E0..=0x2E4
            | 0x10FC
            | 0x1D2C..=0x1D2E
            | 0x1D30..=0x1D3A
            | 0x1D3C..=0x1D3F
            | 0x1D41..=0x1D4D
            | 0x1D4F..=0x1D61
            | 0x1D78
            | 0x1D9B..=0x1DBF
            | 0x2071
            | 0x207F
            | 0x2C7D
            | 0x2D6F
            | 0xA69C..=0xA69D
            | 0xA770
            | 0xA7F2..=0xA7F4
            | 0xA7F8..=0xA7F9
            | 0xAB5C..=0xAB5F
            | 0xAB69
            | 0x10781..=0x10785
            | 0x10787..=0x107B0
            | 0x107B2..=0x107BA
    )
}

/// A hint for a character that looks like one of the language's operators or brackets but is
/// not one (it is an unexpected character, so an error; the hint says what to write).
pub(crate) fn operator_lookalike(c: char) -> Option<&'static str> {
    Some(match c {
        '‐' | '‑' | '‒' | '–' | '—' | '―' | '﹣' | '－' | '⁃' => {
            "a dash is not a minus: write `-` or `−` (U+2212)"
        }
        '⨯' | '✕' | '✖' | '⤫' | '⤬' => "the cross product is `×` (U+00D7) or `cross`",
        '∙' | '⦁' | '●' | '⸱' | '･' => "the dot product is `•`, `·`, `.` or `dot`",
        '∗' | '⁎' | '✱' | '＊' => "the product is `*`, `∘` or juxtaposition",
        '\u{2329}' | '\u{3008}' | '‹' | '＜' => "a vector opens with `⟨` (U+27E8) or `<`",
        '\u{232a}' | '\u{3009}' | '›' | '＞' => "a vector closes with `⟩` (U+27E9) or `>`",
        '＝' | '⩵' | '≡' => "a claim is written with `=`",
        '＋' | '➕' => "write `+`",
        _ => return None,
    })
}

/// Letters of other scripts (and other Latin letters) that look like a Latin letter or a prime:
/// the character, what it looks like, and its Unicode name.
const LOOKALIKES: &[(char, char, &str)] = &[
    // Cyrillic
    ('а', 'a', "CYRILLIC SMALL LETTER A"),
    ('в', 'B', "CYRILLIC SMALL LETTER VE"),
    ('е', 'e', "CYRILLIC SMALL LETTER IE"),
    ('ё', 'ë', "CYRILLIC SMALL LETTER IO"),
    ('һ', 'h', "CYRILLIC SMALL LETTER SHHA"),
    ('і', 'i', "CYRILLIC SMALL LETTER BYELORUSSIAN-UKRAINIAN I"),
    ('ј', 'j', "CYRILLIC SMALL LETTER JE"),
    ('к', 'k', "CYRILLIC SMALL LETTER KA"),
    ('м', 'M', "CYRILLIC SMALL LETTER EM"),
    ('н', 'H', "CYRILLIC SMALL LETTER EN"),
    ('о', 'o', "CYRILLIC SMALL LETTER O"),
    ('р', 'p', "CYRILLIC SMALL LETTER ER"),
    ('с', 'c', "CYRILLIC SMALL LETTER ES"),
    ('т', 'T', "CYRILLIC SMALL LETTER TE"),
    ('у', 'y', "CYRILLIC SMALL LETTER U"),
    ('х', 'x', "CYRILLIC SMALL LETTER HA"),
    ('ѕ', 's', "CYRILLIC SMALL LETTER DZE"),
    ('ԁ', 'd', "CYRILLIC SMALL LETTER KOMI DE"),
    ('ԛ', 'q', "CYRILLIC SMALL LETTER QA"),
    ('ԝ', 'w', "CYRILLIC SMALL LETTER WE"),
    ('ӏ', 'l', "CYRILLIC SMALL LETTER PALOCHKA"),
    ('А', 'A', "CYRILLIC CAPITAL LETTER A"),
    ('В', 'B', "CYRILLIC CAPITAL LETTER VE"),
    ('Е', 'E', "CYRILLIC CAPITAL LETTER IE"),
    ('І', 'I', "CYRILLIC CAPITAL LETTER BYELORUSSIAN-UKRAINIAN I"),
    ('Ј', 'J', "CYRILLIC CAPITAL LETTER JE"),
    ('К', 'K', "CYRILLIC CAPITAL LETTER KA"),
    ('М', 'M', "CYRILLIC CAPITAL LETTER EM"),
    ('Н', 'H', "CYRILLIC CAPITAL LETTER EN"),
    ('О', 'O', "CYRILLIC CAPITAL LETTER O"),
    ('Р', 'P', "CYRILLIC CAPITAL LETTER ER"),
    ('С', 'C', "CYRILLIC CAPITAL LETTER ES"),
    ('Т', 'T', "CYRILLIC CAPITAL LETTER TE"),
    ('Х', 'X', "CYRILLIC CAPITAL LETTER HA"),
    ('Ѕ', 'S', "CYRILLIC CAPITAL LETTER DZE"),
    ('Ԛ', 'Q', "CYRILLIC CAPITAL LETTER QA"),
    ('Ԝ', 'W', "CYRILLIC CAPITAL LETTER WE"),
    ('Ү', 'Y', "CYRILLIC CAPITAL LETTER STRAIGHT U"),
    ('Ӏ', 'I', "CYRILLIC LETTER PALOCHKA"),
    // Greek
    ('ο', 'o', "GREEK SMALL LETTER OMICRON"),
    ('ν', 'v', "GREEK SMALL LETTER NU"),
    ('ι', 'i', "GREEK SMALL LETTER IOTA"),
    ('κ', 'k', "GREEK SMALL LETTER KAPPA"),
    ('ρ', 'p', "GREEK SMALL LETTER RHO"),
    ('υ', 'u', "GREEK SMALL LETTER UPSILON"),
    ('χ', 'x', "GREEK SMALL LETTER CHI"),
    ('α', 'a', "GREEK SMALL LETTER ALPHA"),
    ('γ', 'y', "GREEK SMALL LETTER GAMMA"),
    ('ϲ', 'c', "GREEK LUNATE SIGMA SYMBOL"),
    ('ϳ', 'j', "GREEK LETTER YOT"),
    ('Α', 'A', "GREEK CAPITAL LETTER ALPHA"),
    ('Β', 'B', "GREEK CAPITAL LETTER BETA"),
    ('Ε', 'E', "GREEK CAPITAL LETTER EPSILON"),
    ('Ζ', 'Z', "GREEK CAPITAL LETTER ZETA"),
    ('Η', 'H', "GREEK CAPITAL LETTER ETA"),
    ('Ι', 'I', "GREEK CAPITAL LETTER IOTA"),
    ('Κ', 'K', "GREEK CAPITAL LETTER KAPPA"),
    ('Μ', 'M', "GREEK CAPITAL LETTER MU"),
    ('Ν', 'N', "GREEK CAPITAL LETTER NU"),
    ('Ο', 'O', "GREEK CAPITAL LETTER OMICRON"),
    ('Ρ', 'P', "GREEK CAPITAL LETTER RHO"),
    ('Τ', 'T', "GREEK CAPITAL LETTER TAU"),
    ('Υ', 'Y', "GREEK CAPITAL LETTER UPSILON"),
    ('Χ', 'X', "GREEK CAPITAL LETTER CHI"),
    ('Ϲ', 'C', "GREEK CAPITAL LUNATE SIGMA SYMBOL"),
    // Armenian and Latin look-alikes, and modifier letters that look like a prime
    ('օ', 'o', "ARMENIAN SMALL LETTER OH"),
    ('ս', 'u', "ARMENIAN SMALL LETTER SEH"),
    ('ı', 'i', "LATIN SMALL LETTER DOTLESS I"),
    ('ȷ', 'j', "LATIN SMALL LETTER DOTLESS J"),
    ('ɑ', 'a', "LATIN SMALL LETTER ALPHA"),
    ('ɡ', 'g', "LATIN SMALL LETTER SCRIPT G"),
    ('ℓ', 'l', "SCRIPT SMALL L"),
    ('ℎ', 'h', "PLANCK CONSTANT"),
    ('\u{212a}', 'K', "KELVIN SIGN"),
    ('ʹ', '\'', "MODIFIER LETTER PRIME"),
    ('ʼ', '\'', "MODIFIER LETTER APOSTROPHE"),
    ('ˈ', '\'', "MODIFIER LETTER VERTICAL LINE"),
    ('ˊ', '\'', "MODIFIER LETTER ACUTE ACCENT"),
    ('ˋ', '\'', "MODIFIER LETTER GRAVE ACCENT"),
    ('ʻ', '\'', "MODIFIER LETTER TURNED COMMA"),
    ('ʽ', '\'', "MODIFIER LETTER REVERSED COMMA"),
];

/// Precomposed letters with a macron, which look like the conjugate bar: `ā` is one letter of a
/// name, `a` + U+0304 the conjugate of `a`.
const MACRONS: &[(char, char, &str)] = &[
    ('ā', 'a', "LATIN SMALL LETTER A WITH MACRON"),
    ('ē', 'e', "LATIN SMALL LETTER E WITH MACRON"),
    ('ī', 'i', "LATIN SMALL LETTER I WITH MACRON"),
    ('ō', 'o', "LATIN SMALL LETTER O WITH MACRON"),
    ('ū', 'u', "LATIN SMALL LETTER U WITH MACRON"),
    ('ȳ', 'y', "LATIN SMALL LETTER Y WITH MACRON"),
    ('Ā', 'A', "LATIN CAPITAL LETTER A WITH MACRON"),
    ('Ē', 'E', "LATIN CAPITAL LETTER E WITH MACRON"),
    ('Ī', 'I', "LATIN CAPITAL LETTER I WITH MACRON"),
    ('Ō', 'O', "LATIN CAPITAL LETTER O WITH MACRON"),
    ('Ū', 'U', "LATIN CAPITAL LETTER U WITH MACRON"),
    ('Ȳ', 'Y', "LATIN CAPITAL LETTER Y WITH MACRON"),
    ('ḡ', 'g', "LATIN SMALL LETTER G WITH MACRON"),
    ('Ḡ', 'G', "LATIN CAPITAL LETTER G WITH MACRON"),
];

/// Greek letters that are common math symbols on their own (ν, κ, ρ, χ, α, γ …): they are only
/// suspicious next to Latin letters. Every other look-alike is suspicious anywhere.
fn usual_math_symbol(c: char) -> bool {
    matches!(c, 'ν' | 'ι' | 'κ' | 'ρ' | 'υ' | 'χ' | 'α' | 'γ')
}

/// What `c` looks like and its name, if it is a look-alike of a Latin letter (or of a prime).
/// Also the fullwidth Latin letters (`ｑ`) and the mathematical alphanumerics other than bold
/// (`𝑞`, `𝓆`, `𝗊`…), which look like the plain letter in another font; the bold letters are
/// vectors in this language and stay distinct.
pub(crate) fn lookalike(c: char) -> Option<(char, String)> {
    if let Some((_, latin, name)) = LOOKALIKES.iter().find(|(k, _, _)| *k == c) {
        return Some((*latin, (*name).to_string()));
    }
    let u = c as u32;
    let latin = |i: u32| char::from(if i < 26 { b'A' + i as u8 } else { b'a' + (i - 26) as u8 });
    match u {
        0xFF21..=0xFF3A => Some((latin(u - 0xFF21), "FULLWIDTH LATIN CAPITAL LETTER".to_string())),
        0xFF41..=0xFF5A => Some((latin(u - 0xFF41 + 26), "FULLWIDTH LATIN SMALL LETTER".to_string())),
        // Mathematical alphanumerics after bold: italic, bold italic, script, …, monospace
        // (52 letters per style), some of which are holes filled by letterlike symbols.
        0x1D434..=0x1D6A3 => {
            Some((latin((u - 0x1D400) % 52), "MATHEMATICAL (non-bold) LATIN LETTER".to_string()))
        }
        _ => None,
    }
}

/// The name with every look-alike replaced by the Latin letter (or prime) it looks like:
/// `cоs` with a Cyrillic `о` and `cos` have the same skeleton. Two declared names with one
/// skeleton and different spellings look the same but are two symbols. Bold letters (vectors)
/// are kept, so `q` and `𝐪` keep different skeletons.
///
/// A subscript letter becomes `_` and the letter (`xᵢ` and `x_i` print alike in a paper), and a
/// precomposed macron letter its base letter and U+0304 (`ā` looks like the conjugate `a̅`).
pub fn skeleton(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for c in name.chars() {
        if let Some((_, base)) = SUBSCRIPT_LETTERS.iter().find(|(k, _)| *k == c) {
            out.push('_');
            out.push(*base);
        } else if let Some((_, base, _)) = MACRONS.iter().find(|(k, _, _)| *k == c) {
            out.push(*base);
            out.push('\u{304}');
        } else {
            out.push(lookalike(c).map_or(c, |(latin, _)| latin));
        }
    }
    out
}

/// Subscript letters and the letters they are (Unicode's `<sub>` decompositions).
const SUBSCRIPT_LETTERS: &[(char, char)] = &[
    ('ᵢ', 'i'),
    ('ᵣ', 'r'),
    ('ᵤ', 'u'),
    ('ᵥ', 'v'),
    ('ᵦ', 'β'),
    ('ᵧ', 'γ'),
    ('ᵨ', 'ρ'),
    ('ᵩ', 'φ'),
    ('ᵪ', 'χ'),
    ('ₐ', 'a'),
    ('ₑ', 'e'),
    ('ₒ', 'o'),
    ('ₓ', 'x'),
    ('ₔ', 'ə'),
    ('ₕ', 'h'),
    ('ₖ', 'k'),
    ('ₗ', 'l'),
    ('ₘ', 'm'),
    ('ₙ', 'n'),
    ('ₚ', 'p'),
    ('ₛ', 's'),
    ('ₜ', 't'),
    ('ⱼ', 'j'),
];

/// The warning for a name that holds a look-alike letter: `None` when the name is fine. A Greek
/// letter that is a common math symbol is fine on its own (`ν`, `ρ`); next to Latin letters
/// (`ρx` looks like `px`) it is reported too.
pub(crate) fn confusable(name: &str) -> Option<String> {
    if let Some((c, base, uname)) = name.chars().find_map(|c| MACRONS.iter().find(|(k, _, _)| *k == c)) {
        return Some(format!(
            "`{name}` contains U+{:04X} {uname} (`{c}`), one letter of a name, which looks like the \
             conjugate `{base}\u{304}`; for the conjugate write `{base}` and then U+0304 or U+0305, or \
             `conj({base})`",
            *c as u32
        ));
    }
    let has_latin = name.chars().any(|c| c.is_ascii_alphabetic());
    let (c, (latin, uname)) = name
        .chars()
        .filter_map(|c| lookalike(c).map(|l| (c, l)))
        .find(|(c, _)| has_latin || !usual_math_symbol(*c))?;
    let looks = if latin == '\'' { "the prime `'`".to_string() } else { format!("Latin `{latin}`") };
    Some(format!(
        "`{name}` contains U+{:04X} {uname} (`{c}`), which looks like {looks}: `{name}` and `{}` are different names",
        c as u32,
        skeleton(name)
    ))
}

pub(crate) fn is_letter(c: char) -> bool {
    // `ᵀ` is a modifier letter (so `is_alphabetic`), but here it is the transpose postfix.
    // Bold Latin letters and the operator blocks the language uses are answered before the Unicode
    // table, which the lexer would otherwise search for every `−`, `×`, `∘`, `•` and `⟨`
    // (`is_letter_agrees_with_unicode` checks every char).
    // (`char::is_alphabetic` answers ASCII itself without the table.)
    match c as u32 {
        0x1D400..=0x1D433 => true, // bold Latin letters (bold Greek has ∇ and ∂ among them)
        0xB2 | 0xB3 | 0xB7 | 0xD7 | 0x2010..=0x2027 | 0x2200..=0x22FF | 0x27E8..=0x27E9 => false,
        _ => c.is_alphabetic() && c != 'ᵀ',
    }
}

/// Mathematical Bold letters (Latin and Greek), which name vectors.
pub(crate) fn is_bold(c: char) -> bool {
    matches!(c as u32, 0x1D400..=0x1D433 | 0x1D6A8..=0x1D6E1)
}

pub(crate) fn is_prime(c: char) -> bool {
    c == '\'' || c == '′'
}

pub(crate) fn subscript_digit(c: char) -> Option<char> {
    ('₀'..='₉').contains(&c).then(|| char::from(b'0' + (c as u32 - '₀' as u32) as u8))
}

/// The plain letter a subscript letter stands for (`ₓ` is `x`), as in Solà's `qₓ`.
pub(crate) fn subscript_letter(c: char) -> Option<char> {
    Some(match c {
        'ₐ' => 'a',
        'ₑ' => 'e',
        'ₒ' => 'o',
        'ₓ' => 'x',
        'ₕ' => 'h',
        'ₖ' => 'k',
        'ₗ' => 'l',
        'ₘ' => 'm',
        'ₙ' => 'n',
        'ₚ' => 'p',
        'ₛ' => 's',
        'ₜ' => 't',
        'ᵢ' => 'i',
        'ᵣ' => 'r',
        'ᵤ' => 'u',
        'ᵥ' => 'v',
        'ⱼ' => 'j',
        'ᵦ' => 'β',
        'ᵧ' => 'γ',
        'ᵨ' => 'ρ',
        'ᵩ' => 'φ',
        'ᵪ' => 'χ',
        _ => return None,
    })
}

/// A vulgar fraction character as numerator and denominator (`½` is 1/2).
pub(crate) fn vulgar_fraction(c: char) -> Option<(u8, u8)> {
    Some(match c {
        '½' => (1, 2),
        '⅓' => (1, 3),
        '⅔' => (2, 3),
        '¼' => (1, 4),
        '¾' => (3, 4),
        '⅕' => (1, 5),
        '⅖' => (2, 5),
        '⅗' => (3, 5),
        '⅘' => (4, 5),
        '⅙' => (1, 6),
        '⅚' => (5, 6),
        '⅐' => (1, 7),
        '⅛' => (1, 8),
        '⅜' => (3, 8),
        '⅝' => (5, 8),
        '⅞' => (7, 8),
        '⅑' => (1, 9),
        '⅒' => (1, 10),
        _ => return None,
    })
}

pub(crate) fn superscript_digit(c: char) -> Option<u8> {
    Some(match c {
        '⁰' => 0,
        '¹' => 1,
        '²' => 2,
        '³' => 3,
        '⁴'..='⁹' => (c as u32 - '⁴' as u32) as u8 + 4,
        _ => return None,
    })
}

/// Mathematical Bold for an ASCII letter (`**q**` spells `𝐪`).
pub(crate) fn bold(c: char) -> char {
    let code = if c.is_ascii_lowercase() {
        0x1D41A + (c as u32 - 'a' as u32)
    } else {
        0x1D400 + (c as u32 - 'A' as u32)
    };
    char::from_u32(code).unwrap_or(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_named_character_is_forbidden() {
        for (c, _) in NAMED {
            assert!(forbidden(*c), "U+{:04X}", *c as u32);
        }
        assert!(!forbidden('\t') && !forbidden('\n') && !forbidden(' ') && !forbidden('a'));
    }

    #[test]
    fn superscript_letters() {
        for c in ['ⁿ', 'ⁱ', 'ᵃ', 'ʰ', 'ˣ', 'ᴬ', 'ª', 'ᶻ'] {
            assert!(superscript_letter(c), "{c}");
        }
        for c in ['ᵀ', 'n', 'ᵢ', 'ₙ', '²', 'θ'] {
            assert!(!superscript_letter(c), "{c}");
        }
    }

    #[test]
    fn skeletons() {
        assert_eq!(skeleton("cоs"), "cos");
        assert_eq!(skeleton("xʹ"), "x'");
        assert_eq!(skeleton("𝑞0"), "q0");
        assert_eq!(skeleton("ｑ"), "q");
        assert_eq!(skeleton("𝐪"), "𝐪");
        assert_eq!(skeleton("θ"), "θ");
        assert_eq!(skeleton("xᵢ"), "x_i");
        assert_eq!(skeleton("ā"), "a\u{304}");
    }

    #[test]
    fn confusables() {
        assert!(
            confusable("cоs")
                .unwrap()
                .contains("U+043E CYRILLIC SMALL LETTER O (`о`), which looks like Latin `o`")
        );
        assert!(confusable("ο").is_some());
        assert!(confusable("ρx").is_some());
        for fine in ["θ", "ω", "φ", "α", "ν", "ρ", "x", "q0", "𝐪", "θx"] {
            assert_eq!(confusable(fine), None, "{fine}");
        }
    }
}
