//! Parses and checks arbitrary bytes; any panic is a bug. Every error must
//! render.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Err(errors) = eom_lang::load("fuzz.eom", data) {
        assert!(!errors.is_empty());
        for error in errors.items() {
            assert!(error.line >= 1 && error.column >= 1);
            let _ = error.one_line();
            let _ = error.render();
        }
    }
});
