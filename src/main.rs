use clap::Parser;

fn main() {
    let cli = refocus_hdl::cli::Cli::parse();
    if let Err(e) = refocus_hdl::cli::run(cli) {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}
