//! Times parse and check of a model file (a development aid).
fn main() {
    let path = std::env::args().nth(1).expect("usage: timing MODEL");
    let bytes = std::fs::read(&path).expect("readable file");
    let started = std::time::Instant::now();
    let tree = eom_lang::parse_named(&path, &bytes);
    println!("parse: {:?}", started.elapsed());
    if let Ok(tree) = tree {
        let started = std::time::Instant::now();
        let model = eom_lang::check(&tree);
        println!(
            "check: {:?} ({})",
            started.elapsed(),
            if model.is_ok() { "ok" } else { "errors" }
        );
    }
}
