//! Parses a model file and prints its syntax tree or its errors.
fn main() {
    let path = std::env::args().nth(1).expect("usage: parse_file MODEL");
    let bytes = std::fs::read(&path).expect("readable file");
    match eom_lang::parse_named(&path, &bytes) {
        Ok(tree) => println!("{:#?}", tree.statements),
        Err(errors) => eprintln!("{}", errors.render()),
    }
}
