//! Prints the fingerprint of the app's run of an environment (`sinar_gui::fingerprint`) and which
//! elementary functions computed it (`platform` or `portable`, `sinar_world::math`):
//! `fingerprint ENVIRONMENT.toml ITERATIONS`. The browser test compares it with the page's, with
//! the example built as the page computes (`--features portable-math`).

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [environment, iterations] = args.as_slice() else {
        return Err("usage: fingerprint ENVIRONMENT.toml ITERATIONS".into());
    };
    let iterations = iterations
        .parse()
        .map_err(|e| format!("{iterations}: not a number of iterations: {e}"))?;
    println!(
        "{} {}",
        sinar_gui::fingerprint::of_run(environment.as_ref(), iterations)?,
        sinar_world::math::IMPLEMENTATION
    );
    Ok(())
}
