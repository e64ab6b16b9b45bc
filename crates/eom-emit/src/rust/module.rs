//! The text of the generated module: constants, `Parameters` and `Params`,
//! the `Singular` error, `Energy`, and one function per tape of the
//! [`Program`], each documented with the equations it computes.
//!
//! The text has no inner attributes or inner doc comments, so it can be
//! both a module file and the body of `mod m { include!(…); }`.

use eom_tape::{Function, Guard, Leaf, Node, Op, Program, Tape, SINGULAR_TOLERANCE};

use super::codegen::{LeafText, Printer};
use super::identifiers::{float_literal, float_text, string_literal, Namespace};

/// The `factor` of the generated `Singular` where the mass matrix is not
/// positive definite (beyond three speeds, where `accelerations` solves
/// M·q̈ = f by Cholesky).
const NOT_POSITIVE_DEFINITE: &str = "a pivot of its Cholesky factorization";
const NOT_FINITE: &str = "an entry of the mass matrix or the forcing";

/// Options of the generated module.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RustOptions {
    /// Call the `libm` crate's functions (`libm::sincos`, `libm::sqrt`,
    /// `libm::fabs`) instead of `f64` methods, and implement no `std`
    /// trait, so that the module builds in a `no_std` crate that depends on
    /// `libm`.
    pub libm: bool,
}

/// The module's text.
pub fn write(program: &Program, options: &RustOptions) -> String {
    let fields = Fields::new(program);
    let mut w = Writer {
        program,
        options,
        fields: &fields,
        state: State::of(program),
        out: String::new(),
    };
    w.header();
    w.constants();
    w.parameters();
    w.params();
    w.singular();
    w.energy_type();
    w.state_functions();
    w.out
}

/// The field names of `Parameters` (shared by `Params`) and of the
/// derived constants, unique in the struct's namespace.
struct Fields {
    parameters: Vec<String>,
    derived: Vec<String>,
}

impl Fields {
    fn new(program: &Program) -> Fields {
        let mut ns = Namespace::default();
        let parameters = program
            .parameters
            .iter()
            .map(|p| ns.claim(&eom_tape::stems::symbol_stem(&p.symbol)))
            .collect();
        let derived = program.derived_names.iter().map(|n| ns.claim(n)).collect();
        Fields {
            parameters,
            derived,
        }
    }
}

struct Writer<'a> {
    program: &'a Program,
    options: &'a RustOptions,
    fields: &'a Fields,
    state: State,
    out: String,
}

/// The second half of the state the functions read: the rates q' (`qd`, N
/// of them), or with speeds the independent speeds u (`u`, NU of them).
struct State {
    /// The argument's name.
    name: &'static str,
    /// Its length's constant.
    len: &'static str,
    /// A local's name for each entry (`theta_dot`, `w1`).
    hints: Vec<String>,
    /// A local's name for each entry's derivative (`theta_ddot`, `w1_dot`).
    derivatives: Vec<String>,
    /// The module's items with speeds, reserved against locals.
    reserved: &'static [&'static str],
}

/// The module's items a program with speeds adds.
const SPEED_ITEMS: &[&str] = &[
    "NU",
    "SPEEDS",
    "INITIAL_COORDINATES",
    "INITIAL_RATES",
    "initial_state",
    "rates",
    "coordinate_accelerations",
    "speeds",
    "constraint_residuals",
];

impl State {
    fn of(program: &Program) -> State {
        match &program.kinematics {
            None => State {
                name: "qd",
                len: "N",
                hints: program
                    .coordinates
                    .iter()
                    .map(|c| format!("{c}_dot"))
                    .collect(),
                derivatives: program
                    .coordinates
                    .iter()
                    .map(|c| format!("{c}_ddot"))
                    .collect(),
                reserved: &[],
            },
            Some(k) => State {
                name: "u",
                len: "NU",
                hints: k.speeds.iter().map(|u| dotted(u, 0)).collect(),
                derivatives: k.speeds.iter().map(|u| dotted(u, 1)).collect(),
                reserved: SPEED_ITEMS,
            },
        }
    }
}

/// A local's name for a primed name with `more` primes added: `w1` →
/// `w1_dot`, `psi'` → `psi_dot` (`psi_ddot` with one more).
fn dotted(name: &str, more: usize) -> String {
    let base = name.trim_end_matches('\'');
    match name.len() - base.len() + more {
        0 => base.to_string(),
        1 => format!("{base}_dot"),
        2 => format!("{base}_ddot"),
        k => format!("{base}_d{k}"),
    }
}

/// Which arguments a function reads.
struct Reads {
    p: bool,
    t: bool,
    q: bool,
    qd: bool,
    /// The numerically solved accelerations (beyond three speeds).
    accelerations: bool,
}

fn reads(tapes: &[&Tape]) -> Reads {
    let mut r = Reads {
        p: false,
        t: false,
        q: false,
        qd: false,
        accelerations: false,
    };
    for tape in tapes {
        let live = tape.live();
        for (op, l) in tape.dag.ops().iter().zip(live) {
            if let (Op::Leaf(leaf), true) = (op, l) {
                match leaf {
                    Leaf::Parameter(_) | Leaf::Derived(_) => r.p = true,
                    Leaf::Time => r.t = true,
                    Leaf::Coordinate(_) => r.q = true,
                    Leaf::Rate(_) => r.qd = true,
                    Leaf::Acceleration(_) => r.accelerations = true,
                }
            }
        }
    }
    r
}

fn unused(name: &str, used: bool) -> String {
    if used {
        name.to_string()
    } else {
        format!("_{name}")
    }
}

impl Writer<'_> {
    fn line(&mut self, text: &str) {
        self.out.push_str(text);
        self.out.push('\n');
    }

    fn header(&mut self) {
        let p = self.program;
        self.line(&format!(
            "// Generated by eom from the model {}: do not edit, regenerate.",
            string_literal(&p.title)
        ));
        match &p.kinematics {
            None => self.line(&format!(
                "// The state of `rhs` is [q, q'] with q = [{}].",
                p.coordinates.join(", ")
            )),
            Some(k) => self.line(&format!(
                "// The state of `rhs` is [q, u] with q = [{}] and the independent speeds u = [{}].",
                p.coordinates.join(", "),
                k.speeds.join(", ")
            )),
        }
        self.line("");
    }

    fn constants(&mut self) {
        let p = self.program;
        let list = |items: &[String]| {
            items
                .iter()
                .map(|s| string_literal(s))
                .collect::<Vec<_>>()
                .join(", ")
        };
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
        let initial: Vec<String> = p.initial_state.iter().map(float_literal).collect();
        let text = format!(
            "/// The number of generalized coordinates.
pub const N: usize = {n};
/// The coordinates, in the order of q (and of q' after them in the state).
pub const COORDINATES: [&str; N] = [{coordinates}];
/// The parameters, in the order of [`Parameters`].
pub const PARAMETERS: [&str; {np}] = [{parameters}];
/// The reaction components [`reactions`] returns, in order.
pub const REACTIONS: [&str; {nr}] = [{reactions}];
/// The first integrals [`first_integrals`] returns: each is constant along a motion.
pub const FIRST_INTEGRALS: [&str; {ni}] = [{integrals}];
/// The factors of det M whose vanishing [`Singular`] reports.
pub const SINGULAR_FACTORS: [&str; {nf}] = [{factors}];
{cholesky}/// Below this size relative to its scale, a denominator counts as zero.
pub const SINGULAR_TOLERANCE: f64 = {tolerance};
{initial}",
            n = p.coordinates.len(),
            coordinates = list(&p.coordinates),
            np = parameter_names.len(),
            parameters = list(&parameter_names),
            nr = p.reaction_names.len(),
            reactions = list(&p.reaction_names),
            ni = integrals.len(),
            integrals = list(&integrals),
            nf = factors.len(),
            factors = list(&factors),
            tolerance = float_text(SINGULAR_TOLERANCE),
            initial = self.initial_constants(&initial),
            cholesky = match &p.accelerations {
                Some(_) => String::new(),
                // Beyond three speeds M q'' = f is solved numerically.
                None => format!(
                    "/// What [`Singular`] reports where the mass matrix is not positive definite
/// (a pivot of its Cholesky factorization vanished: [`accelerations`]).
pub const NOT_POSITIVE_DEFINITE: &str = {};
/// What [`Singular`] reports where an entry of M or f is not finite (one of
/// their denominators vanishes).
pub const NOT_FINITE: &str = {};
",
                    string_literal(NOT_POSITIVE_DEFINITE),
                    string_literal(NOT_FINITE)
                ),
            },
        );
        let text = match p.kinematics {
            None => text,
            // The state's second half is the speeds, and a rate's
            // denominator (det W) can vanish too.
            Some(_) => text
                .replace(
                    "(and of q' after them in the state)",
                    "(the speeds u after them in the state)",
                )
                .replace(
                    "The factors of det M whose vanishing",
                    "The factors of det M (and of det W) whose vanishing",
                ),
        };
        self.line(&text);
    }

    /// The initial state [q, q'], or with speeds the initial q and q' (the
    /// speeds follow from them: [`initial_state`]) and the speeds' names.
    fn initial_constants(&self, initial: &[String]) -> String {
        let p = self.program;
        let Some(k) = &p.kinematics else {
            return format!(
                "/// The model's initial state [q, q'] (missing values are 0).
pub const INITIAL_STATE: [f64; 2 * N] = [{}];
",
                initial.join(", ")
            );
        };
        let n = p.coordinates.len();
        let names: Vec<String> = k.speeds.iter().map(|u| string_literal(u)).collect();
        let kind = if k.chosen {
            "the chosen speeds"
        } else {
            "the coordinates' rates the constraints leave independent"
        };
        format!(
            "/// The number of independent speeds u ({kind}).
pub const NU: usize = {nu};
/// The independent speeds, in the order of u (after q in the state).
pub const SPEEDS: [&str; NU] = [{names}];
/// The model's initial coordinates (missing values are 0).
pub const INITIAL_COORDINATES: [f64; N] = [{q}];
/// The model's initial rates q' (missing values are 0): the initial speeds
/// follow from them ([`initial_state`]).
pub const INITIAL_RATES: [f64; N] = [{qd}];
",
            nu = k.speeds.len(),
            names = names.join(", "),
            q = initial[..n].join(", "),
            qd = initial[n..].join(", "),
        )
    }

    fn parameters(&mut self) {
        let p = self.program;
        self.line("/// The model's parameters.");
        self.line("#[allow(non_snake_case)]");
        self.line("#[derive(Clone, Copy, Debug, PartialEq)]");
        self.line("pub struct Parameters {");
        for (x, field) in p.parameters.iter().zip(&self.fields.parameters) {
            let unit = x
                .unit
                .as_ref()
                .map(|u| format!(" [{u}]"))
                .unwrap_or_default();
            self.line(&format!("    /// `{}`{unit}.", x.symbol.source_name()));
            self.line(&format!("    pub {field}: f64,"));
        }
        self.line("}");
        self.line("");
        let count = p.parameters.len();
        let argument = unused("values", count > 0);
        self.line("impl Parameters {");
        self.line("    /// The parameters from their values in the order of [`PARAMETERS`].");
        self.line(&format!(
            "    pub fn from_values({argument}: [f64; {count}]) -> Parameters {{"
        ));
        self.line("        Parameters {");
        for (i, field) in self.fields.parameters.iter().enumerate() {
            self.line(&format!("            {field}: values[{i}],"));
        }
        self.line("        }");
        self.line("    }");
        self.line("");
        self.line("    /// The values in the order of [`PARAMETERS`].");
        self.line(&format!("    pub fn values(&self) -> [f64; {count}] {{"));
        let values: Vec<String> = self
            .fields
            .parameters
            .iter()
            .map(|f| format!("self.{f}"))
            .collect();
        self.line(&format!("        [{}]", values.join(", ")));
        self.line("    }");
        self.line("}");
        self.line("");
        if p.parameters.iter().all(|x| x.default.is_some()) {
            self.line("impl Default for Parameters {");
            self.line("    /// The model's `values` (and `initial`).");
            self.line("    #[allow(clippy::approx_constant)]");
            self.line("    fn default() -> Self {");
            self.line("        Parameters {");
            for (x, field) in p.parameters.iter().zip(&self.fields.parameters) {
                let v = float_literal(x.default.as_ref().expect("checked"));
                self.line(&format!("            {field}: {v},"));
            }
            self.line("        }");
            self.line("    }");
            self.line("}");
            self.line("");
        }
    }

    fn params(&mut self) {
        let p = self.program;
        let f = self.fields;
        self.line("/// The parameters with the constants the equations need computed once.");
        self.line("#[allow(non_snake_case)]");
        self.line("#[derive(Clone, Copy, Debug, PartialEq)]");
        self.line("pub struct Params {");
        for (x, field) in p.parameters.iter().zip(&f.parameters) {
            self.line(&format!("    /// `{}`.", x.symbol.source_name()));
            self.line(&format!("    {field}: f64,"));
        }
        for (source, field) in p.derived_sources.iter().zip(&f.derived) {
            self.line(&format!("    /// `{source}`."));
            self.line(&format!("    {field}: f64,"));
        }
        self.line("}");
        self.line("");
        let mut names = Namespace::for_locals(&["parameters"]);
        let leaf = |l: Leaf| match l {
            Leaf::Parameter(i) => LeafText::Inline(format!("parameters.{}", f.parameters[i])),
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
        self.line("impl Params {");
        self.line("    /// Computes the constants for these parameters.");
        self.line("    #[allow(non_snake_case)]");
        self.line(&format!(
            "    pub fn new({argument}: Parameters) -> Params {{"
        ));
        for l in printed.lines.iter().flat_map(|l| l.lines()) {
            self.line(&format!("        {l}"));
        }
        self.line("        Params {");
        for field in &f.parameters {
            self.line(&format!("            {field}: parameters.{field},"));
        }
        for (field, value) in f.derived.iter().zip(&printed.outputs) {
            self.line(&format!("            {field}: {value},"));
        }
        self.line("        }");
        self.line("    }");
        self.line("");
        self.line("    /// The parameters the constants were computed from.");
        self.line("    pub fn parameters(&self) -> Parameters {");
        self.line("        Parameters {");
        for field in &f.parameters {
            self.line(&format!("            {field}: self.{field},"));
        }
        self.line("        }");
        self.line("    }");
        self.line("}");
        self.line("");
        self.line("impl From<Parameters> for Params {");
        self.line("    fn from(parameters: Parameters) -> Params {");
        self.line("        Params::new(parameters)");
        self.line("    }");
        self.line("}");
        self.line("");
        if p.parameters.iter().all(|x| x.default.is_some()) {
            self.line("impl Default for Params {");
            self.line("    /// The constants of the model's `values`.");
            self.line("    fn default() -> Self {");
            self.line("        Params::new(Parameters::default())");
            self.line("    }");
            self.line("}");
            self.line("");
        }
    }

    fn singular(&mut self) {
        let docs = SingularDocs::of(
            self.program.kinematics.is_some(),
            self.program.accelerations.is_none(),
        );
        self.line(&docs.type_text());
        if !self.options.libm {
            self.line("impl std::error::Error for Singular {}");
            self.line("");
        }
    }

    fn energy_type(&mut self) {
        self.line(
            "/// The kinetic and potential energy at a state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Energy {
    /// The kinetic energy T.
    pub kinetic: f64,
    /// The potential energy V of gravity.
    pub potential: f64,
}

impl Energy {
    /// T + V.
    pub fn total(&self) -> f64 {
        self.kinetic + self.potential
    }
}
",
        );
    }

    fn state_functions(&mut self) {
        let p = self.program;
        // M is square in the speeds (the coordinates without speeds).
        let n = self.state.hints.len();
        let len = self.state.len;
        let square: Vec<String> = (0..n)
            .map(|i| {
                format!(
                    "[{}]",
                    (0..n)
                        .map(|j| format!("{{{}}}", i * n + j))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
            .collect();
        let matrix = format!("[{}]", square.join(", "));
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
            &format!("[[f64; {len}]; {len}]"),
            &p.mass_matrix,
            &entries,
            Shape::Template(&matrix),
        );
        let forces: Vec<String> = (0..n).map(|i| format!("f{i}")).collect();
        self.function(
            of_forcing,
            "forcing",
            &format!("[f64; {len}]"),
            &p.forcing,
            &forces,
            Shape::Array,
        );
        if let Some(determinant) = &p.determinant {
            self.function(
                "The determinant of the mass matrix:",
                "determinant",
                "f64",
                determinant,
                &[],
                Shape::Single,
            );
        }
        self.accelerations();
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
        self.function(
            "The first integrals ([`FIRST_INTEGRALS`]), each constant along a motion:",
            "first_integrals",
            &format!("[f64; {}]", names.len()),
            &p.first_integrals,
            &names,
            Shape::Array,
        );
        self.function(
            "The kinetic and potential energy:",
            "energy",
            "Energy",
            &p.energy,
            &["kinetic".into(), "potential".into()],
            Shape::Template("Energy { kinetic: {0}, potential: {1} }"),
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
        let ty = format!("[f64; {}]", self.state.len);
        match &p.accelerations {
            Some(f) => {
                let names = self.state.derivatives.clone();
                self.function(
                    summary,
                    "accelerations",
                    &format!("Result<{ty}, Singular>"),
                    f,
                    &names,
                    Shape::Ok,
                )
            }
            None => self.solved_accelerations(),
        }
    }

    /// Beyond three speeds the program has no closed-form accelerations:
    /// `accelerations` solves M·x = f at the state, M and f from the
    /// generated `mass_matrix` and `forcing`, by an in-place Cholesky
    /// factorization M = L·Lᵀ (M is symmetric positive definite: Kane's and
    /// Lagrange's equations), then L·y = f and Lᵀ·x = y. Fixed-size arrays,
    /// no allocation; a pivot not above `SINGULAR_TOLERANCE` times its
    /// diagonal entry of M (or NaN) is [`NOT_POSITIVE_DEFINITE`]: relative
    /// to its own entry, the test does not depend on the units of the
    /// speeds.
    fn solved_accelerations(&mut self) {
        let (len, qd) = (self.state.len, self.state.name);
        let (what, unknown) = match self.program.kinematics {
            None => ("accelerations q''", "q''"),
            Some(_) => ("speeds' derivatives u'", "u'"),
        };
        let sqrt = if self.options.libm {
            "libm::sqrt(pivot)"
        } else {
            "pivot.sqrt()"
        };
        self.line(&format!(
            "/// The {what} = M⁻¹ f, solved numerically (beyond three speeds the
/// derivation forms no closed form): M = L Lᵀ by Cholesky, M being symmetric
/// positive definite, then L y = f and Lᵀ {unknown} = y; or [`Singular`]
/// ([`NOT_POSITIVE_DEFINITE`]) where a pivot is not above
/// [`SINGULAR_TOLERANCE`] times its diagonal entry of M (the squared sine of
/// the angle between a row and the rows before, in M's inner product).
#[inline]
#[allow(clippy::needless_range_loop)]
pub fn accelerations(p: &Params, t: f64, q: &[f64; N], {qd}: &[f64; {len}]) -> Result<[f64; {len}], Singular> {{
    let mut m = mass_matrix(p, t, q, {qd});
    let mut x = forcing(p, t, q, {qd});
    if m.iter().flatten().chain(x.iter()).any(|v| !v.is_finite()) {{
        return Err(Singular {{ factor: NOT_FINITE, coordinate_hint: None, value: f64::NAN }});
    }}
    // L in the lower triangle of m, the reciprocals of its diagonal apart.
    let mut inverse = [0.0_f64; {len}];
    for i in 0..{len} {{
        for j in 0..i {{
            let mut sum = m[i][j];
            for k in 0..j {{
                sum -= m[i][k] * m[j][k];
            }}
            m[i][j] = sum * inverse[j];
        }}
        let mut pivot = m[i][i];
        for k in 0..i {{
            pivot -= m[i][k] * m[i][k];
        }}
        if pivot <= SINGULAR_TOLERANCE * m[i][i] || pivot.is_nan() {{
            return Err(Singular {{ factor: NOT_POSITIVE_DEFINITE, coordinate_hint: None, value: pivot }});
        }}
        inverse[i] = 1.0 / {sqrt};
    }}
    // L y = f, then Lᵀ x = y, in place.
    for i in 0..{len} {{
        for k in 0..i {{
            x[i] -= m[i][k] * x[k];
        }}
        x[i] *= inverse[i];
    }}
    for i in (0..{len}).rev() {{
        for k in i + 1..{len} {{
            x[i] -= m[k][i] * x[k];
        }}
        x[i] *= inverse[i];
    }}
    Ok(x)
}}
"
        ));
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
            "Result<[f64; N], Singular>",
            &k.rates,
            &dots,
            Shape::Ok,
        );
        let hints = self.state.derivatives.clone();
        self.function_with(
            "The coordinates' accelerations q'', with u' from the accelerations:",
            "coordinate_accelerations",
            "Result<[f64; N], Singular>",
            &k.coordinate_accelerations,
            &ddots,
            Shape::Ok,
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
            "Result<[f64; NU], Singular>",
            &k.speeds_of_rates,
            &names,
            Shape::Ok,
        );
        self.state = in_speeds;
        self.line(
            "/// The state [q, u] at t = 0 of the model's initial values: u from
/// [`INITIAL_COORDINATES`] and [`INITIAL_RATES`] through the speeds'
/// definitions (a dependent rate the constraints determine is not read).
#[inline]
pub fn initial_state(p: &Params) -> Result<[f64; N + NU], Singular> {
    let u = speeds(p, 0.0, &INITIAL_COORDINATES, &INITIAL_RATES)?;
    let mut state = [0.0; N + NU];
    state[..N].copy_from_slice(&INITIAL_COORDINATES);
    state[N..].copy_from_slice(&u);
    Ok(state)
}
",
        );
        let residuals: Vec<String> = (1..=k.holonomic.tape.outputs.len())
            .map(|i| format!("c{i}"))
            .collect();
        if residuals.is_empty() {
            self.line("/// The model keeps no holonomic constraint implicit: no residuals.");
            self.line("#[inline]");
            self.line("pub fn constraint_residuals(_p: &Params, _t: f64, _q: &[f64; N], _u: &[f64; NU]) -> [f64; 0] {");
            self.line("    []");
            self.line("}");
            self.line("");
            return;
        }
        self.function(
            "The residuals f(q, t) of the holonomic constraints kept implicit, zero on the motion:",
            "constraint_residuals",
            &format!("[f64; {}]", residuals.len()),
            &k.holonomic,
            &residuals,
            Shape::Array,
        );
    }

    fn rhs_in_speeds(&mut self) {
        let n = self.program.coordinates.len();
        let m = self.state.hints.len();
        let q: Vec<String> = (0..n).map(|i| format!("state[{i}]")).collect();
        let u: Vec<String> = (0..m).map(|i| format!("state[{}]", n + i)).collect();
        let out: Vec<String> = (0..n)
            .map(|i| format!("qd[{i}]"))
            .chain((0..m).map(|i| format!("ud[{i}]")))
            .collect();
        self.line(&format!(
            "/// The right-hand side of the first-order system: d/dt [q, u] = [rates(q, u), u'].
#[inline]
pub fn rhs(p: &Params, t: f64, state: &[f64; N + NU]) -> Result<[f64; N + NU], Singular> {{
    let q = [{}];
    let u = [{}];
    let ud = accelerations(p, t, &q, &u)?;
    let qd = rates(p, t, &q, &u)?;
    Ok([{}])
}}
",
            q.join(", "),
            u.join(", "),
            out.join(", ")
        ));
    }

    fn always_singular(&mut self, doc: &str, name: &str, ty: &str) {
        self.line(&format!("/// {doc}"));
        self.line("#[inline]");
        self.line(&format!(
            "pub fn {name}(_p: &Params, _t: f64, _q: &[f64; N], _{}: &[f64; {}]) -> Result<{ty}, Singular> {{",
            self.state.name, self.state.len
        ));
        self.line("    Err(Singular { factor: \"det M\", coordinate_hint: None, value: 0.0 })");
        self.line("}");
        self.line("");
    }

    fn rhs(&mut self) {
        let n = self.program.coordinates.len();
        let q: Vec<String> = (0..n).map(|i| format!("state[{i}]")).collect();
        let qd: Vec<String> = (0..n).map(|i| format!("state[{}]", n + i)).collect();
        let out: Vec<String> = (0..n)
            .map(|i| format!("qd[{i}]"))
            .chain((0..n).map(|i| format!("qdd[{i}]")))
            .collect();
        self.line(&format!(
            "/// The right-hand side of the first-order system: d/dt [q, q'] = [q', q''].
#[inline]
pub fn rhs(p: &Params, t: f64, state: &[f64; 2 * N]) -> Result<[f64; 2 * N], Singular> {{
    let q = [{}];
    let qd = [{}];
    let qdd = accelerations(p, t, &q, &qd)?;
    Ok([{}])
}}
",
            q.join(", "),
            qd.join(", "),
            out.join(", ")
        ));
    }

    fn reactions(&mut self) {
        let p = self.program;
        let ty = format!("[f64; {}]", p.reaction_names.len());
        let summary = "The reaction components ([`REACTIONS`]), with q'' from the accelerations:";
        match &p.reactions {
            Some(f) => {
                let names = p.reaction_names.clone();
                let hints = self.state.derivatives.clone();
                self.function_with(
                    summary,
                    "reactions",
                    &format!("Result<{ty}, Singular>"),
                    f,
                    &names,
                    Shape::Ok,
                    &hints,
                )
            }
            None if p.reaction_names.is_empty() => {
                self.line("/// The model has no unknowns: no reaction components.");
                self.line("#[inline]");
                self.line(&format!(
                    "pub fn reactions(_p: &Params, _t: f64, _q: &[f64; N], _{}: &[f64; {}]) -> Result<{ty}, Singular> {{",
                    self.state.name, self.state.len
                ));
                self.line("    Ok([])");
                self.line("}");
                self.line("");
            }
            None => self.always_singular(
                "The mass matrix is singular at every state.",
                "reactions",
                &ty,
            ),
        }
    }

    fn function(
        &mut self,
        summary: &str,
        name: &str,
        ty: &str,
        f: &Function,
        outputs: &[String],
        shape: Shape<'_>,
    ) {
        self.function_with(summary, name, ty, f, outputs, shape, &[]);
    }

    #[allow(clippy::too_many_arguments)]
    fn function_with(
        &mut self,
        summary: &str,
        name: &str,
        ty: &str,
        f: &Function,
        outputs: &[String],
        shape: Shape<'_>,
        acceleration_names: &[String],
    ) {
        let program = self.program;
        let fields = self.fields;
        let r = reads(&[&f.tape]);
        // Accelerations read as inputs are solved first, from the state.
        let solved = r.accelerations;
        let (pn, tn, qn, qdn) = (
            unused("p", r.p || solved),
            unused("t", r.t || solved),
            unused("q", r.q || solved),
            unused(self.state.name, r.qd || solved),
        );
        let mut arguments = vec![pn.as_str(), tn.as_str(), qn.as_str(), qdn.as_str()];
        arguments.extend(self.state.reserved);
        let mut names = Namespace::for_locals(&arguments);
        let state = &self.state;
        let solved = solved.then(|| {
            let name = names.claim(match program.kinematics {
                None => "qdd",
                Some(_) => "ud",
            });
            let call = format!("let {name} = accelerations(p, t, q, {})?;", state.name);
            (name, call)
        });
        let acceleration_local = solved.as_ref().map(|(name, _)| name.as_str());
        let leaf = |l: Leaf| match l {
            Leaf::Parameter(i) => LeafText::Inline(format!("p.{}", fields.parameters[i])),
            Leaf::Derived(i) => LeafText::Inline(format!("p.{}", fields.derived[i])),
            Leaf::Coordinate(i) => LeafText::Local {
                hint: program.coordinates[i].clone(),
                init: format!("q[{i}]"),
            },
            Leaf::Rate(i) => LeafText::Local {
                hint: state.hints[i].clone(),
                init: format!("{}[{i}]", state.name),
            },
            Leaf::Time => LeafText::Inline("t".into()),
            Leaf::Acceleration(i) => LeafText::Local {
                hint: state.derivatives[i].clone(),
                init: format!(
                    "{}[{i}]",
                    acceleration_local.expect("a function reading the accelerations solves them")
                ),
            },
        };
        let on_failure = |g: &Guard, value: &str| {
            let factor = &program.singular_factors[g.factor];
            let hint = match &factor.coordinate {
                Some(c) => format!("Some({})", string_literal(c)),
                None => "None".into(),
            };
            format!(
                "return Err(Singular {{ factor: {}, coordinate_hint: {hint}, value: {value} }});",
                string_literal(&factor.source)
            )
        };
        let node_names = acceleration_nodes(f, acceleration_names);
        let printed = Printer {
            libm: self.options.libm,
            names: &mut names,
            leaf: &leaf,
            output_names: outputs,
            node_names: &node_names,
            on_failure: &on_failure,
        }
        .print(&f.tape);
        self.line(&format!("/// {summary}"));
        self.line("///");
        for e in &f.equations {
            self.line(&format!("/// - `{e}`"));
        }
        self.line("#[inline]");
        self.line("#[allow(non_snake_case)]");
        if program.kinematics.is_some() && !f.accelerations.is_empty() {
            // u' is computed first and the rest reads its nodes: a term of
            // the kinematics can be one of them again (the rolling ball's
            // x'' holds β'' and α'γ' cos β, which β'' is on the motion), a
            // subtraction of a value from itself, exact.
            self.line("#[allow(clippy::eq_op)]");
        }
        self.line(&format!(
            "pub fn {name}({pn}: &Params, {tn}: f64, {qn}: &[f64; N], {qdn}: &[f64; {}]) -> {ty} {{",
            self.state.len
        ));
        if let Some((_, call)) = &solved {
            self.line(&format!("    {call}"));
        }
        for l in printed.lines.iter().flat_map(|l| l.lines()) {
            self.line(&format!("    {l}"));
        }
        let body = match shape {
            Shape::Single => printed.outputs[0].clone(),
            Shape::Array => format!("[{}]", printed.outputs.join(", ")),
            Shape::Ok => format!("Ok([{}])", printed.outputs.join(", ")),
            Shape::Template(t) => {
                let mut s = t.to_string();
                for (k, o) in printed.outputs.iter().enumerate() {
                    s = s.replace(&format!("{{{k}}}"), o);
                }
                // Field init shorthand: `kinetic: kinetic` is `kinetic`.
                for field in ["kinetic", "potential"] {
                    s = s.replace(&format!("{field}: {field},"), &format!("{field},"));
                    s = s.replace(&format!("{field}: {field} "), &format!("{field} "));
                }
                s
            }
        };
        self.line(&format!("    {body}"));
        self.line("}");
        self.line("");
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
/// this state: a factor of a denominator (of det M, or of det W where the
/// speeds stop determining the rates) vanished.",
                factor: FACTOR,
                value: VALUE,
                message: "a denominator vanishes",
            },
            (true, true) => SingularDocs {
                summary: "The mass matrix or the kinematic equations are singular (or nearly) at
/// this state: a factor of a denominator (of det M, or of det W where the
/// speeds stop determining the rates) vanished, or the mass matrix is not
/// positive definite (a pivot of its Cholesky factorization vanished).",
                factor: "The factor, in the model's syntax (one of [`SINGULAR_FACTORS`]), or
    /// [`NOT_POSITIVE_DEFINITE`] or [`NOT_FINITE`].",
                value: "The factor's value (the pivot's) at this state.",
                message: "singular at this state",
            },
            (false, true) => SingularDocs {
                summary: "The mass matrix is singular (or nearly) at this state: it is not
/// positive definite, a pivot of its Cholesky factorization vanished; or an
/// entry of M or f, or a reaction's denominator, is not defined there.",
                factor: "What vanished: [`NOT_POSITIVE_DEFINITE`], [`NOT_FINITE`], or one of
    /// [`SINGULAR_FACTORS`] (a reaction's denominator).",
                value: "Its value at this state.",
                message: "the mass matrix is singular",
            },
            (false, false) => SingularDocs {
                summary: "The mass matrix is singular (or nearly) at this state: a factor of its
/// determinant, a denominator of the accelerations, vanished.",
                factor: FACTOR,
                value: VALUE,
                message: "the mass matrix is singular",
            },
        }
    }

    fn type_text(&self) -> String {
        let SingularDocs {
            summary,
            factor,
            value,
            message,
        } = self;
        format!(
            "/// {summary}
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Singular {{
    /// {factor}
    pub factor: &'static str,
    /// The coordinate the factor depends on, when it depends on one only.
    pub coordinate_hint: Option<&'static str>,
    /// {value}
    pub value: f64,
}}

impl core::fmt::Display for Singular {{
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {{
        write!(f, \"{message}: {{}} = {{:e}}\", self.factor, self.value)?;
        if let Some(q) = self.coordinate_hint {{
            write!(f, \" (at this value of {{q}})\")?;
        }}
        Ok(())
    }}
}}
"
        )
    }
}

/// How a function returns its outputs.
#[derive(Clone, Copy)]
enum Shape<'a> {
    /// The one output.
    Single,
    /// `[o0, o1, …]`.
    Array,
    /// `Ok([o0, o1, …])`.
    Ok,
    /// A template with `{k}` for output k.
    Template(&'a str),
}

/// The q'' nodes of a reactions tape, named `{coordinate}_ddot`.
fn acceleration_nodes(f: &Function, names: &[String]) -> Vec<(Node, String)> {
    f.accelerations
        .iter()
        .copied()
        .zip(names.iter().cloned())
        .collect()
}
