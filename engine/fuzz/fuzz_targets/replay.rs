//! Parse + check on arbitrary text with tight limits: no panic, no hang, no runaway memory, and
//! the reports render.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(src) = std::str::from_utf8(data) {
        versor_engine::fuzzing::replay_target(src);
    }
});
