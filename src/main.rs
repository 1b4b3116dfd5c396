use clap::Parser;

fn main() -> std::process::ExitCode {
    hydrofit::cli::run(hydrofit::cli::Cli::parse())
}
