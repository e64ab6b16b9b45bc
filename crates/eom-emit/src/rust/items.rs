//! The generated module's items before its functions: the constants
//! (names, counts, the initial state), `Parameters` and `Params`, the
//! `Singular` error and `Energy`.

use eom_tape::{Leaf, SINGULAR_TOLERANCE};
use proc_macro2::TokenStream;
use quote::quote;

use super::codegen::{LeafText, Printer};
use super::identifiers::{float_literal, float_tokens, usize_literal, Namespace};
use super::module::{doc, unused, Writer};

/// The `factor` of the generated `Singular` where the mass matrix is not
/// positive definite (beyond three speeds, where `accelerations` solves
/// M·q̈ = f by Cholesky).
const NOT_POSITIVE_DEFINITE: &str = "a pivot of its Cholesky factorization";
const NOT_FINITE: &str = "an entry of the mass matrix or the forcing";

impl Writer<'_> {
    pub(super) fn constants(&mut self) {
        let p = self.program;
        let speeds = p.kinematics.is_some();
        let parameter_names: Vec<String> = p
            .parameters
            .iter()
            .map(|x| x.symbol.source_name())
            .collect();
        let integrals: Vec<String> = p
            .first_integrals
            .equations
            .iter()
            .map(|e| {
                e.split_once(" = ")
                    .map_or(e.clone(), |(_, v)| v.to_string())
            })
            .collect();
        let factors: Vec<String> = p
            .singular_factors
            .iter()
            .map(|f| f.source.clone())
            .collect();
        let n = usize_literal(p.coordinates.len());
        let np = usize_literal(parameter_names.len());
        let nr = usize_literal(p.reaction_names.len());
        let ni = usize_literal(integrals.len());
        let nf = usize_literal(factors.len());
        let (coordinates, reactions) = (&p.coordinates, &p.reaction_names);
        // With speeds the state's second half is the speeds, and a rate's
        // denominator (det W) can vanish too.
        let coordinates_doc = doc(if speeds {
            "The coordinates, in the order of q (the speeds u after them in the state)."
        } else {
            "The coordinates, in the order of q (and of q' after them in the state)."
        });
        let factors_doc = doc(if speeds {
            "The factors of det M (and of det W) whose vanishing [`Singular`] reports."
        } else {
            "The factors of det M whose vanishing [`Singular`] reports."
        });
        let cholesky = match &p.accelerations {
            Some(_) => quote!(),
            // Beyond three speeds M q'' = f is solved numerically.
            None => quote! {
                /// What [`Singular`] reports where the mass matrix is not positive definite
                /// (a pivot of its Cholesky factorization vanished: [`accelerations`]).
                pub const NOT_POSITIVE_DEFINITE: &str = #NOT_POSITIVE_DEFINITE;
                /// What [`Singular`] reports where an entry of M or f is not finite (one of
                /// their denominators vanishes).
                pub const NOT_FINITE: &str = #NOT_FINITE;
            },
        };
        let tolerance = float_tokens(SINGULAR_TOLERANCE);
        let initial = self.initial_constants();
        self.items.push(quote! {
            /// The number of generalized coordinates.
            pub const N: usize = #n;
            #coordinates_doc
            pub const COORDINATES: [&str; N] = [#(#coordinates),*];
            /// The parameters, in the order of [`Parameters`].
            pub const PARAMETERS: [&str; #np] = [#(#parameter_names),*];
            /// The reaction components [`reactions`] returns, in order.
            pub const REACTIONS: [&str; #nr] = [#(#reactions),*];
            /// The first integrals [`first_integrals`] returns: each is constant along a motion.
            pub const FIRST_INTEGRALS: [&str; #ni] = [#(#integrals),*];
            #factors_doc
            pub const SINGULAR_FACTORS: [&str; #nf] = [#(#factors),*];
            #cholesky
            /// Below this size relative to its scale, a denominator counts as zero.
            pub const SINGULAR_TOLERANCE: f64 = #tolerance;
            #initial
        });
    }

    /// The initial state [q, q'], or with speeds the initial q and q' (the
    /// speeds follow from them: [`initial_state`]) and the speeds' names.
    fn initial_constants(&self) -> TokenStream {
        let p = self.program;
        let initial: Vec<TokenStream> = p.initial_state.iter().map(float_literal).collect();
        let Some(k) = &p.kinematics else {
            return quote! {
                /// The model's initial state [q, q'] (missing values are 0).
                pub const INITIAL_STATE: [f64; 2 * N] = [#(#initial),*];
            };
        };
        let (q, qd) = initial.split_at(p.coordinates.len());
        let nu = usize_literal(k.speeds.len());
        let names = &k.speeds;
        let count = doc(&format!(
            "The number of independent speeds u ({}).",
            if k.chosen {
                "the chosen speeds"
            } else {
                "the coordinates' rates the constraints leave independent"
            }
        ));
        quote! {
            #count
            pub const NU: usize = #nu;
            /// The independent speeds, in the order of u (after q in the state).
            pub const SPEEDS: [&str; NU] = [#(#names),*];
            /// The model's initial coordinates (missing values are 0).
            pub const INITIAL_COORDINATES: [f64; N] = [#(#q),*];
            /// The model's initial rates q' (missing values are 0): the initial speeds
            /// follow from them ([`initial_state`]).
            pub const INITIAL_RATES: [f64; N] = [#(#qd),*];
        }
    }

    pub(super) fn parameters(&mut self) {
        let p = self.program;
        let fields = self.fields.parameter_idents();
        let docs: Vec<TokenStream> = p
            .parameters
            .iter()
            .map(|x| {
                let unit = x
                    .unit
                    .as_ref()
                    .map(|u| format!(" [{u}]"))
                    .unwrap_or_default();
                doc(&format!("`{}`{unit}.", x.symbol.source_name()))
            })
            .collect();
        let count = usize_literal(p.parameters.len());
        let argument = unused("values", !p.parameters.is_empty());
        let indices = (0..p.parameters.len()).map(usize_literal);
        self.items.push(quote! {
            /// The model's parameters.
            #[allow(non_snake_case)]
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct Parameters {
                #(#docs pub #fields: f64,)*
            }
        });
        self.items.push(quote! {
            impl Parameters {
                /// The parameters from their values in the order of [`PARAMETERS`].
                pub fn from_values(#argument: [f64; #count]) -> Parameters {
                    Parameters {
                        #(#fields: values[#indices],)*
                    }
                }

                /// The values in the order of [`PARAMETERS`].
                pub fn values(&self) -> [f64; #count] {
                    [#(self.#fields),*]
                }
            }
        });
        if p.parameters.iter().all(|x| x.default.is_some()) {
            let values = p
                .parameters
                .iter()
                .map(|x| float_literal(x.default.as_ref().expect("checked")));
            self.items.push(quote! {
                impl Default for Parameters {
                    /// The model's `values` (and `initial`).
                    #[allow(clippy::approx_constant)]
                    fn default() -> Self {
                        Parameters {
                            #(#fields: #values,)*
                        }
                    }
                }
            });
        }
    }

    pub(super) fn params(&mut self) {
        let p = self.program;
        let f = self.fields;
        let (fields, derived) = (f.parameter_idents(), f.derived_idents());
        let parameter_docs = p
            .parameters
            .iter()
            .map(|x| doc(&format!("`{}`.", x.symbol.source_name())));
        let derived_docs = p.derived_sources.iter().map(|s| doc(&format!("`{s}`.")));
        let mut names = Namespace::for_locals(&["parameters"]);
        let leaf = |l: Leaf| match l {
            Leaf::Parameter(i) => {
                let field = &fields[i];
                LeafText::Inline {
                    code: quote!(parameters.#field),
                    field: Some(f.parameters[i].clone()),
                }
            }
            other => unreachable!("the constructor reads parameters only, not {other:?}"),
        };
        let printed = Printer {
            libm: self.options.libm,
            names: &mut names,
            leaf: &leaf,
            output_names: &[],
            node_names: &[],
            on_failure: &|_, _| unreachable!("no guards"),
        }
        .print(&p.parameter_tape);
        let argument = unused("parameters", !p.parameters.is_empty());
        let (lines, values) = (&printed.lines, &printed.outputs);
        self.items.push(quote! {
            /// The parameters with the constants the equations need computed once.
            #[allow(non_snake_case)]
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct Params {
                #(#parameter_docs #fields: f64,)*
                #(#derived_docs #derived: f64,)*
            }
        });
        self.items.push(quote! {
            impl Params {
                /// Computes the constants for these parameters.
                #[allow(non_snake_case)]
                pub fn new(#argument: Parameters) -> Params {
                    #(#lines)*
                    Params {
                        #(#fields: parameters.#fields,)*
                        #(#derived: #values,)*
                    }
                }

                /// The parameters the constants were computed from.
                pub fn parameters(&self) -> Parameters {
                    Parameters {
                        #(#fields: self.#fields,)*
                    }
                }
            }
        });
        self.items.push(quote! {
            impl From<Parameters> for Params {
                fn from(parameters: Parameters) -> Params {
                    Params::new(parameters)
                }
            }
        });
        if p.parameters.iter().all(|x| x.default.is_some()) {
            self.items.push(quote! {
                impl Default for Params {
                    /// The constants of the model's `values`.
                    fn default() -> Self {
                        Params::new(Parameters::default())
                    }
                }
            });
        }
    }

    pub(super) fn singular(&mut self) {
        let docs = SingularDocs::of(
            self.program.kinematics.is_some(),
            self.program.accelerations.is_none(),
        );
        self.items.extend(docs.type_tokens());
        if !self.options.libm {
            self.items
                .push(quote!(impl std::error::Error for Singular {}));
        }
    }

    pub(super) fn energy_type(&mut self) {
        self.items.push(quote! {
            /// The kinetic and potential energy at a state.
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct Energy {
                /// The kinetic energy T.
                pub kinetic: f64,
                /// The potential energy V of gravity.
                pub potential: f64,
            }
        });
        self.items.push(quote! {
            impl Energy {
                /// T + V.
                pub fn total(&self) -> f64 {
                    self.kinetic + self.potential
                }
            }
        });
    }
}

/// What the generated `Singular` says of itself: when it is returned,
/// what its factor and value are, and how its message opens. Four kinds:
/// with or without speeds (det W can vanish too), with closed-form
/// accelerations (a denominator's factor) or solved by Cholesky (a pivot).
struct SingularDocs {
    summary: &'static str,
    factor: &'static str,
    value: &'static str,
    message: &'static str,
}

impl SingularDocs {
    fn of(speeds: bool, cholesky: bool) -> SingularDocs {
        const FACTOR: &str = "The factor, in the model's syntax (one of [`SINGULAR_FACTORS`]).";
        const VALUE: &str = "The factor's value at this state.";
        match (speeds, cholesky) {
            (true, false) => SingularDocs {
                summary: "The mass matrix or the kinematic equations are singular (or nearly) at
this state: a factor of a denominator (of det M, or of det W where the
speeds stop determining the rates) vanished.",
                factor: FACTOR,
                value: VALUE,
                message: "a denominator vanishes",
            },
            (true, true) => SingularDocs {
                summary: "The mass matrix or the kinematic equations are singular (or nearly) at
this state: a factor of a denominator (of det M, or of det W where the
speeds stop determining the rates) vanished, or the mass matrix is not
positive definite (a pivot of its Cholesky factorization vanished).",
                factor: "The factor, in the model's syntax (one of [`SINGULAR_FACTORS`]), or
[`NOT_POSITIVE_DEFINITE`] or [`NOT_FINITE`].",
                value: "The factor's value (the pivot's) at this state.",
                message: "singular at this state",
            },
            (false, true) => SingularDocs {
                summary: "The mass matrix is singular (or nearly) at this state: it is not
positive definite, a pivot of its Cholesky factorization vanished; or an
entry of M or f, or a reaction's denominator, is not defined there.",
                factor: "What vanished: [`NOT_POSITIVE_DEFINITE`], [`NOT_FINITE`], or one of
[`SINGULAR_FACTORS`] (a reaction's denominator).",
                value: "Its value at this state.",
                message: "the mass matrix is singular",
            },
            (false, false) => SingularDocs {
                summary: "The mass matrix is singular (or nearly) at this state: a factor of its
determinant, a denominator of the accelerations, vanished.",
                factor: FACTOR,
                value: VALUE,
                message: "the mass matrix is singular",
            },
        }
    }

    /// The struct, and its `Display`.
    fn type_tokens(&self) -> [TokenStream; 2] {
        let (summary, factor, value) = (doc(self.summary), doc(self.factor), doc(self.value));
        let format = format!("{}: {{}} = {{:e}}", self.message);
        let type_ = quote! {
            #summary
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct Singular {
                #factor
                pub factor: &'static str,
                /// The coordinate the factor depends on, when it depends on one only.
                pub coordinate_hint: Option<&'static str>,
                #value
                pub value: f64,
            }
        };
        let display = quote! {
            impl core::fmt::Display for Singular {
                fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                    write!(f, #format, self.factor, self.value)?;
                    if let Some(q) = self.coordinate_hint {
                        write!(f, " (at this value of {q})")?;
                    }
                    Ok(())
                }
            }
        };
        [type_, display]
    }
}
