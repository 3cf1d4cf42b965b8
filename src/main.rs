use clap::error::ErrorKind;
use clap::{CommandFactory, Parser};

/// One line for every usage error (clap's own run to several), exit code 2;
/// help and version go to stdout with exit code 0.
fn parse_or_exit() -> refocus_hdl::cli::Cli {
    let e = match refocus_hdl::cli::Cli::try_parse() {
        Ok(c) => return c,
        Err(e) => e,
    };
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            let text = e.render().to_string();
            match refocus_hdl::output::out(&text) {
                Ok(()) => std::process::exit(0),
                Err(w) => {
                    eprintln!("error: {w}");
                    std::process::exit(2)
                }
            }
        }
        _ => {
            eprintln!("error: {}", clap_one_line(&e.render().to_string()));
            std::process::exit(2)
        }
    }
}

/// `error: unexpected argument '--x' found; see 'refocus-hdl refocus --help'`.
fn clap_one_line(text: &str) -> String {
    let first = text
        .lines()
        .find(|l| l.starts_with("error: "))
        .map(|l| l.trim_start_matches("error: ").trim().to_string())
        .unwrap_or_else(|| {
            "no subcommand given (refocus, render, generate, clocks, tradeoff, simulate)".into()
        });
    // The subcommand's own help when one was named.
    let sub = std::env::args().nth(1).filter(|a| {
        refocus_hdl::cli::Cli::command()
            .get_subcommands()
            .any(|c| c.get_name() == a)
    });
    match sub {
        Some(s) => format!("{first}; see 'refocus-hdl {s} --help'"),
        None => format!("{first}; see 'refocus-hdl --help'"),
    }
}

fn main() {
    let cli = parse_or_exit();
    if let Err(e) = refocus_hdl::cli::run(cli) {
        let msg = e.to_string();
        // Bad input is one line; a tool's failure keeps its log for diagnosis.
        let msg = if e.exit_code() == 2 {
            msg.lines().map(str::trim).collect::<Vec<_>>().join("; ")
        } else {
            msg
        };
        eprintln!("error: {msg}");
        std::process::exit(e.exit_code());
    }
}
