//! Prints the fingerprint of the app's run of an environment (`sinar_gui::fingerprint`):
//! `fingerprint ENVIRONMENT.toml ITERATIONS`. The browser test compares it with the page's.

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [environment, iterations] = args.as_slice() else {
        return Err("usage: fingerprint ENVIRONMENT.toml ITERATIONS".into());
    };
    let iterations = iterations
        .parse()
        .map_err(|e| format!("{iterations}: not a number of iterations: {e}"))?;
    println!(
        "{}",
        sinar_gui::fingerprint::of_run(environment.as_ref(), iterations)?
    );
    Ok(())
}
