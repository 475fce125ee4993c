//! The parser on arbitrary text: no panic, no hang, spans inside the text.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(src) = std::str::from_utf8(data) {
        versor_engine::fuzzing::parse_target(src);
    }
});
