//! The `hfriq` command line: clap commands over the library.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
