//! Physical parameters declared once, for every model of the workspace: [`parameters!`] turns one
//! line per parameter (name, unit, default, range, description) into the model's parameter struct,
//! its name list, its getter and setter by name, its defaults and the declarations
//! ([`Parameter`]) from which an FMU's variable table takes its parameter variables.
//!
//! No dependencies, no FMI: a model crate uses it, and so does its FMU's table.

#![forbid(unsafe_code)]

/// The declaration of one physical parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parameter {
    /// The name in the model's source (`M_b`, `theta`, `k_t`, ...), also the struct field.
    pub name: &'static str,
    /// The unit, in the notation of FMI 2.0 (`kg`, `N.s/m`, `""` for none).
    pub unit: &'static str,
    /// The default value (the source's table).
    pub start: f64,
    /// The range a value must lie in, as far as a range can say it (the model's validation says
    /// the rest: strict bounds, relations between parameters).
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: &'static str,
}

/// Declares a model's parameters:
///
/// ```text
/// parameters! {
///     /// doc of the struct
///     pub struct Params;
///     name [unit] = default, (min, max), "description";
///     ...
/// }
/// ```
///
/// gives `struct Params` (one `f64` field per line), `Params::NAMES`, `Params::defaults()`,
/// `Params::get(name)`, `Params::set(name, value)` and `PARAMETERS: [Parameter; N]`. `set` does
/// not check the value: a model validates the whole set, so that sets may pass through
/// meaningless intermediate combinations.
#[macro_export]
macro_rules! parameters {
    (
        $(#[$meta:meta])*
        pub struct $Params:ident;
        $($name:ident [$unit:literal] = $start:expr, ($min:expr, $max:expr), $description:literal;)*
    ) => {
        $(#[$meta])*
        #[allow(non_snake_case)]
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct $Params {
            $(#[doc = $description] pub $name: f64,)*
        }

        /// The declarations of the fields of the parameter struct, in their order.
        pub const PARAMETERS: [$crate::Parameter; $Params::NAMES.len()] = [$($crate::Parameter {
            name: stringify!($name),
            unit: $unit,
            start: $start,
            min: $min,
            max: $max,
            description: $description,
        },)*];

        impl $Params {
            /// The parameter names, in the order of their declaration.
            pub const NAMES: [&'static str; [$(stringify!($name)),*].len()] = [$(stringify!($name)),*];

            /// Every parameter at its declared default.
            pub const fn defaults() -> Self {
                Self { $($name: $start,)* }
            }

            /// The value of the parameter called `name`.
            pub fn get(&self, name: &str) -> Option<f64> {
                match name {
                    $(stringify!($name) => Some(self.$name),)*
                    _ => None,
                }
            }

            /// Sets the parameter called `name`; `None` for an unknown name. The value is not
            /// checked here (see the macro).
            pub fn set(&mut self, name: &str, value: f64) -> Option<()> {
                match name {
                    $(stringify!($name) => self.$name = value,)*
                    _ => return None,
                }
                Some(())
            }
        }
    };
}

#[cfg(test)]
mod tests {
    crate::parameters! {
        /// Two parameters.
        pub struct Two;
        a ["m"] = 1.5, (Some(0.0), None), "first";
        b [""] = -2.0, (None, Some(0.0)), "second";
    }

    #[test]
    fn one_line_gives_field_name_default_and_declaration() {
        let mut p = Two::defaults();
        assert_eq!((p.a, p.b), (1.5, -2.0));
        assert_eq!(Two::NAMES, ["a", "b"]);
        assert_eq!(PARAMETERS[1].name, "b");
        assert_eq!(PARAMETERS[1].max, Some(0.0));
        assert_eq!(PARAMETERS[0].unit, "m");
        assert_eq!(p.set("b", 3.0), Some(()));
        assert_eq!(p.get("b"), Some(3.0));
        assert_eq!(p.set("c", 3.0), None);
        assert_eq!(p.get("c"), None);
    }
}
