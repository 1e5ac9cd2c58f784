//! Interface codes of the core's enumerations, kept on the enums themselves: every face (the FMU's
//! Enumeration types and serialized state, the C ABI's enums, the command line's options and every
//! message) reads the same table. The code of an item is its 1-based position in the enum's `ALL`
//! list (FMI enumeration values and the C enums start at 1); its name is `name()`.

/// Adds `code`, `from_code`, `from_name` and `names` to an enum that has `const ALL: [Self; N]` and
/// `fn name(self) -> &'static str`.
macro_rules! coded_enum {
    ($t:ty) => {
        impl $t {
            /// The interface code: 1-based position in `ALL`.
            pub fn code(self) -> i32 {
                Self::ALL
                    .iter()
                    .position(|x| *x == self)
                    .map_or(0, |i| i as i32 + 1)
            }
            /// The item of an interface code, if it is one.
            pub fn from_code(code: i32) -> Option<Self> {
                usize::try_from(code)
                    .ok()
                    .and_then(|c| c.checked_sub(1))
                    .and_then(|i| Self::ALL.get(i).copied())
            }
            /// The item named `s` (case-insensitive; `-` and `_` are the same).
            pub fn from_name(s: &str) -> Option<Self> {
                let norm = |x: &str| x.to_ascii_lowercase().replace('-', "_");
                Self::ALL.into_iter().find(|x| norm(x.name()) == norm(s))
            }
            /// Every name with its code, for messages: `1 (paper), 2 (modal)`.
            pub fn codes_text() -> String {
                Self::ALL
                    .iter()
                    .map(|x| format!("{} ({})", x.code(), x.name()))
                    .collect::<Vec<_>>()
                    .join(", ")
            }
            /// Every name, for messages: `paper | modal`.
            pub fn names_text() -> String {
                Self::ALL
                    .iter()
                    .map(|x| x.name())
                    .collect::<Vec<_>>()
                    .join(" | ")
            }
        }
    };
}
