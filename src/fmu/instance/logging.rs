//! The status of a call and the messages that explain it: [`Status`] (the codes both FMI versions
//! share) and its escalation rule, the log categories (`variables::LOG_CATEGORIES`) and the host's
//! logger, messages formatted on the stack ([`MsgBuf`]: logging never allocates), and the
//! debug-logging switches (fmi2SetDebugLogging, fmi3SetDebugLogging). Which message a refused value
//! gets is the bad-input rules' (README, section "The FMU"; docs/limits.md).

use std::ffi::{c_char, CStr};
use std::fmt::{self, Write};

use super::{Core, Face};

/// Index of a log category in `variables::LOG_CATEGORIES`.
pub const CAT_ERROR: usize = 0;
pub const CAT_WARNING: usize = 1;
pub const CAT_EVENTS: usize = 2;
/// The categories as C strings, in the same order.
pub const CATEGORY_CSTR: [&[u8]; 3] = [b"logStatusError\0", b"logStatusWarning\0", b"logEvents\0"];

/// The status of a call, as both FMI versions define it (same codes 0..4), best to worst.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// The one escalation rule: of two statuses the worse one wins.
pub fn worst(a: Status, b: Status) -> Status {
    a.max(b)
}

/// How a face hands a message to its host.
pub trait Logger {
    /// Calls the host's logger (if any) with the text, under log category `cat`.
    fn emit(&self, status: Status, cat: usize, args: fmt::Arguments);
}

/// A message formatted on the stack (truncated at 1023 bytes), so that logging never allocates.
pub struct MsgBuf {
    buf: [u8; 1024],
    len: usize,
}

impl MsgBuf {
    pub fn new() -> Self {
        Self {
            buf: [0; 1024],
            len: 0,
        }
    }
    /// The text as a NUL-terminated C string.
    pub fn as_ptr(&mut self) -> *const c_char {
        let n = self.len.min(self.buf.len() - 1);
        self.buf[n] = 0;
        self.buf.as_ptr() as *const c_char
    }
    pub fn as_str(&self) -> &str {
        std::str::from_utf8(&self.buf[..self.len]).unwrap_or("")
    }
}

impl Default for MsgBuf {
    fn default() -> Self {
        Self::new()
    }
}

impl Write for MsgBuf {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        for &b in s.as_bytes() {
            if self.len >= self.buf.len() - 1 {
                break;
            }
            // An interior NUL would cut the C string short.
            self.buf[self.len] = if b == 0 { b'?' } else { b };
            self.len += 1;
        }
        Ok(())
    }
}

impl<F: Face> Core<F> {
    fn enabled(&self, cat: usize) -> bool {
        self.logging_on && self.categories[cat]
    }

    /// Logs through the host. Errors and fatal errors always (under the first of `cats`); warnings
    /// (status Warning or Discard) listed under `logStatusWarning`, when the face logs them always,
    /// under the first of `cats` the host enabled, else `logStatusWarning`, so that a user sees them
    /// whatever the debug setting; other messages when debug logging is on for one of `cats`.
    pub fn log(&self, status: Status, cats: &[usize], args: fmt::Arguments) {
        let always = status >= Status::Error;
        let warning =
            F::WARNINGS_ALWAYS && status >= Status::Warning && cats.contains(&CAT_WARNING);
        let enabled = cats.iter().find(|c| self.enabled(**c));
        let cat = if always {
            cats.first()
        } else if warning {
            enabled.or(Some(&CAT_WARNING))
        } else {
            enabled
        };
        if let Some(&cat) = cat {
            self.logger.emit(status, cat, args);
        }
    }

    /// Logs an error and returns Error.
    pub fn error(&self, args: fmt::Arguments) -> Status {
        self.log(Status::Error, &[CAT_ERROR], args);
        Status::Error
    }

    /// Logs an error and returns Error for a value reference refused before anything changed: an
    /// unknown one, one of another type, or a variable not settable now (an output, a calculated
    /// parameter, `time`, an event indicator, a fixed parameter after initialization). Unlike
    /// [`Core::error`] the face then leaves the instance in its state (README, FMU section):
    /// the model is exactly as before the call, so nothing needs restoring.
    pub fn refuse(&self, args: fmt::Arguments) -> Status {
        self.refused_only.set(true);
        self.error(args)
    }

    /// Error: a pointer argument is NULL.
    pub fn null_arg(&self, fname: &str, arg: &str) -> Status {
        self.error(format_args!(
            "{fname}: {arg} = NULL is invalid: must point to the values"
        ))
    }

    /// The index of a log category name, or an error naming it.
    pub fn category_index(&self, name: &[u8]) -> Result<usize, Status> {
        match super::variables::LOG_CATEGORIES.iter().position(|(n, _)| n.as_bytes() == name) {
            Some(i) => Ok(i),
            None => Err(self.error(format_args!(
                "{}SetDebugLogging: category = \"{}\" is invalid: must be one of logStatusError, logStatusWarning, logEvents",
                F::PREFIX,
                String::from_utf8_lossy(name)
            ))),
        }
    }

    /// fmiSetDebugLogging with the host's array of category names (NULL with n = 0: all).
    ///
    /// # Safety
    /// `categories` is NULL or points to `n` pointers, each NULL or a NUL-terminated string.
    pub unsafe fn set_debug_logging_c(
        &mut self,
        fname: &str,
        on: bool,
        n: usize,
        categories: *const *const c_char,
    ) -> Status {
        let Some(cats) = super::ffi::slice(categories, n) else {
            return self.null_arg(fname, "categories");
        };
        let mut wanted = [false; 3];
        for p in cats {
            if p.is_null() {
                return self.null_arg(fname, "categories[i]");
            }
            match self.category_index(CStr::from_ptr(*p).to_bytes()) {
                Ok(i) => wanted[i] = true,
                Err(s) => return s,
            }
        }
        self.set_debug_logging(on, (!cats.is_empty()).then_some(wanted))
    }

    /// Switches debug logging; `categories` None means all of them. Switching on with a list
    /// enables only the listed categories; switching off with a list disables those.
    pub fn set_debug_logging(&mut self, on: bool, categories: Option<[bool; 3]>) -> Status {
        self.logging_on = on;
        match categories {
            None => self.categories = [on; 3],
            Some(w) if on => self.categories = w,
            Some(w) => {
                for (c, w) in self.categories.iter_mut().zip(w) {
                    if w {
                        *c = on;
                    }
                }
            }
        }
        Status::Ok
    }
}
