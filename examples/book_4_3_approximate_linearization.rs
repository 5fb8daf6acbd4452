//! Runs the book scenario `book-4.3-approximate-linearization` on the nonlinear AUV kinematics and prints its errors.
//!
//! `cargo run --release --example book_4_3_approximate_linearization`

use auv_core::scenario::Scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/scenarios/book-4.3-approximate-linearization.toml"
    );
    let text = std::fs::read_to_string(path)?;
    let scenario = Scenario::from_toml_str(&text).map_err(|e| e.in_file(path))?;
    println!("{}: {}\n", scenario.name(), scenario.spec().description);
    let run = scenario.run().map_err(|failed| failed.error)?;
    print!("{}", run.error_table(&[0.0, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0]));
    Ok(())
}
