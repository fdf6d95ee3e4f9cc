//! Errors and warnings of the loader, each with the file, line and column it is about.

use std::fmt;
use std::path::PathBuf;
use std::sync::Arc;

/// A place in a scene file: `file:line:column` (1-based, columns in characters).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// The file (or the name given to [`crate::load_str`]).
    pub file: Arc<PathBuf>,
    /// Line, from 1.
    pub line: u32,
    /// Column, from 1.
    pub column: u32,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file.display(), self.line, self.column)
    }
}

/// Formats "did you mean" suggestions: ` (did you mean 'a' or 'b'?)`, or nothing.
fn did_you_mean(s: &[String]) -> String {
    match s {
        [] => String::new(),
        [a] => format!(" (did you mean '{a}'?)"),
        [a, b] => format!(" (did you mean '{a}' or '{b}'?)"),
        [a, b, c, ..] => format!(" (did you mean '{a}', '{b}' or '{c}'?)"),
    }
}

fn list(names: &[String]) -> String {
    if names.is_empty() {
        "none".to_string()
    } else {
        names.join(", ")
    }
}

/// Everything that can make a scene file unusable. Every variant carries the [`Location`] it is about
/// and its message says what was found and what is accepted.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file is not well-formed XML.
    #[error("{location}: malformed XML: {message}")]
    Xml {
        /// Where the parser stopped.
        location: Location,
        /// The parser's explanation.
        message: String,
    },
    /// A scene file or an asset (mesh, texture, included file) could not be read.
    #[error("{location}: cannot read {what} '{}': {message}", path.display())]
    File {
        /// The element that names the file.
        location: Location,
        /// What kind of file: "scene file", "mesh", "texture", ...
        what: String,
        /// The path as resolved.
        path: PathBuf,
        /// Why it could not be read.
        message: String,
    },
    /// An element, plugin type or named value that is not part of the format at all.
    #[error("{location}: unknown {what}: '{found}'{}; accepted: {}", did_you_mean(.suggestions), list(.accepted))]
    Unknown {
        /// The element.
        location: Location,
        /// What kind of name: "shape type", "element", "parameter of bsdf 'diffuse'", ...
        what: String,
        /// The name found.
        found: String,
        /// The nearest accepted names (by edit distance).
        suggestions: Vec<String>,
        /// Every accepted name.
        accepted: Vec<String>,
    },
    /// A Mitsuba 3 feature that snell does not support yet (a plugin such as `roughdielectric`, a
    /// medium, or a parameter value).
    #[error("{location}: {what} is not supported yet by snell{}", .hint.as_ref().map(|h| format!(" ({h})")).unwrap_or_default())]
    Unsupported {
        /// The element.
        location: Location,
        /// What is not supported, e.g. "bsdf type 'roughdielectric' (a Mitsuba 3 plugin)".
        what: String,
        /// What to use instead, if anything.
        hint: Option<String>,
    },
    /// A value that cannot be used: not a number, out of range, of the wrong type, ...
    #[error("{location}: {what}: found {found}, expected {expected}")]
    BadValue {
        /// The element or attribute.
        location: Location,
        /// The parameter.
        what: String,
        /// What was given.
        found: String,
        /// What is accepted.
        expected: String,
    },
    /// The document's structure is wrong: a missing attribute, a duplicate id, a reference to no
    /// object, an element where it cannot be, ...
    #[error("{location}: {message}")]
    Structure {
        /// The element.
        location: Location,
        /// What is wrong and what is expected.
        message: String,
    },
    /// The scene would need more memory than the process may use (estimated before loading its
    /// meshes and textures; see `memory.rs`).
    #[error("{location}: {message}")]
    Memory {
        /// The scene file.
        location: Location,
        /// What it needs, its largest part, the limit and where the limit comes from.
        message: String,
    },
    /// The renderer rejected a part of the scene built from this element.
    #[error("{location}: {source}")]
    Render {
        /// The element the part was built from.
        location: Location,
        /// The renderer's reason.
        source: snell_render::RenderError,
    },
}

impl SceneError {
    /// Where the error is.
    pub fn location(&self) -> &Location {
        match self {
            SceneError::Xml { location, .. }
            | SceneError::File { location, .. }
            | SceneError::Unknown { location, .. }
            | SceneError::Unsupported { location, .. }
            | SceneError::BadValue { location, .. }
            | SceneError::Memory { location, .. }
            | SceneError::Structure { location, .. }
            | SceneError::Render { location, .. } => location,
        }
    }
}

/// Something in the file that snell accepts but does not honour (a harmless parameter such as a film's
/// `pixel_format`), or that is suspicious (an unused `-D` value).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// Where.
    pub location: Location,
    /// What was ignored and why it is harmless.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.location, self.message)
    }
}

/// The nearest names to `found` among `accepted`, by (case-insensitive) edit distance: at most three,
/// and only those close enough to be plausible typos.
pub(crate) fn suggest<'a>(found: &str, accepted: impl IntoIterator<Item = &'a str>) -> Vec<String> {
    let f = found.to_ascii_lowercase();
    let mut scored: Vec<(usize, &str)> = accepted
        .into_iter()
        .map(|a| {
            let al = a.to_ascii_lowercase();
            let d = strsim::levenshtein(&f, &al).min(strsim::levenshtein(
                &f.replace('_', ""),
                &al.replace('_', ""),
            ));
            (d, a)
        })
        .filter(|&(d, a)| d <= (found.chars().count().max(a.chars().count()) / 2).max(1))
        .collect();
    scored.sort();
    scored.dedup_by(|a, b| a.1 == b.1);
    scored
        .into_iter()
        .take(3)
        .map(|(_, a)| a.to_string())
        .collect()
}
