//! Errors a user can cause. Every one maps to exit code 2 in the command line.

use thiserror::Error;

#[derive(Debug, Error)]
pub enum Error {
    /// A parameter outside its documented range (`m`, `F`, lens counts, ...).
    #[error("{0}")]
    Usage(String),
    /// Input data that cannot be used (image size, format, scene file ...).
    #[error("{0}")]
    Input(String),
    /// A configuration that does not fit the target FPGA; the message has the numbers.
    #[error("{0}")]
    DoesNotFit(String),
    /// An external tool (yosys, verilator, iverilog) failed.
    #[error("{0}")]
    Tool(String),
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
}

impl Error {
    pub fn usage(s: impl Into<String>) -> Self {
        Error::Usage(s.into())
    }
    pub fn input(s: impl Into<String>) -> Self {
        Error::Input(s.into())
    }
    pub fn io(path: impl AsRef<std::path::Path>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.as_ref().display().to_string(),
            source,
        }
    }
    /// Exit code for the command line: 2 for usage and input errors, 1 otherwise.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Usage(_) | Error::Input(_) | Error::DoesNotFit(_) => 2,
            Error::Io { .. } => 2,
            Error::Tool(_) => 1,
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;
