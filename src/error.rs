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
    /// The adapter refused to create a device.
    #[error("no GPU device: {0}")]
    NoDevice(#[from] wgpu::RequestDeviceError),
    /// The GPU device was lost (driver reset, `destroy`, …): every later call fails.
    #[error("the GPU device was lost; create a new renderer")]
    DeviceLost,
    /// The device ran out of memory.
    #[error("out of GPU memory: {0}")]
    OutOfMemory(wgpu::Error),
    /// The textures of a scene would pass the renderer's texture budget (nothing was allocated).
    #[error(
        "out of GPU memory: the textures need {needed_kib} KiB more (largest: {largest}), {used_kib} KiB of the {budget_kib} KiB budget are in use"
    )]
    TextureBudget {
        /// What the new textures need, KiB.
        needed_kib: u64,
        /// The largest of them.
        largest: String,
        /// What is resident already, KiB.
        used_kib: u64,
        /// The budget, KiB.
        budget_kib: u64,
    },
    /// The shadow maps would pass their memory budget.
    #[error(
        "shadow maps would need {mib} MiB ({layers} views of {side}²), more than the {budget_mib} MiB budget: lower shadow_resolution or shadow fewer lights"
    )]
    ShadowBudget {
        /// What the maps would need, MiB.
        mib: u64,
        /// Shadow views.
        layers: u32,
        /// The largest view's side, texels.
        side: u32,
        /// The budget, MiB.
        budget_mib: u64,
    },
    /// A frame or shadow map larger than the adapter's textures.
    #[error("{what} exceeds this adapter's largest texture side of {limit}")]
    TextureSide {
        /// What asked for it (`output 9000x10`, `a shadow_resolution of 16384`).
        what: String,
        /// The adapter's largest texture side.
        limit: u32,
    },
    /// A storage buffer the frame needs passes the adapter's storage binding.
    #[error(
        "{what} need {} KiB of storage arrays, more than this device's storage binding of {} KiB \
         (max_storage_buffer_binding_size): use fewer lights",
        bytes.div_ceil(1024),
        limit / 1024
    )]
    StorageLimit {
        /// What needed the buffer.
        what: String,
        /// Its size, in bytes.
        bytes: u64,
        /// The adapter's limit, in bytes.
        limit: u64,
    },
    /// A fragment would loop more often than the driver lets a shader invocation loop
    /// ([`crate::plan::Capabilities::loop_limit`]).
    #[error(
        "a fragment of this frame loops up to {iterations} times ({what}), more than the {limit} loop iterations \
         this driver runs a shader invocation (llvmpipe ends its loops there): give the lights a range or use \
         fewer of them"
    )]
    LoopLimit {
        /// What the loops go over (`70000 lights`).
        what: String,
        /// The iterations the frame's fragment shader may run, at most.
        iterations: u64,
        /// The driver's limit.
        limit: u64,
    },
    /// A request the adapter lacks a feature for.
    #[error("{what} needs an adapter with {feature}")]
    MissingFeature {
        /// What was asked (`f16 shading`).
        what: &'static str,
        /// The wgpu feature (`shader-f16`).
        feature: &'static str,
    },
    /// The device refused a request: wgpu's validation (a bug in shade where it happens).
    #[error("GPU error: {0}")]
    Device(wgpu::Error),
    /// A WGSL module that naga refuses: the module and naga's report.
    #[error("shader {module} does not validate: {message}")]
    Shader {
        /// The module (`forward`, `present`, …).
        module: String,
        /// naga's report, with the source lines it points at.
        message: String,
    },
    /// A readback of the frame failed (wgpu's mapping error).
    #[error("readback failed: {0}")]
    Readback(Box<dyn std::error::Error + Send + Sync>),
    /// A window or display that cannot be had.
    #[error("{what}: {message}")]
    Window {
        /// What failed (`cannot open a window`, `no surface for the window`).
        what: &'static str,
        /// Why, from winit or wgpu, with the remedy.
        message: String,
    },
    /// A system file shade needs that is not installed.
    #[error("{what}: {install}")]
    Missing {
        /// What is missing.
        what: &'static str,
        /// How to install it.
        install: &'static str,
    },
    /// A scene that cannot be written as TOML: the field and why.
    #[error("{field} {reason}; it cannot be saved as TOML")]
    NotSavable {
        /// The field (`objects[2]`, `materials.wood.base_color`).
        field: String,
        /// What it holds (`is the glTF mesh Duck`).
        reason: String,
    },
    /// The TOML serialiser refused the scene.
    #[error("the scene cannot be written: {0}")]
    Serialize(#[from] toml::ser::Error),
    /// Two images of different sizes given to compare.
    #[error("{} is {}x{} but {} is {}x{}", actual.0.display(), actual.1, actual.2, expected.0.display(), expected.1, expected.2)]
    SizeMismatch {
        /// The image under test and its size.
        actual: (PathBuf, u32, u32),
        /// The reference and its size.
        expected: (PathBuf, u32, u32),
    },
    /// Frames of a batch that failed (each was reported as it failed).
    #[error("{failed} of {total} frames failed")]
    BatchFailed {
        /// Frames that failed.
        failed: usize,
        /// Frames in the batch.
        total: usize,
    },
    /// A command-line argument not of the form it must have.
    #[error("{argument}: expected {expected}")]
    Usage {
        /// The argument as given (`--shard 4/4`).
        argument: String,
        /// The form it must have.
        expected: &'static str,
    },
    /// Options that do not go together, or do not apply here.
    #[error("{0}")]
    Conflict(&'static str),
    /// A broken invariant of shade's own (a bug: please report it).
    #[error("internal error: {0}")]
    Internal(&'static str),
}

/// What kind of failure an error is, for the command line's exit status.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// The input: a scene, a file, a value out of range or too large for the device (exit 1).
    Input,
    /// The command line: syntax or options that do not combine (exit 2).
    Usage,
    /// The device or its environment: no adapter, device lost, out of memory, GPU or shader
    /// failures, no window (exit 3).
    Device,
}

impl Error {
    /// What kind of failure this is.
    pub fn kind(&self) -> Kind {
        use Error::*;
        match self {
            InvalidScene { .. } | InvalidFile { .. } | Parse { .. } | Io { .. } | Image { .. } | Gltf { .. } => {
                Kind::Input
            }
            TextureSide { .. } | TextureBudget { .. } | ShadowBudget { .. } | StorageLimit { .. } => Kind::Input,
            LoopLimit { .. } => Kind::Input,
            NotSavable { .. } => Kind::Input,
            SizeMismatch { .. } | BatchFailed { .. } => Kind::Input,
            Usage { .. } | Conflict(_) => Kind::Usage,
            NoAdapter | NoDevice(_) | DeviceLost | OutOfMemory(_) | MissingFeature { .. } | Device(_) => Kind::Device,
            Shader { .. } | Readback(_) | Window { .. } | Missing { .. } | Serialize(_) | Internal(_) => Kind::Device,
        }
    }

    /// The command line's exit status for this error: 1 input, 2 usage, 3 device.
    pub fn exit_code(&self) -> u8 {
        match self.kind() {
            Kind::Input => 1,
            Kind::Usage => 2,
            Kind::Device => 3,
        }
    }
}

fn list_errors(file: &str, errors: &[FieldError]) -> String {
    let lines: Vec<String> = errors.iter().map(|e| format!("{file}: {e}")).collect();
    lines.join("\n")
}

/// `Result` with shade's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
