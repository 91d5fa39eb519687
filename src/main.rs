//! The `persys-plan` binary. The command line lives here, outside the
//! library, so the library's API and build never include clap or indicatif.

mod cli;

fn main() -> std::process::ExitCode {
    cli::run()
}
