//! The two-axle wagon on the generic command line of `kane::cli`: what a user's crate
//! gets for its own model in one line. `cargo run --release -p models --bin wagon --
//! critical-speed --hi 60`, `-- --set l=3 modes --speed 20`, `-- sweep k_y=1e4:1e5:10`.

fn main() -> std::process::ExitCode {
    kane::cli::run(models::Wagon::freight())
}
