//! The `twistcar` binary: all wiring lives in `twistcar-cli`.
//!
//! Its one choice of its own is the allocator: mimalloc instead of the system's, because the
//! exact algebra allocates and frees a big integer per coefficient of every intermediate
//! polynomial (malloc and free were an eighth of the full torque series' samples at order 5;
//! the binary takes about 10 % less time there with mimalloc, docs/performance-history.md). Libraries
//! leave the allocator to the program that links them.

#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    twistcar_cli::main()
}
