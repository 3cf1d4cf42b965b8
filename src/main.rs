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
            // the list from clap, so a new command is named without an edit here
            let names: Vec<String> = refocus_hdl::cli::Cli::command()
                .get_subcommands()
                .filter(|c| !c.is_hide_set())
                .map(|c| c.get_name().to_string())
                .collect();
            format!("no subcommand given ({})", names.join(", "))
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

/// Safety net for a `println!` that bypasses `output::out` (e.g. in a new
/// command): its panic on a closed pipe becomes a quiet exit 0, on any other
/// stdout error a one-line exit 2. Every other panic keeps the default report.
fn install_stdout_panic_net() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let p = info.payload();
        let msg = p
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| p.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if let Some(why) = msg.strip_prefix("failed printing to stdout: ") {
            if why.contains("Broken pipe") {
                std::process::exit(0);
            }
            eprintln!("error: stdout: {why}");
            std::process::exit(2);
        }
        default(info);
    }));
}

fn main() {
    install_stdout_panic_net();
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
