//! One reviewed snapshot per model in `models/`: the whole text
//! derivation, as `eom derive MODEL` prints it. The snapshots are in the
//! workspace's `snapshots/` directory.

use eom_tests::derive_file;

#[test]
fn the_text_derivation_of_every_model() {
    insta::with_settings!({
        snapshot_path => "../snapshots",
        prepend_module_to_snapshot => false,
        omit_expression => true,
    }, {
        insta::glob!("../models", "*.eom", |path| {
            insta::assert_snapshot!("text_derivation", eom_emit::text_document(&derive_file(path), None));
        });
    });
}
