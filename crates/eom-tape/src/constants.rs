//! Constants: what the generated `Params` precomputes once per parameter
//! set, and the inputs the extraction reads.
//!
//! Every coefficient of an equation that depends on parameters only
//! (`C/A`, `(A − C)/A`, `m g l/A`) becomes one field of `Params`, computed
//! in its constructor; a coefficient and its negation share a field (the
//! sign goes into the subtraction that uses it). So are the thresholds of
//! the singularity checks: the tolerance times the scale of a denominator,
//! `Σ|kᵢ|` when its monomials are bounded (sin and cos only).
//!
//! [`StateInputs`] is what a function of the state reads (parameters and
//! precomputed constants, coordinates, rates, time, and, for the
//! reactions, the accelerations it has just computed); [`ParameterInputs`]
//! is what the `Params` constructor reads (the raw parameters).

use std::collections::HashMap;

use num_traits::Signed as _;

use eom_cas::{Atom, Expr, Symbol};

use super::dag::{Dag, Leaf, Node, Op, Signed};
use super::extract::{Extractor, Inputs};

/// A value `Params` precomputes.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Derived {
    /// A constant coefficient, sign-normalized.
    Constant(Expr),
    /// `tolerance · Σ|cᵢ|`, the threshold below which a denominator with
    /// these coefficients (and bounded monomials) counts as zero.
    Threshold(Vec<Expr>),
}

/// The derived values, in creation order.
#[derive(Clone, Debug, Default)]
pub struct ConstantPool {
    values: Vec<Derived>,
    index: HashMap<Derived, usize>,
}

impl ConstantPool {
    /// The values, in order.
    pub fn values(&self) -> &[Derived] {
        &self.values
    }

    /// The index of a value, added when new.
    pub fn intern(&mut self, d: Derived) -> usize {
        if let Some(i) = self.index.get(&d) {
            return *i;
        }
        let i = self.values.len();
        self.index.insert(d.clone(), i);
        self.values.push(d);
        i
    }

    /// Keeps only the values in `used` (by old index), in their order;
    /// returns the new index of each old one.
    pub fn retain(&mut self, used: &[bool]) -> Vec<Option<usize>> {
        let mut map = Vec::with_capacity(self.values.len());
        let mut kept = Vec::new();
        for (i, v) in self.values.drain(..).enumerate() {
            if used.get(i).copied().unwrap_or(false) {
                map.push(Some(kept.len()));
                kept.push(v);
            } else {
                map.push(None);
            }
        }
        self.index = kept
            .iter()
            .enumerate()
            .map(|(i, v)| (v.clone(), i))
            .collect();
        self.values = kept;
        map
    }
}

/// `c` as a sign and a value whose first canonical term is positive.
pub fn normalize_sign(c: &Expr) -> (Expr, bool) {
    match c.numerator().terms().first() {
        Some(t) if t.coef.is_negative() => (c.neg(), true),
        _ => (c.clone(), false),
    }
}

/// The inputs of a function of the state.
pub struct StateInputs<'a> {
    /// The program's parameter symbols (parameters, then initial values).
    pub parameters: &'a [Symbol],
    /// The coordinates' names.
    pub coordinates: &'a [String],
    /// Where precomputed constants go.
    pub pool: &'a mut ConstantPool,
    /// The nodes of q̈ (of u̇ with speeds), once computed (for the
    /// reactions).
    pub accelerations: Option<Vec<Signed>>,
    /// With speeds: the state's second half is the independent speeds, not
    /// the rates.
    pub speeds: Option<SpeedInputs<'a>>,
}

/// The independent speeds of a state (q, u): speed `i` is [`Leaf::Rate`]`(i)`
/// and its derivative the i-th solved acceleration, whether it is a chosen
/// speed (`w1`, `w1'`) or a coordinate's rate (`psi'`, `psi''`).
#[derive(Clone, Copy)]
pub struct SpeedInputs<'a> {
    /// The speeds' symbols (order 0 of the speed).
    pub symbols: &'a [Symbol],
    /// Their derivatives' symbols.
    pub derivatives: &'a [Symbol],
}

impl StateInputs<'_> {
    fn coordinate(&self, name: &str) -> usize {
        self.coordinates
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("`{name}` is not a coordinate"))
    }
}

impl StateInputs<'_> {
    /// An input of a state (q, u): a coordinate, a speed, a speed's
    /// derivative or the time. Every rate that is not a speed was written
    /// in the speeds before (a dependent rate, a chosen speed's q̇).
    fn in_speeds(&self, dag: &mut Dag, speeds: SpeedInputs<'_>, symbol: &Symbol) -> Signed {
        if let Some(i) = speeds.symbols.iter().position(|s| s == symbol) {
            return Signed::plus(dag.leaf(Leaf::Rate(i)));
        }
        if let Some(i) = speeds.derivatives.iter().position(|s| s == symbol) {
            return self
                .accelerations
                .as_ref()
                .expect("accelerations are computed before they are used")[i];
        }
        let leaf = match symbol {
            Symbol::Coord { name, order: 0 } => Leaf::Coordinate(self.coordinate(name)),
            Symbol::Time => Leaf::Time,
            other => panic!("`{other}` is not an input of the state (q, u)"),
        };
        Signed::plus(dag.leaf(leaf))
    }
}

impl Inputs for StateInputs<'_> {
    fn is_constant(&self, atom: &Atom) -> bool {
        atom.is_constant()
    }

    fn symbol(&mut self, dag: &mut Dag, symbol: &Symbol) -> Signed {
        if let Some(speeds) = self.speeds {
            return self.in_speeds(dag, speeds, symbol);
        }
        let leaf = match symbol {
            Symbol::Coord { name, order: 0 } => Leaf::Coordinate(self.coordinate(name)),
            Symbol::Coord { name, order: 1 } => Leaf::Rate(self.coordinate(name)),
            Symbol::Coord { name, order: 2 } => {
                let i = self.coordinate(name);
                return self
                    .accelerations
                    .as_ref()
                    .expect("accelerations are computed before they are used")[i];
            }
            Symbol::Time => Leaf::Time,
            other => panic!("`{other}` is not an input of the state"),
        };
        Signed::plus(dag.leaf(leaf))
    }

    fn constant(&mut self, dag: &mut Dag, value: &Expr) -> Signed {
        let (positive, negative) = normalize_sign(value);
        let node = match positive.as_symbol() {
            Some(Symbol::Pi) => dag.add_op(Op::Pi),
            Some(s) if self.parameters.contains(s) => {
                let i = self.parameters.iter().position(|p| p == s).expect("found");
                dag.leaf(Leaf::Parameter(i))
            }
            _ => {
                let i = self.pool.intern(Derived::Constant(positive));
                dag.leaf(Leaf::Derived(i))
            }
        };
        Signed { node, negative }
    }
}

/// The inputs of the `Params` constructor: the raw parameters.
pub struct ParameterInputs<'a> {
    /// The program's parameter symbols.
    pub parameters: &'a [Symbol],
}

impl Inputs for ParameterInputs<'_> {
    fn is_constant(&self, _: &Atom) -> bool {
        false
    }

    fn symbol(&mut self, dag: &mut Dag, symbol: &Symbol) -> Signed {
        if *symbol == Symbol::Pi {
            return Signed::plus(dag.add_op(Op::Pi));
        }
        let i = self
            .parameters
            .iter()
            .position(|p| p == symbol)
            .unwrap_or_else(|| panic!("`{symbol}` is not a parameter"));
        Signed::plus(dag.leaf(Leaf::Parameter(i)))
    }

    fn constant(&mut self, _: &mut Dag, value: &Expr) -> Signed {
        unreachable!("every atom is an input here, so `{value}` has no constant coefficient")
    }
}

/// Builds the derived values from the raw parameters: one output per
/// value, in order.
pub fn parameter_tape(parameters: &[Symbol], derived: &[Derived]) -> (Dag, Vec<Node>) {
    let mut dag = Dag::new();
    let mut inputs = ParameterInputs { parameters };
    let mut outputs = Vec::new();
    let mut x = Extractor::new(&mut dag, &mut inputs);
    for d in derived {
        let node = match d {
            Derived::Constant(value) => {
                let (v, _) = x.expr(value);
                x.dag.materialize(v)
            }
            Derived::Threshold(coefficients) => {
                let mut scale: Option<Node> = None;
                for c in coefficients {
                    let (v, _) = x.expr(c);
                    let magnitude = match c.as_rational() {
                        Some(_) => v.node,
                        None => x.dag.add_op(Op::Abs(v.node)),
                    };
                    scale = Some(match scale {
                        None => magnitude,
                        Some(s) => x.dag.add_op(Op::Add(s, magnitude)),
                    });
                }
                let tolerance = x.dag.add_op(Op::Tolerance);
                let scale = scale.expect("a denominator has a term");
                x.dag.add_op(Op::Mul(tolerance, scale))
            }
        };
        outputs.push(node);
    }
    (dag, outputs)
}

/// Whether every atom of the monomial is a sine or cosine (so its
/// magnitude is at most one).
pub fn is_bounded(factors: &[(Atom, i32)]) -> bool {
    factors
        .iter()
        .all(|(a, k)| *k > 0 && matches!(a, Atom::Sin(_) | Atom::Cos(_)))
}
