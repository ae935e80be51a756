fn main() -> std::process::ExitCode {
    hfriq::cli::main()
}
