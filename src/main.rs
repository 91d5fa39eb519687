//! The `persys-plan` binary. The command line lives here, outside the
//! library, so the library's API and build never include clap or indicatif.

#![forbid(unsafe_code)]
// As in the library: no unwrap/expect outside tests; input errors are values.
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

mod cli;

// Large windows allocate hundreds of MB of fresh arrays; mimalloc backs
// them with huge pages where the kernel allows (Cargo.toml).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    cli::run()
}
