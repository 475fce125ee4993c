//! The parser on arbitrary text: no panic, no hang, spans inside the text.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else { return };
    let (_, diags) = versor_engine::syntax::parse(src, &versor_engine::Limits::default());
    for d in &diags {
        assert!(d.span.end as usize <= src.len() && src.is_char_boundary(d.span.start as usize));
    }
});
