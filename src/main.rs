//! The `persys-plan` binary: everything lives in the library's `cli` module.

fn main() -> std::process::ExitCode {
    persys_plan::cli::run()
}
