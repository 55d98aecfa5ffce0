//! Where a model's statements were written, and the mapping of kane-core's typed
//! errors (from derivation, linearisation and forms) to spanned messages that say
//! what to write. Spans are always this model's own tokens: a statement an `include`
//! brought is spanned on the model's name (its tokens are another model's, perhaps in
//! another crate).

use crate::diag::{plural, ticked};
use kane_core::Error;
use kane_core::mechanics::Obstacle;
use proc_macro2::Span;
use std::collections::BTreeMap;

/// A declared constraint, for mapping derivation errors back to it.
#[derive(Clone)]
pub struct ConstraintSite {
    /// Its label, as kane-core names it.
    pub label: String,
    /// The label's span (the model's name for an included constraint).
    pub span: Span,
    /// True when this model wrote it (not an include).
    pub own: bool,
}

/// Where statements were written, for errors of the derivation stage.
#[derive(Clone)]
pub struct Sites {
    /// The constraints, in order.
    pub constraints: Vec<ConstraintSite>,
    /// This model's `independent { .. }` list (its first name).
    pub independent: Option<Span>,
    /// This model's `small { .. }` block (its first group's name).
    pub small: Option<Span>,
    /// This model's `operating { .. }` block (its first name).
    pub operating: Option<Span>,
    /// The model's name.
    pub model: Span,
    /// Where each name was declared.
    pub names: BTreeMap<String, Span>,
    /// The speed parameter's name, for examples in messages.
    pub speed: Option<String>,
    /// Where each `extern fn` (and each derivative function it names) was declared.
    pub functions: BTreeMap<String, Span>,
    /// Each `force(..)` / `torque(..)` statement with the engine expressions of its
    /// components, to place an error about a term of a load (a kink at the operating
    /// point) on the statement that holds it.
    /// The tokens are the load's value as written (this model's), or none for an
    /// included load (then the model's name is the place).
    pub loads: Vec<(Option<proc_macro2::TokenStream>, Vec<kane_core::Id>)>,
    /// This model's scalar and vector `let`s: their values as written and their
    /// expressions (a kink inside one is placed on its call there).
    pub lets: Vec<(proc_macro2::TokenStream, Vec<kane_core::Id>)>,
}

/// The stages of the derivation, for messages.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Kinematics, constraints, dependent speeds.
    Derive,
    /// Linearisation by both routes.
    Linearise,
    /// The forms of the linear equations.
    Forms,
    /// Anything else (emission, printing).
    Other,
}

impl Sites {
    /// No statements yet, for the model named at `model`.
    pub fn new(model: Span) -> Sites {
        Sites {
            constraints: Vec::new(),
            independent: None,
            small: None,
            operating: None,
            model,
            names: BTreeMap::new(),
            speed: None,
            functions: BTreeMap::new(),
            loads: Vec::new(),
            lets: Vec::new(),
        }
    }

    /// Where a declared name was written, or the model's name.
    pub fn name(&self, n: &str) -> Span {
        self.names.get(n).copied().unwrap_or(self.model)
    }

    /// The statement that sets the operating point: `operating`, else `small`, else
    /// the model's name.
    fn operating_point(&self) -> Span {
        self.operating.or(self.small).unwrap_or(self.model)
    }

    fn constraint(&self, label: &str) -> Span {
        self.constraints
            .iter()
            .find(|c| c.label == label)
            .map_or(self.model, |c| c.span)
    }

    /// An error placed on the load statement whose expressions contain a call printed
    /// as `expr` (the first found, walking each statement's expression graph once):
    /// on its value as written, or on the model's name for an included load.
    pub fn at_load_containing(
        &self,
        cx: &kane_core::Context,
        expr: &str,
        msg: &str,
    ) -> Option<syn::Error> {
        // A call written in a `let` that the loads use: on the call there.
        for (tokens, ids) in &self.lets {
            if contains_call(cx, ids, expr)
                && let Some(call) = call_in(tokens, expr)
            {
                return Some(syn::Error::new_spanned(call, msg));
            }
        }
        let (tokens, _) = self
            .loads
            .iter()
            .find(|(_, ids)| contains_call(cx, ids, expr))?;
        Some(match tokens {
            Some(t) => match call_in(t, expr) {
                Some(call) => syn::Error::new_spanned(call, msg),
                None => syn::Error::new_spanned(t, msg),
            },
            None => syn::Error::new(self.model, msg),
        })
    }

    /// An error of the derivation stage, spanned on the statement it is about.
    pub fn error(&self, stage: Stage, what: &str, e: Error) -> syn::Error {
        let at = |span: Span, msg: String| syn::Error::new(span, msg);
        match (&e, stage) {
            (Error::SingularSystem { unknowns, rank }, Stage::Derive) => at(
                self.independent.unwrap_or(self.model),
                format!(
                    "the constraints do not determine the dependent speeds: no pivot for {} \
                     (rank {rank}); these speeds do not enter the constraints independently \
                     at the operating point: choose other speeds in `independent {{ .. }}`",
                    ticked(unknowns)
                ),
            ),
            (Error::NotLinear { term, symbols }, Stage::Derive) => at(
                self.constraints.first().map_or(self.model, |c| c.span),
                format!(
                    "the constraints are not linear in the speeds {}: offending term {term}; a \
                     velocity constraint is `a1*u1 + ... + b == 0`",
                    symbols.join(", ")
                ),
            ),
            (Error::NotLinear { term, .. }, Stage::Linearise) => at(
                self.small.unwrap_or(self.model),
                format!(
                    "the linearised equations keep the term {term}, which is not linear in the \
                     small quantities: keep the small groups to order 1, e.g. `states: 1 [..]`"
                ),
            ),
            (Error::UndeterminedRates { coordinates }, _) => {
                let mut all: Option<syn::Error> = None;
                for q in coordinates {
                    let one = at(
                        self.name(q),
                        format!(
                            "the speeds do not determine the rate of `{q}`: declare \
                             `rate({q}) = ...`, or an `ang_vel(..)` or `vel(..)` that involves it"
                        ),
                    );
                    match &mut all {
                        Some(a) => a.combine(one),
                        None => all = Some(one),
                    }
                }
                all.unwrap_or_else(|| at(self.model, format!("{what}: {e}")))
            }
            (Error::NoVelocity { point }, _) => at(self.name(point), e.to_string()),
            (Error::NotEquilibrium { equation, residual }, _) if equation.ends_with('\'') => at(
                self.operating_point(),
                format!(
                    "the operating point is not an equilibrium: `{equation} = {residual}` there, \
                     so `{q}` does not stay put; a nonzero operating speed may only move \
                     coordinates that leave the linear equations (cyclic ones, such as a \
                     forward position), and `{q}` enters them",
                    q = equation.trim_end_matches('\'')
                ),
            ),
            (Error::NotEquilibrium { equation, residual }, _) => at(
                self.operating_point(),
                format!(
                    "the operating point is not an equilibrium: the equation of `{equation}` \
                     keeps the constant term `{residual}` with the small quantities at zero; a \
                     constant force or torque that nothing balances there does this: balance \
                     or remove it, or linearise about the point where it is balanced (give \
                     the coordinates their values there in `operating {{ .. }}`)"
                ),
            ),
            (Error::NotAnalytic { .. }, _) => at(
                self.operating_point(),
                format!(
                    "{e}: a small quantity is in a denominator or under a root; choose \
                     another operating point or other small quantities"
                ),
            ),
            (Error::Kink { expr, at: zero }, _) => at(
                self.operating_point(),
                format!(
                    "`{expr}` has a kink at the operating point (`{zero}` is zero there), so \
                     its linearisation is not defined: move the operating point off the kink, \
                     or keep the term out of the linear equations with `nonlinear_only(..)`"
                ),
            ),
            (Error::NoDerivative { function, argument }, _) => at(
                self.functions.get(function).copied().unwrap_or(self.model),
                format!(
                    "{what}: `{function}` is differentiated in its argument {} (to \
                     linearise it, or for the Jacobian of the equations), but no derivative \
                     is given: add `where d(arg) = path::to::derivative` to its `extern fn` \
                     (a derivative declared as `extern fn` can have derivatives of its \
                     own), or write the term inside `nonlinear_only(..)`",
                    argument + 1
                ),
            ),
            (Error::NotSmall { speed }, _) => at(
                self.small.unwrap_or(self.model),
                format!(
                    "independent speed `{speed}` is not small: add it to a group of small \
                     quantities (give it an operating value if it is not zero there)"
                ),
            ),
            (Error::NoSmallQuantities, _) => at(
                self.model,
                "no small quantities are declared: declare the states (and any small \
                 parameter) to linearise about, e.g. `small { states: 1 [q, u] }`"
                    .into(),
            ),
            (
                Error::RedundantConstraint {
                    constraint,
                    repeats,
                },
                _,
            ) => at(
                self.constraint(constraint),
                format!(
                    "constraint `{constraint}` repeats {list}: at the operating point its \
                     speed terms are a combination of those of {list}, so it determines no \
                     speed of its own; remove it, and list one more speed in `independent \
                     {{ .. }}`",
                    list = ticked(repeats)
                ),
            ),
            (
                Error::ConstraintCount {
                    constraints,
                    dependent,
                    speeds,
                },
                _,
            ) => self.count_error(constraints, dependent, speeds),
            (Error::ConstraintWithoutSpeeds { constraint, .. }, _) => at(
                self.constraint(constraint),
                format!(
                    "{e}: after the rates are put in, it involves no speed; it is a relation \
                     among coordinates (declare it `holonomic`), or it is identically zero"
                ),
            ),
            (Error::ConstraintWithSpeeds { constraint, .. }, _) => {
                at(self.constraint(constraint), e.to_string())
            }
            (Error::RoutesDisagree { .. }, _) => at(
                self.model,
                format!(
                    "internal error in kane::model! (a bug, please report it with this \
                     model): {e}"
                ),
            ),
            (Error::Internal { .. }, _) => at(self.model, e.to_string()),
            (Error::BadModel { reason }, _) => {
                if let Some(c) = self
                    .constraints
                    .iter()
                    .find(|c| reason.contains(&format!("constraint `{}`", c.label)))
                {
                    return at(c.span, reason.clone());
                }
                at(self.model, format!("{what}: {e}"))
            }
            _ => at(self.model, format!("{what}: {e}")),
        }
    }

    /// The number of dependent speeds is not the number of constraints.
    fn count_error(
        &self,
        constraints: &[String],
        dependent: &[String],
        speeds: &[String],
    ) -> syn::Error {
        let n = constraints.len();
        let first = self.constraints.first().map_or(self.model, |c| c.span);
        if dependent.is_empty() && self.independent.is_none() {
            let free = speeds.len().saturating_sub(n);
            let msg = if n >= speeds.len() {
                format!(
                    "{} on {}: each constraint makes one speed dependent, so at least one \
                     speed must stay independent; remove a constraint or add a speed",
                    plural(n, "constraint", "constraints"),
                    plural(speeds.len(), "speed", "speeds")
                )
            } else {
                format!(
                    "{} {} {n} of the {} speeds dependent: say which {free} {} \
                     independent, e.g. `independent {{ {} }}` (the others are solved from the \
                     constraints)",
                    plural(n, "constraint", "constraints"),
                    if n == 1 { "makes" } else { "make" },
                    speeds.len(),
                    if free == 1 { "stays" } else { "stay" },
                    speeds[n..].join(", ")
                )
            };
            return syn::Error::new(first, msg);
        }
        let fix = match speeds.len().checked_sub(n) {
            Some(0) | None => format!(
                "with {} at least one must stay independent: remove a constraint",
                plural(speeds.len(), "speed", "speeds")
            ),
            Some(w) => format!(
                "with {} list {} here{}",
                plural(speeds.len(), "speed", "speeds"),
                plural(w, "independent speed", "independent speeds"),
                if dependent.len() > n {
                    ", or add a constraint"
                } else {
                    ""
                }
            ),
        };
        let dep = if dependent.is_empty() {
            String::new()
        } else {
            format!(" ({})", ticked(dependent))
        };
        syn::Error::new(
            self.independent.unwrap_or(self.model),
            format!(
                "{} but {}{dep}: each constraint determines one dependent speed, so {fix}",
                plural(n, "constraint", "constraints"),
                plural(dependent.len(), "dependent speed", "dependent speeds"),
            ),
        )
    }

    /// Why the model has no second-order form, with what to do about each obstacle.
    pub fn no_second_order(&self, obstacles: &[Obstacle]) -> String {
        let why: Vec<String> = obstacles
            .iter()
            .map(|o| match o {
                Obstacle::Rate { .. } => o.to_string(),
                Obstacle::LoneSpeeds { speeds } => {
                    let u = &speeds[0];
                    let value = self.speed.clone().unwrap_or_else(|| "0".into());
                    format!(
                        "{o}: it is independent, but no coordinate of the state moves with \
                         it; if it is held at a value (as the wheelset's forward speed, `u4 == \
                         V`), declare that, e.g. `constraint \"steady {u}\": {u} == {value};`, \
                         and drop it from `independent {{ .. }}`"
                    )
                }
            })
            .collect();
        let tail = if obstacles.iter().all(|o| matches!(o, Obstacle::Rate { .. })) {
            ", not a speed of its own (e.g. a nonholonomic coordinate, or one driven by \
             another coordinate)"
        } else {
            ""
        };
        format!(
            "this model has no second-order form `M q'' + C q' + K q = 0`: {}{tail}; emit \
             `state_matrix` instead (the first-order form `x' = A x`)",
            why.join("; ")
        )
    }
}

/// Whether the expressions' graph holds a call printed as `expr`.
fn contains_call(cx: &kane_core::Context, ids: &[kane_core::Id], expr: &str) -> bool {
    let mut seen = std::collections::BTreeSet::new();
    let mut stack: Vec<kane_core::Id> = ids.to_vec();
    while let Some(id) = stack.pop() {
        if !seen.insert(id) {
            continue;
        }
        let node = cx.node(id);
        if matches!(node, kane_core::Node::Call(..)) && cx.to_text_short(id) == expr {
            return true;
        }
        stack.extend(node.children());
    }
    false
}

/// The call written in a load's value that the engine prints as `expr`: a call of
/// the same function whose text is `expr` (spaces aside), or else the only call of
/// that function there. `None` when the value has no such call (it came through a
/// `let`) or more than one with other texts.
fn call_in(tokens: &proc_macro2::TokenStream, expr: &str) -> Option<syn::Expr> {
    let name = expr.split('(').next()?.trim();
    let value: syn::Expr = syn::parse2(tokens.clone()).ok()?;
    let squash = |t: &str| t.chars().filter(|c| !c.is_whitespace()).collect::<String>();
    let want = squash(expr);
    let mut calls: Vec<syn::Expr> = Vec::new();
    let mut stack = vec![&value];
    while let Some(e) = stack.pop() {
        match e {
            syn::Expr::Call(c) => {
                if crate::scope::ident(&c.func).is_some_and(|f| f == name) {
                    calls.push(e.clone());
                }
                stack.extend(c.args.iter());
            }
            syn::Expr::MethodCall(m) => {
                if m.method == name {
                    calls.push(e.clone());
                }
                stack.push(&m.receiver);
                stack.extend(m.args.iter());
            }
            syn::Expr::Binary(b) => {
                stack.push(&b.left);
                stack.push(&b.right);
            }
            syn::Expr::Unary(u) => stack.push(&u.expr),
            syn::Expr::Paren(p) => stack.push(&p.expr),
            syn::Expr::Group(g) => stack.push(&g.expr),
            syn::Expr::Field(f) => stack.push(&f.base),
            _ => {}
        }
    }
    let text = |e: &syn::Expr| squash(&quote::ToTokens::to_token_stream(e).to_string());
    calls
        .iter()
        .find(|c| text(c) == want)
        .cloned()
        .or_else(|| (calls.len() == 1).then(|| calls[0].clone()))
}
