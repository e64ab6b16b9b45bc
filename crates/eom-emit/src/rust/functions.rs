//! The generated module's functions of the state: one per tape of the
//! [`Program`](eom_tape::Program) (`mass_matrix`, `forcing`,
//! `determinant`, `accelerations`, `reactions`, `first_integrals`,
//! `energy`, and with speeds `rates`, `coordinate_accelerations`,
//! `speeds`, `constraint_residuals`), each documented with the equations
//! it computes, and the few the printer writes itself (`rhs`,
//! `initial_state`, the ones a singular or empty model reduces to).

use eom_tape::{Function, Guard, Leaf, Node};
use proc_macro2::{Ident, TokenStream};
use quote::quote;

use super::codegen::{LeafText, Printed, Printer};
use super::identifiers::{ident, usize_literal, Namespace};
use super::module::{doc, reads, unused, State, Writer, SPEED_ITEMS};

/// How a function returns its outputs.
#[derive(Clone, Copy)]
enum ReturnForm {
    /// The one output.
    Single,
    /// `[o0, o1, …]`.
    Array,
    /// `Ok([o0, o1, …])`.
    Ok,
    /// The n × n mass matrix, row by row: `[[m00, m01], [m10, m11]]`.
    Matrix(usize),
    /// `Energy { kinetic, potential }`.
    Energy,
}

impl ReturnForm {
    /// The function's last expression.
    fn body(self, printed: &Printed) -> TokenStream {
        let outputs = &printed.outputs;
        match self {
            ReturnForm::Single => outputs[0].clone(),
            ReturnForm::Array => quote!([#(#outputs),*]),
            ReturnForm::Ok => quote!(Ok([#(#outputs),*])),
            ReturnForm::Matrix(0) => quote!([]),
            ReturnForm::Matrix(n) => {
                let rows = outputs.chunks(n).map(|row| quote!([#(#row),*]));
                quote!([#(#rows),*])
            }
            ReturnForm::Energy => {
                let fields = ["kinetic", "potential"]
                    .iter()
                    .enumerate()
                    .map(|(k, name)| {
                        let field = ident(name);
                        let value = &outputs[k];
                        // Field init shorthand: `kinetic: kinetic` is `kinetic`.
                        if printed.output_locals[k].as_deref() == Some(*name) {
                            quote!(#field)
                        } else {
                            quote!(#field: #value)
                        }
                    });
                quote!(Energy { #(#fields),* })
            }
        }
    }
}

impl Writer<'_> {
    pub(super) fn state_functions(&mut self) {
        let p = self.program;
        // M is square in the speeds (the coordinates without speeds).
        let n = self.state.hints.len();
        let (_, len) = self.state.idents();
        let entries: Vec<String> = (0..n * n).map(|k| format!("m{}{}", k / n, k % n)).collect();
        let (of_mass, of_forcing) = match p.kinematics {
            None => (
                "The mass matrix M(q) of M q'' = f:",
                "The forcing f(q, q') of M q'' = f:",
            ),
            Some(_) => (
                "The mass matrix M(q) of M u' = f:",
                "The forcing f(q, u) of M u' = f:",
            ),
        };
        self.function(
            of_mass,
            "mass_matrix",
            quote!([[f64; #len]; #len]),
            &p.mass_matrix,
            &entries,
            ReturnForm::Matrix(n),
        );
        let forces: Vec<String> = (0..n).map(|i| format!("f{i}")).collect();
        self.function(
            of_forcing,
            "forcing",
            quote!([f64; #len]),
            &p.forcing,
            &forces,
            ReturnForm::Array,
        );
        if let Some(determinant) = &p.determinant {
            self.function(
                "The determinant of the mass matrix:",
                "determinant",
                quote!(f64),
                determinant,
                &[],
                ReturnForm::Single,
            );
        }
        match &p.constraint {
            Some(_) => self.implicit_constraints(),
            None => self.accelerations(),
        }
        if p.kinematics.is_some() {
            self.kinematics();
            self.rhs_in_speeds();
        } else {
            self.rhs();
        }
        self.reactions();
        let names: Vec<String> = (1..=p.first_integrals.equations.len())
            .map(|i| format!("I{i}"))
            .collect();
        let count = usize_literal(names.len());
        self.function(
            "The first integrals ([`FIRST_INTEGRALS`]), each constant along a motion:",
            "first_integrals",
            quote!([f64; #count]),
            &p.first_integrals,
            &names,
            ReturnForm::Array,
        );
        self.function(
            "The kinetic and potential energy:",
            "energy",
            quote!(Energy),
            &p.energy,
            &["kinetic".into(), "potential".into()],
            ReturnForm::Energy,
        );
    }

    fn accelerations(&mut self) {
        let p = self.program;
        let summary = match p.kinematics {
            None => "The accelerations q'' = M⁻¹ f, or [`Singular`] where a denominator vanishes:",
            Some(_) => {
                "The speeds' derivatives u' = M⁻¹ f, or [`Singular`] where a denominator vanishes:"
            }
        };
        let (_, len) = self.state.idents();
        match &p.accelerations {
            Some(f) => {
                let names = self.state.derivatives.clone();
                self.function(
                    summary,
                    "accelerations",
                    quote!(Result<[f64; #len], Singular>),
                    f,
                    &names,
                    ReturnForm::Ok,
                )
            }
            None => self.solved_accelerations(),
        }
    }

    /// With speeds: the kinematic equations q' = rates(q, u), every
    /// coordinate's acceleration, the speeds from the rates, the initial
    /// state and the holonomic constraints' residuals.
    fn kinematics(&mut self) {
        let p = self.program;
        let k = p.kinematics.as_ref().expect("a program with speeds");
        let dots: Vec<String> = p.coordinates.iter().map(|c| format!("{c}_dot")).collect();
        let ddots: Vec<String> = p.coordinates.iter().map(|c| format!("{c}_ddot")).collect();
        self.function(
            "The kinematic equations q' = rates(q, u), or [`Singular`] where the speeds stop determining the rates:",
            "rates",
            quote!(Result<[f64; N], Singular>),
            &k.rates,
            &dots,
            ReturnForm::Ok,
        );
        let hints = self.state.derivatives.clone();
        self.function_with(
            "The coordinates' accelerations q'', with u' from the accelerations:",
            "coordinate_accelerations",
            quote!(Result<[f64; N], Singular>),
            &k.coordinate_accelerations,
            &ddots,
            ReturnForm::Ok,
            &hints,
        );
        // The speeds' definitions read the rates: this function's second
        // argument is q', not u.
        let in_speeds = std::mem::replace(
            &mut self.state,
            State {
                name: "qd",
                len: "N",
                hints: dots.clone(),
                derivatives: ddots,
                reserved: SPEED_ITEMS,
            },
        );
        let names = in_speeds.hints.clone();
        self.function(
            "The independent speeds from the coordinates and their rates, u = W(q, t) q' + b(q, t):",
            "speeds",
            quote!(Result<[f64; NU], Singular>),
            &k.speeds_of_rates,
            &names,
            ReturnForm::Ok,
        );
        self.state = in_speeds;
        let project = match p.constraint {
            Some(_) => quote!(let u = on_constraints(p, 0.0, &INITIAL_COORDINATES, &u)?;),
            None => quote!(),
        };
        self.items.push(quote! {
            /// The state [q, u] at t = 0 of the model's initial values: u from
            /// [`INITIAL_COORDINATES`] and [`INITIAL_RATES`] through the speeds'
            /// definitions (a dependent rate the constraints determine is not read).
            #[inline]
            pub fn initial_state(p: &Params) -> Result<[f64; N + NU], Singular> {
                let u = speeds(p, 0.0, &INITIAL_COORDINATES, &INITIAL_RATES)?;
                #project
                let mut state = [0.0; N + NU];
                state[..N].copy_from_slice(&INITIAL_COORDINATES);
                state[N..].copy_from_slice(&u);
                Ok(state)
            }
        });
        let residuals: Vec<String> = (1..=k.holonomic.tape.outputs.len())
            .map(|i| format!("c{i}"))
            .collect();
        if residuals.is_empty() {
            self.items.push(quote! {
                /// The model keeps no holonomic constraint implicit: no residuals.
                #[inline]
                pub fn constraint_residuals(_p: &Params, _t: f64, _q: &[f64; N], _u: &[f64; NU]) -> [f64; 0] {
                    []
                }
            });
            return;
        }
        let count = usize_literal(residuals.len());
        self.function(
            "The residuals f(q, t) of the holonomic constraints kept implicit, zero on the motion:",
            "constraint_residuals",
            quote!([f64; #count]),
            &k.holonomic,
            &residuals,
            ReturnForm::Array,
        );
    }

    fn rhs_in_speeds(&mut self) {
        let n = self.program.coordinates.len();
        // Only the independent speeds are state: the dependent ones are
        // solved from them at every call.
        let project = match self.program.constraint {
            Some(_) => quote!(let u = on_constraints(p, t, &q, &u)?;),
            None => quote!(),
        };
        let m = self.state.hints.len();
        let q = (0..n).map(usize_literal);
        let u = (n..n + m).map(usize_literal);
        let (qd, ud) = ((0..n).map(usize_literal), (0..m).map(usize_literal));
        self.items.push(quote! {
            /// The right-hand side of the first-order system: d/dt [q, u] = [rates(q, u), u'].
            #[inline]
            pub fn rhs(p: &Params, t: f64, state: &[f64; N + NU]) -> Result<[f64; N + NU], Singular> {
                let q = [#(state[#q]),*];
                let u = [#(state[#u]),*];
                #project
                let ud = accelerations(p, t, &q, &u)?;
                let qd = rates(p, t, &q, &u)?;
                Ok([#(qd[#qd],)* #(ud[#ud]),*])
            }
        });
    }

    fn rhs(&mut self) {
        let n = self.program.coordinates.len();
        let q = (0..n).map(usize_literal);
        let qd = (n..2 * n).map(usize_literal);
        let (out_qd, out_qdd) = ((0..n).map(usize_literal), (0..n).map(usize_literal));
        self.items.push(quote! {
            /// The right-hand side of the first-order system: d/dt [q, q'] = [q', q''].
            #[inline]
            pub fn rhs(p: &Params, t: f64, state: &[f64; 2 * N]) -> Result<[f64; 2 * N], Singular> {
                let q = [#(state[#q]),*];
                let qd = [#(state[#qd]),*];
                let qdd = accelerations(p, t, &q, &qd)?;
                Ok([#(qd[#out_qd],)* #(qdd[#out_qdd]),*])
            }
        });
    }

    /// A function returning constraint rows, `[[f64; NU]; NC]`.
    pub(super) fn function_of_rows(
        &mut self,
        summary: &str,
        name: &str,
        f: &Function,
        entries: &[String],
        speeds: usize,
    ) {
        self.function(
            summary,
            name,
            quote!([[f64; NU]; NC]),
            f,
            entries,
            ReturnForm::Matrix(speeds),
        );
    }

    /// A function returning one value per constraint, `[f64; NC]`.
    pub(super) fn function_of_offsets(
        &mut self,
        summary: &str,
        name: &str,
        f: &Function,
        entries: &[String],
    ) {
        self.function(
            summary,
            name,
            quote!([f64; NC]),
            f,
            entries,
            ReturnForm::Array,
        );
    }

    fn reactions(&mut self) {
        let p = self.program;
        let count = usize_literal(p.reaction_names.len());
        let ty = quote!([f64; #count]);
        let summary = "The reaction components ([`REACTIONS`]), with q'' from the accelerations:";
        let (state, len) = self.state.idents();
        let state = ident(&format!("_{state}"));
        match &p.reactions {
            Some(f) => {
                let names = p.reaction_names.clone();
                let hints = self.state.derivatives.clone();
                self.function_with(
                    summary,
                    "reactions",
                    quote!(Result<#ty, Singular>),
                    f,
                    &names,
                    ReturnForm::Ok,
                    &hints,
                )
            }
            None if p.reaction_names.is_empty() => self.items.push(quote! {
                /// The model has no unknowns: no reaction components.
                #[inline]
                pub fn reactions(_p: &Params, _t: f64, _q: &[f64; N], #state: &[f64; #len]) -> Result<#ty, Singular> {
                    Ok([])
                }
            }),
            // The mass matrix is singular at every state.
            None => self.items.push(quote! {
                /// The mass matrix is singular at every state.
                #[inline]
                pub fn reactions(_p: &Params, _t: f64, _q: &[f64; N], #state: &[f64; #len]) -> Result<#ty, Singular> {
                    Err(Singular { factor: "det M", coordinate_hint: None, value: 0.0 })
                }
            }),
        }
    }

    fn function(
        &mut self,
        summary: &str,
        name: &str,
        ty: TokenStream,
        f: &Function,
        outputs: &[String],
        returns: ReturnForm,
    ) {
        self.function_with(summary, name, ty, f, outputs, returns, &[]);
    }

    /// The function `name` returning `ty`, computing the tape of `f`: its
    /// outputs bound to locals named `outputs`, and the accelerations it
    /// reads as nodes (a reaction's q'') to `acceleration_names`.
    #[allow(clippy::too_many_arguments)]
    fn function_with(
        &mut self,
        summary: &str,
        name: &str,
        ty: TokenStream,
        f: &Function,
        outputs: &[String],
        returns: ReturnForm,
        acceleration_names: &[String],
    ) {
        let r = reads(&[&f.tape]);
        // Accelerations read as inputs are solved first, from the state.
        let solved = r.accelerations;
        let arguments = [
            unused("p", r.p || solved),
            unused("t", r.t || solved),
            unused("q", r.q || solved),
            unused(self.state.name, r.qd || solved),
        ];
        let mut reserved: Vec<String> = arguments.iter().map(Ident::to_string).collect();
        reserved.extend(self.state.reserved.iter().map(|s| s.to_string()));
        let reserved: Vec<&str> = reserved.iter().map(String::as_str).collect();
        let mut names = Namespace::for_locals(&reserved);
        let solved = solved.then(|| {
            names.claim(match self.program.kinematics {
                None => "qdd",
                Some(_) => "ud",
            })
        });
        let printed = self.print(
            f,
            &mut names,
            outputs,
            acceleration_names,
            solved.as_deref(),
        );
        let solve = solved.map(|local| {
            let (local, state) = (ident(&local), ident(self.state.name));
            quote!(let #local = accelerations(p, t, q, #state)?;)
        });
        let mut lines = vec![summary.to_string(), String::new()];
        lines.extend(f.equations.iter().map(|e| format!("- `{e}`")));
        let docs = doc(&lines.join("\n"));
        // u' is computed first and the rest reads its nodes: a term of the
        // kinematics can be one of them again (the rolling ball's x'' holds
        // β'' and α'γ' cos β, which β'' is on the motion), a subtraction of
        // a value from itself, exact.
        let eq_op = (self.program.kinematics.is_some() && !f.accelerations.is_empty())
            .then(|| quote!(#[allow(clippy::eq_op)]));
        let (name, (_, len)) = (ident(name), self.state.idents());
        let [pn, tn, qn, qdn] = arguments;
        let statements = &printed.lines;
        let body = returns.body(&printed);
        self.items.push(quote! {
            #docs
            #[inline]
            #[allow(non_snake_case)]
            #eq_op
            pub fn #name(#pn: &Params, #tn: f64, #qn: &[f64; N], #qdn: &[f64; #len]) -> #ty {
                #solve
                #(#statements)*
                #body
            }
        });
    }

    /// The statements and outputs of `f`'s tape, its inputs read from the
    /// arguments (and the solved accelerations from the local `solved`).
    fn print(
        &self,
        f: &Function,
        names: &mut Namespace,
        outputs: &[String],
        acceleration_names: &[String],
        solved: Option<&str>,
    ) -> Printed {
        let (program, fields, state) = (self.program, self.fields, &self.state);
        let (parameters, derived) = (fields.parameter_idents(), fields.derived_idents());
        let field = |id: &Ident, name: &String| LeafText::Inline {
            code: quote!(p.#id),
            field: Some(name.clone()),
        };
        let local = |hint: &String, array: &str, i: usize| {
            let (array, i) = (ident(array), usize_literal(i));
            LeafText::Local {
                hint: hint.clone(),
                init: quote!(#array[#i]),
            }
        };
        let leaf = |l: Leaf| match l {
            Leaf::Parameter(i) => field(&parameters[i], &fields.parameters[i]),
            Leaf::Derived(i) => field(&derived[i], &fields.derived[i]),
            Leaf::Coordinate(i) => local(&program.coordinates[i], "q", i),
            Leaf::Rate(i) => local(&state.hints[i], state.name, i),
            Leaf::Time => LeafText::Inline {
                code: quote!(t),
                field: None,
            },
            Leaf::Acceleration(i) => local(
                &state.derivatives[i],
                solved.expect("a function reading the accelerations solves them"),
                i,
            ),
        };
        let on_failure = |g: &Guard, value: &TokenStream| {
            let factor = &program.singular_factors[g.factor];
            let hint = match &factor.coordinate {
                Some(c) => quote!(Some(#c)),
                None => quote!(None),
            };
            let source = &factor.source;
            quote! {
                return Err(Singular { factor: #source, coordinate_hint: #hint, value: #value });
            }
        };
        let node_names = acceleration_nodes(f, acceleration_names);
        Printer {
            libm: self.options.libm,
            names,
            leaf: &leaf,
            output_names: outputs,
            node_names: &node_names,
            on_failure: &on_failure,
        }
        .print(&f.tape)
    }
}

/// The q'' nodes of a reactions tape, named `{coordinate}_ddot`.
fn acceleration_nodes(f: &Function, names: &[String]) -> Vec<(Node, String)> {
    f.accelerations
        .iter()
        .copied()
        .zip(names.iter().cloned())
        .collect()
}
