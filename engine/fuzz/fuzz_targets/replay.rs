//! Parse + check on arbitrary text with tight limits: no panic, no hang, no runaway memory, and
//! the reports render.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else { return };
    let limits = versor_engine::Limits {
        max_terms: 20_000,
        max_degree: 24,
        max_groebner_steps: 20_000,
        max_exponent: 12,
        ..versor_engine::Limits::default()
    };
    let r = versor_engine::replay("fuzz.versor", src, &limits);
    let _ = versor_engine::report::text::render(&r, true);
    let _ = versor_engine::report::json::render(&r);
});
