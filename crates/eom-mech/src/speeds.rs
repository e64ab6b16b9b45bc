//! Chosen generalized speeds: u = W(q, t)·q̇ + b(q, t), and the kinematic
//! differential equations q̇ = W⁻¹·(u − b) that replace the rates in every
//! velocity, so that Kane's method differentiates in the speeds.
//!
//! A speed is written as a time-dependent symbol of its own name
//! (`Symbol::Coord { name: "w1", order }`): its derivative is its rate
//! (ẇ₁), exactly as for a coordinate, so the CAS needs no new atom. The
//! speeds and the coordinates share one namespace (the checker sees to
//! it), so the two kinds never collide. Without a `speeds` statement there
//! is no [`Speeds`]: the speeds are the rates and nothing is replaced.

use eom_cas::{solve_linear, Expr, Factored, Symbol};
use eom_frames::{FrameTree, Vector};
use std::sync::OnceLock;
use thiserror::Error;

use crate::model::Model;

/// One chosen speed: its name and its definition in q, q̇ and t.
#[derive(Clone, Debug)]
pub struct SpeedDefinition {
    /// Its name (`w1`), or the coordinate's whose rate it is.
    pub name: String,
    /// Its definition, with every derived quantity evaluated.
    pub definition: Expr,
    /// The order of its own symbol: 0 for a chosen speed, 1 for a
    /// coordinate's rate.
    pub order: u32,
}

impl SpeedDefinition {
    /// A chosen speed `name = definition`.
    pub fn chosen(name: &str, definition: Expr) -> SpeedDefinition {
        SpeedDefinition {
            name: name.to_string(),
            definition,
            order: 0,
        }
    }

    /// The speed (order 0) or its `order`-th derivative.
    pub fn symbol(&self, order: u32) -> Symbol {
        Symbol::coord(&self.name, self.order + order)
    }
}

/// Why the speeds' definitions do not define speeds.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum SpeedError {
    /// A definition that is not linear in the rates (or mentions an
    /// acceleration).
    #[error("speed `{0}` is not linear in the coordinates' rates")]
    NotLinear(String),
    /// W is singular for every configuration.
    #[error("the speeds do not determine the rates: det W = 0 for every configuration ({0})")]
    Singular(String),
}

impl SpeedError {
    /// The index of the speed the error is about, when it is about one.
    pub fn speed(&self, speeds: &[SpeedDefinition]) -> Option<usize> {
        match self {
            SpeedError::NotLinear(name) => speeds.iter().position(|s| &s.name == name),
            SpeedError::Singular(_) => None,
        }
    }
}

/// The chosen speeds and the kinematic differential equations.
#[derive(Clone, Debug)]
pub struct Speeds {
    /// The definitions, in the statement's order.
    pub definitions: Vec<SpeedDefinition>,
    /// W: `matrix[i][j] = ∂uᵢ/∂q̇ⱼ`.
    pub matrix: Vec<Vec<Expr>>,
    /// det W, factored: where the speeds stop determining the rates.
    pub determinant_factors: Factored,
    /// q̇ⱼ in the speeds, in coordinate order.
    pub rates: Vec<Expr>,
    /// q̈ⱼ in the speeds and their rates, in coordinate order, computed
    /// when first asked for ([`Speeds::accelerations`]): with constraints
    /// they differentiate the dependent speeds' rational functions, which
    /// a derivation in the speeds never needs.
    accelerations: OnceLock<Vec<Expr>>,
    /// Whether the speeds are chosen (`speeds`), not the rates.
    pub chosen: bool,
    /// The indices of the independent speeds in [`Speeds::definitions`].
    pub independent: Vec<usize>,
    /// Each dependent speed's index, with its value in the independent
    /// speeds (and q, t).
    pub dependent: Vec<(usize, Expr)>,
    coordinates: Vec<String>,
}

impl Speeds {
    /// Reads W and b off the definitions and inverts them.
    pub fn new(model: &Model, definitions: Vec<SpeedDefinition>) -> Result<Speeds, SpeedError> {
        let rates = model.coordinate_symbols(1);
        let accelerations = model.coordinate_symbols(2);
        let mut matrix = Vec::new();
        let mut right = Vec::new();
        for d in &definitions {
            let not_linear = || SpeedError::NotLinear(d.name.clone());
            if accelerations.iter().any(|a| d.definition.mentions(a)) {
                return Err(not_linear());
            }
            let (row, offset) = d.definition.linear_split(&rates).ok_or_else(not_linear)?;
            if row.iter().any(|w| rates.iter().any(|r| w.mentions(r))) {
                return Err(not_linear());
            }
            matrix.push(row);
            right.push(Expr::coord(&d.name, 0).sub(&offset));
        }
        let determinant = eom_cas::determinant(&matrix);
        let determinant_factors = determinant.factored();
        let solved_rates = solve_linear(&matrix, &right).map_err(|_| {
            SpeedError::Singular(
                definitions
                    .iter()
                    .map(|d| d.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            )
        })?;
        let speeds = Speeds {
            coordinates: model.coordinates.iter().map(|c| c.name.clone()).collect(),
            chosen: true,
            independent: (0..definitions.len()).collect(),
            dependent: Vec::new(),
            definitions,
            matrix,
            determinant_factors,
            rates: solved_rates,
            accelerations: OnceLock::new(),
        };
        Ok(speeds)
    }

    /// The coordinates' rates as the speeds: u = q̇, W the identity.
    pub fn rates(model: &Model) -> Speeds {
        let definitions: Vec<SpeedDefinition> = model
            .coordinates
            .iter()
            .map(|c| SpeedDefinition {
                name: c.name.clone(),
                definition: Expr::coord(&c.name, 1),
                order: 1,
            })
            .collect();
        let n = definitions.len();
        let identity = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| if i == j { Expr::one() } else { Expr::zero() })
                    .collect()
            })
            .collect();
        Speeds {
            rates: model
                .coordinate_symbols(1)
                .into_iter()
                .map(Expr::symbol)
                .collect(),
            accelerations: OnceLock::new(),
            coordinates: model.coordinates.iter().map(|c| c.name.clone()).collect(),
            matrix: identity,
            determinant_factors: Expr::one().factored(),
            chosen: false,
            independent: (0..n).collect(),
            dependent: Vec::new(),
            definitions,
        }
    }

    /// The speeds with `dependent` (an index into the definitions, its
    /// value in the other speeds) eliminated from the rates.
    pub fn constrained(mut self, dependent: Vec<(usize, Expr)>) -> Speeds {
        let symbols: Vec<Symbol> = self.definitions.iter().map(|d| d.symbol(0)).collect();
        let replace = |e: &Expr| {
            e.substitute(&|s| {
                let i = symbols.iter().position(|u| u == s)?;
                dependent
                    .iter()
                    .find(|(k, _)| *k == i)
                    .map(|(_, v)| v.clone())
            })
            .expect("a dependent speed's value divides by nothing")
        };
        self.rates = self.rates.iter().map(replace).collect();
        self.independent = (0..self.definitions.len())
            .filter(|i| dependent.iter().all(|(k, _)| k != i))
            .collect();
        self.dependent = dependent;
        self.accelerations = OnceLock::new();
        self
    }

    /// q̈ⱼ in the speeds and their rates, in coordinate order: the time
    /// derivatives of the rates.
    pub fn accelerations(&self) -> &[Expr] {
        self.accelerations.get_or_init(|| {
            self.rates
                .iter()
                .map(|r| self.in_rates_of_speeds(&r.dt()))
                .collect()
        })
    }

    /// `e` (in q, q̇, u and u̇) with every rate q̇ written in the speeds;
    /// an acceleration q̈ is left as it is.
    fn in_rates_of_speeds(&self, e: &Expr) -> Expr {
        e.substitute(&|s| match s {
            Symbol::Coord { name, order: 1 } => {
                let j = self
                    .coordinates
                    .iter()
                    .position(|c| c.as_str() == name.as_ref())?;
                Some(self.rates[j].clone())
            }
            _ => None,
        })
        .expect("the rates' denominators are factors of det W, which is not identically zero")
    }

    /// q̇ of the coordinate `name`, in the speeds; `None` for a name that is
    /// no coordinate.
    pub fn rate_of_coordinate(&self, name: &str) -> Option<&Expr> {
        let j = self.coordinates.iter().position(|c| c == name)?;
        Some(&self.rates[j])
    }

    /// The independent speeds' symbols (all of them without constraints).
    pub fn symbols(&self, order: u32) -> Vec<Symbol> {
        self.independent
            .iter()
            .map(|&i| self.definitions[i].symbol(order))
            .collect()
    }

    /// Every speed's symbol, dependent ones included, in definition order.
    pub fn all_symbols(&self, order: u32) -> Vec<Symbol> {
        self.definitions.iter().map(|d| d.symbol(order)).collect()
    }

    /// `e` with every rate q̇ (and acceleration q̈) written in the speeds.
    pub fn in_speeds(&self, e: &Expr) -> Expr {
        e.substitute(&|s| match s {
            Symbol::Coord { name, order } if *order == 1 || *order == 2 => {
                let j = self
                    .coordinates
                    .iter()
                    .position(|c| c.as_str() == name.as_ref())?;
                Some(if *order == 1 {
                    self.rates[j].clone()
                } else {
                    self.accelerations()[j].clone()
                })
            }
            _ => None,
        })
        .expect("the rates' denominators are factors of det W, which is not identically zero")
    }

    /// A vector with every rate written in the speeds.
    pub fn vector_in_speeds(&self, v: &Vector) -> Vector {
        v.map_coefficients(|c| self.in_speeds(c))
    }

    /// The time derivative of an expression in q and u, in q, u and u̇.
    pub fn dt(&self, e: &Expr) -> Expr {
        self.in_speeds(&e.dt())
    }

    /// The derivative of a vector in the referential, in q, u and u̇.
    pub fn derivative(&self, tree: &FrameTree, v: &Vector) -> Vector {
        self.vector_in_speeds(&tree.derivative(v))
    }

    /// ∂q̇ⱼ/∂uᵣ, the matrix W⁻¹ read off the rates.
    pub fn inverse(&self) -> Vec<Vec<Expr>> {
        let speeds = self.symbols(0);
        self.rates
            .iter()
            .map(|rate| speeds.iter().map(|u| rate.partial(u)).collect())
            .collect()
    }
}

/// The simplest writing of a vector in the speeds: as it is, or resolved
/// on the basis of one frame (ω(1) = w₁ x̂₁ + w₂ ŷ₁ + w₃ ẑ₁ when the speeds
/// are ω(1)'s components on frame 1), the one of fewest terms.
pub fn simplest_writing(tree: &FrameTree, v: &Vector) -> Vector {
    let mut best = v.clone();
    let mut best_size = writing_size(&best);
    for frame in tree.frames() {
        let candidate = tree.resolve(v, frame);
        let size = writing_size(&candidate);
        if size < best_size {
            best = candidate;
            best_size = size;
        }
    }
    best
}

fn writing_size(v: &Vector) -> usize {
    v.terms()
        .iter()
        .map(|(_, c)| c.numerator().terms().len() + c.denominator().len())
        .sum()
}
