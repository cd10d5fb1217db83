//! The `twistcar` binary: all wiring lives in `twistcar-cli`.

fn main() -> std::process::ExitCode {
    twistcar_cli::main()
}
