//! The library's error type.

use std::fmt;
use std::path::PathBuf;

/// One thing wrong with a scene: the field (e.g. `lights[2].cutoff`) and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FieldError {
    /// Dotted path of the offending field, as written in the scene file.
    pub field: String,
    /// What is wrong with it.
    pub message: String,
}

impl FieldError {
    /// A field error from a path and a message.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self { field: field.into(), message: message.into() }
    }
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.field.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.field, self.message)
        }
    }
}

/// Everything that can go wrong in shade.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scene that parsed but is not valid; every problem found is listed.
    #[error("{}", list_errors(file, errors))]
    InvalidScene {
        /// The scene file (or `<name>` for scenes built in code).
        file: String,
        /// Every problem found, in file order.
        errors: Vec<FieldError>,
    },
    /// A settings file (a cost model) that parsed but holds values out of range; every problem
    /// found is listed.
    #[error("{}", list_errors(file, errors))]
    InvalidFile {
        /// The file.
        file: String,
        /// Every problem found, in file order.
        errors: Vec<FieldError>,
    },
    /// A scene file that is not valid TOML or has a value of the wrong type.
    #[error("{file}:{line}:{column}: {message}")]
    Parse {
        /// The scene file.
        file: String,
        /// 1-based line of the problem.
        line: usize,
        /// 1-based column of the problem.
        column: usize,
        /// What is wrong, naming the field where known.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// An image could not be encoded or decoded.
    #[error("{}: {message}", path.display())]
    Image {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// A glTF file that cannot be imported.
    #[error("{}: {message}", path.display())]
    Gltf {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// No GPU adapter could be found.
    #[error(
        "no GPU adapter found (Vulkan): install a Vulkan driver, e.g. `apt-get install mesa-vulkan-drivers` for the CPU driver lavapipe"
    )]
    NoAdapter,
    /// The GPU refused a request or failed.
    #[error("GPU error: {0}")]
    Gpu(String),
    /// A request that the renderer cannot honour (e.g. a size beyond the adapter's limits).
    #[error("{0}")]
    Unsupported(String),
}

fn list_errors(file: &str, errors: &[FieldError]) -> String {
    let lines: Vec<String> = errors.iter().map(|e| format!("{file}: {e}")).collect();
    lines.join("\n")
}

/// `Result` with shade's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
