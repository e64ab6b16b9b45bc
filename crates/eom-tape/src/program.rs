//! The solver program of a derivation: every function the generated module
//! has, as a [`Tape`] over the state, and the constants its `Params`
//! precomputes, as a tape over the parameters.
//!
//! This is the data both back ends read: eom-emit's `rust_module` prints it
//! as Rust, and a simulator can evaluate the same tapes directly
//! ([`Tape::evaluate`]). All the functions of one program share one pool
//! of precomputed constants; each function's subexpressions are shared
//! within it (one DAG per function, so each function stays straight-line
//! code with no work it does not need).

use num_traits::{One, Zero};

use eom_cas::present::{Presenter, SymbolOrder};
use eom_cas::{Expr, Rational, Symbol};

use super::source::Solution;

use super::constants::{self, ConstantPool, Derived, SpeedInputs, StateInputs};
use super::dag::{Dag, Guard, Leaf, Node, Op, Signed, Tape};
use super::extract::{Denominator, Extractor};
use super::stems;

/// The relative size below which a denominator counts as zero: the value
/// of [`Op::Tolerance`] when a program is evaluated, and the generated
/// module's `SINGULAR_TOLERANCE`.
pub const SINGULAR_TOLERANCE: f64 = 1e-10;

/// A parameter of the program: a model parameter, or an initial value the
/// equations mention.
#[derive(Clone, Debug)]
pub struct Parameter {
    /// Its symbol.
    pub symbol: Symbol,
    /// Its unit, when the model gives units.
    pub unit: Option<String>,
    /// Its default (from `values`, or `initial`), when given.
    pub default: Option<Rational>,
}

/// A factor of a denominator whose vanishing makes a function fail.
#[derive(Clone, Debug)]
pub struct SingularFactor {
    /// The factor.
    pub factor: Expr,
    /// It in the model's syntax (`sin(theta)`).
    pub source: String,
    /// The coordinate it depends on, when only one.
    pub coordinate: Option<String>,
}

/// One function: its tape and, for each output, the equation it computes
/// in the model's syntax.
#[derive(Clone, Debug)]
pub struct Function {
    /// The computation.
    pub tape: Tape,
    /// `psi'' = …`, one per output.
    pub equations: Vec<String>,
    /// The nodes of q̈, when the function computes them first (the
    /// reactions do), in coordinate order; [`Leaf::Acceleration`] leaves
    /// when they are solved numerically before it runs.
    pub accelerations: Vec<Node>,
}

/// How a function reads the accelerations its values mention.
#[derive(Clone, Copy)]
enum AccelerationsIn<'e> {
    /// Its values mention none.
    None,
    /// Computed first from these closed forms.
    Solved(&'e [Expr]),
    /// Inputs ([`Leaf::Acceleration`]), this many, solved numerically from
    /// M and f by the caller.
    Inputs(usize),
}

/// The kinematics of a program whose state is (q, u), u the independent
/// speeds (chosen ones, `w1`, or the rates the constraints leave, `psi'`):
/// the kinematic equations q̇ = rates(q, u, t) the integration needs beside
/// u̇, and what a table reports of the coordinates' motion.
#[derive(Clone, Debug)]
pub struct Kinematics {
    /// The independent speeds' names, in state order: `w1`, or the rate
    /// `psi'` when the speeds are the coordinates' rates.
    pub speeds: Vec<String>,
    /// Whether the speeds are chosen (`speeds`), not rates.
    pub chosen: bool,
    /// q̇ = rates(q, u, t), one output per coordinate (a dependent rate
    /// from the constraints).
    pub rates: Function,
    /// q̈ in q, u and u̇, one output per coordinate, with u̇ computed
    /// first (or read as [`Leaf::Acceleration`] inputs when solved
    /// numerically).
    pub coordinate_accelerations: Function,
    /// The independent speeds from the coordinates and their rates,
    /// u = W(q, t)·q̇ + b(q, t): an initial state from initial rates. Its
    /// [`Leaf::Rate`]`(j)` is the rate q̇_j, not a speed.
    pub speeds_of_rates: Function,
    /// The residuals f(q, t) of the holonomic constraints kept implicit
    /// (`c1`, `c2`, …), zero on the motion.
    pub holonomic: Function,
}

/// The velocity constraints kept implicit, B(q, t)·u + b(q, t) = 0 over
/// every speed: the accelerations are solved with their multipliers,
/// [M −Bᵀ; B 0]·(u̇, λ) = (f, −c), c = Ḃ·u + ḃ from the rows' and offsets'
/// derivatives along the motion ([`Tape::tangent`]), and the dependent
/// speeds from the independent ones, B_d·u_d = −(B_i·u_i + b).
#[derive(Clone, Debug)]
pub struct ImplicitConstraints {
    /// Each row's dependent speed, an index into the state's speeds.
    pub dependent: Vec<usize>,
    /// B, row by row (one row per constraint, one column per speed).
    pub rows: Function,
    /// b, one output per constraint.
    pub offsets: Function,
    /// Ḃ and ḃ along the motion with the speeds held, as tapes
    /// ([`tangent_tape`](crate::tangent_tape)), for the generated Rust:
    /// when the speeds are the rates (q̇ is then the state's u), `None`
    /// with chosen speeds.
    pub rates: Option<(Function, Function)>,
}

/// Everything the generated module computes.
#[derive(Clone, Debug)]
pub struct Program {
    /// The model's title.
    pub title: String,
    /// The coordinates' names, in state order.
    pub coordinates: Vec<String>,
    /// The parameters, in declaration order (then initial values).
    pub parameters: Vec<Parameter>,
    /// The values `Params` precomputes.
    pub derived: Vec<Derived>,
    /// Computes the derived values from the parameters (its leaves are
    /// [`Leaf::Parameter`]; output `i` is derived value `i`).
    pub parameter_tape: Tape,
    /// The derived values in the model's syntax.
    pub derived_sources: Vec<String>,
    /// A name for each derived value, from its value (`C_over_A`), to be
    /// made unique.
    pub derived_names: Vec<String>,
    /// M(q), row by row.
    pub mass_matrix: Function,
    /// f(q, q̇).
    pub forcing: Function,
    /// det M, when the accelerations are solved in closed form.
    pub determinant: Option<Function>,
    /// q̈ in closed form, up to three speeds (beyond, M·q̈ = f is solved
    /// numerically).
    pub accelerations: Option<Function>,
    /// The unknowns' names.
    pub reaction_names: Vec<String>,
    /// The unknowns, with q̈ from the accelerations.
    pub reactions: Option<Function>,
    /// The first integrals.
    pub first_integrals: Function,
    /// T and V.
    pub energy: Function,
    /// The factors the guards check.
    pub singular_factors: Vec<SingularFactor>,
    /// The model's initial values [q, q̇] (with speeds, the state's speeds
    /// follow from them by [`Kinematics::speeds_of_rates`]).
    pub initial_state: Vec<Rational>,
    /// With speeds, the state is (q, u): the speeds, the kinematic
    /// equations and the constraints' residuals; `None` when the state is
    /// (q, q̇).
    pub kinematics: Option<Kinematics>,
    /// The velocity constraints kept implicit, when the derivation keeps
    /// them so.
    pub constraint: Option<ImplicitConstraints>,
}

impl Program {
    /// The derived constants (what `Params::new` computes) for parameter
    /// values given in the order of [`Program::parameters`].
    pub fn derived_values(&self, parameters: &[f64]) -> Vec<f64> {
        let mut values = Vec::new();
        let input = |l: Leaf| match l {
            Leaf::Parameter(i) => parameters[i],
            other => unreachable!("the parameter tape reads no {other:?}"),
        };
        self.parameter_tape
            .evaluate(&input, SINGULAR_TOLERANCE, &mut values)
            .expect("the parameter tape has no guards");
        self.parameter_tape
            .outputs
            .iter()
            .map(|o| values[o.index()])
            .collect()
    }

    /// Evaluates a function of the state, as the generated code does: its
    /// outputs, or the singular factor that vanished. `derived` comes
    /// from [`Program::derived_values`]; `qd` is the state's second half
    /// (the rates, or the speeds in a program with [`Kinematics`]);
    /// `scratch` is reused between calls.
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate(
        &self,
        function: &Function,
        parameters: &[f64],
        derived: &[f64],
        t: f64,
        q: &[f64],
        qd: &[f64],
        scratch: &mut Vec<f64>,
    ) -> Result<Vec<f64>, &SingularFactor> {
        self.evaluate_with_accelerations(function, parameters, derived, (t, q, qd), &[], scratch)
    }

    /// [`Program::evaluate`] for a function that reads the accelerations
    /// as inputs ([`Leaf::Acceleration`]), solved from M and f at the state
    /// (t, q, qd) by the caller.
    pub fn evaluate_with_accelerations(
        &self,
        function: &Function,
        parameters: &[f64],
        derived: &[f64],
        (t, q, qd): (f64, &[f64], &[f64]),
        accelerations: &[f64],
        scratch: &mut Vec<f64>,
    ) -> Result<Vec<f64>, &SingularFactor> {
        let input = |l: Leaf| match l {
            Leaf::Parameter(i) => parameters[i],
            Leaf::Derived(i) => derived[i],
            Leaf::Coordinate(i) => q[i],
            Leaf::Rate(i) => qd[i],
            Leaf::Time => t,
            // Missing accelerations (a caller of `evaluate` on a function
            // that reads them) poison the outputs rather than panic.
            Leaf::Acceleration(i) => accelerations.get(i).copied().unwrap_or(f64::NAN),
        };
        let tape = &function.tape;
        match tape.evaluate(&input, SINGULAR_TOLERANCE, scratch) {
            Ok(()) => Ok(tape.outputs.iter().map(|o| scratch[o.index()]).collect()),
            Err(g) => Err(&self.singular_factors[tape.guards[g].factor]),
        }
    }
}

/// Builds the program of a derivation (a single body's or a system's,
/// through [`Solution`]), its equations written as the documents write
/// them (the generated module's comments).
pub fn program<S: Solution + ?Sized>(d: &S) -> Program {
    build(d, true)
}

/// The same tapes, their equations written in the plain canonical form: for
/// an interpreter that runs the tapes and never prints the equations, this
/// skips choosing their printed shapes, most of the cost of [`program`].
pub fn evaluation_program<S: Solution + ?Sized>(d: &S) -> Program {
    build(d, false)
}

fn build<S: Solution + ?Sized>(d: &S, reading: bool) -> Program {
    let model = d.model();
    let coordinates: Vec<String> = model.coordinates.iter().map(|c| c.name.clone()).collect();
    let presenter = presenter_of(d);
    let shape_of = |e: &Expr| {
        if reading {
            presenter.present(e).shape
        } else {
            eom_cas::present::plain(e)
        }
    };
    let show = |e: &Expr| shape_of(e).to_string();
    // Singular factors name the configuration a simulation stops at: few,
    // and read by people, so always in the reading form.
    let show_factor = |e: &Expr| presenter.present(e).shape.to_string();
    let parameters = parameters_of(d);
    let symbols: Vec<Symbol> = parameters.iter().map(|p| p.symbol.clone()).collect();
    let solved = d.solved();
    // With speeds the state is (q, u): every expression is first written
    // in the speeds (no rate that is not a speed is left), and the tapes
    // read speed i as the state's (n + i)-th entry.
    let speeds = solved.speeds.as_ref();
    let speed_symbols = speeds.map(|s| (s.symbols(0), s.symbols(1)));
    let in_speeds = |e: &Expr| match speeds {
        Some(s) => s.in_speeds(e),
        None => e.clone(),
    };
    let mut builder = Builder {
        pool: ConstantPool::default(),
        symbols: &symbols,
        coordinates: &coordinates,
        speeds: speed_symbols.as_ref().map(|(u, du)| SpeedInputs {
            symbols: u,
            derivatives: du,
        }),
        singular_factors: Vec::new(),
        show: &show,
        show_factor: &show_factor,
    };
    // The size of M: one row per speed (per coordinate without speeds).
    let n = solved.forcing.len();
    let entries: Vec<Expr> = solved.mass_matrix.iter().flatten().map(in_speeds).collect();
    let mut mass_matrix = builder.function(&entries, false, AccelerationsIn::None, |k| {
        format!("M[{}][{}]", k / n, k % n)
    });
    let forcing_values: Vec<Expr> = solved.forcing.iter().map(in_speeds).collect();
    let mut forcing = builder.function(&forcing_values, false, AccelerationsIn::None, |i| {
        format!("f[{i}]")
    });
    let mut determinant = solved.determinant().map(|det| {
        builder.function(&[in_speeds(det)], false, AccelerationsIn::None, |_| {
            "det M".into()
        })
    });
    let speed_names: Vec<String> = match speeds {
        Some(s) => s
            .independent
            .iter()
            .map(|&i| primed(&s.definitions[i].name, s.definitions[i].order))
            .collect(),
        None => coordinates.iter().map(|c| primed(c, 1)).collect(),
    };
    let solved_accelerations: Option<Vec<Expr>> = solved
        .accelerations()
        .map(|acc| acc.iter().map(in_speeds).collect());
    let mut accelerations = solved_accelerations.as_ref().map(|acc| {
        builder.function(acc, true, AccelerationsIn::None, |i| {
            format!("{}'", speed_names[i])
        })
    });
    let reaction_names: Vec<String> = model.unknowns.iter().map(|u| u.name.clone()).collect();
    let accelerations_in = match &solved_accelerations {
        Some(acc) => AccelerationsIn::Solved(acc),
        None => AccelerationsIn::Inputs(n),
    };
    let mut reactions = d.reactions().map(|r| {
        let values: Vec<Expr> = r.iter().map(|(_, v)| in_speeds(v)).collect();
        builder.function(&values, true, accelerations_in, |i| {
            reaction_names[i].clone()
        })
    });
    let integrals: Vec<Expr> = d.integrals().into_iter().map(in_speeds).collect();
    let mut first_integrals = builder.function(&integrals, false, AccelerationsIn::None, |i| {
        format!("I{}", i + 1)
    });
    let energy = [
        in_speeds(d.kinetic_energy()),
        in_speeds(d.potential_energy()),
    ];
    let mut energy = builder.function(&energy, false, AccelerationsIn::None, |i| {
        ["T", "V"][i].into()
    });
    let mut kinematics =
        speeds.map(|s| kinematics_of(&mut builder, d, s, speed_names.clone(), accelerations_in));
    let mut constraint = solved.constraint.as_ref().map(|c| {
        let speed_count = n;
        let entries: Vec<Expr> = c
            .rows
            .iter()
            .flat_map(|r| r.coefficients.iter().map(in_speeds))
            .collect();
        let offsets: Vec<Expr> = c.rows.iter().map(|r| in_speeds(&r.offset)).collect();
        let rows = builder.function(&entries, false, AccelerationsIn::None, |k| {
            format!("B[{}][{}]", k / speed_count, k % speed_count)
        });
        let offsets = builder.function(&offsets, false, AccelerationsIn::None, |i| {
            format!("b[{i}]")
        });
        let speeds_are_rates =
            speeds.is_some_and(|s| !s.chosen) && speed_names.len() == coordinates.len();
        let rates = speeds_are_rates.then(|| {
            (
                rate_function(&rows, |k| {
                    format!("B'[{}][{}]", k / speed_count, k % speed_count)
                }),
                rate_function(&offsets, |i| format!("b'[{i}]")),
            )
        });
        ImplicitConstraints {
            dependent: c.dependent.clone(),
            rows,
            offsets,
            rates,
        }
    });
    let Builder {
        mut pool,
        singular_factors,
        ..
    } = builder;
    let mut functions: Vec<&mut Function> = [
        Some(&mut mass_matrix),
        Some(&mut forcing),
        determinant.as_mut(),
        accelerations.as_mut(),
        reactions.as_mut(),
        Some(&mut first_integrals),
        Some(&mut energy),
    ]
    .into_iter()
    .flatten()
    .chain(kinematics.iter_mut().flat_map(|k| {
        [
            Some(&mut k.rates),
            Some(&mut k.coordinate_accelerations),
            Some(&mut k.speeds_of_rates),
            Some(&mut k.holonomic),
        ]
        .into_iter()
        .flatten()
    }))
    .chain(constraint.iter_mut().flat_map(|c| {
        let rates = c.rates.as_mut().map(|(b, o)| [b, o]);
        [&mut c.rows, &mut c.offsets]
            .into_iter()
            .chain(rates.into_iter().flatten())
    }))
    .collect();
    prune_constants(&mut pool, &mut functions);
    let derived = pool.values().to_vec();
    let (dag, outputs) = constants::parameter_tape(&symbols, &derived);
    let (derived_sources, derived_names) = derived
        .iter()
        .map(|v| match v {
            Derived::Constant(e) => {
                let shape = shape_of(e);
                let name = stems::name_of_shape(&shape).unwrap_or_else(|| "k".into());
                (shape.to_string(), name)
            }
            Derived::Threshold(cs) => {
                let terms: Vec<String> = cs.iter().map(|c| format!("|{}|", show(c))).collect();
                let source = format!("tolerance*({})", terms.join(" + "));
                (source, "singular_threshold".into())
            }
        })
        .unzip();
    Program {
        title: model.title.clone(),
        derived_names,
        initial_state: initial_state(d, &coordinates),
        coordinates,
        parameters,
        derived,
        parameter_tape: Tape {
            dag,
            outputs,
            guards: Vec::new(),
        },
        derived_sources,
        mass_matrix,
        forcing,
        determinant,
        accelerations,
        reaction_names,
        reactions,
        first_integrals,
        energy,
        singular_factors,
        kinematics,
        constraint,
    }
}

/// The function of a tape's rate of change along the motion: each
/// coordinate at its rate (the state's speed of the same index: the speeds
/// are the rates), time at 1, the speeds and parameters held.
fn rate_function(f: &Function, name: impl Fn(usize) -> String) -> Function {
    let direction = |leaf: Leaf| match leaf {
        Leaf::Coordinate(i) => crate::Motion::Leaf(Leaf::Rate(i)),
        Leaf::Time => crate::Motion::Unit,
        _ => crate::Motion::Held,
    };
    let tape = crate::tangent_tape(&f.tape, &direction);
    Function {
        equations: (0..tape.outputs.len())
            .map(|i| {
                let of = f.equations[i].split(" = ").next().unwrap_or_default();
                format!("{} = d/dt {of}", name(i))
            })
            .collect(),
        tape,
        accelerations: Vec::new(),
    }
}

/// `name` with `order` primes (`psi'`).
fn primed(name: &str, order: u32) -> String {
    format!("{name}{}", "'".repeat(order as usize))
}

/// The functions of a state (q, u): the kinematic equations, the
/// coordinates' accelerations, the speeds from the rates and the
/// holonomic constraints' residuals.
fn kinematics_of<S: Solution + ?Sized>(
    builder: &mut Builder<'_>,
    d: &S,
    speeds: &eom_mech::speeds::Speeds,
    names: Vec<String>,
    accelerations: AccelerationsIn<'_>,
) -> Kinematics {
    let model = d.model();
    let coordinate = |j: usize| model.coordinates[j].name.clone();
    let rate_values: Vec<Expr> = speeds.rates.iter().map(|e| speeds.in_speeds(e)).collect();
    // A rate divides by det W (Euler angles' sin θ): guarded, so that a
    // run stops where the speeds stop determining the rates.
    let rates = builder.function(&rate_values, true, AccelerationsIn::None, |j| {
        primed(&coordinate(j), 1)
    });
    let values: Vec<Expr> = speeds
        .accelerations()
        .iter()
        .map(|e| speeds.in_speeds(e))
        .collect();
    let coordinate_accelerations =
        builder.function(&values, true, accelerations, |j| primed(&coordinate(j), 2));
    // The definitions are in q and q̇: this one function reads the state's
    // second half as the rates.
    let definitions: Vec<Expr> = speeds
        .independent
        .iter()
        .map(|&i| speeds.definitions[i].definition.clone())
        .collect();
    let in_speeds = builder.speeds.take();
    let speeds_of_rates = builder.function(&definitions, true, AccelerationsIn::None, |i| {
        names[i].clone()
    });
    builder.speeds = in_speeds;
    let residuals: Vec<Expr> = model
        .constrained
        .iter()
        .flat_map(|c| c.holonomic.iter().map(|h| h.residual.clone()))
        .collect();
    let holonomic = builder.function(&residuals, false, AccelerationsIn::None, |i| {
        format!("c{}", i + 1)
    });
    Kinematics {
        speeds: names,
        chosen: speeds.chosen,
        rates,
        coordinate_accelerations,
        speeds_of_rates,
        holonomic,
    }
}

/// The reading presenter in the model's declaration order.
fn presenter_of<S: Solution + ?Sized>(d: &S) -> Presenter {
    let m = d.model();
    let names: Vec<&str> = m
        .coordinates
        .iter()
        .chain(&m.parameters)
        .chain(&m.unknowns)
        .map(|x| x.name.as_str())
        .collect();
    Presenter::new(SymbolOrder::new(names))
}

/// The model's parameters, then the initial values any output mentions.
fn parameters_of<S: Solution + ?Sized>(d: &S) -> Vec<Parameter> {
    let m = d.model();
    let mut out: Vec<Parameter> = m
        .parameters
        .iter()
        .map(|p| Parameter {
            symbol: Symbol::param(&p.name),
            unit: p.dimension.as_ref().map(|u| u.to_string()),
            default: m
                .values
                .iter()
                .find(|(n, _)| *n == p.name)
                .map(|(_, v)| v.clone()),
        })
        .collect();
    let s = d.solved();
    let reactions = d.reactions().unwrap_or_default();
    let mut mentioned: Vec<Symbol> = s
        .mass_matrix
        .iter()
        .flatten()
        .chain(&s.forcing)
        .chain(s.determinant())
        .chain(s.accelerations().into_iter().flatten())
        .chain(reactions.iter().map(|(_, v)| *v))
        .chain(d.integrals())
        .chain([d.kinetic_energy(), d.potential_energy()])
        .chain(s.speeds.iter().flat_map(|u| {
            u.rates
                .iter()
                .chain(u.accelerations())
                .chain(u.definitions.iter().map(|d| &d.definition))
        }))
        .chain(
            m.constrained
                .iter()
                .flat_map(|c| c.holonomic.iter().map(|h| &h.residual)),
        )
        .flat_map(Expr::symbols)
        .filter(|s| matches!(s, Symbol::Initial { .. }))
        .collect();
    mentioned.sort();
    mentioned.dedup();
    for s in mentioned {
        let Symbol::Initial { name, order } = &s else {
            continue;
        };
        let default = m
            .initial
            .iter()
            .find(|(q, _)| *q == Symbol::coord(name, *order))
            .map(|(_, v)| v.clone())
            .unwrap_or_else(Rational::zero);
        out.push(Parameter {
            symbol: s.clone(),
            unit: None,
            default: Some(default),
        });
    }
    out
}

fn initial_state<S: Solution + ?Sized>(d: &S, coordinates: &[String]) -> Vec<Rational> {
    (0..2)
        .flat_map(|order| {
            coordinates.iter().map(move |c| {
                d.model()
                    .initial
                    .iter()
                    .find(|(q, _)| *q == Symbol::coord(c, order))
                    .map(|(_, v)| v.clone())
                    .unwrap_or_else(Rational::zero)
            })
        })
        .collect()
}

/// Drops the constants no function uses (trial builds leave some behind)
/// and renumbers the rest.
fn prune_constants(pool: &mut ConstantPool, functions: &mut [&mut Function]) {
    let mut used = vec![false; pool.values().len()];
    for f in functions.iter() {
        let live = f.tape.live();
        for (op, l) in f.tape.dag.ops().iter().zip(&live) {
            if let (Op::Leaf(Leaf::Derived(i)), true) = (op, l) {
                used[*i] = true;
            }
        }
    }
    let map = pool.retain(&used);
    for f in functions.iter_mut() {
        f.tape.dag.map_leaves(|l| match l {
            // A dead leaf keeps an index that is never read.
            Leaf::Derived(i) => Leaf::Derived(map[i].unwrap_or(0)),
            other => other,
        });
    }
}

struct Builder<'a> {
    pool: ConstantPool,
    symbols: &'a [Symbol],
    coordinates: &'a [String],
    /// The speeds, when the state's second half is them.
    speeds: Option<SpeedInputs<'a>>,
    singular_factors: Vec<SingularFactor>,
    show: &'a dyn Fn(&Expr) -> String,
    show_factor: &'a dyn Fn(&Expr) -> String,
}

impl Builder<'_> {
    /// The function computing `values`, each documented as
    /// `name(i) = value`.
    fn function(
        &mut self,
        values: &[Expr],
        guarded: bool,
        accelerations: AccelerationsIn<'_>,
        name: impl Fn(usize) -> String,
    ) -> Function {
        let (tape, accelerations) = self.tape(values, guarded, accelerations);
        Function {
            tape,
            accelerations,
            equations: values
                .iter()
                .enumerate()
                .map(|(i, e)| format!("{} = {}", name(i), (self.show)(e)))
                .collect(),
        }
    }

    /// The tape of `values`; with `guarded`, every denominator that can
    /// vanish is checked; with `accelerations`, those are computed first
    /// (guarded) and q̈ is read from them; returns the nodes of q̈ too.
    fn tape(
        &mut self,
        values: &[Expr],
        guarded: bool,
        accelerations: AccelerationsIn<'_>,
    ) -> (Tape, Vec<Node>) {
        let mut dag = Dag::new();
        let mut guards = Vec::new();
        let mut inputs = StateInputs {
            parameters: self.symbols,
            coordinates: self.coordinates,
            pool: &mut self.pool,
            accelerations: None,
            speeds: self.speeds,
        };
        let mut x = Extractor::new(&mut dag, &mut inputs);
        let mut requests: Vec<Denominator> = Vec::new();
        match accelerations {
            AccelerationsIn::None => {}
            AccelerationsIn::Solved(acc) => {
                let mut nodes = Vec::new();
                for e in acc {
                    let (v, dens) = x.expr(e);
                    requests.extend(dens);
                    nodes.push(Signed::plus(x.dag.materialize(v)));
                }
                x.inputs.accelerations = Some(nodes);
            }
            AccelerationsIn::Inputs(n) => {
                let nodes = (0..n)
                    .map(|i| Signed::plus(x.dag.leaf(Leaf::Acceleration(i))))
                    .collect();
                x.inputs.accelerations = Some(nodes);
            }
        }
        let mut outputs = Vec::new();
        for e in values {
            let (v, dens) = x.expr(e);
            if guarded {
                requests.extend(dens);
            }
            outputs.push(x.dag.materialize(v));
        }
        let mut checked: Vec<(Node, Node, Expr)> = Vec::new();
        for d in requests {
            if checked.iter().any(|(n, _, _)| *n == d.node.node) {
                continue;
            }
            let threshold = threshold(&mut x, &d);
            checked.push((d.node.node, threshold, d.factor));
        }
        let acceleration_nodes: Vec<Node> = inputs
            .accelerations
            .iter()
            .flatten()
            .map(|s| s.node)
            .collect();
        for (node, threshold, factor) in checked {
            let factor = self.factor_index(&factor);
            guards.push(Guard {
                node,
                threshold,
                factor,
            });
        }
        let tape = Tape {
            dag,
            outputs,
            guards,
        };
        (tape, acceleration_nodes)
    }

    fn factor_index(&mut self, factor: &Expr) -> usize {
        if let Some(i) = self
            .singular_factors
            .iter()
            .position(|f| f.factor.equals(factor) || f.factor.equals(&factor.neg()))
        {
            return i;
        }
        let coordinates: Vec<&String> = self
            .coordinates
            .iter()
            .filter(|c| factor.mentions(&Symbol::coord(c, 0)))
            .collect();
        self.singular_factors.push(SingularFactor {
            factor: factor.clone(),
            source: (self.show_factor)(factor),
            coordinate: match coordinates.as_slice() {
                [c] => Some((*c).clone()),
                _ => None,
            },
        });
        self.singular_factors.len() - 1
    }
}

/// The node of `tolerance · scale` for a denominator: a precomputed
/// constant when its monomials are bounded, else computed from the state.
fn threshold(x: &mut Extractor<'_, StateInputs<'_>>, d: &Denominator) -> Node {
    if d.terms
        .iter()
        .all(|(m, _)| constants::is_bounded(m.factors()))
    {
        let coefficients: Vec<Expr> = d
            .terms
            .iter()
            .map(|(_, c)| constants::normalize_sign(c).0)
            .collect();
        if let [c] = coefficients.as_slice() {
            if c.as_rational().is_some_and(|r| r.is_one()) {
                return x.dag.add_op(Op::Tolerance);
            }
        }
        let i = x.inputs.pool.intern(Derived::Threshold(coefficients));
        return x.dag.leaf(Leaf::Derived(i));
    }
    let mut scale: Option<Node> = None;
    for term in &d.terms {
        let v: Signed = x.polynomial_terms(std::slice::from_ref(term));
        let magnitude = x.dag.add_op(Op::Abs(v.node));
        scale = Some(match scale {
            None => magnitude,
            Some(s) => x.dag.add_op(Op::Add(s, magnitude)),
        });
    }
    let tolerance = x.dag.add_op(Op::Tolerance);
    x.dag
        .add_op(Op::Mul(tolerance, scale.expect("a denominator has a term")))
}
