//! Generates the heavy top's solver from the model file; cargo reruns this
//! when the model changes.

fn main() {
    eom_sim::build::generate("../../models/heavy_top.eom");
}
