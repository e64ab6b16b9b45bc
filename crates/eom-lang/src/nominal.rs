//! Resolution of `linearize about q = EXPR, q' = EXPR, ...`: each target a
//! coordinate, a coordinate's rate or a chosen speed, each value a scalar
//! of the target's dimension. Whether the nominal is a motion, and which
//! coordinates left out are cyclic, is decided by the derivation.

use std::collections::HashMap;

use crate::diagnostic::{Diagnostic, ErrorCode};
use crate::expressions::{Derivable, Slot};
use crate::model::{Linearization, NominalTarget, NominalValue, ValueKind};
use crate::resolve::Resolver;
use crate::scope::SymbolKind;
use crate::source::Span;
use crate::syntax::{Nominal, Statement, StatementKind};

impl Resolver<'_> {
    /// One `linearize` statement.
    pub(crate) fn linearization(
        &mut self,
        statement: &Statement,
        text: &str,
    ) -> Option<Linearization> {
        let StatementKind::Linearize(nominal) = &statement.kind else {
            return None;
        };
        self.checker.derivable = Derivable::Nothing;
        let mut seen: HashMap<(String, u32), Span> = HashMap::new();
        let mut values = Vec::new();
        let mut ok = true;
        for n in nominal {
            match self.nominal_value(n, &mut seen) {
                Some(v) => values.push(v),
                None => ok = false,
            }
        }
        ok.then(|| Linearization {
            nominal: values,
            span: statement.span,
            text: text.to_string(),
        })
    }

    fn nominal_value(
        &mut self,
        n: &Nominal,
        seen: &mut HashMap<(String, u32), Span>,
    ) -> Option<NominalValue> {
        let target = &n.target;
        let kind = self.declared_kind(
            target,
            "a nominal motion holds coordinates (`theta = ...`), rates (`psi' = ...`) or speeds",
        )?;
        let scope = self.checker.scope;
        let (what, dimension) = match (kind, target.primes, target.initial) {
            (SymbolKind::Coordinate(c), 0 | 1, false) => (
                if target.primes == 0 {
                    NominalTarget::Coordinate(c)
                } else {
                    NominalTarget::Rate(c)
                },
                scope.coordinates[c.0]
                    .dimension
                    .clone()
                    .map(|d| d.per_time(target.primes)),
            ),
            (SymbolKind::Speed(u), 0, false) => {
                (NominalTarget::Speed(u), scope.speeds[u.0].dimension.clone())
            }
            (kind, _, _) => {
                let found = match kind {
                    SymbolKind::Coordinate(_) | SymbolKind::Speed(_) => {
                        "an acceleration or an initial value"
                    }
                    other => other.describe(),
                };
                self.errors().push(
                    Diagnostic::new(
                        ErrorCode::WrongValueTarget,
                        target.span,
                        format!(
                            "a nominal motion holds coordinates, rates and speeds; this is {found}"
                        ),
                    )
                    .with_label("not a coordinate, a rate or a speed")
                    .with_help(
                        "write `q = ...` for a coordinate held, `q' = ...` for a constant rate",
                    ),
                );
                return None;
            }
        };
        let key = (target.name.clone(), target.primes);
        if let Some(first) = seen.get(&key) {
            self.errors().push(
                Diagnostic::new(
                    ErrorCode::DuplicateValue,
                    target.span,
                    format!(
                        "`{}{}` is held twice",
                        target.name,
                        "'".repeat(target.primes as usize)
                    ),
                )
                .with_label("held again here")
                .with_related(*first, "first held here")
                .with_help("give each coordinate and rate one nominal value"),
            );
            return None;
        }
        seen.insert(key, target.span);
        let slot = Slot {
            what: "a nominal value",
            kind: ValueKind::Scalar,
            dimension,
        };
        let value = self.checker.slot(&n.value, &slot)?;
        Some(NominalValue {
            target: what,
            value,
            span: target.span.to(n.value.span),
        })
    }
}
