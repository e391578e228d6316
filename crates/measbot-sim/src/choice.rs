//! Options with a fixed set of named values (`fidelity.belt=elastic|rigid`,
//! `solver.method=auto|exact|…`), declared once by [`choice!`]: the enum, its option key, its
//! names, and a parser whose error names the key, the value and the allowed values.

/// Declares an option enum: `choice!(/// doc\n Name, "option.key" { /// doc\n Variant => "name", … })`
/// gives `Name::KEY`, `Name::ALL`, `as_str` and `parse`.
macro_rules! choice {
    ($(#[$m:meta])* $name:ident, $key:literal { $( $(#[$vm:meta])* $v:ident => $s:literal ),* $(,)? }) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $name { $( $(#[$vm])* $v ),* }
        impl $name {
            /// Option key (`fidelity.belt`).
            pub const KEY: &'static str = $key;
            /// All choices.
            pub const ALL: &'static [$name] = &[ $( $name::$v ),* ];
            /// Name as written on the command line.
            pub fn as_str(self) -> &'static str { match self { $( $name::$v => $s ),* } }
            /// Parses a choice, with a message naming the allowed values.
            pub fn parse(s: &str) -> Result<Self, $crate::error::SimError> {
                Self::ALL.iter().copied().find(|c| c.as_str() == s).ok_or_else(|| $crate::error::InvalidConfig::BadChoice {
                    key: $key.into(), value: s.into(),
                    allowed: Self::ALL.iter().map(|c| c.as_str()).collect::<Vec<_>>().join(" | "),
                }.into())
            }
        }
    };
}

pub(crate) use choice;
